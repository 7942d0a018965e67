//! How navsim writes numbers for people: one place, so a diagnostic, a run
//! summary, a batch row and the terminal view show the same value the same
//! way. (Machine outputs — JSON, CSV — keep full precision.)
//!
//! * [`Sig`]: six significant digits, no trailing zeros, exponent form only
//!   for very small or large magnitudes (`0.25`, `2.9149`, `1e-300`). For
//!   prose: messages, summaries, tables.
//! * [`sci`]: fixed-width scientific notation with a signed two-digit
//!   exponent (`-1.2346e+02`), for columns that must stay aligned.

use std::fmt::{self, Display, Formatter};

use nalgebra::Vector2;

/// `1 obstacle`, `3 obstacles`: a count with its noun.
pub(crate) fn plural(count: usize, noun: &str) -> String {
    if count == 1 {
        format!("1 {noun}")
    } else {
        format!("{count} {noun}s")
    }
}

/// A number to 6 significant digits, without trailing zeros.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Sig(pub f64);

/// Magnitudes written without an exponent: `[1e-4, 1e6)`.
const PLAIN_MAGNITUDES: std::ops::Range<f64> = -4.0..6.0;

impl Display for Sig {
    fn fmt(&self, f: &mut Formatter<'_>) -> fmt::Result {
        let x = self.0;
        if x == 0.0 || !x.is_finite() {
            return write!(f, "{x}");
        }
        let magnitude = x.abs().log10().floor();
        if !PLAIN_MAGNITUDES.contains(&magnitude) {
            let text = format!("{x:.5e}");
            let (mantissa, exponent) = text.split_once('e').unwrap_or((&text, "0"));
            return write!(f, "{}e{exponent}", without_trailing_zeros(mantissa));
        }
        let decimals = (5.0 - magnitude).max(0.0) as usize;
        f.write_str(without_trailing_zeros(&format!("{x:.decimals$}")))
    }
}

/// `2.500` → `2.5`, `3.000` → `3`; integers stay as they are.
fn without_trailing_zeros(text: &str) -> &str {
    if text.contains('.') {
        text.trim_end_matches('0').trim_end_matches('.')
    } else {
        text
    }
}

/// A point `(x, y)`, each coordinate as [`Sig`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SigPoint(pub Vector2<f64>);

impl Display for SigPoint {
    fn fmt(&self, f: &mut Formatter<'_>) -> fmt::Result {
        write!(f, "({}, {})", Sig(self.0.x), Sig(self.0.y))
    }
}

/// Scientific notation with `decimals` digits after the point and a signed
/// two-digit exponent, `-1.2346e+02`, so columns of values stay aligned.
pub fn sci(value: f64, decimals: usize) -> String {
    if !value.is_finite() {
        return format!("{value}");
    }
    let plain = format!("{value:.decimals$e}");
    match plain.split_once('e') {
        Some((mantissa, exponent)) => {
            let exponent: i32 = exponent.parse().unwrap_or(0);
            let sign = if exponent < 0 { '-' } else { '+' };
            format!("{mantissa}e{sign}{:02}", exponent.abs())
        }
        None => plain,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn sig_keeps_six_digits_and_drops_trailing_zeros() {
        let cases = [
            (0.0, "0"),
            (-1.0, "-1"),
            (0.25, "0.25"),
            (2.914_904_7, "2.9149"),
            (123_456.7, "123457"),
            (1_234_567.0, "1.23457e6"),
            (1e-300, "1e-300"),
            (-1.155_47e-10, "-1.15547e-10"),
            (f64::INFINITY, "inf"),
        ];
        for (value, text) in cases {
            assert_eq!(Sig(value).to_string(), text, "{value:e}");
        }
    }

    #[test]
    fn sci_aligns_exponents() {
        assert_eq!(sci(-123.456, 4), "-1.2346e+02");
        assert_eq!(sci(0.001, 2), "1.00e-03");
    }
}
