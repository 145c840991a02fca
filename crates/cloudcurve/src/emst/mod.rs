//! Euclidean minimum spanning tree (paper §3, Fig. 4).
//!
//! The EMST gives the connectivity along which MLS neighbourhoods are collected
//! (Algorithm 1), so that a neighbourhood cannot jump across to a neighbouring arm of the
//! curve.
//!
//! [`Emst::new`] computes the exact tree: in 2D by Delaunay triangulation + Kruskal
//! ([`delaunay_kruskal`], the paper's route), in any other dimension by kd-tree Borůvka
//! ([`boruvka`]). Both break ties between equal lengths by the smaller, then the larger point
//! index, so the tree is unique for a given input and identical across thread counts.

mod boruvka;
#[cfg(any(test, feature = "test-utils"))]
mod brute_force;
mod delaunay_kruskal;
mod kdtree;
#[cfg(test)]
mod test_clouds;
mod union_find;

pub use boruvka::boruvka;
#[cfg(any(test, feature = "test-utils"))]
pub use brute_force::brute_force_prim;
pub use delaunay_kruskal::delaunay_kruskal;

use crate::point::{Point, Real};
use union_find::UnionFind;

/// One tree edge between points `a < b`, with its Euclidean length.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Edge {
    /// Smaller point index.
    pub a: u32,
    /// Larger point index.
    pub b: u32,
    /// Euclidean length of the edge.
    pub length: Real,
}

/// A spanning tree with compressed adjacency lists (CSR), built once per thinning pass.
#[derive(Debug, Clone, Default)]
pub struct Emst {
    n: usize,
    edges: Vec<Edge>,
    offsets: Vec<u32>,
    adjacency: Vec<u32>,
}

impl Emst {
    /// The exact Euclidean minimum spanning tree of `points` (paper §3, Fig. 4).
    ///
    /// # Algorithm
    /// `D == 2`: [`delaunay_kruskal`], O(n log n). Any other `D`: [`boruvka`], kd-tree
    /// Borůvka, O(n log² n) expected on well-spread clouds. Ties between equal lengths are
    /// broken by (smaller index, larger index), so the result is unique and deterministic.
    ///
    /// # Panics
    /// If there are more than `u32::MAX` points.
    ///
    /// # Examples
    /// ```
    /// use cloudcurve::emst::Emst;
    /// let tree = Emst::new(&[[0.0, 0.0], [3.0, 0.0], [1.0, 0.0]]);
    /// assert_eq!(tree.edges().len(), 2);
    /// assert_eq!(tree.total_length(), 3.0);
    /// assert_eq!(tree.neighbours(2), &[0, 1]);
    /// assert!(tree.check_spanning_tree().is_ok());
    /// ```
    pub fn new<const D: usize>(points: &[Point<D>]) -> Emst {
        let edges = if D == 2 {
            let planar: Vec<[Real; 2]> = points.iter().map(|p| [p[0], p[1]]).collect();
            delaunay_kruskal(&planar)
        } else {
            boruvka(points)
        };
        Emst::from_edges(points.len(), edges)
    }

    /// Checks that the edges form a spanning tree of the `len()` points: `n − 1` edges
    /// (none for `n == 0`), endpoints in range with `a < b`, lengths finite and non-negative,
    /// no cycle (hence connected), and adjacency lists consistent with the edges.
    /// O(n α(n)). An invariant checker in the spirit of spade's `sanity_check`.
    ///
    /// # Errors
    /// A message naming the first violation found.
    pub fn check_spanning_tree(&self) -> Result<(), String> {
        let n = self.n;
        let expected = n.saturating_sub(1);
        if self.edges.len() != expected {
            return Err(format!(
                "{} edges for {n} points, expected {expected}",
                self.edges.len()
            ));
        }
        let mut sets = UnionFind::new(n);
        for (k, e) in self.edges.iter().enumerate() {
            if e.a as usize >= n || e.b as usize >= n {
                return Err(format!("edge {k} ({}, {}) out of range 0..{n}", e.a, e.b));
            }
            if e.a >= e.b {
                return Err(format!("edge {k} ({}, {}) is not a < b", e.a, e.b));
            }
            if !(e.length >= 0.0 && e.length.is_finite()) {
                return Err(format!(
                    "edge {k} ({}, {}) has length {}",
                    e.a, e.b, e.length
                ));
            }
            if !sets.union(e.a, e.b) {
                return Err(format!("edge {k} ({}, {}) closes a cycle", e.a, e.b));
            }
        }
        if self.offsets.len() != n + 1 || self.adjacency.len() != 2 * self.edges.len() {
            return Err("adjacency arrays have the wrong size".to_string());
        }
        for e in &self.edges {
            if !self.neighbours(e.a as usize).contains(&e.b)
                || !self.neighbours(e.b as usize).contains(&e.a)
            {
                return Err(format!("edge ({}, {}) missing from adjacency", e.a, e.b));
            }
        }
        Ok(())
    }

