//! The whole pipeline: cloud → thin cloud → ordered points → B-spline (paper §2–§5).

use crate::bspline::{fit, BSpline, Fit, FitParams, ToleranceCriterion};
use crate::corners::{Corner, CornerParams};
pub use crate::emst::components;
use crate::error::{Error, NotCurveLike, Result};
use crate::mls::{
    ball_elongated_share, thinning::thin_hinted, ThinParams, Thinning, THICK_H_MAX_SHARE,
    THICK_RHO0,
};
use crate::neighbours::NeighbourIndex;
use crate::ordering::{order, OrderParams, Ordering};
use crate::outliers::{reject_outliers_mapped, OutlierParams, OutlierRejection};
use crate::point::{add, dot, sub, validate_finite, Aabb, Point, Real};
use crate::subset::Subset;
use serde::Serialize;
use std::time::Instant;

/// Parameters of [`reconstruct`]; every `None` is chosen from the cloud (docs/METHOD.md §3.2) and the
/// chosen value is reported in [`CloudResult::params`] and [`CurveResult::params`].
///
/// Build it from [`ReconstructParams::default`] with the `with_*` setters (or by assigning
/// fields): the struct is `#[non_exhaustive]`, so new parameters can be added.
#[derive(Debug, Clone, PartialEq)]
#[non_exhaustive]
pub struct ReconstructParams {
    /// Thinning parameters (§2–§4).
    pub thin: ThinParams,
    /// Ordering ball radius `h` (§5). Default: see [`resolve_order_radius`].
    pub order_h: Option<Real>,
    /// Seed of every random choice (the ordering's start point).
    pub seed: u64,
    /// B-spline degree (the paper's 2).
    pub degree: usize,
    /// Fixed number of control points; `None` = the fewest meeting `fit_tolerance`.
    pub control_points: Option<usize>,
    /// Largest RMS distance of the fit points from the curve when the number of control points
    /// is automatic. Default: see [`resolve_fit_tolerance`].
    pub fit_tolerance: Option<Real>,
    /// Force an open (`Some(false)`) or closed (`Some(true)`) curve; `None` = detect.
    pub closed: Option<bool>,
    /// Number of curve samples in the result (≥ 2; default 1000).
    pub samples: usize,
    /// Reconstruct only this piece of a cloud that falls apart into several (0 = the largest;
    /// see [`components`]); `None` refuses such a cloud, naming its pieces.
    pub component: Option<usize>,
    /// Rejection of scattered outliers before thinning (not in the paper; on by default, see
    /// [`crate::outliers`]).
    pub outliers: OutlierParams,
    /// Sharp corners kept by a fit in pieces (not in the paper; on by default, see
    /// [`crate::corners`]).
    pub corners: CornerParams,
    /// Refinement of the curve with every kept point when the thinning ran on a working
    /// subset (not in the paper; on by default, see [`crate::refine`]).
    pub refine: bool,
}

impl Default for ReconstructParams {
    fn default() -> Self {
        ReconstructParams {
            thin: ThinParams::default(),
            order_h: None,
            seed: 0,
            degree: 2,
            control_points: None,
            fit_tolerance: None,
            closed: None,
            samples: 1000,
            component: None,
            outliers: OutlierParams::default(),
            corners: CornerParams::default(),
            refine: true,
        }
    }
}

crate::setters::with_setters!(ReconstructParams {
    with_thin => thin: ThinParams,
    with_order_h => order_h: Option<Real>,
    with_seed => seed: u64,
    with_degree => degree: usize,
    with_control_points => control_points: Option<usize>,
    with_fit_tolerance => fit_tolerance: Option<Real>,
    with_closed => closed: Option<bool>,
    with_samples => samples: usize,
    with_component => component: Option<usize>,
    with_outliers => outliers: OutlierParams,
    with_corners => corners: CornerParams,
    with_refine => refine: bool,
});

/// The values the cloud-wide stages used (outlier step, thinning, ordering radius), automatic
/// ones included.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct CloudParams {
    /// Thinning parameters.
    #[serde(flatten)]
    pub thin: crate::mls::thinning::ResolvedThinParams,
    /// Ordering radius `h`.
    pub h: Real,
    /// Seed.
    pub seed: u64,
    /// The piece reconstructed (`null` = the whole cloud).
    pub component: Option<usize>,
    /// Whether scattered outliers were looked for.
    pub reject_outliers: bool,
    /// `k` of the outlier density test.
    pub outlier_k: usize,
    /// Link factor of the outlier density test.
    pub outlier_factor: Real,
    /// Local factor of the outlier density test.
    pub outlier_local_factor: Real,
}

/// The values one curve's fit used, automatic ones included.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct CurveParams {
    /// Degree of the fitted curve: the one asked for, lowered when the ordering left too few
    /// fit points for it (two fit points give a straight segment of degree 1).
    pub degree: usize,
    /// Number of control points (as fitted, before any wrapping of a closed curve).
    pub control_points: usize,
    /// Whether the number of control points was chosen automatically.
    pub control_points_automatic: bool,
    /// Fit tolerance (on the RMS distance of the fit points).
    pub fit_tolerance: Real,
    /// Open/closed as requested (`null` = detected).
    pub closed_requested: Option<bool>,
    /// Number of samples.
    pub samples: usize,
    /// Whether sharp corners were looked for ([`crate::corners`]).
    pub corners: bool,
    /// Smallest turning angle of a corner, in degrees.
    pub corner_angle_deg: Real,
    /// Whether the curve was refined with every kept point (docs/METHOD.md §2.8c): then its
    /// fit points are the refined stations.
    pub refined: bool,
}

/// Wall time of each stage, in milliseconds.
#[derive(Debug, Clone, Copy, Default, Serialize)]
pub struct Timings {
    /// Thinning (all passes, EMST included; the outlier step too).
    pub thinning: f64,
    /// Ordering.
    pub ordering: f64,
    /// B-spline fit.
    pub fit: f64,
    /// Sampling and diagnostics.
    pub diagnostics: f64,
}

