//! Least-squares B-spline fit of ordered points (paper §5; P&T §9.4.1, algorithm A9.7).

use super::banded::Envelope;
use super::basis::{basis_funs, find_span};
use super::evaluate::Projector;
use super::knots::{averaging_knots_open, chord_parameters, periodic_knots, resampled_knots_open};
use super::BSpline;
use crate::error::{Error, FitError, Result};
use crate::point::{add_scaled, dist, scale, sub, validate_finite, Point, Real};

/// Smallest relative Cholesky pivot accepted from the averaging knots of P&T eq. (9.68)
/// before the open fit falls back to [`resampled_knots_open`] (a condition number of ~1e8).
const MIN_PIVOT: Real = 1e-8;

/// Consecutive points closer than this share of the cloud's radius count as repeated.
const REPEAT_EPS: Real = 1e-12;

/// Parameters of [`fit`]; build with [`FitParams::default`] and the `with_*` setters.
#[derive(Debug, Clone, PartialEq)]
#[non_exhaustive]
pub struct FitParams {
    /// Degree `p ≥ 1` of the curve. Default 2, the paper's quadratic (§5). Lowered to
    /// `m − 1` when only `m ≤ p` distinct points are given (so two points give a line segment);
    /// the degree used is [`BSpline::degree`] of the result.
    pub degree: usize,
    /// Number of control points; for a closed curve, of *distinct* control points. `None`
    /// (default) chooses the smallest count that meets [`FitParams::tolerance`].
    pub control_points: Option<usize>,
    /// Largest point-to-curve distance wanted when the count is automatic, in the data's
    /// units. Default `1e-3`; the reconstruction pipeline sets it from the cloud's thickness.
    /// Ignored when [`FitParams::control_points`] is fixed.
    pub tolerance: Real,
    /// Which distance statistic must meet [`FitParams::tolerance`] when the count is
    /// automatic: the largest (default, the CAD meaning of a fit tolerance) or the RMS, which
    /// one stray point cannot drive to the control-point cap.
    pub criterion: ToleranceCriterion,
    /// Fit a closed (periodic) curve through points that go once around a loop; the first
    /// point is not repeated at the end (if it is, the repeat is dropped). Default `false`.
    pub closed: bool,
    /// Upper bound of the automatic count (distinct control points). Default `None`: as many
    /// as there are distinct points, where the fit interpolates.
    pub max_control_points: Option<usize>,
    /// Weight `λ ≥ 0` of an optional penalty on the second differences of the control points,
    /// `λ · (tr NᵀN / tr DᵀD) · Σ |P_{i−1} − 2P_i + P_{i+1}|²`, added to the least-squares
    /// objective; the trace ratio makes `λ` independent of the number of points and control
    /// points (the fit runs in normalised coordinates, so also of units). Default `0` (the
    /// plain fit of P&T). Around `1e-6` it is negligible, `1e-2`–`1e-1` damps the wiggles of a
    /// fit with nearly as many control points as noisy data, and `1` flattens visibly. The fit
    /// then no longer interpolates; end points of an open curve still are. Not in the paper.
    pub smoothing: Real,
}

impl Default for FitParams {
    fn default() -> Self {
        FitParams {
            degree: 2,
            control_points: None,
            tolerance: 1e-3,
            criterion: ToleranceCriterion::Max,
            closed: false,
            max_control_points: None,
            smoothing: 0.0,
        }
    }
}

impl FitParams {
    /// Sets [`FitParams::degree`].
    pub fn with_degree(mut self, degree: usize) -> Self {
        self.degree = degree;
        self
    }
    /// Sets [`FitParams::control_points`].
    pub fn with_control_points(mut self, control_points: Option<usize>) -> Self {
        self.control_points = control_points;
        self
    }
    /// Sets [`FitParams::criterion`].
    pub fn with_criterion(mut self, criterion: ToleranceCriterion) -> Self {
        self.criterion = criterion;
        self
    }

    /// Sets [`FitParams::tolerance`].
    pub fn with_tolerance(mut self, tolerance: Real) -> Self {
        self.tolerance = tolerance;
        self
    }
    /// Sets [`FitParams::closed`].
    pub fn with_closed(mut self, closed: bool) -> Self {
        self.closed = closed;
        self
    }
    /// Sets [`FitParams::max_control_points`].
    pub fn with_max_control_points(mut self, max_control_points: Option<usize>) -> Self {
        self.max_control_points = max_control_points;
        self
    }
    /// Sets [`FitParams::smoothing`].
    pub fn with_smoothing(mut self, smoothing: Real) -> Self {
        self.smoothing = smoothing;
        self
    }
}

/// The result of [`fit`]: the curve and how well it fits.
#[derive(Debug, Clone, PartialEq)]
pub struct Fit<const D: usize> {
    /// The fitted curve (degree possibly lowered, see [`FitParams::degree`]).
    pub curve: BSpline<D>,
    /// The chord-length parameter `ū_k` each input point was fitted at, one per input point
    /// in input order (repeated points share one). Open: in `[0, 1]`; closed: in the domain.
    pub parameters: Vec<Real>,
    /// Largest distance of an input point to the curve (by [`BSpline::project`]).
    pub max_error: Real,
    /// Root mean square of those distances.
    pub rms_error: Real,
    /// Mean of those distances.
    pub mean_error: Real,
    /// Number of control points chosen; for a closed curve, of distinct ones (the curve
    /// stores `degree` more, wrapped).
    pub control_points: usize,
    /// Whether `max_error ≤ tolerance`. With an automatic count that cannot meet the tolerance
    /// this is `false` and the result is the best count tried; with a fixed count it is
    /// reported for information.
    pub tolerance_met: bool,
}

