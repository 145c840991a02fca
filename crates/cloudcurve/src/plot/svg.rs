//! The SVG writer behind [`render_svg`](super::render_svg): layer preparation (finite
//! filter, stride subsampling), page layout, panels with ticks and scale bar, the isometric
//! view and the legend.

use ::svg::node::element::{Circle, Group, Line, Path, Rectangle, Text, Title};
use ::svg::Document;

use super::scale::{count, label, nice_ceil, nice_floor, ordinal, push_px, px, ticks};
use super::{Figure, MarkerKind, MAX_DRAWN_CURVE_SAMPLES, MAX_DRAWN_POINTS};
use crate::point::Point;

/// A point lifted to three coordinates (the third is 0 unless `D == 3`).
type P3 = [f64; 3];

const WIDTH: f64 = 900.0;
const FONT: &str = "DejaVu Sans, Helvetica, Arial, sans-serif";

const INPUT: &str = "#8c8c8c";
const THIN: &str = "#1f6fb4";
const ORDERED: &str = "#f28e2b";
const ORDERED_DARK: &str = "#b35500";
const CURVE: &str = "#a50f15";
const CONTROL: &str = "#6a3d9a";
const TRUTH: &str = "#238b45";
const AXIS: &str = "#444444";
const GRID: &str = "#ececec";
const MARKER: &str = "#111111";
/// Colours of the curves of a network, in turn (Tableau 10 without its grey).
const PALETTE: [&str; 9] = [
    "#4e79a7", "#e15759", "#59a14f", "#f28e2b", "#b07aa1", "#76b7b2", "#edc948", "#ff9da7",
    "#9c755f",
];

/// The coordinates of `p` if all of them are finite.
fn lift<const D: usize>(p: &Point<D>) -> Option<P3> {
    if !p.iter().all(|c| c.is_finite()) {
        return None;
    }
    let g = |k: usize| if k < D { p[k] } else { 0.0 };
    Some([g(0), g(1), if D == 3 { p[2] } else { 0.0 }])
}

/// The stride that keeps at most `cap` of `n` items.
fn stride_for(n: usize, cap: usize) -> usize {
    n.div_ceil(cap).max(1)
}

/// A point layer after filtering and subsampling.
struct Dots {
    total: usize,
    skipped: usize,
    stride: usize,
    pts: Vec<P3>,
}

impl Dots {
    fn new<const D: usize>(points: &[Point<D>]) -> Self {
        let finite: Vec<P3> = points.iter().filter_map(lift).collect();
        let stride = stride_for(finite.len(), MAX_DRAWN_POINTS);
        Dots {
            total: points.len(),
            skipped: points.len() - finite.len(),
            stride,
            pts: finite.into_iter().step_by(stride).collect(),
        }
    }
}

/// A polyline layer: runs of consecutive finite points (a non-finite point breaks the line),
/// subsampled by a common stride that always keeps the last point of a run.
struct Lines {
    total: usize,
    skipped: usize,
    stride: usize,
    runs: Vec<Vec<P3>>,
}

impl Lines {
    fn new<const D: usize>(points: &[Point<D>], cap: usize) -> Self {
        let mut runs: Vec<Vec<P3>> = vec![Vec::new()];
        let mut skipped = 0;
        for p in points {
            match lift(p) {
                Some(q) => runs.last_mut().expect("never empty").push(q),
                None => {
                    skipped += 1;
                    if !runs.last().expect("never empty").is_empty() {
                        runs.push(Vec::new());
                    }
                }
            }
        }
        runs.retain(|r| !r.is_empty());
        let stride = stride_for(points.len() - skipped, cap);
        if stride > 1 {
            for run in &mut runs {
                let last = *run.last().expect("non-empty");
                let mut kept: Vec<P3> = run.iter().copied().step_by(stride).collect();
                if kept.last() != Some(&last) {
                    kept.push(last);
                }
                *run = kept;
            }
        }
        Lines {
            total: points.len(),
            skipped,
            stride,
            runs,
        }
    }

    fn points(&self) -> impl Iterator<Item = &P3> {
        self.runs.iter().flatten()
    }

    /// Closed only when the line is unbroken and has an area to enclose.
    fn closable(&self) -> bool {
        self.runs.len() == 1 && self.runs[0].len() >= 3
    }
}

/// All layers of a figure, filtered and subsampled.
struct Layers {
    input: Dots,
    thin: Dots,
    ordered: Lines,
    curve: Lines,
    control: Option<Lines>,
    truth: Option<Lines>,
    closed: bool,
    /// The curves of a network, each with whether it is closed.
    curves: Vec<(Lines, bool)>,
    /// The finite markers.
    markers: Vec<(P3, MarkerKind)>,
}

impl Layers {
    fn new<const D: usize>(f: &Figure<D>) -> Self {
        Layers {
            input: Dots::new(f.input),
            thin: Dots::new(f.thin),
            ordered: Lines::new(f.ordered, MAX_DRAWN_POINTS),
            curve: Lines::new(f.curve, MAX_DRAWN_CURVE_SAMPLES),
            control: f
                .control_polygon
                .map(|c| Lines::new(c, MAX_DRAWN_CURVE_SAMPLES)),
            truth: f.truth.map(|t| Lines::new(t, MAX_DRAWN_CURVE_SAMPLES)),
            closed: f.closed,
            curves: f
                .curves
                .iter()
                .map(|c| (Lines::new(c.samples, MAX_DRAWN_CURVE_SAMPLES), c.closed))
                .collect(),
            markers: f
                .markers
                .iter()
                .filter_map(|m| lift(&m.position).map(|p| (p, m.kind)))
                .collect(),
        }
    }

