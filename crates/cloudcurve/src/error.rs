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
    /// The cloud's extent is outside the range double precision computes in
    /// ([`crate::frame::MIN_EXTENT`]…[`crate::frame::MAX_EXTENT`]): squared distances and
    /// their squares would underflow or overflow.
    #[error(
        "the cloud's extent {extent:.3e} is outside the range {min:e} to {max:e} that \
         double-precision sums of squared distances hold; multiply the coordinates by 1e{} \
         (or another factor that brings the extent near 1) and divide the results by it",
        rescale_exponent(*extent)
    )]
    Scale {
        /// The cloud's robust extent ([`crate::frame::extent`]).
        extent: Real,
        /// Smallest extent computed in.
        min: Real,
        /// Largest extent computed in.
        max: Real,
    },
    /// The input's coordinates are too large for their spacing: `f64` values at the cloud's
    /// position are further apart than [`crate::frame::MAX_RESOLUTION_SHARE`] of the points'
    /// spacing, so rounding has already changed the cloud's shape.
    #[error("{}", precision_message(*magnitude, *resolution, *spacing))]
    Precision {
        /// Largest coordinate magnitude of the cloud's points (robustly: its centre's
        /// largest coordinate plus its extent).
        magnitude: Real,
        /// The spacing of `f64` values at that magnitude.
        resolution: Real,
        /// The points' median nearest-neighbour spacing.
        spacing: Real,
    },
    /// The cloud does not look like a single curve; the variant says which test failed.
    ///
    /// Its message includes the inner refusal's, so the inner one is not also its
    /// [`source`](std::error::Error::source) (a printed error chain does not repeat it).
    #[error("the cloud is not curve-like: {0}")]
    NotCurveLike(NotCurveLike),
    /// The surface points do not describe a pipe surface (paper §6): a measured criterion
    /// failed, so no spine is fabricated.
    #[error("not a pipe surface: {}", not_a_pipe(criterion, *value, *bound, *threshold, reason))]
    NotAPipe {
        /// Name of the failed criterion (as reported in the diagnostics).
        criterion: &'static str,
        /// Its measured value (NaN for a criterion without a number, such as `spine`).
        value: Real,
        /// Which side of the threshold the value had to stay on; `None` for a criterion without
        /// a number.
        bound: Option<Bound>,
        /// The threshold it had to meet.
        threshold: Real,
        /// What the failure means for the input.
        reason: String,
    },
    /// The surface points do not describe one kinematic surface (a surface of revolution or a
    /// helical surface, paper §1, Fig. 1): a plane or a sphere (every axis through its centre
    /// fits: no unique one), or a free-form surface (its normals belong to no linear
    /// complex, or its points moved into the half-plane are not a curve). `criterion` names
    /// the case: `plane`, `sphere`, `free_form` or `profile`.
    #[error("not a surface of revolution or helical surface: {}", not_a_pipe(criterion, *value, *bound, *threshold, reason))]
    NotKinematic {
        /// The case (`plane`, `sphere`, `free_form`, `profile`).
        criterion: &'static str,
        /// Its measured value (NaN for `profile`, whose reason carries the curve pipeline's
        /// refusal).
        value: Real,
        /// Which side of the threshold the value had to stay on.
        bound: Option<Bound>,
        /// The threshold it had to meet.
        threshold: Real,
        /// What the failure means for the input.
        reason: String,
    },
    /// The B-spline fit failed.
    ///
    /// As for [`Error::NotCurveLike`], the inner error is part of the message, not a source.
    #[error("curve fit failed: {0}")]
    Fit(FitError),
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

/// The power of ten that brings `extent` near 1.
fn rescale_exponent(extent: Real) -> i32 {
    -(extent.log10().round() as i32)
}

/// The message of [`Error::Precision`].
fn precision_message(magnitude: Real, resolution: Real, spacing: Real) -> String {
    let what = if spacing > 0.0 {
        format!(
            "more than 1/8 of the points' median spacing {spacing:.3e}: rounding has already \
             moved the points by a sizeable share of their spacing"
        )
    } else {
        "and at that resolution most points coincide".to_string()
    };
    format!(
        "coordinates near {magnitude:.6e} are held to steps of {resolution:.3e} in double \
         precision, {what}; store the coordinates relative to a nearby origin (subtract an \
         offset near the cloud) before writing the file"
    )
}

impl From<NotCurveLike> for Error {
    fn from(e: NotCurveLike) -> Self {
        Error::NotCurveLike(e)
    }
}

impl From<FitError> for Error {
    fn from(e: FitError) -> Self {
        Error::Fit(e)
    }
}

/// `Result` with the library's [`Error`].
pub type Result<T, E = Error> = std::result::Result<T, E>;

