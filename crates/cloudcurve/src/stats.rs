//! Order statistics shared by the stages: one median, in two flavours.
//!
//! The pipeline's robust scales (spacing, density, `ε*`, radii, roughness) use the
//! *upper median* ([`median_in_place`]: the element of rank `⌊n/2⌋`, found in O(n) by
//! selection, always one of the values). The reported statistics of the pipe surface use the
//! textbook median ([`median_mean`]: the mean of the two middle values for an even count).

use crate::point::Real;

/// The element of rank `⌊n/2⌋` of `values` (the upper median), reordering the slice; `None`
/// for an empty slice. NaNs sort last ([`f64::total_cmp`]).
pub fn median_in_place(values: &mut [Real]) -> Option<Real> {
    if values.is_empty() {
        return None;
    }
    let mid = values.len() / 2;
    Some(*values.select_nth_unstable_by(mid, |a, b| a.total_cmp(b)).1)
}

/// [`median_in_place`] of the multiset in which each `(value, count)` stands for `count`
/// copies of `value`: the element of rank `⌊N/2⌋`, `N` the sum of the counts, in
/// `O(m log m)` for `m` pairs however large `N` is. `None` when `N = 0`.
pub fn weighted_median(values: &[(Real, u32)]) -> Option<Real> {
    let total: u64 = values.iter().map(|&(_, c)| u64::from(c)).sum();
    if total == 0 {
        return None;
    }
    let mut sorted = values.to_vec();
    sorted.sort_unstable_by(|a, b| a.0.total_cmp(&b.0));
    let rank = total / 2;
    let mut below = 0u64;
    for &(v, c) in &sorted {
        below += u64::from(c);
        if below > rank {
            return Some(v);
        }
    }
    None
}

/// [`median_in_place`] of a copy of `values`, or `empty` for an empty slice.
pub fn median_or(values: &[Real], empty: Real) -> Real {
    median_in_place(&mut values.to_vec()).unwrap_or(empty)
}

/// The textbook median: the middle value, or the mean of the two middle values for an even
/// count; `NaN` for an empty slice.
pub fn median_mean(values: &[Real]) -> Real {
    let mut v = values.to_vec();
    let n = v.len();
    if n == 0 {
        return Real::NAN;
    }
    let upper = median_in_place(&mut v).expect("non-empty");
    if n % 2 == 1 {
        return upper;
    }
    // After selection every element left of the middle is ≤ it: the lower middle is their
    // largest.
    let lower = v[..n / 2]
        .iter()
        .copied()
        .max_by(|a, b| a.total_cmp(b))
        .expect("n ≥ 2");
    0.5 * (lower + upper)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn weighted_median_is_the_median_of_the_expanded_values() {
        let mut rng = crate::rng::Rng::new(3);
        for case in 0..200 {
            let m = 1 + case % 9;
            let pairs: Vec<(Real, u32)> = (0..m)
                .map(|_| (rng.below(5) as Real - 2.0, rng.below(4) as u32))
                .collect();
            let mut expanded: Vec<Real> = pairs
                .iter()
                .flat_map(|&(v, c)| std::iter::repeat_n(v, c as usize))
                .collect();
            assert_eq!(
                weighted_median(&pairs),
                median_in_place(&mut expanded),
                "{pairs:?}"
            );
        }
        assert_eq!(weighted_median(&[]), None);
        assert_eq!(weighted_median(&[(1.0, 0)]), None);
    }

    #[test]
    fn medians_of_odd_even_and_empty_slices() {
        assert_eq!(median_in_place(&mut [3.0, 1.0, 2.0]), Some(2.0));
        assert_eq!(median_in_place(&mut [4.0, 1.0, 3.0, 2.0]), Some(3.0));
        assert_eq!(median_in_place(&mut []), None);
        assert_eq!(median_or(&[], 0.0), 0.0);
        assert_eq!(median_mean(&[4.0, 1.0, 3.0, 2.0]), 2.5);
        assert_eq!(median_mean(&[5.0, 1.0, 3.0]), 3.0);
        assert!(median_mean(&[]).is_nan());
        // Against sorting, on values with ties.
        for n in 1..40 {
            let v: Vec<Real> = (0..n).map(|i| ((i * 7919) % 13) as Real).collect();
            let mut s = v.clone();
            s.sort_by(|a, b| a.total_cmp(b));
            assert_eq!(median_or(&v, 0.0), s[n / 2]);
            let want = if n % 2 == 1 {
                s[n / 2]
            } else {
                0.5 * (s[n / 2 - 1] + s[n / 2])
            };
            assert_eq!(median_mean(&v), want);
        }
    }
}
