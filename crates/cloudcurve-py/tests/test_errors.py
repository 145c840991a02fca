"""Bad input and refusals: ValueError for arrays of the wrong shape, a subclass of
CloudcurveError with the command line's own message and the measured values for everything the
library refuses."""

import inspect
import math
import pickle
import subprocess

import numpy as np
import pytest

import cloudcurve
from cloudcurve import (
    CloudcurveError,
    DegenerateError,
    FallsApartError,
    FitError,
    InvalidParameterError,
    NonFiniteError,
    NotAPipeError,
    NotKinematicError,
    NotCurveLikeError,
    NotElongatedError,
    PrecisionError,
    TooFewOrderedError,
    TooFewPointsError,
    WalkIncompleteError,
)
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


#: Each exception class: its base, and the `kind` and `detail` it stands for.
HIERARCHY = {
    NonFiniteError: (CloudcurveError, "non_finite", None),
    TooFewPointsError: (CloudcurveError, "too_few_points", None),
    InvalidParameterError: (CloudcurveError, "invalid_parameter", None),
    DegenerateError: (CloudcurveError, "degenerate", None),
    PrecisionError: (CloudcurveError, "precision", None),
    NotCurveLikeError: (CloudcurveError, "not_curve_like", None),
    NotElongatedError: (NotCurveLikeError, "not_curve_like", "not_elongated"),
    FallsApartError: (NotCurveLikeError, "not_curve_like", "falls_apart"),
    WalkIncompleteError: (NotCurveLikeError, "not_curve_like", "walk_incomplete"),
    TooFewOrderedError: (NotCurveLikeError, "not_curve_like", "too_few_ordered"),
    NotAPipeError: (CloudcurveError, "not_a_pipe", None),
    NotKinematicError: (CloudcurveError, "not_kinematic", None),
    FitError: (CloudcurveError, "fit", None),
}


def test_the_exception_is_a_value_error_with_attributes():
    assert issubclass(CloudcurveError, ValueError)
    assert CloudcurveError.__module__ == "cloudcurve"
    e = CloudcurveError("raised from Python")
    assert e.kind is None and e.detail is None and e.parameter is None and e.criterion is None


@pytest.mark.parametrize("cls", list(HIERARCHY), ids=lambda c: c.__name__)
def test_the_subclasses(cls):
    base, kind, detail = HIERARCHY[cls]
    assert cls.__bases__ == (base,)
    assert issubclass(cls, CloudcurveError) and issubclass(cls, ValueError)
    assert cls.__module__ == "cloudcurve" and getattr(cloudcurve, cls.__name__) is cls
    assert cls.__name__ in cloudcurve.__all__
    # Raised from Python, an instance still answers the class's kind and detail.
    e = cls("raised from Python")
    assert str(e) == "raised from Python"
    assert (e.kind, e.detail, e.parameter, e.criterion) == (kind, detail, None, None)


def refusal(cls, call, *args, **kwargs):
    """The exception of class exactly ``cls`` that ``call(*args, **kwargs)`` raises."""
    with pytest.raises(CloudcurveError) as info:
        call(*args, **kwargs)
    e = info.value
    assert type(e) is cls, (type(e), str(e))
    _, kind, detail = HIERARCHY[cls]
    assert e.kind == kind
    # A FitError's detail says how the fit failed, a PrecisionError's which limit.
    if detail is not None or kind not in ("fit", "precision"):
        assert e.detail == detail
    return e


def check_options(e):
    """``options`` is a list of command-line options, each a keyword of reconstruct."""
    assert isinstance(e.options, list) and all(isinstance(o, str) for o in e.options)
    keywords = inspect.signature(cloudcurve.reconstruct).parameters
    for o in e.options:
        assert o.replace("-", "_") in keywords, o
        assert f"--{o}" in str(e), (o, str(e))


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
    e = refusal(NonFiniteError, cloudcurve.reconstruct, bad)
    assert str(e) == f"point 17 has a non-finite coordinate on axis 1: {shown}"
    assert (e.index, e.axis) == (17, 1)
    assert e.value == value or (math.isnan(e.value) and math.isnan(value))


