//! Kinematic surfaces with a known axis, pitch and profile (the paper's Fig. 1): surfaces of
//! revolution and helical surfaces, sampled uniformly by area, with noisy positions and
//! normals of random sign, placed at a random position and direction.
//!
//! A profile `(ρ(s), ζ(s))` in the half-plane through the axis is swept by the screw motion of
//! pitch `p`: `X(θ, s) = ρ(s) (cos θ e₁ + sin θ e₂) + (ζ(s) + p θ) a` (pitch 0: a surface of
//! revolution), then rotated and translated as a whole.
//!
//! | shape | kind | profile (size 1: height about 1) | closed |
//! |---|---|---|---|
//! | `vase` | revolution | ρ = 0.22 + 0.14 sin πz − 0.12 exp(−((z − 0.78)/0.09)²), z ∈ [0, 1]: a neck | open, no bottom |
//! | `bottle` | revolution | base from the axis, rounded body to z = 0.6, shoulder, neck to the mouth at z = 1 | open, closed by the axis |
//! | `bowl` | revolution | a flat bottom from the axis to ρ = 0.2, a wall rising to the rim at (0.5, 0.35) | open, closed by the axis |
//! | `torus` | revolution | circle of radius 0.18 about (ρ, z) = (0.45, 0) | closed |
//! | `goblet` | revolution | a foot from the axis (rim 0.05 high), a thin stem (ρ ≈ 0.035, z from 0.12 to 0.42), a cup to the rim at z = 1 | open, closed by the axis |
//! | `screw` | helical, lead 0.18 | ρ = 0.25 + 0.03 sin(2πζ/0.18): one period of a rounded thread, swept over 5 turns | open (periodic) |
//! | `spring` | helical, lead 0.35 | circle of radius 0.1 about (0.4, 0): a coiled tube, 3 turns | closed |

use super::invalid;
use crate::error::Result;
use crate::pipe::frames::cross;
use crate::point::{add_scaled, dot, normalize, scale, Point, Real};
use crate::rng::Rng;
use std::f64::consts::{PI, TAU};

/// The surfaces of [`kinematic_surface`].
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum KinematicShape {
    /// A vase with a neck (revolution, open profile without a bottom).
    Vase,
    /// A bottle (revolution, profile from the axis at the base to the mouth).
    Bottle,
    /// A bowl with a flat bottom and steep sides (revolution, from the axis to the rim).
    Bowl,
    /// A torus (revolution, closed profile).
    Torus,
    /// A goblet with a thin stem (revolution, from the axis at the foot to the rim).
    Goblet,
    /// A screw thread (helical, one period of the thread as profile).
    Screw,
    /// A helical spring tube (helical, closed profile).
    Spring,
}

impl KinematicShape {
    /// Every shape, in the table's order.
    pub const ALL: [KinematicShape; 7] = [
        KinematicShape::Vase,
        KinematicShape::Bottle,
        KinematicShape::Bowl,
        KinematicShape::Torus,
        KinematicShape::Goblet,
        KinematicShape::Screw,
        KinematicShape::Spring,
    ];

