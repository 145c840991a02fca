//! Seeded clouds of curve *networks* with known truth: several curves, the junctions where
//! three or more branches meet and the crossings where two curves pass through each other.
//!
//! The truth curves are the curves a person names (a T is the bar and the stem, an X two
//! strokes, a figure eight one closed curve):
//!
//! | network | truth curves | junctions | crossings |
//! |---|---|---|---|
//! | `two-curves` | a sine wave above a circular arc, 2.5 apart; both open | 0 | 0 |
//! | `concentric-circles` | circles of radius 2 and 4; both closed | 0 | 0 |
//! | `y` | three gently bent branches of length 4.5 leaving one point at 120° | 1 | 0 |
//! | `t` | a gently bent bar of length 10 and a stem of length 5 ending on its middle | 1 | 0 |
//! | `x` | two gently bent strokes of length 9 crossing at 70° | 0 | 1 |
//! | `tree` | an arched trunk of length 10 and four straight side branches of length 3 leaving it at 35–50° on alternating sides | 4 | 0 |
//! | `theta` | a circle of radius 2.8 (closed) and a chord 0.7 above its centre | 2 | 0 |
//! | `figure-eight` | one closed lemniscate of Gerono (3.5 cos θ, 1.3 sin 2θ), crossing itself at 73° | 0 | 1 |
//!
//! The default mean half-thickness is 0.15 for every network (scale 1).
//!
//! # Sampling
//!
//! **2D** ([`network2`]): points uniform by area in the *union* of the bands
//! `C(t) ± N(t) r(t)` around every curve; **3D** ([`network3`]): uniform by volume in the
//! union of the tubes of radius r(t). The 3D networks are the planar ones on the gently
//! curved surface `z = 0.05 (x² − y²) + 0.4 sin(x/2)`, turned 40° about x and 25° about z,
//! so no curve lies in a plane; lifting only lengthens distances, so the clearances of the
//! planar networks carry over.
//!
//! Each curve is cut into *pieces* that do not overlap themselves (the figure eight into its
//! two halves, each through the crossing once; every other curve is one piece). A piece is
//! drawn with probability ∝ `∫ r^(D−1) ds`, then a point of its band or tube exactly as
//! [`super::curve2`] / [`super::tube3`] do (arc length ∝ `r^(D−1)`, the offset in the normal
//! plane with the curvature correction `1 − ⟨offset, k⟩`). A point that also lies in the band
//! of an *earlier* piece is rejected, so where bands overlap (at junctions and crossings) the
//! density is that of the union, not doubled. Bands end flat (no caps), as for single
//! curves.
//!
//! With `Thickness::Varying { ratio }` every curve has the profile of the single-curve
//! generators over its own arc length (thin at the ends of open curves, periodic on closed
//! ones), so the mean over all arc length is the requested mean.
//!
//! # Clearance
//!
//! Apart from near junctions and crossings, no two curves (and no two far-apart parts of one
//! curve) come closer than `3 × (r₁ + r₂)` — six half-thicknesses — and `r·κ < 0.5`
//! everywhere; [`network2`] and [`network3`] refuse a thickness that breaks either. "Near" is
//! within `6 × (r₁ + r₂)` of a junction or crossing, where the curves of the network meet by
//! design.

use std::fmt;
use std::str::FromStr;

use super::spine::Profile;
use super::{invalid, GenerateParams};
use crate::error::{Error, Result};
use crate::neighbours::NeighbourIndex;
use crate::point::{add_scaled, dist, dot, lerp, norm, scale, sub, Aabb, Point, Real};
use crate::rng::Rng;

/// Default mean half-thickness of every network at scale 1.
const DEFAULT_HALF_THICKNESS: Real = 0.15;
/// Arc-length intervals of each published truth polyline.
pub const TRUTH_INTERVALS: usize = 4096;
/// Parameter intervals of the arc-length table of each curve.
const TABLE_INTERVALS: usize = 1 << 14;
/// Arc-length intervals of the coarse polylines of the clearance check.
const CLEARANCE_INTERVALS: usize = 400;
/// Largest allowed r·κ (as for single curves).
const MAX_R_KAPPA: Real = 0.5;
/// Curves must be this many times the sum of their half-thicknesses apart away from nodes.
const CLEARANCE_FACTOR: Real = 3.0;
/// Near a junction or crossing (within this many times the sum of the half-thicknesses) the
/// clearance is not required.
const NODE_EXEMPTION_FACTOR: Real = 6.0;
/// Every curve must be at least this many mean half-thicknesses long.
const MIN_LENGTH_FACTOR: Real = 15.0;

