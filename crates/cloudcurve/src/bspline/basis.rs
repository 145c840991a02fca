//! B-spline basis functions: span search and the non-zero basis functions with their
//! derivatives (Piegl & Tiller, *The NURBS Book*, §2.5, algorithms A2.1–A2.3).

use crate::point::Real;

/// The knot span `k` with `t_k ≤ u < t_{k+1}` and `p ≤ k ≤ n − 1` (P&T A2.1), where `n` is
/// the number of control points.
///
/// At and beyond the right end of the domain (`u ≥ t_n`) this is the last span, so that the
/// domain is closed on the right; below `t_p` it is `p`. The span found is never empty as long
/// as `t_p < t_n`, which [`BSpline::new`](super::BSpline::new) guarantees.
pub(crate) fn find_span(knots: &[Real], p: usize, n: usize, u: Real) -> usize {
    if u >= knots[n] {
        let mut k = n - 1;
        while k > p && knots[k] >= knots[k + 1] {
            k -= 1;
        }
        return k;
    }
    // Largest k in [p, n-1] with t_k <= u; then t_{k+1} > u by maximality (or k = n - 1).
    let (mut lo, mut hi) = (p, n - 1);
    while lo < hi {
        let mid = (lo + hi).div_ceil(2);
        if knots[mid] <= u {
            lo = mid;
        } else {
            hi = mid - 1;
        }
    }
    lo
}

/// The `p + 1` basis functions `N_{k−p,p}(u) … N_{k,p}(u)` that are non-zero on span `k`
/// (P&T A2.2), written into `out[0..=p]`.
pub(crate) fn basis_funs(knots: &[Real], p: usize, k: usize, u: Real, out: &mut [Real]) {
    let mut left = vec![0.0; p + 1];
    let mut right = vec![0.0; p + 1];
    out[0] = 1.0;
    for j in 1..=p {
        left[j] = u - knots[k + 1 - j];
        right[j] = knots[k + j] - u;
        let mut saved = 0.0;
        for r in 0..j {
            let temp = out[r] / (right[r + 1] + left[j - r]);
            out[r] = saved + right[r + 1] * temp;
            saved = left[j - r] * temp;
        }
        out[j] = saved;
    }
}

/// The non-zero basis functions on span `k` and their derivatives up to order `nd ≤ p`
/// (P&T A2.3): `ders[i][j]` is the `i`-th derivative of `N_{k−p+j,p}` at `u`.
pub(crate) fn ders_basis_funs(
    knots: &[Real],
    p: usize,
    k: usize,
    u: Real,
    nd: usize,
) -> Vec<Vec<Real>> {
    let nd = nd.min(p);
    let mut ndu = vec![vec![0.0; p + 1]; p + 1];
    let mut left = vec![0.0; p + 1];
    let mut right = vec![0.0; p + 1];
    ndu[0][0] = 1.0;
    for j in 1..=p {
        left[j] = u - knots[k + 1 - j];
        right[j] = knots[k + j] - u;
        let mut saved = 0.0;
        for r in 0..j {
            ndu[j][r] = right[r + 1] + left[j - r];
            let temp = ndu[r][j - 1] / ndu[j][r];
            ndu[r][j] = saved + right[r + 1] * temp;
            saved = left[j - r] * temp;
        }
        ndu[j][j] = saved;
    }
    let mut ders = vec![vec![0.0; p + 1]; nd + 1];
    for j in 0..=p {
        ders[0][j] = ndu[j][p];
    }
    let mut a = [vec![0.0; p + 1], vec![0.0; p + 1]];
    for r in 0..=p {
        let (mut s1, mut s2) = (0usize, 1usize);
        a[0][0] = 1.0;
        for kk in 1..=nd {
            let mut d = 0.0;
            let rk = r as isize - kk as isize;
            let pk = p - kk;
            if r >= kk {
                let rk = rk as usize;
                a[s2][0] = a[s1][0] / ndu[pk + 1][rk];
                d = a[s2][0] * ndu[rk][pk];
            }
            let j1: usize = if rk >= -1 { 1 } else { (-rk) as usize };
            let j2: usize = if r as isize - 1 <= pk as isize {
                kk - 1
            } else {
                p - r
            };
            for j in j1..=j2 {
                let idx = (rk + j as isize) as usize;
                a[s2][j] = (a[s1][j] - a[s1][j - 1]) / ndu[pk + 1][idx];
                d += a[s2][j] * ndu[idx][pk];
            }
            if r <= pk {
                a[s2][kk] = -a[s1][kk - 1] / ndu[pk + 1][r];
                d += a[s2][kk] * ndu[r][pk];
            }
            ders[kk][r] = d;
            std::mem::swap(&mut s1, &mut s2);
        }
    }
    let mut factor = p as Real;
    for (kk, row) in ders.iter_mut().enumerate().skip(1) {
        for v in row.iter_mut() {
            *v *= factor;
        }
        factor *= (p - kk) as Real;
    }
    ders
}

#[cfg(test)]
pub(crate) mod tests_support {
    use crate::point::{add_scaled, Point, Real};

