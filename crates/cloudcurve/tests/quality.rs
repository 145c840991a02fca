//! Quality of reconstructed curves against the known centre curves of generated clouds
//! (docs/METHOD.md §5). The figures per family are printed with `--nocapture` and kept in QUALITY.md
//! (`cargo run --release -p cloudcurve --example quality_table` prints the same table).
//!
//! The truth of an open curve is clipped to the stretch the cloud samples
//! ([`supported_span`]): a seeded cloud can leave the tip of a thin end without points.

use cloudcurve::generate::{curve2, tube3, GenerateParams, Shape2, Shape3, Synthetic, Thickness};
use cloudcurve::metrics::{compare_polylines, self_intersections_2d, supported_span};
use cloudcurve::reconstruct::{reconstruct, ReconstructParams};
use cloudcurve::Point;

/// Reconstructs one generated cloud and checks the acceptance bounds: Hausdorff ≤ 1.0 r,
/// mean ≤ 0.3 r, coverage ≥ 98 %, open/closed right, and (2D) no self-intersection.
fn check<const D: usize>(
    syn: &Synthetic<D>,
    crossings: impl Fn(&[Point<D>], bool) -> usize,
) -> Result<String, String> {
    let rec = reconstruct(&syn.points, &ReconstructParams::default())
        .map_err(|e| format!("{}: {e}", syn.name))?;
    let r = syn.mean_half_thickness;
    let truth = supported_span(&syn.centre, syn.closed, &syn.points);
    let cmp = compare_polylines(&rec.curve.samples, rec.curve.closed, truth, syn.closed, r);
    let x = crossings(&rec.curve.samples, rec.curve.closed);
    let line = format!(
        "{:<8} n={:<6} closed={:<5} hausdorff/r={:.3} mean/r={:.3} coverage={:.4} crossings={x}",
        syn.name,
        syn.points.len(),
        rec.curve.closed,
        cmp.hausdorff / r,
        cmp.mean_distance / r,
        cmp.coverage,
    );
    println!("{line}");
    let ok = rec.curve.closed == syn.closed
        && cmp.hausdorff <= 1.0 * r
        && cmp.mean_distance <= 0.3 * r
        && cmp.coverage >= 0.98
        && x == 0;
    if ok {
        Ok(line)
    } else {
        Err(line)
    }
}

fn params(n: usize, thickness: Thickness) -> GenerateParams {
    GenerateParams::default()
        .with_points(n)
        .with_seed(7)
        .with_thickness(thickness)
}

/// A map of the plane into space.
type Embedding = Box<dyn Fn(&Point<2>) -> Point<3>>;

const PROFILES: [Thickness; 2] = [Thickness::Constant, Thickness::Varying { ratio: 3.0 }];

fn run_2d(n: usize) {
    let mut failures = Vec::new();
    for shape in Shape2::ALL {
        for t in PROFILES {
            let syn = curve2(shape, &params(n, t)).unwrap();
            if let Err(e) = check(&syn, self_intersections_2d) {
                failures.push(format!("{e} ({t:?})"));
            }
        }
    }
    assert!(failures.is_empty(), "failed:\n{}", failures.join("\n"));
}

fn run_3d(n: usize) {
    let mut failures = Vec::new();
    for shape in Shape3::ALL {
        for t in PROFILES {
            let syn = tube3(shape, &params(n, t)).unwrap();
            if let Err(e) = check(&syn, |_, _| 0) {
                failures.push(format!("{e} ({t:?})"));
            }
        }
    }
    assert!(failures.is_empty(), "failed:\n{}", failures.join("\n"));
}

#[test]
fn generated_2d_clouds_of_1000_points_are_reconstructed_within_bounds() {
    run_2d(1000);
}

#[test]
fn generated_2d_clouds_of_10000_points_are_reconstructed_within_bounds() {
    run_2d(10_000);
}

