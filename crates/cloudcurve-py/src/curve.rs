//! `cloudcurve.Curve`: a B-spline curve in 2D or 3D.

use crate::convert::{
    chunk_points, float_array, points_array, reals_array, shape_text, shaped_array, values,
};
use crate::errors::library_error;
use cloudcurve::bspline::{BSpline, Projector};
use cloudcurve::Point;
use numpy::PyUntypedArrayMethods;
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use pyo3::types::PyTuple;

/// A B-spline of either dimension.
#[derive(Debug, Clone)]
pub enum AnyCurve {
    /// A planar curve.
    D2(BSpline<2>),
    /// A space curve.
    D3(BSpline<3>),
}

/// Runs `$body` with `$c` bound to the curve inside an [`AnyCurve`], whatever its dimension.
macro_rules! with_curve {
    ($curve:expr, $c:ident => $body:expr) => {
        match $curve {
            AnyCurve::D2($c) => $body,
            AnyCurve::D3($c) => $body,
        }
    };
}

/// A non-rational B-spline curve of degree ``p`` in 2D or 3D (Piegl & Tiller, *The NURBS
/// Book*, eq. 3.1): ``C(u) = Σ N_{i,p}(u) P_i`` on the domain ``[t_p, t_n]``.
///
/// Open curves have clamped knots (they start at the first control point and end at the
/// last). Closed curves are stored *wrapped*, in the standard form any B-spline evaluator
/// accepts: the last ``degree`` control points repeat the first ones and the knot intervals
/// repeat with the period. So ``scipy.interpolate.BSpline(c.knots, c.control_points,
/// c.degree)`` is the same curve on the domain, open or closed.
///
/// ``Curve(degree, knots, control_points, closed=False)`` builds one (checked: a bad knot
/// vector or control polygon raises :class:`InvalidParameterError`); reconstructions return
/// theirs as ``Reconstruction.curve``.
#[pyclass(frozen, module = "cloudcurve", name = "Curve")]
pub struct Curve {
    pub(crate) curve: AnyCurve,
}

/// `f(c, u)` for every `u`, the coordinates one point after the other.
fn evaluate_all<const D: usize>(
    c: &BSpline<D>,
    us: &[f64],
    f: impl Fn(&BSpline<D>, f64) -> Point<D>,
) -> Vec<f64> {
    us.iter().flat_map(|&u| f(c, u)).collect()
}

/// The foot of every point of `flat` (runs of `D` coordinates): parameters, feet, distances.
fn project_all<const D: usize>(c: &BSpline<D>, flat: &[f64]) -> (Vec<f64>, Vec<f64>, Vec<f64>) {
    let projector = Projector::new(c);
    let pts: Vec<Point<D>> = chunk_points(flat);
    let mut params = Vec::with_capacity(pts.len());
    let mut feet = Vec::with_capacity(flat.len());
    let mut distances = Vec::with_capacity(pts.len());
    for p in &pts {
        let (u, foot, d) = projector.project(p);
        params.push(u);
        feet.extend_from_slice(&foot);
        distances.push(d);
    }
    (params, feet, distances)
}

impl From<BSpline<2>> for Curve {
    fn from(curve: BSpline<2>) -> Self {
        Curve {
            curve: AnyCurve::D2(curve),
        }
    }
}

impl From<BSpline<3>> for Curve {
    fn from(curve: BSpline<3>) -> Self {
        Curve {
            curve: AnyCurve::D3(curve),
        }
    }
}

impl Curve {
    fn dim(&self) -> usize {
        match self.curve {
            AnyCurve::D2(_) => 2,
            AnyCurve::D3(_) => 3,
        }
    }

    /// `f` at every parameter of `u`, shaped `u.shape + (D,)`, computed without the GIL.
    fn map_parameters<'py>(
        &self,
        py: Python<'py>,
        u: &Bound<'py, PyAny>,
        f2: impl Fn(&BSpline<2>, f64) -> Point<2> + Send,
        f3: impl Fn(&BSpline<3>, f64) -> Point<3> + Send,
    ) -> PyResult<Bound<'py, PyAny>> {
        let arr = float_array(u, "u")?;
        let mut shape = arr.shape().to_vec();
        let us = values(&arr)?;
        shape.push(self.dim());
        let flat = match &self.curve {
            AnyCurve::D2(c) => py.detach(|| evaluate_all(c, &us, f2)),
            AnyCurve::D3(c) => py.detach(|| evaluate_all(c, &us, f3)),
        };
        shaped_array(py, flat, shape)
    }
}

