//! How a reconstructed curve network is judged against a generated one
//! ([`crate::generate::network`]).
//!
//! Every distance is in units of the truth's mean half-thickness r. A true curve is
//! *followed* when one single fitted curve stays within [`FOLLOW_TOLERANCE`] r of it over at
//! least [`FOLLOW_SHARE`] of its length; a true junction or crossing is *found* when a reported
//! junction or crossing node lies within [`NODE_TOLERANCE`] r of it; a reported junction or
//! crossing further than that from every true one is *invented*.
//!
//! The ends of open true curves are trimmed to the stretch the cloud samples (as
//! [`super::supported_span`] does for one curve, counting only cloud points within the
//! largest half-thickness of the curve), so a thin curve end without a single point does
//! not count against a fit.

use super::{vertex_weights, PolylineIndex};
use crate::generate::NetworkSynthetic;
use crate::point::{dist, Aabb, Point, Real};

/// Largest distance, in r, at which a fitted curve follows a true one.
pub const FOLLOW_TOLERANCE: Real = 1.5;
/// Share of a true curve's length one fitted curve must follow.
pub const FOLLOW_SHARE: Real = 0.9;
/// Distance, in r, within which the truth counts as covered.
pub const COVERAGE_TOLERANCE: Real = 1.0;
/// Distance, in r, within which a reported node matches a true junction or crossing.
pub const NODE_TOLERANCE: Real = 3.0;

/// What a reported node is (the caller maps its own node kinds onto these).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum NodeKind {
    /// A free end of a curve.
    End,
    /// Three or more branches meet.
    Junction,
    /// Curves pass through each other.
    Crossing,
}

/// The figures of one network-versus-truth comparison. Distances are in units of the
/// truth's mean half-thickness r.
#[derive(Debug, Clone, PartialEq)]
pub struct NetworkScore {
    /// Number of fitted curves.
    pub curves_found: usize,
    /// Number of true curves.
    pub curves_true: usize,
    /// Per true curve: the fitted curve that follows the largest share of it (`None` when no
    /// fitted curve comes within [`FOLLOW_TOLERANCE`] r of it) and that share in `[0, 1]`.
    pub followers: Vec<(Option<usize>, Real)>,
    /// Number of true curves followed by one fitted curve over at least [`FOLLOW_SHARE`] of
    /// their length.
    pub curves_followed: usize,
    /// Two-sided Hausdorff distance of all fitted curves together against all true curves,
    /// in r (`+∞` when nothing was fitted).
    pub hausdorff: Real,
    /// Largest distance from a fitted vertex to the truth, in r.
    pub fit_to_truth: Real,
    /// Largest distance from a true vertex to the fitted curves, in r.
    pub truth_to_fit: Real,
    /// Share, in `[0, 1]`, of the truth's arc length within [`COVERAGE_TOLERANCE`] r of some
    /// fitted curve.
    pub coverage: Real,
    /// Number of true junctions.
    pub junctions_true: usize,
    /// True junctions with a reported junction or crossing within [`NODE_TOLERANCE`] r.
    pub junctions_found: usize,
    /// Number of true crossings.
    pub crossings_true: usize,
    /// True crossings with a reported junction or crossing within [`NODE_TOLERANCE`] r.
    pub crossings_found: usize,
    /// Reported junctions and crossings further than [`NODE_TOLERANCE`] r from every true
    /// junction and crossing.
    pub invented: usize,
    /// Number of true closed curves.
    pub closed_true: usize,
    /// True closed curves whose follower (see [`NetworkScore::followers`]) is closed.
    pub closed_right: usize,
    /// True open curves whose follower is closed.
    pub open_closed: usize,
}

impl NetworkScore {
    /// The acceptance checks that fail, each as one line (empty when all pass): every true
    /// curve followed by one single curve over [`FOLLOW_SHARE`] of its length, Hausdorff at
    /// most `max_hausdorff` r, at least `min_coverage` of the truth covered, every junction
    /// and crossing found, none invented, the number of curves right, closed curves closed.
    pub fn failures(&self, max_hausdorff: Real, min_coverage: Real) -> Vec<String> {
        let mut f = Vec::new();
        for (i, &(by, share)) in self.followers.iter().enumerate() {
            if share < FOLLOW_SHARE {
                f.push(format!(
                    "true curve {i} followed over {:.1} % by one curve ({by:?})",
                    100.0 * share
                ));
            }
        }
        if self.hausdorff.is_nan() || self.hausdorff > max_hausdorff {
            f.push(format!(
                "Hausdorff {:.2} r > {max_hausdorff} r (fit → truth {:.2}, truth → fit {:.2})",
                self.hausdorff, self.fit_to_truth, self.truth_to_fit
            ));
        }
        if self.coverage.is_nan() || self.coverage < min_coverage {
            f.push(format!("coverage {:.4} < {min_coverage}", self.coverage));
        }
        if self.junctions_found < self.junctions_true {
            f.push(format!(
                "junctions found {}/{}",
                self.junctions_found, self.junctions_true
            ));
        }
        if self.crossings_found < self.crossings_true {
            f.push(format!(
                "crossings found {}/{}",
                self.crossings_found, self.crossings_true
            ));
        }
        if self.invented > 0 {
            f.push(format!("{} invented junctions or crossings", self.invented));
        }
        if self.curves_found != self.curves_true {
            f.push(format!(
                "{} curves for {} true ones",
                self.curves_found, self.curves_true
            ));
        }
        if self.closed_right < self.closed_true {
            f.push(format!(
                "closed curves closed {}/{}",
                self.closed_right, self.closed_true
            ));
        }
        f
    }
}

