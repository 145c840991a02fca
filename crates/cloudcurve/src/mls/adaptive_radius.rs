//! Neighbourhood size by correlation (paper §3, Algorithm 2 `Collect2`, Figs. 6–8).

use super::collect::{Collector, Connectivity};
use crate::point::{sub, Point, Real};

/// Most growth steps of `H` from `H₀` to `h_max` that a radius search may take: the
/// thinning refuses a given `ε_h` below `(h_max − H₀) / MAX_RADIUS_STEPS` and raises an
/// automatic one to it, so that a tiny `H₀` or `ε_h` cannot make Algorithm 2 loop for hours.
pub const MAX_RADIUS_STEPS: usize = 10_000;

/// Settings of the radius search for one point.
#[derive(Debug, Clone, Copy)]
pub struct RadiusSearch {
    /// Initial radius `H₀`.
    pub h0: Real,
    /// Increment `ε_h`.
    pub eps_h: Real,
    /// Correlation threshold `ρ₀ ∈ (0, 1)`.
    pub rho0: Real,
    /// Largest radius tried (the cap that makes every point terminate).
    pub h_max: Real,
    /// Fewest neighbours before the correlation is trusted (ρ of two points is always 1).
    pub min_neighbours: usize,
    /// Stop growing once the neighbourhood holds this many points.
    pub max_neighbours: usize,
    /// `false` = fixed `H = H₀` (the paper's Fig. 8(b)).
    pub adaptive: bool,
}

/// What the radius search settled on for one point.
#[derive(Debug, Clone, Copy)]
pub struct RadiusOutcome {
    /// The radius used.
    pub h: Real,
    /// The correlation of the final neighbourhood.
    pub rho: Real,
    /// Whether the search stopped at a cap (`h_max` or `max_neighbours`) before `ρ ≥ ρ₀`.
    pub capped: bool,
    /// Whether the search stopped at a *corner*: the neighbourhood as a whole was not
    /// elongated, but both of its halves on either side of the point were (see
    /// [`collect_adaptive`]).
    pub corner: bool,
}

/// Correlation of a 2D-like point set after rotating its principal axis to 45°:
/// `ρ = (λ₁ − λ₂)/(λ₁ + λ₂)` for the two largest covariance eigenvalues (docs/METHOD.md §2.4). In
/// `D ≥ 3` this is the correlation of the set projected onto its regression plane (§4 step 4).
pub fn correlation_from_eigenvalues(l1: Real, l2: Real) -> Real {
    let s = l1 + l2;
    if s > 0.0 {
        ((l1 - l2) / s).clamp(0.0, 1.0)
    } else {
        0.0
    }
}

impl RadiusSearch {
    /// The radius after `h`: `h + ε_h`, at most `h_max`, and `h_max` when the sum rounds back
    /// to `h` (an `ε_h` below half an ulp of `h`), so the search always ends.
    fn grow(&self, h: Real) -> Real {
        let next = (h + self.eps_h).min(self.h_max);
        if next > h {
            next
        } else {
            self.h_max
        }
    }

    /// The stopping rule of Algorithm 2 at radius `h`: done once the set is elongated enough
    /// (or `H` is fixed), or once it is a corner (`corner` is asked only when the set is not
    /// elongated, and decides from the collected offsets), capped at `h_max` or
    /// `max_neighbours`, else `None` (grow on).
    fn decide<const D: usize>(
        &self,
        moments: &Moments<D>,
        h: Real,
        corner: impl FnOnce() -> bool,
    ) -> Option<RadiusOutcome> {
        let rho = if moments.n >= 2 {
            moments.correlation()
        } else {
            0.0
        };
        let outcome = |capped, corner| {
            Some(RadiusOutcome {
                h,
                rho,
                capped,
                corner,
            })
        };
        if !self.adaptive || (moments.n >= self.min_neighbours && rho >= self.rho0) {
            return outcome(false, false);
        }
        if moments.n >= 2 * self.min_neighbours && corner() {
            return outcome(false, true);
        }
        if h >= self.h_max || moments.n >= self.max_neighbours {
            return outcome(true, false);
        }
        None
    }
}

/// Growth of the neighbourhood (as a factor on its size) between two corner tests: the test
/// walks over the whole neighbourhood, so it runs at sizes growing geometrically and costs a
/// few walks over the final neighbourhood in all.
const CORNER_TEST_GROWTH: Real = 1.25;

/// When the corner test of a search runs next: at `next` collected points.
struct CornerSchedule {
    next: usize,
}

impl CornerSchedule {
    fn new(min_neighbours: usize) -> Self {
        CornerSchedule {
            next: 2 * min_neighbours,
        }
    }