/// Fits a B-spline curve of degree `p` to ordered points by least squares.
///
/// # Algorithm
/// P&T §9.4.1 (algorithm A9.7 in spirit), as the paper's §5 step:
/// 1. The points are centred on their centroid and scaled to unit radius, so conditioning does
///    not depend on placement or units; repeated consecutive points (closer than `1e-12` of
///    that radius) are fitted once, so no chord is zero.
/// 2. Chord-length parameters `ū_k` normalised to `[0, 1]` (P&T eq. 9.5; closed: the closing
///    chord is included).
/// 3. Open: a clamped knot vector by averaging (P&T eqs. 9.68–9.69), `P_0` and `P_{n−1}` equal
///    to the first and last data point (end interpolation), and the interior control points
///    from the normal equations `NᵀN P = R` (eq. 9.66), which are banded with half-bandwidth
///    `p` and solved by a banded Cholesky. *Departure:* when those knots leave the equations
///    ill-conditioned (smallest relative pivot below `1e-8`, which happens as `n` approaches
///    `m`), the knots are recomputed by averaging resampled parameters (eq. 9.8 applied to
///    `n` parameters interpolated evenly from the `ū_k`), which stays well conditioned up to
///    interpolation. Closed (*departs from P&T and the paper*): a periodic
///    fit with periodic averaging knots and cyclic normal equations (band plus wrap-around
///    corners), stored wrapped (see [`BSpline`]), `C^{p−1}` across the seam.
/// 4. *Departs from the paper's fixed count*: with [`FitParams::control_points`] `None`, the
///    smallest count in `[p + 1, min(max, m)]` (`m` distinct points) whose maximum
///    point-to-curve distance, measured by projection, meets the tolerance: doubling from
///    `p + 1`, then bisection. If none does, the best count tried is returned with
///    `tolerance_met = false`.
///
/// Each trial costs `O(m p²)` for the solve plus `O(m n)` for the error by projection.
///
/// # Errors
/// * [`Error::InvalidParameter`] for degree 0 (`"degree"`); a fixed count below `p + 1` or
///   above the number of distinct points (`"control-points"`); `max_control_points < p + 1`
///   (`"max-control-points"`); a negative or non-finite `tolerance` or `smoothing`.
/// * [`Error::NonFinite`] for a NaN or infinite coordinate.
/// * [`Error::TooFewPoints`] for fewer than 2 points (closed: 3), also after repeated points
///   are merged.
/// * [`Error::Degenerate`] when all points coincide.
/// * [`Error::Fit`] when the normal equations are numerically singular, or the coordinates
///   are so large that distances overflow.
pub fn fit<const D: usize>(points: &[Point<D>], params: &FitParams) -> Result<Fit<D>> {
    check_params(params)?;
    validate_finite(points)?;
    let closed = params.closed;
    let needed = if closed { 3 } else { 2 };
    if points.len() < needed {
        return Err(Error::TooFewPoints {
            stage: "B-spline fit",
            needed,
            got: points.len(),
        });
    }

    // 1. Normalise: centroid and radius.
    let inv = 1.0 / points.len() as Real;
    let centre: Point<D> = points
        .iter()
        .fold([0.0; D], |acc, q| add_scaled(&acc, q, inv));
    let radius = points.iter().map(|q| dist(q, &centre)).fold(0.0, Real::max);
    let magnitude = centre.iter().fold(0.0, |m: Real, c| m.max(c.abs()));
    let coincide = points.iter().all(|q| q == &points[0]);
    if !radius.is_finite() {
        return Err(FitError::Overflow { radius }.into());
    }
    if coincide || radius <= 4.0 * Real::EPSILON * magnitude {
        return Err(Error::Degenerate {
            points: points.len(),
        });
    }
    let normalised: Vec<Point<D>> = points
        .iter()
        .map(|q| scale(&sub(q, &centre), 1.0 / radius))
        .collect();

    // Merge repeated consecutive points (and, closed, trailing repeats of the first).
    let mut distinct: Vec<Point<D>> = Vec::with_capacity(points.len());
    let mut rep: Vec<usize> = Vec::with_capacity(points.len());
    for q in &normalised {
        match distinct.last() {
            Some(last) if dist(last, q) <= REPEAT_EPS => {}
            _ => distinct.push(*q),
        }
        rep.push(distinct.len() - 1);
    }
    if closed {
        while distinct.len() > 1 && dist(&distinct[distinct.len() - 1], &distinct[0]) <= REPEAT_EPS
        {
            let last = distinct.len() - 1;
            distinct.pop();
            rep.iter_mut().filter(|r| **r == last).for_each(|r| *r = 0);
        }
    }
    let m = distinct.len();
    if m < needed {
        return Err(Error::TooFewPoints {
            stage: "B-spline fit (distinct points)",
            needed,
            got: m,
        });
    }

    // 2. Parameters; the degree is lowered when there are too few points.
    let ubar = chord_parameters(&distinct, closed).ok_or(Error::Degenerate {
        points: points.len(),
    })?;
    let p = params.degree.min(m - 1);
    let lo = p + 1;
    let mut hi = m;
    if let Some(k) = params.max_control_points {
        if k < lo {
            return Err(Error::InvalidParameter {
                name: "max-control-points",
                value: k.to_string(),
                reason: format!("degree {p} needs at least {lo} control points"),
            });
        }
        hi = hi.min(k);
    }
    let tol = params.tolerance / radius;

    let problem = Problem {
        distinct: &distinct,
        all: &normalised,
        ubar: &ubar,
        p,
        closed,
        smoothing: params.smoothing,
    };
    let best = match params.control_points {
        Some(n) => {
            if n < lo || n > m {
                return Err(Error::InvalidParameter {
                    name: "control-points",
                    value: n.to_string(),
                    reason: format!(
                        "degree {p} with {m} distinct points allows {lo} to {m} control points"
                    ),
                });
            }
            problem.trial(n)?
        }
        None => problem.search(lo, hi, tol, params.criterion)?,
    };

    // Map back to the data's coordinates.
    let Trial { n, curve, errors } = best;
    let mut cps: Vec<Point<D>> = curve
        .control_points()
        .iter()
        .map(|c| add_scaled(&centre, c, radius))
        .collect();
    if !closed {
        // End interpolation, exactly in the input's own coordinates.
        cps[0] = points[0];
        let last = cps.len() - 1;
        cps[last] = points[points.len() - 1];
    }
    let curve = BSpline::new(p, curve.knots().to_vec(), cps, closed)?;
    let max_error = errors.max * radius;
    Ok(Fit {
        curve,
        parameters: rep.iter().map(|&r| ubar[r]).collect(),
        max_error,
        rms_error: errors.rms * radius,
        mean_error: errors.mean * radius,
        control_points: n,
        tolerance_met: match params.criterion {
            ToleranceCriterion::Max => max_error,
            ToleranceCriterion::Rms => errors.rms * radius,
        } <= params.tolerance,
    })
}

