//! Wall-clock timing of the EMST builders on seeded uniform clouds.
//!
//! ```text
//! cargo run --release -p cloudcurve --example emst_timing -- [N ...]
//! ```
//! Default sizes: 10⁵ and 10⁶. Prints one line per (algorithm, dimension, size).

use std::time::Instant;

use cloudcurve::emst::{boruvka, delaunay_kruskal, Edge};
use cloudcurve::rng::Rng;
use cloudcurve::{Point, Real};

fn cloud<const D: usize>(n: usize, seed: u64) -> Vec<Point<D>> {
    let mut rng = Rng::new(seed);
    (0..n)
        .map(|_| std::array::from_fn(|_| rng.uniform()))
        .collect()
}

fn time(label: &str, n: usize, run: impl FnOnce() -> Vec<Edge>) {
    let start = Instant::now();
    let edges = run();
    let seconds = start.elapsed().as_secs_f64();
    let total: Real = edges.iter().map(|e| e.length).sum();
    println!("{label:<22} n = {n:>8}  {seconds:>7.3} s  total length {total:.6}");
}

fn main() {
    let sizes: Vec<usize> = std::env::args()
        .skip(1)
        .map(|s| s.parse().expect("sizes must be integers"))
        .collect();
    let sizes = if sizes.is_empty() {
        vec![100_000, 1_000_000]
    } else {
        sizes
    };
    println!("rayon threads: {}", rayon::current_num_threads());
    for &n in &sizes {
        let p2 = cloud::<2>(n, 1);
        time("delaunay_kruskal 2D", n, || delaunay_kruskal(&p2));
        time("boruvka 2D", n, || boruvka(&p2));
        let p3 = cloud::<3>(n, 2);
        time("boruvka 3D", n, || boruvka(&p3));
    }
}
