"""cloudcurve.revolve: surfaces of revolution and helical surfaces from points with normals."""

import json

import numpy as np
import pytest

import cloudcurve


def torus(n=4000, seed=3, noise=0.003, axis=(0.3, -0.4, 0.866)):
    rng = np.random.default_rng(seed)
    a = np.asarray(axis, float)
    a /= np.linalg.norm(a)
    e1 = np.cross(a, [1.0, 0.0, 0.0])
    e1 /= np.linalg.norm(e1)
    e2 = np.cross(a, e1)
    theta = rng.uniform(0, 2 * np.pi, n)
    phi = rng.uniform(0, 2 * np.pi, n)
    radial = np.cos(theta)[:, None] * e1 + np.sin(theta)[:, None] * e2
    normal = np.cos(phi)[:, None] * radial + np.sin(phi)[:, None] * a
    centre = np.array([2.0, -1.0, 0.5])
    points = centre + 0.5 * radial + 0.18 * normal + noise * rng.standard_normal((n, 3))
    signs = rng.choice([-1.0, 1.0], n)[:, None]
    return points, normal * signs, a, centre


def test_a_torus_is_a_closed_surface_of_revolution_about_its_axis():
    points, normals, axis, centre = torus()
    r = cloudcurve.revolve(points, normals)
    assert r.kind == "revolution" and r.pitch == 0.0 and r.closed
    assert abs(abs(float(np.dot(r.axis_direction, axis))) - 1.0) < 1e-4
    d = r.axis_point - centre
    assert np.linalg.norm(d - np.dot(d, axis) * axis) < 0.01
    assert r.surface_error["mean"] < 0.006
    assert r.profile_cloud.shape == (4000, 2) and r.surface_distances.shape == (4000,)
    v, f = r.mesh(32)
    assert v.shape[1] == 3 and f.shape[1] == 3 and f.max() < len(v)
    doc = json.loads(r.to_json())
    assert doc["format"] == "cloudcurve-revolve" and doc["kind"] == "revolution"
    assert doc["profile"]["closed"] is True
    assert "profile_cloud" not in doc and "profile_cloud" in json.loads(r.to_json(per_point=True))


def test_without_normals_and_forced_kind():
    points, _, axis, _ = torus(n=3000)
    r = cloudcurve.revolve(points, kind="revolution")
    assert r.normals_estimated and r.kind == "revolution"
    assert abs(abs(float(np.dot(r.axis_direction, axis))) - 1.0) < 1e-3
    with pytest.raises(cloudcurve.InvalidParameterError):
        cloudcurve.revolve(points, kind="spiral")


def test_a_sphere_and_a_plane_are_refused_by_name():
    rng = np.random.default_rng(5)
    u = rng.standard_normal((3000, 3))
    u /= np.linalg.norm(u, axis=1)[:, None]
    with pytest.raises(cloudcurve.NotKinematicError) as info:
        cloudcurve.revolve(u + 0.002 * rng.standard_normal((3000, 3)), u)
    assert info.value.criterion == "sphere" and info.value.kind == "not_kinematic"
    plane = np.column_stack([rng.uniform(size=(3000, 2)), np.zeros(3000)])
    with pytest.raises(cloudcurve.NotKinematicError) as info:
        cloudcurve.revolve(plane, np.tile([0.0, 0.0, 1.0], (3000, 1)))
    assert info.value.criterion == "plane" and info.value.bound == "min"
