//! Kinematic surfaces: a profile curve swept by a rotation or a screw motion about an axis
//! ([`SweptProfile`]), and its tensor-product B-spline approximation
//! ([`helical_bspline_surface`], [`BSplineSurface`]).

use std::f64::consts::{FRAC_PI_2, TAU};

use super::cad::clamped_form;
use crate::bspline::basis::{basis_funs, find_span};
use crate::bspline::BSpline;
use crate::point::Real;

/// Degree in the angle direction `u` of [`helical_bspline_surface`].
const DEGREE_U: usize = 3;
/// Largest number of knot spans a turn of [`helical_bspline_surface`] (its error is then
/// about `1e-14` of the radius, close to rounding; smaller tolerances are not pursued).
const MAX_SPANS_PER_TURN: Real = 4096.0;
/// Points a knot span at which the approximation error is measured.
const CHECKS_PER_SPAN: usize = 16;
/// The share of the tolerance the measured error is brought below (the measurement samples
/// the error, so it may miss a little of its maximum).
const MARGIN: Real = 0.8;
/// A profile swept by a rotation (pitch 0) or a screw motion about an axis.
///
/// The point of the surface at angle `θ` and profile parameter `v`, with `(ρ, z) =
/// profile(v)`, is
///
/// `X(θ, v) = axis_point + ρ (cos θ · reference + sin θ · (axis_direction × reference)) +
/// (z + pitch · θ) · axis_direction`
///
/// ([`point`](Self::point)): the profile lies in the half-plane at angle `θ` (spanned by the
/// axis and the direction `cos θ · reference + sin θ · (axis_direction × reference)`), which
/// turns right-handedly about `axis_direction` as `θ` grows from
/// [`start_angle`](Self::start_angle) to [`end_angle`](Self::end_angle), while it moves
/// `pitch` along the axis per radian. Pitch 0 is a surface of revolution; otherwise a helical
/// surface with a lead of `2π · pitch` per turn.
#[derive(Debug, Clone, PartialEq)]
pub struct SweptProfile {
    /// A point of the axis: the origin of the profile's `z`.
    pub axis_point: [f64; 3],
    /// The axis direction, a unit vector.
    pub axis_direction: [f64; 3],
    /// The direction of angle 0, a unit vector perpendicular to `axis_direction`.
    pub reference: [f64; 3],
    /// Translation along `axis_direction` per radian of right-handed rotation about it.
    pub pitch: f64,
    /// Radians, measured from `reference` towards `axis_direction × reference`.
    pub start_angle: f64,
    /// Radians, `> start_angle`; may exceed `start_angle + 2π` for a helical sweep of several
    /// turns.
    pub end_angle: f64,
    /// The profile, control points `(ρ, z)`: distance from the axis, position along it. Open
    /// or closed, any degree.
    pub profile: crate::bspline::BSpline<2>,
}

impl SweptProfile {
    /// The exact point `X(θ, v)` of the surface (formula on [`SweptProfile`]), with the
    /// profile evaluated by [`BSpline::evaluate`] (so `v` outside its domain is clamped, or
    /// wrapped for a closed profile). Any `angle` is accepted, also outside the sweep.
    pub fn point(&self, angle: Real, v: Real) -> [Real; 3] {
        let [rho, z] = self.profile.evaluate(v);
        let radial = self.radial(angle);
        let along = z + self.pitch * angle;
        std::array::from_fn(|k| {
            self.axis_point[k] + rho * radial[k] + along * self.axis_direction[k]
        })
    }

    /// `axis_direction × reference`, the direction of angle `π/2`.
    fn binormal(&self) -> [Real; 3] {
        cross(&self.axis_direction, &self.reference)
    }

    /// `cos θ · reference + sin θ · binormal`, the direction of the half-plane at `angle`.
    fn radial(&self, angle: Real) -> [Real; 3] {
        let b = self.binormal();
        let (s, c) = angle.sin_cos();
        std::array::from_fn(|k| c * self.reference[k] + s * b[k])
    }
}

fn cross(a: &[Real; 3], b: &[Real; 3]) -> [Real; 3] {
    [
        a[1] * b[2] - a[2] * b[1],
        a[2] * b[0] - a[0] * b[2],
        a[0] * b[1] - a[1] * b[0],
    ]
}

