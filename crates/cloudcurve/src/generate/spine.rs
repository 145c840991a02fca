//! A centre curve tabulated by arc length, its thickness profile, the non-overlap checks and
//! rotation-minimising frames.

use std::f64::consts::TAU;

use crate::error::{Error, Result};
use crate::point::{add_scaled, dist, dot, normalize, scale, sub, Point, Real};

/// Position and first two derivatives of a curve at one parameter value.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Jet<const D: usize> {
    pub p: Point<D>,
    pub d1: Point<D>,
    pub d2: Point<D>,
}

impl<const D: usize> Jet<D> {
    /// Speed |C'|.
    pub fn speed(&self) -> Real {
        dot(&self.d1, &self.d1).sqrt()
    }

    /// Curvature vector k = (C'' − (C''·T) T) / |C'|²: |k| = κ, k points to the centre of
    /// curvature. The zero vector where the speed vanishes.
    pub fn curvature_vector(&self) -> Point<D> {
        let s2 = dot(&self.d1, &self.d1);
        if s2 <= 0.0 {
            return [0.0; D];
        }
        let along = dot(&self.d2, &self.d1) / s2;
        scale(&add_scaled(&self.d2, &self.d1, -along), 1.0 / s2)
    }
}

/// Number of parameter intervals of the arc-length table.
pub(crate) const TABLE_INTERVALS: usize = 1 << 15;
/// Number of arc-length intervals of the published centre polyline.
pub(crate) const CENTRE_INTERVALS: usize = 4096;
/// Number of arc-length intervals of the coarse polyline the clearance check runs on.
const CLEARANCE_INTERVALS: usize = 1500;
/// Largest allowed r·κ: the inner offset stays at least half the radius of curvature away from
/// the centre of curvature, so the band does not fold locally.
pub(crate) const MAX_R_KAPPA: Real = 0.5;
/// Far-apart parts of the curve must be this many times the sum of their half-thicknesses apart.
pub(crate) const CLEARANCE_FACTOR: Real = 3.0;
/// Two centre points are "far apart along the curve" when the arc between them is more than
/// this many times their distance. On a circle with r·κ = 0.5 no pair closer than 3(r + r)
/// reaches π/2, so the ratio 2 never flags neighbouring points of one arm.
const FAR_ARC_RATIO: Real = 2.0;

/// A curve `jet(θ)·scale`, θ ∈ [a, b], with its normalised cumulative arc length tabulated at
/// `TABLE_INTERVALS + 1` equally spaced parameter values (trapezoid rule on |C'|).
pub(crate) struct Spine<const D: usize> {
    jet: fn(Real) -> Jet<D>,
    scale: Real,
    a: Real,
    b: Real,
    closed: bool,
    sigma: Vec<Real>,
    length: Real,
}

impl<const D: usize> Spine<D> {
    pub fn new(jet: fn(Real) -> Jet<D>, range: (Real, Real), closed: bool, scale: Real) -> Self {
        let (a, b) = range;
        let h = (b - a) / TABLE_INTERVALS as Real;
        let mut sigma = Vec::with_capacity(TABLE_INTERVALS + 1);
        sigma.push(0.0);
        let mut previous = jet(a).speed() * scale;
        let mut acc = 0.0;
        for i in 1..=TABLE_INTERVALS {
            let speed = jet(a + i as Real * h).speed() * scale;
            acc += 0.5 * (previous + speed) * h;
            previous = speed;
            sigma.push(acc);
        }
        let length = acc;
        for s in &mut sigma {
            *s /= length;
        }
        sigma[TABLE_INTERVALS] = 1.0;
        Spine {
            jet,
            scale,
            a,
            b,
            closed,
            sigma,
            length,
        }
    }

    pub fn closed(&self) -> bool {
        self.closed
    }

    pub fn length(&self) -> Real {
        self.length
    }

    pub fn range(&self) -> (Real, Real) {
        (self.a, self.b)
    }

    /// Parameter of table node `i`.
    pub fn node(&self, i: usize) -> Real {
        if i >= TABLE_INTERVALS {
            self.b
        } else {
            self.a + i as Real * (self.b - self.a) / TABLE_INTERVALS as Real
        }
    }

    /// The scaled jet at θ.
    pub fn jet(&self, theta: Real) -> Jet<D> {
        let j = (self.jet)(theta);
        Jet {
            p: scale(&j.p, self.scale),
            d1: scale(&j.d1, self.scale),
            d2: scale(&j.d2, self.scale),
        }
    }

