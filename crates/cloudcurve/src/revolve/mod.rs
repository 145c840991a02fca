//! Surfaces of revolution and helical surfaces from points with normals (the paper's
//! motivation, §1 and Fig. 1): the motion's axis and pitch, the profile curve, and the
//! rebuilt surface.
//!
//! A *kinematic surface* is swept by a uniform motion: a rotation about an axis (a surface of
//! revolution: turned parts, bottles, a torus) or a screw motion, a rotation with a proportional
//! translation along the axis (a helical surface: screws, drill flutes, springs). Moving every
//! point along the motion into one half-plane through the axis (`ρ` = distance from the axis,
//! `z` = position along it, the screw undone) gives a thick 2D cloud around the *profile*
//! (Fig. 1(b)), which the curve pipeline reconstructs; sweeping the profile rebuilds the
//! surface.
//!
//! ```text
//! points + normals ─► plane? ─► linear complex of the normal lines ─► sphere? free-form?
//!   (estimated by PCA when absent)     (Pottmann & Randrup 1998)         cylinder?
//!        ─► refine the motion against the positions (revolution, and helical) ─► choose
//!        ─► map into the half-plane ─► curve pipeline ─► profile ─► sweep: mesh, CAD, errors
//! ```
//!
//! # Where we go beyond the paper
//! The paper cites the line-geometric method (Pottmann & Randrup 1998) and shows its result;
//! it gives no algorithm. Ours:
//! * **Linear complex, reweighted** ([`complex::linear_complex`]): each normal's residual is
//!   divided by the speed of the motion at its point, so it is an angle, and stray normals are
//!   dropped by a biweight. Normals of either sign (only normal lines are used).
//! * **Refinement with the positions** ([`fit::refine_motion`]): the complex alone is biased
//!   by noisy normals (its pitch comes out low) and dragged by bad normals at the profile's
//!   ends; the motion is refined by Gauss–Newton steps on the points' distances to the
//!   profile fitted in the half-plane, together with the normals' angles, points beyond an
//!   open end of the profile left out.
//! * **A stated choice of kind**: the motion is refined as a rotation (pitch 0) and as a screw
//!   motion; helical is reported when the rotation leaves the profile band at least
//!   [`HELICAL_THICKNESS_RATIO`] times thicker. A cylinder (every normal perpendicular to the
//!   axis: a helical surface of every pitch) is reported as a surface of revolution.
//! * **Refusals with a named case** ([`Error::NotKinematic`]): a plane and a sphere (no unique
//!   axis), a free-form surface (normals in no linear complex, or a half-plane cloud that is no
//!   curve).
//!
//! # Examples
//! ```
//! use cloudcurve::generate::kinematic::{kinematic_surface, KinematicParams, KinematicShape};
//! use cloudcurve::revolve::{revolve, Kind, RevolveParams};
//!
//! let s = kinematic_surface(KinematicShape::Vase, &KinematicParams::default().with_points(4000)).unwrap();
//! let r = revolve(&s.points, Some(&s.normals), &RevolveParams::default()).unwrap();
//! assert_eq!(r.kind, Kind::Revolution);
//! let along = cloudcurve::point::dot(&r.axis_direction, &s.axis_direction).abs();
//! assert!(along > 0.9999);
//! ```

pub mod complex;
pub mod fit;
pub mod motion;
pub mod profile;
pub mod surface;

pub use motion::{HalfPlane, Motion};

use crate::error::{Bound, Error, Result};
use crate::linalg::{centroid, principal_axes};
use crate::metrics::{distance_summary, Distances, PolylineIndex};
use crate::neighbours::NeighbourIndex;
#[cfg(doc)]
use crate::pipe::normals::estimate_normals;
use crate::pipe::normals::unit_normals;
use crate::point::{add_scaled, dist2, scale, sub, validate_finite, Point, Real};
use crate::reconstruct::{reconstruct_with, ReconstructParams, Reconstruction};
use serde::Serialize;
use std::f64::consts::TAU;

/// Fewest points accepted.
pub const MIN_POINTS: usize = 50;

/// Criterion `plane`: least `λ₂/λ₁` of the normal tensor. Below it the normals are all within
/// about 6° of one direction: a plane (every axis along the normal fits) or a surface too flat
/// to have a measurable axis.
pub const MIN_NORMAL_SPREAD: Real = 0.01;

