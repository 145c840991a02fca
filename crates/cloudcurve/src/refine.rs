//! Every point counts: the curve found on a working subset is refined by a local regression
//! over all kept input points (docs/METHOD.md §2.8c). Not in the paper.
//!
//! Above [`crate::mls::ThinParams::work_points`] points the thinning runs on a subset and the
//! other points only follow it, so the curve is no better at 10⁶ points than at 10⁴. Here the
//! curve is known; what is left is to find its centre more precisely, and that is what many
//! points give:
//!
//! 1. every kept point gets its foot on the curve (on a polyline of it with
//!    [`FOOT_CHORDS_PER_WINDOW`] chords per window, 64 to 4,096), as arc length from the start;
//! 2. stations are set every quarter of a window `w` along the curve; at each, the points
//!    whose foot lies within `w` are taken in the curve's local frame there (`x` along the
//!    tangent, `y` across, one or two coordinates) and `y = a + b x + c x²` is fitted by
//!    weighted least squares (biweight in `x`), the paper's local quadratic (§2) over every
//!    point instead of a neighbourhood of the subset;
//! 3. the centre is `a`. No correction for the density of a band that is uniform per area is
//!    needed: on a bend more of the band lies outside (by `1 − κ s` per unit of arc), but
//!    the arc at offset `s` is shorter by the same factor per unit of `x`, so per unit of `x`
//!    the points are uniform across (measured: a correction by `κ Var(s)` tripled the error
//!    of the stations on a 10⁵-point sine, 0.009 → 0.032 r). A station of an open curve
//!    within a window of an end sees points on one side only; it takes the curvature of the
//!    nearest station with a whole window and fits only `a + b x`;
//! 4. the B-spline is fitted again through the stations (they are ordered), with a
//!    tolerance of twice their standard error.

use crate::bspline::BSpline;
use crate::point::{add_scaled, dot, normalize, sub, Point, Real};
use rayon::prelude::*;

/// A station's second fit leaves out points further across from its first fit than this many
/// standard deviations (a uniform band reaches 1.73, Gaussian noise has 1.2 % beyond 2.5).
pub const TRIM: Real = 2.5;

/// Chords per window length of the polyline the feet are found on.
pub const FOOT_CHORDS_PER_WINDOW: Real = 16.0;

/// Stations per window length.
pub const STATIONS_PER_WINDOW: usize = 4;

/// Fewest points (in effective count, `(Σw)² / Σw²`) a station's regression needs; a station
/// with fewer keeps its place on the curve.
pub const MIN_STATION_POINTS: Real = 50.0;

/// A refined station: its position, and the standard error of its offset.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Station<const D: usize> {
    /// The refined centre.
    pub position: Point<D>,
    /// Standard error of the fitted offset (0 when it was not refined).
    pub standard_error: Real,
    /// Whether the regression ran (enough points).
    pub refined: bool,
}

/// Arc length of a curve as a function of its parameter, from a table of chords.
struct ArcTable<const D: usize> {
    params: Vec<Real>,
    points: Vec<Point<D>>,
    lengths: Vec<Real>,
}

impl<const D: usize> ArcTable<D> {
    fn new(curve: &BSpline<D>, samples: usize) -> Self {
        let (lo, hi) = curve.domain();
        let m = samples.max(2);
        let params: Vec<Real> = (0..=m)
            .map(|j| lo + (hi - lo) * j as Real / m as Real)
            .collect();
        let pts: Vec<Point<D>> = params.iter().map(|&u| curve.evaluate(u)).collect();
        let mut lengths = Vec::with_capacity(m + 1);
        let mut total = 0.0;
        lengths.push(0.0);
        for w in pts.windows(2) {
            total += crate::point::dist(&w[0], &w[1]);
            lengths.push(total);
        }
        ArcTable {
            params,
            points: pts,
            lengths,
        }
    }

    fn total(&self) -> Real {
        *self.lengths.last().unwrap_or(&0.0)
    }

