//! The library's [`cloudcurve::Error`] as Python exceptions: `cloudcurve.CloudcurveError`
//! (a `ValueError`) and a subclass per kind of error, carrying the error's fields.
//!
//! ```text
//! ValueError
//! └── CloudcurveError                kind, detail, parameter, criterion
//!     ├── NonFiniteError             index, axis, value
//!     ├── TooFewPointsError          stage, needed, got
//!     ├── InvalidParameterError      parameter, value, reason
//!     ├── DegenerateError            points
//!     ├── PrecisionError             extent, min, max | magnitude, resolution, spacing
//!     ├── NotCurveLikeError          options
//!     │   ├── NotElongatedError      share, rho0, h_max
//!     │   ├── FallsApartError        sizes, link
//!     │   ├── WalkIncompleteError    reached, h
//!     │   └── TooFewOrderedError     ordered, h
//!     ├── NotAPipeError              criterion, value, bound, threshold, reason
//!     ├── NotKinematicError          criterion, value, bound, threshold, reason
//!     └── FitError                   radius, periodic, control_points, degree, points
//! ```
//!
//! `str(err)` is the error's `Display`, the text the command line prints.

use cloudcurve::error::{Bound as Side, FitError as LibFitError, NotCurveLike};
use cloudcurve::Error;
use pyo3::create_exception;
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use pyo3::types::PyType;
use pyo3::PyTypeInfo;

create_exception!(
    cloudcurve,
    CloudcurveError,
    PyValueError,
    "A refusal or failure of the library: bad points (non-finite, too few, all coincident), \
an out-of-range parameter, a cloud that is not curve-like, a surface that is not a pipe, or a \
failed fit. A subclass of ``ValueError``; every error the library raises is an instance of one \
of its subclasses, which carry the error's measured values as attributes:\n\n\
- :class:`NonFiniteError` (``kind == \"non_finite\"``)\n\
- :class:`TooFewPointsError` (``\"too_few_points\"``)\n\
- :class:`InvalidParameterError` (``\"invalid_parameter\"``)\n\
- :class:`DegenerateError` (``\"degenerate\"``)\n\
- :class:`PrecisionError` (``\"precision\"``)\n\
- :class:`NotCurveLikeError` (``\"not_curve_like\"``), with :class:`NotElongatedError`, \
:class:`FallsApartError`, :class:`WalkIncompleteError` and :class:`TooFewOrderedError`\n\
- :class:`NotAPipeError` (``\"not_a_pipe\"``)\n\
- :class:`NotKinematicError` (``\"not_kinematic\"``)\n\
- :class:`FitError` (``\"fit\"``)\n\n\
``str(err)`` is exactly the message the ``cloudcurve`` command prints for the same error \
(after ``cloudcurve: error:`` and, for errors about the input points, the file name).\n\n\
Attributes\n----------\n\
kind : str or None\n    What went wrong: ``\"non_finite\"``, ``\"too_few_points\"``, \
``\"invalid_parameter\"``, ``\"degenerate\"``, ``\"precision\"``, ``\"not_curve_like\"``, ``\"not_a_pipe\"``, ``\"not_kinematic\"``, \
``\"fit\"``, ``\"read\"``, ``\"write\"`` or ``\"other\"`` (``None`` when raised from Python \
without one).\n\
detail : str or None\n    A finer kind: for ``not_curve_like`` the test that failed \
(``\"not_elongated\"``, ``\"falls_apart\"``, ``\"walk_incomplete\"``, ``\"too_few_ordered\"``), \
for ``fit`` the failure (``\"overflow\"``, ``\"singular\"``, ``\"no_count_tried\"``), for \
``precision`` ``\"scale\"`` or ``\"resolution\"``; ``None`` for the other kinds.\n\
parameter : str or None\n    For ``invalid_parameter``: the parameter as the command line \
spells it (``\"rho0\"``, ``\"eps-h\"``, ``\"min-neighbours\"``; the keyword argument is the \
same name with ``_`` for ``-``).\n\
criterion : str or None\n    For ``not_a_pipe``: the failed criterion (``\"normal_spread\"``, \
``\"cylindricity\"``, ``\"elongation\"``, ...; paper §6)."
);

