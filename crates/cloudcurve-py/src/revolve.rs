//! `cloudcurve.revolve` and `cloudcurve.Revolve`: surfaces of revolution and helical surfaces
//! (the paper's Fig. 1).

use crate::convert::{cloud3, json_to_py, points_array, reals_array};
use crate::curve::Curve;
use crate::errors::{invalid, library_error};
use cloudcurve::io::revolve_json;
use cloudcurve::revolve::{revolve as revolve_points, Kind, Revolve, RevolveParams, REFINE_POINTS};
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use pyo3::types::PyTuple;
use serde_json::Value;
use std::sync::{Arc, OnceLock};

/// The result of :func:`revolve`: the kind, axis, pitch, profile and surface error.
#[pyclass(frozen, module = "cloudcurve", name = "Revolve")]
pub struct PyRevolve {
    result: Arc<Revolve>,
    kind_given: bool,
    document: OnceLock<Value>,
}

impl PyRevolve {
    fn part<'py>(&self, py: Python<'py>, key: &str) -> PyResult<Bound<'py, PyAny>> {
        let doc = self.document.get_or_init(|| {
            revolve_json::to_json(&self.result, self.kind_given, Default::default())
        });
        json_to_py(py, doc.get(key).unwrap_or(&Value::Null))
    }
}

#[pymethods]
impl PyRevolve {
    /// ``"revolution"`` or ``"helical"``.
    #[getter]
    fn kind(&self) -> &'static str {
        self.result.kind.name()
    }

    /// A point of the axis (``z = 0`` of the profile).
    #[getter]
    fn axis_point<'py>(&self, py: Python<'py>) -> Bound<'py, PyAny> {
        reals_array(py, &self.result.axis_point)
    }

    /// Unit direction of the axis.
    #[getter]
    fn axis_direction<'py>(&self, py: Python<'py>) -> Bound<'py, PyAny> {
        reals_array(py, &self.result.axis_direction)
    }

    /// Unit vector perpendicular to the axis: the half-plane of the profile (angle 0).
    #[getter]
    fn reference<'py>(&self, py: Python<'py>) -> Bound<'py, PyAny> {
        reals_array(py, &self.result.reference)
    }

    /// Translation along the axis per radian of right-handed rotation (0 for revolution).
    #[getter]
    fn pitch(&self) -> f64 {
        self.result.pitch
    }

    /// The lead a helical profile is wrapped by (``None`` when unwrapped).
    #[getter]
    fn lead(&self) -> Option<f64> {
        self.result.lead
    }

    /// ``(start, end)`` swept angles of the rebuilt surface.
    #[getter]
    fn sweep(&self) -> (f64, f64) {
        (self.result.sweep[0], self.result.sweep[1])
    }

    /// Angle the points cover about the axis, in degrees.
    #[getter]
    fn angular_coverage_deg(&self) -> f64 {
        self.result.angular_coverage.to_degrees()
    }

    /// The profile curve in the half-plane ``(ρ, z)``.
    #[getter]
    fn profile(&self) -> Curve {
        Curve::from(self.result.profile.bspline().clone())
    }

    /// Whether the profile is closed.
    #[getter]
    fn closed(&self) -> bool {
        self.result.profile.curve.closed
    }

    /// The profile's samples ``(ρ, z)``, shape (S, 2).
    #[getter]
    fn profile_samples<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        points_array(py, &self.result.profile.curve.samples)
    }

    /// Every input point in the half-plane ``(ρ, z)``, shape (N, 2).
    #[getter]
    fn profile_cloud<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        points_array(py, &self.result.profile_cloud)
    }

    /// Each input point's distance to the rebuilt surface.
    #[getter]
    fn surface_distances<'py>(&self, py: Python<'py>) -> Bound<'py, PyAny> {
        reals_array(py, &self.result.surface_distances)
    }

    /// The result's ``surface_error`` object (mean, rms, max, percentiles).
    #[getter]
    fn surface_error<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        self.part(py, "surface_error")
    }

    /// Whether the normals were estimated (none were given).
    #[getter]
    fn normals_estimated(&self) -> bool {
        self.result.normals_estimated
    }

    /// The result's ``diagnostics`` object.
    #[getter]
    fn diagnostics<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        self.part(py, "diagnostics")
    }

    /// The rebuilt surface as ``(vertices (V, 3), faces (F, 3))``.
    #[pyo3(signature = (segments = 96), text_signature = "(self, segments=96)")]
    fn mesh<'py>(&self, py: Python<'py>, segments: usize) -> PyResult<Bound<'py, PyTuple>> {
        let r = Arc::clone(&self.result);
        let mesh = py
            .detach(move || r.mesh(segments))
            .map_err(|e| library_error(py, e))?;
        crate::convert::mesh_tuple(py, &mesh)
    }

    /// The ``cloudcurve-revolve`` JSON document, as ``cloudcurve revolve`` writes it.
    #[pyo3(signature = (timings = false, per_point = false))]
    fn to_json(&self, timings: bool, per_point: bool) -> PyResult<String> {
        let opts = cloudcurve::io::result_json::JsonOptions::default()
            .with_timings(timings)
            .with_per_point(per_point);
        let mut out = Vec::new();
        revolve_json::write_json(&self.result, self.kind_given, opts, &mut out)
            .map_err(|e| PyValueError::new_err(e.to_string()))?;
        String::from_utf8(out).map_err(|e| PyValueError::new_err(e.to_string()))
    }

    fn __repr__(&self) -> String {
        format!(
            "Revolve(kind={:?}, pitch={}, points={}, closed={})",
            self.result.kind.name(),
            self.result.pitch,
            self.result.profile_cloud.len(),
            self.result.profile.curve.closed
        )
    }
}

