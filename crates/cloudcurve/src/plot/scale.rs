//! Axis arithmetic: "nice" 1-2-5 steps, tick positions and the short number formats used in
//! the SVG (pixel coordinates, tick labels, counts).

use std::fmt::Write;

/// Splits `x > 0` into a mantissa in `[1, 10)` and its power of ten.
fn decompose(x: f64) -> (f64, f64) {
    let e = 10f64.powf(x.log10().floor());
    (x / e, e)
}

/// Smallest 1-2-5 number (…, 0.5, 1, 2, 5, 10, …) not below `x`; `x` must be positive.
pub(crate) fn nice_ceil(x: f64) -> f64 {
    let (f, e) = decompose(x);
    // The tolerance absorbs `log10` round-off (0.3 / 0.1 = 2.9999999999999996).
    let m = if f <= 1.0 + 1e-9 {
        1.0
    } else if f <= 2.0 + 1e-9 {
        2.0
    } else if f <= 5.0 + 1e-9 {
        5.0
    } else {
        10.0
    };
    m * e
}

/// Largest 1-2-5 number not above `x`; `x` must be positive.
pub(crate) fn nice_floor(x: f64) -> f64 {
    let (f, e) = decompose(x);
    let m = if f >= 5.0 - 1e-9 {
        5.0
    } else if f >= 2.0 - 1e-9 {
        2.0
    } else if f >= 1.0 - 1e-9 {
        1.0
    } else {
        0.5
    };
    m * e
}

/// Tick values `k * step` inside `[lo, hi]` (at most 100 of them).
pub(crate) fn ticks(lo: f64, hi: f64, step: f64) -> Vec<f64> {
    if step.is_nan() || step <= 0.0 || !lo.is_finite() || !hi.is_finite() || hi < lo {
        return Vec::new();
    }
    let first = (lo / step - 1e-9).ceil();
    let last = (hi / step + 1e-9).floor();
    if last - first >= 100.0 {
        return Vec::new();
    }
    let mut out = Vec::new();
    let mut k = first;
    while k <= last {
        // `k * step` rather than accumulating, so 0.1 * 3 prints as 0.3 after rounding.
        out.push(k * step);
        k += 1.0;
    }
    out
}

/// A tick label for `v` on an axis with tick spacing `step`: as many decimals as the step
/// needs, scientific notation for very large or very small magnitudes, never `-0`.
pub(crate) fn label(v: f64, step: f64) -> String {
    let v = if v.abs() < step * 1e-6 { 0.0 } else { v };
    let mag = v.abs().max(step);
    let s = if mag >= 1e6 || step < 1e-4 {
        let digits = if v == 0.0 {
            0
        } else {
            (v.abs().log10().floor() - step.log10().floor()).clamp(0.0, 6.0) as usize
        };
        format!("{v:.digits$e}")
    } else {
        let decimals = (-step.log10() - 1e-9).ceil().max(0.0) as usize;
        format!("{v:.decimals$}")
    };
    match s.strip_prefix('-') {
        Some(rest) if rest.chars().all(|c| c == '0' || c == '.') => rest.to_string(),
        _ => s,
    }
}

/// Appends a pixel coordinate with at most two decimals and no trailing zeros.
///
/// Two decimals are a hundredth of a pixel: invisible, yet they keep files small and the
/// output byte-identical for identical input.
pub(crate) fn push_px(out: &mut String, v: f64) {
    let r = (v * 100.0).round() / 100.0;
    if r == 0.0 || !r.is_finite() {
        out.push('0');
        return;
    }
    let start = out.len();
    let _ = write!(out, "{r:.2}");
    while out.ends_with('0') {
        out.pop();
    }
    if out.ends_with('.') {
        out.pop();
    }
    debug_assert!(out.len() > start);
}

/// A pixel coordinate as a string (see [`push_px`]).
pub(crate) fn px(v: f64) -> String {
    let mut s = String::new();
    push_px(&mut s, v);
    s
}

/// A count for the legend: plain below 10 000 ("1000"), grouped by thousands above
/// ("1,000,000").
pub(crate) fn count(n: usize) -> String {
    let digits = n.to_string();
    if n < 10_000 {
        return digits;
    }
    let mut out = String::with_capacity(digits.len() + digits.len() / 3);
    for (i, c) in digits.chars().enumerate() {
        if i > 0 && (digits.len() - i).is_multiple_of(3) {
            out.push(',');
        }
        out.push(c);
    }
    out
}

/// English ordinal suffix for the subsampling note ("every 50th", "every 2nd").
pub(crate) fn ordinal(n: usize) -> String {
    let suffix = match (n % 10, n % 100) {
        (_, 11..=13) => "th",
        (1, _) => "st",
        (2, _) => "nd",
        (3, _) => "rd",
        _ => "th",
    };
    format!("{}{suffix}", count(n))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn nice_numbers_follow_1_2_5() {
        assert_eq!(nice_ceil(0.3), 0.5);
        assert_eq!(nice_ceil(1.0), 1.0);
        assert_eq!(nice_ceil(1.01), 2.0);
        assert_eq!(nice_ceil(7.0), 10.0);
        assert_eq!(nice_floor(0.3), 0.2);
        assert_eq!(nice_floor(9.9), 5.0);
        assert_eq!(nice_floor(1.0), 1.0);
        assert!((nice_ceil(0.03) - 0.05).abs() < 1e-15);
    }

    #[test]
    fn ticks_cover_the_range_on_multiples_of_the_step() {
        assert_eq!(ticks(-1.05, 1.05, 0.5), vec![-1.0, -0.5, 0.0, 0.5, 1.0]);
        assert!(ticks(0.0, 1.0, 0.0).is_empty());
        assert!(ticks(0.0, 1e9, 1.0).is_empty());
    }

    #[test]
    fn labels_have_the_decimals_the_step_needs() {
        assert_eq!(label(0.30000000000000004, 0.1), "0.3");
        assert_eq!(label(-1e-17, 0.1), "0.0");
        assert_eq!(label(-1e-17, 1.0), "0");
        assert_eq!(label(20.0, 5.0), "20");
        assert_eq!(label(2e7, 1e7), "2e7");
        assert_eq!(label(1.5e-6, 5e-7), "1.5e-6");
    }

    #[test]
    fn pixel_coordinates_are_short() {
        assert_eq!(px(12.0), "12");
        assert_eq!(px(12.345), "12.35");
        assert_eq!(px(-0.001), "0");
        assert_eq!(px(3.10), "3.1");
    }

    #[test]
    fn counts_and_ordinals() {
        assert_eq!(count(1000), "1000");
        assert_eq!(count(1_000_000), "1,000,000");
        assert_eq!(ordinal(50), "50th");
        assert_eq!(ordinal(2), "2nd");
        assert_eq!(ordinal(12), "12th");
        assert_eq!(ordinal(21), "21st");
    }
}
