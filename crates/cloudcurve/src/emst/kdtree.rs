//! A compact kd-tree for the Borůvka EMST: points permuted into tree order, one node per
//! contiguous range, tight bounding boxes per node.
//!
//! Nodes are stored in pre-order with both children of a node allocated next to each other
//! (`right = left + 1`), so every child has a larger index than its parent and a reverse
//! sweep over the node array visits children before parents (used to refresh the per-node
//! component labels each Borůvka round).

use crate::point::{Point, Real};

/// Largest number of points in a leaf.
pub(crate) const LEAF_SIZE: usize = 8;

/// One node: a range of tree-ordered points and their bounding box.
#[derive(Debug, Clone)]
pub(crate) struct Node<const D: usize> {
    /// Smallest coordinate on each axis over the node's points.
    pub(crate) lo: Point<D>,
    /// Largest coordinate on each axis over the node's points.
    pub(crate) hi: Point<D>,
    /// First point (tree order).
    pub(crate) start: u32,
    /// One past the last point (tree order).
    pub(crate) end: u32,
    /// Index of the left child (the right child is `left + 1`); `0` for a leaf.
    pub(crate) left: u32,
}

impl<const D: usize> Node<D> {
    /// Whether the node has no children.
    #[inline]
    pub(crate) fn is_leaf(&self) -> bool {
        self.left == 0
    }

    /// Squared distance from `q` to the node's box; never larger than the computed
    /// [`dist2`](crate::point::dist2) from `q` to any point in the node, because floating-point
    /// subtraction, squaring and summation are monotone.
    #[inline]
    pub(crate) fn min_dist2(&self, q: &Point<D>) -> Real {
        let mut s = 0.0;
        for k in 0..D {
            let d = if q[k] < self.lo[k] {
                self.lo[k] - q[k]
            } else if q[k] > self.hi[k] {
                q[k] - self.hi[k]
            } else {
                0.0
            };
            s += d * d;
        }
        s
    }
}

/// The tree: points in tree order, their original indices, and the nodes (root at 0).
#[derive(Debug, Clone)]
pub(crate) struct KdTree<const D: usize> {
    /// Points permuted into tree order.
    pub(crate) points: Vec<Point<D>>,
    /// `index[t]` is the input index of tree point `t`.
    pub(crate) index: Vec<u32>,
    /// Nodes in pre-order, root first.
    pub(crate) nodes: Vec<Node<D>>,
}

impl<const D: usize> KdTree<D> {
    /// Builds the tree by median splits on the widest axis of each node's points.
    /// O(n log n) time (the top levels in parallel), O(n) memory. Requires `D >= 1` and
    /// `points.len() <= u32::MAX`.
    pub(crate) fn build(points: &[Point<D>]) -> KdTree<D> {
        let n = points.len();
        let mut perm: Vec<u32> = (0..n as u32).collect();
        let mut nodes = Vec::with_capacity(2 * n.div_ceil(LEAF_SIZE) + 1);
        if n > 0 {
            // The shape depends on n only (splits at the middle of each range), so it is laid
            // out first and the points are then partitioned into it in parallel.
            nodes.push(Node {
                lo: [0.0; D],
                hi: [0.0; D],
                start: 0,
                end: n as u32,
                left: 0,
            });
            Self::shape(&mut nodes, 0);
            Self::partition(points, &mut perm, &nodes, 0);
            for k in (0..nodes.len()).rev() {
                let node = &nodes[k];
                let (lo, hi) = if node.is_leaf() {
                    bounds(points, &perm[node.start as usize..node.end as usize])
                } else {
                    let (l, r) = (&nodes[node.left as usize], &nodes[node.left as usize + 1]);
                    (
                        std::array::from_fn(|d| l.lo[d].min(r.lo[d])),
                        std::array::from_fn(|d| l.hi[d].max(r.hi[d])),
                    )
                };
                nodes[k].lo = lo;
                nodes[k].hi = hi;
            }
        }
        let tree_points = perm.iter().map(|&i| points[i as usize]).collect();
        KdTree {
            points: tree_points,
            index: perm,
            nodes,
        }
    }

    /// Splits node `k` and its descendants at the middle of their ranges.
    fn shape(nodes: &mut Vec<Node<D>>, k: usize) {
        let (start, end) = (nodes[k].start, nodes[k].end);
        if (end - start) as usize <= LEAF_SIZE {
            return;
        }
        let mid = start + (end - start) / 2;
        let left = nodes.len();
        nodes[k].left = left as u32;
        for (start, end) in [(start, mid), (mid, end)] {
            nodes.push(Node {
                lo: [0.0; D],
                hi: [0.0; D],
                start,
                end,
                left: 0,
            });
        }
        Self::shape(nodes, left);
        Self::shape(nodes, left + 1);
    }