    fn all_points(&self) -> impl Iterator<Item = &P3> {
        self.input
            .pts
            .iter()
            .chain(&self.thin.pts)
            .chain(self.ordered.points())
            .chain(self.curve.points())
            .chain(self.control.iter().flat_map(|c| c.points()))
            .chain(self.truth.iter().flat_map(|t| t.points()))
            .chain(self.curves.iter().flat_map(|(c, _)| c.points()))
            .chain(self.markers.iter().map(|(p, _)| p))
    }
}

// ---------------------------------------------------------------------------------------
// Legend

#[derive(Clone, Copy)]
enum Symbol {
    Dots(&'static str),
    Ordered,
    Curve,
    Control,
    Truth,
    Curves,
    Marker(MarkerKind),
}

struct Entry {
    symbol: Symbol,
    text: String,
}

/// "(every 50th drawn; 3 non-finite skipped)" or nothing.
fn note(stride: usize, skipped: usize) -> String {
    let mut parts = Vec::new();
    if stride > 1 {
        parts.push(format!("every {} drawn", ordinal(stride)));
    }
    if skipped > 0 {
        parts.push(format!("{} non-finite skipped", count(skipped)));
    }
    if parts.is_empty() {
        String::new()
    } else {
        format!(" ({})", parts.join("; "))
    }
}

fn legend_entries(l: &Layers) -> Vec<Entry> {
    let mut out = Vec::new();
    let mut push = |symbol, text: String| out.push(Entry { symbol, text });
    if l.input.total > 0 {
        let n = note(l.input.stride, l.input.skipped);
        push(
            Symbol::Dots(INPUT),
            format!("input {}{n}", count(l.input.total)),
        );
    }
    if l.thin.total > 0 {
        let n = note(l.thin.stride, l.thin.skipped);
        push(
            Symbol::Dots(THIN),
            format!("thin {}{n}", count(l.thin.total)),
        );
    }
    if l.ordered.total > 0 {
        let n = note(l.ordered.stride, l.ordered.skipped);
        push(
            Symbol::Ordered,
            format!("ordered {}{n}, ringed = first", count(l.ordered.total)),
        );
    }
    if l.curve.total > 0 {
        let closed = if l.closed { "closed " } else { "" };
        let detail = match &l.control {
            Some(c) if c.total > 0 => format!(" ({} control points)", count(c.total)),
            _ => String::new(),
        };
        let n = note(l.curve.stride, l.curve.skipped);
        push(Symbol::Curve, format!("{closed}B-spline{detail}{n}"));
    }
    if let Some(c) = l.control.as_ref().filter(|c| c.total > 0) {
        let n = note(c.stride, c.skipped);
        push(
            Symbol::Control,
            format!("control polygon {}{n}", count(c.total)),
        );
    }
    if let Some(t) = l.truth.as_ref().filter(|t| t.total > 0) {
        let n = note(t.stride, t.skipped);
        push(Symbol::Truth, format!("true centre curve{n}"));
    }
    if !l.curves.is_empty() {
        let n = l.curves.len();
        let closed = l.curves.iter().filter(|(_, c)| *c).count();
        let closed = if closed > 0 {
            format!(", {} closed", count(closed))
        } else {
            String::new()
        };
        let s = if n == 1 { "" } else { "s" };
        push(
            Symbol::Curves,
            format!("{} curve{s}{closed}, one colour each", count(n)),
        );
    }
    for (kind, one, many) in [
        (MarkerKind::End, "end", "ends"),
        (MarkerKind::Junction, "junction", "junctions"),
        (MarkerKind::Crossing, "crossing", "crossings"),
        (MarkerKind::Corner, "corner", "corners"),
    ] {
        let n = l.markers.iter().filter(|(_, k)| *k == kind).count();
        if n > 0 {
            let name = if n == 1 { one } else { many };
            push(Symbol::Marker(kind), format!("{} {name}", count(n)));
        }
    }
    out
}

/// Rough advance width of `text` at `size` px in a sans-serif face.
fn text_width(text: &str, size: f64) -> f64 {
    text.chars().count() as f64 * size * 0.55
}

fn text(x: f64, y: f64, size: f64, content: &str) -> Text {
    Text::new(content)
        .set("x", px(x))
        .set("y", px(y))
        .set("font-size", px(size))
}

fn legend_symbol(sym: Symbol, x: f64, y: f64) -> Group {
    let g = Group::new();
    let seg = |colour: &str, width: f64, dash: Option<&str>| {
        let mut p = Path::new()
            .set("d", format!("M{} {}h24", px(x), px(y)))
            .set("fill", "none")
            .set("stroke", colour)
            .set("stroke-width", px(width));
        if let Some(d) = dash {
            p = p.set("stroke-dasharray", d);
        }
        p
    };
    match sym {
        Symbol::Dots(colour) => {
            let mut d = String::new();
            for dx in [4.0, 12.0, 20.0] {
                d.push_str(&format!("M{} {}h0", px(x + dx), px(y)));
            }
            g.add(dot_path(d, colour, 4.0, 1.0))
        }
        Symbol::Ordered => {
            let mut d = String::new();
            for dx in [4.0, 12.0, 20.0] {
                d.push_str(&format!("M{} {}h0", px(x + dx), px(y)));
            }
            g.add(seg(ORDERED, 1.0, None))
                .add(dot_path(d, ORDERED, 5.0, 1.0))
                .add(ring(x + 4.0, y, 5.0).set("class", "legend-ring"))
        }
        Symbol::Curve => g.add(seg(CURVE, 2.6, None)),
        Symbol::Control => g.add(seg(CONTROL, 1.0, Some("4 3"))).add(
            Path::new()
                .set("d", squares([(x + 12.0, y)].into_iter(), 5.0))
                .set("fill", "white")
                .set("stroke", CONTROL)
                .set("stroke-width", 1),
        ),
        Symbol::Truth => g.add(seg(TRUTH, 1.8, Some("6 4"))),
        Symbol::Curves => {
            let mut g = g;
            for (i, colour) in PALETTE.iter().take(3).enumerate() {
                let x0 = x + 8.0 * i as f64;
                g = g.add(
                    Path::new()
                        .set("d", format!("M{} {}h8", px(x0), px(y)))
                        .set("fill", "none")
                        .set("stroke", *colour)
                        .set("stroke-width", 2.6),
                );
            }
            g
        }
        Symbol::Marker(kind) => g.add(marker_path(kind, &[(x + 12.0, y)], 1.0)),
    }
}

/// Lays the legend out in rows starting at `(x0, y0)`, wrapping at `x1`; returns the group
/// and the baseline of the last row.
fn legend(entries: &[Entry], x0: f64, y0: f64, x1: f64) -> (Group, f64) {
    let mut g = Group::new().set("class", "legend").set("font-size", 12);
    let (mut x, mut y) = (x0, y0);
    for e in entries {
        let w = 30.0 + text_width(&e.text, 12.0) + 22.0;
        if x > x0 && x + w > x1 {
            x = x0;
            y += 19.0;
        }
        g = g
            .add(legend_symbol(e.symbol, x, y - 4.0))
            .add(text(x + 30.0, y, 12.0, &e.text).set("fill", "#222"));
        x += w;
    }
    (g, y)
}

/// Title, subtitle and legend; returns the group and the height it takes.
fn header(title: &str, subtitle: Option<&str>, entries: &[Entry]) -> (Group, f64) {
    let mut g = Group::new().add(
        text(20.0, 28.0, 18.0, title)
            .set("font-weight", "bold")
            .set("fill", "#111"),
    );
    let mut y = 28.0;
    if let Some(s) = subtitle {
        y += 20.0;
        g = g.add(text(20.0, y, 13.0, s).set("fill", "#555"));
    }
    if !entries.is_empty() {
        let (lg, last) = legend(entries, 20.0, y + 22.0, WIDTH - 20.0);
        g = g.add(lg);
        y = last;
    }
    (g, y + 12.0)
}

// ---------------------------------------------------------------------------------------
// Drawing primitives

/// Dots as zero-length subpaths with round caps: one `path` per layer instead of one
/// element per point keeps big clouds small.
fn dot_path(d: String, colour: &str, diameter: f64, opacity: f64) -> Path {
    let mut p = Path::new()
        .set("d", d)
        .set("fill", "none")
        .set("stroke", colour)
        .set("stroke-width", px(diameter))
        .set("stroke-linecap", "round");
    if opacity < 1.0 {
        p = p.set("stroke-opacity", px(opacity));
    }
    p
}

fn dots_d<'p>(pts: impl Iterator<Item = &'p P3>, proj: &dyn Fn(&P3) -> (f64, f64)) -> String {
    let mut d = String::new();
    for p in pts {
        let (x, y) = proj(p);
        d.push('M');
        push_px(&mut d, x);
        d.push(' ');
        push_px(&mut d, y);
        d.push_str("h0");
    }
    d
}

