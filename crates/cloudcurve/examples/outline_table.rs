//! Prints how `reconstruct` does on the generated outlines with sharp corners
//! (`cloudcurve::generate::outline`): the Hausdorff distance to the true outline and the
//! distance from each true corner to the curve, in noise half-widths w, the coverage of the
//! truth within w, and whether the curve came back closed as the outline is.
//!
//! ```sh
//! cargo run --release -p cloudcurve --example outline_table            # 1000 and 10000 points
//! cargo run --release -p cloudcurve --example outline_table -- 300     # other sizes
//! SEED=3 cargo run --release -p cloudcurve --example outline_table     # another seed
//! ```
//!
//! Noise: Gaussian with a half-width w = 2σ of 0.5 % and 1.5 % of the outline's length, and a
//! uniform band of half-width 1 % of the length.

use cloudcurve::generate::outline::{outline2, Outline, OutlineNoise, OutlineParams};
use cloudcurve::metrics::{compare_polylines, PolylineIndex};
use cloudcurve::reconstruct::{reconstruct, ReconstructParams};

mod common;
fn main() {
    let sizes = common::sizes_from_args(&[1000, 10_000]);
    let seed = common::seed_from_env(7);
    println!("| outline | n | noise | closed true/got | Hausdorff / w | coverage (w) | worst corner distance / w | corners found / true | invented | worst angle error (°) |");
    println!("|---|---|---|---|---|---|---|---|---|---|");
    for outline in Outline::ALL {
        for &n in &sizes {
            let length = outline2(outline, &OutlineParams::default()).unwrap().length;
            for (label, noise) in [
                (
                    "gauss 0.5 %",
                    OutlineNoise::Gaussian {
                        sigma: 0.005 * length / 2.0,
                    },
                ),
                (
                    "gauss 1.5 %",
                    OutlineNoise::Gaussian {
                        sigma: 0.015 * length / 2.0,
                    },
                ),
                (
                    "band 1 %",
                    OutlineNoise::Band {
                        half_width: 0.01 * length,
                    },
                ),
            ] {
                let p = OutlineParams::default()
                    .with_points(n)
                    .with_seed(seed)
                    .with_noise(noise);
                let s = match outline2(outline, &p) {
                    Ok(s) => s,
                    Err(e) => {
                        println!("| {outline} | {n} | {label} | not generated: {e} | | | | |");
                        continue;
                    }
                };
                let w = s.synthetic.mean_half_thickness;
                let head = format!("| {outline} | {n} | {label} |");
                match reconstruct(&s.synthetic.points, &ReconstructParams::default()) {
                    Err(e) => println!(
                        "{head} refused: {} | | | | | | |",
                        e.to_string().replace('|', "/")
                    ),
                    Ok(rec) => {
                        let curve = &rec.curve;
                        let c = compare_polylines(
                            &curve.samples,
                            curve.closed,
                            &s.synthetic.centre,
                            s.synthetic.closed,
                            w,
                        );
                        let ix = PolylineIndex::new(&curve.samples, curve.closed);
                        let worst = s
                            .corners
                            .iter()
                            .map(|k| ix.distance(&k.position))
                            .fold(0.0, f64::max);
                        let m = match_corners(&s.corners, &curve.corners, w);
                        println!(
                            "{head} {}/{} | {:.2} | {:.4} | {:.2} | {}/{} | {} | {:.1} |",
                            s.synthetic.closed,
                            curve.closed,
                            c.hausdorff / w,
                            c.coverage,
                            worst / w,
                            m.found,
                            s.corners.len(),
                            m.invented,
                            m.worst_angle
                        );
                    }
                }
            }
        }
    }
}

/// How the corners a curve reports match the true ones.
pub struct CornerMatch {
    /// True corners with a reported corner within 2 w and an angle within 15°.
    pub found: usize,
    /// Reported corners with no true corner within 2 w.
    pub invented: usize,
    /// Largest angle error over the true corners with a reported corner within 2 w.
    pub worst_angle: f64,
}

/// Matches reported corners to the true ones (within `2 w`).
pub fn match_corners(
    truth: &[cloudcurve::generate::outline::TrueCorner],
    got: &[cloudcurve::corners::Corner<2>],
    w: f64,
) -> CornerMatch {
    let d = |a: &[f64; 2], b: &[f64; 2]| ((a[0] - b[0]).powi(2) + (a[1] - b[1]).powi(2)).sqrt();
    let mut found = 0;
    let mut worst_angle: f64 = 0.0;
    for t in truth {
        if let Some(g) = got
            .iter()
            .filter(|g| d(&g.position, &t.position) <= 2.0 * w)
            .min_by(|a, b| d(&a.position, &t.position).total_cmp(&d(&b.position, &t.position)))
        {
            let err = (g.angle_deg - t.angle_deg).abs();
            worst_angle = worst_angle.max(err);
            if err <= 15.0 {
                found += 1;
            }
        }
    }
    let invented = got
        .iter()
        .filter(|g| !truth.iter().any(|t| d(&g.position, &t.position) <= 2.0 * w))
        .count();
    CornerMatch {
        found,
        invented,
        worst_angle,
    }
}
