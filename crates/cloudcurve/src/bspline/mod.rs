//! B-spline curves and their least-squares fit to ordered points (paper §5; Piegl & Tiller,
//! *The NURBS Book*, 2nd ed., §9.4.1).
//!
//! The paper approximates the ordered thin points "with a quadratic B-spline curve … using the
//! chord length parametrization scheme (Hoschek and Lasser, 1993)", with a fixed number of
//! control points (50 for Fig. 12). [`fit`] follows P&T §9.4.1 for that step and departs from
//! the printed text in three documented ways:
//!
//! * **end interpolation** for open curves: the first and last control points are the first
//!   and last data points (P&T's formulation; the paper does not say);
//! * a **periodic fit** for closed curves, which the paper does not treat;
//! * an **automatic number of control points**: the smallest count whose maximum
//!   point-to-curve distance meets a tolerance, instead of a hand-picked 50.
//!
//! Curves are plain non-rational B-splines in the standard representation (degree, knot
//! vector, control points) that CAD tools and `scipy.interpolate.BSpline(t, c, k)` evaluate
//! identically; closed curves store their control points wrapped (see [`BSpline`]).
//!
//! ```
//! use cloudcurve::bspline::{fit, FitParams};
//! let pts: Vec<[f64; 2]> = (0..50).map(|i| {
//!     let x = i as f64 / 49.0;
//!     [x, x * x]
//! }).collect();
//! let f = fit(&pts, &FitParams::default().with_tolerance(1e-4)).unwrap();
//! assert!(f.tolerance_met && f.max_error <= 1e-4);
//! assert_eq!(f.curve.evaluate(0.0), [0.0, 0.0]); // ends are interpolated
//! assert_eq!(f.curve.evaluate(1.0), [1.0, 1.0]);
//! ```

mod banded;
pub(crate) mod basis;
mod evaluate;
mod fit;
mod knots;

pub use evaluate::Projector;
pub use fit::{fit, Fit, FitParams, ToleranceCriterion};

use crate::error::{Error, Result};
use crate::point::{dist, Point, Real};

/// A non-rational B-spline curve of degree `p` in `D` dimensions.
///
/// # Representation
/// `n` control points `P_0 … P_{n−1}` and `n + p + 1` non-decreasing knots
/// `t_0 … t_{n+p}`; the curve is `C(u) = Σ N_{i,p}(u) P_i` on the domain `[t_p, t_n]`
/// (P&T eq. 3.1). An open curve from [`fit`] has a clamped knot vector (`p + 1` equal knots at
/// each end), so it starts at `P_0` and ends at `P_{n−1}`.
///
/// A **closed** curve is stored in the same standard form with *wrapped* control points: of
/// the `n` stored control points only `n − p` are distinct, and the last `p` repeat the first
/// `p` (`P_{n−p+j} = P_j`); the knot intervals repeat with the period `T = t_n − t_p`
/// (`t_{i+n−p} = t_i + T`). Such a curve is `C^{p−1}` across the seam `t_p ≡ t_n`, and any
/// evaluator of the standard form gives the same curve on `[t_p, t_n]`; [`BSpline::evaluate`]
/// additionally wraps parameters outside the domain.
#[derive(Debug, Clone, PartialEq)]
pub struct BSpline<const D: usize> {
    degree: usize,
    knots: Vec<Real>,
    control_points: Vec<Point<D>>,
    closed: bool,
}

