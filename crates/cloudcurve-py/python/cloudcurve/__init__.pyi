"""Type stubs of ``cloudcurve`` (the extension module ``cloudcurve._native``, re-exported).

Curve reconstruction from unorganized, thick 2D/3D point clouds after In-Kwon Lee, *Curve
reconstruction from unorganized points*, CAGD 17 (2000) 161–177, and pipe surfaces (its §6).
"""

import os
from typing import Any, Literal, Optional, Sequence, Tuple, Union, final

import numpy as np
import numpy.typing as npt

__all__ = [
    "GRAPH_VERSION",
    "RESULT_VERSION",
    "CloudcurveError",
    "Curve",
    "DegenerateError",
    "PrecisionError",
    "FallsApartError",
    "FitError",
    "Graph",
    "GraphCurve",
    "InvalidParameterError",
    "NonFiniteError",
    "NotAPipeError",
    "NotKinematicError",
    "NotCurveLikeError",
    "NotElongatedError",
    "Pipe",
    "Reconstruction",
    "Synthetic",
    "TooFewOrderedError",
    "TooFewPointsError",
    "WalkIncompleteError",
    "__version__",
    "generate",
    "graph",
    "pipe",
    "read_points",
    "reconstruct",
    "revolve",
    "Revolve",
]

__version__: str
"""The package version (the Rust workspace's)."""

RESULT_VERSION: int
"""Version of the ``cloudcurve-result`` JSON format that ``to_json()`` writes."""

GRAPH_VERSION: int
"""Version of the ``cloudcurve-graph`` JSON format that ``Graph.to_json()`` writes."""

_Float = Union[float, npt.ArrayLike]

class CloudcurveError(ValueError):
    """A refusal or failure of the library, with the message the command line prints.

    Every error the library raises is an instance of one of the subclasses below, which carry
    the error's values as attributes. ``kind`` says which (``"non_finite"``,
    ``"too_few_points"``, ``"invalid_parameter"``, ``"degenerate"``, ``"not_curve_like"``,
    ``"not_a_pipe"``, ``"fit"``, ``"read"``, ``"write"``, ``"other"``); ``detail`` is a finer
    kind for ``not_curve_like`` (the test that failed) and ``fit`` (how it failed);
    ``parameter`` names the bad parameter as the command line spells it; ``criterion`` names
    the failed pipe criterion (§6).
    """

    kind: Optional[str]
    detail: Optional[str]
    parameter: Optional[str]
    criterion: Optional[str]

class NonFiniteError(CloudcurveError):
    """A coordinate is NaN or infinite (``kind == "non_finite"``)."""

    index: int
    axis: int
    value: float

class TooFewPointsError(CloudcurveError):
    """Fewer points than a stage needs (``kind == "too_few_points"``)."""

    stage: str
    needed: int
    got: int

class InvalidParameterError(CloudcurveError):
    """A parameter out of its range or an unknown name (``kind == "invalid_parameter"``).

    ``parameter`` as the command line spells it, ``value`` as the message prints it,
    ``reason`` the valid range.
    """

    value: str
    reason: str

class DegenerateError(CloudcurveError):
    """All ``points`` points coincide (``kind == "degenerate"``)."""

    points: int

class PrecisionError(CloudcurveError):
    """Double precision cannot hold the cloud's shape (``kind == "precision"``).

    ``detail == "scale"``: the extent is outside ``min``…``max`` (rescale the coordinates);
    ``detail == "resolution"``: the steps between doubles at ``magnitude`` (``resolution``)
    exceed 1/8 of the points' median ``spacing`` (subtract an offset near the cloud).
    The other group's attributes are ``None``.
    """

    extent: Optional[float]
    min: Optional[float]
    max: Optional[float]
    magnitude: Optional[float]
    resolution: Optional[float]
    spacing: Optional[float]

class NotCurveLikeError(CloudcurveError):
    """The cloud is not one thick curve (``kind == "not_curve_like"``); the subclass says why.

    ``options``: the command-line options (keywords with ``_`` for ``-``) that can help.
    With ``detail == "too_thick"`` (the second attempt for very thick curves found a band
    ``width`` wide around a curve only ``length`` long, at ``rho0``) the error is this class
    itself and has those three attributes too; so it is with ``detail == "unsupported"`` (the
    last check of every result: only ``points_near`` of the kept points lie within
    ``distance`` of the fitted curve, or only ``curve_covered`` of it has a point within
    ``reach``).
    """

    options: list[str]

