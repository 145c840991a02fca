//! `cloudcurve.generate` and `cloudcurve.Synthetic`: seeded clouds with a known centre curve.

use crate::convert::points_array;
use crate::errors::{invalid, invalid_parameter, library_error};
use cloudcurve::generate::{self as library, GenerateParams, Shape2, Shape3, Synthetic, Thickness};
use pyo3::prelude::*;

/// A synthetic cloud of either dimension.
pub enum AnySynthetic {
    /// A planar cloud.
    D2(Synthetic<2>),
    /// A space cloud (a tube or a pipe surface).
    D3(Synthetic<3>),
}

/// Runs `$body` with `$s` bound to the `&Synthetic<D>` inside an [`AnySynthetic`].
macro_rules! with_synthetic {
    ($syn:expr, $s:ident => $body:expr) => {
        match $syn {
            AnySynthetic::D2($s) => $body,
            AnySynthetic::D3($s) => $body,
        }
    };
}

/// A seeded synthetic cloud with its true centre curve, from :func:`generate`: what
/// ``cloudcurve generate`` writes (the cloud with ``-o``, the centre with ``--truth``).
#[pyclass(frozen, module = "cloudcurve", name = "Synthetic")]
pub struct PySynthetic {
    s: AnySynthetic,
}

#[pymethods]
impl PySynthetic {
    /// The shape's name (``"spiral"``, ``"helix"``, …; ``"pipe-helix"`` for a pipe surface).
    #[getter]
    fn name(&self) -> String {
        with_synthetic!(&self.s, s => s.name.clone())
    }

    /// The dimension of the points (2 or 3).
    #[getter]
    fn dimension(&self) -> usize {
        match self.s {
            AnySynthetic::D2(_) => 2,
            AnySynthetic::D3(_) => 3,
        }
    }

    /// The cloud, in a seeded shuffled order, shape ``(N, D)`` (outliers included, shuffled in).
    #[getter]
    fn points<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        with_synthetic!(&self.s, s => points_array(py, &s.points))
    }

    /// The true centre curve (for a pipe surface: its spine) as a dense polyline with
    /// vertices at equal arc-length steps: 4097 vertices when open, 4096 when closed (the
    /// closing segment implied, the first vertex not repeated). Shape ``(M, D)``.
    #[getter]
    fn truth<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        with_synthetic!(&self.s, s => points_array(py, &s.centre))
    }

    /// Unit normals, one per point, shape ``(N, 3)``, for a pipe surface; ``None`` otherwise.
    #[getter]
    fn normals<'py>(&self, py: Python<'py>) -> PyResult<Option<Bound<'py, PyAny>>> {
        with_synthetic!(&self.s, s => s.normals.as_deref().map(|n| points_array(py, n)).transpose())
    }

    /// Whether the centre curve is closed.
    #[getter]
    fn closed(&self) -> bool {
        with_synthetic!(&self.s, s => s.closed)
    }

    /// Mean half-thickness over arc length (the tube radius in 3D, the pipe radius for a
    /// pipe surface): the scale accuracy is judged by (docs/METHOD.md §5.1).
    #[getter]
    fn mean_half_thickness(&self) -> f64 {
        with_synthetic!(&self.s, s => s.mean_half_thickness)
    }

    /// Largest half-thickness: no point lies further than this from the centre curve (the
    /// outliers of ``generate(..., outliers=f)`` excepted).
    #[getter]
    fn max_half_thickness(&self) -> f64 {
        with_synthetic!(&self.s, s => s.max_half_thickness)
    }

    /// A one-line summary: shape, dimension, points, half-thickness.
    fn __repr__(&self) -> String {
        with_synthetic!(&self.s, s => format!(
            "<cloudcurve.Synthetic {} ({}D, {}): {} points, mean half-thickness {}>",
            s.name,
            self.dimension(),
            if s.closed { "closed" } else { "open" },
            s.points.len(),
            s.mean_half_thickness
        ))
    }
}

