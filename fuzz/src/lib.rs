//! Shared pieces of the cloudcurve fuzz targets: the checks every target applies to a
//! reader's table or a reconstruction, and [`arbitrary`] inputs that build small clouds
//! (at most [`MAX_POINTS`] points) with parameters.
//!
//! The contract checked: no panic; on `Ok` everything returned is finite and well formed
//! (the curve evaluates finitely and stays inside a generous box around the input); on
//! `Err` the message is not empty.

use std::io::{self, BufRead, Read};

use arbitrary::Arbitrary;
use cloudcurve::io::{read_points_with, PointTable, ReadError, ReadOptions};
use cloudcurve::mls::{Neighbourhood, ThinParams, Weight};
use cloudcurve::reconstruct::{ReconstructParams, Reconstruction};
use cloudcurve::{Error, Point, Real};

/// Most points a fuzzed cloud has.
pub const MAX_POINTS: usize = 200;

/// `data` written to a per-process temporary file `cloudcurve-fuzz-PID.EXTENSION` and read
/// back from it, as a user's file is read (the reader then knows the size), the table renamed
/// `name` so it compares with a read from memory.
pub fn read_via_file(
    data: &[u8],
    extension: &str,
    name: &str,
    options: &ReadOptions,
) -> Result<PointTable, ReadError> {
    let path = std::env::temp_dir().join(format!(
        "cloudcurve-fuzz-{}.{extension}",
        std::process::id()
    ));
    std::fs::write(&path, data).unwrap();
    let mut read = read_points_with(&path, options);
    if let Ok(t) = &mut read {
        t.source_name = name.into();
    }
    read
}

/// Asserts what every table a reader returns must satisfy.
pub fn check_table(table: &PointTable) {
    assert!(matches!(table.dimension, 2 | 3), "{}", table.dimension);
    assert!(!table.is_empty());
    assert_eq!(table.coords.len(), table.len() * table.dimension);
    assert!(
        table.coords.iter().all(|c| c.is_finite()),
        "non-finite coordinate"
    );
    if let Some(n) = &table.normals {
        assert_eq!(n.len(), table.len());
        assert!(
            n.iter().flatten().all(|c| c.is_finite()),
            "non-finite normal"
        );
    }
    if let Some(h) = &table.header {
        assert!(!h.is_empty());
    }
}

/// Asserts that a refusal says something, and returns it.
pub fn check_read_error(e: &ReadError) -> String {
    let s = e.to_string();
    assert!(!s.trim().is_empty(), "empty message for {e:?}");
    assert!(!s.contains('\n'), "a refusal is one line: {s:?}");
    s
}

/// Asserts that a pipeline refusal says something.
pub fn check_error(e: &Error) {
    let s = e.to_string();
    assert!(!s.trim().is_empty(), "empty message for {e:?}");
}

/// Checks a read result; `true` when it was accepted.
pub fn check_read(r: &Result<PointTable, ReadError>) -> bool {
    match r {
        Ok(t) => {
            check_table(t);
            true
        }
        Err(e) => {
            check_read_error(e);
            false
        }
    }
}

/// Two read results agree: both accepted with the same table, or both refused with the
/// same message.
pub fn assert_same_read(a: &Result<PointTable, ReadError>, b: &Result<PointTable, ReadError>) {
    match (a, b) {
        (Ok(x), Ok(y)) => {
            assert_eq!(x.dimension, y.dimension);
            assert_eq!(x.header, y.header);
            assert_eq!(x.normals, y.normals);
            assert!(x
                .coords
                .iter()
                .zip(&y.coords)
                .all(|(p, q)| p.to_bits() == q.to_bits()));
            assert_eq!(x.coords.len(), y.coords.len());
        }
        (Err(x), Err(y)) => assert_eq!(x.to_string(), y.to_string()),
        _ => panic!("readers disagree: {a:?} vs {b:?}"),
    }
}

