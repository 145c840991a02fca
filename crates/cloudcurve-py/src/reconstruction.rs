//! `cloudcurve.reconstruct` and `cloudcurve.Reconstruction`: the curve pipeline (paper §2–§5).

use crate::convert::{cloud, index_array, json_to_py, points_array, reals_array, Cloud};
use crate::curve::Curve;
use crate::errors::{invalid, library_error};
use cloudcurve::corners::CornerParams;
use cloudcurve::io::result_json;
use cloudcurve::mls::ThinParams;
use cloudcurve::outliers::OutlierParams;
use cloudcurve::pipe::Pipe;
use cloudcurve::reconstruct::{reconstruct as run_pipeline, ReconstructParams, Reconstruction};
use cloudcurve::{Point, Real};
use pyo3::exceptions::PyRuntimeError;
use pyo3::prelude::*;
use std::sync::Arc;

/// A reconstruction of either dimension, or the spine of a pipe (kept inside its [`Pipe`], so
/// `Pipe.spine` needs no copy).
pub enum AnyRec {
    /// A planar curve.
    D2(Box<Reconstruction<2>>),
    /// A space curve.
    D3(Box<Reconstruction<3>>),
    /// The spine of a pipe surface.
    Spine(Arc<Pipe>),
}

/// Runs `$body` with `$r` bound to the `&Reconstruction<D>` inside an [`AnyRec`].
macro_rules! with_rec {
    ($rec:expr, $r:ident => $body:expr) => {
        match $rec {
            AnyRec::D2(b) => {
                let $r: &Reconstruction<2> = b;
                $body
            }
            AnyRec::D3(b) => {
                let $r: &Reconstruction<3> = b;
                $body
            }
            AnyRec::Spine(p) => {
                let $r: &Reconstruction<3> = &p.spine;
                $body
            }
        }
    };
}

/// The result of :func:`reconstruct`: the fitted curve, every intermediate stage, the
/// parameters used and the diagnostics.
///
/// Every array property returns a new NumPy array (a copy); the object itself is immutable.
/// ``to_json()`` gives the ``cloudcurve-result`` document the command line writes.
///
/// Arrays of points and the input: ``thin_points`` has one row per input point that was not
/// set aside as an outlier, and ``thin_indices`` names that input point; ``ordered_points``
/// come with ``ordered_indices`` (input indices too); ``outlier_indices`` names the points set
/// aside. ``fit_points`` and ``samples`` are new points, not input points. For the spine of a
/// :class:`Pipe` the input is ``Pipe.translated``, one point per surface point in input order,
/// so its indices name surface points.
#[pyclass(frozen, module = "cloudcurve", name = "Reconstruction")]
pub struct PyReconstruction {
    pub(crate) rec: AnyRec,
}

/// `n` parameters evenly spaced over `[a, b]`, the last exactly `b`: where
/// [`cloudcurve::bspline::BSpline::sample`] evaluates.
fn sample_parameters(a: Real, b: Real, n: usize) -> Vec<Real> {
    match n {
        0 => Vec::new(),
        1 => vec![a],
        _ => (0..n)
            .map(|i| {
                if i + 1 == n {
                    b
                } else {
                    a + (b - a) * i as Real / (n - 1) as Real
                }
            })
            .collect(),
    }
}

/// The dimension `D` of a reconstruction.
fn dim_of<const D: usize>(_: &Reconstruction<D>) -> usize {
    D
}

/// The result document as the command line writes it (pretty, trailing newline).
fn json_text<const D: usize>(
    rec: &Reconstruction<D>,
    opts: result_json::JsonOptions,
) -> PyResult<String> {
    let mut out = Vec::new();
    result_json::write_json(rec, opts, &mut out)
        .map_err(|e| PyRuntimeError::new_err(e.to_string()))?;
    String::from_utf8(out).map_err(|e| PyRuntimeError::new_err(e.to_string()))
}

#[pymethods]
impl PyReconstruction {
    /// The dimension of the points (2 or 3).
    #[getter]
    fn dimension(&self) -> usize {
        with_rec!(&self.rec, r => dim_of(r))
    }

    /// Number of input points.
    #[getter]
    fn input_points(&self) -> usize {
        with_rec!(&self.rec, r => r.cloud.input_points)
    }

