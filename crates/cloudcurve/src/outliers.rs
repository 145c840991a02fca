//! Rejection of scattered outliers before thinning: points cut off from the cloud at its own
//! density scale.
//!
//! The paper assumes every point belongs to the thick curve. Real scans carry stray points —
//! dust, reflections, a second surface seen through a gap — and the MLS step moves each of
//! them somewhere, after which the ordering walk may bridge out to it at an open end (§5
//! bridges gaps up to `2h`). A stray point lies where the cloud is sparse, away from the band.
//!
//! # Algorithm
//! 1. The density scale `s` is the median over the points of the distance to the `k`-th
//!    nearest neighbour (`k = 8`); the link length is `T = factor × s` (`factor = 4`).
//! 2. Points closer than `T` are linked (the components of the EMST cut at edges longer than
//!    `T`: single linkage).
//! 3. Every point of a component with fewer than `2k` points is rejected.
//! 4. So is every point whose `d_k` exceeds `local_factor` (4) × the median `d_k` of the points
//!    within its own `d_k`: a stray point close enough to the band to be linked to it, whose
//!    neighbours are the band's much denser points. Inside the band the ratio stays below
//!    about 2.3 (99.9th percentile 1.7–2.2 on the generated families at 1,000 points).
//!
//! The band is one component (or a few large ones, which the later stages then name): along
//! the curve its points lie far closer than `T`, even at a thin open end where the band is
//! narrower than the spacing and `d_k` itself is large — a test on `d_k` alone would cut those
//! ends off. Outliers scattered uniformly over the bounding box at 2 % of the points are 10–15×
//! sparser than the band on the generated families: fewer than one other outlier lies within
//! `T` of each (the linking is far below percolation), so they form components of a handful
//! of points. Those within `T` of the band join it, and step 4 takes most of them; the rest
//! lie within a few spacings of the band, where they do little harm. Clusters of `2k` or more stray points are kept and left to
//! the later stages (the ordering leaves them unvisited, or the cloud is refused as falling
//! apart into parts).
//!
//! Not part of the paper (Lee 2000 has no outlier step); on by default, turned off with
//! [`OutlierParams::enabled`] (`--keep-outliers` on the command line).
//!
//! # Large clouds
//! Above `work_points` points (the thinning's working-subset size, [`crate::mls::ThinParams`])
//! steps 1–3 run on the same order-independent subset the thinning uses, and every other point
//! is kept when the nearest *kept* subset point `q` lies within the subset's `T` and within
//! [`NEAREST_FACTOR`] × `q`'s `k`-th neighbour distance. The subset is a
//! uniform sample of the cloud, so it sees the same proportion of outliers and the same ratio
//! of densities; the whole test costs one nearest-point query per point.

use crate::error::{Error, Result};
use crate::neighbours::NeighbourIndex;
use crate::point::{Point, Real};
use crate::subset::Subset;
use rayon::prelude::*;
use serde::Serialize;

/// Above the working-subset size, a point further from its nearest kept subset point `q` than
/// this multiple of `q`'s own `k`-th neighbour distance (in the subset) is rejected too: the
/// local test of a subset point, for the points outside the subset. A point of the band has
/// subset points much closer than that (none within `2 d_k(q)` of a point of the band has
/// probability about `e^{-4k}`).
pub const NEAREST_FACTOR: Real = 2.0;

/// Parameters of [`reject_outliers`].
#[derive(Debug, Clone, PartialEq)]
#[non_exhaustive]
pub struct OutlierParams {
    /// Whether to reject at all (default `true`).
    pub enabled: bool,
    /// The neighbour whose distance measures the local density (default 8).
    pub k: usize,
    /// Points closer than this multiple of the median `k`-th neighbour distance are linked
    /// (default 4).
    pub factor: Real,
    /// A point is also rejected when its `k`-th neighbour distance exceeds this multiple of
    /// its neighbours' median one (default 4).
    pub local_factor: Real,
}

impl Default for OutlierParams {
    fn default() -> Self {
        OutlierParams {
            enabled: true,
            k: 8,
            factor: 4.0,
            local_factor: 4.0,
        }
    }
}

crate::setters::with_setters!(OutlierParams {
    with_enabled => enabled: bool,
    with_k => k: usize,
    with_factor => factor: Real,
    with_local_factor => local_factor: Real,
});

impl OutlierParams {
    /// No rejection.
    pub fn disabled() -> Self {
        OutlierParams {
            enabled: false,
            ..Self::default()
        }
    }