/// A reader that hands out its bytes in chunks of at most `chunk` bytes, as a pipe does.
pub struct Chunked<'a> {
    bytes: &'a [u8],
    chunk: usize,
}

impl<'a> Chunked<'a> {
    /// `chunk` is at least 1.
    pub fn new(bytes: &'a [u8], chunk: usize) -> Self {
        Chunked {
            bytes,
            chunk: chunk.max(1),
        }
    }
}

impl Read for Chunked<'_> {
    fn read(&mut self, buf: &mut [u8]) -> io::Result<usize> {
        let n = self.chunk.min(buf.len()).min(self.bytes.len());
        buf[..n].copy_from_slice(&self.bytes[..n]);
        self.bytes = &self.bytes[n..];
        Ok(n)
    }
}

impl BufRead for Chunked<'_> {
    fn fill_buf(&mut self) -> io::Result<&[u8]> {
        let n = self.chunk.min(self.bytes.len());
        Ok(&self.bytes[..n])
    }
    fn consume(&mut self, amt: usize) {
        self.bytes = &self.bytes[amt..];
    }
}

/// The bounding box of `points`, grown on every side by its diagonal (and by a tiny
/// absolute margin for rounding): a curve fitted to the cloud must stay inside.
pub struct Bounds<const D: usize> {
    lo: Point<D>,
    hi: Point<D>,
}

impl<const D: usize> Bounds<D> {
    /// `None` for an empty cloud.
    pub fn around(points: &[Point<D>]) -> Option<Self> {
        let first = points.first()?;
        let (mut lo, mut hi) = (*first, *first);
        for p in points {
            for k in 0..D {
                lo[k] = lo[k].min(p[k]);
                hi[k] = hi[k].max(p[k]);
            }
        }
        let diagonal = (0..D).map(|k| (hi[k] - lo[k]).powi(2)).sum::<Real>().sqrt();
        for k in 0..D {
            let magnitude = lo[k].abs().max(hi[k].abs());
            let margin = diagonal + 1e-9 * magnitude + Real::MIN_POSITIVE;
            lo[k] -= margin;
            hi[k] += margin;
        }
        Some(Bounds { lo, hi })
    }

    /// Asserts that `p` is finite and inside.
    pub fn assert_contains(&self, p: &Point<D>, what: &str) {
        for k in 0..D {
            assert!(p[k].is_finite(), "{what}: non-finite {p:?}");
            assert!(
                p[k] >= self.lo[k] && p[k] <= self.hi[k],
                "{what}: {p:?} outside the box {:?} – {:?}",
                self.lo,
                self.hi
            );
        }
    }
}

