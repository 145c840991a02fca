//! One measured run on one cloud file, meant to run in a fresh child process so that its peak
//! memory is its own.
//!
//! Order of work, chosen so that the pipeline's peak is not raised by the extra measurements:
//!
//! 1. **pipeline** (file in → result out): read the file, [`reconstruct`], render the result
//!    JSON and write it atomically, as `cloudcurve reconstruct` does; then read `VmHWM`;
//! 2. **stages alone**, for the CPU time of each stage: the EMST of the whole input
//!    ([`Emst::new`]; not a stage of the pipeline itself, which builds the EMST of the
//!    thinning's working subset only, but the figure issue 6's EMST target asks for); the thinning run again with `max_passes = 1, 2, …, P` (pass k costs
//!    T(k) − T(k−1): the passes are a deterministic prefix, since the tolerance is fixed by
//!    pass 1), skipped above `pass_detail_max` points because it costs P(P+1)/2 passes;
//!    [`order`] and [`fit`] on the pipeline's own inputs to those stages;
//! 3. **accuracy**: [`compare_polylines`] of the curve samples against the true centre.

use crate::measure::{peak_rss_bytes, timed, Cost};
use anyhow::{bail, Context, Result};
use cloudcurve::bspline::{fit, FitParams};
use cloudcurve::emst::Emst;
use cloudcurve::io::{read_points, result_json, write_atomic};
use cloudcurve::metrics::compare_polylines;
use cloudcurve::mls::thin;
use cloudcurve::ordering::{order, OrderParams};
use cloudcurve::point::{Aabb, Point};
use cloudcurve::reconstruct::{reconstruct, ReconstructParams};
use serde::{Deserialize, Serialize};
use std::path::{Path, PathBuf};

/// What the child is asked to do.
#[derive(Debug, Clone)]
pub struct SingleJob {
    /// Input cloud (`.xyz`).
    pub cloud: PathBuf,
    /// True centre polyline (`.xyz`).
    pub truth: PathBuf,
    /// Whether the true centre is closed.
    pub truth_closed: bool,
    /// Mean half-thickness of the cloud (the accuracy unit r).
    pub half_thickness: f64,
    /// Where the result JSON goes.
    pub output: PathBuf,
    /// Seed of [`ReconstructParams::seed`].
    pub seed: u64,
    /// Largest cloud whose thinning passes are timed one by one.
    pub pass_detail_max: usize,
}

/// One thinning pass: the pipeline's report plus its cost timed alone.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct PassCost {
    /// Pass number, from 1.
    pub pass: usize,
    /// Points moved in this pass.
    pub moved: usize,
    /// Median number of neighbours in this pass.
    pub median_neighbours: usize,
    /// Cost of this pass alone (`None` when not measured).
    pub cost: Option<Cost>,
}

/// Everything measured on one cloud.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct SingleResult {
    /// Dimension of the cloud.
    pub dimension: usize,
    /// Number of input points.
    pub points: usize,
    /// Reading and parsing the file.
    pub read: Cost,
    /// [`reconstruct`] as a whole.
    pub reconstruct: Cost,
    /// Rendering and writing the result JSON.
    pub write: Cost,
    /// read + reconstruct + write.
    pub total: Cost,
    /// Wall ms of each stage inside [`reconstruct`] (`Reconstruction::timings`): thinning,
    /// ordering, fit, diagnostics.
    pub pipeline_stage_wall_ms: [f64; 4],
    /// Peak RSS after the pipeline, before the stages-alone measurements.
    pub peak_rss_pipeline: Option<u64>,
    /// Peak RSS after [`reconstruct`], before the result JSON is rendered: the share of the
    /// peak that is the input, the index and the thinning rather than the output text.
    #[serde(default)]
    pub peak_rss_reconstruct: Option<u64>,
    /// Peak RSS at the end of the child.
    pub peak_rss_end: Option<u64>,
    /// EMST of the input points, alone.
    pub emst: Cost,
    /// Every thinning pass.
    pub passes: Vec<PassCost>,
    /// The thinning (all passes) run alone, when the passes were timed.
    pub thinning_alone: Option<Cost>,
    /// Ordering alone.
    pub ordering: Cost,
    /// Fit alone.
    pub fit: Cost,
    /// Ordered points and control points of the result.
    pub ordered_points: usize,
    /// Number of control points.
    pub control_points: usize,
    /// Whether the result is closed.
    pub closed: bool,
    /// Two-sided Hausdorff distance to the truth divided by the mean half-thickness.
    pub hausdorff_r: f64,
    /// Mean distance divided by the mean half-thickness.
    pub mean_r: f64,
    /// Share of the truth within one half-thickness of the fit.
    pub coverage: f64,
}

