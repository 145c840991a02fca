//! Refitting the spine to the whole translated cloud (a departure from the paper's §6, which
//! stops at the curve pipeline's B-spline).
//!
//! The pipeline fits the spine to the few hundred centroids of its ordering walk, with a
//! tolerance made for thick volume clouds; on the much thinner translated cloud of a pipe this
//! leaves the ends up to one ordering step `h` short and lets the fit follow the walk's
//! noise. Every translated point knows where it lies along the first spine, so they can be
//! averaged in short consecutive bins along it and the B-spline fitted again to the bin
//! centroids, with a tolerance set by the centroids' own noise.

use crate::bspline::{fit, BSpline, Fit, FitParams, Projector};
use crate::error::Result;
use crate::point::{add_scaled, dist, dot, normalize, sub, Point, Real};
use rayon::prelude::*;
use serde::Serialize;

/// Fewest translated points per bin.
pub const MIN_BIN_POINTS: usize = 8;

/// Bin length as a share of the radius (when that holds more than [`MIN_BIN_POINTS`]).
pub const BIN_LENGTH_VS_RADIUS: Real = 0.25;

/// Tolerance of the refit in units of the bin centroids' standard error.
pub const TOLERANCE_STANDARD_ERRORS: Real = 3.0;

/// What the refinement did.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Refinement {
    /// Number of bins (= points the refit went through).
    pub bins: usize,
    /// Translated points per bin.
    pub bin_points: usize,
    /// RMS distance of the translated points to the first spine.
    pub translated_rms: Real,
    /// Tolerance of the refit.
    pub tolerance: Real,
    /// Whether the refit is closed.
    pub closed: bool,
    /// Whether the spine was closed here although the pipeline found it open: its ends were
    /// closer than the pipe's diameter `2r`, where two open ends would overlap.
    pub closed_by_gap: bool,
}

/// Sort key of each point along `curve`: the parameter of its foot, extended past the ends
/// of an open curve to first order (`u + ⟨q − C(u), T⟩ / |C′(u)|`), and its distance to the
/// curve.
///
/// Parameters rather than arc length: the first spine may have a sharp excursion between
/// two of its data points, which would inflate arc lengths but leaves the order of the feet
/// alone.
fn keys(curve: &BSpline<3>, points: &[Point<3>]) -> Vec<(Real, Real)> {
    let projector = Projector::new(curve);
    points
        .par_iter()
        .map(|q| {
            let (u, foot, d) = projector.project(q);
            // The tangential offset is 0 at an interior foot (orthogonal) and the distance
            // past the end at an end foot of an open curve; Newton may stop a hair inside the
            // domain there, so no test on u is made.
            let dc = curve.derivative(u, 1);
            let speed2 = dot(&dc, &dc);
            let key = if speed2 > 0.0 && speed2.is_finite() {
                u + dot(&sub(q, &foot), &dc) / speed2
            } else {
                u
            };
            (key, d)
        })
        .collect()
}

/// Refits the spine to bin centroids of the translated cloud.
///
/// # Algorithm
/// 1. Every translated point is sorted by the parameter of its foot on `first` (past an
///    open end, extended along the end tangent). `walk` (the pipeline's fit points) gives
///    the spine's length, hence the points per unit length.
/// 2. Consecutive runs of `g` points, `g` the larger of [`MIN_BIN_POINTS`] and the count in
///    a length of [`BIN_LENGTH_VS_RADIUS`]` × r`, are averaged; an open spine gets, before
///    the first and after the last centroid, an end point on the line through the last two
///    centroids, at the outermost point's position plus one mean spacing (the ends of the
///    pipe, not a centroid half a bin inside them).
/// 3. Closed when `first` is, or when its two ends are closer than `2r` (open ends of a
///    pipe that close cannot be: the surfaces would overlap).
/// 4. [`fit`] with tolerance [`TOLERANCE_STANDARD_ERRORS`] × (RMS distance of the translated
///    points to `first`) / √g, the automatic number of control points and `degree`.
///
/// # Errors
/// Those of [`fit`].
pub fn refit_spine(
    first: &BSpline<3>,
    walk: &[Point<3>],
    translated: &[Point<3>],
    radius: Real,
    degree: usize,
) -> Result<(Fit<3>, Vec<Point<3>>, Refinement)> {
    let pos = keys(first, translated);
    let mut order: Vec<usize> = (0..translated.len()).collect();
    order.sort_by(|&a, &b| pos[a].0.total_cmp(&pos[b].0).then(a.cmp(&b)));
    let n = translated.len();
    let mut span: Real = walk.windows(2).map(|w| dist(&w[0], &w[1])).sum();
    if first.is_closed() && walk.len() > 2 {
        span += dist(&walk[walk.len() - 1], &walk[0]);
    }
    let per_length = n as Real / span.max(Real::MIN_POSITIVE);
    let g = ((BIN_LENGTH_VS_RADIUS * radius * per_length).round() as usize)
        .max(MIN_BIN_POINTS)
        .min(n.max(1));
    let bins = (n / g).max(1);
    let mut centroids: Vec<Point<3>> = Vec::with_capacity(bins + 2);
    for b in 0..bins {
        let (lo, hi) = (b * n / bins, (b + 1) * n / bins);
        let k = (hi - lo) as Real;
        let mut c = [0.0; 3];
        for &i in &order[lo..hi] {
            for a in 0..3 {
                c[a] += translated[i][a] / k;
            }
        }
        centroids.push(c);
    }
    let rms = (pos.iter().map(|p| p.1 * p.1).sum::<Real>() / n as Real).sqrt();
    let (u0, u1) = first.domain();
    let gap = dist(&first.evaluate(u0), &first.evaluate(u1));
    let closed_by_gap = !first.is_closed() && gap < 2.0 * radius;
    let closed = first.is_closed() || closed_by_gap;
    if !closed && centroids.len() >= 2 {
        // Sampled uniformly along the spine, the outermost point falls short of the true end
        // by one mean spacing on average: the end is estimated as the outermost position plus
        // the mean spacing (the unbiased estimate of the end of a uniform distribution).
        let spacing = span / (n - 1).max(1) as Real;
        let m = centroids.len();
        let end = |c: &Point<3>, next: &Point<3>, outermost: &Point<3>| -> Point<3> {
            let t = normalize(&sub(c, next)).unwrap_or([0.0; 3]);
            add_scaled(c, &t, dot(&sub(outermost, c), &t).max(0.0) + spacing)
        };
        let start = end(&centroids[0], &centroids[1], &translated[order[0]]);
        let stop = end(
            &centroids[m - 1],
            &centroids[m - 2],
            &translated[order[n - 1]],
        );
        centroids.insert(0, start);
        centroids.push(stop);
    }
    let tolerance = TOLERANCE_STANDARD_ERRORS * rms / (g as Real).sqrt();
    let params = FitParams::default()
        .with_degree(degree)
        .with_closed(closed)
        .with_tolerance(tolerance);
    let fitted = fit(&centroids, &params)?;
    Ok((
        fitted,
        centroids,
        Refinement {
            bins,
            bin_points: g,
            translated_rms: rms,
            tolerance,
            closed,
            closed_by_gap,
        },
    ))
}