/// Asserts what an accepted reconstruction of `input` must satisfy; `probes` pick extra
/// parameter values at which the curve is evaluated.
pub fn check_reconstruction<const D: usize>(
    input: &[Point<D>],
    params: &ReconstructParams,
    rec: &Reconstruction<D>,
    probes: &[u16],
) {
    let bounds = Bounds::around(input).expect("an accepted cloud is not empty");
    assert_eq!(rec.cloud.input_points, input.len());
    assert_eq!(rec.curve.samples.len(), params.samples);
    for s in &rec.curve.samples {
        bounds.assert_contains(s, "sample");
    }
    for p in &rec.cloud.thinning.points {
        assert!(p.iter().all(|c| c.is_finite()), "thin point {p:?}");
    }
    assert!(rec.curve.ordering.points.len() >= 2);
    for p in &rec.curve.ordering.points {
        assert!(p.iter().all(|c| c.is_finite()), "ordered point {p:?}");
    }
    let curve = rec.bspline();
    assert_eq!(
        curve.is_closed(),
        rec.curve.closed && rec.curve.corners.is_empty()
    );
    assert!(curve
        .control_points()
        .iter()
        .flatten()
        .all(|c| c.is_finite()));
    let knots = curve.knots();
    assert!(knots.iter().all(|k| k.is_finite()), "knots {knots:?}");
    assert!(knots.windows(2).all(|w| w[0] <= w[1]), "knots {knots:?}");
    let (a, b) = curve.domain();
    assert!(a < b, "empty domain {a} – {b}");
    for &t in probes.iter().take(16) {
        let u = a + (b - a) * Real::from(t) / Real::from(u16::MAX);
        bounds.assert_contains(&curve.evaluate(u), "curve point");
        let d = curve.derivative(u, 1);
        assert!(d.iter().all(|c| c.is_finite()), "derivative {d:?} at {u}");
    }
    let fit = &rec.curve.fit;
    assert!(fit.max_error.is_finite() && fit.max_error >= 0.0);
    assert!(fit.rms_error.is_finite() && fit.rms_error >= 0.0);
    assert!(fit.mean_error.is_finite() && fit.mean_error >= 0.0);
    assert!(fit.parameters.iter().all(|u| u.is_finite()));
    let p = &rec.curve.params;
    let h = rec.cloud.params.h;
    assert!(h.is_finite() && h > 0.0, "h = {h}");
    assert!(p.fit_tolerance.is_finite() && p.fit_tolerance >= 0.0);
    assert!(
        p.degree >= 1 && p.control_points > p.degree,
        "degree {} with {} control points (closed: {}, stored {})",
        p.degree,
        p.control_points,
        rec.curve.closed,
        curve.control_points().len()
    );
    // The JSON the CLI writes must be valid JSON.
    let mut json = Vec::new();
    cloudcurve::io::result_json::write_json(rec, Default::default(), &mut json)
        .expect("JSON of a result");
    serde_json::from_slice::<serde_json::Value>(&json).expect("valid JSON");
}

/// A length parameter: automatic, a share of the cloud's extent, or any `f64` at all.
#[derive(Debug, Clone, Copy, Arbitrary)]
pub enum Length {
    /// `None`: chosen by the library.
    Auto,
    /// `(v / 65535)³ × 2 ×` the bounding-box diagonal (0 included).
    Relative(u16),
    /// Any bit pattern (NaN, infinities, negative, subnormal).
    Raw(f64),
}

impl Length {
    /// The value for a cloud of diagonal `diagonal`.
    pub fn resolve(self, diagonal: Real) -> Option<Real> {
        match self {
            Length::Auto => None,
            Length::Relative(v) => Some((Real::from(v) / 65535.0).powi(3) * 2.0 * diagonal),
            Length::Raw(x) => Some(x),
        }
    }
}

/// A share in `[0, 1]`, or any `f64`.
#[derive(Debug, Clone, Copy, Arbitrary)]
pub enum Share {
    /// The default.
    Default,
    /// `v / 65535`.
    Fraction(u16),
    /// Any bit pattern.
    Raw(f64),
}

/// The shape of a generated cloud.
#[derive(Debug, Clone, Arbitrary)]
pub enum Coords {
    /// Raw coordinates, any bit pattern (mostly refused: NaN, infinities).
    Raw(Vec<[f64; 3]>),
    /// Small integers: duplicates, collinear runs, grids.
    Grid(Vec<[i8; 3]>),
    /// A thick curve, one point per jitter entry: parameter along the curve, then the
    /// offsets across it.
    Curve {
        /// Which curve (taken modulo the number of shapes).
        shape: u8,
        /// Half-thickness as a share of the curve's size: `v / 255 × 0.4`.
        thickness: u8,
        /// `(t, dx, dy, dz)`: `t / 65535` along the curve, `d / 127` of the thickness across.
        jitter: Vec<(u16, i8, i8, i8)>,
    },
}

/// A small cloud: a shape, a scale, an offset, some duplicated points.
#[derive(Debug, Clone, Arbitrary)]
pub struct Cloud {
    /// The points before scaling.
    pub coords: Coords,
    /// Scale `10^(e mod 31 − 15)`.
    pub scale_exp: u8,
    /// Offset `0` when `o mod 4 == 0`, else `±10^(o mod 25 − 12)` on every axis.
    pub offset_exp: i8,
    /// Every `k`-th point is repeated (`0`: none).
    pub duplicate_every: u8,
}

