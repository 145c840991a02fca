//! `cloudcurve generate`.

use super::write_files;
use crate::args::GenerateArgs;
use anyhow::{bail, Result};
use cloudcurve::generate::{self, GenerateParams, Shape2, Shape3, Synthetic, Thickness};
use cloudcurve::io;
use std::path::Path;

/// Runs the command.
pub fn run(a: &GenerateArgs) -> Result<()> {
    let thickness = match a.thickness.as_str() {
        "constant" => Thickness::Constant,
        _ => Thickness::Varying { ratio: a.ratio },
    };
    let mut params = GenerateParams::default()
        .with_points(a.points)
        .with_seed(a.seed)
        .with_thickness(thickness);
    if let Some(h) = a.half_thickness {
        params = params.with_half_thickness(h);
    }
    if a.shape.eq_ignore_ascii_case("pipe") {
        let spine: Shape3 = a.spine.parse()?;
        let radius = a.radius.unwrap_or(spine.default_half_thickness());
        let s = generate::pipe_surface(
            spine,
            a.points,
            radius,
            a.perturbation,
            a.random_normal_signs,
            a.seed,
        )?;
        return write_pipe(a, &with_outliers(a, s)?);
    }
    if a.shape.eq_ignore_ascii_case("surface") {
        return write_surface(a);
    }
    if let Ok(shape) = a.shape.parse::<Shape2>() {
        write(a, &with_outliers(a, generate::curve2(shape, &params)?)?)
    } else if let Ok(shape) = a.shape.parse::<Shape3>() {
        write(a, &with_outliers(a, generate::tube3(shape, &params)?)?)
    } else {
        bail!(
            "unknown shape {:?}: expected one of sine, spiral, arc, ellipse (2D), helix, trefoil, spiral3 (3D) or pipe",
            a.shape
        )
    }
}

/// Adds `--outliers` (a fraction of the points, uniform over the bounding box).
fn with_outliers<const D: usize>(a: &GenerateArgs, mut s: Synthetic<D>) -> Result<Synthetic<D>> {
    if a.outliers > 0.0 || a.outliers.is_nan() {
        s.add_outliers(a.outliers, a.seed)?;
    }
    Ok(s)
}

fn is_ply(path: &Path) -> bool {
    path.extension()
        .and_then(|e| e.to_str())
        .is_some_and(|e| e.eq_ignore_ascii_case("ply"))
}

/// Points as ASCII PLY (for a `.ply` path) or as XYZ text.
fn encode_points<const D: usize>(path: &Path, pts: &[[f64; D]], comment: &str) -> Result<Vec<u8>> {
    let mut b = Vec::new();
    if is_ply(path) {
        io::write_points_ply(&mut b, pts, comment)?;
    } else {
        io::write_points_xyz(&mut b, pts)?;
    }
    Ok(b)
}

/// Writes the cloud and, when `--truth` is given, the true centre curve, all or nothing.
fn write_with_truth<const D: usize>(
    a: &GenerateArgs,
    cloud: Vec<u8>,
    centre: &[[f64; D]],
    comment: &str,
) -> Result<()> {
    let mut outputs = vec![(a.output.clone(), cloud)];
    if let Some(p) = &a.truth {
        outputs.push((p.clone(), encode_points(p, centre, comment)?));
    }
    write_files(&outputs)
}

fn write<const D: usize>(a: &GenerateArgs, s: &Synthetic<D>) -> Result<()> {
    let comment = format!(
        "cloudcurve generate {} n={} seed={} mean half-thickness={}",
        s.name,
        s.points.len(),
        a.seed,
        s.mean_half_thickness
    );
    let cloud = encode_points(&a.output, &s.points, &comment)?;
    write_with_truth(a, cloud, &s.centre, &comment)?;
    if a.quiet {
        return Ok(());
    }
    eprintln!(
        "cloudcurve: wrote {} points of {} ({}, mean half-thickness {:.4}) to {}",
        s.points.len(),
        s.name,
        if s.closed { "closed" } else { "open" },
        s.mean_half_thickness,
        a.output.display()
    );
    Ok(())
}

