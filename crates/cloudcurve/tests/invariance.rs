//! The curve must not depend on where the cloud sits, how it is turned or scaled, or the
//! order of its points.

use cloudcurve::generate::{curve2, GenerateParams, Shape2, Synthetic, Thickness};
use cloudcurve::metrics::compare_polylines;
use cloudcurve::reconstruct::{reconstruct, ReconstructParams};
use cloudcurve::rng::Rng;
use cloudcurve::Point;

/// The points and mean half-thickness of a cloud of `points` points, seeded by `seed`, whose
/// thickness varies threefold, made by `generate` (`curve2` or `tube3`).
fn varying_cloud<S, const D: usize>(
    generate: fn(S, &GenerateParams) -> cloudcurve::Result<Synthetic<D>>,
    shape: S,
    points: usize,
    seed: u64,
) -> (Vec<Point<D>>, f64) {
    let s = generate(
        shape,
        &GenerateParams::default()
            .with_points(points)
            .with_seed(seed)
            .with_thickness(Thickness::Varying { ratio: 3.0 }),
    )
    .unwrap();
    (s.points, s.mean_half_thickness)
}

fn cloud(shape: Shape2) -> (Vec<Point<2>>, f64) {
    varying_cloud(curve2, shape, 2000, 3)
}

/// Reconstructs `pts` transformed by `f`, maps the curve back with `back`, and returns the
/// Hausdorff distance to the untransformed reconstruction, in units of the half-thickness.
fn deviation<const D: usize>(
    pts: &[Point<D>],
    r: f64,
    f: impl Fn(&Point<D>) -> Point<D>,
    back: impl Fn(&Point<D>) -> Point<D>,
) -> f64 {
    let base = reconstruct(pts, &ReconstructParams::default()).unwrap();
    let moved: Vec<Point<D>> = pts.iter().map(&f).collect();
    let rec = reconstruct(&moved, &ReconstructParams::default()).unwrap();
    assert_eq!(rec.curve.closed, base.curve.closed);
    let samples: Vec<Point<D>> = rec.curve.samples.iter().map(&back).collect();
    compare_polylines(
        &samples,
        rec.curve.closed,
        &base.curve.samples,
        base.curve.closed,
        r,
    )
    .hausdorff
        / r
}

/// [`deviation`] for a translation of every point by `offset`.
fn translation_deviation<const D: usize>(pts: &[Point<D>], r: f64, offset: Point<D>) -> f64 {
    deviation(
        pts,
        r,
        |p| std::array::from_fn(|k| p[k] + offset[k]),
        |p| std::array::from_fn(|k| p[k] - offset[k]),
    )
}

/// [`deviation`] for a scaling of every coordinate by `k`.
fn scaling_deviation<const D: usize>(pts: &[Point<D>], r: f64, k: f64) -> f64 {
    deviation(pts, r, |p| p.map(|c| c * k), |p| p.map(|c| c / k))
}

/// Reconstructs `pts` and the same points shuffled with the seed `seed`, checks that the thin
/// clouds agree point by point, and returns the Hausdorff distance between the two curves, in
/// units of the half-thickness.
fn shuffled_deviation<const D: usize>(pts: &[Point<D>], r: f64, seed: u64) -> f64 {
    let base = reconstruct(pts, &ReconstructParams::default()).unwrap();
    let mut order: Vec<usize> = (0..pts.len()).collect();
    Rng::new(seed).shuffle(&mut order);
    let shuffled: Vec<Point<D>> = order.iter().map(|&i| pts[i]).collect();
    let rec = reconstruct(&shuffled, &ReconstructParams::default()).unwrap();
    // The thin cloud is order-independent exactly (Jacobi passes): compare point by point.
    for (k, &i) in order.iter().enumerate() {
        let (a, b) = (rec.cloud.thinning.points[k], base.cloud.thinning.points[i]);
        assert!((0..D).all(|c| (a[c] - b[c]).abs() < 1e-9));
    }
    compare_polylines(
        &rec.curve.samples,
        rec.curve.closed,
        &base.curve.samples,
        base.curve.closed,
        r,
    )
    .hausdorff
        / r
}

/// Tolerance on the Hausdorff distance between transformed and untransformed curves, in
/// half-thicknesses. The thinning is invariant up to rounding, and so is the default start of
/// the ordering walk (the point furthest from the centroid) unless two points tie for it, as
/// the two ends of an ellipse's major axis do: rounding then picks the other one, and curves
/// walked from different starts differ by up to about a quarter of the thickness at 2000
/// points.
const TOL: f64 = 0.25;

