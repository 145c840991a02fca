//! Curve networks: every curve of a cloud, with its junctions and crossings.
//!
//! The paper reconstructs one simple curve per cloud. A real cloud often holds several: a
//! trunk with branches, vessels that fork, strokes that meet and cross, separate wires.
//! [`reconstruct_graph`] shares the cloud-wide stages of [`crate::reconstruct`] (outlier step,
//! MLS thinning, ordering radius `h`), then on the thin cloud:
//!
//! 1. **Parts** ([`crate::emst::components`] at `2h`): each part is a sub-network; parts of
//!    fewer than [`GraphParams::min_part`] thin points are noise and join the outliers.
//! 2. **Skeleton** (`skeleton`): the thin points are clustered into nodes about `h/2`
//!    apart; the nodes are joined by their EMST, and the loops of the cloud (a circle, a
//!    figure eight) are closed by the shortest non-tree links whose tree path is long; a free
//!    end joins the node ahead of it across a gap that the band fills.
//! 3. **Branches** (`topology`): nodes of degree ≠ 2 split the skeleton into branches;
//!    spurs shorter than about the local thickness are pruned, and special nodes closer than
//!    a thickness merge into one junction (a crossing of two curves is one node of degree 4).
//! 4. **Curves**: at every node the arms are paired by smallest turn; an arm that is the
//!    smooth continuation of another (turn below [`GraphParams::max_turn_degrees`]) continues
//!    through the node. So an X is two curves, a T the bar plus the stem, a circle with a
//!    chord the closed circle plus the chord. The node position is where the arms meet
//!    (the thin cloud itself is smeared there, its neighbourhoods not elongated).
//! 5. **Fit and refinement** (`refine`): each curve's skeleton nodes, in order along its
//!    branches, are fitted as [`crate::reconstruct::fit_curve`] does, then refined against
//!    the input points: every point is assigned to its nearest curve, the fit points move to
//!    the centre of their assigned points across the band, every node moves to where its
//!    curves meet and free ends are carried on to the band's end. Each branch is refined on
//!    its own before the arms are paired (so the pairing sees the separated bands, not the
//!    smeared thin cloud), then each curve as a whole. A curve ending at a junction
//!    interpolates the junction point (G0), with tangents that follow the data; a curve
//!    passing through bridges the node's blob by a cubic Hermite arc.
//!
//! A part without junctions is ordered by the paper's walk exactly as [`crate::reconstruct`]
//! does, so a cloud that is one curve gives the same curve.
//!
//! Not in the paper, which assumes one curve per cloud.

mod figure;
mod refine;
mod skeleton;
mod topology;

use crate::error::{Error, Result};
use crate::point::{Point, Real};
use crate::reconstruct::{CloudResult, CurveResult, ReconstructParams};
use serde::Serialize;

/// Parameters of [`reconstruct_graph`].
#[derive(Debug, Clone, PartialEq)]
#[non_exhaustive]
pub struct GraphParams {
    /// The cloud-wide and per-curve parameters, as for [`crate::reconstruct::reconstruct`]
    /// (`component` and `closed` are not used: every part is reconstructed, and each curve's
    /// open/closed state comes from the network).
    pub reconstruct: ReconstructParams,
    /// Parts with fewer thin points than this, or than 2 % of the largest part's, are noise,
    /// not curves (default 16: the outlier step's smallest kept component).
    pub min_part: usize,
    /// Largest turn, in degrees, between two arms at a node for one to continue the other
    /// (default 40).
    pub max_turn_degrees: Real,
    /// Spurs shorter than this multiple of the estimated half-thickness, and than `2h`, are
    /// pruned (default 3); so are spurs of stray points (nodes holding under a fifth of the
    /// median node's thin points), however long.
    pub spur_factor: Real,
}

impl Default for GraphParams {
    fn default() -> Self {
        GraphParams {
            reconstruct: ReconstructParams::default(),
            min_part: 16,
            max_turn_degrees: 40.0,
            spur_factor: 3.0,
        }
    }
}

crate::setters::with_setters!(GraphParams {
    with_reconstruct => reconstruct: ReconstructParams,
    with_min_part => min_part: usize,
    with_max_turn_degrees => max_turn_degrees: Real,
    with_spur_factor => spur_factor: Real,
});

