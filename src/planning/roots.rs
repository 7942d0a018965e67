//! The zeros of a smooth 2π-periodic function: sampled, then refined by
//! false position. Both tangent lines and boundary crossings are such zeros.

use std::f64::consts::TAU;

/// Refinement stops when the bracket is this narrow (radians): far below
/// what moves a length by a relative 1e-12.
const BRACKET: f64 = 1e-13;

/// Refinement steps at most (false position converges in far fewer).
const MAX_REFINEMENTS: usize = 200;

/// Golden-section steps that locate a minimum between two samples well
/// enough to tell whether it dips through zero.
const GOLDEN_STEPS: usize = 60;

/// The first sampling of a function known to have two zeros: it doubles
/// until it sees them.
const FIRST_SAMPLES: usize = 16;

/// The most samples any search takes.
const MAX_SAMPLES: usize = 4096;

/// The samples a periodic search takes when the function's features are
/// about `1/aspect` wide (the aspect ratio of the ellipse it is computed
/// on): 16 samples across the narrowest, within bounds that keep a search
/// cheap.
pub(crate) fn sample_count(aspect: f64) -> usize {
    (16.0 * aspect).ceil().clamp(64.0, MAX_SAMPLES as f64) as usize
}

/// The zeros of `f` on `[0, 2π)`, in increasing order, from `samples`
/// equally spaced values. A sign change between neighbours is refined; a
/// pair of zeros closer than the spacing shows as a sample nearer zero
/// than both neighbours, whose bracket is searched for the minimum (or
/// maximum) between them. `0` counts as positive, so a double zero (two
/// ellipses touching) is no crossing.
pub(crate) fn periodic_roots(f: impl Fn(f64) -> f64, samples: usize) -> Vec<f64> {
    let values = sample(&f, samples);
    let step = TAU / samples as f64;
    let mut roots = sign_changes(&f, &values);
    for k in 0..samples {
        roots.extend(hidden_pair(&f, k, step, &values).into_iter().flatten());
    }
    roots.sort_by(f64::total_cmp);
    roots
}

/// The two zeros of a function known to have exactly two simple ones (the
/// outer, or the inner, tangents of two ellipses apart), sampled ever finer
/// until both show as sign changes.
pub(crate) fn periodic_root_pair(f: impl Fn(f64) -> f64) -> Vec<f64> {
    let mut samples = FIRST_SAMPLES;
    loop {
        let roots = sign_changes(&f, &sample(&f, samples));
        if roots.len() >= 2 || samples >= MAX_SAMPLES {
            return roots;
        }
        samples *= 2;
    }
}

fn sample(f: &impl Fn(f64) -> f64, samples: usize) -> Vec<f64> {
    let step = TAU / samples as f64;
    (0..samples).map(|k| f(k as f64 * step)).collect()
}

/// The zeros between neighbouring samples of opposite sign, refined.
fn sign_changes(f: &impl Fn(f64) -> f64, values: &[f64]) -> Vec<f64> {
    let samples = values.len();
    let step = TAU / samples as f64;
    (0..samples)
        .filter_map(|k| {
            let (at_lo, at_hi) = (values[k], values[(k + 1) % samples]);
            (is_positive(at_lo) != is_positive(at_hi))
                .then(|| refine(f, k as f64 * step, (k + 1) as f64 * step, at_lo, at_hi))
        })
        .collect()
}

fn is_positive(value: f64) -> bool {
    value >= 0.0
}

/// The zero of `f` in `[lo, hi]`, where `f(lo) = at_lo` and `f(hi) = at_hi`
/// differ in sign, by false position with the Illinois modification
/// (superlinear, and the bracket always shrinks from both sides).
fn refine(
    f: &impl Fn(f64) -> f64,
    mut lo: f64,
    mut hi: f64,
    mut at_lo: f64,
    mut at_hi: f64,
) -> f64 {
    let mut kept = 0i8;
    for _ in 0..MAX_REFINEMENTS {
        if hi - lo <= BRACKET {
            break;
        }
        let secant = (lo * at_hi - hi * at_lo) / (at_hi - at_lo);
        let t = if lo < secant && secant < hi {
            secant
        } else {
            0.5 * (lo + hi)
        };
        let at = f(t);
        if at == 0.0 {
            return t;
        }
        if is_positive(at) == is_positive(at_lo) {
            (lo, at_lo) = (t, at);
            if kept == 1 {
                at_hi *= 0.5;
            }
            kept = 1;
        } else {
            (hi, at_hi) = (t, at);
            if kept == -1 {
                at_lo *= 0.5;
            }
            kept = -1;
        }
    }
    0.5 * (lo + hi)
}

/// Two zeros around sample `k` that no sign change between samples shows:
/// when `|f|` has a local minimum at `k`, the extremum of `f` between the
/// neighbours is found by golden section, and if it has the other sign the
/// zeros on each side of it are refined.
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
    let at_extremum = f(extremum);
    if is_positive(at_extremum) == is_positive(at) {
        return None;
    }
    Some([
        refine(f, lo, extremum, before, at_extremum).rem_euclid(TAU),
        refine(f, extremum, hi, at_extremum, after).rem_euclid(TAU),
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
