//! Ordering a thin cloud into a polyline (paper §5, Fig. 11).

use crate::error::{Error, Result};
use crate::linalg::principal_axes;
use crate::mls::{mls_step, Weight};
use crate::neighbours::NeighbourIndex;
use crate::point::{add, dist, dot, normalize, scale, sub, Point, Real};
use crate::rng::Rng;
use crate::stats::median_in_place;

/// Parameters of the ordering walk.
#[derive(Debug, Clone, Copy, PartialEq)]
#[non_exhaustive]
pub struct OrderParams {
    /// Ball radius `h`: the walk steps to the furthest point ahead within `h`.
    pub h: Real,
    /// Seed choosing the start point (when `start` is `None`). Seed 0 starts at the thin point
    /// furthest from the cloud's centroid (moved onto the body of the cloud): a choice that
    /// does not depend on the order of the points or on where the cloud sits, so shuffled,
    /// moved, turned or scaled clouds give the same curve. Other seeds start at a seeded
    /// random point. Either way, further seeded starts are tried when a walk leaves more than
    /// 1% of the cloud unvisited.
    pub seed: u64,
    /// Explicit start point index.
    pub start: Option<usize>,
    /// Largest turn allowed between two steps, in degrees (default 60): a candidate behind
    /// this cone is never taken, so the walk cannot double back.
    pub max_turn_degrees: Real,
    /// Whether a walk that finds nothing ahead may turn a sharp corner (default `true`; see
    /// `Walker::corner_turn`).
    pub corner_turns: bool,
}

crate::setters::with_setters!(OrderParams {
    with_h => h: Real,
    with_seed => seed: u64,
    with_start => start: Option<usize>,
    with_max_turn_degrees => max_turn_degrees: Real,
    with_corner_turns => corner_turns: bool,
});

impl OrderParams {
    /// Ordering with ball radius `h`, seed 0 and the default turn limit.
    pub fn new(h: Real) -> Self {
        OrderParams {
            h,
            seed: 0,
            start: None,
            max_turn_degrees: 60.0,
            corner_turns: true,
        }
    }
}

/// An ordered polyline through a thin cloud.
#[derive(Debug, Clone)]
pub struct Ordering<const D: usize> {
    /// The ordered points (a subset of the thin cloud).
    pub points: Vec<Point<D>>,
    /// Index of each ordered point in the points given to [`order`]; the reconstruction maps
    /// them to input indices ([`crate::reconstruct::order_curve`]).
    pub indices: Vec<u32>,
    /// The points the curve is fitted to: for each step of the walk, the centroids of the thin
    /// points it consumed, in bins of width `h/2` along the local line (local averages across
    /// the cloud's residual width, about two per step), each moved onto the
    /// local quadratic of the thin cloud (which removes the centroid's inward bias on curved
    /// parts), in walk order, plus for an open curve the furthest thin point at each end
    /// (projected the same way).
    pub fit_points: Vec<Point<D>>,
    /// Estimated standard deviation of the fit points about the thin cloud's local curves
    /// (median over the fit points of `1.25 ε* / √n` for the `n` thin points around each).
    pub fit_noise: Real,
    /// Whether the walk came back to its start: a closed curve.
    pub closed: bool,
    /// The start point of the walk (an index like [`Ordering::indices`]).
    pub start: usize,
    /// Thin points never within `h` of the walk (other components, stragglers). For a thin
    /// cloud of more than [`crate::reconstruct::ORDER_POINTS`] points the walk runs on a
    /// subsample of that size and this counts subsample points.
    pub unvisited: usize,
}

const FREE: u32 = u32::MAX;
/// Bins along the local line over `[−h, h]` in which a step's consumed points are averaged.
const BINS: usize = 4;
/// Cosine of the half-angle of the cone searched when bridging a gap (35°).
const BRIDGE_COS: Real = 0.819_152_044;
/// How far from where the walk stopped a corner turn looks for the next edge, in `h`.
const CORNER_REACH: Real = 3.0;
/// A corner turn continues within this many `h` of thin points consumed by the last
/// [`CORNER_STEPS`] steps: the MLS step draws the points of a sharp tip onto its bisector, and
/// leaves a gap of a few `h` along the next edge.
const CORNER_LINK: Real = 2.5;
/// A corner turn continues from thin points consumed by the last this many steps.
const CORNER_STEPS: u32 = 3;
/// A corner turn followed by no more than this many steps is undone.
const CORNER_MIN_STEPS: usize = 2;