/// What belongs to the cloud as a whole: the outlier step, the thin cloud and the ordering
/// radius. A result with several curves shares one of these.
///
/// # Index spaces
/// [`CloudResult::kept`] is the subset of the input that was thinned; thin point `i`
/// ([`Thinning::points`], [`Thinning::tangents`], [`Thinning::radii`]) is input point
/// `kept.parent(i)`. [`Thinning::work`] is a subset of the thin points.
#[derive(Debug, Clone)]
pub struct CloudResult<const D: usize> {
    /// Number of input points.
    pub input_points: usize,
    /// The outlier test: which input points were set aside before thinning.
    pub outliers: OutlierRejection,
    /// The input points that were thinned (every input point but the rejected ones).
    pub kept: Subset,
    /// The thinning stage (thin cloud, per-pass reports), one thin point per kept point.
    pub thinning: Thinning<D>,
    /// Parameters used.
    pub params: CloudParams,
}

impl<const D: usize> CloudResult<D> {
    /// Input index of every thin point, in thin-cloud order.
    pub fn thin_indices(&self) -> Vec<u32> {
        self.kept.to_vec()
    }
}

/// What belongs to one curve of the cloud: its ordering, fit and samples.
///
/// # Index spaces
/// [`Ordering::indices`] and [`Ordering::start`] name input points (the reconstruction maps
/// them back from the thin cloud and any subsample). Fit points and samples are new points,
/// not input points.
#[derive(Debug, Clone)]
pub struct CurveResult<const D: usize> {
    /// The ordering stage.
    pub ordering: Ordering<D>,
    /// The fitted curve and its errors on the fit points.
    pub fit: Fit<D>,
    /// The curve sampled evenly in parameter.
    pub samples: Vec<Point<D>>,
    /// The local half-thickness of the cloud at each sample
    /// ([`crate::metrics::half_thickness_along`] of the kept input points; empty where no
    /// stage measured it).
    pub half_thickness: Vec<Real>,
    /// How well the kept input points support the curve (docs/METHOD.md §2.8b; zeros where no
    /// stage measured it).
    pub support: crate::metrics::Support,
    /// Whether the curve is closed.
    pub closed: bool,
    /// The sharp corners the curve keeps, in curve order (see [`crate::corners`]; empty for a
    /// smooth curve). A closed curve with corners is stored clamped, from its first corner
    /// round to it again.
    pub corners: Vec<Corner<D>>,
    /// Parameters used.
    pub params: CurveParams,
}

impl<const D: usize> CurveResult<D> {
    /// The fitted B-spline.
    pub fn bspline(&self) -> &BSpline<D> {
        &self.fit.curve
    }
}

/// What the pipeline produced, and how: the cloud-wide part and the one curve.
#[derive(Debug, Clone)]
pub struct Reconstruction<const D: usize> {
    /// Outlier step, thin cloud, ordering radius.
    pub cloud: CloudResult<D>,
    /// Ordering, fit and samples of the curve.
    pub curve: CurveResult<D>,
    /// Stage timings.
    pub timings: Timings,
}

impl<const D: usize> Reconstruction<D> {
    /// The fitted B-spline.
    pub fn bspline(&self) -> &BSpline<D> {
        &self.curve.fit.curve
    }
}

/// The ordering radius used when none is given: the median MLS radius `H` of the last
/// thinning pass (about the width of the cloud, since Algorithm 2 grows `H` until the
/// neighbourhood is elongated), but at least 3× the input's median nearest-neighbour spacing,
/// so that a step always finds points ahead.
pub fn resolve_order_radius(median_radius: Real, spacing: Real, h0: Real) -> Real {
    let h = median_radius.max(3.0 * spacing);
    if h > 0.0 {
        h
    } else {
        h0
    }
}

/// The fit tolerance used when none is given, on the **RMS** distance of the fit points: 0.05 ×
/// the estimated half-thickness, but not below `roughness`, the larger of the fit points' own
/// scatter ([`roughness`]) and the thin cloud's residual (the median `ε*` of the last pass,
/// discounted for the averaging behind each fit point, see [`SHARED_WAVINESS`]).
/// A sparse cloud thins into a slightly wavy curve; asking the spline to follow it closer than
/// that waviness buys control points that model noise and can tie small loops.
pub fn resolve_fit_tolerance(half_thickness: Real, spacing: Real, roughness: Real) -> Real {
    (0.05 * half_thickness.max(spacing)).max(roughness)
}

/// Median distance of each fit point from the least-squares parabola through it and its two
/// neighbours on either side (in their principal frame): the scatter of the fit points at the
/// scale of a few steps, with curvature taken out. Zero for fewer than five points.
pub fn roughness<const D: usize>(pts: &[Point<D>], closed: bool) -> Real {
    let m = pts.len();
    if m < 5 {
        return 0.0;
    }
    let mut r = Vec::with_capacity(m);
    let range: Box<dyn Iterator<Item = usize>> = if closed {
        Box::new(0..m)
    } else {
        Box::new(2..m - 2)
    };
    for k in range {
        let win: [Point<D>; 5] = std::array::from_fn(|j| pts[(k + m + j - 2) % m]);
        let mean = win
            .iter()
            .fold([0.0; D], |a, p| add(&a, p))
            .map(|c| c / 5.0);
        let e = crate::linalg::principal_axes(win.iter().copied(), &mean);
        let mut ata = [[0.0; 3]; 3];
        let mut atb = [0.0; 3];
        for p in &win {
            let v = sub(p, &mean);
            let (x, y) = (dot(&v, &e.vectors[0]), dot(&v, &e.vectors[1]));
            let row = [x * x, x, 1.0];
            for a in 0..3 {
                for b in 0..3 {
                    ata[a][b] += row[a] * row[b];
                }
                atb[a] += row[a] * y;
            }
        }
        let Some([qa, qb, qc]) = crate::linalg::solve3(&ata, &atb) else {
            continue;
        };
        let v = sub(&win[2], &mean);
        let (x, y) = (dot(&v, &e.vectors[0]), dot(&v, &e.vectors[1]));
        let mut d2 = ((qa * x + qb) * x + qc - y).powi(2);
        for axis in e.vectors.iter().skip(2) {
            d2 += dot(&v, axis).powi(2);
        }
        r.push(d2.sqrt());
    }
    if r.is_empty() {
        return 0.0;
    }
    let mid = r.len() / 2;
    *r.select_nth_unstable_by(mid, |a, b| a.total_cmp(b)).1
}

