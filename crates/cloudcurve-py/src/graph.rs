//! `cloudcurve.graph`, `cloudcurve.Graph` and `cloudcurve.GraphCurve`: curve networks.

use crate::convert::{cloud, index_array, json_to_py, points_array, reals_array, Cloud};
use crate::curve::Curve;
use crate::errors::library_error;
use crate::reconstruction::params_from_keywords;
use cloudcurve::graph::{reconstruct_graph, CurveEnd, Graph, GraphParams, NodeKind};
use cloudcurve::io::graph_json;
use cloudcurve::outliers::OutlierParams;
use cloudcurve::Point;
use pyo3::exceptions::PyRuntimeError;
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList, PyTuple};
use std::sync::Arc;

/// A network of either dimension, with the parameters it was reconstructed with.
pub enum AnyGraph {
    /// Planar curves.
    D2(Graph<2>, GraphParams),
    /// Space curves.
    D3(Graph<3>, GraphParams),
}

/// Runs `$body` with `$g` bound to the `&Graph<D>` and `$p` to the `&GraphParams` inside an
/// [`AnyGraph`].
macro_rules! with_graph {
    ($graph:expr, $g:ident, $p:ident => $body:expr) => {
        match $graph {
            AnyGraph::D2($g, $p) => $body,
            AnyGraph::D3($g, $p) => $body,
        }
    };
}

/// The result of :func:`graph`: every curve of the cloud, the nodes where curves end, meet
/// or cross, the parameters used and the diagnostics.
///
/// ``curves`` is a list of :class:`GraphCurve`; ``nodes`` a list of ``dict`` with
/// ``position`` (NumPy array), ``kind`` (``"end"``, ``"junction"`` or ``"crossing"``) and
/// ``curves`` (a list of ``(curve index, "start" | "end" | "through")``). ``to_json()`` gives
/// the ``cloudcurve-graph`` document the command line writes.
#[pyclass(frozen, module = "cloudcurve", name = "Graph")]
pub struct PyGraph {
    graph: Arc<AnyGraph>,
}

/// One curve of a :class:`Graph`: its B-spline, samples, the local half-thickness of the
/// cloud at each sample, the input points assigned to it and its part.
#[pyclass(frozen, module = "cloudcurve", name = "GraphCurve")]
pub struct PyGraphCurve {
    graph: Arc<AnyGraph>,
    index: usize,
}

/// The dimension `D` of a network.
fn dim_of<const D: usize>(_: &Graph<D>) -> usize {
    D
}

fn kind_name(k: NodeKind) -> &'static str {
    match k {
        NodeKind::End => "end",
        NodeKind::Junction => "junction",
        NodeKind::Crossing => "crossing",
    }
}

fn end_name(e: CurveEnd) -> &'static str {
    match e {
        CurveEnd::Start => "start",
        CurveEnd::End => "end",
        CurveEnd::Through => "through",
    }
}

/// The network document as the command line writes it (pretty, trailing newline).
fn json_text<const D: usize>(g: &Graph<D>, p: &GraphParams, per_point: bool) -> PyResult<String> {
    let mut out = Vec::new();
    graph_json::write_json(g, p, None, per_point, &mut out)
        .map_err(|e| PyRuntimeError::new_err(e.to_string()))?;
    String::from_utf8(out).map_err(|e| PyRuntimeError::new_err(e.to_string()))
}

#[pymethods]
impl PyGraph {
    /// The dimension of the points (2 or 3).
    #[getter]
    fn dimension(&self) -> usize {
        with_graph!(&*self.graph, g, _p => dim_of(g))
    }

    /// Number of input points.
    #[getter]
    fn input_points(&self) -> usize {
        with_graph!(&*self.graph, g, _p => g.cloud.input_points)
    }

    /// Number of parts (sub-networks, cut at gaps wider than ``2h``) reconstructed.
    #[getter]
    fn parts(&self) -> usize {
        with_graph!(&*self.graph, g, _p => g.parts)
    }

    /// The curves, part by part, as a list of :class:`GraphCurve`.
    #[getter]
    fn curves(&self) -> Vec<PyGraphCurve> {
        let n = with_graph!(&*self.graph, g, _p => g.curves.len());
        (0..n)
            .map(|index| PyGraphCurve {
                graph: Arc::clone(&self.graph),
                index,
            })
            .collect()
    }

    /// The nodes, as a list of ``dict``: ``position`` (array of shape ``(D,)``), ``kind``
    /// (``"end"``, ``"junction"``, ``"crossing"``) and ``curves``, the curves touching the
    /// node as ``(index into curves, "start" | "end" | "through")`` tuples.
    #[getter]
    fn nodes<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyList>> {
        with_graph!(&*self.graph, g, _p => {
            let list = PyList::empty(py);
            for n in &g.nodes {
                let d = PyDict::new(py);
                d.set_item("position", reals_array(py, &n.position))?;
                d.set_item("kind", kind_name(n.kind))?;
                let touches = PyList::empty(py);
                for &(c, e) in &n.curves {
                    touches.append(PyTuple::new(py, [c.into_pyobject(py)?.into_any(), end_name(e).into_pyobject(py)?.into_any()])?)?;
                }
                d.set_item("curves", touches)?;
                list.append(d)?;
            }
            Ok(list)
        })
    }

