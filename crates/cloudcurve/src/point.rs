//! Points, clouds and the small vector arithmetic every stage shares.
//!
//! A point in `D` dimensions is a plain array `[Real; D]` (as in kiddo and rstar), so the
//! whole pipeline is generic over the dimension as a const parameter and the command line
//! dispatches once, at the top, on the dimension it reads from the file.

use crate::error::Error;

/// The scalar type of every coordinate (as parry's `math::Real`).
pub type Real = f64;

/// A point (or vector) in `D` dimensions.
pub type Point<const D: usize> = [Real; D];

/// `a - b`.
#[inline]
pub fn sub<const D: usize>(a: &Point<D>, b: &Point<D>) -> Point<D> {
    std::array::from_fn(|k| a[k] - b[k])
}

/// `a + b`.
#[inline]
pub fn add<const D: usize>(a: &Point<D>, b: &Point<D>) -> Point<D> {
    std::array::from_fn(|k| a[k] + b[k])
}

/// `s * a`.
#[inline]
pub fn scale<const D: usize>(a: &Point<D>, s: Real) -> Point<D> {
    std::array::from_fn(|k| a[k] * s)
}

/// `a + s * b`.
#[inline]
pub fn add_scaled<const D: usize>(a: &Point<D>, b: &Point<D>, s: Real) -> Point<D> {
    std::array::from_fn(|k| a[k] + s * b[k])
}

/// Scalar product.
#[inline]
pub fn dot<const D: usize>(a: &Point<D>, b: &Point<D>) -> Real {
    let mut s = 0.0;
    for k in 0..D {
        s += a[k] * b[k];
    }
    s
}

/// Euclidean norm.
#[inline]
pub fn norm<const D: usize>(a: &Point<D>) -> Real {
    dot(a, a).sqrt()
}

/// Squared Euclidean distance.
#[inline]
pub fn dist2<const D: usize>(a: &Point<D>, b: &Point<D>) -> Real {
    let mut s = 0.0;
    for k in 0..D {
        let d = a[k] - b[k];
        s += d * d;
    }
    s
}

/// Euclidean distance.
#[inline]
pub fn dist<const D: usize>(a: &Point<D>, b: &Point<D>) -> Real {
    dist2(a, b).sqrt()
}

/// `a + t (b - a)`.
#[inline]
pub fn lerp<const D: usize>(a: &Point<D>, b: &Point<D>, t: Real) -> Point<D> {
    std::array::from_fn(|k| a[k] + t * (b[k] - a[k]))
}

/// `a / |a|`, or `None` for a zero (or non-finite) vector.
#[inline]
pub fn normalize<const D: usize>(a: &Point<D>) -> Option<Point<D>> {
    let n = norm(a);
    if n > 0.0 && n.is_finite() {
        Some(scale(a, 1.0 / n))
    } else {
        None
    }
}

/// Distance from `p` to the segment `a`–`b`, and the segment parameter `t ∈ [0, 1]` of the
/// closest point.
#[inline]
pub fn point_segment_distance<const D: usize>(
    p: &Point<D>,
    a: &Point<D>,
    b: &Point<D>,
) -> (Real, Real) {
    let (d2, t) = point_segment_distance2(p, a, b);
    (d2.sqrt(), t)
}

/// Squared distance from `p` to the segment `a`–`b`, and the segment parameter `t ∈ [0, 1]`
/// of the closest point ([`point_segment_distance`] without its square root).
#[inline]
pub fn point_segment_distance2<const D: usize>(
    p: &Point<D>,
    a: &Point<D>,
    b: &Point<D>,
) -> (Real, Real) {
    let ab = sub(b, a);
    let ap = sub(p, a);
    let len2 = dot(&ab, &ab);
    let t = if len2 > 0.0 {
        (dot(&ap, &ab) / len2).clamp(0.0, 1.0)
    } else {
        0.0
    };
    (dist2(p, &add_scaled(a, &ab, t)), t)
}

/// Axis-aligned bounding box of a set of points.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Aabb<const D: usize> {
    /// Smallest coordinate on each axis.
    pub min: Point<D>,
    /// Largest coordinate on each axis.
    pub max: Point<D>,
}

impl<const D: usize> Aabb<D> {
    /// The bounding box of `points`, or `None` when there are none.
    pub fn of(points: &[Point<D>]) -> Option<Self> {
        let first = points.first()?;
        let mut min = *first;
        let mut max = *first;
        for p in points {
            for k in 0..D {
                min[k] = min[k].min(p[k]);
                max[k] = max[k].max(p[k]);
            }
        }
        Some(Aabb { min, max })
    }

    /// Length of the box diagonal.
    pub fn diagonal(&self) -> Real {
        dist(&self.min, &self.max)
    }

    /// Centre of the box.
    pub fn centre(&self) -> Point<D> {
        lerp(&self.min, &self.max, 0.5)
    }
}

/// Checks that every coordinate is finite, naming the first offending point.
///
/// # Errors
/// [`Error::NonFinite`] with the point's index (0-based) and axis.
pub fn validate_finite<const D: usize>(points: &[Point<D>]) -> Result<(), Error> {
    for (i, p) in points.iter().enumerate() {
        for (axis, &c) in p.iter().enumerate() {
            if !c.is_finite() {
                return Err(Error::NonFinite {
                    index: i,
                    axis,
                    value: c,
                });
            }
        }
    }
    Ok(())
}

/// Converts a flat row-major coordinate buffer (`D` values a point) into points.
///
/// # Panics
/// When `coords.len()` is not a multiple of `D` (a programmer error).
pub fn points_from_flat<const D: usize>(coords: &[Real]) -> Vec<Point<D>> {
    assert!(
        coords.len().is_multiple_of(D),
        "flat coordinate buffer length {} is not a multiple of {D}",
        coords.len()
    );
    coords
        .chunks_exact(D)
        .map(|c| std::array::from_fn(|k| c[k]))
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn segment_distance_clamps_to_end_points() {
        let (d, t) = point_segment_distance(&[3.0, 1.0], &[0.0, 0.0], &[2.0, 0.0]);
        assert!((d - 2f64.sqrt()).abs() < 1e-15);
        assert_eq!(t, 1.0);
        let (d, t) = point_segment_distance(&[1.0, 1.0], &[0.0, 0.0], &[0.0, 0.0]);
        assert!((d - 2f64.sqrt()).abs() < 1e-15);
        assert_eq!(t, 0.0);
    }

    #[test]
    fn aabb_of_empty_is_none() {
        assert!(Aabb::<2>::of(&[]).is_none());
    }

    #[test]
    fn validate_finite_names_point_and_axis() {
        let e = validate_finite(&[[0.0, 1.0], [2.0, f64::NAN]]).unwrap_err();
        assert!(matches!(
            e,
            Error::NonFinite {
                index: 1,
                axis: 1,
                ..
            }
        ));
    }
}
