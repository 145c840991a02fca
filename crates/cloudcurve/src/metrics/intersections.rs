//! Counting the places where a planar polyline meets itself.

use rayon::prelude::*;

use super::index::PolylineIndex;
use crate::point::{dot, sub, Point, Real};

/// Orientation of `c` relative to the directed line `a → b`: positive to the left.
fn orient(a: &Point<2>, b: &Point<2>, c: &Point<2>) -> Real {
    (b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0])
}

fn within_box(a: &Point<2>, b: &Point<2>, p: &Point<2>) -> bool {
    (0..2).all(|k| a[k].min(b[k]) <= p[k] && p[k] <= a[k].max(b[k]))
}

fn opposite(x: Real, y: Real) -> bool {
    (x > 0.0 && y < 0.0) || (x < 0.0 && y > 0.0)
}

/// Whether two non-adjacent, non-degenerate segments `a–b` and `c–d` share a point, with each
/// segment half-open — it owns its end vertex only when `*_owns_end` — so that a crossing
/// through a shared vertex is counted once.
pub(crate) fn segments_meet(
    a: &Point<2>,
    b: &Point<2>,
    ab_owns_end: bool,
    c: &Point<2>,
    d: &Point<2>,
    cd_owns_end: bool,
) -> bool {
    let o1 = orient(a, b, c);
    let o2 = orient(a, b, d);
    if o1 == 0.0 && o2 == 0.0 {
        // Collinear: compare the parameter intervals along a → b.
        let ab = sub(b, a);
        let tb = dot(&ab, &ab);
        let tc = dot(&sub(c, a), &ab);
        let td = dot(&sub(d, a), &ab);
        let lo = tc.min(td).max(0.0);
        let hi = tc.max(td).min(tb);
        if lo > hi {
            return false;
        }
        if lo < hi {
            return true;
        }
        // One shared point, an end point of both.
        let in_ab = lo != tb || ab_owns_end;
        let in_cd = lo != td || cd_owns_end;
        return in_ab && in_cd;
    }
    let o3 = orient(c, d, a);
    let o4 = orient(c, d, b);
    if opposite(o1, o2) && opposite(o3, o4) {
        return true;
    }
    // Not a proper crossing: any common point is an end point lying on the other segment.
    let x = if o1 == 0.0 && within_box(a, b, c) {
        c
    } else if o2 == 0.0 && within_box(a, b, d) {
        d
    } else if o3 == 0.0 && within_box(c, d, a) {
        a
    } else if o4 == 0.0 && within_box(c, d, b) {
        b
    } else {
        return false;
    };
    (x != b || ab_owns_end) && (x != d || cd_owns_end)
}

/// Whether the consecutive segments `a–b`, `b–c` fold back over each other (collinear, `c` on
/// the `a` side of `b`).
fn folds_back(a: &Point<2>, b: &Point<2>, c: &Point<2>) -> bool {
    orient(a, b, c) == 0.0 && dot(&sub(c, b), &sub(a, b)) > 0.0
}

/// The polyline without consecutive repeated vertices (nor, when closed, a last vertex equal
/// to the first).
fn dedup(polyline: &[Point<2>], closed: bool) -> Vec<Point<2>> {
    let mut v: Vec<Point<2>> = Vec::with_capacity(polyline.len());
    for p in polyline {
        if v.last() != Some(p) {
            v.push(*p);
        }
    }
    if closed {
        while v.len() > 1 && v.last() == v.first() {
            v.pop();
        }
    }
    v
}

/// The segment pairs `(i, j)`, `i < j`, the brute-force oracle and the indexed count both test.
pub(crate) struct Segments {
    vertices: Vec<Point<2>>,
    closed: bool,
}

impl Segments {
    pub(crate) fn new(polyline: &[Point<2>], closed: bool) -> Self {
        let vertices = dedup(polyline, closed);
        let closed = closed && vertices.len() >= 3;
        Segments { vertices, closed }
    }

    pub(crate) fn count(&self) -> usize {
        let n = self.vertices.len();
        if n < 2 {
            0
        } else if self.closed {
            n
        } else {
            n - 1
        }
    }

    fn ends(&self, i: usize) -> (Point<2>, Point<2>) {
        let n = self.vertices.len();
        (self.vertices[i], self.vertices[(i + 1) % n])
    }

    /// Whether segment pair `(i, j)`, `i < j`, is one self-intersection.
    pub(crate) fn pair_meets(&self, i: usize, j: usize) -> bool {
        let m = self.count();
        let (a, b) = self.ends(i);
        let (c, d) = self.ends(j);
        if j == i + 1 {
            return folds_back(&a, &b, &d);
        }
        if self.closed && i == 0 && j == m - 1 {
            return folds_back(&c, &d, &b);
        }
        // Only the last segment of an open polyline owns its end vertex.
        let owns = |k: usize| !self.closed && k == m - 1;
        segments_meet(&a, &b, owns(i), &c, &d, owns(j))
    }
}

/// Number of places where a planar polyline meets itself (docs/METHOD.md §5.2: the fitted curve should be
/// simple, paper abstract and §5).
///
/// Counted, once each: every proper crossing of two non-adjacent segments; every other contact
/// of two non-adjacent segments (a vertex touching a segment, two vertices coinciding, a
/// crossing exactly through a vertex — each segment owns its start vertex, and only the last
/// segment of an open polyline its end, so such a contact is seen by exactly one segment pair);
/// every pair of non-adjacent segments that overlap collinearly; and every fold-back where two
/// consecutive segments overlap. Consecutive repeated vertices are dropped first; a closed
/// polyline whose last vertex repeats the first is treated as if it did not, while an *open*
/// polyline that ends on its start vertex has one contact there.
///
/// # Algorithm
/// The segments go into the bounding-volume hierarchy of [`super::PolylineIndex`]; each
/// segment asks for the later segments whose boxes meet its box and tests them with
/// orientation predicates in `f64` (exact for inputs whose products are exact, e.g. small
/// integers; near-degenerate contacts are decided by rounding). The pairs are independent,
/// so the count runs in parallel and is deterministic. O(n log n + k) with k the number of
/// segment pairs whose boxes meet: 10⁵ segments of a curve take well under a second, but a
/// scribble through random points (k ≈ n²) is quadratic.
///
/// # Returns
/// 0 for fewer than 3 distinct vertices (for an open polyline, fewer than 2 segments).
pub fn self_intersections_2d(polyline: &[Point<2>], closed: bool) -> usize {
    let segs = Segments::new(polyline, closed);
    let m = segs.count();
    if m < 2 {
        return 0;
    }
    let list: Vec<[Point<2>; 2]> = (0..m)
        .map(|i| {
            let (a, b) = segs.ends(i);
            [a, b]
        })
        .collect();
    let index = PolylineIndex::from_segments(list.clone());
    (0..m)
        .into_par_iter()
        .map(|i| {
            let [a, b] = list[i];
            let lo = [a[0].min(b[0]), a[1].min(b[1])];
            let hi = [a[0].max(b[0]), a[1].max(b[1])];
            let mut count = 0usize;
            index.for_each_overlapping(&lo, &hi, |j| {
                if j > i && segs.pair_meets(i, j) {
                    count += 1;
                }
            });
            count
        })
        .sum()
}