def test_too_few_and_coincident_points():
    e = refusal(TooFewPointsError, cloudcurve.reconstruct, [[0, 0], [1, 1]])
    assert str(e) == "reconstruction needs at least 3 points, got 2"
    assert (e.stage, e.needed, e.got) == ("reconstruction", 3, 2)
    e = refusal(TooFewPointsError, cloudcurve.reconstruct, np.empty((0, 3)))
    assert str(e) == "reconstruction needs at least 3 points, got 0" and e.got == 0
    e = refusal(DegenerateError, cloudcurve.reconstruct, np.ones((10, 2)))
    assert str(e) == "the cloud has no extent: all 10 points coincide" and e.points == 10


def test_scales_and_offsets_double_precision_cannot_hold(points):
    e = refusal(PrecisionError, cloudcurve.reconstruct, points * 1e-200)
    assert e.detail == "scale" and e.max == 1e50 and e.min == 1e-50
    assert 1e-201 < e.extent < 1e-198 and e.magnitude is None
    assert "multiply the coordinates by 1e" in str(e)
    e = refusal(PrecisionError, cloudcurve.reconstruct, points * 1e200)
    assert e.detail == "scale" and e.extent > 1e199
    e = refusal(PrecisionError, cloudcurve.reconstruct, points + 1e15)
    assert e.detail == "resolution" and e.resolution == 0.125 and e.extent is None
    assert "store the coordinates relative to a nearby origin" in str(e)
    assert cloudcurve.reconstruct(points * 1e-30).curve.closed is False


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
    e = refusal(InvalidParameterError, cloudcurve.reconstruct, points, **kwargs)
    assert e.parameter == parameter
    assert isinstance(e.value, str) and isinstance(e.reason, str)
    assert str(e) == f"parameter {parameter} = {e.value} is invalid: {e.reason}"
    if message is not None:
        assert str(e) == message


def test_wrong_types_and_negative_counts(points):
    with pytest.raises(TypeError):
        cloudcurve.reconstruct(points, passes="2")
    with pytest.raises(OverflowError):
        cloudcurve.reconstruct(points, passes=-1)
    with pytest.raises(TypeError):
        cloudcurve.reconstruct(points, closed="yes")
    with pytest.raises(TypeError):
        cloudcurve.reconstruct(points, 0.7)  # every parameter is keyword-only


def noise():
    return np.random.default_rng(0).uniform(0.0, 10.0, (1500, 2))


def two_sines():
    """Two copies of a sine, 30 apart: a cloud in two parts of 800 points each."""
    a = cloudcurve.generate("sine", 800, 1).points
    return np.vstack([a, a + [0.0, 30.0]])


def cross(seed=2, n=1500):
    """Two thick bars crossing at their middles: one piece, but no single curve."""
    rng = np.random.default_rng(seed)
    along, across = rng.uniform(-5, 5, (2, n)), rng.uniform(-0.2, 0.2, (2, n))
    return np.vstack([np.column_stack([along[0], across[0]]), np.column_stack([across[1], along[1]])])


def test_noise_is_not_elongated():
    e = refusal(NotElongatedError, cloudcurve.reconstruct, noise())
    assert isinstance(e, NotCurveLikeError)
    assert str(e).startswith("the cloud is not curve-like: ")
    assert str(e).startswith(f"the cloud is not curve-like: {100 * e.share:.0f}% of the points found no elongated")
    assert 0.5 < e.share <= 1.0
    assert e.rho0 == 0.7 and e.h_max > 0.0
    assert e.options == ["h-max", "rho0"]
    check_options(e)
    e = refusal(NotElongatedError, cloudcurve.reconstruct, noise(), rho0=0.8, h_max=1.5)
    assert (e.rho0, e.h_max) == (0.8, 1.5)
    assert f"H = {e.h_max:.4f} (h-max)" in str(e)