create_exception!(
    cloudcurve,
    NonFiniteError,
    CloudcurveError,
    "A coordinate of a point is NaN or infinite (``kind == \"non_finite\"``).\n\n\
Attributes\n----------\n\
index : int\n    0-based index of the point.\n\
axis : int\n    0-based axis of the coordinate.\n\
value : float\n    The coordinate (``nan``, ``inf`` or ``-inf``)."
);

create_exception!(
    cloudcurve,
    TooFewPointsError,
    CloudcurveError,
    "Fewer points than a stage needs (``kind == \"too_few_points\"``).\n\n\
Attributes\n----------\n\
stage : str\n    The stage that refused (``\"reconstruction\"``, ``\"pipe reconstruction\"``, ...).\n\
needed : int\n    How many points it needs.\n\
got : int\n    How many it got."
);

create_exception!(
    cloudcurve,
    InvalidParameterError,
    CloudcurveError,
    "A parameter out of its range, or an unknown name (``kind == \"invalid_parameter\"``).\n\n\
Attributes\n----------\n\
parameter : str\n    The parameter as the command line spells it (``\"rho0\"``, ``\"eps-h\"``, \
``\"component\"``; the keyword argument is the same name with ``_`` for ``-``).\n\
value : str\n    The value given, as the message prints it (strings in double quotes).\n\
reason : str\n    What the valid range is."
);

create_exception!(
    cloudcurve,
    DegenerateError,
    CloudcurveError,
    "The cloud has no extent: all its points coincide (``kind == \"degenerate\"``).\n\n\
Attributes\n----------\n\
points : int\n    Number of points."
);

create_exception!(
    cloudcurve,
    PrecisionError,
    CloudcurveError,
    "Double precision cannot hold the cloud's shape (``kind == \"precision\"``). With \
``detail == \"scale\"`` its extent is outside the range computed in (``extent``, ``min``, \
``max``; the other attributes ``None``): rescale the coordinates. With \
``detail == \"resolution\"`` its coordinates are so large that the steps between doubles \
there (``resolution``, at ``magnitude``) exceed 1/8 of the points' median ``spacing`` (the \
other attributes ``None``): subtract an offset near the cloud before writing the file.\n\n\
Attributes\n----------\n\
extent : float or None\n    The cloud's robust extent (``detail == \"scale\"``).\n\
min : float or None\n    The smallest extent computed in.\n\
max : float or None\n    The largest extent computed in.\n\
magnitude : float or None\n    The cloud's largest coordinate (``detail == \"resolution\"``).\n\
resolution : float or None\n    The step between doubles at ``magnitude``.\n\
spacing : float or None\n    The points' median nearest-neighbour spacing (0 when most \
coincide)."
);

create_exception!(
    cloudcurve,
    NotCurveLikeError,
    CloudcurveError,
    "The cloud does not look like a single thick curve, so no curve is fabricated \
(``kind == \"not_curve_like\"``). The subclass says which test failed: \
:class:`NotElongatedError`, :class:`FallsApartError`, :class:`WalkIncompleteError` or \
:class:`TooFewOrderedError`; ``detail`` says the same as a string.\n\n\
Attributes\n----------\n\
options : list of str\n    The command-line options (without ``--``; the keyword arguments \
of :func:`reconstruct` with ``_`` for ``-``) that can turn the refusal into a curve when the \
cloud is one after all; empty when none can."
);

create_exception!(
    cloudcurve,
    NotElongatedError,
    NotCurveLikeError,
    "Most points found no elongated neighbourhood: the radius search (Algorithm 2) reached \
``h_max`` before the correlation reached ``rho0``. Uniform noise, a blob, a filled region \
(``detail == \"not_elongated\"``; ``options`` ``[\"h-max\", \"rho0\"]``).\n\n\
Attributes\n----------\n\
share : float\n    Share of the points whose radius search ended at the cap (0–1).\n\
rho0 : float\n    The correlation threshold ``ρ₀``.\n\
h_max : float\n    The cap on the radius."
);

