//! The text form of a [`Summary`], as `navsim run` prints it: one row per
//! fact, numbers as [`Sig`], the outcome in its one wording
//! ([`Outcome`]'s `Display`) and a note on what it means or what to change.

use std::fmt::{self, Display, Formatter};

use super::audit::Audit;
use super::outcome::{NumericalIssue, Outcome};
use super::summary::Summary;
use crate::dynamics::Potential;
use crate::model::{Law, SolverSettings};
use crate::number::{Sig, SigPoint};

impl Summary {
    /// What the outcome means for the paper's claims, or what to change to
    /// get further; `None` for a convergence.
    pub fn note(&self) -> Option<String> {
        let note = match &self.result.outcome {
            Outcome::Converged { .. } => return None,
            Outcome::Collision { .. } => match self.law {
                Law::Paper { .. } if self.result.audit.potential == Potential::LyapunovMovingObstacles => "obstacles move here, which the paper's promise of collision-free convergence does not cover: the law reacts to the geometry of each instant only".to_owned(),
                Law::Paper { .. } => "the paper's promise of collision-free convergence fails here".to_owned(),
                Law::Cbf { .. } => "the CBF filter is safe in continuous time: a collision means the step is too coarse for it, or a bug".to_owned(),
                Law::Apf { .. } | Law::Navigation { .. } => format!("the {} law does not keep the robot clear here", self.law.name()),
            },
            Outcome::Stalled { .. } => match self.law {
                Law::Paper { .. } => "the distance to the target stopped falling, a trap the paper's stability claim does not foresee".to_owned(),
                Law::Apf { .. } => "the distance to the target stopped falling: a local minimum of the potential".to_owned(),
                Law::Cbf { .. } => "the distance to the target stopped falling: an equilibrium of the filter on an obstacle's boundary".to_owned(),
                Law::Navigation { .. } => "the distance to the target stopped falling: a critical point of the navigation function (a larger `kappa` may remove it)".to_owned(),
            },
            Outcome::Timeout { .. } => format!(
                "raise `t_max` (now {}) to let the run go on",
                Sig(self.solver.t_max())
            ),
            Outcome::NumericalError { reason, .. } => numerical_advice(*reason, &self.solver),
        };
        Some(note)
    }

    /// The warning about leaving a written workspace, if the robot did.
    pub fn workspace_warning(&self) -> Option<String> {
        self.result.left_workspace.map(|exit| {
            format!(
                "left the workspace at t = {}, {}",
                Sig(exit.t),
                SigPoint(exit.position)
            )
        })
    }
}

/// What to change after a numerical error, in the solver's own terms.
fn numerical_advice(reason: NumericalIssue, solver: &SolverSettings) -> String {
    match (reason, solver) {
        (NumericalIssue::StepLimit, SolverSettings::Rk4 { dt, t_max, .. }) => format!(
            "rk4 needs t_max / dt = {} steps: raise `dt` or lower `t_max`",
            Sig(t_max / dt)
        ),
        (NumericalIssue::StepLimit, SolverSettings::Dopri5 { .. }) => {
            "loosen `rtol` / `atol` or lower `t_max`".to_owned()
        }
        (NumericalIssue::StepUnderflow, _) => {
            "loosen `rtol` / `atol`, or use `solver rk4`".to_owned()
        }
        (NumericalIssue::NotFinite, SolverSettings::Rk4 { .. }) => "lower `dt`".to_owned(),
        (NumericalIssue::NotFinite, SolverSettings::Dopri5 { .. }) => {
            "tighten `rtol` / `atol`".to_owned()
        }
    }
}

/// `rk4, dt = 0.01, t_max = 100, tolerance = 0.001`.
struct Settings<'a>(&'a SolverSettings);

impl Display for Settings<'_> {
    fn fmt(&self, f: &mut Formatter<'_>) -> fmt::Result {
        match self.0 {
            SolverSettings::Rk4 { dt, .. } => write!(f, "rk4, dt = {}", Sig(*dt))?,
            SolverSettings::Dopri5 { rtol, atol, .. } => {
                write!(f, "dopri5, rtol = {}, atol = {}", Sig(*rtol), Sig(*atol))?
            }
        }
        write!(
            f,
            ", t_max = {}, tolerance = {}",
            Sig(self.0.t_max()),
            Sig(self.0.tolerance())
        )
    }
}