    /// Checks the parameters.
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] for `k = 0` (`outlier-k`) or a factor that is not a finite
    /// number > 1 (`outlier-factor`).
    pub fn validate(&self) -> Result<()> {
        if self.k == 0 {
            return Err(Error::InvalidParameter {
                name: "outlier-k",
                value: self.k.to_string(),
                reason: "the density neighbour must be at least the 1st".into(),
            });
        }
        if !(self.factor.is_finite() && self.factor > 1.0) {
            return Err(Error::InvalidParameter {
                name: "outlier-factor",
                value: self.factor.to_string(),
                reason: "must be a finite number greater than 1".into(),
            });
        }
        if !(self.local_factor.is_finite() && self.local_factor > 1.0) {
            return Err(Error::InvalidParameter {
                name: "outlier-local-factor",
                value: self.local_factor.to_string(),
                reason: "must be a finite number greater than 1".into(),
            });
        }
        Ok(())
    }
}

/// What [`reject_outliers`] did.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct OutlierRejection {
    /// Whether the test ran (it is skipped when disabled, for clouds of fewer than `4k` points,
    /// and when the median distance is zero — a cloud made mostly of repeated points).
    pub applied: bool,
    /// `k` of the test.
    pub k: usize,
    /// The factor of the test.
    pub factor: Real,
    /// Median `k`-th neighbour distance (of the working subset for large clouds); 0 when not
    /// applied.
    pub median_distance: Real,
    /// Link length `T = factor × median_distance` (infinite when not applied).
    pub threshold: Real,
    /// Components smaller than this (`2k`) were rejected.
    pub min_component: usize,
    /// Indices of the rejected input points, ascending.
    pub rejected: Vec<u32>,
}

impl OutlierRejection {
    fn skipped(params: &OutlierParams) -> Self {
        OutlierRejection {
            applied: false,
            k: params.k,
            factor: params.factor,
            median_distance: 0.0,
            threshold: Real::INFINITY,
            min_component: 2 * params.k,
            rejected: Vec::new(),
        }
    }

    /// The input points that were kept, as a subset of the `n` input points.
    pub fn kept_subset(&self, n: usize) -> Subset {
        Subset::without(&self.rejected, n)
    }

    /// The points that were kept, in input order.
    pub fn kept<const D: usize>(&self, points: &[Point<D>]) -> Vec<Point<D>> {
        self.kept_subset(points.len()).gather(points)
    }
}

/// Distance from each point of `points` to its `k`-th nearest other point in `index` (which
/// indexes `points`).
fn kth_distances<const D: usize>(
    index: &NeighbourIndex<D>,
    points: &[Point<D>],
    k: usize,
) -> Vec<Real> {
    points
        .par_iter()
        .map(|p| {
            index
                .nearest(p, k + 1)
                .last()
                .map_or(0.0, |&(_, d2)| d2.sqrt())
        })
        .collect()
}

/// Marks the points of components with fewer than `min_size` points, where points closer than
/// `link` are joined ([`crate::emst::components`]: the EMST cut at longer edges).
fn small_components<const D: usize>(points: &[Point<D>], link: Real, min_size: usize) -> Vec<bool> {
    let mut small = vec![false; points.len()];
    for part in crate::emst::components(points, link) {
        if part.len() < min_size {
            for i in part {
                small[i as usize] = true;
            }
        }
    }
    small
}

/// Marks the points whose `d_k` exceeds `factor ×` the median `d_k` of the other points within
/// their own `d_k` (ties included, so the set does not depend on the order of the points),
/// that median floored at `floor`.
fn locally_sparse<const D: usize>(
    index: &NeighbourIndex<D>,
    points: &[Point<D>],
    d: &[Real],
    factor: Real,
    floor: Real,
) -> Vec<bool> {
    points
        .par_iter()
        .enumerate()
        .map_init(Vec::new, |buf: &mut Vec<Real>, (i, p)| {
            buf.clear();
            index.for_each_within(p, d[i], |j, _| {
                if j != i {
                    buf.push(d[j]);
                }
            });
            crate::stats::median_in_place(buf).is_some_and(|local| d[i] > factor * local.max(floor))
        })
        .collect()
}