#[test]
fn generated_3d_tubes_of_1000_points_are_reconstructed_within_bounds() {
    run_3d(1000);
}

#[test]
fn generated_3d_tubes_of_10000_points_are_reconstructed_within_bounds() {
    run_3d(10_000);
}

#[test]
fn a_2d_cloud_embedded_in_a_plane_of_space_gives_the_2d_curve() {
    for shape in [Shape2::Spiral, Shape2::Ellipse] {
        let syn = curve2(shape, &params(2000, Thickness::Varying { ratio: 3.0 })).unwrap();
        let flat = reconstruct(&syn.points, &ReconstructParams::default()).unwrap();
        let r = syn.mean_half_thickness;
        // z = 0, and a plane tilted about two axes and lifted.
        let (a, b) = (0.6f64, 0.35f64);
        let embeddings: [Embedding; 2] = [
            Box::new(|p| [p[0], p[1], 0.0]),
            Box::new(move |p| {
                let (x, y) = (p[0], p[1] * a.cos());
                let z = p[1] * a.sin();
                [
                    x * b.cos() - z * b.sin(),
                    y,
                    x * b.sin() + z * b.cos() + 5.0,
                ]
            }),
        ];
        for (k, embed) in embeddings.iter().enumerate() {
            let pts: Vec<Point<3>> = syn.points.iter().map(embed).collect();
            let rec = reconstruct(&pts, &ReconstructParams::default()).unwrap();
            assert_eq!(
                rec.curve.closed, flat.curve.closed,
                "{shape:?} embedding {k}"
            );
            let flat3: Vec<Point<3>> = flat.curve.samples.iter().map(embed).collect();
            let d = compare_polylines(
                &rec.curve.samples,
                rec.curve.closed,
                &flat3,
                flat.curve.closed,
                r,
            );
            assert!(
                d.hausdorff < 0.25 * r,
                "{shape:?} embedding {k}: {}",
                d.hausdorff / r
            );
        }
    }
}

/// With 2% of the points added again as outliers uniform over the bounding box (issue bound:
/// Hausdorff ≤ 1.5 r, coverage ≥ 98 %), every family and profile at `n` points, and at least
/// `min_rejected` of the outliers set aside. (A sparse cloud links more of them to the band:
/// at 1,000 points the band's own spacing reaches a good part of a half-thickness.)
fn run_with_outliers(n: usize, profiles: &[Thickness], min_rejected: f64) {
    fn one<const D: usize>(mut syn: Synthetic<D>, min_rejected: f64, failures: &mut Vec<String>) {
        let r = syn.mean_half_thickness;
        let truth = supported_span(&syn.centre, syn.closed, &syn.points).to_vec();
        let added = syn.add_outliers(0.02, 11).unwrap();
        let rec = match reconstruct(&syn.points, &ReconstructParams::default()) {
            Ok(rec) => rec,
            Err(e) => return failures.push(format!("{}: {e}", syn.name)),
        };
        let cmp = compare_polylines(&rec.curve.samples, rec.curve.closed, &truth, syn.closed, r);
        let rejected = rec.cloud.outliers.rejected.len();
        let line = format!(
            "{:<8} n={:<6} +{added} outliers, {rejected} rejected: closed={} hausdorff/r={:.3} coverage={:.4}",
            syn.name,
            syn.points.len(),
            rec.curve.closed,
            cmp.hausdorff / r,
            cmp.coverage
        );
        println!("{line}");
        if rec.curve.closed != syn.closed
            || cmp.hausdorff > 1.5 * r
            || cmp.coverage < 0.98
            || (rejected as f64) < min_rejected * added as f64
        {
            failures.push(line);
        }
    }
    let mut failures = Vec::new();
    for &t in profiles {
        for shape in Shape2::ALL {
            one(
                curve2(shape, &params(n, t)).unwrap(),
                min_rejected,
                &mut failures,
            );
        }
        for shape in Shape3::ALL {
            one(
                tube3(shape, &params(n, t)).unwrap(),
                min_rejected,
                &mut failures,
            );
        }
    }
    assert!(failures.is_empty(), "failed:\n{}", failures.join("\n"));
}

