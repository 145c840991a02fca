//! A bounding-volume hierarchy over the segments of a polyline: exact point-to-polyline
//! distance and box-overlap queries.

use rayon::prelude::*;

use crate::point::{point_segment_distance2, Point, Real};

/// Segments per leaf.
const LEAF_SIZE: usize = 8;
const NO_CHILD: u32 = u32::MAX;
/// Entries of a query's stack: at most the depth of the tree plus one (see
/// [`PolylineIndex::closest`]).
const STACK: usize = 66;

#[derive(Debug, Clone)]
struct Node<const D: usize> {
    lo: Point<D>,
    hi: Point<D>,
    start: u32,
    end: u32,
    left: u32,
    right: u32,
}

/// The closest point of a polyline to a query point.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Closest {
    /// Euclidean distance from the query to the polyline.
    pub distance: Real,
    /// Index of the closest segment: segment `i` joins vertex `i` to vertex `i + 1` (the
    /// closing segment of a closed polyline, index `n − 1`, joins vertex `n − 1` to vertex 0).
    pub segment: usize,
    /// Parameter in `[0, 1]` of the closest point on that segment.
    pub t: Real,
}

/// An index over the segments of a polyline for exact distance queries.
///
/// # Algorithm
/// A kd-split bounding-volume hierarchy: segments are split at the median of their midpoints
/// along the widest axis of the midpoints' box, down to leaves of 8; every node keeps the box
/// of its segments' end points. A query walks the tree nearer child first and skips a node
/// whose box is further than the best distance so far, so the answer is exact (the minimum of
/// [`crate::point::point_segment_distance`] over all segments), not an approximation on a densified
/// polyline. Build O(n log n); a query is O(log n) on curve-like polylines. Where two
/// segments are equally close, the lower index wins, so results are deterministic.
///
/// A polyline with one vertex is a single zero-length segment (distances to that point); an
/// empty one has no segments.
#[derive(Debug, Clone)]
pub struct PolylineIndex<const D: usize> {
    segments: Vec<[Point<D>; 2]>,
    order: Vec<u32>,
    /// `segments` in the tree's order (`leaf_segments[k] = segments[order[k]]`), so that a
    /// leaf reads its segments as one run of memory.
    leaf_segments: Vec<[Point<D>; 2]>,
    nodes: Vec<Node<D>>,
}

/// Squared distance from `p` to the box `[lo, hi]` (0 inside).
fn box_distance2<const D: usize>(lo: &Point<D>, hi: &Point<D>, p: &Point<D>) -> Real {
    let mut s = 0.0;
    for k in 0..D {
        let d = (lo[k] - p[k]).max(p[k] - hi[k]).max(0.0);
        s += d * d;
    }
    s
}

impl<const D: usize> PolylineIndex<D> {
    /// Indexes the segments of `polyline` (plus the closing segment when `closed` and the
    /// polyline has at least 2 vertices). Coordinates must be finite.
    pub fn new(polyline: &[Point<D>], closed: bool) -> Self {
        let n = polyline.len();
        let mut segments: Vec<[Point<D>; 2]> = polyline.windows(2).map(|w| [w[0], w[1]]).collect();
        if n == 1 {
            segments.push([polyline[0], polyline[0]]);
        } else if closed && n >= 2 {
            segments.push([polyline[n - 1], polyline[0]]);
        }
        Self::from_segments(segments)
    }

    /// Indexes an explicit list of segments; [`Closest::segment`] then indexes this list.
    pub(crate) fn from_segments(segments: Vec<[Point<D>; 2]>) -> Self {
        let mut order: Vec<u32> = (0..segments.len() as u32).collect();
        let mids: Vec<Point<D>> = segments
            .iter()
            .map(|s| std::array::from_fn(|k| 0.5 * (s[0][k] + s[1][k])))
            .collect();
        let mut nodes = Vec::new();
        if !segments.is_empty() {
            build(&segments, &mids, &mut order, 0, &mut nodes);
        }
        let leaf_segments = order.iter().map(|&i| segments[i as usize]).collect();
        PolylineIndex {
            segments,
            order,
            leaf_segments,
            nodes,
        }
    }

    /// Number of indexed segments.
    pub fn len(&self) -> usize {
        self.segments.len()
    }

    /// Whether there are no segments (the polyline was empty).
    pub fn is_empty(&self) -> bool {
        self.segments.is_empty()
    }