class NotElongatedError(NotCurveLikeError):
    """Most points found no elongated neighbourhood up to ``h_max`` (noise, a filled region)."""

    share: float
    rho0: float
    h_max: float

class FallsApartError(NotCurveLikeError):
    """The thin cloud falls apart into parts of ``sizes`` thin points (largest first) at gaps
    wider than ``link`` = 2h; ``component=k`` reconstructs one."""

    sizes: list[int]
    link: float

class WalkIncompleteError(NotCurveLikeError):
    """The ordering walk reached only the share ``reached`` of a cloud in one piece (it
    branches or crosses itself)."""

    reached: float
    h: float

class TooFewOrderedError(NotCurveLikeError):
    """The ordering left ``ordered`` < 2 fit points with radius ``h``."""

    ordered: int
    h: float

class NotAPipeError(CloudcurveError):
    """A pipe criterion failed (§6; ``kind == "not_a_pipe"``): ``value`` had to be at least
    (``bound == "min"``) or at most (``"max"``) ``threshold``; ``bound`` is ``None`` and
    ``value``/``threshold`` NaN for a criterion without a number (``"spine"``)."""

    value: float
    bound: Optional[Literal["min", "max"]]
    threshold: float
    reason: str

class NotKinematicError(CloudcurveError):
    """:func:`revolve` refused the points (``kind == "not_kinematic"``): ``criterion`` is
    ``"plane"`` or ``"sphere"`` (no unique axis), ``"free_form"`` or ``"profile"``; ``bound``
    is ``None`` and ``value``/``threshold`` NaN for ``"profile"``."""

    value: float
    bound: Optional[Literal["min", "max"]]
    threshold: float
    reason: str

class FitError(CloudcurveError):
    """The B-spline fit failed (``kind == "fit"``); ``detail`` is ``"overflow"`` (``radius``),
    ``"singular"`` (``periodic``, ``control_points``, ``degree``, ``points``) or
    ``"no_count_tried"``; the attributes of the other failures are ``None``."""

    radius: Optional[float]
    periodic: Optional[bool]
    control_points: Optional[int]
    degree: Optional[int]
    points: Optional[int]

@final
class Curve:
    """A non-rational B-spline curve of degree ``p`` in 2D or 3D (Piegl & Tiller eq. 3.1).

    Closed curves are stored wrapped (the last ``degree`` control points repeat the first),
    so ``scipy.interpolate.BSpline(c.knots, c.control_points, c.degree)`` is the same curve.
    """

    def __new__(
        cls,
        degree: int,
        knots: npt.ArrayLike,
        control_points: npt.ArrayLike,
        closed: bool = False,
    ) -> "Curve":
        """A curve from its degree, knot vector and control points (checked)."""

    @property
    def degree(self) -> int:
        """The degree ``p``."""

    @property
    def knots(self) -> npt.NDArray[np.float64]:
        """The knot vector, ``n + p + 1`` non-decreasing values."""

    @property
    def control_points(self) -> npt.NDArray[np.float64]:
        """The stored control points, shape ``(n, D)`` (wrapped when closed)."""

    @property
    def closed(self) -> bool:
        """Whether the curve is closed (periodic, stored wrapped)."""

    @property
    def dimension(self) -> int:
        """The dimension ``D`` (2 or 3)."""

    @property
    def domain(self) -> Tuple[float, float]:
        """The parameter domain ``(t_p, t_n)``."""

    def evaluate(self, u: _Float) -> npt.NDArray[np.float64]:
        """``C(u)`` (de Boor), shape ``u.shape + (D,)``; clamped (open) or wrapped (closed)."""

    def __call__(self, u: _Float) -> npt.NDArray[np.float64]:
        """Same as :meth:`evaluate`."""

    def derivative(self, u: _Float, order: int = 1) -> npt.NDArray[np.float64]:
        """The derivative of order ``order`` at ``u``, shape ``u.shape + (D,)``."""

    def sample(self, n: int) -> npt.NDArray[np.float64]:
        """``n`` points at evenly spaced parameters, both ends included, shape ``(n, D)``."""

    def project(
        self, points: npt.ArrayLike
    ) -> Tuple[npt.NDArray[np.float64], npt.NDArray[np.float64], npt.NDArray[np.float64]]:
        """``(u, feet, distances)`` of the closest curve point to each of ``points`` (..., D)."""