/// Tolerance for a permutation of the points, which changes nothing but the summation order.
const TOL_SHUFFLE: f64 = 0.01;

#[test]
fn rotation_by_an_arbitrary_angle_rotates_the_curve() {
    for shape in [Shape2::Spiral, Shape2::Ellipse] {
        let (pts, r) = cloud(shape);
        let (c, s) = (0.83f64.cos(), 0.83f64.sin());
        let d = deviation(
            &pts,
            r,
            |p| [c * p[0] - s * p[1], s * p[0] + c * p[1]],
            |p| [c * p[0] + s * p[1], -s * p[0] + c * p[1]],
        );
        assert!(d < TOL, "{shape:?}: {d}");
    }
}

#[test]
fn translation_by_a_million_translates_the_curve() {
    let (pts, r) = cloud(Shape2::Sine);
    let d = translation_deviation(&pts, r, [1e6, -1e6]);
    assert!(d < TOL, "{d}");
}

#[test]
fn scaling_by_a_thousandth_and_a_thousand_scales_the_curve() {
    let (pts, r) = cloud(Shape2::Arc);
    for k in [1e-3, 1e3] {
        let d = scaling_deviation(&pts, r, k);
        assert!(d < TOL, "scale {k}: {d}");
    }
}

#[test]
fn shuffling_the_points_gives_the_same_curve() {
    let (pts, r) = cloud(Shape2::Spiral);
    let d = shuffled_deviation(&pts, r, 99);
    assert!(d < TOL, "{d}");
}

mod three_d {
    use super::{
        deviation, scaling_deviation, shuffled_deviation, translation_deviation, varying_cloud,
        TOL, TOL_SHUFFLE,
    };
    use cloudcurve::generate::{tube3, Shape3};
    use cloudcurve::Point;

    fn cloud(shape: Shape3) -> (Vec<Point<3>>, f64) {
        varying_cloud(tube3, shape, 3000, 5)
    }

    /// Rotation by `angle` about the unit `axis` (Rodrigues).
    fn rotation(axis: [f64; 3], angle: f64) -> [[f64; 3]; 3] {
        let (s, c) = angle.sin_cos();
        let [x, y, z] = axis;
        [
            [
                c + x * x * (1.0 - c),
                x * y * (1.0 - c) - z * s,
                x * z * (1.0 - c) + y * s,
            ],
            [
                y * x * (1.0 - c) + z * s,
                c + y * y * (1.0 - c),
                y * z * (1.0 - c) - x * s,
            ],
            [
                z * x * (1.0 - c) - y * s,
                z * y * (1.0 - c) + x * s,
                c + z * z * (1.0 - c),
            ],
        ]
    }

    fn apply(m: &[[f64; 3]; 3], p: &Point<3>) -> Point<3> {
        std::array::from_fn(|r| m[r][0] * p[0] + m[r][1] * p[1] + m[r][2] * p[2])
    }

    fn transpose(m: &[[f64; 3]; 3]) -> [[f64; 3]; 3] {
        std::array::from_fn(|r| std::array::from_fn(|c| m[c][r]))
    }

    #[test]
    fn rotation_in_space_rotates_the_curve() {
        let n = (1.0f64 / 3.0).sqrt();
        let m = rotation([n, -n, n], 1.1);
        let mt = transpose(&m);
        for shape in [Shape3::Helix, Shape3::Trefoil] {
            let (pts, r) = cloud(shape);
            let d = deviation(&pts, r, |p| apply(&m, p), |p| apply(&mt, p));
            assert!(d < TOL, "{shape:?}: {d}");
        }
    }

    #[test]
    fn translation_and_scaling_in_space() {
        let (pts, r) = cloud(Shape3::Spiral3);
        let d = translation_deviation(&pts, r, [1e6, -2e6, 3e6]);
        assert!(d < TOL, "translation: {d}");
        for k in [1e-3, 1e3] {
            let d = scaling_deviation(&pts, r, k);
            assert!(d < TOL, "scale {k}: {d}");
        }
    }

    #[test]
    fn shuffling_points_in_space_gives_the_same_curve() {
        let (pts, r) = cloud(Shape3::Helix);
        let d = shuffled_deviation(&pts, r, 3);
        assert!(d < TOL_SHUFFLE, "{d}");
    }
}
