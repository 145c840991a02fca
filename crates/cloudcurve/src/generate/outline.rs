//! Seeded clouds of planar *outlines* with sharp corners and known truth: the shapes of
//! scanned parts, silhouettes and sketches (polygons, a star, an L, a zig-zag, a D) and a
//! rounded rectangle whose fillets are not corners.
//!
//! | outline | truth (scale 1) | closed | corners (turning angle) |
//! |---|---|---|---|
//! | `square` | side 6 | yes | 4 × 90° |
//! | `rectangle` | 8 × 4 | yes | 4 × 90° |
//! | `triangle` | equilateral, side 7 | yes | 3 × 120° |
//! | `star` | five points, outer radius 4, inner radius 1.6 (edges 2.86) | yes | 5 × 141.7° (points), 5 × 69.7° (inner) |
//! | `l` | 6 × 6 with a 4 × 4 notch (arms 2 wide) | yes | 6 × 90° |
//! | `zigzag` | 5 strokes of length 3, 30° either side of x | no | 4 × 60° |
//! | `d` | a straight edge of length 6 and a half circle of radius 3 | yes | 2 × 90° |
//! | `rounded-rectangle` | 8 × 4 with fillets of radius 1 | yes | none |
//!
//! The turning angle at a corner is the angle between the directions of the curve just before
//! and just after it (0° for a straight continuation, 180° for a reversal).
//!
//! # Noise
//! - [`OutlineNoise::Band`]: points uniform by area within `half_width` of the outline (the
//!   union of the bands of its pieces: convex corners are rounded outside, open ends capped by
//!   half discs).
//! - [`OutlineNoise::Gaussian`]: points uniform by arc length on the outline, moved by an
//!   isotropic Gaussian offset of standard deviation `sigma` in each coordinate, as a scanner's
//!   noise is.
//!
//! Not in the paper, whose examples are smooth curves.

use std::fmt;
use std::str::FromStr;

use super::{invalid, Synthetic};
use crate::error::{Error, Result};
use crate::metrics::PolylineIndex;
use crate::point::{dist, lerp, Point, Real};
use crate::rng::Rng;

/// A planar outline for [`outline2`] (see the [module docs](self)).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Outline {
    /// Square of side 6; closed.
    Square,
    /// Rectangle 8 × 4; closed.
    Rectangle,
    /// Equilateral triangle of side 7; closed.
    Triangle,
    /// Five-pointed star, outer radius 4, inner radius 1.6; closed.
    Star,
    /// An L: a 6 × 6 square with a 4 × 4 notch, arms 2 wide; closed.
    L,
    /// Five strokes of length 3 at ±30° to the x axis; open.
    ZigZag,
    /// A straight edge of length 6 closed by a half circle of radius 3; closed.
    D,
    /// Rectangle 8 × 4 with fillets of radius 1; closed, no corners.
    RoundedRectangle,
}

impl Outline {
    /// Every outline, in declaration order.
    pub const ALL: [Outline; 8] = [
        Outline::Square,
        Outline::Rectangle,
        Outline::Triangle,
        Outline::Star,
        Outline::L,
        Outline::ZigZag,
        Outline::D,
        Outline::RoundedRectangle,
    ];

