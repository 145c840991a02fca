//! Pipe-surface reconstruction (paper §6, Fig. 17): from surface points with normals to the
//! spine curve, the radius and a rebuilt pipe.
//!
//! A *pipe surface* is the envelope of a sphere of constant radius `r` whose centre runs
//! along a *spine* curve. Every normal line of a pipe meets the spine at distance `r` from its
//! surface point, so moving each point by `r` along its normal towards the axis gives a thin
//! cloud around the spine (Fig. 17(c)), which the curve pipeline thins, orders and fits
//! (Fig. 17(d)–(e)).
//!
//! ```text
//! points (+ normals) ─► orient normals ─► local radius ─► translate ─► reconstruct ─► spine
//!                          ▲  (sign-free)     (normal lines)              │
//!                          └──── re-orient towards the spine, r = mean distance to it ◄──┘
//! ```
//!
//! # Where we go beyond the paper
//! * **Normals of any sign**: only normal *lines* are used (orientation by the neighbourhood
//!   centroid, then towards the fitted spine), so outward, inward and randomly signed normals
//!   give the same spine ([`normals::orient_inward`]). Without normals they are estimated by
//!   local PCA ([`normals::estimate_normals`]) and the result says so.
//! * **Radius**: the paper uses Pottmann et al. (1998b); we use a local normal-line estimate
//!   ([`radius::local_radius`]) refined by the least-squares radius about the fitted spine
//!   ([`radius::spine_radius`]), reported with its standard error.
//! * **Refusal**: input that is not a pipe (a plane, a sphere, a box) is refused with
//!   [`Error::NotAPipe`], naming the criterion that failed with its value and threshold
//!   ([`Criterion`]), instead of a fabricated spine.
//! * **Rebuilt pipe**: a tube mesh on rotation-minimising frames ([`frames`],
//!   [`tube_mesh::TubeMesh`]), not Frenet frames, with closed spines joined without a seam.
//!
//! # Examples
//! ```
//! use cloudcurve::generate::{pipe_surface, Shape3};
//! use cloudcurve::pipe::{reconstruct_pipe, PipeParams};
//!
//! let s = pipe_surface(Shape3::Helix, 2000, 0.5, 0.02, true, 1).unwrap();
//! let pipe = reconstruct_pipe(&s.points, s.normals.as_deref(), &PipeParams::default()).unwrap();
//! assert!((pipe.radius.value - 0.5).abs() < 0.005);
//! assert!(!pipe.spine.curve.closed);
//! ```

pub mod frames;
pub mod normals;
pub mod radius;
pub mod refine;
pub mod spine;
pub mod tube_mesh;

pub use frames::{rotation_minimising_frames, Frame, Frames};
pub use radius::{RadiusEstimate, RadiusMethod};
pub use tube_mesh::TubeMesh;

use crate::error::{Error, Result};
use crate::linalg::{centroid, covariance, principal_axes, symmetric_eigen};
use crate::metrics::{distance_summary, Distances};
use crate::neighbours::NeighbourIndex;
use crate::ordering::Ordering;
use crate::point::{dist, validate_finite, Aabb, Point, Real};
use crate::reconstruct::{
    reconstruct_with, CurveParams, CurveResult, ReconstructParams, Reconstruction,
};
use serde::Serialize;

/// Fewest surface points accepted.
pub const MIN_POINTS: usize = 2 * radius::PATCH_NEIGHBOURS;

/// Criterion `normal_spread`: least `λ₂/λ₁` of the global normal tensor `Σ nᵢ nᵢᵀ / n`.
/// A plane's normals are all parallel (`λ₂ ≈ perturbation²`); a pipe's sweep at least a
/// great circle (`λ₂ ≥ ~0.2`).
pub const MIN_NORMAL_SPREAD: Real = 0.05;

/// Criterion `usable_patches`: least share of patches with a positive, finite local radius.
pub const MIN_USABLE_PATCHES: Real = 0.5;

