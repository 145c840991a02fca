//! `cloudcurve.CloudcurveError`: the library's [`cloudcurve::Error`] as a Python exception.

use cloudcurve::Error;
use pyo3::create_exception;
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;

create_exception!(
    cloudcurve,
    CloudcurveError,
    PyValueError,
    "A refusal or failure of the library: bad points (non-finite, too few, all coincident), \
an out-of-range parameter, a cloud that is not curve-like, a surface that is not a pipe, or a \
failed fit.\n\n\
``str(err)`` is exactly the message the ``cloudcurve`` command prints for the same error \
(after ``cloudcurve: error:`` and, for errors about the input points, the file name).\n\n\
Attributes\n----------\n\
kind : str\n    What went wrong: ``\"non_finite\"``, ``\"too_few_points\"``, \
``\"invalid_parameter\"``, ``\"degenerate\"``, ``\"not_curve_like\"``, ``\"not_a_pipe\"``, \
``\"fit\"``, ``\"read\"``, ``\"write\"`` or ``\"other\"``.\n\
parameter : str or None\n    For ``invalid_parameter``: the parameter as the command line \
spells it (``\"rho0\"``, ``\"eps-h\"``, ``\"min-neighbours\"``; the keyword argument is the \
same name with ``_`` for ``-``).\n\
criterion : str or None\n    For ``not_a_pipe``: the failed criterion (``\"normal_spread\"``, \
``\"cylindricity\"``, ``\"elongation\"``, ...; paper §6).\n\n\
A subclass of ``ValueError``."
);

/// `kind`, `parameter` and `criterion` of an error, as set on the exception.
fn describe(e: &Error) -> (&'static str, Option<&'static str>, Option<&'static str>) {
    match e {
        Error::NonFinite { .. } => ("non_finite", None, None),
        Error::TooFewPoints { .. } => ("too_few_points", None, None),
        Error::InvalidParameter { name, .. } => ("invalid_parameter", Some(name), None),
        Error::Degenerate { .. } => ("degenerate", None, None),
        Error::NotCurveLike { .. } => ("not_curve_like", None, None),
        Error::NotAPipe { criterion, .. } => ("not_a_pipe", None, Some(criterion)),
        Error::Fit(_) => ("fit", None, None),
        Error::Read(_) => ("read", None, None),
        Error::Write { .. } => ("write", None, None),
        _ => ("other", None, None),
    }
}

/// The library error as a [`CloudcurveError`] whose message is the error's `Display` (the text
/// the command line prints) and whose `kind`, `parameter` and `criterion` say which error it is.
pub fn library_error(py: Python<'_>, e: Error) -> PyErr {
    let (kind, parameter, criterion) = describe(&e);
    annotated(py, e.to_string(), kind, parameter, criterion)
}

/// A [`CloudcurveError`] with the given message and attributes.
pub fn annotated(
    py: Python<'_>,
    message: String,
    kind: &str,
    parameter: Option<&str>,
    criterion: Option<&str>,
) -> PyErr {
    let err = CloudcurveError::new_err(message);
    let value = err.value(py);
    let set = value
        .setattr("kind", kind)
        .and_then(|()| value.setattr("parameter", parameter))
        .and_then(|()| value.setattr("criterion", criterion));
    match set {
        Ok(()) => err,
        Err(failed) => failed,
    }
}

/// Registers [`CloudcurveError`] in `m` with class-level `kind`, `parameter` and `criterion`
/// of `None`, so an instance raised from Python code has them too.
pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    let ty = m.py().get_type::<CloudcurveError>();
    for attr in ["kind", "parameter", "criterion"] {
        ty.setattr(attr, m.py().None())?;
    }
    m.add("CloudcurveError", ty)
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
