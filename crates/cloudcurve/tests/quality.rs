//! Quality of reconstructed curves against the known centre curves of generated clouds
//! (DESIGN §4). The figures per shape are printed with `--nocapture` and kept in QUALITY.md.

use cloudcurve::generate::{curve2, GenerateParams, Shape2, Thickness};
use cloudcurve::metrics::{compare_polylines, self_intersections_2d};
use cloudcurve::reconstruct::{reconstruct, ReconstructParams};

/// Runs one case and checks the acceptance bounds of the 2D issue.
fn check_case(shape: Shape2, n: usize, thickness: Thickness, seed: u64) -> String {
    let syn = curve2(
        shape,
        &GenerateParams {
            points: n,
            seed,
            thickness,
            ..GenerateParams::default()
        },
    )
    .unwrap();
    let rec = reconstruct(&syn.points, &ReconstructParams::default()).unwrap();
    let r = syn.mean_half_thickness;
    let cmp = compare_polylines(&rec.samples, rec.closed, &syn.centre, syn.closed, r);
    let crossings = self_intersections_2d(&rec.samples, rec.closed);
    let line = format!(
        "{:<8} n={:<6} {:<9} closed={:<5} hausdorff/r={:.3} mean/r={:.3} coverage={:.4} ctrl={} ordered={} passes={} crossings={}",
        syn.name,
        n,
        match thickness {
            Thickness::Constant => "constant",
            _ => "varying",
        },
        rec.closed,
        cmp.hausdorff / r,
        cmp.mean_distance / r,
        cmp.coverage,
        rec.params.control_points,
        rec.ordering.points.len(),
        rec.thinning.passes.len(),
        crossings,
    );
    println!("{line}");
    assert_eq!(rec.closed, syn.closed, "{line}");
    assert!(cmp.hausdorff <= 1.0 * r, "{line}");
    assert!(cmp.mean_distance <= 0.3 * r, "{line}");
    assert!(cmp.coverage >= 0.98, "{line}");
    assert_eq!(crossings, 0, "{line}");
    line
}

fn run_all(n: usize) {
    let mut failures = Vec::new();
    for shape in Shape2::ALL {
        for thickness in [Thickness::Constant, Thickness::Varying { ratio: 3.0 }] {
            let r = std::panic::catch_unwind(|| check_case(shape, n, thickness, 7));
            if let Err(e) = r {
                failures.push(
                    e.downcast_ref::<String>()
                        .cloned()
                        .unwrap_or_else(|| format!("{shape:?} panicked")),
                );
            }
        }
    }
    assert!(
        failures.is_empty(),
        "failed cases:\n{}",
        failures.join("\n")
    );
}

#[test]
fn generated_2d_clouds_of_1000_points_are_reconstructed_within_bounds() {
    run_all(1000);
}

#[test]
fn generated_2d_clouds_of_10000_points_are_reconstructed_within_bounds() {
    run_all(10_000);
}
