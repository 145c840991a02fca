//! Iterated MLS thinning of a whole cloud (paper §3, Fig. 9; docs/METHOD.md §2.6).

use super::adaptive_radius::{
    ball_radius_from_sorted, collect_adaptive, RadiusOutcome, RadiusSearch, MAX_RADIUS_STEPS,
};
use super::collect::{Collector, Connectivity, Neighbourhood};
use super::regression::{mls_step, Step};
use super::weights::Weight;
use crate::emst::Emst;
use crate::error::{Error, Result};
use crate::neighbours::{median_kth_neighbour_distance, NeighbourIndex};
use crate::point::{Aabb, Point, Real};
use crate::stats::median_or;
use crate::subset::{hash_sample, working_subset, Subset};
use rayon::prelude::*;
use serde::Serialize;
use std::sync::Mutex;

/// Parameters of the thinning; `None` fields are chosen from the cloud (docs/METHOD.md §3.2).
#[derive(Debug, Clone, PartialEq)]
#[non_exhaustive]
pub struct ThinParams {
    /// Initial radius `H₀`. Default: 0.4 × the median radius a pilot run of Algorithm 2 with
    /// ball neighbourhoods settles on (see `pilot_h0` in the source), so that the thinnest part
    /// of a cloud whose thickness varies 3× still starts below its own radius.
    pub h0: Option<Real>,
    /// Increment `ε_h` of Algorithm 2. Default `H₀ / 4`, raised to `(h_max − H₀) /`
    /// [`MAX_RADIUS_STEPS`] when smaller; a given value below that bound is refused.
    pub eps_h: Option<Real>,
    /// Correlation threshold `ρ₀`. Default 0.7 (the paper's Fig. 8(c)).
    pub rho0: Real,
    /// Largest radius. Default 0.2 × the bounding-box diagonal (at least `2 H₀`).
    pub h_max: Option<Real>,
    /// `true` = Algorithm 2 (adaptive `H`); `false` = fixed `H = H₀` (Fig. 8(b)).
    pub adaptive: bool,
    /// EMST walk (Algorithm 1) or plain ball (Fig. 5(a)).
    pub neighbourhood: Neighbourhood,
    /// Weight function (eq. 2 or eq. 5).
    pub weight: Weight,
    /// The `ε*` tolerance: a point is moved in a pass only while its `ε*` exceeds it.
    /// Default: 0.1 × the median `ε*` of the first pass.
    pub tolerance: Option<Real>,
    /// Most passes. Default 2, as in the paper's Figs. 10 and 12–16 ("after two iterations"):
    /// on the generated families a third pass no longer brings the thin cloud closer to the
    /// true curve (`examples/quality_table.rs`).
    pub max_passes: usize,
    /// Fewest neighbours before the correlation is trusted. Default 12.
    pub min_neighbours: usize,
    /// A neighbourhood stops growing at this size. Default 3000.
    pub max_neighbours: usize,
    /// Size of the working subset (default 10,000). A larger cloud is thinned through an
    /// order-independent subsample of about this many points (chosen by a hash of the
    /// coordinates): the EMST, the neighbourhoods and the MLS steps are those of the subsample,
    /// and every other point is moved onto the local quadratic of its nearest subsample point
    /// (its own neighbourhood would differ from that point's by less than the subsample
    /// spacing). The radius `H` follows the thickness, not the point spacing, so without this a
    /// neighbourhood would hold a number of points proportional to the density and the
    /// thinning would cost O(N²); with it the cost is O(N log N).
    pub work_points: usize,
    /// A second attempt for very thick curves (default on): when the first pass leaves more
    /// than half the points without an elongated neighbourhood, `h_max` is automatic and `ρ₀`
    /// is above [`THICK_RHO0`], the reconstruction thins once more with `ρ₀ =`
    /// [`THICK_RHO0`] and `h_max =` [`THICK_H_MAX_SHARE`] × the bounding-box diagonal, and
    /// keeps that thinning if most points then find an elongated neighbourhood
    /// (`reconstruct::thin_cloud`, docs/METHOD.md §2.4a). Not in the paper.
    pub thick_retry: bool,
}

/// `ρ₀` of the second attempt for very thick curves ([`ThinParams::thick_retry`]).
///
/// A band of half-width r around a circle of radius R has, at best, a neighbourhood
/// correlation of about `(a − 1)/(a + 1)` with `a = √15 R / (2r)` (the variance across the
/// band, `r²/3`, plus that of the arc's sagitta, `H⁴/45R²`, against `H²/3` along it): 0.72 for
/// R = 3.2 r, a ring 10 % of its length thick. `ρ₀ = 0.7` is then out of reach and 0.5
/// (R ≥ 1.6 r) is not; a filled region or uniform noise stays near 0.
pub const THICK_RHO0: Real = 0.5;

/// `h_max` of the second attempt for very thick curves, as a share of the bounding-box
/// diagonal: the best neighbourhood above sits at `H = (15)^¼ √(R r)`, 1.5–2 r for the
/// thickest curves, which a band a fifth of the extent wide can push past the default 0.2.
pub const THICK_H_MAX_SHARE: Real = 0.3;