    /// Lower-case name (`"vase"`, …).
    pub fn name(self) -> &'static str {
        match self {
            KinematicShape::Vase => "vase",
            KinematicShape::Bottle => "bottle",
            KinematicShape::Bowl => "bowl",
            KinematicShape::Torus => "torus",
            KinematicShape::Goblet => "goblet",
            KinematicShape::Screw => "screw",
            KinematicShape::Spring => "spring",
        }
    }

    /// The shape of a name, as [`KinematicShape::name`] spells it.
    pub fn from_name(name: &str) -> Option<Self> {
        Self::ALL.into_iter().find(|s| s.name() == name)
    }

    /// The pitch (translation per radian) at size 1: 0 for the surfaces of revolution.
    pub fn pitch(self) -> Real {
        match self {
            KinematicShape::Screw => 0.18 / TAU,
            KinematicShape::Spring => 0.35 / TAU,
            _ => 0.0,
        }
    }

    /// Whether the profile is a closed curve.
    pub fn closed(self) -> bool {
        matches!(self, KinematicShape::Torus | KinematicShape::Spring)
    }

    /// The swept angle of a full scan: one turn for a surface of revolution, the turns of the
    /// helical ones.
    fn turns(self) -> Real {
        match self {
            KinematicShape::Screw => 5.0,
            KinematicShape::Spring => 3.0,
            _ => 1.0,
        }
    }

    /// The profile as a dense polyline `(ρ, ζ)` (the last point repeats the first for a closed
    /// profile).
    fn polyline(self) -> Vec<Point<2>> {
        const N: usize = 4000;
        let sample =
            |f: &dyn Fn(Real) -> Point<2>| (0..=N).map(|i| f(i as Real / N as Real)).collect();
        match self {
            KinematicShape::Vase => sample(&|z| {
                let neck = (-((z - 0.78) / 0.09).powi(2)).exp();
                [0.22 + 0.14 * (PI * z).sin() - 0.12 * neck, z]
            }),
            KinematicShape::Torus => sample(&|s| {
                let (sin, cos) = (TAU * s).sin_cos();
                [0.45 + 0.18 * cos, 0.18 * sin]
            }),
            KinematicShape::Screw => sample(&|s| [0.25 + 0.03 * (TAU * s).sin(), 0.18 * s]),
            KinematicShape::Spring => sample(&|s| {
                let (sin, cos) = (TAU * s).sin_cos();
                [0.4 + 0.1 * cos, 0.1 * sin]
            }),
            KinematicShape::Bottle => {
                smooth(&[[0.0, 0.0], [0.3, 0.0], [0.3, 0.62], [0.1, 0.8], [0.1, 1.0]])
            }
            KinematicShape::Bowl => smooth(&[[0.0, 0.0], [0.2, 0.0], [0.42, 0.08], [0.5, 0.35]]),
            KinematicShape::Goblet => smooth(&[
                [0.0, 0.0],
                [0.28, 0.0],
                [0.28, 0.05],
                [0.035, 0.12],
                [0.035, 0.42],
                [0.3, 0.55],
                [0.34, 1.0],
            ]),
        }
    }
}

/// A polygon rounded by five rounds of Chaikin corner cutting (the end points kept), then
/// resampled to even arc length: a smooth profile through the polygon's end points.
fn smooth(polygon: &[Point<2>]) -> Vec<Point<2>> {
    let mut p = polygon.to_vec();
    for _ in 0..5 {
        let mut q = vec![p[0]];
        for w in p.windows(2) {
            q.push(crate::point::lerp(&w[0], &w[1], 0.25));
            q.push(crate::point::lerp(&w[0], &w[1], 0.75));
        }
        q.push(p[p.len() - 1]);
        p = q;
    }
    resample(&p, 4000)
}

fn resample(p: &[Point<2>], n: usize) -> Vec<Point<2>> {
    let mut s = vec![0.0];
    for w in p.windows(2) {
        s.push(s[s.len() - 1] + crate::point::dist(&w[0], &w[1]));
    }
    let total = s[s.len() - 1];
    let mut out = Vec::with_capacity(n + 1);
    let mut j = 0;
    for i in 0..=n {
        let t = total * i as Real / n as Real;
        while j + 2 < s.len() && s[j + 1] < t {
            j += 1;
        }
        let f = ((t - s[j]) / (s[j + 1] - s[j]).max(Real::MIN_POSITIVE)).clamp(0.0, 1.0);
        out.push(crate::point::lerp(&p[j], &p[j + 1], f));
    }
    out
}

/// A sampled kinematic surface with its truth.
#[derive(Debug, Clone, PartialEq)]
pub struct KinematicSynthetic {
    /// `"vase"`, …, with the coverage when partial (`"vase-120deg"`).
    pub name: String,
    /// Surface points, shuffled.
    pub points: Vec<Point<3>>,
    /// Their (noisy) unit normals, each of random sign when asked.
    pub normals: Vec<Point<3>>,
    /// A point of the true axis (the profile's `ζ = 0`).
    pub axis_point: Point<3>,
    /// The true axis direction (unit; the pitch is right-handed about it).
    pub axis_direction: Point<3>,
    /// The true reference direction: angle 0 of the sweep (unit, perpendicular to the axis).
    pub reference: Point<3>,
    /// The true pitch: translation along the axis per radian.
    pub pitch: Real,
    /// The true profile `(ρ, ζ)`, a dense polyline (scaled), in the half-plane of
    /// [`KinematicSynthetic::reference`].
    pub profile: Vec<Point<2>>,
    /// Whether the profile is closed.
    pub closed: bool,
    /// For a helical profile that spans one period (the screw): the period `2π|p|` along `ζ`.
    pub period: Option<Real>,
    /// The size: 1 × the scale.
    pub size: Real,
    /// Standard deviation of the position noise (per coordinate).
    pub noise: Real,
}