impl Display for Summary {
    fn fmt(&self, f: &mut Formatter<'_>) -> fmt::Result {
        let row =
            |f: &mut Formatter<'_>, key: &str, value: &dyn Display| writeln!(f, "{key:<16}{value}");
        let result = &self.result;
        row(f, "scenario", &self.scenario)?;
        row(f, "robot", &self.robot)?;
        row(f, "law", &self.law)?;
        row(f, "solver", &Settings(&self.solver))?;
        row(f, "outcome", &result.outcome)?;
        if let Some(note) = self.note() {
            row(f, "note", &note)?;
        }
        if let Some(warning) = self.workspace_warning() {
            row(f, "warning", &warning)?;
        }
        let target = match result.time_to_target {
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
                SigPoint(result.final_position),
                Sig(result.final_distance)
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
        let shortest = match (result.shortest_path, result.path_ratio) {
            (Some(shortest), Some(ratio)) => {
                format!(" (shortest path {}, ratio {})", Sig(shortest), Sig(ratio))
            }
            (Some(shortest), None) => format!(" (shortest path {})", Sig(shortest)),
            (None, _) => match &result.shortest_path_missing {
                Some(why) => format!(" (shortest path: {why})"),
                None => String::new(),
            },
        };
        row(
            f,
            "path length",
            &format!("{}{shortest}", Sig(result.path_length)),
        )?;
        let clearance_text = match &result.clearance {
            Some(clearance) => {
                let gap = clearance
                    .gap
                    .map(|g| format!(", Euclidean gap {}", Sig(g)))
                    .unwrap_or_default();
                format!(
                    "min R = {} to {} at t = {}, {}{gap}",
                    Sig(clearance.min_r),
                    clearance.obstacle,
                    Sig(clearance.t),
                    SigPoint(clearance.position)
                )
            }
            None => "never entered a sensing zone".to_owned(),
        };
        row(f, "clearance", &clearance_text)?;
        let audit_text = audit_text(&result.audit);
        let audit_row = match result.audit.potential.is_lyapunov() {
            true => "lyapunov",
            false => "potential",
        };
        row(f, audit_row, &audit_text)?;
        let arrived = self
            .robots
            .iter()
            .filter(|r| r.result.outcome.is_converged());
        if !self.robots.is_empty() {
            let count = format!("{} of {} converged", arrived.count(), self.robots.len());
            row(f, "robots", &count)?;
        }
        for robot in &self.robots {
            let result = &robot.result;
            let arrival = match result.time_to_target {
                Some(t) => format!("target disk at t = {}", Sig(t)),
                None => "never in its target disk".to_owned(),
            };
            let ratio = result
                .path_ratio
                .map(|r| format!(" (ratio {})", Sig(r)))
                .unwrap_or_default();
            let line = format!(
                "{}; path {}{ratio}, {arrival}",
                result.outcome,
                Sig(result.path_length)
            );
            row(f, &format!("  \"{}\"", robot.label), &line)?;
        }
        row(f, "wall time", &format!("{} ms", Sig(self.wall_time * 1e3)))
    }
}

/// The audit's verdict in one line: which function was watched, whether it
/// fell, and whether the law promised it would.
fn audit_text(audit: &Audit) -> String {
    let symbol = audit.potential.symbol();
    let promise = match audit.potential {
        Potential::Lyapunov => " (Theorem 2 holds on this run)",
        Potential::ApfPotential => " (the APF law is its gradient flow)",
        Potential::NavigationFunction => " (the law descends it)",
        Potential::ApfPotentialMovingObstacles | Potential::NavigationFunctionMovingObstacles => {
            " (the law descends the potential of each instant: it rises when an obstacle closes in)"
        }
        Potential::LyapunovUnpromised => "",
        Potential::LyapunovMovingObstacles => {
            " (as (4) makes it among moving obstacles too; Theorem 2's collision-free promise covers fixed ones only)"
        }
    };
    match &audit.largest_rise {
        None => format!(
            "{symbol} fell monotonically{promise}; max dL/dt = {}",
            Sig(audit.max_rate)
        ),
        Some(rise) => format!(
            "{symbol} rose on {} steps, by up to {} at t = {}, {}: {}",
            audit.rises,
            Sig(rise.amount),
            Sig(rise.t),
            SigPoint(rise.position),
            match audit.potential {
                Potential::LyapunovMovingObstacles => {
                    "obstacles move, which Theorem 2 does not cover: information, most likely the integrator's error on a field that changes fast in time"
                }
                potential if potential.promised() => "not monotone",
                _ => "allowed, the law does not promise it falls",
            }
        ),
    }
}