    /// Whether the test is due at `n` points (and if so, schedules the next one).
    fn due(&mut self, n: usize) -> bool {
        if n < self.next {
            return false;
        }
        self.next = ((n as Real * CORNER_TEST_GROWTH).ceil() as usize).max(n + 1);
        true
    }
}

/// Whether the offsets `v` (points relative to `P*`, whose principal axis is `axis`) form a
/// *corner*: split by the hyperplane through `P*` normal to `axis`, each half holds at least
/// `min_neighbours` points and [`CORNER_HALF_SHARE`] of them and is elongated on its own
/// (correlation ≥ `rho0`), and the two halves' principal axes differ by more than 30°.
///
/// A neighbourhood centred at a sharp corner of the curve is never elongated as a whole,
/// whatever its radius (its points follow two directions); each of its two arms is. The
/// principal axis of such a set joins the two arms, so the split separates them. A blob or a
/// filled region has halves that are half discs, never elongated, and a straight piece of
/// curve is elongated as a whole long before its halves are, so neither is taken for a corner.
fn is_corner<const D: usize>(
    v: impl Iterator<Item = Point<D>>,
    axis: &Point<D>,
    rho0: Real,
    min_neighbours: usize,
) -> bool {
    let mut halves = [Moments::<D>::default(), Moments::<D>::default()];
    for p in v {
        let side = usize::from(crate::point::dot(&p, axis) < 0.0);
        halves[side].add(&p);
    }
    let n = halves[0].n + halves[1].n;
    let elongated = halves.iter().all(|m| {
        m.n >= min_neighbours
            && m.n as Real >= CORNER_HALF_SHARE * n as Real
            && m.correlation() >= rho0
    });
    // … and the two halves leave `P*` in directions that are not one line.
    elongated && crate::point::dot(&halves[0].axis(), &halves[1].axis()).abs() < CORNER_HALF_COS
}

/// The axes of the two halves of a corner differ by more than 30°.
const CORNER_HALF_COS: Real = 0.866_025_403_784_438_6;

/// Each half of a corner holds at least this share of the neighbourhood: near an open end of
/// a thick curve the half beyond a point off the centre line is a small cap whose directions
/// from the point agree, and that is no corner.
const CORNER_HALF_SHARE: Real = 0.3;

/// Running unweighted moments of the collected set, relative to `P*`.
struct Moments<const D: usize> {
    n: usize,
    sum: [Real; D],
    sq: [[Real; D]; D],
}

impl<const D: usize> Default for Moments<D> {
    fn default() -> Self {
        Moments {
            n: 0,
            sum: [0.0; D],
            sq: [[0.0; D]; D],
        }
    }
}

impl<const D: usize> Moments<D> {
    fn add(&mut self, v: &Point<D>) {
        self.n += 1;
        for a in 0..D {
            self.sum[a] += v[a];
            for b in a..D {
                self.sq[a][b] += v[a] * v[b];
            }
        }
    }

    fn covariance(&self) -> [[Real; D]; D] {
        let n = self.n as Real;
        let mut cov = [[0.0; D]; D];
        for a in 0..D {
            for b in a..D {
                cov[a][b] = self.sq[a][b] / n - self.sum[a] * self.sum[b] / (n * n);
                cov[b][a] = cov[a][b];
            }
        }
        cov
    }

    fn correlation(&self) -> Real {
        let values = top_two_eigenvalues(&self.covariance());
        correlation_from_eigenvalues(values.0, values.1)
    }

    /// The principal axis (unit eigenvector of the largest eigenvalue of the covariance).
    fn axis(&self) -> Point<D> {
        crate::linalg::symmetric_eigen(&self.covariance()).vectors[0]
    }
}

fn top_two_eigenvalues<const D: usize>(cov: &[[Real; D]; D]) -> (Real, Real) {
    if D == 2 {
        // Closed form: cheaper than a Jacobi sweep in the innermost loop.
        let (a, b, c) = (cov[0][0], cov[0][1], cov[1][1]);
        let m = 0.5 * (a + c);
        let d = (0.25 * (a - c) * (a - c) + b * b).sqrt();
        return (m + d, (m - d).max(0.0));
    }
    let e = crate::linalg::symmetric_eigen(cov);
    (
        e.values[0].max(0.0),
        e.values.get(1).copied().unwrap_or(0.0).max(0.0),
    )
}

