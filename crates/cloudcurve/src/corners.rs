//! Sharp corners: found on the ordered fit points, placed from the input points, and kept by
//! a fit in pieces that meet at each corner (`C⁰`, a knot of multiplicity `p`).
//!
//! The paper's curves are smooth (§5 fits one `C^{p−1}` B-spline), and an outline with sharp
//! corners (a rectangle, a star, an L, a D) comes back with every corner cut: the MLS step
//! moves a point near a corner onto a parabola through both edges, and the smooth fit rounds
//! what is left. Not in the paper. The steps:
//!
//! 1. **Candidates** (`candidates`): at every fit point, straight lines are fitted to the
//!    fit points in two windows of arc length, one before and one after it (between
//!    [`WINDOW_GAP`] and [`WINDOW_REACH`] times the ordering radius `h`); where the two lines
//!    turn by at least the threshold, and more than anywhere else within reach, there is a
//!    candidate.
//! 2. **Placement** (`place`): the input points around a candidate are split between its
//!    two edges (by which of the two rays from the corner they lie nearer), a line is fitted
//!    to each edge's points beyond the corner's own ambiguous zone, and the corner moves to
//!    where the lines meet; a few rounds. The input points, not the thin cloud, place it: the
//!    thin cloud is what the MLS step rounded.
//! 3. **Test** (`place`): the two edge lines joined by a circular fillet tangent to both are
//!    fitted to the input points round the corner, over a grid of fillet radii from 0; a
//!    corner is kept only where the best radius is at most [`FILLET_MAX`] half-thicknesses of
//!    the cloud. A fillet or a smooth bend (a sine's crest, an ellipse's end) wider than that
//!    is not a corner, however far its tangents turn.
//! 4. **Fit** (`fit_with_corners`): fit points in each corner's rounded zone are dropped, the
//!    corner point is put in their place, and each piece between corners is fitted on its own
//!    (end interpolation, so every piece starts and ends at its corners); the pieces are joined
//!    into one clamped B-spline whose knot at each corner has multiplicity `p`. A closed
//!    outline with corners is stored clamped from its first corner round to it again (first and
//!    last control points equal), as the CAD exports store every closed curve.

use crate::bspline::{fit, BSpline, Fit, FitParams};
use crate::error::{Error, Result};
use crate::linalg::principal_axes;
use crate::metrics::PolylineIndex;
use crate::neighbours::NeighbourIndex;
use crate::point::{add, add_scaled, dist, dot, scale, sub, Point, Real};

/// The windows of the candidate search start this many ordering radii `h` from the fit point
/// (closer in, the thin cloud is the rounded corner itself).
pub const WINDOW_GAP: Real = 0.5;

/// … and end this many `h` from it.
pub const WINDOW_REACH: Real = 3.0;

/// A corner is kept when the fillet radius that fits the input points round it best is at
/// most this many half-thicknesses of the cloud.
pub const FILLET_MAX: Real = 1.0;

/// … and where the mean squared distance of the input points near it to its two rays is at
/// most this share of their mean squared distance to the smooth curve …
pub const MODEL_GAIN: Real = 0.8;

/// … those within this many half-thicknesses of the corner.
pub const TEST_RADIUS: Real = 2.5;

/// … and where the edge lines fitted within half the reach turn by at least this share of
/// the turn of those fitted within the whole reach.
pub const CLOSE_TURN_SHARE: Real = 0.65;

/// Ratio between the fillet radii tried (from a quarter of the half-thickness up).
const FILLET_GRID: Real = 1.25;

/// Rounds of [`place`].
const PLACE_ROUNDS: usize = 4;

/// Settings of the corner steps.
#[derive(Debug, Clone, Copy, PartialEq)]
#[non_exhaustive]
pub struct CornerParams {
    /// Look for corners at all (default `true`).
    pub enabled: bool,
    /// Smallest turning angle of a corner, in degrees (default 30; 0° is a straight
    /// continuation, 180° a reversal).
    pub min_angle_deg: Real,
}

