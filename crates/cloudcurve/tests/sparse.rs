//! Sparse, very noisy clouds (`generate::sketch`) and the second attempt for very thick
//! curves (`ThinParams::thick_retry`): a cloud a person sees as one curve is not refused, and
//! noise and filled regions still are. QUALITY.md § "Sparse, noisy sketches" has the full
//! table (`examples/sparse_table.rs`).

use cloudcurve::error::NotCurveLike;
use cloudcurve::generate::outline::OutlineNoise;
use cloudcurve::generate::sketch::{sketch2, sketch_length, Sketch, SketchParams};
use cloudcurve::metrics::compare_polylines;
use cloudcurve::mls::ThinParams;
use cloudcurve::reconstruct::{reconstruct, ReconstructParams};
use cloudcurve::rng::Rng;
use cloudcurve::{Error, Point};

/// Every sketch at 150 and 600 points, 2 % and 10 % thickness (full width, as a share of the
/// length), a uniform band and Gaussian noise.
#[test]
fn sparse_sketches_are_not_refused_and_follow_their_truth() {
    let (mut rows, mut within, mut covered, mut topology, mut corners) = (0, 0, 0, 0, 0);
    let mut hausdorff = Vec::new();
    let mut worst = Vec::new();
    for sketch in Sketch::ALL {
        let length = sketch_length(sketch);
        for n in [150, 600] {
            for share in [0.02, 0.10] {
                let r = 0.5 * share * length;
                for noise in [
                    OutlineNoise::Band { half_width: r },
                    OutlineNoise::Gaussian { sigma: r / 2.0 },
                ] {
                    let p = SketchParams::default()
                        .with_points(n)
                        .with_seed(7)
                        .with_noise(noise);
                    // The fish's tail lobes are 1.95 wide: its 10 % band would merge them.
                    let Ok(s) = sketch2(sketch, &p) else {
                        assert!(sketch == Sketch::Fish && share > 0.05, "{sketch} {share}");
                        continue;
                    };
                    rows += 1;
                    let rec = reconstruct(&s.synthetic.points, &ReconstructParams::default())
                        .unwrap_or_else(|e| panic!("{sketch} n={n} {share} {noise:?}: {e}"));
                    let c = compare_polylines(
                        &rec.curve.samples,
                        rec.curve.closed,
                        &s.synthetic.centre,
                        s.synthetic.closed,
                        r,
                    );
                    let h = c.hausdorff / r;
                    hausdorff.push(h);
                    within += usize::from(h <= 1.5);
                    covered += usize::from(c.coverage >= 0.95);
                    topology += usize::from(rec.curve.closed == s.synthetic.closed);
                    // Every sketch is smooth.
                    corners += rec.curve.corners.len();
                    if h > 1.5 || rec.curve.closed != s.synthetic.closed {
                        worst.push(format!("{sketch} n={n} {share} {noise:?}: {h:.2} r"));
                    }
                }
            }
        }
    }
    hausdorff.sort_by(f64::total_cmp);
    let median = hausdorff[hausdorff.len() / 2];
    let share = |k: usize| k as f64 / rows as f64;
    assert_eq!(rows, 52);
    assert!(share(within) >= 0.9, "{within}/{rows}: {worst:?}");
    assert!(share(covered) >= 0.9, "{covered}/{rows}");
    assert!(share(topology) >= 0.9, "{topology}/{rows}: {worst:?}");
    assert!(median <= 0.8, "median {median}");
    assert!(corners <= 3, "{corners} corners invented");
}