@final
class Reconstruction:
    """The result of :func:`reconstruct`: the curve, every stage, parameters, diagnostics.

    ``thin_points`` and ``ordered_points`` come with the input index of each point
    (``thin_indices``, ``ordered_indices``); ``outlier_indices`` names the input points set
    aside; ``fit_points`` and ``samples`` are new points. A pipe's spine indexes
    ``Pipe.translated`` (one point per surface point, in input order).
    """

    @property
    def dimension(self) -> int:
        """The dimension of the points (2 or 3)."""

    @property
    def input_points(self) -> int:
        """Number of input points."""

    @property
    def closed(self) -> bool:
        """Whether the curve is closed (detected by the ordering walk, §5, unless forced)."""

    @property
    def curve(self) -> Curve:
        """The fitted B-spline (§5)."""

    @property
    def degree(self) -> int:
        """The curve's degree."""

    @property
    def knots(self) -> npt.NDArray[np.float64]:
        """The curve's knot vector."""

    @property
    def control_points(self) -> npt.NDArray[np.float64]:
        """The curve's stored control points, shape ``(n, D)``."""

    @property
    def samples(self) -> npt.NDArray[np.float64]:
        """The curve at evenly spaced parameters, shape ``(samples, D)``."""

    @property
    def half_thickness(self) -> npt.NDArray[np.float64]:
        """The cloud's local half-thickness at each sample, shape ``(samples,)``."""

    @property
    def sample_parameters(self) -> npt.NDArray[np.float64]:
        """The parameter of each sample, shape ``(samples,)``."""

    @property
    def thin_points(self) -> npt.NDArray[np.float64]:
        """The thin cloud (§2–§4), shape ``(T, D)``: one point per input point that was not set
        aside as an outlier, in input order; point ``j`` is where input point
        ``thin_indices[j]`` moved."""

    @property
    def thin_indices(self) -> npt.NDArray[np.int64]:
        """Input index of each thin point, ascending, shape ``(T,)``."""

    @property
    def outlier_indices(self) -> npt.NDArray[np.int64]:
        """Input indices of the points set aside as outliers before thinning, ascending."""

    @property
    def ordered_points(self) -> npt.NDArray[np.float64]:
        """The thin points visited by the ordering walk, in curve order (§5), shape ``(M, D)``."""

    @property
    def ordered_indices(self) -> npt.NDArray[np.int64]:
        """Input index of each ordered point, shape ``(M,)``: ordered point ``i`` is
        ``thin_points[searchsorted(thin_indices, ordered_indices[i])]``."""

    @property
    def fit_points(self) -> npt.NDArray[np.float64]:
        """The points the B-spline was fitted to, in curve order (new points, not input points)."""

    @property
    def corners(self) -> list[dict[str, Any]]:
        """The sharp corners the curve keeps, in curve order: ``position``, ``angle_deg``
        (turning angle), ``parameter`` (the curve parameter, a knot of multiplicity p)."""
    @property
    def params(self) -> dict[str, Any]:
        """Every parameter value used, automatic ones included (the result's ``parameters``)."""

    @property
    def diagnostics(self) -> dict[str, Any]:
        """Per-pass reports, spacing, half-thickness, ordering and fit errors."""

    @property
    def timings(self) -> dict[str, float]:
        """Wall time of each stage in milliseconds."""

    def to_json(self, timings: bool = False, per_point: bool = False) -> str:
        """The ``cloudcurve-result`` document, as ``cloudcurve reconstruct`` writes it.

        ``per_point`` adds ``thin_points`` and ``thin_indices`` (``--per-point``)."""

