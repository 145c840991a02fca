//! Kinematic surfaces: a profile curve swept by a rotation or a screw motion about an axis
//! ([`SweptProfile`]), written as an IGES 5.3 or STEP AP214 surface ([`write_swept_iges`],
//! [`write_swept_step`]), and its tensor-product B-spline approximation
//! ([`helical_bspline_surface`], [`BSplineSurface`]).

use std::f64::consts::{FRAC_PI_2, TAU};
use std::io::{self, Write};

use super::cad::{clamped_form, real, utc_date, CadHeader};
use super::iges::{date, hollerith, line, pack, DATA_COLUMNS, PARAMETER_COLUMNS};
use super::step::{list, string, SCHEMA};
use crate::bspline::basis::{basis_funs, find_span};
use crate::bspline::BSpline;
use crate::point::Real;

/// The largest deviation of the B-spline surface the writers export for a helical sweep
/// (`pitch ≠ 0`: IGES entity 128, STEP `B_SPLINE_SURFACE_WITH_KNOTS`) from the exact swept
/// surface, as a fraction of the largest distance of a profile control point from the axis:
/// the writers call [`helical_bspline_surface`] with `tolerance = SWEPT_SURFACE_TOLERANCE ×
/// max |ρ_j|`. A rotation (`pitch = 0`) is written exactly and does not use it.
pub const SWEPT_SURFACE_TOLERANCE: Real = 1e-8;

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
/// Axis and reference vectors count as unit and perpendicular within this.
const FRAME_TOLERANCE: Real = 1e-9;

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

    /// The profile's point `(ρ, z)` placed in the half-plane at `angle`, not lifted by the
    /// pitch (the writers' generatrix): `axis_point + ρ · radial(angle) + z · axis_direction`.
    fn in_half_plane(&self, angle: Real, q: &[Real; 2]) -> [Real; 3] {
        let radial = self.radial(angle);
        std::array::from_fn(|k| {
            self.axis_point[k] + q[0] * radial[k] + q[1] * self.axis_direction[k]
        })
    }

    /// The checks of the writers: finite values, a unit axis and a unit reference
    /// perpendicular to it (to [`FRAME_TOLERANCE`]), `end_angle > start_angle`.
    fn check(&self) -> io::Result<()> {
        let invalid = |reason: &str| {
            Err(io::Error::new(
                io::ErrorKind::InvalidInput,
                format!("swept surface: {reason}"),
            ))
        };
        let finite = self
            .axis_point
            .iter()
            .chain(&self.axis_direction)
            .chain(&self.reference)
            .chain(&[self.pitch, self.start_angle, self.end_angle])
            .all(|x| x.is_finite());
        if !finite {
            return invalid("the axis, pitch and angles must be finite");
        }
        let d = &self.axis_direction;
        let r = &self.reference;
        if (dot(d, d).sqrt() - 1.0).abs() > FRAME_TOLERANCE {
            return invalid("the axis direction must be a unit vector");
        }
        if (dot(r, r).sqrt() - 1.0).abs() > FRAME_TOLERANCE || dot(d, r).abs() > FRAME_TOLERANCE {
            return invalid("the reference must be a unit vector perpendicular to the axis");
        }
        if self.end_angle <= self.start_angle {
            return invalid("the end angle must be larger than the start angle");
        }
        Ok(())
    }

    /// The angle range of a rotation as the writers put it: `end − start`, at most `2π`.
    fn revolution_sweep(&self) -> Real {
        (self.end_angle - self.start_angle).min(TAU)
    }
}