fn shape_point(shape: u8, t: Real) -> [Real; 3] {
    use std::f64::consts::TAU;
    match shape % 8 {
        // A segment.
        0 => [t, 0.5 * t, 0.0],
        // A half circle.
        1 => {
            let a = std::f64::consts::PI * t;
            [a.cos(), a.sin(), 0.0]
        }
        // A whole circle (closed).
        2 => {
            let a = TAU * t;
            [a.cos(), a.sin(), 0.0]
        }
        // Two turns of a spiral.
        3 => {
            let a = 2.0 * TAU * t;
            let r = 0.3 + 0.7 * t;
            [r * a.cos(), r * a.sin(), 0.0]
        }
        // A helix.
        4 => {
            let a = 2.0 * TAU * t;
            [a.cos(), a.sin(), 0.5 * t]
        }
        // A sharp corner.
        5 => {
            if t < 0.5 {
                [t, 0.0, 0.0]
            } else {
                [0.5, t - 0.5, 0.0]
            }
        }
        // A figure eight (self-crossing).
        6 => {
            let a = TAU * t;
            [a.sin(), (2.0 * a).sin() * 0.5, 0.0]
        }
        // Two separated pieces.
        _ => {
            if t < 0.5 {
                [t, 0.0, 0.0]
            } else {
                [t + 3.0, 1.0, 0.0]
            }
        }
    }
}

impl Cloud {
    /// The points, at most [`MAX_POINTS`], in `D` dimensions (the first `D` coordinates).
    pub fn points<const D: usize>(&self) -> Vec<Point<D>> {
        let raw: Vec<[Real; 3]> = match &self.coords {
            Coords::Raw(v) => v.iter().take(MAX_POINTS).copied().collect(),
            Coords::Grid(v) => v
                .iter()
                .take(MAX_POINTS)
                .map(|p| p.map(Real::from))
                .collect(),
            Coords::Curve {
                shape,
                thickness,
                jitter,
            } => {
                let r = Real::from(*thickness) / 255.0 * 0.4;
                jitter
                    .iter()
                    .take(MAX_POINTS)
                    .map(|&(t, dx, dy, dz)| {
                        let c = shape_point(*shape, Real::from(t) / 65535.0);
                        let d = [dx, dy, dz].map(|d| Real::from(d) / 127.0 * r);
                        [c[0] + d[0], c[1] + d[1], c[2] + d[2]]
                    })
                    .collect()
            }
        };
        let scale = 10f64.powi(i32::from(self.scale_exp % 31) - 15);
        let offset = if self.offset_exp % 4 == 0 {
            0.0
        } else {
            let e = i32::from(self.offset_exp.rem_euclid(25)) - 12;
            self.offset_exp.signum() as Real * 10f64.powi(e)
        };
        let mut out: Vec<Point<D>> = Vec::with_capacity(raw.len());
        for (i, p) in raw.iter().enumerate() {
            let q: Point<D> = std::array::from_fn(|k| p[k] * scale + offset);
            out.push(q);
            let every = usize::from(self.duplicate_every);
            if every > 0 && i % every == 0 && out.len() < MAX_POINTS {
                out.push(q);
            }
            if out.len() >= MAX_POINTS {
                break;
            }
        }
        out
    }
}

/// The bounding-box diagonal of `points` (0 for fewer than two distinct points; may be
/// infinite or NaN for raw coordinates).
pub fn diagonal<const D: usize>(points: &[Point<D>]) -> Real {
    let Some(first) = points.first() else {
        return 0.0;
    };
    let (mut lo, mut hi) = (*first, *first);
    for p in points {
        for k in 0..D {
            lo[k] = lo[k].min(p[k]);
            hi[k] = hi[k].max(p[k]);
        }
    }
    (0..D).map(|k| (hi[k] - lo[k]).powi(2)).sum::<Real>().sqrt()
}