/// Parameters of [`kinematic_surface`] besides the shape.
#[derive(Debug, Clone, PartialEq)]
#[non_exhaustive]
pub struct KinematicParams {
    /// Number of points. Default 20,000.
    pub points: usize,
    /// Position noise: standard deviation per coordinate as a share of the size. Default 0.005.
    pub noise: Real,
    /// Normal noise: standard deviation (radians, per tangent direction). Default 0.02.
    pub normal_noise: Real,
    /// Swept angle covered by the scan, in degrees (≤ 360). Default 360.
    pub coverage_deg: Real,
    /// Flip each normal with probability ½. Default true.
    pub random_signs: bool,
    /// Size (the profile's height is about this). Default 1.
    pub scale: Real,
    /// Seed of every random draw, the placement included. Default 1.
    pub seed: u64,
}

impl Default for KinematicParams {
    fn default() -> Self {
        KinematicParams {
            points: 20_000,
            noise: 0.005,
            normal_noise: 0.02,
            coverage_deg: 360.0,
            random_signs: true,
            scale: 1.0,
            seed: 1,
        }
    }
}

impl KinematicParams {
    /// Sets [`points`](Self::points).
    pub fn with_points(mut self, points: usize) -> Self {
        self.points = points;
        self
    }
    /// Sets [`noise`](Self::noise).
    pub fn with_noise(mut self, noise: Real) -> Self {
        self.noise = noise;
        self
    }
    /// Sets [`normal_noise`](Self::normal_noise).
    pub fn with_normal_noise(mut self, normal_noise: Real) -> Self {
        self.normal_noise = normal_noise;
        self
    }
    /// Sets [`coverage_deg`](Self::coverage_deg).
    pub fn with_coverage_deg(mut self, coverage_deg: Real) -> Self {
        self.coverage_deg = coverage_deg;
        self
    }
    /// Sets [`random_signs`](Self::random_signs).
    pub fn with_random_signs(mut self, random_signs: bool) -> Self {
        self.random_signs = random_signs;
        self
    }
    /// Sets [`scale`](Self::scale).
    pub fn with_scale(mut self, scale: Real) -> Self {
        self.scale = scale;
        self
    }
    /// Sets [`seed`](Self::seed).
    pub fn with_seed(mut self, seed: u64) -> Self {
        self.seed = seed;
        self
    }
}

/// A random rotation (a uniform unit quaternion) as its three column vectors.
fn random_rotation(rng: &mut Rng) -> [Point<3>; 3] {
    let q = loop {
        let q = [rng.normal(), rng.normal(), rng.normal(), rng.normal()];
        let l = (q.iter().map(|x| x * x).sum::<Real>()).sqrt();
        if l > 1e-6 {
            break q.map(|x| x / l);
        }
    };
    let [w, x, y, z] = q;
    [
        [
            1.0 - 2.0 * (y * y + z * z),
            2.0 * (x * y + w * z),
            2.0 * (x * z - w * y),
        ],
        [
            2.0 * (x * y - w * z),
            1.0 - 2.0 * (x * x + z * z),
            2.0 * (y * z + w * x),
        ],
        [
            2.0 * (x * z + w * y),
            2.0 * (y * z - w * x),
            1.0 - 2.0 * (x * x + y * y),
        ],
    ]
}