/// Criterion `sphere`: the normal lines meet in one point when their RMS distance from the
/// best point, divided by the points' RMS distance from it, is below
/// `SPHERE_ANGLES × (the complex's robust RMS angle) + SPHERE_FLOOR`: a sphere, whose normals
/// meet at its centre whatever the noise in them, within the noise.
pub const SPHERE_ANGLES: Real = 3.0;

/// See [`SPHERE_ANGLES`].
pub const SPHERE_FLOOR: Real = 0.02;

/// Criterion `sphere`, second part: a cloud whose normal lines meet ([`SPHERE_ANGLES`]) is a
/// sphere when the (10 %-trimmed) RMS distance of its points to their least-squares sphere
/// is below this many times the robust thickness of its profile band as a surface of
/// revolution: the sphere explains the points about as well as the best profile does, so the
/// noise, not the axis, is what the profile shows. On spheres the ratio is 0.8–1.0; a bowl or
/// a dome whose normals nearly meet but whose profile is no circle about the axis is above it.
pub const SPHERE_RESIDUAL: Real = 1.1;

/// Criterion `free_form`: largest median angle (radians) between a normal and the plane
/// perpendicular to the fitted motion's velocity. Noisy normals of a kinematic surface give
/// about `0.67 ×` their noise; estimated normals on 1 % position noise about 0.05.
pub const MAX_MEDIAN_ANGLE: Real = 0.15;

/// A surface whose normals have an RMS component along the axis below this is a cylinder
/// (a surface of revolution, and a helical surface of any pitch): reported as a revolution.
pub const CYLINDER_AXIAL_RMS: Real = 0.05;

/// Helical is chosen when fixing the pitch at 0 leaves the profile band at least this many
/// times thicker than the fitted pitch does.
pub const HELICAL_THICKNESS_RATIO: Real = 1.5;

/// A pitch is significant when it moves the points along the axis, over the angles the scan
/// covers, by more than this many times the profile band's thickness.
pub const PITCH_SIGNIFICANCE: Real = 2.0;

/// Points used (a seeded sample) to refine the motion. The final profile uses every point.
pub const REFINE_POINTS: usize = 6_000;

/// Neighbours of the local roughness estimate.
const ROUGHNESS_NEIGHBOURS: usize = 12;

/// The kind of motion.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum Kind {
    /// A rotation: a surface of revolution (pitch 0).
    Revolution,
    /// A screw motion: a helical surface.
    Helical,
}

impl Kind {
    /// `"revolution"` or `"helical"`.
    pub fn name(self) -> &'static str {
        match self {
            Kind::Revolution => "revolution",
            Kind::Helical => "helical",
        }
    }
}

/// Parameters of [`revolve`].
#[derive(Debug, Clone, PartialEq)]
#[non_exhaustive]
pub struct RevolveParams {
    /// The curve pipeline's parameters for the profile (its seed is the seed of the whole
    /// reconstruction). Default [`ReconstructParams::default`].
    pub profile: ReconstructParams,
    /// Force the kind; `None` (default) decides ([`HELICAL_THICKNESS_RATIO`]).
    pub kind: Option<Kind>,
    /// Points used to refine the motion (a seeded sample when there are more). Default
    /// [`REFINE_POINTS`].
    pub refine_points: usize,
}

impl Default for RevolveParams {
    fn default() -> Self {
        RevolveParams {
            profile: ReconstructParams::default(),
            kind: None,
            refine_points: REFINE_POINTS,
        }
    }
}

impl RevolveParams {
    /// Sets [`kind`](Self::kind).
    pub fn with_kind(mut self, kind: Option<Kind>) -> Self {
        self.kind = kind;
        self
    }
    /// Sets [`profile`](Self::profile).
    pub fn with_profile(mut self, profile: ReconstructParams) -> Self {
        self.profile = profile;
        self
    }
    /// Sets the seed (of the profile's curve pipeline and of the refinement's sample).
    pub fn with_seed(mut self, seed: u64) -> Self {
        self.profile.seed = seed;
        self
    }
    /// Sets [`refine_points`](Self::refine_points).
    pub fn with_refine_points(mut self, refine_points: usize) -> Self {
        self.refine_points = refine_points;
        self
    }
}

