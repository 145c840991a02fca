//! Neighbour queries (k nearest, within a radius) over a fixed cloud, on kiddo's immutable
//! kd-tree. Built once per pass; queries allocate nothing when visited with a callback.

use crate::error::Error;
use crate::point::{Point, Real};
use kiddo::{ImmutableKdTree, SquaredEuclidean};
use std::num::NonZero;

/// A kd-tree over a fixed set of points.
pub struct NeighbourIndex<const D: usize> {
    tree: ImmutableKdTree<Real, D>,
    len: usize,
}

impl<const D: usize> NeighbourIndex<D> {
    /// Builds the index over `points` (finite coordinates; validated upstream).
    ///
    /// # Errors
    /// When the kd-tree cannot be built (more than `u32::MAX` points).
    pub fn new(points: &[Point<D>]) -> Result<Self, Error> {
        let tree =
            ImmutableKdTree::new_from_slice(points).map_err(|e| Error::InvalidParameter {
                name: "points",
                value: points.len().to_string(),
                reason: format!("cannot index the cloud: {e}"),
            })?;
        Ok(NeighbourIndex {
            tree,
            len: points.len(),
        })
    }

    /// Number of indexed points.
    pub fn len(&self) -> usize {
        self.len
    }

    /// Whether the index is empty.
    pub fn is_empty(&self) -> bool {
        self.len == 0
    }

    /// Calls `f(index, squared distance)` for every point within distance `radius` of `q`
    /// (boundary inclusive), in no particular order.
    pub fn for_each_within(&self, q: &Point<D>, radius: Real, mut f: impl FnMut(usize, Real)) {
        if self.len == 0 {
            return;
        }
        self.tree
            .query(q)
            .within::<SquaredEuclidean<Real>>(radius * radius)
            .unsorted()
            .visit(|r| f(r.item as usize, r.distance));
    }

    /// The nearest point of `q` as `(index, squared distance)`, without allocating.
    pub fn nearest_one(&self, q: &Point<D>) -> Option<(usize, Real)> {
        if self.len == 0 {
            return None;
        }
        let r = self
            .tree
            .query(q)
            .nearest_one::<SquaredEuclidean<Real>>()
            .execute();
        Some((r.item as usize, r.distance))
    }

    /// The `k` nearest points of `q` as `(index, squared distance)`, nearest first.
    pub fn nearest(&self, q: &Point<D>, k: usize) -> Vec<(usize, Real)> {
        let Some(k) = NonZero::new(k.min(self.len)) else {
            return Vec::new();
        };
        self.tree
            .query(q)
            .nearest_n::<SquaredEuclidean<Real>>(k)
            .execute()
            .into_iter()
            .map(|r| (r.item as usize, r.distance))
            .collect()
    }
}

/// Median over (a deterministic subsample of at most `max_queries`) points of the distance to
/// their `k`-th nearest *other* point. Used for the automatic defaults (docs/METHOD.md §3.1).
pub fn median_kth_neighbour_distance<const D: usize>(
    index: &NeighbourIndex<D>,
    points: &[Point<D>],
    k: usize,
    max_queries: usize,
) -> Real {
    use rayon::prelude::*;
    if points.len() < 2 {
        return 0.0;
    }
    let stride = points.len().div_ceil(max_queries.max(1)).max(1);
    let mut d: Vec<Real> = (0..points.len())
        .into_par_iter()
        .step_by(stride)
        .map(|i| {
            let nn = index.nearest(&points[i], k + 1);
            nn.last().map(|x| x.1.sqrt()).unwrap_or(0.0)
        })
        .collect();
    let mid = d.len() / 2;
    d.select_nth_unstable_by(mid, |a, b| a.total_cmp(b));
    d[mid]
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::point::dist2;
    use crate::rng::Rng;

    #[test]
    fn empty_index_answers_nothing() {
        let idx = NeighbourIndex::<2>::new(&[]).unwrap();
        assert!(idx.nearest(&[0.0, 0.0], 3).is_empty());
        let mut n = 0;
        idx.for_each_within(&[0.0, 0.0], 1.0, |_, _| n += 1);
        assert_eq!(n, 0);
    }

    #[test]
    fn within_and_nearest_match_brute_force_with_duplicates_and_ties() {
        let mut rng = Rng::new(42);
        let mut pts: Vec<[Real; 3]> = (0..2000)
            .map(|_| {
                [
                    rng.below(10) as Real,
                    rng.below(10) as Real,
                    rng.below(3) as Real,
                ]
            })
            .collect();
        pts.extend(vec![[0.5, 0.5, 0.5]; 100]);
        let idx = NeighbourIndex::new(&pts).unwrap();
        for q in 0..50 {
            let c = pts[rng.below(pts.len())];
            let r = 1.0 + (q % 3) as Real;
            let mut got = Vec::new();
            idx.for_each_within(&c, r, |j, _| got.push(j));
            got.sort();
            let want: Vec<usize> = (0..pts.len())
                .filter(|&j| dist2(&pts[j], &c) <= r * r)
                .collect();
            assert_eq!(got, want);
            let nn = idx.nearest(&c, 7);
            let mut all: Vec<Real> = pts.iter().map(|p| dist2(p, &c)).collect();
            all.sort_by(|a, b| a.total_cmp(b));
            let got_d: Vec<Real> = nn.iter().map(|x| x.1).collect();
            assert_eq!(got_d, all[..7].to_vec());
        }
    }
}
