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

/// The points the medians below are taken over: about `max_queries` of them chosen by a hash
/// of their coordinates ([`crate::subset::hash_sample`], so the choice does not depend on the
/// order of the points), or all of them when there are not more.
fn query_points<const D: usize>(points: &[Point<D>], max_queries: usize) -> Vec<u32> {
    match crate::subset::hash_sample(points, max_queries.max(1)) {
        Some(chosen) if !chosen.is_empty() => chosen,
        _ => (0..points.len() as u32).collect(),
    }
}

/// Median over (a deterministic, order-independent subsample of about `max_queries`) points
/// of the distance to their `k`-th nearest *other* point. Used for the automatic defaults
/// (docs/METHOD.md §3.1).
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
    let mut d: Vec<Real> = query_points(points, max_queries)
        .into_par_iter()
        .map(|i| {
            let i = i as usize;
            let nn = index.nearest(&points[i], k + 1);
            nn.last().map(|x| x.1.sqrt()).unwrap_or(0.0)
        })
        .collect();
    let mid = d.len() / 2;
    d.select_nth_unstable_by(mid, |a, b| a.total_cmp(b));
    d[mid]
}

/// Most points one query of [`median_nearest_distance`]'s sweep may look at before the sweep
/// gives way to a kd-tree: only a cloud whose points crowd one value of the sweep axis (a
/// slab across it) comes near it.
const SWEEP_BUDGET: usize = 4096;

/// [`median_kth_neighbour_distance`] for `k = 1` (the spacing), over the same subsample of
/// about `max_queries` points, without indexing the whole cloud: the points bucketed into
/// slabs across their widest axis (a counting sort, about 4 points a slab), each
/// query's nearest other point found by scanning slabs outwards from its own until the gap
/// along that axis exceeds the nearest distance so far. Exact, like the kd-tree query; the
/// buckets cost a small share of building the tree over 10⁶ points (0.24 s), and the queries
/// are few. When a query would look at more than 4,096 points (a cloud crowded in
/// one slab across that axis) the kd-tree answers instead.
pub fn median_nearest_distance<const D: usize>(points: &[Point<D>], max_queries: usize) -> Real {
    use rayon::prelude::*;
    let n = points.len();
    if n < 2 {
        return 0.0;
    }
    let Some(bbox) = crate::point::Aabb::of(points) else {
        return 0.0;
    };
    let axis = (0..D)
        .max_by(|&a, &b| {
            (bbox.max[a] - bbox.min[a])
                .total_cmp(&(bbox.max[b] - bbox.min[b]))
                .then(b.cmp(&a))
        })
        .unwrap_or(0);
    let (lo, extent) = (bbox.min[axis], bbox.max[axis] - bbox.min[axis]);
    if extent.is_nan() || extent <= 0.0 {
        // Every point in one place.
        return 0.0;
    }
    let slabs = (n / SLAB_POINTS).clamp(1, u32::MAX as usize - 1);
    let width = extent / slabs as Real;
    let slab_of = |x: Real| (((x - lo) / width) as usize).min(slabs - 1);
    // Counting sort: each point with its coordinates, slab after slab (in input order within
    // a slab), so that a scan reads memory in order.
    let mut starts = vec![0u32; slabs + 1];
    for p in points {
        starts[slab_of(p[axis]) + 1] += 1;
    }
    for b in 0..slabs {
        starts[b + 1] += starts[b];
    }
    let mut fill = starts.clone();
    let mut bucketed: Vec<(Point<D>, u32)> = vec![([0.0; D], 0); n];
    for (i, p) in points.iter().enumerate() {
        let b = slab_of(p[axis]);
        bucketed[fill[b] as usize] = (*p, i as u32);
        fill[b] += 1;
    }
    drop(fill);
    let slab = |b: usize| &bucketed[starts[b] as usize..starts[b + 1] as usize];
    let nearest = |i: usize| -> Option<Real> {
        let q = &points[i];
        let x = q[axis];
        let home = slab_of(x);
        let mut best = Real::INFINITY;
        let mut seen = 0usize;
        let mut scan = |b: usize, best: &mut Real| -> bool {
            let part = slab(b);
            seen += part.len();
            for (p, j) in part {
                if *j as usize != i {
                    *best = best.min(crate::point::dist2(q, p));
                }
            }
            seen <= SWEEP_BUDGET
        };
        if !scan(home, &mut best) {
            return None;
        }
        // Outwards on both sides; a slab whose near face is at least the nearest distance
        // away (and every slab beyond it) holds nothing nearer.
        let (mut right, mut left) = (home + 1, home);
        loop {
            let gap_right = (right < slabs).then_some(lo + right as Real * width - x);
            let gap_left = (left > 0).then_some(x - (lo + left as Real * width));
            let open = |g: Option<Real>| g.filter(|&g| g.max(0.0).powi(2) < best);
            match (open(gap_right), open(gap_left)) {
                (None, None) => break,
                (Some(gr), gl) if gl.is_none_or(|gl| gr <= gl) => {
                    if !scan(right, &mut best) {
                        return None;
                    }
                    right += 1;
                }
                _ => {
                    left -= 1;
                    if !scan(left, &mut best) {
                        return None;
                    }
                }
            }
        }
        Some(best.sqrt())
    };
    let swept: Option<Vec<Real>> = query_points(points, max_queries)
        .into_par_iter()
        .map(|i| nearest(i as usize))
        .collect();
    match swept {
        Some(mut d) => {
            let mid = d.len() / 2;
            d.select_nth_unstable_by(mid, |a, b| a.total_cmp(b));
            d[mid]
        }
        None => {
            drop(bucketed);
            match NeighbourIndex::new(points) {
                Ok(index) => median_kth_neighbour_distance(&index, points, 1, max_queries),
                Err(_) => 0.0,
            }
        }
    }
}