    /// Parameter at arc length `s`.
    fn param_at(&self, s: Real) -> Real {
        let l = &self.lengths;
        let j = l.partition_point(|&x| x <= s).clamp(1, l.len() - 1) - 1;
        let span = l[j + 1] - l[j];
        let f = if span > 0.0 {
            ((s - l[j]) / span).clamp(0.0, 1.0)
        } else {
            0.0
        };
        self.params[j] + f * (self.params[j + 1] - self.params[j])
    }
}

/// An orthonormal basis of the plane (3D) or line (2D) perpendicular to the unit tangent `t`.
fn normal_basis<const D: usize>(t: &Point<D>) -> Vec<Point<D>> {
    let mut out: Vec<Point<D>> = Vec::with_capacity(D - 1);
    for axis in 0..D {
        if out.len() == D - 1 {
            break;
        }
        let mut e = [0.0; D];
        e[axis] = 1.0;
        let mut v = add_scaled(&e, t, -dot(&e, t));
        for b in &out {
            v = add_scaled(&v, b, -dot(&v, b));
        }
        if let Some(n) = normalize(&v) {
            if crate::point::norm(&v) > 0.3 {
                out.push(n);
            }
        }
    }
    out
}

/// The stations of `curve` refined over `points` (see the module documentation), in curve
/// order, about `window / STATIONS_PER_WINDOW` apart; `closed` curves wrap their windows.
pub fn refine_stations<const D: usize>(
    curve: &BSpline<D>,
    closed: bool,
    points: &[Point<D>],
    window: Real,
) -> Vec<Station<D>> {
    let table = ArcTable::new(curve, 4096);
    let length = table.total();
    if !(length > 0.0 && window > 0.0) || points.is_empty() {
        return Vec::new();
    }
    // The feet need only place each point in its windows (its weight comes from its own
    // coordinates in the station's frame), so the closest point of a polyline through every
    // `stride`-th point of the table is foot enough, and an index over it makes it O(log n).
    // Chords of about `window / FOOT_CHORDS_PER_WINDOW`: finer ones would only make a query
    // visit more of the index (every chord within the point's distance from the curve, up to
    // the half-thickness), coarser ones misplace a foot by their sagitta.
    let chords = ((length / window) * FOOT_CHORDS_PER_WINDOW).clamp(64.0, 4096.0) as usize;
    let stride = (4096 / chords).max(1);
    let last = table.points.len() - 1;
    let mut vertices: Vec<usize> = (0..=last).step_by(stride).collect();
    if vertices.last() != Some(&last) {
        vertices.push(last);
    }
    let coarse: Vec<Point<D>> = vertices.iter().map(|&j| table.points[j]).collect();
    let line = crate::metrics::PolylineIndex::new(&coarse, false);
    let feet: Vec<Real> = points
        .par_iter()
        .map(|q| {
            line.closest(q).map_or(0.0, |c| {
                let j = c.segment.min(vertices.len() - 2);
                let (a, b) = (table.lengths[vertices[j]], table.lengths[vertices[j + 1]]);
                a + c.t * (b - a)
            })
        })
        .collect();
    let k = ((length / window) * STATIONS_PER_WINDOW as Real)
        .ceil()
        .max(2.0) as usize;
    let stations: Vec<Real> = if closed {
        (0..k).map(|j| length * j as Real / k as Real).collect()
    } else {
        (0..=k).map(|j| length * j as Real / k as Real).collect()
    };
    // Points by bin of one station spacing, for the windows.
    let spacing = length / k as Real;
    let bins = k + 1;
    let bin_of = |s: Real| ((s / spacing) as usize).min(bins - 1);
    let mut starts = vec![0usize; bins + 1];
    for &s in &feet {
        starts[bin_of(s) + 1] += 1;
    }
    for b in 0..bins {
        starts[b + 1] += starts[b];
    }
    // Each point with its foot, laid out bin after bin: a window reads its bins as
    // contiguous memory (indices into the points would make every visit a cache miss at
    // 10⁷ points, most of this stage's time).
    let mut binned: Vec<(Real, Point<D>)> = vec![(0.0, [0.0; D]); points.len()];
    let mut fill = starts.clone();
    for (p, &s) in points.iter().zip(&feet) {
        let b = bin_of(s);
        binned[fill[b]] = (s, *p);
        fill[b] += 1;
    }
    drop(feet);
    let reach = (window / spacing).ceil() as isize;
    // `trim`: the first fit's coefficients per normal axis and the largest squared residual
    // kept (a second pass leaves out the points further from the first fit).
    let sums = |s0: Real, trim: Option<&Trim>| -> Option<Sums<D>> {
        let u = table.param_at(s0);
        let c = curve.evaluate(u);
        let t = normalize(&curve.derivative(u, 1))?;
        let normals = normal_basis(&t);
        let centre_bin = bin_of(s0) as isize;
        let mut out = Sums {
            centre: c,
            normals,
            m: [0.0; 5],
            r: vec![[0.0; 3]; D - 1],
            yy: vec![0.0; D - 1],
            w2: 0.0,
        };
        for db in -reach..=reach {
            let mut b = centre_bin + db;
            if closed {
                b = b.rem_euclid(k as isize);
            } else if b < 0 || b >= bins as isize {
                continue;
            }
            let b = b as usize;
            for (foot, p) in &binned[starts[b]..starts[b + 1]] {
                let mut ds = foot - s0;
                if closed {
                    ds -= length * (ds / length).round();
                }
                if ds.abs() >= window {
                    continue;
                }
                let d = sub(p, &c);
                let x = dot(&d, &t);
                let z = 1.0 - (x / window).powi(2);
                if z <= 0.0 {
                    continue;
                }
                if let Some(trim) = trim {
                    let e2: Real = out
                        .normals
                        .iter()
                        .zip(&trim.coefficients)
                        .map(|(n, k)| (dot(&d, n) - (k[0] + k[1] * x + k[2] * x * x)).powi(2))
                        .sum();
                    if e2 > trim.limit {
                        continue;
                    }
                }
                let w = z * z;
                let mut xp = 1.0;
                for mk in out.m.iter_mut() {
                    *mk += w * xp;
                    xp *= x;
                }
                for (j, n) in out.normals.iter().enumerate() {
                    let y = dot(&d, n);
                    out.r[j][0] += w * y;
                    out.r[j][1] += w * y * x;
                    out.r[j][2] += w * y * x * x;
                    out.yy[j] += w * y * y;
                }
                out.w2 += w * w;
            }
        }
        Some(out)
    };
    // A station of an open curve within a window of an end sees points on one side only: its
    // quadratic would be an extrapolation. It takes the curvature of the nearest station with
    // a whole window and fits only the offset and slope.
    let whole = |s0: Real| closed || (s0 >= window && s0 <= length - window);
    // One station: a fit, then a second without the points more than `TRIM` standard
    // deviations across from it (strays the outlier step left next to the band).
    let station = |s0: Real, curvature: Option<Point<D>>| -> Option<Solved<D>> {
        let first = sums(s0, None)?.solve(curvature)?;
        let trim = Trim {
            coefficients: first.coefficients.clone(),
            limit: TRIM * TRIM * first.variance,
        };
        sums(s0, Some(&trim))?.solve(curvature)
    };
    let first: Vec<Option<Solved<D>>> = stations
        .par_iter()
        .map(|&s0| if whole(s0) { station(s0, None) } else { None })
        .collect();
    let nearest_whole = |j: usize| -> Option<Point<D>> {
        (0..stations.len())
            .filter(|&i| first[i].is_some())
            .min_by_key(|&i| i.abs_diff(j))
            .and_then(|i| first[i].as_ref().map(|s| s.curvature))
    };
    stations
        .par_iter()
        .enumerate()
        .map(|(j, &s0)| {
            let solved = match &first[j] {
                Some(s) => Some(s.clone()),
                None if !whole(s0) => nearest_whole(j).and_then(|k| station(s0, Some(k))),
                None => None,
            };
            match solved {
                Some(s) => Station {
                    position: s.position,
                    standard_error: s.standard_error,
                    refined: true,
                },
                None => Station {
                    position: curve.evaluate(table.param_at(s0)),
                    standard_error: 0.0,
                    refined: false,
                },
            }
        })
        .collect()
}