/// A ring whose thickness is 10 % of its length: refused at ρ₀ = 0.7 (most neighbourhoods
/// never look elongated), reconstructed by the second attempt at ρ₀ = 0.5, which the
/// parameters record; a given ρ₀ is used as given.
#[test]
fn a_very_thick_ring_takes_the_second_attempt_and_a_given_rho0_is_kept() {
    let length = sketch_length(Sketch::Circle);
    let s = sketch2(
        Sketch::Circle,
        &SketchParams::default()
            .with_points(600)
            .with_seed(7)
            .with_noise(OutlineNoise::Band {
                half_width: 0.05 * length,
            }),
    )
    .unwrap();
    let rec = reconstruct(&s.synthetic.points, &ReconstructParams::default()).unwrap();
    let t = &rec.cloud.thinning.params;
    assert!(t.thick_retry && t.rho0 == 0.5, "{t:?}");
    assert!(rec.curve.closed && rec.curve.corners.is_empty());
    let c = compare_polylines(&rec.curve.samples, true, &s.synthetic.centre, true, 1.0);
    assert!(c.hausdorff < 0.05 * length, "{}", c.hausdorff); // within one half-width
    let mut given = ReconstructParams::default();
    given.thin = ThinParams::default().with_thick_retry(false);
    match reconstruct(&s.synthetic.points, &given) {
        Err(Error::NotCurveLike(NotCurveLike::NotElongated { rho0, .. })) => {
            assert_eq!(rho0, 0.7)
        }
        other => panic!(
            "expected a refusal, got {:?}",
            other.map(|r| r.curve.closed)
        ),
    }
    // A dense ring of ordinary thickness never needs it.
    let thin = sketch2(
        Sketch::Circle,
        &SketchParams::default()
            .with_points(2000)
            .with_noise(OutlineNoise::Band { half_width: 0.1 }),
    )
    .unwrap();
    let rec = reconstruct(&thin.synthetic.points, &ReconstructParams::default()).unwrap();
    assert!(!rec.cloud.thinning.params.thick_retry);
}

/// Uniform noise, filled discs, squares and 2:1 rectangles, round and elongated Gaussian
/// blobs, from 150 to 2,000 points over four seeds: all refused, by the first attempt or by
/// the guards of the second (ball neighbourhoods, the band's width against the curve's
/// length). A filled 3:1 rectangle is the edge: at 150 points a wandering curve through it
/// can be long enough to pass, and one of its sixteen clouds here may.
#[test]
fn noise_and_filled_regions_stay_refused() {
    let (mut thick_bars, mut too_thick) = (0, 0);
    for n in [150, 300, 600, 2000] {
        for seed in 0..4 {
            let mut rng = Rng::new(seed);
            let mut inside = |f: &dyn Fn(&Point<2>) -> bool, lo: [f64; 2], hi: [f64; 2]| {
                let mut v = Vec::with_capacity(n);
                while v.len() < n {
                    let p = [rng.range(lo[0], hi[0]), rng.range(lo[1], hi[1])];
                    if f(&p) {
                        v.push(p);
                    }
                }
                v
            };
            let all = |_: &Point<2>| true;
            let cases: Vec<(&str, Vec<Point<2>>)> = vec![
                ("square", inside(&all, [0.0, 0.0], [10.0, 10.0])),
                (
                    "disc",
                    inside(&|p| p[0] * p[0] + p[1] * p[1] <= 1.0, [-1.0; 2], [1.0; 2]),
                ),
                ("rectangle 2:1", inside(&all, [0.0, 0.0], [2.0, 1.0])),
                ("rectangle 3:1", inside(&all, [0.0, 0.0], [3.0, 1.0])),
            ];
            let mut g = Rng::new(100 + seed);
            let blob: Vec<Point<2>> = (0..n).map(|_| [g.normal(), g.normal()]).collect();
            let long: Vec<Point<2>> = (0..n).map(|_| [2.0 * g.normal(), g.normal()]).collect();
            for (name, pts) in cases
                .into_iter()
                .chain([("gaussian blob", blob), ("gaussian blob 2:1", long)])
            {
                match reconstruct(&pts, &ReconstructParams::default()) {
                    Err(Error::NotCurveLike(NotCurveLike::NotElongated { .. })) => {}
                    Err(Error::NotCurveLike(why @ NotCurveLike::TooThick { .. })) => {
                        let NotCurveLike::TooThick {
                            width,
                            length,
                            rho0,
                        } = why
                        else {
                            unreachable!()
                        };
                        assert!(width > 0.2 * length && rho0 == 0.5, "{why}");
                        assert_eq!(why.options(), &["rho0"]);
                        assert!(why.to_string().contains("--rho0"), "{why}");
                        too_thick += 1;
                    }
                    Ok(_) if name == "rectangle 3:1" => thick_bars += 1,
                    other => panic!(
                        "{name} n={n} seed={seed}: expected a refusal, got {:?}",
                        other.map(|r| r.curve.params.control_points)
                    ),
                }
            }
        }
    }
    assert!(
        thick_bars <= 1,
        "{thick_bars} filled 3:1 rectangles came back as curves"
    );
    // The width test of the second attempt is what refuses some of them.
    assert!(too_thick > 0);
}
