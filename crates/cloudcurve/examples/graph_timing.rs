//! Times `reconstruct_graph` on simple hand-made networks (two lines, two circles, T, Y, X,
//! θ, figure eight, a tree of five branches; bands of half-width 0.15, uniform across) against
//! `reconstruct` on one sine band of the same size, and prints what each network gave:
//!
//! ```sh
//! cargo run --release -p cloudcurve --example graph_timing -- 1000000
//! ```
//!
//! The judged cases with known truth are in `examples/network_table.rs`.

use cloudcurve::graph::{reconstruct_graph, GraphParams, NodeKind};
use cloudcurve::rng::Rng;
type P = [f64; 2];
fn band(curves: &[Vec<P>], n: usize, r: f64, seed: u64) -> Vec<P> {
    // total length
    let lens: Vec<f64> = curves
        .iter()
        .map(|c| {
            c.windows(2)
                .map(|w| ((w[1][0] - w[0][0]).powi(2) + (w[1][1] - w[0][1]).powi(2)).sqrt())
                .sum()
        })
        .collect();
    let total: f64 = lens.iter().sum();
    let mut rng = Rng::new(seed);
    let mut out = Vec::new();
    for (c, l) in curves.iter().zip(&lens) {
        let k = (n as f64 * l / total) as usize;
        for _ in 0..k {
            let s = rng.uniform() * l;
            let mut acc = 0.0;
            for w in c.windows(2) {
                let d = ((w[1][0] - w[0][0]).powi(2) + (w[1][1] - w[0][1]).powi(2)).sqrt();
                if acc + d >= s {
                    let t = (s - acc) / d;
                    let p = [
                        w[0][0] + t * (w[1][0] - w[0][0]),
                        w[0][1] + t * (w[1][1] - w[0][1]),
                    ];
                    let nrm = [-(w[1][1] - w[0][1]) / d, (w[1][0] - w[0][0]) / d];
                    let o = rng.range(-r, r);
                    out.push([p[0] + o * nrm[0], p[1] + o * nrm[1]]);
                    break;
                }
                acc += d;
            }
        }
    }
    out
}
fn line(a: P, b: P) -> Vec<P> {
    (0..=200)
        .map(|i| {
            let t = i as f64 / 200.0;
            [a[0] + t * (b[0] - a[0]), a[1] + t * (b[1] - a[1])]
        })
        .collect()
}
fn circle(c: P, r: f64) -> Vec<P> {
    (0..=400)
        .map(|i| {
            let t = i as f64 / 400.0 * std::f64::consts::TAU;
            [c[0] + r * t.cos(), c[1] + r * t.sin()]
        })
        .collect()
}
fn main() {
    let n: usize = std::env::args().nth(1).map_or(2000, |s| s.parse().unwrap());
    let r = 0.15;
    let cases: Vec<(&str, Vec<Vec<P>>)> = vec![
        (
            "two",
            vec![line([0., 0.], [10., 0.]), line([0., 3.], [10., 4.])],
        ),
        (
            "circles",
            vec![circle([0., 0.], 2.5), circle([0., 0.], 5.0)],
        ),
        (
            "T",
            vec![line([-5., 0.], [5., 0.]), line([0., 0.], [0., -6.])],
        ),
        (
            "Y",
            vec![
                line([0., 0.], [0., 5.]),
                line([0., 0.], [4.33, -2.5]),
                line([0., 0.], [-4.33, -2.5]),
            ],
        ),
        (
            "X",
            vec![line([-5., -4.], [5., 4.]), line([-5., 4.], [5., -4.])],
        ),
        (
            "theta",
            vec![circle([0., 0.], 4.0), line([-4., 0.], [4., 0.])],
        ),
        (
            "eight",
            vec![(0..=800)
                .map(|i| {
                    let t = i as f64 / 800.0 * std::f64::consts::TAU;
                    [5.0 * t.sin(), 5.0 * t.sin() * t.cos()]
                })
                .collect()],
        ),
        (
            "tree",
            vec![
                line([0., 0.], [0., 12.]),
                line([0., 3.], [3., 6.]),
                line([0., 5.], [-3., 8.]),
                line([0., 7.], [3., 10.]),
                line([0., 9.], [-2.5, 11.5]),
            ],
        ),
    ];
    for (name, cs) in cases {
        let pts = band(&cs, n, r, 3);
        let t = std::time::Instant::now();
        let res = reconstruct_graph(&pts, &GraphParams::default());
        match &res {
            Ok(g) => println!(
                "  graph {:.2}s (thinning {:.2}s, curves {:.2}s, assignment {:.2}s)",
                t.elapsed().as_secs_f64(),
                g.timings.thinning,
                g.timings.curves,
                g.timings.assignment
            ),
            Err(_) => println!("  graph {:.2}s", t.elapsed().as_secs_f64()),
        }
        if name == "tree" || name == "two" {
            let single = band(
                &[(0..=2000)
                    .map(|i| {
                        let t = i as f64 / 2000.0 * 24.0;
                        [t, (t * 0.5).sin()]
                    })
                    .collect()],
                n,
                r,
                3,
            );
            let t = std::time::Instant::now();
            let _ = cloudcurve::reconstruct::reconstruct(&single, &Default::default());
            println!("  single reconstruct {:.2}s", t.elapsed().as_secs_f64());
        }
        match res {
            Ok(g) => {
                let j = g
                    .nodes
                    .iter()
                    .filter(|x| x.kind == NodeKind::Junction)
                    .count();
                let x = g
                    .nodes
                    .iter()
                    .filter(|x| x.kind == NodeKind::Crossing)
                    .count();
                let e = g.nodes.iter().filter(|x| x.kind == NodeKind::End).count();
                let closed: Vec<bool> = g.curves.iter().map(|c| c.curve.closed).collect();
                println!("{name}: curves {} closed {:?} ends {e} junctions {j} crossings {x} h {:.3} ht {:.3}", g.curves.len(), closed, g.cloud.params.h, g.cloud.thinning.half_thickness);
                for nd in &g.nodes {
                    if nd.kind != NodeKind::End {
                        println!("   {:?} at {:.2?} {:?}", nd.kind, nd.position, nd.curves);
                    }
                }
            }
            Err(e) => println!("{name}: ERROR {e}"),
        }
    }
}