    /// Whether the curve is closed: detected by the ordering walk (§5) unless
    /// ``closed=True``/``False`` was given.
    #[getter]
    fn closed(&self) -> bool {
        with_rec!(&self.rec, r => r.curve.closed)
    }

    /// The fitted B-spline (§5; Piegl & Tiller §9.4.1) as a :class:`Curve`.
    #[getter]
    fn curve(&self) -> Curve {
        with_rec!(&self.rec, r => Curve::from(r.bspline().clone()))
    }

    /// The curve's degree (``curve.degree``).
    #[getter]
    fn degree(&self) -> usize {
        with_rec!(&self.rec, r => r.bspline().degree())
    }

    /// The curve's knot vector (``curve.knots``), shape ``(n + degree + 1,)``.
    #[getter]
    fn knots<'py>(&self, py: Python<'py>) -> Bound<'py, PyAny> {
        with_rec!(&self.rec, r => reals_array(py, r.bspline().knots()))
    }

    /// The curve's stored control points (``curve.control_points``), shape ``(n, D)``;
    /// wrapped for a closed curve (the last ``degree`` repeat the first).
    #[getter]
    fn control_points<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        with_rec!(&self.rec, r => points_array(py, r.bspline().control_points()))
    }

    /// The curve evaluated at ``samples`` parameters evenly spaced over its domain (both
    /// ends included; for a closed curve the last is the first), shape ``(samples, D)``.
    #[getter]
    fn samples<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        with_rec!(&self.rec, r => points_array(py, &r.curve.samples))
    }

    /// The local half-thickness of the cloud at each of ``samples``, shape ``(samples,)``: the
    /// median distance of the kept points near each sample from the curve, scaled to a band's
    /// half-width (the "radius" of a tube, vessel or wire).
    #[getter]
    fn half_thickness<'py>(&self, py: Python<'py>) -> Bound<'py, PyAny> {
        with_rec!(&self.rec, r => reals_array(py, &r.curve.half_thickness))
    }

    /// The curve parameter of each of ``samples``, shape ``(samples,)``:
    /// ``curve.evaluate(sample_parameters)`` reproduces ``samples``.
    #[getter]
    fn sample_parameters<'py>(&self, py: Python<'py>) -> Bound<'py, PyAny> {
        with_rec!(&self.rec, r => {
            let (a, b) = r.bspline().domain();
            reals_array(py, &sample_parameters(a, b, r.curve.samples.len()))
        })
    }

    /// The thin cloud after the MLS passes (§2–§4), shape ``(T, D)``: one point per input
    /// point that was thinned (every input point but the outliers set aside before
    /// thinning), in input order. Thin point ``j`` is where input point ``thin_indices[j]``
    /// moved; ``T == N`` and ``thin_indices`` is ``arange(N)`` when no point was set aside.
    #[getter]
    fn thin_points<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        with_rec!(&self.rec, r => points_array(py, &r.cloud.thinning.points))
    }

    /// For each of ``thin_points``, the index of its input point, int64, shape ``(T,)``,
    /// ascending (the result's ``"thin_indices"``).
    #[getter]
    fn thin_indices<'py>(&self, py: Python<'py>) -> Bound<'py, PyAny> {
        with_rec!(&self.rec, r => index_array(py, r.cloud.thin_indices().into_iter()))
    }

    /// The input points set aside as scattered outliers before thinning (not in the paper),
    /// as input indices, int64, ascending, shape ``(N - T,)``: every input index missing from
    /// ``thin_indices`` (``diagnostics["outliers"]["rejected_indices"]``). Empty with
    /// ``keep_outliers=True``.
    #[getter]
    fn outlier_indices<'py>(&self, py: Python<'py>) -> Bound<'py, PyAny> {
        with_rec!(&self.rec, r => index_array(py, r.cloud.outliers.rejected.iter().copied()))
    }

    /// The thin points the ordering walk visited, in curve order (§5, Fig. 11), shape
    /// ``(M, D)``; ``ordered_indices`` names their input points. With ``component=k``, only
    /// thin points of that part.
    #[getter]
    fn ordered_points<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        with_rec!(&self.rec, r => points_array(py, &r.curve.ordering.points))
    }

    /// For each of ``ordered_points``, the index of its input point, int64, shape ``(M,)``:
    /// ordered point ``i`` is the thin point of input point ``ordered_indices[i]``, that is
    /// ``thin_points[numpy.searchsorted(thin_indices, ordered_indices)]``.
    #[getter]
    fn ordered_indices<'py>(&self, py: Python<'py>) -> Bound<'py, PyAny> {
        with_rec!(&self.rec, r => index_array(py, r.curve.ordering.indices.iter().copied()))
    }

    /// The points the B-spline was fitted to, in curve order, shape ``(K, D)``: each the mean
    /// of the thin points around one step of the ordering walk (§5); new points, not input
    /// points.
    #[getter]
    fn fit_points<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        with_rec!(&self.rec, r => points_array(py, &r.curve.ordering.fit_points))
    }

    /// The sharp corners the curve keeps, in curve order, as a ``list`` of ``dict``: the
    /// result's ``"corners"`` (``position``, ``angle_deg`` = turning angle in degrees,
    /// ``parameter`` = the curve parameter there, a knot of multiplicity ``degree``). Empty
    /// for a smooth curve.
    #[getter]
    fn corners<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        with_rec!(&self.rec, r => json_to_py(py, &serde_json::Value::Array(result_json::corners_json(&r.curve.corners))))
    }

    /// Every parameter value used, automatic ones included, as a ``dict`` (the result's
    /// ``"parameters"``): ``h0``, ``eps_h``, ``rho0``, ``h_max``, ``adaptive``,
    /// ``neighbourhood``, ``weight``, ``tolerance``, ``max_passes``, ``min_neighbours``,
    /// ``max_neighbours``, ``work_points``, ``h``, ``seed``, ``degree``, ``control_points``,
    /// ``control_points_automatic``, ``fit_tolerance``, ``closed_requested``, ``samples``.
    #[getter]
    fn params<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        with_rec!(&self.rec, r => json_to_py(py, &result_json::parameters(r)))
    }

    /// The result's ``"diagnostics"`` as a ``dict``: ``passes`` (per MLS pass: points moved,
    /// median and largest ``ε*``, median radius ``H``, points whose radius search was capped,
    /// median neighbours), ``spacing``, ``half_thickness_estimate``, ``ordering`` (start,
    /// ordered points, unvisited thin points, closed detected) and ``fit`` (control points,
    /// max/RMS/mean error of the fit points, whether the tolerance was met).
    #[getter]
    fn diagnostics<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        with_rec!(&self.rec, r => json_to_py(py, &result_json::diagnostics(r)))
    }

    /// Wall time of each stage in milliseconds (``thinning``, ``ordering``, ``fit``,
    /// ``diagnostics``); the only part of the result that differs between runs.
    #[getter]
    fn timings<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        with_rec!(&self.rec, r => {
            let v = serde_json::to_value(r.timings)
                .map_err(|e| PyRuntimeError::new_err(e.to_string()))?;
            json_to_py(py, &v)
        })
    }

    /// The ``cloudcurve-result`` JSON document (docs/METHOD.md §4.2), byte for byte what
    /// ``cloudcurve reconstruct`` writes for the same points and parameters (pretty-printed,
    /// with a trailing newline).
    ///
    /// Parameters
    /// ----------
    /// timings : bool
    ///     Add ``"timings_ms"`` (as ``--timings`` does; the output then differs between runs).
    /// per_point : bool
    ///     Add ``"thin_points"`` and ``"thin_indices"``, the arrays with one entry per kept
    ///     input point (as ``--per-point`` does; the properties of the same names hold them
    ///     either way).
    #[pyo3(signature = (timings = false, per_point = false))]
    fn to_json(&self, timings: bool, per_point: bool) -> PyResult<String> {
        let opts = result_json::JsonOptions::default()
            .with_timings(timings)
            .with_per_point(per_point);
        with_rec!(&self.rec, r => json_text(r, opts))
    }

    /// A one-line summary: dimension, open/closed, points, degree, control points.
    fn __repr__(&self) -> String {
        with_rec!(&self.rec, r => format!(
            "<cloudcurve.Reconstruction {}D {} curve: {} input points, {} ordered, degree {}, {} control points>",
            self.dimension(),
            if r.curve.closed { "closed" } else { "open" },
            r.cloud.input_points,
            r.curve.ordering.points.len(),
            r.bspline().degree(),
            r.curve.params.control_points,
        ))
    }
}

