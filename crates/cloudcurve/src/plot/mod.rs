//! SVG figures of the pipeline stages, in the manner of Lee (2000), Figs. 13–16: (a) the
//! input cloud, (b) the thin cloud after the moving least-squares passes, (c) the ordered
//! points and the B-spline fitted to them — here overlaid in one picture.
//!
//! Build a [`Figure`] from borrowed layers and call [`render_svg`]:
//!
//! ```
//! use cloudcurve::plot::{render_svg, Figure};
//!
//! let circle: Vec<[f64; 2]> = (0..=64)
//!     .map(|i| {
//!         let t = i as f64 / 64.0 * std::f64::consts::TAU;
//!         [t.cos(), t.sin()]
//!     })
//!     .collect();
//! let svg = render_svg(
//!     &Figure::new("unit circle")
//!         .with_subtitle("65 samples")
//!         .with_thin(&circle)
//!         .with_curve(&circle)
//!         .with_closed(true),
//! );
//! assert!(svg.starts_with("<svg"));
//! assert!(svg.contains("thin 65"));
//! ```
//!
//! # What is drawn
//!
//! A network of curves is drawn with [`Figure::curves`] (one colour each) and
//! [`Figure::markers`] (its ends, junctions and crossings); the legend counts them.
//!
//! * **2D** (`D == 2`): one panel with equal axis scale (a circle looks round), ticks on
//!   1-2-5 steps with labels, a scale bar, a legend of the layers present with their counts,
//!   and the title and subtitle. The y axis points up. The figure is 900 px wide; its height
//!   follows the aspect ratio of the data, clamped so that very flat or very tall clouds stay
//!   readable (the data are then centred with the same scale on both axes).
//! * **3D** (`D == 3`): three orthographic views — top (XY), front (XZ) and side (YZ) — in
//!   third-angle arrangement with one shared scale (the top and front views share the x
//!   range, the front and side views share the z range), plus an isometric view in which
//!   points and curve segments farther from the viewer are drawn lighter and smaller. One
//!   legend serves the whole figure.
//! * **Any other `D`**: the points are projected onto their first two coordinates (a missing
//!   second coordinate counts as 0) and drawn as in 2D.
//!
//! # Large and degenerate input
//!
//! At most [`MAX_DRAWN_POINTS`] points of each point layer (input, thin, ordered) and
//! [`MAX_DRAWN_CURVE_SAMPLES`] samples of each polyline are drawn; above that a
//! deterministic stride keeps every `k`-th point (and the last one of a polyline), and the
//! legend says so ("input 1,000,000 (every 50th drawn)"). Points with a non-finite
//! coordinate are skipped (a polyline is broken there) and counted in the legend. Empty
//! layers are left out of the legend; a figure with no finite point at all is a valid SVG
//! with its title and a note. A zero extent on an axis (one point, a vertical line) is
//! padded so that the scale stays finite.
//!
//! Pixel coordinates are written with at most two decimals, so the same figure always gives
//! the same bytes and a cloud of 10⁵ points stays well under a megabyte.

mod scale;
mod svg;

use crate::point::Point;

/// Most points of one point layer (input, thin or ordered) drawn in one view; larger layers
/// are drawn with a deterministic stride (every `k`-th point).
pub const MAX_DRAWN_POINTS: usize = 20_000;

/// Most samples of one polyline layer (curve, control polygon, true centre curve) drawn in
/// one view; longer ones keep every `k`-th sample and the last one.
pub const MAX_DRAWN_CURVE_SAMPLES: usize = 50_000;

/// The layers of one reconstruction figure (Lee 2000, Figs. 13–16), borrowed from the caller.
///
/// Every layer is optional: an empty slice (or `None`) is simply not drawn and not listed in
/// the legend. Build it with [`Figure::new`] and the `with_*` setters, or fill the public
/// fields directly.
#[derive(Debug, Clone, Default)]
pub struct Figure<'a, const D: usize> {
    /// Title line at the top of the figure.
    pub title: String,
    /// Optional second line, e.g. `"1000 points · H₀=0.31 · 3 passes · 52 control points"`.
    pub subtitle: Option<String>,
    /// The raw cloud (Figs. 13–16 (a)): small grey dots.
    pub input: &'a [Point<D>],
    /// The thinned cloud (Figs. 13–16 (b)): blue dots.
    pub thin: &'a [Point<D>],
    /// The ordered points (Figs. 13–16 (c)): orange dots joined by a thin line in order, the
    /// first one ringed.
    pub ordered: &'a [Point<D>],
    /// Dense samples of the fitted B-spline (Figs. 13–16 (c)): a thick dark red polyline.
    pub curve: &'a [Point<D>],
    /// Optional control polygon: a dashed purple polyline with small squares at the vertices.
    pub control_polygon: Option<&'a [Point<D>]>,
    /// Optional true centre curve of a synthetic cloud: a green dashed polyline.
    pub truth: Option<&'a [Point<D>]>,
    /// Whether the curve is closed: the curve, the ordered points' line and the control
    /// polygon are then drawn closed (the true centre curve is drawn as given).
    pub closed: bool,
    /// Several curves (a curve network): each a polyline in its own colour, the colours
    /// taken in turn from a palette of ten.
    pub curves: Vec<PlotCurve<'a, D>>,
    /// Marked points (the nodes of a network), drawn on top of everything: ends as rings,
    /// junctions as squares, crossings as diamonds.
    pub markers: Vec<Marker<D>>,
}