#[pymethods]
impl Curve {
    /// A curve from its degree, knot vector and control points.
    ///
    /// Parameters
    /// ----------
    /// degree : int
    ///     The degree ``p ≥ 1``.
    /// knots : array_like, shape (n + p + 1,)
    ///     Non-decreasing knots with a non-empty domain ``[t_p, t_n]``.
    /// control_points : array_like, shape (n, 2) or (n, 3)
    ///     The control points; for ``closed=True`` in wrapped form (the last ``p`` repeat
    ///     the first ``p``, and the knot intervals are periodic).
    /// closed : bool
    ///     Whether the curve is periodic.
    ///
    /// Raises
    /// ------
    /// InvalidParameterError
    ///     (a :class:`CloudcurveError`) when the representation is invalid (``parameter`` is
    ///     ``degree``, ``knots`` or ``control-points``).
    #[new]
    #[pyo3(signature = (degree, knots, control_points, closed = false))]
    fn new(
        py: Python<'_>,
        degree: usize,
        knots: &Bound<'_, PyAny>,
        control_points: &Bound<'_, PyAny>,
        closed: bool,
    ) -> PyResult<Self> {
        let knots_arr = float_array(knots, "knots")?;
        if knots_arr.ndim() != 1 {
            return Err(PyValueError::new_err(format!(
                "knots must be a 1-dimensional array, got shape {}",
                shape_text(knots_arr.shape())
            )));
        }
        let knots = values(&knots_arr)?;
        let curve = match crate::convert::cloud(control_points, "control_points")? {
            crate::convert::Cloud::D2(cps) => {
                BSpline::new(degree, knots, cps, closed).map(Curve::from)
            }
            crate::convert::Cloud::D3(cps) => {
                BSpline::new(degree, knots, cps, closed).map(Curve::from)
            }
        };
        curve.map_err(|e| library_error(py, e))
    }

    /// The degree ``p``.
    #[getter]
    fn degree(&self) -> usize {
        with_curve!(&self.curve, c => c.degree())
    }