/// The pipeline parameters from the keyword arguments of [`reconstruct`], as the command
/// line's `resolve.rs` maps its flags.
#[allow(clippy::too_many_arguments)]
pub(crate) fn params_from_keywords(
    h0: Option<f64>,
    eps_h: Option<f64>,
    rho0: Option<f64>,
    h_max: Option<f64>,
    fixed_h: bool,
    neighbourhood: &str,
    weight: &str,
    tolerance: Option<f64>,
    passes: usize,
    min_neighbours: usize,
    max_neighbours: usize,
    work_points: usize,
    h: Option<f64>,
    degree: usize,
    control_points: Option<usize>,
    fit_tolerance: Option<f64>,
    closed: Option<bool>,
    samples: usize,
    seed: u64,
    component: Option<usize>,
    outliers: OutlierParams,
) -> cloudcurve::Result<ReconstructParams> {
    let thin = ThinParams::default()
        .with_h0(h0)
        .with_eps_h(eps_h)
        .with_rho0(rho0.unwrap_or(ThinParams::default().rho0))
        .with_thick_retry(rho0.is_none())
        .with_h_max(h_max)
        .with_adaptive(!fixed_h)
        .with_neighbourhood(neighbourhood.parse().map_err(|reason: String| {
            invalid("neighbourhood", format!("{neighbourhood:?}"), reason)
        })?)
        .with_weight(
            weight
                .parse()
                .map_err(|reason: String| invalid("weight", format!("{weight:?}"), reason))?,
        )
        .with_tolerance(tolerance)
        .with_max_passes(passes)
        .with_min_neighbours(min_neighbours)
        .with_max_neighbours(max_neighbours)
        .with_work_points(work_points);
    Ok(ReconstructParams::default()
        .with_thin(thin)
        .with_order_h(h)
        .with_seed(seed)
        .with_degree(degree)
        .with_control_points(control_points)
        .with_fit_tolerance(fit_tolerance)
        .with_closed(closed)
        .with_samples(samples)
        .with_component(component)
        .with_outliers(outliers))
}