/// The segments of several polylines in one index, with the polyline of each segment.
fn joint_index<const D: usize>(
    polylines: impl Iterator<Item = (impl AsRef<[Point<D>]>, bool)>,
) -> (PolylineIndex<D>, Vec<usize>) {
    let mut segments = Vec::new();
    let mut owner = Vec::new();
    for (k, (p, closed)) in polylines.enumerate() {
        let p = p.as_ref();
        let before = segments.len();
        segments.extend(p.windows(2).map(|w| [w[0], w[1]]));
        if p.len() == 1 {
            segments.push([p[0], p[0]]);
        } else if closed && p.len() >= 2 {
            segments.push([p[p.len() - 1], p[0]]);
        }
        owner.extend(std::iter::repeat_n(k, segments.len() - before));
    }
    (PolylineIndex::from_segments(segments), owner)
}

/// The stretch of each true curve the cloud samples: an open curve from the first to the last
/// vertex that is the foot of a cloud point within `reach` of it; a closed curve whole.
fn supported<const D: usize>(truth: &NetworkSynthetic<D>, reach: Real) -> Vec<(&[Point<D>], bool)> {
    truth
        .curves
        .iter()
        .map(|c| {
            let p = &c.polyline[..];
            if c.closed || p.len() < 2 {
                return (p, c.closed);
            }
            let index = PolylineIndex::new(p, false);
            let (mut first, mut last) = (usize::MAX, 0);
            for q in &truth.points {
                if let Some(h) = index.closest(q) {
                    if h.distance <= reach {
                        let v = if h.t < 0.5 { h.segment } else { h.segment + 1 };
                        first = first.min(v);
                        last = last.max(v);
                    }
                }
            }
            if first >= last {
                (p, false)
            } else {
                (&p[first..=last], false)
            }
        })
        .collect()
}

