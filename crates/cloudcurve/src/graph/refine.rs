//! Refinement of a network's curves and nodes against the input points.
//!
//! The thin cloud is smeared where curves meet: within about `h` of a junction the MLS
//! neighbourhoods hold two bands, so the thin points there (and the skeleton nodes built on
//! them) are pulled between the curves, and a branch leaving at an acute angle looks as if it
//! left further along. Once the topology is known, each curve is refined against the input
//! points the way k-means refines centres:
//!
//! 1. every input point of the part is assigned to its nearest curve;
//! 2. every data fit point of a curve moves to the centre, across the curve, of the input
//!    points assigned to that curve in a slab around its foot on the curve (the band is
//!    symmetric about its centre line, so the mean normal offset is zero there);
//! 3. every node moves to where its curves meet: where the line of each curve ending there
//!    meets the curves passing through (a T), where the lines of the ending curves meet (a
//!    Y), or where the passing curves come closest (an X);
//! 4. the fit points are assembled again (a curve ending at a node runs straight to it from
//!    its data; a curve passing through bridges the node's smeared blob by a cubic Hermite
//!    arc from the data on either side) and refitted.
//!
//! Not in the paper, which has one curve per cloud.

use super::topology::mean_of;
use crate::linalg::principal_axes;
use crate::metrics::PolylineIndex;
use crate::neighbours::NeighbourIndex;
use crate::point::{add_scaled, dist, dot, lerp, norm, normalize, scale, sub, Point, Real};
use rayon::prelude::*;

/// One element of a chain of branches, in chain order.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(super) enum Item {
    /// A data fit point (index into [`Chain::data`]).
    Data(usize),
    /// The chain passes through this node (index into the part's nodes).
    Through(usize),
}

/// A curve of the network before fitting: its data fit points and the nodes it meets.
#[derive(Debug, Clone)]
pub(super) struct Chain<const D: usize> {
    /// Data fit points (skeleton node positions, refined in place), in chain order.
    pub(super) data: Vec<Point<D>>,
    /// Data points and passed nodes in chain order (a closed chain's closing node last).
    pub(super) items: Vec<Item>,
    /// The node the chain starts at, if any.
    pub(super) start: Option<usize>,
    /// The node the chain ends at, if any.
    pub(super) end: Option<usize>,
    /// Whether the chain is a closed curve.
    pub(super) closed: bool,
    /// Where the band ends beyond the data at a free start and a free end
    /// ([`Chain::find_tips`]).
    pub(super) tips: [Option<Point<D>>; 2],
}

/// Distances of the refinement, all derived from the ordering radius `h`.
#[derive(Debug, Clone, Copy)]
pub(super) struct Scales {
    /// Data points closer than this to a node their chain ends at are left out of the fit.
    pub(super) keep_off: Real,
    /// Data points closer than this to a node their chain passes are left out of the fit.
    pub(super) pass_off: Real,
    /// Spacing of the points that fill the gap at a node.
    pub(super) spacing: Real,
    /// Largest gap, along a free end's direction, between the input points that carry the
    /// end on.
    pub(super) tip_gap: Real,
    /// Half-width, along the curve, of the slab of input points that centres a data point.
    pub(super) slab: Real,
    /// How far along the curve from a data point's own place its foot is sought.
    pub(super) window: Real,
    /// Largest distance, across the curve, of an input point that centres a data point.
    pub(super) reach: Real,
    /// Arc length of data used for the line of a curve ending at a node.
    pub(super) arm: Real,
    /// Farthest a node moves from where the skeleton put it.
    pub(super) max_move: Real,
    /// Curves ending on a passing curve further apart than this along it end at separate
    /// nodes.
    pub(super) split: Real,
}

impl Scales {
    pub(super) fn new(h: Real) -> Self {
        Scales {
            keep_off: 1.5 * h,
            pass_off: 0.5 * h,
            spacing: 0.5 * h,
            slab: 0.5 * h,
            tip_gap: h,
            reach: h,
            window: 3.0 * h,
            arm: 3.0 * h,
            max_move: 4.0 * h,
            split: 2.0 * h,
        }
    }
}

