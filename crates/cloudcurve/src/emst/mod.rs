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
mod components;
mod delaunay_kruskal;
mod kdtree;
#[cfg(test)]
mod test_clouds;
mod union_find;

pub use boruvka::boruvka;
#[cfg(any(test, feature = "test-utils"))]
pub use brute_force::brute_force_prim;
pub use components::components;
pub use delaunay_kruskal::delaunay_kruskal;
pub(crate) use kdtree::widest_axis;

use crate::point::{Point, Real};
pub(crate) use union_find::UnionFind;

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

#[cfg(test)]
mod tests {
    use super::test_clouds::*;
    use super::*;

    fn edge(a: u32, b: u32, length: Real) -> Edge {
        Edge { a, b, length }
    }

    #[test]
    fn new_empty_and_single_point() {
        let empty = Emst::new::<2>(&[]);
        assert!(empty.is_empty() && empty.edges().is_empty());
        empty.check_spanning_tree().unwrap();
        let one = Emst::new(&[[1.0, 2.0, 3.0]]);
        assert_eq!((one.len(), one.edges().len()), (1, 0));
        assert!(one.neighbours(0).is_empty());
        one.check_spanning_tree().unwrap();
    }

    #[test]
    fn new_dispatches_2d_to_delaunay_and_others_to_boruvka() {
        let p2 = with_duplicates(&uniform::<2>(800, SEED), SEED);
        let t2 = Emst::new(&p2);
        t2.check_spanning_tree().unwrap();
        assert_eq!(t2.edges(), delaunay_kruskal(&p2).as_slice());
        let p3 = uniform::<3>(800, SEED);
        let t3 = Emst::new(&p3);
        t3.check_spanning_tree().unwrap();
        assert_eq!(t3.edges(), boruvka(&p3).as_slice());
        assert_same_as_prim(&p3, t3.edges());
        let p1: Vec<[Real; 1]> = (0..50).map(|i| [(i * 7 % 50) as Real]).collect();
        assert_same_as_prim(&p1, Emst::new(&p1).edges());
    }

    #[test]
    fn new_adjacency_matches_edges() {
        let pts = grid::<2>(6, SEED);
        let tree = Emst::new(&pts);
        let degree_sum: usize = (0..tree.len()).map(|i| tree.neighbours(i).len()).sum();
        assert_eq!(degree_sum, 2 * (pts.len() - 1));
        assert!((tree.total_length() - 35.0).abs() < 1e-12);
    }

    #[test]
    fn check_rejects_wrong_edge_count() {
        let t = Emst::from_edges(3, vec![edge(0, 1, 1.0)]);
        assert!(t.check_spanning_tree().unwrap_err().contains("expected 2"));
        let t = Emst::from_edges(1, vec![edge(0, 0, 0.0)]);
        assert!(t.check_spanning_tree().is_err());
    }

    #[test]
    fn check_rejects_cycle_and_disconnection() {
        // Three edges over four points, with a cycle 0-1-2 and point 3 left out.
        let t = Emst::from_edges(4, vec![edge(0, 1, 1.0), edge(1, 2, 1.0), edge(0, 2, 1.0)]);
        assert!(t.check_spanning_tree().unwrap_err().contains("cycle"));
    }

    #[test]
    fn check_rejects_self_loop_and_bad_lengths() {
        let t = Emst::from_edges(2, vec![edge(1, 1, 0.0)]);
        assert!(t.check_spanning_tree().unwrap_err().contains("a < b"));
        for bad in [-1.0, Real::NAN, Real::INFINITY] {
            let t = Emst::from_edges(2, vec![edge(0, 1, bad)]);
            assert!(t.check_spanning_tree().unwrap_err().contains("length"));
        }
    }

    #[test]
    fn check_rejects_out_of_range_index() {
        // Built by hand: from_edges itself would index out of bounds.
        let t = Emst {
            n: 2,
            edges: vec![edge(0, 5, 1.0)],
            offsets: vec![0, 1, 2],
            adjacency: vec![5, 0],
        };
        assert!(t
            .check_spanning_tree()
            .unwrap_err()
            .contains("out of range"));
    }

    #[test]
    fn edge_key_orders_by_length_then_indices() {
        assert!(edge_key(1.0, 5, 9) < edge_key(2.0, 0, 1));
        assert!(edge_key(1.0, 9, 2) < edge_key(1.0, 3, 4));
        assert!(edge_key(1.0, 3, 2) < edge_key(1.0, 2, 4));
        assert_eq!(key_pair(edge_key(0.5, 7, 3)), (3, 7));
        assert!(edge_key(0.0, 1, 2) < edge_key(Real::MIN_POSITIVE, 0, 1));
    }
}