/// Points per slab of [`median_nearest_distance`] on average.
const SLAB_POINTS: usize = 4;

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

    /// The sweep's spacing against the kd-tree's (itself checked against brute force above),
    /// on clouds with ties, duplicates, a crowded slab (the fallback) and a subsample.
    #[test]
    fn sweep_spacing_equals_the_kd_tree_spacing() {
        let mut rng = Rng::new(7);
        let grid: Vec<[Real; 2]> = (0..3000)
            .map(|_| [rng.below(40) as Real * 0.5, rng.below(40) as Real * 0.25])
            .collect();
        let uniform: Vec<[Real; 2]> = (0..5000)
            .map(|_| [rng.uniform() * 10.0, rng.uniform()])
            .collect();
        let mut slab: Vec<[Real; 2]> = (0..20_000)
            .map(|_| [rng.below(2) as Real, rng.uniform() * 100.0])
            .collect();
        slab.push([50.0, 0.0]);
        let pair: Vec<[Real; 2]> = vec![[0.0, 0.0], [3.0, 4.0]];
        let same: Vec<[Real; 2]> = vec![[1.0, 1.0]; 10];
        for (name, pts) in [
            ("grid", &grid),
            ("uniform", &uniform),
            ("slab", &slab),
            ("pair", &pair),
            ("same", &same),
        ] {
            let index = NeighbourIndex::new(pts).unwrap();
            for queries in [20_000, 700] {
                let want = median_kth_neighbour_distance(&index, pts, 1, queries);
                let got = median_nearest_distance(pts, queries);
                assert_eq!(got, want, "{name}, {queries} queries");
            }
        }
        let tube: Vec<[Real; 3]> = (0..4000)
            .map(|_| {
                let t = rng.uniform() * 20.0;
                [t.cos(), t.sin(), 0.1 * t + 0.05 * rng.uniform()]
            })
            .collect();
        let index = NeighbourIndex::new(&tube).unwrap();
        assert_eq!(
            median_nearest_distance(&tube, 20_000),
            median_kth_neighbour_distance(&index, &tube, 1, 20_000)
        );
        assert_eq!(median_nearest_distance::<2>(&[], 10), 0.0);
        assert_eq!(median_nearest_distance(&[[1.0, 2.0]], 10), 0.0);
    }
}
