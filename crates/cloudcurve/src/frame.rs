//! The working frame every reconstruction computes in, and the limits of double precision it
//! checks first. Not in the paper.
//!
//! - **Centre**: the cloud is translated to its coordinate-wise median, not its bounding box's
//!   centre. One stray point far away would otherwise decide the frame, and with it the
//!   precision of every coordinate (a point at 10¹⁵ leaves the cloud itself on a grid of 1/8);
//!   the median of each coordinate is that of the points the curve runs through, whatever a
//!   few strays do.
//! - **Scale**: the thinning sums squared distances and their squares (the correlation of
//!   Algorithm 2), so a cloud whose extent is far from 1 overflows or underflows in
//!   `f64` (measured: the sine and spiral of the quality tables reconstruct unchanged scaled
//!   by 10⁻⁷⁰ … 10⁷⁰ and fail beyond 10^±80). A cloud whose robust extent lies outside
//!   [`MIN_EXTENT`]…[`MAX_EXTENT`] is refused by name ([`Error::Scale`]) instead of failing in
//!   a later stage under another name.
//! - **Precision**: coordinates near 10¹⁴ are held to 1/64 in `f64`. When the input's own
//!   resolution at the cloud's position is more than [`MAX_RESOLUTION_SHARE`] of the points'
//!   spacing, rounding has already moved the points by a sizeable share of their spacing and
//!   the curve would differ from the one of the unrounded cloud: refused
//!   ([`Error::Precision`]).

use crate::error::{Error, Result};
use crate::point::{Point, Real};

/// Smallest robust extent of a cloud computed in (see [`extent`]): below it, squared
/// spacings and their squares underflow.
pub const MIN_EXTENT: Real = 1e-50;

/// Largest robust extent of a cloud computed in (see [`extent`]): above it, sums of squared
/// distances and their squares overflow.
pub const MAX_EXTENT: Real = 1e50;

/// Largest resolution of the input's coordinates (the spacing of `f64` values at the cloud's
/// position) as a share of the median nearest-neighbour spacing. Measured on the sine and
/// spiral of the quality tables translated by 10¹²–10¹⁴: a resolution of 0.11 and 0.25 of the
/// spacing moves the curve by 0.08–0.19 half-thicknesses (as much as any other perturbation
/// of the points does), 0.45 of it by 0.64.
pub const MAX_RESOLUTION_SHARE: Real = 0.125;

/// Below this resolution as a share of the extent the spacing is not measured: the input is
/// resolved far below any spacing a cloud of fewer than 10⁹ points can have.
const NEGLIGIBLE_RESOLUTION: Real = 1e-9;

/// The working frame of a cloud: its centre and the cloud moved there.
#[derive(Debug, Clone)]
pub struct LocalFrame<const D: usize> {
    /// The coordinate-wise median of the input (added back to every result).
    pub centre: Point<D>,
    /// The input points minus `centre`.
    pub points: Vec<Point<D>>,
}

/// The robust extent of a cloud about `centre`: the 75th percentile of the points' largest
/// coordinate difference from it (the maximum when that is zero). A few far strays do not
/// change it; the curve's own points decide it. No squares, so it neither overflows nor
/// underflows.
pub fn extent<const D: usize>(points: &[Point<D>], centre: &Point<D>) -> Real {
    let mut d: Vec<Real> = points
        .iter()
        .map(|p| {
            (0..D)
                .map(|k| (p[k] - centre[k]).abs())
                .fold(0.0, Real::max)
        })
        .collect();
    if d.is_empty() {
        return 0.0;
    }
    let q = (3 * d.len()) / 4;
    let q = q.min(d.len() - 1);
    let (_, &mut v, _) = d.select_nth_unstable_by(q, |a, b| a.total_cmp(b));
    if v > 0.0 {
        v
    } else {
        d.iter().cloned().fold(0.0, Real::max)
    }
}

/// The coordinate-wise median of `points` (of the upper middle for an even count).
pub fn median_centre<const D: usize>(points: &[Point<D>]) -> Point<D> {
    std::array::from_fn(|k| {
        let mut c: Vec<Real> = points.iter().map(|p| p[k]).collect();
        if c.is_empty() {
            return 0.0;
        }
        let mid = c.len() / 2;
        let (_, m, _) = c.select_nth_unstable_by(mid, |a, b| a.total_cmp(b));
        *m
    })
}

/// The spacing of `f64` values at magnitude `x`: the step from `|x|` to the next larger
/// `f64`.
pub fn resolution_at(x: Real) -> Real {
    let a = x.abs();
    if !a.is_finite() {
        return Real::INFINITY;
    }
    Real::from_bits(a.to_bits() + 1) - a
}