@final
class Pipe:
    """The result of :func:`pipe`: radius, spine, surface error and criteria (§6)."""

    @property
    def radius(self) -> float:
        """The pipe radius (given, or estimated about the spine)."""

    @property
    def radius_uncertainty(self) -> float:
        """Standard error of the radius (spread of the distances to the spine / √points)."""

    @property
    def radius_estimate(self) -> dict[str, Any]:
        """The result's ``radius`` object."""

    @property
    def spine(self) -> Reconstruction:
        """The spine's reconstruction from the translated cloud (Fig. 17(c)–(e))."""

    @property
    def curve(self) -> Curve:
        """The spine curve."""

    @property
    def closed(self) -> bool:
        """Whether the spine is closed."""

    @property
    def spine_length(self) -> float:
        """Length of the spine."""

    @property
    def input_points(self) -> int:
        """Number of input surface points."""

    @property
    def surface_distances(self) -> npt.NDArray[np.float64]:
        """Distance of every input point to the rebuilt pipe, in input order."""

    @property
    def surface_error(self) -> dict[str, Any]:
        """Mean, RMS, max and percentiles of ``surface_distances`` (also relative to ``r``)."""

    @property
    def translated(self) -> npt.NDArray[np.float64]:
        """The points moved by ``r`` along their normals onto the axis (Fig. 17(c))."""

    @property
    def normals(self) -> npt.NDArray[np.float64]:
        """The unit normals used, oriented towards the spine."""

    @property
    def normals_estimated(self) -> bool:
        """Whether the normals were estimated by local PCA."""

    @property
    def normals_flipped(self) -> int:
        """How many normals pointed away from the spine and were flipped."""

    @property
    def criteria(self) -> list[dict[str, Any]]:
        """Every "is this a pipe?" criterion checked, with value and threshold."""

    @property
    def params(self) -> dict[str, Any]:
        """The result's ``parameters`` (the spine's, plus ``pipe``)."""

    @property
    def diagnostics(self) -> dict[str, Any]:
        """The result's ``diagnostics`` (the spine's, plus ``pipe``)."""

    def mesh(
        self, segments: int = 32
    ) -> Tuple[npt.NDArray[np.float64], npt.NDArray[np.int64]]:
        """The rebuilt pipe (Fig. 17(f)) as ``(vertices (V, 3), faces (F, 3))``."""

    def to_json(self, timings: bool = False, per_point: bool = False) -> str:
        """The pipe's ``cloudcurve-result`` document, as ``cloudcurve pipe`` writes it.

        ``per_point`` adds ``thin_points`` and ``thin_indices`` (``--per-point``)."""

@final
class GraphCurve:
    """One curve of a :class:`Graph`: B-spline, samples, half-thickness, input points, part."""

    @property
    def closed(self) -> bool:
        """Whether the curve is closed."""

    @property
    def curve(self) -> Curve:
        """The fitted B-spline."""

    @property
    def samples(self) -> npt.NDArray[np.float64]:
        """The curve sampled evenly in parameter, shape ``(samples, D)``."""

    @property
    def half_thickness(self) -> npt.NDArray[np.float64]:
        """The local half-thickness of the cloud at each sample, shape ``(samples,)``."""

    @property
    def point_indices(self) -> npt.NDArray[np.int64]:
        """Input indices (ascending) of the points assigned to the curve."""

    @property
    def part(self) -> int:
        """The part (sub-network) of the curve, 0 = the one with the most thin points."""

@final
class Graph:
    """The result of :func:`graph`: the curves of a network, its nodes, parameters and
    diagnostics."""

    @property
    def dimension(self) -> int:
        """2 or 3."""

    @property
    def input_points(self) -> int:
        """Number of input points."""

    @property
    def parts(self) -> int:
        """Number of parts (sub-networks) reconstructed."""

    @property
    def curves(self) -> list[GraphCurve]:
        """The curves, part by part."""

    @property
    def nodes(self) -> list[dict[str, Any]]:
        """The nodes: ``position`` (array), ``kind`` (``"end"``, ``"junction"``,
        ``"crossing"``) and ``curves`` (``(curve index, "start" | "end" | "through")``)."""

    @property
    def noise_indices(self) -> npt.NDArray[np.int64]:
        """Input indices of the thin points of parts too small to be curves."""

    @property
    def outlier_indices(self) -> npt.NDArray[np.int64]:
        """Input indices of the points set aside as outliers before thinning."""

    @property
    def thin_points(self) -> npt.NDArray[np.float64]:
        """The thin cloud, one point per input point kept by the outlier step."""

    @property
    def params(self) -> dict[str, Any]:
        """The document's ``parameters``."""

    @property
    def diagnostics(self) -> dict[str, Any]:
        """The document's ``diagnostics``."""

    def to_json(self, per_point: bool = False) -> str:
        """The ``cloudcurve-graph`` document, as ``cloudcurve graph`` writes it.

        ``per_point`` adds each curve's ``point_indices`` and ``diagnostics["noise_indices"]``
        (``--per-point``)."""

