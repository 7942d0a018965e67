//! Where rows go: JSONL, CSV, a Markdown table, and the human table on
//! stdout. File outputs are written through [`AtomicFile`], so they appear
//! whole (or, after Ctrl-C, with every row that finished) and never half.

use std::collections::BTreeMap;
use std::io::{self, Write};
use std::path::Path;

use serde::Serialize;

use super::atomic::AtomicFile;
use super::metrics::{Comparison, Spl};
use super::row::{Row, Status};
use crate::model::SolverSettings;

/// Counts of rows by status, and their SPL.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Tally {
    pub by_status: BTreeMap<Status, usize>,
    pub spl: Spl,
}

impl Tally {
    pub fn add(&mut self, row: &Row) {
        *self.by_status.entry(row.status).or_default() += 1;
        self.spl.add(row);
    }
    pub fn total(&self) -> usize {
        self.by_status.values().sum()
    }
    pub fn count(&self, status: Status) -> usize {
        self.by_status.get(&status).copied().unwrap_or(0)
    }
    /// Runs that ran and did not converge.
    pub fn failures(&self) -> usize {
        self.total()
            - self.count(Status::Converged)
            - self.count(Status::Invalid)
            - self.count(Status::Unsupported)
    }
}

impl std::fmt::Display for Tally {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        let total = self.total();
        write!(f, "{total} row{}", if total == 1 { "" } else { "s" })?;
        let parts: Vec<String> = self
            .by_status
            .iter()
            .map(|(status, count)| format!("{count} {}", status.name()))
            .collect();
        if !parts.is_empty() {
            write!(f, ": {}", parts.join(", "))?;
        }
        if self.spl.counted + self.spl.unknown > 0 {
            write!(f, "; {}", self.spl)?;
        }
        Ok(())
    }
}

pub(super) trait Sink {
    fn write(&mut self, row: &Row) -> io::Result<()>;
    /// After the last row: write any footer (the tally, and compare's
    /// table of the laws) and put the file in place.
    fn finish(self: Box<Self>, tally: &Tally, comparison: Option<&Comparison>) -> io::Result<()>;
}

/// One JSON object per line, flushed as each row is written.
pub(super) struct Jsonl {
    out: Box<dyn Committable>,
}

impl Jsonl {
    /// `-` is standard output.
    pub(super) fn create(path: &Path) -> io::Result<Jsonl> {
        let out: Box<dyn Committable> = if path.as_os_str() == "-" {
            Box::new(io::stdout())
        } else {
            Box::new(AtomicFile::create(path)?)
        };
        Ok(Jsonl { out })
    }
}

impl Sink for Jsonl {
    fn write(&mut self, row: &Row) -> io::Result<()> {
        let mut line = serde_json::to_vec(row).map_err(io::Error::other)?;
        line.push(b'\n');
        self.out.write_all(&line)?;
        self.out.flush()
    }
    fn finish(self: Box<Self>, _: &Tally, _: Option<&Comparison>) -> io::Result<()> {
        self.out.commit()
    }
}

/// Something a sink writes to and then puts in place.
trait Committable: Write {
    fn commit(self: Box<Self>) -> io::Result<()>;
}

impl Committable for AtomicFile {
    fn commit(self: Box<Self>) -> io::Result<()> {
        AtomicFile::commit(*self)
    }
}

impl Committable for io::Stdout {
    fn commit(mut self: Box<Self>) -> io::Result<()> {
        self.flush()
    }
}

/// One flat record per row, for spreadsheets.
pub(super) struct Csv {
    writer: csv::Writer<AtomicFile>,
}

impl Csv {
    pub(super) fn create(path: &Path) -> io::Result<Csv> {
        Ok(Csv {
            writer: csv::Writer::from_writer(AtomicFile::create(path)?),
        })
    }
}

impl Sink for Csv {
    fn write(&mut self, row: &Row) -> io::Result<()> {
        self.writer
            .serialize(FlatRow::of(row))
            .map_err(io::Error::other)
    }
    fn finish(self: Box<Self>, _: &Tally, _: Option<&Comparison>) -> io::Result<()> {
        let file = self
            .writer
            .into_inner()
            .map_err(|error| io::Error::other(error.to_string()))?;
        file.commit()
    }
}

