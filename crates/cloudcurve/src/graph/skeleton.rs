//! The skeleton of a part of the thin cloud: nodes about `ρ` apart, joined by their EMST
//! with the cloud's loops closed.

use crate::emst::Emst;
use crate::error::Result;
use crate::neighbours::NeighbourIndex;
use crate::point::{dist, dot, normalize, sub, Point, Real};
use crate::subset::coordinate_hash;
use std::collections::{BinaryHeap, HashMap};

/// How many times the loop-closing distance a free end looks ahead for a node to join.
pub(crate) const BRIDGE: Real = 2.0;

/// Share of the median node's thin points below which a free end is not bridged.
pub(crate) const BRIDGE_SHARE: Real = 0.2;

/// Largest angle, in degrees, between a free end's direction and the node it joins.
pub(crate) const BRIDGE_DEGREES: Real = 30.0;

/// A skeleton: nodes (cluster means of thin points) and undirected edges between them.
#[derive(Debug, Clone)]
pub(crate) struct Skeleton<const D: usize> {
    /// Node positions: the mean of the node's thin points.
    pub(crate) positions: Vec<Point<D>>,
    /// The thin points of each node (indices into the points given to [`Skeleton::build`]).
    pub(crate) members: Vec<Vec<u32>>,
    /// For each node, its neighbours (sorted, no duplicates).
    pub(crate) adjacency: Vec<Vec<u32>>,
}

impl<const D: usize> Skeleton<D> {
    /// Clusters `points` into nodes of radius `rho` and joins them.
    ///
    /// # Algorithm
    /// 1. Points in ascending order of their coordinate hash (so the result does not depend on
    ///    their order) seed a node each unless already taken; a seed takes every free point
    ///    within `rho`. A node's position is the mean of its points.
    /// 2. The nodes are joined by their EMST.
    /// 3. Loops: the pairs of nodes closer than `link` that are not joined are taken shortest
    ///    first, and one is joined when the skeleton's path between them is longer than
    ///    `detour` (the pair lies across the seam of a loop the tree had to cut open).
    /// 4. Gaps: a free end of a branch at least `min_branch` long (not a spur), holding at
    ///    least [`BRIDGE_SHARE`] of the median node's thin points, is joined to its next node
    ///    ahead (within [`BRIDGE`] × `link`, less than [`BRIDGE_DEGREES`] off its direction)
    ///    when that node is more than `detour` away along the skeleton and thin points lie
    ///    within `2 rho` all along the gap. Where a loop's seam falls in the smeared blob of a
    ///    junction, the blob's nodes can lie further than `link` from the cut end.
    pub(crate) fn build(
        points: &[Point<D>],
        rho: Real,
        link: Real,
        detour: Real,
        min_branch: Real,
    ) -> Result<Self> {
        let n = points.len();
        let index = NeighbourIndex::new(points)?;
        let mut order: Vec<u32> = (0..n as u32).collect();
        order.sort_by_key(|&i| (coordinate_hash(&points[i as usize]), i));
        let mut node_of = vec![u32::MAX; n];
        let mut members: Vec<Vec<u32>> = Vec::new();
        for &s in &order {
            if node_of[s as usize] != u32::MAX {
                continue;
            }
            let id = members.len() as u32;
            let mut m = Vec::new();
            index.for_each_within(&points[s as usize], rho, |j, _| {
                if node_of[j] == u32::MAX {
                    node_of[j] = id;
                    m.push(j as u32);
                }
            });
            m.sort_unstable();
            members.push(m);
        }
        let positions: Vec<Point<D>> = members
            .iter()
            .map(|m| {
                let k = m.len() as Real;
                let mut c = [0.0; D];
                for &i in m {
                    for d in 0..D {
                        c[d] += points[i as usize][d] / k;
                    }
                }
                c
            })
            .collect();
        let mut adjacency = vec![Vec::new(); positions.len()];
        if positions.len() > 1 {
            let emst = Emst::new(&positions);
            for e in emst.edges() {
                adjacency[e.a as usize].push(e.b);
                adjacency[e.b as usize].push(e.a);
            }
        }
        let mut skel = Skeleton {
            positions,
            members,
            adjacency,
        };
        skel.close_loops(link, detour)?;
        skel.bridge_leaves(&index, rho, BRIDGE * link, detour, min_branch)?;
        for a in &mut skel.adjacency {
            a.sort_unstable();
            a.dedup();
        }
        Ok(skel)
    }