/// Finds the scattered outliers of `points` (see the [module docs](self)). `work_points` is the
/// size above which the test runs on an order-independent subset.
///
/// The result does not depend on the order of the points (distances and medians only).
///
/// # Algorithm
/// The density-scale linking and local-density test of the [module docs](self#algorithm),
/// on a subset above `work_points` ([module docs](self#large-clouds)). Not part of the
/// paper: Lee 2000 assumes every point belongs to the curve.
///
/// # Errors
/// [`Error::InvalidParameter`] for bad parameters (see [`OutlierParams::validate`]), or when
/// the cloud cannot be indexed.
pub fn reject_outliers<const D: usize>(
    points: &[Point<D>],
    params: &OutlierParams,
    work_points: usize,
) -> Result<OutlierRejection> {
    reject_outliers_mapped(points, params, work_points).map(|(r, _)| r)
}

/// [`reject_outliers`], and when the test ran on a subset and kept every point of it, for
/// every point outside the subset its nearest subset point (an index into the subset; the
/// subset's own points hold `u32::MAX`): the subset is then the thinning's working subset of
/// the same points (the same hash sample when `work_points ≥ 4k`), and this is the nearest
/// working point its first pass would look up again.
pub(crate) fn reject_outliers_mapped<const D: usize>(
    points: &[Point<D>],
    params: &OutlierParams,
    work_points: usize,
) -> Result<(OutlierRejection, Option<Vec<u32>>)> {
    params.validate()?;
    if !params.enabled || points.len() < 4 * params.k {
        return Ok((OutlierRejection::skipped(params), None));
    }
    let work = crate::subset::working_subset(points, work_points.max(4 * params.k));
    let sample: Vec<Point<D>> = work.gather(points);
    let index = NeighbourIndex::new(&sample)?;
    let d = kth_distances(&index, &sample, params.k);
    let med = crate::stats::median_or(&d, Real::NAN);
    if med.is_nan() || med <= 0.0 {
        return Ok((OutlierRejection::skipped(params), None));
    }
    let threshold = params.factor * med;
    let min_component = 2 * params.k;
    let mut isolated = small_components(&sample, threshold, min_component);
    let sparse = locally_sparse(&index, &sample, &d, params.local_factor, 0.25 * med);
    for (out, s) in isolated.iter_mut().zip(&sparse) {
        *out |= *s;
    }
    let mut nearest_kept = None;
    let rejected: Vec<u32> = if work.is_all() {
        (0..points.len())
            .filter(|&i| isolated[i])
            .map(|i| i as u32)
            .collect()
    } else {
        // Points of the subset answer for themselves; every other point is judged by the
        // nearest subset point that was kept.
        let (kept, kept_d): (Vec<Point<D>>, Vec<Real>) = sample
            .iter()
            .zip(&d)
            .zip(&isolated)
            .filter(|&(_, &out)| !out)
            .map(|((p, &di), _)| (*p, di))
            .unzip();
        let kept_index = NeighbourIndex::new(&kept)?;
        let t2 = threshold * threshold;
        // Flag 2 = not yet judged; with each point its nearest kept subset point.
        let mut flags = vec![2u8; points.len()];
        let mut nearest = vec![u32::MAX; points.len()];
        for (i, &out) in work.iter().zip(&isolated) {
            flags[i] = u8::from(out);
        }
        flags
            .par_iter_mut()
            .zip(nearest.par_iter_mut())
            .enumerate()
            .for_each(|(i, (flag, near_q))| {
                if *flag == 2 {
                    *flag = match kept_index.nearest_one(&points[i]) {
                        None => 1,
                        Some((q, d2)) => {
                            *near_q = q as u32;
                            let near = NEAREST_FACTOR * kept_d[q];
                            u8::from(d2 > t2 || d2 > near * near)
                        }
                    };
                }
            });
        let rejected: Vec<u32> = flags
            .iter()
            .enumerate()
            .filter(|(_, &f)| f == 1)
            .map(|(i, _)| i as u32)
            .collect();
        if kept.len() == sample.len() && rejected.is_empty() {
            nearest_kept = Some(nearest);
        }
        rejected
    };
    Ok((
        OutlierRejection {
            applied: true,
            k: params.k,
            factor: params.factor,
            median_distance: med,
            threshold,
            min_component,
            rejected,
        },
        nearest_kept,
    ))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::generate::{curve2, tube3, GenerateParams, Shape2, Shape3};
    use crate::metrics::PolylineIndex;

    /// The outliers added by `add_outliers` are the points further than `r_max` from the centre
    /// (a few land inside the band and are indistinguishable there).
    fn far_from_centre<const D: usize>(
        syn: &crate::generate::Synthetic<D>,
        margin: Real,
    ) -> Vec<bool> {
        let idx = PolylineIndex::new(&syn.centre, syn.closed);
        syn.points
            .iter()
            .map(|p| idx.distance(p) > syn.max_half_thickness * margin)
            .collect()
    }

    #[test]
    fn clean_clouds_lose_nothing() {
        for n in [1000, 20_000] {
            let p = GenerateParams::new().with_points(n).with_seed(3);
            for shape in Shape2::ALL {
                let syn = curve2(shape, &p).unwrap();
                let r = reject_outliers(&syn.points, &OutlierParams::default(), 10_000).unwrap();
                assert!(r.applied);
                assert!(
                    r.rejected.len() <= n / 500,
                    "{shape} n={n}: {} rejected",
                    r.rejected.len()
                );
            }
            for shape in Shape3::ALL {
                let syn = tube3(shape, &p).unwrap();
                let r = reject_outliers(&syn.points, &OutlierParams::default(), 10_000).unwrap();
                assert!(r.rejected.len() <= n / 500, "{shape} n={n}");
            }
        }
    }

    #[test]
    fn scattered_outliers_far_from_the_band_are_rejected() {
        for n in [10_000, 30_000] {
            let p = GenerateParams::new().with_points(n).with_seed(5);
            let mut syn = curve2(Shape2::Spiral, &p).unwrap();
            let added = syn.add_outliers(0.02, 1).unwrap();
            let far = far_from_centre(&syn, 3.0);
            let r = reject_outliers(&syn.points, &OutlierParams::default(), 10_000).unwrap();
            let mut rejected = vec![false; syn.points.len()];
            for &i in &r.rejected {
                rejected[i as usize] = true;
            }
            let missed = far
                .iter()
                .zip(&rejected)
                .filter(|(f, r)| **f && !**r)
                .count();
            let far_count = far.iter().filter(|f| **f).count();
            assert!(
                4 * far_count > added,
                "n={n}: only {far_count} far outliers"
            );
            assert!(
                missed * 20 <= far_count,
                "n={n}: {missed} of {far_count} far outliers kept"
            );
            // Nothing inside the band goes.
            let band = far_from_centre(&syn, 1.0);
            let lost = band
                .iter()
                .zip(&rejected)
                .filter(|(outside, r)| !**outside && **r)
                .count();
            assert!(lost <= n / 500, "n={n}: {lost} band points rejected");
        }
    }

    #[test]
    fn order_does_not_matter() {
        let p = GenerateParams::new().with_points(15_000).with_seed(2);
        let mut syn = tube3(Shape3::Helix, &p).unwrap();
        syn.add_outliers(0.02, 9).unwrap();
        let a = reject_outliers(&syn.points, &OutlierParams::default(), 10_000).unwrap();
        let perm: Vec<usize> = (0..syn.points.len()).rev().collect();
        let shuffled: Vec<_> = perm.iter().map(|&i| syn.points[i]).collect();
        let b = reject_outliers(&shuffled, &OutlierParams::default(), 10_000).unwrap();
        let mut back: Vec<u32> = b
            .rejected
            .iter()
            .map(|&j| perm[j as usize] as u32)
            .collect();
        back.sort_unstable();
        assert_eq!(a.rejected, back);
        assert_eq!(a.threshold, b.threshold);
    }

    #[test]
    fn small_duplicate_and_disabled_clouds_are_left_alone() {
        let few = vec![[0.0, 0.0], [1.0, 0.0], [50.0, 0.0]];
        assert!(
            !reject_outliers(&few, &OutlierParams::default(), 10_000)
                .unwrap()
                .applied
        );
        let dup = vec![[1.0, 2.0, 3.0]; 100];
        let r = reject_outliers(&dup, &OutlierParams::default(), 10_000).unwrap();
        assert!(!r.applied && r.rejected.is_empty());
        let mut line: Vec<[Real; 2]> = (0..200).map(|i| [i as Real, 0.0]).collect();
        line.push([100.0, 500.0]);
        let on = reject_outliers(&line, &OutlierParams::default(), 10_000).unwrap();
        assert_eq!(on.rejected, vec![200]);
        let off = reject_outliers(&line, &OutlierParams::disabled(), 10_000).unwrap();
        assert!(!off.applied && off.rejected.is_empty());
        assert_eq!(on.kept(&line).len(), 200);
    }

    #[test]
    fn bad_parameters_are_named() {
        let e = OutlierParams {
            k: 0,
            ..Default::default()
        }
        .validate()
        .unwrap_err();
        assert!(e.to_string().contains("outlier-k"), "{e}");
        let e = OutlierParams {
            factor: 0.5,
            ..Default::default()
        }
        .validate()
        .unwrap_err();
        assert!(e.to_string().contains("outlier-factor"), "{e}");
    }
}