/// The pipeline on `points`, without the GIL.
fn run<const D: usize>(
    py: Python<'_>,
    points: Vec<Point<D>>,
    params: &ReconstructParams,
) -> PyResult<Reconstruction<D>> {
    py.detach(|| run_pipeline(&points, params))
        .map_err(|e| library_error(py, e))
}

/// Reconstructs a B-spline curve from an unorganized, thick 2D or 3D point cloud (In-Kwon
/// Lee, *Curve reconstruction from unorganized points*, CAGD 17 (2000) 161–177).
///
/// The cloud is thinned by moving least squares with neighbourhoods along its Euclidean
/// minimum spanning tree (§3, Algorithm 1) and a radius grown until the neighbourhood is
/// elongated (§3, Algorithm 2; §4 in 3D), iterated (§3, Fig. 9); the thin cloud is ordered
/// by a walk that detects closed curves (§5, Fig. 11) and a least-squares B-spline is fitted
/// to it (§5; Piegl & Tiller §9.4.1). Every ``None`` is chosen from the cloud and reported in
/// ``Reconstruction.params``. The keywords are the flags of ``cloudcurve reconstruct``, with
/// the same defaults. The GIL is released during the computation; the same points and seed
/// give the same result.
///
/// Parameters
/// ----------
/// points : array_like, shape (N, 2) or (N, 3)
///     The cloud: anything ``numpy.asarray`` turns into numbers (lists, integer arrays,
///     Fortran-ordered arrays).
/// h0 : float, optional
///     Initial MLS radius ``H₀`` (default: 0.4 × the median radius of a pilot run of
///     Algorithm 2).
/// eps_h : float, optional
///     Increment ``ε_h`` of ``H`` in Algorithm 2 (default ``H₀ / 4``).
/// rho0 : float, optional
///     Correlation threshold ``ρ₀`` in (0, 1): ``H`` grows while ``ρ < ρ₀``. Default 0.7,
///     with a second attempt at 0.5 for a very thick curve that most points see no
///     elongated neighbourhood of at 0.7 (not made when ``rho0`` or ``h_max`` is given).
/// h_max : float, optional
///     Largest ``H`` (default 0.2 × the bounding-box diagonal).
/// fixed_h : bool
///     Use a fixed ``H = H₀`` instead of Algorithm 2 (the paper's Fig. 8(b)).
/// neighbourhood : {"emst", "ball"}
///     Neighbourhoods along the EMST (Algorithm 1) or plain balls (Fig. 5(a)).
/// weight : {"cubic", "gaussian"}
///     Weight function: cubic (eq. 5) or Gaussian (eq. 2).
/// tolerance : float, optional
///     ``ε*`` tolerance: a point moves in a pass while its error exceeds it (default 0.1 ×
///     the median ``ε*`` of pass 1).
/// passes : int
///     Most thinning passes.
/// min_neighbours : int
///     Fewest neighbours before the correlation is trusted.
/// max_neighbours : int
///     A neighbourhood stops growing at this many points.
/// work_points : int
///     Larger clouds are thinned through an order-independent subsample of this many points.
/// h : float, optional
///     Ordering ball radius (§5; default: the median MLS radius of the last pass, at least
///     3 × the point spacing).
/// degree : int
///     B-spline degree (the paper's 2).
/// control_points : int, optional
///     Number of control points (default: the fewest meeting ``fit_tolerance``).
/// fit_tolerance : float, optional
///     Largest RMS distance of the fit points from the curve when the number of control
///     points is automatic (default: max(0.05 × estimated half-thickness, the fit points'
///     roughness, the thin cloud's residual)).
/// closed : bool or None
///     Force a closed (``True``) or open (``False``) curve; ``None`` detects it.
/// samples : int
///     Number of curve samples in the result (≥ 2).
/// seed : int
///     Seed of every random choice (the ordering's start; 0 = the thin point furthest from
///     the centroid).
/// component : int or None
///     Reconstruct only the k-th largest part (0 = the largest) of a cloud that falls apart
///     into separate parts; ``None`` refuses such a cloud, naming its parts' sizes.
/// keep_outliers : bool
///     Skip the outlier step (not in the paper) that sets scattered points aside before
///     thinning; ``diagnostics["outliers"]`` reports what it rejected.
/// outlier_k : int
///     Neighbour k of the outlier density test.
/// outlier_factor : float
///     Points closer than this multiple of the median k-th neighbour distance are linked;
///     parts of fewer than 2k linked points are outliers.
/// outlier_local_factor : float
///     A point whose k-th neighbour distance exceeds this multiple of its neighbours' median
///     is an outlier too.
/// corners : bool
///     Keep sharp corners (not in the paper): where the curve turns by at least
///     ``corner_angle`` within about a thickness, it is fitted in pieces that meet there, and
///     ``Reconstruction.corners`` lists them. ``False`` fits one smooth curve.
/// corner_angle : float
///     Smallest turning angle of a corner, in degrees, in (0, 180).
/// refine : bool
///     Refine the curve with every kept point when the cloud has at least twice
///     ``work_points`` points (not in the paper; docs/METHOD.md §2.8c). ``False`` keeps the
///     curve of the working subset.
///
/// Returns
/// -------
/// Reconstruction
///
/// Raises
/// ------
/// ValueError
///     When ``points`` is not an ``(N, 2)`` or ``(N, 3)`` array of numbers.
/// CloudcurveError
///     (a ``ValueError``) with the message the command line prints, as one of its
///     subclasses: :class:`NonFiniteError`, :class:`TooFewPointsError` or
///     :class:`DegenerateError` for bad points, :class:`InvalidParameterError` for an
///     out-of-range parameter (``component`` beyond the cloud's parts included),
///     :class:`NotCurveLikeError` for a cloud that is not one thick curve
///     (:class:`NotElongatedError` for noise or a filled region, :class:`FallsApartError`
///     for a cloud in separate parts, :class:`WalkIncompleteError` for one that branches or
///     crosses itself, :class:`TooFewOrderedError`) and :class:`FitError` for a failed fit.
#[pyfunction]
#[pyo3(
    signature = (
        points, *, h0 = None, eps_h = None, rho0 = None, h_max = None, fixed_h = false,
        neighbourhood = "emst".to_string(), weight = "cubic".to_string(), tolerance = None,
        passes = 2, min_neighbours = 12, max_neighbours = 3000, work_points = 10000, h = None,
        degree = 2, control_points = None, fit_tolerance = None, closed = None, samples = 1000,
        seed = 0, component = None, keep_outliers = false, outlier_k = 8, outlier_factor = 4.0,
        outlier_local_factor = 4.0, corners = true, corner_angle = 30.0, refine = true
    ),
    text_signature = "(points, *, h0=None, eps_h=None, rho0=None, h_max=None, fixed_h=False, \
        neighbourhood='emst', weight='cubic', tolerance=None, passes=2, min_neighbours=12, \
        max_neighbours=3000, work_points=10000, h=None, degree=2, control_points=None, \
        fit_tolerance=None, closed=None, samples=1000, seed=0, component=None, \
        keep_outliers=False, outlier_k=8, outlier_factor=4.0, outlier_local_factor=4.0, \
        corners=True, corner_angle=30.0, refine=True)"
)]
pub fn reconstruct(
    py: Python<'_>,
    points: &Bound<'_, PyAny>,
    h0: Option<f64>,
    eps_h: Option<f64>,
    rho0: Option<f64>,
    h_max: Option<f64>,
    fixed_h: bool,
    neighbourhood: String,
    weight: String,
    tolerance: Option<f64>,
    passes: usize,
    min_neighbours: usize,
    max_neighbours: usize,
    work_points: usize,
    h: Option<f64>,
    degree: usize,
    control_points: Option<usize>,
    fit_tolerance: Option<f64>,
    closed: Option<bool>,
    samples: usize,
    seed: u64,
    component: Option<usize>,
    keep_outliers: bool,
    outlier_k: usize,
    outlier_factor: f64,
    outlier_local_factor: f64,
    corners: bool,
    corner_angle: f64,
    refine: bool,
) -> PyResult<PyReconstruction> {
    let mut params = params_from_keywords(
        h0,
        eps_h,
        rho0,
        h_max,
        fixed_h,
        &neighbourhood,
        &weight,
        tolerance,
        passes,
        min_neighbours,
        max_neighbours,
        work_points,
        h,
        degree,
        control_points,
        fit_tolerance,
        closed,
        samples,
        seed,
        component,
        OutlierParams::default()
            .with_enabled(!keep_outliers)
            .with_k(outlier_k)
            .with_factor(outlier_factor)
            .with_local_factor(outlier_local_factor),
    )
    .map_err(|e| library_error(py, e))?;
    params.corners = CornerParams::default()
        .with_enabled(corners)
        .with_min_angle_deg(corner_angle);
    params.refine = refine;
    params
        .corners
        .validate()
        .map_err(|e| library_error(py, e))?;
    let rec = match cloud(points, "points")? {
        Cloud::D2(pts) => AnyRec::D2(Box::new(run(py, pts, &params)?)),
        Cloud::D3(pts) => AnyRec::D3(Box::new(run(py, pts, &params)?)),
    };
    Ok(PyReconstruction { rec })
}

