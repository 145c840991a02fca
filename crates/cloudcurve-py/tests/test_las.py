"""LAS and LAZ files written by laspy (an independent writer) are read back to the same points,
by ``cloudcurve.read_points`` and by the command line (``--class``)."""

import json
import os
import subprocess

import numpy as np
import pytest

import cloudcurve
from cloudcurve import CloudcurveError


def _laspy():
    """laspy (with lazrs for LAZ), or a skip (a failure when $CLOUDCURVE_REQUIRE_LASPY is set,
    as in CI)."""
    if os.environ.get("CLOUDCURVE_REQUIRE_LASPY"):
        import laspy
        import lazrs  # noqa: F401
        return laspy
    laspy = pytest.importorskip("laspy")
    pytest.importorskip("lazrs")
    return laspy


def catenary(t):
    """A power line: 200 m span, 6 m sag, in projected coordinates."""
    return np.column_stack(
        [500000.0 + 200.0 * t, 4000000.0 + 20.0 * t, 120.0 - 6.0 * (1.0 - (2.0 * t - 1.0) ** 2)]
    )


def write(path, xyz, classes, version, point_format):
    laspy = _laspy()
    header = laspy.LasHeader(point_format=point_format, version=version)
    header.scales = [0.001, 0.001, 0.001]
    header.offsets = [500000.0, 4000000.0, 100.0]
    las = laspy.LasData(header)
    las.x, las.y, las.z = xyz[:, 0], xyz[:, 1], xyz[:, 2]
    las.classification = classes
    las.write(str(path))
    back = laspy.read(str(path))
    return np.column_stack([back.x, back.y, back.z]), np.asarray(back.classification)


@pytest.fixture(scope="module")
def wire_cloud():
    """A wire (class 14) over ground (class 2) and vegetation (class 5)."""
    rng = np.random.default_rng(7)
    wire = catenary(rng.uniform(0.0, 1.0, 6000)) + rng.normal(0.0, 0.03, (6000, 3))
    ground = np.column_stack(
        [
            500000.0 + rng.uniform(-10.0, 210.0, 8000),
            4000000.0 + rng.uniform(-20.0, 40.0, 8000),
            100.0 + rng.normal(0.0, 0.2, 8000),
        ]
    )
    trees = ground[:1000] + [0.0, 0.0, 8.0]
    xyz = np.vstack([wire, ground, trees])
    classes = np.concatenate([np.full(6000, 14), np.full(8000, 2), np.full(1000, 5)]).astype(np.uint8)
    order = rng.permutation(len(xyz))
    return xyz[order], classes[order]


@pytest.mark.parametrize(
    "name,version,point_format",
    [
        ("a.las", "1.2", 0),
        ("b.las", "1.2", 3),
        ("c.las", "1.4", 6),
        ("d.laz", "1.2", 1),
        ("e.laz", "1.4", 6),
        ("f.laz", "1.4", 7),
    ],
)
def test_laspy_files_read_back_to_the_same_points(tmp_path, wire_cloud, name, version, point_format):
    xyz, classes = wire_cloud
    path = tmp_path / name
    truth, truth_classes = write(path, xyz, classes, version, point_format)
    points, normals = cloudcurve.read_points(path)
    assert normals is None
    assert points.shape == (len(xyz), 3)
    # The same scaled values as laspy's, to the last bit (X · scale + offset either way).
    np.testing.assert_array_equal(points, truth)
    wires, _ = cloudcurve.read_points(path, classes=[14])
    np.testing.assert_array_equal(wires, truth[truth_classes == 14])
    both, _ = cloudcurve.read_points(str(path), classes=[2, 5])
    assert len(both) == 9000


def test_the_command_line_reconstructs_the_wire_class(tmp_path, wire_cloud, cli):
    xyz, classes = wire_cloud
    path = tmp_path / "line.laz"
    truth, truth_classes = write(path, xyz, classes, "1.4", 6)
    out = tmp_path / "line.json"
    run = subprocess.run(
        [cli, "reconstruct", str(path), "--class", "14", "-o", str(out), "-q"],
        capture_output=True,
        text=True,
    )
    assert run.returncode == 0, run.stderr
    result = json.loads(out.read_text())
    assert result["input_points"] == int((truth_classes == 14).sum())
    samples = np.asarray(result["samples"])
    # Every sample within 4 noise σ of the catenary, the span covered end to end.
    t = np.linspace(0.0, 1.0, 20001)
    dense = catenary(t)
    from scipy.spatial import cKDTree

    distance, _ = cKDTree(dense).query(samples)
    assert distance.max() < 0.12, distance.max()
    _, nearest = cKDTree(samples).query(dense)
    assert np.abs(dense - samples[nearest]).max() < 1.0

    # A class the file does not have: exit 2, the classes present named, no output.
    missing = tmp_path / "none.json"
    run = subprocess.run(
        [cli, "reconstruct", str(path), "--class", "13", "-o", str(missing)],
        capture_output=True,
        text=True,
    )
    assert run.returncode == 2
    assert "classes present: 2 (8000), 5 (1000), 14 (6000)" in run.stderr, run.stderr
    assert not missing.exists()


def test_broken_files_raise_read_errors(tmp_path, wire_cloud):
    xyz, classes = wire_cloud
    path = tmp_path / "w.laz"
    write(path, xyz, classes, "1.4", 6)
    data = path.read_bytes()
    cut = tmp_path / "cut.laz"
    cut.write_bytes(data[: len(data) // 2])
    with pytest.raises(CloudcurveError) as e:
        cloudcurve.read_points(cut)
    assert e.value.kind == "read"
    assert str(e.value).startswith(str(cut))
    with pytest.raises(FileNotFoundError):
        cloudcurve.read_points(tmp_path / "missing.las")
    with pytest.raises(CloudcurveError, match="applies to LAS/LAZ input only"):
        text = tmp_path / "a.xyz"
        text.write_text("0 0\n1 1\n")
        cloudcurve.read_points(text, classes=[14])