/// The CSV columns: everything in the JSONL row but the nested details.
#[derive(Serialize)]
struct FlatRow<'a> {
    run: usize,
    file: &'a str,
    scenario: &'a str,
    law: Option<&'a str>,
    sweep: String,
    status: &'static str,
    detail: &'a str,
    robot: Option<&'static str>,
    solver: Option<&'static str>,
    dt: Option<f64>,
    rtol: Option<f64>,
    atol: Option<f64>,
    t_max: Option<f64>,
    tolerance: Option<f64>,
    time_to_target: Option<f64>,
    final_time: Option<f64>,
    final_distance: Option<f64>,
    steps: Option<u64>,
    rejected: Option<u64>,
    evaluations: Option<u64>,
    path_length: Option<f64>,
    shortest_path: Option<f64>,
    path_ratio: Option<f64>,
    min_clearance_r: Option<f64>,
    clearance_gap: Option<f64>,
    /// When the robot first left a written workspace (empty if it did not).
    left_workspace_t: Option<f64>,
    lyapunov_monotonic: Option<bool>,
    lyapunov_rises: Option<u64>,
    lyapunov_largest_rise: Option<f64>,
    wall_time: Option<f64>,
    scenario_hash: Option<&'a str>,
    navsim_version: &'static str,
}