/// Every parameter of [`ReconstructParams`], fuzzed around sensible values.
#[derive(Debug, Clone, Arbitrary)]
pub struct Params {
    /// `thin.h0`.
    pub h0: Length,
    /// `thin.eps_h`.
    pub eps_h: Length,
    /// `thin.rho0`.
    pub rho0: Share,
    /// `thin.h_max`.
    pub h_max: Length,
    /// `thin.adaptive`.
    pub adaptive: bool,
    /// Ball instead of EMST neighbourhoods.
    pub ball: bool,
    /// Gaussian instead of cubic weight.
    pub gaussian: bool,
    /// `thin.tolerance`.
    pub tolerance: Length,
    /// `thin.max_passes`, modulo 5.
    pub max_passes: u8,
    /// `thin.min_neighbours`, `None` = default.
    pub min_neighbours: Option<u8>,
    /// `thin.max_neighbours`, `None` = default.
    pub max_neighbours: Option<u16>,
    /// `thin.work_points` modulo 400, `None` = default.
    pub work_points: Option<u16>,
    /// `order_h`.
    pub order_h: Length,
    /// `seed`.
    pub seed: u64,
    /// `degree` modulo 7, `None` = default.
    pub degree: Option<u8>,
    /// `control_points`.
    pub control_points: Option<u8>,
    /// `fit_tolerance`.
    pub fit_tolerance: Length,
    /// `closed`.
    pub closed: Option<bool>,
    /// `samples` modulo 600, `None` = 50.
    pub samples: Option<u16>,
}

impl Params {
    /// The parameters for a cloud of diagonal `diagonal`.
    pub fn resolve(&self, diagonal: Real) -> ReconstructParams {
        let d = ThinParams::default();
        let thin = ThinParams::default()
            .with_h0(self.h0.resolve(diagonal))
            .with_eps_h(self.eps_h.resolve(diagonal))
            .with_rho0(match self.rho0 {
                Share::Default => d.rho0,
                Share::Fraction(v) => Real::from(v) / 65535.0,
                Share::Raw(x) => x,
            })
            .with_h_max(self.h_max.resolve(diagonal))
            .with_adaptive(self.adaptive)
            .with_neighbourhood(if self.ball {
                Neighbourhood::Ball
            } else {
                Neighbourhood::Emst
            })
            .with_weight(if self.gaussian {
                Weight::Gaussian
            } else {
                Weight::Cubic
            })
            .with_tolerance(self.tolerance.resolve(diagonal))
            .with_max_passes(usize::from(self.max_passes % 5))
            .with_min_neighbours(self.min_neighbours.map_or(d.min_neighbours, usize::from))
            .with_max_neighbours(self.max_neighbours.map_or(d.max_neighbours, usize::from))
            .with_work_points(
                self.work_points
                    .map_or(d.work_points, |w| usize::from(w % 400)),
            );
        ReconstructParams::default()
            .with_thin(thin)
            .with_order_h(self.order_h.resolve(diagonal))
            .with_seed(self.seed)
            .with_degree(self.degree.map_or(2, |p| usize::from(p % 7)))
            .with_control_points(self.control_points.map(usize::from))
            .with_fit_tolerance(self.fit_tolerance.resolve(diagonal))
            .with_closed(self.closed)
            .with_samples(self.samples.map_or(50, |s| usize::from(s % 600)))
    }
}

/// The input of the `reconstruct_2d` and `reconstruct_3d` targets.
#[derive(Debug, Clone, Arbitrary)]
pub struct ReconstructInput {
    /// The cloud.
    pub cloud: Cloud,
    /// Its parameters.
    pub params: Params,
    /// Where the curve is evaluated besides the samples.
    pub probes: Vec<u16>,
}

