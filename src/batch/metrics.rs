//! What many rows add up to: SPL for batch and compare, and compare's table
//! of the laws side by side.
//!
//! SPL (success weighted by path length, Anderson et al., "On Evaluation
//! of Embodied Navigation Agents", 2018): `SPL = (1/N) Σ S_i ℓ_i / max(p_i, ℓ_i)`
//! over robot runs `i`: a single robot's run is one, a fleet's run one per
//! robot (each with its own outcome, shortest path and path length in
//! `summary.robots`), so `N` counts robots. `S_i` = 1 when robot `i`
//! converged (a converged robot had no collision: a collision ends its
//! run), `ℓ_i` its shortest path and `p_i` its path length. Robot runs
//! whose `ℓ_i` is unknown (no collision-free path, an RP arm, moving
//! obstacles, too many obstacles, no summary) are left out of `N` and
//! counted apart; invalid files and unsupported runs are not runs.

use std::fmt::Write as _;

use super::row::{Row, Status};
use crate::number::plural;

/// One run's term of the SPL sum.
pub fn spl_term(success: bool, shortest_path: f64, path_length: f64) -> f64 {
    if success {
        shortest_path / path_length.max(shortest_path)
    } else {
        0.0
    }
}

/// The SPL of the robot runs seen so far.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Spl {
    sum: f64,
    /// `N`: the robot runs with a known shortest path.
    pub counted: usize,
    /// Robot runs left out because their shortest path is unknown (a run
    /// without a summary counts one).
    pub unknown: usize,
}

impl Spl {
    pub fn add(&mut self, row: &Row) {
        if !ran(row.status) {
            return;
        }
        let Some(summary) = &row.summary else {
            self.unknown += 1;
            return;
        };
        for robot in summary.robot_results() {
            match robot.shortest_path {
                Some(shortest) => {
                    let converged = robot.outcome.is_converged();
                    self.sum += spl_term(converged, shortest, robot.path_length);
                    self.counted += 1;
                }
                None => self.unknown += 1,
            }
        }
    }

    /// `None` before any run with a known shortest path.
    pub fn value(&self) -> Option<f64> {
        (self.counted > 0).then(|| self.sum / self.counted as f64)
    }
}

impl std::fmt::Display for Spl {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self.value() {
            Some(spl) => write!(f, "SPL {spl:.3}")?,
            None => write!(f, "SPL -")?,
        }
        if self.unknown > 0 {
            write!(f, " ({} without a shortest path, left out)", self.unknown)?;
        }
        Ok(())
    }
}

/// Whether a row of this status is a run (not an invalid file, nor a law
/// the robot can't run).
fn ran(status: Status) -> bool {
    !matches!(status, Status::Invalid | Status::Unsupported)
}

/// The `q`-quantile of `values` by nearest rank: the `⌈q·n⌉`-th smallest
/// (so the median of an even count is the lower middle value).
pub fn nearest_rank(values: &mut [f64], q: f64) -> Option<f64> {
    if values.is_empty() {
        return None;
    }
    values.sort_by(f64::total_cmp);
    let rank = ((q * values.len() as f64).ceil() as usize).clamp(1, values.len());
    Some(values[rank - 1])
}

/// One law's runs, as compare's table sums them up.
#[derive(Debug, Clone, Default)]
struct LawRuns {
    law: String,
    runs: usize,
    by_status: [usize; 4],
    spl: Spl,
    unsupported: usize,
    path_ratios: Vec<f64>,
    gaps: Vec<f64>,
    times_to_target: Vec<f64>,
}

/// The outcomes compare's table gives a share of, in its column order.
const SHARES: [Status; 4] = [
    Status::Converged,
    Status::Collision,
    Status::Stalled,
    Status::Timeout,
];

impl LawRuns {
    fn add(&mut self, row: &Row) {
        self.spl.add(row);
        if row.status == Status::Unsupported {
            self.unsupported += 1;
        }
        if !ran(row.status) {
            return;
        }
        self.runs += 1;
        if let Some(index) = SHARES.iter().position(|&status| status == row.status) {
            self.by_status[index] += 1;
        }
        let Some(summary) = &row.summary else {
            return;
        };
        self.path_ratios
            .extend(summary.robot_results().filter_map(|robot| robot.path_ratio));
        self.gaps
            .extend(summary.result.clearance.as_ref().and_then(|c| c.gap));
        self.times_to_target.extend(summary.result.time_to_target);
    }