impl<'a> FlatRow<'a> {
    fn of(row: &'a Row) -> FlatRow<'a> {
        let summary = row.summary.as_ref();
        let result = summary.map(|s| &s.result);
        let (dt, rtol, atol) = match row.solver {
            Some(SolverSettings::Rk4 { dt, .. }) => (Some(dt), None, None),
            Some(SolverSettings::Dopri5 { rtol, atol, .. }) => (None, Some(rtol), Some(atol)),
            None => (None, None, None),
        };
        FlatRow {
            run: row.run,
            file: &row.file,
            scenario: row.scenario_label(),
            law: row.law.as_deref(),
            sweep: row.sweep_label(),
            status: row.status.name(),
            detail: &row.detail,
            robot: row.robot,
            solver: row.solver.as_ref().map(SolverSettings::method_name),
            dt,
            rtol,
            atol,
            t_max: row.solver.as_ref().map(SolverSettings::t_max),
            tolerance: row.solver.as_ref().map(SolverSettings::tolerance),
            time_to_target: result.and_then(|r| r.time_to_target),
            final_time: summary.map(|s| s.final_time),
            final_distance: result.map(|r| r.final_distance),
            steps: summary.map(|s| s.stats.steps),
            rejected: summary.map(|s| s.stats.rejected),
            evaluations: summary.map(|s| s.stats.evaluations),
            path_length: result.map(|r| r.path_length),
            shortest_path: result.and_then(|r| r.shortest_path),
            path_ratio: result.and_then(|r| r.path_ratio),
            min_clearance_r: result.and_then(|r| r.clearance.as_ref()).map(|c| c.min_r),
            clearance_gap: result
                .and_then(|r| r.clearance.as_ref())
                .and_then(|c| c.gap),
            left_workspace_t: result.and_then(|r| r.left_workspace).map(|exit| exit.t),
            lyapunov_monotonic: result.map(|r| r.audit.monotonic),
            lyapunov_rises: result.map(|r| r.audit.rises),
            lyapunov_largest_rise: result
                .and_then(|r| r.audit.largest_rise.as_ref())
                .map(|rise| rise.amount),
            wall_time: summary.map(|s| s.wall_time),
            scenario_hash: row.scenario_hash.as_deref(),
            navsim_version: row.navsim_version,
        }
    }
}

/// The columns of the human table and of the Markdown table.
const COLUMNS: [&str; 15] = [
    "file",
    "scenario",
    "law",
    "outcome",
    "t target",
    "t final",
    "distance",
    "steps",
    "path",
    "shortest",
    "ratio",
    "min gap",
    "L monotone",
    "wall ms",
    "detail",
];

/// Text columns read left-aligned, numbers right-aligned.
fn left_aligned(column: usize) -> bool {
    column < 4 || column == COLUMNS.len() - 1
}

/// A row's cells under [`COLUMNS`], numbers rounded for reading.
fn cells(row: &Row) -> [String; 15] {
    let dash = || "-".to_string();
    let summary = row.summary.as_ref();
    let result = summary.map(|s| &s.result);
    let number = |value: Option<f64>| value.map_or_else(dash, |v| format!("{v:.3}"));
    [
        row.file.clone(),
        row.scenario_label().to_string(),
        row.law_label().to_string(),
        row.status.name().to_string(),
        number(result.and_then(|r| r.time_to_target)),
        number(summary.map(|s| s.final_time)),
        result.map_or_else(dash, |r| format!("{:.2e}", r.final_distance)),
        summary.map_or_else(dash, |s| s.stats.steps.to_string()),
        number(result.map(|r| r.path_length)),
        number(result.and_then(|r| r.shortest_path)),
        number(result.and_then(|r| r.path_ratio)),
        number(
            result
                .and_then(|r| r.clearance.as_ref())
                .and_then(|c| c.gap),
        ),
        result.map_or_else(dash, |r| {
            if r.audit.monotonic {
                "yes".to_string()
            } else {
                format!("no ({} rises)", r.audit.rises)
            }
        }),
        summary.map_or_else(dash, |s| format!("{:.1}", s.wall_time * 1e3)),
        row.detail.clone(),
    ]
}

/// The first columns are as wide as the longest file and scenario names of
/// the plan (known before anything runs, so rows can stream).
pub(super) struct Table<W: Write> {
    out: W,
    widths: [usize; 15],
}

impl<W: Write> Table<W> {
    pub(super) fn new(mut out: W, longest: [usize; 3]) -> io::Result<Self> {
        let mut widths = COLUMNS.map(str::len);
        for (width, longest) in widths.iter_mut().zip(longest) {
            *width = (*width).max(longest);
        }
        widths[3] = widths[3].max("numerical_error".len());
        widths[6] = widths[6].max("1.00e-3".len());
        let header = COLUMNS.map(str::to_string);
        writeln!(out, "{}", padded(&header, &widths))?;
        let rule: Vec<String> = widths.iter().map(|&width| "─".repeat(width)).collect();
        writeln!(out, "{}", rule.join("  "))?;
        Ok(Table { out, widths })
    }
}

fn padded(cells: &[String; 15], widths: &[usize; 15]) -> String {
    let line: Vec<String> = cells
        .iter()
        .zip(widths)
        .enumerate()
        .map(|(index, (cell, &width))| {
            if left_aligned(index) {
                format!("{cell:<width$}")
            } else {
                format!("{cell:>width$}")
            }
        })
        .collect();
    line.join("  ").trim_end().to_string()
}

impl<W: Write> Sink for Table<W> {
    fn write(&mut self, row: &Row) -> io::Result<()> {
        writeln!(self.out, "{}", padded(&cells(row), &self.widths))
    }
    fn finish(mut self: Box<Self>, tally: &Tally, _: Option<&Comparison>) -> io::Result<()> {
        writeln!(self.out, "\n{tally}")?;
        self.out.flush()
    }
}

/// A GitHub-flavoured Markdown table, the tally below it.
pub(super) struct Markdown {
    out: AtomicFile,
}

impl Markdown {
    pub(super) fn create(path: &Path) -> io::Result<Markdown> {
        let mut out = AtomicFile::create(path)?;
        writeln!(out, "| {} |", COLUMNS.join(" | "))?;
        let alignment: Vec<&str> = (0..COLUMNS.len())
            .map(|index| if left_aligned(index) { "---" } else { "---:" })
            .collect();
        writeln!(out, "|{}|", alignment.join("|"))?;
        Ok(Markdown { out })
    }
}

impl Sink for Markdown {
    fn write(&mut self, row: &Row) -> io::Result<()> {
        let cells = cells(row).map(|cell| cell.replace('|', "\\|"));
        writeln!(self.out, "| {} |", cells.join(" | "))
    }
    fn finish(
        mut self: Box<Self>,
        tally: &Tally,
        comparison: Option<&Comparison>,
    ) -> io::Result<()> {
        writeln!(self.out, "\n{tally}")?;
        if let Some(comparison) = comparison {
            writeln!(self.out, "\n{}", comparison.markdown())?;
        }
        self.out.commit()
    }
}
