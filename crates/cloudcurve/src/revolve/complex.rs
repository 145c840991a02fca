//! The linear line complex of the surface normals (Pottmann & Randrup 1998), and the tests
//! for the cases without a unique motion (a plane, a sphere) or without any (a free-form
//! surface).
//!
//! A surface is swept by the screw motion with velocity `v(x) = c̄ + c × x` exactly when every
//! surface normal is perpendicular to the velocity at its foot: `⟨n, c̄⟩ + ⟨c, x × n⟩ = 0`,
//! i.e. the normal lines `(n, x × n)` (Plücker coordinates) belong to the linear complex
//! `(c, c̄)`. With `|c| = 1` the axis is the line through `c × c̄` along `c` and the pitch is
//! `⟨c, c̄⟩`.

use super::motion::Motion;
use crate::linalg::{principal_axes, solve3, symmetric_eigen};
use crate::pipe::frames::cross;
use crate::point::{add_scaled, dot, norm, sub, Point, Real};

/// Rounds of iteratively reweighted least squares in [`linear_complex`].
pub const ROUNDS: usize = 5;

/// Velocities below this (in the unit frame: a share of the cloud's RMS size) count as this
/// in the weight `1/|v|²`, so that points on the axis do not take over.
pub const VELOCITY_FLOOR: Real = 0.1;

/// The fit of [`linear_complex`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ComplexFit {
    /// The motion (in the frame of the points given).
    pub motion: Motion,
    /// Median of `|⟨n, v⟩| / |v|` over the points: the typical angle (radians) between a
    /// normal and the plane perpendicular to the velocity at its point.
    pub median_angle: Real,
    /// Robust RMS of the same (1.4826 × median absolute value).
    pub robust_rms_angle: Real,
}

/// Tukey's biweight of `u` (0 beyond 1).
pub(crate) fn biweight(u: Real) -> Real {
    if u.abs() >= 1.0 {
        0.0
    } else {
        let t = 1.0 - u * u;
        t * t
    }
}

/// The median of `v` (NaN when empty); reorders `v`.
pub(crate) fn median(v: &mut [Real]) -> Real {
    if v.is_empty() {
        return Real::NAN;
    }
    let mid = v.len() / 2;
    let (_, m, _) = v.select_nth_unstable_by(mid, |a, b| a.total_cmp(b));
    *m
}