struct Walker<'a, const D: usize> {
    pts: &'a [Point<D>],
    index: NeighbourIndex<D>,
    h: Real,
    cos_turn: Real,
    consumed: Vec<u32>,
    ball: Vec<usize>,
    /// Candidates of a step, best first.
    cands: Vec<(Real, usize)>,
    /// Points a step consumed ahead of its centre, with how far ahead.
    ahead: Vec<(Real, usize)>,
    /// Fewest other thin points within `h/2` of a start point (see [`MIN_SUPPORT_SHARE`]).
    min_support: usize,
    /// [`OrderParams::corner_turns`].
    corner_turns: bool,
    /// Support of each thin point, computed when first needed (`u32::MAX` = not yet).
    support_cache: Vec<std::cell::Cell<u32>>,
}

/// The *support* of a thin point is the number of other thin points within `h/2`. Seen from a
/// walk at point `c`, a point with less than this share of the support of `c` is a
/// *straggler*: a stray input point the thinning could not move onto the curve. The walk steps
/// to a straggler only when nothing else lies ahead, never takes one as the end of a walk and
/// undoes trailing steps onto them, so a stray point beyond an open end or beside a closed
/// curve's seam cannot drag the curve out to it. The measure is relative to where the walk is,
/// so a curve whose sampling thins out towards an end keeps its end. A start is moved off
/// points with less than this share of the median support.
pub const MIN_SUPPORT_SHARE: Real = 0.125;

/// The end of a walk skips the furthest `1/END_QUANTILE_SKIP` of the last step's points.
pub const END_QUANTILE_SKIP: usize = 32;

/// Stragglers are judged only from points with at least this support: where the thin cloud
/// itself is this sparse (a thinly sampled tip), a lone point is as likely the curve's own.
pub const MIN_SUPPORT_JUDGED: usize = 8;