    /// The name [`FromStr`] accepts.
    pub fn name(self) -> &'static str {
        match self {
            Outline::Square => "square",
            Outline::Rectangle => "rectangle",
            Outline::Triangle => "triangle",
            Outline::Star => "star",
            Outline::L => "l",
            Outline::ZigZag => "zigzag",
            Outline::D => "d",
            Outline::RoundedRectangle => "rounded-rectangle",
        }
    }

    /// Whether the outline is closed.
    pub fn closed(self) -> bool {
        !matches!(self, Outline::ZigZag)
    }

    /// The smallest feature at scale 1: the shortest edge, the narrowest arm or the smallest
    /// radius. A noise half-width above [`FEATURE_SHARE`] of it is refused.
    fn feature(self) -> Real {
        match self {
            Outline::Square => 6.0,
            Outline::Rectangle => 4.0,
            Outline::Triangle => 7.0,
            // Edge from a point to an inner vertex.
            Outline::Star => 2.8,
            Outline::L => 2.0,
            Outline::ZigZag => 3.0,
            Outline::D => 3.0,
            Outline::RoundedRectangle => 1.0,
        }
    }

    /// The pieces of the outline at scale 1, in order.
    fn pieces(self) -> Vec<Piece> {
        let polygon = |v: &[[Real; 2]], closed: bool| -> Vec<Piece> {
            let n = v.len();
            let count = if closed { n } else { n - 1 };
            (0..count)
                .map(|i| Piece::Line(v[i], v[(i + 1) % n]))
                .collect()
        };
        match self {
            Outline::Square => polygon(&[[-3., -3.], [3., -3.], [3., 3.], [-3., 3.]], true),
            Outline::Rectangle => polygon(&[[-4., -2.], [4., -2.], [4., 2.], [-4., 2.]], true),
            Outline::Triangle => {
                let h = 7.0 * (3.0 as Real).sqrt() / 2.0;
                polygon(
                    &[[-3.5, -h / 3.0], [3.5, -h / 3.0], [0.0, 2.0 * h / 3.0]],
                    true,
                )
            }
            Outline::Star => {
                let v: Vec<[Real; 2]> = (0..10)
                    .map(|k| {
                        let r = if k % 2 == 0 { 4.0 } else { 1.6 };
                        let a =
                            std::f64::consts::FRAC_PI_2 + k as Real * std::f64::consts::PI / 5.0;
                        [r * a.cos(), r * a.sin()]
                    })
                    .collect();
                polygon(&v, true)
            }
            Outline::L => polygon(
                &[[0., 0.], [6., 0.], [6., 2.], [2., 2.], [2., 6.], [0., 6.]],
                true,
            ),
            Outline::ZigZag => {
                let (c, s) = (3.0 * (30.0 as Real).to_radians().cos(), 1.5);
                let v: Vec<[Real; 2]> = (0..6)
                    .map(|k| [k as Real * c, if k % 2 == 0 { 0.0 } else { s }])
                    .collect();
                polygon(&v, false)
            }
            Outline::D => vec![
                Piece::Line([0., -3.], [0., 3.]),
                Piece::Arc {
                    centre: [0., 0.],
                    radius: 3.0,
                    start: std::f64::consts::FRAC_PI_2,
                    sweep: -std::f64::consts::PI,
                },
            ],
            Outline::RoundedRectangle => {
                let (a, b, r) = (4.0, 2.0, 1.0);
                let q = std::f64::consts::FRAC_PI_2;
                vec![
                    Piece::Line([-a + r, -b], [a - r, -b]),
                    Piece::Arc {
                        centre: [a - r, -b + r],
                        radius: r,
                        start: -q,
                        sweep: q,
                    },
                    Piece::Line([a, -b + r], [a, b - r]),
                    Piece::Arc {
                        centre: [a - r, b - r],
                        radius: r,
                        start: 0.0,
                        sweep: q,
                    },
                    Piece::Line([a - r, b], [-a + r, b]),
                    Piece::Arc {
                        centre: [-a + r, b - r],
                        radius: r,
                        start: q,
                        sweep: q,
                    },
                    Piece::Line([-a, b - r], [-a, -b + r]),
                    Piece::Arc {
                        centre: [-a + r, -b + r],
                        radius: r,
                        start: 2.0 * q,
                        sweep: q,
                    },
                ]
            }
        }
    }
}

impl fmt::Display for Outline {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

impl FromStr for Outline {
    type Err = Error;