impl Default for CornerParams {
    fn default() -> Self {
        CornerParams {
            enabled: true,
            min_angle_deg: 30.0,
        }
    }
}

crate::setters::with_setters!(CornerParams {
    with_enabled => enabled: bool,
    with_min_angle_deg => min_angle_deg: Real,
});

impl CornerParams {
    /// Refuses an angle outside `(0, 180)`.
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] (`corner-angle`).
    pub fn validate(&self) -> Result<()> {
        if !(self.min_angle_deg > 0.0 && self.min_angle_deg < 180.0) {
            return Err(Error::InvalidParameter {
                name: "corner-angle",
                value: self.min_angle_deg.to_string(),
                reason: "the corner angle is a turning angle in degrees, between 0 and 180 \
                         (exclusive)"
                    .into(),
            });
        }
        Ok(())
    }
}

/// A sharp corner of a fitted curve.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Corner<const D: usize> {
    /// Where it is (a point of the curve: the curve interpolates it).
    pub position: Point<D>,
    /// The turning angle, in degrees: the angle between the directions of the two edges
    /// meeting there, taken along the curve (0° = straight on).
    pub angle_deg: Real,
    /// The curve parameter at the corner (a knot of multiplicity `p`).
    pub parameter: Real,
}

/// A candidate of step 1: the fit point and the directions of the edges before and after it
/// (both along the curve).
#[derive(Debug, Clone, Copy)]
struct Candidate<const D: usize> {
    index: usize,
    turn: Real,
    before: (Point<D>, Point<D>),
    after: (Point<D>, Point<D>),
}

/// A placed corner: where, and the unit directions from it along its two edges (`back` into
/// the edge before it, `ahead` into the one after).
#[derive(Debug, Clone, Copy)]
struct Placed<const D: usize> {
    index: usize,
    position: Point<D>,
    back: Point<D>,
    ahead: Point<D>,
}

impl<const D: usize> Placed<D> {
    fn turn_deg(&self) -> Real {
        (180.0
            - dot(&self.back, &self.ahead)
                .clamp(-1.0, 1.0)
                .acos()
                .to_degrees())
        .max(0.0)
    }
}

/// Distance from `q` to the ray `from + t d`, `t ≥ 0`.
fn ray_distance<const D: usize>(q: &Point<D>, from: &Point<D>, d: &Point<D>) -> Real {
    let v = sub(q, from);
    let t = dot(&v, d);
    if t <= 0.0 {
        dist(q, from)
    } else {
        dist(&v, &scale(d, t))
    }
}

/// The centroid and unit principal direction of `pts`, the direction oriented from the first
/// point towards the last; `None` for fewer than 3 points or no spread.
fn line_of<const D: usize>(pts: &[Point<D>]) -> Option<(Point<D>, Point<D>)> {
    if pts.len() < 3 {
        return None;
    }
    let sum = pts.iter().fold([0.0; D], |s, p| add(&s, p));
    let mean = scale(&sum, 1.0 / pts.len() as Real);
    let e = principal_axes(pts.iter().copied(), &mean);
    if e.values[0].is_nan() || e.values[0] <= 0.0 {
        return None;
    }
    let mut d = e.vectors[0];
    if dot(&d, &sub(&pts[pts.len() - 1], &pts[0])) < 0.0 {
        d = scale(&d, -1.0);
    }
    Some((mean, d))
}

/// The fit point after (`forward`) or before `j` of `m`, wrapping round a closed curve;
/// `None` past an open curve's end.
fn neighbour(j: usize, m: usize, closed: bool, forward: bool) -> Option<usize> {
    match (forward, closed) {
        (true, _) if j + 1 < m => Some(j + 1),
        (true, true) => Some(0),
        (false, _) if j > 0 => Some(j - 1),
        (false, true) => Some(m - 1),
        _ => None,
    }
}