/// Points with normals: 6 text columns `x y z nx ny nz`, or ASCII PLY with `nx ny nz`.
fn encode_oriented(path: &Path, s: &Synthetic<3>, comment: &str) -> Result<Vec<u8>> {
    use std::io::Write;
    let normals = s.normals.as_deref().unwrap_or_default();
    let mut b = Vec::new();
    if is_ply(path) {
        writeln!(b, "ply\nformat ascii 1.0")?;
        for line in comment.lines() {
            writeln!(b, "comment {line}")?;
        }
        writeln!(b, "element vertex {}", s.points.len())?;
        for c in ["x", "y", "z", "nx", "ny", "nz"] {
            writeln!(b, "property double {c}")?;
        }
        writeln!(b, "end_header")?;
    }
    for (p, n) in s.points.iter().zip(normals) {
        writeln!(
            b,
            "{:?} {:?} {:?} {:?} {:?} {:?}",
            p[0], p[1], p[2], n[0], n[1], n[2]
        )?;
    }
    Ok(b)
}

fn write_pipe(a: &GenerateArgs, s: &Synthetic<3>) -> Result<()> {
    let comment = format!(
        "cloudcurve generate pipe --spine {} n={} seed={} radius={} perturbation={} random-normal-signs={}",
        a.spine,
        s.points.len(),
        a.seed,
        s.mean_half_thickness,
        a.perturbation,
        a.random_normal_signs
    );
    let cloud = encode_oriented(&a.output, s, &comment)?;
    write_with_truth(a, cloud, &s.centre, &comment)?;
    if a.quiet {
        return Ok(());
    }
    eprintln!(
        "cloudcurve: wrote {} points with normals of {} ({}, radius {:.4}) to {}",
        s.points.len(),
        s.name,
        if s.closed { "closed" } else { "open" },
        s.mean_half_thickness,
        a.output.display()
    );
    Ok(())
}

/// `generate surface`: a kinematic surface with normals; the truth written with `--truth` is
/// the profile placed in its half-plane in space.
fn write_surface(a: &GenerateArgs) -> Result<()> {
    use cloudcurve::generate::kinematic::{kinematic_surface, KinematicParams, KinematicShape};
    let Some(shape) = KinematicShape::from_name(&a.surface.to_ascii_lowercase()) else {
        bail!(
            "--surface {:?}: expected one of vase, bottle, bowl, torus, goblet, screw, spring",
            a.surface
        );
    };
    let params = KinematicParams::default()
        .with_points(a.points)
        .with_noise(a.noise)
        .with_normal_noise(a.normal_noise)
        .with_coverage_deg(a.coverage)
        .with_seed(a.seed);
    let k = kinematic_surface(shape, &params)?;
    let centre: Vec<[f64; 3]> = k
        .profile
        .iter()
        .map(|p| {
            std::array::from_fn(|i| {
                k.axis_point[i] + p[0] * k.reference[i] + p[1] * k.axis_direction[i]
            })
        })
        .collect();
    let s = Synthetic {
        name: k.name.clone(),
        points: k.points,
        centre,
        closed: k.closed,
        mean_half_thickness: k.noise,
        max_half_thickness: k.noise,
        normals: Some(k.normals),
    };
    let comment = format!(
        "cloudcurve generate surface --surface {} n={} seed={} coverage={} noise={} normal-noise={} axis-point={:?} axis-direction={:?} pitch={}",
        shape.name(),
        s.points.len(),
        a.seed,
        a.coverage,
        a.noise,
        a.normal_noise,
        k.axis_point,
        k.axis_direction,
        k.pitch
    );
    let cloud = encode_oriented(&a.output, &s, &comment)?;
    write_with_truth(a, cloud, &s.centre, &comment)?;
    if !a.quiet {
        eprintln!(
            "cloudcurve: wrote {} points with normals of {} ({}, pitch {:.6}) to {}",
            s.points.len(),
            s.name,
            if k.pitch == 0.0 {
                "surface of revolution"
            } else {
                "helical surface"
            },
            k.pitch,
            a.output.display()
        );
    }
    Ok(())
}