/// Criterion `cylindricity`: largest median `λ₃/λ₂` of the patch normal tensors
/// ([`radius::LocalRadius::cylindricity`]). A pipe's patch normals lie in the normal plane of
/// the axis (ratio ≈ (perturbation² + spine bending within the patch) / spread of the
/// normals, below 0.05 on the test families at 2 %); a sphere's fill a cone (≈ 1) and a flat
/// face's are noise in two directions (≈ 0.5–1).
pub const MAX_CYLINDRICITY: Real = 0.3;

/// Criterion `local_radius_dispersion`: largest relative robust spread of the per-patch radii.
pub const MAX_LOCAL_DISPERSION: Real = 0.5;

/// Criterion `radius_vs_extent`: the radius must be below this share of the bounding-box
/// diagonal of the surface points (an almost flat surface gives a huge radius).
pub const MAX_RADIUS_VS_EXTENT: Real = 0.5;

/// Criterion `elongation`: least `√λ₁ / r` of the translated cloud's covariance. A pipe's
/// translated cloud spreads along its spine (a spine of length `L` gives `√λ₁ ≈ L/√12`);
/// a sphere's collapses onto its centre (≈ perturbation).
pub const MIN_ELONGATION: Real = 1.0;

/// Criterion `surface_rms`: largest RMS distance of the input points to the rebuilt pipe,
/// divided by `r`. A pipe with a perturbation `p` of the radius gives ≈ `p`.
pub const MAX_SURFACE_RMS: Real = 0.25;

/// Parameters of [`reconstruct_pipe`].
#[derive(Debug, Clone, PartialEq)]
#[non_exhaustive]
pub struct PipeParams {
    /// The radius; `None` (default) estimates it ([`RadiusMethod::NormalLinesThenSpineDistance`]).
    pub radius: Option<Real>,
    /// Parameters of the curve pipeline run on the translated cloud (its seed is the seed of
    /// the whole reconstruction). Default [`spine::default_spine_params`].
    pub spine: ReconstructParams,
    /// Translate–reconstruct rounds (≥ 1). Default 2: the first uses the local radius and the
    /// centroid orientation, the second the radius about the first spine and normals
    /// re-oriented towards it.
    pub rounds: usize,
}

impl Default for PipeParams {
    fn default() -> Self {
        PipeParams {
            radius: None,
            spine: spine::default_spine_params(),
            rounds: 2,
        }
    }
}

/// Vertices per cross-section of [`Pipe::mesh`] when the caller has no preference (the
/// command line's `--segments`).
pub const DEFAULT_MESH_SEGMENTS: usize = 32;

impl PipeParams {
    /// Sets [`PipeParams::radius`].
    pub fn with_radius(mut self, radius: Option<Real>) -> Self {
        self.radius = radius;
        self
    }
    /// Sets the seed of [`PipeParams::spine`].
    pub fn with_seed(mut self, seed: u64) -> Self {
        self.spine.seed = seed;
        self
    }
    /// Sets [`PipeParams::rounds`].
    pub fn with_rounds(mut self, rounds: usize) -> Self {
        self.rounds = rounds;
        self
    }
    /// Sets [`PipeParams::spine`].
    pub fn with_spine(mut self, spine: ReconstructParams) -> Self {
        self.spine = spine;
        self
    }
}

pub use crate::error::Bound;

/// One measured test of "is this a pipe?", as reported in the diagnostics.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Criterion {
    /// Name (the constants above, in lower case: `normal_spread`, `cylindricity`, …).
    pub name: &'static str,
    /// Measured value.
    pub value: Real,
    /// Threshold.
    pub threshold: Real,
    /// [`Bound::Min`] (value must be ≥ threshold, `"min"` in the JSON) or [`Bound::Max`]
    /// (≤, `"max"`).
    pub kind: Bound,
    /// Whether it passed.
    pub passed: bool,
}