/// The fit points after (`forward`) or before `i`, nearest first, each with its arc length
/// from `i`: at most `m − 1` of them, wrapping round a closed curve (so the last is the point
/// just on the other side of `i`), stopping at an open curve's end.
fn along<const D: usize>(
    pts: &[Point<D>],
    closed: bool,
    i: usize,
    forward: bool,
) -> impl Iterator<Item = (usize, Real)> + '_ {
    let m = pts.len();
    let (mut j, mut s) = (i, 0.0);
    (1..m).map_while(move |_| {
        let next = neighbour(j, m, closed, forward)?;
        s += dist(&pts[j], &pts[next]);
        j = next;
        Some((j, s))
    })
}

/// The fit points within the window `[gap, reach]` of arc length before (`step = −1`) or
/// after (`+1`) point `i`, in curve order; empty when an open curve ends first.
fn window<const D: usize>(
    pts: &[Point<D>],
    closed: bool,
    i: usize,
    forward: bool,
    gap: Real,
    reach: Real,
    out: &mut Vec<Point<D>>,
) {
    out.clear();
    for (j, s) in along(pts, closed, i, forward) {
        if j == i || s > reach {
            break;
        }
        if s >= gap {
            out.push(pts[j]);
        }
    }
    if !forward {
        out.reverse();
    }
}

/// Step 1: fit points where the lines of the windows before and after turn by at least
/// `min_turn_deg`, and by more than at any other fit point within `reach` of arc length.
fn candidates<const D: usize>(
    pts: &[Point<D>],
    closed: bool,
    gap: Real,
    reach: Real,
    min_turn_deg: Real,
) -> Vec<Candidate<D>> {
    let m = pts.len();
    let mut before = Vec::new();
    let mut after = Vec::new();
    let mut turns: Vec<Option<Candidate<D>>> = vec![None; m];
    for (i, slot) in turns.iter_mut().enumerate() {
        window(pts, closed, i, false, gap, reach, &mut before);
        window(pts, closed, i, true, gap, reach, &mut after);
        // Each window must span at least half its length, so an open curve's last few fit
        // points are not taken for a corner.
        let spans =
            |w: &[Point<D>]| w.len() >= 3 && dist(&w[0], &w[w.len() - 1]) >= 0.5 * (reach - gap);
        if !(spans(&before) && spans(&after)) {
            continue;
        }
        let (Some(b), Some(a)) = (line_of(&before), line_of(&after)) else {
            continue;
        };
        let turn = dot(&b.1, &a.1).clamp(-1.0, 1.0).acos().to_degrees();
        if turn >= min_turn_deg {
            *slot = Some(Candidate {
                index: i,
                turn,
                before: b,
                after: a,
            });
        }
    }
    // Local maxima of the turn within `reach` (ties to the smaller index).
    let mut out = Vec::new();
    for c in turns.iter().flatten() {
        let i = c.index;
        let mut beats_all = true;
        for forward in [false, true] {
            for (j, s) in along(pts, closed, i, forward) {
                if j == i || s > reach {
                    break;
                }
                if let Some(o) = &turns[j] {
                    if o.turn > c.turn || (o.turn == c.turn && j < i) {
                        beats_all = false;
                    }
                }
            }
        }
        if beats_all {
            out.push(*c);
        }
    }
    out
}

/// Where the lines `a + s u` and `b + t v` come closest (the midpoint of their closest
/// points); `None` when they are within 5° of parallel.
fn meet<const D: usize>(
    a: &Point<D>,
    u: &Point<D>,
    b: &Point<D>,
    v: &Point<D>,
) -> Option<Point<D>> {
    let uv = dot(u, v);
    let det = 1.0 - uv * uv;
    if det < (5.0 as Real).to_radians().sin().powi(2) {
        return None;
    }
    let w = sub(a, b);
    let (du, dv) = (dot(&w, u), dot(&w, v));
    let s = (uv * dv - du) / det;
    let t = (dv - uv * du) / det;
    let p = add_scaled(a, u, s);
    let q = add_scaled(b, v, t);
    Some(scale(&add(&p, &q), 0.5))
}

