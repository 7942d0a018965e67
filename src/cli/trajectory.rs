//! The trajectory as CSV (`navsim run --trajectory`): an observer, so a long
//! run is written as it goes.
//!
//! Columns `t,x,y,L,dL_dt,eps,speed,min_R`, `r,theta` for the arm, then
//! `event,obstacle,beta`. One row per instant: the first sample, every
//! `every`-th sample, every event, and the last state. `min_R` is empty
//! outside every sensing zone. An event row names the event
//! ([`EventKind::name`]), the obstacle as messages name it (its label,
//! `#index`, `link`, `max_extension`; see [`ObstacleNames`]) and, for
//! `beta_switched`, the new `β` (`+1`, `-1`); other rows leave them empty.
//! Events at one instant share its row, their entries joined by `;`.
//! Numbers are written in their shortest round-trip form.
//!
//! A fleet's trajectory is in long form: a first column `robot` (its
//! label), then the same columns, one row per robot and instant, each
//! robot thinned by `every` on its own (`pandas`: `df.groupby("robot")`, or
//! `df.pivot(index="t", columns="robot")` on the step rows).

use std::io::{self, Write};

use serde::Serialize;

use crate::model::{Robot, Scenario};
use crate::solver::{Event, EventKind, Observer, ObstacleNames, Sample, Sampling, Summary};

/// The trajectory CSV writer: `every` thins the samples, `sampling` says
/// what a sample is (an accepted step, or a uniform time).
pub struct TrajectoryCsv<'a, W: Write> {
    out: csv::Writer<W>,
    sampling: Sampling,
    every: u64,
    /// Samples seen, per robot (one entry for a single robot).
    samples: Vec<u64>,
    /// The names of the obstacles of the scenario it writes.
    names: ObstacleNames<'a>,
    /// A fleet's robot labels; empty for one robot.
    labels: Vec<String>,
    /// Per robot, the latest instant not yet written, so events at the
    /// same time join it and the final state is always written.
    pending: Vec<Option<Row>>,
    error: Option<csv::Error>,
    /// Data rows written so far.
    rows: u64,
    /// The row count at which to tell, and whom ([`Self::tell_at_rows`]).
    notice: Option<(u64, Notice<'a>)>,
}

type Notice<'a> = Box<dyn FnMut(u64) + 'a>;

/// One instant, with the events located at it.
struct Row {
    sample: Sample,
    events: Vec<EventCells>,
    /// False for a sample skipped by `every`: written only if it is the last.
    due: bool,
}

struct EventCells {
    event: &'static str,
    obstacle: String,
    beta: String,
}

/// A CSV cell: a number (empty when absent) or text.
#[derive(Serialize)]
#[serde(untagged)]
enum Cell<'a> {
    Number(Option<f64>),
    Text(&'a str),
}

impl<'a, W: Write> TrajectoryCsv<'a, W> {
    /// Every `every`-th sample (0 is taken as 1) of those `sampling` asks
    /// for, of a run of the scenario whose obstacles `names` names.
    pub fn new(out: W, names: ObstacleNames<'a>, every: u64, sampling: Sampling) -> Self {
        TrajectoryCsv {
            out: csv::Writer::from_writer(out),
            sampling,
            every: every.max(1),
            samples: vec![0],
            names,
            labels: Vec::new(),
            pending: vec![None],
            error: None,
            rows: 0,
            notice: None,
        }
    }

    /// Calls `tell` once, when the file reaches `rows` data rows: a run of
    /// tiny steps (a fleet jammed at dopri5's tight tolerances takes steps
    /// of 1e-9) writes gigabytes, and the user should hear of it while it
    /// runs, not when the disk is full.
    pub fn tell_at_rows(mut self, rows: u64, tell: impl FnMut(u64) + 'a) -> Self {
        self.notice = Some((rows, Box::new(tell)));
        self
    }

    /// Flushes and reports the first write error, if any.
    pub fn close(mut self) -> io::Result<()> {
        if let Some(error) = self.error.take() {
            return Err(io::Error::other(error));
        }
        self.out.flush()
    }