/// How one model (rotation or screw motion) fitted in the refinement.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct ModelReport {
    /// Its pitch (0 for the rotation).
    pub pitch: Real,
    /// Robust RMS distance of the points to its profile, in the half-plane (input units).
    pub thickness: Real,
    /// Robust RMS of the normals' angle residuals (radians).
    pub angle: Real,
    /// Gauss–Newton steps.
    pub steps: usize,
}

/// What [`revolve`] measured on the way, reported in the JSON `diagnostics`.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct RevolveDiagnostics {
    /// The linear complex's motion, before the refinement.
    pub complex: Motion,
    /// Its median angle residual (radians).
    pub complex_median_angle: Real,
    /// `λ₂/λ₁` of the normal tensor (criterion `plane`).
    pub normal_spread: Real,
    /// How nearly the normal lines meet in one point (criterion `sphere`).
    pub normal_lines_meet: Real,
    /// Its threshold for this cloud.
    pub sphere_threshold: Real,
    /// When the normal lines meet: the points' robust RMS distance to their sphere divided by
    /// the profile band's thickness (NaN when not measured).
    pub sphere_residual: Real,
    /// RMS of the normals' component along the axis.
    pub axial_normal_rms: Real,
    /// Whether the surface is a cylinder (reported as a revolution).
    pub cylinder: bool,
    /// Median distance of a point from the plane of its 12 nearest neighbours (input units).
    pub roughness: Real,
    /// The rotation model's fit, when it was run.
    pub revolution: Option<ModelReport>,
    /// The screw model's fit, when it was run.
    pub helical: Option<ModelReport>,
    /// Points used in the refinement.
    pub refine_points: usize,
}

/// What [`revolve`] produced. Its JSON document is written by `io::revolve_json` (feature
/// `io`).
#[derive(Debug, Clone)]
pub struct Revolve {
    /// Revolution or helical.
    pub kind: Kind,
    /// A point of the axis: the foot of the points' centroid (`z = 0` of the profile).
    pub axis_point: Point<3>,
    /// Unit direction of the axis.
    pub axis_direction: Point<3>,
    /// Unit vector perpendicular to the axis naming the half-plane of the profile (angle 0):
    /// the middle of the angles the points cover.
    pub reference: Point<3>,
    /// Translation along [`Revolve::axis_direction`] per radian of right-handed rotation
    /// about it (0 for a revolution).
    pub pitch: Real,
    /// For a helical profile wrapped modulo the lead: the lead `2π|p|` (the profile spans one
    /// period of `z`). `None` otherwise.
    pub lead: Option<Real>,
    /// The swept angles `[start, end]` of the rebuilt surface: `[0, 2π]` for a revolution
    /// (rebuilt whole, whatever part was scanned), the angles the points cover for a helical
    /// surface (possibly many turns).
    pub sweep: [Real; 2],
    /// The share of the full turn the points cover about the axis, in radians (`2π` minus
    /// the largest empty angular gap).
    pub angular_coverage: Real,
    /// The profile: the curve pipeline's result on the half-plane cloud, `(ρ, z)`.
    pub profile: Reconstruction<2>,
    /// The half-plane cloud `(ρ, z)` of every input point, in input order.
    pub profile_cloud: Vec<Point<2>>,
    /// Each input point's swept angle (unwrapped across turns for a helical surface).
    pub angles: Vec<Real>,
    /// Whether the open profile's first and last ends lie on the axis (the surface is
    /// closed there, as a bottle's base).
    pub ends_on_axis: [bool; 2],
    /// Whether the normals were estimated (none were given).
    pub normals_estimated: bool,
    /// Distance of every input point to the rebuilt surface, measured in its half-plane
    /// (exact for a revolution; for a helical surface the distance in the meridian section,
    /// which exceeds the true one by at most a factor `1/cos` of the helix angle).
    pub surface_distances: Vec<Real>,
    /// Summary of [`Revolve::surface_distances`].
    pub surface_error: Distances,
    /// What was measured on the way.
    pub diagnostics: RevolveDiagnostics,
}

impl Revolve {
    /// The half-plane frame of the result.
    pub fn half_plane(&self) -> HalfPlane {
        HalfPlane::new(
            Motion {
                point: self.axis_point,
                direction: self.axis_direction,
                pitch: self.pitch,
            },
            &self.reference,
        )
    }
}