/// Whether step 1 finds any candidate on the curve through `fit_points` with ordering radius
/// `h`: when it does not, the input points need not be indexed at all.
pub(crate) fn any_candidate<const D: usize>(
    fit_points: &[Point<D>],
    closed: bool,
    h: Real,
    params: &CornerParams,
) -> bool {
    params.enabled
        && fit_points.len() >= 7
        && !candidates(
            fit_points,
            closed,
            WINDOW_GAP * h,
            WINDOW_REACH * h,
            params.min_angle_deg,
        )
        .is_empty()
}

/// What steps 2–3 need of the cloud: the input points (a subsample of the kept ones is
/// enough), an index over them, and the scales.
pub(crate) struct CornerData<'a, const D: usize> {
    /// Input points near the curve.
    pub points: &'a [Point<D>],
    /// Index over `points`.
    pub index: &'a NeighbourIndex<D>,
    /// The ordering radius `h`.
    pub h: Real,
    /// The cloud's half-thickness.
    pub half_thickness: Real,
}

/// Steps 2–3 for one candidate: the corner placed from the input points, or `None` when the
/// two lines do not meet, the placement wanders off, the turn falls below `min_turn_deg`, or
/// a fillet wider than [`FILLET_MAX`] half-thicknesses fits the points round it better.
fn place<const D: usize>(
    c: &Candidate<D>,
    fit_point: &Point<D>,
    data: &CornerData<'_, D>,
    smooth: &PolylineIndex<D>,
    min_turn_deg: Real,
) -> Option<Placed<D>> {
    let reach = WINDOW_REACH * data.h;
    let start = meet(&c.before.0, &c.before.1, &c.after.0, &c.after.1).unwrap_or(*fit_point);
    let mut placed = Placed {
        index: c.index,
        position: start,
        back: scale(&c.before.1, -1.0),
        ahead: c.after.1,
    };
    // Points nearer the corner than this are not given to either edge.
    let ambiguous = data.half_thickness.max(WINDOW_GAP * data.h);
    let mut sides: [Vec<Point<D>>; 2] = [Vec::new(), Vec::new()];
    for _ in 0..PLACE_ROUNDS {
        if dist(&placed.position, fit_point) > reach {
            return None;
        }
        let (b, a) = edge_lines(&placed, data, ambiguous, reach, &mut sides)?;
        let q = meet(&b.0, &b.1, &a.0, &a.1)?;
        // The edges run away from the corner: orient each line from the corner to its points.
        let orient = |line: (Point<D>, Point<D>)| {
            if dot(&sub(&line.0, &q), &line.1) < 0.0 {
                scale(&line.1, -1.0)
            } else {
                line.1
            }
        };
        placed = Placed {
            index: c.index,
            position: q,
            back: orient(b),
            ahead: orient(a),
        };
    }
    // A corner turns as far close in as further out; a bend's secants turn less the shorter
    // they are.
    let (b, a) = edge_lines(&placed, data, ambiguous, 0.5 * reach, &mut sides)?;
    let close_turn = 180.0 - dot(&b.1, &a.1).clamp(-1.0, 1.0).acos().to_degrees();
    if close_turn < CLOSE_TURN_SHARE * placed.turn_deg() {
        return None;
    }
    if dist(&placed.position, fit_point) > reach || placed.turn_deg() < min_turn_deg {
        return None;
    }
    // The tests: the rays explain the points near the corner clearly better than the smooth
    // curve, and no fillet wider than the cloud's half-thickness explains them better still.
    let versus = |radius: Real| {
        let (mut model, mut curve, mut n) = (0.0, 0.0, 0usize);
        data.index
            .for_each_within(&placed.position, radius, |j, _| {
                let q = &data.points[j];
                let r = ray_distance(q, &placed.position, &placed.back).min(ray_distance(
                    q,
                    &placed.position,
                    &placed.ahead,
                ));
                model += r * r;
                let s = smooth.distance(q);
                curve += s * s;
                n += 1;
            });
        (n, model, curve)
    };
    // Near the corner the rays must do clearly better, over the whole reach no worse: the
    // secants of a rounded bend meet near its crest but part from it on either side.
    let (n, model, curve) = versus(TEST_RADIUS * data.half_thickness.max(Real::MIN_POSITIVE));
    if n < 5 || model > MODEL_GAIN * curve {
        return None;
    }
    let (_, model, curve) = versus(reach);
    if model > curve {
        return None;
    }
    if best_fillet(&placed, data, reach) > FILLET_MAX * data.half_thickness {
        return None;
    }
    Some(placed)
}

