//! `navsim plot`: publication-style figures of a run, like the paper's
//! Figs. 1, 2 and 4, through plotters: SVG (text left to the viewer's fonts)
//! or PNG (text drawn from the embedded DejaVu Sans, so no system font is
//! needed). Several laws on one field overlay their paths, one colour each,
//! beside the shortest collision-free path.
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
mod runs;
mod trace;
mod view;

pub use format::Format;
pub use trace::{Trace, TracePoint};

use crate::model::Scenario;
use crate::solver::{self, Summary};

/// A drawn figure: the encoded bytes and the engine's summary of each run
/// on it, in the order the runs were given.
#[derive(Debug, Clone)]
pub struct Figure {
    pub bytes: Vec<u8>,
    pub summaries: Vec<Summary>,
}

/// The most laws one figure tells apart, one colour each.
pub const MAX_LAWS: usize = runs::PALETTE.len();

/// Simulates `scenario`, keeping a downsampled trace, and draws it.
pub fn plot(scenario: &Scenario, format: Format) -> Result<Figure, String> {
    plot_laws(std::slice::from_ref(scenario), false, format)
}

/// Simulates each of `scenarios` — one field under different laws, at most
/// [`MAX_LAWS`] — and draws their paths over one map, with the shortest
/// collision-free path dashed when `shortest_path` asks for it (and one
/// exists).
pub fn plot_laws(
    scenarios: &[Scenario],
    shortest_path: bool,
    format: Format,
) -> Result<Figure, String> {
    let Some(field) = scenarios.first() else {
        return Err("no run to draw".to_owned());
    };
    if scenarios.len() > MAX_LAWS {
        return Err(format!(
            "{} laws are more than the {MAX_LAWS} one figure tells apart by colour",
            scenarios.len()
        ));
    }
    let runs = match field.is_fleet() {
        true if scenarios.len() > 1 => {
            return Err("a fleet is drawn under one law: give one --law at most".to_owned())
        }
        true => runs::simulate_fleet(field),
        false => runs::simulate(scenarios),
    };
    let shortest = shortest_path
        .then(|| solver::scenario_shortest_path(field).ok())
        .flatten();
    let bytes = figure::render(field, &runs, shortest.as_ref(), format)?;
    Ok(Figure {
        bytes,
        summaries: runs.into_iter().map(|run| run.summary).collect(),
    })
}
