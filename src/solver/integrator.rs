//! The interface between the run driver and an integration scheme.

use super::outcome::NumericalIssue;
use super::summary::Stats;
use crate::dynamics::{Evaluation, ObstacleId, System};

/// The result of asking an integrator to move on from `(t, y)`.
#[derive(Debug)]
pub(crate) enum Advance<St> {
    /// A step to time `t` was accepted; `eval` is the field at its end, and
    /// `last` says that `t` is the end of the time span.
    Accepted {
        t: f64,
        y: St,
        eval: Evaluation<St>,
        last: bool,
    },
    /// The step of size `h` left the free space (a stage or its end point is
    /// inside an obstacle): the driver locates the collision within it with
    /// [`Integrator::state_within`].
    Blocked {
        h: f64,
        obstacle: ObstacleId,
    },
    /// The robot is closer to `obstacle` than the step-size floor resolves
    /// and still heading into it: a collision at the current point.
    Collided {
        obstacle: ObstacleId,
    },
    Failed(NumericalIssue),
}

pub(crate) trait Integrator<Sys: System> {
    /// One step from `(t, y)` where the field is `eval`, never past `t_end`
    /// (rk4 ends on the first grid time at or after it).
    fn advance(
        &mut self,
        sys: &Sys,
        t: f64,
        y: &Sys::State,
        eval: &Evaluation<Sys::State>,
        t_end: f64,
        stats: &mut Stats,
    ) -> Advance<Sys::State>;

    /// The state `tau` after the start of the step last returned by
    /// [`advance`](Self::advance) (`0 ≤ tau ≤ h`), or the obstacle in the way:
    /// the rk4 step of size `tau`, or dopri5's dense output.
    fn state_within(
        &self,
        sys: &Sys,
        tau: f64,
        stats: &mut Stats,
    ) -> Result<Sys::State, ObstacleId>;
}