    /// A tree over `n` points from its edge list (edges are normalised to `a < b`).
    pub fn from_edges(n: usize, mut edges: Vec<Edge>) -> Emst {
        for e in edges.iter_mut() {
            if e.a > e.b {
                std::mem::swap(&mut e.a, &mut e.b);
            }
        }
        let mut degree = vec![0u32; n + 1];
        for e in &edges {
            degree[e.a as usize + 1] += 1;
            degree[e.b as usize + 1] += 1;
        }
        for i in 0..n {
            degree[i + 1] += degree[i];
        }
        let offsets = degree;
        let mut fill = offsets.clone();
        let mut adjacency = vec![0u32; 2 * edges.len()];
        for e in &edges {
            adjacency[fill[e.a as usize] as usize] = e.b;
            fill[e.a as usize] += 1;
            adjacency[fill[e.b as usize] as usize] = e.a;
            fill[e.b as usize] += 1;
        }
        Emst {
            n,
            edges,
            offsets,
            adjacency,
        }
    }

    /// Number of points the tree spans.
    pub fn len(&self) -> usize {
        self.n
    }

    /// Whether the tree spans no points.
    pub fn is_empty(&self) -> bool {
        self.n == 0
    }

    /// The tree's edges.
    pub fn edges(&self) -> &[Edge] {
        &self.edges
    }

    /// Indices of the points joined to point `i` by a tree edge.
    pub fn neighbours(&self, i: usize) -> &[u32] {
        &self.adjacency[self.offsets[i] as usize..self.offsets[i + 1] as usize]
    }

    /// Sum of the edge lengths.
    pub fn total_length(&self) -> Real {
        self.edges.iter().map(|e| e.length).sum()
    }
}

/// Total order on candidate edges: squared length, then smaller index, then larger index,
/// packed into one integer. The bit pattern of a non-negative `f64` orders like the value.
#[inline]
pub(crate) fn edge_key(d2: Real, i: u32, j: u32) -> u128 {
    let (a, b) = if i < j { (i, j) } else { (j, i) };
    ((d2.to_bits() as u128) << 64) | ((a as u128) << 32) | b as u128
}

/// The endpoints `(a, b)` packed into a key by [`edge_key`].
#[inline]
pub(crate) fn key_pair(key: u128) -> (u32, u32) {
    ((key >> 32) as u32, key as u32)
}

/// Edges `a < b` from index pairs, with lengths measured on `points`, in the output order
/// (length, a, b).
pub(crate) fn finish_edges<const D: usize>(
    points: &[Point<D>],
    pairs: impl Iterator<Item = (u32, u32)>,
) -> Vec<Edge> {
    let mut edges: Vec<Edge> = pairs
        .map(|(i, j)| {
            let (a, b) = if i < j { (i, j) } else { (j, i) };
            let length = crate::point::dist(&points[a as usize], &points[b as usize]);
            Edge { a, b, length }
        })
        .collect();
    sort_edges(&mut edges);
    edges
}

/// Sorts edges by (length, a, b).
pub(crate) fn sort_edges(edges: &mut [Edge]) {
    edges.sort_unstable_by(|x, y| {
        x.length
            .total_cmp(&y.length)
            .then(x.a.cmp(&y.a))
            .then(x.b.cmp(&y.b))
    });
}

/// Panics with a clear message when the indices would not fit the `u32` edge endpoints.
pub(crate) fn assert_indexable(n: usize) {
    assert!(
        n <= u32::MAX as usize,
        "EMST supports at most u32::MAX points, got {n}"
    );
}
