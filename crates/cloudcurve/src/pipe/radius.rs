//! The radius of the swept sphere (paper §6): a local estimate from normal lines, refined
//! by the least-squares radius about the fitted spine.
//!
//! The paper leaves the radius to torus fitting (Lukács et al. 1997) or to the
//! surface-of-revolution method of Pottmann et al. (1998b). Both rest on the fact used here:
//! every normal line of a pipe meets the spine, at distance `r` from its surface point.

use crate::bspline::{BSpline, Projector};
use crate::linalg::{centroid, covariance, symmetric_eigen};
use crate::neighbours::NeighbourIndex;
use crate::point::{dot, sub, Point, Real};
use crate::stats::median_mean;
use rayon::prelude::*;
use serde::Serialize;

/// Neighbours of a patch in the local radius estimate.
pub const PATCH_NEIGHBOURS: usize = 32;

/// Most patches of the local estimate (centres taken with a deterministic stride).
pub const MAX_PATCHES: usize = 2000;

/// How the radius was obtained.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum RadiusMethod {
    /// Given by the caller (`--radius`); the uncertainty is that of the surface points'
    /// distance to the spine, for information.
    Given,
    /// Local normal-line estimate ([`local_radius`]) refined by the least-squares radius
    /// about the fitted spine ([`spine_radius`]).
    NormalLinesThenSpineDistance,
}

/// The radius of the pipe with its uncertainty.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct RadiusEstimate {
    /// The radius `r` used for the final spine and the rebuilt pipe.
    pub value: Real,
    /// Standard error of `value`: the standard deviation of the surface points' distances to
    /// the spine over √(points used). It leaves out the (second-order) error of the spine.
    pub uncertainty: Real,
    /// How `value` was obtained.
    pub method: RadiusMethod,
    /// The first, local estimate (median over patches), before any spine was fitted; `NaN`
    /// when the radius was given.
    pub local_estimate: Real,
    /// Robust spread of the per-patch estimates (1.4826 × MAD), `NaN` when given.
    pub local_spread: Real,
    /// Patches whose estimate was usable.
    pub local_patches: usize,
    /// Surface points used by the spine-distance estimate (feet inside the spine, not at
    /// the end of an open one).
    pub points_used: usize,
}

/// The local, spine-free analysis of the normals: per-patch radii and how cylinder-like the
/// normals are.
#[derive(Debug, Clone, PartialEq)]
pub struct LocalRadius {
    /// Median of the usable per-patch radii (`NaN` when none is usable).
    pub median: Real,
    /// 1.4826 × the median absolute deviation of the per-patch radii.
    pub spread: Real,
    /// The usable per-patch radii, in patch order.
    pub estimates: Vec<Real>,
    /// Median over patches of `λ₃/λ₂` of the patch's normal tensor `Σ n nᵀ`: near 0 when the
    /// normals of a patch lie in one plane (the cross-section of a pipe, the normal plane of
    /// its local axis), near 1 on a sphere or a flat patch (no local axis).
    pub cylindricity: Real,
    /// Number of patches analysed.
    pub patches: usize,
}

/// The per-patch radius of the normal lines of `nb` (indices into `points`/`inward`), and the
/// patch's `λ₃/λ₂`.
fn patch_radius(points: &[Point<3>], inward: &[Point<3>], nb: &[usize]) -> (Option<Real>, Real) {
    let normals = || nb.iter().map(|&j| inward[j]);
    let pbar = centroid(nb.iter().map(|&j| points[j]));
    let nbar = centroid(normals());
    let eig = symmetric_eigen(&covariance(normals(), &[0.0; 3]));
    let cyl = if eig.values[1] > 0.0 {
        (eig.values[2].max(0.0) / eig.values[1]).min(1.0)
    } else {
        1.0
    };
    let t = eig.vectors[2];
    let across = |v: &Point<3>| -> Point<3> {
        let s = dot(v, &t);
        [v[0] - s * t[0], v[1] - s * t[1], v[2] - s * t[2]]
    };
    let (mut num, mut den) = (0.0, 0.0);
    for &j in nb {
        let dp = across(&sub(&points[j], &pbar));
        let dn = across(&sub(&inward[j], &nbar));
        num -= dot(&dp, &dn);
        den += dot(&dn, &dn);
    }
    let r = num / den;
    ((den > 0.0 && r.is_finite() && r > 0.0).then_some(r), cyl)
}

