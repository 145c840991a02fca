"""The CAD exports (`--cad x.dxf|igs|step`) read back by independent readers, which
evaluate the curve at the parameters of the result JSON's samples.

- DXF: ezdxf (strict `readfile`, `audit`, `recover`), evaluated with its own
  `Spline.construction_tool()`;
- IGES: pyiges parses entity 126 (it cannot evaluate without pyvista and geomdl), so its
  parsed knots, weights and control points are evaluated as a rational B-spline with scipy;
  and OpenCASCADE (`cadquery-ocp`) reads and evaluates it;
- STEP: OpenCASCADE.
"""

import logging
import os

import numpy as np
import pytest
from scipy.interpolate import BSpline

from conftest import TOLERANCE

ezdxf = pytest.importorskip("ezdxf")
pyiges = pytest.importorskip("pyiges")


def require_ocp():
    """OCP, or a skip (a failure when $CLOUDCURVE_REQUIRE_OCP is set, as in CI)."""
    if os.environ.get("CLOUDCURVE_REQUIRE_OCP"):
        import OCP  # noqa: F401  (an ImportError fails the test)
    return pytest.importorskip("OCP")


# --- DXF ------------------------------------------------------------------------------


def test_dxf_loads_strictly_without_audit_findings(any_curve, caplog):
    from ezdxf import recover

    path = str(any_curve.path("dxf"))
    with caplog.at_level(logging.WARNING, logger="ezdxf"):
        doc = ezdxf.readfile(path)
    assert [r.getMessage() for r in caplog.records] == []
    assert doc.dxfversion == "AC1015"
    auditor = doc.audit()
    assert (auditor.errors, auditor.fixes) == ([], [])
    doc, auditor = recover.readfile(path)
    assert (auditor.errors, auditor.fixes) == ([], [])
    assert [e.dxftype() for e in doc.modelspace()] == ["SPLINE"]


def test_dxf_spline_evaluates_to_our_samples(any_curve, record):
    c = any_curve.curve
    doc = ezdxf.readfile(str(any_curve.path("dxf")))
    (spline,) = doc.modelspace()
    assert spline.dxf.degree == c.degree
    assert spline.control_point_count() == len(c.control_points)
    assert len(spline.weights) == 0 and spline.fit_point_count() == 0
    planar = bool(spline.dxf.flags & 8)
    assert planar == (any_curve.dimension == 2), spline.dxf.flags
    if planar:
        assert tuple(spline.dxf.extrusion) == (0.0, 0.0, 1.0)
    # Written clamped: the ends are control points; a closed curve's ends coincide.
    cps = np.array(spline.control_points)
    assert np.array_equal(cps[0], cps[-1]) == any_curve.closed
    tool = spline.construction_tool()
    # ezdxf rounds the knots to the file's knot tolerance and, when they do not start at 0,
    # maps them affinely onto [0, 1]: map our parameters the same way.
    raw, used = np.array(spline.knots), np.array(tool.knots())
    t = used[0] + (c.u - raw[0]) * (used[-1] - used[0]) / (raw[-1] - raw[0])
    t = np.clip(t, used[0], used[-1])
    points = np.array([tuple(tool.point(x)) for x in t])
    error = c.error(points)
    record("dxf ezdxf construction_tool", any_curve, error)
    assert error <= TOLERANCE


# --- IGES -----------------------------------------------------------------------------


def test_iges_fixed_format_and_terminate_counts(any_curve):
    lines = any_curve.path("igs").read_text().splitlines()
    assert all(len(line) == 80 for line in lines)
    sections = [line[72] for line in lines]
    assert "".join(sorted(set(sections), key="SGDPT".index)) == "SGDPT"
    assert sections == sorted(sections, key="SGDPT".index)
    counts = {s: sections.count(s) for s in "SGDP"}
    assert lines[-1][:32] == "".join(f"{s}{counts[s]:>7}" for s in "SGDP")
    for s in "SGDPT":
        numbers = [int(line[73:]) for line in lines if line[72] == s]
        assert numbers == list(range(1, len(numbers) + 1)), s