impl Default for ThinParams {
    fn default() -> Self {
        ThinParams {
            h0: None,
            eps_h: None,
            rho0: 0.7,
            h_max: None,
            adaptive: true,
            neighbourhood: Neighbourhood::Emst,
            weight: Weight::Cubic,
            tolerance: None,
            max_passes: 2,
            min_neighbours: 12,
            max_neighbours: 3000,
            work_points: 10_000,
            thick_retry: true,
        }
    }
}

crate::setters::with_setters!(ThinParams {
    with_h0 => h0: Option<Real>,
    with_eps_h => eps_h: Option<Real>,
    with_rho0 => rho0: Real,
    with_h_max => h_max: Option<Real>,
    with_adaptive => adaptive: bool,
    with_neighbourhood => neighbourhood: Neighbourhood,
    with_weight => weight: Weight,
    with_tolerance => tolerance: Option<Real>,
    with_max_passes => max_passes: usize,
    with_min_neighbours => min_neighbours: usize,
    with_max_neighbours => max_neighbours: usize,
    with_work_points => work_points: usize,
    with_thick_retry => thick_retry: bool,
});

/// The values the thinning actually used, automatic ones included.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct ResolvedThinParams {
    /// `H₀`.
    pub h0: Real,
    /// `ε_h`.
    pub eps_h: Real,
    /// `ρ₀`.
    pub rho0: Real,
    /// Cap on `H`.
    pub h_max: Real,
    /// Adaptive or fixed `H`.
    pub adaptive: bool,
    /// Neighbourhood kind.
    pub neighbourhood: Neighbourhood,
    /// Weight function.
    pub weight: Weight,
    /// `ε*` tolerance.
    pub tolerance: Real,
    /// Pass limit.
    pub max_passes: usize,
    /// Fewest neighbours for a trusted correlation.
    pub min_neighbours: usize,
    /// Neighbourhood size cap.
    pub max_neighbours: usize,
    /// Number of points in the working subset (all of them for a small cloud).
    pub work_points: usize,
    /// Whether this is the second attempt for very thick curves
    /// ([`ThinParams::thick_retry`]): `rho0` and `h_max` are then its values.
    pub thick_retry: bool,
}

/// What one pass did.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct PassReport {
    /// 1-based pass number.
    pub pass: usize,
    /// Points moved (their `ε*` exceeded the tolerance).
    pub moved: usize,
    /// Median `ε*` over all points before the move.
    pub median_error: Real,
    /// Largest `ε*`.
    pub max_error: Real,
    /// Median radius `H` chosen by Algorithm 2.
    pub median_radius: Real,
    /// Points whose radius search hit a cap before reaching `ρ₀`.
    pub capped: usize,
    /// Median number of neighbours used.
    pub median_neighbours: usize,
}

/// The thinned cloud and how it was made.
#[derive(Debug, Clone)]
pub struct Thinning<const D: usize> {
    /// The thin cloud, one point per point given to [`thin`], in their order (in a
    /// reconstruction: per kept input point, see [`crate::reconstruct::CloudResult::kept`]).
    pub points: Vec<Point<D>>,
    /// The local regression line direction of each point in the last pass.
    pub tangents: Vec<Point<D>>,
    /// The radius `H` used for each point in the last pass.
    pub radii: Vec<Real>,
    /// Per-pass reports.
    pub passes: Vec<PassReport>,
    /// Parameters used.
    pub params: ResolvedThinParams,
    /// Median nearest-neighbour distance of the input.
    pub spacing: Real,
    /// Estimated mean half-thickness of the input: twice the median first-pass `ε*` (for
    /// points uniform across a band of half-width r the mean offset is r/2).
    pub half_thickness: Real,
    /// The working subset of the thinned points (see [`ThinParams::work_points`]; every point
    /// of a small cloud).
    pub work: Subset,
}

/// One scratch collector per rayon worker, so that the per-point work allocates nothing.
struct ScratchPool {
    slots: Vec<Mutex<Collector>>,
}

impl ScratchPool {
    fn new(n: usize) -> Self {
        let threads = rayon::current_num_threads().max(1) + 1;
        ScratchPool {
            slots: (0..threads)
                .map(|_| Mutex::new(Collector::new(n)))
                .collect(),
        }
    }

    fn with<R>(&self, f: impl FnOnce(&mut Collector) -> R) -> R {
        let slot = rayon::current_thread_index()
            .map(|i| 1 + i % (self.slots.len() - 1))
            .unwrap_or(0);
        let mut guard = self.slots[slot].lock().unwrap_or_else(|p| p.into_inner());
        f(&mut guard)
    }
}

/// Share of the pilot radius used as `H₀`: the thinnest parts of a cloud whose thickness
/// varies 3× along the curve need about 0.5 of the median radius; 0.4 leaves room for more.
const PILOT_SHARE: Real = 0.4;

/// Number of points the pilot looks at (chosen by a hash of their coordinates, so the choice
/// does not depend on the order of the points).
const PILOT_POINTS: usize = 1000;

