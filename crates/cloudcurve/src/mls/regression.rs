//! One moving least-squares step for a point (paper §2, eqs. 1–4 and 8; §4 for D ≥ 3).

use super::weights::Weight;
use crate::linalg::{solve3, symmetric_eigen, weighted_moments};
use crate::point::{add_scaled, dot, sub, Point, Real};

/// The outcome of one MLS step for a point `P*`.
#[derive(Debug, Clone, Copy)]
pub struct Step<const D: usize> {
    /// The moved point: the frame image of `(0, c)` of the local quadratic (eq. 3).
    pub moved: Point<D>,
    /// Unit direction of the local regression line `L*`.
    pub tangent: Point<D>,
    /// The average approximation error `ε*` of eq. 8.
    pub error: Real,
    /// The local model the point was moved onto, for moving nearby points onto it too.
    pub model: LocalModel<D>,
}

/// The local regression curve of one MLS step: in the frame with origin `origin` and axes
/// `axes` (`axes[0]` along `L*`, `axes[1]` across it in the regression plane, the rest
/// normal to the plane), the curve `ŷ = a x̂² + b x̂ + c` lying in the plane at the offsets
/// `offsets[k]` along `axes[k]` for `k ≥ 2`.
#[derive(Debug, Clone, Copy)]
pub struct LocalModel<const D: usize> {
    /// Frame origin (`P*`).
    pub origin: Point<D>,
    /// Orthonormal frame axes.
    pub axes: [Point<D>; D],
    /// `[a, b, c]` of the quadratic.
    pub quadratic: [Real; 3],
    /// Position of the regression plane along the normal axes (0 for axes 0 and 1).
    pub offsets: [Real; D],
}

impl<const D: usize> LocalModel<D> {
    /// Moves `p` across the local line onto the local quadratic, keeping its abscissa `x̂`.
    /// For `p = origin` this is the MLS step itself.
    pub fn project(&self, p: &Point<D>) -> Point<D> {
        let v = sub(p, &self.origin);
        let x = dot(&v, &self.axes[0]);
        let [a, b, c] = self.quadratic;
        let mut out = add_scaled(&self.origin, &self.axes[0], x);
        out = add_scaled(&out, &self.axes[1], (a * x + b) * x + c);
        for k in 2..D {
            out = add_scaled(&out, &self.axes[k], self.offsets[k]);
        }
        out
    }
}

