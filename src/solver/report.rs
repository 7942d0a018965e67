//! The text form of a [`Summary`], as `navsim run` prints it.

use std::fmt::{self, Display, Formatter};

use super::outcome::{NumericalIssue, Outcome};
use super::summary::Summary;
use crate::model::Vec2;

/// A number to 6 significant digits, without trailing zeros.
pub struct Sig(pub f64);

impl Display for Sig {
    fn fmt(&self, f: &mut Formatter<'_>) -> fmt::Result {
        let x = self.0;
        if x == 0.0 || !x.is_finite() {
            return write!(f, "{x}");
        }
        let magnitude = x.abs().log10().floor();
        if !(-4.0..6.0).contains(&magnitude) {
            return write!(f, "{x:.5e}");
        }
        let decimals = (5.0 - magnitude).max(0.0) as usize;
        let text = format!("{x:.decimals$}");
        let text = if text.contains('.') {
            text.trim_end_matches('0').trim_end_matches('.')
        } else {
            &text
        };
        f.write_str(text)
    }
}

struct Point(Vec2);

impl Display for Point {
    fn fmt(&self, f: &mut Formatter<'_>) -> fmt::Result {
        write!(f, "({}, {})", Sig(self.0.x), Sig(self.0.y))
    }
}

fn describe_outcome(outcome: &Outcome) -> String {
    match outcome {
        Outcome::Converged { t } => format!("converged at t = {}", Sig(*t)),
        Outcome::Collision {
            name, t, position, ..
        } => format!(
            "collision with {name} at t = {}, {}: the paper's promise of collision-free convergence fails here",
            Sig(*t),
            Point(*position)
        ),
        Outcome::Stalled {
            name, t, position, ..
        } => format!(
            "stalled at {} by {name} (t = {}): the distance to the target stopped falling, a trap the paper's stability claim does not foresee",
            Point(*position),
            Sig(*t)
        ),
        Outcome::Timeout { t } => format!("timeout: t_max = {} reached before converging", Sig(*t)),
        Outcome::NumericalError {
            reason,
            t,
            position,
        } => {
            let why = match reason {
                NumericalIssue::NotFinite => "the state became NaN or infinite",
                NumericalIssue::StepUnderflow => "the step size fell below the floor",
                NumericalIssue::StepLimit => "the hard cap on steps was reached",
            };
            format!("numerical error at t = {}, {}: {why}", Sig(*t), Point(*position))
        }
    }
}

impl Display for Summary {
    fn fmt(&self, f: &mut Formatter<'_>) -> fmt::Result {
        let row =
            |f: &mut Formatter<'_>, key: &str, value: &dyn Display| writeln!(f, "{key:<16}{value}");
        row(f, "scenario", &self.scenario)?;
        row(f, "robot", &self.robot)?;
        row(f, "solver", &self.solver)?;
        row(f, "outcome", &describe_outcome(&self.outcome))?;
        let target = match self.time_to_target {
            Some(t) => format!("{} (entered the target disk)", Sig(t)),
            None => "never entered the target disk".to_owned(),
        };
        row(f, "time to target", &target)?;
        row(f, "final time", &Sig(self.final_time))?;
        row(
            f,
            "final position",
            &format!(
                "{}, distance {} from the target",
                Point(self.final_position),
                Sig(self.final_distance)
            ),
        )?;
        let stats = self.stats;
        row(
            f,
            "steps",
            &format!(
                "{} accepted, {} rejected, {} evaluations",
                stats.steps, stats.rejected, stats.evaluations
            ),
        )?;
        row(f, "path length", &Sig(self.path_length))?;
        let clearance = &self.clearance;
        let clearance_text = match (
            clearance.min_r,
            &clearance.name,
            clearance.t,
            clearance.position,
        ) {
            (Some(r), Some(name), Some(t), Some(p)) => {
                let gap = clearance
                    .gap
                    .map(|g| format!(", Euclidean gap {}", Sig(g)))
                    .unwrap_or_default();
                format!(
                    "min R = {} to {name} at t = {}, {}{gap}",
                    Sig(r),
                    Sig(t),
                    Point(p)
                )
            }
            _ => "never entered a sensing zone".to_owned(),
        };
        row(f, "clearance", &clearance_text)?;
        let audit = &self.audit;
        let audit_text = match &audit.largest_rise {
            None => format!(
                "L fell monotonically (Theorem 2 holds on this run); max dL/dt = {}",
                Sig(audit.max_rate)
            ),
            Some(rise) => format!(
                "L rose on {} steps, by up to {} at t = {}, {}: not monotone",
                audit.rises,
                Sig(rise.amount),
                Sig(rise.t),
                Point(rise.position)
            ),
        };
        row(f, "lyapunov", &audit_text)?;
        row(f, "wall time", &format!("{} ms", Sig(self.wall_time * 1e3)))
    }
}