/// A curve network for [`network2`] and [`network3`]. See the [module docs](self).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Network {
    /// Two separate open curves: a sine wave above a circular arc.
    TwoCurves,
    /// Two concentric closed circles, radii 2 and 4.
    ConcentricCircles,
    /// Three open branches meeting at one point at 120°.
    Y,
    /// A bar and a stem ending on its middle.
    T,
    /// Two strokes crossing at 70°.
    X,
    /// A trunk with four side branches on alternating sides.
    Tree,
    /// A closed circle with a chord across it.
    Theta,
    /// One closed figure-eight curve crossing itself once.
    FigureEight,
}

impl Network {
    /// Every network, in declaration order.
    pub const ALL: [Network; 8] = [
        Network::TwoCurves,
        Network::ConcentricCircles,
        Network::Y,
        Network::T,
        Network::X,
        Network::Tree,
        Network::Theta,
        Network::FigureEight,
    ];

    /// The name [`FromStr`] accepts (`"two-curves"`, `"concentric-circles"`, `"y"`, `"t"`,
    /// `"x"`, `"tree"`, `"theta"`, `"figure-eight"`).
    pub fn name(self) -> &'static str {
        match self {
            Network::TwoCurves => "two-curves",
            Network::ConcentricCircles => "concentric-circles",
            Network::Y => "y",
            Network::T => "t",
            Network::X => "x",
            Network::Tree => "tree",
            Network::Theta => "theta",
            Network::FigureEight => "figure-eight",
        }
    }

    /// The default mean half-thickness at `scale = 1`.
    pub fn default_half_thickness(self) -> Real {
        DEFAULT_HALF_THICKNESS
    }

    /// The planar definition at scale 1.
    fn planar(self) -> Planar {
        use std::f64::consts::{FRAC_PI_2, PI, TAU};
        let mut curves: Vec<PlanarCurve> = Vec::new();
        let mut junctions = Vec::new();
        let mut crossings = Vec::new();
        match self {
            Network::TwoCurves => {
                let w = TAU / 5.0;
                curves.push(PlanarCurve::open(
                    move |t| [t, 2.0 + 0.5 * (w * t).sin()],
                    (-5.0, 5.0),
                ));
                curves.push(PlanarCurve::open(
                    |t| [7.0 * t.cos(), -8.0 + 7.0 * t.sin()],
                    (FRAC_PI_2 - 0.7, FRAC_PI_2 + 0.7),
                ));
            }
            Network::ConcentricCircles => {
                for radius in [2.0, 4.0] {
                    curves.push(PlanarCurve::closed(
                        move |t| [radius * t.cos(), radius * t.sin()],
                        (0.0, TAU),
                    ));
                }
            }
            Network::Y => {
                for k in 0..3 {
                    let a = FRAC_PI_2 + k as Real * TAU / 3.0;
                    let u = [a.cos(), a.sin()];
                    let v = [-u[1], u[0]];
                    curves.push(PlanarCurve::open(
                        move |t| add_scaled(&scale(&u, t), &v, 0.02 * t * t),
                        (0.0, 4.5),
                    ));
                }
                junctions.push([0.0, 0.0]);
            }
            Network::T => {
                curves.push(PlanarCurve::open(|t| [t, 0.02 * t * t], (-5.0, 5.0)));
                curves.push(PlanarCurve::open(|t| [0.03 * t * t, -t], (0.0, 5.0)));
                junctions.push([0.0, 0.0]);
            }
            Network::X => {
                for a in [35.0_f64.to_radians(), -35.0_f64.to_radians()] {
                    let u = [a.cos(), a.sin()];
                    let v = [-u[1], u[0]];
                    curves.push(PlanarCurve::open(
                        move |t| add_scaled(&scale(&u, t), &v, 0.015 * t * t),
                        (-4.5, 4.5),
                    ));
                }
                crossings.push([0.0, 0.0]);
            }
            Network::Tree => {
                let trunk = |t: Real| [t, 0.5 * (PI * t / 10.0).cos()];
                curves.push(PlanarCurve::open(trunk, (-5.0, 5.0)));
                // (base x, side: +1 up / −1 down, angle to the trunk in degrees)
                for (x, side, degrees) in [
                    (-3.5, 1.0, 45.0_f64),
                    (-1.5, -1.0, 40.0),
                    (0.5, 1.0, 50.0),
                    (2.5, -1.0, 40.0),
                ] {
                    let base = trunk(x);
                    let slope = -0.5 * PI / 10.0 * (PI * x / 10.0).sin();
                    let a = slope.atan() + side * degrees.to_radians();
                    let u = [a.cos(), a.sin()];
                    curves.push(PlanarCurve::open(
                        move |t| add_scaled(&base, &u, t),
                        (0.0, 3.0),
                    ));
                    junctions.push(base);
                }
            }
            Network::Theta => {
                let radius: Real = 2.8;
                let y = 0.7;
                let x = (radius * radius - y * y).sqrt();
                curves.push(PlanarCurve::closed(
                    move |t| [radius * t.cos(), radius * t.sin()],
                    (0.0, TAU),
                ));
                curves.push(PlanarCurve::open(move |t| [t, y], (-x, x)));
                junctions.push([-x, y]);
                junctions.push([x, y]);
            }
            Network::FigureEight => {
                let mut c =
                    PlanarCurve::closed(|t| [3.5 * t.cos(), 1.3 * (2.0 * t).sin()], (0.0, TAU));
                // Each half passes the crossing once (θ = π/2 and 3π/2); by symmetry the
                // halves are the arc-length halves.
                c.pieces = vec![(0.0, 0.5), (0.5, 1.0)];
                curves.push(c);
                crossings.push([0.0, 0.0]);
            }
        }
        Planar {
            curves,
            junctions,
            crossings,
        }
    }
}