create_exception!(
    cloudcurve,
    FallsApartError,
    NotCurveLikeError,
    "The thin cloud falls apart into separate parts at gaps wider than the ordering walk \
bridges; ``component=k`` reconstructs one of them (``detail == \"falls_apart\"``; \
``options`` ``[\"component\", \"h\"]``).\n\n\
Attributes\n----------\n\
sizes : list of int\n    The parts' sizes in thin points, largest first (``component=0`` is \
the first).\n\
link : float\n    The link length ``2h``: points closer than this are in one part."
);

create_exception!(
    cloudcurve,
    WalkIncompleteError,
    NotCurveLikeError,
    "The ordering walk (§5) covered only part of a thin cloud that is one piece: the cloud \
branches or crosses itself (``detail == \"walk_incomplete\"``; no ``options`` help).\n\n\
Attributes\n----------\n\
reached : float\n    Share of the thin cloud the walk reached (0–1).\n\
h : float\n    The ordering radius ``h``."
);

create_exception!(
    cloudcurve,
    TooFewOrderedError,
    NotCurveLikeError,
    "The ordering left fewer than two points to fit: the cloud is too small or ``h`` too \
large (``detail == \"too_few_ordered\"``; ``options`` ``[\"h\"]``).\n\n\
Attributes\n----------\n\
ordered : int\n    Number of ordered points.\n\
h : float\n    The ordering radius ``h``."
);

create_exception!(
    cloudcurve,
    NotAPipeError,
    CloudcurveError,
    "The surface points do not describe a pipe surface: a criterion of :func:`pipe` failed \
(paper §6), so no spine is fabricated (``kind == \"not_a_pipe\"``). ``Pipe.criteria`` lists \
the same criteria for a surface that passed.\n\n\
Attributes\n----------\n\
criterion : str\n    The failed criterion (``\"normal_spread\"``, ``\"cylindricity\"``, \
``\"elongation\"``, ``\"spine\"``, ...).\n\
value : float\n    Its measured value (``nan`` for a criterion without a number, such as \
``\"spine\"``).\n\
bound : str or None\n    ``\"min\"`` when the value had to be at least ``threshold``, \
``\"max\"`` when at most; ``None`` for a criterion without a number.\n\
threshold : float\n    The threshold (``nan`` for a criterion without a number).\n\
reason : str\n    What the failure means for the input."
);

create_exception!(
    cloudcurve,
    NotKinematicError,
    CloudcurveError,
    "The surface points do not describe one surface of revolution or helical surface: \
:func:`revolve` refused them, naming the case (``kind == \"not_kinematic\"``).\n\n\
Attributes\n----------\n\
criterion : str\n    The case: ``\"plane\"`` or ``\"sphere\"`` (no unique axis), \
``\"free_form\"`` (the normals fit no motion) or ``\"profile\"`` (the points moved into the \
half-plane are not a curve).\n\
value : float\n    The measured value (``nan`` for ``\"profile\"``).\n\
bound : str or None\n    ``\"min\"`` or ``\"max\"``; ``None`` for ``\"profile\"``.\n\
threshold : float\n    The threshold (``nan`` for ``\"profile\"``).\n\
reason : str\n    What the refusal means for the input."
);

create_exception!(
    cloudcurve,
    FitError,
    CloudcurveError,
    "The least-squares B-spline fit (§5) failed (``kind == \"fit\"``); ``detail`` says how: \
``\"overflow\"`` (the points spread too far to measure), ``\"singular\"`` (numerically singular \
normal equations) or ``\"no_count_tried\"`` (an automatic number of control points had no count \
to try).\n\n\
Attributes\n----------\n\
radius : float or None\n    For ``overflow``: the measured radius (infinite or NaN).\n\
periodic : bool or None\n    For ``singular``: whether the periodic (closed) system failed.\n\
control_points : int or None\n    For ``singular``: control points asked for.\n\
degree : int or None\n    For ``singular``: the degree.\n\
points : int or None\n    For ``singular``: the number of fit points."
);

