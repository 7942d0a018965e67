//! The zeros of a smooth 2π-periodic function: sampled, then refined by
//! bisection. Both tangent lines and boundary crossings are such zeros.

use std::f64::consts::TAU;

/// Bisection stops when the bracket is this narrow (radians): far below
/// what moves a length by a relative 1e-12.
const BRACKET: f64 = 1e-13;

/// Golden-section steps that locate a minimum between two samples well
/// enough to tell whether it dips through zero.
const GOLDEN_STEPS: usize = 60;

/// The samples a periodic search takes for a pair of ellipses whose
/// aspect ratios multiply to `aspect`: the features of the functions
/// searched are about `1/aspect` wide, so this puts 16 samples across the
/// narrowest of them, within bounds that keep a search cheap.
pub(crate) fn sample_count(aspect: f64) -> usize {
    (16.0 * aspect).ceil().clamp(64.0, 4096.0) as usize
}

/// The zeros of `f` on `[0, 2π)`, in increasing order, from `samples`
/// equally spaced values. A sign change between neighbours is bisected; a
/// pair of zeros closer than the spacing shows as a sample nearer zero
/// than both neighbours, whose bracket is searched for the minimum (or
/// maximum) between them. `0` counts as positive, so a double zero (two
/// ellipses touching) is no crossing.
pub(crate) fn periodic_roots(f: impl Fn(f64) -> f64, samples: usize) -> Vec<f64> {
    let step = TAU / samples as f64;
    let values: Vec<f64> = (0..samples).map(|k| f(k as f64 * step)).collect();
    let value = |k: usize| values[k % samples];
    let mut roots = Vec::new();
    for k in 0..samples {
        let (lo, hi) = (k as f64 * step, (k + 1) as f64 * step);
        if is_positive(value(k)) != is_positive(value(k + 1)) {
            roots.push(bisect(&f, lo, hi, value(k)));
        } else if let Some(pair) = hidden_pair(&f, k, step, &values) {
            roots.extend(pair);
        }
    }
    roots.sort_by(f64::total_cmp);
    roots
}

fn is_positive(value: f64) -> bool {
    value >= 0.0
}

/// The zero of `f` in `[lo, hi]`, where `f(lo) = at_lo` and `f(hi)` differ
/// in sign.
fn bisect(f: &impl Fn(f64) -> f64, mut lo: f64, mut hi: f64, at_lo: f64) -> f64 {
    let lo_positive = is_positive(at_lo);
    while hi - lo > BRACKET {
        let mid = 0.5 * (lo + hi);
        if is_positive(f(mid)) == lo_positive {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    0.5 * (lo + hi)
}

/// Two zeros around sample `k` that no sign change between samples shows:
/// when `|f|` has a local minimum at `k`, the extremum of `f` between the
/// neighbours is found by golden section, and if it has the other sign the
/// zeros on each side of it are bisected.
fn hidden_pair(f: &impl Fn(f64) -> f64, k: usize, step: f64, values: &[f64]) -> Option<[f64; 2]> {
    let samples = values.len();
    let at = values[k];
    let (before, after) = (
        values[(k + samples - 1) % samples],
        values[(k + 1) % samples],
    );
    let same_sign = is_positive(before) == is_positive(at) && is_positive(after) == is_positive(at);
    if !(same_sign && at.abs() < before.abs() && at.abs() <= after.abs()) {
        return None;
    }
    let sign = if is_positive(at) { 1.0 } else { -1.0 };
    let centre = k as f64 * step;
    let (lo, hi) = (centre - step, centre + step);
    let extremum = golden_minimum(|t| sign * f(t), lo, hi);
    if is_positive(f(extremum)) == is_positive(at) {
        return None;
    }
    Some([
        bisect(f, lo, extremum, before).rem_euclid(TAU),
        bisect(f, extremum, hi, f(extremum)).rem_euclid(TAU),
    ])
}

/// The minimum of a unimodal `g` on `[lo, hi]` by golden-section search.
fn golden_minimum(g: impl Fn(f64) -> f64, mut lo: f64, mut hi: f64) -> f64 {
    let ratio = 0.5 * (5f64.sqrt() - 1.0);
    let mut left = hi - ratio * (hi - lo);
    let mut right = lo + ratio * (hi - lo);
    let (mut g_left, mut g_right) = (g(left), g(right));
    for _ in 0..GOLDEN_STEPS {
        if g_left < g_right {
            hi = right;
            (right, g_right) = (left, g_left);
            left = hi - ratio * (hi - lo);
            g_left = g(left);
        } else {
            lo = left;
            (left, g_left) = (right, g_right);
            right = lo + ratio * (hi - lo);
            g_right = g(right);
        }
    }
    0.5 * (lo + hi)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn finds_the_zeros_of_a_shifted_cosine() {
        let roots = periodic_roots(|t| (t - 1.0).cos() - 0.5, 64);
        let expected = [1.0 + TAU / 6.0, 1.0 - TAU / 6.0 + TAU];
        assert_eq!(roots.len(), 2, "{roots:?}");
        for (root, want) in roots.iter().zip(expected) {
            assert!((root - want).abs() < 1e-12, "{root} vs {want}");
        }
    }

    /// Two zeros 0.01 apart, between two samples 0.1 apart.
    #[test]
    fn finds_a_pair_of_zeros_closer_than_the_samples() {
        let dip = |t: f64| (t - 2.0).powi(2) - 0.005f64.powi(2);
        let roots = periodic_roots(dip, 64);
        assert_eq!(roots.len(), 2, "{roots:?}");
        assert!((roots[0] - 1.995).abs() < 1e-12);
        assert!((roots[1] - 2.005).abs() < 1e-12);
    }

    #[test]
    fn a_double_zero_is_no_crossing() {
        assert!(periodic_roots(|t| (t - 3.0).powi(2), 64).is_empty());
    }
}