/// The lines of the two edges of `c`: the input points within `reach` of it and not within
/// `ambiguous`, each given to the ray it lies nearer (and ahead along), a line fitted to each
/// side's points and oriented along its ray. `None` when a side has fewer than 5 points.
#[allow(clippy::type_complexity)]
fn edge_lines<const D: usize>(
    c: &Placed<D>,
    data: &CornerData<'_, D>,
    ambiguous: Real,
    reach: Real,
    sides: &mut [Vec<Point<D>>; 2],
) -> Option<((Point<D>, Point<D>), (Point<D>, Point<D>))> {
    sides.iter_mut().for_each(Vec::clear);
    let p = c.position;
    data.index.for_each_within(&p, reach, |j, _| {
        let q = &data.points[j];
        if dist(q, &p) < ambiguous {
            return;
        }
        let (d0, d1) = (ray_distance(q, &p, &c.back), ray_distance(q, &p, &c.ahead));
        let (side, dir) = if d0 <= d1 {
            (0, &c.back)
        } else {
            (1, &c.ahead)
        };
        if dot(&sub(q, &p), dir) > 0.0 {
            sides[side].push(*q);
        }
    });
    if sides[0].len() < 5 || sides[1].len() < 5 {
        return None;
    }
    let line = |pts: &[Point<D>], along: &Point<D>| -> Option<(Point<D>, Point<D>)> {
        let (m, mut d) = line_of(pts)?;
        if dot(&d, along) < 0.0 {
            d = scale(&d, -1.0);
        }
        Some((m, d))
    };
    Some((line(&sides[0], &c.back)?, line(&sides[1], &c.ahead)?))
}

/// Distance from `q` to the two rays of `c` joined by a circular fillet of radius `rho`
/// tangent to both (`rho = 0`: the rays themselves). `cot` is the cotangent and `sin` the sine
/// of half the angle between the rays, `bisector` the unit vector between them.
fn fillet_distance<const D: usize>(
    q: &Point<D>,
    c: &Placed<D>,
    rho: Real,
    (cot, sin, bisector): (Real, Real, &Point<D>),
) -> Real {
    let t = rho * cot;
    let v = sub(q, &c.position);
    let (sb, sa) = (dot(&v, &c.back), dot(&v, &c.ahead));
    let line = |s: Real, d: &Point<D>| dist(&v, &scale(d, s));
    let mut best = Real::INFINITY;
    if sb >= t {
        best = best.min(line(sb, &c.back));
    }
    if sa >= t {
        best = best.min(line(sa, &c.ahead));
    }
    if sb < t && sa < t {
        if rho > 0.0 {
            let centre = add_scaled(&c.position, bisector, rho / sin);
            best = best.min((dist(q, &centre) - rho).abs());
        } else {
            best = best.min(dist(q, &c.position));
        }
    }
    best
}

