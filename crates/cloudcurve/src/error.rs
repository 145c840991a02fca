//! The library's error type.

use crate::point::Real;

/// Everything that can go wrong in the library, as a matchable enum (ripgrep/geo style).
///
/// Every variant names what was wrong: the point, the parameter, the file and line.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum Error {
    /// A coordinate is NaN or infinite.
    #[error("point {index} has a non-finite coordinate on axis {axis}: {value}")]
    NonFinite {
        /// 0-based index of the point.
        index: usize,
        /// 0-based axis.
        axis: usize,
        /// The offending value.
        value: Real,
    },
    /// Fewer points than the stage needs.
    #[error("{stage} needs at least {needed} points, got {got}")]
    TooFewPoints {
        /// The stage that refused.
        stage: &'static str,
        /// How many it needs.
        needed: usize,
        /// How many it got.
        got: usize,
    },
    /// A parameter is out of its range.
    #[error("parameter {name} = {value} is invalid: {reason}")]
    InvalidParameter {
        /// Parameter name as the command line spells it (e.g. `rho0`).
        name: &'static str,
        /// The value given, printed.
        value: String,
        /// What the valid range is.
        reason: String,
    },
    /// All points coincide (or the cloud has no extent for another reason).
    #[error("the cloud has no extent: all {points} points coincide")]
    Degenerate {
        /// Number of points.
        points: usize,
    },
    /// The cloud does not look like a single curve.
    #[error("the cloud is not curve-like: {reason}")]
    NotCurveLike {
        /// Why the diagnostic decided so.
        reason: String,
    },
    /// The surface points do not describe a pipe surface (paper §6): a measured criterion
    /// failed, so no spine is fabricated.
    #[error("not a pipe surface: {}", not_a_pipe(criterion, *value, comparison, *threshold, reason))]
    NotAPipe {
        /// Name of the failed criterion (as reported in the diagnostics).
        criterion: &'static str,
        /// Its measured value.
        value: Real,
        /// `"<"` or `">"`: how the value compares with the threshold (the failing side); empty
        /// for a criterion without a number (`spine`: the value is then NaN).
        comparison: &'static str,
        /// The threshold it had to meet.
        threshold: Real,
        /// What the failure means for the input.
        reason: String,
    },
    /// The B-spline fit failed.
    #[error("curve fit failed: {0}")]
    Fit(String),
    /// Reading an input file failed.
    #[cfg(feature = "io")]
    #[error(transparent)]
    Read(#[from] crate::io::ReadError),
    /// Writing an output file failed.
    ///
    /// The message of the underlying error is part of the display, so it is not also a
    /// [`source`](std::error::Error::source) (a printed error chain does not repeat it).
    #[error("cannot write {path}: {error}")]
    Write {
        /// The output path.
        path: String,
        /// The underlying error.
        error: std::io::Error,
    },
}

/// `Result` with the library's [`Error`].
pub type Result<T, E = Error> = std::result::Result<T, E>;

/// The message of [`Error::NotAPipe`]: `criterion = value < threshold: reason`, or
/// `criterion: reason` for a criterion without a number (such as `spine`).
fn not_a_pipe(
    criterion: &str,
    value: Real,
    comparison: &str,
    threshold: Real,
    reason: &str,
) -> String {
    if value.is_nan() {
        format!("{criterion}: {reason}")
    } else {
        format!("{criterion} = {value:.4} {comparison} {threshold}: {reason}")
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn not_a_pipe_without_a_number_prints_no_nan() {
        let e = Error::NotAPipe {
            criterion: "spine",
            value: Real::NAN,
            comparison: "",
            threshold: Real::NAN,
            reason: "the translated points are not curve-like: too few".into(),
        };
        assert_eq!(
            e.to_string(),
            "not a pipe surface: spine: the translated points are not curve-like: too few"
        );
        let e = Error::NotAPipe {
            criterion: "surface_rms",
            value: 0.25941,
            comparison: ">",
            threshold: 0.25,
            reason: "far".into(),
        };
        assert_eq!(
            e.to_string(),
            "not a pipe surface: surface_rms = 0.2594 > 0.25: far"
        );
    }
}
