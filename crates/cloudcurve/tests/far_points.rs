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