/// The automatic `H₀`: a pilot run of Algorithm 2 with plain ball neighbourhoods, from the
/// distance to the 10th nearest neighbour, on about [`PILOT_POINTS`] points; `H₀` is
/// [`PILOT_SHARE`] of the median radius at which their neighbourhoods reach `ρ₀`.
///
/// Starting the EMST walks of the real passes from a radius tied to the point spacing instead
/// (a few spacings) lets a short EMST branch along the cloud's edge pass for an elongated
/// neighbourhood (ρ ≥ ρ₀ with a handful of points), and such points are never moved; a start
/// tied to the thickness avoids that and saves most of the growth steps.
fn pilot_h0<const D: usize>(
    points: &[Point<D>],
    index: &NeighbourIndex<D>,
    chosen: &[u32],
    params: &ThinParams,
    h_max: Real,
    diagonal: Real,
) -> Real {
    let n = points.len();
    let d10 = median_kth_neighbour_distance(index, points, 10.min(n - 1), 20_000);
    if d10 <= 0.0 {
        // Heavy duplication: fall back to a share of the extent.
        return (diagonal / 100.0).max(Real::MIN_POSITIVE);
    }
    let radii: Vec<Real> = ball_searches(points, index, chosen, params, h_max, d10)
        .iter()
        .map(|o| o.h)
        .collect();
    (PILOT_SHARE * median_or(&radii, 0.0)).max(d10)
}

/// The pilot's points: about [`PILOT_POINTS`] of the cloud `points` ([`hash_sample`]), as
/// indices into its working subset `work` (which holds them: both samples are taken by the
/// same hash, the pilot's with the lower threshold); every working point when the cloud is
/// small.
///
/// Sampling the working points themselves by their hash would choose all of them: their hashes
/// already lie below the working subset's threshold, which is below the pilot's threshold for
/// a cloud of `work.len()` points.
fn pilot_points<const D: usize>(points: &[Point<D>], work: &Subset) -> Vec<u32> {
    let chosen = match hash_sample(points, PILOT_POINTS) {
        Some(c) => work.locate(&c),
        None => Vec::new(),
    };
    if chosen.is_empty() {
        (0..work.len() as u32).collect()
    } else {
        chosen
    }
}

/// Algorithm 2 with plain ball neighbourhoods from `d10`, at the points `chosen` (indices into
/// `points`).
fn ball_searches<const D: usize>(
    points: &[Point<D>],
    index: &NeighbourIndex<D>,
    chosen: &[u32],
    params: &ThinParams,
    h_max: Real,
    d10: Real,
) -> Vec<RadiusOutcome> {
    let search = RadiusSearch {
        h0: d10,
        eps_h: (0.5 * d10).max(least_eps_h(d10, h_max)),
        rho0: params.rho0,
        h_max: h_max.max(d10),
        min_neighbours: params.min_neighbours.max(12),
        max_neighbours: params.max_neighbours,
        adaptive: true,
    };
    chosen
        .par_iter()
        .map_init(Vec::new, |list, &i| {
            ball_radius_within(points, index, &points[i as usize], &search, d10, list)
        })
        .collect()
}

/// [`ball_radius_from_sorted`] over the `search.max_neighbours` nearest points of `star`,
/// gathered by radius queries that double from `4 · d10` until they hold the neighbourhood
/// the search stops at (or `max_neighbours` points, or every point within `h_max`). The
/// same neighbourhoods as one sorted query for all `max_neighbours` nearest (whose heap of
/// thousands of entries was most of the pilot's time), in the few dozen to hundreds of
/// points a search usually needs. `list` is scratch.
fn ball_radius_within<const D: usize>(
    points: &[Point<D>],
    index: &NeighbourIndex<D>,
    star: &Point<D>,
    search: &RadiusSearch,
    d10: Real,
    list: &mut Vec<(usize, Real)>,
) -> RadiusOutcome {
    // (A zero spacing, all of a neighbourhood coincident, starts at `h_max`: doubling 0
    // would never grow.)
    let mut r = if d10 > 0.0 {
        (4.0 * d10).min(search.h_max)
    } else {
        search.h_max
    };
    loop {
        list.clear();
        index.for_each_within(star, r, |j, d2| list.push((j, d2)));
        list.sort_unstable_by(|a, b| a.1.total_cmp(&b.1).then(a.0.cmp(&b.0)));
        list.truncate(search.max_neighbours);
        let out = ball_radius_from_sorted(points, star, list, search, d10);
        // Complete: the radius only grows, so every neighbourhood the search formed lies
        // within `out.h ≤ r`; or the list is the `max_neighbours` nearest; or it holds every
        // point the search could ever take.
        if out.h <= r || list.len() >= search.max_neighbours || r >= search.h_max {
            return out;
        }
        r = (2.0 * r).min(search.h_max);
    }
}