/// A seeded synthetic cloud with its known centre curve, as ``cloudcurve generate`` makes
/// it (paper §5, last paragraph; §6, Fig. 17 for pipe surfaces).
///
/// 2D shapes fill the band between the offset curves ``C(t) ± N(t) r(t)`` uniformly by
/// area; 3D shapes fill the tube of radius ``r(t)`` uniformly by volume; ``"pipe"`` puts
/// points with unit normals uniformly *on* a pipe surface around ``spine``. The same
/// arguments give the same points on every platform.
///
/// Parameters
/// ----------
/// shape : str
///     ``"sine"``, ``"spiral"``, ``"arc"``, ``"ellipse"`` (2D), ``"helix"``, ``"trefoil"``,
///     ``"spiral3"`` (3D) or ``"pipe"``.
/// n : int
///     Number of points (``--points``).
/// seed : int
///     Seed of the only random stream.
/// thickness : {"constant", "varying"}
///     Thickness profile along the curve (not for ``"pipe"``).
/// ratio : float
///     Ratio of largest to smallest half-thickness for ``thickness="varying"``.
/// half_thickness : float, optional
///     Mean half-thickness (tube radius in 3D); default: the shape's (0.2 or 0.3).
/// spine : str
///     ``"pipe"`` only: the spine, ``"helix"``, ``"trefoil"`` or ``"spiral3"``.
/// radius : float, optional
///     ``"pipe"`` only: the pipe radius (default: the spine's default tube radius).
/// perturbation : float
///     ``"pipe"`` only: perturbation of positions and normals, a fraction of the radius.
/// random_normal_signs : bool
///     ``"pipe"`` only: flip each normal with probability ½ (unoriented normals).
/// outliers : float
///     Add this fraction of the points again as outliers, uniform over the bounding box, and
///     shuffle them in (``--outliers``; e.g. 0.02; a pipe surface gets a random unit normal
///     for each). ``truth`` and the half-thickness figures describe the curve without them.
///
/// Returns
/// -------
/// Synthetic
///     ``points``, ``truth`` (the centre polyline), ``normals`` (pipe only), ``closed``
///     and the half-thickness figures.
///
/// Raises
/// ------
/// InvalidParameterError
///     (a :class:`CloudcurveError`) for an unknown shape or a parameter out of range (a
///     thickness for which the band would overlap itself, say), with the message the command
///     line prints.
#[pyfunction]
#[pyo3(
    signature = (
        shape, n = 1000, seed = 1, *, thickness = "constant".to_string(), ratio = 3.0,
        half_thickness = None, spine = "helix".to_string(), radius = None, perturbation = 0.02,
        random_normal_signs = false, outliers = 0.0
    ),
    text_signature = "(shape, n=1000, seed=1, *, thickness='constant', ratio=3.0, \
        half_thickness=None, spine='helix', radius=None, perturbation=0.02, \
        random_normal_signs=False, outliers=0.0)"
)]
pub fn generate(
    py: Python<'_>,
    shape: String,
    n: usize,
    seed: u64,
    thickness: String,
    ratio: f64,
    half_thickness: Option<f64>,
    spine: String,
    radius: Option<f64>,
    perturbation: f64,
    random_normal_signs: bool,
    outliers: f64,
) -> PyResult<PySynthetic> {
    let thickness = match thickness.as_str() {
        "constant" => Thickness::Constant,
        "varying" => Thickness::Varying { ratio },
        other => {
            return Err(library_error(
                py,
                invalid(
                    "thickness",
                    format!("{other:?}"),
                    "expected constant or varying",
                ),
            ))
        }
    };
    let mut params = GenerateParams::default()
        .with_points(n)
        .with_seed(seed)
        .with_thickness(thickness);
    params.half_thickness = half_thickness;
    let made = if shape.eq_ignore_ascii_case("pipe") {
        let spine: Shape3 = spine.parse().map_err(|e| library_error(py, e))?;
        let radius = radius.unwrap_or(spine.default_half_thickness());
        py.detach(|| {
            library::pipe_surface(spine, n, radius, perturbation, random_normal_signs, seed)
        })
        .map(AnySynthetic::D3)
    } else if let Ok(s) = shape.parse::<Shape2>() {
        py.detach(|| library::curve2(s, &params))
            .map(AnySynthetic::D2)
    } else if let Ok(s) = shape.parse::<Shape3>() {
        py.detach(|| library::tube3(s, &params))
            .map(AnySynthetic::D3)
    } else {
        // The command line's own message (crates/cloudcurve-cli/src/commands/generate.rs).
        let expected =
            "expected one of sine, spiral, arc, ellipse (2D), helix, trefoil, spiral3 (3D) or pipe";
        return Err(invalid_parameter(
            py,
            format!("unknown shape {shape:?}: {expected}"),
            "shape",
            &format!("{shape:?}"),
            expected,
        ));
    };
    let mut s = made.map_err(|e| library_error(py, e))?;
    // As the command line's `--outliers`, except that a negative fraction is refused too
    // rather than ignored (0 adds nothing and keeps the order).
    if outliers != 0.0 {
        with_synthetic!(&mut s, s => s.add_outliers(outliers, seed))
            .map_err(|e| library_error(py, e))?;
    }
    Ok(PySynthetic { s })
}