fn check_params(params: &FitParams) -> Result<()> {
    let bad = |name: &'static str, value: String, reason: &str| {
        Err(Error::InvalidParameter {
            name,
            value,
            reason: reason.into(),
        })
    };
    if params.degree == 0 {
        return bad("degree", "0".into(), "the degree must be at least 1");
    }
    if !(params.tolerance >= 0.0 && params.tolerance.is_finite()) {
        return bad(
            "tolerance",
            params.tolerance.to_string(),
            "must be finite and non-negative",
        );
    }
    if !(params.smoothing >= 0.0 && params.smoothing.is_finite()) {
        return bad(
            "smoothing",
            params.smoothing.to_string(),
            "must be finite and non-negative",
        );
    }
    Ok(())
}

/// Distances of the input points to a curve (normalised units).
#[derive(Debug, Clone, Copy, PartialEq)]
struct Errors {
    max: Real,
    rms: Real,
    mean: Real,
}

/// One fitted count: the curve in normalised coordinates and its errors.
#[derive(Debug, Clone)]
struct Trial<const D: usize> {
    n: usize,
    curve: BSpline<D>,
    errors: Errors,
}

/// The normalised fitting problem shared by every trial count.
struct Problem<'a, const D: usize> {
    distinct: &'a [Point<D>],
    all: &'a [Point<D>],
    ubar: &'a [Real],
    p: usize,
    closed: bool,
    smoothing: Real,
}

impl<const D: usize> Problem<'_, D> {
    /// Fits `n` (distinct) control points and measures the errors of all input points.
    fn trial(&self, n: usize) -> Result<Trial<D>> {
        let curve = if self.closed {
            let t = periodic_knots(self.ubar, n, self.p);
            solve_closed(self.distinct, self.ubar, &t, self.p, n, self.smoothing)?
        } else {
            // P&T's averaging first; when n approaches m its clamped end spans crowd and the
            // normal equations lose conditioning, so fall back to averaging resampled
            // parameters, which stays well conditioned up to interpolation.
            let t = averaging_knots_open(self.ubar, n, self.p);
            match solve_open(self.distinct, self.ubar, &t, self.p, self.smoothing) {
                Ok((c, pivot)) if pivot >= MIN_PIVOT => c,
                first => {
                    let t = resampled_knots_open(self.ubar, n, self.p);
                    match solve_open(self.distinct, self.ubar, &t, self.p, self.smoothing) {
                        Ok((c, _)) => c,
                        Err(e) => first.map_err(|_| e)?.0,
                    }
                }
            }
        };
        let errors = measure(&curve, self.all);
        Ok(Trial { n, curve, errors })
    }

    /// The smallest count in `[lo, hi]` meeting `tol` (doubling, then bisection), or the best
    /// tried.
    fn search(
        &self,
        lo: usize,
        hi: usize,
        tol: Real,
        criterion: ToleranceCriterion,
    ) -> Result<Trial<D>> {
        let stat = |e: &Errors| match criterion {
            ToleranceCriterion::Max => e.max,
            ToleranceCriterion::Rms => e.rms,
        };
        let mut best: Option<Trial<D>> = None;
        let mut last_err = None;
        let mut try_n = |n: usize, best: &mut Option<Trial<D>>| -> Option<Trial<D>> {
            match self.trial(n) {
                Ok(t) => {
                    if best
                        .as_ref()
                        .is_none_or(|b| stat(&t.errors) < stat(&b.errors))
                    {
                        *best = Some(t.clone());
                    }
                    Some(t)
                }
                Err(e) => {
                    last_err = Some(e);
                    None
                }
            }
        };
        let meets = |t: &Option<Trial<D>>| t.as_ref().is_some_and(|t| stat(&t.errors) <= tol);
        let mut fail = None;
        let mut ok: Option<Trial<D>> = None;
        let mut n = lo;
        loop {
            let t = try_n(n, &mut best);
            if meets(&t) {
                ok = t;
                break;
            }
            fail = Some(n);
            if n >= hi {
                break;
            }
            n = (2 * n).min(hi);
        }
        if let Some(mut good) = ok {
            let mut low = fail.unwrap_or(lo - 1);
            while good.n - low > 1 {
                let mid = low + (good.n - low) / 2;
                let t = try_n(mid, &mut best);
                if meets(&t) {
                    good = t.expect("meets implies Some");
                } else {
                    low = mid;
                }
            }
            return Ok(good);
        }
        match best {
            Some(b) => Ok(b),
            None => Err(last_err.unwrap_or_else(|| FitError::NoCountTried.into())),
        }
    }
}

/// The statistic of the point-to-curve distances that an automatic control-point count must
/// bring within the tolerance.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, serde::Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum ToleranceCriterion {
    /// The largest distance.
    #[default]
    Max,
    /// The root-mean-square distance.
    Rms,
}

/// Max, RMS and mean distance of `points` to `curve`, by projection.
fn measure<const D: usize>(curve: &BSpline<D>, points: &[Point<D>]) -> Errors {
    let proj = Projector::new(curve);
    let (mut max, mut sum, mut sum2) = (0.0 as Real, 0.0, 0.0);
    for q in points {
        let d = proj.project(q).2;
        max = max.max(d);
        sum += d;
        sum2 += d * d;
    }
    let k = points.len() as Real;
    Errors {
        max,
        rms: (sum2 / k).sqrt(),
        mean: sum / k,
    }
}