/// Share of about 1,000 points (of the working subset) whose *ball* neighbourhood
/// (Fig. 5(a)) reaches `ρ ≥ params.rho0` before `h_max`: the guard of the second attempt for
/// very thick curves ([`ThinParams::thick_retry`]). Unlike a walk along the EMST, which in
/// uniform noise can follow a chance branch of the tree that looks elongated, a ball sees the
/// cloud as it is: around a thick curve most balls are elongated at some radius, in noise or
/// a filled region almost none are.
///
/// # Errors
/// Those of [`NeighbourIndex::new`].
pub fn ball_elongated_share<const D: usize>(
    points: &[Point<D>],
    params: &ThinParams,
    h_max: Real,
) -> Result<Real> {
    let subset = working_subset(points, params.work_points);
    let chosen = pilot_points(points, &subset);
    let work = subset.gather(points);
    if work.len() < 2 {
        return Ok(0.0);
    }
    let index = NeighbourIndex::new(&work)?;
    let d10 = median_kth_neighbour_distance(&index, &work, 10.min(work.len() - 1), 20_000);
    if d10 <= 0.0 {
        return Ok(0.0);
    }
    let outcomes = ball_searches(&work, &index, &chosen, params, h_max, d10);
    let elongated = outcomes.iter().filter(|o| !o.capped).count();
    Ok(elongated as Real / outcomes.len().max(1) as Real)
}

/// The smallest increment that grows `H` from `h0` to `h_max` in at most
/// [`MAX_RADIUS_STEPS`] steps.
fn least_eps_h(h0: Real, h_max: Real) -> Real {
    (h_max - h0).max(0.0) / MAX_RADIUS_STEPS as Real
}

/// `ε_h`: the given one, refused when smaller than [`least_eps_h`]; else `H₀ / 4`, raised to
/// [`least_eps_h`] (which only a tiny `H₀` next to a large `h_max` reaches).
fn resolve_eps_h(given: Option<Real>, h0: Real, h_max: Real) -> Result<Real> {
    let least = least_eps_h(h0, h_max);
    match given {
        Some(eps) if eps < least => Err(Error::InvalidParameter {
            name: "eps-h",
            value: eps.to_string(),
            reason: format!(
                "must be at least (h-max − h0) / {MAX_RADIUS_STEPS} = {least:e} (h0 = {h0:e}, \
                 h-max = {h_max:e}): a smaller increment would take more than \
                 {MAX_RADIUS_STEPS} steps to grow the radius"
            ),
        }),
        Some(eps) => Ok(eps),
        None => Ok((0.25 * h0).max(least)),
    }
}

fn invalid(name: &'static str, value: Real, reason: &str) -> Error {
    Error::InvalidParameter {
        name,
        value: value.to_string(),
        reason: reason.to_string(),
    }
}

fn check_positive(name: &'static str, v: Option<Real>) -> Result<()> {
    match v {
        Some(x) if !(x > 0.0 && x.is_finite()) => {
            Err(invalid(name, x, "must be a positive number"))
        }
        _ => Ok(()),
    }
}

impl ThinParams {
    /// Checks every given value.
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] naming the first bad parameter.
    pub fn validate(&self) -> Result<()> {
        check_positive("h0", self.h0)?;
        check_positive("eps-h", self.eps_h)?;
        check_positive("h-max", self.h_max)?;
        if !(self.rho0 > 0.0 && self.rho0 < 1.0) {
            return Err(invalid(
                "rho0",
                self.rho0,
                "must lie strictly between 0 and 1",
            ));
        }
        if let Some(t) = self.tolerance {
            if !(t >= 0.0 && t.is_finite()) {
                return Err(invalid("tolerance", t, "must be a non-negative number"));
            }
        }
        if self.max_passes == 0 {
            return Err(invalid("passes", 0.0, "at least one pass is needed"));
        }
        if self.min_neighbours < 3 {
            return Err(invalid(
                "min-neighbours",
                self.min_neighbours as Real,
                "must be at least 3 (a quadratic needs three points)",
            ));
        }
        if self.max_neighbours < self.min_neighbours {
            return Err(invalid(
                "max-neighbours",
                self.max_neighbours as Real,
                "must not be smaller than min-neighbours",
            ));
        }
        if self.work_points < 100 {
            return Err(invalid(
                "work-points",
                self.work_points as Real,
                "the working subset needs at least 100 points",
            ));
        }
        if let (Some(h0), Some(hm)) = (self.h0, self.h_max) {
            if hm < h0 {
                return Err(invalid("h-max", hm, "must not be smaller than h0"));
            }
        }
        Ok(())
    }
}

/// Thins `points` by iterated moving least squares.
///
/// # Algorithm
/// Each pass (Jacobi: every point is moved from the positions of the previous pass, so the
/// result does not depend on point order): build the EMST (or kd-tree) of the current points
/// once; for every point, in parallel, find `H` by Algorithm 2 over neighbourhoods collected by
/// Algorithm 1 and take one MLS step ([`mls_step`]); move the points whose `ε*` exceeds the
/// tolerance. Stop when no point moves or after `max_passes` (paper §3, Fig. 9).
///
/// Departure from the paper: from the second pass on, a point's radius search starts at the
/// radius it settled on in the previous pass rather than at `H₀`. A half-thinned cloud is
/// already elongated at `H₀`, so restarting there would smooth the later passes at the scale
/// of the point spacing instead of the thickness, leaving clumps and waviness behind.
///
/// Cost per pass: the EMST, plus for each point a walk over its final neighbourhood (at most
/// `max_neighbours` points).
///
/// # Errors
/// [`Error::InvalidParameter`] for out-of-range parameters (also an `eps_h` too small to grow
/// `H` from `H₀` to `h_max` in [`MAX_RADIUS_STEPS`] steps); [`Error::TooFewPoints`] for fewer than
/// 2 points.
pub fn thin<const D: usize>(points: &[Point<D>], params: &ThinParams) -> Result<Thinning<D>> {
    thin_with(points, params, &crate::progress::NoProgress)
}