    /// The thin points of parts too small to be curves (noise, set aside like outliers), as
    /// input indices, int64, ascending.
    #[getter]
    fn noise_indices<'py>(&self, py: Python<'py>) -> Bound<'py, PyAny> {
        with_graph!(&*self.graph, g, _p => index_array(py, g.noise.iter().copied()))
    }

    /// The input points set aside as scattered outliers before thinning, as input indices,
    /// int64, ascending (``diagnostics["outliers"]["rejected_indices"]``).
    #[getter]
    fn outlier_indices<'py>(&self, py: Python<'py>) -> Bound<'py, PyAny> {
        with_graph!(&*self.graph, g, _p => index_array(py, g.cloud.outliers.rejected.iter().copied()))
    }

    /// The thin cloud after the MLS passes, one point per input point kept by the outlier
    /// step, shape ``(T, D)``.
    #[getter]
    fn thin_points<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        with_graph!(&*self.graph, g, _p => points_array(py, &g.cloud.thinning.points))
    }

    /// The document's ``"parameters"`` as a ``dict``: the cloud-wide values used (automatic
    /// ones included), the per-curve values asked for (``None`` = chosen per curve, see
    /// ``diagnostics["curves"]``) and ``min_part``, ``max_turn_degrees``, ``spur_factor``.
    #[getter]
    fn params<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        with_graph!(&*self.graph, g, p => json_to_py(py, &graph_json::parameters(g, p)))
    }

    /// The document's ``"diagnostics"`` as a ``dict``: ``outliers``, ``passes``, ``spacing``,
    /// ``half_thickness_estimate``, ``parts``, ``noise_points``, ``noise_indices`` and, per
    /// curve, ``curves`` (degree, control points, fit tolerance, errors).
    #[getter]
    fn diagnostics<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        with_graph!(&*self.graph, g, _p => json_to_py(py, &graph_json::diagnostics(g)))
    }

    /// The ``cloudcurve-graph`` JSON document, byte for byte what ``cloudcurve graph`` writes
    /// for the same points and parameters (pretty-printed, with a trailing newline).
    ///
    /// Parameters
    /// ----------
    /// per_point : bool
    ///     Add each curve's ``"point_indices"`` and ``diagnostics["noise_indices"]``, the
    ///     arrays with one entry per input point (as ``--per-point`` does).
    #[pyo3(signature = (per_point = false))]
    fn to_json(&self, per_point: bool) -> PyResult<String> {
        with_graph!(&*self.graph, g, p => json_text(g, p, per_point))
    }

    /// A one-line summary: dimension, curves, parts and nodes.
    fn __repr__(&self) -> String {
        with_graph!(&*self.graph, g, _p => {
            let count = |k| g.nodes.iter().filter(|n| n.kind == k).count();
            format!(
                "<cloudcurve.Graph {}D: {} curves in {} parts, {} junctions, {} crossings, {} ends>",
                dim_of(g),
                g.curves.len(),
                g.parts,
                count(NodeKind::Junction),
                count(NodeKind::Crossing),
                count(NodeKind::End),
            )
        })
    }
}

#[pymethods]
impl PyGraphCurve {
    /// Whether the curve is closed.
    #[getter]
    fn closed(&self) -> bool {
        with_graph!(&*self.graph, g, _p => g.curves[self.index].curve.closed)
    }

    /// The fitted B-spline as a :class:`Curve`.
    #[getter]
    fn curve(&self) -> Curve {
        with_graph!(&*self.graph, g, _p => Curve::from(g.curves[self.index].curve.bspline().clone()))
    }

    /// The curve evaluated at evenly spaced parameters over its domain, shape
    /// ``(samples, D)``.
    #[getter]
    fn samples<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        with_graph!(&*self.graph, g, _p => points_array(py, &g.curves[self.index].curve.samples))
    }

    /// The local half-thickness of the cloud at each sample, shape ``(samples,)``.
    #[getter]
    fn half_thickness<'py>(&self, py: Python<'py>) -> Bound<'py, PyAny> {
        with_graph!(&*self.graph, g, _p => reals_array(py, &g.curves[self.index].half_thickness))
    }

    /// The input points assigned to this curve, as input indices, int64, ascending.
    #[getter]
    fn point_indices<'py>(&self, py: Python<'py>) -> Bound<'py, PyAny> {
        with_graph!(&*self.graph, g, _p => index_array(py, g.curves[self.index].point_indices.iter().copied()))
    }

    /// The part (sub-network) the curve belongs to, 0 = the part with the most thin points.
    #[getter]
    fn part(&self) -> usize {
        with_graph!(&*self.graph, g, _p => g.curves[self.index].part)
    }

    /// A one-line summary.
    fn __repr__(&self) -> String {
        with_graph!(&*self.graph, g, _p => {
            let c = &g.curves[self.index];
            format!(
                "<cloudcurve.GraphCurve {} of part {}: {} {}D curve, {} control points, {} points>",
                self.index,
                c.part,
                if c.curve.closed { "closed" } else { "open" },
                dim_of(g),
                c.curve.params.control_points,
                c.point_indices.len(),
            )
        })
    }
}

