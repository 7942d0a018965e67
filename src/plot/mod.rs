//! `navsim plot`: publication-style SVG figures of a run, like the paper's
//! Figs. 1, 2 and 4, through plotters' SVG backend alone (text is left to
//! the SVG viewer's fonts, so no font files are needed to draw).

mod figure;
mod trace;

pub use figure::{render, Caption};
pub use trace::{Trace, TracePoint};

use crate::model::Scenario;
use crate::solver::{self, Summary};

/// A drawn run: the SVG text and the engine's summary of the run.
#[derive(Debug, Clone)]
pub struct Figure {
    pub svg: String,
    pub summary: Summary,
}

/// Simulates `scenario`, keeping a downsampled trace, and draws it.
pub fn plot(scenario: &Scenario) -> Result<Figure, String> {
    let mut trace = Trace::default();
    let summary = solver::simulate(scenario, &mut trace);
    let outcome = summary.outcome.to_string();
    let svg = render(scenario, &trace.points(), &Caption { outcome: &outcome })?;
    Ok(Figure { svg, summary })
}