/// Algorithm 2: starting from `h_start` (`H₀` in the first pass), collect (Algorithm 1) and grow `H` by `ε_h` **while**
/// `ρ < ρ₀`.
///
/// # Algorithm
/// Paper §3, Algorithm 2 (the correlation `ρ` computed from the neighbourhood's principal
/// moments, [`correlation_from_eigenvalues`]), over neighbourhoods collected by Algorithm 1.
/// Departure: the printed loop says `until ρ < ρ₀`; the text ("expand the region until the region has a
/// certain large ρ") and Fig. 7 say the opposite, which is what is implemented (docs/METHOD.md §1.2).
/// The search also stops at `h_max` or once `max_neighbours` points are collected, so every
/// point terminates; such points are reported as `capped`. The collection is incremental, so
/// the whole search costs one walk over the final neighbourhood plus `O(D²)` per step.
pub fn collect_adaptive<const D: usize>(
    collector: &mut Collector,
    points: &[Point<D>],
    connectivity: &Connectivity<'_, D>,
    seed: usize,
    star: &Point<D>,
    search: &RadiusSearch,
    h_start: Real,
) -> RadiusOutcome {
    collector.start(seed, star, points);
    let mut moments = Moments::<D>::default();
    let mut schedule = CornerSchedule::new(search.min_neighbours);
    let mut h = h_start.clamp(search.h0, search.h_max);
    loop {
        let first_new = collector.grow(points, connectivity, h);
        for &(j, _) in &collector.members[first_new..] {
            moments.add(&sub(&points[j as usize], star));
        }
        let members = &collector.members;
        let corner = || {
            schedule.due(moments.n)
                && is_corner(
                    members.iter().map(|&(j, _)| sub(&points[j as usize], star)),
                    &moments.axis(),
                    search.rho0,
                    search.min_neighbours,
                )
        };
        if let Some(outcome) = search.decide(&moments, h, corner) {
            return outcome;
        }
        h = search.grow(h);
    }
}