/// Adds `λ' DᵀD` for the second differences of consecutive control points to the normal
/// equations. `unknown(i)` maps control point `i` to its unknown (or `None` when fixed),
/// `fixed(i)` gives the fixed ones, whose terms go to the right-hand side.
fn add_smoothing<const D: usize>(
    a: &mut Envelope,
    rhs: &mut [Point<D>],
    rows: &[[usize; 3]],
    lambda: Real,
    unknown: impl Fn(usize) -> Option<usize>,
    fixed: impl Fn(usize) -> Point<D>,
) {
    const C: [Real; 3] = [1.0, -2.0, 1.0];
    for row in rows {
        for x in 0..3 {
            let Some(ux) = unknown(row[x]) else { continue };
            for y in 0..3 {
                let w = lambda * C[x] * C[y];
                match unknown(row[y]) {
                    Some(uy) if uy <= ux => a.add(ux, uy, w),
                    Some(_) => {}
                    None => rhs[ux] = add_scaled(&rhs[ux], &fixed(row[y]), -w),
                }
            }
        }
    }
}

/// `λ · tr(NᵀN) / tr(DᵀD)` for the smoothing weight `λ`, or 0.
fn smoothing_weight(smoothing: Real, trace_ntn: Real, trace_dtd: Real) -> Real {
    if smoothing > 0.0 && trace_dtd > 0.0 {
        smoothing * trace_ntn / trace_dtd
    } else {
        0.0
    }
}

/// Trace of `DᵀD` over the unknowns.
fn trace_dtd(rows: &[[usize; 3]], unknown: impl Fn(usize) -> Option<usize>) -> Real {
    const C2: [Real; 3] = [1.0, 4.0, 1.0];
    rows.iter()
        .flat_map(|r| (0..3).filter(|&x| unknown(r[x]).is_some()).map(|x| C2[x]))
        .sum()
}

/// The open fit with end interpolation on a given clamped knot vector (P&T eqs. 9.63–9.67),
/// and the smallest relative Cholesky pivot of its normal equations.
pub(crate) fn solve_open<const D: usize>(
    q: &[Point<D>],
    ubar: &[Real],
    t: &[Real],
    p: usize,
    smoothing: Real,
) -> Result<(BSpline<D>, Real)> {
    let n = t.len() - p - 1;
    let m = q.len();
    let mut cps = vec![[0.0; D]; n];
    let mut min_pivot = 1.0;
    cps[0] = q[0];
    cps[n - 1] = q[m - 1];
    if n > 2 {
        let k = n - 2; // unknowns P_1 … P_{n−2}
        let unknown = |i: usize| (1..n - 1).contains(&i).then(|| i - 1);
        let rows: Vec<[usize; 3]> = (1..n - 1).map(|i| [i - 1, i, i + 1]).collect();
        let bw = if smoothing > 0.0 { p.max(2) } else { p };
        let mut a = Envelope::banded(k, bw);
        let mut rhs = vec![[0.0; D]; k];
        let mut nb = vec![0.0; p + 1];
        let mut trace = 0.0;
        for (qk, &u) in q.iter().zip(ubar) {
            let span = find_span(t, p, n, u);
            basis_funs(t, p, span, u, &mut nb);
            // R_k = Q_k − N_0 Q_0 − N_{n−1} Q_m (eq. 9.63), accumulated into Nᵀ R.
            let mut r = *qk;
            for (j, &w) in nb.iter().enumerate() {
                let i = span - p + j;
                if unknown(i).is_none() && w != 0.0 {
                    r = add_scaled(&r, &cps[i], -w);
                }
            }
            for (x, &wx) in nb.iter().enumerate() {
                let Some(ux) = unknown(span - p + x) else {
                    continue;
                };
                rhs[ux] = add_scaled(&rhs[ux], &r, wx);
                trace += wx * wx;
                for (y, &wy) in nb.iter().enumerate().take(x + 1) {
                    if let Some(uy) = unknown(span - p + y) {
                        a.add(ux, uy, wx * wy);
                    }
                }
            }
        }
        let lambda = smoothing_weight(smoothing, trace, trace_dtd(&rows, unknown));
        if lambda > 0.0 {
            let fixed = |i: usize| cps[i];
            add_smoothing(&mut a, &mut rhs, &rows, lambda, unknown, fixed);
        }
        let (l, ratio) = a.cholesky().ok_or_else(|| {
            Error::from(FitError::Singular {
                periodic: false,
                control_points: n,
                degree: p,
                points: m,
            })
        })?;
        min_pivot = ratio;
        l.solve_factored(&mut rhs);
        cps[1..n - 1].copy_from_slice(&rhs);
    }
    Ok((BSpline::new(p, t.to_vec(), cps, false)?, min_pivot))
}

