//! `cloudcurve.pipe` and `cloudcurve.Pipe`: pipe-surface reconstruction (paper §6).

use crate::convert::{cloud3, json_to_py, points_array, reals_array};
use crate::curve::Curve;
use crate::errors::library_error;
use crate::reconstruction::{AnyRec, PyReconstruction};
use cloudcurve::io::pipe_json;
use cloudcurve::pipe::{reconstruct_pipe, Pipe, PipeParams, DEFAULT_MESH_SEGMENTS};
use pyo3::exceptions::{PyRuntimeError, PyValueError};
use pyo3::prelude::*;
use pyo3::types::PyTuple;
use serde_json::Value;
use std::sync::{Arc, OnceLock};

/// The result of :func:`pipe`: the radius, the spine curve, the distance of every input
/// point to the rebuilt pipe, the criteria checked and the diagnostics (paper §6, Fig. 17).
///
/// Array properties return new NumPy arrays; ``to_json()`` gives the document
/// ``cloudcurve pipe`` writes.
#[pyclass(frozen, module = "cloudcurve", name = "Pipe")]
pub struct PyPipe {
    pipe: Arc<Pipe>,
    /// The small parts of the result document (`radius`, `surface_error`, `parameters`,
    /// `diagnostics`), built on first use.
    summary: OnceLock<Value>,
}

impl PyPipe {
    /// The part `key` of the result document.
    fn part<'py>(&self, py: Python<'py>, key: &str) -> PyResult<Bound<'py, PyAny>> {
        let summary = self.summary.get_or_init(|| {
            let mut doc = pipe_json::to_json(&self.pipe, Default::default());
            let mut keep = serde_json::Map::new();
            for k in ["radius", "surface_error", "parameters", "diagnostics"] {
                if let Some(v) = doc.get_mut(k) {
                    keep.insert(k.to_string(), v.take());
                }
            }
            Value::Object(keep)
        });
        json_to_py(py, summary.get(key).unwrap_or(&Value::Null))
    }
}

#[pymethods]
impl PyPipe {
    /// The pipe radius: the given one, or the least-squares radius about the fitted spine.
    #[getter]
    fn radius(&self) -> f64 {
        self.pipe.radius.value
    }

    /// Standard error of the radius: the standard deviation of the surface points' distances
    /// to the spine over √(points used) (for a given radius, for information).
    #[getter]
    fn radius_uncertainty(&self) -> f64 {
        self.pipe.radius.uncertainty
    }