impl<const D: usize> Chain<D> {
    /// The fit points of the chain for the node positions `nodes`: the data points farther
    /// than `keep_off` from the chain's own nodes; a straight run from each end node to the
    /// first kept data point; a Hermite bridge over each passed node.
    pub(super) fn fit_points(&self, nodes: &[Point<D>], s: &Scales) -> Vec<Point<D>> {
        #[derive(Clone, Copy)]
        enum E<const D: usize> {
            /// A kept data point (index into `data`).
            Free(usize),
            /// An end node: fitted exactly.
            Pin(Point<D>),
            /// One or more passed nodes with no kept data point between them.
            Gap(Point<D>),
        }
        let own: Vec<(usize, Real)> = self
            .start
            .into_iter()
            .chain(self.end)
            .map(|g| (g, s.keep_off))
            .chain(self.items.iter().filter_map(|it| match it {
                Item::Through(g) => Some((*g, s.pass_off)),
                Item::Data(_) => None,
            }))
            .collect();
        let kept: Vec<bool> = self
            .data
            .iter()
            .map(|p| own.iter().all(|&(g, off)| dist(&nodes[g], p) >= off))
            .collect();
        let mut seq: Vec<E<D>> = Vec::new();
        if let Some(g) = self.start {
            seq.push(E::Pin(nodes[g]));
        } else if let (Some(p), false) = (self.tips[0], self.closed) {
            seq.push(E::Pin(p));
        }
        for it in &self.items {
            match *it {
                Item::Data(k) if kept[k] => seq.push(E::Free(k)),
                Item::Data(_) => {}
                Item::Through(g) => {
                    if !matches!(seq.last(), Some(E::Gap(_))) {
                        seq.push(E::Gap(nodes[g]));
                    }
                }
            }
        }
        if let Some(g) = self.end {
            seq.push(E::Pin(nodes[g]));
        } else if let (Some(p), false) = (self.tips[1], self.closed) {
            seq.push(E::Pin(p));
        }
        if self.closed {
            // Start at a kept point so that every gap has a point on either side.
            match seq.iter().position(|e| matches!(e, E::Free(_))) {
                Some(first) => seq.rotate_left(first),
                None => {
                    return seq
                        .iter()
                        .filter_map(|e| match e {
                            E::Gap(p) | E::Pin(p) => Some(*p),
                            E::Free(_) => None,
                        })
                        .collect()
                }
            }
        }
        let point = |e: &E<D>| match *e {
            E::Free(k) => Some(self.data[k]),
            E::Pin(p) => Some(p),
            E::Gap(_) => None,
        };
        let mut out: Vec<Point<D>> = Vec::new();
        let n = seq.len();
        for i in 0..n {
            let Some(p) = point(&seq[i]) else {
                // A gap at the start or the end of an open chain: nothing to bridge to.
                let (prev, next) = (
                    i.checked_sub(1).map(|j| seq[j]),
                    if i + 1 < n {
                        Some(seq[i + 1])
                    } else if self.closed {
                        Some(seq[0])
                    } else {
                        None
                    },
                );
                match (prev, next) {
                    (Some(E::Free(a)), Some(E::Free(b))) => {
                        let ta = self.tangent(a, &kept, false, s.arm);
                        let tb = self.tangent(b, &kept, true, s.arm);
                        fill_hermite(&mut out, &self.data[a], ta, &self.data[b], tb, s.spacing);
                    }
                    (Some(pe), Some(ne)) => {
                        if let (Some(a), Some(b)) = (point(&pe), point(&ne)) {
                            fill_line(&mut out, &a, &b, s.spacing);
                        }
                    }
                    _ => {}
                }
                continue;
            };
            out.push(p);
            // A straight run from an end node to its neighbour, or from a point to an end node.
            if i + 1 < n {
                if let Some(q) = point(&seq[i + 1]) {
                    if matches!(seq[i], E::Pin(_)) || matches!(seq[i + 1], E::Pin(_)) {
                        fill_line(&mut out, &p, &q, s.spacing);
                    }
                }
            }
        }
        out
    }

    /// The unit tangent, in chain order, at kept data point `k`, from the kept data points
    /// within `arm` of it on the side away from the gap (`ahead`: the points after it).
    fn tangent(&self, k: usize, kept: &[bool], ahead: bool, arm: Real) -> Option<Point<D>> {
        let mut other = None;
        let m = self.data.len();
        let mut j = k;
        for _ in 0..m {
            j = if ahead {
                if j + 1 == m {
                    if !self.closed {
                        break;
                    }
                    0
                } else {
                    j + 1
                }
            } else if j == 0 {
                if !self.closed {
                    break;
                }
                m - 1
            } else {
                j - 1
            };
            if !kept[j] {
                break;
            }
            if dist(&self.data[j], &self.data[k]) > arm {
                break;
            }
            other = Some(j);
        }
        let o = other?;
        let d = if ahead {
            sub(&self.data[o], &self.data[k])
        } else {
            sub(&self.data[k], &self.data[o])
        };
        normalize(&d)
    }