    fn keep(&mut self, result: csv::Result<()>) {
        if let (Err(error), None) = (result, &self.error) {
            self.error = Some(error);
        }
    }

    /// Makes `row` the pending one of its robot, writing the one before it
    /// if it is due.
    fn replace_pending(&mut self, row: Row) {
        let robot = row.sample.robot.unwrap_or(0);
        if let Some(previous) = self.pending[robot].replace(row) {
            if previous.due {
                self.write_row(&previous);
            }
        }
    }

    fn write_row(&mut self, row: &Row) {
        let sample = &row.sample;
        let label = sample.robot.and_then(|i| self.labels.get(i));
        let mut cells: Vec<Cell> = label.map(|l| Cell::Text(l)).into_iter().collect();
        cells.extend(
            sample
                .values()
                .iter()
                .map(|&value| Cell::Number(Some(value).filter(|v| v.is_finite()))),
        );
        if let Some((r, theta)) = sample.joints {
            cells.extend([Cell::Number(Some(r)), Cell::Number(Some(theta))]);
        }
        let joined = |cell: fn(&EventCells) -> &str| {
            row.events.iter().map(cell).collect::<Vec<_>>().join(";")
        };
        let (event, obstacle, beta) = (
            joined(|e| e.event),
            joined(|e| &e.obstacle),
            joined(|e| &e.beta),
        );
        cells.extend([Cell::Text(&event), Cell::Text(&obstacle), Cell::Text(&beta)]);
        let result = self.out.serialize(cells);
        self.keep(result);
        self.rows += 1;
        if let Some((at, tell)) = &mut self.notice {
            if self.rows == *at {
                tell(self.rows);
            }
        }
    }

    fn cells_of(&self, kind: &EventKind) -> EventCells {
        let obstacle = kind
            .obstacle()
            .map_or_else(String::new, |id| self.names.get(id).name);
        let beta = match kind {
            EventKind::BetaSwitched { beta, .. } => format!("{beta:+}"),
            _ => String::new(),
        };
        EventCells {
            event: kind.name(),
            obstacle,
            beta,
        }
    }
}

impl<W: Write> Observer for TrajectoryCsv<'_, W> {
    fn sampling(&self) -> Sampling {
        self.sampling
    }

    fn start(&mut self, scenario: &Scenario) {
        self.labels = scenario.fleet.iter().map(|r| r.label.clone()).collect();
        let robots = self.labels.len().max(1);
        (self.samples, self.pending) = (vec![0; robots], (0..robots).map(|_| None).collect());
        let mut header = match scenario.is_fleet() {
            true => vec!["robot"],
            false => Vec::new(),
        };
        header.extend(["t", "x", "y", "L", "dL_dt", "eps", "speed", "min_R"]);
        if matches!(scenario.robot, Robot::RpArm(_)) {
            header.extend(["r", "theta"]);
        }
        header.extend(["event", "obstacle", "beta"]);
        let result = self.out.write_record(header);
        self.keep(result);
    }

    fn step(&mut self, sample: &Sample) {
        let robot = sample.robot.unwrap_or(0);
        let due = self.samples[robot].is_multiple_of(self.every);
        self.samples[robot] += 1;
        match &mut self.pending[robot] {
            Some(row) if row.sample.t == sample.t => row.due |= due,
            _ => self.replace_pending(Row {
                sample: *sample,
                events: Vec::new(),
                due,
            }),
        }
    }

    fn event(&mut self, event: &Event) {
        let cells = self.cells_of(&event.kind);
        match &mut self.pending[event.sample.robot.unwrap_or(0)] {
            Some(row) if row.sample.t == event.t() => {
                row.events.push(cells);
                row.due = true;
            }
            _ => self.replace_pending(Row {
                sample: event.sample,
                events: vec![cells],
                due: true,
            }),
        }
    }

    fn finish(&mut self, _summary: &Summary) {
        for robot in 0..self.pending.len() {
            if let Some(last) = self.pending[robot].take() {
                self.write_row(&last);
            }
        }
    }
}
