//! The spine: surface points moved by `r` along their normals onto the axis (paper §6,
//! Fig. 17(c)), then the curve pipeline (Fig. 17(d)–(e)).

use crate::point::{add_scaled, dot, sub, Point, Real};
use crate::reconstruct::ReconstructParams;

/// `Pᵢ + r nᵢ` for inward normals `nᵢ` (paper §6: "each data point Pᵢ is translated by a
/// vector r Nᵢ"; with outward normals the paper's `Nᵢ` is our `−nᵢ`).
pub fn translate_to_axis(points: &[Point<3>], inward: &[Point<3>], radius: Real) -> Vec<Point<3>> {
    points
        .iter()
        .zip(inward)
        .map(|(p, n)| add_scaled(p, n, radius))
        .collect()
}

/// Re-orients each normal towards its foot on a fitted spine; returns how many flipped.
///
/// After a first spine is known this is the exact test the centroid rule of
/// [`super::normals::orient_inward`] approximates: the side of the surface the axis lies on.
pub fn orient_towards(points: &[Point<3>], normals: &mut [Point<3>], feet: &[Point<3>]) -> usize {
    let mut flipped = 0;
    for ((p, n), f) in points.iter().zip(normals.iter_mut()).zip(feet) {
        if dot(&sub(f, p), n) < 0.0 {
            *n = n.map(|c| -c);
            flipped += 1;
        }
    }
    flipped
}

/// The pipeline parameters [`super::PipeParams::default`] uses for the spine: the library's
/// defaults ([`ReconstructParams::default`]).
///
/// The translated cloud is much thinner than a volume cloud (its half-thickness is about the
/// perturbation, a few percent of `r`). On it the pipeline's own fit comes close to
/// interpolating its walk, and its open ends can stop up to one ordering step short. Changing
/// its parameters does not fix that. Instead [`super::refine::refit_spine`] refits the spine
/// to bin centroids of the whole translated cloud. The pipeline is used for what it does
/// well: thinning and ordering.
pub fn default_spine_params() -> ReconstructParams {
    ReconstructParams::default()
}