/// Scores a reconstructed network against the generated truth (see the [module docs](self)).
///
/// `fitted` holds each fitted curve as a polyline (e.g. its samples) with its closed flag;
/// `nodes` the reported nodes with their kinds (only junctions and crossings are matched).
///
/// # Algorithm
/// Vertex-to-segment distances ([`PolylineIndex`]) of every fitted vertex to all true
/// curves together and of every true vertex to all fitted curves together (Hausdorff,
/// coverage with arc-length weights), and of every true vertex to each fitted curve whose
/// bounding box comes within [`FOLLOW_TOLERANCE`] r (the followed shares). Nodes are matched
/// by distance. The truth's open ends are trimmed to the sampled stretch first.
/// O((n + m) log(n + m) + points · curves).
///
/// # Examples
/// ```
/// use cloudcurve::generate::{network2, GenerateParams, Network};
/// use cloudcurve::metrics::{compare_network, NodeKind};
/// let truth = network2(Network::T, &GenerateParams::new().with_points(1000)).unwrap();
/// // The true curves themselves, and the junction, are a perfect answer.
/// let fitted: Vec<_> = truth.curves.iter().map(|c| (c.polyline.clone(), c.closed)).collect();
/// let nodes = [(truth.junctions[0], NodeKind::Junction)];
/// let s = compare_network(&fitted, &nodes, &truth);
/// assert_eq!((s.curves_followed, s.junctions_found, s.invented), (2, 1, 0));
/// assert!(s.truth_to_fit < 1e-9 && s.coverage == 1.0);
/// assert!(s.failures(1.5, 0.98).is_empty());
/// ```
pub fn compare_network<const D: usize>(
    fitted: &[(Vec<Point<D>>, bool)],
    nodes: &[(Point<D>, NodeKind)],
    truth: &NetworkSynthetic<D>,
) -> NetworkScore {
    let r = truth.mean_half_thickness;
    let curves = supported(truth, truth.max_half_thickness * (1.0 + 1e-9));
    let fits: Vec<(&[Point<D>], bool)> = fitted
        .iter()
        .filter(|(p, _)| !p.is_empty())
        .map(|(p, c)| (&p[..], *c))
        .collect();
    // Indices into `fitted` of the non-empty fits.
    let fit_ids: Vec<usize> = (0..fitted.len())
        .filter(|&i| !fitted[i].0.is_empty())
        .collect();

    // Hausdorff and coverage against everything together.
    let (truth_index, _) = joint_index(curves.iter().map(|&(p, c)| (p, c)));
    let (fit_index, _) = joint_index(fits.iter().map(|&(p, c)| (p, c)));
    let mut fit_to_truth: Real = 0.0;
    for (p, _) in &fits {
        for q in p.iter() {
            fit_to_truth = fit_to_truth.max(truth_index.distance(q));
        }
    }
    let mut truth_to_fit: Real = 0.0;
    let (mut covered, mut total) = (0.0, 0.0);
    for &(p, closed) in &curves {
        let w = vertex_weights(p, closed);
        for (q, wq) in p.iter().zip(w) {
            let d = if fits.is_empty() {
                Real::INFINITY
            } else {
                fit_index.distance(q)
            };
            truth_to_fit = truth_to_fit.max(d);
            total += wq;
            if d <= COVERAGE_TOLERANCE * r {
                covered += wq;
            }
        }
    }
    if fits.is_empty() {
        fit_to_truth = Real::INFINITY;
    }

    // Followers: one fitted curve at a time.
    let reach = FOLLOW_TOLERANCE * r;
    let boxes: Vec<Aabb<D>> = fits.iter().filter_map(|(p, _)| Aabb::of(p)).collect();
    let indices: Vec<PolylineIndex<D>> = fits
        .iter()
        .map(|&(p, c)| PolylineIndex::new(p, c))
        .collect();
    let near_box = |b: &Aabb<D>, q: &Point<D>| {
        (0..D).all(|k| q[k] >= b.min[k] - reach && q[k] <= b.max[k] + reach)
    };
    let mut followers = Vec::with_capacity(curves.len());
    for &(p, closed) in &curves {
        let w = vertex_weights(p, closed);
        let sum: Real = w.iter().sum();
        let mut share = vec![0.0; fits.len()];
        for (q, wq) in p.iter().zip(&w) {
            for (f, index) in indices.iter().enumerate() {
                if near_box(&boxes[f], q) && index.distance(q) <= reach {
                    share[f] += wq / sum;
                }
            }
        }
        let best = (0..fits.len())
            .filter(|&f| share[f] > 0.0)
            .fold(None, |b: Option<usize>, f| match b {
                Some(g) if share[g] >= share[f] => Some(g),
                _ => Some(f),
            });
        followers.push(match best {
            Some(f) => (Some(fit_ids[f]), share[f].min(1.0)),
            None => (None, 0.0),
        });
    }
    let curves_followed = followers
        .iter()
        .filter(|&&(_, s)| s >= FOLLOW_SHARE)
        .count();
    let mut closed_true = 0;
    let mut closed_right = 0;
    let mut open_closed = 0;
    for (c, &(by, _)) in truth.curves.iter().zip(&followers) {
        let follower_closed = by.is_some_and(|f| fitted[f].1);
        if c.closed {
            closed_true += 1;
            closed_right += usize::from(follower_closed);
        } else {
            open_closed += usize::from(follower_closed);
        }
    }

    // Nodes.
    let tol = NODE_TOLERANCE * r;
    let special: Vec<Point<D>> = nodes
        .iter()
        .filter(|(_, k)| matches!(k, NodeKind::Junction | NodeKind::Crossing))
        .map(|&(p, _)| p)
        .collect();
    let found = |t: &[Point<D>]| {
        t.iter()
            .filter(|q| special.iter().any(|s| dist(s, q) <= tol))
            .count()
    };
    let invented = special
        .iter()
        .filter(|s| {
            !truth
                .junctions
                .iter()
                .chain(&truth.crossings)
                .any(|q| dist(s, q) <= tol)
        })
        .count();

    let fit_to_truth = fit_to_truth / r;
    let truth_to_fit = truth_to_fit / r;
    NetworkScore {
        curves_found: fitted.len(),
        curves_true: truth.curves.len(),
        followers,
        curves_followed,
        hausdorff: fit_to_truth.max(truth_to_fit),
        fit_to_truth,
        truth_to_fit,
        coverage: if total > 0.0 {
            covered / total
        } else {
            Real::NAN
        },
        junctions_true: truth.junctions.len(),
        junctions_found: found(&truth.junctions),
        crossings_true: truth.crossings.len(),
        crossings_found: found(&truth.crossings),
        invented,
        closed_true,
        closed_right,
        open_closed,
    }
}

#[cfg(test)]
mod tests;