/// Which side of its threshold a measured criterion must stay on.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "lowercase")]
pub enum Bound {
    /// The value must be at least the threshold.
    Min,
    /// The value must be at most the threshold.
    Max,
}

impl Bound {
    /// Whether `value` meets `threshold` on this side.
    pub fn passes(self, value: Real, threshold: Real) -> bool {
        match self {
            Bound::Min => value >= threshold,
            Bound::Max => value <= threshold,
        }
    }

    /// The comparison that a failing value makes with the threshold: `<` for a minimum, `>`
    /// for a maximum.
    pub fn failing_sign(self) -> &'static str {
        match self {
            Bound::Min => "<",
            Bound::Max => ">",
        }
    }
}

/// Why [`crate::reconstruct::reconstruct`] found no single curve in a cloud (paper §3 and §5
/// do not refuse anything; these are the checks we add so that no curve is fabricated).
///
/// Each variant carries the measured values, and [`NotCurveLike::options`] names the
/// command-line options that can help.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum NotCurveLike {
    /// Most points found no elongated neighbourhood (Algorithm 2 reached its cap before the
    /// correlation reached `ρ₀`): uniform noise, a blob, a filled region.
    #[error(
        "{:.0}% of the points found no elongated neighbourhood (correlation ρ ≥ ρ₀ = {rho0}) \
         up to H = {h_max:.4} (h-max), so the cloud looks like noise or a filled region rather \
         than a thick curve; if it is a curve thicker than a fifth of its extent, raise \
         --h-max or lower --rho0",
        100.0 * .share
    )]
    NotElongated {
        /// Share of the points whose radius search ended at a cap (0–1).
        share: Real,
        /// The correlation threshold `ρ₀`.
        rho0: Real,
        /// The cap on the radius.
        h_max: Real,
    },
    /// Found only by the second attempt for very thick curves
    /// ([`crate::mls::ThinParams::thick_retry`]): the band is wider than
    /// [`crate::reconstruct::THICK_MAX_WIDTH_SHARE`] of the curve through it, as a filled
    /// region or a blob is.
    #[error(
        "most points found an elongated neighbourhood only at ρ₀ = {rho0}, and then the \
         points form a band {width:.4} wide around a curve only {length:.4} long (shorter \
         than five widths), so the cloud looks like a filled region or a blob rather than a \
         thick curve; if it is a curve, give --rho0 (0.5 or lower) to accept it"
    )]
    TooThick {
        /// Width of the band (twice the median half-thickness along the curve).
        width: Real,
        /// Length of the curve through it.
        length: Real,
        /// The correlation threshold of the second attempt.
        rho0: Real,
    },
    /// The thin cloud falls apart into separate parts at gaps wider than the ordering walk
    /// bridges.
    #[error(
        "the cloud falls apart into {} separate parts (sizes {}) with gaps wider than \
         2h = {link:.4}; reconstruct one part with --component K (0 = the largest, 1 = the \
         next, …), or raise --h to bridge the gaps",
        .sizes.len(),
        sizes_text(.sizes)
    )]
    FallsApart {
        /// The parts' sizes in thin points, largest first.
        sizes: Vec<usize>,
        /// The link length `2h`: points closer than this are in one part.
        link: Real,
    },
    /// The ordering walk covered only part of a thin cloud that is one piece: it branches or
    /// crosses itself.
    #[error(
        "the ordering walk reached only {:.0}% of the thin cloud (h = {h:.4}): the cloud \
         branches or crosses itself, which a single simple curve cannot follow",
        100.0 * .reached
    )]
    WalkIncomplete {
        /// Share of the thin cloud the walk reached (0–1).
        reached: Real,
        /// The ordering radius `h`.
        h: Real,
    },
    /// The ordering left fewer than two points to fit.
    #[error(
        "the thin cloud reduced to {ordered} ordered point(s) with h = {h}; the cloud may be \
         too small or h too large"
    )]
    TooFewOrdered {
        /// Number of ordered points.
        ordered: usize,
        /// The ordering radius `h`.
        h: Real,
    },
    /// The fitted curve is not supported by the kept points: too few of them lie near it, or
    /// stretches of it run where there are none (the last check of every result,
    /// [`crate::reconstruct::MIN_POINTS_NEAR`], [`crate::reconstruct::MIN_CURVE_COVERED`]).
    #[error(
        "the fitted curve is not the cloud's: {:.0}% of the kept points lie within {distance:.4} \
         of it (at least {:.0}% must) and {:.0}% of it has a point within {reach:.4} (at least \
         {:.0}% must), so no curve is returned",
        100.0 * points_near,
        100.0 * crate::reconstruct::MIN_POINTS_NEAR,
        100.0 * curve_covered,
        100.0 * crate::reconstruct::MIN_CURVE_COVERED
    )]
    Unsupported {
        /// Share of the kept points within `distance` of the curve.
        points_near: Real,
        /// Three half-thicknesses of the cloud (at least three spacings).
        distance: Real,
        /// Share of the curve's samples with a kept point within `reach`.
        curve_covered: Real,
        /// The ordering radius (at least `distance`).
        reach: Real,
    },
}

