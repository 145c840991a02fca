//! The curve must not depend on where the cloud sits, how it is turned or scaled, or the
//! order of its points.

use cloudcurve::generate::{curve2, GenerateParams, Shape2, Thickness};
use cloudcurve::metrics::compare_polylines;
use cloudcurve::reconstruct::{reconstruct, ReconstructParams};
use cloudcurve::rng::Rng;
use cloudcurve::Point;

fn cloud(shape: Shape2) -> (Vec<Point<2>>, f64) {
    let s = curve2(
        shape,
        &GenerateParams::default()
            .with_points(2000)
            .with_seed(3)
            .with_thickness(Thickness::Varying { ratio: 3.0 }),
    )
    .unwrap();
    (s.points, s.mean_half_thickness)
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
    let d = deviation(
        &pts,
        r,
        |p| [p[0] + 1e6, p[1] - 1e6],
        |p| [p[0] - 1e6, p[1] + 1e6],
    );
    assert!(d < TOL, "{d}");
}

#[test]
fn scaling_by_a_thousandth_and_a_thousand_scales_the_curve() {
    let (pts, r) = cloud(Shape2::Arc);
    for k in [1e-3, 1e3] {
        let d = deviation(&pts, r, |p| [p[0] * k, p[1] * k], |p| [p[0] / k, p[1] / k]);
        assert!(d < TOL, "scale {k}: {d}");
    }
}

#[test]
fn shuffling_the_points_gives_the_same_curve() {
    let (pts, r) = cloud(Shape2::Spiral);
    let base = reconstruct(&pts, &ReconstructParams::default()).unwrap();
    let mut order: Vec<usize> = (0..pts.len()).collect();
    Rng::new(99).shuffle(&mut order);
    let shuffled: Vec<Point<2>> = order.iter().map(|&i| pts[i]).collect();
    let rec = reconstruct(&shuffled, &ReconstructParams::default()).unwrap();
    // The thin cloud is order-independent exactly (Jacobi passes): compare point by point.
    for (k, &i) in order.iter().enumerate() {
        let a = rec.cloud.thinning.points[k];
        let b = base.cloud.thinning.points[i];
        assert!((a[0] - b[0]).abs() < 1e-9 && (a[1] - b[1]).abs() < 1e-9);
    }
    let d = compare_polylines(
        &rec.curve.samples,
        rec.curve.closed,
        &base.curve.samples,
        base.curve.closed,
        r,
    )
    .hausdorff
        / r;
    assert!(d < TOL, "{d}");
}

mod three_d {
    use super::{deviation, TOL, TOL_SHUFFLE};
    use cloudcurve::generate::{tube3, GenerateParams, Shape3, Thickness};
    use cloudcurve::metrics::compare_polylines;
    use cloudcurve::reconstruct::{reconstruct, ReconstructParams};
    use cloudcurve::rng::Rng;
    use cloudcurve::Point;

    fn cloud(shape: Shape3) -> (Vec<Point<3>>, f64) {
        let s = tube3(
            shape,
            &GenerateParams::default()
                .with_points(3000)
                .with_seed(5)
                .with_thickness(Thickness::Varying { ratio: 3.0 }),
        )
        .unwrap();
        (s.points, s.mean_half_thickness)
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
        let d = deviation(
            &pts,
            r,
            |p| [p[0] + 1e6, p[1] - 2e6, p[2] + 3e6],
            |p| [p[0] - 1e6, p[1] + 2e6, p[2] - 3e6],
        );
        assert!(d < TOL, "translation: {d}");
        for k in [1e-3, 1e3] {
            let d = deviation(&pts, r, |p| p.map(|c| c * k), |p| p.map(|c| c / k));
            assert!(d < TOL, "scale {k}: {d}");
        }
    }

    #[test]
    fn shuffling_points_in_space_gives_the_same_curve() {
        let (pts, r) = cloud(Shape3::Helix);
        let base = reconstruct(&pts, &ReconstructParams::default()).unwrap();
        let mut order: Vec<usize> = (0..pts.len()).collect();
        Rng::new(3).shuffle(&mut order);
        let shuffled: Vec<Point<3>> = order.iter().map(|&i| pts[i]).collect();
        let rec = reconstruct(&shuffled, &ReconstructParams::default()).unwrap();
        for (k, &i) in order.iter().enumerate() {
            let (a, b) = (rec.cloud.thinning.points[k], base.cloud.thinning.points[i]);
            assert!((0..3).all(|c| (a[c] - b[c]).abs() < 1e-9));
        }
        let d = compare_polylines(
            &rec.curve.samples,
            rec.curve.closed,
            &base.curve.samples,
            base.curve.closed,
            r,
        )
        .hausdorff;
        assert!(d / r < TOL_SHUFFLE, "{}", d / r);
    }
}
