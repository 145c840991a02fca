"""The point, polyline, sample and mesh exports read back by independent readers:
plyfile (every PLY), trimesh and meshio (OBJ, PLY and STL meshes; OBJ polyline vertices),
numpy (CSV). Counts and values are checked against the result JSON and the input cloud.
"""

import math

import numpy as np
import pytest
from scipy.interpolate import BSpline
from scipy.spatial import cKDTree

from conftest import TOLERANCE, as_3d

plyfile = pytest.importorskip("plyfile")
trimesh = pytest.importorskip("trimesh")
meshio = pytest.importorskip("meshio")


def ply_vertices(path):
    ply = plyfile.PlyData.read(str(path))
    v = ply["vertex"]
    return ply, np.c_[v["x"], v["y"], v["z"]]


def scale_of(points):
    return float(np.linalg.norm(points.max(0) - points.min(0)))


# --- points and polylines --------------------------------------------------------------


def test_points_ply_is_the_input_cloud(case):
    ply, xyz = ply_vertices(case.path("points_ply"))
    cloud = np.loadtxt(case.path("input"), comments="#")
    assert cloud.shape[1] == case.dimension
    assert len(xyz) == len(cloud) == case.result["input_points"]
    assert np.array_equal(xyz, as_3d(cloud))
    assert [e.name for e in ply.elements] == ["vertex"]


def test_thin_ply_is_the_thin_cloud(case):
    _, xyz = ply_vertices(case.path("thin_ply"))
    assert np.array_equal(xyz, as_3d(case.result["thin_points"]))


def test_curve_ply_is_the_sampled_curve_with_its_edges(case, record):
    ply, xyz = ply_vertices(case.path("curve_ply"))
    samples = case.curve.samples
    # A closed curve's last sample repeats its first; the polyline closes with an edge.
    expected = samples[:-1] if case.closed else samples
    assert len(xyz) == len(expected)
    error = float(np.abs(xyz - expected).max() / case.curve.extent)
    record("curve.ply plyfile vertices", case, error)
    assert error <= TOLERANCE
    edges = np.c_[ply["edge"]["vertex1"], ply["edge"]["vertex2"]]
    n = len(xyz)
    chain = [(i, i + 1) for i in range(n - 1)] + ([(n - 1, 0)] if case.closed else [])
    assert edges.tolist() == [list(e) for e in chain]


def test_curve_obj_vertices_and_line(case, record):
    obj = case.path("curve_obj")
    loaded = trimesh.load(str(obj), process=False)
    samples = case.curve.samples
    expected = samples[:-1] if case.closed else samples
    assert len(loaded.vertices) == len(expected)
    error = float(np.abs(np.asarray(loaded.vertices) - expected).max() / case.curve.extent)
    record("curve.obj trimesh vertices", case, error)
    assert error <= TOLERANCE
    # trimesh and meshio keep no OBJ polylines: read the one `l` element as text.
    (line,) = [l.split()[1:] for l in obj.read_text().splitlines() if l.startswith("l ")]
    n = len(expected)
    order = list(range(1, n + 1)) + ([1] if case.closed else [])
    assert [int(k) for k in line] == order


def test_samples_csv_has_the_samples_and_their_parameters(case, record):
    table = np.genfromtxt(case.path("csv"), delimiter=",", names=True)
    axes = ["x", "y", "z"][: case.dimension]
    assert list(table.dtype.names) == axes + ["u"]
    xyz = as_3d(np.c_[tuple(table[a] for a in axes)])
    error = float(np.abs(xyz - case.curve.samples).max() / case.curve.extent)
    record("samples.csv numpy values", case, error)
    assert error <= TOLERANCE
    assert np.array_equal(table["u"], case.curve.u)


# --- pipe meshes -----------------------------------------------------------------------


def test_pipe_meshes_agree_and_are_watertight(pipe_case, record):
    obj = trimesh.load(str(pipe_case.path("mesh_obj")), process=False)
    ply = trimesh.load(str(pipe_case.path("mesh_ply")), process=False)
    stl = trimesh.load(str(pipe_case.path("mesh_stl")))  # merges the STL's repeated vertices
    assert len(obj.faces) == len(ply.faces) == len(stl.faces) > 0
    assert np.array_equal(obj.vertices, ply.vertices) and np.array_equal(obj.faces, ply.faces)
    assert len(stl.vertices) == len(obj.vertices)
    # Binary STL holds f32: the same triangles, in the same order, within f32 rounding.
    scale = scale_of(np.asarray(obj.vertices))
    error = float(np.abs(stl.triangles - obj.triangles).max() / scale)
    record("pipe.stl trimesh vs pipe.obj (f32)", pipe_case, error)
    assert error <= 1e-6
    for m in (obj, ply, stl):
        assert m.is_watertight and m.is_winding_consistent
        assert m.volume > 0  # normals point out
    # Volume of a tube: the polygon's area times the spine length (within the sampling).
    r = pipe_case.result["radius"]["value"]
    length = pipe_case.result["spine"]["length"]
    segments = 32  # the default of `cloudcurve pipe --segments`
    area = 0.5 * segments * r * r * math.sin(2 * math.pi / segments)
    assert obj.volume == pytest.approx(area * length, rel=0.02)
    record("pipe mesh volume / (area x length) - 1", pipe_case, abs(obj.volume / (area * length) - 1))


def test_pipe_mesh_vertices_lie_at_the_radius_from_the_spine(pipe_case, record):
    mesh = trimesh.load(str(pipe_case.path("mesh_ply")), process=False)
    vertices = np.asarray(mesh.vertices)
    if not pipe_case.closed:
        vertices = vertices[:-2]  # the two cap centres lie on the spine
    c = pipe_case.curve
    dense = BSpline(c.knots, c.control_points, c.degree)(np.linspace(*c.domain, 200_001))
    distance, _ = cKDTree(dense).query(vertices)
    r = pipe_case.result["radius"]["value"]
    error = float(np.abs(distance - r).max() / r)
    record("pipe mesh |distance - r| / r", pipe_case, error)
    assert error < 1e-3


@pytest.mark.parametrize("ext", ["obj", "ply", "stl"])
def test_meshio_and_plyfile_read_the_meshes(pipe_case, ext):
    path = pipe_case.path(f"mesh_{ext}")
    m = meshio.read(str(path))
    ((kind, triangles),) = [(c.type, c.data) for c in m.cells]
    assert kind == "triangle"
    obj = trimesh.load(str(pipe_case.path("mesh_obj")), process=False)
    assert len(triangles) == len(obj.faces)
    assert triangles.min() >= 0 and triangles.max() < len(m.points)
    if ext == "ply":
        ply = plyfile.PlyData.read(str(path))
        faces = np.vstack(ply["face"]["vertex_indices"])
        assert np.array_equal(faces, obj.faces)
        assert len(ply["vertex"]) == len(obj.vertices)