/// Number of thin points around a fit point that share their waviness (see
/// [`resolve_fit_tolerance`]): the thin cloud's residual floors the fit tolerance in full for
/// fit points averaging up to this many thin points, and by `√(SHARED_WAVINESS / k)` for `k`
/// more. Chosen on the generated families so that 1,000-point clouds give smooth curves and
/// 100,000-point clouds accurate ones (QUALITY.md).
pub const SHARED_WAVINESS: Real = 10.0;

/// Largest thin cloud ordered point by point; a larger one is ordered through a subsample of
/// about this many points.
pub const ORDER_POINTS: usize = 100_000;

/// Share of points whose first-pass radius search may end at a cap before the cloud is
/// refused as not curve-like.
pub const MAX_CAPPED_SHARE: Real = 0.5;

/// Share of the thin cloud the ordering walk may leave unvisited before the cloud is refused
/// as falling apart into several parts.
pub const MAX_UNVISITED_SHARE: Real = 0.05;

/// Refuses a cloud in which most points never found an elongated neighbourhood: uniform
/// noise, a blob, a filled region. Such a cloud has no centre curve to report.
fn check_elongated<const D: usize>(thinning: &Thinning<D>, n: usize) -> Result<()> {
    let Some(first) = thinning.passes.first() else {
        return Ok(());
    };
    let share = first.capped as Real / n as Real;
    // An adaptive neighbourhood must hold `min_neighbours` points before its correlation is
    // judged: a smaller cloud can never look elongated, whatever its shape, and is no sign
    // of noise.
    if thinning.params.adaptive && share > MAX_CAPPED_SHARE && n < thinning.params.min_neighbours {
        return Err(Error::TooFewPoints {
            stage: "an adaptive MLS neighbourhood (--min-neighbours)",
            needed: thinning.params.min_neighbours,
            got: n,
        });
    }
    if thinning.params.adaptive && share > MAX_CAPPED_SHARE {
        return Err(NotCurveLike::NotElongated {
            share,
            rho0: thinning.params.rho0,
            h_max: thinning.params.h_max,
        }
        .into());
    }
    Ok(())
}

/// Widest band, as a share of the length of the curve through it, that the second attempt for
/// very thick curves ([`ThinParams::thick_retry`]) accepts. A ring 10 % of its length thick
/// is 0.1; a filled 3:1 rectangle or an elongated Gaussian blob is 0.3–0.5.
pub const THICK_MAX_WIDTH_SHARE: Real = 0.2;

/// After the second attempt for very thick curves, refuses a band wider than
/// [`THICK_MAX_WIDTH_SHARE`] of the fitted curve's length: at `ρ₀ = 0.5` a filled rectangle
/// of 3:1 or an elongated blob has elongated neighbourhoods too, and only the length of the
/// curve through it tells it from a thick ring or stroke.
///
/// A limit on how tightly the curve may bend (a wandering curve in a filled region bends
/// more than a band can) was tried and dropped: sparse thick clouds of real curves turn by
/// 130–150° within an arc as long as the band is wide (at the tips of a blob or a fish's
/// tail), as much as a curve wandering through 150 points in a 3:1 rectangle.
fn check_not_too_thick<const D: usize>(
    cloud: &CloudResult<D>,
    curve: &CurveResult<D>,
) -> Result<()> {
    let t = &cloud.thinning;
    if !t.params.thick_retry {
        return Ok(());
    }
    let s = &curve.samples;
    let mut length: Real = s.windows(2).map(|w| crate::point::dist(&w[0], &w[1])).sum();
    if curve.closed && s.len() > 2 {
        length += crate::point::dist(&s[s.len() - 1], &s[0]);
    }
    let width = 2.0 * crate::stats::median_or(&curve.half_thickness, 0.0);
    if width > THICK_MAX_WIDTH_SHARE * length {
        return Err(NotCurveLike::TooThick {
            width,
            length,
            rho0: t.params.rho0,
        }
        .into());
    }
    Ok(())
}

/// Refuses a thin cloud that the ordering walk covered only in part: it falls apart into
/// separate pieces (or branches), and one curve through one of them would silently drop the
/// rest. The refusal names the pieces, found by cutting the thin cloud's EMST at gaps wider
/// than the walk can bridge (`2h`).
fn check_single_component<const D: usize>(
    walk_points: &[Point<D>],
    ordering: &Ordering<D>,
    h: Real,
) -> Result<()> {
    let n = walk_points.len();
    if (ordering.unvisited as Real) <= MAX_UNVISITED_SHARE * n as Real {
        return Ok(());
    }
    // A handful of thin points cut off from the rest (a sharp crest the MLS step left
    // behind) is no part of its own: only parts of at least `STRAY_PART` points count.
    let least = STRAY_PART.max(n / 200);
    let parts: Vec<Vec<u32>> = components(walk_points, 2.0 * h)
        .into_iter()
        .filter(|p| p.len() >= least)
        .collect();
    Err(if parts.len() > 1 {
        NotCurveLike::FallsApart {
            sizes: parts.iter().map(Vec::len).collect(),
            link: 2.0 * h,
        }
    } else {
        NotCurveLike::WalkIncomplete {
            reached: (n - ordering.unvisited) as Real / n as Real,
            h,
        }
    }
    .into())
}

/// The ordering walk may turn sharp corners only while `h` is at most this many
/// half-thicknesses of the cloud (2.8–3.1 where the thinning found the cloud's width; a star
/// whose points are blurred into blobs reaches 3.5–5.5).
pub const CORNER_TURN_MAX_H: Real = 3.25;

