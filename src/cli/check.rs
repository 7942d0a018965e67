//! `navsim check`.

use super::Exit;

#[derive(Debug, clap::Args)]
pub struct CheckArgs {}

pub fn run(_args: CheckArgs) -> Exit {
    eprintln!("navsim check: not built yet");
    Exit::Usage
}