    /// Permutes `perm` (the range of node `k`) so that each child gets the points below,
    /// respectively above, the median on the widest axis of the range's bounding box.
    fn partition(points: &[Point<D>], perm: &mut [u32], nodes: &[Node<D>], k: usize) {
        let node = &nodes[k];
        if node.is_leaf() {
            return;
        }
        let (lo, hi) = bounds(points, perm);
        let axis = widest_axis(&lo, &hi);
        let mid = perm.len() / 2;
        perm.select_nth_unstable_by(mid, |&i, &j| {
            points[i as usize][axis].total_cmp(&points[j as usize][axis])
        });
        let (below, above) = perm.split_at_mut(mid);
        let left = node.left as usize;
        if below.len() >= 16 * 1024 {
            rayon::join(
                || Self::partition(points, below, nodes, left),
                || Self::partition(points, above, nodes, left + 1),
            );
        } else {
            Self::partition(points, below, nodes, left);
            Self::partition(points, above, nodes, left + 1);
        }
    }

    /// Depth of the tree (a root-only tree has depth 1).
    #[cfg(test)]
    pub(crate) fn depth(&self) -> usize {
        fn go<const D: usize>(t: &KdTree<D>, i: usize) -> usize {
            let n = &t.nodes[i];
            if n.is_leaf() {
                1
            } else {
                1 + go(t, n.left as usize).max(go(t, n.left as usize + 1))
            }
        }
        if self.nodes.is_empty() {
            0
        } else {
            go(self, 0)
        }
    }
}

/// Bounding box of the points `perm` refers to (`perm` not empty).
fn bounds<const D: usize>(points: &[Point<D>], perm: &[u32]) -> (Point<D>, Point<D>) {
    let mut lo = points[perm[0] as usize];
    let mut hi = lo;
    for &i in &perm[1..] {
        let p = &points[i as usize];
        for k in 0..D {
            lo[k] = lo[k].min(p[k]);
            hi[k] = hi[k].max(p[k]);
        }
    }
    (lo, hi)
}

/// The axis along which the box `lo`–`hi` is widest (the first of equally wide ones).
pub(crate) fn widest_axis<const D: usize>(lo: &Point<D>, hi: &Point<D>) -> usize {
    let mut axis = 0;
    for d in 1..D {
        if hi[d] - lo[d] > hi[axis] - lo[axis] {
            axis = d;
        }
    }
    axis
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::point::dist2;
    use crate::rng::Rng;

    #[test]
    fn empty_tree_has_no_nodes() {
        let t = KdTree::<3>::build(&[]);
        assert!(t.nodes.is_empty() && t.points.is_empty());
    }

    #[test]
    fn all_identical_points_split_by_count() {
        let pts = vec![[1.0, 2.0]; 1000];
        let t = KdTree::build(&pts);
        assert!(t.depth() <= 10);
        assert!(t.nodes.iter().all(|n| n.min_dist2(&[1.0, 2.0]) == 0.0));
    }

    #[test]
    fn nodes_partition_points_and_boxes_are_tight() {
        let mut rng = Rng::new(7);
        let pts: Vec<[Real; 3]> = (0..777)
            .map(|_| [rng.uniform(), rng.uniform(), rng.normal()])
            .collect();
        let t = KdTree::build(&pts);
        let mut seen = t.index.clone();
        seen.sort_unstable();
        assert!(seen.iter().enumerate().all(|(i, &s)| s as usize == i));
        for (t_i, &i) in t.index.iter().enumerate() {
            assert_eq!(t.points[t_i], pts[i as usize]);
        }
        for (i, n) in t.nodes.iter().enumerate() {
            if n.is_leaf() {
                assert!((n.end - n.start) as usize <= LEAF_SIZE);
            } else {
                let (l, r) = (&t.nodes[n.left as usize], &t.nodes[n.left as usize + 1]);
                assert!(n.left as usize > i);
                assert_eq!(
                    (l.start, l.end, r.start, r.end),
                    (n.start, l.end, l.end, n.end)
                );
            }
            let q = [0.3, -0.2, 5.0];
            for p in &t.points[n.start as usize..n.end as usize] {
                assert!(n.min_dist2(&q) <= dist2(&q, p));
                for k in 0..3 {
                    assert!(n.lo[k] <= p[k] && p[k] <= n.hi[k]);
                }
            }
        }
    }
}