/// Moves `points` (finite, validated upstream) to their median centre after checking that
/// double precision holds their shape (the module documentation).
///
/// # Errors
/// [`Error::TooFewPoints`] for no points, [`Error::Degenerate`] when all points coincide,
/// [`Error::Scale`] for a robust extent outside [`MIN_EXTENT`]…[`MAX_EXTENT`],
/// [`Error::Precision`] when the input's resolution at the cloud's position exceeds
/// [`MAX_RESOLUTION_SHARE`] of its spacing.
pub fn local_frame<const D: usize>(points: &[Point<D>]) -> Result<LocalFrame<D>> {
    if points.is_empty() {
        return Err(Error::TooFewPoints {
            stage: "reconstruction",
            needed: 3,
            got: 0,
        });
    }
    let centre = median_centre(points);
    let spread = extent(points, &centre);
    let largest = (0..D).map(|k| centre[k].abs()).fold(0.0, Real::max);
    if spread == 0.0 {
        // Beyond 2⁵³ steps of `f64` are 1 or more: points a file gave apart may have been
        // rounded onto one value, and the message says so.
        let resolution = resolution_at(largest);
        return Err(if resolution >= 1.0 {
            Error::Precision {
                magnitude: largest,
                resolution,
                spacing: 0.0,
            }
        } else {
            Error::Degenerate {
                points: points.len(),
            }
        });
    }
    if !(MIN_EXTENT..=MAX_EXTENT).contains(&spread) {
        return Err(Error::Scale {
            extent: spread,
            min: MIN_EXTENT,
            max: MAX_EXTENT,
        });
    }
    let magnitude = largest + spread;
    let resolution = resolution_at(magnitude);
    let neg: Point<D> = std::array::from_fn(|k| -centre[k]);
    let local: Vec<Point<D>> = points.iter().map(|p| crate::point::add(p, &neg)).collect();
    if resolution > NEGLIGIBLE_RESOLUTION * spread {
        let index = crate::neighbours::NeighbourIndex::new(&local)?;
        let spacing = crate::neighbours::median_kth_neighbour_distance(&index, &local, 1, 20_000);
        if resolution > MAX_RESOLUTION_SHARE * spacing {
            return Err(Error::Precision {
                magnitude,
                resolution,
                spacing,
            });
        }
    }
    Ok(LocalFrame {
        centre,
        points: local,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn resolution_is_the_step_to_the_next_double() {
        assert_eq!(resolution_at(1.0), Real::EPSILON);
        assert_eq!(resolution_at(-1.0), Real::EPSILON);
        assert_eq!(resolution_at(1e15), 0.125);
        assert!(resolution_at(0.0) > 0.0);
    }

    #[test]
    fn the_extent_ignores_a_quarter_of_strays() {
        let mut pts: Vec<[Real; 2]> = (0..100).map(|i| [i as Real * 0.01, 0.0]).collect();
        for _ in 0..20 {
            pts.push([1e300, -1e300]);
        }
        let c = median_centre(&pts);
        let e = extent(&pts, &c);
        assert!(e > 0.3 && e < 1.0, "{e}");
    }

    #[test]
    fn a_cloud_of_duplicates_and_a_few_others_has_the_extent_of_the_others() {
        let mut pts = vec![[1.0, 1.0]; 90];
        pts.push([2.0, 1.0]);
        let c = median_centre(&pts);
        assert_eq!(extent(&pts, &c), 1.0);
    }

    #[test]
    fn tiny_huge_and_coarse_clouds_are_refused_by_name() {
        let line = |s: Real, t: Real| -> Vec<[Real; 2]> {
            (0..200)
                .map(|i| {
                    [
                        t + s * (i as Real * 0.01),
                        t + s * ((i * 7 % 13) as Real * 0.001),
                    ]
                })
                .collect()
        };
        assert!(local_frame(&line(1.0, 0.0)).is_ok());
        assert!(local_frame(&line(1e-30, 0.0)).is_ok());
        assert!(local_frame(&line(1e30, 0.0)).is_ok());
        assert!(matches!(
            local_frame(&line(1e-60, 0.0)),
            Err(Error::Scale { .. })
        ));
        assert!(matches!(
            local_frame(&line(1e200, 0.0)),
            Err(Error::Scale { .. })
        ));
        assert!(local_frame(&line(1.0, 1e9)).is_ok());
        assert!(matches!(
            local_frame(&line(1.0, 1e15)),
            Err(Error::Precision { .. })
        ));
        assert!(matches!(
            local_frame(&[[0.0, 0.0]; 5]),
            Err(Error::Degenerate { points: 5 })
        ));
    }
}
