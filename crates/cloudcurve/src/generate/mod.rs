//! Seeded synthetic clouds with a known centre curve, for tests, benchmarks and the metrics of
//! docs/METHOD.md §5.
//!
//! The sampling follows the paper's experiments (Lee 2000, §5, last paragraph):
//!
//! * **2D** ([`curve2`]): points uniform *by area* in the band between the offset curves
//!   `C(t) ± N(t) r(t)`;
//! * **3D** ([`tube3`]): points uniform *by volume* inside the swept tube
//!   `S(u, v) = C(u) + F(u) r(u) U(v)`, with a rotation-minimising frame `F` in place of the
//!   paper's Frenet frame (the volume element does not depend on the frame);
//! * **pipe surfaces** ([`pipe_surface`], paper §6, Fig. 17): points uniform by area *on* a
//!   constant-radius pipe, perturbed along the normal, with unit normals;
//! * **outlines with sharp corners** ([`outline::outline2`]): polygons, a star, an L, a
//!   zig-zag, a D and a rounded rectangle, in a uniform band or with Gaussian noise, with their
//!   corners;
//! * **kinematic surfaces** ([`kinematic::kinematic_surface`]): surfaces of revolution and
//!   helical surfaces with known axis, pitch and profile, for `revolve` (the paper's Fig. 1);
//! * **sparse, noisy sketches** ([`sketch::sketch2`]): a circle, an ellipse, a blob, an arc,
//!   an S, a sine and a fish with a forked tail, for clouds of a few hundred points whose noise
//!   band is a sizeable share of the length.
//!
//! Every generator returns a [`Synthetic`]: the points in a seeded shuffled order, the true
//! centre as a dense arc-length-even polyline, the closed flag and the thickness figures the
//! metrics divide by. The same parameters give the same bytes on every platform and release,
//! because all randomness comes from [`crate::rng::Rng`].
//!
//! # Shapes and defaults
//!
//! | shape | curve | extent | default mean half-thickness |
//! |---|---|---|---|
//! | `sine` | y = sin(2πx/5), x ∈ [−5, 5] (two periods), open | 10 × 2 | 0.2 |
//! | `spiral` | Archimedean ρ = 1.5 + 0.32θ, θ ∈ [0, 3.5π] (1.75 turns), open | ≈ 8.1 × 9.0 | 0.2 |
//! | `arc` | circle of radius 5, θ ∈ [−45°, 225°] (¾ turn), open | 10 × 8.5 | 0.3 |
//! | `ellipse` | semi-axes 5 and 3, closed | 10 × 6 | 0.3 |
//! | `helix` | radius 3, pitch 4, 2.5 turns, open | 6 × 6 × 10 | 0.3 |
//! | `trefoil` | 2·(sin t + 2 sin 2t, cos t − 2 cos 2t, −sin 3t), closed | ≈ 10.9 × 10.1 × 4 | 0.2 |
//! | `spiral3` | conical ρ = 1.5 + 3.5θ/4π, z = 6θ/4π, θ ∈ [0, 4π] (2 turns), open | ≈ 9.1 × 8.3 × 6 | 0.3 |
//!
//! # Thickness never folds
//!
//! Every generator refuses (with [`Error::InvalidParameter`]) a thickness for which the band or
//! tube could overlap itself: `r·κ < 0.5` everywhere, and any two parts of the centre that are
//! far apart along the curve (arc longer than twice their distance) must lie more than
//! 3 × (r₁ + r₂) apart — the gap between the spiral's arms, between the helix's turns and
//! between the trefoil's strands. The defaults pass with constant thickness and with
//! `Thickness::Varying { ratio: 3.0 }`. With constant thickness (scale 1) these accept a
//! mean half-thickness of 0.3 but not 0.35 for `sine` and `spiral`, 0.8 but not 1 for
//! `ellipse`, 0.6 but not 0.8 for `helix`, 0.4 but not 0.5 for `trefoil`, 0.5 but not 0.6 for
//! `spiral3`, and at least 1 for `arc`.