    fn bridge_leaves(
        &mut self,
        points: &NeighbourIndex<D>,
        rho: Real,
        reach: Real,
        detour: Real,
        min_branch: Real,
    ) -> Result<()> {
        let m = self.positions.len();
        if m < 3 {
            return Ok(());
        }
        let typical = crate::stats::median_or(
            &self
                .members
                .iter()
                .map(|x| x.len() as Real)
                .collect::<Vec<_>>(),
            1.0,
        );
        // The band goes on across the gap: thin points within `2 rho` all along it.
        let filled = |a: &Point<D>, b: &Point<D>| {
            let steps = (dist(a, b) / rho).ceil().max(1.0) as usize;
            (1..steps).all(|k| {
                let q = crate::point::lerp(a, b, k as Real / steps as Real);
                points
                    .nearest_one(&q)
                    .is_some_and(|(_, d2)| d2 <= 4.0 * rho * rho)
            })
        };
        let index = NeighbourIndex::new(&self.positions)?;
        let cos_max = BRIDGE_DEGREES.to_radians().cos();
        let mut links: Vec<(u32, u32)> = Vec::new();
        for leaf in 0..m {
            // Free ends of stray points (sparse nodes) are not bridged.
            if self.adjacency[leaf].len() != 1
                || (self.members[leaf].len() as Real) < BRIDGE_SHARE * typical
            {
                continue;
            }
            // Outward direction: from the node about `reach / 2` back along the path.
            let mut prev = leaf;
            let mut cur = self.adjacency[leaf][0] as usize;
            while dist(&self.positions[cur], &self.positions[leaf]) < 0.5 * reach
                && self.adjacency[cur].len() == 2
            {
                let next = self.adjacency[cur]
                    .iter()
                    .map(|&x| x as usize)
                    .find(|&x| x != prev)
                    .unwrap_or(prev);
                prev = cur;
                cur = next;
            }
            let Some(out) = normalize(&sub(&self.positions[leaf], &self.positions[cur])) else {
                continue;
            };
            // A spur (a short branch to a junction) is no end to bridge from.
            let (mut p, mut c, mut length) = (leaf, self.adjacency[leaf][0] as usize, 0.0);
            loop {
                length += dist(&self.positions[p], &self.positions[c]);
                if length >= min_branch || self.adjacency[c].len() != 2 {
                    break;
                }
                let next = self.adjacency[c]
                    .iter()
                    .map(|&x| x as usize)
                    .find(|&x| x != p)
                    .unwrap_or(p);
                p = c;
                c = next;
            }
            if length < min_branch {
                continue;
            }
            let mut best: Option<(Real, usize)> = None;
            index.for_each_within(&self.positions[leaf], reach, |j, d2| {
                if j == leaf {
                    return;
                }
                let v = sub(&self.positions[j], &self.positions[leaf]);
                let d = d2.sqrt();
                if d > 0.0 && dot(&v, &out) >= cos_max * d && best.is_none_or(|b| (d, j) < b) {
                    best = Some((d, j));
                }
            });
            if let Some((_, j)) = best {
                if filled(&self.positions[leaf], &self.positions[j])
                    && self.path_longer_than(leaf, j, detour)
                {
                    links.push((leaf as u32, j as u32));
                }
            }
        }
        for (a, b) in links {
            self.adjacency[a as usize].push(b);
            self.adjacency[b as usize].push(a);
        }
        Ok(())
    }

    fn close_loops(&mut self, link: Real, detour: Real) -> Result<()> {
        let m = self.positions.len();
        if m < 3 {
            return Ok(());
        }
        let index = NeighbourIndex::new(&self.positions)?;
        let mut pairs: Vec<(Real, u32, u32)> = Vec::new();
        for i in 0..m {
            index.for_each_within(&self.positions[i], link, |j, d2| {
                if j > i && !self.adjacency[i].contains(&(j as u32)) {
                    pairs.push((d2.sqrt(), i as u32, j as u32));
                }
            });
        }
        pairs.sort_by(|a, b| a.0.total_cmp(&b.0).then(a.1.cmp(&b.1)).then(a.2.cmp(&b.2)));
        for (_, i, j) in pairs {
            if self.path_longer_than(i as usize, j as usize, detour) {
                self.adjacency[i as usize].push(j);
                self.adjacency[j as usize].push(i);
            }
        }
        Ok(())
    }

    /// Whether the shortest path from `a` to `b` along the skeleton is longer than `limit`
    /// (Dijkstra, stopped at `limit`).
    fn path_longer_than(&self, a: usize, b: usize, limit: Real) -> bool {
        #[derive(PartialEq)]
        struct Item(Real, usize);
        impl Eq for Item {}
        impl PartialOrd for Item {
            fn partial_cmp(&self, o: &Self) -> Option<std::cmp::Ordering> {
                Some(self.cmp(o))
            }
        }
        impl Ord for Item {
            fn cmp(&self, o: &Self) -> std::cmp::Ordering {
                o.0.total_cmp(&self.0).then(o.1.cmp(&self.1))
            }
        }
        let mut best: HashMap<usize, Real> = HashMap::new();
        let mut heap = BinaryHeap::new();
        best.insert(a, 0.0);
        heap.push(Item(0.0, a));
        while let Some(Item(d, u)) = heap.pop() {
            if u == b {
                return false;
            }
            if d > best[&u] {
                continue;
            }
            for &v in &self.adjacency[u] {
                let nd = d + dist(&self.positions[u], &self.positions[v as usize]);
                if nd > limit {
                    continue;
                }
                let e = best.entry(v as usize).or_insert(Real::INFINITY);
                if nd < *e {
                    *e = nd;
                    heap.push(Item(nd, v as usize));
                }
            }
        }
        true
    }

    /// Number of nodes.
    pub(crate) fn len(&self) -> usize {
        self.positions.len()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_line_is_a_path_and_a_circle_a_cycle() {
        let line: Vec<[Real; 2]> = (0..200).map(|i| [i as Real * 0.05, 0.0]).collect();
        let s = Skeleton::build(&line, 0.25, 0.75, 2.0, 0.5).unwrap();
        assert!(s.adjacency.iter().all(|a| a.len() <= 2));
        assert_eq!(s.adjacency.iter().filter(|a| a.len() == 1).count(), 2);
        let circle: Vec<[Real; 2]> = (0..400)
            .map(|i| {
                let t = i as Real / 400.0 * std::f64::consts::TAU;
                [3.0 * t.cos(), 3.0 * t.sin()]
            })
            .collect();
        let s = Skeleton::build(&circle, 0.25, 0.75, 2.0, 0.5).unwrap();
        assert!(s.len() > 20);
        assert!(
            s.adjacency.iter().all(|a| a.len() == 2),
            "{:?}",
            s.adjacency
        );
    }
}