    /// Cox–de Boor recursion, straight from the definition (0/0 = 0), as the oracle; the span
    /// ending at `end` (the domain end) is closed on the right.
    pub(crate) fn naive_basis(knots: &[Real], i: usize, p: usize, u: Real, end: Real) -> Real {
        if p == 0 {
            let inside = knots[i] <= u && u < knots[i + 1];
            let at_end = u == end && knots[i + 1] == end && knots[i] < end;
            return if inside || at_end { 1.0 } else { 0.0 };
        }
        let mut v = 0.0;
        let d1 = knots[i + p] - knots[i];
        if d1 > 0.0 {
            v += (u - knots[i]) / d1 * naive_basis(knots, i, p - 1, u, end);
        }
        let d2 = knots[i + p + 1] - knots[i + 1];
        if d2 > 0.0 {
            v += (knots[i + p + 1] - u) / d2 * naive_basis(knots, i + 1, p - 1, u, end);
        }
        v
    }

    /// `Σ N_{i,p}(u) P_i` by [`naive_basis`].
    pub(crate) fn naive_point<const D: usize>(
        knots: &[Real],
        p: usize,
        cps: &[Point<D>],
        u: Real,
    ) -> Point<D> {
        let end = knots[cps.len()];
        cps.iter().enumerate().fold([0.0; D], |acc, (i, c)| {
            add_scaled(&acc, c, naive_basis(knots, i, p, u, end))
        })
    }
}

#[cfg(test)]
mod tests {
    use super::tests_support::naive_basis;
    use super::*;
    use crate::rng::Rng;

    fn random_clamped_knots(rng: &mut Rng, p: usize, n: usize) -> Vec<Real> {
        let mut interior: Vec<Real> = (0..n - p - 1).map(|_| rng.uniform()).collect();
        interior.sort_by(Real::total_cmp);
        let mut t = vec![0.0; p + 1];
        t.extend(interior);
        t.extend(std::iter::repeat_n(1.0, p + 1));
        t
    }

    /// The basis functions of degree `p` on `t` (`n` control points) at `u = s / steps` for
    /// `s = 0..=steps`: `check(u, k, values)`, with `k` the span of `u`.
    fn at_even_steps(
        t: &[Real],
        p: usize,
        n: usize,
        steps: usize,
        mut check: impl FnMut(Real, usize, &[Real]),
    ) {
        let mut out = vec![0.0; p + 1];
        for s in 0..=steps {
            let u = s as Real / steps as Real;
            let k = find_span(t, p, n, u);
            basis_funs(t, p, k, u, &mut out);
            check(u, k, &out);
        }
    }

    #[test]
    fn find_span_at_domain_ends_and_repeated_knots() {
        let t = [0.0, 0.0, 0.0, 0.5, 0.5, 1.0, 1.0, 1.0];
        let (p, n) = (2, 5);
        assert_eq!(find_span(&t, p, n, 0.0), 2);
        assert_eq!(find_span(&t, p, n, 0.25), 2);
        assert_eq!(find_span(&t, p, n, 0.5), 4);
        assert_eq!(find_span(&t, p, n, 1.0), 4);
        assert_eq!(find_span(&t, p, n, 7.0), 4);
        assert_eq!(find_span(&t, p, n, -7.0), 2);
    }

    #[test]
    fn basis_is_partition_of_unity_and_non_negative() {
        let mut rng = Rng::new(11);
        for p in 1..=5 {
            let n = p + 1 + rng.below(8);
            let t = random_clamped_knots(&mut rng, p, n);
            at_even_steps(&t, p, n, 200, |u, _, out| {
                let sum: Real = out.iter().sum();
                assert!((sum - 1.0).abs() < 1e-13, "p={p} u={u} sum={sum}");
                assert!(out.iter().all(|&v| v >= -1e-15), "p={p} u={u} {out:?}");
            });
        }
    }

    #[test]
    fn basis_matches_naive_cox_de_boor() {
        let mut rng = Rng::new(12);
        for p in 1..=4 {
            let n = p + 4;
            let t = random_clamped_knots(&mut rng, p, n);
            at_even_steps(&t, p, n, 50, |u, k, out| {
                for i in 0..n {
                    let expect = naive_basis(&t, i, p, u, 1.0);
                    let got = if i + p >= k && i <= k {
                        out[i + p - k]
                    } else {
                        0.0
                    };
                    assert!((got - expect).abs() < 1e-13, "p={p} i={i} u={u}");
                }
            });
        }
    }

    #[test]
    fn basis_derivatives_match_finite_differences() {
        let mut rng = Rng::new(13);
        for p in 1..=4 {
            let n = p + 5;
            let t = random_clamped_knots(&mut rng, p, n);
            for s in 1..40 {
                let u = s as Real / 40.0;
                let k = find_span(&t, p, n, u);
                // Stay inside the span so the finite difference sees one polynomial piece.
                let h = 1e-6 * (t[k + 1] - t[k]);
                if u - h < t[k] || u + h >= t[k + 1] {
                    continue;
                }
                let ders = ders_basis_funs(&t, p, k, u, p);
                let mut lo = vec![0.0; p + 1];
                let mut hi = vec![0.0; p + 1];
                basis_funs(&t, p, k, u - h, &mut lo);
                basis_funs(&t, p, k, u + h, &mut hi);
                let mut mid = vec![0.0; p + 1];
                basis_funs(&t, p, k, u, &mut mid);
                for j in 0..=p {
                    assert!((ders[0][j] - mid[j]).abs() < 1e-14);
                    let fd = (hi[j] - lo[j]) / (2.0 * h);
                    let scale = 1.0 + ders[1][j].abs();
                    assert!((ders[1][j] - fd).abs() < 1e-5 * scale, "p={p} j={j}");
                }
            }
        }
    }
}