pub mod kinematic;
pub mod network;
pub mod outline;
mod shapes;
pub mod sketch;
mod spine;
#[cfg(test)]
mod tests;

use std::fmt;
use std::str::FromStr;

use crate::error::{Error, Result};
use crate::point::{add_scaled, dot, norm, scale, Point, Real};
use crate::rng::Rng;
pub use network::{network2, network3, Network, NetworkSynthetic, TrueCurve};
use spine::{check_non_overlap, rejection_bound, Frames, Profile, Spine};

/// A planar centre curve for [`curve2`]. See the [module docs](self) for the geometry.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Shape2 {
    /// Two periods of a sine wave of amplitude 1 over x ∈ [−5, 5]; open.
    Sine,
    /// 1.75 turns of the Archimedean spiral ρ = 1.5 + 0.32θ (arms ≈ 2.0 apart); open.
    Spiral,
    /// Three quarters of a circle of radius 5; open.
    Arc,
    /// Ellipse with semi-axes 5 and 3; closed.
    Ellipse,
}

impl Shape2 {
    /// Every planar shape, in declaration order.
    pub const ALL: [Shape2; 4] = [Shape2::Sine, Shape2::Spiral, Shape2::Arc, Shape2::Ellipse];

    /// The name [`FromStr`] accepts (`"sine"`, `"spiral"`, `"arc"`, `"ellipse"`).
    pub fn name(self) -> &'static str {
        match self {
            Shape2::Sine => "sine",
            Shape2::Spiral => "spiral",
            Shape2::Arc => "arc",
            Shape2::Ellipse => "ellipse",
        }
    }

    /// Whether the centre curve is closed.
    pub fn closed(self) -> bool {
        matches!(self, Shape2::Ellipse)
    }

    /// The default mean half-thickness at `scale = 1`.
    pub fn default_half_thickness(self) -> Real {
        match self {
            Shape2::Sine | Shape2::Spiral => 0.2,
            Shape2::Arc | Shape2::Ellipse => 0.3,
        }
    }

    fn spine(self, scale: Real) -> Spine<2> {
        let (jet, range): (fn(Real) -> spine::Jet<2>, _) = match self {
            Shape2::Sine => (shapes::sine, shapes::SINE_RANGE),
            Shape2::Spiral => (shapes::spiral, shapes::SPIRAL_RANGE),
            Shape2::Arc => (shapes::arc, shapes::ARC_RANGE),
            Shape2::Ellipse => (shapes::ellipse, shapes::ELLIPSE_RANGE),
        };
        Spine::new(jet, range, self.closed(), scale)
    }
}

/// A space curve for [`tube3`] and [`pipe_surface`]. See the [module docs](self).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Shape3 {
    /// 2.5 turns of a helix of radius 3 and pitch 4 (height 10); open.
    Helix,
    /// The trefoil knot scaled by 2; closed.
    Trefoil,
    /// Two turns of a conical spiral, radius 1.5 → 5, height 6; open.
    Spiral3,
}

impl Shape3 {
    /// Every space shape, in declaration order.
    pub const ALL: [Shape3; 3] = [Shape3::Helix, Shape3::Trefoil, Shape3::Spiral3];

    /// The name [`FromStr`] accepts (`"helix"`, `"trefoil"`, `"spiral3"`).
    pub fn name(self) -> &'static str {
        match self {
            Shape3::Helix => "helix",
            Shape3::Trefoil => "trefoil",
            Shape3::Spiral3 => "spiral3",
        }
    }

    /// Whether the centre curve is closed.
    pub fn closed(self) -> bool {
        matches!(self, Shape3::Trefoil)
    }

    /// The default mean tube radius at `scale = 1`.
    pub fn default_half_thickness(self) -> Real {
        match self {
            Shape3::Helix | Shape3::Spiral3 => 0.3,
            Shape3::Trefoil => 0.2,
        }
    }

    fn spine(self, scale: Real) -> Spine<3> {
        let (jet, range): (fn(Real) -> spine::Jet<3>, _) = match self {
            Shape3::Helix => (shapes::helix, shapes::HELIX_RANGE),
            Shape3::Trefoil => (shapes::trefoil, shapes::TREFOIL_RANGE),
            Shape3::Spiral3 => (shapes::spiral3, shapes::SPIRAL3_RANGE),
        };
        Spine::new(jet, range, self.closed(), scale)
    }
}

