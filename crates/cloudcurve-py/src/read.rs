//! `cloudcurve.read_points`: the library's point readers (text, PLY, LAS/LAZ) from Python.

use std::path::PathBuf;

use cloudcurve::io::{read_points_with, ReadErrorKind, ReadOptions};
use pyo3::exceptions::{PyFileNotFoundError, PyIsADirectoryError, PyOSError};
use pyo3::prelude::*;

use crate::convert::shaped_array;
use crate::errors::library_error;

/// Reads a point file as the command line does.
///
/// Text (``.xyz``, ``.txt``, ``.csv``, ``.asc``, ``.pts``: 2, 3 or 6 columns), PLY (ASCII or
/// binary, ``x y [z] [nx ny nz]``) and LAS/LAZ (``.las``, ``.laz``: LAS 1.0–1.4, the file's
/// scale and offset applied), format by extension.
///
/// Parameters
/// ----------
/// path : str or os.PathLike
///     The file.
/// classes : sequence of int, optional
///     LAS/LAZ only: keep the points of these ASPRS classes (``[14]``: wire conductors);
///     default every point (``--class``).
/// max_points : int, optional
///     Refuse files with more points than this (``--max-points``; default 50,000,000).
///
/// Returns
/// -------
/// tuple of (numpy.ndarray, numpy.ndarray or None)
///     The points, shape ``(n, 2)`` or ``(n, 3)``, and their normals, shape ``(n, 3)``, when
///     the file has them (6 text columns, PLY ``nx ny nz``).
///
/// Raises
/// ------
/// FileNotFoundError, IsADirectoryError, OSError
///     The file cannot be opened.
/// CloudcurveError
///     With ``kind == "read"``: the content is not a point file of its format (the message
///     names the file and, where there is one, the line, as the command line prints it).
#[pyfunction]
#[pyo3(
    signature = (path, *, classes = None, max_points = None),
    text_signature = "(path, *, classes=None, max_points=None)"
)]
pub fn read_points<'py>(
    py: Python<'py>,
    path: PathBuf,
    classes: Option<Vec<u8>>,
    max_points: Option<usize>,
) -> PyResult<(Bound<'py, PyAny>, Option<Bound<'py, PyAny>>)> {
    let mut options = ReadOptions::default().with_classes(classes);
    if let Some(n) = max_points {
        options = options.with_max_points(n);
    }
    let table = py
        .detach(|| read_points_with(&path, &options))
        .map_err(|e| match &e.kind {
            ReadErrorKind::Open(io) => {
                let message = e.to_string();
                match io.kind() {
                    std::io::ErrorKind::NotFound => PyFileNotFoundError::new_err(message),
                    std::io::ErrorKind::IsADirectory => PyIsADirectoryError::new_err(message),
                    _ => PyOSError::new_err(message),
                }
            }
            ReadErrorKind::IsDirectory => PyIsADirectoryError::new_err(e.to_string()),
            _ => library_error(py, e.into()),
        })?;
    let n = table.len();
    let points = shaped_array(py, table.coords, vec![n, table.dimension])?;
    let normals = match table.normals {
        Some(normals) => Some(shaped_array(
            py,
            normals.into_iter().flatten().collect(),
            vec![n, 3],
        )?),
        None => None,
    };
    Ok((points, normals))
}