@final
class Synthetic:
    """A seeded synthetic cloud with its true centre curve, from :func:`generate`."""

    @property
    def name(self) -> str:
        """The shape's name (``"pipe-<spine>"`` for a pipe surface)."""

    @property
    def dimension(self) -> int:
        """The dimension of the points (2 or 3)."""

    @property
    def points(self) -> npt.NDArray[np.float64]:
        """The cloud, shape ``(N, D)``."""

    @property
    def truth(self) -> npt.NDArray[np.float64]:
        """The true centre curve as a dense polyline, shape ``(M, D)``."""

    @property
    def normals(self) -> Optional[npt.NDArray[np.float64]]:
        """Unit normals of a pipe surface, shape ``(N, 3)``; ``None`` otherwise."""

    @property
    def closed(self) -> bool:
        """Whether the centre curve is closed."""

    @property
    def mean_half_thickness(self) -> float:
        """Mean half-thickness (tube or pipe radius in 3D)."""

    @property
    def max_half_thickness(self) -> float:
        """Largest distance of a point from the centre curve (outliers excepted)."""

def reconstruct(
    points: npt.ArrayLike,
    *,
    h0: Optional[float] = None,
    eps_h: Optional[float] = None,
    rho0: Optional[float] = None,
    h_max: Optional[float] = None,
    fixed_h: bool = False,
    neighbourhood: Literal["emst", "ball"] = "emst",
    weight: Literal["cubic", "gaussian"] = "cubic",
    tolerance: Optional[float] = None,
    passes: int = 2,
    min_neighbours: int = 12,
    max_neighbours: int = 3000,
    work_points: int = 10000,
    h: Optional[float] = None,
    degree: int = 2,
    control_points: Optional[int] = None,
    fit_tolerance: Optional[float] = None,
    closed: Optional[bool] = None,
    samples: int = 1000,
    seed: int = 0,
    component: Optional[int] = None,
    keep_outliers: bool = False,
    outlier_k: int = 8,
    outlier_factor: float = 4.0,
    outlier_local_factor: float = 4.0,
    corners: bool = True,
    corner_angle: float = 30.0,
    refine: bool = True,
) -> Reconstruction:
    """Reconstructs a B-spline curve from a thick 2D or 3D point cloud (Lee 2000, §2–§5).

    The keywords are the flags of ``cloudcurve reconstruct``; ``None`` means chosen from
    the cloud (reported in ``Reconstruction.params``).
    """

def graph(
    points: npt.ArrayLike,
    *,
    h0: Optional[float] = None,
    eps_h: Optional[float] = None,
    rho0: Optional[float] = None,
    h_max: Optional[float] = None,
    fixed_h: bool = False,
    neighbourhood: Literal["emst", "ball"] = "emst",
    weight: Literal["cubic", "gaussian"] = "cubic",
    tolerance: Optional[float] = None,
    passes: int = 2,
    min_neighbours: int = 12,
    max_neighbours: int = 3000,
    work_points: int = 10000,
    h: Optional[float] = None,
    degree: int = 2,
    control_points: Optional[int] = None,
    fit_tolerance: Optional[float] = None,
    samples: int = 1000,
    seed: int = 0,
    keep_outliers: bool = False,
    outlier_k: int = 8,
    outlier_factor: float = 4.0,
    outlier_local_factor: float = 4.0,
    max_turn: float = 40.0,
    spur_factor: float = 3.0,
    min_part: int = 16,
) -> Graph:
    """Reconstructs every curve of a 2D or 3D point cloud as a network of curves, with the
    ends, junctions and crossings as nodes.

    The keywords are the flags of ``cloudcurve graph``: those of :func:`reconstruct` but
    ``component`` and ``closed``, and ``max_turn`` (degrees), ``spur_factor``, ``min_part``.
    """