/// The attributes every [`CloudcurveError`] carries.
struct Base<'a> {
    kind: &'a str,
    detail: Option<&'a str>,
    parameter: Option<&'a str>,
    criterion: Option<&'a str>,
}

impl<'a> Base<'a> {
    /// `kind` alone.
    fn kind(kind: &'a str) -> Self {
        Base {
            kind,
            detail: None,
            parameter: None,
            criterion: None,
        }
    }

    /// `kind` and `detail`.
    fn detailed(kind: &'a str, detail: &'a str) -> Self {
        Base {
            detail: Some(detail),
            ..Base::kind(kind)
        }
    }
}

/// An exception of type `T` with `message`, the attributes of `base` and those `fields` sets.
fn raise<T: PyTypeInfo>(
    py: Python<'_>,
    message: String,
    base: Base<'_>,
    fields: impl FnOnce(&Bound<'_, PyAny>) -> PyResult<()>,
) -> PyErr {
    let err = PyErr::new::<T, _>(message);
    let value = err.value(py).clone().into_any();
    let set = value
        .setattr("kind", base.kind)
        .and_then(|()| value.setattr("detail", base.detail))
        .and_then(|()| value.setattr("parameter", base.parameter))
        .and_then(|()| value.setattr("criterion", base.criterion))
        .and_then(|()| fields(&value));
    match set {
        Ok(()) => err,
        Err(failed) => failed,
    }
}

/// No fields beyond the base's.
fn no_fields(_: &Bound<'_, PyAny>) -> PyResult<()> {
    Ok(())
}

/// The library error as the [`CloudcurveError`] subclass of its kind, whose message is the
/// error's `Display` (the text the command line prints) and whose attributes are its fields.
pub fn library_error(py: Python<'_>, e: Error) -> PyErr {
    let message = e.to_string();
    match &e {
        Error::NonFinite { index, axis, value } => {
            raise::<NonFiniteError>(py, message, Base::kind("non_finite"), |v| {
                v.setattr("index", *index)?;
                v.setattr("axis", *axis)?;
                v.setattr("value", *value)
            })
        }
        Error::TooFewPoints { stage, needed, got } => {
            raise::<TooFewPointsError>(py, message, Base::kind("too_few_points"), |v| {
                v.setattr("stage", *stage)?;
                v.setattr("needed", *needed)?;
                v.setattr("got", *got)
            })
        }
        Error::InvalidParameter {
            name,
            value,
            reason,
        } => invalid_parameter(py, message, name, value, reason),
        Error::Degenerate { points } => {
            raise::<DegenerateError>(py, message, Base::kind("degenerate"), |v| {
                v.setattr("points", *points)
            })
        }
        Error::Scale { extent, min, max } => raise::<PrecisionError>(
            py,
            message,
            Base {
                detail: Some("scale"),
                ..Base::kind("precision")
            },
            |v| {
                v.setattr("extent", *extent)?;
                v.setattr("min", *min)?;
                v.setattr("max", *max)?;
                for a in ["magnitude", "resolution", "spacing"] {
                    v.setattr(a, py.None())?;
                }
                Ok(())
            },
        ),
        Error::Precision {
            magnitude,
            resolution,
            spacing,
        } => raise::<PrecisionError>(
            py,
            message,
            Base {
                detail: Some("resolution"),
                ..Base::kind("precision")
            },
            |v| {
                v.setattr("magnitude", *magnitude)?;
                v.setattr("resolution", *resolution)?;
                v.setattr("spacing", *spacing)?;
                for a in ["extent", "min", "max"] {
                    v.setattr(a, py.None())?;
                }
                Ok(())
            },
        ),
        Error::NotCurveLike(n) => not_curve_like(py, message, n),
        Error::NotAPipe {
            criterion,
            value,
            bound,
            threshold,
            reason,
        } => raise::<NotAPipeError>(
            py,
            message,
            Base {
                criterion: Some(criterion),
                ..Base::kind("not_a_pipe")
            },
            |v| {
                v.setattr("value", *value)?;
                v.setattr("bound", bound.map(side_name))?;
                v.setattr("threshold", *threshold)?;
                v.setattr("reason", reason.as_str())
            },
        ),
        Error::NotKinematic {
            criterion,
            value,
            bound,
            threshold,
            reason,
        } => raise::<NotKinematicError>(
            py,
            message,
            Base {
                criterion: Some(criterion),
                ..Base::kind("not_kinematic")
            },
            |v| {
                v.setattr("value", *value)?;
                v.setattr("bound", bound.map(side_name))?;
                v.setattr("threshold", *threshold)?;
                v.setattr("reason", reason.as_str())
            },
        ),
        Error::Fit(f) => fit_error(py, message, f),
        Error::Read(_) => raise::<CloudcurveError>(py, message, Base::kind("read"), no_fields),
        Error::Write { .. } => {
            raise::<CloudcurveError>(py, message, Base::kind("write"), no_fields)
        }
        _ => raise::<CloudcurveError>(py, message, Base::kind("other"), no_fields),
    }
}

/// `"min"` or `"max"`, as the pipe criteria serialise their `kind`.
fn side_name(side: Side) -> &'static str {
    match side {
        Side::Min => "min",
        Side::Max => "max",
    }
}

