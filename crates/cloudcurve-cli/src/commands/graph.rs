//! `cloudcurve graph`.

use super::{about_input, cad_formats, cad_header_timestamp, write_files};
use crate::args::GraphArgs;
use crate::resolve::{graph_params, read_options};
use anyhow::{bail, Result};
use cloudcurve::bspline::BSpline;
use cloudcurve::graph::{reconstruct_graph_with, Graph, GraphParams, NodeKind};
use cloudcurve::io::{self, graph_json, CadHeader, CurveFormat};
use std::path::PathBuf;
use std::time::Instant;

/// Runs the command.
pub fn run(a: &GraphArgs) -> Result<()> {
    let params = graph_params(a)?;
    // Check the CAD extensions and the date before the (long) reconstruction.
    let cad = cad_formats(&a.cad)?;
    let timestamp = if cad.is_empty() {
        None
    } else {
        cad_header_timestamp()?
    };
    let options = read_options(&a.pipeline.read);
    let bars = crate::progress::Bars::new(a.quiet);
    let mut table = io::read_points_with_progress(&a.input, &options, &bars)?;
    let started = Instant::now();
    match table.dimension {
        2 => {
            let pts = table.take_points::<2>();
            let graph = reconstruct_graph_with(&pts, &params, &bars)
                .map_err(|e| about_input(e, &table.source_name))?;
            finish(a, &params, &cad, timestamp, &pts, &graph, started)
        }
        3 => {
            let pts = table.take_points::<3>();
            let graph = reconstruct_graph_with(&pts, &params, &bars)
                .map_err(|e| about_input(e, &table.source_name))?;
            finish(a, &params, &cad, timestamp, &pts, &graph, started)
        }
        d => bail!(
            "{}: {d}-dimensional points are not supported",
            table.source_name
        ),
    }
}

fn finish<const D: usize>(
    a: &GraphArgs,
    params: &GraphParams,
    cad: &[(PathBuf, CurveFormat)],
    timestamp: Option<i64>,
    input: &[[f64; D]],
    graph: &Graph<D>,
    started: Instant,
) -> Result<()> {
    let elapsed = started.elapsed().as_secs_f64() * 1e3;
    // Render every output in memory first, so that a failure leaves no output at all.
    let mut outputs: Vec<(PathBuf, Vec<u8>)> = Vec::new();
    let mut json = Vec::new();
    graph_json::write_json(
        graph,
        params,
        a.timings.then_some(elapsed),
        a.per_point,
        &mut json,
    )?;
    outputs.push((a.output.clone(), json));
    if let Some(path) = &a.svg {
        let svg = graph.figure_svg(input, &a.input.display().to_string());
        outputs.push((path.clone(), svg.into_bytes()));
    }
    let comment = format!(
        "cloudcurve {}: {} curves from {}",
        env!("CARGO_PKG_VERSION"),
        graph.curves.len(),
        a.input.display()
    );
    if let Some(path) = &a.ply {
        // A closed curve's last sample repeats the first: its polyline closes with an edge
        // back to the first point instead.
        let polylines: Vec<(&[[f64; D]], bool)> = graph
            .curves
            .iter()
            .map(|c| match c.curve.samples.split_last() {
                Some((_, rest)) if c.curve.closed => (rest, true),
                _ => (&c.curve.samples[..], false),
            })
            .collect();
        let mut b = Vec::new();
        io::write_polylines_ply(&mut b, &polylines, &comment)?;
        outputs.push((path.clone(), b));
    }
    if let Some(path) = &a.swc {
        let mut b = Vec::new();
        io::write_graph_swc(&mut b, graph, &comment)?;
        outputs.push((path.clone(), b));
    }
    if !cad.is_empty() {
        let curves: Vec<BSpline<D>> = graph
            .curves
            .iter()
            .map(|c| c.curve.bspline().clone())
            .collect();
        let description = format!(
            "cloudcurve {}: {} {} B-splines of a curve network from {}",
            env!("CARGO_PKG_VERSION"),
            curves.len(),
            if D == 2 { "2D" } else { "3D" },
            a.input.display()
        );
        for (path, format) in cad {
            let name = path
                .file_name()
                .map(|n| n.to_string_lossy().into_owned())
                .unwrap_or_default();
            let header = CadHeader::new(&name)
                .with_description(&description)
                .with_timestamp(timestamp);
            let mut bytes = Vec::new();
            format.write_curves(&mut bytes, &curves, &header)?;
            outputs.push((path.clone(), bytes));
        }
    }
    write_files(&outputs)?;
    if !a.quiet {
        let count = |kind| graph.nodes.iter().filter(|n| n.kind == kind).count();
        let plural =
            |n: usize, one: &str, many: &str| format!("{n} {}", if n == 1 { one } else { many });
        let closed = graph.curves.iter().filter(|c| c.curve.closed).count();
        eprintln!(
            "cloudcurve: {} points ({}D){}{} → {}{} in {}, {}, {}, {} → {}",
            graph.cloud.input_points,
            D,
            super::reconstruct::outlier_note(
                graph.cloud.outliers.rejected.len(),
                graph.cloud.input_points
            ),
            if graph.noise.is_empty() {
                String::new()
            } else {
                format!(
                    ", {} set aside as noise",
                    plural(graph.noise.len(), "thin point", "thin points")
                )
            },
            plural(graph.curves.len(), "curve", "curves"),
            if closed > 0 {
                format!(" ({closed} closed)")
            } else {
                String::new()
            },
            plural(graph.parts, "part", "parts"),
            plural(count(NodeKind::Junction), "junction", "junctions"),
            plural(count(NodeKind::Crossing), "crossing", "crossings"),
            plural(count(NodeKind::End), "end", "ends"),
            super::written(&outputs)
        );
    }
    Ok(())
}
