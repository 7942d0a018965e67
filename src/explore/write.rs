//! The output directory of `navsim explore`: one `NNN_KIND.nav` per
//! distinct failure (its header says what it is and how to reproduce it),
//! `summary.jsonl` (one object per file) and `summary.md` (the counts and a
//! table). Nothing written depends on the machine or the thread count.

use std::fmt::Write as _;
use std::io;
use std::path::{Path, PathBuf};

use serde::Serialize;

use super::{obstacle_count, text, Class, Counterexample, FailureKind, Origin, Report};
use crate::atomic_file::write_atomically;
use crate::format::format_source;
use crate::number::{plural, Sig};
use crate::solver::Outcome;

/// The file names `explore` writes: `NNN_KIND.nav` and the two summaries
/// (what `--force` may replace).
pub fn is_explore_output(path: &Path) -> bool {
    let Some(name) = path.file_name().and_then(|name| name.to_str()) else {
        return false;
    };
    if name == "summary.jsonl" || name == "summary.md" {
        return true;
    }
    let Some((number, rest)) = name.split_once('_') else {
        return false;
    };
    let kind_file = FailureKind::ALL
        .iter()
        .any(|kind| rest == format!("{}.nav", kind.name()));
    number.len() >= 3 && number.bytes().all(|byte| byte.is_ascii_digit()) && kind_file
}

/// `003_collision.nav`, for the counterexample numbered `number` (from 1).
pub fn file_name(number: usize, kind: FailureKind) -> String {
    format!("{number:03}_{kind}.nav")
}

/// Writes every file of `report` into `dir` (which exists); returns the
/// paths of the counterexamples, in order.
pub fn write_directory(report: &Report, dir: &Path) -> io::Result<Vec<PathBuf>> {
    let mut paths = Vec::new();
    let mut rows = String::new();
    for (index, counterexample) in report.counterexamples.iter().enumerate() {
        let number = index + 1;
        let name = file_name(number, counterexample.kind);
        let mut scenario = counterexample.scenario.clone();
        scenario.name = format!("counterexample_{number:03}");
        let header = header(report, counterexample, &name);
        let path = dir.join(&name);
        let text = format_source(&text::render(&header, &scenario))
            .map_err(|_| io::Error::other(format!("{name}: the scenario's text does not parse")))?;
        write_atomically(&path, text.as_bytes())?;
        paths.push(path);
        let row = serde_json::to_string(&Row::new(report, counterexample, name))
            .map_err(io::Error::other)?;
        rows.push_str(&row);
        rows.push('\n');
    }
    write_atomically(&dir.join("summary.jsonl"), rows.as_bytes())?;
    write_atomically(&dir.join("summary.md"), markdown(report).as_bytes())?;
    Ok(paths)
}

/// The comment atop a counterexample file.
fn header(report: &Report, counterexample: &Counterexample, file: &str) -> String {
    let law = report.settings.law;
    let summary = &counterexample.summary;
    let classification = &counterexample.classification;
    let mut text = format!(
        "navsim explore: a counterexample to the law `{law}` ({}).\n\
         Outcome: {}.\n\
         Class: {} ({}).\n",
        counterexample.kind,
        summary.result.outcome,
        classification.class.name(),
        class_meaning(classification.class),
    );
    let mut features = Vec::new();
    if let Some(ratio) = classification.aspect_ratio {
        features.push(format!(
            "the obstacle {} has aspect ratio {}",
            obstacle_role(&summary.result.outcome),
            Sig(super::round_significant(ratio, 3))
        ));
    }
    features.push(format!(
        "the straight start–target segment is {}",
        if classification.segment_blocked {
            "blocked"
        } else {
            "clear"
        }
    ));
    let _ = writeln!(text, "Features: {}.", features.join("; "));
    let _ = writeln!(
        text,
        "Found: seed {}, run {}{} with {}{}; shrunk to {}{} in {} test runs{}.",
        report.settings.seed,
        counterexample.run,
        origin_note(counterexample.origin),
        plural(counterexample.obstacles_found, "obstacle"),
        robots_note(counterexample.robots_found),
        obstacle_count(&counterexample.scenario),
        robots_note(counterexample.scenario.fleet.len()),
        counterexample.shrink_tests,
        also_found_note(&counterexample.also_found_at),
    );
    let _ = writeln!(
        text,
        "Reproduce: navsim run {file}   (exits 3: not converged)"
    );
    let _ = write!(text, "Search: {}", report.settings.command(report.runs));
    text
}

fn class_meaning(class: Class) -> &'static str {
    match class {
        Class::Forced => {
            "no path inside the disk ‖x − e‖ ≤ ‖x0 − e‖ reaches the target: \
             no law with dL/dt ≤ 0 can succeed"
        }
        Class::Avoidable => {
            "a path on which the distance to the target never increases exists: \
             the law chose wrong"
        }
        Class::Detour => {
            "the disk is connected, but every way to the target first moves away \
             from it (at the grid's resolution): no law with dL/dt ≤ 0 can succeed"
        }
        Class::Moving => {
            "obstacles move or robots share the field: the free space changes with \
             the time, and the fixed-field certificates do not apply"
        }
    }
}

/// How the obstacle whose aspect ratio is reported relates to the outcome.
fn obstacle_role(outcome: &Outcome) -> &'static str {
    match outcome {
        Outcome::Collision { .. } => "hit",
        Outcome::Stalled {
            obstacle: Some(_), ..
        } => "holding the robot",
        _ => "the robot came closest to",
    }
}

/// `, 4 robots` for a fleet, nothing for one robot.
fn robots_note(robots: usize) -> String {
    match robots {
        0 => String::new(),
        robots => format!(", {}", plural(robots, "robot")),
    }
}