    /// The result's ``"radius"`` as a ``dict``: ``value``, ``uncertainty``, ``method``,
    /// ``local_estimate`` and ``local_spread`` (the normal-line estimate before the spine
    /// existed), ``local_patches``, ``points_used``.
    #[getter]
    fn radius_estimate<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        self.part(py, "radius")
    }

    /// The spine's reconstruction (a :class:`Reconstruction` of the translated cloud,
    /// Fig. 17(c)–(e)): its curve is the refitted spine, its ``fit_points`` the bin
    /// centroids of the refit. Its input is ``translated``, one point per surface point in
    /// input order, so its ``thin_indices``, ``ordered_indices`` and ``outlier_indices`` name
    /// surface points.
    #[getter]
    fn spine(&self) -> PyReconstruction {
        PyReconstruction {
            rec: AnyRec::Spine(Arc::clone(&self.pipe)),
        }
    }

    /// The spine curve (``spine.curve``).
    #[getter]
    fn curve(&self) -> Curve {
        Curve::from(self.pipe.spine.bspline().clone())
    }

    /// Whether the spine is closed.
    #[getter]
    fn closed(&self) -> bool {
        self.pipe.spine.curve.closed
    }

    /// Length of the spine (of its samples as a polyline).
    #[getter]
    fn spine_length(&self) -> f64 {
        self.pipe.spine_length()
    }

    /// Number of input surface points.
    #[getter]
    fn input_points(&self) -> usize {
        self.pipe.spine.cloud.input_points
    }

    /// ``|dist(Pᵢ, spine) − r|`` for every input point, in input order, shape ``(N,)``: the
    /// distance to the rebuilt pipe surface.
    #[getter]
    fn surface_distances<'py>(&self, py: Python<'py>) -> Bound<'py, PyAny> {
        reals_array(py, &self.pipe.surface_distances)
    }

    /// The result's ``"surface_error"`` as a ``dict``: ``mean``, ``rms``, ``max``,
    /// ``percentiles`` and the same divided by the radius (``relative_to_radius``).
    #[getter]
    fn surface_error<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        self.part(py, "surface_error")
    }

    /// The surface points moved by ``r`` along their normals onto the axis (Fig. 17(c)), in
    /// input order, shape ``(N, 3)``.
    #[getter]
    fn translated<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        points_array(py, &self.pipe.translated)
    }

    /// The unit normals used, oriented towards the spine, in input order, shape ``(N, 3)``.
    #[getter]
    fn normals<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        points_array(py, &self.pipe.normals)
    }

    /// Whether the normals were estimated by local PCA (none were given).
    #[getter]
    fn normals_estimated(&self) -> bool {
        self.pipe.normals_estimated
    }

    /// How many given (or estimated) normals pointed away from the spine and were flipped.
    #[getter]
    fn normals_flipped(&self) -> usize {
        self.pipe.normals_flipped
    }

    /// Every "is this a pipe?" criterion checked, as a list of ``dict`` (``name``,
    /// ``value``, ``threshold``, ``kind`` = ``"min"``/``"max"``, ``passed``).
    #[getter]
    fn criteria<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        let v = serde_json::to_value(&self.pipe.criteria)
            .map_err(|e| PyRuntimeError::new_err(e.to_string()))?;
        json_to_py(py, &v)
    }

    /// The result's ``"parameters"`` as a ``dict``: the spine pipeline's parameters plus
    /// ``pipe`` (``radius_given``, ``rounds``, ``patch_neighbours``, ``normal_neighbours``).
    #[getter]
    fn params<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        self.part(py, "parameters")
    }

    /// The result's ``"diagnostics"`` as a ``dict``: the spine pipeline's diagnostics plus
    /// ``pipe`` (normals estimated and flipped, the criteria, the spine refinement, the
    /// pipeline's own number of control points).
    #[getter]
    fn diagnostics<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        self.part(py, "diagnostics")
    }

    /// The rebuilt pipe (Fig. 17(f)) as a triangle mesh on rotation-minimising frames:
    /// ``segments`` vertices per ring, 8 rings per control point of the spine (64 to 2000);
    /// a closed spine gives a closed tube, an open one flat end caps.
    ///
    /// Parameters
    /// ----------
    /// segments : int
    ///     Vertices per cross-section (≥ 3), as ``cloudcurve pipe --segments`` (default 32,
    ///     the library's ``DEFAULT_MESH_SEGMENTS``).
    ///
    /// Returns
    /// -------
    /// (numpy.ndarray, numpy.ndarray)
    ///     ``(vertices, faces)``: float64 ``(V, 3)`` and int64 ``(F, 3)`` vertex indices,
    ///     counter-clockwise seen from outside.
    #[pyo3(
        signature = (segments = DEFAULT_MESH_SEGMENTS),
        text_signature = "(self, segments=32)"
    )]
    fn mesh<'py>(&self, py: Python<'py>, segments: usize) -> PyResult<Bound<'py, PyTuple>> {
        let pipe = Arc::clone(&self.pipe);
        let mesh = py
            .detach(move || pipe.mesh(segments))
            .map_err(|e| library_error(py, e))?;
        crate::convert::mesh_tuple(py, &mesh)
    }

    /// The ``cloudcurve-result`` document of a pipe (docs/METHOD.md §4.4), byte for byte what
    /// ``cloudcurve pipe`` writes: the spine pipeline's fields with ``curve`` and
    /// ``samples`` under ``"spine"``, plus ``"kind": "pipe"``, ``"radius"`` and
    /// ``"surface_error"``.
    ///
    /// Parameters
    /// ----------
    /// timings : bool
    ///     Add ``"timings_ms"`` (the output then differs between runs).
    /// per_point : bool
    ///     Add ``"thin_points"`` and ``"thin_indices"`` (as ``--per-point`` does).
    #[pyo3(signature = (timings = false, per_point = false))]
    fn to_json(&self, timings: bool, per_point: bool) -> PyResult<String> {
        let opts = cloudcurve::io::result_json::JsonOptions::default()
            .with_timings(timings)
            .with_per_point(per_point);
        let mut out = Vec::new();
        pipe_json::write_json(&self.pipe, opts, &mut out)
            .map_err(|e| PyRuntimeError::new_err(e.to_string()))?;
        String::from_utf8(out).map_err(|e| PyRuntimeError::new_err(e.to_string()))
    }

    /// A one-line summary: radius, spine, surface error.
    fn __repr__(&self) -> String {
        format!(
            "<cloudcurve.Pipe radius {:.6} ± {:.6}, {} spine of length {:.4}, {} surface points, surface error RMS {:.5}>",
            self.pipe.radius.value,
            self.pipe.radius.uncertainty,
            if self.pipe.spine.curve.closed { "closed" } else { "open" },
            self.pipe.spine_length(),
            self.pipe.spine.cloud.input_points,
            self.pipe.surface_error.rms,
        )
    }
}