/// One curve of [`Figure::curves`].
#[derive(Debug, Clone, Copy)]
pub struct PlotCurve<'a, const D: usize> {
    /// Its samples, in order.
    pub samples: &'a [Point<D>],
    /// Whether it is drawn closed.
    pub closed: bool,
}

/// What a [`Marker`] marks, and so how it is drawn.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum MarkerKind {
    /// A free end: a ring.
    End,
    /// A junction: a filled square.
    Junction,
    /// A crossing: a filled diamond.
    Crossing,
    /// A sharp corner of a curve ([`crate::corners`]): a filled triangle.
    Corner,
}

/// A marked point of [`Figure::markers`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Marker<const D: usize> {
    /// Where it is.
    pub position: Point<D>,
    /// What it marks.
    pub kind: MarkerKind,
}

impl<'a, const D: usize> Figure<'a, D> {
    /// A figure with a title and no layers (not closed).
    pub fn new(title: impl Into<String>) -> Self {
        Figure {
            title: title.into(),
            subtitle: None,
            input: &[],
            thin: &[],
            ordered: &[],
            curve: &[],
            control_polygon: None,
            truth: None,
            closed: false,
            curves: Vec::new(),
            markers: Vec::new(),
        }
    }

    /// Sets the subtitle line.
    pub fn with_subtitle(mut self, subtitle: impl Into<String>) -> Self {
        self.subtitle = Some(subtitle.into());
        self
    }

    /// Sets the raw input cloud.
    pub fn with_input(mut self, input: &'a [Point<D>]) -> Self {
        self.input = input;
        self
    }

    /// Sets the thinned cloud.
    pub fn with_thin(mut self, thin: &'a [Point<D>]) -> Self {
        self.thin = thin;
        self
    }

    /// Sets the ordered points.
    pub fn with_ordered(mut self, ordered: &'a [Point<D>]) -> Self {
        self.ordered = ordered;
        self
    }

    /// Sets the dense samples of the fitted curve.
    pub fn with_curve(mut self, curve: &'a [Point<D>]) -> Self {
        self.curve = curve;
        self
    }

    /// Sets the control polygon (its length is reported as the number of control points).
    pub fn with_control_polygon(mut self, control_polygon: &'a [Point<D>]) -> Self {
        self.control_polygon = Some(control_polygon);
        self
    }

    /// Sets the true centre curve.
    pub fn with_truth(mut self, truth: &'a [Point<D>]) -> Self {
        self.truth = Some(truth);
        self
    }

    /// Marks the curve as closed (or open).
    pub fn with_closed(mut self, closed: bool) -> Self {
        self.closed = closed;
        self
    }

    /// Sets the curves of a network, each drawn in its own colour.
    pub fn with_curves(mut self, curves: Vec<PlotCurve<'a, D>>) -> Self {
        self.curves = curves;
        self
    }

    /// Sets the marked points (the nodes of a network).
    pub fn with_markers(mut self, markers: Vec<Marker<D>>) -> Self {
        self.markers = markers;
        self
    }
}

/// Renders `figure` as a standalone SVG document (it starts with `<svg`).
///
/// See the [module documentation](self) for the layout in 2D, 3D and other dimensions, the
/// caps on drawn points and the handling of degenerate input. The output depends only on the
/// figure: rendering the same figure twice gives the same string.
///
/// Never panics on data: empty layers, a single point, zero extents and non-finite
/// coordinates are all handled.
pub fn render_svg<const D: usize>(figure: &Figure<D>) -> String {
    svg::render(figure)
}

#[cfg(test)]
mod tests;