/// Reconstructs a surface of revolution or a helical surface from points with or without
/// normals (the paper's Fig. 1), as ``cloudcurve revolve`` does: the axis and pitch from the
/// normal lines' linear complex, refined against the positions, and the profile by the curve
/// pipeline in the half-plane through the axis. The GIL is released during the computation.
///
/// Parameters
/// ----------
/// points : array_like, shape (N, 3)
///     Surface points.
/// normals : array_like, shape (N, 3), optional
///     A normal per point (any sign); estimated by local PCA when absent.
/// kind : {"revolution", "helical"}, optional
///     Force the kind (default: decided from the points).
/// refine_points : int
///     Points used to refine the axis and pitch.
/// seed : int
///     Seed of every random choice.
///
/// Returns
/// -------
/// Revolve
///
/// Raises
/// ------
/// ValueError
///     When ``points`` or ``normals`` is not an ``(N, 3)`` array of numbers.
/// CloudcurveError
///     :class:`NotKinematicError` for a plane, a sphere or a free-form surface
///     (``criterion`` names the case), otherwise the subclass of :func:`reconstruct`.
#[pyfunction]
#[pyo3(
    signature = (points, normals = None, *, kind = None, refine_points = REFINE_POINTS, seed = 0),
    text_signature = "(points, normals=None, *, kind=None, refine_points=6000, seed=0)"
)]
pub fn revolve(
    py: Python<'_>,
    points: &Bound<'_, PyAny>,
    normals: Option<&Bound<'_, PyAny>>,
    kind: Option<&str>,
    refine_points: usize,
    seed: u64,
) -> PyResult<PyRevolve> {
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
    let kind_given = kind.is_some();
    let kind = match kind {
        None => None,
        Some("revolution") => Some(Kind::Revolution),
        Some("helical") => Some(Kind::Helical),
        Some(other) => {
            return Err(library_error(
                py,
                invalid("kind", other, "must be \"revolution\" or \"helical\""),
            ))
        }
    };
    let params = RevolveParams::default()
        .with_kind(kind)
        .with_refine_points(refine_points)
        .with_seed(seed);
    let result = py
        .detach(|| revolve_points(&points, normals.as_deref(), &params))
        .map_err(|e| library_error(py, e))?;
    Ok(PyRevolve {
        result: Arc::new(result),
        kind_given,
        document: OnceLock::new(),
    })
}