/// [`thin`], reporting each pass to `progress` (one unit per point).
///
/// # Algorithm
/// As [`thin`] (paper §2–§4, iterated as in §3 Fig. 9, with the warm-started radius search
/// documented there); `progress` only observes, it never changes the result.
///
/// # Errors
/// As [`thin`].
pub fn thin_with<const D: usize>(
    points: &[Point<D>],
    params: &ThinParams,
    progress: &dyn crate::progress::Progress,
) -> Result<Thinning<D>> {
    thin_hinted(points, params, progress, None)
}

/// [`thin_with`], given for every point outside the working subset its nearest working point
/// (`u32::MAX` for the working points themselves), as the outlier step found it on the same
/// subset ([`crate::outliers`]): the first pass, whose working points have not moved yet,
/// takes it instead of looking it up again. A hint that does not fit the working subset is
/// ignored.
pub(crate) fn thin_hinted<const D: usize>(
    points: &[Point<D>],
    params: &ThinParams,
    progress: &dyn crate::progress::Progress,
    first_nearest: Option<&[u32]>,
) -> Result<Thinning<D>> {
    params.validate()?;
    let n = points.len();
    if n < 2 {
        return Err(Error::TooFewPoints {
            stage: "thinning",
            needed: 2,
            got: n,
        });
    }
    progress.start("spacing and pilot H₀", 1);
    let setup = Setup::new(points, params);
    progress.finish();
    let setup = setup?;
    let first_nearest = first_nearest.filter(|hint| {
        hint.len() == n
            && !setup.work_of.is_empty()
            && hint.iter().zip(&setup.work_of).all(|(&near, &w)| {
                if w == u32::MAX {
                    (near as usize) < setup.work.len()
                } else {
                    near == u32::MAX
                }
            })
    });
    let mut state = PassState {
        current: points.to_vec(),
        tangents: vec![[0.0; D]; n],
        radii: vec![setup.resolved.h0; n],
    };
    let mut resolved = setup.resolved;
    let mut passes = Vec::new();
    let mut half_thickness = 0.0;
    let pool = ScratchPool::new(setup.work.len());
    for pass in 1..=params.max_passes {
        let hint = first_nearest.filter(|_| pass == 1);
        let steps = pass_steps(&setup, &state, params, &pool, pass, hint, progress)?;
        progress.finish();
        let median_error = steps.median_over_points(|st| st.0.as_ref().map_or(0.0, |s| s.error));
        if pass == 1 {
            half_thickness = 2.0 * median_error;
            if params.tolerance.is_none() {
                resolved.tolerance = 0.1 * median_error;
            }
        }
        let report = state.apply(pass, &steps, median_error, resolved.tolerance);
        passes.push(report);
        if report.moved == 0 {
            break;
        }
    }
    Ok(Thinning {
        points: state.current,
        tangents: state.tangents,
        radii: state.radii,
        passes,
        params: resolved,
        spacing: setup.spacing,
        half_thickness,
        work: setup.work,
    })
}

/// What every pass shares: the working subset, the resolved parameters and the radius search
/// (the automatic `H₀` from the pilot run, `h_max`, `ε_h`), and the input's spacing.
struct Setup {
    /// The working subset: every point when the cloud is small, else an order-independent
    /// subsample of about `work_points` that carries the EMST and the neighbourhoods.
    work: Subset,
    /// For each point, its place among the working points as the passes hold them (`u32::MAX`
    /// for the others); empty when every point works.
    work_of: Vec<u32>,
    /// The working points as the passes hold them, when a subset works: place `s` is member
    /// `layout[s]` of `work`. They lie in Morton order (along a space-filling curve), so
    /// that the points of a neighbourhood lie near each other in memory: the EMST walks and
    /// regressions over a subset taken at random in the input's order missed the cache at
    /// every neighbour. Empty when every point works (the input's order is kept).
    layout: Vec<u32>,
    /// The inverse of `layout`: the place of each member of `work`.
    place: Vec<u32>,
    resolved: ResolvedThinParams,
    search: RadiusSearch,
    spacing: Real,
}

