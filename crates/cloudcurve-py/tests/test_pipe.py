"""cloudcurve.pipe: radius, spine, mesh, refusals (paper §6)."""

import numpy as np
import pytest

import cloudcurve
from cloudcurve import CloudcurveError


@pytest.fixture(scope="module")
def helix_pipe():
    s = cloudcurve.generate("pipe", n=2000, seed=1, spine="helix", radius=0.5, perturbation=0.02, random_normal_signs=True)
    return s, cloudcurve.pipe(s.points, s.normals)


def test_radius_within_one_percent(helix_pipe):
    s, p = helix_pipe
    assert abs(p.radius - 0.5) < 0.01 * 0.5, p.radius
    assert 0.0 < p.radius_uncertainty < 0.005 * 0.5
    assert p.radius_estimate["value"] == p.radius
    assert p.radius_estimate["method"] == "normal_lines_then_spine_distance"
    assert not p.closed and not p.normals_estimated
    assert p.normals_flipped > 0  # about half of the random signs pointed outwards
    assert p.input_points == 2000


def test_spine_follows_the_true_axis(helix_pipe):
    from conftest import point_polyline_distance

    s, p = helix_pipe
    d = point_polyline_distance(p.spine.samples, s.truth)
    assert d.mean() < 0.05 * 0.5, d.mean()
    assert isinstance(p.spine, cloudcurve.Reconstruction) and p.spine.dimension == 3
    np.testing.assert_array_equal(p.curve.control_points, p.spine.control_points)
    np.testing.assert_allclose(p.curve.evaluate(p.spine.sample_parameters), p.spine.samples, atol=1e-12 * 10)
    assert p.spine_length == pytest.approx(np.linalg.norm(np.diff(p.spine.samples, axis=0), axis=1).sum())


def test_surface_error_and_per_point_arrays(helix_pipe):
    s, p = helix_pipe
    d = p.surface_distances
    assert d.shape == (2000,)
    err = p.surface_error
    assert err["mean"] == pytest.approx(d.mean()) and err["max"] == pytest.approx(d.max())
    assert err["relative_to_radius"]["rms"] < 0.05
    assert p.translated.shape == (2000, 3) and p.normals.shape == (2000, 3)
    np.testing.assert_allclose(np.linalg.norm(p.normals, axis=1), 1.0)
    names = [c["name"] for c in p.criteria]
    assert names[0] == "normal_spread" and names[-1] == "surface_rms"
    assert all(c["passed"] for c in p.criteria)
    assert p.params["pipe"]["radius_given"] is False
    assert p.diagnostics["pipe"]["criteria"] == p.criteria


def test_mesh(helix_pipe):
    _, p = helix_pipe
    vertices, faces = p.mesh(segments=16)
    assert vertices.dtype == np.float64 and vertices.shape[1] == 3
    assert faces.dtype == np.int64 and faces.shape[1] == 3
    assert faces.min() >= 0 and faces.max() < len(vertices)
    # Every ring vertex lies r from the spine; an open tube adds one centre per end cap.
    _, _, dist = p.curve.project(vertices)
    off = np.abs(dist - p.radius) > 1e-3 * p.radius
    assert off.sum() <= 2, off.sum()
    v32, f32 = p.mesh()
    assert len(v32) > len(vertices)
    with pytest.raises(CloudcurveError, match="parameter segments = 2 is invalid"):
        p.mesh(segments=2)


def test_without_normals_and_with_a_given_radius():
    s = cloudcurve.generate("pipe", n=3000, seed=3, radius=0.5)
    estimated = cloudcurve.pipe(s.points)
    assert estimated.normals_estimated
    assert abs(estimated.radius - 0.5) < 0.01 * 0.5
    given = cloudcurve.pipe(s.points.tolist(), s.normals.tolist(), radius=0.5, seed=2)
    assert given.radius == 0.5 and given.radius_estimate["method"] == "given"
    assert given.radius_estimate["local_estimate"] is None  # NaN in Rust, null in the JSON
    assert given.params["pipe"]["radius_given"] is True and given.params["seed"] == 2


def test_closed_spine():
    s = cloudcurve.generate("pipe", n=1500, seed=4, spine="trefoil", radius=0.3, random_normal_signs=True)
    p = cloudcurve.pipe(s.points, s.normals)
    assert p.closed and abs(p.radius - 0.3) < 0.01 * 0.3
    interpolate = pytest.importorskip("scipy.interpolate")
    spine = p.spine
    spline = interpolate.BSpline(spine.knots, spine.control_points, spine.degree)
    np.testing.assert_allclose(spline(spine.sample_parameters), spine.samples, rtol=0, atol=1e-9 * 10)


def test_refusals():
    rng = np.random.default_rng(1)
    plane = np.column_stack([rng.uniform(0, 10, 500), rng.uniform(0, 10, 500), np.zeros(500)])
    up = np.tile([0.0, 0.0, 1.0], (500, 1))
    with pytest.raises(CloudcurveError, match=r"^not a pipe surface: normal_spread = 0\.0000 < 0\.05") as info:
        cloudcurve.pipe(plane, up)
    assert info.value.kind == "not_a_pipe" and info.value.criterion == "normal_spread"
    assert isinstance(info.value, cloudcurve.NotAPipeError) and info.value.bound == "min"
    with pytest.raises(ValueError, match=r"points must be an array of shape \(N, 3\), got 2-dimensional shape \(500, 2\)"):
        cloudcurve.pipe(plane[:, :2])
    with pytest.raises(ValueError, match="normals must have one row per point: 499 normals for 500 points"):
        cloudcurve.pipe(plane, up[:-1])
    with pytest.raises(ValueError, match=r"normals must be an array of shape \(N, 3\)"):
        cloudcurve.pipe(plane, up[:, :2])
    with pytest.raises(CloudcurveError, match="parameter radius = -1 is invalid"):
        cloudcurve.pipe(plane, up, radius=-1.0)
    with pytest.raises(CloudcurveError, match="pipe reconstruction needs at least"):
        cloudcurve.pipe(plane[:5], up[:5])