/// Moves `star` (`P*`) onto the weighted local quadratic of its neighbourhood `members`
/// (indices into `points` with their distances to `P*`).
///
/// # Algorithm
/// 1. Weights `w_j = weight(‖P_j − P*‖, H)` (eqs. 2/5, `r` read as a distance).
/// 2. Weighted principal axes of the neighbourhood. The paper regresses `y = ax + b` (2D) and
///    `z = Ax + By + C` (3D), which fail for vertical pieces and depend on the frame; we use
///    the weighted *orthogonal* fit instead (docs/METHOD.md §1.3): the largest axis is the line
///    `L*`; in `D ≥ 3` the two largest span the regression plane `K` and the points are
///    projected onto it (for `D > 3` this is the paper's repeated projection in one step).
/// 3. In the frame with origin `P*`, `x̂` along `L*`, `ŷ` across it within the plane, fit
///    `ŷ = a x̂² + b x̂ + c` by weighted least squares (eq. 4) and move `P*` to `(0, c)`
///    (plus, for `D ≥ 3`, its projection onto `K`). With fewer than three distinct abscissae
///    the quadratic degenerates and the weighted mean offset is used instead.
/// 4. `ε*` (eq. 8) is the unweighted mean over the neighbourhood of the distance to the local
///    quadratic, to first order `|q(x̂) − ŷ| / √(1 + q′(x̂)²)`, combined with the distance
///    off the plane for `D ≥ 3`.
///
/// Returns `None` when the neighbourhood is empty or all its weights vanish.
pub fn mls_step<const D: usize>(
    points: &[Point<D>],
    star: &Point<D>,
    members: &[(u32, Real)],
    h: Real,
    weight: Weight,
) -> Option<Step<D>> {
    if members.is_empty() {
        return None;
    }
    let star = *star;
    // Weighted mean and covariance in one pass, from raw moments relative to P* (the
    // neighbourhood is local, so the moments stay well scaled).
    let (mean, cov) = weighted_moments(
        members
            .iter()
            .map(|&(j, d)| (sub(&points[j as usize], &star), weight.at(d, h))),
    )?;
    let eig = symmetric_eigen(&cov);
    let ex = eig.vectors[0];
    let ey = if D >= 2 { eig.vectors[1] } else { [0.0; D] };

    // Weighted quadratic in the local frame (normal equations of eq. 4).
    let mut ata = [[0.0; 3]; 3];
    let mut atb = [0.0; 3];
    let (mut xmin, mut xmax) = (Real::INFINITY, Real::NEG_INFINITY);
    for &(j, d) in members {
        let w = weight.at(d, h);
        if w <= 0.0 {
            continue;
        }
        let v = sub(&points[j as usize], &star);
        let x = dot(&v, &ex);
        let y = dot(&v, &ey);
        xmin = xmin.min(x);
        xmax = xmax.max(x);
        let row = [x * x, x, 1.0];
        for a in 0..3 {
            for b in 0..3 {
                ata[a][b] += w * row[a] * row[b];
            }
            atb[a] += w * row[a] * y;
        }
    }
    // Scale-aware solve: normalise x by the neighbourhood's extent so the system is O(1).
    let span = xmax - xmin;
    let s = if span > 0.0 && span.is_finite() {
        1.0 / span
    } else {
        0.0
    };
    let scaled = [
        [
            ata[0][0] * s.powi(4),
            ata[0][1] * s.powi(3),
            ata[0][2] * s * s,
        ],
        [ata[1][0] * s.powi(3), ata[1][1] * s * s, ata[1][2] * s],
        [ata[2][0] * s * s, ata[2][1] * s, ata[2][2]],
    ];
    let rhs = [atb[0] * s * s, atb[1] * s, atb[2]];
    let solved = if s > 0.0 { solve3(&scaled, &rhs) } else { None };
    let (qa, qb, qc) = match solved {
        Some(x) if x.iter().all(|v| v.is_finite()) => (x[0] * s * s, x[1] * s, x[2]),
        _ => (0.0, 0.0, dot(&mean, &ey)),
    };
    // Out-of-plane offset of P* (zero in 2D): project P* onto the regression plane.
    let mut moved = add_scaled(&star, &ey, qc);
    for axis in eig.vectors.iter().skip(2) {
        moved = add_scaled(&moved, axis, dot(&mean, axis));
    }

    let mut err_sum = 0.0;
    for &(j, _) in members {
        let v = sub(&points[j as usize], &star);
        let x = dot(&v, &ex);
        let y = dot(&v, &ey);
        let q = (qa * x + qb) * x + qc;
        let slope = 2.0 * qa * x + qb;
        let r_in = (q - y) / (1.0 + slope * slope).sqrt();
        let mut r2 = r_in * r_in;
        for axis in eig.vectors.iter().skip(2) {
            let off = dot(&v, axis) - dot(&mean, axis);
            r2 += off * off;
        }
        err_sum += r2.sqrt();
    }
    let mut offsets = [0.0; D];
    for k in 2..D {
        offsets[k] = dot(&mean, &eig.vectors[k]);
    }
    Some(Step {
        moved,
        tangent: ex,
        error: err_sum / members.len() as Real,
        model: LocalModel {
            origin: star,
            axes: eig.vectors,
            quadratic: [qa, qb, qc],
            offsets,
        },
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::point::dist;
    use crate::rng::Rng;

    fn members_of<const D: usize>(pts: &[Point<D>], star: usize, h: Real) -> Vec<(u32, Real)> {
        let mut m = vec![(star as u32, 0.0)];
        for (j, p) in pts.iter().enumerate() {
            let d = dist(p, &pts[star]);
            if j != star && d < h {
                m.push((j as u32, d));
            }
        }
        m
    }

    /// The Gaussian step of radius 3 at P* = (0, 0.3), point 0, lifted off the points exactly on
    /// y = 0.1 x² (x = -2, -1.9, …, 2) that follow it; and those points.
    fn step_off_a_parabola() -> (Vec<[Real; 2]>, Step<2>) {
        let mut pts = vec![[0.0, 0.3]];
        for k in -20..=20 {
            let x = k as Real * 0.1;
            pts.push([x, 0.1 * x * x]);
        }
        let m = members_of(&pts, 0, 3.0);
        let s = mls_step(&pts, &pts[0], &m, 3.0, Weight::Gaussian).unwrap();
        (pts, s)
    }

    #[test]
    fn point_off_a_parabola_moves_onto_it() {
        let (_, s) = step_off_a_parabola();
        assert!(
            s.moved[0].abs() < 0.02 && s.moved[1].abs() < 0.02,
            "{:?}",
            s.moved
        );
    }

    #[test]
    fn thick_band_point_moves_to_centre_in_any_rotation() {
        let mut rng = Rng::new(3);
        let base: Vec<[Real; 2]> = (0..400)
            .map(|_| [rng.range(-2.0, 2.0), rng.range(-0.3, 0.3)])
            .collect();
        for angle in [0.0, 0.7, std::f64::consts::FRAC_PI_2, 2.5] {
            let (c, s) = (Real::cos(angle), Real::sin(angle));
            let mut pts = vec![[0.2 * -s, 0.2 * c]]; // P* at offset 0.2 across the band
            pts.extend(
                base.iter()
                    .map(|p| [c * p[0] - s * p[1], s * p[0] + c * p[1]]),
            );
            let m = members_of(&pts, 0, 1.5);
            let st = mls_step(&pts, &pts[0], &m, 1.5, Weight::Cubic).unwrap();
            let across = -s * st.moved[0] + c * st.moved[1];
            assert!(across.abs() < 0.06, "angle {angle}: {across}");
            assert!(
                st.error > 0.1 && st.error < 0.2,
                "ε* ≈ mean |offset| = 0.15: {}",
                st.error
            );
        }
    }

    #[test]
    fn three_d_point_moves_onto_the_plane_and_the_curve() {
        // A circle of radius 5 in the plane z = 2 x + 1 (tilted); P* off by 0.2 out of plane.
        let n = [-2.0 / 5f64.sqrt(), 0.0, 1.0 / 5f64.sqrt()];
        let u = [1.0 / 5f64.sqrt(), 0.0, 2.0 / 5f64.sqrt()];
        let v = [0.0, 1.0, 0.0];
        let on = |t: Real| -> Point<3> {
            std::array::from_fn(|k| {
                5.0 * t.cos() * u[k] + 5.0 * t.sin() * v[k] + [0.0, 0.0, 1.0][k]
            })
        };
        let mut pts = vec![add_scaled(&on(0.0), &n, 0.2)];
        for k in -30..=30 {
            pts.push(on(k as Real * 0.02));
        }
        let m = members_of(&pts, 0, 2.0);
        let st = mls_step(&pts, &pts[0], &m, 2.0, Weight::Gaussian).unwrap();
        // P* itself is in its neighbourhood (weight 1), so a little of its offset remains.
        assert!(dist(&st.moved, &on(0.0)) < 0.02, "{:?}", st.moved);
    }

    #[test]
    fn local_model_reproduces_the_step_and_projects_neighbours() {
        let (pts, s) = step_off_a_parabola();
        let again = s.model.project(&pts[0]);
        assert!(dist(&again, &s.moved) < 1e-12);
        // A point near P*, off the parabola, lands near the parabola.
        let q = s.model.project(&[0.2, 0.35]);
        assert!((q[1] - 0.1 * q[0] * q[0]).abs() < 0.03, "{q:?}");
    }

    #[test]
    fn lone_point_stays_put() {
        let pts = [[1.0, 2.0]];
        let st = mls_step(&pts, &pts[0], &[(0, 0.0)], 1.0, Weight::Cubic).unwrap();
        assert_eq!(st.moved, [1.0, 2.0]);
        assert_eq!(st.error, 0.0);
    }
}
