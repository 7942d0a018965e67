//! `navsim explore`: search for fields where a law fails, shrink and
//! classify each failure, and write them to a directory.

use std::io::{self, IsTerminal};
use std::path::PathBuf;
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::Arc;
use std::time::Duration;

use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};

use super::gen::{distinct, prepare_out, Earlier};
use super::Exit;
use crate::explore::{self, Budget, ExploreSettings, FailureKind, Progress, Report};
use crate::gen::{ObstacleCount, RobotKind, ShapeKind};
use crate::model::{self, Law};
use crate::number::plural;

#[derive(Debug, clap::Args)]
#[command(after_help = "\
A seed and --runs give the same DIR on every machine and with any --jobs: each run's
random draws come from the seed and the run's index, and runs see only what earlier
rounds of 64 found. --time stops after the round in which the time runs out, so what a
time budget finds depends on the machine's speed; every file names the --runs that
repeats it exactly.

Exit status: 0 the search finished (failures found or not), 1 invalid input,
2 usage or I/O error, 3 a failure was found and --fail-on-found was given,
130 interrupted by Ctrl-C (what was found so far is shrunk and written).

Examples:
  navsim explore --runs 3000 --seed 1 --out counterexamples
  navsim explore --time 60 --kinds stalled,timeout --out stalls
  navsim explore --runs 500 --robot rp_arm --obstacles 3..6 --fail-on-found --out arm")]
pub(super) struct ExploreArgs {
    /// Directory to write into: created if missing; refused if it holds
    /// anything, unless --force.
    #[arg(long, value_name = "DIR")]
    out: PathBuf,
    /// Write into a directory that is not empty, first removing the files
    /// of an earlier exploration (other files stay).
    #[arg(long)]
    force: bool,
    /// The law to explore (a law block without the keyword) [default: paper].
    #[arg(long, value_name = "SPEC")]
    law: Option<String>,
    /// The robot of every field.
    #[arg(long, value_enum, default_value = "point_mass")]
    robot: RobotKind,
    /// Obstacles per sampled field: K, or a range A..B (B excluded) or A..=B.
    #[arg(long, value_name = "K|A..B", default_value = "5..=15")]
    obstacles: ObstacleCount,
    /// The kinds of obstacle sampled fields draw among, as `navsim gen
    /// --shapes` (walls need a point_mass).
    #[arg(long, value_enum, value_delimiter = ',', default_value = "ellipse")]
    shapes: Vec<ShapeKind>,
    /// The fraction of the ellipses that move, as `navsim gen --moving`.
    #[arg(long, value_name = "FRACTION", default_value_t = 0.0)]
    moving: f64,
    /// Robots per sampled field, as `navsim gen --robots` (more than 1: a
    /// fleet, which only the paper's law steers).
    #[arg(long, value_name = "N", default_value_t = 1)]
    robots: usize,
    /// Search runs to make (shrinking runs not counted) [default: 1000].
    #[arg(long, value_name = "N", conflicts_with = "time", value_parser = clap::value_parser!(u64).range(1..))]
    runs: Option<u64>,
    /// Search for this many seconds instead of a number of runs (not
    /// reproducible: see below).
    #[arg(long, value_name = "SECS", value_parser = positive_seconds)]
    time: Option<f64>,
    /// Seed: the same seed and --runs give the same directory everywhere.
    #[arg(long, default_value_t = 0)]
    seed: u64,
    /// Worker threads [default: all cores]; the results never depend on it.
    #[arg(long, short = 'j', value_name = "N", value_parser = clap::value_parser!(u16).range(1..))]
    jobs: Option<u16>,
    /// The failure kinds to collect, comma-separated.
    #[arg(
        long,
        value_enum,
        value_delimiter = ',',
        default_value = "collision,stalled,timeout"
    )]
    kinds: Vec<FailureKind>,
    /// Exit 3 when any failure was found (for CI use of a law in development).
    #[arg(long)]
    fail_on_found: bool,
}

/// `--time`: a positive, finite number of seconds.
fn positive_seconds(text: &str) -> Result<f64, String> {
    match text.parse::<f64>() {
        Ok(seconds) if seconds.is_finite() && seconds > 0.0 => Ok(seconds),
        Ok(_) => Err("must be a positive number of seconds, e.g. 60".to_owned()),
        Err(error) => Err(format!("{error}: expected a number of seconds, e.g. 60")),
    }
}

pub(super) fn run(args: ExploreArgs) -> Exit {
    let law = match parse_law(args.law.as_deref(), args.robot) {
        Ok(law) => law,
        Err(exit) => return exit,
    };
    let mut kinds = args.kinds.clone();
    kinds.sort();
    kinds.dedup();
    let settings = ExploreSettings {
        seed: args.seed,
        budget: match (args.runs, args.time) {
            (_, Some(seconds)) => Budget::Time(Duration::from_secs_f64(seconds)),
            (runs, None) => Budget::Runs(runs.map_or(1000, |runs| runs as usize)),
        },
        obstacles: args.obstacles,
        robot: args.robot,
        shapes: distinct(args.shapes),
        moving: args.moving,
        robots: args.robots,
        law,
        kinds,
        jobs: args.jobs.map_or_else(default_jobs, usize::from),
    };
    let earlier = Earlier {
        files: "the NNN_KIND.nav and summary files",
        matches: explore::is_explore_output,
    };
    if let Err(error) = settings.check() {
        return refused(&error);
    }
    if let Err(message) = prepare_out(&args.out, args.force, &earlier) {
        eprintln!("navsim explore: {message}");
        return Exit::Usage;
    }
    let interrupt = Arc::new(AtomicBool::new(false));
    catch_interrupt(interrupt.clone());
    let progress = Bar::new(settings.budget);
    let report = explore::explore(&settings, &progress, &interrupt);
    progress.finish();
    let report = match report {
        Ok(report) => report,
        Err(error) => return refused(&error),
    };
    if let Err(error) = explore::write_directory(&report, &args.out) {
        eprintln!(
            "navsim explore: cannot write to {}: {error}",
            args.out.display()
        );
        return Exit::Usage;
    }
    eprintln!("navsim explore: {}", tally(&report, &args.out));
    if interrupt.load(Ordering::Relaxed) {
        Exit::Interrupted
    } else if args.fail_on_found && !report.counterexamples.is_empty() {
        Exit::NotConverged
    } else {
        Exit::Success
    }
}