/// Samples a kinematic surface (module docs): points uniform by area over the swept angles
/// of the coverage, each moved by Gaussian noise (`noise × size` per coordinate), unit
/// normals tilted by Gaussian noise (`normal_noise` radians per tangent direction) and, with
/// `random_signs`, flipped at random; then the whole is rotated and translated at random
/// (seeded).
///
/// # Errors
/// [`crate::Error::InvalidParameter`] for `points == 0`, a noise outside `[0, 0.1]`, a
/// normal noise outside `[0, 0.5]`, a coverage outside `(0, 360]` or a non-positive scale.
///
/// # Examples
/// ```
/// use cloudcurve::generate::kinematic::{kinematic_surface, KinematicParams, KinematicShape};
/// let s = kinematic_surface(KinematicShape::Vase, &KinematicParams::default().with_points(500)).unwrap();
/// assert_eq!(s.points.len(), 500);
/// assert_eq!(s.pitch, 0.0);
/// ```
pub fn kinematic_surface(
    shape: KinematicShape,
    params: &KinematicParams,
) -> Result<KinematicSynthetic> {
    super::check_points(params.points)?;
    if !(0.0..=0.1).contains(&params.noise) {
        return Err(invalid(
            "noise",
            params.noise,
            "must be in [0, 0.1] (a share of the size)",
        ));
    }
    if !(0.0..=0.5).contains(&params.normal_noise) {
        return Err(invalid(
            "normal-noise",
            params.normal_noise,
            "must be in [0, 0.5] radians",
        ));
    }
    if !(params.coverage_deg > 0.0 && params.coverage_deg <= 360.0) {
        return Err(invalid(
            "coverage",
            params.coverage_deg,
            "must be in (0, 360] degrees",
        ));
    }
    if !(params.scale.is_finite() && params.scale > 0.0) {
        return Err(invalid("scale", params.scale, "must be finite and > 0"));
    }
    let s = params.scale;
    let pitch = shape.pitch() * s;
    let profile: Vec<Point<2>> = shape.polyline().iter().map(|p| scale(p, s)).collect();
    let coverage = params.coverage_deg.to_radians();
    let sweep = TAU * shape.turns();
    // Arc length along the profile, and the largest area density ρ·|tangent| (plus the
    // helical term) for the rejection step.
    let mut arc = vec![0.0];
    for w in profile.windows(2) {
        arc.push(arc[arc.len() - 1] + crate::point::dist(&w[0], &w[1]));
    }
    let length = arc[arc.len() - 1];
    let density = |rho: Real| (rho * rho + pitch * pitch).sqrt();
    let max_density = profile.iter().map(|p| density(p[0])).fold(0.0, Real::max);
    let mut rng = Rng::new(params.seed ^ 0x6b69_6e65_6d61_7469);
    let rotation = random_rotation(&mut rng);
    let translation: Point<3> = std::array::from_fn(|_| rng.range(-3.0, 3.0) * s);
    let place = |x: &Point<3>| -> Point<3> {
        let mut out = translation;
        for k in 0..3 {
            out = add_scaled(&out, &rotation[k], x[k]);
        }
        out
    };
    let turn = |x: &Point<3>| -> Point<3> {
        let mut out = [0.0; 3];
        for k in 0..3 {
            out = add_scaled(&out, &rotation[k], x[k]);
        }
        out
    };
    let mut points = Vec::with_capacity(params.points);
    let mut normals = Vec::with_capacity(params.points);
    let mut j = 0usize;
    while points.len() < params.points {
        let theta = rng.range(0.0, sweep);
        if theta.rem_euclid(TAU) >= coverage {
            continue;
        }
        let t = rng.range(0.0, length);
        j = j.min(arc.len() - 2);
        while j > 0 && arc[j] > t {
            j -= 1;
        }
        while j + 2 < arc.len() && arc[j + 1] < t {
            j += 1;
        }
        let seg = arc[j + 1] - arc[j];
        let f = ((t - arc[j]) / seg.max(Real::MIN_POSITIVE)).clamp(0.0, 1.0);
        let pr = crate::point::lerp(&profile[j], &profile[j + 1], f);
        if rng.uniform() * max_density > density(pr[0]) {
            continue;
        }
        let tangent =
            normalize(&crate::point::sub(&profile[j + 1], &profile[j])).unwrap_or([0.0, 1.0]);
        let (sin, cos) = theta.sin_cos();
        let radial = [cos, sin, 0.0];
        let around = [-sin, cos, 0.0];
        let x = [pr[0] * cos, pr[0] * sin, pr[1] + pitch * theta];
        // ∂X/∂θ = ρ e_θ + p a and ∂X/∂s = ρ' e_r + ζ' a.
        let d_theta = add_scaled(&scale(&around, pr[0]), &[0.0, 0.0, 1.0], pitch);
        let d_s = add_scaled(&scale(&radial, tangent[0]), &[0.0, 0.0, 1.0], tangent[1]);
        let Some(n) = normalize(&cross(&d_theta, &d_s)) else {
            continue;
        };
        // Noise: positions per coordinate, normals in the tangent plane.
        let noisy: Point<3> = std::array::from_fn(|k| x[k] + params.noise * s * rng.normal());
        let g: Point<3> = std::array::from_fn(|_| rng.normal() * params.normal_noise);
        let g = add_scaled(&g, &n, -dot(&g, &n));
        let mut nn = normalize(&add_scaled(&n, &g, 1.0)).unwrap_or(n);
        if params.random_signs && rng.uniform() < 0.5 {
            nn = scale(&nn, -1.0);
        }
        points.push(place(&noisy));
        normals.push(turn(&nn));
    }
    let name = if params.coverage_deg < 360.0 {
        format!("{}-{}deg", shape.name(), params.coverage_deg.round())
    } else {
        shape.name().to_string()
    };
    Ok(KinematicSynthetic {
        name,
        points,
        normals,
        axis_point: translation,
        axis_direction: rotation[2],
        reference: rotation[0],
        pitch,
        profile,
        closed: shape.closed(),
        period: (shape == KinematicShape::Screw).then_some(TAU * pitch),
        size: s,
        noise: params.noise * s,
    })
}