/// A non-rational tensor-product B-spline surface `S(u, v) = Σ_i Σ_j N_{i,p}(u) N_{j,q}(v)
/// P_ij` in the standard representation: degrees `p = degree_u`, `q = degree_v`, `n_u + p + 1`
/// knots in `u` and `n_v + q + 1` in `v` for `n_u × n_v` control points. The domain is `[t_p,
/// t_{n_u}] × [s_q, s_{n_v}]`.
#[derive(Debug, Clone, PartialEq)]
pub struct BSplineSurface {
    /// Degree `p` in `u`.
    pub degree_u: usize,
    /// Degree `q` in `v`.
    pub degree_v: usize,
    /// Knots in `u`, `n_u + p + 1` non-decreasing values.
    pub knots_u: Vec<f64>,
    /// Knots in `v`, `n_v + q + 1` non-decreasing values.
    pub knots_v: Vec<f64>,
    /// `control_points[i_u][i_v]`: `n_u` rows of `n_v` points each.
    pub control_points: Vec<Vec<[f64; 3]>>,
}

impl BSplineSurface {
    /// The point `S(u, v)`; `u` and `v` outside the domain are clamped to it. `O(p q)` after
    /// the two span searches.
    ///
    /// # Panics
    /// When the fields do not fit together (knot counts, empty or ragged rows).
    pub fn evaluate(&self, u: f64, v: f64) -> [f64; 3] {
        let (p, q) = (self.degree_u, self.degree_v);
        let nu = self.control_points.len();
        let nv = self.control_points[0].len();
        assert!(
            self.knots_u.len() == nu + p + 1 && self.knots_v.len() == nv + q + 1,
            "knot counts do not fit the control points"
        );
        let (u0, u1) = self.domain_u();
        let (v0, v1) = self.domain_v();
        let u = u.clamp(u0, u1);
        let v = v.clamp(v0, v1);
        let ku = find_span(&self.knots_u, p, nu, u);
        let kv = find_span(&self.knots_v, q, nv, v);
        let mut bu = vec![0.0; p + 1];
        let mut bv = vec![0.0; q + 1];
        basis_funs(&self.knots_u, p, ku, u, &mut bu);
        basis_funs(&self.knots_v, q, kv, v, &mut bv);
        let mut out = [0.0; 3];
        for (a, &wu) in bu.iter().enumerate() {
            let row = &self.control_points[ku - p + a];
            assert_eq!(row.len(), nv, "ragged control point rows");
            for (b, &wv) in bv.iter().enumerate() {
                let c = &row[kv - q + b];
                for k in 0..3 {
                    out[k] += wu * wv * c[k];
                }
            }
        }
        out
    }

    /// The domain in `u`: `[t_p, t_{n_u}]`.
    pub fn domain_u(&self) -> (f64, f64) {
        let p = self.degree_u;
        (self.knots_u[p], self.knots_u[self.knots_u.len() - 1 - p])
    }

    /// The domain in `v`: `[s_q, s_{n_v}]`.
    pub fn domain_v(&self) -> (f64, f64) {
        let q = self.degree_v;
        (self.knots_v[q], self.knots_v[self.knots_v.len() - 1 - q])
    }
}

