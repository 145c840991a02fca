//! Degenerate and non-curve clouds: a clear answer, never a fabricated curve.

use cloudcurve::error::NotCurveLike;
use cloudcurve::reconstruct::{reconstruct, ReconstructParams};
use cloudcurve::rng::Rng;
use cloudcurve::{Error, Point};

fn run(pts: &[Point<2>]) -> Result<cloudcurve::reconstruct::Reconstruction<2>, Error> {
    reconstruct(pts, &ReconstructParams::default())
}

#[test]
fn empty_one_and_two_points_are_too_few() {
    for n in 0..3 {
        let pts: Vec<Point<2>> = (0..n).map(|i| [i as f64, 0.0]).collect();
        assert!(matches!(run(&pts), Err(Error::TooFewPoints { .. })), "{n}");
    }
}

#[test]
fn coincident_points_have_no_extent() {
    assert!(matches!(
        run(&[[1.0, 2.0]; 50]),
        Err(Error::Degenerate { points: 50 })
    ));
}

#[test]
fn non_finite_coordinates_are_named() {
    let mut pts: Vec<Point<2>> = (0..100).map(|i| [i as f64, 0.0]).collect();
    pts[17][1] = f64::INFINITY;
    assert!(matches!(
        run(&pts),
        Err(Error::NonFinite {
            index: 17,
            axis: 1,
            ..
        })
    ));
}

#[test]
fn collinear_points_give_a_straight_curve() {
    let pts: Vec<Point<2>> = (0..500)
        .map(|i| [i as f64 * 0.01, 2.0 * i as f64 * 0.01])
        .collect();
    let rec = run(&pts).unwrap();
    assert!(!rec.curve.closed);
    for p in &rec.curve.samples {
        // distance from the line y = 2x
        assert!((p[1] - 2.0 * p[0]).abs() / 5f64.sqrt() < 1e-9, "{p:?}");
    }
    let (a, b) = (rec.curve.samples[0], *rec.curve.samples.last().unwrap());
    let span = ((a[0] - b[0]).powi(2) + (a[1] - b[1]).powi(2)).sqrt();
    assert!((span - 4.99 * 5f64.sqrt()).abs() < 0.05, "{span}");
}

#[test]
fn uniform_noise_is_not_curve_like() {
    let mut rng = Rng::new(1);
    let pts: Vec<Point<2>> = (0..2000)
        .map(|_| [rng.range(0.0, 10.0), rng.range(0.0, 10.0)])
        .collect();
    match run(&pts) {
        Err(Error::NotCurveLike(why @ NotCurveLike::NotElongated { share, .. })) => {
            assert!(share > 0.5, "{why}");
            assert!(why.to_string().contains("elongated"), "{why}");
        }
        other => panic!(
            "expected a refusal, got {:?}",
            other.map(|r| r.curve.params.control_points)
        ),
    }
}

#[test]
fn two_separate_clusters_are_named_with_their_sizes() {
    let mut rng = Rng::new(2);
    let mut pts = Vec::new();
    for dx in [0.0, 20.0] {
        for _ in 0..1000 {
            let t = rng.range(0.0, 3.0);
            pts.push([t + dx, t.sin() + rng.range(-0.1, 0.1)]);
        }
    }
    match run(&pts) {
        Err(Error::NotCurveLike(why @ NotCurveLike::FallsApart { .. })) => {
            let NotCurveLike::FallsApart { sizes, .. } = &why else {
                unreachable!()
            };
            assert_eq!(sizes, &[1000, 1000]);
            let reason = why.to_string();
            assert!(
                reason.contains("2 separate parts") && reason.contains("1000, 1000"),
                "{reason}"
            )
        }
        other => panic!(
            "expected a refusal, got {:?}",
            other.map(|r| r.curve.params.control_points)
        ),
    }
}