impl Setup {
    fn new<const D: usize>(points: &[Point<D>], params: &ThinParams) -> Result<Setup> {
        let n = points.len();
        let bbox = Aabb::of(points).expect("non-empty");
        let diagonal = bbox.diagonal();
        let spacing = crate::neighbours::median_nearest_distance(points, 20_000);
        let work = working_subset(points, params.work_points);
        let (work_of, layout, place) = if work.is_all() {
            (Vec::new(), Vec::new(), Vec::new())
        } else {
            let layout = morton_layout(&work.gather(points), &bbox);
            let mut place = vec![0u32; layout.len()];
            for (s, &k) in layout.iter().enumerate() {
                place[k as usize] = s as u32;
            }
            let mut w = vec![u32::MAX; n];
            for (k, i) in work.iter().enumerate() {
                w[i] = place[k];
            }
            (w, layout, place)
        };
        let h_max = params.h_max.unwrap_or(0.2 * diagonal);
        let h0 = match params.h0 {
            Some(h) => h,
            None => {
                let wpts: Vec<Point<D>> = work.gather(points);
                let windex = NeighbourIndex::new(&wpts)?;
                let chosen = pilot_points(points, &work);
                pilot_h0(&wpts, &windex, &chosen, params, h_max, diagonal)
            }
        };
        let h_max = h_max.max(2.0 * h0);
        let eps_h = resolve_eps_h(params.eps_h, h0, h_max)?;
        let resolved = ResolvedThinParams {
            h0,
            eps_h,
            rho0: params.rho0,
            h_max: h_max.max(h0),
            adaptive: params.adaptive,
            neighbourhood: params.neighbourhood,
            weight: params.weight,
            tolerance: params.tolerance.unwrap_or(0.0),
            max_passes: params.max_passes,
            min_neighbours: params.min_neighbours,
            max_neighbours: params.max_neighbours,
            work_points: work.len(),
            thick_retry: false,
        };
        let search = RadiusSearch {
            h0,
            eps_h,
            rho0: params.rho0,
            h_max: resolved.h_max,
            min_neighbours: params.min_neighbours,
            max_neighbours: params.max_neighbours,
            adaptive: params.adaptive,
        };
        Ok(Setup {
            work,
            work_of,
            layout,
            place,
            resolved,
            search,
            spacing,
        })
    }
}

impl Setup {
    /// The point at place `s` among the working points.
    fn parent(&self, s: usize) -> usize {
        match self.layout.get(s) {
            Some(&k) => self.work.parent(k as usize),
            None => self.work.parent(s),
        }
    }
}

/// The order of `points` along a Morton (Z-order) curve over `bbox`: indices into `points`,
/// ties (points in one cell of the 2²¹-per-axis grid, or repeated) by their coordinates
/// and then their index, so the order depends on the positions only.
fn morton_layout<const D: usize>(points: &[Point<D>], bbox: &Aabb<D>) -> Vec<u32> {
    let bits = (63 / D.max(1)).min(21) as u32;
    let cells = (1u64 << bits) as Real;
    let key = |p: &Point<D>| -> u64 {
        let mut code = 0u64;
        let q: [u64; D] = std::array::from_fn(|a| {
            let extent = bbox.max[a] - bbox.min[a];
            let t = if extent > 0.0 {
                (p[a] - bbox.min[a]) / extent
            } else {
                0.0
            };
            ((t * cells) as u64).min((1u64 << bits) - 1)
        });
        for b in (0..bits).rev() {
            for qa in &q {
                code = (code << 1) | ((qa >> b) & 1);
            }
        }
        code
    };
    let mut keyed: Vec<(u64, u32)> = points
        .iter()
        .enumerate()
        .map(|(i, p)| (key(p), i as u32))
        .collect();
    keyed.sort_unstable_by(|a, b| {
        a.0.cmp(&b.0).then_with(|| {
            let (pa, pb) = (&points[a.1 as usize], &points[b.1 as usize]);
            (0..D)
                .map(|d| pa[d].total_cmp(&pb[d]))
                .find(|o| o.is_ne())
                .unwrap_or(std::cmp::Ordering::Equal)
                .then(a.1.cmp(&b.1))
        })
    });
    keyed.into_iter().map(|(_, i)| i).collect()
}

/// The cloud between passes: positions, and the last pass's tangents and radii.
struct PassState<const D: usize> {
    current: Vec<Point<D>>,
    tangents: Vec<Point<D>>,
    radii: Vec<Real>,
}

/// One point's outcome of a pass: its MLS step (none when the neighbourhood was too small),
/// the radius search's outcome, and the neighbourhood size.
type PointStep<const D: usize> = (Option<Step<D>>, RadiusOutcome, usize);

/// One pass's outcome for every point: the full [`PointStep`] of each working point and, when
/// a subset works, for every point only its working point and where it moves (the rest of its
/// step is its working point's). 20–28 bytes a point instead of the 170–260 of a full step.
struct PassSteps<const D: usize> {
    work: Vec<PointStep<D>>,
    /// `(working point, moved position)` of every point; `None` when every point works.
    mapped: Option<Vec<(u32, Point<D>)>>,
    /// How many points take each working point's step (1 each when every point works).
    counts: Vec<u32>,
}