/// The swept surface `s` as a non-rational B-spline surface within `tolerance` (an absolute
/// distance, in the units of the coordinates) of the exact surface, with `u = θ` on
/// `[start_angle, end_angle]` and `v` the profile's own parameter.
///
/// # Algorithm
/// The screw motion `M(θ)` is affine, so `X(θ, v) = Σ_j B_j(v) M(θ) P_j` for the control
/// points `P_j = (ρ_j, z_j)` of the profile's clamped form
/// ([`clamped_form`](super::clamped_form)), whose degree and knots are the surface's in `v`:
/// each control point traces the helix `M(θ) P_j = axis_point + ρ_j c(θ) + (z_j + pitch θ)
/// axis_direction`, with `c(θ)` the unit circle in the plane of `reference` and
/// `axis_direction × reference`. One cubic spline in `θ` on a clamped uniform knot vector
/// over `[start_angle, end_angle]`, shared by all of them, interpolates `c` at its Greville
/// abscissae `ξ_i`; the axial term is linear in `θ`, which the spline reproduces exactly with
/// the coefficients `ξ_i`. With the circle's coefficients `ĉ_i`, the surface's control
/// points are then `Q_ij = axis_point + ρ_j ĉ_i + (z_j + pitch ξ_i) axis_direction`, so
/// `S(θ, v) − X(θ, v) = Σ_j B_j(v) ρ_j (ĉ(θ) − c(θ))` and the deviation is at most `max_j |ρ_j|` times the circle's error. The spans start at 4 a
/// turn and grow, from the error measured at 16 points a span, until that bound is below
/// `0.8 · tolerance`, or until 4096 spans a turn (an error of about `1e-14` of the radius: a
/// smaller tolerance, also 0 or NaN, gets that). A closed profile gives a surface closed in `v` (equal
/// first and last control point columns); pitch 0 over exactly one turn gives one closed in
/// `u` (the last row set equal to the first).
///
/// Also for pitch 0, a surface of revolution. The frame is used as given: for vectors that are not unit
/// or not perpendicular the result still follows the formula of [`SweptProfile`].
///
/// ```
/// use cloudcurve::bspline::BSpline;
/// use cloudcurve::io::{helical_bspline_surface, SweptProfile};
/// // A straight profile 1 to 2 from the axis: a helicoid strip, two turns.
/// let profile = BSpline::new(1, vec![0.0, 0.0, 1.0, 1.0], vec![[1.0, 0.0], [2.0, 0.0]], false)?;
/// let s = SweptProfile {
///     axis_point: [0.0; 3],
///     axis_direction: [0.0, 0.0, 1.0],
///     reference: [1.0, 0.0, 0.0],
///     pitch: 0.1,
///     start_angle: 0.0,
///     end_angle: 4.0 * std::f64::consts::PI,
///     profile,
/// };
/// let b = helical_bspline_surface(&s, 1e-6);
/// assert_eq!((b.degree_u, b.domain_u()), (3, (0.0, s.end_angle)));
/// let (x, y) = (b.evaluate(5.0, 0.5), s.point(5.0, 0.5));
/// assert!((0..3).all(|k| (x[k] - y[k]).abs() <= 1e-6));
/// # Ok::<(), cloudcurve::Error>(())
/// ```
///
/// # Panics
/// When `end_angle ≤ start_angle` or an angle is not finite.
pub fn helical_bspline_surface(s: &SweptProfile, tolerance: f64) -> BSplineSurface {
    let (a, b) = (s.start_angle, s.end_angle);
    assert!(
        a.is_finite() && b.is_finite() && b > a,
        "a sweep needs finite angles with end_angle > start_angle, not {a} .. {b}"
    );
    let profile = clamped_form(&s.profile);
    let rho_max = largest_radius(&profile);
    let circle_tolerance = if rho_max > 0.0 {
        tolerance / rho_max
    } else {
        Real::INFINITY
    };
    let full_turn = s.pitch == 0.0 && ((b - a) - TAU).abs() <= 4.0 * Real::EPSILON * TAU;
    let mut circle = CircleSpline::within(a, b, circle_tolerance);
    if full_turn {
        let last = circle.coefficients.len() - 1;
        circle.coefficients[last] = circle.coefficients[0];
    }
    let binormal = s.binormal();
    let control_points = circle
        .coefficients
        .iter()
        .zip(&circle.greville)
        .map(|(c, &xi)| {
            let radial: [Real; 3] =
                std::array::from_fn(|k| c[0] * s.reference[k] + c[1] * binormal[k]);
            profile
                .control_points()
                .iter()
                .map(|q| {
                    let along = q[1] + s.pitch * xi;
                    std::array::from_fn(|k| {
                        s.axis_point[k] + q[0] * radial[k] + along * s.axis_direction[k]
                    })
                })
                .collect()
        })
        .collect();
    BSplineSurface {
        degree_u: DEGREE_U,
        degree_v: profile.degree(),
        knots_u: circle.knots,
        knots_v: profile.knots().to_vec(),
        control_points,
    }
}

/// The largest `|ρ|` of the control points of a profile.
fn largest_radius(profile: &BSpline<2>) -> Real {
    profile
        .control_points()
        .iter()
        .fold(0.0, |m: Real, q| m.max(q[0].abs()))
}