/// What [`reconstruct_pipe`] produced. Its JSON document is written by `io::pipe_json`
/// (feature `io`), its mesh files by `io::MeshFormat`.
#[derive(Debug, Clone)]
pub struct Pipe {
    /// The radius with its uncertainty.
    pub radius: RadiusEstimate,
    /// The spine: the curve pipeline's cloud stage on the translated cloud of the last round
    /// ([`Reconstruction::cloud`]) and, as its curve, the refit of [`refine::refit_spine`]:
    /// fit, samples, open/closed, parameters and fit points (the bin centroids) all describe
    /// the refit; the ordering is the pipeline's. The pipeline's own count of control points
    /// is [`Pipe::pipeline_control_points`].
    pub spine: Reconstruction<3>,
    /// What the spine refit did.
    pub refinement: refine::Refinement,
    /// Control points of the pipeline's own fit, before the refit.
    pub pipeline_control_points: usize,
    /// The translated cloud of the last round (Fig. 17(c)), in input order.
    pub translated: Vec<Point<3>>,
    /// The unit normals used, oriented towards the spine, in input order.
    pub normals: Vec<Point<3>>,
    /// Whether the normals were estimated (none were given).
    pub normals_estimated: bool,
    /// How many given (or estimated) normals pointed away from the spine and were flipped.
    pub normals_flipped: usize,
    /// `|dist(Pᵢ, spine) − r|` for every input point, in input order: the distance to the
    /// pipe surface as the envelope of the spheres (round ends on an open spine).
    pub surface_distances: Vec<Real>,
    /// Summary of [`Pipe::surface_distances`].
    pub surface_error: Distances,
    /// Every criterion checked, in order (all passed).
    pub criteria: Vec<Criterion>,
    /// Rounds run.
    pub rounds: usize,
}

fn check(
    criteria: &mut Vec<Criterion>,
    c: Criterion,
    reason: impl FnOnce() -> String,
) -> Result<()> {
    criteria.push(c);
    if c.passed {
        return Ok(());
    }
    Err(Error::NotAPipe {
        criterion: c.name,
        value: c.value,
        bound: Some(c.kind),
        threshold: c.threshold,
        reason: reason(),
    })
}

fn criterion(name: &'static str, value: Real, kind: Bound, threshold: Real) -> Criterion {
    Criterion {
        name,
        value,
        threshold,
        kind,
        passed: kind.passes(value, threshold),
    }
}

fn min_criterion(name: &'static str, value: Real, threshold: Real) -> Criterion {
    criterion(name, value, Bound::Min, threshold)
}

fn max_criterion(name: &'static str, value: Real, threshold: Real) -> Criterion {
    criterion(name, value, Bound::Max, threshold)
}

/// `λ₂/λ₁` of `Σ vᵢ vᵢᵀ` (sign-free).
fn tensor_spread(vectors: &[Point<3>]) -> Real {
    let e = principal_axes(vectors.iter().copied(), &[0.0; 3]);
    if e.values[0] > 0.0 {
        e.values[1].max(0.0) / e.values[0]
    } else {
        0.0
    }
}

/// `√λ₁` of the covariance of `points`.
fn principal_std(points: &[Point<3>]) -> Real {
    let mean = centroid(points.iter().copied());
    let cov = covariance(points.iter().copied(), &mean);
    symmetric_eigen(&cov).values[0].max(0.0).sqrt()
}

