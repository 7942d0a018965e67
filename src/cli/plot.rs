//! `navsim plot`.

use super::Exit;

#[derive(Debug, clap::Args)]
pub struct PlotArgs {}

pub fn run(_args: PlotArgs) -> Exit {
    eprintln!("navsim plot: not built yet");
    Exit::Usage
}
