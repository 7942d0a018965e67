//! `navsim gen`: write random valid scenario files.

use std::path::{Path, PathBuf};

use rayon::prelude::*;

use super::Exit;
use crate::gen::{self, GenSettings, ObstacleCount, RobotKind, ShapeKind};

#[derive(Debug, clap::Args)]
#[command(
    after_help = "Examples:\n  navsim gen --count 100 --obstacles 10 --seed 1 --out random\n  navsim gen --count 1000 --obstacles 5..=20 --seed 7 --out sweep && navsim batch sweep"
)]
pub(super) struct GenArgs {
    /// How many files to write.
    #[arg(long)]
    count: usize,
    /// Obstacles per file: K, or a range A..B (B excluded) or A..=B.
    #[arg(long, value_name = "K|A..B")]
    obstacles: ObstacleCount,
    /// Seed: the same seed writes the same files on every machine.
    #[arg(long)]
    seed: u64,
    /// Directory to write into: created if missing; refused if it holds
    /// anything, unless --force.
    #[arg(long, value_name = "DIR")]
    out: PathBuf,
    /// Write into a directory that is not empty, first removing the
    /// `gen_*.nav` files of an earlier run (other files stay).
    #[arg(long)]
    force: bool,
    /// The robot of every scenario.
    #[arg(long, value_enum, default_value = "point_mass")]
    robot: RobotKind,
    /// Side of the square workspace [default: 30, or 10·√K for more than 9 obstacles].
    #[arg(long, value_name = "W")]
    workspace: Option<f64>,
    /// The fraction of the ellipses that move, each swinging about its place
    /// along a random direction by its larger semi-axis (`docs/batch.md`).
    #[arg(long, value_name = "FRACTION", default_value_t = 0.0)]
    moving: f64,
    /// The kinds of obstacle to draw among, each equally likely, e.g.
    /// `ellipse,segment,arc` (walls need a point_mass).
    #[arg(long, value_enum, value_delimiter = ',', default_value = "ellipse")]
    shapes: Vec<ShapeKind>,
    /// Point-mass robots per file: more than 1 writes a fleet of labelled
    /// robots (`r0`, `r1`, …, radius 0.3), each with its own target.
    #[arg(long, value_name = "N", default_value_t = 1)]
    robots: usize,
}

pub(super) fn run(args: GenArgs) -> Exit {
    let settings = GenSettings {
        count: args.count,
        seed: args.seed,
        obstacles: args.obstacles,
        robot: args.robot,
        workspace: args.workspace,
        moving: args.moving,
        shapes: distinct(args.shapes),
        robots: args.robots,
        ..GenSettings::default()
    };
    if let Err(message) = prepare_out(&args.out, args.force, &GENERATED) {
        eprintln!("navsim gen: {message}");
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

/// The kinds in their fixed order, each once (`segment,segment` draws
/// only segments, not twice as many).
pub(super) fn distinct(mut kinds: Vec<ShapeKind>) -> Vec<ShapeKind> {
    kinds.sort();
    kinds.dedup();
    kinds
}

/// The files an earlier run of a command wrote into its `--out` directory,
/// which `--force` removes before the new run writes its own.
pub(super) struct Earlier {
    /// How messages name them: `the gen_*.nav files`.
    pub(super) files: &'static str,
    pub(super) matches: fn(&Path) -> bool,
}

const GENERATED: Earlier = Earlier {
    files: "the gen_*.nav files",
    matches: is_generated_file,
};

/// Makes `out` ready to receive a run's files: created if missing; if it
/// holds anything, refused, or with `force` cleared of an earlier run's
/// files, so that no file of an earlier, larger run survives among the new
/// ones looking like part of them.
pub(super) fn prepare_out(out: &Path, force: bool, earlier: &Earlier) -> Result<(), String> {
    let shown = out.display();
    std::fs::create_dir_all(out).map_err(|error| format!("cannot create {shown}: {error}"))?;
    let entries: Vec<PathBuf> = std::fs::read_dir(out)
        .and_then(|entries| entries.map(|entry| Ok(entry?.path())).collect())
        .map_err(|error| format!("cannot list {shown}: {error}"))?;
    if entries.is_empty() {
        return Ok(());
    }
    if !force {
        return Err(format!(
            "{shown} is not empty ({} entr{}); choose a new directory, or pass --force \
             to replace {} of an earlier run",
            entries.len(),
            if entries.len() == 1 { "y" } else { "ies" },
            earlier.files
        ));
    }
    let earlier_files = entries
        .iter()
        .filter(|path| path.is_file() && (earlier.matches)(path));
    for path in earlier_files {
        std::fs::remove_file(path)
            .map_err(|error| format!("cannot remove {}: {error}", path.display()))?;
    }
    Ok(())
}

/// `gen_*.nav`, the names `gen` writes (see [`GenSettings::file_name`]).
fn is_generated_file(path: &Path) -> bool {
    path.file_name()
        .and_then(|name| name.to_str())
        .is_some_and(|name| name.starts_with("gen_") && name.ends_with(".nav"))
}
