//! The centre curves: closed-form position, first and second derivative in each shape's own
//! parameter θ, before scaling.

use std::f64::consts::{FRAC_PI_4, PI, TAU};

use super::spine::Jet;
use crate::point::Real;

/// Sine: two periods of amplitude 1 over x ∈ [−5, 5].
const SINE_AMPLITUDE: Real = 1.0;
const SINE_OMEGA: Real = TAU / 5.0;

pub(crate) fn sine(t: Real) -> Jet<2> {
    let (s, c) = (SINE_OMEGA * t).sin_cos();
    Jet {
        p: [t, SINE_AMPLITUDE * s],
        d1: [1.0, SINE_AMPLITUDE * SINE_OMEGA * c],
        d2: [0.0, -SINE_AMPLITUDE * SINE_OMEGA * SINE_OMEGA * s],
    }
}
pub(crate) const SINE_RANGE: (Real, Real) = (-5.0, 5.0);

/// Archimedean spiral ρ = 1.5 + 0.32 θ over 1.75 turns: radius 1.5 → 5.02, arms 2π·0.32 ≈ 2.0
/// apart. It starts 1.5 away from the centre, where the curvature is at most 0.67.
const SPIRAL_A: Real = 1.5;
const SPIRAL_B: Real = 0.32;

pub(crate) fn spiral(t: Real) -> Jet<2> {
    let (s, c) = t.sin_cos();
    let rho = SPIRAL_A + SPIRAL_B * t;
    let b = SPIRAL_B;
    Jet {
        p: [rho * c, rho * s],
        d1: [b * c - rho * s, b * s + rho * c],
        d2: [-2.0 * b * s - rho * c, 2.0 * b * c - rho * s],
    }
}
pub(crate) const SPIRAL_RANGE: (Real, Real) = (0.0, 3.5 * PI);

/// Three quarters of a circle of radius 5, open at the bottom.
const ARC_RADIUS: Real = 5.0;

pub(crate) fn arc(t: Real) -> Jet<2> {
    let (s, c) = t.sin_cos();
    let r = ARC_RADIUS;
    Jet {
        p: [r * c, r * s],
        d1: [-r * s, r * c],
        d2: [-r * c, -r * s],
    }
}
pub(crate) const ARC_RANGE: (Real, Real) = (-FRAC_PI_4, PI + FRAC_PI_4);

/// Ellipse with semi-axes 5 and 3, closed.
pub(crate) fn ellipse(t: Real) -> Jet<2> {
    let (s, c) = t.sin_cos();
    Jet {
        p: [5.0 * c, 3.0 * s],
        d1: [-5.0 * s, 3.0 * c],
        d2: [-5.0 * c, -3.0 * s],
    }
}
pub(crate) const ELLIPSE_RANGE: (Real, Real) = (0.0, TAU);

/// Helix of radius 3 and height 10 over 2.5 turns (pitch 4).
const HELIX_RADIUS: Real = 3.0;
const HELIX_RISE: Real = 10.0 / (5.0 * PI);

pub(crate) fn helix(t: Real) -> Jet<3> {
    let (s, c) = t.sin_cos();
    let r = HELIX_RADIUS;
    Jet {
        p: [r * c, r * s, HELIX_RISE * t],
        d1: [-r * s, r * c, HELIX_RISE],
        d2: [-r * c, -r * s, 0.0],
    }
}
pub(crate) const HELIX_RANGE: (Real, Real) = (0.0, 5.0 * PI);

/// The trefoil knot (sin t + 2 sin 2t, cos t − 2 cos 2t, −sin 3t), scaled by 2: extent about
/// 10.9 × 10.1 × 4, far-apart strands at least 2.43 apart, curvature at most 0.39.
const TREFOIL_SCALE: Real = 2.0;

pub(crate) fn trefoil(t: Real) -> Jet<3> {
    let k = TREFOIL_SCALE;
    let (s1, c1) = t.sin_cos();
    let (s2, c2) = (2.0 * t).sin_cos();
    let (s3, c3) = (3.0 * t).sin_cos();
    Jet {
        p: [k * (s1 + 2.0 * s2), k * (c1 - 2.0 * c2), -k * s3],
        d1: [k * (c1 + 4.0 * c2), k * (-s1 + 4.0 * s2), -3.0 * k * c3],
        d2: [k * (-s1 - 8.0 * s2), k * (-c1 + 8.0 * c2), 9.0 * k * s3],
    }
}
pub(crate) const TREFOIL_RANGE: (Real, Real) = (0.0, TAU);

/// Conical spiral: ρ = 1.5 + (3.5/4π) θ and z = (6/4π) θ over 2 turns (radius 1.5 → 5,
/// height 6; successive turns about 3.5 apart).
const SPIRAL3_A: Real = 1.5;
const SPIRAL3_B: Real = 3.5 / (4.0 * PI);
const SPIRAL3_RISE: Real = 6.0 / (4.0 * PI);

pub(crate) fn spiral3(t: Real) -> Jet<3> {
    let (s, c) = t.sin_cos();
    let rho = SPIRAL3_A + SPIRAL3_B * t;
    let b = SPIRAL3_B;
    Jet {
        p: [rho * c, rho * s, SPIRAL3_RISE * t],
        d1: [b * c - rho * s, b * s + rho * c, SPIRAL3_RISE],
        d2: [-2.0 * b * s - rho * c, 2.0 * b * c - rho * s, 0.0],
    }
}
pub(crate) const SPIRAL3_RANGE: (Real, Real) = (0.0, 4.0 * PI);