    /// The knot vector, a float64 array of ``n + p + 1`` non-decreasing values.
    #[getter]
    fn knots<'py>(&self, py: Python<'py>) -> Bound<'py, PyAny> {
        with_curve!(&self.curve, c => reals_array(py, c.knots()))
    }

    /// The stored control points, shape ``(n, D)`` (wrapped for a closed curve: the last
    /// ``degree`` repeat the first).
    #[getter]
    fn control_points<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        with_curve!(&self.curve, c => points_array(py, c.control_points()))
    }

    /// Whether the curve is closed (periodic, stored wrapped).
    #[getter]
    fn closed(&self) -> bool {
        with_curve!(&self.curve, c => c.is_closed())
    }

    /// The dimension ``D`` of the points (2 or 3).
    #[getter]
    fn dimension(&self) -> usize {
        self.dim()
    }

    /// The parameter domain ``(t_p, t_n)``.
    #[getter]
    fn domain(&self) -> (f64, f64) {
        with_curve!(&self.curve, c => c.domain())
    }

    /// The points ``C(u)`` (de Boor's algorithm, P&T §3.2), vectorised.
    ///
    /// Parameters
    /// ----------
    /// u : float or array_like
    ///     Curve parameters. Outside the domain they are clamped to it on an open curve and
    ///     wrapped by the period on a closed one; NaN gives NaN.
    ///
    /// Returns
    /// -------
    /// numpy.ndarray
    ///     Shape ``u.shape + (D,)``: ``(D,)`` for a scalar, ``(M, D)`` for ``M`` parameters.
    fn evaluate<'py>(&self, py: Python<'py>, u: &Bound<'py, PyAny>) -> PyResult<Bound<'py, PyAny>> {
        self.map_parameters(py, u, |c, u| c.evaluate(u), |c, u| c.evaluate(u))
    }

    /// Same as :meth:`evaluate`: ``curve(u)``.
    fn __call__<'py>(&self, py: Python<'py>, u: &Bound<'py, PyAny>) -> PyResult<Bound<'py, PyAny>> {
        self.evaluate(py, u)
    }

    /// The derivative of order ``order`` with respect to ``u`` (P&T A3.2), vectorised.
    ///
    /// Parameters
    /// ----------
    /// u : float or array_like
    ///     Curve parameters, clamped or wrapped as in :meth:`evaluate`.
    /// order : int
    ///     ``0`` is :meth:`evaluate`; orders above the degree are zero.
    ///
    /// Returns
    /// -------
    /// numpy.ndarray
    ///     Shape ``u.shape + (D,)``.
    #[pyo3(signature = (u, order = 1))]
    fn derivative<'py>(
        &self,
        py: Python<'py>,
        u: &Bound<'py, PyAny>,
        order: usize,
    ) -> PyResult<Bound<'py, PyAny>> {
        self.map_parameters(
            py,
            u,
            move |c, u| c.derivative(u, order),
            move |c, u| c.derivative(u, order),
        )
    }

    /// ``n`` points at parameters evenly spaced over the domain, both ends included (for a
    /// closed curve the last point is exactly the first), as ``Reconstruction.samples`` are.
    ///
    /// Returns
    /// -------
    /// numpy.ndarray
    ///     Shape ``(n, D)``.
    fn sample<'py>(&self, py: Python<'py>, n: usize) -> PyResult<Bound<'py, PyAny>> {
        with_curve!(&self.curve, c => {
            let pts = py.detach(|| c.sample(n));
            points_array(py, &pts)
        })
    }

    /// The closest point of the curve to each of ``points`` (P&T §6.1: coarse samples, then
    /// Newton's method).
    ///
    /// Parameters
    /// ----------
    /// points : array_like, shape (..., D)
    ///     Query points of the curve's dimension (a single point of shape ``(D,)`` too).
    ///
    /// Returns
    /// -------
    /// (numpy.ndarray, numpy.ndarray, numpy.ndarray)
    ///     ``(u, feet, distances)`` of shapes ``points.shape[:-1]``, ``points.shape`` and
    ///     ``points.shape[:-1]``: the parameter of each foot point (wrapped into
    ///     ``[t_p, t_n)`` on a closed curve), the foot point and its distance.
    fn project<'py>(
        &self,
        py: Python<'py>,
        points: &Bound<'py, PyAny>,
    ) -> PyResult<Bound<'py, PyTuple>> {
        let arr = float_array(points, "points")?;
        let shape = arr.shape().to_vec();
        let d = self.dim();
        if shape.last() != Some(&d) {
            return Err(PyValueError::new_err(format!(
                "points must have shape (..., {d}) for a {d}D curve, got shape {}",
                shape_text(&shape)
            )));
        }
        let flat = values(&arr)?;
        let (params, feet, distances) = match &self.curve {
            AnyCurve::D2(c) => py.detach(|| project_all(c, &flat)),
            AnyCurve::D3(c) => py.detach(|| project_all(c, &flat)),
        };
        let outer = shape[..shape.len() - 1].to_vec();
        PyTuple::new(
            py,
            [
                shaped_array(py, params, outer.clone())?,
                shaped_array(py, feet, shape)?,
                shaped_array(py, distances, outer)?,
            ],
        )
    }

    /// ``Curve(degree=…, control_points=…, dimension=…, closed=…, domain=(…))``.
    fn __repr__(&self) -> String {
        let (a, b) = self.domain();
        with_curve!(&self.curve, c => format!(
            "Curve(degree={}, control_points={}, dimension={}, closed={}, domain=({a:?}, {b:?}))",
            c.degree(),
            c.control_points().len(),
            self.dim(),
            if c.is_closed() { "True" } else { "False" },
        ))
    }
}
