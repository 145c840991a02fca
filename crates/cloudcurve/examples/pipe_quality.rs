//! Prints the accuracy of pipe-surface reconstruction (paper §6) on every generated family:
//! the pipe section of QUALITY.md.
//!
//! ```sh
//! cargo run --release -p cloudcurve --example pipe_quality             # 1000 and 20000 points
//! cargo run --release -p cloudcurve --example pipe_quality -- 5000     # other sizes
//! ```

use cloudcurve::generate::{pipe_surface, Shape3};
use cloudcurve::metrics::{compare_polylines, supported_span};
use cloudcurve::pipe::{reconstruct_pipe, PipeParams};
use std::time::Instant;

mod common;

const PERTURBATION: f64 = 0.02;
const SEEDS: [u64; 3] = [1, 2, 3];

fn main() {
    let sizes = common::sizes_from_args(&[1000, 20_000]);
    println!("| spine | r | n | normals | seed | radius error | ± (1σ) | Hausdorff / r | mean / r | closed right | surface mean / applied | surface max / r | control points | seconds |");
    println!("|---|---|---|---|---|---|---|---|---|---|---|---|---|---|");
    for &n in &sizes {
        for shape in Shape3::ALL {
            let r = if shape == Shape3::Trefoil { 0.3 } else { 0.5 };
            let applied = PERTURBATION * r * (2.0 / std::f64::consts::PI).sqrt();
            for signs in [false, true] {
                for seed in SEEDS {
                    let s = pipe_surface(shape, n, r, PERTURBATION, signs, seed).unwrap();
                    let t = Instant::now();
                    let params = PipeParams::default().with_seed(seed);
                    let kind = if signs { "random signs" } else { "outward" };
                    match reconstruct_pipe(&s.points, s.normals.as_deref(), &params) {
                        Ok(p) => {
                            let truth = supported_span(&s.centre, s.closed, &s.points);
                            let c = compare_polylines(
                                &p.spine.curve.samples,
                                p.spine.curve.closed,
                                truth,
                                s.closed,
                                r,
                            );
                            println!(
                                "| {shape} | {r} | {n} | {kind} | {seed} | {:.3} % | {:.3} % | {:.3} | {:.4} | {} | {:.2} | {:.3} | {} | {:.2} |",
                                100.0 * (p.radius.value - r).abs() / r,
                                100.0 * p.radius.uncertainty / r,
                                c.hausdorff / r,
                                c.mean_distance / r,
                                if p.spine.curve.closed == s.closed { "yes" } else { "**no**" },
                                p.surface_error.mean / applied,
                                p.surface_error.max / r,
                                p.spine.curve.params.control_points,
                                t.elapsed().as_secs_f64()
                            );
                        }
                        Err(e) => {
                            println!("| {shape} | {r} | {n} | {kind} | {seed} | error: {e} |")
                        }
                    }
                }
            }
        }
    }
}