def pipe(
    points: npt.ArrayLike,
    normals: Optional[npt.ArrayLike] = None,
    *,
    radius: Optional[float] = None,
    seed: int = 0,
) -> Pipe:
    """Reconstructs a pipe surface from points with or without normals (Lee 2000, §6)."""

@final
class Revolve:
    """The result of :func:`revolve`: kind, axis, pitch, profile and surface error (Fig. 1)."""

    @property
    def kind(self) -> Literal["revolution", "helical"]:
        """``"revolution"`` or ``"helical"``."""

    @property
    def axis_point(self) -> npt.NDArray[np.float64]:
        """A point of the axis (``z = 0`` of the profile)."""

    @property
    def axis_direction(self) -> npt.NDArray[np.float64]:
        """Unit direction of the axis."""

    @property
    def reference(self) -> npt.NDArray[np.float64]:
        """Unit vector perpendicular to the axis: the half-plane of the profile."""

    @property
    def pitch(self) -> float:
        """Translation along the axis per radian (0 for a surface of revolution)."""

    @property
    def lead(self) -> Optional[float]:
        """The lead a helical profile is wrapped by (``None`` when unwrapped)."""

    @property
    def sweep(self) -> tuple[float, float]:
        """Swept angles of the rebuilt surface."""

    @property
    def angular_coverage_deg(self) -> float:
        """Angle the points cover about the axis, in degrees."""

    @property
    def profile(self) -> Curve:
        """The profile curve in the half-plane ``(rho, z)``."""

    @property
    def closed(self) -> bool:
        """Whether the profile is closed."""

    @property
    def profile_samples(self) -> npt.NDArray[np.float64]:
        """The profile's samples ``(rho, z)``."""

    @property
    def profile_cloud(self) -> npt.NDArray[np.float64]:
        """Every input point in the half-plane ``(rho, z)``."""

    @property
    def surface_distances(self) -> npt.NDArray[np.float64]:
        """Each input point's distance to the rebuilt surface."""

    @property
    def surface_error(self) -> dict[str, Any]:
        """The result's ``surface_error`` object."""

    @property
    def normals_estimated(self) -> bool:
        """Whether the normals were estimated."""

    @property
    def diagnostics(self) -> dict[str, Any]:
        """The result's ``diagnostics`` object."""

    def mesh(self, segments: int = 96) -> tuple[npt.NDArray[np.float64], npt.NDArray[np.int64]]:
        """The rebuilt surface as ``(vertices, faces)``."""

    def to_json(self, timings: bool = False, per_point: bool = False) -> str:
        """The ``cloudcurve-revolve`` JSON document."""

def revolve(
    points: npt.ArrayLike,
    normals: Optional[npt.ArrayLike] = None,
    *,
    kind: Optional[Literal["revolution", "helical"]] = None,
    refine_points: int = 6000,
    seed: int = 0,
) -> Revolve:
    """Reconstructs a surface of revolution or a helical surface (Lee 2000, Fig. 1)."""

def read_points(
    path: Union[str, os.PathLike[str]],
    *,
    classes: Optional[Sequence[int]] = None,
    max_points: Optional[int] = None,
) -> tuple[npt.NDArray[np.float64], Optional[npt.NDArray[np.float64]]]:
    """Reads a point file (text, PLY, LAS/LAZ) as the command line does: ``(points, normals)``."""

def generate(
    shape: str,
    n: int = 1000,
    seed: int = 1,
    *,
    thickness: Literal["constant", "varying"] = "constant",
    ratio: float = 3.0,
    half_thickness: Optional[float] = None,
    spine: Literal["helix", "trefoil", "spiral3"] = "helix",
    radius: Optional[float] = None,
    perturbation: float = 0.02,
    random_normal_signs: bool = False,
    outliers: float = 0.0,
) -> Synthetic:
    """A seeded synthetic cloud with its known centre curve, as ``cloudcurve generate`` makes it."""
