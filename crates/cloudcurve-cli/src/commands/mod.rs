//! One module per subcommand.

pub mod generate;
pub mod graph;
pub mod pipe;
pub mod reconstruct;
pub mod revolve;

use anyhow::Result;
use cloudcurve::bspline::BSpline;
use cloudcurve::io::{CadHeader, CurveFormat};
use std::path::{Path, PathBuf};

/// Writes every output of a run atomically and all-or-nothing: when one cannot be written,
/// none is ([`cloudcurve::io::write_files_atomic`]); the
/// library's error names the path.
pub fn write_files(outputs: &[(PathBuf, Vec<u8>)]) -> Result<()> {
    Ok(cloudcurve::io::write_files_atomic(outputs)?)
}

/// The paths of `outputs`, comma-separated, for the summary line.
pub fn written(outputs: &[(PathBuf, Vec<u8>)]) -> String {
    outputs
        .iter()
        .map(|(p, _)| p.display().to_string())
        .collect::<Vec<_>>()
        .join(", ")
}

/// A library error about the points of `source_name`, prefixed with the file name so the
/// message says which input it is about; parameter errors name the parameter instead and
/// are left as they are.
pub fn about_input(err: cloudcurve::Error, source_name: &str) -> anyhow::Error {
    match err {
        cloudcurve::Error::InvalidParameter { .. } => err.into(),
        err => anyhow::Error::new(err).context(source_name.to_owned()),
    }
}

/// The format of every `--mesh` path, checked before any work is done.
pub fn mesh_formats(paths: &[PathBuf]) -> Result<Vec<(PathBuf, cloudcurve::io::MeshFormat)>> {
    paths
        .iter()
        .map(|p| Ok((p.clone(), cloudcurve::io::MeshFormat::from_path(p)?)))
        .collect()
}

/// The format of every `--cad` path, checked before any work is done.
pub fn cad_formats(paths: &[PathBuf]) -> Result<Vec<(PathBuf, CurveFormat)>> {
    paths
        .iter()
        .map(|p| Ok((p.clone(), CurveFormat::from_path(p)?)))
        .collect()
}

/// Renders `curve` in each `--cad` format into `outputs`. The files name themselves and
/// say what they hold; their date is `SOURCE_DATE_EPOCH` when that is set (seconds since
/// 1970, the reproducible-builds convention; another value is an error), else the epoch
/// itself, so that the same input gives the same bytes.
pub fn push_cad_outputs<const D: usize>(
    outputs: &mut Vec<(PathBuf, Vec<u8>)>,
    cad: &[(PathBuf, CurveFormat)],
    curve: &BSpline<D>,
    description: &str,
) -> Result<()> {
    let timestamp = cad_header_timestamp()?;
    for (path, format) in cad {
        let name = path
            .file_name()
            .map(|n| n.to_string_lossy().into_owned())
            .unwrap_or_default();
        let header = CadHeader::new(&name)
            .with_description(description)
            .with_timestamp(timestamp);
        let mut bytes = Vec::new();
        format.write(&mut bytes, curve, &header)?;
        outputs.push((path.clone(), bytes));
    }
    Ok(())
}

/// The date of the CAD headers: `SOURCE_DATE_EPOCH` when that is set (seconds since 1970,
/// the reproducible-builds convention; another value is an error), else `None` (the epoch
/// itself).
pub fn cad_header_timestamp() -> Result<Option<i64>> {
    match std::env::var("SOURCE_DATE_EPOCH") {
        Ok(s) => Ok(Some(s.trim().parse::<i64>().map_err(|_| {
            anyhow::anyhow!("SOURCE_DATE_EPOCH = {s:?} is not a whole number of seconds since 1970")
        })?)),
        Err(_) => Ok(None),
    }
}

/// What a CAD file's header says it holds, without commas (IGES would need to replace
/// them): `"cloudcurve 0.1.0: open 2D B-spline of degree 2 with 12 control points from
/// scan.xyz"`.
pub fn cad_description<const D: usize>(what: &str, curve: &BSpline<D>, input: &Path) -> String {
    format!(
        "cloudcurve {}: {} {} {what} of degree {} with {} control points from {}",
        env!("CARGO_PKG_VERSION"),
        if curve.is_closed() { "closed" } else { "open" },
        if D == 2 { "2D" } else { "3D" },
        curve.degree(),
        curve.control_points().len(),
        input.display()
    )
}
