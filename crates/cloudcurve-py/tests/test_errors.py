"""Bad input and refusals: ValueError for arrays of the wrong shape, CloudcurveError with the
command line's own message for everything the library refuses."""

import subprocess

import numpy as np
import pytest

import cloudcurve
from cloudcurve import CloudcurveError
from conftest import write_xyz

PREFIX = "cloudcurve: error: "


def cli_error(cli, args):
    """The message the command line prints for a failing run, without its prefix."""
    run = subprocess.run([cli, *args], capture_output=True, text=True)
    assert run.returncode == 2, run
    line = run.stderr.strip()
    assert line.startswith(PREFIX), line
    return line[len(PREFIX) :]


@pytest.fixture(scope="module")
def points():
    return cloudcurve.generate("arc", n=600, seed=3).points


def test_the_exception_is_a_value_error_with_attributes():
    assert issubclass(CloudcurveError, ValueError)
    assert CloudcurveError.__module__ == "cloudcurve"
    e = CloudcurveError("raised from Python")
    assert e.kind is None and e.parameter is None and e.criterion is None


@pytest.mark.parametrize(
    "bad, message",
    [
        (np.zeros((5, 4)), r"points must be an array of shape \(N, 2\) or \(N, 3\), got 2-dimensional shape \(5, 4\)"),
        (np.zeros(6), r"got 1-dimensional shape \(6,\)"),
        (np.zeros((4, 3, 1)), r"got 3-dimensional shape \(4, 3, 1\)"),
        (3.0, r"got 0-dimensional shape \(\)"),
        ([], r"got 1-dimensional shape \(0,\)"),
        ([[1, 2], [3]], r"points must be numbers convertible to float64"),
        ([["a", "b"], ["c", "d"]], r"points must be numbers convertible to float64: could not convert string"),
    ],
)
def test_shape_and_type_errors_are_value_errors(bad, message):
    with pytest.raises(ValueError, match=message) as info:
        cloudcurve.reconstruct(bad)
    assert not isinstance(info.value, CloudcurveError)


def test_objects_that_are_not_numbers_are_type_errors():
    with pytest.raises(TypeError, match="points must be numbers convertible to float64"):
        cloudcurve.reconstruct([[{}, {}], [{}, {}]])


@pytest.mark.parametrize("value, shown", [(np.nan, "NaN"), (np.inf, "inf"), (-np.inf, "-inf")])
def test_non_finite_points_name_the_point(points, value, shown):
    bad = points.copy()
    bad[17, 1] = value
    with pytest.raises(CloudcurveError) as info:
        cloudcurve.reconstruct(bad)
    assert str(info.value) == f"point 17 has a non-finite coordinate on axis 1: {shown}"
    assert info.value.kind == "non_finite"


def test_too_few_and_coincident_points():
    with pytest.raises(CloudcurveError, match=r"^reconstruction needs at least 3 points, got 2$") as info:
        cloudcurve.reconstruct([[0, 0], [1, 1]])
    assert info.value.kind == "too_few_points"
    with pytest.raises(CloudcurveError, match=r"^reconstruction needs at least 3 points, got 0$"):
        cloudcurve.reconstruct(np.empty((0, 3)))
    with pytest.raises(CloudcurveError, match=r"^the cloud has no extent: all 10 points coincide$") as info:
        cloudcurve.reconstruct(np.ones((10, 2)))
    assert info.value.kind == "degenerate"


@pytest.mark.parametrize(
    "kwargs, parameter, message",
    [
        ({"rho0": 1.5}, "rho0", "parameter rho0 = 1.5 is invalid: must lie strictly between 0 and 1"),
        ({"h0": -1.0}, "h0", None),
        ({"eps_h": float("nan")}, "eps-h", None),
        ({"passes": 0}, "passes", None),
        ({"min_neighbours": 2}, "min-neighbours", None),
        ({"work_points": 10}, "work-points", None),
        ({"h": 0.0}, "h", "parameter h = 0 is invalid: the ordering radius must be a positive number"),
        ({"samples": 1}, "samples", "parameter samples = 1 is invalid: at least 2 samples are needed"),
        (
            {"neighbourhood": "knn"},
            "neighbourhood",
            'parameter neighbourhood = "knn" is invalid: unknown neighbourhood "knn": expected emst or ball',
        ),
        ({"weight": "box"}, "weight", 'parameter weight = "box" is invalid: unknown weight "box": expected gaussian or cubic'),
    ],
)
def test_bad_parameters_name_the_parameter(points, kwargs, parameter, message):
    with pytest.raises(CloudcurveError) as info:
        cloudcurve.reconstruct(points, **kwargs)
    assert info.value.kind == "invalid_parameter"
    assert info.value.parameter == parameter
    assert str(info.value).startswith(f"parameter {parameter} = ")
    if message is not None:
        assert str(info.value) == message