impl FromStr for Network {
    type Err = Error;

    /// Parses a network name, ignoring ASCII case.
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] named `network`, listing the valid names.
    fn from_str(s: &str) -> Result<Self> {
        Network::ALL
            .into_iter()
            .find(|k| k.name().eq_ignore_ascii_case(s.trim()))
            .ok_or_else(|| Error::InvalidParameter {
                name: "network",
                value: s.to_string(),
                reason: format!(
                    "unknown network; expected one of: {}",
                    Network::ALL.map(Network::name).join(", ")
                ),
            })
    }
}

impl fmt::Display for Network {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

/// One true curve of a network.
#[derive(Debug, Clone, PartialEq)]
pub struct TrueCurve<const D: usize> {
    /// The curve as a polyline with vertices at equal arc-length steps (4097 vertices when
    /// open; 4096 when closed, the closing segment implied, the first vertex not repeated).
    pub polyline: Vec<Point<D>>,
    /// Whether the curve is closed.
    pub closed: bool,
}

/// A synthetic cloud of a curve network with its known curves, junctions and crossings.
#[derive(Debug, Clone, PartialEq)]
pub struct NetworkSynthetic<const D: usize> {
    /// Network name, as [`FromStr`] spells it.
    pub name: String,
    /// The cloud, in a seeded shuffled order.
    pub points: Vec<Point<D>>,
    /// The true curves, the curves a person names (see the [module docs](self)).
    pub curves: Vec<TrueCurve<D>>,
    /// Points where three or more branches meet.
    pub junctions: Vec<Point<D>>,
    /// Points where two curves (or two passes of one curve) cross.
    pub crossings: Vec<Point<D>>,
    /// Mean of the half-thickness r over arc length (the same on every curve).
    pub mean_half_thickness: Real,
    /// Largest half-thickness: no point lies further than this from the nearest curve.
    pub max_half_thickness: Real,
}

impl<const D: usize> NetworkSynthetic<D> {
    /// Adds `round(fraction × points)` outliers drawn uniformly over the cloud's bounding box
    /// and shuffles them in with a generator seeded by `seed`, as
    /// [`super::Synthetic::add_outliers`] does. Returns how many were added. The truth is
    /// unchanged.
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] (`outliers`) unless `0 ≤ fraction ≤ 1`.
    pub fn add_outliers(&mut self, fraction: Real, seed: u64) -> Result<usize> {
        if !(0.0..=1.0).contains(&fraction) {
            return Err(invalid(
                "outliers",
                fraction,
                "must be a fraction in [0, 1]",
            ));
        }
        let Some(bbox) = Aabb::of(&self.points) else {
            return Ok(0);
        };
        let count = (fraction * self.points.len() as Real).round() as usize;
        let mut rng = Rng::new(seed ^ 0x6f75_746c_6965_7273);
        for _ in 0..count {
            let p: Point<D> = std::array::from_fn(|k| rng.range(bbox.min[k], bbox.max[k]));
            self.points.push(p);
        }
        rng.shuffle(&mut self.points);
        Ok(count)
    }
}

