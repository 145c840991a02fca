//! Seeded *sparse, noisy* planar clouds with known truth: the few hundred points of a hand
//! sketch, a silhouette or a coarse scan, with a noise band that is a sizeable share of the
//! curve's length.
//!
//! | sketch | truth (scale 1) | closed | length |
//! |---|---|---|---|
//! | `circle` | radius 2 | yes | 12.57 |
//! | `ellipse` | semi-axes 3 and 1.5 | yes | 14.53 |
//! | `blob` | ρ = 2 (1 + 0.2 cos 3θ + 0.1 sin 2θ) | yes | ≈ 13.9 |
//! | `arc` | ¾ of a circle of radius 2 | no | 9.42 |
//! | `s` | two half circles of radius 1.5 joined tangentially | no | 9.42 |
//! | `sine` | y = 1.2 sin x, x ∈ [−π, π] | no | ≈ 8.9 |
//! | `fish` | a body and a forked tail, 8.7 long and 7.4 high (a closed uniform quadratic B-spline of 15 control points) | yes | ≈ 31.0 |
//!
//! Every truth is smooth (tangent-continuous). The noise is an
//! [`OutlineNoise`], as for the outlines: a uniform band by area,
//! or a Gaussian offset from a point uniform by arc length.
//!
//! A *thickness* of k % of the length, in the tables of QUALITY.md, is a full width
//! (twice [`OutlineNoise::half_width`]) of k % of [`SketchSynthetic::length`].
//!
//! Not in the paper, whose examples are dense.

use std::fmt;
use std::str::FromStr;

use super::outline::{check_noise, noisy_points, OutlineNoise};
use super::Synthetic;
use crate::error::{Error, Result};
use crate::point::{dist, lerp, Point, Real};

/// A sparse planar curve for [`sketch2`] (see the [module docs](self)).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Sketch {
    /// Circle of radius 2; closed.
    Circle,
    /// Ellipse with semi-axes 3 and 1.5; closed.
    Ellipse,
    /// A wobbly closed curve ρ = 2 (1 + 0.2 cos 3θ + 0.1 sin 2θ).
    Blob,
    /// Three quarters of a circle of radius 2; open.
    Arc,
    /// Two half circles of radius 1.5 joined tangentially; open.
    S,
    /// One period of y = 1.2 sin x; open.
    Sine,
    /// A fish outline with a forked tail; closed.
    Fish,
}

impl Sketch {
    /// Every sketch, in declaration order.
    pub const ALL: [Sketch; 7] = [
        Sketch::Circle,
        Sketch::Ellipse,
        Sketch::Blob,
        Sketch::Arc,
        Sketch::S,
        Sketch::Sine,
        Sketch::Fish,
    ];

    /// The name [`FromStr`] accepts.
    pub fn name(self) -> &'static str {
        match self {
            Sketch::Circle => "circle",
            Sketch::Ellipse => "ellipse",
            Sketch::Blob => "blob",
            Sketch::Arc => "arc",
            Sketch::S => "s",
            Sketch::Sine => "sine",
            Sketch::Fish => "fish",
        }
    }

    /// Whether the curve is closed.
    pub fn closed(self) -> bool {
        matches!(
            self,
            Sketch::Circle | Sketch::Ellipse | Sketch::Blob | Sketch::Fish
        )
    }

    /// The point at parameter `t ∈ [0, 1]` at scale 1 (not by arc length).
    fn at(self, t: Real) -> Point<2> {
        use std::f64::consts::{FRAC_PI_2, PI, TAU};
        match self {
            Sketch::Circle => {
                let a = TAU * t;
                [2.0 * a.cos(), 2.0 * a.sin()]
            }
            Sketch::Ellipse => {
                let a = TAU * t;
                [3.0 * a.cos(), 1.5 * a.sin()]
            }
            Sketch::Blob => {
                let a = TAU * t;
                let r = 2.0 * (1.0 + 0.2 * (3.0 * a).cos() + 0.1 * (2.0 * a).sin());
                [r * a.cos(), r * a.sin()]
            }
            Sketch::Arc => {
                let a = -0.25 * PI + 1.5 * PI * t;
                [2.0 * a.cos(), 2.0 * a.sin()]
            }
            Sketch::S => {
                // Upper half circle counter-clockwise from the top to the middle, then the
                // lower one clockwise from the middle to the bottom.
                if t <= 0.5 {
                    let a = FRAC_PI_2 + PI * (2.0 * t);
                    [1.5 * a.cos(), 1.5 + 1.5 * a.sin()]
                } else {
                    let a = FRAC_PI_2 - PI * (2.0 * t - 1.0);
                    [1.5 * a.cos(), -1.5 + 1.5 * a.sin()]
                }
            }
            Sketch::Sine => {
                let x = -PI + TAU * t;
                [x, 1.2 * x.sin()]
            }
            Sketch::Fish => closed_quadratic_bspline(&FISH, t),
        }
    }

    /// The narrowest feature at scale 1: twice the smallest radius of curvature, the gap across
    /// a narrow part, or the tail's fork. A noise half-width above [`FEATURE_SHARE`] of it is
    /// refused.
    fn feature(self) -> Real {
        match self {
            Sketch::Circle => 4.0,
            Sketch::Ellipse => 1.5,
            Sketch::Blob => 2.0,
            Sketch::Arc => 4.0,
            Sketch::S => 3.0,
            Sketch::Sine => 1.6,
            // The width of a tail lobe.
            Sketch::Fish => 1.95,
        }
    }
}

