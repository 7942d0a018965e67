//! `navsim batch`.

use super::Exit;

#[derive(Debug, clap::Args)]
pub struct BatchArgs {}

pub fn run(_args: BatchArgs) -> Exit {
    eprintln!("navsim batch: not built yet");
    Exit::Usage
}