/// The fillet radius (on a geometric grid from 0) whose rays-and-fillet model fits the input
/// points within `radius` of the corner best, by the sum of squared distances.
fn best_fillet<const D: usize>(c: &Placed<D>, data: &CornerData<'_, D>, radius: Real) -> Real {
    let Some(bisector) = crate::point::normalize(&add(&c.back, &c.ahead)) else {
        return 0.0;
    };
    let half = 0.5 * dot(&c.back, &c.ahead).clamp(-1.0, 1.0).acos();
    let (sin, cos) = half.sin_cos();
    if sin <= 1e-6 {
        return 0.0;
    }
    let cot = cos / sin;
    let mut near: Vec<Point<D>> = Vec::new();
    data.index
        .for_each_within(&c.position, radius, |j, _| near.push(data.points[j]));
    // Fillets whose tangent points stay within the radius.
    let rho_max = radius / cot.max(1e-9);
    let step = 0.25 * data.half_thickness.max(Real::MIN_POSITIVE);
    let score = |rho: Real| -> Real {
        near.iter()
            .map(|q| {
                let d = fillet_distance(q, c, rho, (cot, sin, &bisector));
                d * d
            })
            .sum()
    };
    let (mut best_rho, mut best) = (0.0, score(0.0));
    let mut rho = step;
    while rho <= rho_max {
        let e = score(rho);
        if e < best {
            (best_rho, best) = (rho, e);
        }
        rho *= FILLET_GRID;
    }
    best_rho
}

/// Steps 1–3: the corners of the curve through `fit_points` (in order, `closed` as fitted),
/// whose smooth fit's samples are `smooth`.
fn find<const D: usize>(
    fit_points: &[Point<D>],
    closed: bool,
    data: &CornerData<'_, D>,
    smooth: &[Point<D>],
    params: &CornerParams,
) -> Vec<Placed<D>> {
    if !params.enabled || fit_points.len() < 7 {
        return Vec::new();
    }
    let smooth = PolylineIndex::new(smooth, closed);
    let found = candidates(
        fit_points,
        closed,
        WINDOW_GAP * data.h,
        WINDOW_REACH * data.h,
        params.min_angle_deg,
    );
    let mut placed: Vec<Placed<D>> = found
        .iter()
        .filter_map(|c| place(c, &fit_points[c.index], data, &smooth, params.min_angle_deg))
        .collect();
    // Two candidates that settle on one corner keep the sharper one.
    placed.sort_by_key(|p| p.index);
    let mut kept: Vec<Placed<D>> = Vec::with_capacity(placed.len());
    for p in placed {
        match kept.last_mut() {
            Some(last) if dist(&last.position, &p.position) < WINDOW_GAP * data.h * 2.0 => {
                if p.turn_deg() > last.turn_deg() {
                    *last = p;
                }
            }
            _ => kept.push(p),
        }
    }
    if closed && kept.len() > 1 {
        let (first, last) = (kept[0], kept[kept.len() - 1]);
        if dist(&first.position, &last.position) < WINDOW_GAP * data.h * 2.0 {
            if last.turn_deg() > first.turn_deg() {
                kept[0] = last;
            }
            kept.pop();
        }
    }
    kept
}

/// The fit points with each corner's rounded zone replaced by the corner point, and where
/// each corner now sits in that list.
///
/// The zone of a corner: the fit points next to it (on each side, up to [`WINDOW_REACH`]`·h`
/// of arc length) that lie further than `tolerance` from the line of their edge.
fn splice<const D: usize>(
    pts: &[Point<D>],
    closed: bool,
    corners: &[Placed<D>],
    h: Real,
    tolerance: Real,
) -> (Vec<Point<D>>, Vec<usize>) {
    let m = pts.len();
    let mut drop = vec![false; m];
    let reach = WINDOW_REACH * h;
    for c in corners {
        drop[c.index] = true;
        for (forward, dir) in [(false, &c.back), (true, &c.ahead)] {
            for (j, s) in along(pts, closed, c.index, forward) {
                let v = sub(&pts[j], &c.position);
                let off = dist(&v, &scale(dir, dot(&v, dir)));
                // A point behind the corner along its own edge is part of the rounded zone.
                if s > reach || (off <= tolerance && dot(&v, dir) > 0.0) {
                    break;
                }
                drop[j] = true;
            }
        }
    }
    let mut out = Vec::with_capacity(m + corners.len());
    let mut at = Vec::with_capacity(corners.len());
    let mut next_corner = 0;
    for (i, p) in pts.iter().enumerate() {
        while next_corner < corners.len() && corners[next_corner].index == i {
            at.push(out.len());
            out.push(corners[next_corner].position);
            next_corner += 1;
        }
        // An open curve keeps its end points.
        let end = !closed && (i == 0 || i + 1 == m);
        if !drop[i] || end {
            out.push(*p);
        }
    }
    (out, at)
}

