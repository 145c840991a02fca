//! Prints how well `reconstruct_graph` recovers every generated curve network
//! (`cloudcurve::generate::network`), scored by `cloudcurve::metrics::compare_network`.
//!
//! ```sh
//! cargo run --release -p cloudcurve --example network_table            # 2000 and 20000 points
//! cargo run --release -p cloudcurve --example network_table -- 5000    # other sizes
//! SEED=3 cargo run --release -p cloudcurve --example network_table     # another seed
//! OUTLIERS=0.05 cargo run --release -p cloudcurve --example network_table # 5% outliers
//! ```
//!
//! Every case runs without outliers and with `OUTLIERS` (default 0.02) uniform outliers over
//! the bounding box.

use cloudcurve::generate::{
    network2, network3, GenerateParams, Network, NetworkSynthetic, Thickness,
};
use cloudcurve::graph::{reconstruct_graph, GraphParams};
use std::time::Instant;

fn row<const D: usize>(
    syn: &NetworkSynthetic<D>,
    n: usize,
    profile: &str,
    outliers: f64,
    seed: u64,
) {
    let mut noisy = syn.clone();
    noisy.add_outliers(outliers, seed).unwrap();
    let head = format!("| {} | {D} | {n} | {profile} | {outliers} |", syn.name);
    let t = Instant::now();
    let graph = match reconstruct_graph(&noisy.points, &GraphParams::default()) {
        Ok(g) => g,
        Err(e) => {
            println!(
                "{head} refused: {} | | | | | | | | {:.2} |",
                e.to_string().replace('|', "/"),
                t.elapsed().as_secs_f64()
            );
            return;
        }
    };
    let secs = t.elapsed().as_secs_f64();
    let s = graph.compare_with(syn);
    println!(
        "{head} {}/{} | {}/{} | {:.2} | {:.4} | {}/{} | {}/{} | {} | {}/{} | {secs:.2} |",
        s.curves_found,
        s.curves_true,
        s.curves_followed,
        s.curves_true,
        s.hausdorff,
        s.coverage,
        s.junctions_found,
        s.junctions_true,
        s.crossings_found,
        s.crossings_true,
        s.invented,
        s.closed_right,
        s.closed_true,
    );
}

fn main() {
    let sizes: Vec<usize> = std::env::args()
        .skip(1)
        .filter_map(|a| a.parse().ok())
        .collect();
    let sizes = if sizes.is_empty() {
        vec![2000, 20_000]
    } else {
        sizes
    };
    let seed: u64 = std::env::var("SEED")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(7);
    let fraction: f64 = std::env::var("OUTLIERS")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(0.02);
    println!("| network | D | n | thickness | outliers | curves found/true | followed | Hausdorff / r | coverage | junctions found/true | crossings found/true | invented | closed right | seconds |");
    println!("|---|---|---|---|---|---|---|---|---|---|---|---|---|---|");
    for kind in Network::ALL {
        for &n in &sizes {
            for (profile, thickness) in [
                ("constant", Thickness::Constant),
                ("varying 3×", Thickness::Varying { ratio: 3.0 }),
            ] {
                let p = GenerateParams::default()
                    .with_points(n)
                    .with_seed(seed)
                    .with_thickness(thickness);
                let s2 = network2(kind, &p).unwrap();
                let s3 = network3(kind, &p).unwrap();
                for outliers in [0.0, fraction] {
                    row(&s2, n, profile, outliers, seed);
                    row(&s3, n, profile, outliers, seed);
                }
            }
        }
    }
}
