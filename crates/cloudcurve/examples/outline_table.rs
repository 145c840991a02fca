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

fn main() {
    let sizes: Vec<usize> = std::env::args()
        .skip(1)
        .filter_map(|a| a.parse().ok())
        .collect();
    let sizes = if sizes.is_empty() {
        vec![1000, 10_000]
    } else {
        sizes
    };
    let seed: u64 = std::env::var("SEED")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(7);
    println!("| outline | n | noise | closed true/got | Hausdorff / w | coverage (w) | worst corner distance / w | corners |");
    println!("|---|---|---|---|---|---|---|---|");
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
                        "{head} refused: {} | | | | |",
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
                        println!(
                            "{head} {}/{} | {:.2} | {:.4} | {:.2} | {} |",
                            s.synthetic.closed,
                            curve.closed,
                            c.hausdorff / w,
                            c.coverage,
                            worst / w,
                            s.corners.len()
                        );
                    }
                }
            }
        }
    }
}