fn squares(centres: impl Iterator<Item = (f64, f64)>, size: f64) -> String {
    let mut d = String::new();
    for (x, y) in centres {
        d.push('M');
        push_px(&mut d, x - size / 2.0);
        d.push(' ');
        push_px(&mut d, y - size / 2.0);
        d.push('h');
        push_px(&mut d, size);
        d.push('v');
        push_px(&mut d, size);
        d.push('h');
        push_px(&mut d, -size);
        d.push('z');
    }
    d
}

fn polyline_d(lines: &Lines, close: bool, proj: &dyn Fn(&P3) -> (f64, f64)) -> String {
    let mut d = String::new();
    for run in &lines.runs {
        for (i, p) in run.iter().enumerate() {
            let (x, y) = proj(p);
            d.push(if i == 0 { 'M' } else { 'L' });
            push_px(&mut d, x);
            d.push(' ');
            push_px(&mut d, y);
        }
        if run.len() == 1 {
            // A lone sample still shows as a dot thanks to the round cap.
            d.push_str("h0");
        }
    }
    if close && lines.closable() {
        d.push('Z');
    }
    d
}

fn line_path(class: &str, d: String, colour: &str, width: f64, dash: Option<&str>) -> Path {
    let mut p = Path::new()
        .set("class", class)
        .set("d", d)
        .set("fill", "none")
        .set("stroke", colour)
        .set("stroke-width", px(width))
        .set("stroke-linejoin", "round")
        .set("stroke-linecap", "round");
    if let Some(dash) = dash {
        p = p.set("stroke-dasharray", dash);
    }
    p
}