fn origin_note(origin: Origin) -> String {
    match origin {
        Origin::Sampled => " (a field of navsim gen)".to_owned(),
        Origin::Mutated { parent } => format!(" (a mutation of run {parent})"),
    }
}

fn also_found_note(runs: &[usize]) -> String {
    if runs.is_empty() {
        return String::new();
    }
    let listed: Vec<String> = runs.iter().take(5).map(usize::to_string).collect();
    let more = runs.len().saturating_sub(5);
    let tail = if more > 0 {
        format!(" and {more} more")
    } else {
        String::new()
    };
    format!(
        "; also found at run{} {}{tail}",
        if runs.len() == 1 { "" } else { "s" },
        listed.join(", ")
    )
}

/// One line of `summary.jsonl`.
#[derive(Serialize)]
struct Row<'a> {
    file: String,
    kind: FailureKind,
    /// The outcome in `navsim run`'s words.
    detail: String,
    outcome: &'a Outcome,
    class: Class,
    aspect_ratio: Option<f64>,
    segment_blocked: bool,
    /// Ellipses and walls.
    obstacles: usize,
    walls: usize,
    /// The robots of a fleet; 0 for one robot.
    robots: usize,
    obstacles_found: usize,
    law: String,
    seed: u64,
    run: usize,
    origin: Origin,
    also_found_at: &'a [usize],
    shrink_tests: usize,
}

impl<'a> Row<'a> {
    fn new(report: &Report, counterexample: &'a Counterexample, file: String) -> Self {
        let classification = &counterexample.classification;
        Row {
            file,
            kind: counterexample.kind,
            detail: counterexample.summary.result.outcome.to_string(),
            outcome: &counterexample.summary.result.outcome,
            class: classification.class,
            aspect_ratio: classification.aspect_ratio,
            segment_blocked: classification.segment_blocked,
            obstacles: obstacle_count(&counterexample.scenario),
            walls: counterexample.scenario.walls.len(),
            robots: counterexample.scenario.fleet.len(),
            obstacles_found: counterexample.obstacles_found,
            law: report.settings.law.to_string(),
            seed: report.settings.seed,
            run: counterexample.run,
            origin: counterexample.origin,
            also_found_at: &counterexample.also_found_at,
            shrink_tests: counterexample.shrink_tests,
        }
    }
}

/// `summary.md`: the search, the counts per kind, and one row per file.
fn markdown(report: &Report) -> String {
    let distinct = &report.counterexamples;
    let mut text = format!(
        "# navsim explore\n\n`{}`\n\nLaw `{}`: {}, {} of the kinds looked for, {} after shrinking.\n\n",
        report.settings.command(report.runs),
        report.settings.law,
        plural(report.runs, "run"),
        plural(report.failures, "failure"),
        plural(distinct.len(), "distinct failure"),
    );
    text.push_str(
        "| kind | distinct | forced | avoidable | detour | moving | one obstacle | segment blocked |\n\
         | --- | ---: | ---: | ---: | ---: | ---: | ---: | ---: |\n",
    );
    for kind in &report.settings.kinds {
        let of_kind: Vec<&Counterexample> = distinct.iter().filter(|c| c.kind == *kind).collect();
        let count =
            |keep: &dyn Fn(&Counterexample) -> bool| of_kind.iter().filter(|c| keep(c)).count();
        let class = |class: Class| count(&|c| c.classification.class == class);
        let _ = writeln!(
            text,
            "| {kind} | {} | {} | {} | {} | {} | {} | {} |",
            of_kind.len(),
            class(Class::Forced),
            class(Class::Avoidable),
            class(Class::Detour),
            class(Class::Moving),
            share(count(&|c| obstacle_count(&c.scenario) == 1), of_kind.len()),
            share(count(&|c| c.classification.segment_blocked), of_kind.len()),
        );
    }
    if distinct.is_empty() {
        return text;
    }
    text.push_str(
        "\n| file | class | obstacles (found with) | aspect ratio | segment | outcome | run |\n\
         | --- | --- | ---: | ---: | --- | --- | ---: |\n",
    );
    for (index, counterexample) in distinct.iter().enumerate() {
        let classification = &counterexample.classification;
        let _ = writeln!(
            text,
            "| {} | {} | {} ({}) | {} | {} | {} | {} |",
            file_name(index + 1, counterexample.kind),
            classification.class.name(),
            obstacle_count(&counterexample.scenario),
            counterexample.obstacles_found,
            classification.aspect_ratio.map_or("–".to_owned(), |ratio| {
                Sig(super::round_significant(ratio, 3)).to_string()
            }),
            if classification.segment_blocked {
                "blocked"
            } else {
                "clear"
            },
            counterexample.summary.result.outcome,
            counterexample.run,
        );
    }
    text
}

/// `25 (89 %)`.
fn share(count: usize, total: usize) -> String {
    if total == 0 {
        return "0".to_owned();
    }
    format!(
        "{count} ({} %)",
        (100.0 * count as f64 / total as f64).round()
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn explore_outputs_are_recognised_by_name() {
        for name in [
            "001_collision.nav",
            "1234_timeout.nav",
            "summary.md",
            "summary.jsonl",
        ] {
            assert!(is_explore_output(Path::new(name)), "{name}");
        }
        for name in [
            "01_collision.nav",
            "001_converged.nav",
            "gen_0001.nav",
            "notes.md",
        ] {
            assert!(!is_explore_output(Path::new(name)), "{name}");
        }
        assert_eq!(file_name(7, FailureKind::Stalled), "007_stalled.nav");
    }
}