    /// Finds where the band ends beyond the data at each free end of an open chain: the data
    /// stop short of a band's end (the last skeleton node is a mean of thin points, and MLS
    /// thinning pulls a band's end inwards), so the end moves on along the data's direction
    /// over the input points assigned to the chain (curve `id`) within `reach` across, as long
    /// as they follow each other less than `tip_gap` apart along it.
    pub(super) fn find_tips(
        &mut self,
        id: u32,
        points: &[Point<D>],
        index: &NeighbourIndex<D>,
        owner: &[(u32, Point<D>)],
        s: &Scales,
    ) {
        if self.closed {
            return;
        }
        for (slot, at_start, free) in [
            (0, true, self.start.is_none()),
            (1, false, self.end.is_none()),
        ] {
            self.tips[slot] = None;
            if !free {
                continue;
            }
            let Some(line) = self.end_line(at_start, None, s) else {
                continue;
            };
            // Outwards from the last data point.
            let (p0, dir) = (line.point, line.at_node);
            let mut along: Vec<Real> = Vec::new();
            index.for_each_within(&p0, s.max_move, |j, _| {
                if owner[j].0 != id {
                    return;
                }
                let v = sub(&points[j], &p0);
                let t = dot(&v, &dir);
                if t > 0.0 && norm(&add_scaled(&v, &dir, -t)) <= s.reach {
                    along.push(t);
                }
            });
            along.sort_by(Real::total_cmp);
            let mut reach = 0.0;
            for t in along {
                if t - reach > s.tip_gap {
                    break;
                }
                reach = t;
            }
            if reach > 0.5 * s.spacing {
                self.tips[slot] = Some(add_scaled(&p0, &dir, reach));
            }
        }
    }

    /// How the chain's data approach its end node `at_start`, from the kept data points
    /// within `arm` (arc length) of the first kept one: a quadratic (offsets across their
    /// principal axis, least squares in the position along it), so that a bent arm's
    /// direction is not biased by its bend. `None` with fewer than two such points.
    ///
    /// With `node` `None` (a free end) every data point counts, and the directions are those
    /// at the last data point.
    pub(super) fn end_line(
        &self,
        at_start: bool,
        node: Option<&Point<D>>,
        s: &Scales,
    ) -> Option<EndLine<D>> {
        let order: Vec<usize> = {
            let data: Vec<usize> = self
                .items
                .iter()
                .filter_map(|it| match it {
                    Item::Data(k) => Some(*k),
                    Item::Through(_) => None,
                })
                .collect();
            if at_start {
                data
            } else {
                data.into_iter().rev().collect()
            }
        };
        let mut chosen: Vec<Point<D>> = Vec::new();
        let mut arc = 0.0;
        for &k in &order {
            let p = self.data[k];
            if chosen.is_empty() && node.is_some_and(|n| dist(&p, n) < s.keep_off) {
                continue;
            }
            if let Some(prev) = chosen.last() {
                arc += dist(prev, &p);
                if arc > s.arm {
                    break;
                }
            }
            chosen.push(p);
        }
        if chosen.len() < 2 {
            return None;
        }
        let c = mean_of(chosen.iter().copied());
        let axes = principal_axes(chosen.iter().copied(), &c);
        let mut d = normalize(&axes.vectors[0])?;
        // Towards the node: from the far chosen point to the near one.
        if dot(&d, &sub(&chosen[0], &chosen[chosen.len() - 1])) < 0.0 {
            d = scale(&d, -1.0);
        }
        let quad = Quadratic::fit(&chosen, &c, &d);
        let t0 = dot(&sub(&chosen[0], &c), &d);
        let tn = node.map_or(t0, |n| dot(&sub(n, &c), &d).clamp(t0, t0 + s.keep_off));
        let point = quad.map_or(chosen[0], |q| q.at(&c, &d, t0));
        let slope = |t: Real| quad.map_or(Some(d), |q| normalize(&q.tangent(&d, t)));
        Some(EndLine {
            point,
            along: slope(0.5 * (t0 + tn))?,
            at_node: slope(tn)?,
            centre: c,
            axis: d,
        })
    }
}