fn ring(x: f64, y: f64, r: f64) -> Circle {
    Circle::new()
        .set("class", "first-ordered")
        .set("cx", px(x))
        .set("cy", px(y))
        .set("r", px(r))
        .set("fill", "none")
        .set("stroke", ORDERED_DARK)
        .set("stroke-width", 1.8)
}

/// The markers of one kind at the pixel positions `at`: rings for ends, filled squares for
/// junctions, filled diamonds for crossings, filled triangles for corners, all about 10 px
/// across at `zoom` 1.
fn marker_path(kind: MarkerKind, at: &[(f64, f64)], zoom: f64) -> Path {
    let r = 5.0 * zoom;
    let mut d = String::new();
    for &(x, y) in at {
        match kind {
            MarkerKind::End => {
                // A circle as two arcs.
                d.push_str(&format!(
                    "M{} {}a{} {} 0 1 0 {} 0a{} {} 0 1 0 {} 0",
                    px(x - r),
                    px(y),
                    px(r),
                    px(r),
                    px(2.0 * r),
                    px(r),
                    px(r),
                    px(-2.0 * r)
                ));
            }
            MarkerKind::Junction => d.push_str(&squares([(x, y)].into_iter(), 1.8 * r)),
            MarkerKind::Crossing => {
                let q = 1.25 * r;
                d.push_str(&format!(
                    "M{} {}L{} {}L{} {}L{} {}Z",
                    px(x),
                    px(y - q),
                    px(x + q),
                    px(y),
                    px(x),
                    px(y + q),
                    px(x - q),
                    px(y)
                ));
            }
            MarkerKind::Corner => {
                let q = 1.2 * r;
                d.push_str(&format!(
                    "M{} {}L{} {}L{} {}Z",
                    px(x),
                    px(y - q),
                    px(x + q),
                    px(y + 0.75 * q),
                    px(x - q),
                    px(y + 0.75 * q)
                ));
            }
        }
    }
    let (class, fill) = match kind {
        MarkerKind::End => ("end-markers", "white"),
        MarkerKind::Junction => ("junction-markers", MARKER),
        MarkerKind::Crossing => ("crossing-markers", "#ffd400"),
        MarkerKind::Corner => ("corner-markers", "#e8412c"),
    };
    Path::new()
        .set("class", class)
        .set("d", d)
        .set("fill", fill)
        .set("stroke", MARKER)
        .set("stroke-width", 1.4)
}

/// The curves of a network, each in its palette colour, then the markers on top.
fn draw_network(l: &Layers, proj: &dyn Fn(&P3) -> (f64, f64), zoom: f64) -> Group {
    let mut g = Group::new();
    for (i, (c, closed)) in l.curves.iter().enumerate() {
        if !c.runs.is_empty() {
            g = g.add(line_path(
                "network-curve",
                polyline_d(c, *closed, proj),
                PALETTE[i % PALETTE.len()],
                2.4 * zoom.max(0.8),
                None,
            ));
        }
    }
    for kind in [
        MarkerKind::End,
        MarkerKind::Junction,
        MarkerKind::Crossing,
        MarkerKind::Corner,
    ] {
        let at: Vec<(f64, f64)> = l
            .markers
            .iter()
            .filter(|(_, k)| *k == kind)
            .map(|(p, _)| proj(p))
            .collect();
        if !at.is_empty() {
            g = g.add(marker_path(kind, &at, zoom.max(0.8)));
        }
    }
    g
}

/// Dot diameters shrink a little as the drawn count grows, so dense clouds stay grey
/// rather than solid.
fn dot_size(base: f64, drawn: usize, zoom: f64) -> f64 {
    let f = if drawn <= 2_000 {
        1.0
    } else if drawn <= 10_000 {
        0.8
    } else {
        0.65
    };
    base * f * zoom
}

