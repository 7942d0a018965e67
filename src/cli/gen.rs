//! `navsim gen`: write random valid scenario files.

use std::path::PathBuf;

use rayon::prelude::*;

use super::Exit;
use crate::gen::{self, GenSettings, ObstacleCount, RobotKind};

#[derive(Debug, clap::Args)]
#[command(
    after_help = "Examples:\n  navsim gen --count 100 --obstacles 10 --seed 1 --out random\n  navsim gen --count 1000 --obstacles 5..=20 --seed 7 --out sweep && navsim batch sweep"
)]
pub struct GenArgs {
    /// How many files to write.
    #[arg(long)]
    count: usize,
    /// Obstacles per file: K, or a range A..B (B excluded) or A..=B.
    #[arg(long, value_name = "K|A..B")]
    obstacles: ObstacleCount,
    /// Seed: the same seed writes the same files on every machine.
    #[arg(long)]
    seed: u64,
    /// Directory to write into (created if missing).
    #[arg(long, value_name = "DIR")]
    out: PathBuf,
    /// The robot of every scenario.
    #[arg(long, value_enum, default_value = "point_mass")]
    robot: RobotKind,
    /// Side of the square workspace [default: 30, or 10·√K for more than 9 obstacles].
    #[arg(long, value_name = "W")]
    workspace: Option<f64>,
}

pub fn run(args: GenArgs) -> Exit {
    let settings = GenSettings {
        count: args.count,
        seed: args.seed,
        obstacles: args.obstacles,
        robot: args.robot,
        workspace: args.workspace,
        ..GenSettings::default()
    };
    if let Err(error) = std::fs::create_dir_all(&args.out) {
        eprintln!("navsim gen: cannot create {}: {error}", args.out.display());
        return Exit::Usage;
    }
    let written = (0..settings.count).into_par_iter().try_for_each(|index| {
        let generated = gen::generate(&settings, index).map_err(|error| error.to_string())?;
        let path = args.out.join(&generated.file_name);
        crate::batch::write_atomically(&path, generated.text.as_bytes())
            .map_err(|error| format!("cannot write {}: {error}", path.display()))
    });
    match written {
        Ok(()) => {
            eprintln!(
                "navsim gen: wrote {} file{} to {}",
                settings.count,
                if settings.count == 1 { "" } else { "s" },
                args.out.display()
            );
            Exit::Success
        }
        Err(message) => {
            eprintln!("navsim gen: {message}");
            Exit::Usage
        }
    }
}
