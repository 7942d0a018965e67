//! The trajectory as CSV: an observer, so a long run is written as it goes.

use std::io::{self, BufWriter, Write};

use super::observer::Observer;
use super::outcome::{Event, EventKind, Sample};
use super::summary::Summary;
use crate::dynamics::ObstacleId;
use crate::model::{Robot, Scenario};

/// Writes `t,x,y,L,dL_dt,eps,speed,min_R` (plus `r,theta` for the arm) and
/// a last `event` column, for the first sample, every `every`-th step, every
/// event, and the last sample. Step rows leave `event` empty; an event row
/// names what happened (see `event_label`), so a script can find the
/// located instants without matching times. Numbers are printed in Rust's
/// shortest round-trip form (exponent for very small or large values);
/// `min_R` is `inf` outside every sensing zone. A step row at the very state
/// of the row before it is not repeated.
pub struct TrajectoryCsv<W: Write> {
    out: BufWriter<W>,
    every: u64,
    steps: u64,
    /// The latest sample not yet written, so the final state always is.
    unwritten: Option<Sample>,
    last_written: Option<Sample>,
    error: Option<io::Error>,
}

impl<W: Write> TrajectoryCsv<W> {
    /// `every` ≥ 1 (0 is taken as 1).
    pub fn new(out: W, every: u64) -> Self {
        TrajectoryCsv {
            out: BufWriter::new(out),
            every: every.max(1),
            steps: 0,
            unwritten: None,
            last_written: None,
            error: None,
        }
    }

    /// Flushes and reports the first write error, if any.
    pub fn close(mut self) -> io::Result<()> {
        if let Some(error) = self.error.take() {
            return Err(error);
        }
        self.out.flush()
    }

    fn write(&mut self, result: impl FnOnce(&mut BufWriter<W>) -> io::Result<()>) {
        if self.error.is_none() {
            if let Err(error) = result(&mut self.out) {
                self.error = Some(error);
            }
        }
    }

    fn write_step(&mut self, sample: &Sample) {
        if self.last_written.as_ref() != Some(sample) {
            self.write_row(sample, "");
        }
    }

    fn write_row(&mut self, sample: &Sample, event: &str) {
        self.last_written = Some(*sample);
        self.write(|out| {
            let [first, rest @ ..] = sample.values();
            write!(out, "{first:?}")?;
            for value in rest {
                write!(out, ",{value:?}")?;
            }
            if let Some((r, theta)) = sample.joints {
                write!(out, ",{r:?},{theta:?}")?;
            }
            writeln!(out, ",{event}")
        });
    }
}

/// `entered_target`, `converged`, `left_workspace`, `entered_zone:3`,
/// `left_zone:3`, `beta_switched:3:-1`, `collision:3`; an obstacle is its
/// 0-based index, or `link` / `max_extension` for the arm's artificial ones.
pub fn event_label(kind: &EventKind) -> String {
    let obstacle = |id: &ObstacleId| match id {
        ObstacleId::Ellipse(index) => index.to_string(),
        ObstacleId::Link => "link".to_owned(),
        ObstacleId::MaxExtension => "max_extension".to_owned(),
    };
    match kind {
        EventKind::EnteredTarget => "entered_target".to_owned(),
        EventKind::Converged => "converged".to_owned(),
        EventKind::LeftWorkspace => "left_workspace".to_owned(),
        EventKind::EnteredSensingZone { obstacle: id } => format!("entered_zone:{}", obstacle(id)),
        EventKind::LeftSensingZone { obstacle: id } => format!("left_zone:{}", obstacle(id)),
        EventKind::BetaSwitched { obstacle: id, beta } => {
            format!("beta_switched:{}:{beta}", obstacle(id))
        }
        EventKind::Collision { obstacle: id } => format!("collision:{}", obstacle(id)),
    }
}

impl<W: Write> Observer for TrajectoryCsv<W> {
    fn start(&mut self, scenario: &Scenario) {
        let arm = matches!(scenario.robot, Robot::RpArm(_));
        self.write(|out| {
            write!(out, "t,x,y,L,dL_dt,eps,speed,min_R")?;
            if arm {
                write!(out, ",r,theta")?;
            }
            writeln!(out, ",event")
        });
    }

    fn step(&mut self, sample: &Sample) {
        if self.steps.is_multiple_of(self.every) {
            self.write_step(sample);
            self.unwritten = None;
        } else {
            self.unwritten = Some(*sample);
        }
        self.steps += 1;
    }

    fn event(&mut self, event: &Event) {
        self.write_row(&event.sample, &event_label(&event.kind));
    }

    fn finish(&mut self, _summary: &Summary) {
        if let Some(last) = self.unwritten.take() {
            self.write_step(&last);
        }
    }
}