/// How a curve's data approach one of its end nodes ([`Chain::end_line`]).
#[derive(Debug, Clone, Copy)]
pub(super) struct EndLine<const D: usize> {
    /// The data's position nearest the node.
    pub(super) point: Point<D>,
    /// Unit direction from `point` towards the node.
    pub(super) along: Point<D>,
    /// Unit direction of the data at the node, towards it.
    pub(super) at_node: Point<D>,
    /// The data's centroid.
    pub(super) centre: Point<D>,
    /// The data's principal axis, towards the node: with `centre`, the straight line that
    /// places the node (steadier than the quadratic's tangent at the edge of its data).
    pub(super) axis: Point<D>,
}

/// Offsets `a + b t + q t²` (vectors across the axis) of points along an axis.
#[derive(Debug, Clone, Copy)]
struct Quadratic<const D: usize> {
    a: Point<D>,
    b: Point<D>,
    q: Point<D>,
}

impl<const D: usize> Quadratic<D> {
    /// Least-squares fit to `points` about centre `c` and unit axis `d`; `None` with fewer
    /// than four points or positions along the axis too close together.
    fn fit(points: &[Point<D>], c: &Point<D>, d: &Point<D>) -> Option<Self> {
        if points.len() < 4 {
            return None;
        }
        let mut m = [[0.0; 3]; 3];
        let mut rhs = [[0.0; 3]; D];
        let mut span: Real = 0.0;
        for p in points {
            let v = sub(p, c);
            let t = dot(&v, d);
            span = span.max(t.abs());
            let o = add_scaled(&v, d, -t);
            let basis = [1.0, t, t * t];
            for i in 0..3 {
                for j in 0..3 {
                    m[i][j] += basis[i] * basis[j];
                }
                for k in 0..D {
                    rhs[k][i] += basis[i] * o[k];
                }
            }
        }
        let mut out = Quadratic {
            a: [0.0; D],
            b: [0.0; D],
            q: [0.0; D],
        };
        for k in 0..D {
            let x = crate::linalg::solve3(&m, &rhs[k])?;
            out.a[k] = x[0];
            out.b[k] = x[1];
            out.q[k] = x[2];
        }
        // A bend of more than about a radian over the data is not an arm's approach.
        (2.0 * norm(&out.q) * span <= 1.0).then_some(out)
    }

    fn at(&self, c: &Point<D>, d: &Point<D>, t: Real) -> Point<D> {
        let mut p = add_scaled(c, d, t);
        p = add_scaled(&p, &self.a, 1.0);
        p = add_scaled(&p, &self.b, t);
        add_scaled(&p, &self.q, t * t)
    }

    fn tangent(&self, d: &Point<D>, t: Real) -> Point<D> {
        add_scaled(&add_scaled(d, &self.b, 1.0), &self.q, 2.0 * t)
    }
}

/// Pushes the points strictly between `a` and `b` on their segment, about `spacing` apart.
fn fill_line<const D: usize>(out: &mut Vec<Point<D>>, a: &Point<D>, b: &Point<D>, spacing: Real) {
    let count = (dist(a, b) / spacing).round() as usize;
    for i in 1..count {
        out.push(lerp(a, b, i as Real / count as Real));
    }
}

/// Pushes the points strictly between `a` and `b` on the cubic Hermite arc with unit tangents
/// `ta`, `tb` (scaled by the chord), about `spacing` apart; a straight run when a tangent is
/// unknown.
fn fill_hermite<const D: usize>(
    out: &mut Vec<Point<D>>,
    a: &Point<D>,
    ta: Option<Point<D>>,
    b: &Point<D>,
    tb: Option<Point<D>>,
    spacing: Real,
) {
    let chord = dist(a, b);
    let count = (chord / spacing).round() as usize;
    let (Some(ta), Some(tb)) = (ta, tb) else {
        fill_line(out, a, b, spacing);
        return;
    };
    let (ma, mb) = (scale(&ta, chord), scale(&tb, chord));
    for i in 1..count {
        let t = i as Real / count as Real;
        let (t2, t3) = (t * t, t * t * t);
        let h00 = 2.0 * t3 - 3.0 * t2 + 1.0;
        let h10 = t3 - 2.0 * t2 + t;
        let h01 = -2.0 * t3 + 3.0 * t2;
        let h11 = t3 - t2;
        let mut p = scale(a, h00);
        p = add_scaled(&p, &ma, h10);
        p = add_scaled(&p, b, h01);
        p = add_scaled(&p, &mb, h11);
        out.push(p);
    }
}