impl<const D: usize> PassSteps<D> {
    /// Point `i`'s step (with its own moved position), radius outcome and neighbourhood size.
    fn get(&self, i: usize) -> (Option<(Point<D>, &Step<D>)>, &RadiusOutcome, usize) {
        let (k, moved) = match &self.mapped {
            None => (i, None),
            Some(m) => (m[i].0 as usize, Some(m[i].1)),
        };
        let (step, out, count) = &self.work[k];
        let step = step.as_ref().map(|st| (moved.unwrap_or(st.moved), st));
        (step, out, *count)
    }

    /// The steps, with how many points take each working point's step.
    fn new(work: Vec<PointStep<D>>, mapped: Option<Vec<(u32, Point<D>)>>) -> Self {
        let mut counts = vec![0u32; work.len()];
        match &mapped {
            None => counts.fill(1),
            Some(m) => {
                for &(k, _) in m {
                    counts[k as usize] += 1;
                }
            }
        }
        PassSteps {
            work,
            mapped,
            counts,
        }
    }

    /// The median over every point of a quantity of its working point's step (the upper
    /// median, as [`median_or`] of the per-point values, 0 for no points): a median weighted
    /// by how many points take each step, over the working points only.
    fn median_over_points(&self, value: impl Fn(&PointStep<D>) -> Real) -> Real {
        let pairs: Vec<(Real, u32)> = self
            .work
            .iter()
            .zip(&self.counts)
            .map(|(st, &c)| (value(st), c))
            .collect();
        crate::stats::weighted_median(&pairs).unwrap_or(0.0)
    }
}

/// One pass's MLS steps for every point, all from the positions of the previous pass
/// (Jacobi): the working points by Algorithm 2 over neighbourhoods collected by Algorithm 1
/// on one EMST (or kd-tree) of the working points; every other point projected onto the local
/// quadratic of its nearest working point (from `nearest` when the caller knows it, else
/// looked up). Reported to `progress` as two stages: the EMST of pass `pass`, then its points
/// (finished by the caller).
fn pass_steps<const D: usize>(
    setup: &Setup,
    state: &PassState<D>,
    params: &ThinParams,
    pool: &ScratchPool,
    pass: usize,
    nearest: Option<&[u32]>,
    progress: &dyn crate::progress::Progress,
) -> Result<PassSteps<D>> {
    use crate::progress::PROGRESS_CHUNK;
    progress.start(&format!("EMST, pass {pass}/{}", params.max_passes), 1);
    let work = &setup.work;
    let full = work.is_all();
    let n = state.current.len();
    let wpos: Vec<Point<D>> = if full {
        state.current.clone()
    } else {
        (0..work.len())
            .map(|s| state.current[setup.parent(s)])
            .collect()
    };
    let seeds = if full {
        None
    } else {
        Some(NeighbourIndex::new(&wpos)?)
    };
    let emst;
    let kd;
    let connectivity = match params.neighbourhood {
        Neighbourhood::Emst => {
            emst = Emst::new(&wpos);
            Connectivity::Emst(&emst)
        }
        Neighbourhood::Ball => {
            kd = NeighbourIndex::new(&wpos)?;
            Connectivity::Ball(&kd)
        }
    };
    progress.finish();
    progress.start(
        &format!("thinning pass {pass}/{}", params.max_passes),
        n as u64,
    );
    let cur = &state.current;
    let wp = &wpos;
    let start_radii = &state.radii;
    let search = &setup.search;
    // Full MLS for the working points (all points of a small cloud).
    let work_steps: Vec<PointStep<D>> = (0..wp.len())
        .into_par_iter()
        .map(|k| {
            let i = setup.parent(k);
            if full && k % PROGRESS_CHUNK == PROGRESS_CHUNK - 1 {
                progress.advance(PROGRESS_CHUNK as u64);
            }
            pool.with(|c| {
                let out = collect_adaptive(c, wp, &connectivity, k, &wp[k], search, start_radii[i]);
                let step = mls_step(wp, &wp[k], &c.members, out.h, params.weight);
                (step, out, c.members.len())
            })
        })
        .collect();
    // Every other point moves onto the local curve of its nearest working point: its
    // neighbourhood would be that point's, shifted by less than the working spacing.
    let mapped = seeds.map(|index| {
        (0..n)
            .into_par_iter()
            .map(|i| {
                if i % PROGRESS_CHUNK == PROGRESS_CHUNK - 1 {
                    progress.advance(PROGRESS_CHUNK as u64);
                }
                let k = match (setup.work_of[i], nearest) {
                    (u32::MAX, Some(near)) => setup.place[near[i] as usize] as usize,
                    (u32::MAX, None) => index.nearest_one(&cur[i]).map_or(0, |x| x.0),
                    (k, _) => k as usize,
                };
                let moved = match &work_steps[k].0 {
                    Some(st) => st.model.project(&cur[i]),
                    None => cur[i],
                };
                (k as u32, moved)
            })
            .collect()
    });
    Ok(PassSteps::new(work_steps, mapped))
}