/// Runs the job for whatever dimension the cloud file has.
///
/// # Errors
/// Unreadable files, a dimension other than 2 or 3, or a failed reconstruction.
pub fn run(job: &SingleJob) -> Result<SingleResult> {
    let (table, read) = timed(|| read_points(&job.cloud));
    let table = table?;
    match table.dimension {
        2 => run_d::<2>(job, table.points(), read),
        3 => run_d::<3>(job, table.points(), read),
        d => bail!("{}: {d}-dimensional points", job.cloud.display()),
    }
}

fn run_d<const D: usize>(job: &SingleJob, pts: Vec<Point<D>>, read: Cost) -> Result<SingleResult> {
    let params = ReconstructParams::default().with_seed(job.seed);
    let (rec, reconstruct_cost) = timed(|| reconstruct(&pts, &params));
    let rec = rec.context("reconstruct")?;
    let peak_rss_reconstruct = peak_rss_bytes();
    let (written, write) = timed(|| -> Result<()> {
        let json = result_json::to_json(&rec, Default::default());
        let mut text = serde_json::to_string_pretty(&json)?;
        text.push('\n');
        write_atomic(&job.output, |w| w.write_all(text.as_bytes()))?;
        Ok(())
    });
    written?;
    let peak_rss_pipeline = peak_rss_bytes();
    let t = rec.timings;

    let (emst, emst_cost) = timed(|| Emst::new(&pts));
    drop(emst);

    // The thinning as `reconstruct` runs it: on the cloud moved to its bounding-box centre.
    let centre = Aabb::of(&pts).expect("non-empty").centre();
    let local: Vec<Point<D>> = pts
        .iter()
        .map(|p| std::array::from_fn(|k| p[k] - centre[k]))
        .collect();
    let mut passes: Vec<PassCost> = rec
        .cloud
        .thinning
        .passes
        .iter()
        .map(|p| PassCost {
            pass: p.pass,
            moved: p.moved,
            median_neighbours: p.median_neighbours,
            cost: None,
        })
        .collect();
    let mut thinning_alone = None;
    if pts.len() <= job.pass_detail_max {
        let mut previous = Cost::default();
        for k in 1..=passes.len() {
            let tp = params.thin.clone().with_max_passes(k);
            let (th, c) = timed(|| thin(&local, &tp));
            th.context("thinning alone")?;
            passes[k - 1].cost = Some(c.minus(previous));
            previous = c;
        }
        thinning_alone = Some(previous);
    }

    let order_params = OrderParams::new(rec.cloud.params.h).with_seed(job.seed);
    let (o, ordering) = timed(|| order(&rec.cloud.thinning.points, &order_params));
    o.context("ordering alone")?;
    let fit_params = FitParams::default()
        .with_degree(rec.curve.params.degree)
        .with_control_points(None)
        .with_tolerance(rec.curve.params.fit_tolerance)
        .with_closed(rec.curve.closed);
    let (f, fit_cost) = timed(|| fit(&rec.curve.ordering.fit_points, &fit_params));
    f.context("fit alone")?;

    let truth = read_points(&job.truth)?.points::<D>();
    let cmp = compare_polylines(
        &rec.curve.samples,
        rec.curve.closed,
        &truth,
        job.truth_closed,
        job.half_thickness,
    );
    Ok(SingleResult {
        dimension: D,
        points: pts.len(),
        read,
        reconstruct: reconstruct_cost,
        write,
        total: read.plus(reconstruct_cost).plus(write),
        pipeline_stage_wall_ms: [t.thinning, t.ordering, t.fit, t.diagnostics],
        peak_rss_pipeline,
        peak_rss_reconstruct,
        peak_rss_end: peak_rss_bytes(),
        emst: emst_cost,
        passes,
        thinning_alone,
        ordering,
        fit: fit_cost,
        ordered_points: rec.curve.ordering.points.len(),
        control_points: rec.curve.params.control_points,
        closed: rec.curve.closed,
        hausdorff_r: cmp.hausdorff / job.half_thickness,
        mean_r: cmp.mean_distance / job.half_thickness,
        coverage: cmp.coverage,
    })
}

/// Writes `points` as an `.xyz` file (one `x y [z]` row each).
///
/// # Errors
/// When the file cannot be written.
pub fn write_xyz<const D: usize>(path: &Path, points: &[Point<D>]) -> Result<()> {
    write_atomic(path, |w| cloudcurve::io::write_points_xyz(w, points))
        .with_context(|| format!("writing {}", path.display()))
}
