//! How a fitted curve is judged against a known centre curve (docs/METHOD.md §5).
//!
//! Both curves are polylines (the fit densely sampled, the truth from
//! [`crate::generate`]). Every distance is measured from a *vertex* of one polyline to the
//! *segments* of the other, exactly ([`crate::point::point_segment_distance`], accelerated by
//! [`PolylineIndex`]); nothing is densified. With ≥ 1000 fit samples and ≥ 4000 truth
//! vertices the vertex-to-segment figures are within a sag (`κ h²/8`) of the continuous ones.
//!
//! docs/METHOD.md §5.2 divides the distances by the cloud's mean half-thickness and takes the coverage
//! tolerance to be one half-thickness; [`compare_polylines`] leaves that division to the
//! caller, so that it can also be used with other units.

mod index;
mod intersections;
pub mod network;
#[cfg(test)]
mod tests;

pub use index::{Closest, PolylineIndex};
pub use intersections::self_intersections_2d;
pub use network::{compare_network, NetworkScore, NodeKind};

use crate::point::{dist, Point, Real};

/// The figures of one fit-versus-truth comparison (docs/METHOD.md §5.2). Divide the distances by the
/// cloud's mean half-thickness to compare across shapes.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Comparison {
    /// Two-sided Hausdorff distance: `max(fit_to_truth_max, truth_to_fit_max)`.
    pub hausdorff: Real,
    /// Symmetric mean distance: the average of the arc-length-weighted mean distance from the
    /// fit to the truth and that from the truth to the fit.
    pub mean_distance: Real,
    /// Largest distance from a fit vertex to the truth.
    pub fit_to_truth_max: Real,
    /// Largest distance from a truth vertex to the fit (large when the fit misses a part).
    pub truth_to_fit_max: Real,
    /// Share, in `[0, 1]`, of the truth's arc length within `coverage_tolerance` of the fit.
    pub coverage: Real,
}

/// Distances from every point to a polyline's segments, in input order, exactly and in
/// parallel (see [`PolylineIndex`]).
///
/// # Returns
/// One distance per point; all `+∞` when `polyline` is empty.
///
/// # Examples
/// ```
/// use cloudcurve::metrics::polyline_distance;
/// let square = [[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 1.0]];
/// let d = polyline_distance(&[[0.5, 0.25], [2.0, 0.5]], &square, true);
/// assert_eq!(d, vec![0.25, 1.0]);
/// // Open, the left side is missing.
/// assert_eq!(polyline_distance(&[[0.25, 0.5]], &square, false), vec![0.5]);
/// ```
pub fn polyline_distance<const D: usize>(
    points: &[Point<D>],
    polyline: &[Point<D>],
    closed: bool,
) -> Vec<Real> {
    PolylineIndex::new(polyline, closed).distances(points)
}

/// Arc-length weight of each vertex: half the length of each segment it ends (the trapezoid
/// rule over the polyline). Equal weights when the polyline has no length.
fn vertex_weights<const D: usize>(polyline: &[Point<D>], closed: bool) -> Vec<Real> {
    let n = polyline.len();
    let mut w = vec![0.0; n];
    let mut add = |i: usize, j: usize| {
        let l = 0.5 * dist(&polyline[i], &polyline[j]);
        w[i] += l;
        w[j] += l;
    };
    for i in 1..n {
        add(i - 1, i);
    }
    if closed && n >= 3 {
        add(n - 1, 0);
    }
    if w.iter().sum::<Real>() <= 0.0 {
        w.iter_mut().for_each(|x| *x = 1.0);
    }
    w
}

fn weighted_mean(values: &[Real], weights: &[Real]) -> Real {
    let total: Real = weights.iter().sum();
    values.iter().zip(weights).map(|(v, w)| v * w).sum::<Real>() / total
}