impl<const D: usize> Walker<'_, D> {
    /// Number of other thin points within `h/2` of point `j`.
    fn support(&self, j: usize) -> usize {
        let cached = self.support_cache[j].get();
        if cached != u32::MAX {
            return cached as usize;
        }
        let mut n = 0usize;
        self.index
            .for_each_within(&self.pts[j], 0.5 * self.h, |_, _| n += 1);
        let n = n.saturating_sub(1);
        self.support_cache[j].set(n.min(u32::MAX as usize - 1) as u32);
        n
    }

    /// Whether `j` may serve as a start (not a straggler against the median support).
    fn supported(&self, j: usize) -> bool {
        self.min_support == 0 || self.support(j) >= self.min_support
    }

    /// Whether `j` is a straggler for a walk whose current point has support `reference` (see
    /// [`MIN_SUPPORT_SHARE`]).
    fn straggler(&self, reference: usize, j: usize) -> bool {
        reference >= MIN_SUPPORT_JUDGED
            && (self.support(j) as Real) < MIN_SUPPORT_SHARE * reference as Real
    }

    /// Where a walk ending at this step ends: of the points the step consumed ahead of its
    /// centre (`self.ahead`), the one furthest ahead after skipping the furthest
    /// 1/[`END_QUANTILE_SKIP`] (so a lone stray point among many cannot set the end), passing
    /// over stragglers to the next nearer one; `None` when there is none. Supports are looked
    /// up only for the points passed over, so a step costs one or two support queries.
    fn end_point(&mut self, reference: usize) -> Option<Point<D>> {
        let mut ahead = std::mem::take(&mut self.ahead);
        ahead.sort_unstable_by(|a, b| a.0.total_cmp(&b.0).then(a.1.cmp(&b.1)));
        let top = ahead.len().checked_sub(1 + ahead.len() / END_QUANTILE_SKIP);
        let end = top.and_then(|top| {
            ahead[..=top]
                .iter()
                .rev()
                .find(|&&(_, j)| !self.straggler(reference, j))
                .map(|&(_, j)| self.pts[j])
        });
        self.ahead = ahead;
        end
    }

    /// The straggler reference of a walk: the support of its current (last) point. (The median
    /// over the last few points judges too strictly where the sampling thins out towards a tip.)
    fn reference(&self, path: &[usize]) -> usize {
        path.last().map_or(0, |&j| self.support(j))
    }

    fn gather(&mut self, c: &Point<D>) {
        self.ball.clear();
        let ball = &mut self.ball;
        self.index.for_each_within(c, self.h, |j, _| ball.push(j));
        // The kd-tree visits in its own order; sort so ties resolve by index (deterministic).
        self.ball.sort_unstable();
    }

    fn gather_radius(&mut self, c: &Point<D>, radius: Real) {
        self.ball.clear();
        let ball = &mut self.ball;
        self.index.for_each_within(c, radius, |j, _| ball.push(j));
        self.ball.sort_unstable();
    }

    /// The unconsumed point of the current ball that reaches furthest ahead of `c` along the
    /// local line `line`, within the turn cone around `line` and within `radius`.
    ///
    /// The paper takes the point furthest from `P*`; measuring along the local line instead
    /// keeps a straggler off to the side from pulling the walk away from the cloud.
    fn furthest_ahead(
        &mut self,
        c: &Point<D>,
        cur: usize,
        line: &Point<D>,
        cos_turn: Real,
        radius: Real,
        reference: usize,
    ) -> Option<(Real, usize)> {
        self.cands.clear();
        for &j in &self.ball {
            if self.consumed[j] != FREE || j == cur {
                continue;
            }
            let v = sub(&self.pts[j], c);
            let d = dist(&self.pts[j], c);
            let along = dot(&v, line);
            if d == 0.0 || d > radius || along < cos_turn * d {
                continue;
            }
            self.cands.push((along, j));
        }
        // Furthest along first, ties by index; the first that is not a straggler wins, a
        // straggler only when there is nothing else.
        self.cands
            .sort_unstable_by(|a, b| b.0.total_cmp(&a.0).then(a.1.cmp(&b.1)));
        let first = self.cands.first().copied();
        self.cands
            .iter()
            .copied()
            .find(|&(_, j)| !self.straggler(reference, j))
            .or(first)
    }

    /// Where a walk that found nothing ahead turns a sharp corner: the free point within
    /// [`CORNER_REACH`]` h`
    /// of `c` nearest to it that is not a straggler and lies within [`CORNER_LINK`]` h` of a point one of
    /// the last [`CORNER_STEPS`] steps consumed (`step` is this one, whose ball is consumed), so the turn follows the thin cloud round the corner
    /// and never jumps a gap to another part of it. `None` at a real end, where every thin
    /// point round `c` is consumed. `reserved`: the start of the first walk, whose ball the
    /// second walk leaves from and no turn enters.
    ///
    /// A step consumes its whole ball, so where the curve turns by more than the turn cone
    /// (a star's points turn by 140°), the first stretch of the next edge is consumed with it
    /// and what is left of that edge starts about `h` from `c`, in a direction the cone
    /// excludes. Not in the paper, whose curves are smooth.
    fn corner_turn(
        &mut self,
        c: &Point<D>,
        step: u32,
        reference: usize,
        reserved: Option<usize>,
    ) -> Option<(Real, usize)> {
        let reserved = reserved.map(|s| self.pts[s]);
        let keep = std::mem::take(&mut self.ball);
        self.gather_radius(c, CORNER_REACH * self.h);
        let mut cands: Vec<(Real, usize)> = self
            .ball
            .iter()
            .filter(|&&j| self.consumed[j] == FREE)
            .map(|&j| (dist(&self.pts[j], c), j))
            .filter(|&(d, j)| d > 0.0 && reserved.is_none_or(|s| dist(&self.pts[j], &s) > self.h))
            .collect();
        self.ball = keep;
        cands.sort_unstable_by(|a, b| a.0.total_cmp(&b.0).then(a.1.cmp(&b.1)));
        // The next edge holds about as many free points round its first point as a step's
        // half ball: a few free points left beside a fuzzy open end are not an edge.
        let enough = (reference / 3).max(3);
        cands.into_iter().find(|&(_, j)| {
            if self.straggler(reference, j) {
                return false;
            }
            let (mut linked, mut free) = (false, 0usize);
            let link = CORNER_LINK * self.h;
            self.index.for_each_within(&self.pts[j], link, |k, d2| {
                let by = self.consumed[k];
                if by == FREE {
                    free += usize::from(d2 <= self.h * self.h);
                } else {
                    linked |= by + CORNER_STEPS > step;
                }
            });
            linked && free >= enough
        })
    }

    /// The point of the ball around `s` nearest to the ball's centroid, or when that is a
    /// straggler the nearest point that is not: moves a start that fell on a straggler onto the
    /// body of the thin cloud.
    fn settle(&mut self, s: usize) -> usize {
        let c = self.pts[s];
        self.gather(&c);
        if self.ball.is_empty() {
            return s;
        }
        let mut mean = [0.0; D];
        for &j in &self.ball {
            mean = add(&mean, &self.pts[j]);
        }
        let mean = scale(&mean, 1.0 / self.ball.len() as Real);
        let mut best = (Real::INFINITY, s);
        for &j in &self.ball {
            let d = dist(&self.pts[j], &mean);
            if d < best.0 {
                best = (d, j);
            }
        }
        if self.supported(best.1) {
            return best.1;
        }
        // A start on a straggler: the nearest point that is not one.
        self.index
            .nearest(&c, 64)
            .into_iter()
            .map(|(j, _)| j)
            .find(|&j| self.supported(j))
            .unwrap_or(best.1)
    }

    /// Moves `p` onto the local weighted quadratic of the thin points within `h` (one MLS step
    /// centred at `p`). A centroid of the points around an arc lies inside the arc by about
    /// `h²/(6R)`; the quadratic removes that bias while keeping the averaging.
    fn onto_local_quadratic(&mut self, p: &Point<D>) -> (Point<D>, Option<Real>) {
        self.gather(p);
        if self.ball.len() < 3 {
            return (*p, None);
        }
        let members: Vec<(u32, Real)> = self
            .ball
            .iter()
            .map(|&j| (j as u32, dist(&self.pts[j], p)))
            .collect();
        // A local fit must not carry the point away from its data: with as few points as a
        // quadratic has coefficients it interpolates them and can bulge far out (a fuzzed
        // 3-point cloud moved a fit point a whole cloud diagonal beyond the cloud).
        let (mut lo, mut hi) = (*p, *p);
        for &(j, _) in &members {
            let q = &self.pts[j as usize];
            for k in 0..D {
                lo[k] = lo[k].min(q[k]);
                hi[k] = hi[k].max(q[k]);
            }
        }
        let slack = 0.25 * self.h;
        let near_the_ball =
            |q: &Point<D>| (0..D).all(|k| q[k] >= lo[k] - slack && q[k] <= hi[k] + slack);
        match mls_step(self.pts, p, &members, self.h, Weight::Cubic) {
            // ε* is a mean absolute residual: ×1.25 gives a standard deviation for Gaussian
            // scatter, and the average over the ball divides it by √n.
            Some(step) if dist(&step.moved, p) < self.h && near_the_ball(&step.moved) => (
                step.moved,
                Some(1.25 * step.error / (members.len() as Real).sqrt()),
            ),
            _ => (*p, None),
        }
    }

    /// Principal direction of the points in the current ball.
    fn direction(&self, c: &Point<D>) -> Option<Point<D>> {
        if self.ball.len() < 2 {
            return None;
        }
        // Relative to the ball's centre point, so the sums stay well scaled.
        let offsets = || self.ball.iter().map(|&j| sub(&self.pts[j], c));
        let sum = offsets().fold([0.0; D], |s, v| add(&s, &v));
        let mean = scale(&sum, 1.0 / self.ball.len() as Real);
        let e = principal_axes(offsets(), &mean);
        if e.values[0] > 0.0 {
            Some(e.vectors[0])
        } else {
            None
        }
    }

    /// Walks from `start` with initial heading `heading`. `first` marks the first walk, which
    /// consumes only the half ball ahead of the start so the opposite walk can still leave
    /// from it.
    fn walk(&mut self, start: usize, heading: Point<D>, step_id: &mut u32, first: bool) -> Walk<D> {
        let mut walk = Walk {
            points: Vec::new(),
            centroids: Vec::new(),
            end: self.pts[start],
        };
        // For each step: where its centroids start, and the furthest point it consumed that is
        // not a straggler (the end of the walk if it stops there).
        let mut steps: Vec<(usize, Point<D>)> = Vec::new();
        // The walk's centres so far, for the straggler reference.
        let mut path = vec![start];
        let mut cur = start;
        let mut dir = heading;
        let mut first_step = first;
        // Where the last corner turn left the walk: its point count and step count.
        let mut turned: Option<(usize, usize)> = None;
        loop {
            let c = self.pts[cur];
            self.gather(&c);
            let line = self.direction(&c).unwrap_or(dir);
            let line = if dot(&line, &dir) < 0.0 {
                scale(&line, -1.0)
            } else {
                line
            };
            let reference = self.reference(&path);
            let mut best = self.furthest_ahead(&c, cur, &line, self.cos_turn, self.h, reference);
            if best.is_none() {
                // Gap bridging: a sparse thin cloud can have holes a little wider than h.
                // Look up to twice as far, but only in a narrow cone straight ahead.
                let keep = std::mem::take(&mut self.ball);
                self.gather_radius(&c, 2.0 * self.h);
                best = self.furthest_ahead(&c, cur, &line, BRIDGE_COS, 2.0 * self.h, reference);
                self.ball = keep;
            }
            *step_id += 1;
            // Centroids of the consumed points in bins of width h/2 along the line: about two
            // fit points per step, each an average across the thin cloud's residual width.
            let mut bins = [([0.0; D], 0usize); BINS];
            self.ahead.clear();
            for &j in &self.ball {
                if self.consumed[j] != FREE {
                    continue;
                }
                let v = sub(&self.pts[j], &c);
                let along = dot(&v, &line);
                if !first_step || along >= 0.0 {
                    self.consumed[j] = *step_id;
                    let b = (((along / self.h + 1.0) * 0.5 * BINS as Real)
                        .floor()
                        .max(0.0) as usize)
                        .min(BINS - 1);
                    bins[b].0 = add(&bins[b].0, &v);
                    bins[b].1 += 1;
                    if along > 0.0 {
                        self.ahead.push((along, j));
                    }
                }
            }
            let extreme = self.end_point(reference).unwrap_or(c);
            steps.push((walk.centroids.len(), extreme));
            for (sum, count) in bins.iter().filter(|b| b.1 > 0) {
                walk.centroids
                    .push(add(&c, &scale(sum, 1.0 / *count as Real)));
            }
            // The first walk turns only once it has left its start, and never into the ball
            // round the start, which the second walk leaves from.
            if best.is_none()
                && self.corner_turns
                && !first_step
                && !(first && walk.points.len() <= CORNER_MIN_STEPS)
            {
                let reserved = first.then_some(start);
                best = self.corner_turn(&c, *step_id, reference, reserved);
                if best.is_some() {
                    turned = Some((walk.points.len(), steps.len()));
                }
            }
            first_step = false;
            let Some((_, next)) = best else {
                break;
            };
            dir = normalize(&sub(&self.pts[next], &c)).unwrap_or(line);
            self.consumed[next] = *step_id;
            walk.points.push(next);
            path.push(next);
            cur = next;
        }
        // A corner turn must lead onto an edge: one the walk leaves again within
        // [`CORNER_MIN_STEPS`] steps is undone (its points stay consumed).
        if let Some((points, step_count)) = turned {
            if walk.points.len() <= points + CORNER_MIN_STEPS {
                if let Some(&(from, _)) = steps.get(step_count) {
                    walk.centroids.truncate(from);
                }
                steps.truncate(step_count);
                walk.points.truncate(points);
                path.truncate(points + 1);
            }
        }
        // Never end on a straggler: undo trailing steps onto them (their points stay consumed,
        // so no other walk takes them up).
        while let Some(&last) = walk.points.last() {
            path.pop();
            if !self.straggler(self.reference(&path), last) {
                break;
            }
            walk.points.pop();
            let (from, _) = steps.pop().expect("one step per point and one more");
            walk.centroids.truncate(from);
        }
        walk.end = steps.last().map_or(self.pts[start], |s| s.1);
        walk
    }
}