/// A planar curve of a network at scale 1: `f(θ)`, θ ∈ `range`, cut into pieces (arc-length
/// fraction ranges) that do not overlap themselves.
struct PlanarCurve {
    f: Box<dyn Fn(Real) -> Point<2>>,
    range: (Real, Real),
    closed: bool,
    pieces: Vec<(Real, Real)>,
}

impl PlanarCurve {
    fn open(f: impl Fn(Real) -> Point<2> + 'static, range: (Real, Real)) -> Self {
        PlanarCurve {
            f: Box::new(f),
            range,
            closed: false,
            pieces: vec![(0.0, 1.0)],
        }
    }

    fn closed(f: impl Fn(Real) -> Point<2> + 'static, range: (Real, Real)) -> Self {
        PlanarCurve {
            closed: true,
            ..PlanarCurve::open(f, range)
        }
    }
}

struct Planar {
    curves: Vec<PlanarCurve>,
    junctions: Vec<Point<2>>,
    crossings: Vec<Point<2>>,
}

/// A curve in D dimensions with its normalised arc length tabulated (chord lengths of
/// `TABLE_INTERVALS` equal parameter steps).
struct Path<const D: usize> {
    f: Box<dyn Fn(Real) -> Point<D>>,
    a: Real,
    b: Real,
    closed: bool,
    sigma: Vec<Real>,
    length: Real,
}

impl<const D: usize> Path<D> {
    fn new(f: Box<dyn Fn(Real) -> Point<D>>, range: (Real, Real), closed: bool) -> Self {
        let (a, b) = range;
        let h = (b - a) / TABLE_INTERVALS as Real;
        let mut sigma = Vec::with_capacity(TABLE_INTERVALS + 1);
        sigma.push(0.0);
        let mut previous = f(a);
        let mut acc = 0.0;
        for i in 1..=TABLE_INTERVALS {
            let p = f(a + i as Real * h);
            acc += dist(&previous, &p);
            previous = p;
            sigma.push(acc);
        }
        for s in &mut sigma {
            *s /= acc;
        }
        sigma[TABLE_INTERVALS] = 1.0;
        Path {
            f,
            a,
            b,
            closed,
            sigma,
            length: acc,
        }
    }

    fn node(&self, i: usize) -> Real {
        self.a + i as Real * (self.b - self.a) / TABLE_INTERVALS as Real
    }

    /// θ at arc-length fraction `s`, linear between table nodes.
    fn theta_at_sigma(&self, s: Real) -> Real {
        let s = s.clamp(0.0, 1.0);
        let k = self.sigma.partition_point(|&x| x <= s);
        let i = k.clamp(1, TABLE_INTERVALS) - 1;
        let (s0, s1) = (self.sigma[i], self.sigma[i + 1]);
        let f = if s1 > s0 { (s - s0) / (s1 - s0) } else { 0.0 };
        self.node(i) + f.clamp(0.0, 1.0) * (self.node(i + 1) - self.node(i))
    }

    fn at_sigma(&self, s: Real) -> Point<D> {
        (self.f)(self.theta_at_sigma(s))
    }

    /// Position, unit tangent and curvature vector at θ (central differences).
    fn frame(&self, theta: Real) -> (Point<D>, Point<D>, Point<D>) {
        let h = 1e-4 * (self.b - self.a);
        let p = (self.f)(theta);
        let pm = (self.f)(theta - h);
        let pp = (self.f)(theta + h);
        let d1 = scale(&sub(&pp, &pm), 0.5 / h);
        let d2: Point<D> = std::array::from_fn(|k| (pp[k] - 2.0 * p[k] + pm[k]) / (h * h));
        let s2 = dot(&d1, &d1);
        let t = scale(&d1, 1.0 / s2.sqrt());
        let along = dot(&d2, &t);
        let k = scale(&add_scaled(&d2, &t, -along), 1.0 / s2);
        (p, t, k)
    }