    /// Arc-length fraction σ(θ) ∈ [0, 1], linear between table nodes.
    pub fn sigma_at(&self, theta: Real) -> Real {
        let x = (theta - self.a) / (self.b - self.a) * TABLE_INTERVALS as Real;
        let x = x.clamp(0.0, TABLE_INTERVALS as Real);
        let i = (x.floor() as usize).min(TABLE_INTERVALS - 1);
        let f = x - i as Real;
        self.sigma[i] + f * (self.sigma[i + 1] - self.sigma[i])
    }

    /// Inverse of [`Self::sigma_at`].
    pub fn theta_at_sigma(&self, s: Real) -> Real {
        let s = s.clamp(0.0, 1.0);
        let k = self.sigma.partition_point(|&x| x <= s);
        let i = k.clamp(1, TABLE_INTERVALS) - 1;
        let (s0, s1) = (self.sigma[i], self.sigma[i + 1]);
        let f = if s1 > s0 { (s - s0) / (s1 - s0) } else { 0.0 };
        self.node(i) + f.clamp(0.0, 1.0) * (self.node(i + 1) - self.node(i))
    }

    /// Curve points at `intervals` equal steps of arc length (`intervals + 1` of them when open;
    /// `intervals` when closed, the first not repeated), with their arc-length fractions.
    pub fn even_points(&self, intervals: usize) -> (Vec<Point<D>>, Vec<Real>) {
        let count = if self.closed {
            intervals
        } else {
            intervals + 1
        };
        let sig: Vec<Real> = (0..count).map(|k| k as Real / intervals as Real).collect();
        let pts = sig
            .iter()
            .map(|&s| self.jet(self.theta_at_sigma(s)).p)
            .collect();
        (pts, sig)
    }

    /// The published centre polyline.
    pub fn centre(&self) -> Vec<Point<D>> {
        self.even_points(CENTRE_INTERVALS).0
    }
}

/// Half-thickness along the curve as a function of the arc-length fraction σ:
/// `r(σ) = r_min (1 + (ratio − 1)(1 − cos 2πσ)/2)`: periodic (closed curves), thin at the ends
/// and thickest at mid-length (open curves), max/min exactly `ratio`, mean
/// `r_min (1 + ratio)/2`.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Profile {
    r_min: Real,
    ratio: Real,
}

impl Profile {
    /// The profile whose arc-length mean is `mean`.
    pub fn with_mean(mean: Real, ratio: Real) -> Self {
        Profile {
            r_min: 2.0 * mean / (1.0 + ratio),
            ratio,
        }
    }

    pub fn at(&self, s: Real) -> Real {
        self.r_min * (1.0 + (self.ratio - 1.0) * 0.5 * (1.0 - (TAU * s).cos()))
    }

    pub fn mean(&self) -> Real {
        self.r_min * 0.5 * (1.0 + self.ratio)
    }

    pub fn max(&self) -> Real {
        self.r_min * self.ratio
    }
}

/// Refuses a thickness for which the band or tube could overlap itself: r·κ must stay below
/// [`MAX_R_KAPPA`] at every table node, and every pair of far-apart centre points (arc more
/// than [`FAR_ARC_RATIO`] × distance) must be more than [`CLEARANCE_FACTOR`] × (r_i + r_j) apart.
pub(crate) fn check_non_overlap<const D: usize>(
    spine: &Spine<D>,
    profile: &Profile,
    name: &'static str,
    value: Real,
) -> Result<()> {
    for i in 0..=TABLE_INTERVALS {
        let theta = spine.node(i);
        let s = spine.sigma[i];
        let j = spine.jet(theta);
        let rk = profile.at(s) * crate::point::norm(&j.curvature_vector());
        if rk >= MAX_R_KAPPA {
            return Err(Error::InvalidParameter {
                name,
                value: value.to_string(),
                reason: format!(
                    "the band would fold: half-thickness × curvature = {rk:.3} ≥ {MAX_R_KAPPA} \
                     at arc-length fraction {s:.3}"
                ),
            });
        }
    }
    let (pts, sig) = spine.even_points(CLEARANCE_INTERVALS);
    let r: Vec<Real> = sig.iter().map(|&s| profile.at(s)).collect();
    let length = spine.length();
    for i in 0..pts.len() {
        for j in (i + 1)..pts.len() {
            let d = dist(&pts[i], &pts[j]);
            let need = CLEARANCE_FACTOR * (r[i] + r[j]);
            if d > need {
                continue;
            }
            let mut arc = (sig[j] - sig[i]) * length;
            if spine.closed() {
                arc = arc.min(length - arc);
            }
            if arc > FAR_ARC_RATIO * d {
                return Err(Error::InvalidParameter {
                    name,
                    value: value.to_string(),
                    reason: format!(
                        "the band would come too close to itself: parts at arc-length \
                         fractions {:.3} and {:.3} are {d:.3} apart, less than \
                         {CLEARANCE_FACTOR} × the sum of their half-thicknesses ({need:.3})",
                        sig[i], sig[j]
                    ),
                });
            }
        }
    }
    Ok(())
}