/// Draws every layer with projection `proj` (data → pixels). `zoom` scales marks (smaller
/// panels use smaller marks).
fn draw_layers(l: &Layers, proj: &dyn Fn(&P3) -> (f64, f64), zoom: f64) -> Group {
    let mut g = Group::new();
    if !l.input.pts.is_empty() {
        let d = dots_d(l.input.pts.iter(), proj);
        let size = dot_size(2.6, l.input.pts.len(), zoom);
        g = g.add(dot_path(d, INPUT, size, 0.75).set("class", "input"));
    }
    if !l.thin.pts.is_empty() {
        let d = dots_d(l.thin.pts.iter(), proj);
        let size = dot_size(3.2, l.thin.pts.len(), zoom);
        g = g.add(dot_path(d, THIN, size, 0.9).set("class", "thin"));
    }
    if let Some(t) = l.truth.as_ref().filter(|t| !t.runs.is_empty()) {
        g = g.add(line_path(
            "truth",
            polyline_d(t, false, proj),
            TRUTH,
            1.8 * zoom,
            Some("6 4"),
        ));
    }
    if let Some(c) = l.control.as_ref().filter(|c| !c.runs.is_empty()) {
        g = g.add(line_path(
            "control-polygon",
            polyline_d(c, l.closed, proj),
            CONTROL,
            1.0,
            Some("4 3"),
        ));
        g = g.add(
            Path::new()
                .set("class", "control-points")
                .set("d", squares(c.points().map(proj), 4.5 * zoom))
                .set("fill", "white")
                .set("stroke", CONTROL)
                .set("stroke-width", 1),
        );
    }
    // The ordered points go on top of the curve, their joining line below it.
    if !l.ordered.runs.is_empty() {
        g = g.add(line_path(
            "ordered-line",
            polyline_d(&l.ordered, l.closed, proj),
            ORDERED,
            0.9,
            None,
        ));
    }
    if !l.curve.runs.is_empty() {
        g = g.add(line_path(
            "curve",
            polyline_d(&l.curve, l.closed, proj),
            CURVE,
            2.4 * zoom.max(0.8),
            None,
        ));
    }
    if !l.ordered.runs.is_empty() {
        let size = dot_size(4.2, l.ordered.runs.iter().map(Vec::len).sum(), zoom);
        g = g.add(
            dot_path(dots_d(l.ordered.points(), proj), ORDERED, size, 1.0)
                .set("class", "ordered-points"),
        );
    }
    if let Some(first) = l.ordered.points().next() {
        let (x, y) = proj(first);
        g = g.add(ring(x, y, 6.0 * zoom.max(0.8)));
    }
    g.add(draw_network(l, proj, zoom))
}

// ---------------------------------------------------------------------------------------
// Orthographic panels

/// Centre and half-extent of every axis over all finite points, padded so that no extent is
/// zero and the data do not touch the frame.
fn extents(l: &Layers) -> Option<[(f64, f64); 3]> {
    let mut lo = [f64::INFINITY; 3];
    let mut hi = [f64::NEG_INFINITY; 3];
    let mut any = false;
    for p in l.all_points() {
        any = true;
        for k in 0..3 {
            lo[k] = lo[k].min(p[k]);
            hi[k] = hi[k].max(p[k]);
        }
    }
    if !any {
        return None;
    }
    // Halves first: `hi - lo` overflows for coordinates near ±f64::MAX.
    let mut ext: [(f64, f64); 3] =
        std::array::from_fn(|k| (lo[k] / 2.0 + hi[k] / 2.0, hi[k] / 2.0 - lo[k] / 2.0));
    let span = ext.iter().map(|e| e.1).fold(0.0, f64::max);
    let magnitude = ext.iter().map(|e| e.0.abs()).fold(0.0, f64::max);
    // A single point (or all points equal): a visible box around it. Otherwise a zero
    // extent on one axis (a straight line) becomes 2% of the largest one.
    let (span, floor) = if span > magnitude * 1e-12 && span > 0.0 {
        (span, 0.02)
    } else {
        ((magnitude * 0.05).max(0.5), 1.0)
    };
    for e in &mut ext {
        // Capped so that the padded extent stays finite even for coordinates near ±MAX.
        e.1 = (e.1.max(span * floor) * 1.06).min(f64::MAX / 8.0);
    }
    Some(ext)
}

/// One orthographic view: a pixel rectangle showing a data window at scale `s` (px per
/// unit), y up.
struct Panel {
    left: f64,
    top: f64,
    w: f64,
    h: f64,
    /// Data coordinate at the centre of the panel, horizontal and vertical.
    centre: (f64, f64),
    s: f64,
    axes: (usize, usize),
    names: (&'static str, &'static str),
    title: Option<String>,
}

impl Panel {
    fn to_px(&self, u: f64, v: f64) -> (f64, f64) {
        (
            // Products before the difference: `u - centre` can overflow for huge values.
            self.left + self.w / 2.0 + (u * self.s - self.centre.0 * self.s),
            self.top + self.h / 2.0 - (v * self.s - self.centre.1 * self.s),
        )
    }

    fn window(&self) -> (f64, f64, f64, f64) {
        let (hu, hv) = (self.w / 2.0 / self.s, self.h / 2.0 / self.s);
        (
            self.centre.0 - hu,
            self.centre.0 + hu,
            self.centre.1 - hv,
            self.centre.1 + hv,
        )
    }