/// The local radius estimate: normal lines of a patch meet the local axis.
///
/// # Algorithm
/// For each of at most [`MAX_PATCHES`] patches (the [`PATCH_NEIGHBOURS`] nearest neighbours of
/// a centre point, centres by a fixed stride):
/// 1. the local axis direction `T` is the eigenvector of the smallest eigenvalue of the
///    normal tensor `Σ nⱼ nⱼᵀ`, which does not depend on the normals' signs (on a pipe the
///    normals are perpendicular to the spine);
/// 2. in the plane across `T` a pipe's point and inward normal satisfy `Pⱼ + r nⱼ = A`, the
///    axis point, so `r` is the least-squares slope of the centred positions on the centred
///    normals: `r = −Σ⟨ΔPⱼ, Δnⱼ⟩ / Σ|Δnⱼ|²` (linear; a circle fit that uses the normals,
///    far better conditioned than a fit to positions alone on the small arc a patch covers).
///
/// The estimate is the median over patches, robust to patches that straddle a bend. Its bias
/// from the spine's curvature within a patch is removed by [`spine_radius`] once a spine is
/// fitted. `inward` must be oriented ([`super::normals::orient_inward`]).
pub fn local_radius(
    points: &[Point<3>],
    inward: &[Point<3>],
    index: &NeighbourIndex<3>,
) -> LocalRadius {
    let stride = points.len().div_ceil(MAX_PATCHES).max(1);
    let centres: Vec<usize> = (0..points.len()).step_by(stride).collect();
    let results: Vec<(Option<Real>, Real)> = centres
        .par_iter()
        .map(|&i| {
            let nb: Vec<usize> = index
                .nearest(&points[i], PATCH_NEIGHBOURS)
                .into_iter()
                .map(|(j, _)| j)
                .collect();
            patch_radius(points, inward, &nb)
        })
        .collect();
    let estimates: Vec<Real> = results.iter().filter_map(|r| r.0).collect();
    let cyls: Vec<Real> = results.iter().map(|r| r.1).collect();
    let median = median_mean(&estimates);
    let dev: Vec<Real> = estimates.iter().map(|r| (r - median).abs()).collect();
    LocalRadius {
        median,
        spread: 1.4826 * median_mean(&dev),
        estimates,
        cylindricity: median_mean(&cyls),
        patches: centres.len(),
    }
}

/// Where a surface point lies relative to the spine.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Foot {
    /// Distance from the point to the spine.
    pub distance: Real,
    /// The nearest spine point.
    pub point: Point<3>,
    /// Whether the foot is interior (not the end of an open spine, where the nearest point
    /// is not orthogonal and the distance says nothing about the radius).
    pub interior: bool,
}

/// The foot of each point on the spine ([`Projector`]), in input order.
pub fn spine_feet(points: &[Point<3>], spine: &BSpline<3>) -> Vec<Foot> {
    let projector = Projector::new(spine);
    let (u0, u1) = spine.domain();
    let eps = 1e-9 * (u1 - u0).abs().max(Real::MIN_POSITIVE);
    let closed = spine.is_closed();
    points
        .par_iter()
        .map(|p| {
            let (u, point, distance) = projector.project(p);
            Foot {
                distance,
                point,
                interior: closed || (u - u0 > eps && u1 - u > eps),
            }
        })
        .collect()
}

/// The least-squares radius about a fitted spine: the mean distance of the surface points to
/// the spine, over points with an interior foot, and its standard error.
///
/// # Algorithm
/// With the spine `C` fixed, `Σ (|Pᵢ − C| − r)²` is minimal at the mean distance; for a
/// radial perturbation symmetric about 0 it is unbiased, and an error `δ` of the spine across
/// its direction adds only `δ²/(2r)`. It needs no normals at all, so their signs and tilt do
/// not enter. Returns `(r, standard error, points used)`; `(NaN, NaN, 0)` with no interior
/// foot.
pub fn spine_radius(feet: &[Foot]) -> (Real, Real, usize) {
    let used: Vec<Real> = feet
        .iter()
        .filter(|f| f.interior && f.distance.is_finite())
        .map(|f| f.distance)
        .collect();
    let n = used.len();
    if n == 0 {
        return (Real::NAN, Real::NAN, 0);
    }
    let mean = used.iter().sum::<Real>() / n as Real;
    let var = if n > 1 {
        used.iter().map(|d| (d - mean).powi(2)).sum::<Real>() / (n - 1) as Real
    } else {
        0.0
    };
    (mean, (var / n as Real).sqrt(), n)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn patch_radius_of_an_exact_cylinder_is_its_radius() {
        let mut pts = Vec::new();
        let mut nrm = Vec::new();
        for i in 0..6 {
            for j in 0..6 {
                let a = 0.1 * j as Real;
                pts.push([2.0 * a.cos(), 2.0 * a.sin(), 0.1 * i as Real]);
                nrm.push([-a.cos(), -a.sin(), 0.0]);
            }
        }
        let nb: Vec<usize> = (0..pts.len()).collect();
        let (r, cyl) = patch_radius(&pts, &nrm, &nb);
        assert!((r.unwrap() - 2.0).abs() < 1e-9, "{r:?}");
        assert!(cyl < 1e-12, "{cyl}");
    }

    #[test]
    fn spine_radius_ignores_feet_at_the_ends() {
        let foot = |distance, interior| Foot {
            distance,
            point: [0.0; 3],
            interior,
        };
        let (r, se, n) = spine_radius(&[foot(1.0, true), foot(3.0, true), foot(100.0, false)]);
        assert_eq!((r, n), (2.0, 2));
        assert!((se - 1.0).abs() < 1e-12);
        assert!(spine_radius(&[]).0.is_nan());
    }
}
