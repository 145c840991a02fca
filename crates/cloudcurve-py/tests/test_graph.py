"""cloudcurve.graph: curve networks. Two separate generated curves give two curves with four
free ends, each the curve ``reconstruct`` gives for its part."""

import inspect
import json

import numpy as np
import pytest

import cloudcurve
from cloudcurve import CloudcurveError


def two_curves():
    """An arc and a sine moved 12 units up, clear of it (the arc's points first)."""
    a = cloudcurve.generate("arc", n=700, seed=5).points
    b = cloudcurve.generate("sine", n=700, seed=5).points + np.array([0.0, 12.0])
    return np.vstack([a, b])


@pytest.fixture(scope="module")
def two():
    points = two_curves()
    return points, cloudcurve.graph(points)


def test_two_separate_curves_give_two_curves_and_four_ends(two):
    points, g = two
    assert isinstance(g, cloudcurve.Graph)
    assert g.dimension == 2 and g.input_points == 1400 and g.parts == 2
    assert len(g.curves) == 2
    assert len(g.nodes) == 4
    assert all(n["kind"] == "end" for n in g.nodes)
    touches = sorted(t for n in g.nodes for t in n["curves"])
    assert touches == [(0, "end"), (0, "start"), (1, "end"), (1, "start")]
    for i, c in enumerate(g.curves):
        assert isinstance(c, cloudcurve.GraphCurve) and isinstance(c.curve, cloudcurve.Curve)
        assert c.part == i and not c.closed
        assert c.samples.shape == (1000, 2) and c.half_thickness.shape == (1000,)
        assert c.point_indices.dtype == np.int64
        assert np.all(np.diff(c.point_indices) > 0)
        # Each curve's points are one of the two generated clouds.
        side = c.point_indices < 700
        assert side.all() or not side.any()
        # The half-thickness is about the generated one (arc 0.3, sine 0.2).
        want = 0.3 if side.all() else 0.2
        assert np.median(c.half_thickness) == pytest.approx(want, rel=0.35)
        # Ends: the first and last samples.
        ends = [n["position"] for n in g.nodes if (i, "start") in n["curves"] or (i, "end") in n["curves"]]
        np.testing.assert_allclose(sorted(map(tuple, ends)), sorted(map(tuple, c.samples[[0, -1]])))


def test_each_curve_is_what_reconstruct_gives_for_its_part(two):
    points, g = two
    for k, c in enumerate(g.curves):
        rec = cloudcurve.reconstruct(points, component=k)
        np.testing.assert_array_equal(c.curve.knots, rec.curve.knots)
        np.testing.assert_array_equal(c.curve.control_points, rec.curve.control_points)
        np.testing.assert_array_equal(c.samples, rec.samples)
        assert c.closed == rec.closed
    rec = cloudcurve.reconstruct(points, component=0)
    np.testing.assert_array_equal(g.thin_points, rec.thin_points)
    np.testing.assert_array_equal(g.outlier_indices, rec.outlier_indices)


def test_json_params_and_diagnostics(two):
    _, g = two
    doc = json.loads(g.to_json(per_point=True))
    assert doc["format"] == "cloudcurve-graph" and doc["version"] == cloudcurve.GRAPH_VERSION == 1
    assert doc["parameters"] == g.params and doc["diagnostics"] == g.diagnostics
    small = json.loads(g.to_json())
    assert "noise_indices" not in small["diagnostics"]
    assert all("point_indices" not in c for c in small["curves"])
    assert len(doc["curves"]) == 2 and len(doc["nodes"]) == 4
    for c, d in zip(g.curves, doc["curves"]):
        np.testing.assert_array_equal(np.array(d["samples"]), c.samples)
        np.testing.assert_array_equal(np.array(d["half_thickness"]), c.half_thickness)
        assert d["point_indices"] == c.point_indices.tolist() and d["part"] == c.part
        np.testing.assert_array_equal(np.array(d["curve"]["control_points"]), c.curve.control_points)
    assert g.to_json() == g.to_json()
    p = g.params
    assert p["max_turn_degrees"] == 40.0 and p["spur_factor"] == 3.0 and p["min_part"] == 16
    assert p["control_points"] is None and p["fit_tolerance"] is None
    d = g.diagnostics
    assert d["parts"] == 2 and d["noise_points"] == 0 and len(d["curves"]) == 2
    assert g.noise_indices.shape == (0,)
    assert "2 curves in 2 parts" in repr(g) and "GraphCurve 0 of part 0" in repr(g.curves[0])


def test_keywords_reach_the_parameters():
    g = cloudcurve.graph(two_curves(), max_turn=30.0, spur_factor=1.5, min_part=40, degree=3, samples=50, seed=2)
    p = g.params
    assert (p["max_turn_degrees"], p["spur_factor"], p["min_part"]) == (30.0, 1.5, 40)
    assert p["degree"] == 3 and p["samples"] == 50 and p["seed"] == 2
    assert all(c.samples.shape == (50, 2) for c in g.curves)


def test_signature_defaults_are_the_library_defaults():
    sig = inspect.signature(cloudcurve.graph)
    got = {k: v.default for k, v in sig.parameters.items() if k != "points"}
    want = dict(cloudcurve._native._reconstruct_defaults())
    # A network's curves are fitted smooth and not refined with every point: no component,
    # closed, corner or refine keywords.
    del want["component"], want["closed"], want["corners"], want["corner_angle"], want["refine"]
    want.update(cloudcurve._native._graph_defaults())
    assert got == want


def test_3d_curves():
    a = cloudcurve.generate("helix", n=1500, seed=2).points
    b = cloudcurve.generate("trefoil", n=1500, seed=2).points + np.array([0.0, 0.0, 40.0])
    g = cloudcurve.graph(np.vstack([a, b]))
    assert g.dimension == 3 and len(g.curves) == 2
    assert g.curves[0].samples.shape == (1000, 3)
    assert sum(c.closed for c in g.curves) == 1
    assert sorted(n["kind"] for n in g.nodes) == ["end", "end"]


def test_refusals():
    rng = np.random.default_rng(3)
    with pytest.raises(cloudcurve.NotElongatedError, match="not curve-like"):
        cloudcurve.graph(rng.uniform(0, 10, size=(2000, 2)))
    with pytest.raises(cloudcurve.InvalidParameterError) as e:
        cloudcurve.graph(two_curves(), max_turn=95.0)
    assert e.value.parameter == "max-turn"
    with pytest.raises(CloudcurveError):
        cloudcurve.graph(two_curves(), min_part=1)
    with pytest.raises(ValueError):
        cloudcurve.graph(np.zeros((10, 4)))


def test_same_json_as_the_command_line(cli, tmp_path):
    import subprocess

    from conftest import write_xyz

    points = two_curves()
    write_xyz(tmp_path / "two.xyz", points)
    subprocess.run([cli, "graph", "two.xyz", "-o", "g.json", "-q"], cwd=tmp_path, check=True)
    assert (tmp_path / "g.json").read_text() == cloudcurve.graph(points).to_json()
