//! Seeded clouds and oracle checks shared by the EMST tests.

use super::{brute_force_prim, Edge, Emst};
use crate::point::{Point, Real};
use crate::rng::Rng;

/// Fixed seeds, one per kind of cloud, so failures reproduce.
pub(crate) const SEED: u64 = 0x5EED_2000;

/// `n` points uniform in the unit cube.
pub(crate) fn uniform<const D: usize>(n: usize, seed: u64) -> Vec<Point<D>> {
    let mut rng = Rng::new(seed);
    (0..n)
        .map(|_| std::array::from_fn(|_| rng.uniform()))
        .collect()
}

/// Every integer point of `[0, side)^D`, shuffled: many edges of exactly equal length.
pub(crate) fn grid<const D: usize>(side: usize, seed: u64) -> Vec<Point<D>> {
    let n = side.pow(D as u32);
    let mut pts: Vec<Point<D>> = (0..n)
        .map(|mut i| {
            std::array::from_fn(|_| {
                let c = (i % side) as Real;
                i /= side;
                c
            })
        })
        .collect();
    Rng::new(seed).shuffle(&mut pts);
    pts
}

/// Gaussian blobs of very different spreads around random centres.
pub(crate) fn clustered<const D: usize>(n: usize, clusters: usize, seed: u64) -> Vec<Point<D>> {
    let mut rng = Rng::new(seed);
    let centres: Vec<(Point<D>, Real)> = (0..clusters)
        .map(|k| {
            let c = std::array::from_fn(|_| rng.range(-10.0, 10.0));
            (c, 10f64.powi(-(k as i32 % 4)))
        })
        .collect();
    (0..n)
        .map(|_| {
            let (c, s) = centres[rng.below(clusters)];
            std::array::from_fn(|k| c[k] + s * rng.normal())
        })
        .collect()
}

/// `points` with copies of a random 10% of them inserted at random places.
pub(crate) fn with_duplicates<const D: usize>(points: &[Point<D>], seed: u64) -> Vec<Point<D>> {
    let mut rng = Rng::new(seed);
    let mut out = points.to_vec();
    for _ in 0..points.len().div_ceil(10) {
        out.push(points[rng.below(points.len())]);
    }
    rng.shuffle(&mut out);
    out
}

/// Every coordinate mapped to `offset + scale * x`.
pub(crate) fn affine<const D: usize>(
    points: &[Point<D>],
    offset: Real,
    scale: Real,
) -> Vec<Point<D>> {
    points
        .iter()
        .map(|p| std::array::from_fn(|k| offset + scale * p[k]))
        .collect()
}

/// The endpoint pairs of an edge list, in its order.
pub(crate) fn pairs(edges: &[Edge]) -> Vec<(u32, u32)> {
    edges.iter().map(|e| (e.a, e.b)).collect()
}

/// Asserts that `edges` is a valid spanning tree of `points`, sorted by (length, a, b), with
/// lengths measured on the points.
pub(crate) fn assert_valid<const D: usize>(points: &[Point<D>], edges: &[Edge]) {
    let tree = Emst::from_edges(points.len(), edges.to_vec());
    if let Err(msg) = tree.check_spanning_tree() {
        panic!("not a spanning tree: {msg}");
    }
    for w in edges.windows(2) {
        let (x, y) = (&w[0], &w[1]);
        assert!(
            (x.length, x.a, x.b) < (y.length, y.a, y.b),
            "edges out of order: {x:?} then {y:?}"
        );
    }
    for e in edges {
        let d = crate::point::dist(&points[e.a as usize], &points[e.b as usize]);
        assert_eq!(e.length, d, "{e:?} length is not the measured distance");
    }
}

/// Asserts that `edges` is a valid spanning tree whose total length matches Prim's within
/// 1e-9 relative, and returns Prim's edges for further comparison.
pub(crate) fn assert_matches_prim<const D: usize>(
    points: &[Point<D>],
    edges: &[Edge],
) -> Vec<Edge> {
    assert_valid(points, edges);
    let oracle = brute_force_prim(points);
    let (got, want): (Real, Real) = (
        edges.iter().map(|e| e.length).sum(),
        oracle.iter().map(|e| e.length).sum(),
    );
    assert!(
        (got - want).abs() <= 1e-9 * want.abs().max(Real::MIN_POSITIVE),
        "total length {got} differs from Prim's {want}"
    );
    oracle
}

/// Asserts the same edges, in the same order, as Prim's (unique tree under the tie-break).
pub(crate) fn assert_same_as_prim<const D: usize>(points: &[Point<D>], edges: &[Edge]) {
    let oracle = assert_matches_prim(points, edges);
    assert_eq!(pairs(edges), pairs(&oracle), "edge set differs from Prim's");
}

/// Asserts that `mst` gives Prim's edges on `base` moved far off and scaled up and down:
/// offsets up to 10¹², scales down to 10⁻⁶.
pub(crate) fn assert_same_as_prim_moved_and_scaled<const D: usize>(
    base: &[Point<D>],
    mst: impl Fn(&[Point<D>]) -> Vec<Edge>,
) {
    for (offset, scale) in [
        (1e6, 1.0),
        (0.0, 1e-6),
        (1e6, 1e-6),
        (1e12, 1.0),
        (-1e12, 1e-3),
    ] {
        let pts = affine(base, offset, scale);
        assert_same_as_prim(&pts, &mst(&pts));
    }
}