/// Reports why explore did not run: a law the robot can't run is invalid
/// input, other refusals are usage errors.
fn refused(error: &explore::ExploreError) -> Exit {
    eprintln!("navsim explore: {error}");
    match error {
        explore::ExploreError::LawRefused { .. } => Exit::Invalid,
        _ => Exit::Usage,
    }
}

/// The law `--law` names (the paper's without it), reported as the
/// language reports a law block; the arm runs only the paper's law.
fn parse_law(spec: Option<&str>, robot: RobotKind) -> Result<Law, Exit> {
    let Some(spec) = spec else {
        return Ok(Law::default());
    };
    let law = model::parse_law(spec).map_err(|diagnostics| {
        model::eprint_diagnostics(&diagnostics);
        Exit::Invalid
    })?;
    if robot == RobotKind::RpArm && law.name() != "paper" {
        eprintln!(
            "navsim explore: --law {law}: the RP arm runs the paper's law (either `turn`); \
             explore another law with --robot point_mass"
        );
        return Err(Exit::Invalid);
    }
    Ok(law)
}

/// The first Ctrl-C ends the search (what was found is shrunk and
/// written); a second stops at once.
fn catch_interrupt(flag: Arc<AtomicBool>) {
    let handler = ctrlc::set_handler(move || {
        if flag.swap(true, Ordering::SeqCst) {
            std::process::exit(Exit::Interrupted as i32);
        }
    });
    if let Err(error) = handler {
        eprintln!("navsim explore: cannot catch Ctrl-C ({error}); an interrupted search loses what it found");
    }
}

/// `3000 runs in 21.4 s, 45 failures → 31 distinct (28 collision, 3 stalled), shrunk in 9.8 s; wrote DIR`.
fn tally(report: &Report, out: &std::path::Path) -> String {
    let per_kind: Vec<String> = report
        .settings
        .kinds
        .iter()
        .map(|kind| {
            let count = report
                .counterexamples
                .iter()
                .filter(|counterexample| counterexample.kind == *kind)
                .count();
            format!("{count} {kind}")
        })
        .collect();
    let unreproduced = if report.unreproduced > 0 {
        format!(
            " ({} did not fail again from the written text)",
            report.unreproduced
        )
    } else {
        String::new()
    };
    format!(
        "{} in {:.1} s ({}), {}{unreproduced} → {} ({}), shrunk in {:.1} s; wrote {}",
        plural(report.runs, "run"),
        report.search_time.as_secs_f64(),
        plural(report.settings.jobs, "job"),
        plural(report.failures, "failure"),
        plural(report.counterexamples.len(), "distinct failure"),
        per_kind.join(", "),
        report.shrink_time.as_secs_f64(),
        out.display()
    )
}

fn default_jobs() -> usize {
    std::thread::available_parallelism().map_or(1, usize::from)
}

/// The progress bar on stderr (runs, failures found, rate), hidden when
/// stderr is not a terminal.
struct Bar {
    bar: ProgressBar,
    budget: Budget,
}

impl Bar {
    fn new(budget: Budget) -> Self {
        if !io::stderr().is_terminal() {
            return Bar {
                bar: ProgressBar::hidden(),
                budget,
            };
        }
        let (length, template) = match budget {
            Budget::Runs(runs) => (
                runs as u64,
                "{bar:30.cyan/blue} {pos}/{len} runs · {msg} · {per_sec} · ETA {eta}",
            ),
            Budget::Time(limit) => (
                limit.as_secs().max(1),
                "{bar:30.cyan/blue} {pos}/{len} s · {msg}",
            ),
        };
        let bar = ProgressBar::with_draw_target(Some(length), ProgressDrawTarget::stderr());
        bar.set_style(style(template));
        bar.set_message("0 failures found");
        bar.enable_steady_tick(Duration::from_millis(200));
        Bar { bar, budget }
    }

    fn finish(&self) {
        self.bar.finish_and_clear();
    }
}

fn style(template: &str) -> ProgressStyle {
    ProgressStyle::with_template(template)
        .unwrap_or_else(|_| ProgressStyle::default_bar())
        .progress_chars("█▉▊▋▌▍▎▏ ")
}

impl Progress for Bar {
    fn searched(&self, runs: usize, failures: usize) {
        let found = plural(failures, "failure");
        match self.budget {
            Budget::Runs(_) => {
                self.bar.set_message(format!("{found} found"));
                self.bar.set_position(runs as u64);
            }
            Budget::Time(_) => {
                let rate = runs as f64 / self.bar.elapsed().as_secs_f64().max(1e-3);
                self.bar.set_message(format!(
                    "{} · {found} found · {rate:.0} runs/s",
                    plural(runs, "run")
                ));
                self.bar.set_position(self.bar.elapsed().as_secs());
            }
        }
    }

    fn shrinking(&self, failures: usize) {
        self.bar.set_style(style(
            "{bar:30.green/blue} shrinking {pos}/{len} failures · {elapsed}",
        ));
        self.bar.set_length(failures as u64);
        self.bar.set_position(0);
    }

    fn shrunk(&self) {
        self.bar.inc(1);
    }
}
