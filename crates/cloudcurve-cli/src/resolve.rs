//! Raw flags → library parameters (ripgrep's LowArgs → HiArgs step). Range checks live in the
//! library, which names the offending parameter; this only maps spellings.

use crate::args::ReconstructArgs;
use anyhow::{anyhow, Result};
use cloudcurve::mls::ThinParams;
use cloudcurve::outliers::OutlierParams;
use cloudcurve::reconstruct::ReconstructParams;

/// Builds the pipeline parameters from the `reconstruct` flags.
pub fn reconstruct_params(a: &ReconstructArgs) -> Result<ReconstructParams> {
    let thin = ThinParams {
        h0: a.h0,
        eps_h: a.eps_h,
        rho0: a.rho0,
        h_max: a.h_max,
        adaptive: !a.fixed_h,
        neighbourhood: a.neighbourhood.parse().map_err(|e: String| anyhow!(e))?,
        weight: a.weight.parse().map_err(|e: String| anyhow!(e))?,
        tolerance: a.tolerance,
        max_passes: a.passes,
        min_neighbours: a.min_neighbours,
        max_neighbours: a.max_neighbours,
        work_points: a.work_points,
    };
    let mut p = ReconstructParams::default();
    p.thin = thin;
    p.order_h = a.h;
    p.seed = a.seed;
    p.degree = a.degree;
    p.control_points = a.control_points;
    p.fit_tolerance = a.fit_tolerance;
    p.closed = if a.closed {
        Some(true)
    } else if a.open {
        Some(false)
    } else {
        None
    };
    p.samples = a.samples;
    p.component = a.component;
    p.outliers = OutlierParams {
        enabled: !a.keep_outliers,
        k: a.outlier_k,
        factor: a.outlier_factor,
        local_factor: a.outlier_local_factor,
    };
    Ok(p)
}