/// Compares a fitted polyline with the true one (docs/METHOD.md §5.2).
///
/// # Algorithm
/// Distances from the fit's vertices to the truth's segments and from the truth's vertices to
/// the fit's segments ([`polyline_distance`]). Means are weighted by arc length (trapezoid
/// rule over the vertices, [`Comparison::mean_distance`]), so an unevenly sampled fit is not
/// judged by where its samples cluster; coverage is the arc-length-weighted share of truth
/// vertices within `coverage_tolerance` (inclusive) of the fit. O((n + m) log(n + m)).
///
/// # Returns
/// All distances NaN and coverage 0 when either polyline is empty (coverage NaN when the truth
/// is empty). A one-vertex polyline is a point.
///
/// # Examples
/// ```
/// use cloudcurve::metrics::compare_polylines;
/// let truth: Vec<[f64; 2]> = (0..=100).map(|i| [i as f64 / 10.0, 0.0]).collect();
/// let fit: Vec<[f64; 2]> = truth.iter().take(51).map(|p| [p[0], 0.1]).collect();
/// let c = compare_polylines(&fit, false, &truth, false, 0.2);
/// assert!((c.fit_to_truth_max - 0.1).abs() < 1e-12);
/// assert!((c.truth_to_fit_max - (25.0f64 + 0.01).sqrt()).abs() < 1e-12);
/// assert!((c.coverage - 0.515).abs() < 1e-12); // x ≤ 5.1 of [0, 10], trapezoid weights
/// ```
pub fn compare_polylines<const D: usize>(
    fit: &[Point<D>],
    fit_closed: bool,
    truth: &[Point<D>],
    truth_closed: bool,
    coverage_tolerance: Real,
) -> Comparison {
    if fit.is_empty() || truth.is_empty() {
        return Comparison {
            hausdorff: Real::NAN,
            mean_distance: Real::NAN,
            fit_to_truth_max: Real::NAN,
            truth_to_fit_max: Real::NAN,
            coverage: if truth.is_empty() { Real::NAN } else { 0.0 },
        };
    }
    let fit_to_truth = polyline_distance(fit, truth, truth_closed);
    let truth_to_fit = polyline_distance(truth, fit, fit_closed);
    let max = |v: &[Real]| v.iter().cloned().fold(0.0, Real::max);
    let fit_to_truth_max = max(&fit_to_truth);
    let truth_to_fit_max = max(&truth_to_fit);
    let wf = vertex_weights(fit, fit_closed);
    let wt = vertex_weights(truth, truth_closed);
    let mean_distance =
        0.5 * (weighted_mean(&fit_to_truth, &wf) + weighted_mean(&truth_to_fit, &wt));
    let covered: Vec<Real> = truth_to_fit
        .iter()
        .map(|&d| if d <= coverage_tolerance { 1.0 } else { 0.0 })
        .collect();
    Comparison {
        hausdorff: fit_to_truth_max.max(truth_to_fit_max),
        mean_distance,
        fit_to_truth_max,
        truth_to_fit_max,
        coverage: weighted_mean(&covered, &wt),
    }
}

/// The stretch of an open `truth` polyline that the `cloud` actually samples: from the
/// first to the last truth vertex that is the foot point of some cloud point. A closed truth
/// is returned whole.
///
/// A seeded cloud can leave the last bit of a thin curve end without a single point; no method
/// can recover a curve where there is no data, so accuracy is judged against the sampled
/// stretch (QUALITY.md says so). Interior gaps are kept: they still count against a fit.
pub fn supported_span<'a, const D: usize>(
    truth: &'a [Point<D>],
    closed: bool,
    cloud: &[Point<D>],
) -> &'a [Point<D>] {
    if closed || truth.len() < 2 || cloud.is_empty() {
        return truth;
    }
    let index = PolylineIndex::new(truth, false);
    let (mut first, mut last) = (usize::MAX, 0);
    for p in cloud {
        if let Some(c) = index.closest(p) {
            let v = if c.t < 0.5 { c.segment } else { c.segment + 1 };
            first = first.min(v);
            last = last.max(v);
        }
    }
    if first >= last {
        return truth;
    }
    &truth[first..=last]
}

/// Summary statistics of a list of distances.
#[derive(Debug, Clone, PartialEq)]
pub struct Distances {
    /// Arithmetic mean.
    pub mean: Real,
    /// Root mean square.
    pub rms: Real,
    /// Largest value.
    pub max: Real,
    /// `(p, value)` for p = 50, 90, 95 and 99: the p-th percentile, interpolated linearly
    /// between order statistics (Hyndman & Fan type 7, as NumPy's default).
    pub percentiles: Vec<(Real, Real)>,
}

/// The percentiles [`distance_summary`] reports.
pub const PERCENTILES: [Real; 4] = [50.0, 90.0, 95.0, 99.0];

/// Mean, RMS, maximum and percentiles of `values` (e.g. [`polyline_distance`] output).
///
/// # Returns
/// For an empty slice every figure is NaN (the percentile list still names 50, 90, 95, 99).
/// A NaN value makes mean and RMS NaN; it sorts above every number (`total_cmp`), so it also
/// shows as the maximum.
///
/// # Examples
/// ```
/// use cloudcurve::metrics::distance_summary;
/// let s = distance_summary(&[3.0, 1.0, 2.0, 4.0]);
/// assert_eq!((s.mean, s.max), (2.5, 4.0));
/// assert_eq!(s.percentiles[0], (50.0, 2.5));
/// ```
pub fn distance_summary(values: &[Real]) -> Distances {
    let n = values.len();
    if n == 0 {
        return Distances {
            mean: Real::NAN,
            rms: Real::NAN,
            max: Real::NAN,
            percentiles: PERCENTILES.iter().map(|&p| (p, Real::NAN)).collect(),
        };
    }
    let mut sorted = values.to_vec();
    sorted.sort_by(|a, b| a.total_cmp(b));
    let mean = values.iter().sum::<Real>() / n as Real;
    let rms = (values.iter().map(|v| v * v).sum::<Real>() / n as Real).sqrt();
    let percentile = |p: Real| {
        let h = (n - 1) as Real * p / 100.0;
        let lo = h.floor() as usize;
        let hi = (lo + 1).min(n - 1);
        sorted[lo] + (h - lo as Real) * (sorted[hi] - sorted[lo])
    };
    Distances {
        mean,
        rms,
        max: sorted[n - 1],
        percentiles: PERCENTILES.iter().map(|&p| (p, percentile(p))).collect(),
    }
}

