//! Screw motions (rotation about an axis with a translation along it) and the map of a point
//! into the meridian half-plane.

use crate::pipe::frames::cross;
use crate::point::{add_scaled, dot, norm, normalize, scale, sub, Point, Real};
use serde::Serialize;
use std::f64::consts::{PI, TAU};

/// A uniform screw motion: rotation about the line through `point` along `direction`, with a
/// translation of `pitch` along `direction` per radian of right-handed rotation (pitch 0: a
/// rotation). Its velocity field is `v(x) = direction × (x − point) + pitch · direction`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Motion {
    /// A point of the axis.
    pub point: Point<3>,
    /// Unit direction of the axis.
    pub direction: Point<3>,
    /// Translation along `direction` per radian.
    pub pitch: Real,
}

/// Wraps an angle into `(−π, π]`.
pub fn wrap_angle(a: Real) -> Real {
    let w = a.rem_euclid(TAU);
    if w > PI {
        w - TAU
    } else {
        w
    }
}

/// A unit vector perpendicular to `a` (unit), the same for the same `a`.
pub fn perpendicular(a: &Point<3>) -> Point<3> {
    let k = (0..3)
        .min_by(|&i, &j| a[i].abs().total_cmp(&a[j].abs()))
        .unwrap_or(0);
    let mut e = [0.0; 3];
    e[k] = 1.0;
    normalize(&add_scaled(&e, a, -dot(&e, a))).unwrap_or([1.0, 0.0, 0.0])
}

impl Motion {
    /// The velocity `v(x)` of the motion at `x`.
    pub fn velocity(&self, x: &Point<3>) -> Point<3> {
        add_scaled(
            &cross(&self.direction, &sub(x, &self.point)),
            &self.direction,
            self.pitch,
        )
    }

    /// The point of the axis nearest to `x`.
    pub fn foot(&self, x: &Point<3>) -> Point<3> {
        let d = sub(x, &self.point);
        add_scaled(&self.point, &self.direction, dot(&d, &self.direction))
    }

    /// The same motion with its axis point moved to the foot of `x` on the axis.
    pub fn with_point_near(mut self, x: &Point<3>) -> Self {
        self.point = self.foot(x);
        self
    }
}

/// The half-plane frame of a motion: the axis, the reference direction `e₁` (angle 0) and
/// `e₂ = direction × e₁` (angle π/2).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct HalfPlane {
    /// The motion.
    pub motion: Motion,
    /// The reference direction (unit, perpendicular to the axis).
    pub e1: Point<3>,
    /// `direction × e₁`.
    pub e2: Point<3>,
}

/// A point in the half-plane coordinates of [`HalfPlane::map`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Mapped {
    /// Distance from the axis.
    pub rho: Real,
    /// Position along the axis minus `pitch · θ` (the screw motion undone).
    pub z: Real,
    /// Angle about the axis from `e₁`, in `(−π, π]`.
    pub theta: Real,
}

impl HalfPlane {
    /// The frame of `motion` whose reference is `reference` made perpendicular to the axis
    /// (any perpendicular when it is parallel to it).
    pub fn new(motion: Motion, reference: &Point<3>) -> Self {
        let a = motion.direction;
        let e1 = normalize(&add_scaled(reference, &a, -dot(reference, &a)))
            .filter(|_| norm(reference) > 0.0)
            .unwrap_or_else(|| perpendicular(&a));
        let e2 = cross(&a, &e1);
        HalfPlane { motion, e1, e2 }
    }

    /// `(ρ, z − p θ, θ)` of `x`.
    pub fn map(&self, x: &Point<3>) -> Mapped {
        let d = sub(x, &self.motion.point);
        let z = dot(&d, &self.motion.direction);
        let r = add_scaled(&d, &self.motion.direction, -z);
        let (c, s) = (dot(&r, &self.e1), dot(&r, &self.e2));
        let theta = s.atan2(c);
        Mapped {
            rho: c.hypot(s),
            z: z - self.motion.pitch * theta,
            theta,
        }
    }

    /// The point at angle `theta` of the profile point `(ρ, z)`:
    /// `point + ρ (cos θ e₁ + sin θ e₂) + (z + p θ) direction`.
    pub fn point_at(&self, rho: Real, z: Real, theta: Real) -> Point<3> {
        let (s, c) = theta.sin_cos();
        let radial = add_scaled(&scale(&self.e1, c), &self.e2, s);
        add_scaled(
            &add_scaled(&self.motion.point, &radial, rho),
            &self.motion.direction,
            z + self.motion.pitch * theta,
        )
    }

    /// The unit surface normal at angle `theta` of a profile point whose unit normal in the
    /// half-plane is `(n_ρ, n_z)`: perpendicular to the profile's tangent swept there and to
    /// the motion's velocity.
    pub fn normal_at(&self, rho: Real, n: [Real; 2], theta: Real) -> Point<3> {
        let (s, c) = theta.sin_cos();
        let radial = add_scaled(&scale(&self.e1, c), &self.e2, s);
        let around = add_scaled(&scale(&self.e1, -s), &self.e2, c);
        let a = self.motion.direction;
        // Tangent of the profile (−n_z, n_ρ) in 3D, and the velocity ρ e_θ + p a.
        let t = add_scaled(&scale(&radial, -n[1]), &a, n[0]);
        let v = add_scaled(&scale(&around, rho), &a, self.motion.pitch);
        normalize(&cross(&t, &v)).unwrap_or(radial)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn map_and_point_at_are_inverse() {
        let m = Motion {
            point: [1.0, -2.0, 0.5],
            direction: normalize(&[0.3, 0.4, 0.8]).unwrap(),
            pitch: 0.07,
        };
        let h = HalfPlane::new(m, &[1.0, 0.0, 0.0]);
        for &(rho, z, theta) in &[(0.5, 0.1, 0.3), (2.0, -1.0, -2.9), (0.01, 3.0, 3.1)] {
            let x = h.point_at(rho, z, theta);
            let u = h.map(&x);
            assert!((u.rho - rho).abs() < 1e-12);
            assert!((u.z - z).abs() < 1e-12);
            assert!((u.theta - theta).abs() < 1e-12);
        }
    }

    #[test]
    fn the_surface_normal_is_perpendicular_to_the_velocity() {
        let m = Motion {
            point: [0.0; 3],
            direction: [0.0, 0.0, 1.0],
            pitch: 0.2,
        };
        let h = HalfPlane::new(m, &[1.0, 0.0, 0.0]);
        let x = h.point_at(0.7, 0.0, 1.1);
        let n = h.normal_at(0.7, [0.6, 0.8], 1.1);
        assert!(dot(&n, &m.velocity(&x)).abs() < 1e-12);
        assert!((norm(&n) - 1.0).abs() < 1e-12);
        assert!((wrap_angle(3.0 * PI).abs() - PI).abs() < 1e-12);
    }
}
