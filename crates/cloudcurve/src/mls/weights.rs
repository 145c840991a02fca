//! Weighting functions of the moving least-squares regressions (paper eqs. 2 and 5).

use crate::point::Real;
use serde::{Deserialize, Serialize};

/// The weight given to a neighbour at distance `d` from the point being moved.
///
/// The paper prints `r = ‖Pᵢ − P*‖²` under both equations; that contradicts its own sentence
/// ("outside the open circle of radius H") and is read as the *distance* `r = ‖Pᵢ − P*‖`
/// (docs/METHOD.md §1.1).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "kebab-case")]
pub enum Weight {
    /// `w = exp(−d²/H²)` (eq. 2), applied over the collected neighbourhood.
    Gaussian,
    /// `w = 2(d/H)³ − 3(d/H)² + 1` for `d < H`, else 0 (eq. 5; Wyvill et al. 1986).
    #[default]
    Cubic,
}

impl Weight {
    /// The weight at distance `d` for radius `h > 0`.
    #[inline]
    pub fn at(self, d: Real, h: Real) -> Real {
        let t = d / h;
        match self {
            Weight::Gaussian => (-t * t).exp(),
            Weight::Cubic => {
                if t < 1.0 {
                    (2.0 * t - 3.0) * t * t + 1.0
                } else {
                    0.0
                }
            }
        }
    }

    /// The name used on the command line and in results.
    pub fn name(self) -> &'static str {
        match self {
            Weight::Gaussian => "gaussian",
            Weight::Cubic => "cubic",
        }
    }
}

impl std::str::FromStr for Weight {
    type Err = String;
    fn from_str(s: &str) -> Result<Self, String> {
        match s {
            "gaussian" => Ok(Weight::Gaussian),
            "cubic" => Ok(Weight::Cubic),
            _ => Err(format!("unknown weight {s:?}: expected gaussian or cubic")),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn cubic_is_one_at_centre_and_vanishes_at_radius() {
        assert_eq!(Weight::Cubic.at(0.0, 2.0), 1.0);
        assert_eq!(Weight::Cubic.at(2.0, 2.0), 0.0);
        assert_eq!(Weight::Cubic.at(3.0, 2.0), 0.0);
        assert!((Weight::Cubic.at(1.0, 2.0) - 0.5).abs() < 1e-15);
        // monotone decreasing inside
        let mut last = 1.0;
        for k in 1..100 {
            let w = Weight::Cubic.at(k as Real * 0.02, 2.0);
            assert!(w <= last && w >= 0.0);
            last = w;
        }
    }

    #[test]
    fn gaussian_reads_r_as_distance() {
        assert!((Weight::Gaussian.at(1.0, 1.0) - (-1.0f64).exp()).abs() < 1e-15);
        assert!((Weight::Gaussian.at(2.0, 1.0) - (-4.0f64).exp()).abs() < 1e-15);
    }
}
