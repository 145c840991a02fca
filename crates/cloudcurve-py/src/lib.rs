//! Python bindings of [`cloudcurve`]: the extension module `cloudcurve._native`, re-exported
//! by the `cloudcurve` Python package (`python/cloudcurve/__init__.py`).
//!
//! Only glue lives here: NumPy arrays in and out, keyword arguments mapped to the library's
//! parameters as the command line maps its flags, the library's errors raised as subclasses
//! of `cloudcurve.CloudcurveError` with the command line's message (see [`errors`]), and the
//! GIL released while the library computes. Built with maturin (`pyproject.toml`); tested
//! from Python (`tests/*.py`).
//!
//! | Python | library |
//! |---|---|
//! | `reconstruct(points, **params)` → `Reconstruction` | [`cloudcurve::reconstruct::reconstruct`] |
//! | `pipe(points, normals=None, radius=None, seed=0)` → `Pipe` | [`cloudcurve::pipe::reconstruct_pipe`] |
//! | `revolve(points, normals=None, kind=None, refine_points=6000, seed=0)` → `Revolve` | [`cloudcurve::revolve::revolve`] |
//! | `graph(points, **params)` → `Graph` (`curves`: `GraphCurve`) | [`cloudcurve::graph::reconstruct_graph`] |
//! | `generate(shape, n, seed, ...)` → `Synthetic` | [`cloudcurve::generate`] |
//! | `read_points(path, classes=None, max_points=None)` → `(points, normals)` | [`cloudcurve::io::read_points_with`] |
//! | `Curve` (evaluate, derivative, sample, project) | [`cloudcurve::bspline::BSpline`] |
//! | `Reconstruction.to_json()`, `Pipe.to_json()`, `Graph.to_json()` | [`cloudcurve::io::result_json`], [`cloudcurve::io::pipe_json`], [`cloudcurve::io::graph_json`] |

pub mod convert;
pub mod curve;
pub mod errors;
pub mod graph;
pub mod pipe;
pub mod read;
pub mod reconstruction;
pub mod revolve;
pub mod synthetic;

use pyo3::prelude::*;

/// Curve reconstruction from thick 2D/3D point clouds (In-Kwon Lee, CAGD 2000) and pipe
/// surfaces, with NumPy arrays. The public names are re-exported by the ``cloudcurve``
/// package.
#[pymodule]
fn _native(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(reconstruction::reconstruct, m)?)?;
    m.add_function(wrap_pyfunction!(reconstruction::_reconstruct_defaults, m)?)?;
    m.add_function(wrap_pyfunction!(graph::graph, m)?)?;
    m.add_function(wrap_pyfunction!(graph::_graph_defaults, m)?)?;
    m.add_function(wrap_pyfunction!(pipe::pipe, m)?)?;
    m.add_function(wrap_pyfunction!(revolve::revolve, m)?)?;
    m.add_function(wrap_pyfunction!(synthetic::generate, m)?)?;
    m.add_function(wrap_pyfunction!(read::read_points, m)?)?;
    m.add_class::<curve::Curve>()?;
    m.add_class::<reconstruction::PyReconstruction>()?;
    m.add_class::<pipe::PyPipe>()?;
    m.add_class::<revolve::PyRevolve>()?;
    m.add_class::<graph::PyGraph>()?;
    m.add_class::<graph::PyGraphCurve>()?;
    m.add_class::<synthetic::PySynthetic>()?;
    errors::register(m)?;
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    m.add("GRAPH_VERSION", cloudcurve::io::graph_json::GRAPH_VERSION)?;
    m.add(
        "RESULT_VERSION",
        cloudcurve::io::result_json::RESULT_VERSION,
    )?;
    Ok(())
}
