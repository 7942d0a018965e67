//! The one font every figure's text is laid out and drawn with, embedded so
//! that a PNG needs no system font (its licence is `fonts/LICENSE`).

use std::sync::OnceLock;

use plotters::style::{register_font, FontStyle};

/// The family name the figures ask plotters for.
pub(super) const FAMILY: &str = "sans-serif";

const DEJAVU_SANS: &[u8] = include_bytes!("fonts/DejaVuSans.ttf");

/// Registers the embedded font under [`FAMILY`], once per process: plotters
/// measures text with it for every backend and draws it for bitmaps.
pub(super) fn ensure_registered() -> Result<(), String> {
    static REGISTERED: OnceLock<bool> = OnceLock::new();
    let valid =
        *REGISTERED.get_or_init(|| register_font(FAMILY, FontStyle::Normal, DEJAVU_SANS).is_ok());
    if valid {
        Ok(())
    } else {
        Err("the embedded font does not parse".to_owned())
    }
}