/// An [`InvalidParameterError`] with `message` (the library's, or the command line's own for
/// a parameter it checks itself).
pub fn invalid_parameter(
    py: Python<'_>,
    message: String,
    name: &str,
    value: &str,
    reason: &str,
) -> PyErr {
    raise::<InvalidParameterError>(
        py,
        message,
        Base {
            parameter: Some(name),
            ..Base::kind("invalid_parameter")
        },
        |v| {
            v.setattr("value", value)?;
            v.setattr("reason", reason)
        },
    )
}

/// A [`NotCurveLikeError`] subclass for the test that failed.
fn not_curve_like(py: Python<'_>, message: String, n: &NotCurveLike) -> PyErr {
    let options = n.options().to_vec();
    let kind = "not_curve_like";
    match n {
        NotCurveLike::NotElongated { share, rho0, h_max } => {
            raise::<NotElongatedError>(py, message, Base::detailed(kind, "not_elongated"), |v| {
                v.setattr("options", options)?;
                v.setattr("share", *share)?;
                v.setattr("rho0", *rho0)?;
                v.setattr("h_max", *h_max)
            })
        }
        NotCurveLike::FallsApart { sizes, link } => {
            raise::<FallsApartError>(py, message, Base::detailed(kind, "falls_apart"), |v| {
                v.setattr("options", options)?;
                v.setattr("sizes", sizes.clone())?;
                v.setattr("link", *link)
            })
        }
        NotCurveLike::WalkIncomplete { reached, h } => raise::<WalkIncompleteError>(
            py,
            message,
            Base::detailed(kind, "walk_incomplete"),
            |v| {
                v.setattr("options", options)?;
                v.setattr("reached", *reached)?;
                v.setattr("h", *h)
            },
        ),
        NotCurveLike::TooFewOrdered { ordered, h } => {
            raise::<TooFewOrderedError>(py, message, Base::detailed(kind, "too_few_ordered"), |v| {
                v.setattr("options", options)?;
                v.setattr("ordered", *ordered)?;
                v.setattr("h", *h)
            })
        }
        NotCurveLike::TooThick {
            width,
            length,
            rho0,
        } => raise::<NotCurveLikeError>(py, message, Base::detailed(kind, "too_thick"), |v| {
            v.setattr("options", options)?;
            v.setattr("width", *width)?;
            v.setattr("length", *length)?;
            v.setattr("rho0", *rho0)
        }),
        NotCurveLike::Unsupported {
            points_near,
            distance,
            curve_covered,
            reach,
        } => raise::<NotCurveLikeError>(py, message, Base::detailed(kind, "unsupported"), |v| {
            v.setattr("options", options)?;
            v.setattr("points_near", *points_near)?;
            v.setattr("distance", *distance)?;
            v.setattr("curve_covered", *curve_covered)?;
            v.setattr("reach", *reach)
        }),
        _ => raise::<NotCurveLikeError>(py, message, Base::detailed(kind, "other"), |v| {
            v.setattr("options", options)
        }),
    }
}

