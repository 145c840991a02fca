//! `cloudcurve revolve`: surfaces of revolution and helical surfaces (the paper's Fig. 1).

use super::{about_input, cad_formats, cad_header_timestamp, push_cad_outputs, write_files};
use crate::args::RevolveArgs;
use crate::resolve::{read_options, revolve_params, DEFAULT_REVOLVE_SEGMENTS};
use anyhow::{bail, Result};
use cloudcurve::bspline::BSpline;
use cloudcurve::io::{self, CadHeader, SweptProfile};
use cloudcurve::revolve::{revolve_with, Kind, Revolve};
use std::path::PathBuf;

/// The formats of the `--cad` surface files, checked before any work.
fn surface_formats(paths: &[PathBuf]) -> Result<Vec<(PathBuf, bool)>> {
    paths
        .iter()
        .map(|p| {
            let ext = p
                .extension()
                .map(|e| e.to_string_lossy().to_ascii_lowercase())
                .unwrap_or_default();
            match ext.as_str() {
                "igs" | "iges" => Ok((p.clone(), true)),
                "step" | "stp" => Ok((p.clone(), false)),
                _ => bail!(
                    "--cad {}: a surface is written as IGES (.igs, .iges) or STEP (.step, .stp); \
                     for the profile curve alone use --profile-cad (also .dxf)",
                    p.display()
                ),
            }
        })
        .collect()
}

/// The profile placed in its half-plane in space: `axis point + ρ · reference + z · direction`
/// applied to its control points (an affine map, so the curve is the same curve).
fn profile_in_space(r: &Revolve) -> Result<BSpline<3>> {
    let c = r.profile.bspline();
    let cps = c
        .control_points()
        .iter()
        .map(|p| {
            std::array::from_fn(|k| {
                r.axis_point[k] + p[0] * r.reference[k] + p[1] * r.axis_direction[k]
            })
        })
        .collect();
    Ok(BSpline::new(
        c.degree(),
        c.knots().to_vec(),
        cps,
        c.is_closed(),
    )?)
}

/// The swept surface of the result, for the CAD writers.
fn swept(r: &Revolve) -> SweptProfile {
    SweptProfile {
        axis_point: r.axis_point,
        axis_direction: r.axis_direction,
        reference: r.reference,
        pitch: r.pitch,
        start_angle: r.sweep[0],
        end_angle: r.sweep[1],
        profile: r.profile.bspline().clone(),
    }
}

/// Runs the command.
pub fn run(a: &RevolveArgs) -> Result<()> {
    let meshes = super::mesh_formats(&a.mesh)?;
    let surfaces = surface_formats(&a.cad)?;
    let profile_cad = cad_formats(&a.profile_cad)?;
    let options = read_options(&a.read);
    let bars = crate::progress::Bars::new(a.quiet);
    let mut table = io::read_points_with_progress(&a.input, &options, &bars)?;
    if table.dimension != 3 {
        bail!(
            "{}: a surface needs 3D points (x y z, with nx ny nz normals), got {} columns of coordinates",
            table.source_name,
            table.dimension
        );
    }
    let points = table.take_points::<3>();
    let params = revolve_params(a);
    let r = revolve_with(&points, table.normals.as_deref(), &params, &bars)
        .map_err(|e| about_input(e, &table.source_name))?;

    // Render every output in memory first, so that a failure leaves no output at all.
    let mut outputs: Vec<(PathBuf, Vec<u8>)> = Vec::new();
    let mut json = Vec::new();
    io::revolve_json::write_json(
        &r,
        a.kind.is_some(),
        io::result_json::JsonOptions::default()
            .with_timings(a.timings)
            .with_per_point(a.per_point),
        &mut json,
    )?;
    outputs.push((a.output.clone(), json));
    if let Some(path) = &a.svg {
        let svg = r.figure_svg(&a.input.display().to_string());
        outputs.push((path.clone(), svg.into_bytes()));
    }
    let mut triangles = 0;
    if !meshes.is_empty() {
        let mesh = r.mesh(a.segments.unwrap_or(DEFAULT_REVOLVE_SEGMENTS))?;
        triangles = mesh.triangles.len();
        let comment = format!(
            "cloudcurve {} revolve {} pitch={}",
            env!("CARGO_PKG_VERSION"),
            r.kind.name(),
            r.pitch
        );
        for (path, format) in &meshes {
            let mut b = Vec::new();
            format.write(&mut b, &mesh, &comment)?;
            outputs.push((path.clone(), b));
        }
    }
    let timestamp = cad_header_timestamp()?;
    let description = format!(
        "{} from {} by cloudcurve revolve",
        match r.kind {
            Kind::Revolution => "surface of revolution",
            Kind::Helical => "helical surface",
        },
        a.input.display()
    );
    let surface = swept(&r);
    for (path, iges) in &surfaces {
        let name = path
            .file_name()
            .map(|n| n.to_string_lossy().into_owned())
            .unwrap_or_default();
        let header = CadHeader::new(&name)
            .with_description(&description)
            .with_timestamp(timestamp);
        let mut b = Vec::new();
        if *iges {
            io::write_swept_iges(&mut b, &surface, &header)?;
        } else {
            io::write_swept_step(&mut b, &surface, &header)?;
        }
        outputs.push((path.clone(), b));
    }
    if !profile_cad.is_empty() {
        let profile = profile_in_space(&r)?;
        let description = format!("profile of the {description}");
        push_cad_outputs(&mut outputs, &profile_cad, &profile, &description)?;
    }
    write_files(&outputs)?;
    if !a.quiet {
        eprintln!(
            "cloudcurve: {} surface points ({}) → {} about the axis through ({:.5}, {:.5}, {:.5}) along ({:.5}, {:.5}, {:.5}){} → {} profile, {} control points → surface error mean {:.5}, RMS {:.5}, max {:.5}{} → {}",
            points.len(),
            if r.normals_estimated { "normals estimated by PCA" } else { "normals given" },
            match r.kind {
                Kind::Revolution => "surface of revolution",
                Kind::Helical => "helical surface",
            },
            r.axis_point[0],
            r.axis_point[1],
            r.axis_point[2],
            r.axis_direction[0],
            r.axis_direction[1],
            r.axis_direction[2],
            if r.kind == Kind::Helical {
                format!(", pitch {:.6} per radian", r.pitch)
            } else {
                String::new()
            },
            if r.profile.curve.closed { "closed" } else { "open" },
            r.profile.curve.params.control_points,
            r.surface_error.mean,
            r.surface_error.rms,
            r.surface_error.max,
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
