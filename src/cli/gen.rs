//! `navsim gen`.

use super::Exit;

#[derive(Debug, clap::Args)]
pub struct GenArgs {}

pub fn run(_args: GenArgs) -> Exit {
    eprintln!("navsim gen: not built yet");
    Exit::Usage
}