impl NotCurveLike {
    /// The command-line options (without `--`) that can turn this refusal into a curve, when
    /// the cloud is one after all.
    pub fn options(&self) -> &'static [&'static str] {
        match self {
            NotCurveLike::NotElongated { .. } => &["h-max", "rho0"],
            NotCurveLike::TooThick { .. } => &["rho0"],
            NotCurveLike::FallsApart { .. } => &["component", "h"],
            NotCurveLike::WalkIncomplete { .. } => &[],
            NotCurveLike::TooFewOrdered { .. } => &["h"],
            NotCurveLike::Unsupported { .. } => &[],
        }
    }
}

/// "812, 640, 12, …": the first five sizes.
fn sizes_text(sizes: &[usize]) -> String {
    let shown: Vec<String> = sizes.iter().take(5).map(|s| s.to_string()).collect();
    format!(
        "{}{}",
        shown.join(", "),
        if sizes.len() > 5 { ", …" } else { "" }
    )
}

/// Why a least-squares B-spline fit ([`crate::bspline::fit`]) failed.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum FitError {
    /// The points spread too far to measure (their extent overflows).
    #[error("the points spread too far to measure (radius {radius})")]
    Overflow {
        /// The measured radius (infinite or NaN).
        radius: Real,
    },
    /// The normal equations are numerically singular.
    #[error(
        "singular {}normal equations for {control_points} control points of degree {degree} \
         and {points} points",
        if *.periodic { "periodic " } else { "" }
    )]
    Singular {
        /// Whether the periodic (closed) system failed.
        periodic: bool,
        /// Control points asked for.
        control_points: usize,
        /// Degree.
        degree: usize,
        /// Fit points.
        points: usize,
    },
    /// An automatic control-point count had no count to try.
    #[error("no control point count tried")]
    NoCountTried,
}

/// The message of [`Error::NotAPipe`]: `criterion = value < threshold: reason`, or
/// `criterion: reason` for a criterion without a number (such as `spine`).
fn not_a_pipe(
    criterion: &str,
    value: Real,
    bound: Option<Bound>,
    threshold: Real,
    reason: &str,
) -> String {
    match bound {
        Some(b) if !value.is_nan() => format!(
            "{criterion} = {value:.4} {} {threshold}: {reason}",
            b.failing_sign()
        ),
        _ => format!("{criterion}: {reason}"),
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
            bound: None,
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
            bound: Some(Bound::Max),
            threshold: 0.25,
            reason: "far".into(),
        };
        assert_eq!(
            e.to_string(),
            "not a pipe surface: surface_rms = 0.2594 > 0.25: far"
        );
    }

    #[test]
    fn typed_refusals_are_not_repeated_as_sources() {
        use std::error::Error as _;
        let e = Error::from(NotCurveLike::WalkIncomplete {
            reached: 0.5,
            h: 1.0,
        });
        assert!(e.source().is_none());
        let e = Error::from(FitError::NoCountTried);
        assert!(e.source().is_none());
    }

    #[test]
    fn refusal_messages_keep_their_wording() {
        let e = Error::from(NotCurveLike::FallsApart {
            sizes: vec![812, 640, 12, 9, 5, 3],
            link: 0.25,
        });
        assert_eq!(
            e.to_string(),
            "the cloud is not curve-like: the cloud falls apart into 6 separate parts (sizes 812, \
             640, 12, 9, 5, …) with gaps wider than 2h = 0.2500; reconstruct one part with \
             --component K (0 = the largest, 1 = the next, …), or raise --h to bridge the gaps"
        );
        let e = NotCurveLike::WalkIncomplete {
            reached: 0.674,
            h: 0.5,
        };
        assert!(
            e.to_string()
                .starts_with("the ordering walk reached only 67% "),
            "{e}"
        );
        let e = NotCurveLike::NotElongated {
            share: 0.91,
            rho0: 0.7,
            h_max: 2.0,
        };
        assert!(
            e.to_string()
                .starts_with("91% of the points found no elongated"),
            "{e}"
        );
        assert_eq!(e.options(), &["h-max", "rho0"]);
        let e = FitError::Singular {
            periodic: true,
            control_points: 5,
            degree: 2,
            points: 9,
        };
        assert_eq!(
            e.to_string(),
            "singular periodic normal equations for 5 control points of degree 2 and 9 points"
        );
    }
}
