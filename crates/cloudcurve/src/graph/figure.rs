//! The SVG figure of a curve network ([`Graph::figure_svg`], feature `plot`).
#![cfg(feature = "plot")]

use super::{Graph, NodeKind};
use crate::plot::{render_svg, Figure, Marker, MarkerKind, PlotCurve};
use crate::point::Point;

impl<const D: usize> Graph<D> {
    /// An SVG figure of the network over its input: the input cloud in grey, each curve in
    /// its own colour, and the nodes marked (ends as rings, junctions as squares, crossings
    /// as diamonds), in the 2D and 3D layouts of [`crate::plot`].
    pub fn figure_svg(&self, input: &[Point<D>], title: &str) -> String {
        let count = |kind| self.nodes.iter().filter(|n| n.kind == kind).count();
        let subtitle = format!(
            "{} points · h={:.4} · {} curves in {} parts · {} junctions · {} crossings · {} ends",
            self.cloud.input_points,
            self.cloud.params.h,
            self.curves.len(),
            self.parts,
            count(NodeKind::Junction),
            count(NodeKind::Crossing),
            count(NodeKind::End),
        );
        let curves = self
            .curves
            .iter()
            .map(|c| PlotCurve {
                samples: &c.curve.samples,
                closed: c.curve.closed,
            })
            .collect();
        let markers = self
            .nodes
            .iter()
            .map(|n| Marker {
                position: n.position,
                kind: match n.kind {
                    NodeKind::End => MarkerKind::End,
                    NodeKind::Junction => MarkerKind::Junction,
                    NodeKind::Crossing => MarkerKind::Crossing,
                },
            })
            .collect();
        let fig = Figure::new(title)
            .with_subtitle(subtitle)
            .with_input(input)
            .with_curves(curves)
            .with_markers(markers);
        render_svg(&fig)
    }
}