    /// The closest point of the polyline to `p`; `None` when the polyline is empty.
    pub fn closest(&self, p: &Point<D>) -> Option<Closest> {
        if self.nodes.is_empty() {
            return None;
        }
        // (segment, t, squared distance); squared distances compare as the distances do.
        let mut best = (usize::MAX, 0.0, Real::INFINITY);
        // Depth-first, nearer child first: the stack never holds more than the tree's depth
        // plus one entries, and a median split of at most 2³² segments is at most 32 deep.
        let mut stack = [(0u32, 0.0); STACK];
        let mut top = 1;
        stack[0] = (0, box_distance2(&self.nodes[0].lo, &self.nodes[0].hi, p));
        while top > 0 {
            top -= 1;
            let (ni, bd2) = stack[top];
            if bd2 > best.2 {
                continue;
            }
            let node = &self.nodes[ni as usize];
            if node.left == NO_CHILD {
                let (start, end) = (node.start as usize, node.end as usize);
                for (s, &si) in self.leaf_segments[start..end]
                    .iter()
                    .zip(&self.order[start..end])
                {
                    let (d2, t) = point_segment_distance2(p, &s[0], &s[1]);
                    let si = si as usize;
                    if d2 < best.2 || (d2 == best.2 && si < best.0) {
                        best = (si, t, d2);
                    }
                }
                continue;
            }
            let (l, r) = (
                &self.nodes[node.left as usize],
                &self.nodes[node.right as usize],
            );
            let dl = box_distance2(&l.lo, &l.hi, p);
            let dr = box_distance2(&r.lo, &r.hi, p);
            // Push the farther child first so the nearer one is searched first.
            let (near, far) = if dl <= dr {
                ((node.left, dl), (node.right, dr))
            } else {
                ((node.right, dr), (node.left, dl))
            };
            stack[top] = far;
            stack[top + 1] = near;
            top += 2;
        }
        Some(Closest {
            distance: best.2.sqrt(),
            segment: best.0,
            t: best.1,
        })
    }

    /// Distance from `p` to the polyline; `+∞` when the polyline is empty.
    pub fn distance(&self, p: &Point<D>) -> Real {
        self.closest(p).map_or(Real::INFINITY, |c| c.distance)
    }

    /// [`Self::distance`] for every point, in input order (in parallel).
    pub fn distances(&self, points: &[Point<D>]) -> Vec<Real> {
        points.par_iter().map(|p| self.distance(p)).collect()
    }

    /// Calls `f(segment)` for every segment whose end-point box meets the box `[lo, hi]`
    /// (closed boxes), in an unspecified but deterministic order.
    pub(crate) fn for_each_overlapping(
        &self,
        lo: &Point<D>,
        hi: &Point<D>,
        mut f: impl FnMut(usize),
    ) {
        if self.nodes.is_empty() {
            return;
        }
        let meets = |a: &Point<D>, b: &Point<D>| (0..D).all(|k| a[k] <= hi[k] && b[k] >= lo[k]);
        let mut stack = vec![0u32];
        while let Some(ni) = stack.pop() {
            let node = &self.nodes[ni as usize];
            if !meets(&node.lo, &node.hi) {
                continue;
            }
            if node.left == NO_CHILD {
                for &si in &self.order[node.start as usize..node.end as usize] {
                    let s = &self.segments[si as usize];
                    let (a, b) = segment_box(s);
                    if meets(&a, &b) {
                        f(si as usize);
                    }
                }
            } else {
                stack.push(node.right);
                stack.push(node.left);
            }
        }
    }
}

fn segment_box<const D: usize>(s: &[Point<D>; 2]) -> (Point<D>, Point<D>) {
    (
        std::array::from_fn(|k| s[0][k].min(s[1][k])),
        std::array::from_fn(|k| s[0][k].max(s[1][k])),
    )
}

/// Builds the subtree over `order[start..start + len]` (`order` is that slice), returns its
/// node index.
fn build<const D: usize>(
    segments: &[[Point<D>; 2]],
    mids: &[Point<D>],
    order: &mut [u32],
    start: usize,
    nodes: &mut Vec<Node<D>>,
) -> u32 {
    let mut lo = [Real::INFINITY; D];
    let mut hi = [Real::NEG_INFINITY; D];
    let mut mlo = [Real::INFINITY; D];
    let mut mhi = [Real::NEG_INFINITY; D];
    for &si in order.iter() {
        let (a, b) = segment_box(&segments[si as usize]);
        let m = &mids[si as usize];
        for k in 0..D {
            lo[k] = lo[k].min(a[k]);
            hi[k] = hi[k].max(b[k]);
            mlo[k] = mlo[k].min(m[k]);
            mhi[k] = mhi[k].max(m[k]);
        }
    }
    let index = nodes.len() as u32;
    nodes.push(Node {
        lo,
        hi,
        start: start as u32,
        end: (start + order.len()) as u32,
        left: NO_CHILD,
        right: NO_CHILD,
    });
    if order.len() <= LEAF_SIZE {
        return index;
    }
    let axis = crate::emst::widest_axis(&mlo, &mhi);
    let half = order.len() / 2;
    order.select_nth_unstable_by(half, |&a, &b| {
        mids[a as usize][axis]
            .total_cmp(&mids[b as usize][axis])
            .then(a.cmp(&b))
    });
    let (left_part, right_part) = order.split_at_mut(half);
    let left = build(segments, mids, left_part, start, nodes);
    let right = build(segments, mids, right_part, start + half, nodes);
    nodes[index as usize].left = left;
    nodes[index as usize].right = right;
    index
}