    /// The published polyline: `intervals` equal arc-length steps, the first vertex of a
    /// closed curve not repeated.
    fn even(&self, intervals: usize) -> (Vec<Point<D>>, Vec<Real>) {
        let count = if self.closed {
            intervals
        } else {
            intervals + 1
        };
        let sig: Vec<Real> = (0..count).map(|k| k as Real / intervals as Real).collect();
        (sig.iter().map(|&s| self.at_sigma(s)).collect(), sig)
    }
}

/// A piece of a curve to sample from, with the dense polyline its membership test runs on.
struct Piece<const D: usize> {
    curve: usize,
    sigma: (Real, Real),
    closed: bool,
    vertices: Vec<Point<D>>,
    radii: Vec<Real>,
    index: NeighbourIndex<D>,
    weight: Real,
}

impl<const D: usize> Piece<D> {
    /// Whether `q` lies in the band (tube) of this piece: its foot on the polyline is not an
    /// end of an open piece and it is within the half-thickness there.
    fn contains(&self, q: &Point<D>) -> bool {
        let Some((i, _)) = self.index.nearest_one(q) else {
            return false;
        };
        let n = self.vertices.len();
        let mut best: Option<(Real, Real, bool)> = None; // (distance, r, at an end)
        for (j0, j1) in [(i.wrapping_sub(1), i), (i, i + 1)] {
            let (j0, j1) = if self.closed {
                ((j0.wrapping_add(n)) % n, j1 % n)
            } else if j0 >= n || j1 >= n {
                continue;
            } else {
                (j0, j1)
            };
            let (a, b) = (self.vertices[j0], self.vertices[j1]);
            let ab = sub(&b, &a);
            let l2 = dot(&ab, &ab);
            let t = if l2 > 0.0 {
                (dot(&sub(q, &a), &ab) / l2).clamp(0.0, 1.0)
            } else {
                0.0
            };
            let d = dist(q, &lerp(&a, &b, t));
            let r = self.radii[j0] + t * (self.radii[j1] - self.radii[j0]);
            let end = !self.closed && ((j0 == 0 && t == 0.0) || (j1 == n - 1 && t == 1.0));
            if best.is_none_or(|(bd, _, _)| d < bd) {
                best = Some((d, r, end));
            }
        }
        best.is_some_and(|(d, r, end)| !end && d <= r)
    }
}

/// The 3D lift of a planar point: onto `z = 0.05 (x² − y²) + 0.4 sin(x/2)`, then turned 40°
/// about x and 25° about z.
fn lift(p: Point<2>) -> Point<3> {
    let [x, y] = p;
    let z = 0.05 * (x * x - y * y) + 0.4 * (0.5 * x).sin();
    let (sa, ca) = 40.0_f64.to_radians().sin_cos();
    let (sb, cb) = 25.0_f64.to_radians().sin_cos();
    let (y1, z1) = (ca * y - sa * z, sa * y + ca * z);
    [cb * x - sb * y1, sb * x + cb * y1, z1]
}

/// A planar network: `params.points` points uniform by area in the union of the bands around
/// the curves of `kind` (see the [module docs](self)).
///
/// # Algorithm
/// Pieces drawn ∝ `∫ r ds`, then arc length ∝ r, the offset `s ∈ [−r, r]` along the normal
/// accepted with probability `(1 − κ s)/(1 + |κ| r)`, rejected when inside an earlier
/// piece's band (the band union). Shuffled at the end with the same generator.
///
/// # Errors
/// [`Error::InvalidParameter`] for `points == 0`, a non-positive or non-finite
/// `half_thickness` or `scale`, `ratio < 1`, and a thickness for which bands would fold,
/// come within six half-thicknesses of each other away from the junctions and crossings, or
/// a curve would be shorter than 15 half-thicknesses (`half_thickness`).
///
/// # Examples
/// ```
/// use cloudcurve::generate::{network2, GenerateParams, Network};
/// let s = network2(Network::T, &GenerateParams::new().with_points(500)).unwrap();
/// assert_eq!(s.points.len(), 500);
/// assert_eq!((s.curves.len(), s.junctions.len(), s.crossings.len()), (2, 1, 0));
/// ```
pub fn network2(kind: Network, params: &GenerateParams) -> Result<NetworkSynthetic<2>> {
    generate(kind, params, |p| p)
}