    fn from_str(s: &str) -> Result<Self> {
        Outline::ALL
            .into_iter()
            .find(|o| o.name() == s)
            .ok_or_else(|| Error::InvalidParameter {
                name: "outline",
                value: s.to_string(),
                reason: format!(
                    "expected one of {}",
                    Outline::ALL.map(Outline::name).join(", ")
                ),
            })
    }
}

/// A straight or circular piece of an outline.
#[derive(Debug, Clone, Copy)]
enum Piece {
    Line(Point<2>, Point<2>),
    /// Counter-clockwise for a positive `sweep` (radians) from angle `start`.
    Arc {
        centre: Point<2>,
        radius: Real,
        start: Real,
        sweep: Real,
    },
}

impl Piece {
    fn length(&self) -> Real {
        match *self {
            Piece::Line(a, b) => dist(&a, &b),
            Piece::Arc { radius, sweep, .. } => radius * sweep.abs(),
        }
    }

    /// The point at share `t ∈ [0, 1]` of the piece.
    fn at(&self, t: Real) -> Point<2> {
        match *self {
            Piece::Line(a, b) => lerp(&a, &b, t),
            Piece::Arc {
                centre,
                radius,
                start,
                sweep,
            } => {
                let a = start + t * sweep;
                [centre[0] + radius * a.cos(), centre[1] + radius * a.sin()]
            }
        }
    }

    /// The unit direction at share `t`.
    fn direction(&self, t: Real) -> Point<2> {
        match *self {
            Piece::Line(a, b) => {
                let l = dist(&a, &b);
                [(b[0] - a[0]) / l, (b[1] - a[1]) / l]
            }
            Piece::Arc { start, sweep, .. } => {
                let a = start + t * sweep;
                let s = sweep.signum();
                [-s * a.sin(), s * a.cos()]
            }
        }
    }

    fn scaled(&self, k: Real) -> Piece {
        match *self {
            Piece::Line(a, b) => Piece::Line([a[0] * k, a[1] * k], [b[0] * k, b[1] * k]),
            Piece::Arc {
                centre,
                radius,
                start,
                sweep,
            } => Piece::Arc {
                centre: [centre[0] * k, centre[1] * k],
                radius: radius * k,
                start,
                sweep,
            },
        }
    }
}

/// The noise of an outline cloud (see the [module docs](self)).
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum OutlineNoise {
    /// Uniform by area within `half_width` of the outline.
    Band {
        /// Largest distance of a point from the outline.
        half_width: Real,
    },
    /// An isotropic Gaussian offset from a point uniform by arc length on the outline.
    Gaussian {
        /// Standard deviation in each coordinate.
        sigma: Real,
    },
}

impl OutlineNoise {
    /// The half-width of the noise band that results are measured in: `half_width`, or
    /// `2 sigma` (about 95 % of Gaussian offsets across the outline are smaller).
    pub fn half_width(&self) -> Real {
        match *self {
            OutlineNoise::Band { half_width } => half_width,
            OutlineNoise::Gaussian { sigma } => 2.0 * sigma,
        }
    }

