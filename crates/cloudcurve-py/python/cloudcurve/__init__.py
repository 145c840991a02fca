"""Curve reconstruction from unorganized, thick 2D/3D point clouds and pipe surfaces.

After In-Kwon Lee, *Curve reconstruction from unorganized points*, Computer Aided Geometric
Design 17 (2000) 161–177: moving least-squares thinning with neighbourhoods along the
Euclidean minimum spanning tree (§2–§4), ordering of the thin cloud (§5), a least-squares
B-spline fit (§5) and pipe surfaces from points with normals (§6).

>>> import cloudcurve
>>> cloud = cloudcurve.generate("spiral", n=2000, seed=1)
>>> rec = cloudcurve.reconstruct(cloud.points)
>>> rec.curve.evaluate([0.0, 0.5, 1.0]).shape
(3, 2)

Functions: :func:`reconstruct`, :func:`graph`, :func:`pipe`, :func:`revolve`, :func:`generate`,
:func:`read_points` (text, PLY and LAS/LAZ files as the command line reads them). Results:
:class:`Reconstruction`, :class:`Graph` (of :class:`GraphCurve`), :class:`Pipe`, :class:`Curve`,
:class:`Synthetic`.

Errors: everything the library refuses raises a subclass of :class:`CloudcurveError` (itself a
``ValueError``) whose ``str()`` is the command line's message and whose attributes are the
measured values::

    CloudcurveError                 kind, detail, parameter, criterion
    ├── NonFiniteError              index, axis, value
    ├── TooFewPointsError           stage, needed, got
    ├── InvalidParameterError       parameter, value, reason
    ├── DegenerateError             points
    ├── PrecisionError              extent, min, max | magnitude, resolution, spacing
    ├── NotCurveLikeError           options
    │   ├── NotElongatedError       share, rho0, h_max
    │   ├── FallsApartError         sizes, link
    │   ├── WalkIncompleteError     reached, h
    │   └── TooFewOrderedError      ordered, h
    ├── NotAPipeError               criterion, value, bound, threshold, reason
    ├── NotKinematicError           criterion, value, bound, threshold, reason
    └── FitError                    radius, periodic, control_points, degree, points
"""

from ._native import (
    GRAPH_VERSION,
    RESULT_VERSION,
    CloudcurveError,
    Curve,
    DegenerateError,
    FallsApartError,
    FitError,
    Graph,
    GraphCurve,
    InvalidParameterError,
    NonFiniteError,
    NotAPipeError,
    NotKinematicError,
    NotCurveLikeError,
    NotElongatedError,
    Pipe,
    PrecisionError,
    Reconstruction,
    Synthetic,
    TooFewOrderedError,
    TooFewPointsError,
    WalkIncompleteError,
    __version__,
    generate,
    graph,
    pipe,
    read_points,
    reconstruct,
    revolve,
    Revolve,
)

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