/// Largest `weight(θ)` over the table nodes, with a 5 % margin: the rejection bound for
/// sampling θ with density ∝ weight. The weights are smooth and the table has 2¹⁵ intervals,
/// so the margin covers the maximum between nodes.
pub(crate) fn rejection_bound<const D: usize>(
    spine: &Spine<D>,
    weight: impl Fn(Real) -> Real,
) -> Real {
    let mut m: Real = 0.0;
    for i in 0..=TABLE_INTERVALS {
        m = m.max(weight(spine.node(i)));
    }
    1.05 * m
}

/// A rotation-minimising frame along a 3D spine by double reflection (Wang, Jüttler, Zheng &
/// Liu, *Computation of rotation minimizing frames*, ACM TOG 27 (2008)), tabulated at the table
/// nodes: `normals[i]` is the reference normal, `T × normal` the binormal.
pub(crate) struct Frames {
    normals: Vec<Point<3>>,
}

pub(crate) fn cross(a: &Point<3>, b: &Point<3>) -> Point<3> {
    [
        a[1] * b[2] - a[2] * b[1],
        a[2] * b[0] - a[0] * b[2],
        a[0] * b[1] - a[1] * b[0],
    ]
}

/// A unit vector orthogonal to the unit vector `t` (Gram–Schmidt on the axis least aligned
/// with `t`).
fn any_orthogonal(t: &Point<3>) -> Point<3> {
    let mut axis = 0;
    for k in 1..3 {
        if t[k].abs() < t[axis].abs() {
            axis = k;
        }
    }
    let mut e = [0.0; 3];
    e[axis] = 1.0;
    normalize(&add_scaled(&e, t, -dot(&e, t))).unwrap_or([1.0, 0.0, 0.0])
}

impl Frames {
    pub fn new(spine: &Spine<3>) -> Self {
        let tangent = |i: usize| {
            let j = spine.jet(spine.node(i));
            (j.p, normalize(&j.d1).unwrap_or([1.0, 0.0, 0.0]))
        };
        let (mut x0, mut t0) = tangent(0);
        let mut r0 = any_orthogonal(&t0);
        let mut normals = Vec::with_capacity(TABLE_INTERVALS + 1);
        normals.push(r0);
        for i in 1..=TABLE_INTERVALS {
            let (x1, t1) = tangent(i);
            let v1 = sub(&x1, &x0);
            let c1 = dot(&v1, &v1);
            let mut r1 = r0;
            if c1 > 0.0 {
                let rl = add_scaled(&r0, &v1, -2.0 / c1 * dot(&v1, &r0));
                let tl = add_scaled(&t0, &v1, -2.0 / c1 * dot(&v1, &t0));
                let v2 = sub(&t1, &tl);
                let c2 = dot(&v2, &v2);
                r1 = if c2 > 0.0 {
                    add_scaled(&rl, &v2, -2.0 / c2 * dot(&v2, &rl))
                } else {
                    rl
                };
            }
            // Re-orthonormalise against rounding drift over 2^15 steps.
            r1 = normalize(&add_scaled(&r1, &t1, -dot(&r1, &t1))).unwrap_or(any_orthogonal(&t1));
            normals.push(r1);
            (x0, t0, r0) = (x1, t1, r1);
        }
        Frames { normals }
    }

    /// Unit tangent, normal and binormal at θ: the nearest node's normal made orthogonal to the
    /// exact tangent at θ.
    pub fn at(&self, spine: &Spine<3>, theta: Real, jet: &Jet<3>) -> [Point<3>; 3] {
        let (a, b) = spine.range();
        let x = ((theta - a) / (b - a) * TABLE_INTERVALS as Real).round();
        let i = (x.max(0.0) as usize).min(TABLE_INTERVALS);
        let t = normalize(&jet.d1).unwrap_or([1.0, 0.0, 0.0]);
        let r = self.normals[i];
        let n = normalize(&add_scaled(&r, &t, -dot(&r, &t))).unwrap_or(any_orthogonal(&t));
        let bn = cross(&t, &n);
        [t, n, bn]
    }
}