/// One walk of [`order`]: the points stepped to, the centroid of the points each step
/// consumed, and the furthest point consumed by the last step.
struct Walk<const D: usize> {
    points: Vec<usize>,
    centroids: Vec<Point<D>>,
    end: Point<D>,
}

/// Orders a thin cloud: the paper's walk from a (seeded) random point, outwards in both
/// directions.
///
/// # Algorithm
/// Paper §5: at the current point `P*` take the ball `B` of radius `h`, split it by the sign
/// of `⟨v, L*⟩` (`L*` the local line, here the principal axis of `B`, oriented along the walk),
/// and step to the point on the side ahead that reaches furthest (measured along `L*`, where the
/// paper measures the distance from `P*`); repeat from the start in the opposite direction.
/// Beyond the paper:
/// - every point of a ball once visited is *consumed* and never stepped to again, and a step
///   must lie within `max_turn_degrees` of the local line ahead: no double-backs;
/// - the first walk consumes only the half ball ahead of the start, so the second can leave;
/// - when nothing lies ahead within `h`, the walk may bridge a gap of up to `2h` straight
///   ahead (within 35° of the local line) before it ends;
/// - **closed curves**: when the first walk runs out of points within `1.5 h` of its start after
///   at least four steps, the curve is closed and the second walk is skipped.
///
/// # Errors
/// [`Error::InvalidParameter`] for `h ≤ 0`; [`Error::TooFewPoints`] for an empty cloud.
pub fn order<const D: usize>(thin: &[Point<D>], params: &OrderParams) -> Result<Ordering<D>> {
    if !(params.h > 0.0 && params.h.is_finite()) {
        return Err(Error::InvalidParameter {
            name: "h",
            value: params.h.to_string(),
            reason: "the ordering radius must be a positive number".into(),
        });
    }
    if thin.is_empty() {
        return Err(Error::TooFewPoints {
            stage: "ordering",
            needed: 1,
            got: 0,
        });
    }
    let n = thin.len();
    let mut w = Walker {
        pts: thin,
        index: NeighbourIndex::new(thin)?,
        h: params.h,
        cos_turn: params.max_turn_degrees.to_radians().cos(),
        consumed: vec![FREE; n],
        ball: Vec::new(),
        cands: Vec::new(),
        ahead: Vec::new(),
        min_support: 0,
        corner_turns: params.corner_turns,
        support_cache: (0..n).map(|_| std::cell::Cell::new(u32::MAX)).collect(),
    };
    w.min_support = min_support(&w);
    let mut starts = Vec::new();
    match params.start {
        Some(s) if s < n => starts.push(s),
        Some(s) => {
            return Err(Error::InvalidParameter {
                name: "start",
                value: s.to_string(),
                reason: format!("the cloud has {n} points"),
            })
        }
        None => {
            let mut rng = Rng::new(params.seed);
            if params.seed == 0 {
                starts.push(w.settle(furthest_from_centroid(thin)));
            }
            while starts.len() < RETRIES {
                let s = rng.below(n);
                starts.push(w.settle(s));
            }
        }
    }
    // A start on a straggler can end a walk early; retry from other seeded starts while more
    // than 1% of the thin cloud is left unvisited, and keep the walk that visits the most.
    let allowed = n / 100;
    let mut best: Option<Ordering<D>> = None;
    for &start in &starts {
        let o = attempt(&mut w, start);
        let better = best.as_ref().is_none_or(|b| o.unvisited < b.unvisited);
        let done = o.unvisited <= allowed;
        if better {
            best = Some(o);
        }
        if done {
            break;
        }
    }
    Ok(best.expect("at least one start"))
}