/// The periodic fit on a given wrapped periodic knot vector with `nu` distinct control points.
pub(crate) fn solve_closed<const D: usize>(
    q: &[Point<D>],
    ubar: &[Real],
    t: &[Real],
    p: usize,
    nu: usize,
    smoothing: Real,
) -> Result<BSpline<D>> {
    let nw = nu + p;
    let bw = if smoothing > 0.0 { p.max(2) } else { p };
    let mut a = Envelope::cyclic(nu, bw);
    let mut rhs = vec![[0.0; D]; nu];
    let mut nb = vec![0.0; p + 1];
    let mut trace = 0.0;
    let (lo, hi) = (t[p], t[nw]);
    for (qk, &u) in q.iter().zip(ubar) {
        // Parameters lie in [t_p, t_nw) by construction; wrap defensively.
        let u = if u < lo || u >= hi {
            lo + (u - lo).rem_euclid(hi - lo)
        } else {
            u
        };
        let span = find_span(t, p, nw, u);
        basis_funs(t, p, span, u, &mut nb);
        for (x, &wx) in nb.iter().enumerate() {
            let ux = (span - p + x) % nu;
            rhs[ux] = add_scaled(&rhs[ux], qk, wx);
            trace += wx * wx;
            for (y, &wy) in nb.iter().enumerate().take(x + 1) {
                let uy = (span - p + y) % nu;
                // Distinct for nu ≥ p + 1; (ux, uy) and (uy, ux) are the same stored entry.
                a.add(ux, uy, wx * wy);
            }
        }
    }
    if smoothing > 0.0 {
        let rows: Vec<[usize; 3]> = (0..nu)
            .map(|i| [(i + nu - 1) % nu, i, (i + 1) % nu])
            .collect();
        let unknown = |i: usize| Some(i);
        let lambda = smoothing_weight(smoothing, trace, trace_dtd(&rows, unknown));
        add_smoothing(&mut a, &mut rhs, &rows, lambda, unknown, |_| [0.0; D]);
    }
    let (l, _) = a.cholesky().ok_or_else(|| {
        Error::from(FitError::Singular {
            periodic: true,
            control_points: nu,
            degree: p,
            points: q.len(),
        })
    })?;
    l.solve_factored(&mut rhs);
    let mut cps = rhs;
    cps.extend_from_within(0..p);
    BSpline::new(p, t.to_vec(), cps, true)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::point::{dot, norm};
    use crate::rng::Rng;

    fn sine(m: usize) -> Vec<Point<2>> {
        (0..m)
            .map(|i| {
                let x = 6.0 * (i as Real / (m - 1) as Real).powf(1.2);
                [x, x.sin()]
            })
            .collect()
    }

    fn noisy_circle(m: usize, sigma: Real, seed: u64) -> Vec<Point<2>> {
        let mut rng = Rng::new(seed);
        (0..m)
            .map(|i| {
                let a = std::f64::consts::TAU * i as Real / m as Real;
                let r = 1.0 + sigma * rng.normal();
                [r * a.cos(), r * a.sin()]
            })
            .collect()
    }

    fn max_sample_gap<const D: usize>(
        a: &BSpline<D>,
        b: &BSpline<D>,
        map: impl Fn(&Point<D>) -> Point<D>,
    ) -> Real {
        a.sample(501)
            .iter()
            .zip(b.sample(501))
            .map(|(x, y)| dist(&map(x), &y))
            .fold(0.0, Real::max)
    }

    #[test]
    fn fit_rejects_degree_zero() {
        let e = fit(&sine(10), &FitParams::default().with_degree(0)).unwrap_err();
        assert!(matches!(e, Error::InvalidParameter { name: "degree", .. }));
    }

    #[test]
    fn fit_rejects_too_few_points() {
        let p = FitParams::default();
        let e = fit::<2>(&[], &p).unwrap_err();
        assert!(matches!(
            e,
            Error::TooFewPoints {
                needed: 2,
                got: 0,
                ..
            }
        ));
        let e = fit(&[[1.0, 2.0]], &p).unwrap_err();
        assert!(matches!(
            e,
            Error::TooFewPoints {
                needed: 2,
                got: 1,
                ..
            }
        ));
        let e = fit(&[[0.0, 0.0], [1.0, 0.0]], &p.clone().with_closed(true)).unwrap_err();
        assert!(matches!(
            e,
            Error::TooFewPoints {
                needed: 3,
                got: 2,
                ..
            }
        ));
        // Three points of which two repeat: two distinct points cannot close a loop.
        let e = fit(&[[0.0, 0.0], [1.0, 0.0], [1.0, 0.0]], &p.with_closed(true)).unwrap_err();
        assert!(matches!(
            e,
            Error::TooFewPoints {
                needed: 3,
                got: 2,
                ..
            }
        ));
    }

    #[test]
    fn fit_rejects_non_finite_points_and_parameters() {
        let p = FitParams::default();
        let e = fit(&[[0.0, 0.0], [Real::NAN, 1.0]], &p).unwrap_err();
        assert!(matches!(
            e,
            Error::NonFinite {
                index: 1,
                axis: 0,
                ..
            }
        ));
        let e = fit(&sine(10), &p.clone().with_tolerance(-1.0)).unwrap_err();
        assert!(matches!(
            e,
            Error::InvalidParameter {
                name: "tolerance",
                ..
            }
        ));
        let e = fit(&sine(10), &p.clone().with_smoothing(Real::NAN)).unwrap_err();
        assert!(matches!(
            e,
            Error::InvalidParameter {
                name: "smoothing",
                ..
            }
        ));
    }

    #[test]
    fn fit_of_coincident_points_is_degenerate() {
        let e = fit(&[[3.0, 4.0]; 5], &FitParams::default()).unwrap_err();
        assert!(matches!(e, Error::Degenerate { points: 5 }));
    }

    #[test]
    fn fit_rejects_control_point_counts_out_of_range() {
        let pts = sine(10);
        for n in [0, 2, 11] {
            let e = fit(&pts, &FitParams::default().with_control_points(Some(n))).unwrap_err();
            assert!(
                matches!(
                    e,
                    Error::InvalidParameter {
                        name: "control-points",
                        ..
                    }
                ),
                "n={n}"
            );
        }
        let e = fit(&pts, &FitParams::default().with_max_control_points(Some(2))).unwrap_err();
        assert!(matches!(
            e,
            Error::InvalidParameter {
                name: "max-control-points",
                ..
            }
        ));
    }

    #[test]
    fn fit_two_points_is_a_line_segment_of_lowered_degree() {
        let pts = [[1.0, 2.0, 3.0], [4.0, 6.0, 3.0]];
        let f = fit(&pts, &FitParams::default()).unwrap();
        assert_eq!(f.curve.degree(), 1);
        assert_eq!(f.curve.control_points(), &pts);
        assert_eq!(f.curve.evaluate(0.5), [2.5, 4.0, 3.0]);
        assert_eq!(f.parameters, vec![0.0, 1.0]);
        assert!(f.max_error < 1e-15 && f.tolerance_met);
    }

    #[test]
    fn fit_three_closed_points_interpolates_a_smooth_loop() {
        let pts = [[0.0, 0.0], [2.0, 0.0], [1.0, 1.5]];
        let f = fit(&pts, &FitParams::default().with_closed(true)).unwrap();
        assert_eq!(f.curve.degree(), 2);
        assert_eq!(f.control_points, 3);
        assert_eq!(f.curve.control_points().len(), 5);
        assert!(f.max_error < 1e-12, "{}", f.max_error);
    }

    #[test]
    fn fit_merges_repeated_consecutive_points() {
        let mut pts = sine(30);
        pts.insert(10, pts[10]);
        pts.insert(10, pts[10]);
        pts.push(pts[pts.len() - 1]);
        let f = fit(&pts, &FitParams::default().with_tolerance(1e-3)).unwrap();
        assert_eq!(f.parameters.len(), pts.len());
        assert_eq!(f.parameters[10], f.parameters[12]);
        assert!(f.parameters.iter().all(|u| u.is_finite()));
        assert!(f.parameters.windows(2).all(|w| w[0] <= w[1]));
        assert!(f.tolerance_met);
        assert_eq!(f.curve.evaluate(1.0), pts[pts.len() - 1]);
    }

    #[test]
    fn closed_fit_drops_a_repeated_first_point() {
        let mut pts = noisy_circle(40, 0.0, 1);
        let f1 = fit(&pts, &FitParams::default().with_closed(true)).unwrap();
        pts.push(pts[0]);
        let f2 = fit(&pts, &FitParams::default().with_closed(true)).unwrap();
        assert_eq!(f2.parameters[40], 0.0);
        assert_eq!(f1.control_points, f2.control_points);
        assert!(max_sample_gap(&f1.curve, &f2.curve, |x| *x) < 1e-3);
    }

    #[test]
    fn straight_line_of_collinear_points_is_straight() {
        let (a, d) = ([3.0, -1.0, 2.0], [0.6, 0.0, 0.8]);
        let pts: Vec<Point<3>> = (0..100)
            .map(|i| add_scaled(&a, &d, 5.0 * (i as Real / 99.0).powi(2)))
            .collect();
        let f = fit(&pts, &FitParams::default().with_tolerance(1e-9)).unwrap();
        assert!(f.max_error < 1e-12, "{}", f.max_error);
        for s in f.curve.sample(1000) {
            let v = sub(&s, &a);
            let off = norm(&sub(&v, &scale(&d, dot(&v, &d))));
            assert!(off < 1e-12, "{off}");
        }
        assert_eq!(f.control_points, 3);
    }

    #[test]
    fn least_squares_recovers_a_known_open_bspline() {
        let mut rng = Rng::new(21);
        let (p, n) = (2, 9);
        let ubar: Vec<Real> = {
            let mut v: Vec<Real> = (0..60).map(|_| rng.uniform()).collect();
            v.push(0.0);
            v.push(1.0);
            v.sort_by(Real::total_cmp);
            v
        };
        let t = averaging_knots_open(&ubar, n, p);
        let cps: Vec<Point<2>> = (0..n).map(|_| [rng.normal(), rng.normal()]).collect();
        let truth = BSpline::new(p, t.clone(), cps.clone(), false).unwrap();
        let q: Vec<Point<2>> = ubar.iter().map(|&u| truth.evaluate(u)).collect();
        let (got, _) = solve_open(&q, &ubar, &t, p, 0.0).unwrap();
        for (g, c) in got.control_points().iter().zip(&cps) {
            assert!(dist(g, c) < 1e-10);
        }
    }

    #[test]
    fn least_squares_recovers_a_known_periodic_bspline() {
        let mut rng = Rng::new(22);
        for p in 1..=3 {
            let nu = 8;
            let ubar: Vec<Real> = {
                let mut v: Vec<Real> = (0..49).map(|_| rng.uniform() * 0.999).collect();
                v.push(0.0);
                v.sort_by(Real::total_cmp);
                v
            };
            let t = periodic_knots(&ubar, nu, p);
            let mut cps: Vec<Point<3>> = (0..nu)
                .map(|_| [rng.normal(), rng.normal(), rng.normal()])
                .collect();
            cps.extend_from_within(0..p);
            let truth = BSpline::new(p, t.clone(), cps.clone(), true).unwrap();
            let q: Vec<Point<3>> = ubar.iter().map(|&u| truth.evaluate(u)).collect();
            let got = solve_closed(&q, &ubar, &t, p, nu, 0.0).unwrap();
            for (g, c) in got.control_points().iter().zip(&cps) {
                assert!(dist(g, c) < 1e-10, "p={p}");
            }
        }
    }

    #[test]
    fn parabola_is_recovered_to_the_tolerance() {
        let pts: Vec<Point<2>> = (0..80)
            .map(|i| {
                let x = -1.0 + 2.0 * (i as Real / 79.0).powf(1.5);
                [x, x * x]
            })
            .collect();
        // At the data the tolerance is met; between the data the distance to the parabola
        // is of the same order (chord-length parameters are not the parabola's own, so the fit
        // cannot be exact; see `least_squares_recovers_*` for the exact-recovery checks).
        for tol in [1e-3, 1e-5] {
            let f = fit(&pts, &FitParams::default().with_tolerance(tol)).unwrap();
            assert!(f.tolerance_met && f.max_error <= tol);
            let worst = f
                .curve
                .sample(4000)
                .iter()
                .map(|s| (s[1] - s[0] * s[0]).abs() / (1.0 + 4.0 * s[0] * s[0]).sqrt())
                .fold(0.0, Real::max);
            assert!(worst < 2.0 * tol, "tol={tol} worst={worst}");
        }
    }

    #[test]
    fn open_fit_interpolates_its_end_points_exactly() {
        let mut rng = Rng::new(23);
        let pts: Vec<Point<2>> = sine(50)
            .iter()
            .map(|q| [q[0] + 1e6 + 0.01 * rng.normal(), q[1] + 0.01 * rng.normal()])
            .collect();
        for n in [3, 5, 12, 50] {
            let f = fit(&pts, &FitParams::default().with_control_points(Some(n))).unwrap();
            let (a, b) = f.curve.domain();
            assert_eq!(f.curve.evaluate(a), pts[0]);
            assert_eq!(f.curve.evaluate(b), pts[49]);
        }
    }

    #[test]
    fn closed_fit_of_noisy_circle_is_within_noise_and_seam_continuous() {
        let sigma = 0.01;
        let pts = noisy_circle(300, sigma, 24);
        let f = fit(
            &pts,
            &FitParams::default()
                .with_closed(true)
                .with_tolerance(4.0 * sigma),
        )
        .unwrap();
        assert!(f.tolerance_met, "{}", f.max_error);
        assert!(f.rms_error < 1.5 * sigma, "{}", f.rms_error);
        for s in f.curve.sample(1000) {
            assert!((norm(&s) - 1.0).abs() < 2.0 * sigma, "{s:?}");
        }
        let c = &f.curve;
        let (a, b) = c.domain();
        assert!(dist(&c.evaluate(a), &c.evaluate(b)) < 1e-12);
        assert!(dist(&c.derivative(a, 1), &c.derivative(b, 1)) < 1e-9);
        let s = c.sample(10);
        assert_eq!(s[0], s[9]);
    }

    #[test]
    fn closed_fit_of_exact_circle_is_accurate() {
        let pts = noisy_circle(120, 0.0, 0);
        for p in 1..=4 {
            let tol = if p == 1 { 1e-3 } else { 1e-5 };
            let params = FitParams::default()
                .with_closed(true)
                .with_degree(p)
                .with_tolerance(tol);
            let f = fit(&pts, &params).unwrap();
            assert!(f.tolerance_met, "p={p} {}", f.max_error);
            assert_eq!(f.curve.control_points().len(), f.control_points + p);
            if p >= 2 {
                let worst = f
                    .curve
                    .sample(3000)
                    .iter()
                    .map(|s| (norm(s) - 1.0).abs())
                    .fold(0.0, Real::max);
                assert!(worst < 3.0 * tol, "p={p} {worst}");
                let (a, b) = f.curve.domain();
                for k in 1..p {
                    let (da, db) = (f.curve.derivative(a, k), f.curve.derivative(b, k));
                    assert!(dist(&da, &db) < 1e-8 * (1.0 + norm(&da)), "p={p} order {k}");
                }
            }
        }
    }

    #[test]
    fn automatic_count_increases_as_tolerance_decreases_and_meets_it() {
        let pts = sine(200);
        let mut last = 0;
        let mut counts = Vec::new();
        for tol in [1e-1, 1e-2, 1e-3, 1e-4, 1e-5, 1e-6] {
            let f = fit(&pts, &FitParams::default().with_tolerance(tol)).unwrap();
            assert!(f.tolerance_met && f.max_error <= tol, "tol={tol}");
            assert!(f.control_points >= last, "tol={tol}");
            last = f.control_points;
            counts.push(f.control_points);
            // Smallest: one fewer does not meet it (the search bisects to the boundary), and
            // fixing the count reproduces the automatic fit.
            if f.control_points > 3 {
                let fixed = FitParams::default().with_tolerance(tol);
                let g = fit(&pts, &fixed.clone().with_control_points(Some(last - 1))).unwrap();
                assert!(!g.tolerance_met && g.max_error > tol, "tol={tol}");
                let h = fit(&pts, &fixed.with_control_points(Some(last))).unwrap();
                assert_eq!(h, f);
            }
        }
        assert!(counts[0] < counts[counts.len() - 1], "{counts:?}");
    }
}

