//! `navsim run`.

use super::Exit;

#[derive(Debug, clap::Args)]
pub struct RunArgs {}

pub fn run(_args: RunArgs) -> Exit {
    eprintln!("navsim run: not built yet");
    Exit::Usage
}