/// The nearest curve of every point (`u32::MAX` when there is none), by the curves' sample
/// polylines, with the point's foot on it.
pub(super) fn assign<const D: usize>(
    points: &[Point<D>],
    curves: &[(PolylineIndex<D>, &[Point<D>])],
) -> Vec<(u32, Point<D>)> {
    points
        .par_iter()
        .map(|p| {
            let mut best: Option<(Real, u32, Point<D>)> = None;
            for (ci, (ix, samples)) in curves.iter().enumerate() {
                let Some(cl) = ix.closest(p) else { continue };
                if best.is_none_or(|b| cl.distance < b.0) {
                    let j = (cl.segment + 1) % samples.len();
                    best = Some((
                        cl.distance,
                        ci as u32,
                        lerp(&samples[cl.segment], &samples[j], cl.t),
                    ));
                }
            }
            best.map_or((u32::MAX, *p), |b| (b.1, b.2))
        })
        .collect()
}

/// Moves every data point of `chain` (curve `id`, sample polyline `samples`) to the centre,
/// across the curve, of the points assigned to it whose feet lie in the slab around its own
/// foot (so that where a curve passes near itself, as a figure eight does, the other pass's
/// points do not count).
pub(super) fn recentre<const D: usize>(
    chain: &mut Chain<D>,
    id: u32,
    samples: &[Point<D>],
    closed: bool,
    points: &[Point<D>],
    index: &NeighbourIndex<D>,
    owner: &[(u32, Point<D>)],
    s: &Scales,
) {
    let m = samples.len();
    if m < 2 || chain.data.is_empty() {
        return;
    }
    let radius = (s.slab * s.slab + s.reach * s.reach).sqrt();
    // Each data point's foot is sought near its own place along the curve (its share of the
    // data's arc length), not anywhere: a curve that returns to a node (a loop, a figure
    // eight's lobe) passes near itself there.
    let along = |pts: &[Point<D>]| -> Vec<Real> {
        let mut acc = vec![0.0; pts.len()];
        for k in 1..pts.len() {
            acc[k] = acc[k - 1] + dist(&pts[k - 1], &pts[k]);
        }
        acc
    };
    let data_arc = along(&chain.data);
    let sample_arc = along(samples);
    let (data_len, sample_len) = (
        data_arc[data_arc.len() - 1].max(Real::MIN_POSITIVE),
        sample_arc[m - 1],
    );
    let segments = if closed { m } else { m - 1 };
    let moved: Vec<Point<D>> = chain
        .data
        .par_iter()
        .enumerate()
        .map(|(k, q)| {
            let target = data_arc[k] / data_len * sample_len;
            let mut best: Option<(Real, usize, Real)> = None;
            for seg in 0..segments {
                let (a, b) = (&samples[seg], &samples[(seg + 1) % m]);
                let mut off = (sample_arc[seg] - target).abs();
                if closed {
                    off = off.min(sample_len - off);
                }
                if off > s.window {
                    continue;
                }
                let e = sub(b, a);
                let ee = dot(&e, &e);
                let t = if ee > 0.0 {
                    (dot(&sub(q, a), &e) / ee).clamp(0.0, 1.0)
                } else {
                    0.0
                };
                let d = dist(q, &lerp(a, b, t));
                if best.is_none_or(|x| d < x.0) {
                    best = Some((d, seg, t));
                }
            }
            let Some((_, seg, tt)) = best else {
                return *q;
            };
            let a = samples[seg];
            let b = samples[(seg + 1) % m];
            let foot = lerp(&a, &b, tt);
            let Some(t) = normalize(&sub(&b, &a)) else {
                return *q;
            };
            let mut sum = [0.0; D];
            let mut count = 0usize;
            index.for_each_within(&foot, radius, |j, _| {
                if owner[j].0 != id || dist(&owner[j].1, &foot) > s.slab {
                    return;
                }
                let v = sub(&points[j], &foot);
                let along = dot(&v, &t);
                if along.abs() > s.slab {
                    return;
                }
                let o = add_scaled(&v, &t, -along);
                if norm(&o) > s.reach {
                    return;
                }
                for k in 0..D {
                    sum[k] += o[k];
                }
                count += 1;
            });
            if count < MIN_SLAB_POINTS {
                return *q;
            }
            add_scaled(&foot, &sum, 1.0 / count as Real)
        })
        .collect();
    chain.data = moved;
}