fn unknown_shape(s: &str, all: &[&str]) -> Error {
    Error::InvalidParameter {
        name: "shape",
        value: s.to_string(),
        reason: format!("unknown shape; expected one of: {}", all.join(", ")),
    }
}

impl FromStr for Shape2 {
    type Err = Error;

    /// Parses a shape name, ignoring ASCII case.
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] named `shape`, listing the valid names.
    fn from_str(s: &str) -> Result<Self> {
        Shape2::ALL
            .into_iter()
            .find(|k| k.name().eq_ignore_ascii_case(s.trim()))
            .ok_or_else(|| unknown_shape(s, &Shape2::ALL.map(Shape2::name)))
    }
}

impl FromStr for Shape3 {
    type Err = Error;

    /// Parses a shape name, ignoring ASCII case.
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] named `shape`, listing the valid names.
    fn from_str(s: &str) -> Result<Self> {
        Shape3::ALL
            .into_iter()
            .find(|k| k.name().eq_ignore_ascii_case(s.trim()))
            .ok_or_else(|| unknown_shape(s, &Shape3::ALL.map(Shape3::name)))
    }
}

impl fmt::Display for Shape2 {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

impl fmt::Display for Shape3 {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

/// How the half-thickness r varies along the curve.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub enum Thickness {
    /// The same r everywhere.
    #[default]
    Constant,
    /// `r(σ) = r_min (1 + (ratio − 1)(1 − cos 2πσ)/2)` over the arc-length fraction σ ∈ [0, 1]:
    /// smooth, periodic on closed curves, thinnest at the ends and thickest at mid-length on
    /// open ones. `r_max / r_min = ratio` exactly (paper §5: "r(t) is a variable radius";
    /// Fig. 3(d), 15).
    Varying {
        /// `max r / min r`, at least 1 (e.g. 3).
        ratio: Real,
    },
}

/// Parameters of [`curve2`] and [`tube3`].
///
/// Defaults: 2000 points, seed 0, constant thickness, the shape's default half-thickness,
/// scale 1.
#[derive(Debug, Clone, PartialEq)]
#[non_exhaustive]
pub struct GenerateParams {
    /// Number of points (≥ 1).
    pub points: usize,
    /// Seed of the only random stream.
    pub seed: u64,
    /// How the half-thickness varies.
    pub thickness: Thickness,
    /// Mean half-thickness over arc length, in output units (after `scale`); `None` for the
    /// shape's default times `scale`.
    pub half_thickness: Option<Real>,
    /// Uniform scale of the whole shape (> 0).
    pub scale: Real,
}

impl Default for GenerateParams {
    fn default() -> Self {
        GenerateParams {
            points: 2000,
            seed: 0,
            thickness: Thickness::Constant,
            half_thickness: None,
            scale: 1.0,
        }
    }
}

impl GenerateParams {
    /// The defaults.
    pub fn new() -> Self {
        Self::default()
    }

    /// Sets the number of points.
    pub fn with_points(mut self, points: usize) -> Self {
        self.points = points;
        self
    }

    /// Sets the seed.
    pub fn with_seed(mut self, seed: u64) -> Self {
        self.seed = seed;
        self
    }

    /// Sets the thickness profile.
    pub fn with_thickness(mut self, thickness: Thickness) -> Self {
        self.thickness = thickness;
        self
    }

    /// Sets the mean half-thickness (output units).
    pub fn with_half_thickness(mut self, half_thickness: Real) -> Self {
        self.half_thickness = Some(half_thickness);
        self
    }