/// How a reconstruction compares with a [`KinematicSynthetic`]'s truth.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct KinematicScore {
    /// Angle between the axes, in degrees.
    pub axis_angle_deg: Real,
    /// Distance between the axes near the points (the larger of each axis point's distance
    /// to the other axis), as a share of the size.
    pub axis_offset: Real,
    /// `|p − p_true| / |p_true|` for a helical truth; `|p| / size` for a revolution.
    pub pitch_error: Real,
    /// Hausdorff distance between the profiles (both directions), divided by the noise σ.
    pub profile_hausdorff: Real,
    /// Mean distance of the reconstructed profile to the true one, divided by σ.
    pub profile_mean: Real,
}

impl KinematicSynthetic {
    /// Scores a reconstruction given as its motion, reference and profile samples `(ρ, z)`,
    /// with the lead it was wrapped by (`None` when unwrapped). Profiles are compared in 3D
    /// terms: each one's samples are placed in space by its own motion and mapped into the
    /// other's half-plane, where the distance to the other profile is measured (a helical
    /// profile with its copies one lead up and down).
    pub fn score(
        &self,
        point: &Point<3>,
        direction: &Point<3>,
        reference: &Point<3>,
        pitch: Real,
        profile: &[Point<2>],
        closed: bool,
        lead: Option<Real>,
    ) -> KinematicScore {
        use crate::metrics::PolylineIndex;
        use crate::revolve::{HalfPlane, Motion};
        let ours = HalfPlane::new(
            Motion {
                point: *point,
                direction: *direction,
                pitch,
            },
            reference,
        );
        let truth = HalfPlane::new(
            Motion {
                point: self.axis_point,
                direction: self.axis_direction,
                pitch: self.pitch,
            },
            &self.reference,
        );
        let along = dot(direction, &self.axis_direction).abs().min(1.0);
        let foot_on = |h: &HalfPlane, x: &Point<3>| {
            let m = h.motion;
            let d = crate::point::sub(x, &m.point);
            let f = add_scaled(&m.point, &m.direction, dot(&d, &m.direction));
            crate::point::dist(x, &f)
        };
        let centre = crate::linalg::centroid(self.points.iter().copied());
        let ours_near = ours.motion.foot(&centre);
        let truth_near = truth.motion.foot(&centre);
        let offset = foot_on(&truth, &ours_near).max(foot_on(&ours, &truth_near)) / self.size;
        let pitch_error = if self.pitch != 0.0 {
            (pitch - self.pitch).abs() / self.pitch.abs()
        } else {
            pitch.abs() / self.size
        };
        // A helical profile repeats every lead along z: distances are taken with z reduced
        // modulo the lead, to the profile and its copies one lead up and down.
        let copies =
            |line: &[Point<2>], lead: Option<Real>, closed: bool| -> Vec<PolylineIndex<2>> {
                let mut v = vec![PolylineIndex::new(line, closed)];
                if let Some(l) = lead {
                    for k in [-1.0, 1.0] {
                        let s: Vec<Point<2>> = line.iter().map(|p| [p[0], p[1] + k * l]).collect();
                        v.push(PolylineIndex::new(&s, closed));
                    }
                }
                v
            };
        let reduce = |z: Real, lead: Option<Real>, base: Real| match lead {
            Some(l) => base + (z - base).rem_euclid(l),
            None => z,
        };
        let true_lead = (self.pitch != 0.0).then(|| TAU * self.pitch.abs());
        let our_lead = lead.or((pitch != 0.0).then(|| TAU * pitch.abs()));
        let truth_base = self
            .profile
            .iter()
            .map(|p| p[1])
            .fold(Real::INFINITY, Real::min);
        let our_base = profile.iter().map(|p| p[1]).fold(Real::INFINITY, Real::min);
        let truth_index = copies(&self.profile, true_lead, false);
        let our_index = copies(profile, our_lead, closed);
        let min_dist = |ix: &[PolylineIndex<2>], u: &Point<2>| {
            ix.iter()
                .map(|i| i.distance(u))
                .fold(Real::INFINITY, Real::min)
        };
        // Ours → truth, placed at our angle 0.
        let to_truth: Vec<Real> = profile
            .iter()
            .map(|p| {
                let x = ours.point_at(p[0], p[1], 0.0);
                let m = truth.map(&x);
                min_dist(&truth_index, &[m.rho, reduce(m.z, true_lead, truth_base)])
            })
            .collect();
        // Truth → ours, placed at the true angle of our reference.
        let theta = truth
            .map(&add_scaled(&ours.motion.point, &ours.e1, self.size))
            .theta;
        let to_ours: Vec<Real> = self
            .profile
            .iter()
            .step_by(4)
            .map(|p| {
                let x = truth.point_at(p[0], p[1], theta);
                let m = ours.map(&x);
                min_dist(&our_index, &[m.rho, reduce(m.z, our_lead, our_base)])
            })
            .collect();
        let sigma = self.noise.max(Real::MIN_POSITIVE);
        let h = to_truth
            .iter()
            .chain(&to_ours)
            .cloned()
            .fold(0.0, Real::max);
        let mean = to_truth.iter().sum::<Real>() / to_truth.len().max(1) as Real;
        KinematicScore {
            axis_angle_deg: along.acos().to_degrees(),
            axis_offset: offset,
            pitch_error,
            profile_hausdorff: h / sigma,
            profile_mean: mean / sigma,
        }
    }
}