    /// The cells under [`COLUMNS`].
    fn cells(&self) -> Vec<String> {
        let share = |count: usize| match self.runs {
            0 => "-".to_string(),
            runs => format!("{:.1}", 100.0 * count as f64 / runs as f64),
        };
        let number = |value: Option<f64>, digits: usize| {
            value.map_or_else(|| "-".to_string(), |v| format!("{v:.digits$}"))
        };
        let median = |values: &[f64]| nearest_rank(&mut values.to_vec(), 0.5);
        let mut cells = vec![self.law.clone(), self.runs.to_string()];
        cells.extend(self.by_status.iter().map(|&count| share(count)));
        cells.extend([
            number(self.spl.value(), 3),
            number(median(&self.path_ratios), 3),
            number(nearest_rank(&mut self.path_ratios.clone(), 0.95), 3),
            number(median(&self.gaps), 3),
            number(median(&self.times_to_target), 1),
        ]);
        cells
    }
}

/// The columns of compare's table.
const COLUMNS: [&str; 11] = [
    "law",
    "runs",
    "converged %",
    "collision %",
    "stalled %",
    "timeout %",
    "SPL",
    "ratio median",
    "ratio p95",
    "gap median",
    "t target median",
];

/// Every law's runs, in the order the laws were given.
#[derive(Debug, Clone, Default)]
pub struct Comparison {
    laws: Vec<LawRuns>,
}

impl Comparison {
    /// Starts the table with one (empty) line per law, in this order.
    pub fn new(laws: impl IntoIterator<Item = String>) -> Comparison {
        Comparison {
            laws: laws
                .into_iter()
                .map(|law| LawRuns {
                    law,
                    ..LawRuns::default()
                })
                .collect(),
        }
    }

    /// Adds `row` to its law's line (an invalid file's row has no law).
    pub fn add(&mut self, row: &Row) {
        let Some(law) = &row.law else {
            return;
        };
        if let Some(line) = self.laws.iter_mut().find(|line| &line.law == law) {
            line.add(row);
        }
    }

    /// The table in columns, for the terminal.
    pub fn text(&self) -> String {
        let lines: Vec<Vec<String>> = self.laws.iter().map(LawRuns::cells).collect();
        let mut widths = COLUMNS.map(str::len);
        for cells in &lines {
            for (width, cell) in widths.iter_mut().zip(cells) {
                *width = (*width).max(cell.chars().count());
            }
        }
        let pad = |cells: &[String]| {
            let padded: Vec<String> = cells
                .iter()
                .zip(widths)
                .enumerate()
                .map(|(index, (cell, width))| match index {
                    0 => format!("{cell:<width$}"),
                    _ => format!("{cell:>width$}"),
                })
                .collect();
            padded.join("  ").trim_end().to_string() + "\n"
        };
        let mut text = pad(&COLUMNS.map(str::to_string));
        let rule: Vec<String> = widths.iter().map(|&width| "─".repeat(width)).collect();
        text += &(rule.join("  ") + "\n");
        lines.iter().for_each(|cells| text += &pad(cells));
        text + &self.notes()
    }

    /// The table in GitHub-flavoured Markdown.
    pub fn markdown(&self) -> String {
        let mut text = format!("| {} |\n|---|", COLUMNS.join(" | "));
        text += &"---:|".repeat(COLUMNS.len() - 1);
        text.push('\n');
        for line in &self.laws {
            let cells: Vec<String> = line.cells().iter().map(|c| c.replace('|', "\\|")).collect();
            let _ = writeln!(text, "| {} |", cells.join(" | "));
        }
        text + &self.notes()
    }

    /// What the table leaves out: robot runs without a shortest path (not
    /// in SPL) and runs the robot could not make.
    fn notes(&self) -> String {
        let mut notes = String::new();
        for line in &self.laws {
            if line.spl.unknown > 0 {
                let _ = writeln!(
                    notes,
                    "{}: SPL leaves out {} without a shortest path",
                    line.law,
                    plural(line.spl.unknown, "robot run")
                );
            }
            if line.unsupported > 0 {
                let _ = writeln!(
                    notes,
                    "{}: {} not run (the robot can't run this law)",
                    line.law,
                    plural(line.unsupported, "scenario")
                );
            }
        }
        notes
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn spl_terms_of_hand_values() {
        assert_eq!(spl_term(true, 10.0, 10.0), 1.0);
        assert_eq!(spl_term(false, 10.0, 10.0), 0.0);
        assert_eq!(spl_term(true, 10.0, 20.0), 0.5);
        // A path a little shorter than the (1e-3 exact) shortest one counts 1.
        assert_eq!(spl_term(true, 10.0, 9.999), 1.0);
    }

    #[test]
    fn nearest_rank_takes_the_ceiling_rank() {
        let mut values = [4.0, 1.0, 3.0, 2.0];
        assert_eq!(nearest_rank(&mut values, 0.5), Some(2.0));
        assert_eq!(nearest_rank(&mut values, 0.95), Some(4.0));
        assert_eq!(nearest_rank(&mut values, 0.0), Some(1.0));
        assert_eq!(nearest_rank(&mut [], 0.5), None);
    }
}