def blob_2_to_1(seed=0, n=600):
    """An elongated Gaussian blob: elongated enough for the second attempt, too short for it."""
    rng = np.random.default_rng(seed)
    return np.column_stack([2.0 * rng.normal(size=n), rng.normal(size=n)])


def test_an_elongated_blob_is_too_thick_after_the_second_attempt():
    with pytest.raises(NotCurveLikeError) as info:
        cloudcurve.reconstruct(blob_2_to_1())
    e = info.value
    assert type(e) is NotCurveLikeError and e.kind == "not_curve_like" and e.detail == "too_thick"
    assert e.rho0 == 0.5 and e.width > 0.2 * e.length > 0.0
    assert f"band {e.width:.4f} wide around a curve only {e.length:.4f} long" in str(e)
    assert e.options == ["rho0"]
    check_options(e)
    # A given rho0 is used as given: no second attempt, the first refusal stands.
    e = refusal(NotElongatedError, cloudcurve.reconstruct, blob_2_to_1(), rho0=0.7)
    assert e.rho0 == 0.7


def test_separate_parts_fall_apart():
    parts = two_sines()
    e = refusal(FallsApartError, cloudcurve.reconstruct, parts)
    assert isinstance(e, NotCurveLikeError)
    assert e.sizes == [800, 800] and all(type(s) is int for s in e.sizes)
    assert f"falls apart into 2 separate parts (sizes 800, 800) with gaps wider than 2h = {e.link:.4f}" in str(e)
    assert e.options == ["component", "h"]
    check_options(e)
    # The link is 2h, the ordering radius a reconstruction of one part uses.
    rec = cloudcurve.reconstruct(parts, component=1)
    assert e.link == 2 * rec.params["h"]
    # A component beyond the parts is a bad parameter, naming the parts.
    e = refusal(InvalidParameterError, cloudcurve.reconstruct, parts, component=2)
    assert e.parameter == "component" and e.value == "2"
    assert e.reason.startswith("the cloud has 2 part(s) at gaps wider than 2h = ")
    assert "(sizes 800, 800); 0 is the largest" in e.reason


def test_a_crossing_walk_is_incomplete():
    e = refusal(WalkIncompleteError, cloudcurve.reconstruct, cross())
    assert isinstance(e, NotCurveLikeError)
    assert 0.0 < e.reached < 0.95 and e.h > 0.0
    assert f"reached only {100 * e.reached:.0f}% of the thin cloud (h = {e.h:.4f})" in str(e)
    assert e.options == []


def test_an_arc_too_large_to_fit_is_refused_for_its_scale_first():
    # An arc scaled to 1e155: its coordinates are finite, the squares of its extent are not.
    # The fit would overflow (FitError, detail "overflow"); the working frame refuses it first.
    arc = cloudcurve.generate("arc", 600, 3).points * 1e155
    e = refusal(PrecisionError, cloudcurve.reconstruct, arc, fixed_h=True, h0=1e155)
    assert e.detail == "scale" and e.extent > 1e155 and e.max == 1e50


def test_surfaces_that_are_not_pipes():
    rng = np.random.default_rng(1)
    plane = np.column_stack([rng.uniform(0, 10, 500), rng.uniform(0, 10, 500), np.zeros(500)])
    e = refusal(NotAPipeError, cloudcurve.pipe, plane, np.tile([0.0, 0.0, 1.0], (500, 1)))
    assert e.criterion == "normal_spread" and e.bound == "min"
    assert e.value < e.threshold == 0.05
    assert str(e) == f"not a pipe surface: normal_spread = {e.value:.4f} < {e.threshold}: {e.reason}"
    # Two pipes apart: the translated points are not one curve, a criterion without a number.
    s = cloudcurve.generate("pipe", 1200, 2)
    points = np.vstack([s.points, s.points + [100.0, 0.0, 0.0]])
    normals = np.vstack([s.normals, s.normals])
    e = refusal(NotAPipeError, cloudcurve.pipe, points, normals)
    assert e.criterion == "spine" and e.bound is None
    assert math.isnan(e.value) and math.isnan(e.threshold)
    assert e.reason.startswith("the translated points are not curve-like: the cloud falls apart")
    assert str(e) == f"not a pipe surface: spine: {e.reason}"


