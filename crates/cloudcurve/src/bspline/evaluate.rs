//! Evaluation (de Boor), derivatives, sampling and point projection.

use super::basis::{ders_basis_funs, find_span};
use super::BSpline;
use crate::point::{add_scaled, dist2, dot, point_segment_distance, sub, Aabb, Point, Real};

/// Coarse samples per non-empty knot span used to seed the projection.
const SAMPLES_PER_SPAN: usize = 8;
/// Lower bound on the coarse samples of the whole curve.
const MIN_SAMPLES: usize = 64;
/// Number of best coarse segments refined by Newton's method.
const CANDIDATES: usize = 3;

impl<const D: usize> BSpline<D> {
    /// Maps `u` into the domain: clamped for an open curve, wrapped for a closed one; `None`
    /// for NaN (and for an infinite parameter on a closed curve).
    fn to_domain(&self, u: Real) -> Option<Real> {
        let (a, b) = self.domain();
        if u.is_nan() {
            return None;
        }
        if !self.closed {
            return Some(u.clamp(a, b));
        }
        if !u.is_finite() {
            return None;
        }
        if (a..=b).contains(&u) {
            return Some(u);
        }
        let w = a + (u - a).rem_euclid(b - a);
        Some(if w >= b { a } else { w })
    }

    /// The point `C(u)` by de Boor's algorithm (P&T §3.2, A3.1 in triangular form).
    ///
    /// `u` outside the domain is clamped to it for an open curve and wrapped by the period for
    /// a closed one; a NaN parameter gives a NaN point. `O(p²)`.
    pub fn evaluate(&self, u: Real) -> Point<D> {
        let Some(u) = self.to_domain(u) else {
            return [Real::NAN; D];
        };
        let p = self.degree;
        let t = &self.knots;
        let k = find_span(t, p, self.control_points.len(), u);
        let mut d: Vec<Point<D>> = self.control_points[k - p..=k].to_vec();
        for r in 1..=p {
            for j in (r..=p).rev() {
                let lo = t[j + k - p];
                let alpha = (u - lo) / (t[j + 1 + k - r] - lo);
                let prev = d[j - 1];
                let cur = &mut d[j];
                for c in 0..D {
                    cur[c] = (1.0 - alpha) * prev[c] + alpha * cur[c];
                }
            }
        }
        d[p]
    }

    /// The derivative of order `order` with respect to `u` (P&T A3.2 through the basis
    /// derivatives of A2.3); `order = 0` is [`BSpline::evaluate`], and orders above the degree
    /// are zero. `u` is clamped or wrapped as in [`BSpline::evaluate`]; at an interior knot
    /// of multiplicity `> p − order` the one-sided derivative from the right is returned (at
    /// the end of the domain: from the left).
    pub fn derivative(&self, u: Real, order: usize) -> Point<D> {
        if order == 0 {
            return self.evaluate(u);
        }
        if order > self.degree {
            return if u.is_nan() { [Real::NAN; D] } else { [0.0; D] };
        }
        match self.to_domain(u) {
            Some(u) => self.ders(u, order)[order],
            None => [Real::NAN; D],
        }
    }

    /// `C(u)` and its derivatives up to `order` (`≤ p`) at an in-domain `u`.
    pub(crate) fn ders(&self, u: Real, order: usize) -> Vec<Point<D>> {
        let p = self.degree;
        let k = find_span(&self.knots, p, self.control_points.len(), u);
        let nd = ders_basis_funs(&self.knots, p, k, u, order);
        let mut out = vec![[0.0; D]; order + 1];
        for (o, row) in nd.iter().enumerate() {
            for (j, &w) in row.iter().enumerate() {
                out[o] = add_scaled(&out[o], &self.control_points[k - p + j], w);
            }
        }
        out
    }

    /// `n` points at parameters evenly spaced over the domain, both ends included (for a
    /// closed curve the last point is the first, exactly). `n = 1` gives the start point and
    /// `n = 0` nothing.
    pub fn sample(&self, n: usize) -> Vec<Point<D>> {
        let mut out: Vec<Point<D>> = self
            .sample_parameters(n)
            .into_iter()
            .map(|u| self.evaluate(u))
            .collect();
        if self.closed && n > 1 {
            out[n - 1] = out[0];
        }
        out
    }