// `Pipe.mesh`'s text signature (what `inspect.signature` shows) and the type stub spell the
// default out; this stops the build when the library's default moves away from them.
const _: () = assert!(
    DEFAULT_MESH_SEGMENTS == 32,
    "update the text signature of Pipe.mesh and its stub in __init__.pyi"
);

/// Reconstructs a pipe surface from points on it, with or without normals (paper §6,
/// Fig. 17): its radius, its spine curve and the distance of every point to the rebuilt pipe.
///
/// Normals may point in or out, with any mix of signs (only normal *lines* are used);
/// without normals they are estimated by local PCA. Surfaces that are not pipes (a plane, a
/// sphere, a box) are refused, naming the criterion that failed. The keywords are the flags of
/// ``cloudcurve pipe``. The GIL is released during the computation; the same input and seed
/// give the same result.
///
/// Parameters
/// ----------
/// points : array_like, shape (N, 3)
///     Surface points.
/// normals : array_like, shape (N, 3), optional
///     A normal per point (any length but zero, any sign).
/// radius : float, optional
///     The pipe radius (default: estimated from the normal lines, then refined about the
///     spine).
/// seed : int
///     Seed of every random choice (the spine ordering's start point).
///
/// Returns
/// -------
/// Pipe
///
/// Raises
/// ------
/// ValueError
///     When ``points`` or ``normals`` is not an ``(N, 3)`` array of numbers, or their
///     lengths differ.
/// CloudcurveError
///     (a ``ValueError``) with the message the command line prints: a
///     :class:`NotAPipeError` for a surface that is not a pipe (``criterion`` names the
///     failed test, ``value``, ``bound`` and ``threshold`` say by how much), otherwise the
///     subclass of :func:`reconstruct` for bad points or parameters.
#[pyfunction]
#[pyo3(
    signature = (points, normals = None, *, radius = None, seed = 0),
    text_signature = "(points, normals=None, *, radius=None, seed=0)"
)]
pub fn pipe(
    py: Python<'_>,
    points: &Bound<'_, PyAny>,
    normals: Option<&Bound<'_, PyAny>>,
    radius: Option<f64>,
    seed: u64,
) -> PyResult<PyPipe> {
    let points = cloud3(points, "points")?;
    let normals = match normals {
        None => None,
        Some(n) => {
            let n = cloud3(n, "normals")?;
            if n.len() != points.len() {
                return Err(PyValueError::new_err(format!(
                    "normals must have one row per point: {} normals for {} points",
                    n.len(),
                    points.len()
                )));
            }
            Some(n)
        }
    };
    let params = PipeParams::default().with_radius(radius).with_seed(seed);
    let result = py
        .detach(|| reconstruct_pipe(&points, normals.as_deref(), &params))
        .map_err(|e| library_error(py, e))?;
    Ok(PyPipe {
        pipe: Arc::new(result),
        summary: OnceLock::new(),
    })
}