fn refuse(
    criterion: &'static str,
    value: Real,
    bound: Bound,
    threshold: Real,
    reason: &str,
) -> Error {
    Error::NotKinematic {
        criterion,
        value,
        bound: Some(bound),
        threshold,
        reason: reason.into(),
    }
}

fn not_a_profile(e: Error) -> Error {
    match e {
        Error::NotCurveLike(why) => Error::NotKinematic {
            criterion: "profile",
            value: Real::NAN,
            bound: None,
            threshold: Real::NAN,
            reason: format!(
                "the points moved into the half-plane through the fitted axis are not a curve ({why}): \
                 the surface is not swept by one motion (a free-form surface)"
            ),
        },
        e => e,
    }
}

/// The angular coverage about the axis of `h` and the angle of the middle of the covered
/// arc: the largest empty gap of 720 bins of the points' angles is the uncovered part.
fn coverage(h: &HalfPlane, points: &[Point<3>]) -> (Real, Real) {
    const BINS: usize = 720;
    let mut filled = [false; BINS];
    for x in points {
        let t = h.map(x).theta.rem_euclid(TAU);
        filled[((t / TAU * BINS as Real) as usize).min(BINS - 1)] = true;
    }
    // Longest run of empty bins, cyclically.
    let (mut best_len, mut best_end) = (0usize, 0usize);
    let mut run = 0usize;
    for i in 0..2 * BINS {
        if filled[i % BINS] {
            run = 0;
        } else {
            run += 1;
            if run > best_len && run <= BINS {
                best_len = run;
                best_end = i % BINS;
            }
        }
    }
    let width = TAU / BINS as Real;
    if best_len == 0 {
        return (TAU, 0.0);
    }
    let covered = TAU - best_len as Real * width;
    // The gap spans bins (best_end − len, best_end]; its middle is opposite the data's middle.
    let gap_middle = (best_end as Real + 1.0 - best_len as Real / 2.0) * width;
    (covered, gap_middle + TAU / 2.0)
}

/// Median distance of a point from the least-squares plane of its nearest neighbours.
fn roughness(points: &[Point<3>]) -> Result<Real> {
    use rayon::prelude::*;
    let index = NeighbourIndex::new(points)?;
    let mut d: Vec<Real> = points
        .par_iter()
        .map(|p| {
            let nb = index.nearest(p, ROUGHNESS_NEIGHBOURS + 1);
            let it = || nb.iter().map(|&(j, _)| points[j]);
            let c = centroid(it());
            principal_axes(it(), &c).values[2].max(0.0).sqrt()
        })
        .collect();
    Ok(complex::median(&mut d))
}

/// Fewest and most neighbours of the normal estimate ([`estimate_normals_adaptive`]).
pub const NORMAL_NEIGHBOURS: [usize; 2] = [16, 96];

/// Unsigned unit normals by local PCA over a neighbourhood wide enough for the noise: a
/// neighbourhood a few times the spacing (the fixed-count estimate of the pipe's
/// [`estimate_normals`]) fits the noise, not the surface, once the noise is comparable with
/// the spacing (dense scans), and such normals point every way.
///
/// # Algorithm
/// On a sample of 2,000 points, the median radius `R₁₆` of the 16 nearest neighbours and the
/// median distance `r` of a point from their plane; the neighbourhood wanted has radius
/// `R = max(R₁₆, 4 r)`, i.e. `k = 16 (R/R₁₆)²` neighbours (a surface's neighbour count grows
/// with the area), clamped to [`NORMAL_NEIGHBOURS`]. Then every point's normal is the
/// eigenvector of the least eigenvalue of its `k` neighbours' covariance. `O(n k log n)`.
pub fn estimate_normals_adaptive(points: &[Point<3>], index: &NeighbourIndex<3>) -> Vec<Point<3>> {
    use rayon::prelude::*;
    let [lo, hi] = NORMAL_NEIGHBOURS;
    let probe = sample(points.len(), 2000, 0x6e6f_726d);
    let (mut radii, mut planes): (Vec<Real>, Vec<Real>) = probe
        .par_iter()
        .map(|&i| {
            let nb = index.nearest(&points[i], lo + 1);
            let it = || nb.iter().map(|&(j, _)| points[j]);
            let c = centroid(it());
            let e = principal_axes(it(), &c);
            (
                nb.last().map_or(0.0, |&(_, d)| d),
                e.values[2].max(0.0).sqrt(),
            )
        })
        .unzip();
    let r16 = complex::median(&mut radii);
    let plane = complex::median(&mut planes);
    let k = if r16 > 0.0 {
        let want = r16.max(4.0 * plane);
        ((lo as Real * (want / r16).powi(2)).ceil() as usize).clamp(lo, hi)
    } else {
        lo
    };
    points
        .par_iter()
        .map(|p| {
            let nb = index.nearest(p, k + 1);
            let it = || nb.iter().map(|&(j, _)| points[j]);
            principal_axes(it(), &centroid(it())).vectors[2]
        })
        .collect()
}