/// A space network: `params.points` points uniform by volume in the union of the tubes of
/// radius r around the curves of `kind`, lifted off the plane (see the [module docs](self)).
///
/// # Algorithm
/// As [`network2`], with the offset uniform on the disc of radius r in the normal plane,
/// accepted with probability `(1 − ⟨offset, k⟩)/(1 + κ r)`, pieces drawn ∝ `∫ r² ds`.
///
/// # Errors
/// As [`network2`].
///
/// # Examples
/// ```
/// use cloudcurve::generate::{network3, GenerateParams, Network};
/// let s = network3(Network::FigureEight, &GenerateParams::new().with_points(500)).unwrap();
/// assert_eq!((s.curves.len(), s.crossings.len()), (1, 1));
/// assert!(s.curves[0].closed);
/// ```
pub fn network3(kind: Network, params: &GenerateParams) -> Result<NetworkSynthetic<3>> {
    generate(kind, params, lift)
}

fn generate<const D: usize>(
    kind: Network,
    params: &GenerateParams,
    embed: fn(Point<2>) -> Point<D>,
) -> Result<NetworkSynthetic<D>> {
    let profile = params.profile(kind.default_half_thickness())?;
    let planar = kind.planar();
    let factor = params.scale;
    let place = move |p: Point<2>| embed(scale(&p, factor));
    let mut paths = Vec::new();
    let mut piece_ranges = Vec::new();
    for (c, curve) in planar.curves.into_iter().enumerate() {
        let f = curve.f;
        let path = Path::new(
            Box::new(move |t| place(f(t))) as Box<dyn Fn(Real) -> Point<D>>,
            curve.range,
            curve.closed,
        );
        for &range in &curve.pieces {
            piece_ranges.push((c, range, curve.closed && curve.pieces.len() == 1));
        }
        paths.push(path);
    }
    let junctions: Vec<Point<D>> = planar.junctions.into_iter().map(place).collect();
    let crossings: Vec<Point<D>> = planar.crossings.into_iter().map(place).collect();
    let nodes: Vec<Point<D>> = junctions.iter().chain(&crossings).copied().collect();
    check_clearance(&paths, &profile, &nodes, profile.mean())?;

    let power = (D - 1) as i32;
    let mut pieces = Vec::with_capacity(piece_ranges.len());
    for (c, (s0, s1), closed) in piece_ranges {
        let path = &paths[c];
        let count = if closed {
            TRUTH_INTERVALS
        } else {
            TRUTH_INTERVALS + 1
        };
        let sig: Vec<Real> = (0..count)
            .map(|k| s0 + (s1 - s0) * k as Real / TRUTH_INTERVALS as Real)
            .collect();
        let vertices: Vec<Point<D>> = sig.iter().map(|&s| path.at_sigma(s)).collect();
        let radii: Vec<Real> = sig.iter().map(|&s| profile.at(s)).collect();
        // ∫ r^(D−1) ds over the piece (midpoint rule on the table of σ).
        let steps = 2048;
        let weight = (0..steps)
            .map(|k| profile.at(s0 + (s1 - s0) * (k as Real + 0.5) / steps as Real))
            .map(|r| r.powi(power))
            .sum::<Real>()
            * (s1 - s0)
            * path.length
            / steps as Real;
        let index = NeighbourIndex::new(&vertices)?;
        pieces.push(Piece {
            curve: c,
            sigma: (s0, s1),
            closed,
            vertices,
            radii,
            index,
            weight,
        });
    }
    let total: Real = pieces.iter().map(|p| p.weight).sum();
    let r_bound = profile.max().powi(power);
    let mut rng = Rng::new(params.seed);
    let mut points = Vec::with_capacity(params.points);
    while points.len() < params.points {
        // The piece, ∝ its weight.
        let mut u = rng.uniform() * total;
        let mut which = pieces.len() - 1;
        for (i, p) in pieces.iter().enumerate() {
            if u < p.weight {
                which = i;
                break;
            }
            u -= p.weight;
        }
        let piece = &pieces[which];
        let path = &paths[piece.curve];
        // Arc length ∝ r^(D−1).
        let s = loop {
            let s = rng.range(piece.sigma.0, piece.sigma.1);
            if rng.uniform() * r_bound < profile.at(s).powi(power) {
                break s;
            }
        };
        let r = profile.at(s);
        let (p, t, k) = path.frame(path.theta_at_sigma(s));
        let kappa = norm(&k);
        let q = loop {
            // A uniform direction in the normal plane, a radius uniform by (D−1)-volume.
            let g: Point<D> = std::array::from_fn(|_| rng.normal());
            let g = add_scaled(&g, &t, -dot(&g, &t));
            let l = norm(&g);
            if l <= 1e-12 {
                continue;
            }
            let rho = r * rng.uniform().powf(1.0 / (D - 1) as Real);
            let offset = scale(&g, rho / l);
            if rng.uniform() * (1.0 + kappa * r) < 1.0 - dot(&offset, &k) {
                break add_scaled(&p, &offset, 1.0);
            }
        };
        if pieces[..which].iter().any(|earlier| earlier.contains(&q)) {
            continue;
        }
        points.push(q);
    }
    rng.shuffle(&mut points);
    let curves = paths
        .iter()
        .map(|path| TrueCurve {
            polyline: path.even(TRUTH_INTERVALS).0,
            closed: path.closed,
        })
        .collect();
    Ok(NetworkSynthetic {
        name: kind.name().to_string(),
        points,
        curves,
        junctions,
        crossings,
        mean_half_thickness: profile.mean(),
        max_half_thickness: profile.max(),
    })
}