/// Points `a … b` with points added on the chords until there are at least `k`.
fn at_least<const D: usize>(mut pts: Vec<Point<D>>, k: usize) -> Vec<Point<D>> {
    while pts.len() < k {
        // Split the longest chord.
        let (i, _) = pts
            .windows(2)
            .enumerate()
            .map(|(i, w)| (i, dist(&w[0], &w[1])))
            .fold((0, -1.0), |a, b| if b.1 > a.1 { b } else { a });
        let mid = scale(&add(&pts[i], &pts[i + 1]), 0.5);
        pts.insert(i + 1, mid);
    }
    pts
}

/// What [`fit_with_corners`] returns: the joined fit, the fit points it used, and the corners.
pub(crate) struct CornerFit<const D: usize> {
    pub fit: Fit<D>,
    pub fit_points: Vec<Point<D>>,
    pub corners: Vec<Corner<D>>,
}

/// Steps 1–4: finds the corners of the curve through `fit_points` and, if there are any, fits
/// it in pieces joined at them with `params` (an open fit per piece; `closed` is the curve's
/// own). `tolerance` is the distance from its edge's line
/// under which a fit point is no longer part of a corner's rounded zone. `None` when there is
/// no corner (keep the smooth fit).
///
/// # Errors
/// The errors of [`fit`] and [`BSpline::new`].
pub(crate) fn fit_with_corners<const D: usize>(
    fit_points: &[Point<D>],
    closed: bool,
    data: &CornerData<'_, D>,
    smooth: &[Point<D>],
    corner_params: &CornerParams,
    params: &FitParams,
    tolerance: Real,
) -> Result<Option<CornerFit<D>>> {
    let corners = find(fit_points, closed, data, smooth, corner_params);
    if corners.is_empty() {
        return Ok(None);
    }
    let (pts, at) = splice(fit_points, closed, &corners, data.h, tolerance);
    // The pieces, as index ranges of `pts` (inclusive); a closed curve's last piece wraps.
    let mut pieces: Vec<Vec<Point<D>>> = Vec::new();
    if closed {
        for k in 0..at.len() {
            let (a, b) = (at[k], at[(k + 1) % at.len()]);
            let piece: Vec<Point<D>> = if b > a {
                pts[a..=b].to_vec()
            } else {
                pts[a..].iter().chain(pts[..=b].iter()).copied().collect()
            };
            pieces.push(piece);
        }
    } else {
        let mut from = 0;
        for &a in at.iter().chain(std::iter::once(&(pts.len() - 1))) {
            if a > from {
                pieces.push(pts[from..=a].to_vec());
            }
            from = a;
        }
    }
    let p = params.degree;
    let pieces: Vec<Vec<Point<D>>> = pieces.into_iter().map(|q| at_least(q, p + 1)).collect();
    let fits: Vec<Fit<D>> = pieces
        .iter()
        .map(|piece| {
            let m = piece.len();
            let piece_params = params
                .clone()
                .with_closed(false)
                .with_control_points(None)
                .with_max_control_points(Some((m / 2).max(p + 1)));
            fit(piece, &piece_params)
        })
        .collect::<Result<_>>()?;
    // Every piece at the full degree (a piece of p + 1 points keeps it).
    if fits.iter().any(|f| f.curve.degree() != p) {
        return Ok(None);
    }
    let lengths: Vec<Real> = fits
        .iter()
        .map(|f| {
            f.curve
                .sample(64)
                .windows(2)
                .map(|w| dist(&w[0], &w[1]))
                .sum::<Real>()
                .max(Real::MIN_POSITIVE)
        })
        .collect();
    let total: Real = lengths.iter().sum();
    let mut knots: Vec<Real> = vec![0.0; p + 1];
    let mut control: Vec<Point<D>> = Vec::new();
    let mut params_out = Vec::new();
    let mut joins = Vec::new();
    let mut a = 0.0;
    let (mut max_e, mut sq, mut mean, mut count, mut met) = (0.0 as Real, 0.0, 0.0, 0usize, true);
    for (k, f) in fits.iter().enumerate() {
        let span = lengths[k] / total;
        let map = |u: Real| a + span * u;
        let cps = f.curve.control_points();
        let kn = f.curve.knots();
        let n = cps.len();
        if k == 0 {
            control.extend_from_slice(cps);
        } else {
            control.extend_from_slice(&cps[1..]);
        }
        knots.extend(kn[p + 1..n].iter().map(|&u| map(u)));
        let end = if k + 1 == fits.len() { 1.0 } else { map(1.0) };
        if k + 1 < fits.len() {
            knots.extend(std::iter::repeat_n(end, p));
            joins.push(end);
        }
        params_out.extend(
            f.parameters
                .iter()
                .skip(usize::from(k > 0))
                .map(|&u| map(u)),
        );
        max_e = max_e.max(f.max_error);
        let fm = f.parameters.len();
        sq += f.rms_error * f.rms_error * fm as Real;
        mean += f.mean_error * fm as Real;
        count += fm;
        met &= f.tolerance_met;
        a = end;
    }
    knots.extend(std::iter::repeat_n(1.0, p + 1));
    // The corners themselves, exactly (each piece interpolates its ends up to rounding).
    let mut corner_out = Vec::with_capacity(corners.len());
    let mut cp_index = 0;
    let mut starts = Vec::with_capacity(fits.len());
    for f in &fits {
        starts.push(cp_index);
        cp_index += f.curve.control_points().len() - 1;
    }
    let nc = control.len();
    for (k, c) in corners.iter().enumerate() {
        let (idx, u) = if closed {
            // Corner k starts piece k.
            (starts[k], if k == 0 { 0.0 } else { joins[k - 1] })
        } else {
            (starts[k + 1], joins[k])
        };
        control[idx] = c.position;
        if closed && k == 0 {
            control[nc - 1] = c.position;
        }
        corner_out.push(Corner {
            position: c.position,
            angle_deg: c.turn_deg(),
            parameter: u,
        });
    }
    let curve = BSpline::new(p, knots, control, false)?;
    let control_points = curve.control_points().len() - usize::from(closed);
    Ok(Some(CornerFit {
        fit: Fit {
            curve,
            parameters: params_out,
            max_error: max_e,
            rms_error: (sq / count.max(1) as Real).sqrt(),
            mean_error: mean / count.max(1) as Real,
            control_points,
            tolerance_met: met,
        },
        fit_points: pieces
            .iter()
            .enumerate()
            .flat_map(|(k, q)| q.iter().skip(usize::from(k > 0)).copied())
            .collect(),
        corners: corner_out,
    }))
}

/// `n` samples of `curve` evenly in parameter, each corner's parameter taking the place of the
/// nearest sample so the samples pass through every corner.
pub fn samples_through<const D: usize>(
    curve: &BSpline<D>,
    n: usize,
    corners: &[Corner<D>],
) -> Vec<Point<D>> {
    let mut us = curve.sample_parameters(n);
    if us.len() >= 2 {
        for c in corners {
            let k = us
                .iter()
                .enumerate()
                .min_by(|a, b| {
                    (a.1 - c.parameter)
                        .abs()
                        .total_cmp(&(b.1 - c.parameter).abs())
                })
                .map(|(k, _)| k)
                .unwrap_or(0);
            us[k] = c.parameter;
        }
    }
    us.iter().map(|&u| curve.evaluate(u)).collect()
}
