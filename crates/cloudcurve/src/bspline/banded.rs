//! A small envelope (variable-band, "skyline") Cholesky solver for the normal equations
//! `NᵀN P = R` of the least-squares fit.
//!
//! For an open fit the matrix is banded with half-bandwidth `p` (P&T §9.4.1: each row of `N`
//! has at most `p + 1` consecutive non-zeros). For a periodic fit it is banded *plus* the two
//! `p × p` wrap-around corners. Both shapes are envelopes: row `i` is stored from its first
//! non-zero column `first[i]` up to the diagonal, and Cholesky creates no fill outside the
//! envelope, so one solver covers both in `O(n·b²)` for bandwidth `b` (the `b` full rows of
//! the periodic case cost `O(n·b)` each).

use crate::point::{Point, Real};

/// Pivots smaller than this share of the original diagonal entry mark the system singular.
const PIVOT_TOLERANCE: Real = 1e-12;

/// A symmetric matrix stored by its lower envelope.
#[derive(Debug, Clone)]
pub(crate) struct Envelope {
    first: Vec<usize>,
    start: Vec<usize>,
    data: Vec<Real>,
}

impl Envelope {
    /// An all-zero matrix whose row `i` may be non-zero in columns `first[i]..=i`.
    fn with_first(first: Vec<usize>) -> Self {
        let mut start = Vec::with_capacity(first.len());
        let mut len = 0;
        for (i, &f) in first.iter().enumerate() {
            debug_assert!(f <= i);
            start.push(len);
            len += i + 1 - f;
        }
        Envelope {
            first,
            start,
            data: vec![0.0; len],
        }
    }

    /// An `n × n` band matrix with half-bandwidth `bw`.
    pub(crate) fn banded(n: usize, bw: usize) -> Self {
        Self::with_first((0..n).map(|i| i.saturating_sub(bw)).collect())
    }

    /// An `n × n` cyclic band matrix: `a_ij` may be non-zero when the cyclic distance of `i`
    /// and `j` is at most `bw`.
    pub(crate) fn cyclic(n: usize, bw: usize) -> Self {
        Self::with_first(
            (0..n)
                .map(|i| if i + bw >= n { 0 } else { i.saturating_sub(bw) })
                .collect(),
        )
    }

    /// Order of the matrix.
    pub(crate) fn len(&self) -> usize {
        self.first.len()
    }

    /// Adds `v` to `a_ij` (and so to `a_ji`).
    ///
    /// # Panics
    /// When `(i, j)` lies outside the envelope (a programmer error).
    pub(crate) fn add(&mut self, i: usize, j: usize, v: Real) {
        let (i, j) = if i >= j { (i, j) } else { (j, i) };
        assert!(j >= self.first[i], "entry ({i}, {j}) outside the envelope");
        self.data[self.start[i] + j - self.first[i]] += v;
    }

    /// `a_ij`, zero outside the envelope.
    pub(crate) fn get(&self, i: usize, j: usize) -> Real {
        let (i, j) = if i >= j { (i, j) } else { (j, i) };
        if j < self.first[i] {
            0.0
        } else {
            self.data[self.start[i] + j - self.first[i]]
        }
    }

    /// Cholesky factor `L` with `A = L Lᵀ`, in the same envelope, and the smallest pivot
    /// relative to its diagonal entry (`l_ii² / a_ii`, a cheap conditioning indicator); `None`
    /// when the matrix is not (numerically) positive definite.
    pub(crate) fn cholesky(mut self) -> Option<(Envelope, Real)> {
        let n = self.len();
        let mut min_ratio: Real = 1.0;
        for i in 0..n {
            let fi = self.first[i];
            for j in fi..=i {
                let fj = self.first[j];
                let mut s = self.get(i, j);
                let lo = fi.max(fj);
                let (ri, rj) = (self.start[i], self.start[j]);
                for k in lo..j {
                    s -= self.data[ri + k - fi] * self.data[rj + k - fj];
                }
                if i == j {
                    let orig = self.get(i, i);
                    if !(s.is_finite() && s > PIVOT_TOLERANCE * orig && s > 0.0) {
                        return None;
                    }
                    min_ratio = min_ratio.min(s / orig);
                    self.data[ri + i - fi] = s.sqrt();
                } else {
                    let ljj = self.data[rj + j - fj];
                    self.data[ri + j - fi] = s / ljj;
                }
            }
        }
        Some((self, min_ratio))
    }