/// The points a station's second fit keeps: residual within [`TRIM`] standard deviations of
/// the first.
struct Trim {
    coefficients: Vec<[Real; 3]>,
    limit: Real,
}

/// The weighted sums of one station's window, in its local frame.
struct Sums<const D: usize> {
    /// The curve's point at the station.
    centre: Point<D>,
    /// The normal axes there.
    normals: Vec<Point<D>>,
    /// `Σ w xᵏ`, `k = 0…4`.
    m: [Real; 5],
    /// `Σ w y_j [1, x, x²]` per normal axis.
    r: Vec<[Real; 3]>,
    /// `Σ w y_j²` per normal axis.
    yy: Vec<Real>,
    /// `Σ w²`.
    w2: Real,
}

/// A station's regression.
#[derive(Debug, Clone)]
struct Solved<const D: usize> {
    position: Point<D>,
    standard_error: Real,
    /// The curvature vector `y″` (towards the centre of curvature).
    curvature: Point<D>,
    /// `(a, b, c)` of `y_j = a + b x + c x²` per normal axis.
    coefficients: Vec<[Real; 3]>,
    /// The residual variance across (summed over the normal axes).
    variance: Real,
}

impl<const D: usize> Sums<D> {
    /// The regression: `y = a + b x + c x²` per axis, or with the curvature vector given,
    /// `y − (κ_j / 2) x² = a + b x`; the station moves to `a`.
    fn solve(&self, curvature: Option<Point<D>>) -> Option<Solved<D>> {
        let m = &self.m;
        let n_eff = if self.w2 > 0.0 {
            m[0] * m[0] / self.w2
        } else {
            0.0
        };
        if n_eff < MIN_STATION_POINTS {
            return None;
        }
        let axes = self.normals.len();
        let mut offsets = vec![0.0; axes];
        let mut kappa = vec![0.0; axes];
        let mut coefficients = vec![[0.0; 3]; axes];
        let mut variance = 0.0;
        let inv00;
        match curvature {
            None => {
                let a = [[m[0], m[1], m[2]], [m[1], m[2], m[3]], [m[2], m[3], m[4]]];
                let inv = invert3(&a)?;
                inv00 = inv[0][0];
                for j in 0..axes {
                    let r = &self.r[j];
                    let coef: [Real; 3] =
                        std::array::from_fn(|p| (0..3).map(|q| inv[p][q] * r[q]).sum());
                    let rss = self.yy[j] - (0..3).map(|q| coef[q] * r[q]).sum::<Real>();
                    variance += rss.max(0.0) / m[0];
                    offsets[j] = coef[0];
                    kappa[j] = 2.0 * coef[2];
                    coefficients[j] = coef;
                }
            }
            Some(kv) => {
                let det = m[0] * m[2] - m[1] * m[1];
                if det.is_nan() || det <= 1e-12 * m[0] * m[2] {
                    return None;
                }
                inv00 = m[2] / det;
                for j in 0..axes {
                    let kj = dot(&kv, &self.normals[j]);
                    let c = 0.5 * kj;
                    let r0 = self.r[j][0] - c * m[2];
                    let r1 = self.r[j][1] - c * m[3];
                    let yy = self.yy[j] - 2.0 * c * self.r[j][2] + c * c * m[4];
                    let a = (m[2] * r0 - m[1] * r1) / det;
                    let b = (m[0] * r1 - m[1] * r0) / det;
                    let rss = yy - (a * r0 + b * r1);
                    variance += rss.max(0.0) / m[0];
                    offsets[j] = a;
                    kappa[j] = kj;
                    coefficients[j] = [a, b, c];
                }
            }
        }
        let per_axis = variance / axes as Real;
        let mut position = self.centre;
        let mut curvature = [0.0; D];
        for (j, n) in self.normals.iter().enumerate() {
            // The mean lies κ·Var(s) outside the centre; κ⃗ = y″ points inwards.
            position = add_scaled(&position, n, offsets[j]);
            curvature = add_scaled(&curvature, n, kappa[j]);
        }
        // The intercept's variance, σ² (A⁻¹ B A⁻¹)₀₀ with B = Σ w² …, as σ² inv₀₀ Σw² / Σw.
        let standard_error = (per_axis * inv00 * self.w2 / m[0]).max(0.0).sqrt();
        Some(Solved {
            position,
            standard_error,
            curvature,
            coefficients,
            variance,
        })
    }
}

