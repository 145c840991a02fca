//! Least-squares B-spline fit of ordered points (paper §5; P&T §9.4.1, algorithm A9.7).

use super::banded::Envelope;
use super::basis::{basis_funs, find_span};
use super::evaluate::Projector;
use super::knots::{averaging_knots_open, chord_parameters, periodic_knots};
use super::BSpline;
use crate::error::{Error, Result};
use crate::point::{add_scaled, dist, scale, sub, validate_finite, Point, Real};

/// Consecutive points closer than this share of the cloud's radius count as repeated.
const REPEAT_EPS: Real = 1e-12;

/// Parameters of [`fit`]; build with [`FitParams::default`] and the `with_*` setters.
#[derive(Debug, Clone, PartialEq)]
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
    /// plain fit of P&T). A tiny value such as `1e-6` keeps a fit with nearly as many control
    /// points as data fair on noisy points; it no longer interpolates, and end points of an
    /// open curve are still interpolated. Not in the paper.
    pub smoothing: Real,
}

impl Default for FitParams {
    fn default() -> Self {
        FitParams {
            degree: 2,
            control_points: None,
            tolerance: 1e-3,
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
///    `p` and solved by a banded Cholesky. Closed (*departs from P&T and the paper*): a periodic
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
/// * [`Error::Fit`] when the normal equations are numerically singular.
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
    if !(radius > 0.0 && radius.is_finite()) {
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
        None => problem.search(lo, hi, tol)?,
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
        tolerance_met: max_error <= params.tolerance,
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
            let t = averaging_knots_open(self.ubar, n, self.p);
            solve_open(self.distinct, self.ubar, &t, self.p, self.smoothing)?
        };
        let errors = measure(&curve, self.all);
        Ok(Trial { n, curve, errors })
    }

    /// The smallest count in `[lo, hi]` meeting `tol` (doubling, then bisection), or the best
    /// tried.
    fn search(&self, lo: usize, hi: usize, tol: Real) -> Result<Trial<D>> {
        let mut best: Option<Trial<D>> = None;
        let mut last_err = None;
        let mut try_n = |n: usize, best: &mut Option<Trial<D>>| -> Option<Trial<D>> {
            match self.trial(n) {
                Ok(t) => {
                    if best.as_ref().is_none_or(|b| t.errors.max < b.errors.max) {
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
        let meets = |t: &Option<Trial<D>>| t.as_ref().is_some_and(|t| t.errors.max <= tol);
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
            None => {
                Err(last_err.unwrap_or_else(|| Error::Fit("no control point count tried".into())))
            }
        }
    }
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

/// The open fit with end interpolation on a given clamped knot vector (P&T eqs. 9.63–9.67).
pub(crate) fn solve_open<const D: usize>(
    q: &[Point<D>],
    ubar: &[Real],
    t: &[Real],
    p: usize,
    smoothing: Real,
) -> Result<BSpline<D>> {
    let n = t.len() - p - 1;
    let m = q.len();
    let mut cps = vec![[0.0; D]; n];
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
        let l = a.cholesky().ok_or_else(|| {
            Error::Fit(format!(
                "singular normal equations for {n} control points of degree {p} and {m} points"
            ))
        })?;
        l.solve_factored(&mut rhs);
        cps[1..n - 1].copy_from_slice(&rhs);
    }
    BSpline::new(p, t.to_vec(), cps, false)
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
    let l = a.cholesky().ok_or_else(|| {
        Error::Fit(format!(
            "singular periodic normal equations for {nu} control points of degree {p} and {} points",
            q.len()
        ))
    })?;
    l.solve_factored(&mut rhs);
    let mut cps = rhs;
    cps.extend_from_within(0..p);
    BSpline::new(p, t.to_vec(), cps, true)
}
