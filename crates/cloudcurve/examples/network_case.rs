//! Runs one generated curve network through `reconstruct_graph` and explains its score: the
//! follower of every true curve, where the Hausdorff distance is reached, and an SVG of the
//! result with the true curves (`target/network-case.svg`).
//!
//! ```sh
//! cargo run --release -p cloudcurve --example network_case -- tree 3 2000 varying 0.02 7
//! ```
//!
//! Arguments: network name, dimension (2 or 3), points, `constant` or `varying` (3×),
//! outlier fraction, seed (default 7, as `network_table`).

use cloudcurve::generate::{
    network2, network3, GenerateParams, Network, NetworkSynthetic, Thickness,
};
use cloudcurve::graph::{reconstruct_graph, GraphParams};
use cloudcurve::metrics::PolylineIndex;
use cloudcurve::point::{Point, Real};

fn explain<const D: usize>(mut syn: NetworkSynthetic<D>, outliers: f64, seed: u64) {
    let truth = syn.clone();
    syn.add_outliers(outliers, seed).unwrap();
    let graph = match reconstruct_graph(&syn.points, &GraphParams::default()) {
        Ok(g) => g,
        Err(e) => {
            println!("refused: {e}");
            return;
        }
    };
    let r = truth.mean_half_thickness;
    let s = graph.compare_with(&truth);
    println!(
        "h {:.4} · half-thickness {:.4} · r {:.4}",
        graph.cloud.params.h, graph.cloud.thinning.half_thickness, r
    );
    println!("failures: {:?}", s.failures(2.0, 0.98));
    for (i, (f, share)) in s.followers.iter().enumerate() {
        let t = &truth.curves[i];
        println!(
            "truth {i}: {} vertices closed {} from {:?} to {:?}: follower {f:?} share {share:.3}",
            t.polyline.len(),
            t.closed,
            fmt(&t.polyline[0]),
            fmt(&t.polyline[t.polyline.len() - 1])
        );
    }
    for (ci, c) in graph.curves.iter().enumerate() {
        let p = &c.curve.samples;
        println!(
            "curve {ci}: part {} closed {} {} points from {:?} to {:?}",
            c.part,
            c.curve.closed,
            c.point_indices.len(),
            fmt(&p[0]),
            fmt(&p[p.len() - 1])
        );
    }
    for n in &graph.nodes {
        println!(
            "node {:?} at {:?}: {:?}",
            n.kind,
            fmt(&n.position),
            n.curves
        );
    }
    // Where the two one-sided distances are reached.
    let truth_ix: Vec<PolylineIndex<D>> = truth
        .curves
        .iter()
        .map(|c| PolylineIndex::new(&c.polyline, c.closed))
        .collect();
    let fit_ix: Vec<PolylineIndex<D>> = graph
        .curves
        .iter()
        .map(|c| PolylineIndex::new(&c.curve.samples, c.curve.closed))
        .collect();
    let nearest = |ix: &[PolylineIndex<D>], q: &Point<D>| {
        ix.iter()
            .map(|i| i.distance(q))
            .fold(Real::INFINITY, Real::min)
    };
    // The vertex of `lines` farthest from the polylines `ix`: (distance, vertex, line).
    let farthest = |lines: Vec<&[Point<D>]>, ix: &[PolylineIndex<D>]| {
        let mut worst = (0.0, [0.0; D], 0);
        for (li, l) in lines.iter().enumerate() {
            for q in l.iter() {
                let d = nearest(ix, q);
                if d > worst.0 {
                    worst = (d, *q, li);
                }
            }
        }
        worst
    };
    let fits: Vec<&[Point<D>]> = graph.curves.iter().map(|c| &c.curve.samples[..]).collect();
    let w = farthest(fits, &truth_ix);
    println!(
        "fit → truth {:.2} r at {:?} on curve {}",
        w.0 / r,
        fmt(&w.1),
        w.2
    );
    let truths: Vec<&[Point<D>]> = truth.curves.iter().map(|c| &c.polyline[..]).collect();
    let w = farthest(truths, &fit_ix);
    println!(
        "truth → fit {:.2} r at {:?} on truth {}",
        w.0 / r,
        fmt(&w.1),
        w.2
    );
    let svg = graph.figure_svg(&syn.points, &syn.name);
    std::fs::create_dir_all("target").unwrap();
    std::fs::write("target/network-case.svg", svg).unwrap();
    let truth_xyz: String = truth
        .curves
        .iter()
        .flat_map(|c| {
            c.polyline
                .iter()
                .map(|p| {
                    p.iter()
                        .map(|x| format!("{x}"))
                        .collect::<Vec<_>>()
                        .join(" ")
                })
                .chain(std::iter::once(String::new()))
        })
        .collect::<Vec<_>>()
        .join("\n");
    std::fs::write("target/network-case-truth.xyz", truth_xyz).unwrap();
    let curves: Vec<Vec<Point<D>>> = graph
        .curves
        .iter()
        .map(|c| c.curve.samples.clone())
        .collect();
    std::fs::write("target/network-case-curves.xyz", polylines(&curves)).unwrap();
    std::fs::write(
        "target/network-case-points.xyz",
        polylines(&[syn.points.clone()]),
    )
    .unwrap();
    println!("wrote target/network-case{{.svg,-truth.xyz,-curves.xyz,-points.xyz}}");
}

/// Polylines as text, one point per line, a blank line after each polyline.
fn polylines<const D: usize>(lines: &[Vec<Point<D>>]) -> String {
    let mut out = String::new();
    for l in lines {
        for p in l {
            let row: Vec<String> = p.iter().map(|x| format!("{x}")).collect();
            out += &row.join(" ");
            out.push('\n');
        }
        out.push('\n');
    }
    out
}

fn fmt<const D: usize>(p: &Point<D>) -> Vec<String> {
    p.iter().map(|x| format!("{x:.2}")).collect()
}

fn main() {
    let a: Vec<String> = std::env::args().skip(1).collect();
    if a.len() < 5 {
        eprintln!("usage: network_case NETWORK D POINTS constant|varying OUTLIERS [SEED]");
        std::process::exit(2);
    }
    let kind: Network = a[0].parse().unwrap();
    let dim: usize = a[1].parse().unwrap();
    let n: usize = a[2].parse().unwrap();
    let thickness = match a[3].as_str() {
        "constant" => Thickness::Constant,
        _ => Thickness::Varying { ratio: 3.0 },
    };
    let outliers: f64 = a[4].parse().unwrap();
    let seed: u64 = a.get(5).and_then(|s| s.parse().ok()).unwrap_or(7);
    let p = GenerateParams::default()
        .with_points(n)
        .with_seed(seed)
        .with_thickness(thickness);
    if dim == 2 {
        explain(network2(kind, &p).unwrap(), outliers, seed);
    } else {
        explain(network3(kind, &p).unwrap(), outliers, seed);
    }
}