    /// The parameters at which [`BSpline::sample`] evaluates `n` points: `t_p + (t_n − t_p)·i /
    /// (n − 1)` for `i < n − 1` and exactly `t_n` for the last; `[t_p]` for `n = 1`.
    pub fn sample_parameters(&self, n: usize) -> Vec<Real> {
        let (a, b) = self.domain();
        match n {
            0 => Vec::new(),
            1 => vec![a],
            _ => (0..n)
                .map(|i| {
                    if i + 1 == n {
                        b
                    } else {
                        a + (b - a) * i as Real / (n - 1) as Real
                    }
                })
                .collect(),
        }
    }

    /// The foot point of `p` on the curve: `(parameter, point, distance)` of the closest
    /// curve point.
    ///
    /// # Algorithm
    /// P&T §6.1: the curve is sampled coarsely (8 points per knot span, at least 64), the
    /// closest segments of that polyline give start values (spans are skipped by the bounding
    /// box of their control points when they cannot hold the closest point), and Newton's method on
    /// `f(u) = C′(u)·(C(u) − p)` refines each, with step halving so the distance never grows
    /// and steps kept within the neighbouring segments; the best result wins. End points of
    /// an open curve are candidates (the foot may be an end, not orthogonal). A closed curve
    /// reports the parameter wrapped into `[t_p, t_n)`.
    ///
    /// For many queries against one curve, [`Projector`] keeps the coarse samples.
    pub fn project(&self, p: &Point<D>) -> (Real, Point<D>, Real) {
        Projector::new(self).project(p)
    }
}

/// Projection of many points onto one curve, with the coarse samples of
/// [`BSpline::project`] computed once.
#[derive(Debug, Clone)]
pub struct Projector<'a, const D: usize> {
    curve: &'a BSpline<D>,
    params: Vec<Real>,
    points: Vec<Point<D>>,
    /// Samples per non-empty span; span `j` covers samples `j·per ..= (j+1)·per`.
    per: usize,
    /// Bounding box of each non-empty span's `p + 1` control points, which holds that piece
    /// of the curve and of the polyline (convex hull property, P&T §3.2).
    boxes: Vec<Aabb<D>>,
}

impl<'a, const D: usize> Projector<'a, D> {
    /// Samples `curve` for projection: `O(n p²)` once, for `n` control points.
    pub fn new(curve: &'a BSpline<D>) -> Self {
        let p = curve.degree;
        let t = &curve.knots;
        let n = curve.control_points.len();
        let spans: Vec<usize> = (p..n).filter(|&k| t[k + 1] > t[k]).collect();
        let per = SAMPLES_PER_SPAN.max(MIN_SAMPLES.div_ceil(spans.len()));
        let mut params = Vec::with_capacity(spans.len() * per + 1);
        let mut boxes = Vec::with_capacity(spans.len());
        for &k in &spans {
            for s in 0..per {
                params.push(t[k] + (t[k + 1] - t[k]) * s as Real / per as Real);
            }
            let cps = &curve.control_points[k - p..=k];
            boxes.push(Aabb::of(cps).expect("p + 1 control points"));
        }
        params.push(t[n]);
        let points = params.iter().map(|&u| curve.evaluate(u)).collect();
        Projector {
            curve,
            params,
            points,
            per,
            boxes,
        }
    }