/// Runs the pipeline on the input in `D` dimensions and checks the outcome.
pub fn run_reconstruct<const D: usize>(input: &ReconstructInput) {
    let points = input.cloud.points::<D>();
    let params = input.params.resolve(diagonal(&points));
    match cloudcurve::reconstruct::reconstruct(&points, &params) {
        Ok(rec) => {
            check_reconstruction(&points, &params, &rec, &input.probes);
            // The figure the CLI draws must render too.
            let svg = rec.figure_svg(&points, "fuzz");
            assert!(svg.starts_with("<svg") || svg.starts_with("<?xml"));
        }
        Err(e) => check_error(&e),
    }
}

/// The input of the `graph` target: a cloud (at most [`MAX_POINTS`] points, often two or
/// three crossing or touching pieces) with the curve parameters and the network's own.
#[derive(Debug, Clone, Arbitrary)]
pub struct GraphInput {
    /// The cloud (with [`Coords::Curve`], shapes 6 and 7 are a figure eight and two pieces).
    pub cloud: Cloud,
    /// A second cloud laid over the first (crossings, junctions, touching ends).
    pub overlay: Option<Cloud>,
    /// The curve parameters.
    pub params: Params,
    /// `min_part`.
    pub min_part: Option<u8>,
    /// `max_turn_degrees`: `None` = default, else any `f64`.
    pub max_turn: Option<f64>,
    /// `spur_factor`: `None` = default, else any `f64`.
    pub spur_factor: Option<f64>,
}

/// Runs the network reconstruction on the input in `D` dimensions and checks the outcome:
/// no panic; on `Ok` every curve inside the generous box, finite control points, each input
/// point in at most one curve or the noise, nodes inside the box naming existing curves,
/// the JSON (with and without the per-point arrays) valid and the SVG rendered; on `Err` a
/// message.
pub fn run_graph<const D: usize>(input: &GraphInput) {
    use cloudcurve::graph::{reconstruct_graph, GraphParams};
    let mut points = input.cloud.points::<D>();
    if let Some(o) = &input.overlay {
        let more = o.points::<D>();
        let room = MAX_POINTS.saturating_sub(points.len());
        points.extend(more.into_iter().take(room));
    }
    let mut params =
        GraphParams::default().with_reconstruct(input.params.resolve(diagonal(&points)));
    if let Some(m) = input.min_part {
        params.min_part = usize::from(m);
    }
    if let Some(t) = input.max_turn {
        params.max_turn_degrees = t;
    }
    if let Some(s) = input.spur_factor {
        params.spur_factor = s;
    }
    match reconstruct_graph(&points, &params) {
        Ok(g) => {
            let bounds = Bounds::around(&points).expect("an accepted cloud is not empty");
            let mut seen = vec![false; points.len()];
            for c in &g.curves {
                for s in &c.curve.samples {
                    bounds.assert_contains(s, "network sample");
                }
                let curve = c.curve.bspline();
                assert!(curve
                    .control_points()
                    .iter()
                    .flatten()
                    .all(|x| x.is_finite()));
                let knots = curve.knots();
                assert!(knots.windows(2).all(|w| w[0] <= w[1]), "knots {knots:?}");
                assert_eq!(c.half_thickness.len(), c.curve.samples.len());
                for &i in &c.point_indices {
                    assert!(
                        !std::mem::replace(&mut seen[i as usize], true),
                        "point {i} twice"
                    );
                }
            }
            for &i in &g.noise {
                assert!(
                    !std::mem::replace(&mut seen[i as usize], true),
                    "noise {i} twice"
                );
            }
            for n in &g.nodes {
                bounds.assert_contains(&n.position, "node");
                assert!(n.curves.iter().all(|&(ci, _)| ci < g.curves.len()));
            }
            for per_point in [false, true] {
                let mut json = Vec::new();
                cloudcurve::io::graph_json::write_json(&g, &params, None, per_point, &mut json)
                    .expect("JSON of a network");
                serde_json::from_slice::<serde_json::Value>(&json).expect("valid JSON");
            }
            let svg = g.figure_svg(&points, "fuzz");
            assert!(svg.starts_with("<svg") || svg.starts_with("<?xml"));
        }
        Err(e) => check_error(&e),
    }
}
