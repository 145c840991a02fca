//! Small dense linear algebra for `D × D` symmetric matrices and tiny normal equations.
//!
//! The MLS step needs the principal axes of a weighted covariance (2×2 or 3×3) and the
//! solution of a 3×3 weighted least-squares system, millions of times. The stages build
//! their scatter and covariance matrices here ([`centroid`], [`scatter`], [`covariance`],
//! [`principal_axes`], [`weighted_moments`], [`weighted_covariance`]), each summing its
//! terms in input order, so a result does not depend on which stage computes it. A cyclic Jacobi sweep
//! works for any const `D` without the trait bounds a generic nalgebra `SymmetricEigen`
//! would put on every function of the pipeline, and is exact to rounding for these sizes.

use crate::point::{Point, Real};

/// Eigen-decomposition of a symmetric matrix: eigenvalues in *decreasing* order and the
/// matching unit eigenvectors (`vectors[k]` belongs to `values[k]`).
#[derive(Debug, Clone, Copy)]
pub struct SymmetricEigen<const D: usize> {
    /// Eigenvalues, largest first.
    pub values: [Real; D],
    /// Unit eigenvectors, one per eigenvalue.
    pub vectors: [Point<D>; D],
}

/// Eigen-decomposition of the symmetric matrix `a` (only the upper triangle is read) by cyclic
/// Jacobi rotations.
///
/// # Algorithm
/// Golub & Van Loan §8.5: sweep over the off-diagonal pairs, annihilating each with a plane
/// rotation, until the off-diagonal mass is below `1e-30` of the total (at most 32 sweeps;
/// 2×2 converges in one rotation, 3×3 in 3–5 sweeps). Ties between eigenvalues are broken by
/// index, so the output is deterministic.
pub fn symmetric_eigen<const D: usize>(a: &[[Real; D]; D]) -> SymmetricEigen<D> {
    let mut m = *a;
    for i in 0..D {
        for j in 0..i {
            m[i][j] = m[j][i];
        }
    }
    let mut v = [[0.0; D]; D];
    for (i, row) in v.iter_mut().enumerate() {
        row[i] = 1.0;
    }
    let total: Real = m.iter().flatten().map(|x| x * x).sum();
    if total > 0.0 && total.is_finite() {
        for _sweep in 0..32 {
            let mut off = 0.0;
            for i in 0..D {
                for j in (i + 1)..D {
                    off += m[i][j] * m[i][j];
                }
            }
            if off <= 1e-30 * total {
                break;
            }
            for p in 0..D {
                for q in (p + 1)..D {
                    let apq = m[p][q];
                    if apq == 0.0 {
                        continue;
                    }
                    let theta = (m[q][q] - m[p][p]) / (2.0 * apq);
                    let t = theta.signum() / (theta.abs() + (theta * theta + 1.0).sqrt());
                    let t = if theta == 0.0 { 1.0 } else { t };
                    let c = 1.0 / (t * t + 1.0).sqrt();
                    let s = t * c;
                    for k in 0..D {
                        let mkp = m[k][p];
                        let mkq = m[k][q];
                        m[k][p] = c * mkp - s * mkq;
                        m[k][q] = s * mkp + c * mkq;
                    }
                    for k in 0..D {
                        let mpk = m[p][k];
                        let mqk = m[q][k];
                        m[p][k] = c * mpk - s * mqk;
                        m[q][k] = s * mpk + c * mqk;
                    }
                    for row in v.iter_mut() {
                        let vkp = row[p];
                        let vkq = row[q];
                        row[p] = c * vkp - s * vkq;
                        row[q] = s * vkp + c * vkq;
                    }
                }
            }
        }
    }
    let mut order: [usize; D] = std::array::from_fn(|k| k);
    order.sort_by(|&i, &j| m[j][j].total_cmp(&m[i][i]).then(i.cmp(&j)));
    SymmetricEigen {
        values: std::array::from_fn(|k| m[order[k]][order[k]]),
        vectors: std::array::from_fn(|k| std::array::from_fn(|r| v[r][order[k]])),
    }
}