    /// The largest offset a point is given, as [`Synthetic::max_half_thickness`] reports it:
    /// `half_width` for a band, `4 sigma` for Gaussian noise (about 0.03 % of offsets exceed
    /// it).
    pub fn max_offset(&self) -> Real {
        match *self {
            OutlineNoise::Band { half_width } => half_width,
            OutlineNoise::Gaussian { sigma } => 4.0 * sigma,
        }
    }
}

/// Checks the parameters shared by [`outline2`] and [`super::sketch::sketch2`] and returns the
/// noise half-width: at least one point, a finite scale and noise > 0, and a half-width at most
/// `limit` (`limit_text` says what that is, `why` what a wider band would do).
pub(super) fn check_noise(
    points: usize,
    scale: Real,
    noise: OutlineNoise,
    limit: Real,
    limit_text: &str,
    why: &str,
) -> Result<Real> {
    if points == 0 {
        return Err(invalid("points", points, "must be at least 1"));
    }
    if !(scale.is_finite() && scale > 0.0) {
        return Err(invalid("scale", scale, "must be finite and > 0"));
    }
    let (name, value) = match noise {
        OutlineNoise::Band { half_width } => ("half_width", half_width),
        OutlineNoise::Gaussian { sigma } => ("sigma", sigma),
    };
    if !(value.is_finite() && value > 0.0) {
        return Err(invalid(name, value, "must be finite and > 0"));
    }
    let w = noise.half_width();
    if w > limit {
        return Err(invalid(
            name,
            value,
            &format!("the noise half-width {w} is above {limit_text} ({limit}): {why}"),
        ));
    }
    Ok(w)
}

/// `n` seeded points around the planar curve `centre` (a dense polyline, `closed` or not;
/// `at(s)` is its point at arc length `s` of `length`), in a shuffled order: uniform by area
/// within the band, or a Gaussian offset from a point uniform by arc length.
pub(super) fn noisy_points(
    centre: &[Point<2>],
    closed: bool,
    at: &dyn Fn(Real) -> Point<2>,
    length: Real,
    noise: OutlineNoise,
    n: usize,
    seed: u64,
) -> Vec<Point<2>> {
    let mut rng = Rng::new(seed);
    let mut points = Vec::with_capacity(n);
    match noise {
        OutlineNoise::Band { half_width } => {
            let index = PolylineIndex::new(centre, closed);
            let (mut lo, mut hi) = ([Real::INFINITY; 2], [Real::NEG_INFINITY; 2]);
            for p in centre {
                for d in 0..2 {
                    lo[d] = lo[d].min(p[d] - half_width);
                    hi[d] = hi[d].max(p[d] + half_width);
                }
            }
            while points.len() < n {
                let q = [rng.range(lo[0], hi[0]), rng.range(lo[1], hi[1])];
                if index.distance(&q) <= half_width {
                    points.push(q);
                }
            }
        }
        OutlineNoise::Gaussian { sigma } => {
            for _ in 0..n {
                let p = at(rng.range(0.0, length));
                points.push([p[0] + sigma * rng.normal(), p[1] + sigma * rng.normal()]);
            }
        }
    }
    rng.shuffle(&mut points);
    points
}

/// Parameters of [`outline2`].
///
/// Defaults: 1000 points, seed 0, a uniform band of half-width 0.1, scale 1.
#[derive(Debug, Clone, PartialEq)]
#[non_exhaustive]
pub struct OutlineParams {
    /// Number of points.
    pub points: usize,
    /// Seed of the generator.
    pub seed: u64,
    /// The noise.
    pub noise: OutlineNoise,
    /// Scale of the outline (the noise is not scaled).
    pub scale: Real,
}

impl Default for OutlineParams {
    fn default() -> Self {
        OutlineParams {
            points: 1000,
            seed: 0,
            noise: OutlineNoise::Band { half_width: 0.1 },
            scale: 1.0,
        }
    }
}

crate::setters::with_setters!(OutlineParams {
    with_points => points: usize,
    with_seed => seed: u64,
    with_noise => noise: OutlineNoise,
    with_scale => scale: Real,
});

/// A sharp corner of a generated outline.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TrueCorner {
    /// Where it is.
    pub position: Point<2>,
    /// Its turning angle in degrees, in (0, 180).
    pub angle_deg: Real,
}

/// A generated outline cloud with its truth.
#[derive(Debug, Clone, PartialEq)]
pub struct OutlineSynthetic {
    /// The cloud and its true centre, as for the other generators. `mean_half_thickness` is
    /// the noise half-width ([`OutlineNoise::half_width`]); `max_half_thickness` is
    /// `half_width` for a band and `4 sigma` for Gaussian noise (which about 0.03 % of the
    /// points exceed).
    pub synthetic: Synthetic<2>,
    /// The sharp corners, in order along the outline.
    pub corners: Vec<TrueCorner>,
    /// Length of the outline.
    pub length: Real,
}