#[cfg(test)]
mod more_tests {
    use super::*;
    use crate::rng::Rng;

    fn wiggle(m: usize, seed: u64) -> Vec<Point<2>> {
        let mut rng = Rng::new(seed);
        (0..m)
            .map(|i| {
                let x = i as Real / (m - 1) as Real;
                [x, (5.0 * x).sin() + 0.02 * rng.normal()]
            })
            .collect()
    }

    fn samples_gap<const D: usize>(
        a: &BSpline<D>,
        b: &BSpline<D>,
        map: impl Fn(&Point<D>) -> Point<D>,
    ) -> Real {
        a.sample(401)
            .iter()
            .zip(b.sample(401))
            .map(|(x, y)| dist(&map(x), &y))
            .fold(0.0, Real::max)
    }

    #[test]
    fn unreachable_tolerance_returns_best_count_unmet() {
        let pts = wiggle(60, 31);
        let params = FitParams::default()
            .with_tolerance(1e-9)
            .with_max_control_points(Some(10));
        let f = fit(&pts, &params).unwrap();
        assert!(!f.tolerance_met);
        assert!(f.control_points <= 10);
        for n in 3..=10 {
            let g = fit(&pts, &params.clone().with_control_points(Some(n))).unwrap();
            assert!(g.max_error >= f.max_error || n > 10);
        }
    }