/// Fewest thin points of a part named in a [`NotCurveLike::FallsApart`] refusal (and at least
/// 0.5 % of the walked points): smaller ones are stray thin points, not parts.
pub const STRAY_PART: usize = 16;

/// "812, 640, 12, …": the sizes of the first five pieces.
fn sizes_text(parts: &[Vec<u32>]) -> String {
    let shown: Vec<String> = parts.iter().take(5).map(|p| p.len().to_string()).collect();
    format!(
        "{}{}",
        shown.join(", "),
        if parts.len() > 5 { ", …" } else { "" }
    )
}

fn translate_curve<const D: usize>(curve: &BSpline<D>, by: &Point<D>) -> Result<BSpline<D>> {
    let cps = curve.control_points().iter().map(|p| add(p, by)).collect();
    BSpline::new(
        curve.degree(),
        curve.knots().to_vec(),
        cps,
        curve.is_closed(),
    )
}

fn ms(t: Instant) -> f64 {
    (t.elapsed().as_secs_f64() * 1e6).round() / 1e3
}

fn translate<const D: usize>(points: &mut [Point<D>], by: &Point<D>) {
    for p in points.iter_mut() {
        *p = add(p, by);
    }
}

/// Reconstructs a curve from an unorganized cloud.
///
/// # Algorithm
/// The cloud is first translated to its coordinate-wise median (so coordinates near 10¹² lose
/// no precision, and one stray point far away does not decide the frame; [`crate::frame`]
/// refuses extents and coordinates double precision cannot hold), cleared of scattered outliers by a density test ([`crate::outliers`]; not in
/// the paper, on by default), then thinned by iterated MLS ([`crate::mls::thin`], §2–§4), ordered
/// ([`crate::ordering::order`], §5) and fitted with a least-squares B-spline
/// ([`crate::bspline::fit`], §5 and Piegl & Tiller §9.4.1); the results are translated back.
///
/// # Errors
/// [`Error::NonFinite`], [`Error::TooFewPoints`], [`Error::Degenerate`] for bad input;
/// [`Error::InvalidParameter`] for bad parameters; [`Error::NotCurveLike`] (with the
/// [`NotCurveLike`] test that failed) for a cloud that is not one curve; [`Error::Fit`] when
/// no curve can be fitted.
pub fn reconstruct<const D: usize>(
    points: &[Point<D>],
    params: &ReconstructParams,
) -> Result<Reconstruction<D>> {
    reconstruct_with(points, params, &crate::progress::NoProgress)
}

/// [`reconstruct`], reporting the thinning passes and the later stages to `progress`.
///
/// # Algorithm
/// As [`reconstruct`] (paper §2–§5, with the outlier step and the departures documented
/// there), in named stages: [`validate`] the input, move it into a local frame, reject
/// outliers and thin ([`thin_cloud`]), choose the points to walk ([`walk_subset`]), order
/// them ([`order_curve`]), fit ([`fit_curve`]) and move everything back. `progress` only
/// observes, it never changes the result.
///
/// # Errors
/// As [`reconstruct`].
pub fn reconstruct_with<const D: usize>(
    points: &[Point<D>],
    params: &ReconstructParams,
    progress: &dyn crate::progress::Progress,
) -> Result<Reconstruction<D>> {
    validate(points, params)?;
    let crate::frame::LocalFrame {
        centre,
        points: local,
    } = crate::frame::local_frame(points)?;

    let t = Instant::now();
    let mut cloud = thin_cloud(&local, params, progress)?;
    let t_thin = ms(t);

    let t = Instant::now();
    progress.start("ordering", 1);
    let walk = walk_subset(&cloud, params)?;
    let ordering = order_curve(&cloud, &walk, params)?;
    progress.finish();
    let t_order = ms(t);

    let t = Instant::now();
    progress.start("B-spline fit", 1);
    let mut curve = fit_curve(&cloud, ordering, params)?;
    keep_corners(&mut curve, &cloud, &local, params)?;
    progress.finish();
    progress.start("refinement with every point", 1);
    refine_with_every_point(&mut curve, &cloud, &local, params)?;
    progress.finish();
    progress.start("checks", 1);
    curve.half_thickness = half_thickness_of(&curve.samples, &local, &cloud.kept);
    check_not_too_thick(&cloud, &curve)?;
    curve.support = check_supported(&cloud, &curve, &local)?;
    progress.finish();
    let t_fit = ms(t);

    let t = Instant::now();
    translate(&mut cloud.thinning.points, &centre);
    curve.move_by(&centre)?;
    let t_diag = ms(t);
    Ok(Reconstruction {
        cloud,
        curve,
        timings: Timings {
            thinning: t_thin,
            ordering: t_order,
            fit: t_fit,
            diagnostics: t_diag,
        },
    })
}

/// The refinement with every point runs from this many times `work_points` kept points. Just
/// above `work_points` the subset holds nearly every point and a station's window no more
/// points than an MLS neighbourhood (measured at 1.02 × 10⁴ points: the mean distance 0.04 →
/// 0.06 r on some families); from twice that it is better on every family of the accuracy
/// table (at 2 × 10⁴: 0.045–0.067 → 0.031–0.039 r).
pub const REFINE_FROM: usize = 2;