/// The mean of `points`, summed in order as `Σ pᵢ / n` (each term divided, so the sum stays
/// well scaled); the origin for no points.
pub fn centroid<const D: usize>(points: impl ExactSizeIterator<Item = Point<D>>) -> Point<D> {
    let n = points.len() as Real;
    let mut mean = [0.0; D];
    for p in points {
        for k in 0..D {
            mean[k] += p[k] / n;
        }
    }
    mean
}

/// `Σ (pᵢ − c)(pᵢ − c)ᵀ / divisor`, each term divided, summed in order (both triangles set).
fn scatter_divided<const D: usize>(
    points: impl Iterator<Item = Point<D>>,
    centre: &Point<D>,
    divisor: Real,
) -> [[Real; D]; D] {
    let mut m = [[0.0; D]; D];
    for p in points {
        let d: Point<D> = std::array::from_fn(|k| p[k] - centre[k]);
        for a in 0..D {
            for b in a..D {
                m[a][b] += d[a] * d[b] / divisor;
            }
        }
    }
    for a in 0..D {
        for b in 0..a {
            m[a][b] = m[b][a];
        }
    }
    m
}

/// The scatter matrix `Σ (pᵢ − c)(pᵢ − c)ᵀ` of `points` about `centre`, summed in order.
///
/// About the origin (`centre = [0; D]`) it is the orientation tensor `Σ vᵢ vᵢᵀ` of vectors;
/// about their [`centroid`] it is `n` times their covariance (same principal axes).
pub fn scatter<const D: usize>(
    points: impl IntoIterator<Item = Point<D>>,
    centre: &Point<D>,
) -> [[Real; D]; D] {
    // Dividing by 1 is exact: the same bits as the undivided sum.
    scatter_divided(points.into_iter(), centre, 1.0)
}

/// The covariance `Σ (pᵢ − c)(pᵢ − c)ᵀ / n` of `points` about `centre` (normally their
/// [`centroid`]), each term divided by `n` as it is summed; zero for no points.
pub fn covariance<const D: usize>(
    points: impl ExactSizeIterator<Item = Point<D>>,
    centre: &Point<D>,
) -> [[Real; D]; D] {
    let n = points.len() as Real;
    scatter_divided(points, centre, n)
}

/// The principal axes of `points` about `centre`: the [`symmetric_eigen`] decomposition of
/// their [`scatter`] matrix (axes largest spread first; the eigenvalues are `n` times the
/// variances along them).
pub fn principal_axes<const D: usize>(
    points: impl IntoIterator<Item = Point<D>>,
    centre: &Point<D>,
) -> SymmetricEigen<D> {
    symmetric_eigen(&scatter(points, centre))
}

/// Weighted mean and covariance (normalised by the weight sum) in one pass over raw moments:
/// `mean = Σ wᵢ vᵢ / W`, `cov = Σ wᵢ vᵢ vᵢᵀ / W − mean meanᵀ`, `W = Σ wᵢ`, over the pairs
/// `(vᵢ, wᵢ)` with `wᵢ > 0`.
///
/// One pass suits vectors taken relative to a nearby origin (a local neighbourhood about its
/// centre point), where the raw moments stay well scaled; for far-off data use the two-pass
/// [`weighted_covariance`]. Returns `None` when no weight is positive.
pub fn weighted_moments<const D: usize>(
    vectors: impl IntoIterator<Item = (Point<D>, Real)>,
) -> Option<(Point<D>, [[Real; D]; D])> {
    let mut wsum = 0.0;
    let mut mean = [0.0; D];
    let mut cov = [[0.0; D]; D];
    for (v, w) in vectors {
        if w <= 0.0 {
            continue;
        }
        wsum += w;
        for a in 0..D {
            mean[a] += w * v[a];
            for b in a..D {
                cov[a][b] += w * v[a] * v[b];
            }
        }
    }
    if wsum <= 0.0 {
        return None;
    }
    for m in mean.iter_mut() {
        *m /= wsum;
    }
    for a in 0..D {
        for b in a..D {
            cov[a][b] = cov[a][b] / wsum - mean[a] * mean[b];
            cov[b][a] = cov[a][b];
        }
    }
    Some((mean, cov))
}