    #[test]
    fn tolerance_zero_goes_to_interpolation() {
        let pts = wiggle(25, 32);
        let f = fit(&pts, &FitParams::default().with_tolerance(0.0)).unwrap();
        assert_eq!(f.control_points, 25);
        assert!(f.max_error < 1e-10, "{}", f.max_error);
    }

    #[test]
    fn fixed_count_is_used_open_and_closed() {
        let pts = wiggle(40, 33);
        let f = fit(&pts, &FitParams::default().with_control_points(Some(7))).unwrap();
        assert_eq!((f.control_points, f.curve.control_points().len()), (7, 7));
        assert_eq!(f.curve.knots().len(), 10);
        let f = fit(
            &pts,
            &FitParams::default()
                .with_closed(true)
                .with_degree(3)
                .with_control_points(Some(7)),
        )
        .unwrap();
        assert_eq!((f.control_points, f.curve.control_points().len()), (7, 10));
        assert_eq!(f.curve.knots().len(), 14);
    }

    #[test]
    fn translating_by_1e6_translates_the_curve() {
        let pts = wiggle(80, 34);
        let off = [1e6, -1e6];
        let moved: Vec<Point<2>> = pts.iter().map(|q| add_scaled(q, &off, 1.0)).collect();
        for closed in [false, true] {
            let params = FitParams::default()
                .with_tolerance(0.05)
                .with_closed(closed);
            let f = fit(&pts, &params).unwrap();
            let g = fit(&moved, &params).unwrap();
            assert_eq!(f.control_points, g.control_points);
            let gap = samples_gap(&f.curve, &g.curve, |x| add_scaled(x, &off, 1.0));
            assert!(gap < 1e-8, "closed={closed} gap={gap}");
            assert!((f.max_error - g.max_error).abs() < 1e-8);
        }
    }