fn dot(a: &[Real; 3], b: &[Real; 3]) -> Real {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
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
/// Also for pitch 0, where [`write_swept_iges`] and [`write_swept_step`] write the exact
/// surface of revolution instead. The frame is used as given: for vectors that are not unit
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

/// The distinct values of a knot vector and their multiplicities.
fn multiplicities(knots: &[Real]) -> (Vec<Real>, Vec<usize>) {
    let mut values: Vec<Real> = Vec::new();
    let mut counts: Vec<usize> = Vec::new();
    for &t in knots {
        if values.last() == Some(&t) {
            *counts.last_mut().expect("counts follow values") += 1;
        } else {
            values.push(t);
            counts.push(1);
        }
    }
    (values, counts)
}

/// An axis-aligned box, grown point by point.
struct Bounds {
    min: [Real; 3],
    max: [Real; 3],
}

impl Bounds {
    fn new() -> Self {
        Bounds {
            min: [Real::INFINITY; 3],
            max: [Real::NEG_INFINITY; 3],
        }
    }

    fn add(&mut self, q: &[Real; 3], margin: [Real; 3]) {
        for k in 0..3 {
            self.min[k] = self.min[k].min(q[k] - margin[k]);
            self.max[k] = self.max[k].max(q[k] + margin[k]);
        }
    }

    /// The diagonal's length.
    fn extent(&self) -> Real {
        (0..3)
            .map(|k| (self.max[k] - self.min[k]).powi(2))
            .sum::<Real>()
            .sqrt()
    }

    /// The largest absolute coordinate.
    fn max_coordinate(&self) -> Real {
        self.min
            .iter()
            .chain(&self.max)
            .fold(0.0, |m: Real, x| m.max(x.abs()))
    }
}

/// What the writers put in a file for `s`: the exact surface of revolution or the B-spline
/// surface, with a box holding the surface.
enum Geometry {
    Revolution {
        /// The generatrix: the clamped profile placed in the half-plane at `start_angle`.
        generatrix: BSpline<3>,
        /// The rotation from the generatrix, `(0, 2π]`.
        sweep: Real,
    },
    Helical(BSplineSurface),
}

impl Geometry {
    fn of(s: &SweptProfile) -> io::Result<(Geometry, Bounds)> {
        s.check()?;
        let mut bounds = Bounds::new();
        if s.pitch == 0.0 {
            let profile = clamped_form(&s.profile);
            let cps: Vec<[Real; 3]> = profile
                .control_points()
                .iter()
                .map(|q| s.in_half_plane(s.start_angle, q))
                .collect();
            // The surface lies in the revolved control polygon: within the circles of the
            // control points about the axis, whose boxes are these.
            let d = &s.axis_direction;
            for q in profile.control_points() {
                let centre = std::array::from_fn(|k| s.axis_point[k] + q[1] * d[k]);
                let margin =
                    std::array::from_fn(|k| q[0].abs() * (1.0 - d[k] * d[k]).max(0.0).sqrt());
                bounds.add(&centre, margin);
            }
            let generatrix =
                BSpline::new(profile.degree(), profile.knots().to_vec(), cps, false)
                    .map_err(|e| io::Error::new(io::ErrorKind::InvalidInput, e.to_string()))?;
            let sweep = s.revolution_sweep();
            Ok((Geometry::Revolution { generatrix, sweep }, bounds))
        } else {
            let tolerance = SWEPT_SURFACE_TOLERANCE * largest_radius(&clamped_form(&s.profile));
            let surface = helical_bspline_surface(s, tolerance);
            for q in surface.control_points.iter().flatten() {
                bounds.add(q, [0.0; 3]);
            }
            Ok((Geometry::Helical(surface), bounds))
        }
    }
}

/// `u_closed`, `v_closed` of a B-spline surface: equal first and last control point rows,
/// and columns.
fn closed_directions(b: &BSplineSurface) -> (bool, bool) {
    let rows = &b.control_points;
    let u = rows.first() == rows.last();
    let v = rows.iter().all(|r| r.first() == r.last());
    (u, v)
}

/// One IGES entity: its directory entry's type, form, status, label, and its parameters
/// (the type first).
struct IgesEntity {
    kind: u32,
    form: u32,
    /// Directory entry field 9: blank status, subordinate switch, use flag, hierarchy.
    status: &'static str,
    label: &'static str,
    fields: Vec<String>,
}

/// Status of an entity that stands on its own.
const INDEPENDENT: &str = "00000000";
/// Status of an entity that exists as a part of another (subordinate switch 01: physically
/// dependent), so that a reader does not take it as a separate object.
const DEPENDENT: &str = "00010000";

/// The parameters of a clamped B-spline curve in 3D as entity 126 (all weights 1), planar
/// with `normal`.
fn curve_126(c: &BSpline<3>, normal: &[Real; 3]) -> Vec<String> {
    let cps = c.control_points();
    let k = cps.len() - 1;
    let closed = cps.first() == cps.last();
    let mut fields: Vec<String> = vec![
        "126".into(),
        k.to_string(),
        c.degree().to_string(),
        "1".into(),
        u8::from(closed).to_string(),
        "1".into(),
        "0".into(),
    ];
    fields.extend(c.knots().iter().map(|&t| real(t)));
    fields.extend((0..=k).map(|_| real(1.0)));
    fields.extend(cps.iter().flatten().map(|&x| real(x)));
    let (u0, u1) = c.domain();
    fields.push(real(u0));
    fields.push(real(u1));
    fields.extend(normal.iter().map(|&x| real(x)));
    fields
}

/// The parameters of entity 128 (all weights 1, polynomial, not periodic).
fn surface_128(b: &BSplineSurface) -> Vec<String> {
    let (u_closed, v_closed) = closed_directions(b);
    let k1 = b.control_points.len() - 1;
    let k2 = b.control_points[0].len() - 1;
    let mut fields: Vec<String> = vec![
        "128".into(),
        k1.to_string(),
        k2.to_string(),
        b.degree_u.to_string(),
        b.degree_v.to_string(),
        u8::from(u_closed).to_string(),
        u8::from(v_closed).to_string(),
        "1".into(),
        "0".into(),
        "0".into(),
    ];
    fields.extend(b.knots_u.iter().map(|&t| real(t)));
    fields.extend(b.knots_v.iter().map(|&t| real(t)));
    fields.extend((0..(k1 + 1) * (k2 + 1)).map(|_| real(1.0)));
    // The first index (u) varies fastest.
    for j in 0..=k2 {
        for row in &b.control_points {
            fields.extend(row[j].iter().map(|&x| real(x)));
        }
    }
    let (u0, u1) = b.domain_u();
    let (v0, v1) = b.domain_v();
    fields.extend([u0, u1, v0, v1].map(real));
    fields
}

/// Writes the swept surface `s` as an IGES 5.3 file.
///
/// # Entities
/// - **pitch 0**: a surface of revolution, entity 120 (form 0), exact. Its axis is a line,
///   entity 110, from `axis_point + z_min · axis_direction` along `axis_direction` (`z_min`,
///   `z_max` the extreme profile control points' `z`; length `z_max − z_min`, or the largest
///   `|ρ|` when that is larger, or 1); its generatrix a rational B-spline curve, entity 126
///   (weights 1, planar, with the half-plane's normal `radial × axis_direction`, where
///   `radial = cos start_angle · reference + sin start_angle · axis_direction × reference`):
///   the profile's clamped form ([`clamped_form`](super::clamped_form)) placed in the
///   half-plane at `start_angle`, `axis_point + ρ · radial + z · axis_direction`. Entity 120 turns the
///   generatrix counter-clockwise about the line from its start point to its end point
///   (right-handedly about `axis_direction`), with angles relative to the generatrix, so its
///   start angle is 0 and its terminate angle `end_angle − start_angle`, at most `2π` (a
///   longer rotation covers the same full turn). The surface's parameters are thus `θ −
///   start_angle` and the profile's `v`. (OpenCASCADE reads entity 120 about the reversed
///   axis with the angles mirrored, `2π − terminate … 2π − start`: the same surface, its
///   first parameter running from the end of the sweep back to its start.) The line and the curve are marked physically
///   dependent (subordinate switch 01), so a reader takes the surface as the one object.
/// - **pitch ≠ 0**: a rational B-spline surface, entity 128 (form 0, weights 1, PROP3 = 1
///   polynomial, not periodic; PROP1/PROP2 = 1 when closed in `u`/`v`), the
///   [`helical_bspline_surface`] within [`SWEPT_SURFACE_TOLERANCE`] `× max |ρ_j|` of the
///   exact surface: first parameter `u = θ` on `[start_angle, end_angle]`, second the
///   profile's `v`.
///
/// # Format
/// As [`write_iges`](super::write_iges): fixed 80-column lines in the sections Start (the
/// header's description), Global (millimetres, the coordinates unscaled, 15 significant
/// digits, a resolution of `1e-9` of the surface's extent, the maximum coordinate of a box
/// holding the surface), Directory Entry (two lines an entity), Parameter Data and
/// Terminate; numbers are the shortest decimals that read back to the same `f64`.
///
/// ```
/// use cloudcurve::bspline::BSpline;
/// use cloudcurve::io::{write_swept_iges, CadHeader, SweptProfile};
/// // A cylinder of radius 2 and height 3: a straight profile revolved a full turn.
/// let profile = BSpline::new(1, vec![0.0, 0.0, 1.0, 1.0], vec![[2.0, 0.0], [2.0, 3.0]], false)?;
/// let s = SweptProfile {
///     axis_point: [0.0; 3],
///     axis_direction: [0.0, 0.0, 1.0],
///     reference: [1.0, 0.0, 0.0],
///     pitch: 0.0,
///     start_angle: 0.0,
///     end_angle: std::f64::consts::TAU,
///     profile,
/// };
/// let mut out = Vec::new();
/// write_swept_iges(&mut out, &s, &CadHeader::new("cylinder.igs"))?;
/// let text = String::from_utf8(out).unwrap();
/// assert!(text.lines().any(|l| l.starts_with("120,1,3,0.0,6.283185307179586;")));
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
///
/// # Errors
/// Any error of `w`; [`io::ErrorKind::InvalidInput`] when a value of `s` is not finite, the
/// axis direction or the reference is not a unit vector or they are not perpendicular (to
/// `1e-9`), or `end_angle ≤ start_angle`.
pub fn write_swept_iges(w: &mut dyn Write, s: &SweptProfile, header: &CadHeader) -> io::Result<()> {
    let (geometry, bounds) = Geometry::of(s)?;
    let entities = match &geometry {
        Geometry::Revolution { generatrix, sweep } => {
            let d = s.axis_direction;
            let (mut z_min, mut z_max, mut rho) = (Real::INFINITY, Real::NEG_INFINITY, 0.0);
            for q in s.profile.control_points() {
                z_min = z_min.min(q[1]);
                z_max = z_max.max(q[1]);
                rho = q[0].abs().max(rho);
            }
            let mut length = (z_max - z_min).max(rho);
            if length == 0.0 {
                length = 1.0;
            }
            let start: [Real; 3] = std::array::from_fn(|k| s.axis_point[k] + z_min * d[k]);
            let end: [Real; 3] = std::array::from_fn(|k| start[k] + length * d[k]);
            let mut axis = vec!["110".to_string()];
            axis.extend(start.iter().chain(&end).map(|&x| real(x)));
            let normal = cross(&s.radial(s.start_angle), &d);
            vec![
                IgesEntity {
                    kind: 110,
                    form: 0,
                    status: DEPENDENT,
                    label: "AXIS",
                    fields: axis,
                },
                IgesEntity {
                    kind: 126,
                    form: 0,
                    status: DEPENDENT,
                    label: "PROFILE",
                    fields: curve_126(generatrix, &normal),
                },
                IgesEntity {
                    kind: 120,
                    form: 0,
                    status: INDEPENDENT,
                    label: "REVOLVED",
                    // Directory entry pointers of the line and the curve.
                    fields: vec![
                        "120".into(),
                        "1".into(),
                        "3".into(),
                        real(0.0),
                        real(*sweep),
                    ],
                },
            ]
        }
        Geometry::Helical(surface) => vec![IgesEntity {
            kind: 128,
            form: 0,
            status: INDEPENDENT,
            label: "HELICAL",
            fields: surface_128(surface),
        }],
    };
    write_iges_entities(w, header, &entities, &bounds)
}

/// The five IGES sections around `entities`, which refer to each other by directory entry
/// sequence numbers `1, 3, 5, …` in the given order.
fn write_iges_entities(
    w: &mut dyn Write,
    header: &CadHeader,
    entities: &[IgesEntity],
    bounds: &Bounds,
) -> io::Result<()> {
    let description = super::cad::ascii_field(&header.description, usize::MAX);
    let mut start: Vec<String> = description
        .as_bytes()
        .chunks(DATA_COLUMNS)
        .map(|b| String::from_utf8_lossy(b).into_owned())
        .collect();
    if start.is_empty() {
        start.push(String::new());
    }
    let extent = bounds.extent();
    let resolution = if extent > 0.0 { 1e-9 * extent } else { 1e-9 };
    let product = if header.file_name.is_empty() {
        "surface"
    } else {
        header.file_name.as_str()
    };
    let global: Vec<String> = vec![
        "1H,".into(),
        "1H;".into(),
        hollerith(product),
        hollerith(&header.file_name),
        hollerith(&header.system),
        hollerith(&header.system),
        "32".into(),
        "38".into(),
        "6".into(),
        "308".into(),
        "15".into(),
        hollerith(product),
        real(1.0),
        "2".into(),
        "2HMM".into(),
        "1".into(),
        real(1.0),
        date(header.timestamp),
        real(resolution),
        real(bounds.max_coordinate()),
        String::new(),
        String::new(),
        "11".into(),
        "0".into(),
        date(header.timestamp),
    ];
    let global = pack(&global, DATA_COLUMNS);
    let parameters: Vec<Vec<String>> = entities
        .iter()
        .map(|e| pack(&e.fields, PARAMETER_COLUMNS))
        .collect();

    for (i, s) in start.iter().enumerate() {
        line(w, s, 'S', i + 1)?;
    }
    for (i, g) in global.iter().enumerate() {
        line(w, g, 'G', i + 1)?;
    }
    let field = |s: &str| format!("{s:>8}");
    let mut first_line = 1;
    for (i, (e, p)) in entities.iter().zip(&parameters).enumerate() {
        let kind = e.kind.to_string();
        let de1: String = [
            kind.as_str(),
            &first_line.to_string(),
            "0",
            "0",
            "0",
            "0",
            "0",
            "0",
            e.status,
        ]
        .map(field)
        .concat();
        let de2: String = [
            kind.as_str(),
            "0",
            "0",
            &p.len().to_string(),
            &e.form.to_string(),
            "",
            "",
            e.label,
            "0",
        ]
        .map(field)
        .concat();
        line(w, &de1, 'D', 2 * i + 1)?;
        line(w, &de2, 'D', 2 * i + 2)?;
        first_line += p.len();
    }
    let mut sequence = 1;
    for (i, p) in parameters.iter().enumerate() {
        for data in p {
            line(w, &format!("{data:<64}{:>8}", 2 * i + 1), 'P', sequence)?;
            sequence += 1;
        }
    }
    let terminate = format!(
        "S{:>7}G{:>7}D{:>7}P{:>7}",
        start.len(),
        global.len(),
        2 * entities.len(),
        sequence - 1
    );
    line(w, &terminate, 'T', 1)
}

/// Writes the swept surface `s` as a STEP file (ISO 10303-21, schema AP214
/// `AUTOMOTIVE_DESIGN`): the surface in a `GEOMETRIC_SET` of a
/// `GEOMETRICALLY_BOUNDED_SURFACE_SHAPE_REPRESENTATION`, attached to a product as
/// [`write_step`](super::write_step) attaches a curve.
///
/// # Entities
/// - **pitch 0**: a `SURFACE_OF_REVOLUTION`, exact: `swept_curve` the generatrix as a
///   `B_SPLINE_CURVE_WITH_KNOTS` (the profile's clamped form placed in the half-plane at
///   `start_angle`, as in [`write_swept_iges`]), `axis_position` an `AXIS1_PLACEMENT` at
///   `axis_point` along `axis_direction`. Its first parameter is the rotation angle from the
///   generatrix, right-handed about the axis, and it is always a full turn; a
///   `RECTANGULAR_TRIMMED_SURFACE` bounds it to `[0, end_angle − start_angle]` × the
///   profile's domain, the angle range at most `2π` (a longer rotation covers the same full
///   turn). The trimmed surface is written for a full turn too: it makes the surface a
///   bounded one, and a reader such as OpenCASCADE makes faces only of bounded surfaces in
///   a `GEOMETRIC_SET` (it drops a bare `SURFACE_OF_REVOLUTION` there).
/// - **pitch ≠ 0**: a `B_SPLINE_SURFACE_WITH_KNOTS`, the [`helical_bspline_surface`] within
///   [`SWEPT_SURFACE_TOLERANCE`] `× max |ρ_j|` of the exact surface (`u = θ`, `v` the
///   profile's parameter; control points listed by rows of constant `u`; `u_closed` and
///   `v_closed` true when the first and last rows, or columns, are equal).
///
/// # Format
/// As [`write_step`](super::write_step): a 3D context in millimetres and radians with an
/// uncertainty of `1e-9` of the extent of a box holding the surface; numbers are the
/// shortest decimals that read back to the same `f64`; the header carries the description,
/// file name, date and system.
///
/// ```
/// use cloudcurve::bspline::BSpline;
/// use cloudcurve::io::{write_swept_step, CadHeader, SweptProfile};
/// let profile = BSpline::new(1, vec![0.0, 0.0, 1.0, 1.0], vec![[2.0, 0.0], [2.0, 3.0]], false)?;
/// let s = SweptProfile {
///     axis_point: [0.0; 3],
///     axis_direction: [0.0, 0.0, 1.0],
///     reference: [1.0, 0.0, 0.0],
///     pitch: 0.0,
///     start_angle: 0.0,
///     end_angle: 4.0,
///     profile,
/// };
/// let mut out = Vec::new();
/// write_swept_step(&mut out, &s, &CadHeader::new("cylinder.step"))?;
/// let text = String::from_utf8(out).unwrap();
/// assert!(text.contains("RECTANGULAR_TRIMMED_SURFACE('surface',#18,0.0,4.0,0.0,1.0,.T.,.T.);"));
/// assert!(text.contains("SURFACE_OF_REVOLUTION('',#19,#20);"));
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
///
/// # Errors
/// As [`write_swept_iges`].
pub fn write_swept_step(w: &mut dyn Write, s: &SweptProfile, header: &CadHeader) -> io::Result<()> {
    let (geometry, bounds) = Geometry::of(s)?;
    let extent = bounds.extent();
    let uncertainty = if extent > 0.0 { 1e-9 * extent } else { 1e-9 };
    let (y, mo, d, h, mi, sec) = utc_date(header.timestamp.unwrap_or(0));

    writeln!(w, "ISO-10303-21;\nHEADER;")?;
    writeln!(
        w,
        "FILE_DESCRIPTION(({}),'2;1');",
        string(&header.description)
    )?;
    writeln!(
        w,
        "FILE_NAME({},'{y:04}-{mo:02}-{d:02}T{h:02}:{mi:02}:{sec:02}',(''),(''),{},{},'');",
        string(&header.file_name),
        string(&header.system),
        string(&header.system),
    )?;
    writeln!(w, "FILE_SCHEMA(('{SCHEMA}'));\nENDSEC;\nDATA;")?;
    let mut entities: Vec<String> = vec![
        "APPLICATION_CONTEXT('automotive design')".to_string(),
        "APPLICATION_PROTOCOL_DEFINITION('international standard','automotive_design',2000,#1)"
            .into(),
        "PRODUCT_CONTEXT('',#1,'mechanical')".into(),
        "PRODUCT('surface','surface','',(#3))".into(),
        "PRODUCT_DEFINITION_FORMATION('','',#4)".into(),
        "PRODUCT_DEFINITION_CONTEXT('part definition',#1,'design')".into(),
        "PRODUCT_DEFINITION('design','',#5,#6)".into(),
        "PRODUCT_DEFINITION_SHAPE('','',#7)".into(),
        "SHAPE_DEFINITION_REPRESENTATION(#8,#15)".into(),
        "(LENGTH_UNIT()NAMED_UNIT(*)SI_UNIT(.MILLI.,.METRE.))".into(),
        "(NAMED_UNIT(*)PLANE_ANGLE_UNIT()SI_UNIT($,.RADIAN.))".into(),
        "(NAMED_UNIT(*)SI_UNIT($,.STERADIAN.)SOLID_ANGLE_UNIT())".into(),
        format!(
            "UNCERTAINTY_MEASURE_WITH_UNIT(LENGTH_MEASURE({}),#10,'distance_accuracy_value','confusion accuracy')",
            real(uncertainty)
        ),
        "(GEOMETRIC_REPRESENTATION_CONTEXT(3)GLOBAL_UNCERTAINTY_ASSIGNED_CONTEXT((#13))\
         GLOBAL_UNIT_ASSIGNED_CONTEXT((#10,#11,#12))REPRESENTATION_CONTEXT('',''))"
            .into(),
        "GEOMETRICALLY_BOUNDED_SURFACE_SHAPE_REPRESENTATION('surface',(#16),#14)".into(),
        "GEOMETRIC_SET('',(#17))".into(),
    ];
    // `#id` of the entity pushed next.
    let next = |entities: &Vec<String>| entities.len() + 1;
    let point = |q: &[Real; 3]| format!("CARTESIAN_POINT('',{})", list(q.iter().map(|&x| real(x))));
    match &geometry {
        Geometry::Revolution { generatrix, sweep } => {
            let (v0, v1) = generatrix.domain();
            let revolution = next(&entities) + 1;
            entities.push(format!(
                "RECTANGULAR_TRIMMED_SURFACE('surface',#{revolution},{},{},{},{},.T.,.T.)",
                real(0.0),
                real(*sweep),
                real(v0),
                real(v1)
            ));
            let (curve, axis) = (revolution + 1, revolution + 2);
            entities.push(format!("SURFACE_OF_REVOLUTION('',#{curve},#{axis})"));
            let cps = generatrix.control_points();
            let first_point = axis + 3;
            let (values, counts) = multiplicities(generatrix.knots());
            entities.push(format!(
                "B_SPLINE_CURVE_WITH_KNOTS('profile',{},{},.UNSPECIFIED.,{},.U.,{},{},.UNSPECIFIED.)",
                generatrix.degree(),
                list((0..cps.len()).map(|i| format!("#{}", first_point + i))),
                if cps.first() == cps.last() { ".T." } else { ".F." },
                list(counts.iter().map(|m| m.to_string())),
                list(values.iter().map(|&t| real(t))),
            ));
            entities.push(format!("AXIS1_PLACEMENT('',#{},#{})", axis + 1, axis + 2));
            entities.push(point(&s.axis_point));
            entities.push(format!(
                "DIRECTION('',{})",
                list(s.axis_direction.iter().map(|&x| real(x)))
            ));
            entities.extend(cps.iter().map(point));
        }
        Geometry::Helical(b) => {
            let (u_closed, v_closed) = closed_directions(b);
            let nv = b.control_points[0].len();
            let first_point = next(&entities) + 1;
            let rows = list(
                (0..b.control_points.len())
                    .map(|i| list((0..nv).map(|j| format!("#{}", first_point + i * nv + j)))),
            );
            let (u_values, u_counts) = multiplicities(&b.knots_u);
            let (v_values, v_counts) = multiplicities(&b.knots_v);
            let logical = |x: bool| if x { ".T." } else { ".F." };
            entities.push(format!(
                "B_SPLINE_SURFACE_WITH_KNOTS('surface',{},{},{rows},.UNSPECIFIED.,{},{},.U.,{},{},{},{},.UNSPECIFIED.)",
                b.degree_u,
                b.degree_v,
                logical(u_closed),
                logical(v_closed),
                list(u_counts.iter().map(|m| m.to_string())),
                list(v_counts.iter().map(|m| m.to_string())),
                list(u_values.iter().map(|&t| real(t))),
                list(v_values.iter().map(|&t| real(t))),
            ));
            entities.extend(b.control_points.iter().flatten().map(point));
        }
    }
    for (i, e) in entities.iter().enumerate() {
        writeln!(w, "#{}={e};", i + 1)?;
    }
    writeln!(w, "ENDSEC;\nEND-ISO-10303-21;")
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::bspline::{fit, FitParams};
    use std::collections::HashMap;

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

    fn iges(s: &SweptProfile) -> String {
        let mut out = Vec::new();
        write_swept_iges(&mut out, s, &CadHeader::new("swept.igs")).unwrap();
        String::from_utf8(out).unwrap()
    }

    fn step(s: &SweptProfile) -> String {
        let mut out = Vec::new();
        write_swept_step(&mut out, s, &CadHeader::new("swept.step")).unwrap();
        String::from_utf8(out).unwrap()
    }

    /// An IGES entity as a reader finds it: type, status, form and parameter fields.
    struct Parsed {
        kind: u32,
        status: String,
        form: u32,
        fields: Vec<String>,
    }

    /// The entities of an IGES file, checking the fixed format, the sections and every
    /// pointer between the Directory Entry and Parameter Data sections.
    fn parse_iges(text: &str) -> Vec<Parsed> {
        let lines: Vec<&str> = text.lines().collect();
        assert!(lines.iter().all(|l| l.len() == 80 && l.is_ascii()));
        let order = "SGDPT";
        let mut last = ('S', 0);
        for l in &lines {
            let section = l.as_bytes()[72] as char;
            let seq: usize = l[73..].trim().parse().unwrap();
            if section == last.0 {
                assert_eq!(seq, last.1 + 1, "{l}");
            } else {
                assert!(order.find(section) > order.find(last.0), "{l}");
                assert_eq!(seq, 1, "{l}");
            }
            last = (section, seq);
        }
        let section =
            |c: &str| -> Vec<&str> { lines.iter().copied().filter(|l| &l[72..73] == c).collect() };
        let (d, p) = (section("D"), section("P"));
        let t = lines.last().unwrap();
        assert_eq!(
            &t[..32],
            format!(
                "S{:>7}G{:>7}D{:>7}P{:>7}",
                section("S").len(),
                section("G").len(),
                d.len(),
                p.len()
            )
        );
        assert_eq!(d.len() % 2, 0);
        let field = |l: &str, i: usize| l[8 * i..8 * i + 8].trim().to_string();
        let mut next = 1;
        let mut out = Vec::new();
        for e in 0..d.len() / 2 {
            let (d1, d2) = (d[2 * e], d[2 * e + 1]);
            assert_eq!(field(d1, 0), field(d2, 0));
            let first: usize = field(d1, 1).parse().unwrap();
            let count: usize = field(d2, 3).parse().unwrap();
            assert_eq!(first, next);
            next += count;
            let mut data = String::new();
            for l in &p[first - 1..first - 1 + count] {
                assert_eq!(l[64..72].trim(), (2 * e + 1).to_string());
                data.push_str(l[..64].trim_end());
            }
            let data = data.strip_suffix(';').expect("record delimiter");
            assert!(!data.contains(';'));
            let fields: Vec<String> = data.split(',').map(str::to_string).collect();
            assert_eq!(fields[0], field(d1, 0));
            out.push(Parsed {
                kind: field(d1, 0).parse().unwrap(),
                status: field(d1, 8),
                form: field(d2, 4).parse().unwrap(),
                fields,
            });
        }
        assert_eq!(next - 1, p.len());
        out
    }

    fn num(s: &str) -> Real {
        s.parse().unwrap()
    }

    /// `q` turned by `angle` right-handedly about the unit `axis` through `origin`.
    fn rotate(q: &[Real; 3], origin: &[Real; 3], axis: &[Real; 3], angle: Real) -> [Real; 3] {
        let p: [Real; 3] = std::array::from_fn(|k| q[k] - origin[k]);
        let along = dot(&p, axis);
        let c = cross(axis, &p);
        let (sin, cos) = angle.sin_cos();
        std::array::from_fn(|k| {
            origin[k] + along * axis[k] + cos * (p[k] - along * axis[k]) + sin * c[k]
        })
    }

    #[test]
    fn iges_surface_of_revolution_turns_its_generatrix_into_the_surface() {
        for (profile, start, end) in [
            (open_profile(2), 0.0, TAU),
            (closed_profile(3), 0.3, 0.3 + TAU),
            (open_profile(1), 1.0, 5.0),
            (closed_profile(2), -2.0, 2.0),
            (open_profile(2), 0.0, 3.0 * TAU),
        ] {
            let s = swept(profile, 0.0, start, end);
            let entities = parse_iges(&iges(&s));
            let kinds: Vec<(u32, &str, u32)> = entities
                .iter()
                .map(|e| (e.kind, e.status.as_str(), e.form))
                .collect();
            assert_eq!(
                kinds,
                [
                    (110, "00010000", 0),
                    (126, "00010000", 0),
                    (120, "00000000", 0)
                ]
            );
            let [line, curve, revolution] = [0, 1, 2].map(|i| &entities[i].fields);
            assert_eq!(&revolution[1..4], ["1", "3", "0.0"]);
            let sweep = num(&revolution[4]);
            assert_eq!(sweep, (end - start).min(TAU));
            // The line runs along the axis direction.
            let a: [Real; 3] = std::array::from_fn(|k| num(&line[1 + k]));
            let b: [Real; 3] = std::array::from_fn(|k| num(&line[4 + k]));
            let axis = unit(std::array::from_fn(|k| b[k] - a[k]));
            assert!(distance(&axis, &s.axis_direction) < 1e-15);
            // The generatrix as a simple reader takes it from entity 126.
            let k: usize = curve[1].parse().unwrap();
            let p: usize = curve[2].parse().unwrap();
            assert_eq!(
                &curve[3..7],
                ["1", if s.profile.is_closed() { "1" } else { "0" }, "1", "0"]
            );
            let knots: Vec<Real> = curve[7..8 + k + p + 1].iter().map(|x| num(x)).collect();
            let at = 8 + k + p + 1 + k + 1;
            let cps: Vec<[Real; 3]> = (0..=k)
                .map(|j| std::array::from_fn(|c| num(&curve[at + 3 * j + c])))
                .collect();
            let normal: [Real; 3] = std::array::from_fn(|c| num(&curve[at + 3 * k + 5 + c]));
            assert!(dot(&normal, &s.axis_direction).abs() < 1e-15);
            let generatrix = BSpline::new(p, knots, cps, false).unwrap();
            let (v0, v1) = generatrix.domain();
            assert_eq!((v0, v1), s.profile.domain());
            for i in 0..=40 {
                let phi = sweep * i as Real / 40.0;
                for j in 0..=10 {
                    let v = v0 + (v1 - v0) * j as Real / 10.0;
                    let x = rotate(&generatrix.evaluate(v), &a, &axis, phi);
                    let y = s.point(start + phi, v);
                    assert!(distance(&x, &y) < 1e-13, "{x:?} {y:?}");
                }
            }
        }
    }

    #[test]
    fn iges_b_spline_surface_fields() {
        for profile in [open_profile(2), closed_profile(3)] {
            let s = swept(profile, 0.35, -1.0, 3.0 * TAU - 1.0);
            let entities = parse_iges(&iges(&s));
            assert_eq!(entities.len(), 1);
            let e = &entities[0];
            assert_eq!((e.kind, e.status.as_str(), e.form), (128, "00000000", 0));
            let rho = largest_radius(&clamped_form(&s.profile));
            let b = helical_bspline_surface(&s, SWEPT_SURFACE_TOLERANCE * rho);
            let f = &e.fields;
            let int = |i: usize| f[i].parse::<usize>().unwrap();
            let (k1, k2, m1, m2) = (int(1), int(2), int(3), int(4));
            assert_eq!(
                (k1 + 1, k2 + 1),
                (b.control_points.len(), b.control_points[0].len())
            );
            assert_eq!((m1, m2), (3, s.profile.degree()));
            let closed = if s.profile.is_closed() { 1 } else { 0 };
            assert_eq!(
                [int(5), int(6), int(7), int(8), int(9)],
                [0, closed, 1, 0, 0]
            );
            let (n1, n2) = (k1 + m1 + 2, k2 + m2 + 2);
            let mut at = 10;
            let knots_u: Vec<Real> = f[at..at + n1].iter().map(|x| num(x)).collect();
            at += n1;
            let knots_v: Vec<Real> = f[at..at + n2].iter().map(|x| num(x)).collect();
            at += n2;
            assert_eq!((knots_u, knots_v), (b.knots_u.clone(), b.knots_v.clone()));
            let count = (k1 + 1) * (k2 + 1);
            assert!(f[at..at + count].iter().all(|w| w == "1.0"));
            at += count;
            // The first index varies fastest.
            for j in 0..=k2 {
                for i in 0..=k1 {
                    let q: [Real; 3] = std::array::from_fn(|c| num(&f[at + c]));
                    assert_eq!(q, b.control_points[i][j]);
                    at += 3;
                }
            }
            let (v0, v1) = s.profile.domain();
            let ranges: Vec<Real> = f[at..].iter().map(|x| num(x)).collect();
            assert_eq!(ranges, [s.start_angle, s.end_angle, v0, v1]);
        }
    }

    /// The DATA section as `id → entity text`, every `#` reference checked to resolve.
    fn instances(text: &str) -> HashMap<usize, String> {
        assert!(text.starts_with("ISO-10303-21;\nHEADER;\n"));
        assert!(text.ends_with("ENDSEC;\nEND-ISO-10303-21;\n"));
        let data = text
            .split("DATA;\n")
            .nth(1)
            .unwrap()
            .split("ENDSEC;")
            .next()
            .unwrap();
        let all: HashMap<usize, String> = data
            .lines()
            .map(|l| {
                let (id, rest) = l.strip_prefix('#').unwrap().split_once('=').unwrap();
                (
                    id.parse().unwrap(),
                    rest.strip_suffix(';').unwrap().to_string(),
                )
            })
            .collect();
        for body in all.values() {
            assert_eq!(
                body.matches('(').count(),
                body.matches(')').count(),
                "{body}"
            );
            for id in references(body) {
                assert!(all.contains_key(&id), "#{id} in {body}");
            }
        }
        all
    }

    fn references(body: &str) -> Vec<usize> {
        body.split('#')
            .skip(1)
            .map(|r| {
                r.chars()
                    .take_while(char::is_ascii_digit)
                    .collect::<String>()
                    .parse()
                    .unwrap()
            })
            .collect()
    }

    fn numbers(s: &str) -> Vec<Real> {
        s.split(['(', ')', ','])
            .filter_map(|x| x.parse().ok())
            .collect()
    }

    /// Knots from `(multiplicities),(values)`.
    fn expand(multiplicities: &str, values: &str) -> Vec<Real> {
        let mut out = Vec::new();
        for (m, v) in numbers(multiplicities).iter().zip(numbers(values)) {
            out.extend(std::iter::repeat_n(v, *m as usize));
        }
        out
    }

    #[test]
    fn step_surface_of_revolution() {
        for (profile, start, end) in [
            (closed_profile(2), 0.3, 0.3 + TAU),
            (open_profile(3), 1.0, 5.0),
        ] {
            let s = swept(profile, 0.0, start, end);
            let all = instances(&step(&s));
            let find = |prefix: &str| -> Vec<(usize, &String)> {
                let mut v: Vec<(usize, &String)> = all
                    .iter()
                    .filter(|(_, b)| b.starts_with(prefix))
                    .map(|(&i, b)| (i, b))
                    .collect();
                v.sort();
                v
            };
            let [(trimmed, body)] = find("RECTANGULAR_TRIMMED_SURFACE(")[..] else {
                panic!("one trimmed surface")
            };
            assert_eq!(all[&16], format!("GEOMETRIC_SET('',(#{trimmed}))"));
            let (v0, v1) = s.profile.domain();
            let sweep = (end - start).min(TAU);
            assert_eq!(numbers(body)[..], [0.0, sweep, v0, v1]);
            assert!(body.ends_with(",.T.,.T.)"));
            let basis = references(body)[0];
            let refs = references(&all[&basis]);
            assert!(all[&basis].starts_with("SURFACE_OF_REVOLUTION("));
            let (curve, axis) = (refs[0], refs[1]);
            let placement = references(&all[&axis]);
            assert!(all[&axis].starts_with("AXIS1_PLACEMENT("));
            assert_eq!(numbers(&all[&placement[0]]), s.axis_point);
            assert_eq!(numbers(&all[&placement[1]]), s.axis_direction);
            let c = &all[&curve];
            assert!(c.starts_with("B_SPLINE_CURVE_WITH_KNOTS('profile',"));
            let closed = if s.profile.is_closed() { ".T." } else { ".F." };
            assert!(c.contains(&format!(".UNSPECIFIED.,{closed},.U.,")), "{c}");
            let clamped = clamped_form(&s.profile);
            let points = references(c);
            assert_eq!(points.len(), clamped.control_points().len());
            for (id, q) in points.iter().zip(clamped.control_points()) {
                let want = s.in_half_plane(start, q);
                assert_eq!(numbers(&all[id]), want);
            }
            let tail = c.split(".U.,").nth(1).unwrap();
            let (m, v) = tail.split_once("),(").unwrap();
            assert_eq!(expand(m, v), clamped.knots());
        }
    }

    #[test]
    fn step_b_spline_surface() {
        let s = swept(closed_profile(2), 0.4, -1.0, 3.0 * TAU - 1.0);
        let all = instances(&step(&s));
        assert_eq!(all[&16], "GEOMETRIC_SET('',(#17))");
        let body = &all[&17];
        let rho = largest_radius(&clamped_form(&s.profile));
        let b = helical_bspline_surface(&s, SWEPT_SURFACE_TOLERANCE * rho);
        assert!(body.starts_with(&format!(
            "B_SPLINE_SURFACE_WITH_KNOTS('surface',3,{},((#",
            b.degree_v
        )));
        assert!(
            body.contains(")),.UNSPECIFIED.,.F.,.T.,.U.,("),
            "{}",
            &body[..200]
        );
        // Rows of constant u, in order.
        let rows: Vec<Vec<usize>> = body
            .split("((")
            .nth(1)
            .unwrap()
            .split("))")
            .next()
            .unwrap()
            .split("),(")
            .map(references)
            .collect();
        assert_eq!(rows.len(), b.control_points.len());
        for (row, want) in rows.iter().zip(&b.control_points) {
            assert_eq!(row.len(), want.len());
            for (id, q) in row.iter().zip(want) {
                assert_eq!(numbers(&all[id]), q);
            }
        }
        let tail = body.split(".U.,").nth(1).unwrap();
        let groups: Vec<&str> = tail.split("),(").collect();
        assert_eq!(groups.len(), 4);
        assert_eq!(expand(groups[0], groups[2]), b.knots_u);
        assert_eq!(expand(groups[1], groups[3]), b.knots_v);
        assert!(body.ends_with("),.UNSPECIFIED.)"));
    }

    #[test]
    fn the_same_surface_gives_the_same_bytes() {
        for pitch in [0.0, 0.3] {
            let s = swept(closed_profile(2), pitch, 0.5, 4.5);
            let t = s.clone();
            assert_eq!(iges(&s), iges(&t));
            assert_eq!(step(&s), step(&t));
        }
    }

    #[test]
    fn invalid_sweeps_are_refused() {
        let good = swept(open_profile(2), 0.0, 0.0, 1.0);
        let mut cases = Vec::new();
        let mut s = good.clone();
        s.axis_direction = [0.0, 0.0, 2.0];
        cases.push(s);
        let mut s = good.clone();
        s.reference = s.axis_direction;
        cases.push(s);
        let mut s = good.clone();
        s.end_angle = s.start_angle;
        cases.push(s);
        let mut s = good.clone();
        s.pitch = Real::NAN;
        cases.push(s);
        let mut s = good.clone();
        s.axis_point[1] = Real::INFINITY;
        cases.push(s);
        for s in &cases {
            for write in [write_swept_iges, write_swept_step] {
                let mut out = Vec::new();
                let e = write(&mut out, s, &CadHeader::default()).unwrap_err();
                assert_eq!(e.kind(), io::ErrorKind::InvalidInput);
                assert!(e.to_string().starts_with("swept surface: "), "{e}");
                assert!(out.is_empty());
            }
        }
    }
}
