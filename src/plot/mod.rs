//! `navsim plot`: publication-style figures of a run, like the paper's
//! Figs. 1, 2 and 4, through plotters: SVG (text left to the viewer's fonts)
//! or PNG (text drawn from the embedded DejaVu Sans, so no system font is
//! needed).
//!
//! What cannot be seen is not written: obstacles smaller than a pixel or two
//! merge into a density raster, and path points closer than a pixel are
//! thinned, so a figure's size follows its pixels, not the scenario's.

mod cells;
mod density;
mod figure;
mod font;
mod format;
mod legend;
mod obstacles;
mod trace;
mod view;

pub use format::Format;
pub use trace::{Trace, TracePoint};

use crate::model::Scenario;
use crate::solver::{self, Summary};

/// A drawn run: the encoded figure and the engine's summary of the run.
#[derive(Debug, Clone)]
pub struct Figure {
    pub bytes: Vec<u8>,
    pub summary: Summary,
}

/// Simulates `scenario`, keeping a downsampled trace, and draws it.
pub fn plot(scenario: &Scenario, format: Format) -> Result<Figure, String> {
    let mut trace = Trace::for_scenario(scenario);
    let summary = solver::simulate(scenario, &mut trace);
    let bytes = figure::render(scenario, &trace.points(), &summary, format)?;
    Ok(Figure { bytes, summary })
}