/// A cubic spline on a clamped uniform knot vector interpolating the unit circle `(cos θ,
/// sin θ)` at its Greville abscissae.
struct CircleSpline {
    knots: Vec<Real>,
    greville: Vec<Real>,
    coefficients: Vec<[Real; 2]>,
}

impl CircleSpline {
    /// The interpolant on `[a, b]` with the fewest spans (searched as described on
    /// [`helical_bspline_surface`]) whose measured error is at most `MARGIN · tolerance`.
    fn within(a: Real, b: Real, tolerance: Real) -> Self {
        let turns = (b - a) / TAU;
        let first = ((b - a) / FRAC_PI_2).ceil().max(1.0) as usize;
        let most = ((turns * MAX_SPANS_PER_TURN).ceil() as usize).max(first);
        // A tolerance ≤ 0 or NaN asks for the finest approximation: the cap.
        let target = MARGIN * tolerance.max(0.0);
        let mut spans = first;
        loop {
            let spline = Self::interpolating(a, b, spans);
            let error = spline.error();
            if error <= target || spans >= most {
                return spline;
            }
            // The error of cubic interpolation falls with the fourth power of the span.
            let grow = (error / target).powf(0.25) * 1.05;
            let next = (spans as Real * grow).ceil() as usize;
            spans = next.max(spans + 1).min(most);
        }
    }

    /// The interpolant with `spans` uniform knot spans on `[a, b]`.
    fn interpolating(a: Real, b: Real, spans: usize) -> Self {
        let p = DEGREE_U;
        let n = spans + p; // control points
        let mut knots = vec![a; p + 1];
        knots.extend((1..spans).map(|k| a + (b - a) * k as Real / spans as Real));
        knots.extend(std::iter::repeat_n(b, p + 1));
        let mut greville: Vec<Real> = (0..n)
            .map(|i| knots[i + 1..=i + p].iter().sum::<Real>() / p as Real)
            .collect();
        greville[0] = a;
        greville[n - 1] = b;
        // The collocation matrix is banded: row i has its non-zeros within columns i − p ..
        // i + p. It is totally positive, so elimination without pivoting is stable.
        let width = 2 * p + 1;
        let mut band = vec![vec![0.0; width]; n];
        let mut rhs: Vec<[Real; 2]> = greville
            .iter()
            .map(|&t| {
                let (s, c) = t.sin_cos();
                [c, s]
            })
            .collect();
        let mut basis = vec![0.0; p + 1];
        for (i, &t) in greville.iter().enumerate() {
            let k = find_span(&knots, p, n, t);
            basis_funs(&knots, p, k, t, &mut basis);
            for (x, &value) in basis.iter().enumerate() {
                let column = k - p + x;
                band[i][column + p - i] = value;
            }
        }
        for i in 0..n {
            let pivot = band[i][p];
            for r in i + 1..(i + p + 1).min(n) {
                let factor = band[r][i + p - r] / pivot;
                if factor == 0.0 {
                    continue;
                }
                for column in i..(i + p + 1).min(n) {
                    band[r][column + p - r] -= factor * band[i][column + p - i];
                }
                let above = rhs[i];
                rhs[r][0] -= factor * above[0];
                rhs[r][1] -= factor * above[1];
            }
        }
        for i in (0..n).rev() {
            let mut x = rhs[i];
            for column in i + 1..(i + p + 1).min(n) {
                let value = band[i][column + p - i];
                x[0] -= value * rhs[column][0];
                x[1] -= value * rhs[column][1];
            }
            let pivot = band[i][p];
            rhs[i] = [x[0] / pivot, x[1] / pivot];
        }
        CircleSpline {
            knots,
            greville,
            coefficients: rhs,
        }
    }