    fn draw(&self, l: &Layers, zoom: f64) -> Group {
        let (u0, u1, v0, v1) = self.window();
        let (left, top, right, bottom) =
            (self.left, self.top, self.left + self.w, self.top + self.h);
        let mut g = Group::new().set("class", "panel");
        if let Some(t) = &self.title {
            g = g.add(
                text(left, top - 8.0, 13.0, t)
                    .set("font-weight", "bold")
                    .set("fill", "#222")
                    .set("class", "view-title"),
            );
        }
        g = g.add(
            Rectangle::new()
                .set("x", px(left))
                .set("y", px(top))
                .set("width", px(self.w))
                .set("height", px(self.h))
                .set("fill", "white"),
        );

        // One tick step for both axes (equal scale), about every 65 px.
        let step = nice_ceil(65.0 / self.s);
        let mut grid = String::new();
        let mut tick_marks = String::new();
        let mut labels = Group::new().set("font-size", 11).set("fill", "#333");
        for t in ticks(u0, u1, step) {
            let (x, _) = self.to_px(t, 0.0);
            grid.push_str(&format!("M{} {}V{}", px(x), px(top), px(bottom)));
            tick_marks.push_str(&format!("M{} {}v5", px(x), px(bottom)));
            labels = labels
                .add(text(x, bottom + 17.0, 11.0, &label(t, step)).set("text-anchor", "middle"));
        }
        let mut label_w: f64 = 0.0;
        for t in ticks(v0, v1, step) {
            let (_, y) = self.to_px(0.0, t);
            grid.push_str(&format!("M{} {}H{}", px(left), px(y), px(right)));
            tick_marks.push_str(&format!("M{} {}h-5", px(left), px(y)));
            let label = label(t, step);
            label_w = label_w.max(text_width(&label, 11.0));
            labels = labels.add(text(left - 8.0, y + 4.0, 11.0, &label).set("text-anchor", "end"));
        }
        g = g.add(
            Path::new()
                .set("class", "grid")
                .set("d", grid)
                .set("stroke", GRID)
                .set("stroke-width", 1),
        );

        let (a, b) = self.axes;
        let proj = |p: &P3| self.to_px(p[a], p[b]);
        g = g.add(draw_layers(l, &proj, zoom));

        g = g
            .add(
                Rectangle::new()
                    .set("x", px(left))
                    .set("y", px(top))
                    .set("width", px(self.w))
                    .set("height", px(self.h))
                    .set("fill", "none")
                    .set("stroke", AXIS)
                    .set("stroke-width", 1),
            )
            .add(
                Path::new()
                    .set("class", "ticks")
                    .set("d", tick_marks)
                    .set("stroke", AXIS)
                    .set("stroke-width", 1),
            )
            .add(labels)
            .add(
                text((left + right) / 2.0, bottom + 34.0, 12.0, self.names.0)
                    .set("text-anchor", "middle")
                    .set("font-style", "italic")
                    .set("fill", "#222"),
            )
            .add(
                text(
                    left - 18.0 - label_w,
                    (top + bottom) / 2.0 + 4.0,
                    12.0,
                    self.names.1,
                )
                .set("text-anchor", "end")
                .set("font-style", "italic")
                .set("fill", "#222"),
            )
            .add(self.scale_bar());
        g
    }

    /// A bar of a round length (about a fifth of the panel width) in the lower right corner.
    fn scale_bar(&self) -> Group {
        let len = nice_floor(self.w / 5.0 / self.s);
        if !len.is_finite() || len <= 0.0 {
            return Group::new();
        }
        let bar = len * self.s;
        let label = label(len, len);
        let right = self.left + self.w - 12.0;
        let y = self.top + self.h - 12.0;
        let box_w = bar.max(text_width(&label, 11.0)) + 12.0;
        Group::new()
            .set("class", "scale-bar")
            .add(
                Rectangle::new()
                    .set("x", px(right - box_w + 6.0))
                    .set("y", px(y - 22.0))
                    .set("width", px(box_w))
                    .set("height", 28)
                    .set("fill", "white")
                    .set("fill-opacity", 0.8),
            )
            .add(
                Path::new()
                    .set(
                        "d",
                        format!("M{} {}v-4v4H{}v-4", px(right - bar), px(y - 2.0), px(right)),
                    )
                    .set("fill", "none")
                    .set("stroke", "#111")
                    .set("stroke-width", 1.5),
            )
            .add(
                text(right - bar / 2.0, y - 9.0, 11.0, &label)
                    .set("text-anchor", "middle")
                    .set("fill", "#111"),
            )
    }
}

// ---------------------------------------------------------------------------------------
// Isometric view

/// Screen right, screen up and towards-the-viewer unit vectors of the isometric camera,
/// which looks from (1, 1, 1) with z up.
const ISO_RIGHT: P3 = [
    -std::f64::consts::FRAC_1_SQRT_2,
    std::f64::consts::FRAC_1_SQRT_2,
    0.0,
];
const ISO_UP: P3 = [
    -0.408_248_290_463_863,
    -0.408_248_290_463_863,
    0.816_496_580_927_726,
];
const ISO_VIEWER: P3 = [
    0.577_350_269_189_626,
    0.577_350_269_189_626,
    0.577_350_269_189_626,
];
/// Depth classes: far to near. Opacity and mark size grow with nearness.
const DEPTH_BINS: usize = 4;

fn dot3(a: &P3, b: &P3) -> f64 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}

