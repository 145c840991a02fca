//! Rotation-minimising frames along a sampled spine (for the rebuilt pipe, paper Fig. 17(f)).
//!
//! The Frenet frame flips at inflections and is undefined where the curve is straight, so a
//! tube built on it twists; a rotation-minimising frame has neither problem. We compute it by
//! the double reflection method of Wang, Jüttler, Zheng and Liu, *Computation of rotation
//! minimizing frames*, ACM TOG 27(1), 2008, which is fourth-order accurate.

use crate::point::{add_scaled, dot, norm, normalize, scale, sub, Point, Real};

/// The cross product `a × b`.
pub(crate) fn cross(a: &Point<3>, b: &Point<3>) -> Point<3> {
    [
        a[1] * b[2] - a[2] * b[1],
        a[2] * b[0] - a[0] * b[2],
        a[0] * b[1] - a[1] * b[0],
    ]
}

/// One frame: unit tangent `t` and the unit normals `r`, `s = t × r`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Frame {
    /// Unit tangent.
    pub t: Point<3>,
    /// First normal (rotation-minimising).
    pub r: Point<3>,
    /// Second normal, `t × r`.
    pub s: Point<3>,
}

/// Frames along a spine and the twist removed to close them.
#[derive(Debug, Clone, PartialEq)]
pub struct Frames {
    /// One frame per sample.
    pub frames: Vec<Frame>,
    /// For a closed spine: the angle (radians, in `(−π, π]`) by which the propagated frame
    /// came back rotated about the tangent at the start (the holonomy of the loop); it is
    /// spread evenly over the loop so the tube has no seam. 0 for an open spine.
    pub closure_angle: Real,
}

/// A unit vector perpendicular to the unit vector `t`.
fn any_perpendicular(t: &Point<3>) -> Point<3> {
    let axis = if t[0].abs() <= t[1].abs() && t[0].abs() <= t[2].abs() {
        [1.0, 0.0, 0.0]
    } else if t[1].abs() <= t[2].abs() {
        [0.0, 1.0, 0.0]
    } else {
        [0.0, 0.0, 1.0]
    };
    normalize(&cross(t, &axis)).unwrap_or([0.0, 0.0, 1.0])
}

/// Reflects `v` in the plane through the origin perpendicular to `n` (`c = |n|²`).
fn reflect(v: &Point<3>, n: &Point<3>, c: Real) -> Point<3> {
    add_scaled(v, n, -2.0 * dot(n, v) / c)
}

