//! Parameters and knot vectors for the least-squares fit (P&T §9.2.1 and §9.4.1).

use crate::point::{dist, Point, Real};

/// Chord-length parameters `ū_k` of ordered points, normalised to `[0, 1]` (P&T eq. 9.5).
///
/// Open: `ū_0 = 0`, `ū_{m} = 1`. Closed: the closing chord from the last point back to the
/// first is part of the length, so `ū_0 = 0` and `ū_{m} < 1` (the first point sits at both 0
/// and 1). `None` when the total length is zero. The caller removes repeated consecutive
/// points first, so the parameters are strictly increasing.
pub(crate) fn chord_parameters<const D: usize>(
    points: &[Point<D>],
    closed: bool,
) -> Option<Vec<Real>> {
    let m = points.len();
    let mut acc = Vec::with_capacity(m + 1);
    acc.push(0.0);
    let mut total = 0.0;
    for w in points.windows(2) {
        total += dist(&w[0], &w[1]);
        acc.push(total);
    }
    if closed && m > 1 {
        total += dist(&points[m - 1], &points[0]);
    }
    if !(total > 0.0 && total.is_finite()) {
        return None;
    }
    let mut u: Vec<Real> = acc.iter().map(|&s| s / total).collect();
    if !closed {
        u[m - 1] = 1.0;
    }
    Some(u)
}

/// The clamped knot vector of `n` control points of degree `p` for `m = ubar.len()`
/// parameters (`p + 1 ≤ n ≤ m`), on `[0, 1]`.
///
/// For `n < m` the interior knots come from the averaging technique of P&T eqs. (9.68)–(9.69):
/// `d = m / (n − p)`, and for `j = 1 … n − p − 1`, `i = ⌊j d⌋`, `α = j d − i`,
/// `u_{p+j} = (1 − α) ū_{i−1} + α ū_i`, which puts at least one parameter in every knot span
/// so that `NᵀN` is positive definite. For `n = m` (interpolation) they are the averages of
/// `p` consecutive parameters, eq. (9.8). `i` and `α` are computed in integers, exactly.
pub(crate) fn averaging_knots_open(ubar: &[Real], n: usize, p: usize) -> Vec<Real> {
    let m = ubar.len();
    let mut t = vec![0.0; p + 1];
    if n == m {
        for j in 1..n - p {
            t.push(ubar[j..j + p].iter().sum::<Real>() / p as Real);
        }
    } else {
        let q = n - p;
        for j in 1..q {
            let i = j * m / q;
            let alpha = (j * m % q) as Real / q as Real;
            t.push((1.0 - alpha) * ubar[i - 1] + alpha * ubar[i]);
        }
    }
    t.extend(std::iter::repeat_n(1.0, p + 1));
    t
}

/// The clamped knot vector of `n` control points of degree `p` by averaging *resampled*
/// parameters: `n` values `v_i` interpolated from `ū` at evenly spaced fractional indices
/// `i (m − 1) / (n − 1)`, then the interior knots `u_{p+j} = (v_j + … + v_{j+p−1}) / p` of
/// P&T eq. (9.8), as if interpolating at the `v_i`. For `n = m` this is eq. (9.8) itself.
///
/// *Not in P&T.* Used by the fit when the knots of eqs. (9.68)–(9.69) make the normal
/// equations ill-conditioned: for `n` close to `m` the first and last interior knots of (9.68)
/// come to lie almost on `ū_0` and `ū_m`, so the basis functions next to the ends are nearly
/// zero at every parameter. Here every basis function keeps a parameter near its peak.
pub(crate) fn resampled_knots_open(ubar: &[Real], n: usize, p: usize) -> Vec<Real> {
    let m = ubar.len();
    let v: Vec<Real> = (0..n)
        .map(|i| {
            let x = (i * (m - 1)) as Real / (n - 1) as Real;
            let k = (x.floor() as usize).min(m - 2);
            let a = x - k as Real;
            (1.0 - a) * ubar[k] + a * ubar[k + 1]
        })
        .collect();
    let mut t = vec![0.0; p + 1];
    for j in 1..n - p {
        t.push(v[j..j + p].iter().sum::<Real>() / p as Real);
    }
    t.extend(std::iter::repeat_n(1.0, p + 1));
    t
}