fn draw_isometric(l: &Layers, left: f64, top: f64, w: f64, h: f64) -> Group {
    let mut g = Group::new()
        .set("class", "panel")
        .add(
            text(
                left,
                top - 8.0,
                13.0,
                "isometric (farther = lighter, smaller)",
            )
            .set("font-weight", "bold")
            .set("fill", "#222")
            .set("class", "view-title"),
        )
        .add(
            Rectangle::new()
                .set("x", px(left))
                .set("y", px(top))
                .set("width", px(w))
                .set("height", px(h))
                .set("fill", "white")
                .set("stroke", AXIS)
                .set("stroke-width", 1),
        );
    let (mut lo, mut hi) = ([f64::INFINITY; 3], [f64::NEG_INFINITY; 3]);
    for p in l.all_points() {
        let q = [dot3(p, &ISO_RIGHT), dot3(p, &ISO_UP), dot3(p, &ISO_VIEWER)];
        for k in 0..3 {
            lo[k] = lo[k].min(q[k]);
            hi[k] = hi[k].max(q[k]);
        }
    }
    if lo[0] > hi[0] {
        return g;
    }
    let c: P3 = std::array::from_fn(|k| lo[k] / 2.0 + hi[k] / 2.0);
    let half: P3 = std::array::from_fn(|k| hi[k] / 2.0 - lo[k] / 2.0);
    let fit = |span: f64, px: f64| {
        if span > 0.0 {
            px / (2.0 * span)
        } else {
            f64::INFINITY
        }
    };
    let mut s = fit(half[0], w - 40.0).min(fit(half[1], h - 40.0));
    if !s.is_finite() {
        s = 1.0;
    }
    let proj = |p: &P3| {
        (
            left + w / 2.0 + (dot3(p, &ISO_RIGHT) * s - c[0] * s),
            top + h / 2.0 - (dot3(p, &ISO_UP) * s - c[1] * s),
        )
    };
    let bin = |p: &P3| {
        if half[2] > 0.0 {
            let t = (dot3(p, &ISO_VIEWER) - lo[2]) / (2.0 * half[2]);
            ((t * DEPTH_BINS as f64) as usize).min(DEPTH_BINS - 1)
        } else {
            DEPTH_BINS - 1
        }
    };
    let nearness = |b: usize| (b + 1) as f64 / DEPTH_BINS as f64;

    let zoom = 0.85;
    let dots = |g: Group, pts: &[P3], colour: &str, base: f64, class: &str| {
        let size = dot_size(base, pts.len(), zoom);
        let mut g = g;
        for b in 0..DEPTH_BINS {
            let d = dots_d(pts.iter().filter(|p| bin(p) == b), &proj);
            if !d.is_empty() {
                let f = nearness(b);
                g = g.add(
                    dot_path(d, colour, size * (0.55 + 0.45 * f), 0.25 + 0.75 * f)
                        .set("class", class.to_string()),
                );
            }
        }
        g
    };
    g = dots(g, &l.input.pts, INPUT, 2.6, "input");
    g = dots(g, &l.thin.pts, THIN, 3.2, "thin");
    if let Some(t) = l.truth.as_ref().filter(|t| !t.runs.is_empty()) {
        g = g.add(line_path(
            "truth",
            polyline_d(t, false, &proj),
            TRUTH,
            1.5,
            Some("6 4"),
        ));
    }
    if !l.ordered.runs.is_empty() {
        g = g.add(line_path(
            "ordered-line",
            polyline_d(&l.ordered, l.closed, &proj),
            ORDERED,
            0.8,
            None,
        ));
    }
    // The curve in depth classes: each segment goes to the class of its midpoint, and runs
    // of segments in one class share a subpath.
    let mut paths: Vec<String> = vec![String::new(); DEPTH_BINS];
    for run in &l.curve.runs {
        let mut prev_bin = usize::MAX;
        for w2 in run.windows(2) {
            let mid: P3 = std::array::from_fn(|k| (w2[0][k] + w2[1][k]) / 2.0);
            let b = bin(&mid);
            let d = &mut paths[b];
            if b != prev_bin {
                let (x, y) = proj(&w2[0]);
                d.push('M');
                push_px(d, x);
                d.push(' ');
                push_px(d, y);
            }
            let (x, y) = proj(&w2[1]);
            d.push('L');
            push_px(d, x);
            d.push(' ');
            push_px(d, y);
            prev_bin = b;
        }
        if run.len() == 1 {
            let b = bin(&run[0]);
            let (x, y) = proj(&run[0]);
            paths[b].push_str(&format!("M{} {}h0", px(x), px(y)));
        }
    }
    if l.closed && l.curve.closable() {
        let run = &l.curve.runs[0];
        let (a, z) = (run[run.len() - 1], run[0]);
        let mid: P3 = std::array::from_fn(|k| (a[k] + z[k]) / 2.0);
        let (xa, ya) = proj(&a);
        let (xz, yz) = proj(&z);
        paths[bin(&mid)].push_str(&format!("M{} {}L{} {}", px(xa), px(ya), px(xz), px(yz)));
    }
    for (b, d) in paths.into_iter().enumerate() {
        if !d.is_empty() {
            let f = nearness(b);
            g = g.add(
                line_path("curve-depth", d, CURVE, 1.2 + 1.4 * f, None)
                    .set("stroke-opacity", px(0.3 + 0.7 * f)),
            );
        }
    }
    let ordered: Vec<P3> = l.ordered.points().copied().collect();
    g = dots(g, &ordered, ORDERED, 4.2, "ordered-points");
    if let Some(first) = l.ordered.points().next() {
        let (x, y) = proj(first);
        g = g.add(ring(x, y, 5.0));
    }
    g = g.add(draw_network(l, &proj, zoom));

    // Axis triad in the lower left corner.
    let (ox, oy) = (left + 34.0, top + h - 30.0);
    for (k, name) in ["x", "y", "z"].into_iter().enumerate() {
        let (ex, ey) = (22.0 * ISO_RIGHT[k], -22.0 * ISO_UP[k]);
        g = g
            .add(
                Line::new()
                    .set("x1", px(ox))
                    .set("y1", px(oy))
                    .set("x2", px(ox + ex))
                    .set("y2", px(oy + ey))
                    .set("stroke", AXIS)
                    .set("stroke-width", 1.2),
            )
            .add(
                text(ox + ex * 1.35, oy + ey * 1.35 + 4.0, 11.0, name)
                    .set("text-anchor", "middle")
                    .set("font-style", "italic")
                    .set("fill", "#222"),
            );
    }
    g
}