/// A [`FitError`] with the fields of `f` (`None` for those of the other failures).
fn fit_error(py: Python<'_>, message: String, f: &LibFitError) -> PyErr {
    let (detail, radius, singular) = match f {
        LibFitError::Overflow { radius } => ("overflow", Some(*radius), None),
        LibFitError::Singular {
            periodic,
            control_points,
            degree,
            points,
        } => (
            "singular",
            None,
            Some((*periodic, *control_points, *degree, *points)),
        ),
        LibFitError::NoCountTried => ("no_count_tried", None, None),
        _ => ("other", None, None),
    };
    raise::<FitError>(py, message, Base::detailed("fit", detail), |v| {
        v.setattr("radius", radius)?;
        v.setattr("periodic", singular.map(|s| s.0))?;
        v.setattr("control_points", singular.map(|s| s.1))?;
        v.setattr("degree", singular.map(|s| s.2))?;
        v.setattr("points", singular.map(|s| s.3))
    })
}

/// Registers the exceptions in `m`. Class-level attributes make an exception raised from
/// Python code answer them too: `kind`, `detail`, `parameter` and `criterion` are `None` on
/// [`CloudcurveError`]; each subclass has its `kind` (and `detail`, where the class fixes it).
pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    let py = m.py();
    let base = py.get_type::<CloudcurveError>();
    for attr in ["kind", "detail", "parameter", "criterion"] {
        base.setattr(attr, py.None())?;
    }
    m.add("CloudcurveError", base)?;
    let subclasses: [(Bound<'_, PyType>, &str, Option<&str>); 13] = [
        (py.get_type::<NonFiniteError>(), "non_finite", None),
        (py.get_type::<TooFewPointsError>(), "too_few_points", None),
        (
            py.get_type::<InvalidParameterError>(),
            "invalid_parameter",
            None,
        ),
        (py.get_type::<DegenerateError>(), "degenerate", None),
        (py.get_type::<PrecisionError>(), "precision", None),
        (py.get_type::<NotCurveLikeError>(), "not_curve_like", None),
        (
            py.get_type::<NotElongatedError>(),
            "not_curve_like",
            Some("not_elongated"),
        ),
        (
            py.get_type::<FallsApartError>(),
            "not_curve_like",
            Some("falls_apart"),
        ),
        (
            py.get_type::<WalkIncompleteError>(),
            "not_curve_like",
            Some("walk_incomplete"),
        ),
        (
            py.get_type::<TooFewOrderedError>(),
            "not_curve_like",
            Some("too_few_ordered"),
        ),
        (py.get_type::<NotAPipeError>(), "not_a_pipe", None),
        (py.get_type::<NotKinematicError>(), "not_kinematic", None),
        (py.get_type::<FitError>(), "fit", None),
    ];
    for (ty, kind, detail) in subclasses {
        ty.setattr("kind", kind)?;
        if let Some(detail) = detail {
            ty.setattr("detail", detail)?;
        }
        let name = ty.name()?;
        m.add(name, ty)?;
    }
    Ok(())
}

/// An [`Error::InvalidParameter`] for a parameter the bindings check themselves.
pub fn invalid(
    name: &'static str,
    value: impl std::fmt::Display,
    reason: impl Into<String>,
) -> Error {
    Error::InvalidParameter {
        name,
        value: value.to_string(),
        reason: reason.into(),
    }
}
