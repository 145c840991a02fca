//! Prints the accuracy of `revolve` (surfaces of revolution and helical surfaces from points
//! with normals, the paper's Fig. 1) on every generated kinematic surface: the revolve section
//! of QUALITY.md.
//!
//! ```sh
//! cargo run --release -p cloudcurve --example revolve_quality            # 2000 and 20000 points
//! cargo run --release -p cloudcurve --example revolve_quality -- 200000  # other sizes
//! ```
//!
//! Each row: one shape, size, coverage (360°, 270°, 120°), position noise σ (share of the
//! size) and normal noise (radians per tangent direction, normals of random sign), given or
//! estimated normals. Columns as the issue's targets: axis angle (°), axis offset (share of
//! the size), pitch error (relative; revolution rows: |p| / size), profile Hausdorff and mean
//! (÷ σ), the points' mean distance to the rebuilt surface (÷ σ), kind and open/closed right.
//! Env `SEED` (default 1).

use cloudcurve::generate::kinematic::{kinematic_surface, KinematicParams, KinematicShape};
use cloudcurve::revolve::{revolve, Kind, RevolveParams};
use std::time::Instant;

mod common;

fn main() {
    let sizes = common::sizes_from_args(&[2000, 20_000]);
    let seed = common::seed_from_env(1);
    println!("| shape | n | coverage | σ | normal noise | normals | kind right | axis ° | axis offset | pitch error | profile Hausdorff / σ | profile mean / σ | surface mean / σ | closed right | seconds |");
    println!("|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|");
    let mut worst = [0.0f64; 6];
    let mut rows = 0;
    let mut wrong = 0;
    for &n in &sizes {
        for shape in KinematicShape::ALL {
            for coverage in [360.0, 270.0, 120.0] {
                for (noise, normal_noise) in [(0.002, 0.02), (0.01, 0.05)] {
                    for given in [true, false] {
                        let params = KinematicParams::default()
                            .with_points(n)
                            .with_noise(noise)
                            .with_normal_noise(normal_noise)
                            .with_coverage_deg(coverage)
                            .with_seed(seed);
                        let s = kinematic_surface(shape, &params).unwrap();
                        let t = Instant::now();
                        let r = revolve(
                            &s.points,
                            given.then_some(&s.normals[..]),
                            &RevolveParams::default().with_seed(seed),
                        );
                        let secs = t.elapsed().as_secs_f64();
                        let lead = if given { "given" } else { "estimated" };
                        rows += 1;
                        match r {
                            Ok(r) => {
                                let c = s.score(
                                    &r.axis_point,
                                    &r.axis_direction,
                                    &r.reference,
                                    r.pitch,
                                    &r.profile.curve.samples,
                                    r.profile.curve.closed,
                                    r.lead,
                                );
                                let kind_right = (r.kind == Kind::Helical) == (s.pitch != 0.0);
                                let closed_right = r.profile.curve.closed == s.closed;
                                if !(kind_right && closed_right) {
                                    wrong += 1;
                                }
                                let surface = r.surface_error.mean / s.noise;
                                for (w, v) in worst.iter_mut().zip([
                                    c.axis_angle_deg,
                                    c.axis_offset,
                                    if s.pitch != 0.0 { c.pitch_error } else { 0.0 },
                                    c.profile_hausdorff,
                                    c.profile_mean,
                                    surface,
                                ]) {
                                    *w = w.max(v);
                                }
                                println!(
                                    "| {} | {n} | {coverage}° | {noise} | {normal_noise} | {lead} | {} | {:.3} | {:.5} | {:.4} | {:.2} | {:.2} | {:.2} | {} | {secs:.2} |",
                                    shape.name(),
                                    if kind_right { "yes" } else { "**no**" },
                                    c.axis_angle_deg,
                                    c.axis_offset,
                                    c.pitch_error,
                                    c.profile_hausdorff,
                                    c.profile_mean,
                                    surface,
                                    if closed_right { "yes" } else { "**no**" },
                                );
                            }
                            Err(e) => {
                                wrong += 1;
                                println!(
                                    "| {} | {n} | {coverage}° | {noise} | {normal_noise} | {lead} | **refused**: {e} | | | | | | | | {secs:.2} |",
                                    shape.name()
                                );
                            }
                        }
                    }
                }
            }
        }
    }
    println!();
    println!(
        "{rows} rows, {wrong} refused or with the kind or open/closed wrong; worst: axis {:.3}°, offset {:.5}, pitch error {:.4} (helical), profile Hausdorff {:.2} σ, mean {:.2} σ, surface mean {:.2} σ",
        worst[0], worst[1], worst[2], worst[3], worst[4], worst[5]
    );
}