/// A seeded sample of `k` of `n` indices, sorted (all of them when `k ≥ n`).
fn sample(n: usize, k: usize, seed: u64) -> Vec<usize> {
    let mut idx: Vec<usize> = (0..n).collect();
    if k < n {
        let mut rng = crate::rng::Rng::new(seed ^ 0x7265_766f_6c76_6531);
        for i in 0..k {
            let j = i + rng.below(n - i);
            idx.swap(i, j);
        }
        idx.truncate(k);
        idx.sort_unstable();
    }
    idx
}

/// Reconstructs a surface of revolution or a helical surface from points on it, with or
/// without normals (paper §1, Fig. 1; the module documentation).
///
/// # Algorithm
/// 1. The points are moved to their median centre and scaled to unit RMS size (the fits below
///    are then invariant to the cloud's placement and scale). Normals: given ones normalised,
///    else estimated by local PCA over a neighbourhood wide enough for the noise
///    ([`estimate_normals_adaptive`]); their signs never matter.
/// 2. `plane` ([`MIN_NORMAL_SPREAD`]), then the linear complex ([`complex::linear_complex`]),
///    then `sphere` ([`SPHERE_ANGLES`]) and `free_form` ([`MAX_MEDIAN_ANGLE`]).
/// 3. A cylinder ([`CYLINDER_AXIAL_RMS`]) is a revolution. Otherwise the motion is refined
///    ([`fit::refine_motion`], on at most [`RevolveParams::refine_points`] points) as a
///    rotation and as a screw motion, and the kind chosen ([`HELICAL_THICKNESS_RATIO`]), unless
///    given.
/// 4. Every point is mapped into the half-plane of the middle of the covered angles (a helical
///    profile wrapped modulo the lead into one period, cut where it has fewest points) and the
///    curve pipeline reconstructs the profile.
/// 5. The distance of each point to the profile in its half-plane is its distance to the
///    surface.
///
/// Deterministic: the same input and seed give the same result.
///
/// # Errors
/// * [`Error::NonFinite`], [`Error::TooFewPoints`] (fewer than [`MIN_POINTS`]),
///   [`Error::InvalidParameter`] (normals of the wrong count or zero length);
/// * [`Error::Degenerate`], [`Error::Scale`], [`Error::Precision`] from the working frame;
/// * [`Error::NotKinematic`] naming the case (`plane`, `sphere`, `free_form`, `profile`);
/// * the other errors of the curve pipeline on the half-plane cloud.
pub fn revolve(
    points: &[Point<3>],
    normals: Option<&[Point<3>]>,
    params: &RevolveParams,
) -> Result<Revolve> {
    revolve_with(points, normals, params, &crate::progress::NoProgress)
}