/// The network on `points`, without the GIL.
fn run<const D: usize>(
    py: Python<'_>,
    points: Vec<Point<D>>,
    params: &GraphParams,
) -> PyResult<Graph<D>> {
    py.detach(|| reconstruct_graph(&points, params))
        .map_err(|e| library_error(py, e))
}

/// Reconstructs every curve of a 2D or 3D point cloud as a network: separate curves, the
/// junctions where they meet and the crossings where they pass through each other.
///
/// The cloud-wide stages are those of :func:`reconstruct` (outlier step, MLS thinning of
/// §2–§4, ordering radius); the thin cloud is cut into parts at gaps wider than ``2h``, and
/// each part's curves are found, ordered and fitted (§5). The keywords are the flags of
/// ``cloudcurve graph``, with the same defaults: those of :func:`reconstruct` (but
/// ``component`` and ``closed``, which the network decides) and ``max_turn``,
/// ``spur_factor``, ``min_part``. The GIL is released during the computation.
///
/// Parameters
/// ----------
/// points : array_like, shape (N, 2) or (N, 3)
///     The cloud.
/// max_turn : float
///     Largest turn, in degrees, between two arms at a node for one to continue the other.
/// spur_factor : float
///     Spurs shorter than this multiple of the local half-thickness are pruned.
/// min_part : int
///     Parts with fewer thin points than this are noise, not curves.
///
/// The other keywords are those of :func:`reconstruct`.
///
/// Returns
/// -------
/// Graph
///
/// Raises
/// ------
/// ValueError
///     When ``points`` is not an ``(N, 2)`` or ``(N, 3)`` array of numbers.
/// CloudcurveError
///     As for :func:`reconstruct`: :class:`NotElongatedError` for noise or a filled region,
///     :class:`InvalidParameterError` for an out-of-range parameter, and so on.
#[pyfunction]
#[pyo3(
    signature = (
        points, *, h0 = None, eps_h = None, rho0 = None, h_max = None, fixed_h = false,
        neighbourhood = "emst".to_string(), weight = "cubic".to_string(), tolerance = None,
        passes = 2, min_neighbours = 12, max_neighbours = 3000, work_points = 10000, h = None,
        degree = 2, control_points = None, fit_tolerance = None, samples = 1000,
        seed = 0, keep_outliers = false, outlier_k = 8, outlier_factor = 4.0,
        outlier_local_factor = 4.0, max_turn = 40.0, spur_factor = 3.0, min_part = 16
    ),
    text_signature = "(points, *, h0=None, eps_h=None, rho0=None, h_max=None, fixed_h=False, \
        neighbourhood='emst', weight='cubic', tolerance=None, passes=2, min_neighbours=12, \
        max_neighbours=3000, work_points=10000, h=None, degree=2, control_points=None, \
        fit_tolerance=None, samples=1000, seed=0, keep_outliers=False, outlier_k=8, \
        outlier_factor=4.0, outlier_local_factor=4.0, max_turn=40.0, spur_factor=3.0, \
        min_part=16)"
)]
pub fn graph(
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
    samples: usize,
    seed: u64,
    keep_outliers: bool,
    outlier_k: usize,
    outlier_factor: f64,
    outlier_local_factor: f64,
    max_turn: f64,
    spur_factor: f64,
    min_part: usize,
) -> PyResult<PyGraph> {
    let reconstruct = params_from_keywords(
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
        None,
        samples,
        seed,
        None,
        OutlierParams::default()
            .with_enabled(!keep_outliers)
            .with_k(outlier_k)
            .with_factor(outlier_factor)
            .with_local_factor(outlier_local_factor),
    )
    .map_err(|e| library_error(py, e))?;
    let params = GraphParams::default()
        .with_reconstruct(reconstruct)
        .with_max_turn_degrees(max_turn)
        .with_spur_factor(spur_factor)
        .with_min_part(min_part);
    let graph = match cloud(points, "points")? {
        Cloud::D2(pts) => AnyGraph::D2(run(py, pts, &params)?, params),
        Cloud::D3(pts) => AnyGraph::D3(run(py, pts, &params)?, params),
    };
    Ok(PyGraph {
        graph: Arc::new(graph),
    })
}

/// The library's defaults of the keywords of :func:`graph` that :func:`reconstruct` does not
/// have, as a ``dict`` (``GraphParams::default()``); the tests check the signature against it.
#[pyfunction]
pub fn _graph_defaults<'py>(py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
    let g = GraphParams::default();
    let v = serde_json::json!({
        "max_turn": g.max_turn_degrees,
        "spur_factor": g.spur_factor,
        "min_part": g.min_part,
    });
    json_to_py(py, &v)
}