def rational(knots, weights, control_points, degree, u):
    """A rational B-spline evaluated with scipy: (Σ w N P) / (Σ w N)."""
    w = np.asarray(weights)
    numerator = BSpline(knots, np.asarray(control_points) * w[:, None], degree)(u)
    denominator = BSpline(knots, w, degree)(u)
    return numerator / denominator[:, None]


def test_iges_pyiges_entity_126_evaluates_to_our_samples(any_curve, record):
    c = any_curve.curve
    iges = pyiges.read(str(any_curve.path("igs")))
    assert len(iges) == 1
    (e,) = iges.bsplines()
    assert (e.K + 1, e.M) == (len(c.control_points), c.degree)
    assert e.prop1 == int(any_curve.dimension == 2)  # planar
    assert e.prop2 == int(any_curve.closed)
    assert (e.prop3, e.prop4) == (1, 0)  # polynomial, not periodic
    assert (e.V0, e.V1) == c.domain
    assert set(e.W) == {1.0}
    if any_curve.dimension == 2:
        assert (e.XNORM, e.YNORM, e.ZNORM) == (0.0, 0.0, 1.0)
    points = rational(e.T, e.W, e.control_points, e.M, c.u)
    error = c.error(points)
    record("iges pyiges + scipy", any_curve, error)
    assert error <= TOLERANCE


# --- OpenCASCADE: IGES and STEP ----------------------------------------------------------


def occ_edge_curve(path, reader_class):
    """Reads `path` with an OpenCASCADE reader: its one edge's curve and parameter range."""
    from OCP.BRep import BRep_Tool
    from OCP.IFSelect import IFSelect_RetDone
    from OCP.TopAbs import TopAbs_EDGE
    from OCP.TopExp import TopExp_Explorer
    from OCP.TopoDS import TopoDS

    reader = reader_class()
    assert reader.ReadFile(str(path)) == IFSelect_RetDone
    assert reader.TransferRoots() == 1
    explorer = TopExp_Explorer(reader.OneShape(), TopAbs_EDGE)
    edges = []
    while explorer.More():
        edges.append(TopoDS.Edge(explorer.Current()))
        explorer.Next()
    assert len(edges) == 1
    curve = BRep_Tool.Curve_s(edges[0], 0.0, 1.0)
    curve = curve[0] if isinstance(curve, tuple) else curve
    return curve, BRep_Tool.Range_s(edges[0])


@pytest.mark.parametrize("ext", ["igs", "step"])
def test_opencascade_reads_and_evaluates(any_curve, ext, record):
    require_ocp()
    from OCP.GeomAbs import GeomAbs_BSplineCurve
    from OCP.GeomAdaptor import GeomAdaptor_Curve
    from OCP.IGESControl import IGESControl_Reader
    from OCP.STEPControl import STEPControl_Reader

    c = any_curve.curve
    reader = IGESControl_Reader if ext == "igs" else STEPControl_Reader
    curve, (first, last) = occ_edge_curve(any_curve.path(ext), reader)
    adaptor = GeomAdaptor_Curve(curve)
    assert adaptor.GetType() == GeomAbs_BSplineCurve
    bspline = adaptor.BSpline()
    assert bspline.Degree() == c.degree
    assert bspline.IsClosed() == any_curve.closed
    assert (first, last) == pytest.approx(c.domain, abs=1e-12)
    points = np.array([(p.X(), p.Y(), p.Z()) for p in map(curve.Value, c.u)])
    error = c.error(points)
    record(f"{ext} OpenCASCADE", any_curve, error)
    assert error <= TOLERANCE


# --- our JSON itself -------------------------------------------------------------------


def test_json_curve_evaluates_to_its_samples_with_scipy(any_curve, record):
    """The JSON's (wrapped) representation is what scipy's BSpline(t, c, k) evaluates."""
    c = any_curve.curve
    points = BSpline(c.knots, c.control_points, c.degree)(c.u)
    error = c.error(points)
    record("json scipy BSpline(t, c, k)", any_curve, error)
    assert error <= TOLERANCE
