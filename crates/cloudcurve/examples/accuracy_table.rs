//! Accuracy against the number of points: the generated sine and spiral (2D) and helix (3D),
//! constant and 3× varying thickness, reconstructed with and without the refinement with
//! every point (docs/METHOD.md §2.8c). Prints mean and Hausdorff distance to the true centre
//! curve in half-thicknesses, and the wall time (BENCHMARKS.md, QUALITY.md).
//!
//! ```sh
//! cargo run --release -p cloudcurve --example accuracy_table                  # 10⁴ and 10⁵
//! cargo run --release -p cloudcurve --example accuracy_table -- 1000000       # other sizes
//! SEED=3 cargo run --release -p cloudcurve --example accuracy_table            # another seed
//! EVERY_POINT_ONLY=1 cargo run --release -p cloudcurve --example accuracy_table # skip "subset only"
//! ```

use cloudcurve::generate::{curve2, tube3, GenerateParams, Shape2, Shape3, Synthetic, Thickness};
use cloudcurve::metrics::compare_polylines;
use cloudcurve::reconstruct::{reconstruct, ReconstructParams};
use std::time::Instant;

mod common;

/// `(mean / r, Hausdorff / r, seconds)` of one reconstruction, or the refusal.
fn run<const D: usize>(syn: &Synthetic<D>, refine: bool) -> String {
    let r = syn.mean_half_thickness;
    let params = ReconstructParams::default().with_refine(refine);
    let t = Instant::now();
    match reconstruct(&syn.points, &params) {
        Ok(rec) => {
            let secs = t.elapsed().as_secs_f64();
            let c = compare_polylines(
                &rec.curve.samples,
                rec.curve.closed,
                &syn.centre,
                syn.closed,
                r,
            );
            format!(
                "{:.3} | {:.3} | {secs:.2}",
                c.mean_distance / r,
                c.hausdorff / r
            )
        }
        Err(e) => format!("refused: {e} | | "),
    }
}

fn row<const D: usize>(syn: &Synthetic<D>, n: usize, thick: &str) {
    let subset_only = if std::env::var_os("EVERY_POINT_ONLY").is_some() {
        "– | – | –".to_string()
    } else {
        run(syn, false)
    };
    println!(
        "| {} | {n} | {thick} | {subset_only} | {} |",
        syn.name,
        run(syn, true)
    );
}

fn main() {
    let sizes = common::sizes_from_args(&[10_000, 100_000]);
    let seed = common::seed_from_env(7);
    println!("| shape | n | thickness | subset only: mean / r | Hausdorff / r | seconds | every point: mean / r | Hausdorff / r | seconds |");
    println!("|---|---|---|---|---|---|---|---|---|");
    for &n in &sizes {
        for (thick, th) in [
            ("constant", Thickness::Constant),
            ("varying 3×", Thickness::Varying { ratio: 3.0 }),
        ] {
            let p = GenerateParams::default()
                .with_points(n)
                .with_seed(seed)
                .with_thickness(th);
            for shape in [Shape2::Sine, Shape2::Spiral] {
                row(&curve2(shape, &p).unwrap(), n, thick);
            }
            row(&tube3(Shape3::Helix, &p).unwrap(), n, thick);
        }
    }
}