/// Parameter at a fractional position `x` of the periodic parameter sequence
/// (`ū_{k+m} = ū_k + 1`), linearly interpolated.
fn periodic_param(ubar: &[Real], x: Real) -> Real {
    let m = ubar.len() as isize;
    let i = x.floor();
    let alpha = x - i;
    let at = |k: isize| ubar[k.rem_euclid(m) as usize] + k.div_euclid(m) as Real;
    let i = i as isize;
    (1.0 - alpha) * at(i) + alpha * at(i + 1)
}

/// The periodic knot vector of `nu` distinct control points of degree `p` for `m` closed-curve
/// parameters (`p + 1 ≤ nu ≤ m`), in the wrapped standard form: `nu + 2p + 1` knots with
/// `t_{i+nu} = t_i + 1` and domain `[t_p, t_{nu+p}] = [τ_0, τ_0 + 1]`.
///
/// The averaging technique of eq. (9.68) adapted to periodic parameters: the `nu` knots of one
/// period sit at positions `x_j = j m / nu − s` of the parameter sequence, `d = m / nu ≥ 1`
/// apart, so every span holds a parameter. The shift `s` is 0 for odd degree (knots at data,
/// where odd-degree basis functions peak) and ½ for even degree (knots between data), which
/// keeps the interpolating case `nu = m` non-singular (P&T §9.2.1 gives the same rule for
/// periodic interpolation). `τ_0 ∈ (−1, 0]`, so every `ū_k ∈ [0, 1)` lies in the domain.
pub(crate) fn periodic_knots(ubar: &[Real], nu: usize, p: usize) -> Vec<Real> {
    let m = ubar.len();
    let shift = if p.is_multiple_of(2) { 0.5 } else { 0.0 };
    let taus: Vec<Real> = (0..nu)
        .map(|j| periodic_param(ubar, (j * m) as Real / nu as Real - shift))
        .collect();
    (0..nu + 2 * p + 1)
        .map(|i| {
            let j = i as isize - p as isize;
            let w = j.rem_euclid(nu as isize) as usize;
            taus[w] + j.div_euclid(nu as isize) as Real
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn chord_parameters_of_zero_length_is_none() {
        assert!(chord_parameters(&[[1.0, 1.0], [1.0, 1.0]], false).is_none());
        assert!(chord_parameters::<2>(&[[1.0, 1.0]], true).is_none());
    }

    #[test]
    fn chord_parameters_open_and_closed() {
        let pts = [[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 1.0]];
        assert_eq!(
            chord_parameters(&pts, false).unwrap(),
            vec![0.0, 1.0 / 3.0, 2.0 / 3.0, 1.0]
        );
        assert_eq!(
            chord_parameters(&pts, true).unwrap(),
            vec![0.0, 0.25, 0.5, 0.75]
        );
    }

    #[test]
    fn averaging_knots_are_clamped_and_every_span_holds_a_parameter() {
        let ubar: Vec<Real> = (0..23).map(|i| (i as Real / 22.0).powi(2)).collect();
        for p in 1..=4 {
            for n in p + 1..=ubar.len() {
                let t = averaging_knots_open(&ubar, n, p);
                assert_eq!(t.len(), n + p + 1);
                assert!(t[..=p].iter().all(|&v| v == 0.0));
                assert!(t[n..].iter().all(|&v| v == 1.0));
                assert!(t.windows(2).all(|w| w[0] <= w[1]));
                for k in p..n {
                    assert!(t[k] < t[k + 1], "p={p} n={n} span {k} empty");
                    let inside = ubar.iter().any(|&u| t[k] <= u && u <= t[k + 1]);
                    assert!(inside, "p={p} n={n} span {k} holds no parameter");
                }
            }
        }
    }

    #[test]
    fn periodic_knots_repeat_with_period_one() {
        let ubar: Vec<Real> = (0..17)
            .map(|i| (i as Real / 17.0) + 0.01 * (i as Real).sin())
            .collect();
        for p in 1..=4 {
            for nu in p + 1..=ubar.len() {
                let t = periodic_knots(&ubar, nu, p);
                assert_eq!(t.len(), nu + 2 * p + 1);
                assert!(t.windows(2).all(|w| w[0] < w[1]));
                for i in 0..t.len() - nu {
                    assert!((t[i + nu] - t[i] - 1.0).abs() < 1e-14);
                }
                assert!(t[p] <= 0.0 && t[p] > -1.0);
                assert!(ubar.iter().all(|&u| u >= t[p] && u < t[p + nu]));
            }
        }
    }
}