    #[test]
    fn scaling_by_1e_3_scales_the_curve() {
        let pts = wiggle(80, 35);
        let s = 1e-3;
        let small: Vec<Point<2>> = pts.iter().map(|q| scale(q, s)).collect();
        for closed in [false, true] {
            let params = FitParams::default()
                .with_tolerance(0.05)
                .with_closed(closed);
            let f = fit(&pts, &params).unwrap();
            let g = fit(&small, &params.clone().with_tolerance(0.05 * s)).unwrap();
            assert_eq!(f.control_points, g.control_points);
            let gap = samples_gap(&f.curve, &g.curve, |x| scale(x, s));
            assert!(gap < 1e-14, "closed={closed} gap={gap}");
            assert!((f.max_error * s - g.max_error).abs() < 1e-15);
        }
        // A tiny cloud far away: 1e-6 across at 1e6.
        let tiny: Vec<Point<2>> = pts
            .iter()
            .map(|q| [1e6 + 1e-6 * q[0], 1e-6 * q[1]])
            .collect();
        let g = fit(&tiny, &FitParams::default().with_tolerance(0.05e-6)).unwrap();
        assert!(g.tolerance_met, "{}", g.max_error);
    }

    #[test]
    fn fit_3d_helix_and_4d_curve() {
        let helix: Vec<Point<3>> = (0..150)
            .map(|i| {
                let a = 0.1 * i as Real;
                [a.cos(), a.sin(), 0.1 * a]
            })
            .collect();
        let f = fit(&helix, &FitParams::default().with_tolerance(1e-4)).unwrap();
        assert!(f.tolerance_met && f.max_error <= 1e-4);
        let c4: Vec<Point<4>> = (0..60)
            .map(|i| {
                let a = 0.1 * i as Real;
                [a, a * a, a.sin(), a.cos()]
            })
            .collect();
        let f = fit(
            &c4,
            &FitParams::default().with_tolerance(1e-4).with_degree(3),
        )
        .unwrap();
        assert!(f.tolerance_met && f.max_error <= 1e-4);
        assert_eq!(f.curve.evaluate(0.0), c4[0]);
    }

    #[test]
    fn smoothing_makes_an_interpolating_fit_fairer() {
        let pts = wiggle(60, 36);
        let energy = |c: &BSpline<2>| -> Real {
            c.control_points()
                .windows(3)
                .map(|w| {
                    let d = add_scaled(&add_scaled(&w[0], &w[1], -2.0), &w[2], 1.0);
                    d[0] * d[0] + d[1] * d[1]
                })
                .sum()
        };
        for closed in [false, true] {
            let base = FitParams::default()
                .with_closed(closed)
                .with_control_points(Some(60));
            let raw = fit(&pts, &base).unwrap();
            let smooth = fit(&pts, &base.clone().with_smoothing(0.1)).unwrap();
            assert!(
                energy(&smooth.curve) < 0.5 * energy(&raw.curve),
                "closed={closed}"
            );
            assert!(
                smooth.max_error < 0.1,
                "closed={closed} {}",
                smooth.max_error
            );
            if !closed {
                assert_eq!(smooth.curve.evaluate(0.0), pts[0]);
            }
        }
    }

    #[test]
    fn fit_with_nearly_as_many_control_points_as_points_stays_well_conditioned() {
        // P&T's averaging knots alone make these normal equations numerically singular.
        let pts: Vec<Point<2>> = (0..200)
            .map(|i| {
                let x = 6.0 * (i as Real / 199.0).powf(1.2);
                [x, x.sin()]
            })
            .collect();
        for (p, n) in [(2, 190), (2, 199), (3, 198), (4, 197)] {
            let params = FitParams::default()
                .with_degree(p)
                .with_control_points(Some(n));
            let f = fit(&pts, &params).unwrap();
            assert!(f.max_error < 1e-8, "p={p} n={n} {}", f.max_error);
        }
    }

    #[test]
    fn seeded_small_awkward_inputs_never_panic() {
        let mut rng = Rng::new(38);
        for _ in 0..300 {
            let m = 2 + rng.below(12);
            let mut pts: Vec<Point<3>> = Vec::new();
            for _ in 0..m {
                let q = match rng.below(4) {
                    0 if !pts.is_empty() => pts[pts.len() - 1],
                    1 => [rng.uniform(), 2.0 * rng.uniform(), 0.0],
                    _ => [rng.normal(), rng.normal(), 1e6 * rng.normal()],
                };
                pts.push(q);
            }
            let params = FitParams::default()
                .with_degree(1 + rng.below(5))
                .with_closed(rng.below(2) == 0)
                .with_tolerance(10f64.powi(-(rng.below(10) as i32)))
                .with_smoothing(if rng.below(3) == 0 { 1e-3 } else { 0.0 })
                .with_control_points((rng.below(3) == 0).then(|| 1 + rng.below(m + 2)));
            if let Ok(f) = fit(&pts, &params) {
                assert!(f.max_error.is_finite() && f.parameters.len() == m);
                assert!(f.curve.sample(5).iter().flatten().all(|c| c.is_finite()));
            }
        }
    }

    #[test]
    fn fit_is_deterministic() {
        let pts = wiggle(70, 37);
        let params = FitParams::default().with_tolerance(0.03);
        assert_eq!(fit(&pts, &params).unwrap(), fit(&pts, &params).unwrap());
    }
}