/// Rotation-minimising frames at `points` with unit `tangents` (same length).
///
/// # Algorithm
/// Double reflection (Wang et al. 2008, Algorithm 1): from frame `i`, reflect `rᵢ` and `tᵢ`
/// in the bisecting plane of `xᵢ xᵢ₊₁`, then in the plane that maps the reflected tangent to
/// `tᵢ₊₁`. The first normal `r₀` is any vector perpendicular to `t₀` (chosen from the axis
/// least aligned with it, so the result is deterministic). For a `closed` spine the frame is
/// propagated once more, back to the first sample, and the angle `φ` between the returned
/// `r` and `r₀` is removed by rotating frame `i` by `−φ·i/m` about its tangent (`m` samples):
/// the twist per unit is constant, so the tube closes without a seam and stays as close to
/// rotation-minimising as a closed frame can be. Repeated samples keep the previous frame.
/// O(m).
pub fn rotation_minimising_frames(
    points: &[Point<3>],
    tangents: &[Point<3>],
    closed: bool,
) -> Frames {
    let m = points.len().min(tangents.len());
    if m == 0 {
        return Frames {
            frames: Vec::new(),
            closure_angle: 0.0,
        };
    }
    let t0 = tangents[0];
    let r0 = any_perpendicular(&t0);
    let mut frames = Vec::with_capacity(m);
    frames.push(Frame {
        t: t0,
        r: r0,
        s: cross(&t0, &r0),
    });
    let step = |f: &Frame, x0: &Point<3>, x1: &Point<3>, t1: &Point<3>| -> Frame {
        let v1 = sub(x1, x0);
        let c1 = dot(&v1, &v1);
        let (rl, tl) = if c1 > 0.0 {
            (reflect(&f.r, &v1, c1), reflect(&f.t, &v1, c1))
        } else {
            (f.r, f.t)
        };
        let v2 = sub(t1, &tl);
        let c2 = dot(&v2, &v2);
        let r = if c2 > 1e-300 {
            reflect(&rl, &v2, c2)
        } else {
            rl
        };
        // Re-orthonormalise against rounding drift over long spines.
        let r =
            normalize(&add_scaled(&r, t1, -dot(&r, t1))).unwrap_or_else(|| any_perpendicular(t1));
        Frame {
            t: *t1,
            r,
            s: cross(t1, &r),
        }
    };
    for i in 1..m {
        let f = step(&frames[i - 1], &points[i - 1], &points[i], &tangents[i]);
        frames.push(f);
    }
    let mut closure_angle = 0.0;
    if closed && m >= 3 {
        let back = step(&frames[m - 1], &points[m - 1], &points[0], &t0);
        // Angle from r₀ to the returned r about t₀.
        closure_angle = dot(&cross(&r0, &back.r), &t0).atan2(dot(&r0, &back.r));
        for (i, f) in frames.iter_mut().enumerate() {
            let a = -closure_angle * i as Real / m as Real;
            let (sin, cos) = a.sin_cos();
            let r = add_scaled(&scale(&f.r, cos), &f.s, sin);
            let s = add_scaled(&scale(&f.s, cos), &f.r, -sin);
            f.r = r;
            f.s = s;
        }
    }
    debug_assert!(frames.iter().all(|f| (norm(&f.r) - 1.0).abs() < 1e-9));
    Frames {
        frames,
        closure_angle,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn circle(m: usize) -> (Vec<Point<3>>, Vec<Point<3>>) {
        (0..m)
            .map(|i| {
                let a = i as Real / m as Real * std::f64::consts::TAU;
                ([a.cos(), a.sin(), 0.0], [-a.sin(), a.cos(), 0.0])
            })
            .unzip()
    }

    #[test]
    fn frames_on_a_straight_line_do_not_turn() {
        let pts: Vec<Point<3>> = (0..10).map(|i| [0.0, 0.0, i as Real]).collect();
        let tan = vec![[0.0, 0.0, 1.0]; 10];
        let f = rotation_minimising_frames(&pts, &tan, false);
        for fr in &f.frames {
            assert!((dot(&fr.r, &f.frames[0].r) - 1.0).abs() < 1e-12);
        }
    }

    #[test]
    fn frames_on_a_planar_circle_close_without_twist() {
        // A planar loop has zero holonomy: the binormal stays the plane normal.
        let (pts, tan) = circle(200);
        let f = rotation_minimising_frames(&pts, &tan, true);
        assert!(f.closure_angle.abs() < 1e-6, "{}", f.closure_angle);
        for fr in &f.frames {
            assert!(dot(&fr.r, &fr.t).abs() < 1e-12);
            assert!((norm(&fr.s) - 1.0).abs() < 1e-12);
        }
    }

    #[test]
    fn closed_frames_join_at_the_seam_on_a_twisted_loop() {
        // A loop with torsion (a (2,3) torus knot): the holonomy is not 0, yet the corrected
        // frame at the last sample propagates back onto the first.
        let m = 2000;
        let c = |a: Real| {
            let r = 2.0 + (3.0 * a).cos();
            [r * (2.0 * a).cos(), r * (2.0 * a).sin(), (3.0 * a).sin()]
        };
        let pts: Vec<Point<3>> = (0..m)
            .map(|i| c(i as Real / m as Real * std::f64::consts::TAU))
            .collect();
        let tan: Vec<Point<3>> = (0..m)
            .map(|i| normalize(&sub(&pts[(i + 1) % m], &pts[(i + m - 1) % m])).unwrap())
            .collect();
        let f = rotation_minimising_frames(&pts, &tan, true);
        assert!(f.closure_angle.abs() > 1e-3);
        let last = f.frames[m - 1];
        let first = f.frames[0];
        // Neighbouring frames differ by a small rotation only, also across the seam.
        assert!(dot(&last.r, &first.r) > 0.99, "{}", dot(&last.r, &first.r));
    }
}