    /// The largest distance from the unit circle at [`CHECKS_PER_SPAN`] points in every span.
    fn error(&self) -> Real {
        let p = DEGREE_U;
        let n = self.coefficients.len();
        let mut basis = vec![0.0; p + 1];
        let mut worst: Real = 0.0;
        for k in p..n {
            let (t0, t1) = (self.knots[k], self.knots[k + 1]);
            for j in 0..CHECKS_PER_SPAN {
                let t = t0 + (t1 - t0) * (j as Real + 0.5) / CHECKS_PER_SPAN as Real;
                basis_funs(&self.knots, p, k, t, &mut basis);
                let mut x = [0.0; 2];
                for (a, &w) in basis.iter().enumerate() {
                    let c = self.coefficients[k - p + a];
                    x[0] += w * c[0];
                    x[1] += w * c[1];
                }
                let (s, c) = t.sin_cos();
                worst = worst.max((x[0] - c).hypot(x[1] - s));
            }
        }
        worst
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::bspline::{fit, FitParams};

    fn dot(a: &[Real; 3], b: &[Real; 3]) -> Real {
        a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
    }

    /// Equal first and last control point rows, and columns.
    fn closed_directions(b: &BSplineSurface) -> (bool, bool) {
        let rows = &b.control_points;
        let u = rows.first() == rows.last();
        let v = rows.iter().all(|r| r.first() == r.last());
        (u, v)
    }

    /// An open profile of degree `p`: a vase wall.
    fn open_profile(p: usize) -> BSpline<2> {
        let pts: Vec<[Real; 2]> = (0..60)
            .map(|i| {
                let t = i as Real / 59.0;
                [1.5 + 0.5 * (6.0 * t).sin(), 3.0 * t - 1.0]
            })
            .collect();
        let params = FitParams::default()
            .with_degree(p)
            .with_control_points(Some(10));
        fit(&pts, &params).unwrap().curve
    }

    /// A closed profile of degree `p`: a wavy ring 3 from the axis.
    fn closed_profile(p: usize) -> BSpline<2> {
        let pts: Vec<[Real; 2]> = (0..72)
            .map(|i| {
                let a = i as Real / 72.0 * TAU;
                [3.0 + 0.8 * a.cos() + 0.1 * (3.0 * a).cos(), 0.8 * a.sin()]
            })
            .collect();
        let params = FitParams::default()
            .with_closed(true)
            .with_degree(p)
            .with_control_points(Some(12));
        fit(&pts, &params).unwrap().curve
    }

    fn unit(v: [Real; 3]) -> [Real; 3] {
        let n = dot(&v, &v).sqrt();
        v.map(|c| c / n)
    }

    fn swept(profile: BSpline<2>, pitch: Real, start: Real, end: Real) -> SweptProfile {
        SweptProfile {
            axis_point: [1.0, -2.0, 0.5],
            axis_direction: unit([1.0, 2.0, 2.0]),
            reference: unit([2.0, -1.0, 0.0]),
            pitch,
            start_angle: start,
            end_angle: end,
            profile,
        }
    }

    fn distance(a: &[Real; 3], b: &[Real; 3]) -> Real {
        (0..3).map(|k| (a[k] - b[k]).powi(2)).sum::<Real>().sqrt()
    }

    /// The largest distance of `b` from the exact surface over a dense grid (`u = θ`).
    fn max_deviation(s: &SweptProfile, b: &BSplineSurface) -> Real {
        let (v0, v1) = s.profile.domain();
        let mut worst: Real = 0.0;
        for i in 0..=3000 {
            let theta = s.start_angle + (s.end_angle - s.start_angle) * i as Real / 3000.0;
            for j in 0..=12 {
                let v = v0 + (v1 - v0) * j as Real / 12.0;
                worst = worst.max(distance(&b.evaluate(theta, v), &s.point(theta, v)));
            }
        }
        worst
    }

    #[test]
    fn the_point_formula() {
        let profile = BSpline::new(
            1,
            vec![0.0, 0.0, 1.0, 1.0],
            vec![[2.0, 1.0], [2.0, 3.0]],
            false,
        )
        .unwrap();
        let s = SweptProfile {
            axis_point: [1.0, 1.0, 1.0],
            axis_direction: [0.0, 0.0, 1.0],
            reference: [1.0, 0.0, 0.0],
            pitch: 0.5,
            start_angle: 0.0,
            end_angle: 1.0,
            profile,
        };
        // θ = π/2 points along axis × reference = y; the pitch lifts by π/4.
        let x = s.point(FRAC_PI_2, 0.5);
        let want = [1.0, 3.0, 1.0 + 2.0 + 0.5 * FRAC_PI_2];
        assert!(distance(&x, &want) < 1e-15, "{x:?}");
        assert_eq!(s.point(0.0, 0.0), [3.0, 1.0, 2.0]);
    }

    #[test]
    fn helical_surfaces_are_within_the_tolerance() {
        for (profile, pitch, start, end) in [
            (open_profile(2), 0.35, 0.0, 3.0 * TAU),
            (open_profile(3), -0.2, -1.0, 1.5),
            (open_profile(1), 0.1, 0.5, 0.5 + 2.0 * TAU),
            (closed_profile(2), 0.4, -1.0, 3.0 * TAU - 1.0),
            (closed_profile(3), 1.0, 2.0, 2.0 + TAU),
        ] {
            let s = swept(profile, pitch, start, end);
            for tolerance in [1e-4, 1e-7, 1e-10] {
                let b = helical_bspline_surface(&s, tolerance);
                let deviation = max_deviation(&s, &b);
                assert!(deviation <= tolerance, "{deviation:e} > {tolerance:e}");
                assert_eq!(b.domain_u(), (start, end));
                assert_eq!(b.domain_v(), s.profile.domain());
                assert_eq!((b.degree_u, b.degree_v), (3, s.profile.degree()));
                let clamped = clamped_form(&s.profile);
                assert_eq!(b.knots_v, clamped.knots());
                assert!(b
                    .control_points
                    .iter()
                    .all(|r| r.len() == clamped.control_points().len()));
                assert_eq!(b.knots_u.len(), b.control_points.len() + 4);
                let (u_closed, v_closed) = closed_directions(&b);
                assert!(!u_closed);
                assert_eq!(v_closed, s.profile.is_closed());
            }
        }
    }

    #[test]
    fn revolutions_as_b_spline_surfaces() {
        for (profile, start, end, full_turn) in [
            (open_profile(2), 0.0, TAU, true),
            (closed_profile(2), 0.3, 0.3 + TAU, true),
            (open_profile(3), 0.0, 4.0, false),
            (closed_profile(2), 1.0, 5.0, false),
            (open_profile(2), 0.0, 1.5 * TAU, false),
        ] {
            let s = swept(profile, 0.0, start, end);
            let b = helical_bspline_surface(&s, 1e-8);
            let deviation = max_deviation(&s, &b);
            assert!(deviation <= 1e-8, "{deviation:e}");
            let (u_closed, v_closed) = closed_directions(&b);
            assert_eq!(u_closed, full_turn);
            assert_eq!(v_closed, s.profile.is_closed());
        }
    }

    #[test]
    fn spans_grow_as_the_tolerance_shrinks_up_to_a_cap() {
        let s = swept(open_profile(2), 0.3, 0.0, 2.0 * TAU);
        let rows = |t: Real| helical_bspline_surface(&s, t).control_points.len();
        let coarse = rows(1e-3);
        let fine = rows(1e-9);
        assert!(coarse < fine, "{coarse} {fine}");
        // A tolerance beyond reach stops at 4096 spans a turn, still close to exact.
        let b = helical_bspline_surface(&s, 0.0);
        assert_eq!(b.control_points.len(), 2 * 4096 + 3);
        assert!(max_deviation(&s, &b) < 1e-12);
        assert_eq!(helical_bspline_surface(&s, Real::NAN), b);
        assert_eq!(helical_bspline_surface(&s, -1.0), b);
        // Without a radius there is nothing to approximate.
        let on_axis = BSpline::new(
            1,
            vec![0.0, 0.0, 1.0, 1.0],
            vec![[0.0, 0.0], [0.0, 1.0]],
            false,
        )
        .unwrap();
        let b = helical_bspline_surface(&swept(on_axis, 0.3, 0.0, TAU), 1e-9);
        assert_eq!(b.control_points.len(), 4 + 3);
    }

    #[test]
    fn surface_evaluation_clamps_to_the_domain() {
        let s = swept(closed_profile(2), 0.2, 0.0, 4.0);
        let b = helical_bspline_surface(&s, 1e-9);
        let (v0, v1) = b.domain_v();
        assert_eq!(b.evaluate(-1.0, v0 - 1.0), b.evaluate(0.0, v0));
        assert_eq!(b.evaluate(9.0, v1 + 1.0), b.evaluate(4.0, v1));
        // The ends of a clamped surface are its corner control points.
        assert_eq!(b.evaluate(0.0, v0), b.control_points[0][0]);
    }
}