/// The inverse of a symmetric 3 × 3 matrix, `None` when it is (nearly) singular.
fn invert3(a: &[[Real; 3]; 3]) -> Option<[[Real; 3]; 3]> {
    let c = |i: usize, j: usize| {
        let (i1, i2) = ((i + 1) % 3, (i + 2) % 3);
        let (j1, j2) = ((j + 1) % 3, (j + 2) % 3);
        a[i1][j1] * a[i2][j2] - a[i1][j2] * a[i2][j1]
    };
    let det = a[0][0] * c(0, 0) + a[0][1] * c(0, 1) + a[0][2] * c(0, 2);
    let scale = a[0][0] * a[1][1] * a[2][2];
    if !det.is_finite() || det.abs() <= 1e-12 * scale.abs() {
        return None;
    }
    Some(std::array::from_fn(|i| {
        std::array::from_fn(|j| c(j, i) / det)
    }))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::bspline::{fit, FitParams};
    use crate::rng::Rng;

    /// `n` points uniform per area (as a scanned band is) within `r` of the curve
    /// `centre(t)`, `t ∈ [0, 1]`, cut square at its ends; and the dense centre.
    fn band(
        n: usize,
        r: Real,
        seed: u64,
        centre: impl Fn(Real) -> [Real; 2],
    ) -> (Vec<Point<2>>, Vec<Point<2>>) {
        let truth: Vec<Point<2>> = (0..=4000).map(|i| centre(i as Real / 4000.0)).collect();
        let line = crate::metrics::PolylineIndex::new(&truth, false);
        let b = crate::point::Aabb::of(&truth).unwrap();
        let mut rng = Rng::new(seed);
        let mut pts = Vec::with_capacity(n);
        while pts.len() < n {
            let p = [
                rng.range(b.min[0] - r, b.max[0] + r),
                rng.range(b.min[1] - r, b.max[1] + r),
            ];
            let Some(c) = line.closest(&p) else {
                continue;
            };
            let inside = c.distance <= r && c.segment > 0 && c.segment < truth.len() - 2;
            if inside {
                pts.push(p);
            }
        }
        (pts, truth)
    }

    fn distance_to(truth: &[Point<2>], p: &Point<2>) -> Real {
        crate::metrics::polyline_distance(&[*p], truth, false)[0]
    }

    #[test]
    fn stations_of_a_dense_band_lie_on_its_centre() {
        let sine = |t: Real| [6.0 * t, (6.0 * t).sin()];
        let (pts, truth) = band(200_000, 0.2, 5, sine);
        // A curve 0.05 (a quarter of the half-thickness) off the centre.
        let rough: Vec<Point<2>> = (0..40)
            .map(|i| {
                let p = sine(i as Real / 39.0);
                [p[0], p[1] + 0.05]
            })
            .collect();
        let curve = fit(&rough, &FitParams::default().with_control_points(Some(14)))
            .unwrap()
            .curve;
        let stations = refine_stations(&curve, false, &pts, 0.6);
        assert!(stations.len() > 30);
        assert!(stations.iter().all(|s| s.refined && s.standard_error > 0.0));
        let errors: Vec<Real> = stations
            .iter()
            .map(|s| distance_to(&truth, &s.position))
            .collect();
        let k = errors.len();
        // The stations within a window of an end fit a line to one side (with the nearest
        // whole station's curvature): looser than the others.
        let ends = errors[0].max(errors[k - 1]);
        let worst = errors[1..k - 1].iter().cloned().fold(0.0, Real::max);
        let median = crate::stats::median_or(&errors, 1.0);
        assert!(ends < 0.05, "ends {ends}");
        assert!(
            worst < 0.01 && median < 0.003,
            "worst {worst}, median {median}"
        );
    }

    #[test]
    fn strays_beside_the_band_do_not_move_the_stations() {
        let arc = |t: Real| {
            let a = 2.5 * t;
            [3.0 * a.cos(), 3.0 * a.sin()]
        };
        let (mut pts, truth) = band(100_000, 0.2, 6, arc);
        let clean = {
            let rough: Vec<Point<2>> = (0..30).map(|i| arc(i as Real / 29.0)).collect();
            fit(&rough, &FitParams::default().with_control_points(Some(10)))
                .unwrap()
                .curve
        };
        let before = refine_stations(&clean, false, &pts, 0.6);
        // 1 % strays 3–5 half-thicknesses outside the band.
        let mut rng = Rng::new(9);
        for _ in 0..1000 {
            let c = arc(rng.uniform());
            let out = 1.0 + rng.range(0.6, 1.0) / 3.0;
            pts.push([c[0] * out, c[1] * out]);
        }
        let after = refine_stations(&clean, false, &pts, 0.6);
        let moved = before
            .iter()
            .zip(&after)
            .map(|(a, b)| crate::point::dist(&a.position, &b.position))
            .fold(0.0, Real::max);
        let worst = after
            .iter()
            .map(|s| distance_to(&truth, &s.position))
            .fold(0.0, Real::max);
        assert!(moved < 0.01 && worst < 0.02, "moved {moved}, worst {worst}");
    }

    #[test]
    fn a_closed_curve_wraps_its_windows() {
        let circle = |t: Real| {
            let a = std::f64::consts::TAU * t;
            [2.0 * a.cos(), 2.0 * a.sin()]
        };
        let (pts, _) = band(100_000, 0.2, 7, circle);
        let rough: Vec<Point<2>> = (0..24)
            .map(|i| {
                let p = circle(i as Real / 24.0);
                [p[0] * 1.03, p[1] * 1.03]
            })
            .collect();
        let curve = fit(
            &rough,
            &FitParams::default()
                .with_closed(true)
                .with_control_points(Some(12)),
        )
        .unwrap()
        .curve;
        let stations = refine_stations(&curve, true, &pts, 0.6);
        let errs: Vec<Real> = stations
            .iter()
            .map(|s| (crate::point::norm(&s.position) - 2.0).abs())
            .collect();
        let worst = errs.iter().cloned().fold(0.0, Real::max);
        assert!(worst < 0.01, "{worst}");
        // No station repeats the first: the windows wrap instead.
        let first = stations[0].position;
        let last = stations[stations.len() - 1].position;
        assert!(crate::point::dist(&first, &last) > 0.05);
    }

    #[test]
    fn too_few_points_leave_the_curve_as_it_was() {
        let rough: Vec<Point<2>> = (0..10).map(|i| [i as Real, 0.0]).collect();
        let curve = fit(&rough, &FitParams::default()).unwrap().curve;
        let pts: Vec<Point<2>> = (0..30).map(|i| [i as Real * 0.3, 0.1]).collect();
        let stations = refine_stations(&curve, false, &pts, 1.0);
        assert!(stations.iter().all(|s| !s.refined));
        assert!(refine_stations(&curve, false, &[], 1.0).is_empty());
    }
}