impl GraphParams {
    /// Checks the network's own parameters (the others are checked by the stages).
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] naming the first bad one.
    pub fn validate(&self) -> Result<()> {
        if !(self.max_turn_degrees > 0.0 && self.max_turn_degrees < 90.0) {
            return Err(Error::InvalidParameter {
                name: "max-turn",
                value: self.max_turn_degrees.to_string(),
                reason: "must lie strictly between 0 and 90 degrees".into(),
            });
        }
        if !(self.spur_factor >= 0.0 && self.spur_factor.is_finite()) {
            return Err(Error::InvalidParameter {
                name: "spur-factor",
                value: self.spur_factor.to_string(),
                reason: "must be a non-negative number".into(),
            });
        }
        if self.min_part < 2 {
            return Err(Error::InvalidParameter {
                name: "min-part",
                value: self.min_part.to_string(),
                reason: "a part needs at least 2 thin points".into(),
            });
        }
        Ok(())
    }
}

/// What a node of the network is.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum NodeKind {
    /// A free end of a curve.
    End,
    /// Three or more branches meet (Y, T, a trunk and its side branches).
    Junction,
    /// Curves pass through each other (every arm continues another: X, figure eight).
    Crossing,
}

/// How a curve touches a node.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum CurveEnd {
    /// The curve starts at the node.
    Start,
    /// The curve ends at the node.
    End,
    /// The curve passes through the node.
    Through,
}

/// A node of the network: a free end, a junction or a crossing.
#[derive(Debug, Clone, PartialEq)]
pub struct Node<const D: usize> {
    /// Where the node is: for a junction or crossing, the point nearest to the lines of its
    /// arms; for an end, the curve's end point.
    pub position: Point<D>,
    /// What it is.
    pub kind: NodeKind,
    /// The curves that touch it (index into [`Graph::curves`]) and how.
    pub curves: Vec<(usize, CurveEnd)>,
}

/// One curve of the network.
#[derive(Debug, Clone)]
pub struct GraphCurve<const D: usize> {
    /// Its ordering, fit and samples, as for a single curve: the ordering's `indices` are
    /// input indices.
    pub curve: CurveResult<D>,
    /// The local half-thickness of the cloud at each sample (same length as
    /// `curve.samples`).
    pub half_thickness: Vec<Real>,
    /// Input indices (ascending) of the kept points assigned to this curve (each kept point is
    /// assigned to the curve nearest to its thin point).
    pub point_indices: Vec<u32>,
    /// The part (sub-network) it belongs to, 0 = the part with the most thin points.
    pub part: usize,
}

/// What [`reconstruct_graph`] found.
#[derive(Debug, Clone)]
pub struct Graph<const D: usize> {
    /// Outlier step, thin cloud and ordering radius, shared by every curve.
    pub cloud: CloudResult<D>,
    /// The curves, part by part.
    pub curves: Vec<GraphCurve<D>>,
    /// The nodes: free ends, junctions and crossings.
    pub nodes: Vec<Node<D>>,
    /// Number of parts (sub-networks) reconstructed.
    pub parts: usize,
    /// Input indices of the thin points in parts too small to be curves (set aside like
    /// outliers), ascending.
    pub noise: Vec<u32>,
    /// Wall time of each stage.
    pub timings: GraphTimings,
}

/// Wall time of each stage of [`reconstruct_graph`], in seconds.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct GraphTimings {
    /// Validation, the outlier step and the MLS thinning (paper §2–§4), as for
    /// [`crate::reconstruct::reconstruct`].
    pub thinning: f64,
    /// Parts, skeletons, branches, pairing, and the fits and their refinement.
    pub curves: f64,
    /// Assigning every thin point to a curve, and the half-thickness along every curve.
    pub assignment: f64,
}

impl<const D: usize> Graph<D> {
    /// Scores the network against a generated one with known truth
    /// ([`crate::metrics::compare_network`] of its samples and nodes).
    pub fn compare_with(
        &self,
        truth: &crate::generate::network::NetworkSynthetic<D>,
    ) -> crate::metrics::NetworkScore {
        use crate::metrics::NodeKind as Kind;
        let fits: Vec<_> = self
            .curves
            .iter()
            .map(|c| (c.curve.samples.clone(), c.curve.closed))
            .collect();
        let nodes: Vec<_> = self
            .nodes
            .iter()
            .map(|n| {
                let kind = match n.kind {
                    NodeKind::End => Kind::End,
                    NodeKind::Junction => Kind::Junction,
                    NodeKind::Crossing => Kind::Crossing,
                };
                (n.position, kind)
            })
            .collect();
        crate::metrics::compare_network(&fits, &nodes, truth)
    }
}