/// Stage 5b (docs/METHOD.md §2.8c, not in the paper): when the thinning ran on a working
/// subset (at least [`REFINE_FROM`] × `work_points` kept points), the smooth curve is refined by a local
/// regression over every kept point ([`crate::refine`]) and fitted again through the refined
/// stations. Skipped for a curve with corners (its pieces are fitted apart) and with
/// [`ReconstructParams::refine`] off.
///
/// # Errors
/// The fit's errors.
fn refine_with_every_point<const D: usize>(
    curve: &mut CurveResult<D>,
    cloud: &CloudResult<D>,
    local: &[Point<D>],
    params: &ReconstructParams,
) -> Result<()> {
    if !params.refine
        || cloud.kept.len() < REFINE_FROM * cloud.thinning.params.work_points
        || !curve.corners.is_empty()
    {
        return Ok(());
    }
    let kept_points = cloud.kept.gather(local);
    let stations =
        crate::refine::refine_stations(curve.bspline(), curve.closed, &kept_points, cloud.params.h);
    let refined: Vec<Real> = stations
        .iter()
        .filter(|s| s.refined)
        .map(|s| s.standard_error)
        .collect();
    if refined.len() * 2 < stations.len() || stations.len() < 2 * (params.degree + 1) {
        return Ok(());
    }
    let positions: Vec<Point<D>> = stations.iter().map(|s| s.position).collect();
    let tolerance = 2.0 * crate::stats::median_or(&refined, 0.0);
    let fit_params = FitParams::default()
        .with_degree(params.degree)
        .with_control_points(params.control_points)
        .with_tolerance(tolerance)
        .with_closed(curve.closed)
        .with_max_control_points(Some((positions.len() / 2).max(params.degree + 1)))
        .with_criterion(ToleranceCriterion::Rms);
    let fitted = fit(&positions, &fit_params)?;
    curve.samples = fitted.curve.sample(params.samples);
    curve.params.control_points = fitted.control_points;
    curve.params.degree = fitted.curve.degree();
    curve.params.fit_tolerance = tolerance;
    curve.params.refined = true;
    curve.ordering.fit_points = positions;
    curve.fit = fitted;
    Ok(())
}

/// Points near the curve, within [`SUPPORT_DISTANCE`] × the cloud's half-thickness (or
/// spacing) of it, as a share of the kept points: a result below it is refused.
pub const MIN_POINTS_NEAR: Real = 0.5;

/// Share of the curve's samples with a kept point within the ordering radius `h` (or
/// [`SUPPORT_DISTANCE`] × the half-thickness): a result below it is refused.
pub const MIN_CURVE_COVERED: Real = 0.9;

/// Distance, in the thinning's half-thickness estimate (at least the spacing), within which a
/// kept point counts as near the curve.
pub const SUPPORT_DISTANCE: Real = 3.0;

/// The last check of every result (docs/METHOD.md §2.8b, not in the paper): the kept input
/// points must support the fitted curve, most of them near it ([`MIN_POINTS_NEAR`]) and
/// points along nearly all of it ([`MIN_CURVE_COVERED`]). With
/// [`ReconstructParams::component`] the points are those of that part: whose thin point lies
/// within `2h` of the curve. No stage is meant to let a curve
/// through that fails it; it stands between a fault in any of them and a curve the points do
/// not support.
///
/// # Errors
/// [`NotCurveLike::Unsupported`].
pub(crate) fn check_supported<const D: usize>(
    cloud: &CloudResult<D>,
    curve: &CurveResult<D>,
    local: &[Point<D>],
) -> Result<crate::metrics::Support> {
    // The curve itself, densely: the result's own samples may be as few as 2.
    let dense = curve.bspline().sample(crate::metrics::SUPPORT_SAMPLES);
    check_polyline_supported(cloud, &dense, curve.closed, local)
}

/// [`check_supported`] of the curve through `polyline` (dense).
fn check_polyline_supported<const D: usize>(
    cloud: &CloudResult<D>,
    polyline: &[Point<D>],
    closed: bool,
    local: &[Point<D>],
) -> Result<crate::metrics::Support> {
    let t = &cloud.thinning;
    let mut kept_points = cloud.kept.gather(local);
    if cloud.params.component.is_some() {
        // One part of the cloud: the points whose thin image lies in it (parts are apart by
        // more than 2h between thin points).
        let line = crate::metrics::PolylineIndex::new(polyline, closed);
        let link = 2.0 * cloud.params.h;
        kept_points = kept_points
            .into_iter()
            .zip(&t.points)
            .filter(|(_, q)| line.closest(q).is_some_and(|c| c.distance <= link))
            .map(|(p, _)| p)
            .collect();
    }
    let (distance, reach) = support_scales(cloud);
    judge_support(polyline, closed, &kept_points, distance, reach)
}

/// The two distances of the support check: a kept point is near the curve within
/// [`SUPPORT_DISTANCE`] × the thinning's half-thickness (at least the spacing), and supports
/// a stretch of it within the ordering radius `h` (at least that distance).
pub(crate) fn support_scales<const D: usize>(cloud: &CloudResult<D>) -> (Real, Real) {
    let t = &cloud.thinning;
    let distance = SUPPORT_DISTANCE * t.half_thickness.max(t.spacing);
    (distance, cloud.params.h.max(distance))
}

/// The [`crate::metrics::Support`] of the curve through `polyline` by `points` (through a
/// subsample of about [`HALF_THICKNESS_POINTS`]), refused below [`MIN_POINTS_NEAR`] or
/// [`MIN_CURVE_COVERED`].
///
/// # Errors
/// [`NotCurveLike::Unsupported`].
pub(crate) fn judge_support<const D: usize>(
    polyline: &[Point<D>],
    closed: bool,
    points: &[Point<D>],
    distance: Real,
    reach: Real,
) -> Result<crate::metrics::Support> {
    let sample = crate::subset::working_subset(points, HALF_THICKNESS_POINTS);
    let s = crate::metrics::support(polyline, closed, &sample.gather(points), distance, reach);
    if s.points_near < MIN_POINTS_NEAR || s.curve_covered < MIN_CURVE_COVERED {
        return Err(NotCurveLike::Unsupported {
            points_near: s.points_near,
            distance,
            curve_covered: s.curve_covered,
            reach,
        }
        .into());
    }
    Ok(s)
}

/// Points measured for the half-thickness along a curve: an order-independent subsample of
/// the kept points of about this many (the median of a window needs no more).
pub const HALF_THICKNESS_POINTS: usize = 50_000;