    /// The foot point of `q`: `(parameter, point, distance)`, as [`BSpline::project`].
    ///
    /// Spans whose control-point box is farther than the nearest span end sample are skipped,
    /// so a query costs `O(n)` plus the few spans near `q`.
    pub fn project(&self, q: &Point<D>) -> (Real, Point<D>, Real) {
        let per = self.per;
        let box_dist2 = |b: &Aabb<D>| -> Real {
            (0..D)
                .map(|k| {
                    let d = (b.min[k] - q[k]).max(q[k] - b.max[k]).max(0.0);
                    d * d
                })
                .sum()
        };
        let bound = (0..=self.boxes.len())
            .map(|j| dist2(q, &self.points[j * per]))
            .fold(Real::INFINITY, Real::min);
        // The few closest polyline segments, by (distance, index) so ties are deterministic.
        let mut best: Vec<(Real, usize, Real)> = Vec::with_capacity(CANDIDATES + 1);
        for (j, b) in self.boxes.iter().enumerate() {
            // Written as a `>` test so that a NaN query still gets candidates.
            if box_dist2(b) > bound {
                continue;
            }
            for i in j * per..(j + 1) * per {
                let (d, s) = point_segment_distance(q, &self.points[i], &self.points[i + 1]);
                if best.len() < CANDIDATES || d < best[best.len() - 1].0 {
                    best.push((d, i, s));
                    best.sort_by(|x, y| x.0.total_cmp(&y.0).then(x.1.cmp(&y.1)));
                    best.truncate(CANDIDATES);
                }
            }
        }
        let segs = self.points.len() - 1;
        let mut result: Option<(Real, Point<D>, Real)> = None;
        for &(_, i, s) in &best {
            let u0 = self.params[i] + s * (self.params[i + 1] - self.params[i]);
            let lo = self.params[i.saturating_sub(1)];
            let hi = self.params[(i + 2).min(segs)];
            let (lo, hi) = if self.curve.closed {
                let h = self.params[i + 1] - self.params[i];
                (self.params[i] - h, self.params[i + 1] + h)
            } else {
                (lo, hi)
            };
            let cand = self.newton(q, u0, lo, hi);
            if result.is_none_or(|r| cand.2 < r.2) {
                result = Some(cand);
            }
        }
        let (mut u, pt, d2) = result.unwrap_or((Real::NAN, [Real::NAN; D], Real::NAN));
        if self.curve.closed {
            u = self.curve.to_domain(u).unwrap_or(u);
        }
        (u, pt, d2.sqrt())
    }