/// Algorithm 2 over plain ball neighbourhoods given as a list of neighbours sorted by
/// distance (`(index, squared distance)`, as a k-nearest query returns them): the same radius
/// [`collect_adaptive`] finds with [`Connectivity::Ball`], from one query instead of one per
/// growth step. A list holding `max_neighbours` entries counts as capped once exhausted.
pub fn ball_radius_from_sorted<const D: usize>(
    points: &[Point<D>],
    star: &Point<D>,
    sorted: &[(usize, Real)],
    search: &RadiusSearch,
    h_start: Real,
) -> RadiusOutcome {
    let mut moments = Moments::<D>::default();
    let mut schedule = CornerSchedule::new(search.min_neighbours);
    let mut h = h_start.clamp(search.h0, search.h_max);
    let mut k = 0;
    loop {
        while k < sorted.len() && sorted[k].1 < h * h {
            moments.add(&sub(&points[sorted[k].0], star));
            k += 1;
        }
        let corner = || {
            schedule.due(moments.n)
                && is_corner(
                    sorted[..k].iter().map(|&(j, _)| sub(&points[j], star)),
                    &moments.axis(),
                    search.rho0,
                    search.min_neighbours,
                )
        };
        if let Some(outcome) = search.decide(&moments, h, corner) {
            return outcome;
        }
        h = search.grow(h);
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::neighbours::NeighbourIndex;
    use crate::rng::Rng;

    /// `n` points uniform in `[-x, x] × [-y, y]`, drawn by `rng`.
    fn uniform_box(rng: &mut Rng, n: usize, x: Real, y: Real) -> Vec<[Real; 2]> {
        (0..n)
            .map(|_| [rng.range(-x, x), rng.range(-y, y)])
            .collect()
    }

    /// The neighbour index of `pts` and a collector for them.
    fn index_and_collector(pts: &[[Real; 2]]) -> (NeighbourIndex<2>, Collector) {
        (NeighbourIndex::new(pts).unwrap(), Collector::new(pts.len()))
    }

    /// The adaptive search of the tests, with `H₀ = ε_h = 0.05` and `ρ₀ = 0.7` unless set.
    const SEARCH: RadiusSearch = RadiusSearch {
        h0: 0.05,
        eps_h: 0.05,
        rho0: 0.7,
        h_max: 3.0,
        min_neighbours: 12,
        max_neighbours: 400,
        adaptive: true,
    };

    #[test]
    fn correlation_of_a_line_is_one_and_of_a_disc_is_zero() {
        assert_eq!(correlation_from_eigenvalues(1.0, 0.0), 1.0);
        assert_eq!(correlation_from_eigenvalues(1.0, 1.0), 0.0);
        assert_eq!(correlation_from_eigenvalues(0.0, 0.0), 0.0);
    }

    #[test]
    fn correlation_equals_pearson_after_rotation_to_45_degrees() {
        // The paper rotates the set so its regression line is at 45° and takes Pearson's ρ.
        let mut rng = Rng::new(11);
        let pts: Vec<[Real; 2]> = (0..500)
            .map(|_| {
                let (t, s) = (rng.range(-3.0, 3.0), rng.range(-0.5, 0.5));
                [0.8 * t - 0.6 * s, 0.6 * t + 0.8 * s]
            })
            .collect();
        let mut m = Moments::<2> {
            n: 0,
            sum: [0.0; 2],
            sq: [[0.0; 2]; 2],
        };
        pts.iter().for_each(|p| m.add(p));
        // rotate principal axis (0.8, 0.6) to 45°
        let theta = 0.6f64.atan2(0.8);
        let r = std::f64::consts::FRAC_PI_4 - theta;
        let rot: Vec<[Real; 2]> = pts
            .iter()
            .map(|p| {
                [
                    r.cos() * p[0] - r.sin() * p[1],
                    r.sin() * p[0] + r.cos() * p[1],
                ]
            })
            .collect();
        let n = rot.len() as Real;
        let mx = rot.iter().map(|p| p[0]).sum::<Real>() / n;
        let my = rot.iter().map(|p| p[1]).sum::<Real>() / n;
        let sxy = rot.iter().map(|p| (p[0] - mx) * (p[1] - my)).sum::<Real>();
        let sxx = rot.iter().map(|p| (p[0] - mx).powi(2)).sum::<Real>();
        let syy = rot.iter().map(|p| (p[1] - my).powi(2)).sum::<Real>();
        let pearson = sxy / (sxx * syy).sqrt();
        assert!(
            (pearson - m.correlation()).abs() < 0.02,
            "{pearson} vs {}",
            m.correlation()
        );
    }

    #[test]
    fn sorted_ball_search_equals_the_incremental_one() {
        let pts = uniform_box(&mut Rng::new(8), 3000, 10.0, 0.3);
        let (index, mut c) = index_and_collector(&pts);
        let conn = Connectivity::Ball(&index);
        for i in (0..pts.len()).step_by(97) {
            let a = collect_adaptive(&mut c, &pts, &conn, i, &pts[i], &SEARCH, 0.05);
            let sorted = index.nearest(&pts[i], SEARCH.max_neighbours);
            let b = ball_radius_from_sorted(&pts, &pts[i], &sorted, &SEARCH, 0.05);
            assert_eq!(a.h, b.h, "point {i}");
            assert_eq!(a.capped, b.capped, "point {i}");
        }
    }

    #[test]
    fn radius_grows_with_thickness_and_stops_at_the_cap() {
        let mut rng = Rng::new(5);
        for (half, want_min) in [(0.1, 0.2), (0.4, 0.8)] {
            let pts = uniform_box(&mut rng, 4000, 10.0, half);
            let (index, mut c) = index_and_collector(&pts);
            let conn = Connectivity::Ball(&index);
            let search = RadiusSearch {
                h_max: 5.0,
                min_neighbours: 6,
                max_neighbours: 100_000,
                ..SEARCH
            };
            let centre = (0..pts.len()).find(|&i| pts[i][0].abs() < 1.0).unwrap();
            let out = collect_adaptive(
                &mut c,
                &pts,
                &conn,
                centre,
                &pts[centre],
                &search,
                search.h0,
            );
            assert!(!out.capped && out.rho >= 0.7);
            assert!(
                out.h > want_min && out.h < 4.0 * want_min,
                "half {half}: H {}",
                out.h
            );
            let capped = collect_adaptive(
                &mut c,
                &pts,
                &conn,
                centre,
                &pts[centre],
                &RadiusSearch {
                    h_max: 0.1,
                    ..search
                },
                search.h0,
            );
            assert!(capped.capped && capped.h <= 0.1);
        }
    }

    /// An `ε_h` below half an ulp of `H` used to leave `H` unchanged forever (found by the
    /// fuzzing of RELIABILITY.md); the search now jumps to `h_max` instead.
    #[test]
    fn an_increment_that_rounds_away_still_ends_at_the_cap() {
        // Noise: never elongated, so the search grows to the cap.
        let pts = uniform_box(&mut Rng::new(3), 50, 1.0, 1.0);
        let (index, mut c) = index_and_collector(&pts);
        let conn = Connectivity::Ball(&index);
        let search = RadiusSearch {
            h0: 1.0,
            eps_h: 1e-19,
            rho0: 0.99,
            h_max: 2.0,
            max_neighbours: 1000,
            ..SEARCH
        };
        let a = collect_adaptive(&mut c, &pts, &conn, 0, &pts[0], &search, 1.0);
        assert!(a.capped && a.h == 2.0, "{a:?}");
        let sorted = index.nearest(&pts[0], 50);
        let b = ball_radius_from_sorted(&pts, &pts[0], &sorted, &search, 1.0);
        assert!(b.capped && b.h == 2.0, "{b:?}");
    }
}
