//! Refitting the spine to the whole translated cloud (a departure from the paper's §6, which
//! stops at the curve pipeline's B-spline).
//!
//! The pipeline fits the spine to the few hundred centroids of its ordering walk, with a
//! tolerance made for thick volume clouds; on the much thinner translated cloud of a pipe this
//! leaves the ends up to one ordering step `h` short and lets the fit follow the walk's
//! noise. Every translated point knows where it lies along the first spine, so they can be
//! averaged in short consecutive bins along it and the B-spline fitted again to the bin
//! centroids, with a tolerance set by the centroids' own noise.

use crate::bspline::{fit, Fit, FitParams};
use crate::error::Result;
use crate::metrics::PolylineIndex;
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
    /// RMS distance of the translated points to the pipeline's walk.
    pub translated_rms: Real,
    /// Tolerance of the refit.
    pub tolerance: Real,
    /// Whether the refit is closed.
    pub closed: bool,
    /// Whether the spine was closed here although the pipeline found it open: its ends were
    /// closer than the pipe's diameter `2r`, where two open ends would overlap.
    pub closed_by_gap: bool,
}

/// Sort key of each point along the polyline `walk`: index of its closest segment plus the
/// position on it, extended past the ends of an open polyline (the unclamped position on the
/// first or last segment); and its distance to the polyline.
///
/// The pipeline's ordered walk rather than its B-spline: a fit with nearly as many control
/// points as data can overshoot between two data points, which would scramble the order of
/// the feet; the walk's centroids are data.
fn keys(walk: &[Point<3>], closed: bool, points: &[Point<3>]) -> Vec<(Real, Real)> {
    let index = PolylineIndex::new(walk, closed);
    let m = walk.len();
    points
        .par_iter()
        .map(|q| {
            let Some(c) = index.closest(q) else {
                return (0.0, Real::INFINITY);
            };
            let mut t = c.t;
            if !closed && m >= 2 && (c.segment == 0 || c.segment == m - 2) {
                let (a, b) = (walk[c.segment], walk[c.segment + 1]);
                let ab = sub(&b, &a);
                let l2 = dot(&ab, &ab);
                if l2 > 0.0 {
                    let raw = dot(&sub(q, &a), &ab) / l2;
                    if (c.segment == 0 && raw < 0.0) || (c.segment == m - 2 && raw > 1.0) {
                        t = raw;
                    }
                }
            }
            (c.segment as Real + t, c.distance)
        })
        .collect()
}

/// Refits the spine to bin centroids of the translated cloud.
///
/// # Algorithm
/// 1. Every translated point is sorted by the position of its foot on the polyline `walk`
///    (the pipeline's fit points, closed when `walk_closed`; past an open end, extended along
///    the end segment). The walk's length gives the points per unit length.
/// 2. Consecutive runs of `g` points, `g` the larger of [`MIN_BIN_POINTS`] and the count in
///    a length of [`BIN_LENGTH_VS_RADIUS`]` × r`, are averaged; an open spine gets, before
///    the first and after the last centroid, an end point on the line through the last two
///    centroids, at the outermost point's position plus one mean spacing (the ends of the
///    pipe, not a centroid half a bin inside them).
/// 3. Closed when the walk is, or when its two ends are closer than `2r` (open ends of a
///    pipe that close cannot be: the surfaces would overlap).
/// 4. [`fit`] with tolerance [`TOLERANCE_STANDARD_ERRORS`] × (RMS distance of the translated
///    points to the walk) / √g, the automatic number of control points (at most two per
///    radius of spine length, and at most half the centroids) and `degree`.
///
/// # Errors
/// Those of [`fit`].
pub fn refit_spine(
    walk: &[Point<3>],
    walk_closed: bool,
    translated: &[Point<3>],
    radius: Real,
    degree: usize,
) -> Result<(Fit<3>, Vec<Point<3>>, Refinement)> {
    let pos = keys(walk, walk_closed, translated);
    let mut order: Vec<usize> = (0..translated.len()).collect();
    order.sort_by(|&a, &b| pos[a].0.total_cmp(&pos[b].0).then(a.cmp(&b)));
    let n = translated.len();
    let mut span: Real = walk.windows(2).map(|w| dist(&w[0], &w[1])).sum();
    if walk_closed && walk.len() > 2 {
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
    let gap = match (walk.first(), walk.last()) {
        (Some(a), Some(b)) => dist(a, b),
        _ => Real::INFINITY,
    };
    let closed_by_gap = !walk_closed && walk.len() > 2 && gap < 2.0 * radius;
    let closed = walk_closed || closed_by_gap;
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
    // A pipe's spine cannot bend tighter than its radius (r·κ < 1), so two control points
    // per radius of length are plenty; the cap keeps a scrambled stretch of centroids from
    // driving the fit to near-interpolation, where it overshoots. As for the curve pipeline,
    // the count also stops at half the centroids: with nearly as many control points as
    // centroids the knots crowd a centroid into a span of its own and the spline swings far
    // out between centroids while passing through them (a fuzzed 312-point pipe gave a
    // spine 3 million long with a surface error within bounds).
    let max_cp = ((2.0 * span / radius).ceil() as usize)
        .min(centroids.len() / 2)
        .max(degree + 2);
    let params = FitParams::default()
        .with_max_control_points(Some(max_cp))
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