/// Scale from the median distance of a uniform band's points to its centre line to the band's
/// half-width: 2 in a plane (distances uniform on `[0, r]`), `√2` in a tube
/// (`P(d < x) = x²/r²`).
fn median_to_half_width(d: usize) -> Real {
    if d == 2 {
        2.0
    } else {
        std::f64::consts::SQRT_2
    }
}

/// The local half-thickness of a cloud along a fitted curve, one value per sample: the median
/// distance from the curve (the polyline of `samples`) of the `points` whose foot lies within
/// a window of samples around it (a fortieth of the curve, at least 5 samples), scaled to a
/// half-width as for a band uniform across (×2 in 2D, ×√2 in 3D). Samples with fewer than 8
/// points in their window take the median over all points.
///
/// Not in the paper; the "radius" of vessel, cable and tree users.
pub fn half_thickness_along<const D: usize>(
    samples: &[Point<D>],
    points: impl IntoIterator<Item = Point<D>>,
) -> Vec<Real> {
    let m = samples.len();
    if m == 0 {
        return Vec::new();
    }
    let scale = median_to_half_width(D);
    let index = PolylineIndex::new(samples, false);
    let mut per_sample: Vec<Vec<Real>> = vec![Vec::new(); m];
    for p in points {
        if let Some(cl) = index.closest(&p) {
            let k = if cl.t < 0.5 {
                cl.segment
            } else {
                cl.segment + 1
            };
            per_sample[k.min(m - 1)].push(cl.distance);
        }
    }
    let half_window = (m / 80).max(2);
    let overall = crate::stats::median_or(&per_sample.concat(), 0.0) * scale;
    let mut window: Vec<Real> = Vec::new();
    (0..m)
        .map(|k| {
            window.clear();
            for j in k.saturating_sub(half_window)..(k + half_window + 1).min(m) {
                window.extend_from_slice(&per_sample[j]);
            }
            if window.len() >= 8 {
                crate::stats::median_or(&window, 0.0) * scale
            } else {
                overall
            }
        })
        .collect()
}

/// Samples of a curve measured by [`support`] (whatever the samples the result reports).
pub const SUPPORT_SAMPLES: usize = 2000;

/// How well a cloud supports a curve fitted to it ([`support`]): the check every result
/// passes before it is returned (docs/METHOD.md §2.8b).
#[derive(Debug, Clone, Copy, PartialEq, Default, serde::Serialize)]
pub struct Support {
    /// Distance within which a point counts as near the curve.
    pub distance: Real,
    /// Share of the points within `distance` of the curve.
    pub points_near: Real,
    /// Distance within which a point counts as supporting a stretch of the curve.
    pub reach: Real,
    /// Share of the curve's samples with a point within `reach`.
    pub curve_covered: Real,
}

/// The [`Support`] of the curve through `samples` (closed: the last joins the first; dense
/// enough that the polyline is the curve, as [`SUPPORT_SAMPLES`] are) by `points`: the share
/// of the points within `distance` of the polyline, and the share of the samples with a
/// point within `reach`. Not in the paper.
pub fn support<const D: usize>(
    samples: &[Point<D>],
    closed: bool,
    points: &[Point<D>],
    distance: Real,
    reach: Real,
) -> Support {
    use rayon::prelude::*;
    let mut out = Support {
        distance,
        reach,
        ..Support::default()
    };
    if samples.is_empty() || points.is_empty() {
        return out;
    }
    let line = PolylineIndex::new(samples, closed);
    let near = points
        .par_iter()
        .filter(|p| line.closest(p).is_some_and(|c| c.distance <= distance))
        .count();
    out.points_near = near as Real / points.len() as Real;
    let Ok(index) = crate::neighbours::NeighbourIndex::new(points) else {
        return out;
    };
    let covered = samples
        .par_iter()
        .filter(|s| {
            index
                .nearest_one(s)
                .is_some_and(|(_, d2)| d2.sqrt() <= reach)
        })
        .count();
    out.curve_covered = covered as Real / samples.len() as Real;
    out
}
