"""Every index a Reconstruction reports names the input point it claims to, checked by
coordinates: with outliers set aside before thinning, and with ``component``."""

import json

import numpy as np
import pytest

import cloudcurve
from conftest import point_polyline_distance


def check_indices(points, rec, reach):
    """Checks the per-point arrays of ``rec`` against the input ``points``.

    ``reach[i]`` bounds how far the thinned image of input point ``i`` may lie from it: its
    distance from the true centre curve plus the largest half-thickness (the thin cloud lies
    within about a half-thickness of the centre, while a wrong index lands on a random point
    of the cloud, a stretch of curve away)."""
    n = len(points)
    thin, thin_idx = rec.thin_points, rec.thin_indices
    outliers = rec.outlier_indices
    assert thin_idx.dtype == np.int64 and outliers.dtype == np.int64
    assert thin_idx.shape == (len(thin),)
    # The thin points and the outliers partition the input, each ascending.
    assert np.all(np.diff(thin_idx) > 0) and np.all(np.diff(outliers) > 0)
    np.testing.assert_array_equal(np.sort(np.concatenate([thin_idx, outliers])), np.arange(n))

    d = np.linalg.norm(thin - points[thin_idx], axis=1)
    bad = np.flatnonzero(d > reach[thin_idx])
    assert bad.size == 0, f"thin points {bad[:5]} lie {d[bad[:5]]} from their input points"

    ordered, ordered_idx = rec.ordered_points, rec.ordered_indices
    assert ordered_idx.shape == (len(ordered),) and ordered_idx.dtype == np.int64
    assert np.all((0 <= ordered_idx) & (ordered_idx < n))
    d = np.linalg.norm(ordered - points[ordered_idx], axis=1)
    bad = np.flatnonzero(d > reach[ordered_idx])
    assert bad.size == 0, f"ordered points {bad[:5]} lie {d[bad[:5]]} from their input points"
    # Ordered point i is the thin point of input point ordered_indices[i] (none is an outlier).
    j = np.searchsorted(thin_idx, ordered_idx)
    np.testing.assert_array_equal(thin_idx[j], ordered_idx)
    np.testing.assert_allclose(thin[j], ordered, rtol=0, atol=1e-9)

    start = rec.diagnostics["ordering"]["start"]
    assert start in set(thin_idx.tolist()), "the ordering starts at a point that was not thinned"

    doc = json.loads(rec.to_json(per_point=True))
    assert doc["thin_indices"] == thin_idx.tolist()
    small = json.loads(rec.to_json())
    assert "thin_indices" not in small and "thin_points" not in small
    assert small["ordered_indices"] == ordered_idx.tolist()
    assert doc["ordered_indices"] == ordered_idx.tolist()
    assert doc["diagnostics"]["outliers"]["rejected_indices"] == outliers.tolist()


def test_indices_name_input_points_with_outliers():
    # A sine with 5 % outliers: before the indices were mapped back to the input, they named
    # thin points and so pointed at input points far from the ordered ones.
    syn = cloudcurve.generate("sine", n=4000, seed=3, outliers=0.05)
    pts = syn.points
    assert len(pts) == 4200
    rec = cloudcurve.reconstruct(pts)
    assert len(rec.outlier_indices) > 0
    assert len(rec.thin_points) == len(pts) - len(rec.outlier_indices)
    reach = point_polyline_distance(pts, syn.truth, syn.closed) + syn.max_half_thickness
    check_indices(pts, rec, reach)
    # The points set aside are the scattered ones: far from the curve, mostly.
    far = point_polyline_distance(pts[rec.outlier_indices], syn.truth) > syn.max_half_thickness
    assert far.mean() > 0.9, far.mean()


def test_without_outliers_the_thin_cloud_is_the_input():
    syn = cloudcurve.generate("spiral", n=1500, seed=2)
    rec = cloudcurve.reconstruct(syn.points, keep_outliers=True)
    assert len(rec.outlier_indices) == 0
    np.testing.assert_array_equal(rec.thin_indices, np.arange(1500))
    reach = point_polyline_distance(syn.points, syn.truth) + syn.max_half_thickness
    check_indices(syn.points, rec, reach)


@pytest.mark.parametrize("component", [0, 1])
def test_indices_name_input_points_of_a_component(component):
    # Two copies of an arc side by side, the second half as dense (so component 1), with
    # outliers around the first: every index space (kept, component) is in play.
    syn = cloudcurve.generate("arc", n=3000, seed=5, outliers=0.02)
    shift = np.array([40.0, 0.0])
    first = syn.points
    pts = np.vstack([first, first[::2] + shift])
    rec = cloudcurve.reconstruct(pts, component=component)
    to_centre = np.minimum(
        point_polyline_distance(pts, syn.truth), point_polyline_distance(pts - shift, syn.truth)
    )
    check_indices(pts, rec, to_centre + syn.max_half_thickness)
    # Every ordered point is an input point of the part asked for.
    in_second = rec.ordered_indices >= len(first)
    assert np.all(in_second) if component == 1 else not np.any(in_second)
    # The thin cloud is the whole cloud's; the curve follows the part asked for.
    assert len(rec.thin_points) == len(pts) - len(rec.outlier_indices)
    assert np.all((rec.samples[:, 0] > 20.0) == (component == 1))


def test_pipe_spine_indices_name_surface_points():
    s = cloudcurve.generate("pipe", n=2000, seed=4, spine="helix")
    p = cloudcurve.pipe(s.points, s.normals)
    spine = p.spine
    translated = p.translated
    assert translated.shape == s.points.shape and p.surface_distances.shape == (len(s.points),)
    # The spine's input is the translated cloud: its indices name surface points, whose
    # translated images lie about the axis.
    reach = point_polyline_distance(translated, s.truth) + 0.2 * p.radius
    check_indices(translated, spine, reach)