/// Drops fit points that do not advance: hooks (a point the path reaches and leaves in
/// opposite directions, which would tie a loop into the curve), then points closer than
/// `min_step` to the last kept one. The end points of an open curve are kept.
fn tidy<const D: usize>(pts: Vec<Point<D>>, closed: bool, min_step: Real) -> Vec<Point<D>> {
    let m = pts.len();
    if m < 4 {
        return pts;
    }
    let hook = |k: usize| -> bool {
        let (prev, next) = if closed {
            ((k + m - 1) % m, (k + 1) % m)
        } else if k == 0 || k == m - 1 {
            return false;
        } else {
            (k - 1, k + 1)
        };
        dot(&sub(&pts[k], &pts[prev]), &sub(&pts[next], &pts[k])) < 0.0
    };
    let unhooked: Vec<Point<D>> = (0..m).filter(|&k| !hook(k)).map(|k| pts[k]).collect();
    let m = unhooked.len();
    let mut kept: Vec<Point<D>> = Vec::with_capacity(m);
    for (k, p) in unhooked.iter().enumerate() {
        let close = |kept: &[Point<D>]| kept.last().is_some_and(|l| dist(l, p) < min_step);
        if !closed && k == m - 1 {
            // The last point of an open curve always stays; a close neighbour makes way.
            while kept.len() > 1 && close(&kept) {
                kept.pop();
            }
            kept.push(*p);
        } else if !close(&kept) {
            kept.push(*p);
        }
    }
    if closed {
        while kept.len() > 3 && dist(&kept[0], &kept[kept.len() - 1]) < min_step {
            kept.pop();
        }
    }
    kept
}