/// Fewest input points in a slab for it to move a data point.
const MIN_SLAB_POINTS: usize = 5;

/// How the curves meet at one node.
pub(super) struct Meeting<'a, const D: usize> {
    /// The lines (point, unit direction towards the node) of the curves ending here.
    pub(super) ending: Vec<(Point<D>, Point<D>)>,
    /// The sample polylines of the curves passing through.
    pub(super) through: Vec<&'a [Point<D>]>,
}

/// Where the curves of `meeting` meet, near `at` (`None`: keep `at`).
pub(super) fn meeting_position<const D: usize>(
    meeting: &Meeting<'_, D>,
    at: &Point<D>,
    s: &Scales,
) -> Option<Point<D>> {
    let near = 2.0 * s.max_move;
    let found = if !meeting.through.is_empty() && !meeting.ending.is_empty() {
        // Where each ending line meets the nearest passing curve.
        let hits: Vec<Point<D>> = meeting
            .ending
            .iter()
            .filter_map(|(c, d)| {
                meeting
                    .through
                    .iter()
                    .filter_map(|poly| line_meets_polyline(c, d, poly, at, near))
                    .min_by(|a, b| a.0.total_cmp(&b.0))
                    .map(|x| x.1)
            })
            .collect();
        (!hits.is_empty()).then(|| mean_of(hits.iter().copied()))
    } else if meeting.ending.len() >= 2 {
        super::topology::meeting_point(&meeting.ending)
    } else if meeting.through.len() >= 2 {
        closest_approach(meeting.through[0], meeting.through[1], at, near)
    } else {
        None
    }?;
    (dist(&found, at) <= s.max_move).then_some(found)
}

/// Where the line `(c, d)` of a curve ending near `at` meets the nearest of the passing
/// curves `through` (`None` when none passes ahead of it nearby).
pub(super) fn hit_through<const D: usize>(
    c: &Point<D>,
    d: &Point<D>,
    through: &[&[Point<D>]],
    at: &Point<D>,
    s: &Scales,
) -> Option<Point<D>> {
    through
        .iter()
        .filter_map(|poly| line_meets_polyline(c, d, poly, at, 2.0 * s.max_move))
        .min_by(|a, b| a.0.total_cmp(&b.0))
        .map(|x| x.1)
}

/// The point of `poly` (within `near` of `at`) closest to the line `(c, d)` ahead of `c`
/// (on the side `d` points to), with its distance from the line.
fn line_meets_polyline<const D: usize>(
    c: &Point<D>,
    d: &Point<D>,
    poly: &[Point<D>],
    at: &Point<D>,
    near: Real,
) -> Option<(Real, Point<D>)> {
    // Component of v across the line.
    let across = |v: &Point<D>| add_scaled(v, d, -dot(v, d));
    let mut best: Option<(Real, Point<D>)> = None;
    for w in poly.windows(2) {
        let (a, b) = (&w[0], &w[1]);
        if dist(a, at) > near && dist(b, at) > near {
            continue;
        }
        let pa = across(&sub(a, c));
        let pb = across(&sub(b, c));
        let e = sub(&pb, &pa);
        let ee = dot(&e, &e);
        let t = if ee > 0.0 {
            (-dot(&pa, &e) / ee).clamp(0.0, 1.0)
        } else {
            0.0
        };
        let p = lerp(a, b, t);
        if dot(&sub(&p, c), d) < 0.0 {
            continue;
        }
        let off = norm(&across(&sub(&p, c)));
        if best.is_none_or(|(bd, _)| off < bd) {
            best = Some((off, p));
        }
    }
    best
}

/// The midpoint of the closest pair of points of polylines `a` and `b` near `at`.
fn closest_approach<const D: usize>(
    a: &[Point<D>],
    b: &[Point<D>],
    at: &Point<D>,
    near: Real,
) -> Option<Point<D>> {
    let ib = PolylineIndex::new(b, false);
    let mut best: Option<(Real, Point<D>)> = None;
    for p in a.iter().filter(|p| dist(p, at) <= near) {
        let Some(cl) = ib.closest(p) else { continue };
        if best.is_none_or(|(d, _)| cl.distance < d) {
            let j = (cl.segment + 1).min(b.len() - 1);
            let q = lerp(&b[cl.segment], &b[j], cl.t);
            best = Some((cl.distance, lerp(p, &q, 0.5)));
        }
    }
    best.map(|x| x.1)
}