def test_exceptions_pickle_with_their_attributes():
    with pytest.raises(FallsApartError) as info:
        cloudcurve.reconstruct(two_sines())
    e = pickle.loads(pickle.dumps(info.value))
    assert type(e) is FallsApartError and str(e) == str(info.value)
    assert e.sizes == [800, 800] and e.link == info.value.link and e.kind == "not_curve_like"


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

    parts_path = tmp_path / "parts.xyz"
    write_xyz(parts_path, two_sines())
    with pytest.raises(InvalidParameterError) as info:
        cloudcurve.reconstruct(two_sines(), component=2)
    assert str(info.value) == cli_error(cli, ["reconstruct", str(parts_path), "-o", out, "--component", "2"])

    two_path = tmp_path / "two.xyz"
    write_xyz(two_path, [[0.0, 0.0], [1.0, 1.0]])
    with pytest.raises(CloudcurveError) as info:
        cloudcurve.reconstruct([[0.0, 0.0], [1.0, 1.0]])
    assert f"{two_path}: {info.value}" == cli_error(cli, ["reconstruct", str(two_path), "-o", out])


    with pytest.raises(CloudcurveError) as info:
        cloudcurve.generate("blob")
    assert str(info.value) == cli_error(cli, ["generate", "blob", "-o", str(tmp_path / "g.xyz")])
    assert type(info.value) is InvalidParameterError
    assert info.value.kind == "invalid_parameter" and info.value.parameter == "shape"
    assert info.value.value == '"blob"' and info.value.reason.startswith("expected one of sine")
    with pytest.raises(CloudcurveError) as info:
        cloudcurve.generate("spiral", half_thickness=5.0)
    assert str(info.value) == cli_error(cli, ["generate", "spiral", "--half-thickness", "5", "-o", str(tmp_path / "g.xyz")])
    with pytest.raises(CloudcurveError) as info:
        cloudcurve.generate("pipe", spine="ellipse")
    assert str(info.value) == cli_error(cli, ["generate", "pipe", "--spine", "ellipse", "-o", str(tmp_path / "g.xyz")])


@pytest.mark.parametrize("name", ["noise", "cross", "parts"])
def test_not_curve_like_messages_are_the_command_lines(cli, tmp_path, name):
    cloud = {"noise": noise, "cross": cross, "parts": two_sines}[name]()
    path = tmp_path / f"{name}.xyz"
    write_xyz(path, cloud)
    with pytest.raises(NotCurveLikeError) as info:
        cloudcurve.reconstruct(cloud)
    assert f"{path}: {info.value}" == cli_error(cli, ["reconstruct", str(path), "-o", str(tmp_path / "out.json")])


def test_generate_rejects_bad_values():
    with pytest.raises(CloudcurveError, match='parameter thickness = "wavy" is invalid'):
        cloudcurve.generate("sine", thickness="wavy")
    with pytest.raises(CloudcurveError, match="parameter points = 0 is invalid"):
        cloudcurve.generate("sine", 0)
    with pytest.raises(CloudcurveError, match="parameter ratio = 0.5 is invalid"):
        cloudcurve.generate("sine", thickness="varying", ratio=0.5)
    for bad in [-0.1, 1.5, float("nan")]:
        e = refusal(InvalidParameterError, cloudcurve.generate, "sine", outliers=bad)
        assert e.parameter == "outliers" and e.reason == "must be a fraction in [0, 1]"


def test_curve_constructor_refuses_bad_representations():
    with pytest.raises(InvalidParameterError) as info:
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
