//! Unit normals of surface points: checked when given, estimated by local PCA when not, and
//! oriented towards the inside of the surface without trusting their sign (paper §6 assumes
//! "the (unit) normal vector at each data point has already been estimated").

use crate::error::{Error, Result};
use crate::linalg::{centroid, principal_axes};
use crate::neighbours::NeighbourIndex;
use crate::point::{dot, normalize, scale, sub, Point, Real};
use rayon::prelude::*;

/// Neighbours of a point used to estimate its normal by PCA and to orient it.
pub const NORMAL_NEIGHBOURS: usize = 16;

/// Checks and normalises given normals: one per point, finite and non-zero.
///
/// # Errors
/// [`Error::InvalidParameter`] named `normals` when the count differs from `points`, or a
/// normal is non-finite or (nearly) zero, naming its 0-based index.
pub fn unit_normals(points: usize, normals: &[Point<3>]) -> Result<Vec<Point<3>>> {
    if normals.len() != points {
        return Err(Error::InvalidParameter {
            name: "normals",
            value: normals.len().to_string(),
            reason: format!("expected one normal per point ({points} points)"),
        });
    }
    normals
        .iter()
        .enumerate()
        .map(|(i, n)| {
            let bad = |what: &str| Error::InvalidParameter {
                name: "normals",
                value: format!("{n:?}"),
                reason: format!("the normal of point {i} is {what}"),
            };
            if n.iter().any(|c| !c.is_finite()) {
                return Err(bad("not finite"));
            }
            match normalize(n) {
                Some(u) if n.iter().map(|c| c * c).sum::<Real>() > 1e-24 => Ok(u),
                _ => Err(bad("zero")),
            }
        })
        .collect()
}

/// Unsigned unit normals by local PCA: the eigenvector of the smallest eigenvalue of the
/// covariance of each point's [`NORMAL_NEIGHBOURS`] nearest neighbours (Hoppe et al. 1992,
/// the estimate the paper's §6 refers to through Hoschek and Lasser). Their sign is arbitrary;
/// [`orient_inward`] fixes it.
pub fn estimate_normals(points: &[Point<3>], index: &NeighbourIndex<3>) -> Vec<Point<3>> {
    points
        .par_iter()
        .map(|p| {
            let nb = index.nearest(p, NORMAL_NEIGHBOURS + 1);
            let neighbours = || nb.iter().map(|&(j, _)| points[j]);
            principal_axes(neighbours(), &centroid(neighbours())).vectors[2]
        })
        .collect()
}

/// Flips each normal, where needed, to point to the inside of the surface, whatever the
/// signs it was given with.
///
/// # Algorithm
/// For point `i` with normal `nᵢ` and its [`NORMAL_NEIGHBOURS`] nearest neighbours `j`, each
/// `nⱼ` is first aligned with `nᵢ` (flipped when `⟨nⱼ, nᵢ⟩ < 0`; nearby normal *lines* are
/// nearly parallel), then `S = Σⱼ ⟨Pⱼ − Pᵢ, nⱼ − nᵢ⟩`. On a surface that bends away from its
/// normal, as a pipe does around its axis, `Pⱼ − Pᵢ ≈ −r (nⱼ − nᵢ)` for inward normals
/// (normal lines converge on the axis), so `S ≈ −r Σ|nⱼ − nᵢ|² < 0`; `S > 0` means `nᵢ` points
/// out and is flipped. Unlike the side of the neighbourhood centroid, `S` does not depend on
/// the perturbation of `Pᵢ` itself along its normal to first order, so it stays right when
/// the neighbourhood is small against `r`. Neighbours across a thin tube (normals
/// antiparallel) contribute ≈ 0. Where the sign is undecided (`S = 0`, a flat patch) the
/// given sign is kept; [`super::reconstruct_pipe`] later re-orients every normal towards the
/// fitted spine.
pub fn orient_inward(
    points: &[Point<3>],
    normals: &[Point<3>],
    index: &NeighbourIndex<3>,
) -> Vec<Point<3>> {
    points
        .par_iter()
        .zip(normals.par_iter())
        .map(|(p, n)| {
            let nb = index.nearest(p, NORMAL_NEIGHBOURS + 1);
            let s: Real = nb
                .iter()
                .map(|&(j, _)| {
                    let nj = normals[j];
                    let nj = if dot(&nj, n) < 0.0 {
                        scale(&nj, -1.0)
                    } else {
                        nj
                    };
                    dot(&sub(&points[j], p), &sub(&nj, n))
                })
                .sum();
            if s > 0.0 {
                scale(n, -1.0)
            } else {
                *n
            }
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn unit_normals_rejects_zero_and_wrong_count() {
        assert!(unit_normals(2, &[[1.0, 0.0, 0.0]]).is_err());
        let e = unit_normals(2, &[[1.0, 0.0, 0.0], [0.0, 0.0, 0.0]]).unwrap_err();
        assert!(e.to_string().contains("point 1"), "{e}");
        let n = unit_normals(1, &[[0.0, 3.0, 4.0]]).unwrap();
        assert!((n[0][1] - 0.6).abs() < 1e-15);
    }

    #[test]
    fn orient_inward_points_normals_of_a_cylinder_to_its_axis() {
        let mut pts = Vec::new();
        for i in 0..40 {
            for j in 0..24 {
                let a = j as Real / 24.0 * std::f64::consts::TAU;
                pts.push([a.cos(), a.sin(), i as Real * 0.1]);
            }
        }
        let index = NeighbourIndex::new(&pts).unwrap();
        let est = estimate_normals(&pts, &index);
        let inward = orient_inward(&pts, &est, &index);
        for (p, n) in pts.iter().zip(&inward) {
            // Inward on the unit cylinder is −(x, y, 0).
            assert!(n[0] * -p[0] + n[1] * -p[1] > 0.99, "{p:?} {n:?}");
        }
    }
}
