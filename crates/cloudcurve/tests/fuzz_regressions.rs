//! Every input the cargo-fuzz targets (`fuzz/`, RELIABILITY.md) found to break the contract,
//! minimised and inlined, with the behaviour the fix gives. Each test is bounded in time, so
//! a hang comes back as a failure rather than a stuck CI run.

use std::sync::mpsc;
use std::time::Duration;

use cloudcurve::generate::{pipe_surface, Shape3};
use cloudcurve::mls::{Neighbourhood, ThinParams, Weight, MAX_RADIUS_STEPS};
use cloudcurve::pipe::{reconstruct_pipe, PipeParams};
use cloudcurve::reconstruct::{reconstruct, ReconstructParams};
use cloudcurve::Error;

/// The parameters of the reconstruct fuzz targets: `thin`, and 50 samples.
fn fuzz_params(thin: ThinParams) -> ReconstructParams {
    ReconstructParams::default()
        .with_thin(thin)
        .with_samples(50)
}

/// Runs `f` on a thread and fails if it takes longer than `seconds`.
fn within<T: Send + 'static>(seconds: u64, f: impl FnOnce() -> T + Send + 'static) -> T {
    let (tx, rx) = mpsc::channel();
    std::thread::spawn(move || {
        let _ = tx.send(f());
    });
    match rx.recv_timeout(Duration::from_secs(seconds)) {
        Ok(v) => v,
        Err(mpsc::RecvTimeoutError::Timeout) => panic!("still running after {seconds} s"),
        Err(mpsc::RecvTimeoutError::Disconnected) => panic!("the call panicked"),
    }
}

/// `reconstruct_2d` crash: three points (a nanometre-scale cloud) thinned with a fixed `H`
/// leave two fit points, so the fit lowers the degree to 1; the result reported the
/// requested degree 2 with 2 control points (JSON `parameters.degree`, the CLI's
/// "quadratic B-spline"), which no degree-2 B-spline can have.
#[test]
fn three_points_report_the_degree_of_the_fitted_segment() {
    let points: [[f64; 2]; 3] = [
        [2.177792476100707e-9, 1.585746631751141e-9],
        [1.043488212405585e-9, 1.0217441062027924e-9],
        [1.0027466239414055e-9, 1.0012497979981846e-9],
    ];
    let params = fuzz_params(
        ThinParams::default()
            .with_adaptive(false)
            .with_min_neighbours(29)
            .with_max_neighbours(7453)
            .with_work_points(335),
    );
    let rec = within(60, move || reconstruct(&points, &params)).unwrap();
    assert_eq!(rec.bspline().degree(), 1);
    assert_eq!(rec.curve.params.degree, rec.bspline().degree());
    assert!(rec.curve.params.control_points > rec.curve.params.degree);
}

/// `reconstruct_2d` timeout: a given `H₀` of 10⁻¹⁷⁸ with the automatic `ε_h = H₀/4` made
/// Algorithm 2 grow `H` towards `h_max` (10⁻¹⁶ here) in about 10¹⁶² steps. The automatic
/// increment is now at least `(h_max − H₀) / MAX_RADIUS_STEPS`.
#[test]
fn tiny_h0_with_automatic_eps_h_ends() {
    let points: [[f64; 2]; 3] = [
        [9.968503753166558e-16, -3.3413568224051842e-18],
        [8.614173228346457e-16, 2.0157480314960582e-16],
        [1.0440944881889765e-15, 9.448818897637307e-18],
    ];
    let params = fuzz_params(
        ThinParams::default()
            .with_h0(Some(2.0818824673712792e-178))
            .with_weight(Weight::Gaussian)
            .with_max_passes(4)
            .with_min_neighbours(255),
    );
    let (r, params) = within(60, move || (reconstruct(&points, &params), params));
    match r {
        Ok(rec) => {
            let t = rec.cloud.params.thin;
            assert!(t.eps_h >= (t.h_max - t.h0) / MAX_RADIUS_STEPS as f64);
            assert!(rec.curve.samples.iter().flatten().all(|c| c.is_finite()));
        }
        Err(e) => assert!(!e.to_string().is_empty(), "{params:?}"),
    }
}

/// `reconstruct_2d` timeout: a given `ε_h` of 10⁻³⁰⁸ (subnormal) took forever; such an
/// increment is now refused, naming the parameter and the least allowed value.
#[test]
fn eps_h_too_small_for_the_radius_range_is_refused() {
    let points: [[f64; 2]; 4] = [
        [1.0000026118218973e-8, 1.0000000123513972e-8],
        [1.0000026118218973e-8, 1.0000000123513972e-8],
        [1.0000019203334878e-8, 9.999999987648602e-9],
        [1.0000400355138717e-8, 1.0000099987648603e-8],
    ];
    let params = fuzz_params(
        ThinParams::default()
            .with_h0(Some(1.432376959406487e-13))
            .with_eps_h(Some(1.1739220246463235e-308))
            .with_neighbourhood(Neighbourhood::Ball)
            .with_max_passes(4),
    );
    let e = within(60, move || reconstruct(&points, &params)).unwrap_err();
    let Error::InvalidParameter { name, .. } = &e else {
        panic!("{e:?}");
    };
    assert_eq!(*name, "eps-h");
    let message = e.to_string();
    assert!(
        message.contains("must be at least (h-max − h0) / 10000"),
        "{message}"
    );
}