impl<const D: usize> BSpline<D> {
    /// A curve from its degree, knots and control points, checked.
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] when `degree` is 0 (`"degree"`), when there are fewer than
    /// `degree + 1` control points or a non-finite one (`"control-points"`), or when the knots
    /// are not `n + degree + 1` finite, non-decreasing values with `t_p < t_n` (`"knots"`).
    /// For `closed`, also when fewer than `degree + 1` control points are distinct, the last
    /// `degree` do not repeat the first ones, or the knot intervals are not periodic (both up
    /// to a relative `1e-9`).
    pub fn new(
        degree: usize,
        knots: Vec<Real>,
        control_points: Vec<Point<D>>,
        closed: bool,
    ) -> Result<Self> {
        let invalid = |name: &'static str, value: String, reason: String| {
            Err(Error::InvalidParameter {
                name,
                value,
                reason,
            })
        };
        let p = degree;
        let n = control_points.len();
        if p == 0 {
            return invalid("degree", "0".into(), "a B-spline needs degree ≥ 1".into());
        }
        let needed = if closed { 2 * p + 1 } else { p + 1 };
        if n < needed {
            return invalid(
                "control-points",
                n.to_string(),
                format!("degree {p} needs at least {needed} (stored) control points"),
            );
        }
        if control_points.iter().flatten().any(|c| !c.is_finite()) {
            return invalid(
                "control-points",
                "non-finite".into(),
                "every coordinate must be finite".into(),
            );
        }
        if knots.len() != n + p + 1 {
            return invalid(
                "knots",
                format!("{} knots", knots.len()),
                format!("{n} control points of degree {p} need {} knots", n + p + 1),
            );
        }
        if knots.iter().any(|t| !t.is_finite()) || knots.windows(2).any(|w| w[1] < w[0]) {
            return invalid(
                "knots",
                format!("{knots:?}"),
                "knots must be finite and non-decreasing".into(),
            );
        }
        if knots[p] >= knots[n] {
            return invalid(
                "knots",
                format!("[{}, {}]", knots[p], knots[n]),
                "the domain [t_p, t_n] must not be empty".into(),
            );
        }
        if closed {
            let unique = n - p;
            let period = knots[n] - knots[p];
            let knot_eps = 1e-9 * period.max(knots[n].abs()).max(knots[p].abs());
            if (0..knots.len() - unique)
                .any(|i| (knots[i + unique] - knots[i] - period).abs() > knot_eps)
            {
                return invalid(
                    "knots",
                    format!("{knots:?}"),
                    format!(
                        "a closed curve needs knot intervals periodic with {unique} control points"
                    ),
                );
            }
            let extent = control_points
                .iter()
                .map(|q| dist(q, &control_points[0]))
                .fold(0.0, Real::max);
            let eps = 1e-9 * extent.max(control_points[0].iter().fold(0.0, |m, c| m.max(c.abs())));
            if (0..p).any(|j| dist(&control_points[unique + j], &control_points[j]) > eps) {
                return invalid(
                    "control-points",
                    "not wrapped".into(),
                    format!("a closed curve repeats its first {p} control points at the end"),
                );
            }
        }
        Ok(BSpline {
            degree,
            knots,
            control_points,
            closed,
        })
    }

    /// The degree `p`.
    pub fn degree(&self) -> usize {
        self.degree
    }

    /// The knot vector, `n + p + 1` values.
    pub fn knots(&self) -> &[Real] {
        &self.knots
    }

    /// The stored control points (for a closed curve, wrapped: the last `p` repeat the first).
    pub fn control_points(&self) -> &[Point<D>] {
        &self.control_points
    }

    /// Whether the curve is closed (periodic, wrapped representation).
    pub fn is_closed(&self) -> bool {
        self.closed
    }

    /// The parameter domain `[t_p, t_n]` (knot indices `p` and `len − 1 − p`).
    pub fn domain(&self) -> (Real, Real) {
        let p = self.degree;
        (self.knots[p], self.knots[self.knots.len() - 1 - p])
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn invalid_name<const D: usize>(r: Result<BSpline<D>>) -> &'static str {
        match r {
            Err(Error::InvalidParameter { name, .. }) => name,
            other => panic!("expected InvalidParameter, got {other:?}"),
        }
    }

    #[test]
    fn new_rejects_degree_zero_and_too_few_control_points() {
        assert_eq!(
            invalid_name(BSpline::<2>::new(0, vec![0.0, 1.0], vec![[0.0; 2]], false)),
            "degree"
        );
        let r = BSpline::<2>::new(2, vec![0.0, 0.0, 0.0, 1.0, 1.0], vec![[0.0; 2]; 2], false);
        assert_eq!(invalid_name(r), "control-points");
    }

    #[test]
    fn new_rejects_bad_knots() {
        let cps = vec![[0.0, 0.0], [1.0, 1.0], [2.0, 0.0]];
        let r = BSpline::new(2, vec![0.0, 0.0, 0.0, 1.0, 1.0], cps.clone(), false);
        assert_eq!(invalid_name(r), "knots");
        let r = BSpline::new(2, vec![0.0, 0.0, 0.5, 0.2, 1.0, 1.0], cps.clone(), false);
        assert_eq!(invalid_name(r), "knots");
        let r = BSpline::new(
            2,
            vec![0.0, 0.0, 0.0, Real::NAN, 1.0, 1.0],
            cps.clone(),
            false,
        );
        assert_eq!(invalid_name(r), "knots");
        let r = BSpline::new(2, vec![1.0; 6], cps.clone(), false);
        assert_eq!(invalid_name(r), "knots");
        let r = BSpline::new(
            2,
            vec![0.0, 0.0, 0.0, 1.0, 1.0, 1.0],
            vec![[0.0, Real::INFINITY]; 3],
            false,
        );
        assert_eq!(invalid_name(r), "control-points");
        let c = BSpline::new(2, vec![0.0, 0.0, 0.0, 1.0, 1.0, 1.0], cps, false).unwrap();
        assert_eq!(c.domain(), (0.0, 1.0));
        assert_eq!((c.degree(), c.is_closed(), c.knots().len()), (2, false, 6));
    }

    #[test]
    fn new_checks_the_closed_representation() {
        let t: Vec<Real> = (0..9).map(|i| i as Real - 2.0).collect();
        let mut cps = vec![[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 1.0]];
        // Not wrapped.
        let r = BSpline::new(
            2,
            t.clone(),
            [cps.clone(), vec![[5.0, 5.0], [6.0, 6.0]]].concat(),
            true,
        );
        assert_eq!(invalid_name(r), "control-points");
        cps.extend_from_within(0..2);
        // Non-periodic knot intervals.
        let mut bad = t.clone();
        bad[8] = 7.0;
        assert_eq!(
            invalid_name(BSpline::new(2, bad, cps.clone(), true)),
            "knots"
        );
        let c = BSpline::new(2, t, cps, true).unwrap();
        assert_eq!(c.domain(), (0.0, 4.0));
        // Too few distinct control points for a closed curve of degree 2.
        let t: Vec<Real> = (0..7).map(|i| i as Real).collect();
        let r = BSpline::new(
            2,
            t,
            vec![[0.0, 0.0], [1.0, 0.0], [0.0, 0.0], [1.0, 0.0]],
            true,
        );
        assert_eq!(invalid_name(r), "control-points");
    }
}