def test_wrong_types_and_negative_counts(points):
    with pytest.raises(TypeError):
        cloudcurve.reconstruct(points, passes="2")
    with pytest.raises(OverflowError):
        cloudcurve.reconstruct(points, passes=-1)
    with pytest.raises(TypeError):
        cloudcurve.reconstruct(points, closed="yes")
    with pytest.raises(TypeError):
        cloudcurve.reconstruct(points, 0.7)  # every parameter is keyword-only


def test_noise_is_not_curve_like():
    noise = np.random.default_rng(0).uniform(0.0, 10.0, (1500, 2))
    with pytest.raises(CloudcurveError, match=r"^the cloud is not curve-like: \d+% of the points found no elongated") as info:
        cloudcurve.reconstruct(noise)
    assert info.value.kind == "not_curve_like"


def test_messages_are_the_command_lines(cli, tmp_path, points):
    """Library errors carry exactly the text the CLI prints (after `cloudcurve: error: ` and,
    for errors about the points, the file name)."""
    src = tmp_path / "arc.xyz"
    write_xyz(src, points)
    out = str(tmp_path / "out.json")
    with pytest.raises(CloudcurveError) as info:
        cloudcurve.reconstruct(points, rho0=1.5)
    assert str(info.value) == cli_error(cli, ["reconstruct", str(src), "-o", out, "--rho0", "1.5"])
    with pytest.raises(CloudcurveError) as info:
        cloudcurve.reconstruct(points, min_neighbours=5, max_neighbours=4)
    assert str(info.value) == cli_error(
        cli, ["reconstruct", str(src), "-o", out, "--min-neighbours", "5", "--max-neighbours", "4"]
    )

    noise_path = tmp_path / "noise.xyz"
    noise = np.random.default_rng(0).uniform(0.0, 10.0, (1500, 2))
    write_xyz(noise_path, noise)
    with pytest.raises(CloudcurveError) as info:
        cloudcurve.reconstruct(noise)
    assert f"{noise_path}: {info.value}" == cli_error(cli, ["reconstruct", str(noise_path), "-o", out])

    two_path = tmp_path / "two.xyz"
    write_xyz(two_path, [[0.0, 0.0], [1.0, 1.0]])
    with pytest.raises(CloudcurveError) as info:
        cloudcurve.reconstruct([[0.0, 0.0], [1.0, 1.0]])
    assert f"{two_path}: {info.value}" == cli_error(cli, ["reconstruct", str(two_path), "-o", out])

    parts_path = tmp_path / "parts.xyz"
    a = cloudcurve.generate("sine", 800, 1).points
    parts = np.vstack([a, a + [0.0, 30.0]])
    write_xyz(parts_path, parts)
    with pytest.raises(CloudcurveError, match="separate parts") as info:
        cloudcurve.reconstruct(parts)
    assert f"{parts_path}: {info.value}" == cli_error(cli, ["reconstruct", str(parts_path), "-o", out])

    with pytest.raises(CloudcurveError) as info:
        cloudcurve.generate("blob")
    assert str(info.value) == cli_error(cli, ["generate", "blob", "-o", str(tmp_path / "g.xyz")])
    assert info.value.kind == "invalid_parameter" and info.value.parameter == "shape"
    with pytest.raises(CloudcurveError) as info:
        cloudcurve.generate("spiral", half_thickness=5.0)
    assert str(info.value) == cli_error(cli, ["generate", "spiral", "--half-thickness", "5", "-o", str(tmp_path / "g.xyz")])
    with pytest.raises(CloudcurveError) as info:
        cloudcurve.generate("pipe", spine="ellipse")
    assert str(info.value) == cli_error(cli, ["generate", "pipe", "--spine", "ellipse", "-o", str(tmp_path / "g.xyz")])


def test_generate_rejects_bad_values():
    with pytest.raises(CloudcurveError, match='parameter thickness = "wavy" is invalid'):
        cloudcurve.generate("sine", thickness="wavy")
    with pytest.raises(CloudcurveError, match="parameter points = 0 is invalid"):
        cloudcurve.generate("sine", 0)
    with pytest.raises(CloudcurveError, match="parameter ratio = 0.5 is invalid"):
        cloudcurve.generate("sine", thickness="varying", ratio=0.5)


def test_curve_constructor_refuses_bad_representations():
    with pytest.raises(CloudcurveError) as info:
        cloudcurve.Curve(2, [0, 0, 0, 1, 1], [[0, 0], [1, 1], [2, 0]])
    assert info.value.parameter == "knots"
    assert str(info.value) == "parameter knots = 5 knots is invalid: 3 control points of degree 2 need 6 knots"
    with pytest.raises(CloudcurveError) as info:
        cloudcurve.Curve(0, [0, 1], [[0, 0]])
    assert info.value.parameter == "degree"
    with pytest.raises(ValueError, match="knots must be a 1-dimensional array"):
        cloudcurve.Curve(2, [[0, 0, 0, 1, 1, 1]], [[0, 0], [1, 1], [2, 0]])
    with pytest.raises(ValueError, match=r"control_points must be an array of shape \(N, 2\) or \(N, 3\)"):
        cloudcurve.Curve(1, [0, 0, 1, 1], [0, 1])