/// Largest noise half-width, as a share of the outline's smallest feature.
pub const FEATURE_SHARE: Real = 0.4;

/// Vertices of the dense truth polyline: equal arc-length steps.
const TRUTH_STEPS: usize = 4096;

/// A seeded cloud around `outline` (see the [module docs](self)).
///
/// # Errors
/// [`Error::InvalidParameter`] for `points == 0` (`points`), a non-positive or non-finite
/// scale (`scale`) or noise (`half_width`, `sigma`), and a noise half-width above
/// [`FEATURE_SHARE`] of the outline's smallest feature at that scale (its bands would merge).
///
/// # Examples
/// ```
/// use cloudcurve::generate::outline::{outline2, Outline, OutlineParams};
/// let s = outline2(Outline::Star, &OutlineParams::default().with_points(500)).unwrap();
/// assert_eq!(s.synthetic.points.len(), 500);
/// assert_eq!(s.corners.len(), 10);
/// ```
pub fn outline2(outline: Outline, params: &OutlineParams) -> Result<OutlineSynthetic> {
    let w = check_noise(
        params.points,
        params.scale,
        params.noise,
        FEATURE_SHARE * outline.feature() * params.scale,
        &format!("{FEATURE_SHARE} of the outline's smallest feature"),
        "its bands would merge",
    )?;
    let closed = outline.closed();
    let pieces: Vec<Piece> = outline
        .pieces()
        .iter()
        .map(|p| p.scaled(params.scale))
        .collect();
    let lengths: Vec<Real> = pieces.iter().map(Piece::length).collect();
    let length: Real = lengths.iter().sum();
    // The point at arc length `s`.
    let at = |mut s: Real| -> Point<2> {
        for (p, &l) in pieces.iter().zip(&lengths) {
            if s <= l {
                return p.at(s / l);
            }
            s -= l;
        }
        let last = pieces[pieces.len() - 1];
        last.at(1.0)
    };
    let steps = TRUTH_STEPS;
    let centre: Vec<Point<2>> = if closed {
        (0..steps)
            .map(|k| at(length * k as Real / steps as Real))
            .collect()
    } else {
        (0..=steps)
            .map(|k| at(length * k as Real / steps as Real))
            .collect()
    };
    let mut corners = Vec::new();
    let joints = if closed {
        pieces.len()
    } else {
        pieces.len() - 1
    };
    for i in 0..joints {
        let a = pieces[i].direction(1.0);
        let b = pieces[(i + 1) % pieces.len()].direction(0.0);
        let angle = (a[0] * b[0] + a[1] * b[1])
            .clamp(-1.0, 1.0)
            .acos()
            .to_degrees();
        if angle > 1e-6 {
            corners.push(TrueCorner {
                position: pieces[i].at(1.0),
                angle_deg: angle,
            });
        }
    }
    let points = noisy_points(
        &centre,
        closed,
        &at,
        length,
        params.noise,
        params.points,
        params.seed,
    );
    let max = params.noise.max_offset();
    Ok(OutlineSynthetic {
        synthetic: Synthetic {
            name: outline.name().to_string(),
            points,
            centre,
            closed,
            mean_half_thickness: w,
            max_half_thickness: max,
            normals: None,
        },
        corners,
        length,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn corners_and_lengths_are_the_documented_ones() {
        let p = OutlineParams::default().with_points(200);
        let expect: [(Outline, usize, Real); 8] = [
            (Outline::Square, 4, 24.0),
            (Outline::Rectangle, 4, 24.0),
            (Outline::Triangle, 3, 21.0),
            (Outline::Star, 10, 0.0),
            (Outline::L, 6, 24.0),
            (Outline::ZigZag, 4, 15.0),
            (Outline::D, 2, 6.0 + 3.0 * std::f64::consts::PI),
            (
                Outline::RoundedRectangle,
                0,
                16.0 + 2.0 * std::f64::consts::PI,
            ),
        ];
        for (o, corners, length) in expect {
            let s = outline2(o, &p).unwrap();
            assert_eq!(s.corners.len(), corners, "{o}");
            if length > 0.0 {
                assert!((s.length - length).abs() < 1e-9, "{o}: {}", s.length);
            }
            assert_eq!(s.synthetic.closed, o.closed());
            assert_eq!(s.synthetic.points.len(), 200);
            let n = s.synthetic.centre.len();
            assert_eq!(n, if o.closed() { 4096 } else { 4097 });
        }
        let sq = outline2(Outline::Square, &p).unwrap();
        assert!(sq.corners.iter().all(|c| (c.angle_deg - 90.0).abs() < 1e-9));
        let tri = outline2(Outline::Triangle, &p).unwrap();
        assert!(tri
            .corners
            .iter()
            .all(|c| (c.angle_deg - 120.0).abs() < 1e-9));
        let d = outline2(Outline::D, &p).unwrap();
        assert!(d.corners.iter().all(|c| (c.angle_deg - 90.0).abs() < 1e-9));
        let star = outline2(Outline::Star, &p).unwrap();
        for (k, c) in star.corners.iter().enumerate() {
            let want = if k % 2 == 0 { 69.665 } else { 141.665 };
            assert!(
                (c.angle_deg - want).abs() < 1e-3,
                "star corner {k}: {}",
                c.angle_deg
            );
        }
        let z = outline2(Outline::ZigZag, &p).unwrap();
        assert!(z.corners.iter().all(|c| (c.angle_deg - 60.0).abs() < 1e-9));
    }

    #[test]
    fn band_points_lie_within_the_half_width_and_gaussian_ones_spread_by_sigma() {
        let band = outline2(
            Outline::Star,
            &OutlineParams::default()
                .with_points(2000)
                .with_seed(3)
                .with_noise(OutlineNoise::Band { half_width: 0.2 }),
        )
        .unwrap();
        let ix = PolylineIndex::new(&band.synthetic.centre, true);
        assert!(band
            .synthetic
            .points
            .iter()
            .all(|p| ix.distance(p) <= 0.2 + 1e-9));
        let sigma = 0.05;
        let g = outline2(
            Outline::Square,
            &OutlineParams::default()
                .with_points(20_000)
                .with_seed(3)
                .with_noise(OutlineNoise::Gaussian { sigma }),
        )
        .unwrap();
        let ix = PolylineIndex::new(&g.synthetic.centre, true);
        let mut d: Vec<Real> = g.synthetic.points.iter().map(|p| ix.distance(p)).collect();
        d.sort_by(Real::total_cmp);
        // The distance across a straight edge is |N(0, σ²)|: its median is 0.674 σ.
        let median = d[d.len() / 2];
        assert!((median / sigma - 0.674).abs() < 0.05, "median {median}");
    }

    #[test]
    fn same_seed_same_cloud_and_bad_parameters_are_named() {
        let p = OutlineParams::default().with_points(300).with_seed(9);
        assert_eq!(
            outline2(Outline::L, &p).unwrap(),
            outline2(Outline::L, &p).unwrap()
        );
        let err = |p: OutlineParams| outline2(Outline::L, &p).unwrap_err().to_string();
        assert!(err(p.clone().with_points(0)).contains("points"));
        assert!(err(p.clone().with_scale(-1.0)).contains("scale"));
        assert!(err(p
            .clone()
            .with_noise(OutlineNoise::Gaussian { sigma: Real::NAN }))
        .contains("sigma"));
        assert!(
            err(p.clone().with_noise(OutlineNoise::Band { half_width: 0.9 }))
                .contains("half_width")
        );
        assert!("hexagon".parse::<Outline>().is_err());
        assert_eq!(
            "rounded-rectangle".parse::<Outline>().unwrap(),
            Outline::RoundedRectangle
        );
    }
}
