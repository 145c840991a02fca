"""Shared helpers of the Python tests: the repository, the command-line binary, distances."""

import os
import pathlib
import shutil

import numpy as np
import pytest

#: The repository root (this file is crates/cloudcurve-py/tests/conftest.py).
REPO = pathlib.Path(__file__).resolve().parents[3]


def cli_path():
    """The ``cloudcurve`` binary: $CLOUDCURVE_CLI, else target/release/cloudcurve, else PATH."""
    given = os.environ.get("CLOUDCURVE_CLI")
    if given:
        return given
    built = REPO / "target" / "release" / "cloudcurve"
    if built.is_file():
        return str(built)
    return shutil.which("cloudcurve")


@pytest.fixture
def cli():
    """The command-line binary, for tests comparing with it (skipped where none is built;
    .ci/run sets CLOUDCURVE_CLI, so CI never skips them)."""
    path = cli_path()
    if path is None:
        pytest.skip("the cloudcurve binary is not built (cargo build --release -p cloudcurve-cli)")
    return path


def write_xyz(path, points):
    """Points as a text file the command line reads, every float round-tripping exactly."""
    with open(path, "w") as f:
        for p in np.asarray(points, dtype=float):
            f.write(" ".join(repr(float(c)) for c in p) + "\n")


def read_xyz(path):
    """A text file of numbers as a float64 array."""
    return np.loadtxt(path, ndmin=2)


def point_polyline_distance(points, polyline, closed=False):
    """Distance of each of ``points`` (M, D) to the polyline (K, D), by segments."""
    points = np.asarray(points, dtype=float)
    a = np.asarray(polyline, dtype=float)
    b = np.roll(a, -1, axis=0)
    if not closed:
        a, b = a[:-1], b[:-1]
    ab = b - a
    out = np.empty(len(points))
    for start in range(0, len(points), 256):
        p = points[start : start + 256, None, :]
        t = np.clip(np.einsum("mkd,kd->mk", p - a, ab) / np.einsum("kd,kd->k", ab, ab), 0.0, 1.0)
        foot = a + t[..., None] * ab
        out[start : start + 256] = np.sqrt(((p - foot) ** 2).sum(-1)).min(axis=1)
    return out


def extent(points):
    """Bounding-box diagonal."""
    points = np.asarray(points)
    return float(np.linalg.norm(points.max(axis=0) - points.min(axis=0)))