/// The point furthest from the centroid (the smallest index among exact ties).
fn furthest_from_centroid<const D: usize>(pts: &[Point<D>]) -> usize {
    let mut c = [0.0; D];
    for p in pts {
        c = add(&c, p);
    }
    let c = scale(&c, 1.0 / pts.len() as Real);
    let mut best = (Real::NEG_INFINITY, 0);
    for (i, p) in pts.iter().enumerate() {
        let d = dist(p, &c);
        if d > best.0 {
            best = (d, i);
        }
    }
    best.1
}

/// [`MIN_SUPPORT_SHARE`] of the median support (thin points within `h/2`) over a
/// deterministic sample of at most 1,000 thin points; 0 (no straggler test) below 20 points.
fn min_support<const D: usize>(w: &Walker<'_, D>) -> usize {
    let n = w.pts.len();
    if n < 20 {
        return 0;
    }
    let stride = n.div_ceil(1000);
    let mut counts: Vec<usize> = (0..n).step_by(stride).map(|j| w.support(j)).collect();
    let mid = counts.len() / 2;
    let median = *counts.select_nth_unstable(mid).1;
    ((MIN_SUPPORT_SHARE * median as Real).floor() as usize).max(1)
}

/// Starts tried by [`order`] before it settles for the walk that visits the most points.
const RETRIES: usize = 4;