/// The screw motion whose linear complex best holds the normal lines of `points` (unit
/// normals of either sign), in the frame of `points` (which should be centred and of unit
/// size for the floor [`VELOCITY_FLOOR`] to mean what it says).
///
/// # Algorithm
/// Minimises `Σ wᵢ (⟨nᵢ, c̄⟩ + ⟨c, xᵢ × nᵢ⟩)²` subject to `|c| = 1` (Pottmann & Randrup
/// 1998): with `A = Σ w (x×n)(x×n)ᵀ`, `B = Σ w (x×n) nᵀ`, `C = Σ w n nᵀ`, the best `c̄` for a
/// given `c` is `−C⁺ Bᵀ c` (pseudo-inverse: a cylinder's `C` is singular along its axis, and the
/// least-norm `c̄` then has no pitch), and `c` is the eigenvector of the smallest eigenvalue of
/// `A − B C⁺ Bᵀ`. The weights are iterated [`ROUNDS`] times: `wᵢ = ψ(eᵢ/(4.685 σ)) /
/// max(|vᵢ|, floor)²`, where `eᵢ = ⟨nᵢ, vᵢ⟩/|vᵢ|` is the angle residual, ψ Tukey's biweight
/// and σ its robust scale. Dividing by `|v|²` makes each residual an angle, so that noise in
/// the normals weighs alike everywhere (without it, points far from the axis dominate and a
/// noisy normal's error grows with the distance: the bias towards low pitch); the biweight
/// drops stray points and bad normals. `O(n)` per round.
///
/// Returns `None` when there are fewer than 6 points or the system is degenerate.
pub fn linear_complex(points: &[Point<3>], normals: &[Point<3>]) -> Option<ComplexFit> {
    let n = points.len();
    if n < 6 || normals.len() != n {
        return None;
    }
    let mut weights = vec![1.0; n];
    let mut best: Option<ComplexFit> = None;
    let mut residuals = vec![0.0; n];
    for round in 0..ROUNDS {
        let mut a = [[0.0; 3]; 3];
        let mut b = [[0.0; 3]; 3];
        let mut c = [[0.0; 3]; 3];
        for i in 0..n {
            let w = weights[i];
            if w == 0.0 {
                continue;
            }
            let m = cross(&points[i], &normals[i]);
            let nn = normals[i];
            for r in 0..3 {
                for s in 0..3 {
                    a[r][s] += w * m[r] * m[s];
                    b[r][s] += w * m[r] * nn[s];
                    c[r][s] += w * nn[r] * nn[s];
                }
            }
        }
        // C⁺ by its eigen-decomposition, dropping directions below 1e-9 of the largest.
        let ec = symmetric_eigen(&c);
        let top = ec.values[0];
        if !(top > 0.0 && top.is_finite()) {
            return None;
        }
        let mut cp = [[0.0; 3]; 3];
        for k in 0..3 {
            if ec.values[k] > 1e-9 * top {
                let v = ec.vectors[k];
                for r in 0..3 {
                    for s in 0..3 {
                        cp[r][s] += v[r] * v[s] / ec.values[k];
                    }
                }
            }
        }
        // K = A − B C⁺ Bᵀ.
        let mut bcp = [[0.0; 3]; 3];
        for r in 0..3 {
            for s in 0..3 {
                bcp[r][s] = (0..3).map(|t| b[r][t] * cp[t][s]).sum();
            }
        }
        let mut k = a;
        for r in 0..3 {
            for s in 0..3 {
                k[r][s] -= (0..3).map(|t| bcp[r][t] * b[s][t]).sum::<Real>();
            }
        }
        let ek = symmetric_eigen(&k);
        let dir = ek.vectors[2];
        // c̄ = −C⁺ Bᵀ c.
        let btc: Point<3> = std::array::from_fn(|s| (0..3).map(|r| b[r][s] * dir[r]).sum());
        let cbar: Point<3> =
            std::array::from_fn(|r| -(0..3).map(|s| cp[r][s] * btc[s]).sum::<Real>());
        let pitch = dot(&dir, &cbar);
        let point = cross(&dir, &cbar);
        if !(pitch.is_finite() && point.iter().all(|x| x.is_finite())) {
            return None;
        }
        let motion = Motion {
            point,
            direction: dir,
            pitch,
        };
        let mut speeds = vec![0.0; n];
        for i in 0..n {
            let v = motion.velocity(&points[i]);
            let s = norm(&v).max(VELOCITY_FLOOR);
            speeds[i] = s;
            residuals[i] = dot(&normals[i], &v) / s;
        }
        let mut abs: Vec<Real> = residuals.iter().map(|r| r.abs()).collect();
        let med = median(&mut abs);
        let sigma = (1.4826 * med).max(1e-12);
        best = Some(ComplexFit {
            motion,
            median_angle: med,
            robust_rms_angle: 1.4826 * med,
        });
        if round + 1 < ROUNDS {
            for i in 0..n {
                weights[i] = biweight(residuals[i] / (4.685 * sigma)) / (speeds[i] * speeds[i]);
            }
        }
    }
    best
}

/// `λ₂/λ₁` of the normal tensor `Σ nᵢ nᵢᵀ` (sign-free): near 0 when every normal is parallel
/// to one direction (a plane).
pub fn normal_spread(normals: &[Point<3>]) -> Real {
    let e = principal_axes(normals.iter().copied(), &[0.0; 3]);
    if e.values[0] > 0.0 {
        e.values[1].max(0.0) / e.values[0]
    } else {
        0.0
    }
}

/// The RMS of `⟨nᵢ, a⟩`: near 0 when every normal is perpendicular to `a` (a cylinder about
/// an axis along `a`).
pub fn axial_normal_rms(normals: &[Point<3>], a: &Point<3>) -> Real {
    let n = normals.len().max(1) as Real;
    (normals.iter().map(|v| dot(v, a).powi(2)).sum::<Real>() / n).sqrt()
}