    /// Solves `L Lᵀ x = b` in place, for `self` a factor from [`Envelope::cholesky`]; the
    /// right-hand side has one column per coordinate.
    pub(crate) fn solve_factored<const D: usize>(&self, b: &mut [Point<D>]) {
        let n = self.len();
        for i in 0..n {
            let (fi, ri) = (self.first[i], self.start[i]);
            let mut s = b[i];
            for k in fi..i {
                let l = self.data[ri + k - fi];
                for (c, bk) in s.iter_mut().zip(b[k].iter()) {
                    *c -= l * bk;
                }
            }
            let d = self.data[ri + i - fi];
            b[i] = s.map(|c| c / d);
        }
        for i in (0..n).rev() {
            let (fi, ri) = (self.first[i], self.start[i]);
            let d = self.data[ri + i - fi];
            let xi = b[i].map(|c| c / d);
            b[i] = xi;
            for k in fi..i {
                let l = self.data[ri + k - fi];
                for (c, x) in b[k].iter_mut().zip(xi.iter()) {
                    *c -= l * x;
                }
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::rng::Rng;

    fn dense(a: &Envelope) -> Vec<Vec<Real>> {
        let n = a.len();
        (0..n)
            .map(|i| (0..n).map(|j| a.get(i, j)).collect())
            .collect()
    }

    /// `BᵀB + I` for a random `B` whose rows have `bw + 1` consecutive (cyclic) non-zeros.
    fn random_spd(rng: &mut Rng, n: usize, bw: usize, cyclic: bool) -> Envelope {
        let mut a = if cyclic {
            Envelope::cyclic(n, bw)
        } else {
            Envelope::banded(n, bw)
        };
        for i in 0..n {
            a.add(i, i, 0.1);
        }
        for _ in 0..3 * n {
            let s = rng.below(if cyclic { n } else { n - bw });
            let row: Vec<Real> = (0..=bw).map(|_| rng.range(-1.0, 1.0)).collect();
            for x in 0..=bw {
                for y in 0..=x {
                    let (i, j) = ((s + x) % n, (s + y) % n);
                    let v = row[x] * row[y];
                    if i == j && x != y {
                        a.add(i, j, 2.0 * v);
                    } else {
                        a.add(i, j, v);
                    }
                }
            }
        }
        a
    }

    #[test]
    fn singular_matrix_is_refused() {
        let a = Envelope::banded(3, 1);
        assert!(a.cholesky().is_none());
        let mut b = Envelope::banded(2, 1);
        for (i, j) in [(0, 0), (0, 1), (1, 1)] {
            b.add(i, j, 1.0);
        }
        assert!(b.cholesky().is_none());
    }

    #[test]
    fn banded_and_cyclic_solves_match_dense_product() {
        let mut rng = Rng::new(5);
        for (n, bw, cyclic) in [
            (1, 0, false),
            (7, 2, false),
            (30, 3, false),
            (9, 2, true),
            (4, 2, true),
            (40, 3, true),
        ] {
            let a = random_spd(&mut rng, n, bw, cyclic);
            let full = dense(&a);
            let x: Vec<Point<2>> = (0..n).map(|_| [rng.normal(), rng.normal()]).collect();
            let mut b: Vec<Point<2>> = (0..n)
                .map(|i| {
                    let mut s = [0.0; 2];
                    for j in 0..n {
                        s[0] += full[i][j] * x[j][0];
                        s[1] += full[i][j] * x[j][1];
                    }
                    s
                })
                .collect();
            let (l, ratio) = a.cholesky().expect("positive definite");
            assert!(ratio > 0.0 && ratio <= 1.0);
            l.solve_factored(&mut b);
            for (got, want) in b.iter().zip(&x) {
                assert!((got[0] - want[0]).abs() < 1e-9 && (got[1] - want[1]).abs() < 1e-9);
            }
        }
    }
}
