//! One stray point far away must not bend the answer: the working frame is centred on the
//! coordinate-wise median, so the point is only an outlier, whatever its distance, and the
//! curve is the one of the cloud without it.

use cloudcurve::generate::{curve2, GenerateParams, Shape2};
use cloudcurve::graph::{reconstruct_graph, GraphParams};
use cloudcurve::reconstruct::{reconstruct, ReconstructParams};

fn largest_gap(a: &[[f64; 2]], b: &[[f64; 2]]) -> f64 {
    a.iter()
        .zip(b)
        .map(|(p, q)| ((p[0] - q[0]).powi(2) + (p[1] - q[1]).powi(2)).sqrt())
        .fold(0.0, f64::max)
}

#[test]
fn one_far_point_leaves_the_curve_unchanged() {
    for shape in [Shape2::Sine, Shape2::Spiral] {
        let s = curve2(shape, &GenerateParams::new().with_points(1000).with_seed(2)).unwrap();
        let base = reconstruct(&s.points, &ReconstructParams::default()).unwrap();
        for far in [1e6, 1e15, 1e16, 1e18, 1e30, 1e100, 1e300, -1e300] {
            let mut pts = s.points.clone();
            pts.insert(500, [far, 0.5 * far]);
            let rec = reconstruct(&pts, &ReconstructParams::default())
                .unwrap_or_else(|e| panic!("{shape:?} + point at {far:e}: {e}"));
            assert_eq!(rec.cloud.outliers.rejected, vec![500], "{shape:?} {far:e}");
            let gap = largest_gap(&base.curve.samples, &rec.curve.samples);
            assert!(
                gap < 1e-9,
                "{shape:?} + point at {far:e}: curve moved by {gap:e}"
            );
            let g = reconstruct_graph(&pts, &GraphParams::default()).unwrap();
            assert_eq!(g.curves.len(), 1, "{shape:?} {far:e}");
            let gap = largest_gap(&base.curve.samples, &g.curves[0].curve.samples);
            assert!(
                gap < 1e-9,
                "graph, {shape:?} + point at {far:e}: moved by {gap:e}"
            );
        }
    }
}

/// The battery of RELIABILITY.md § Far points: strays far away (one to 3 % of the cloud, on
/// one side or scattered round it), huge translations and scalings. Every run either gives
/// the clean cloud's curve (Hausdorff ≤ 0.25 r from it, in the cloud's own frame) or is
/// refused with an error that names the cause; none returns another curve.
mod battery {
    use cloudcurve::generate::{curve2, tube3, GenerateParams, Shape2, Shape3, Synthetic};
    use cloudcurve::metrics::compare_polylines;
    use cloudcurve::reconstruct::{reconstruct, ReconstructParams};
    use cloudcurve::rng::Rng;
    use cloudcurve::Error;

    /// How one run ended.
    enum Outcome {
        Same,
        Refused(Error),
    }

    /// Reconstructs `points`; the curve mapped back by `back` must lie within 0.25 r of
    /// `base`'s.
    fn judge<const D: usize>(
        case: &str,
        syn: &Synthetic<D>,
        base: &[[f64; D]],
        points: &[[f64; D]],
        back: impl Fn([f64; D]) -> [f64; D],
    ) -> Outcome {
        let r = syn.mean_half_thickness;
        match reconstruct(points, &ReconstructParams::default()) {
            Ok(rec) => {
                let mapped: Vec<[f64; D]> = rec.curve.samples.iter().map(|p| back(*p)).collect();
                let c = compare_polylines(&mapped, rec.curve.closed, base, syn.closed, r);
                assert!(
                    c.hausdorff <= 0.25 * r,
                    "{}, {case}: a different curve (Hausdorff {:.3} r from the clean one)",
                    syn.name,
                    c.hausdorff / r
                );
                Outcome::Same
            }
            Err(e) => Outcome::Refused(e),
        }
    }

