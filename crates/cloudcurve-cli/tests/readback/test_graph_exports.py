"""The exports of `cloudcurve graph` read back by independent readers: every curve of a
network in one DXF, IGES and STEP file, and the sampled curves in one PLY.

The network is two separate curves, an open arc and a closed ellipse moved clear of it, in
2D, and an open helix with a closed trefoil in 3D. Each curve a reader finds must evaluate to
the samples of one curve of the `cloudcurve-graph` JSON (within TOLERANCE of its extent),
and every curve of the JSON must be found once.
"""

import json
import logging
import os

import numpy as np
import pytest
from scipy.interpolate import BSpline

from conftest import TOLERANCE, Curve, as_3d, run

ezdxf = pytest.importorskip("ezdxf")
pyiges = pytest.importorskip("pyiges")
plyfile = pytest.importorskip("plyfile")

#: name -> the two generated clouds (shape, points, seed) and the shift of the second.
NETWORKS = {
    "2d": ((("arc", 1500, 1), ("ellipse", 1500, 2)), (0.0, 14.0)),
    "3d": ((("helix", 2000, 3), ("trefoil", 2000, 4)), (0.0, 0.0, 40.0)),
}


@pytest.fixture(scope="module", params=sorted(NETWORKS))
def network(request, tmp_path_factory):
    (first, second), shift = NETWORKS[request.param]
    d = tmp_path_factory.mktemp(f"graph-{request.param}")
    clouds = []
    for i, (shape, n, seed) in enumerate((first, second)):
        run(["generate", shape, "-n", str(n), "--seed", str(seed), "-o", f"c{i}.xyz"], d)
        clouds.append(np.loadtxt(d / f"c{i}.xyz", ndmin=2))
    points = np.vstack([clouds[0], clouds[1] + np.array(shift)])
    with open(d / "two.xyz", "w") as f:
        for p in points:
            f.write(" ".join(repr(float(c)) for c in p) + "\n")
    run(
        ["graph", "two.xyz", "-o", "g.json", "--cad", "g.dxf", "--cad", "g.igs", "--cad", "g.step", "--ply", "g.ply"],
        d,
    )
    result = json.loads((d / "g.json").read_text())
    assert len(result["curves"]) == 2
    return d, result, [Curve.of(c) for c in result["curves"]]


def match_all(curves, evaluated):
    """Pairs each reader curve (a function of our parameters) with the JSON curve it
    reproduces; returns the largest error, and checks that each JSON curve is found once."""
    found, worst = [], 0.0
    for evaluate in evaluated:
        errors = []
        for c in curves:
            points = evaluate(c)
            errors.append(np.inf if points is None else c.error(points))
        k = int(np.argmin(errors))
        found.append(k)
        worst = max(worst, errors[k])
    assert sorted(found) == list(range(len(curves)))
    return worst


def test_dxf_holds_every_curve_as_a_spline(network, caplog):
    d, _, curves = network
    with caplog.at_level(logging.WARNING, logger="ezdxf"):
        doc = ezdxf.readfile(str(d / "g.dxf"))
    assert [r.getMessage() for r in caplog.records] == []
    auditor = doc.audit()
    assert (auditor.errors, auditor.fixes) == ([], [])
    splines = list(doc.modelspace())
    assert [e.dxftype() for e in splines] == ["SPLINE", "SPLINE"]

    def evaluator(spline):
        tool = spline.construction_tool()
        raw, used = np.array(spline.knots), np.array(tool.knots())

        def evaluate(c):
            if spline.control_point_count() != len(c.control_points):
                return None
            t = used[0] + (c.u - raw[0]) * (used[-1] - used[0]) / (raw[-1] - raw[0])
            t = np.clip(t, used[0], used[-1])
            return np.array([tuple(tool.point(x)) for x in t])

        return evaluate

    assert match_all(curves, [evaluator(s) for s in splines]) <= TOLERANCE


def test_iges_holds_every_curve_as_entity_126(network):
    d, _, curves = network
    lines = (d / "g.igs").read_text().splitlines()
    assert all(len(line) == 80 for line in lines)
    iges = pyiges.read(str(d / "g.igs"))
    entities = list(iges.bsplines())
    assert len(entities) == 2

    def evaluator(e):
        def evaluate(c):
            if e.K + 1 != len(c.control_points) or (e.V0, e.V1) != c.domain:
                return None
            w = np.asarray(e.W)
            numerator = BSpline(e.T, np.asarray(e.control_points) * w[:, None], e.M)(c.u)
            return numerator / BSpline(e.T, w, e.M)(c.u)[:, None]

        return evaluate

    assert match_all(curves, [evaluator(e) for e in entities]) <= TOLERANCE


@pytest.mark.parametrize("ext", ["igs", "step"])
def test_opencascade_finds_every_curve(network, ext):
    if os.environ.get("CLOUDCURVE_REQUIRE_OCP"):
        import OCP  # noqa: F401  (an ImportError fails the test, as in CI)
    pytest.importorskip("OCP")
    from OCP.BRep import BRep_Tool
    from OCP.IFSelect import IFSelect_RetDone
    from OCP.IGESControl import IGESControl_Reader
    from OCP.STEPControl import STEPControl_Reader
    from OCP.TopAbs import TopAbs_EDGE
    from OCP.TopExp import TopExp_Explorer
    from OCP.TopoDS import TopoDS

    d, _, curves = network
    reader = (IGESControl_Reader if ext == "igs" else STEPControl_Reader)()
    assert reader.ReadFile(str(d / f"g.{ext}")) == IFSelect_RetDone
    assert reader.TransferRoots() >= 1
    explorer = TopExp_Explorer(reader.OneShape(), TopAbs_EDGE)
    found = []
    while explorer.More():
        edge = TopoDS.Edge(explorer.Current())
        curve = BRep_Tool.Curve_s(edge, 0.0, 1.0)
        found.append(curve[0] if isinstance(curve, tuple) else curve)
        explorer.Next()
    assert len(found) == 2

    def evaluator(curve):
        return lambda c: np.array([(p.X(), p.Y(), p.Z()) for p in map(curve.Value, c.u)])

    assert match_all(curves, [evaluator(c) for c in found]) <= TOLERANCE


def test_ply_holds_every_sampled_curve(network):
    d, result, _ = network
    ply = plyfile.PlyData.read(str(d / "g.ply"))
    v = ply["vertex"]
    vertices = np.c_[v["x"], v["y"], v["z"]]
    want, edges, offset = [], [], 0
    for c in result["curves"]:
        s = as_3d(c["samples"])
        if c["closed"]:
            s = s[:-1]
        want.append(s)
        n = len(s)
        edges += [(offset + i, offset + i + 1) for i in range(n - 1)]
        if c["closed"]:
            edges.append((offset + n - 1, offset))
        offset += n
    np.testing.assert_array_equal(vertices, np.vstack(want))
    e = ply["edge"]
    assert list(zip(e["vertex1"].tolist(), e["vertex2"].tolist())) == edges
