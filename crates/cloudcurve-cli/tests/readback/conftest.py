"""Fixtures of the read-back tests: run the built `cloudcurve` binary on generated clouds,
once per case, with every export, and collect the measured errors for a summary.

The binary is $CLOUDCURVE_BIN, or target/release/cloudcurve of this workspace.
"""

import json
import os
import subprocess
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
import pytest

ROOT = Path(__file__).resolve().parents[4]
BIN = Path(os.environ.get("CLOUDCURVE_BIN", ROOT / "target" / "release" / "cloudcurve"))

#: Largest allowed difference between a reader's curve and our samples, as a fraction of
#: the samples' bounding-box diagonal.
TOLERANCE = 1e-9

#: name -> (generate arguments, dimension, closed)
CURVE_CASES = {
    "2d-open": (["spiral", "-n", "2000", "--seed", "1"], 2, False),
    "2d-closed": (["ellipse", "-n", "2000", "--seed", "2"], 2, True),
    "3d-open": (["helix", "-n", "3000", "--seed", "3"], 3, False),
    "3d-closed": (["trefoil", "-n", "3000", "--seed", "4"], 3, True),
}

#: name -> (generate arguments, closed)
PIPE_CASES = {
    "pipe-closed": (["pipe", "--spine", "trefoil", "-n", "1500", "--radius", "0.3", "--seed", "5"], True),
    "pipe-open": (["pipe", "--spine", "helix", "-n", "1500", "--radius", "0.4", "--seed", "6"], False),
}

CAD_EXTENSIONS = ("dxf", "igs", "step")

#: (check, case, measured value) of every error measured, printed at the end.
MEASURED = []


def run(args, cwd):
    """Runs the binary; fails the test with its stderr unless it succeeds."""
    if not BIN.exists():
        pytest.fail(f"{BIN} not found: build it with `cargo build --release -p cloudcurve-cli`")
    p = subprocess.run([str(BIN), *args], cwd=cwd, capture_output=True, text=True)
    assert p.returncode == 0, f"cloudcurve {' '.join(args)}: {p.stderr}"
    return p


def as_3d(points):
    """(n, 2) or (n, 3) as (n, 3), z = 0 for 2D."""
    a = np.asarray(points, dtype=float)
    return a if a.shape[1] == 3 else np.c_[a, np.zeros(len(a))]


def sample_parameters(domain, n):
    """Where `BSpline::sample` evaluates: u0 + (u1 - u0) i / (n - 1), exactly u1 last."""
    u0, u1 = domain
    u = np.array([u0 + (u1 - u0) * i / (n - 1) for i in range(n)])
    u[-1] = u1
    return u


@dataclass
class Curve:
    """A curve of a result JSON: what a reader must reproduce."""

    degree: int
    knots: np.ndarray
    control_points: np.ndarray
    periodic: bool
    domain: tuple
    samples: np.ndarray  # (n, 3)
    u: np.ndarray  # the samples' parameters

    @classmethod
    def of(cls, result):
        c = result["curve"]
        samples = as_3d(result["samples"])
        return cls(
            degree=c["degree"],
            knots=np.array(c["knots"]),
            control_points=as_3d(c["control_points"]),
            periodic=c["periodic"],
            domain=tuple(c["domain"]),
            samples=samples,
            u=sample_parameters(c["domain"], len(samples)),
        )

    @property
    def extent(self):
        return float(np.linalg.norm(self.samples.max(0) - self.samples.min(0)))

    def error(self, points):
        """Largest distance of `points` (n, 3) from the samples, over the extent."""
        return float(np.linalg.norm(np.asarray(points) - self.samples, axis=1).max() / self.extent)


@dataclass
class Run:
    """One case: its files and the result JSON."""

    name: str
    dir: Path
    dimension: int
    closed: bool
    result: dict
    curve: Curve
    files: dict = field(default_factory=dict)

    def path(self, key):
        return self.dir / self.files[key]


_RUNS = {}


def _curve_run(name, base):
    generate, dimension, closed = CURVE_CASES[name]
    d = base / name
    d.mkdir()
    run(["generate", *generate, "-o", "cloud.xyz"], d)
    files = {ext: f"curve.{ext}" for ext in CAD_EXTENSIONS}
    files.update(
        {
            "input": "cloud.xyz",
            "points_ply": "points.ply",
            "thin_ply": "thin.ply",
            "curve_ply": "curve.ply",
            "curve_obj": "curve.obj",
            "csv": "samples.csv",
        }
    )
    args = ["reconstruct", "cloud.xyz", "-o", "result.json", "-q", "--per-point"]
    for ext in CAD_EXTENSIONS:
        args += ["--cad", files[ext]]
    args += ["--points-ply", files["points_ply"], "--thin-ply", files["thin_ply"]]
    args += ["--curve-ply", files["curve_ply"], "--curve-obj", files["curve_obj"]]
    args += ["--samples-csv", files["csv"]]
    run(args, d)
    result = json.loads((d / "result.json").read_text())
    assert result["dimension"] == dimension and result["closed"] == closed, name
    return Run(name, d, dimension, closed, result, Curve.of(result), files)


def _pipe_run(name, base):
    generate, closed = PIPE_CASES[name]
    d = base / name
    d.mkdir()
    run(["generate", *generate, "-o", "pipe.xyz"], d)
    files = {ext: f"spine.{ext}" for ext in CAD_EXTENSIONS}
    files.update({f"mesh_{m}": f"pipe.{m}" for m in ("obj", "ply", "stl")})
    args = ["pipe", "pipe.xyz", "-o", "pipe.json", "-q"]
    for ext in CAD_EXTENSIONS:
        args += ["--cad", files[ext]]
    for m in ("obj", "ply", "stl"):
        args += ["--mesh", files[f"mesh_{m}"]]
    run(args, d)
    result = json.loads((d / "pipe.json").read_text())
    assert result["closed"] == closed, name
    spine = Curve.of(result["spine"])
    return Run(name, d, 3, closed, result, spine, files)


@pytest.fixture(scope="session")
def base(tmp_path_factory):
    return tmp_path_factory.mktemp("readback")


def get_run(name, base):
    """The run of case `name`, made on first use."""
    if name not in _RUNS:
        make = _curve_run if name in CURVE_CASES else _pipe_run
        _RUNS[name] = make(name, base)
    return _RUNS[name]


@pytest.fixture(params=sorted(CURVE_CASES))
def case(request, base):
    """A reconstructed curve with every export (2D/3D, open/closed)."""
    return get_run(request.param, base)


@pytest.fixture(params=sorted(PIPE_CASES))
def pipe_case(request, base):
    """A reconstructed pipe (open and closed) with its spine CAD files and meshes."""
    return get_run(request.param, base)


@pytest.fixture(params=sorted(CURVE_CASES) + sorted(PIPE_CASES))
def any_curve(request, base):
    """Every curve with CAD files: the reconstructed ones and the pipe spines."""
    return get_run(request.param, base)


@pytest.fixture
def record():
    def record(check, run, value):
        MEASURED.append((check, run.name, value))

    return record


def pytest_terminal_summary(terminalreporter):
    if not MEASURED:
        return
    terminalreporter.section(
        "read-back: largest error / extent per reader (bound 1e-9, unless a check names another)"
    )
    for check, name, value in sorted(MEASURED):
        terminalreporter.write_line(f"{check:<40} {name:<12} {value:.3e}")