#[test]
fn clouds_of_10000_points_with_2_percent_outliers_stay_within_bounds() {
    run_with_outliers(10_000, &PROFILES, 0.5);
}

#[test]
fn constant_thickness_clouds_of_1000_points_with_2_percent_outliers_stay_within_bounds() {
    run_with_outliers(1000, &[Thickness::Constant], 0.0);
}

#[test]
fn without_the_outlier_step_2_percent_outliers_pull_the_curve_away() {
    // The step earns its place: on most of these clouds the curve without it strays beyond
    // the bound (on seed 1 it happens not to), and with it every one stays within.
    let mut strayed = 0;
    for seed in 1..=5 {
        let p = GenerateParams::default()
            .with_points(10_000)
            .with_seed(seed);
        let mut syn = curve2(Shape2::Spiral, &p).unwrap();
        let r = syn.mean_half_thickness;
        let truth = supported_span(&syn.centre, syn.closed, &syn.points).to_vec();
        syn.add_outliers(0.02, seed).unwrap();
        let mut off = ReconstructParams::default();
        off.outliers.enabled = false;
        let without = match reconstruct(&syn.points, &off) {
            Ok(rec) => {
                compare_polylines(&rec.curve.samples, rec.curve.closed, &truth, false, r).hausdorff
                    / r
            }
            Err(_) => f64::INFINITY,
        };
        let rec = reconstruct(&syn.points, &ReconstructParams::default()).unwrap();
        let with =
            compare_polylines(&rec.curve.samples, rec.curve.closed, &truth, false, r).hausdorff / r;
        println!("spiral n=10000 seed {seed} +2% outliers: hausdorff/r without {without:.3}, with {with:.3}");
        assert!(with <= 1.5, "seed {seed}: {with}");
        if without > 1.5 {
            strayed += 1;
        }
    }
    assert!(
        strayed >= 3,
        "only {strayed} of 5 strayed without the outlier step"
    );
}

/// Every point counts (docs/METHOD.md §2.8c): at 10⁵ points the refinement with every kept
/// point brings the mean distance of the generated sine and spiral, constant and 3× varying
/// thickness, to at most 0.03 r (the subset alone: 0.037–0.052 r), and never makes it worse
/// than the subset's curve.
#[test]
fn a_hundred_thousand_points_give_a_curve_within_three_hundredths_of_r() {
    for thickness in [Thickness::Constant, Thickness::Varying { ratio: 3.0 }] {
        for shape in [Shape2::Sine, Shape2::Spiral] {
            let syn = curve2(shape, &params(100_000, thickness)).unwrap();
            let r = syn.mean_half_thickness;
            let truth = supported_span(&syn.centre, syn.closed, &syn.points);
            let mean = |refine: bool| {
                let p = ReconstructParams::default().with_refine(refine);
                let rec = reconstruct(&syn.points, &p).unwrap();
                let c =
                    compare_polylines(&rec.curve.samples, rec.curve.closed, truth, syn.closed, r);
                (c.mean_distance / r, c.hausdorff / r)
            };
            let (every, every_h) = mean(true);
            let (subset, _) = mean(false);
            eprintln!(
                "{} {thickness:?}: mean {every:.3} r (subset only {subset:.3} r), Hausdorff {every_h:.3} r",
                syn.name
            );
            assert!(
                every <= 0.03,
                "{} {thickness:?}: mean {every:.3} r",
                syn.name
            );
            assert!(every < subset, "{} {thickness:?}", syn.name);
            assert!(
                every_h < 0.6,
                "{} {thickness:?}: Hausdorff {every_h:.3} r",
                syn.name
            );
        }
    }
}