/// Control polygon of the fish: nose at +x, tail lobes at −x, the fork's notch at x ≈ −4.6; each lobe about 2 wide.
const FISH: [[Real; 2]; 15] = [
    [3.4, 0.0],
    [3.0, 2.0],
    [0.5, 2.6],
    [-1.8, 1.6],
    [-2.8, 1.3],
    [-3.8, 3.6],
    [-6.2, 3.8],
    [-4.6, 0.6],
    [-4.6, -0.6],
    [-6.2, -3.8],
    [-3.8, -3.6],
    [-2.8, -1.3],
    [-1.8, -1.6],
    [0.5, -2.6],
    [3.0, -2.0],
];

/// The closed uniform quadratic B-spline of `ctrl` at `t ∈ [0, 1]`.
fn closed_quadratic_bspline(ctrl: &[[Real; 2]], t: Real) -> Point<2> {
    let n = ctrl.len();
    let x = (t.clamp(0.0, 1.0) * n as Real).min(n as Real - 1e-12);
    let i = x.floor() as usize;
    let u = x - i as Real;
    let (a, b, c) = (ctrl[i], ctrl[(i + 1) % n], ctrl[(i + 2) % n]);
    let (wa, wb, wc) = (
        0.5 * (1.0 - u) * (1.0 - u),
        0.5 + u * (1.0 - u),
        0.5 * u * u,
    );
    [
        wa * a[0] + wb * b[0] + wc * c[0],
        wa * a[1] + wb * b[1] + wc * c[1],
    ]
}

impl fmt::Display for Sketch {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

impl FromStr for Sketch {
    type Err = Error;