/// `reconstruct_2d` crash: a 4-point cloud (two of them equal) thinned with a fixed `H`:
/// the ordering projected its middle fit point onto a quadratic through only three distinct
/// points, which carried it a whole cloud diagonal beyond the cloud, and the curve followed
/// (a sample outside the cloud's box grown by its diagonal). A projection must now stay
/// near the points it was fitted to.
#[test]
fn fit_points_stay_near_a_three_point_cloud() {
    let points: [[f64; 2]; 4] = [
        [9.01322416150096e-17, -9.135426192798966e-16],
        [9.01322416150096e-17, -9.135426192798966e-16],
        [2.968701472015576e-16, 1.2537756499616347e-16],
        [-4.617501503178321e-16, 6.847260284615843e-17],
    ];
    let params = fuzz_params(
        ThinParams::default()
            .with_adaptive(false)
            .with_neighbourhood(Neighbourhood::Ball)
            .with_weight(Weight::Gaussian)
            .with_max_passes(4)
            .with_min_neighbours(61)
            .with_max_neighbours(65535)
            .with_work_points(335),
    );
    let rec = within(60, move || reconstruct(&points, &params)).unwrap();
    // The cloud's box, grown by its diagonal on every side (the fuzz targets' bound).
    let (x0, x1): (f64, f64) = (-4.617501503178321e-16, 2.968701472015576e-16);
    let (y0, y1) = (-9.135426192798966e-16, 1.2537756499616347e-16);
    let d = ((x1 - x0) * (x1 - x0) + (y1 - y0) * (y1 - y0)).sqrt();
    for p in rec
        .curve
        .ordering
        .fit_points
        .iter()
        .chain(&rec.curve.samples)
    {
        assert!(p[0] >= x0 - d && p[0] <= x1 + d, "{p:?}");
        assert!(p[1] >= y0 - d && p[1] <= y1 + d, "{p:?}");
    }
}

/// Sparse generated pipes were accepted with a spine that swung far out between its
/// centroids while every surface criterion passed. The `pipe` fuzz target found a 180-point
/// 3D spiral (radius 0.5; spine length 475 instead of about 42, samples out to 139 where the
/// surface stays within 6.5), the widened `fuzz_lite` 300–400-point ones (radius 0.3; out to
/// 10⁶, length 3·10⁶). The refit of the spine took nearly as many control points as bin
/// centroids (23 for 24, 40 for 41), where the least-squares knots leave a centroid alone in
/// a span; it now stops at half the centroids, as the curve pipeline does.
#[test]
fn sparse_pipes_keep_their_spine_near_the_surface() {
    // (shape, points, radius, perturbation, random normal signs, generator seed, rounds,
    // reconstruction seed)
    let cases = [
        (
            Shape3::Spiral3,
            180,
            0.5,
            29.0 / 255.0 * 0.24,
            true,
            6172933889785989744,
            2,
            43599,
        ),
        (Shape3::Spiral3, 312, 0.3, 0.02, true, 66, 2, 66),
        (Shape3::Spiral3, 385, 0.3, 0.02, false, 72, 2, 72),
        (Shape3::Helix, 269, 0.3, 0.02, true, 82, 2, 82),
        (Shape3::Spiral3, 331, 0.3, 0.02, false, 126, 2, 126),
        (Shape3::Spiral3, 399, 0.3, 0.02, true, 142, 2, 142),
    ];
    for (shape, n, r, p, random_signs, generator_seed, rounds, seed) in cases {
        let s = pipe_surface(shape, n, r, p, random_signs, generator_seed).unwrap();
        let params = PipeParams::default().with_rounds(rounds).with_seed(seed);
        let pipe = within(60, move || {
            reconstruct_pipe(&s.points, s.normals.as_deref(), &params).map(|p| (p, s))
        });
        let Ok((pipe, s)) = pipe else {
            continue; // A refusal is fine; a wild spine is not.
        };
        let (mut lo, mut hi) = ([f64::INFINITY; 3], [f64::NEG_INFINITY; 3]);
        for p in &s.points {
            for k in 0..3 {
                lo[k] = lo[k].min(p[k]);
                hi[k] = hi[k].max(p[k]);
            }
        }
        for q in &pipe.spine.curve.samples {
            assert!(
                (0..3).all(|k| q[k] >= lo[k] - r && q[k] <= hi[k] + r),
                "{shape:?} n={n} seed={seed}: spine sample {q:?} outside {lo:?} – {hi:?}"
            );
        }
        let true_length = match shape {
            Shape3::Helix => 50.0,
            _ => 45.0,
        };
        assert!(
            pipe.spine_length() < true_length,
            "{shape:?} n={n} seed={seed}: spine length {}",
            pipe.spine_length()
        );
    }
}