impl<const D: usize> PassState<D> {
    /// Moves the points whose `ε*` exceeds `tol`, records every point's radius and tangent,
    /// and reports the pass.
    fn apply(
        &mut self,
        pass: usize,
        steps: &PassSteps<D>,
        median_error: Real,
        tol: Real,
    ) -> PassReport {
        // In place: every step was computed from the previous positions (Jacobi) and holds
        // its moved position.
        let (moved, capped) = self
            .current
            .par_iter_mut()
            .zip(self.tangents.par_iter_mut())
            .zip(self.radii.par_iter_mut())
            .enumerate()
            .map(|(i, ((current, tangent), radius))| {
                let (step, out, _) = steps.get(i);
                *radius = out.h;
                let mut moved = 0usize;
                if let Some((to, st)) = step {
                    *tangent = st.tangent;
                    if st.error > tol {
                        *current = to;
                        moved = 1;
                    }
                }
                (moved, usize::from(out.capped))
            })
            .reduce(|| (0, 0), |a, b| (a.0 + b.0, a.1 + b.1));
        let max_error = steps
            .work
            .iter()
            .zip(&steps.counts)
            .filter(|(_, &c)| c > 0)
            .map(|(st, _)| st.0.as_ref().map_or(0.0, |s| s.error))
            .fold(0.0, Real::max);
        PassReport {
            pass,
            moved,
            median_error,
            max_error,
            median_radius: steps.median_over_points(|st| st.1.h),
            capped,
            median_neighbours: steps.median_over_points(|st| st.2 as Real) as usize,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::generate::{curve2, tube3, GenerateParams, Shape2, Shape3};
    use crate::progress::NoProgress;
    use crate::rng::Rng;

    fn cloud2(n: usize) -> Vec<Point<2>> {
        let p = GenerateParams::default().with_points(n).with_seed(5);
        curve2(Shape2::Sine, &p).unwrap().points
    }

    /// Above `work_points` the result is the same, bit for bit, whatever the order of the
    /// points: the working subset is chosen by a hash of the coordinates and laid out in
    /// Morton order, so a shuffled cloud has the same working points in the same places.
    #[test]
    fn a_shuffled_cloud_above_the_working_size_thins_to_the_same_bits() {
        let pts = cloud2(25_000);
        let mut order: Vec<usize> = (0..pts.len()).collect();
        Rng::new(17).shuffle(&mut order);
        let shuffled: Vec<Point<2>> = order.iter().map(|&i| pts[i]).collect();
        let params = ThinParams::default();
        let a = thin(&pts, &params).unwrap();
        let b = thin(&shuffled, &params).unwrap();
        assert!(!a.work.is_all(), "the cloud must be above work_points");
        for (k, &i) in order.iter().enumerate() {
            assert_eq!(a.points[i], b.points[k], "point {i}");
            assert_eq!(a.radii[i], b.radii[k], "radius of {i}");
        }
        assert_eq!(a.passes, b.passes);
        // The spacing's query points are a hash sample too.
        assert_eq!(a.spacing, b.spacing);
    }

    /// The first pass given the outlier step's nearest subset points gives what it gives
    /// when it looks them up itself; a hint that does not fit the subset is ignored.
    #[test]
    fn the_outlier_steps_nearest_points_change_nothing() {
        let p = GenerateParams::default().with_points(30_000).with_seed(2);
        let pts = tube3(Shape3::Helix, &p).unwrap().points;
        let params = ThinParams::default();
        let (rejection, hint) = crate::outliers::reject_outliers_mapped(
            &pts,
            &crate::outliers::OutlierParams::default(),
            params.work_points,
        )
        .unwrap();
        assert!(rejection.rejected.is_empty());
        let hint = hint.expect("the outlier step kept its whole subset");
        let plain = thin(&pts, &params).unwrap();
        let hinted = thin_hinted(&pts, &params, &NoProgress, Some(&hint)).unwrap();
        assert_eq!(plain.points, hinted.points);
        assert_eq!(plain.passes, hinted.passes);
        let wrong = vec![0u32; pts.len()];
        let ignored = thin_hinted(&pts, &params, &NoProgress, Some(&wrong)).unwrap();
        assert_eq!(plain.points, ignored.points);
    }

    #[test]
    fn morton_layout_is_a_permutation_that_keeps_neighbours_together() {
        let pts = cloud2(5_000);
        let bbox = Aabb::of(&pts).unwrap();
        let layout = morton_layout(&pts, &bbox);
        let mut seen = layout.clone();
        seen.sort_unstable();
        assert_eq!(seen, (0..pts.len() as u32).collect::<Vec<_>>());
        // Consecutive points along the layout are far closer than consecutive input points.
        let step = |ix: &mut dyn Iterator<Item = usize>| {
            let v: Vec<usize> = ix.collect();
            v.windows(2)
                .map(|w| crate::point::dist(&pts[w[0]], &pts[w[1]]))
                .sum::<Real>()
        };
        let along = step(&mut layout.iter().map(|&i| i as usize));
        let input = step(&mut (0..pts.len()));
        assert!(along * 10.0 < input, "{along} vs {input}");
        // Repeated points and a flat box keep a deterministic order.
        let same = vec![[1.0, 2.0]; 4];
        let flat = Aabb::of(&same).unwrap();
        assert_eq!(morton_layout(&same, &flat), vec![0, 1, 2, 3]);
    }
}