    fn from_str(s: &str) -> Result<Self> {
        Sketch::ALL
            .into_iter()
            .find(|o| o.name() == s)
            .ok_or_else(|| Error::InvalidParameter {
                name: "sketch",
                value: s.to_string(),
                reason: format!(
                    "expected one of {}",
                    Sketch::ALL.map(Sketch::name).join(", ")
                ),
            })
    }
}

/// Parameters of [`sketch2`].
///
/// Defaults: 300 points, seed 0, a uniform band of half-width 0.2, scale 1.
#[derive(Debug, Clone, PartialEq)]
#[non_exhaustive]
pub struct SketchParams {
    /// Number of points.
    pub points: usize,
    /// Seed of the generator.
    pub seed: u64,
    /// The noise.
    pub noise: OutlineNoise,
    /// Scale of the curve (the noise is not scaled).
    pub scale: Real,
}

impl Default for SketchParams {
    fn default() -> Self {
        SketchParams {
            points: 300,
            seed: 0,
            noise: OutlineNoise::Band { half_width: 0.2 },
            scale: 1.0,
        }
    }
}

crate::setters::with_setters!(SketchParams {
    with_points => points: usize,
    with_seed => seed: u64,
    with_noise => noise: OutlineNoise,
    with_scale => scale: Real,
});

/// A generated sketch cloud with its truth.
#[derive(Debug, Clone, PartialEq)]
pub struct SketchSynthetic {
    /// The cloud and its true centre, as for the other generators. `mean_half_thickness` is
    /// the noise half-width ([`OutlineNoise::half_width`]); `max_half_thickness` is
    /// `half_width` for a band and `4 sigma` for Gaussian noise.
    pub synthetic: Synthetic<2>,
    /// Length of the curve.
    pub length: Real,
}

/// Largest noise half-width, as a share of the sketch's narrowest feature.
pub const FEATURE_SHARE: Real = 0.5;

/// Vertices of the dense truth polyline: equal arc-length steps.
const TRUTH_STEPS: usize = 4096;

/// Parameter steps of the first, uneven polyline the truth is resampled from.
const DENSE_STEPS: usize = 65_536;

/// The length of `sketch` at scale 1 (what the noise is usually set from).
pub fn sketch_length(sketch: Sketch) -> Real {
    let dense = dense_polyline(sketch, 1.0);
    dense.windows(2).map(|w| dist(&w[0], &w[1])).sum()
}

/// `sketch` at [`DENSE_STEPS`] even parameter steps, scaled by `k`.
fn dense_polyline(sketch: Sketch, k: Real) -> Vec<Point<2>> {
    (0..=DENSE_STEPS)
        .map(|i| {
            let p = sketch.at(i as Real / DENSE_STEPS as Real);
            [p[0] * k, p[1] * k]
        })
        .collect()
}

/// A seeded cloud around `sketch` (see the [module docs](self)).
///
/// # Errors
/// [`Error::InvalidParameter`] for `points == 0` (`points`), a non-positive or non-finite
/// scale (`scale`) or noise (`half_width`, `sigma`), and a noise half-width above
/// [`FEATURE_SHARE`] of the sketch's narrowest feature at that scale (its band would fold
/// over itself).
///
/// # Examples
/// ```
/// use cloudcurve::generate::outline::OutlineNoise;
/// use cloudcurve::generate::sketch::{sketch2, Sketch, SketchParams};
/// let p = SketchParams::default().with_noise(OutlineNoise::Gaussian { sigma: 0.15 });
/// let s = sketch2(Sketch::Fish, &p).unwrap();
/// assert_eq!(s.synthetic.points.len(), 300);
/// assert!(s.synthetic.closed);
/// ```
pub fn sketch2(sketch: Sketch, params: &SketchParams) -> Result<SketchSynthetic> {
    let w = check_noise(
        params.points,
        params.scale,
        params.noise,
        FEATURE_SHARE * sketch.feature() * params.scale,
        &format!("{FEATURE_SHARE} of the sketch's narrowest feature"),
        "its band would fold over itself",
    )?;
    let closed = sketch.closed();
    let k = params.scale;
    let dense = dense_polyline(sketch, k);
    let mut cumulative = Vec::with_capacity(dense.len());
    let mut s = 0.0;
    cumulative.push(0.0);
    for w in dense.windows(2) {
        s += dist(&w[0], &w[1]);
        cumulative.push(s);
    }
    let length = s;
    // The point at arc length `s` on the dense polyline.
    let at = |s: Real| -> Point<2> {
        let j = cumulative
            .partition_point(|&c| c < s)
            .clamp(1, dense.len() - 1);
        let (a, b) = (cumulative[j - 1], cumulative[j]);
        let t = if b > a { (s - a) / (b - a) } else { 0.0 };
        lerp(&dense[j - 1], &dense[j], t.clamp(0.0, 1.0))
    };
    let steps = TRUTH_STEPS;
    let count = if closed { steps } else { steps + 1 };
    let centre: Vec<Point<2>> = (0..count)
        .map(|i| at(length * i as Real / steps as Real))
        .collect();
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
    Ok(SketchSynthetic {
        synthetic: Synthetic {
            name: sketch.name().to_string(),
            points,
            centre,
            closed,
            mean_half_thickness: w,
            max_half_thickness: max,
            normals: None,
        },
        length,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::metrics::PolylineIndex;

    #[test]
    fn lengths_closure_and_truth_are_the_documented_ones() {
        use std::f64::consts::PI;
        let p = SketchParams::default().with_points(50);
        for (s, length) in [
            (Sketch::Circle, 4.0 * PI),
            (Sketch::Arc, 3.0 * PI),
            (Sketch::S, 3.0 * PI),
        ] {
            let g = sketch2(s, &p).unwrap();
            assert!((g.length - length).abs() < 1e-6, "{s}: {}", g.length);
            assert!((sketch_length(s) - length).abs() < 1e-6);
        }
        for s in Sketch::ALL {
            let g = sketch2(s, &p).unwrap();
            assert_eq!(g.synthetic.closed, s.closed(), "{s}");
            assert_eq!(g.synthetic.points.len(), 50);
            let c = &g.synthetic.centre;
            assert_eq!(c.len(), if s.closed() { 4096 } else { 4097 });
            // Equal arc-length steps, and a closed truth meets its start.
            let step = g.length / 4096.0;
            for w in c.windows(2) {
                assert!((dist(&w[0], &w[1]) - step).abs() < 1e-3 * step, "{s}");
            }
            if s.closed() {
                assert!((dist(&c[c.len() - 1], &c[0]) - step).abs() < 1e-3 * step);
            }
            assert_eq!(s.name().parse::<Sketch>().unwrap(), s);
        }
        // The S is tangent-continuous where its halves meet, at the origin.
        let (a, b) = (Sketch::S.at(0.5 - 1e-7), Sketch::S.at(0.5 + 1e-7));
        assert!(dist(&a, &b) < 1e-5 && a[1].abs() < 1e-5);
        assert!("squiggle".parse::<Sketch>().is_err());
    }

    #[test]
    fn band_points_lie_within_the_half_width_and_wide_noise_is_refused() {
        let g = sketch2(
            Sketch::Fish,
            &SketchParams::default()
                .with_points(2000)
                .with_seed(5)
                .with_noise(OutlineNoise::Band { half_width: 0.3 }),
        )
        .unwrap();
        let ix = PolylineIndex::new(&g.synthetic.centre, true);
        assert!(g
            .synthetic
            .points
            .iter()
            .all(|p| ix.distance(p) <= 0.3 + 1e-9));
        let wide = SketchParams::default().with_noise(OutlineNoise::Band { half_width: 0.9 });
        assert!(matches!(
            sketch2(Sketch::Sine, &wide),
            Err(Error::InvalidParameter {
                name: "half_width",
                ..
            })
        ));
        assert!(sketch2(Sketch::Circle, &wide).is_ok());
        let same = |seed| {
            sketch2(Sketch::Blob, &SketchParams::default().with_seed(seed))
                .unwrap()
                .synthetic
                .points
        };
        assert_eq!(same(1), same(1));
        assert_ne!(same(1), same(2));
    }
}