/// Reconstructs a pipe surface from points on it, with or without normals (paper §6).
///
/// # Algorithm
/// 1. Normals: given ones are normalised ([`normals::unit_normals`]); without them, local PCA
///    ([`normals::estimate_normals`]). Each is oriented towards its neighbourhood's centroid
///    ([`normals::orient_inward`]), so their given sign never matters.
/// 2. Checks `normal_spread` (no plane), then the local analysis
///    ([`radius::local_radius`]): `usable_patches`, `cylindricity` (no sphere, no flat face)
///    and `local_radius_dispersion`.
/// 3. `r` = the given radius, else the local estimate; checks `radius_vs_extent`.
/// 4. Each round: translate `Pᵢ + r nᵢ` ([`spine::translate_to_axis`]), check `elongation`,
///    run [`crate::reconstruct::reconstruct`] on the translated cloud, project every surface point on the spine
///    ([`radius::spine_feet`]), re-orient the normals towards their feet and, unless given,
///    set `r` to the least-squares radius about the spine ([`radius::spine_radius`]).
/// 5. Surface error `|dist(Pᵢ, spine) − r|`; checks `surface_rms`.
///
/// Cost: two runs of the curve pipeline on `n` points plus `O(n k log n)` neighbour queries.
/// Deterministic: the same input and seed give the same result.
///
/// # Errors
/// * [`Error::NonFinite`], [`Error::TooFewPoints`] (fewer than [`MIN_POINTS`]),
///   [`Error::InvalidParameter`] (bad normals, a non-positive radius, `rounds == 0`);
/// * [`Error::Degenerate`], [`Error::Scale`], [`Error::Precision`] from the working frame
///   ([`crate::frame`]: the computation runs about the points' median, and the results are
///   moved back);
/// * [`Error::NotAPipe`] when a criterion fails, naming it with its value and threshold;
/// * the errors of [`crate::reconstruct::reconstruct`] on the translated cloud.
pub fn reconstruct_pipe(
    points: &[Point<3>],
    normals: Option<&[Point<3>]>,
    params: &PipeParams,
) -> Result<Pipe> {
    reconstruct_pipe_with(points, normals, params, &crate::progress::NoProgress)
}

/// [`reconstruct_pipe`], reporting its stages to `progress`: the normals, the local radius,
/// and in each round the curve pipeline's stages on the translated cloud and the radius about
/// the spine.
///
/// # Algorithm
/// As [`reconstruct_pipe`] (paper §6); `progress` only observes, it never changes the result.
///
/// # Errors
/// As [`reconstruct_pipe`].
pub fn reconstruct_pipe_with(
    points: &[Point<3>],
    normals: Option<&[Point<3>]>,
    params: &PipeParams,
    progress: &dyn crate::progress::Progress,
) -> Result<Pipe> {
    validate_finite(points)?;
    if points.len() < MIN_POINTS {
        return Err(Error::TooFewPoints {
            stage: "pipe reconstruction",
            needed: MIN_POINTS,
            got: points.len(),
        });
    }
    if let Some(r) = params.radius {
        if !(r.is_finite() && r > 0.0) {
            return Err(Error::InvalidParameter {
                name: "radius",
                value: r.to_string(),
                reason: "the pipe radius must be a positive number".into(),
            });
        }
    }
    if params.rounds == 0 {
        return Err(Error::InvalidParameter {
            name: "rounds",
            value: "0".into(),
            reason: "at least one round is needed".into(),
        });
    }
    let frame = crate::frame::local_frame(points)?;
    let mut pipe = pipe_in_frame(&frame.points, normals, params, progress)?;
    pipe.move_by(&frame.centre)?;
    Ok(pipe)
}