/// Reconstructs every curve of a cloud as a network of smooth curves meeting at junctions
/// and crossings (see the [module docs](self)).
///
/// # Algorithm
/// The cloud-wide stages of [`crate::reconstruct::reconstruct`] (outlier step, MLS thinning
/// of §2–§4, ordering radius), then parts, skeleton, branches, pairing of arms at nodes and a
/// least-squares B-spline per curve (§5), as in the [module docs](self).
///
/// # Errors
/// As [`crate::reconstruct::reconstruct`] for bad input or parameters and for a cloud with no
/// elongated neighbourhoods (noise, a filled region); [`Error::InvalidParameter`] for bad
/// [`GraphParams`].
pub fn reconstruct_graph<const D: usize>(
    points: &[Point<D>],
    params: &GraphParams,
) -> Result<Graph<D>> {
    reconstruct_graph_with(points, params, &crate::progress::NoProgress)
}

/// [`reconstruct_graph`], reporting the stages to `progress`.
///
/// # Algorithm
/// As [`reconstruct_graph`]; `progress` only observes.
///
/// # Errors
/// As [`reconstruct_graph`].
pub fn reconstruct_graph_with<const D: usize>(
    points: &[Point<D>],
    params: &GraphParams,
    progress: &dyn crate::progress::Progress,
) -> Result<Graph<D>> {
    params.validate()?;
    topology::run(points, params, progress)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::generate::{curve2, tube3, GenerateParams, Shape2, Shape3};
    use crate::point::dist;
    use crate::reconstruct::reconstruct;

    /// A cloud that is one curve gives one curve, the same as `reconstruct` gives, with its
    /// two ends as nodes (none when closed).
    #[test]
    fn one_curve_is_the_reconstruction() {
        let p = GenerateParams::new().with_points(2000).with_seed(4);
        let clouds2: Vec<_> = [Shape2::Spiral, Shape2::Ellipse]
            .iter()
            .map(|&s| curve2(s, &p).unwrap())
            .collect();
        for syn in &clouds2 {
            let g = reconstruct_graph(&syn.points, &GraphParams::default()).unwrap();
            let rec = reconstruct(&syn.points, &ReconstructParams::default()).unwrap();
            assert_eq!(g.curves.len(), 1);
            let c = &g.curves[0].curve;
            assert_eq!(c.closed, rec.curve.closed);
            assert_eq!(c.samples.len(), rec.curve.samples.len());
            for (a, b) in c.samples.iter().zip(&rec.curve.samples) {
                assert!(dist(a, b) <= 1e-9, "{a:?} vs {b:?}");
            }
            assert_eq!(g.nodes.len(), if c.closed { 0 } else { 2 });
            assert!(g.nodes.iter().all(|n| n.kind == NodeKind::End));
            assert_eq!(g.curves[0].half_thickness.len(), c.samples.len());
            let r = syn.mean_half_thickness;
            let mean_ht = g.curves[0].half_thickness.iter().sum::<Real>()
                / g.curves[0].half_thickness.len() as Real;
            assert!(
                (mean_ht - r).abs() < 0.25 * r,
                "half-thickness {mean_ht} vs {r}"
            );
        }
        let syn = tube3(Shape3::Helix, &p).unwrap();
        let g = reconstruct_graph(&syn.points, &GraphParams::default()).unwrap();
        let rec = reconstruct(&syn.points, &ReconstructParams::default()).unwrap();
        assert_eq!(g.curves.len(), 1);
        for (a, b) in g.curves[0].curve.samples.iter().zip(&rec.curve.samples) {
            assert!(dist(a, b) <= 1e-9);
        }
    }

    #[test]
    fn bad_parameters_are_named() {
        let e = GraphParams::default()
            .with_max_turn_degrees(120.0)
            .validate()
            .unwrap_err();
        assert!(e.to_string().contains("max-turn"), "{e}");
    }
}
