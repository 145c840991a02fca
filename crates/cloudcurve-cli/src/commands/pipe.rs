//! `cloudcurve pipe`: pipe-surface reconstruction (paper §6).

use super::{about_input, cad_description, cad_formats, push_cad_outputs, write_files};
use crate::args::PipeArgs;
use crate::resolve::{mesh_segments, pipe_params, read_options};
use anyhow::{bail, Result};
use cloudcurve::io;
use cloudcurve::pipe::reconstruct_pipe_with;
use std::path::PathBuf;

/// Runs the command.
pub fn run(a: &PipeArgs) -> Result<()> {
    // Check the mesh extension before the (long) reconstruction.
    let meshes = super::mesh_formats(&a.mesh)?;
    let cad = cad_formats(&a.cad)?;
    let options = read_options(&a.read);
    let bars = crate::progress::Bars::new(a.quiet);
    let mut table = io::read_points_with_progress(&a.input, &options, &bars)?;
    if table.dimension != 3 {
        bail!(
            "{}: a pipe surface needs 3D points (x y z, with nx ny nz normals), got {} columns of coordinates",
            table.source_name,
            table.dimension
        );
    }
    let points = table.take_points::<3>();
    let params = pipe_params(a);
    let pipe = reconstruct_pipe_with(&points, table.normals.as_deref(), &params, &bars)
        .map_err(|e| about_input(e, &table.source_name))?;

    // Render every output in memory first, so that a failure leaves no output at all.
    let mut outputs: Vec<(PathBuf, Vec<u8>)> = Vec::new();
    let mut json = Vec::new();
    io::pipe_json::write_json(
        &pipe,
        io::result_json::JsonOptions::default()
            .with_timings(a.timings)
            .with_per_point(a.per_point),
        &mut json,
    )?;
    outputs.push((a.output.clone(), json));
    if let Some(path) = &a.svg {
        let svg = pipe.figure_svg(&format!("pipe surface: {}", a.input.display()));
        outputs.push((path.clone(), svg.into_bytes()));
    }
    let mut triangles = 0;
    if !meshes.is_empty() {
        let mesh = pipe.mesh(mesh_segments(a))?;
        triangles = mesh.triangles.len();
        let comment = format!(
            "cloudcurve {} pipe r={}",
            env!("CARGO_PKG_VERSION"),
            pipe.radius.value
        );
        for (path, format) in &meshes {
            let mut b = Vec::new();
            format.write(&mut b, &mesh, &comment)?;
            outputs.push((path.clone(), b));
        }
    }
    let spine = pipe.spine.bspline();
    let description = cad_description("pipe spine B-spline", spine, &a.input);
    push_cad_outputs(&mut outputs, &cad, spine, &description)?;
    write_files(&outputs)?;
    if !a.quiet {
        eprintln!(
            "cloudcurve: {} surface points ({}) → radius {:.6} ± {:.6} ({}) → {} spine of length {:.4}, {} control points → surface error mean {:.5}, RMS {:.5}, max {:.5}{} → {}",
            points.len(),
            if pipe.normals_estimated {
                "normals estimated by PCA".to_string()
            } else {
                format!("{} normals flipped", pipe.normals_flipped)
            },
            pipe.radius.value,
            pipe.radius.uncertainty,
            if a.radius.is_some() { "given" } else { "estimated" },
            if pipe.spine.curve.closed { "closed" } else { "open" },
            pipe.spine_length(),
            pipe.spine.curve.params.control_points,
            pipe.surface_error.mean,
            pipe.surface_error.rms,
            pipe.surface_error.max,
            if triangles > 0 {
                format!(" → mesh of {triangles} triangles")
            } else {
                String::new()
            },
            super::written(&outputs)
        );
    }
    Ok(())
}