/// [`reconstruct_pipe`] of points already in their working frame ([`crate::frame`]).
fn pipe_in_frame(
    points: &[Point<3>],
    normals: Option<&[Point<3>]>,
    params: &PipeParams,
    progress: &dyn crate::progress::Progress,
) -> Result<Pipe> {
    let bbox = Aabb::of(points).expect("non-empty");
    progress.start("normals", 1);
    let index = NeighbourIndex::new(points)?;
    let (given, normals_estimated) = match normals {
        Some(n) => (normals::unit_normals(points.len(), n)?, false),
        None => (normals::estimate_normals(points, &index), true),
    };
    let mut inward = normals::orient_inward(points, &given, &index);
    progress.finish();
    let mut criteria = Vec::new();

    let spread = tensor_spread(&inward);
    check(
        &mut criteria,
        min_criterion("normal_spread", spread, MIN_NORMAL_SPREAD),
        || "the normals are (nearly) all parallel, as on a plane: there is no axis to find".into(),
    )?;
    progress.start("local radius", 1);
    let local = radius::local_radius(points, &inward, &index);
    progress.finish();
    let usable = local.estimates.len() as Real / local.patches.max(1) as Real;
    check(
        &mut criteria,
        min_criterion("usable_patches", usable, MIN_USABLE_PATCHES),
        || "most neighbourhoods have normal lines that do not converge on an axis".into(),
    )?;
    check(
        &mut criteria,
        max_criterion("cylindricity", local.cylindricity, MAX_CYLINDRICITY),
        || {
            "the normals around a point do not lie in one plane (a pipe's are perpendicular to \
             its axis): the surface is sphere-like or flat, not a pipe"
                .into()
        },
    )?;
    let dispersion = local.spread / local.median;
    check(
        &mut criteria,
        max_criterion("local_radius_dispersion", dispersion, MAX_LOCAL_DISPERSION),
        || "the radius estimated in different neighbourhoods disagrees: no constant radius".into(),
    )?;
    let mut r = params.radius.unwrap_or(local.median);
    check(
        &mut criteria,
        max_criterion(
            "radius_vs_extent",
            r / bbox.diagonal(),
            MAX_RADIUS_VS_EXTENT,
        ),
        || "the radius is comparable to the whole cloud: the surface is nearly flat".into(),
    )?;

    let mut last = None;
    for round in 0..params.rounds {
        let translated = spine::translate_to_axis(points, &inward, r);
        if round == 0 {
            let elongation = principal_std(&translated) / r;
            check(
                &mut criteria,
                min_criterion("elongation", elongation, MIN_ELONGATION),
                || {
                    "the translated points collapse to a blob, not a curve: the normal lines \
                     meet in one point, as on a sphere"
                        .into()
                },
            )?;
        }
        let rec = reconstruct_with(&translated, &params.spine, progress).map_err(|e| match e {
            Error::NotCurveLike(why) => Error::NotAPipe {
                criterion: "spine",
                value: Real::NAN,
                bound: None,
                threshold: Real::NAN,
                reason: format!("the translated points are not curve-like: {why}"),
            },
            e => e,
        })?;
        let (refit, centroids, refinement) = refine::refit_spine(
            &rec.curve.ordering.fit_points,
            rec.curve.closed,
            &translated,
            r,
            params.spine.degree,
        )?;
        let pipeline_control_points = rec.curve.fit.control_points;
        // The spine is the refit, every field of it: fitted to the bin centroids, with the
        // refit's count, tolerance and open/closed decision; the ordering is the pipeline's.
        let spine = CurveResult {
            params: CurveParams {
                degree: refit.curve.degree(),
                control_points: refit.control_points,
                fit_tolerance: refinement.tolerance,
                ..rec.curve.params
            },
            samples: refit.curve.sample(params.spine.samples),
            half_thickness: Vec::new(),
            support: rec.curve.support,
            corners: Vec::new(),
            closed: refinement.closed,
            ordering: Ordering {
                fit_points: centroids,
                ..rec.curve.ordering
            },
            fit: refit,
        };
        let rec = Reconstruction {
            curve: spine,
            ..rec
        };
        progress.start("radius about the spine", 1);
        let feet = radius::spine_feet(points, rec.bspline());
        let foot_points: Vec<Point<3>> = feet.iter().map(|f| f.point).collect();
        spine::orient_towards(points, &mut inward, &foot_points);
        let (r_spine, se, used) = radius::spine_radius(&feet);
        progress.finish();
        if params.radius.is_none() && r_spine.is_finite() && r_spine > 0.0 {
            // The last round's spine was fitted with the previous r; the reported radius
            // is the one about that spine, which the surface error below uses too.
            r = r_spine;
        }
        last = Some((
            rec,
            translated,
            feet,
            se,
            used,
            refinement,
            pipeline_control_points,
        ));
    }
    let (rec, translated, feet, se, used, refinement, pipeline_control_points) =
        last.expect("rounds ≥ 1");
    let normals_flipped = flip_count(&given, &inward);
    let surface_distances: Vec<Real> = feet.iter().map(|f| (f.distance - r).abs()).collect();
    let surface_error = distance_summary(&surface_distances);
    check(
        &mut criteria,
        max_criterion("surface_rms", surface_error.rms / r, MAX_SURFACE_RMS),
        || {
            "the points lie far from the pipe rebuilt around the spine: the surface is not a \
             constant-radius pipe"
                .into()
        },
    )?;
    let (method, local_estimate, local_spread) = match params.radius {
        Some(_) => (RadiusMethod::Given, Real::NAN, Real::NAN),
        None => (
            RadiusMethod::NormalLinesThenSpineDistance,
            local.median,
            local.spread,
        ),
    };
    Ok(Pipe {
        radius: RadiusEstimate {
            value: r,
            uncertainty: se,
            method,
            local_estimate,
            local_spread,
            local_patches: local.estimates.len(),
            points_used: used,
        },
        spine: rec,
        translated,
        normals: inward,
        normals_estimated,
        normals_flipped,
        surface_distances,
        surface_error,
        criteria,
        rounds: params.rounds,
        refinement,
        pipeline_control_points,
    })
}

