//! The profile's ends on the axis: a surface of revolution whose profile reaches the axis is
//! closed there (a bottle's base, a bowl's bottom), but the curve pipeline stops about one
//! neighbourhood radius short of any open end. Such an end is carried to the axis.

use crate::bspline::BSpline;
use crate::bspline::{fit, FitParams, ToleranceCriterion};
use crate::error::Result;
use crate::point::{add_scaled, dist, normalize, Point, Real};
use crate::reconstruct::Reconstruction;

/// Carries each open end of `profile` that lies near the axis (`ρ = 0`) onto it, and keeps
/// the whole profile on the side `ρ ≥ 0`. Returns which ends are on the axis.
///
/// # Algorithm
/// An end is near the axis when `ρ < close`, or when `ρ < reach` and the curve arrives there
/// heading towards the axis (its tangent within 45° of the inward radial direction: a
/// bottle's base, not a rim), or when `ρ < supported` and the cloud itself goes on to the
/// axis: at least 5 points lie closer to the axis than half the end's `ρ`, within `ρ` of the
/// end's height (a dense scan, whose band reaches the axis though the curve stops short). Such an end is continued along its tangent to `ρ = 0` when the tangent heads
/// towards the axis (at least 12° from parallel to it), else straight across to `(0, z)`; fit
/// points are added along that piece at the fit points' own spacing, and the B-spline is
/// refitted through them with the profile's degree, tolerance and count rule. The end control
/// point is then set on the axis exactly (a clamped end interpolates its control point) and
/// every control point's `ρ` clamped at 0, so the curve (inside its control polygon) never
/// crosses the axis. Not in the paper.
///
/// # Errors
/// The refit's (none in practice: the fit points only grew).
pub fn carry_ends_to_axis(
    profile: &mut Reconstruction<2>,
    cloud: &[Point<2>],
    close: Real,
    reach: Real,
    supported: Real,
) -> Result<[bool; 2]> {
    let curve = &profile.curve;
    if curve.closed || curve.samples.len() < 2 {
        return Ok([false, false]);
    }
    let spline = curve.fit.curve.clone();
    let (u0, u1) = spline.domain();
    let fit_points = &curve.ordering.fit_points;
    let spacing = if fit_points.len() > 1 {
        fit_points
            .windows(2)
            .map(|w| dist(&w[0], &w[1]))
            .sum::<Real>()
            / (fit_points.len() - 1) as Real
    } else {
        close
    }
    .max(Real::MIN_POSITIVE);
    let first = spline.evaluate(u0);
    let last = spline.evaluate(u1);
    let d0 = spline.derivative(u0, 1);
    let d1 = spline.derivative(u1, 1);
    let inward = |d: Point<2>| normalize(&d).is_some_and(|t| t[0] < -0.7);
    let goes_on = |p: Point<2>| {
        p[0] < supported
            && cloud
                .iter()
                .filter(|u| u[0] < 0.5 * p[0] && (u[1] - p[1]).abs() < p[0])
                .take(5)
                .count()
                == 5
    };
    let near = |p: Point<2>, outward: Point<2>| {
        p[0] < close || (p[0] < reach && inward(outward)) || goes_on(p)
    };
    let on = [near(first, [-d0[0], -d0[1]]), near(last, d1)];
    if on == [false, false] {
        return Ok(on);
    }
    let piece = |end: Point<2>, outward: Point<2>| -> Vec<Point<2>> {
        let t = normalize(&outward).unwrap_or([-1.0, 0.0]);
        let target = if t[0] < -0.2 {
            add_scaled(&end, &t, end[0] / -t[0])
        } else {
            [0.0, end[1]]
        };
        let target = [0.0, target[1]];
        let n = (dist(&end, &target) / spacing).ceil().max(1.0) as usize;
        (1..=n)
            .map(|k| crate::point::lerp(&end, &target, k as Real / n as Real))
            .collect()
    };
    let mut points = Vec::with_capacity(fit_points.len() + 16);
    if on[0] {
        let mut head = piece(first, [-d0[0], -d0[1]]);
        head.reverse();
        points.extend(head);
        points.push(first);
    }
    points.extend_from_slice(fit_points);
    if on[1] {
        points.push(last);
        points.extend(piece(last, d1));
    }
    let params = &curve.params;
    let m = points.len();
    let fit_params = FitParams::default()
        .with_degree(params.degree)
        .with_control_points((!params.control_points_automatic).then_some(params.control_points))
        .with_tolerance(params.fit_tolerance)
        .with_closed(false)
        .with_max_control_points(Some((m / 2).max(params.degree + 1)))
        .with_criterion(ToleranceCriterion::Rms);
    let mut fitted = fit(&points, &fit_params)?;
    let c = &fitted.curve;
    let mut cps: Vec<Point<2>> = c.control_points().to_vec();
    let k = cps.len();
    if on[0] {
        cps[0][0] = 0.0;
    }
    if on[1] {
        cps[k - 1][0] = 0.0;
    }
    for p in &mut cps {
        p[0] = p[0].max(0.0);
    }
    fitted.curve = BSpline::new(c.degree(), c.knots().to_vec(), cps, false)?;
    let samples = fitted.curve.sample(profile.curve.params.samples);
    profile.curve.params.control_points = fitted.curve.control_points().len();
    profile.curve.samples = samples;
    profile.curve.ordering.fit_points = points;
    profile.curve.fit = fitted;
    Ok(on)
}