// ---------------------------------------------------------------------------------------
// Pages

fn document(width: f64, height: f64, title: &str) -> Document {
    Document::new()
        .set("width", px(width))
        .set("height", px(height))
        .set("viewBox", format!("0 0 {} {}", px(width), px(height)))
        .set("font-family", FONT)
        .add(Title::new(title))
        .add(
            Rectangle::new()
                .set("width", "100%")
                .set("height", "100%")
                .set("fill", "white"),
        )
}

fn render_empty(title: &str, head: Group, head_h: f64) -> String {
    let height = head_h + 60.0;
    document(WIDTH, height, title)
        .add(head)
        .add(
            text(WIDTH / 2.0, head_h + 34.0, 13.0, "no finite points to draw")
                .set("text-anchor", "middle")
                .set("fill", "#777"),
        )
        .to_string()
}

fn render_2d(l: &Layers, title: &str, head: Group, head_h: f64, ext: [(f64, f64); 3]) -> String {
    let (left, right, bottom) = (76.0, 24.0, 50.0);
    let w = WIDTH - left - right;
    let [(cx, hx), (cy, hy), _] = ext;
    let h = (w * hy / hx).clamp(280.0, 760.0);
    let s = (w / (2.0 * hx)).min(h / (2.0 * hy));
    let top = head_h + 14.0;
    let panel = Panel {
        left,
        top,
        w,
        h,
        centre: (cx, cy),
        s,
        axes: (0, 1),
        names: ("x", "y"),
        title: None,
    };
    document(WIDTH, top + h + bottom, title)
        .add(head)
        .add(panel.draw(l, 1.0))
        .to_string()
}

fn render_3d(l: &Layers, title: &str, head: Group, head_h: f64, ext: [(f64, f64); 3]) -> String {
    let (left, gap, right) = (76.0, 84.0, 24.0);
    let cw = (WIDTH - left - gap - right) / 2.0;
    let [(cx, hx), (cy, hy), (cz, hz)] = ext;
    // One scale for the three views: the wider of x and y fills a column, unless y or z
    // would then make a row taller than the maximum.
    let (min_h, max_h): (f64, f64) = (160.0, 440.0);
    let s = (cw / (2.0 * hx.max(hy)))
        .min(max_h / (2.0 * hy))
        .min(max_h / (2.0 * hz));
    // Rows are as tall as their data (the top row at least tall enough for the isometric
    // view); panels are centred on the data, so the shared axes stay aligned.
    let h0 = (2.0 * hy * s).clamp(min_h.max(260.0), max_h);
    let h1 = (2.0 * hz * s).clamp(min_h, max_h);
    let row0 = head_h + 34.0;
    let row1 = row0 + h0 + 72.0;
    let col1 = left + cw + gap;
    let panel = |left, top, h, centre, axes, names, title: &str| Panel {
        left,
        top,
        w: cw,
        h,
        centre,
        s,
        axes,
        names,
        title: Some(title.to_string()),
    };
    // Third-angle arrangement: top view above the front view (shared x), side view to the
    // right of the front view (shared z); the free corner holds the isometric view.
    let top_view = panel(left, row0, h0, (cx, cy), (0, 1), ("x", "y"), "top (XY)");
    let front = panel(left, row1, h1, (cx, cz), (0, 2), ("x", "z"), "front (XZ)");
    let side = panel(col1, row1, h1, (cy, cz), (1, 2), ("y", "z"), "side (YZ)");
    let zoom = 0.85;
    document(WIDTH, row1 + h1 + 50.0, title)
        .add(head)
        .add(top_view.draw(l, zoom))
        .add(draw_isometric(l, col1, row0, cw, h0))
        .add(front.draw(l, zoom))
        .add(side.draw(l, zoom))
        .to_string()
}

/// See [`render_svg`](super::render_svg).
pub(super) fn render<const D: usize>(f: &Figure<D>) -> String {
    let layers = Layers::new(f);
    let entries = legend_entries(&layers);
    let (head, head_h) = header(&f.title, f.subtitle.as_deref(), &entries);
    match extents(&layers) {
        None => render_empty(&f.title, head, head_h),
        Some(ext) if D == 3 => render_3d(&layers, &f.title, head, head_h, ext),
        Some(ext) => render_2d(&layers, &f.title, head, head_h, ext),
    }
}
