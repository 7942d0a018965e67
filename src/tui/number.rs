//! Number formats shared by the panels.

/// Scientific notation with a signed two-digit exponent, `-1.2346e+02`,
/// so columns of values stay aligned.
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