/// How many of `a` point the opposite way of `b`.
fn flip_count(a: &[Point<3>], b: &[Point<3>]) -> usize {
    a.iter()
        .zip(b)
        .filter(|(x, y)| crate::point::dot(x, y) < 0.0)
        .count()
}

impl Pipe {
    /// Moves every position of the result by `by` (the working frame's centre): the spine,
    /// its thin and ordered points and the translated points. Distances and normals do not
    /// change.
    fn move_by(&mut self, by: &Point<3>) -> Result<()> {
        self.spine.curve.move_by(by)?;
        for p in self
            .spine
            .cloud
            .thinning
            .points
            .iter_mut()
            .chain(self.translated.iter_mut())
        {
            *p = crate::point::add(p, by);
        }
        Ok(())
    }

    /// The rebuilt pipe (Fig. 17(f)) as a tube mesh with `segments` vertices per ring and an
    /// automatic number of rings: 8 per control point of the spine, between 64 and 2000.
    ///
    /// # Errors
    /// As [`TubeMesh::new`].
    pub fn mesh(&self, segments: usize) -> Result<TubeMesh> {
        let rings = (8 * self.spine.curve.params.control_points).clamp(64, 2000);
        TubeMesh::new(self.spine.bspline(), self.radius.value, rings, segments)
    }

    /// Length of the spine (of its samples as a polyline).
    pub fn spine_length(&self) -> Real {
        let s = &self.spine.curve.samples;
        let mut l: Real = s.windows(2).map(|w| dist(&w[0], &w[1])).sum();
        if self.spine.curve.closed && s.len() > 2 {
            l += dist(&s[s.len() - 1], &s[0]);
        }
        l
    }
}

#[cfg(feature = "plot")]
impl Pipe {
    /// An SVG figure like Fig. 17(c)–(e): the translated points (grey), the thin cloud
    /// (blue), the ordered points and the spine, in three orthographic views and an
    /// isometric one.
    pub fn figure_svg(&self, title: &str) -> String {
        let subtitle = format!(
            "{} surface points · r = {:.5} ± {:.5} · {} thin → {} ordered · {} control points · {} · surface error mean {:.4}, max {:.4}",
            self.spine.cloud.input_points,
            self.radius.value,
            self.radius.uncertainty,
            self.spine.cloud.thinning.points.len(),
            self.spine.curve.ordering.points.len(),
            self.spine.curve.params.control_points,
            if self.spine.curve.closed { "closed" } else { "open" },
            self.surface_error.mean,
            self.surface_error.max,
        );
        let fig = crate::plot::Figure::new(title)
            .with_subtitle(subtitle)
            .with_input(&self.translated)
            .with_thin(&self.spine.cloud.thinning.points)
            .with_ordered(&self.spine.curve.ordering.points)
            .with_curve(&self.spine.curve.samples)
            .with_closed(self.spine.curve.closed);
        crate::plot::render_svg(&fig)
    }
}

#[cfg(test)]
mod tests;
