//! The parts of a cloud at a link length: single linkage, i.e. the EMST cut at longer edges.

use super::union_find::UnionFind;
use super::Emst;
use crate::point::{Point, Real};

/// The pieces of `points` when points closer than `link` (inclusive) are joined: the
/// components of the EMST cut at longer edges. Largest first; pieces of equal size by their
/// smallest index. Each piece lists its point indices ascending.
///
/// Used by the outlier step (small pieces are stray points) and by the reconstruction (a
/// cloud that falls apart, `--component K`).
///
/// # Algorithm
/// [`Emst::new`], then a union–find over the edges no longer than `link`: O(n log n). Two
/// points lie in one piece exactly when some chain of points with steps ≤ `link` joins them,
/// and the EMST holds such a chain whenever one exists (its path between them has the
/// smallest largest edge).
pub fn components<const D: usize>(points: &[Point<D>], link: Real) -> Vec<Vec<u32>> {
    let n = points.len();
    let emst = Emst::new(points);
    let mut sets = UnionFind::new(n);
    for e in emst.edges().iter().filter(|e| e.length <= link) {
        sets.union(e.a, e.b);
    }
    // Pieces numbered by their first (smallest) point; a stable sort by size then gives the
    // documented order.
    let mut piece_of_root = vec![u32::MAX; n];
    let mut pieces: Vec<Vec<u32>> = Vec::new();
    for i in 0..n as u32 {
        let root = sets.find(i) as usize;
        if piece_of_root[root] == u32::MAX {
            piece_of_root[root] = pieces.len() as u32;
            pieces.push(Vec::new());
        }
        pieces[piece_of_root[root] as usize].push(i);
    }
    pieces.sort_by_key(|p| std::cmp::Reverse(p.len()));
    pieces
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Brute force: flood fill over all pairs within `link`.
    fn oracle(points: &[[Real; 2]], link: Real) -> Vec<Vec<u32>> {
        let n = points.len();
        let mut seen = vec![false; n];
        let mut pieces = Vec::new();
        for s in 0..n {
            if seen[s] {
                continue;
            }
            seen[s] = true;
            let mut piece = vec![s as u32];
            let mut stack = vec![s];
            while let Some(i) = stack.pop() {
                for j in 0..n {
                    if !seen[j] && crate::point::dist(&points[i], &points[j]) <= link {
                        seen[j] = true;
                        piece.push(j as u32);
                        stack.push(j);
                    }
                }
            }
            piece.sort_unstable();
            pieces.push(piece);
        }
        pieces.sort_by_key(|p| std::cmp::Reverse(p.len()));
        pieces
    }

    #[test]
    fn matches_flood_fill_on_seeded_grids_with_ties() {
        let mut rng = crate::rng::Rng::new(11);
        for trial in 0..20 {
            // Integer coordinates: many equal distances, and links exactly at them.
            let n = 5 + trial * 7;
            let pts: Vec<[Real; 2]> = (0..n)
                .map(|_| [(rng.next_u64() % 12) as Real, (rng.next_u64() % 12) as Real])
                .collect();
            for link in [0.0, 1.0, 1.5, 2.0, 3.0] {
                assert_eq!(
                    components(&pts, link),
                    oracle(&pts, link),
                    "trial {trial} link {link}"
                );
            }
        }
    }

    #[test]
    fn empty_single_and_separate() {
        assert!(components::<2>(&[], 1.0).is_empty());
        assert_eq!(components(&[[0.0, 0.0]], 1.0), vec![vec![0]]);
        let pts = [
            [0.0, 0.0],
            [10.0, 0.0],
            [0.5, 0.0],
            [10.5, 0.0],
            [20.0, 0.0],
        ];
        assert_eq!(components(&pts, 1.0), vec![vec![0, 2], vec![1, 3], vec![4]]);
    }
}