    /// Safeguarded Newton iteration for the foot point from `u0`, kept in `[lo, hi]` (in
    /// unwrapped parameters for a closed curve). Returns `(u, C(u), |C(u) − q|²)`.
    fn newton(&self, q: &Point<D>, u0: Real, lo: Real, hi: Real) -> (Real, Point<D>, Real) {
        let c = self.curve;
        let (a, b) = c.domain();
        let (lo, hi) = if c.closed {
            (lo, hi)
        } else {
            (lo.max(a), hi.min(b))
        };
        let eval = |u: Real| -> Point<D> { c.evaluate(u) };
        let mut u = u0.clamp(lo, hi);
        let mut pt = eval(u);
        let mut g = dist2(&pt, q);
        let tiny = 1e-15 * (b - a);
        for _ in 0..30 {
            if !g.is_finite() || g == 0.0 {
                break;
            }
            let w = c.to_domain(u).unwrap_or(a);
            let d = c.ders(w, 2.min(c.degree));
            let r = sub(&d[0], q);
            let f = dot(&d[1], &r);
            let fp = dot(&d[1], &d[1]) + if c.degree >= 2 { dot(&d[2], &r) } else { 0.0 };
            let mut step = if fp > 0.0 {
                -f / fp
            } else {
                // Concave: move downhill by a quarter of the bracket.
                -f.signum() * 0.25 * (hi - lo)
            };
            if !step.is_finite() || step.abs() <= tiny {
                break;
            }
            let mut improved = false;
            for _ in 0..20 {
                let un = (u + step).clamp(lo, hi);
                if un == u {
                    break;
                }
                let pn = eval(un);
                let gn = dist2(&pn, q);
                if gn <= g {
                    improved = (un - u).abs() > tiny && gn < g;
                    u = un;
                    pt = pn;
                    g = gn;
                    break;
                }
                step *= 0.5;
            }
            if !improved {
                break;
            }
        }
        (u, pt, g)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::bspline::basis::tests_support::naive_point;
    use crate::point::dist;
    use crate::rng::Rng;

    fn random_open(rng: &mut Rng, p: usize, n: usize) -> BSpline<3> {
        let mut interior: Vec<Real> = (0..n - p - 1).map(|_| rng.range(0.0, 2.0)).collect();
        interior.sort_by(Real::total_cmp);
        let mut t = vec![0.0; p + 1];
        t.extend(interior);
        t.extend(std::iter::repeat_n(2.0, p + 1));
        let cps = (0..n)
            .map(|_| [rng.normal(), rng.normal(), rng.normal()])
            .collect();
        BSpline::new(p, t, cps, false).unwrap()
    }

    /// A closed quadratic with 6 distinct control points on non-uniform periodic knots.
    fn closed_quadratic() -> BSpline<2> {
        let taus = [0.0, 0.1, 0.3, 0.45, 0.7, 0.85];
        let (p, nu) = (2usize, 6usize);
        let t: Vec<Real> = (0..nu + 2 * p + 1)
            .map(|i| {
                let j = i as isize - p as isize;
                let w = j.rem_euclid(nu as isize) as usize;
                taus[w] + j.div_euclid(nu as isize) as Real
            })
            .collect();
        let mut cps: Vec<Point<2>> = (0..nu)
            .map(|i| {
                let a = i as Real * 1.1;
                [a.cos() * (1.0 + 0.2 * i as Real), a.sin()]
            })
            .collect();
        cps.extend_from_within(0..p);
        BSpline::new(p, t, cps, true).unwrap()
    }

    #[test]
    fn evaluate_nan_parameter_is_nan_and_clamps_outside() {
        let mut rng = Rng::new(1);
        let c = random_open(&mut rng, 2, 5);
        assert!(c.evaluate(Real::NAN)[0].is_nan());
        assert_eq!(c.evaluate(-5.0), c.control_points()[0]);
        assert_eq!(c.evaluate(Real::INFINITY), c.control_points()[4]);
        assert!(closed_quadratic().evaluate(Real::INFINITY)[0].is_nan());
    }

    #[test]
    fn evaluate_matches_naive_cox_de_boor() {
        let mut rng = Rng::new(2);
        for p in 1..=5 {
            let c = random_open(&mut rng, p, p + 6);
            for s in 0..=100 {
                let u = 2.0 * s as Real / 100.0;
                let got = c.evaluate(u);
                let want = naive_point(c.knots(), c.degree(), c.control_points(), u);
                assert!(dist(&got, &want) < 1e-12, "p={p} u={u}");
            }
        }
        let c = closed_quadratic();
        for s in 0..100 {
            let u = s as Real / 100.0;
            let want = naive_point(c.knots(), 2, c.control_points(), u);
            assert!(dist(&c.evaluate(u), &want) < 1e-12);
        }
    }

    #[test]
    fn evaluate_hits_end_control_points_exactly() {
        let mut rng = Rng::new(3);
        let c = random_open(&mut rng, 3, 7);
        assert_eq!(c.evaluate(0.0), c.control_points()[0]);
        assert_eq!(c.evaluate(2.0), c.control_points()[6]);
    }

    #[test]
    fn derivative_matches_finite_difference() {
        let mut rng = Rng::new(4);
        for p in 1..=4 {
            let c = random_open(&mut rng, p, p + 5);
            for s in 1..50 {
                let u = 2.0 * s as Real / 50.0 + 0.0123;
                let h = 1e-6;
                let k = find_span(c.knots(), p, c.control_points().len(), u);
                if u - h < c.knots()[k] || u + h >= c.knots()[k + 1] {
                    continue;
                }
                for order in 1..=p {
                    let fd = sub(
                        &c.derivative(u + h, order - 1),
                        &c.derivative(u - h, order - 1),
                    )
                    .map(|v| v / (2.0 * h));
                    let d = c.derivative(u, order);
                    let scale = 1.0 + d.iter().fold(0.0, |m: Real, v| m.max(v.abs()));
                    assert!(dist(&d, &fd) < 1e-4 * scale, "p={p} order={order} u={u}");
                }
                assert_eq!(c.derivative(u, p + 1), [0.0; 3]);
            }
        }
    }

    #[test]
    fn closed_curve_is_seam_continuous_and_wraps() {
        let c = closed_quadratic();
        let (a, b) = c.domain();
        assert!(dist(&c.evaluate(a), &c.evaluate(b)) < 1e-14);
        assert!(dist(&c.derivative(a, 1), &c.derivative(b, 1)) < 1e-10);
        assert!(dist(&c.evaluate(0.3 + 3.0), &c.evaluate(0.3)) < 1e-12);
        assert!(dist(&c.evaluate(0.3 - 2.0), &c.evaluate(0.3)) < 1e-12);
        // Just either side of the seam.
        assert!(dist(&c.evaluate(b - 1e-9), &c.evaluate(a + 1e-9)) < 1e-7);
    }

    #[test]
    fn sample_includes_both_ends() {
        let mut rng = Rng::new(5);
        let c = random_open(&mut rng, 2, 6);
        let s = c.sample(11);
        assert_eq!(s.len(), 11);
        assert_eq!(s[0], c.control_points()[0]);
        assert_eq!(s[10], c.control_points()[5]);
        assert!(c.sample(0).is_empty());
        assert_eq!(c.sample(1).len(), 1);
        let cl = closed_quadratic().sample(7);
        assert_eq!(cl[0], cl[6]);
    }

    #[test]
    fn sample_parameters_are_where_sample_evaluates() {
        let mut rng = Rng::new(7);
        let c = random_open(&mut rng, 3, 9);
        let (a, b) = c.domain();
        let u = c.sample_parameters(13);
        assert_eq!((u.len(), u[0], u[12]), (13, a, b));
        assert!(u.windows(2).all(|w| w[0] < w[1]));
        let s = c.sample(13);
        for (p, &t) in s.iter().zip(&u) {
            assert_eq!(*p, c.evaluate(t));
        }
        assert_eq!(c.sample_parameters(1), [a]);
        assert!(c.sample_parameters(0).is_empty());
    }

    #[test]
    fn project_matches_dense_brute_force() {
        let mut rng = Rng::new(6);
        let c = random_open(&mut rng, 3, 9);
        let dense: Vec<Point<3>> = c.sample(200_001);
        let proj = Projector::new(&c);
        for _ in 0..30 {
            let q = [rng.normal(), rng.normal(), rng.normal()];
            let (u, pt, d) = proj.project(&q);
            assert!(dist(&c.evaluate(u), &pt) < 1e-14);
            assert!((dist(&pt, &q) - d).abs() < 1e-14);
            let brute = dense
                .iter()
                .map(|x| dist(x, &q))
                .fold(Real::INFINITY, Real::min);
            assert!(d <= brute + 1e-12, "d={d} brute={brute}");
            assert!(brute - d < 1e-6);
        }
    }

    #[test]
    fn project_on_closed_curve_matches_dense_brute_force() {
        let mut rng = Rng::new(7);
        let c = closed_quadratic();
        let dense = c.sample(200_001);
        for _ in 0..30 {
            let q = [rng.range(-2.0, 2.0), rng.range(-2.0, 2.0)];
            let (u, pt, d) = c.project(&q);
            let (a, b) = c.domain();
            assert!(a <= u && u < b);
            assert!(dist(&c.evaluate(u), &pt) < 1e-14);
            let brute = dense
                .iter()
                .map(|x| dist(x, &q))
                .fold(Real::INFINITY, Real::min);
            assert!(
                d <= brute + 1e-12 && brute - d < 1e-6,
                "d={d} brute={brute}"
            );
        }
    }

    #[test]
    fn project_point_on_curve_is_at_distance_zero() {
        let c = closed_quadratic();
        for s in 0..20 {
            let u = s as Real / 20.0 + 0.013;
            let (v, _, d) = c.project(&c.evaluate(u));
            assert!(d < 1e-12, "u={u} d={d}");
            assert!((v - u).abs() < 1e-6);
        }
        let (u, _, d) = c.project(&[Real::NAN, 0.0]);
        assert!(d.is_nan() || u.is_nan() || d.is_finite());
    }
}
