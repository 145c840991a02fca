//! The whole pipeline: cloud → thin cloud → ordered points → B-spline (paper §2–§5).

use crate::bspline::{fit, BSpline, Fit, FitParams, ToleranceCriterion};
pub use crate::emst::components;
use crate::error::{Error, Result};
use crate::mls::{thin_with, ThinParams, Thinning};
use crate::ordering::{order, OrderParams, Ordering};
use crate::outliers::{reject_outliers, OutlierParams, OutlierRejection};
use crate::point::{add, dot, sub, validate_finite, Aabb, Point, Real};
use serde::Serialize;
use std::time::Instant;

/// Parameters of [`reconstruct`]; every `None` is chosen from the cloud (docs/METHOD.md §3.2) and the
/// chosen value is reported in [`Reconstruction::params`].
#[derive(Debug, Clone, PartialEq)]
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
        }
    }
}

/// Every value the pipeline used, automatic ones included.
#[derive(Debug, Clone, Serialize)]
pub struct ResolvedParams {
    /// Thinning parameters.
    #[serde(flatten)]
    pub thin: crate::mls::thinning::ResolvedThinParams,
    /// Ordering radius `h`.
    pub h: Real,
    /// Seed.
    pub seed: u64,
    /// Degree of the fitted curve: the one asked for, lowered when the ordering left too few
    /// fit points for it (two fit points give a straight segment of degree 1).
    pub degree: usize,
    /// Number of control points (as fitted, before any wrapping of a closed curve).
    pub control_points: usize,
    /// Whether the number of control points was chosen automatically.
    pub control_points_automatic: bool,
    /// Fit tolerance.
    pub fit_tolerance: Real,
    /// Open/closed as requested (`null` = detected).
    pub closed_requested: Option<bool>,
    /// Number of samples.
    pub samples: usize,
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

/// Wall time of each stage, in milliseconds.
#[derive(Debug, Clone, Copy, Default, Serialize)]
pub struct Timings {
    /// Thinning (all passes, EMST included).
    pub thinning: f64,
    /// Ordering.
    pub ordering: f64,
    /// B-spline fit.
    pub fit: f64,
    /// Sampling and diagnostics.
    pub diagnostics: f64,
}

/// What the pipeline produced, and how.
#[derive(Debug, Clone)]
pub struct Reconstruction<const D: usize> {
    /// Number of input points.
    pub input_points: usize,
    /// The outlier test: which input points were set aside before thinning.
    pub outliers: OutlierRejection,
    /// The thinning stage (thin cloud, per-pass reports).
    pub thinning: Thinning<D>,
    /// The ordering stage.
    pub ordering: Ordering<D>,
    /// The fitted curve and its errors on the ordered points.
    pub fit: Fit<D>,
    /// The curve sampled evenly in parameter.
    pub samples: Vec<Point<D>>,
    /// Whether the curve is closed.
    pub closed: bool,
    /// Parameters used.
    pub params: ResolvedParams,
    /// Stage timings.
    pub timings: Timings,
}

impl<const D: usize> Reconstruction<D> {
    /// The fitted B-spline.
    pub fn curve(&self) -> &BSpline<D> {
        &self.fit.curve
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
        let mut cov = [[0.0; D]; D];
        for p in &win {
            let v = sub(p, &mean);
            for a in 0..D {
                for b in 0..D {
                    cov[a][b] += v[a] * v[b];
                }
            }
        }
        let e = crate::linalg::symmetric_eigen(&cov);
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
    if thinning.params.adaptive && share > MAX_CAPPED_SHARE {
        return Err(Error::NotCurveLike {
            reason: format!(
                "{:.0}% of the points found no elongated neighbourhood (correlation ρ ≥ ρ₀ = {}) \
                 up to H = {:.4} (h-max), so the cloud looks like noise or a filled region rather \
                 than a thick curve; if it is a curve thicker than a fifth of its extent, raise \
                 --h-max or lower --rho0",
                100.0 * share,
                thinning.params.rho0,
                thinning.params.h_max
            ),
        });
    }
    Ok(())
}

/// Refuses a thin cloud that the ordering walk covered only in part: it falls apart into
/// separate pieces (or branches), and one curve through one of them would silently drop the
/// rest. The message names the pieces, found by cutting the thin cloud's EMST at gaps wider
/// than the walk can bridge (`2h`).
fn check_single_component<const D: usize>(
    thin_points: &[Point<D>],
    ordering: &Ordering<D>,
    h: Real,
) -> Result<()> {
    let n = thin_points.len();
    if (ordering.unvisited as Real) <= MAX_UNVISITED_SHARE * n as Real {
        return Ok(());
    }
    let parts = components(thin_points, 2.0 * h);
    let sizes: Vec<usize> = parts.iter().map(Vec::len).collect();
    let reason = if sizes.len() > 1 {
        format!(
            "the cloud falls apart into {} separate parts (sizes {}) with gaps wider than 2h = {:.4}; \
             reconstruct one part with --component K (0 = the largest, 1 = the next, …), \
             or raise --h to bridge the gaps",
            sizes.len(),
            sizes_text(&parts),
            2.0 * h
        )
    } else {
        format!(
            "the ordering walk reached only {:.0}% of the thin cloud (h = {:.4}): the cloud \
             branches or crosses itself, which a single simple curve cannot follow",
            100.0 * (n - ordering.unvisited) as Real / n as Real,
            h
        )
    };
    Err(Error::NotCurveLike { reason })
}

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
/// The cloud is first translated to its bounding-box centre (so coordinates near 10¹² lose no
/// precision), cleared of scattered outliers by a density test ([`crate::outliers`]; not in
/// the paper, on by default), then thinned by iterated MLS ([`crate::mls::thin`], §2–§4), ordered
/// ([`crate::ordering::order`], §5) and fitted with a least-squares B-spline
/// ([`crate::bspline::fit`], §5 and Piegl & Tiller §9.4.1); the results are translated back.
///
/// # Errors
/// [`Error::NonFinite`], [`Error::TooFewPoints`], [`Error::Degenerate`] for bad input;
/// [`Error::InvalidParameter`] for bad parameters; [`Error::Fit`] when no curve can be fitted.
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
/// there); `progress` only observes, it never changes the result.
///
/// # Errors
/// As [`reconstruct`].
pub fn reconstruct_with<const D: usize>(
    points: &[Point<D>],
    params: &ReconstructParams,
    progress: &dyn crate::progress::Progress,
) -> Result<Reconstruction<D>> {
    validate_finite(points)?;
    params.thin.validate()?;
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
    let bbox = Aabb::of(points).expect("non-empty");
    if bbox.diagonal() == 0.0 {
        return Err(Error::Degenerate {
            points: points.len(),
        });
    }
    let centre = bbox.centre();
    let neg: Point<D> = std::array::from_fn(|k| -centre[k]);
    let mut local = points.to_vec();
    translate(&mut local, &neg);

    let t = Instant::now();
    let outliers = reject_outliers(&local, &params.outliers, params.thin.work_points)?;
    if !outliers.rejected.is_empty() {
        local = outliers.kept(&local);
    }
    if local.len() < 3 {
        return Err(Error::TooFewPoints {
            stage: "reconstruction after outlier rejection",
            needed: 3,
            got: local.len(),
        });
    }
    let mut thinning = thin_with(&local, &params.thin, progress)?;
    check_elongated(&thinning, local.len())?;
    let t_thin = ms(t);

    let t = Instant::now();
    progress.start("ordering", 1);
    let h = params.order_h.unwrap_or_else(|| {
        let last_radius = thinning.passes.last().map_or(0.0, |p| p.median_radius);
        resolve_order_radius(last_radius, thinning.spacing, thinning.params.h0)
    });
    // A very large thin cloud is ordered through an order-independent subsample of about
    // ORDER_POINTS of its points: the walk and the fit points need the thin curve's shape, and
    // at that density its centroids are already far below the cloud's residual.
    let mut order_subset: Vec<u32> = if thinning.points.len() > ORDER_POINTS {
        crate::subset::working_subset(&thinning.points, ORDER_POINTS).to_vec()
    } else {
        Vec::new()
    };
    if let Some(k) = params.component {
        // One part of a cloud that falls apart: the k-th largest piece of the thin cloud (or
        // of its ordering subsample) cut at gaps wider than the walk bridges.
        let base: Vec<Point<D>> = if order_subset.is_empty() {
            thinning.points.clone()
        } else {
            order_subset
                .iter()
                .map(|&i| thinning.points[i as usize])
                .collect()
        };
        let parts = components(&base, 2.0 * h);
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
        order_subset = part
            .iter()
            .map(|&i| {
                if order_subset.is_empty() {
                    i
                } else {
                    order_subset[i as usize]
                }
            })
            .collect();
    }
    let subset: Vec<Point<D>>;
    let walk_points = if order_subset.is_empty() {
        &thinning.points
    } else {
        subset = order_subset
            .iter()
            .map(|&i| thinning.points[i as usize])
            .collect();
        &subset
    };
    let mut ordering = order(
        walk_points,
        &OrderParams {
            seed: params.seed,
            ..OrderParams::new(h)
        },
    )?;
    progress.finish();
    let t_order = ms(t);
    check_single_component(walk_points, &ordering, h)?;
    if !order_subset.is_empty() {
        for i in ordering.indices.iter_mut() {
            *i = order_subset[*i as usize];
        }
        ordering.start = order_subset[ordering.start] as usize;
    }
    let closed = params.closed.unwrap_or(ordering.closed);
    if ordering.fit_points.len() < 2 {
        return Err(Error::NotCurveLike {
            reason: format!(
                "the thin cloud reduced to {} ordered point(s) with h = {h}; the cloud may be too small or h too large",
                ordering.points.len()
            ),
        });
    }

    let t = Instant::now();
    progress.start("B-spline fit", 1);
    // The thin cloud's residual, discounted for the averaging behind each fit point: about
    // the first ten thin points of a fit point share their waviness, the rest average it out.
    let per_fit_point = thinning.points.len() as Real / ordering.fit_points.len().max(1) as Real;
    let averaging = (SHARED_WAVINESS / per_fit_point).sqrt().min(1.0);
    let residual = roughness(&ordering.fit_points, closed)
        .max(averaging * thinning.passes.last().map_or(0.0, |p| p.median_error));
    let fit_tolerance = params.fit_tolerance.unwrap_or_else(|| {
        resolve_fit_tolerance(thinning.half_thickness, thinning.spacing, residual)
    });
    // An automatic count stops at half the fit points: beyond that a least-squares spline
    // follows the noise of individual points and its normal equations degrade.
    let m = ordering.fit_points.len();
    let fit_params = FitParams {
        degree: params.degree,
        control_points: params.control_points,
        tolerance: fit_tolerance,
        closed,
        max_control_points: Some((m / 2).max(params.degree + 1)),
        criterion: ToleranceCriterion::Rms,
        ..FitParams::default()
    };
    let mut fitted = fit(&ordering.fit_points, &fit_params)?;
    progress.finish();
    let t_fit = ms(t);

    let t = Instant::now();
    let mut samples = fitted.curve.sample(params.samples);
    translate(&mut samples, &centre);
    translate(&mut thinning.points, &centre);
    translate(&mut ordering.points, &centre);
    translate(&mut ordering.fit_points, &centre);
    fitted.curve = translate_curve(&fitted.curve, &centre)?;
    let t_diag = ms(t);
    let control_points = fitted.control_points;
    let degree = fitted.curve.degree();
    Ok(Reconstruction {
        input_points: points.len(),
        params: ResolvedParams {
            component: params.component,
            reject_outliers: params.outliers.enabled,
            outlier_k: params.outliers.k,
            outlier_factor: params.outliers.factor,
            outlier_local_factor: params.outliers.local_factor,
            thin: thinning.params,
            h,
            seed: params.seed,
            degree,
            control_points,
            control_points_automatic: params.control_points.is_none(),
            fit_tolerance,
            closed_requested: params.closed,
            samples: params.samples,
        },
        outliers,
        thinning,
        ordering,
        fit: fitted,
        samples,
        closed,
        timings: Timings {
            thinning: t_thin,
            ordering: t_order,
            fit: t_fit,
            diagnostics: t_diag,
        },
    })
}

#[cfg(feature = "plot")]
impl<const D: usize> Reconstruction<D> {
    /// An SVG figure of every stage (input, thin cloud, ordered points, curve), like the
    /// paper's Figs. 13–16.
    pub fn figure_svg(&self, input: &[Point<D>], title: &str) -> String {
        let subtitle = format!(
            "{} points · H₀={:.4} · {} passes · h={:.4} · {} ordered · {} control points · {}",
            self.input_points,
            self.params.thin.h0,
            self.thinning.passes.len(),
            self.params.h,
            self.ordering.points.len(),
            self.params.control_points,
            if self.closed { "closed" } else { "open" }
        );
        let fig = crate::plot::Figure::new(title)
            .with_subtitle(subtitle)
            .with_input(input)
            .with_thin(&self.thinning.points)
            .with_ordered(&self.ordering.points)
            .with_curve(&self.samples)
            .with_control_polygon(self.curve().control_points())
            .with_closed(self.closed);
        crate::plot::render_svg(&fig)
    }
}
