//! O(n²) Prim on the complete graph: the oracle the fast EMSTs are tested against.

use super::{assert_indexable, edge_key, finish_edges, key_pair, Edge};
use crate::point::{dist2, Point};

/// The exact EMST by Prim's algorithm on the complete Euclidean graph (paper §3, Fig. 4;
/// the test oracle for [`delaunay_kruskal`](super::delaunay_kruskal) and
/// [`boruvka`](super::boruvka)).
///
/// # Algorithm
/// Prim from point 0 with a dense `O(n)` array of best distances to the tree (no heap).
/// Candidate edges are compared by (squared length, smaller index, larger index), the same
/// strict total order the fast algorithms use, so all three return the same unique tree
/// whenever the squared lengths are computed exactly (e.g. on integer grids).
///
/// O(n²) time, O(n) memory. Edges are sorted by (length, a, b) with `a < b`.
///
/// # Panics
/// If there are more than `u32::MAX` points.
pub fn brute_force_prim<const D: usize>(points: &[Point<D>]) -> Vec<Edge> {
    let n = points.len();
    assert_indexable(n);
    if n < 2 {
        return Vec::new();
    }
    // best[v]: the smallest key of an edge from v to the tree, for v not yet in the tree.
    let mut best = vec![u128::MAX; n];
    let mut in_tree = vec![false; n];
    let mut pairs = Vec::with_capacity(n - 1);
    let mut current = 0usize;
    in_tree[0] = true;
    for _ in 1..n {
        let p = &points[current];
        let mut next = usize::MAX;
        let mut next_key = u128::MAX;
        for v in 0..n {
            if in_tree[v] {
                continue;
            }
            let key = edge_key(dist2(p, &points[v]), current as u32, v as u32);
            if key < best[v] {
                best[v] = key;
            }
            if best[v] < next_key || next == usize::MAX {
                next_key = best[v];
                next = v;
            }
        }
        in_tree[next] = true;
        pairs.push(key_pair(next_key));
        current = next;
    }
    finish_edges(points, pairs.into_iter())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn prim_empty_single_two() {
        assert!(brute_force_prim::<2>(&[]).is_empty());
        assert!(brute_force_prim(&[[1.0, 2.0]]).is_empty());
        let e = brute_force_prim(&[[0.0, 0.0, 0.0], [0.0, 3.0, 4.0]]);
        assert_eq!(
            e,
            vec![Edge {
                a: 0,
                b: 1,
                length: 5.0
            }]
        );
    }

    #[test]
    fn prim_square_tie_break_prefers_small_indices() {
        // Unit square 0-1-2-3 around: four equal sides; the tie-break drops (2, 3).
        let e = brute_force_prim(&[[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 1.0]]);
        let pairs: Vec<(u32, u32)> = e.iter().map(|e| (e.a, e.b)).collect();
        assert_eq!(pairs, vec![(0, 1), (0, 3), (1, 2)]);
    }

    #[test]
    fn prim_duplicates_hang_off_smallest_index() {
        let e = brute_force_prim(&[[5.0], [0.0], [5.0], [5.0]]);
        let pairs: Vec<(u32, u32)> = e.iter().map(|e| (e.a, e.b)).collect();
        assert_eq!(pairs, vec![(0, 2), (0, 3), (0, 1)]);
    }
}