/// Refuses a thickness for which a curve is shorter than 15 mean half-thicknesses, a band
/// folds (`r·κ ≥ 0.5`) or two curves (or far-apart parts of one) come within `3 × (r₁ + r₂)`
/// of each other further than `6 × (r₁ + r₂)` from every junction and crossing.
fn check_clearance<const D: usize>(
    paths: &[Path<D>],
    profile: &Profile,
    nodes: &[Point<D>],
    value: Real,
) -> Result<()> {
    struct Vertex<const D: usize> {
        curve: usize,
        sigma: Real,
        p: Point<D>,
        r: Real,
    }
    let mut all = Vec::new();
    for (c, path) in paths.iter().enumerate() {
        if path.length < MIN_LENGTH_FACTOR * profile.mean() {
            return Err(invalid(
                "half_thickness",
                value,
                &format!(
                    "curve {c} of length {:.3} would be shorter than {MIN_LENGTH_FACTOR} \
                     half-thicknesses",
                    path.length
                ),
            ));
        }
        let (pts, sig) = path.even(CLEARANCE_INTERVALS);
        for (p, s) in pts.into_iter().zip(sig) {
            let r = profile.at(s);
            let (_, _, k) = path.frame(path.theta_at_sigma(s));
            let rk = r * norm(&k);
            if rk >= MAX_R_KAPPA {
                return Err(invalid(
                    "half_thickness",
                    value,
                    &format!(
                        "the band would fold: half-thickness × curvature = {rk:.3} ≥ \
                         {MAX_R_KAPPA} on curve {c} at arc-length fraction {s:.3}"
                    ),
                ));
            }
            all.push(Vertex {
                curve: c,
                sigma: s,
                p,
                r,
            });
        }
    }
    for (i, a) in all.iter().enumerate() {
        for b in &all[i + 1..] {
            let d = dist(&a.p, &b.p);
            let need = CLEARANCE_FACTOR * (a.r + b.r);
            if d > need {
                continue;
            }
            if a.curve == b.curve {
                let path = &paths[a.curve];
                let mut arc = (b.sigma - a.sigma).abs() * path.length;
                if path.closed {
                    arc = arc.min(path.length - arc);
                }
                if arc <= 2.0 * d {
                    continue; // neighbouring points of one arm
                }
            }
            let exempt = NODE_EXEMPTION_FACTOR * (a.r + b.r);
            if nodes
                .iter()
                .any(|n| dist(n, &a.p) <= exempt && dist(n, &b.p) <= exempt)
            {
                continue;
            }
            return Err(invalid(
                "half_thickness",
                value,
                &format!(
                    "bands would come too close: curve {} at fraction {:.3} and curve {} at \
                     fraction {:.3} are {d:.3} apart, less than {CLEARANCE_FACTOR} × the sum of \
                     their half-thicknesses ({need:.3})",
                    a.curve, a.sigma, b.curve, b.sigma
                ),
            ));
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests;