/// The half-thickness along `samples` from the kept points (`kept` of `local`), through a
/// subsample of about [`HALF_THICKNESS_POINTS`] of them.
fn half_thickness_of<const D: usize>(
    samples: &[Point<D>],
    local: &[Point<D>],
    kept: &Subset,
) -> Vec<Real> {
    let kept_points = kept.gather(local);
    let sample = crate::subset::working_subset(&kept_points, HALF_THICKNESS_POINTS);
    crate::metrics::half_thickness_along(samples, sample.iter().map(|i| kept_points[i]))
}

/// Stage 0: refuses bad parameters and input that no stage can work on (non-finite values,
/// fewer than 3 points, coincident points).
///
/// # Errors
/// [`Error::NonFinite`], [`Error::InvalidParameter`], [`Error::TooFewPoints`],
/// [`Error::Degenerate`].
pub fn validate<const D: usize>(points: &[Point<D>], params: &ReconstructParams) -> Result<()> {
    validate_finite(points)?;
    params.thin.validate()?;
    params.outliers.validate()?;
    params.corners.validate()?;
    if let Some(h) = params.order_h {
        if !(h > 0.0 && h.is_finite()) {
            return Err(Error::InvalidParameter {
                name: "h",
                value: h.to_string(),
                reason: "the ordering radius must be a positive number".into(),
            });
        }
    }
    if params.samples < 2 {
        return Err(Error::InvalidParameter {
            name: "samples",
            value: params.samples.to_string(),
            reason: "at least 2 samples are needed".into(),
        });
    }
    if points.len() < 3 {
        return Err(Error::TooFewPoints {
            stage: "reconstruction",
            needed: 3,
            got: points.len(),
        });
    }
    Ok(())
}

/// Stages 1–2, the cloud-wide part: the outlier step ([`crate::outliers::reject_outliers`]), the MLS thinning
/// of the kept points ([`crate::mls::thin_with`]), the refusal of a cloud with no elongated neighbourhoods,
/// and the ordering radius ([`resolve_order_radius`]). `points` are the input points (in
/// whatever frame the caller works in); the result is in that frame.
///
/// # Errors
/// [`Error::TooFewPoints`] when fewer than 3 points are kept, [`NotCurveLike::NotElongated`],
/// and the errors of the two stages.
pub fn thin_cloud<const D: usize>(
    points: &[Point<D>],
    params: &ReconstructParams,
    progress: &dyn crate::progress::Progress,
) -> Result<CloudResult<D>> {
    progress.start("outliers", 1);
    let (outliers, nearest_working) =
        reject_outliers_mapped(points, &params.outliers, params.thin.work_points)?;
    progress.finish();
    let kept = outliers.kept_subset(points.len());
    if kept.len() < 3 {
        return Err(Error::TooFewPoints {
            stage: "reconstruction after outlier rejection",
            needed: 3,
            got: kept.len(),
        });
    }
    let gathered;
    let cloud: &[Point<D>] = if kept.is_all() {
        points
    } else {
        gathered = kept.gather(points);
        &gathered
    };
    // The outlier step's subset is the thinning's working subset when it kept every point
    // and took its subset by the same target: its nearest subset points are then the first
    // pass's nearest working points.
    let hint = nearest_working
        .as_deref()
        .filter(|_| kept.is_all() && params.thin.work_points >= 4 * params.outliers.k);
    let mut thinning = thin_hinted(cloud, &params.thin, progress, hint)?;
    if let Err(refusal) = check_elongated(&thinning, kept.len()) {
        // A very thick curve: once more with the second attempt's ρ₀ and h_max.
        let retry = params.thin.thick_retry
            && params.thin.adaptive
            && params.thin.h_max.is_none()
            && params.thin.rho0 > THICK_RHO0
            && matches!(
                refusal,
                Error::NotCurveLike(NotCurveLike::NotElongated { .. })
            );
        if !retry {
            return Err(refusal);
        }
        let diagonal = Aabb::of(cloud).map_or(0.0, |b| b.diagonal());
        let thick = params
            .thin
            .clone()
            .with_rho0(THICK_RHO0)
            .with_h_max(Some(THICK_H_MAX_SHARE * diagonal));
        progress.start("second attempt", 1);
        let share = ball_elongated_share(cloud, &thick, THICK_H_MAX_SHARE * diagonal)?;
        progress.finish();
        if share < 1.0 - MAX_CAPPED_SHARE {
            return Err(refusal);
        }
        let second = thin_hinted(cloud, &thick, progress, hint)?;
        if check_elongated(&second, kept.len()).is_err() {
            return Err(refusal);
        }
        thinning = second;
        thinning.params.thick_retry = true;
    }
    let h = params.order_h.unwrap_or_else(|| {
        let last_radius = thinning.passes.last().map_or(0.0, |p| p.median_radius);
        resolve_order_radius(last_radius, thinning.spacing, thinning.params.h0)
    });
    Ok(CloudResult {
        input_points: points.len(),
        params: CloudParams {
            thin: thinning.params,
            h,
            seed: params.seed,
            component: params.component,
            reject_outliers: params.outliers.enabled,
            outlier_k: params.outliers.k,
            outlier_factor: params.outliers.factor,
            outlier_local_factor: params.outliers.local_factor,
        },
        outliers,
        kept,
        thinning,
    })
}

/// Stage 3: the thin points the ordering walks, as a subset of the thin cloud. A very large
/// thin cloud is walked through an order-independent subsample of about [`ORDER_POINTS`]
/// points (the walk and the fit points need the thin curve's shape, and at that density its
/// centroids are already far below the cloud's residual); with
/// [`ReconstructParams::component`] only the `k`-th largest part of it, cut at gaps wider
/// than the walk bridges (`2h`).
///
/// # Errors
/// [`Error::InvalidParameter`] (`component`) when the cloud has fewer parts.
pub fn walk_subset<const D: usize>(
    cloud: &CloudResult<D>,
    params: &ReconstructParams,
) -> Result<Subset> {
    let thin = &cloud.thinning.points;
    let h = cloud.params.h;
    let sample = if thin.len() > ORDER_POINTS {
        crate::subset::working_subset(thin, ORDER_POINTS)
    } else {
        Subset::all(thin.len())
    };
    let Some(k) = params.component else {
        return Ok(sample);
    };
    let parts = components(&sample.gather(thin), 2.0 * h);
    let Some(part) = parts.get(k) else {
        return Err(Error::InvalidParameter {
            name: "component",
            value: k.to_string(),
            reason: format!(
                "the cloud has {} part(s) at gaps wider than 2h = {:.4} (sizes {}); \
                 0 is the largest",
                parts.len(),
                2.0 * h,
                sizes_text(&parts)
            ),
        });
    };
    Ok(sample.compose(&Subset::from_sorted(part.clone(), sample.len())))
}