    /// Sets the scale.
    pub fn with_scale(mut self, scale: Real) -> Self {
        self.scale = scale;
        self
    }

    /// Checks the parameters and resolves the thickness profile for a shape whose default
    /// half-thickness at scale 1 is `default`.
    fn profile(&self, default: Real) -> Result<Profile> {
        check_points(self.points)?;
        if !(self.scale.is_finite() && self.scale > 0.0) {
            return Err(invalid("scale", self.scale, "must be finite and > 0"));
        }
        let mean = self.half_thickness.unwrap_or(default * self.scale);
        if !(mean.is_finite() && mean > 0.0) {
            return Err(invalid("half_thickness", mean, "must be finite and > 0"));
        }
        let ratio = match self.thickness {
            Thickness::Constant => 1.0,
            Thickness::Varying { ratio } => {
                if !(ratio.is_finite() && ratio >= 1.0) {
                    return Err(invalid("ratio", ratio, "must be finite and ≥ 1"));
                }
                ratio
            }
        };
        Ok(Profile::with_mean(mean, ratio))
    }
}

fn invalid(name: &'static str, value: impl fmt::Display, reason: &str) -> Error {
    Error::InvalidParameter {
        name,
        value: value.to_string(),
        reason: reason.to_string(),
    }
}

fn check_points(points: usize) -> Result<()> {
    if points == 0 {
        return Err(invalid("points", points, "must be at least 1"));
    }
    Ok(())
}

/// A synthetic cloud with its known centre curve.
#[derive(Debug, Clone, PartialEq)]
pub struct Synthetic<const D: usize> {
    /// Shape name, as [`FromStr`] spells it (`"pipe-<shape>"` for [`pipe_surface`]).
    pub name: String,
    /// The cloud, in a seeded shuffled order.
    pub points: Vec<Point<D>>,
    /// The true centre curve as a polyline with vertices at equal arc-length steps (4097
    /// vertices when open; 4096 when closed, the closing segment implied, the first vertex not
    /// repeated).
    pub centre: Vec<Point<D>>,
    /// Whether the centre is a closed curve.
    pub closed: bool,
    /// Mean of the half-thickness r over arc length (exact for the profile; for a pipe surface
    /// the pipe radius).
    pub mean_half_thickness: Real,
    /// Largest half-thickness: no point lies further than this from the centre curve (for a
    /// pipe surface, `radius · (1 + 4·perturbation)`).
    pub max_half_thickness: Real,
    /// Unit normals, one per point (pipe surfaces only).
    pub normals: Option<Vec<Point<D>>>,
}

/// θ with density ∝ `weight(θ)` on the spine's range, by rejection against `bound`.
fn sample_theta<const D: usize>(
    spine: &Spine<D>,
    rng: &mut Rng,
    bound: Real,
    weight: &impl Fn(Real) -> Real,
) -> Real {
    let (a, b) = spine.range();
    loop {
        let theta = rng.range(a, b);
        if rng.uniform() * bound < weight(theta) {
            return theta;
        }
    }
}

/// `count` items drawn by `draw(rng, θ)` at θ with density ∝ `weight(θ)` on the spine's range,
/// one generator seeded by `seed` serving both, then shuffled with the same generator.
fn draw_shuffled<T, const D: usize>(
    spine: &Spine<D>,
    count: usize,
    seed: u64,
    weight: impl Fn(Real) -> Real,
    mut draw: impl FnMut(&mut Rng, Real) -> T,
) -> Vec<T> {
    let bound = rejection_bound(spine, &weight);
    let mut rng = Rng::new(seed);
    let mut items = Vec::with_capacity(count);
    while items.len() < count {
        let theta = sample_theta(spine, &mut rng, bound, &weight);
        items.push(draw(&mut rng, theta));
    }
    rng.shuffle(&mut items);
    items
}

/// The band or tube cloud `points` of the shape `name` around `spine`, with the thickness
/// figures of `profile`.
fn filled_synthetic<const D: usize>(
    name: &str,
    points: Vec<Point<D>>,
    spine: &Spine<D>,
    profile: &Profile,
) -> Synthetic<D> {
    Synthetic {
        name: name.to_string(),
        points,
        centre: spine.centre(),
        closed: spine.closed(),
        mean_half_thickness: profile.mean(),
        max_half_thickness: profile.max(),
        normals: None,
    }
}

/// A planar cloud: `params.points` points uniform by area in the band between the offset
/// curves `C(t) ± N(t) r(t)` of `shape` (paper §5, last paragraph).
///
/// # Algorithm
/// With N the left unit normal and κ the signed curvature, the band `C(t) + s N(t)`,
/// `|s| ≤ r(t)`, has area element `|C'(t)| (1 − κ(t) s) dt ds`. Its marginal in t is
/// `2 r(t) |C'(t)|` (the κ term integrates to zero), so t is drawn by rejection against the
/// maximum of `|C'| r` over a 2¹⁵-interval table, then s uniform on `[−r, r]` accepted with
/// probability `(1 − κ s)/(1 + |κ| r)`. Exact for the chosen bound; no binning. The points are
/// then shuffled with the same generator. O(points) after an O(2¹⁵ + 1500²) set-up, which
/// includes the non-overlap check.
///
/// # Errors
/// [`Error::InvalidParameter`] for `points == 0` (`points`), a non-positive or non-finite
/// `half_thickness` or `scale`, `ratio < 1` (`ratio`), and a half-thickness for which the band
/// could overlap itself (`half_thickness`; see the [module docs](self)).
///
/// # Examples
/// ```
/// use cloudcurve::generate::{curve2, GenerateParams, Shape2};
/// let s = curve2(Shape2::Spiral, &GenerateParams::new().with_points(500).with_seed(3)).unwrap();
/// assert_eq!(s.points.len(), 500);
/// assert!(!s.closed && s.centre.len() >= 4000);
/// assert_eq!(s.mean_half_thickness, 0.2);
/// ```
pub fn curve2(shape: Shape2, params: &GenerateParams) -> Result<Synthetic<2>> {
    let profile = params.profile(shape.default_half_thickness())?;
    let spine = shape.spine(params.scale);
    check_non_overlap(&spine, &profile, "half_thickness", profile.mean())?;
    let r_at = |theta: Real| profile.at(spine.sigma_at(theta));
    let weight = |theta: Real| spine.jet(theta).speed() * r_at(theta);
    let points = draw_shuffled(&spine, params.points, params.seed, weight, |rng, theta| {
        let j = spine.jet(theta);
        let speed = j.speed();
        let t = scale(&j.d1, 1.0 / speed);
        let n = [-t[1], t[0]];
        let kappa = (j.d1[0] * j.d2[1] - j.d1[1] * j.d2[0]) / (speed * speed * speed);
        let r = r_at(theta);
        loop {
            let s = rng.range(-r, r);
            if rng.uniform() * (1.0 + kappa.abs() * r) < 1.0 - kappa * s {
                break add_scaled(&j.p, &n, s);
            }
        }
    });
    Ok(filled_synthetic(shape.name(), points, &spine, &profile))
}

/// A space cloud: `params.points` points uniform by volume inside the tube of radius r(u)
/// around `shape` (paper §5, last paragraph: the inside of `S(u, v) = C(u) + F(u) r(u) U(v)`).
///
/// # Algorithm
/// In cross-section polar coordinates (ρ, φ) about a rotation-minimising frame (double
/// reflection, Wang et al. 2008), the volume element is `|C'| ρ (1 − ρ ⟨U(φ), k⟩) du dρ dφ`
/// with k the curvature vector (|k| = κ), for any frame. The marginal in u is `π r² |C'|`, drawn
/// by rejection against a 2¹⁵-interval table; then (ρ, φ) uniform on the disc and accepted with
/// probability `(1 − ρ ⟨U, k⟩)/(1 + κ r)`. Shuffled at the end.
///
/// # Errors
/// As [`curve2`].
///
/// # Examples
/// ```
/// use cloudcurve::generate::{tube3, GenerateParams, Shape3, Thickness};
/// let p = GenerateParams::new().with_points(300).with_thickness(Thickness::Varying { ratio: 3.0 });
/// let s = tube3(Shape3::Trefoil, &p).unwrap();
/// assert!(s.closed);
/// assert!((s.max_half_thickness - 0.3).abs() < 1e-12);
/// ```
pub fn tube3(shape: Shape3, params: &GenerateParams) -> Result<Synthetic<3>> {
    let profile = params.profile(shape.default_half_thickness())?;
    let spine = shape.spine(params.scale);
    check_non_overlap(&spine, &profile, "half_thickness", profile.mean())?;
    let frames = Frames::new(&spine);
    let r_at = |theta: Real| profile.at(spine.sigma_at(theta));
    let weight = |theta: Real| {
        let r = r_at(theta);
        spine.jet(theta).speed() * r * r
    };
    let points = draw_shuffled(&spine, params.points, params.seed, weight, |rng, theta| {
        let j = spine.jet(theta);
        let k = j.curvature_vector();
        let kappa = norm(&k);
        let [_, n, b] = frames.at(&spine, theta, &j);
        let r = r_at(theta);
        loop {
            let rho = r * rng.uniform().sqrt();
            let (sin, cos) = rng.range(0.0, std::f64::consts::TAU).sin_cos();
            let u = add_scaled(&scale(&n, cos), &b, sin);
            if rng.uniform() * (1.0 + kappa * r) < 1.0 - rho * dot(&u, &k) {
                break add_scaled(&j.p, &u, rho);
            }
        }
    });
    Ok(filled_synthetic(shape.name(), points, &spine, &profile))
}

/// Largest |g| of the truncated normal deviate that perturbs pipe-surface points.
const PIPE_PERTURBATION_SIGMAS: Real = 4.0;

/// Points with unit normals on the pipe surface `S(u, v) = C(u) + r (cos v N(u) + sin v B(u))`
/// around `shape` at `scale = 1` (paper §6, Fig. 17), with (N, B) a rotation-minimising frame.
///
/// Each point is `C + r (1 + perturbation · g) U` with g a standard normal deviate truncated to
/// |g| ≤ 4 (redrawn beyond), U the exact outward unit normal; its normal is U plus
/// `perturbation · (g₁, g₂, g₃)`, renormalised — exact when `perturbation` is 0. With
/// `random_normal_signs` each normal is flipped with probability ½ (unoriented normals).
/// `mean_half_thickness` is `radius`, `max_half_thickness` is `radius · (1 + 4·perturbation)`.
///
/// # Algorithm
/// The area element is `|C'| r (1 − r ⟨U(v), k⟩) du dv`; u is drawn ∝ |C'| by rejection, v
/// uniform and accepted with probability `(1 − r ⟨U, k⟩)/(1 + κ r)`. Points and normals are
/// shuffled together at the end. On the closed trefoil the frame has a seam where it fails to
/// close (holonomy); the surface and the distribution do not depend on it.
///
/// # Errors
/// [`Error::InvalidParameter`] for `points == 0`, a non-positive or non-finite `radius`, a
/// `perturbation` outside `[0, 0.25)` and a radius for which the pipe could overlap itself
/// (`radius`: r·κ < 0.5 and far-apart parts more than 3 × 2r apart).
///
/// # Examples
/// ```
/// use cloudcurve::generate::{pipe_surface, Shape3};
/// let s = pipe_surface(Shape3::Helix, 1000, 0.5, 0.0, false, 7).unwrap();
/// assert_eq!(s.normals.as_ref().unwrap().len(), 1000);
/// assert_eq!(s.mean_half_thickness, 0.5);
/// ```
pub fn pipe_surface(
    shape: Shape3,
    points: usize,
    radius: Real,
    perturbation: Real,
    random_normal_signs: bool,
    seed: u64,
) -> Result<Synthetic<3>> {
    check_points(points)?;
    if !(radius.is_finite() && radius > 0.0) {
        return Err(invalid("radius", radius, "must be finite and > 0"));
    }
    if !(perturbation.is_finite() && (0.0..0.25).contains(&perturbation)) {
        return Err(invalid(
            "perturbation",
            perturbation,
            "must be in [0, 0.25) (a fraction of the radius)",
        ));
    }
    let spine = shape.spine(1.0);
    let profile = Profile::with_mean(radius, 1.0);
    check_non_overlap(&spine, &profile, "radius", radius)?;
    let frames = Frames::new(&spine);
    let weight = |theta: Real| spine.jet(theta).speed();
    let cloud = draw_shuffled(&spine, points, seed, weight, |rng, theta| {
        let j = spine.jet(theta);
        let k = j.curvature_vector();
        let kappa = norm(&k);
        let [_, n, b] = frames.at(&spine, theta, &j);
        let u = loop {
            let (sin, cos) = rng.range(0.0, std::f64::consts::TAU).sin_cos();
            let u = add_scaled(&scale(&n, cos), &b, sin);
            if rng.uniform() * (1.0 + kappa * radius) < 1.0 - radius * dot(&u, &k) {
                break u;
            }
        };
        let g = loop {
            let g = rng.normal();
            if g.abs() <= PIPE_PERTURBATION_SIGMAS {
                break g;
            }
        };
        let p = add_scaled(&j.p, &u, radius * (1.0 + perturbation * g));
        let tilt = [rng.normal(), rng.normal(), rng.normal()];
        let mut normal = crate::point::normalize(&add_scaled(&u, &tilt, perturbation)).unwrap_or(u);
        if random_normal_signs && rng.uniform() < 0.5 {
            normal = scale(&normal, -1.0);
        }
        (p, normal)
    });
    let (points, normals) = cloud.into_iter().unzip();
    Ok(Synthetic {
        name: format!("pipe-{}", shape.name()),
        points,
        centre: spine.centre(),
        closed: spine.closed(),
        mean_half_thickness: radius,
        max_half_thickness: radius * (1.0 + PIPE_PERTURBATION_SIGMAS * perturbation),
        normals: Some(normals),
    })
}

impl<const D: usize> Synthetic<D> {
    /// Adds `round(fraction × points)` outliers drawn uniformly over the cloud's bounding box
    /// (issue tests of outlier rejection: "2% of points scattered uniformly over the bounding
    /// box") and shuffles them in with a generator seeded by `seed`. Returns how many were
    /// added. The centre curve and thickness figures are unchanged; [`Synthetic::normals`] of a
    /// pipe surface gets a random unit normal for each outlier.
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
        let Some(bbox) = crate::point::Aabb::of(&self.points) else {
            return Ok(0);
        };
        let count = (fraction * self.points.len() as Real).round() as usize;
        let mut rng = Rng::new(seed ^ 0x6f75_746c_6965_7273);
        for _ in 0..count {
            let p: Point<D> = std::array::from_fn(|k| rng.range(bbox.min[k], bbox.max[k]));
            self.points.push(p);
            if let Some(normals) = self.normals.as_mut() {
                let mut v: Point<D> = std::array::from_fn(|_| rng.normal());
                let l = norm(&v).max(Real::MIN_POSITIVE);
                v = scale(&v, 1.0 / l);
                normals.push(v);
            }
        }
        // One permutation for points and normals alike.
        let mut order: Vec<usize> = (0..self.points.len()).collect();
        rng.shuffle(&mut order);
        self.points = order.iter().map(|&i| self.points[i]).collect();
        if let Some(normals) = self.normals.as_mut() {
            *normals = order.iter().map(|&i| normals[i]).collect();
        }
        Ok(count)
    }
}
