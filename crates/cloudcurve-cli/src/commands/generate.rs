//! `cloudcurve generate`.

use super::write_file;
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
    let params = GenerateParams {
        points: a.points,
        seed: a.seed,
        thickness,
        half_thickness: a.half_thickness,
        ..GenerateParams::default()
    };
    if let Ok(shape) = a.shape.parse::<Shape2>() {
        write(a, &generate::curve2(shape, &params)?)
    } else if let Ok(shape) = a.shape.parse::<Shape3>() {
        write(a, &generate::tube3(shape, &params)?)
    } else {
        bail!(
            "unknown shape {:?}: expected one of sine, spiral, arc, ellipse (2D) or helix, trefoil, spiral3 (3D)",
            a.shape
        )
    }
}

fn is_ply(path: &Path) -> bool {
    path.extension()
        .and_then(|e| e.to_str())
        .is_some_and(|e| e.eq_ignore_ascii_case("ply"))
}

fn write<const D: usize>(a: &GenerateArgs, s: &Synthetic<D>) -> Result<()> {
    let comment = format!(
        "cloudcurve generate {} n={} seed={} mean half-thickness={}",
        s.name,
        s.points.len(),
        a.seed,
        s.mean_half_thickness
    );
    let encode = |path: &Path, pts: &[[f64; D]]| -> Result<Vec<u8>> {
        let mut b = Vec::new();
        if is_ply(path) {
            io::write_points_ply(&mut b, pts, &comment)?;
        } else {
            io::write_points_xyz(&mut b, pts)?;
        }
        Ok(b)
    };
    let cloud = encode(&a.output, &s.points)?;
    let truth = match &a.truth {
        Some(p) => Some((p, encode(p, &s.centre)?)),
        None => None,
    };
    write_file(&a.output, &cloud)?;
    if let Some((p, b)) = truth {
        write_file(p, &b)?;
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