/// Stage 4: orders the thin points of `walk` (a subset of the thin cloud, see
/// [`walk_subset`]) by the walk of §5, refuses a walk that left part of them unvisited, and
/// maps the ordering's indices back to input points.
///
/// # Errors
/// [`NotCurveLike::FallsApart`], [`NotCurveLike::WalkIncomplete`],
/// [`NotCurveLike::TooFewOrdered`], and the ordering's own errors.
pub fn order_curve<const D: usize>(
    cloud: &CloudResult<D>,
    walk: &Subset,
    params: &ReconstructParams,
) -> Result<Ordering<D>> {
    let h = cloud.params.h;
    let walk_points = walk.gather(&cloud.thinning.points);
    let mut ordering = order(
        &walk_points,
        &OrderParams {
            seed: params.seed,
            // A corner turn reaches 3h: with an ordering radius far above the cloud's
            // thickness (most neighbourhoods capped, the corners blurred into blobs) it would
            // jump across the figure, and a refusal is the truthful answer.
            corner_turns: h <= CORNER_TURN_MAX_H * cloud.thinning.half_thickness,
            ..OrderParams::new(h)
        },
    )?;
    check_single_component(&walk_points, &ordering, h)?;
    if ordering.fit_points.len() < 2 {
        return Err(NotCurveLike::TooFewOrdered {
            ordered: ordering.points.len(),
            h,
        }
        .into());
    }
    // Walk point → thin point → input point.
    let to_input = cloud.kept.compose(walk);
    to_input.map_to_parent(&mut ordering.indices);
    ordering.start = to_input.parent(ordering.start);
    Ok(ordering)
}

/// Stage 5: the least-squares B-spline through the ordering's fit points, with the automatic
/// fit tolerance ([`resolve_fit_tolerance`]) and control-point count, and its samples.
///
/// # Errors
/// The fit's errors ([`Error::Fit`], [`Error::InvalidParameter`] for a bad degree or count).
pub fn fit_curve<const D: usize>(
    cloud: &CloudResult<D>,
    ordering: Ordering<D>,
    params: &ReconstructParams,
) -> Result<CurveResult<D>> {
    fit_curve_of(cloud, ordering, params, cloud.thinning.points.len())
}

/// [`fit_curve`] for a curve that holds `thin_points` of the thin cloud (one of several
/// curves of a network: the averaging behind each fit point is that curve's own).
pub(crate) fn fit_curve_of<const D: usize>(
    cloud: &CloudResult<D>,
    ordering: Ordering<D>,
    params: &ReconstructParams,
    thin_points: usize,
) -> Result<CurveResult<D>> {
    let thinning = &cloud.thinning;
    let closed = params.closed.unwrap_or(ordering.closed);
    // The thin cloud's residual, discounted for the averaging behind each fit point: about
    // the first ten thin points of a fit point share their waviness, the rest average it out.
    let per_fit_point = thin_points as Real / ordering.fit_points.len().max(1) as Real;
    let averaging = (SHARED_WAVINESS / per_fit_point).sqrt().min(1.0);
    let residual = roughness(&ordering.fit_points, closed)
        .max(averaging * thinning.passes.last().map_or(0.0, |p| p.median_error));
    let fit_tolerance = params.fit_tolerance.unwrap_or_else(|| {
        resolve_fit_tolerance(thinning.half_thickness, thinning.spacing, residual)
    });
    // An automatic count stops at half the fit points: beyond that a least-squares spline
    // follows the noise of individual points and its normal equations degrade.
    let m = ordering.fit_points.len();
    let fit_params = FitParams::default()
        .with_degree(params.degree)
        .with_control_points(params.control_points)
        .with_tolerance(fit_tolerance)
        .with_closed(closed)
        .with_max_control_points(Some((m / 2).max(params.degree + 1)))
        .with_criterion(ToleranceCriterion::Rms);
    let fitted = fit(&ordering.fit_points, &fit_params)?;
    let samples = fitted.curve.sample(params.samples);
    Ok(CurveResult {
        support: Default::default(),
        params: CurveParams {
            degree: fitted.curve.degree(),
            control_points: fitted.control_points,
            control_points_automatic: params.control_points.is_none(),
            fit_tolerance,
            closed_requested: params.closed,
            samples: params.samples,
            corners: params.corners.enabled,
            corner_angle_deg: params.corners.min_angle_deg,
            refined: false,
        },
        ordering,
        fit: fitted,
        samples,
        half_thickness: Vec::new(),
        corners: Vec::new(),
        closed,
    })
}

/// Input points the corner steps look at: an order-independent subsample of the kept
/// points of about this many.
pub const CORNER_POINTS: usize = 200_000;

