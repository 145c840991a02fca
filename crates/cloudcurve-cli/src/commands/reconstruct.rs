//! `cloudcurve reconstruct`.

use super::{about_input, cad_description, cad_formats, push_cad_outputs, write_files};
use crate::args::ReconstructArgs;
use crate::resolve::{read_options, reconstruct_params};
use anyhow::{bail, Result};
use cloudcurve::io::{self, result_json, CurveFormat};
use cloudcurve::reconstruct::{reconstruct_with, Reconstruction};
use std::path::PathBuf;

/// Runs the command.
pub fn run(a: &ReconstructArgs) -> Result<()> {
    let params = reconstruct_params(a)?;
    // Check the CAD extensions before the (long) reconstruction.
    let cad = cad_formats(&a.cad)?;
    let options = read_options(&a.pipeline.read);
    let bars = crate::progress::Bars::new(a.quiet);
    let mut table = io::read_points_with_progress(&a.input, &options, &bars)?;
    match table.dimension {
        2 => {
            let pts = table.take_points::<2>();
            let rec = reconstruct_with(&pts, &params, &bars)
                .map_err(|e| about_input(e, &table.source_name))?;
            finish(a, &cad, &pts, rec)
        }
        3 => {
            let pts = table.take_points::<3>();
            let rec = reconstruct_with(&pts, &params, &bars)
                .map_err(|e| about_input(e, &table.source_name))?;
            finish(a, &cad, &pts, rec)
        }
        d => bail!(
            "{}: {d}-dimensional points are not supported",
            table.source_name
        ),
    }
}

fn finish<const D: usize>(
    a: &ReconstructArgs,
    cad: &[(PathBuf, CurveFormat)],
    input: &[[f64; D]],
    rec: Reconstruction<D>,
) -> Result<()> {
    // Render every output in memory first, so that a failure leaves no output at all.
    let mut outputs: Vec<(PathBuf, Vec<u8>)> = Vec::new();
    let mut json = Vec::new();
    result_json::write_json(
        &rec,
        result_json::JsonOptions::default()
            .with_timings(a.timings)
            .with_per_point(a.per_point),
        &mut json,
    )?;
    outputs.push((a.output.clone(), json));
    if let Some(path) = &a.svg {
        let svg = rec.figure_svg(input, &a.input.display().to_string());
        outputs.push((path.clone(), svg.into_bytes()));
    }
    let comment = format!("cloudcurve {}", env!("CARGO_PKG_VERSION"));
    if let Some(path) = &a.thin_ply {
        let mut b = Vec::new();
        io::write_points_ply(&mut b, &rec.cloud.thinning.points, &comment)?;
        outputs.push((path.clone(), b));
    }
    // A closed curve's last sample repeats the first: the polylines close with an edge back
    // to the first point instead of a zero-length edge.
    let polyline = match rec.curve.samples.split_last() {
        Some((_, rest)) if rec.curve.closed => rest,
        _ => &rec.curve.samples[..],
    };
    if let Some(path) = &a.curve_ply {
        let mut b = Vec::new();
        io::write_polyline_ply(&mut b, polyline, rec.curve.closed, &comment)?;
        outputs.push((path.clone(), b));
    }
    if let Some(path) = &a.curve_obj {
        let mut b = Vec::new();
        io::write_polyline_obj(&mut b, polyline, rec.curve.closed, &comment)?;
        outputs.push((path.clone(), b));
    }
    if let Some(path) = &a.samples_csv {
        let u = rec.bspline().sample_parameters(rec.curve.samples.len());
        let mut b = Vec::new();
        io::write_samples_csv(&mut b, &rec.curve.samples, Some(&u))?;
        outputs.push((path.clone(), b));
    }
    if let Some(path) = &a.points_ply {
        let mut b = Vec::new();
        io::write_points_ply(&mut b, input, &comment)?;
        outputs.push((path.clone(), b));
    }
    let description = cad_description("B-spline", rec.bspline(), &a.input);
    push_cad_outputs(&mut outputs, cad, rec.bspline(), &description)?;
    write_files(&outputs)?;
    if !a.quiet {
        let last = rec.cloud.thinning.passes.last();
        eprintln!(
            "cloudcurve: {} points ({}D){} → {} passes (last moved {}) → {} ordered points → {} {} B-spline, {} control points, fit error RMS {:.4} (tolerance {:.4}), max {:.4} → {}",
            rec.cloud.input_points,
            D,
            outlier_note(rec.cloud.outliers.rejected.len(), rec.cloud.input_points),
            rec.cloud.thinning.passes.len(),
            last.map(|p| p.moved).unwrap_or(0),
            rec.curve.ordering.points.len(),
            if rec.curve.closed { "closed" } else { "open" },
            ordinal_degree(rec.curve.params.degree),
            rec.curve.params.control_points,
            rec.curve.fit.rms_error,
            rec.curve.params.fit_tolerance,
            rec.curve.fit.max_error,
            super::written(&outputs)
        );
    }
    Ok(())
}

/// ", 37 outliers set aside (1.8%)", or nothing when none were.
pub(crate) fn outlier_note(rejected: usize, total: usize) -> String {
    if rejected == 0 {
        return String::new();
    }
    format!(
        ", {rejected} outlier{} set aside ({:.1}%{})",
        if rejected == 1 { "" } else { "s" },
        100.0 * rejected as f64 / total.max(1) as f64,
        if rejected * 10 > total {
            "; many: if the cloud's density varies strongly, try --keep-outliers"
        } else {
            ""
        }
    )
}

fn ordinal_degree(p: usize) -> String {
    match p {
        1 => "linear".into(),
        2 => "quadratic".into(),
        3 => "cubic".into(),
        p => format!("degree-{p}"),
    }
}