/// Weighted mean and weighted covariance (normalised by the weight sum) of `points`.
///
/// Returns `None` when the weights sum to zero.
pub fn weighted_covariance<const D: usize>(
    points: impl Iterator<Item = (Point<D>, Real)> + Clone,
) -> Option<(Point<D>, [[Real; D]; D])> {
    let mut wsum = 0.0;
    let mut mean = [0.0; D];
    for (p, w) in points.clone() {
        wsum += w;
        for k in 0..D {
            mean[k] += w * p[k];
        }
    }
    if wsum <= 0.0 || !wsum.is_finite() {
        return None;
    }
    for m in mean.iter_mut() {
        *m /= wsum;
    }
    let mut cov = [[0.0; D]; D];
    for (p, w) in points {
        let d: Point<D> = std::array::from_fn(|k| p[k] - mean[k]);
        for i in 0..D {
            for j in i..D {
                cov[i][j] += w * d[i] * d[j];
            }
        }
    }
    for i in 0..D {
        for j in i..D {
            cov[i][j] /= wsum;
            cov[j][i] = cov[i][j];
        }
    }
    Some((mean, cov))
}

/// Solves the symmetric positive semi-definite 3×3 system `a x = b` by Gaussian elimination
/// with partial pivoting; `None` when it is singular to working precision.
pub fn solve3(a: &[[Real; 3]; 3], b: &[Real; 3]) -> Option<[Real; 3]> {
    let mut m = [[0.0; 4]; 3];
    let scale = a.iter().flatten().fold(0.0f64, |s, x| s.max(x.abs()));
    if scale == 0.0 || !scale.is_finite() {
        return None;
    }
    for i in 0..3 {
        m[i][..3].copy_from_slice(&a[i]);
        m[i][3] = b[i];
    }
    for col in 0..3 {
        let piv = (col..3)
            .max_by(|&i, &j| m[i][col].abs().total_cmp(&m[j][col].abs()))
            .unwrap_or(col);
        if m[piv][col].abs() <= 1e-13 * scale {
            return None;
        }
        m.swap(col, piv);
        for r in (col + 1)..3 {
            let f = m[r][col] / m[col][col];
            for c in col..4 {
                m[r][c] -= f * m[col][c];
            }
        }
    }
    let mut x = [0.0; 3];
    for r in (0..3).rev() {
        let mut s = m[r][3];
        for c in (r + 1)..3 {
            s -= m[r][c] * x[c];
        }
        x[r] = s / m[r][r];
    }
    Some(x)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::point::{dot, norm};

    fn check_decomposition<const D: usize>(a: &[[Real; D]; D]) {
        let e = symmetric_eigen(a);
        for k in 0..D {
            assert!((norm(&e.vectors[k]) - 1.0).abs() < 1e-12);
            // A v = λ v
            for r in 0..D {
                let av: Real = (0..D).map(|c| a[r][c] * e.vectors[k][c]).sum();
                assert!((av - e.values[k] * e.vectors[k][r]).abs() < 1e-10, "{a:?}");
            }
            for l in (k + 1)..D {
                assert!(dot(&e.vectors[k], &e.vectors[l]).abs() < 1e-12);
                assert!(e.values[k] >= e.values[l]);
            }
        }
    }

    #[test]
    fn eigen_of_zero_and_identity() {
        let e = symmetric_eigen(&[[0.0; 3]; 3]);
        assert_eq!(e.values, [0.0; 3]);
        check_decomposition(&[[1.0, 0.0], [0.0, 1.0]]);
    }

    #[test]
    fn eigen_of_known_matrices() {
        let e = symmetric_eigen(&[[2.0, 1.0], [1.0, 2.0]]);
        assert!((e.values[0] - 3.0).abs() < 1e-14 && (e.values[1] - 1.0).abs() < 1e-14);
        check_decomposition(&[[4.0, 1.0, -2.0], [1.0, 2.0, 0.0], [-2.0, 0.0, 3.0]]);
        check_decomposition(&[[1e-9, 3e-10, 0.0], [3e-10, 1e-9, 0.0], [0.0, 0.0, 1e-20]]);
        check_decomposition(&[
            [5.0, 0.1, 0.2, 0.3],
            [0.1, 4.0, 0.0, 0.0],
            [0.2, 0.0, 3.0, 0.5],
            [0.3, 0.0, 0.5, 1.0],
        ]);
    }

    #[test]
    fn covariance_helpers_sum_in_order() {
        let pts = [
            [1.0, 2.0, 0.5],
            [0.1, -3.0, 2.0],
            [4.0, 0.3, -1.0],
            [0.7, 0.7, 0.2],
        ];
        let n = pts.len() as Real;
        let c = centroid(pts.iter().copied());
        let mut want_c = [0.0; 3];
        let mut want_s = [[0.0; 3]; 3];
        let mut want_v = [[0.0; 3]; 3];
        for p in &pts {
            for k in 0..3 {
                want_c[k] += p[k] / n;
            }
        }
        for p in &pts {
            for a in 0..3 {
                for b in 0..3 {
                    want_s[a][b] += (p[a] - c[a]) * (p[b] - c[b]);
                    want_v[a][b] += (p[a] - c[a]) * (p[b] - c[b]) / n;
                }
            }
        }
        assert_eq!(c, want_c);
        assert_eq!(scatter(pts.iter().copied(), &c), want_s);
        assert_eq!(covariance(pts.iter().copied(), &c), want_v);
        let axes = principal_axes(pts.iter().copied(), &c);
        assert_eq!(axes.values, symmetric_eigen(&want_s).values);
        assert_eq!(centroid(std::iter::empty::<Point<2>>()), [0.0; 2]);

        // Weighted raw moments: the same as the two-pass form up to rounding, None without a
        // positive weight.
        let wv: Vec<(Point<3>, Real)> = pts
            .iter()
            .zip([1.0, 0.5, 0.0, 2.0])
            .map(|(p, w)| (*p, w))
            .collect();
        let (m1, c1) = weighted_moments(wv.iter().copied()).unwrap();
        let (m2, c2) = weighted_covariance(wv.iter().copied()).unwrap();
        for a in 0..3 {
            assert!((m1[a] - m2[a]).abs() < 1e-12);
            for b in 0..3 {
                assert!((c1[a][b] - c2[a][b]).abs() < 1e-12);
                assert_eq!(c1[a][b], c1[b][a]);
            }
        }
        assert!(weighted_moments(pts.iter().map(|p| (*p, 0.0))).is_none());
        assert!(weighted_moments(std::iter::empty::<(Point<3>, Real)>()).is_none());
    }

    #[test]
    fn solve3_matches_known_solution_and_rejects_singular() {
        let a = [[4.0, 1.0, 0.0], [1.0, 3.0, 1.0], [0.0, 1.0, 2.0]];
        let x = solve3(&a, &[1.0, 2.0, 3.0]).unwrap();
        for r in 0..3 {
            let ax: Real = (0..3).map(|c| a[r][c] * x[c]).sum();
            assert!((ax - [1.0, 2.0, 3.0][r]).abs() < 1e-12);
        }
        assert!(solve3(
            &[[1.0, 1.0, 0.0], [1.0, 1.0, 0.0], [0.0, 0.0, 1.0]],
            &[1.0; 3]
        )
        .is_none());
    }
}