/// Stage 5b: finds the sharp corners of `curve` ([`crate::corners`]) and, where there are any,
/// replaces its smooth fit by one in pieces joined at them, and its samples by samples through
/// them. `points` are the input points in the cloud's frame. Not in the paper.
///
/// Skipped with a fixed number of control points, and after the second attempt for very thick
/// curves ([`ThinParams::thick_retry`]): a band that thick for its curvature blurs every bend
/// of a radius up to about three half-thicknesses into something the corner tests cannot tell
/// from a corner (on the sparse sketches of QUALITY.md 12 corners were invented on the 19
/// smooth curves of that path, none found where there was one).
///
/// # Errors
/// The fit's errors.
pub fn keep_corners<const D: usize>(
    curve: &mut CurveResult<D>,
    cloud: &CloudResult<D>,
    points: &[Point<D>],
    params: &ReconstructParams,
) -> Result<()> {
    if params.control_points.is_some()
        || cloud.thinning.params.thick_retry
        || !crate::corners::any_candidate(
            &curve.ordering.fit_points,
            curve.closed,
            cloud.params.h,
            &params.corners,
        )
    {
        return Ok(());
    }
    let kept_points = cloud.kept.gather(points);
    let sample = crate::subset::working_subset(&kept_points, CORNER_POINTS);
    let near = sample.gather(&kept_points);
    let index = NeighbourIndex::new(&near)?;
    let data = crate::corners::CornerData {
        points: &near,
        index: &index,
        h: cloud.params.h,
        half_thickness: cloud.thinning.half_thickness,
    };
    let fit_params = FitParams::default()
        .with_degree(params.degree)
        .with_tolerance(curve.params.fit_tolerance)
        .with_criterion(ToleranceCriterion::Rms);
    let found = crate::corners::fit_with_corners(
        &curve.ordering.fit_points,
        curve.closed,
        &data,
        &curve.samples,
        &params.corners,
        &fit_params,
        0.5 * cloud.thinning.half_thickness,
    )?;
    if let Some(found) = found {
        curve.samples =
            crate::corners::samples_through(&found.fit.curve, params.samples, &found.corners);
        curve.params.control_points = found.fit.control_points;
        curve.params.degree = found.fit.curve.degree();
        curve.ordering.fit_points = found.fit_points;
        curve.fit = found.fit;
        curve.corners = found.corners;
    }
    Ok(())
}

impl<const D: usize> CurveResult<D> {
    /// Translates every point of the curve result (ordered and fit points, samples, control
    /// points) by `by`.
    pub(crate) fn move_by(&mut self, by: &Point<D>) -> Result<()> {
        translate(&mut self.samples, by);
        translate(&mut self.ordering.points, by);
        translate(&mut self.ordering.fit_points, by);
        for c in &mut self.corners {
            c.position = add(&c.position, by);
        }
        self.fit.curve = translate_curve(&self.fit.curve, by)?;
        Ok(())
    }
}

#[cfg(feature = "plot")]
impl<const D: usize> Reconstruction<D> {
    /// An SVG figure of every stage (input, thin cloud, ordered points, curve), like the
    /// paper's Figs. 13–16.
    pub fn figure_svg(&self, input: &[Point<D>], title: &str) -> String {
        let subtitle = format!(
            "{} points · H₀={:.4} · {} passes · h={:.4} · {} ordered · {} control points · {}{}",
            self.cloud.input_points,
            self.cloud.params.thin.h0,
            self.cloud.thinning.passes.len(),
            self.cloud.params.h,
            self.curve.ordering.points.len(),
            self.curve.params.control_points,
            if self.curve.closed { "closed" } else { "open" },
            match self.curve.corners.len() {
                0 => String::new(),
                1 => " · 1 corner".to_string(),
                k => format!(" · {k} corners"),
            }
        );
        let fig = crate::plot::Figure::new(title)
            .with_subtitle(subtitle)
            .with_input(input)
            .with_thin(&self.cloud.thinning.points)
            .with_ordered(&self.curve.ordering.points)
            .with_curve(&self.curve.samples)
            .with_control_polygon(self.bspline().control_points())
            .with_closed(self.curve.closed)
            .with_markers(
                self.curve
                    .corners
                    .iter()
                    .map(|c| crate::plot::Marker {
                        position: c.position,
                        kind: crate::plot::MarkerKind::Corner,
                    })
                    .collect(),
            );
        crate::plot::render_svg(&fig)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::generate::{curve2, GenerateParams, Shape2};

    #[test]
    fn a_curve_the_points_do_not_support_is_refused() {
        let s = curve2(
            Shape2::Sine,
            &GenerateParams::new().with_points(800).with_seed(4),
        )
        .unwrap();
        let rec = reconstruct(&s.points, &ReconstructParams::default()).unwrap();
        let ok = check_supported(&rec.cloud, &rec.curve, &s.points).unwrap();
        assert!(ok.points_near > 0.99 && ok.curve_covered > 0.99, "{ok:?}");
        assert_eq!(rec.curve.support, ok);
        let check =
            |line: &[Point<2>]| check_polyline_supported(&rec.cloud, line, false, &s.points);

        // Moved sideways by ten half-thicknesses: no point is near it.
        let mut away = rec.curve.samples.clone();
        let r = s.mean_half_thickness;
        for p in &mut away {
            p[1] += 10.0 * r;
        }
        let e = check(&away).unwrap_err();
        let Error::NotCurveLike(NotCurveLike::Unsupported { points_near, .. }) = e else {
            panic!("{e}");
        };
        assert!(points_near < 0.2, "{points_near}");

        // The curve and as long a straight run into empty space: the points are all near it,
        // but half of it has none.
        let mut run = rec.curve.samples.clone();
        let last = *run.last().unwrap();
        let n = run.len();
        let length: Real = run
            .windows(2)
            .map(|w| crate::point::dist(&w[0], &w[1]))
            .sum();
        for k in 1..=n {
            run.push([last[0], last[1] + length * k as Real / n as Real]);
        }
        let e = check(&run).unwrap_err();
        let Error::NotCurveLike(NotCurveLike::Unsupported {
            points_near,
            curve_covered,
            ..
        }) = e
        else {
            panic!("{e}");
        };
        assert!(
            points_near > 0.99 && curve_covered < 0.6,
            "{points_near} {curve_covered}"
        );
        assert!(e_message_names_the_cause(&check(&run)));
    }

    fn e_message_names_the_cause(r: &Result<crate::metrics::Support>) -> bool {
        r.as_ref().err().is_some_and(|e| {
            e.to_string()
                .contains("the fitted curve is not the cloud's")
        })
    }
}