/// The point nearest (least squares) to every normal line, with the RMS distance of the
/// lines from it divided by the RMS distance of the points from it: near 0 when the normal
/// lines meet in one point (a sphere about it). `None` when no point is determined (the
/// normals all parallel).
pub fn normal_lines_meet(points: &[Point<3>], normals: &[Point<3>]) -> Option<(Point<3>, Real)> {
    let mut m = [[0.0; 3]; 3];
    let mut rhs = [0.0; 3];
    for (x, n) in points.iter().zip(normals) {
        // (I − n nᵀ) q = (I − n nᵀ) x.
        let px = add_scaled(x, n, -dot(x, n));
        for r in 0..3 {
            for s in 0..3 {
                m[r][s] += if r == s { 1.0 } else { 0.0 } - n[r] * n[s];
            }
            rhs[r] += px[r];
        }
    }
    let q = solve3(&m, &rhs)?;
    let (mut lines, mut radii) = (0.0, 0.0);
    for (x, n) in points.iter().zip(normals) {
        let d = sub(x, &q);
        lines += norm(&cross(&d, n)).powi(2);
        radii += dot(&d, &d);
    }
    (radii > 0.0).then(|| (q, (lines / radii).sqrt()))
}

/// The least-squares sphere through `points` (algebraic fit `|x|² = 2⟨c, x⟩ + k`): its
/// centre, radius, and the RMS of the 90 % smallest distances of the points to it (a few
/// strays do not count; a systematic departure from the sphere, anywhere, does). `None` when
/// the fit is singular (points on a plane or a line).
pub fn sphere_fit(points: &[Point<3>]) -> Option<(Point<3>, Real, Real)> {
    let mut m = vec![vec![0.0; 4]; 4];
    let mut b = vec![0.0; 4];
    for x in points {
        let row = [2.0 * x[0], 2.0 * x[1], 2.0 * x[2], 1.0];
        let rhs = dot(x, x);
        for r in 0..4 {
            for c in 0..4 {
                m[r][c] += row[r] * row[c];
            }
            b[r] += row[r] * rhs;
        }
    }
    let s = super::fit::solve(m, b)?;
    let c = [s[0], s[1], s[2]];
    let r2 = s[3] + dot(&c, &c);
    if r2.is_nan() || r2 <= 0.0 {
        return None;
    }
    let r = r2.sqrt();
    let mut d: Vec<Real> = points
        .iter()
        .map(|x| (norm(&sub(x, &c)) - r).abs())
        .collect();
    d.sort_unstable_by(|a, b| a.total_cmp(b));
    let keep = d.len() - d.len() / 10;
    let trimmed = (d[..keep].iter().map(|x| x * x).sum::<Real>() / keep.max(1) as Real).sqrt();
    Some((c, r, trimmed))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::generate::kinematic::{kinematic_surface, KinematicParams, KinematicShape};

    fn unit_frame(points: &[Point<3>]) -> Vec<Point<3>> {
        let c = crate::linalg::centroid(points.iter().copied());
        let s = (points
            .iter()
            .map(|p| crate::point::dist2(p, &c))
            .sum::<Real>()
            / points.len() as Real)
            .sqrt();
        points
            .iter()
            .map(|p| crate::point::scale(&sub(p, &c), 1.0 / s))
            .collect()
    }

    #[test]
    fn the_complex_of_an_exact_helical_surface_is_its_motion() {
        let s = kinematic_surface(
            KinematicShape::Spring,
            &KinematicParams::default()
                .with_points(3000)
                .with_noise(0.0)
                .with_normal_noise(0.0),
        )
        .unwrap();
        let c = crate::linalg::centroid(s.points.iter().copied());
        let size = (s
            .points
            .iter()
            .map(|p| crate::point::dist2(p, &c))
            .sum::<Real>()
            / 3000.0)
            .sqrt();
        let fit = linear_complex(&unit_frame(&s.points), &s.normals).unwrap();
        let along = dot(&fit.motion.direction, &s.axis_direction);
        assert!(along.abs() > 1.0 - 1e-9, "{along}");
        let pitch = fit.motion.pitch * size;
        assert!(
            (pitch - s.pitch).abs() < 1e-6 * s.pitch,
            "{pitch} vs {}",
            s.pitch
        );
        assert!(fit.median_angle < 1e-6);
    }

    #[test]
    fn a_surface_of_revolution_has_no_pitch() {
        let s = kinematic_surface(
            KinematicShape::Vase,
            &KinematicParams::default()
                .with_points(3000)
                .with_noise(0.0)
                .with_normal_noise(0.0),
        )
        .unwrap();
        let fit = linear_complex(&unit_frame(&s.points), &s.normals).unwrap();
        assert!(fit.motion.pitch.abs() < 1e-9);
        assert!(dot(&fit.motion.direction, &s.axis_direction).abs() > 1.0 - 1e-9);
    }
}