/// Surfaces with no unique kinematic motion, for the refusals: `"sphere"` (radius 0.5),
/// `"plane"` (a 1 × 1 square) and `"free-form"` (the height field
/// `z = 0.15 sin 3x cos 2y + 0.1 x y` over `[−1, 1]²`), sampled uniformly (by area for the
/// sphere and the plane, by parameter for the height field) with the noise of `params` and
/// placed at random like [`kinematic_surface`]. Returns the points and unit normals.
///
/// # Errors
/// [`crate::Error::InvalidParameter`] for an unknown case or `points == 0`.
pub fn non_kinematic_surface(
    case: &str,
    params: &KinematicParams,
) -> Result<(Vec<Point<3>>, Vec<Point<3>>)> {
    super::check_points(params.points)?;
    if !matches!(case, "sphere" | "plane" | "free-form") {
        return Err(invalid("case", case, "must be sphere, plane or free-form"));
    }
    let s = params.scale;
    let mut rng = Rng::new(params.seed ^ 0x6e6f_6e6b_696e_656d);
    let rotation = random_rotation(&mut rng);
    let translation: Point<3> = std::array::from_fn(|_| rng.range(-3.0, 3.0) * s);
    let mut points = Vec::with_capacity(params.points);
    let mut normals = Vec::with_capacity(params.points);
    while points.len() < params.points {
        let (x, n): (Point<3>, Point<3>) = match case {
            "sphere" => {
                let v = [rng.normal(), rng.normal(), rng.normal()];
                let Some(u) = normalize(&v) else { continue };
                (scale(&u, 0.5), u)
            }
            "plane" => (
                [rng.range(-0.5, 0.5), rng.range(-0.5, 0.5), 0.0],
                [0.0, 0.0, 1.0],
            ),
            _ => {
                let (x, y) = (rng.range(-1.0, 1.0), rng.range(-1.0, 1.0));
                let z = 0.15 * (3.0 * x).sin() * (2.0 * y).cos() + 0.1 * x * y;
                let zx = 0.45 * (3.0 * x).cos() * (2.0 * y).cos() + 0.1 * y;
                let zy = -0.3 * (3.0 * x).sin() * (2.0 * y).sin() + 0.1 * x;
                let Some(n) = normalize(&[-zx, -zy, 1.0]) else {
                    continue;
                };
                ([x, y, z], n)
            }
        };
        let noisy: Point<3> = std::array::from_fn(|k| s * (x[k] + params.noise * rng.normal()));
        let g: Point<3> = std::array::from_fn(|_| rng.normal() * params.normal_noise);
        let g = add_scaled(&g, &n, -dot(&g, &n));
        let mut nn = normalize(&add_scaled(&n, &g, 1.0)).unwrap_or(n);
        if params.random_signs && rng.uniform() < 0.5 {
            nn = scale(&nn, -1.0);
        }
        let mut p = translation;
        let mut q = [0.0; 3];
        for k in 0..3 {
            p = add_scaled(&p, &rotation[k], noisy[k]);
            q = add_scaled(&q, &rotation[k], nn[k]);
        }
        points.push(p);
        normals.push(q);
    }
    Ok((points, normals))
}