    /// `count` strays at distance about `far`: all near one point (one side), or in every
    /// direction at 0.1–1 × `far` (scattered).
    fn with_strays<const D: usize>(
        points: &[[f64; D]],
        far: f64,
        count: usize,
        scattered: bool,
        seed: u64,
    ) -> Vec<[f64; D]> {
        let mut rng = Rng::new(seed);
        let mut out = points.to_vec();
        for i in 0..count {
            let p: [f64; D] = if scattered {
                let m = far * rng.range(0.1, 1.0);
                std::array::from_fn(|_| m * rng.range(-1.0, 1.0))
            } else {
                let j = 1.0 + 1e-3 * rng.range(-1.0, 1.0);
                std::array::from_fn(|k| far * j / (k + 1) as f64)
            };
            out.insert((i * 37) % out.len(), p);
        }
        out
    }

    fn run<const D: usize>(syn: &Synthetic<D>) {
        let n = syn.points.len();
        let base = reconstruct(&syn.points, &ReconstructParams::default())
            .unwrap()
            .curve
            .samples;
        for far in [1e6, 1e15, 1e30, 1e100, 1e300] {
            for count in [1, n / 100, 3 * n / 100] {
                for scattered in [false, true] {
                    let pts = with_strays(&syn.points, far, count, scattered, 5);
                    let case = format!("{count} strays at {far:e}, scattered {scattered}");
                    if let Outcome::Refused(e) = judge(&case, syn, &base, &pts, |p| p) {
                        panic!("{}, {case}: refused: {e}", syn.name);
                    }
                }
            }
        }
        // Translations: the same curve, or refused because f64 no longer holds the cloud.
        let mut refused_from = None;
        for t in [
            1e3, 1e6, 1e9, 1e12, 1e13, 1e14, 1e15, 1e18, 1e100, 1e300, -1e15,
        ] {
            let pts: Vec<[f64; D]> = syn.points.iter().map(|p| p.map(|c| c + t)).collect();
            let case = format!("translated by {t:e}");
            match judge(&case, syn, &base, &pts, |p| p.map(|c| c - t)) {
                Outcome::Same => assert!(refused_from.is_none(), "{case} after a refusal"),
                Outcome::Refused(e) => {
                    assert!(
                        matches!(e, Error::Precision { .. }),
                        "{}, {case}: {e}",
                        syn.name
                    );
                    assert!(t.abs() > 1e12, "{}, {case}: refused: {e}", syn.name);
                    refused_from.get_or_insert(t);
                }
            }
        }
        // Scalings: the same curve, or refused because f64 cannot compute at that scale.
        for k in [
            1e-300, 1e-200, 1e-100, 1e-60, 1e-40, 1e-20, 1e-6, 1e6, 1e20, 1e40, 1e60, 1e100, 1e200,
            1e300,
        ] {
            let pts: Vec<[f64; D]> = syn.points.iter().map(|p| p.map(|c| c * k)).collect();
            let case = format!("scaled by {k:e}");
            if let Outcome::Refused(e) = judge(&case, syn, &base, &pts, |p| p.map(|c| c / k)) {
                assert!(
                    matches!(e, Error::Scale { .. }),
                    "{}, {case}: {e}",
                    syn.name
                );
                assert!(
                    !(1e-40..=1e40).contains(&k),
                    "{}, {case}: refused: {e}",
                    syn.name
                );
            }
        }
    }

    #[test]
    fn far_strays_translations_and_scalings_2d() {
        for shape in [Shape2::Sine, Shape2::Spiral] {
            run(&curve2(shape, &GenerateParams::new().with_points(1000).with_seed(2)).unwrap());
        }
    }

    #[test]
    fn far_strays_translations_and_scalings_3d() {
        run(&tube3(
            Shape3::Helix,
            &GenerateParams::new().with_points(1000).with_seed(2),
        )
        .unwrap());
    }
}
