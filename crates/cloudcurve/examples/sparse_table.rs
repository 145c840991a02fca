//! Prints how `reconstruct` does on sparse, noisy sketches (`cloudcurve::generate::sketch`):
//! the Hausdorff distance to the truth in noise half-widths r, the coverage of the truth
//! within r, whether the curve came back open or closed as the truth is, and the corners it
//! reports (every sketch is smooth: each one is invented).
//!
//! ```sh
//! cargo run --release -p cloudcurve --example sparse_table                 # 150, 300, 600 points
//! cargo run --release -p cloudcurve --example sparse_table -- 1000         # other sizes
//! SEED=3 cargo run --release -p cloudcurve --example sparse_table          # another seed
//! SUMMARY=1 cargo run --release -p cloudcurve --example sparse_table       # the summary only
//! NO_RETRY=1 cargo run --release -p cloudcurve --example sparse_table      # without the second attempt
//! ```
//!
//! A thickness of k % is a full width of k % of the curve's length: a uniform band of
//! half-width r = k/2 % of the length, or Gaussian noise with 2σ = r.

use cloudcurve::generate::outline::OutlineNoise;
use cloudcurve::generate::sketch::{sketch2, sketch_length, Sketch, SketchParams};
use cloudcurve::metrics::compare_polylines;
use cloudcurve::reconstruct::{reconstruct, ReconstructParams};

mod common;
fn main() {
    let sizes = common::sizes_from_args(&[150, 300, 600]);
    let seed = common::seed_from_env(7);
    let summary_only = std::env::var("SUMMARY").is_ok();
    let mut params = ReconstructParams::default();
    params.thin.thick_retry = std::env::var("NO_RETRY").is_err();
    if !summary_only {
        println!(
            "| sketch | n | thickness | noise | closed true/got | Hausdorff / r | coverage (r) |"
        );
        println!("|---|---|---|---|---|---|---|");
    }
    let (mut rows, mut refused, mut within, mut covered, mut topology, mut second) =
        (0, 0, 0, 0, 0, 0);
    let mut invented = 0;
    let mut hausdorff = Vec::new();
    for sketch in Sketch::ALL {
        let length = sketch_length(sketch);
        for &n in &sizes {
            for share in [0.02, 0.05, 0.10] {
                let r = 0.5 * share * length;
                for (label, noise) in [
                    ("band", OutlineNoise::Band { half_width: r }),
                    ("gauss", OutlineNoise::Gaussian { sigma: r / 2.0 }),
                ] {
                    let p = SketchParams::default()
                        .with_points(n)
                        .with_seed(seed)
                        .with_noise(noise);
                    let head = format!("| {sketch} | {n} | {:.0} % | {label} |", share * 100.0);
                    let s = match sketch2(sketch, &p) {
                        Ok(s) => s,
                        Err(e) => {
                            if !summary_only {
                                println!("{head} not generated: {e} | | | | |");
                            }
                            continue;
                        }
                    };
                    rows += 1;
                    match reconstruct(&s.synthetic.points, &params) {
                        Err(e) => {
                            refused += 1;
                            hausdorff.push(f64::INFINITY);
                            if !summary_only {
                                println!(
                                    "{head} refused: {} | | | | |",
                                    e.to_string().replace('|', "/")
                                );
                            }
                        }
                        Ok(rec) => {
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
                            let retried = rec.cloud.thinning.params.thick_retry;
                            second += usize::from(retried);
                            // Every sketch is smooth: any corner is invented.
                            invented += rec.curve.corners.len();
                            if !summary_only {
                                println!(
                                    "{head} {}/{} | {h:.2} | {:.3} | {} | {} |",
                                    s.synthetic.closed,
                                    rec.curve.closed,
                                    c.coverage,
                                    if retried { "yes" } else { "" },
                                    rec.curve.corners.len()
                                );
                            }
                        }
                    }
                }
            }
        }
    }
    hausdorff.sort_by(f64::total_cmp);
    let median = hausdorff
        .get(hausdorff.len() / 2)
        .copied()
        .unwrap_or(f64::NAN);
    println!();
    println!(
        "{rows} clouds: {refused} refused, Hausdorff ≤ 1.5 r on {within}, coverage ≥ 95 % on {covered}, open/closed right on {topology}, median Hausdorff {median:.2} r; {second} through the second attempt for very thick curves; {invented} corners invented"
    );
}