/// The library's defaults of every keyword of :func:`reconstruct` that has a fixed default,
/// as a ``dict`` (``ReconstructParams::default()``); the tests check the signature against it.
#[pyfunction]
pub fn _reconstruct_defaults<'py>(py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
    let p = ReconstructParams::default();
    let t = &p.thin;
    let v = serde_json::json!({
        "h0": t.h0,
        "eps_h": t.eps_h,
        // `None`: 0.7, with the second attempt for very thick curves.
        "rho0": serde_json::Value::Null,
        "h_max": t.h_max,
        "fixed_h": !t.adaptive,
        "neighbourhood": t.neighbourhood.name(),
        "weight": t.weight.name(),
        "tolerance": t.tolerance,
        "passes": t.max_passes,
        "min_neighbours": t.min_neighbours,
        "max_neighbours": t.max_neighbours,
        "work_points": t.work_points,
        "h": p.order_h,
        "degree": p.degree,
        "control_points": p.control_points,
        "fit_tolerance": p.fit_tolerance,
        "closed": p.closed,
        "samples": p.samples,
        "seed": p.seed,
        "component": p.component,
        "keep_outliers": !p.outliers.enabled,
        "outlier_k": p.outliers.k,
        "outlier_factor": p.outliers.factor,
        "outlier_local_factor": p.outliers.local_factor,
        "corners": p.corners.enabled,
        "corner_angle": p.corners.min_angle_deg,
        "refine": p.refine,
    });
    json_to_py(py, &v)
}
