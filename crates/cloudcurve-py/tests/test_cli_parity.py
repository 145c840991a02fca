"""The Python results are the command line's: the same JSON bytes for the same points and
parameters, and the same generated clouds."""

import subprocess

import numpy as np
import pytest

import cloudcurve
from conftest import read_xyz, write_xyz


def run(cli, *args):
    subprocess.run([cli, *map(str, args)], check=True, capture_output=True)


@pytest.mark.parametrize(
    "shape, kwargs, flags",
    [
        ("spiral", {}, []),
        (
            "ellipse",
            {"rho0": 0.8, "passes": 3, "control_points": 30, "seed": 5, "samples": 1200, "weight": "gaussian"},
            ["--rho0", "0.8", "--passes", "3", "--control-points", "30", "--seed", "5", "--samples", "1200", "--weight", "gaussian"],
        ),
        ("helix", {"closed": True, "degree": 3}, ["--closed", "--degree", "3"]),
        ("trefoil", {"closed": False, "fixed_h": True, "h0": 0.5, "neighbourhood": "ball"}, ["--open", "--fixed-h", "--h0", "0.5", "--neighbourhood", "ball"]),
    ],
)
def test_reconstruct_json_is_byte_identical(cli, tmp_path, shape, kwargs, flags):
    pts = cloudcurve.generate(shape, n=1500, seed=6).points
    src, out = tmp_path / "cloud.xyz", tmp_path / "out.json"
    write_xyz(src, pts)
    run(cli, "reconstruct", src, "-o", out, "--quiet", *flags)
    assert cloudcurve.reconstruct(pts, **kwargs).to_json() == out.read_text()


def test_pipe_json_is_byte_identical(cli, tmp_path):
    s = cloudcurve.generate("pipe", n=1500, seed=2, spine="spiral3", radius=0.4, random_normal_signs=True)
    src, out = tmp_path / "pipe.xyz", tmp_path / "pipe.json"
    write_xyz(src, np.hstack([s.points, s.normals]))
    run(cli, "pipe", src, "-o", out, "--quiet", "--seed", "3")
    assert cloudcurve.pipe(s.points, s.normals, seed=3).to_json() == out.read_text()
    run(cli, "pipe", src, "-o", out, "--quiet", "--radius", "0.4")
    assert cloudcurve.pipe(s.points, s.normals, radius=0.4).to_json() == out.read_text()


@pytest.mark.parametrize(
    "args, kwargs",
    [
        (["spiral", "-n", "500", "--seed", "3"], {"shape": "spiral", "n": 500, "seed": 3}),
        (["sine", "--thickness", "varying", "--ratio", "2.5"], {"shape": "sine", "thickness": "varying", "ratio": 2.5}),
        (["trefoil", "-n", "700", "--half-thickness", "0.15"], {"shape": "trefoil", "n": 700, "half_thickness": 0.15}),
        (["sine", "-n", "900", "--seed", "4", "--outliers", "0.05"], {"shape": "sine", "n": 900, "seed": 4, "outliers": 0.05}),
    ],
)
def test_generate_matches_the_command_line(cli, tmp_path, args, kwargs):
    out, truth = tmp_path / "cloud.xyz", tmp_path / "truth.xyz"
    run(cli, "generate", *args, "-o", out, "--truth", truth)
    s = cloudcurve.generate(**kwargs)
    np.testing.assert_array_equal(read_xyz(out), s.points)
    np.testing.assert_array_equal(read_xyz(truth), s.truth)


def test_generate_pipe_matches_the_command_line(cli, tmp_path):
    out = tmp_path / "pipe.xyz"
    run(cli, "generate", "pipe", "--spine", "trefoil", "-n", "400", "--radius", "0.3", "--perturbation", "0.01", "--random-normal-signs", "-o", out)
    s = cloudcurve.generate("pipe", 400, spine="trefoil", radius=0.3, perturbation=0.01, random_normal_signs=True)
    np.testing.assert_array_equal(read_xyz(out), np.hstack([s.points, s.normals]))
    run(cli, "generate", "pipe", "-n", "400", "--outliers", "0.1", "-o", out)
    s = cloudcurve.generate("pipe", 400, outliers=0.1)
    assert len(s.points) == 440
    np.testing.assert_array_equal(read_xyz(out), np.hstack([s.points, s.normals]))