/// [`revolve`], reporting its stages to `progress`.
///
/// # Algorithm
/// As [`revolve`]; `progress` only observes.
///
/// # Errors
/// As [`revolve`].
pub fn revolve_with(
    points: &[Point<3>],
    normals: Option<&[Point<3>]>,
    params: &RevolveParams,
    progress: &dyn crate::progress::Progress,
) -> Result<Revolve> {
    validate_finite(points)?;
    if points.len() < MIN_POINTS {
        return Err(Error::TooFewPoints {
            stage: "surface reconstruction",
            needed: MIN_POINTS,
            got: points.len(),
        });
    }
    if params.refine_points < MIN_POINTS {
        return Err(Error::InvalidParameter {
            name: "refine-points",
            value: params.refine_points.to_string(),
            reason: format!("at least {MIN_POINTS}"),
        });
    }
    let frame = crate::frame::local_frame(points)?;
    let n = points.len();
    let rms = (frame
        .points
        .iter()
        .map(|p| dist2(p, &[0.0; 3]))
        .sum::<Real>()
        / n as Real)
        .sqrt();
    let unit: Vec<Point<3>> = frame.points.iter().map(|p| scale(p, 1.0 / rms)).collect();
    let centre = frame.centre;
    let to_input = |p: &Point<3>| add_scaled(&centre, p, rms);

    progress.start("normals", 1);
    let (normals, normals_estimated) = match normals {
        Some(v) => (unit_normals(n, v)?, false),
        None => (
            estimate_normals_adaptive(&unit, &NeighbourIndex::new(&unit)?),
            true,
        ),
    };
    progress.finish();

    let spread = complex::normal_spread(&normals);
    if spread < MIN_NORMAL_SPREAD {
        return Err(refuse(
            "plane",
            spread,
            Bound::Min,
            MIN_NORMAL_SPREAD,
            "the normals are (nearly) all parallel, as on a plane: every axis along them fits, there is no unique one",
        ));
    }
    progress.start("linear complex", 1);
    let fit = complex::linear_complex(&unit, &normals).ok_or_else(|| {
        refuse(
            "free_form",
            Real::NAN,
            Bound::Max,
            MAX_MEDIAN_ANGLE,
            "the normal lines determine no motion",
        )
    })?;
    progress.finish();
    let (meet_ratio, sphere_threshold) = match complex::normal_lines_meet(&unit, &normals) {
        Some((_, ratio)) => (ratio, SPHERE_ANGLES * fit.robust_rms_angle + SPHERE_FLOOR),
        None => (Real::INFINITY, SPHERE_FLOOR),
    };
    // Estimated normals are as noisy as the positions make them (and biased at a scan's
    // edges): for them the profile test below decides.
    if !normals_estimated && fit.median_angle > MAX_MEDIAN_ANGLE {
        return Err(refuse(
            "free_form",
            fit.median_angle,
            Bound::Max,
            MAX_MEDIAN_ANGLE,
            "the normals are not perpendicular to the velocity of any rotation or screw motion: \
             the surface is not a surface of revolution or a helical surface",
        ));
    }
    let axial = complex::axial_normal_rms(&normals, &fit.motion.direction);
    let cylinder = axial < CYLINDER_AXIAL_RMS;

    progress.start("refinement of the motion", 1);
    let chosen = sample(n, params.refine_points, params.profile.seed);
    let sub_points: Vec<Point<3>> = chosen.iter().map(|&i| unit[i]).collect();
    let sub_normals: Vec<Point<3>> = chosen.iter().map(|&i| normals[i]).collect();
    let rough = roughness(&sub_points)?;
    let start = fit.motion.with_point_near(&[0.0; 3]);
    let h0 = HalfPlane::new(start, &motion::perpendicular(&start.direction));
    let (_, middle) = coverage(&h0, &sub_points);
    let reference = h0.point_at(1.0, 0.0, middle);
    let reference = sub(&reference, &h0.point_at(0.0, 0.0, middle));
    let mut refine_params = params.profile.clone();
    refine_params.refine = false;
    // A sphere candidate: its normal lines meet in one point. It is refused below when the
    // points also lie on a sphere, within the profile band's own thickness.
    let sphere_candidate = meet_ratio < sphere_threshold;
    let want_revolution = params.kind != Some(Kind::Helical) || sphere_candidate;
    let want_helical = params.kind == Some(Kind::Helical) || (params.kind.is_none() && !cylinder);
    let rev = want_revolution.then(|| {
        let m = Motion {
            pitch: 0.0,
            ..start
        };
        fit::refine_motion(
            &sub_points,
            &sub_normals,
            m,
            &reference,
            false,
            !normals_estimated,
            &refine_params,
        )
    });
    // The helical model starts from the complex's pitch and from the pitch of a global
    // search (cells of twice the roughness).
    let searched = Motion {
        pitch: fit::search_pitch(&sub_points, &start, &reference, (2.0 * rough).max(0.005)),
        ..start
    };
    // Both starts are refined when they differ; the thinner band wins.
    let hel = want_helical.then(|| {
        let from_complex = fit::refine_motion(
            &sub_points,
            &sub_normals,
            start,
            &reference,
            true,
            !normals_estimated,
            &refine_params,
        );
        if (searched.pitch - start.pitch).abs() <= 0.01 * start.pitch.abs() {
            return from_complex;
        }
        let from_search = fit::refine_motion(
            &sub_points,
            &sub_normals,
            searched,
            &reference,
            true,
            !normals_estimated,
            &refine_params,
        );
        match (from_complex, from_search) {
            (Ok(a), Ok(b)) => Ok(if b.thickness < a.thickness { b } else { a }),
            (Ok(a), Err(_)) => Ok(a),
            (Err(_), b) => b,
        }
    });
    progress.finish();
    let report = |f: &fit::ModelFit| ModelReport {
        pitch: f.motion.pitch * rms,
        thickness: f.thickness * rms,
        angle: f.angle,
        steps: f.steps,
    };
    let rev_ok = rev.as_ref().and_then(|r| r.as_ref().ok()).cloned();
    let mut sphere_residual = Real::NAN;
    if sphere_candidate {
        if let Some((_, _, residual)) = complex::sphere_fit(&sub_points) {
            let band = rev_ok.as_ref().map_or(rough, |r| r.thickness);
            sphere_residual = residual / band.max(Real::MIN_POSITIVE);
            if sphere_residual < SPHERE_RESIDUAL {
                return Err(refuse(
                    "sphere",
                    sphere_residual,
                    Bound::Min,
                    SPHERE_RESIDUAL,
                    "the normal lines all meet in one point and the points lie on a sphere about it: \
                     every axis through its centre fits, there is no unique one",
                ));
            }
        }
    }
    let hel_ok = hel.as_ref().and_then(|r| r.as_ref().ok()).cloned();
    let (covered, _) = coverage(&h0, &sub_points);
    let kind = match (params.kind, &rev_ok, &hel_ok) {
        (Some(k), _, _) => k,
        (None, Some(r), Some(h)) => {
            // Helical when the rotation leaves the band clearly thicker and the pitch moves
            // the points along the axis, over the angles scanned, by more than twice the
            // band's thickness (a smaller pitch is noise: it could not be measured).
            let significant = h.motion.pitch.abs() * covered > PITCH_SIGNIFICANCE * h.thickness;
            if significant && r.thickness > HELICAL_THICKNESS_RATIO * h.thickness {
                Kind::Helical
            } else {
                Kind::Revolution
            }
        }
        (None, None, Some(_)) => Kind::Helical,
        _ => Kind::Revolution,
    };
    let chosen_fit = match kind {
        Kind::Revolution => rev,
        Kind::Helical => hel,
    };
    let model = match chosen_fit {
        Some(Ok(f)) => f,
        Some(Err(e)) => return Err(not_a_profile(e)),
        None => unreachable!("the chosen model was run"),
    };
    let diagnostics = RevolveDiagnostics {
        complex: Motion {
            point: to_input(&fit.motion.point),
            direction: fit.motion.direction,
            pitch: fit.motion.pitch * rms,
        },
        complex_median_angle: fit.median_angle,
        normal_spread: spread,
        normal_lines_meet: meet_ratio,
        sphere_threshold,
        sphere_residual,
        axial_normal_rms: axial,
        cylinder,
        roughness: rough * rms,
        revolution: rev_ok.as_ref().map(report),
        helical: hel_ok.as_ref().map(report),
        refine_points: chosen.len(),
    };

    // The final motion in input units, its axis point at the foot of the points' centroid.
    let mut m = model.motion;
    if kind == Kind::Revolution {
        m.pitch = 0.0;
    }
    let c = centroid(unit.iter().copied());
    let m = m.with_point_near(&c);
    let motion = Motion {
        point: to_input(&m.point),
        direction: m.direction,
        pitch: m.pitch * rms,
    };
    progress.start("profile", 1);
    let h = HalfPlane::new(motion, &reference);
    let (angular_coverage, middle) = coverage(&h, points);
    let reference = sub(&h.point_at(1.0, 0.0, middle), &h.point_at(0.0, 0.0, middle));
    let h = HalfPlane::new(motion, &reference);
    let mapped: Vec<motion::Mapped> = points.iter().map(|x| h.map(x)).collect();
    // A helical profile is wrapped into one period when the refinement had to wrap it, or
    // when unwrapped it spans more than 1.5 leads along the axis (a screw thread of several
    // turns: one tooth is its profile).
    let lead = match kind {
        Kind::Helical => fit::wrap_lead(motion.pitch, rms).filter(|&l| {
            let lo = mapped.iter().map(|u| u.z).fold(Real::INFINITY, Real::min);
            let hi = mapped
                .iter()
                .map(|u| u.z)
                .fold(Real::NEG_INFINITY, Real::max);
            model.wrapped || hi - lo > 1.5 * l
        }),
        Kind::Revolution => None,
    };
    let z0 = lead.map(|l| fit::wrap_start(&mapped.iter().map(|u| u.z).collect::<Vec<_>>(), l));
    let mut angles = Vec::with_capacity(n);
    let mut profile_cloud = Vec::with_capacity(n);
    for u in &mapped {
        let (mut z, mut theta) = (u.z, u.theta);
        if let (Some(l), Some(z0)) = (lead, z0) {
            let shift = ((u.z - z0) / l).floor();
            z -= shift * l;
            theta += shift * TAU * motion.pitch.signum();
        }
        profile_cloud.push([u.rho, z]);
        angles.push(theta);
    }
    progress.finish();
    let mut profile =
        reconstruct_with(&profile_cloud, &params.profile, progress).map_err(not_a_profile)?;
    // A wrapped profile that spans the whole period (a thread's tooth) meets itself across the
    // window's edges: that is the period, not a closed curve. It is fitted open.
    if let Some(l) = lead {
        let c = &profile.curve.samples;
        let lo = c.iter().map(|p| p[1]).fold(Real::INFINITY, Real::min);
        let hi = c.iter().map(|p| p[1]).fold(Real::NEG_INFINITY, Real::max);
        if profile.curve.closed && params.profile.closed.is_none() && hi - lo > 0.8 * l {
            let mut open = params.profile.clone();
            open.closed = Some(false);
            profile = reconstruct_with(&profile_cloud, &open, progress).map_err(not_a_profile)?;
        }
    }
    // An open end near the axis is carried onto it (a surface of revolution is closed there);
    // "Near": within 1.5 of the profile pipeline's neighbourhood radii h, or within 5 h when
    // heading towards the axis: its ends retreat by 1–3 h, and by area the points thin out
    // towards the axis (ρ dθ ds); or where the cloud itself reaches the axis. Never further
    // than 3 % (15 % heading in or supported) of the RMS size, so that a rim is not closed.
    let ends_on_axis = match kind {
        Kind::Revolution => {
            let h = profile.cloud.params.h;
            profile::carry_ends_to_axis(
                &mut profile,
                &profile_cloud,
                (1.5 * h).clamp(0.01 * rms, 0.03 * rms),
                (5.0 * h).min(0.15 * rms),
                0.15 * rms,
            )?
        }
        Kind::Helical => [false, false],
    };

    progress.start("surface distances", 1);
    let samples = &profile.curve.samples;
    let closed = profile.curve.closed;
    let lines = fit::lead_copies(samples.clone(), lead);
    let indexes: Vec<PolylineIndex<2>> = lines
        .iter()
        .map(|l| PolylineIndex::new(l, closed))
        .collect();
    let surface_distances: Vec<Real> = {
        use rayon::prelude::*;
        profile_cloud
            .par_iter()
            .map(|u| {
                indexes
                    .iter()
                    .map(|ix| ix.distance(u))
                    .fold(Real::INFINITY, Real::min)
            })
            .collect()
    };
    let surface_error = distance_summary(&surface_distances);
    progress.finish();

    let sweep = match kind {
        Kind::Revolution => [0.0, TAU],
        Kind::Helical => {
            let lo = angles.iter().cloned().fold(Real::INFINITY, Real::min);
            let hi = angles.iter().cloned().fold(Real::NEG_INFINITY, Real::max);
            [lo, hi]
        }
    };
    Ok(Revolve {
        kind,
        axis_point: motion.point,
        axis_direction: motion.direction,
        reference: h.e1,
        pitch: motion.pitch,
        lead,
        sweep,
        angular_coverage,
        profile,
        profile_cloud,
        angles,
        ends_on_axis,
        normals_estimated,
        surface_distances,
        surface_error,
        diagnostics,
    })
}

#[cfg(test)]
mod tests;