fn attempt<const D: usize>(w: &mut Walker<'_, D>, start: usize) -> Ordering<D> {
    let thin = w.pts;
    w.consumed.iter_mut().for_each(|c| *c = FREE);
    let c0 = thin[start];
    w.gather(&c0);
    let mut heading = w.direction(&c0).unwrap_or_else(|| {
        let mut e = [0.0; D];
        e[0] = 1.0;
        e
    });
    // Orient the first heading canonically (largest component positive) so the result does not
    // depend on the eigen-solver's sign.
    let big = (0..D)
        .max_by(|&a, &b| heading[a].abs().total_cmp(&heading[b].abs()))
        .unwrap_or(0);
    if heading[big] < 0.0 {
        heading = scale(&heading, -1.0);
    }
    w.consumed[start] = 0;
    let mut step_id = 0;
    let forward = w.walk(start, heading, &mut step_id, true);
    let closed = forward.points.len() >= 4
        && forward
            .points
            .last()
            .is_some_and(|&l| dist(&thin[l], &c0) < 1.5 * w.h);
    let backward = if closed {
        None
    } else {
        Some(w.walk(start, scale(&heading, -1.0), &mut step_id, false))
    };
    // A start on a sharp corner (a star's point) can stop the first walk at once: the second
    // then goes round and comes back to the start.
    let closed = closed
        || (forward.points.len() < 4
            && backward.as_ref().is_some_and(|b| {
                b.points.len() >= 4
                    && b.points
                        .last()
                        .is_some_and(|&l| dist(&thin[l], &c0) < 1.5 * w.h)
            }));
    let mut indices: Vec<u32> = Vec::new();
    let mut fit_points = Vec::new();
    if let Some(b) = &backward {
        indices.extend(b.points.iter().rev().map(|&i| i as u32));
        if !closed {
            fit_points.push(b.end);
        }
        fit_points.extend(b.centroids.iter().rev());
    }
    indices.push(start as u32);
    indices.extend(forward.points.iter().map(|&i| i as u32));
    fit_points.extend(forward.centroids.iter());
    if !closed {
        fit_points.push(forward.end);
    }
    let mut noise = Vec::with_capacity(fit_points.len());
    for p in fit_points.iter_mut() {
        // The projection moves a point across the local line only, so the ends keep their
        // reach along the curve while losing their sideways scatter.
        let (q, sigma) = w.onto_local_quadratic(p);
        *p = q;
        noise.extend(sigma);
    }
    let fit_points = tidy(fit_points, closed, 0.25 * w.h);
    let fit_noise = median_in_place(&mut noise).unwrap_or(0.0);
    let unvisited = w.consumed.iter().filter(|&&c| c == FREE).count();
    Ordering {
        points: indices.iter().map(|&i| thin[i as usize]).collect(),
        indices,
        fit_points,
        fit_noise,
        closed,
        start,
        unvisited,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::rng::Rng;

    fn circle(n: usize, seed: u64) -> Vec<Point<2>> {
        let mut rng = Rng::new(seed);
        (0..n)
            .map(|_| {
                let t = rng.range(0.0, std::f64::consts::TAU);
                [5.0 * t.cos(), 5.0 * t.sin()]
            })
            .collect()
    }

    fn check_no_double_back<const D: usize>(o: &Ordering<D>) {
        for w in o.points.windows(3) {
            let a = sub(&w[1], &w[0]);
            let b = sub(&w[2], &w[1]);
            assert!(dot(&a, &b) > 0.0, "double back at {:?}", w);
        }
        let mut seen = o.indices.clone();
        seen.sort();
        seen.dedup();
        assert_eq!(seen.len(), o.indices.len(), "a point visited twice");
    }

    #[test]
    fn single_point_orders_to_itself() {
        let o = order(&[[1.0, 1.0]], &OrderParams::new(0.5)).unwrap();
        assert_eq!(o.indices, vec![0]);
        assert!(!o.closed);
    }

    #[test]
    fn rejects_bad_radius_and_empty_cloud() {
        assert!(order::<2>(&[], &OrderParams::new(1.0)).is_err());
        assert!(order(&[[0.0, 0.0]], &OrderParams::new(-1.0)).is_err());
        assert!(order(&[[0.0, 0.0]], &OrderParams::new(Real::NAN)).is_err());
    }

    #[test]
    fn open_line_is_walked_end_to_end_from_any_start() {
        let pts: Vec<Point<2>> = (0..200).map(|i| [i as Real * 0.05, 0.0]).collect();
        for seed in 0..10 {
            let o = order(
                &pts,
                &OrderParams {
                    seed,
                    ..OrderParams::new(0.3)
                },
            )
            .unwrap();
            assert!(!o.closed);
            check_no_double_back(&o);
            let xs: Vec<Real> = o.points.iter().map(|p| p[0]).collect();
            let (lo, hi) = (
                xs[0].min(*xs.last().unwrap()),
                xs[0].max(*xs.last().unwrap()),
            );
            assert!(lo < 0.3 && hi > 9.95 - 0.3, "{lo} {hi}");
            assert_eq!(o.unvisited, 0);
        }
    }

    #[test]
    fn circle_is_detected_closed_and_arc_open() {
        let pts = circle(2000, 1);
        for seed in 0..5 {
            let o = order(
                &pts,
                &OrderParams {
                    seed,
                    ..OrderParams::new(0.5)
                },
            )
            .unwrap();
            assert!(o.closed, "seed {seed}");
            check_no_double_back(&o);
            assert!(
                o.points.len() > 50 && o.points.len() < 120,
                "{}",
                o.points.len()
            );
        }
        let arc: Vec<Point<2>> = pts.into_iter().filter(|p| p[1] > -3.0).collect();
        let o = order(&arc, &OrderParams::new(0.5)).unwrap();
        assert!(!o.closed);
        check_no_double_back(&o);
    }

    #[test]
    fn same_seed_same_order() {
        let pts = circle(500, 9);
        let a = order(
            &pts,
            &OrderParams {
                seed: 4,
                ..OrderParams::new(0.5)
            },
        )
        .unwrap();
        let b = order(
            &pts,
            &OrderParams {
                seed: 4,
                ..OrderParams::new(0.5)
            },
        )
        .unwrap();
        assert_eq!(a.indices, b.indices);
    }
}
