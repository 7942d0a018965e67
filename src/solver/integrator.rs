//! The interface between the run driver and an integration scheme.

use super::outcome::NumericalIssue;
use super::summary::Stats;
use crate::dynamics::{Evaluation, ObstacleId, System};

/// The result of asking an integrator to move on from `(t, y)`.
#[derive(Debug)]
pub(crate) enum Advance<St> {
    /// A step to time `t` was accepted, ending at `y` (the field there was
    /// written to the caller's `end`), and `last` says that `t` is the end
    /// of the time span.
    Accepted {
        t: f64,
        y: St,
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
    /// One step from `from = (t, y)` where the field is `eval`, never past `t_end`
    /// (rk4 ends on the first grid time at or after it). The field at the
    /// end of an accepted step is written to `end` (which any other answer
    /// may leave overwritten): in place, so the driver's next point is not
    /// assembled on the stack and copied on at every step (store-forwarding
    /// stalls, see docs/performance.md).
    fn advance(
        &mut self,
        sys: &Sys,
        from: (f64, &Sys::State),
        eval: &Evaluation<Sys::State>,
        t_end: f64,
        stats: &mut Stats,
        end: &mut Evaluation<Sys::State>,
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

/// The first offset into `integrator`'s current step (from time `t`, of
/// size `h`) at which `reached(sys, time, state)` holds, by bisection to
/// [`super::EVENT_TIME_TOLERANCE`], given that it does not hold at the
/// start and holds at the end; a state the dense output can't give counts
/// as reached. Both drivers locate their events with it.
pub(crate) fn locate<Sys: System, I: Integrator<Sys>>(
    integrator: &I,
    sys: &Sys,
    stats: &mut Stats,
    (t, h): (f64, f64),
    reached: impl Fn(&Sys, f64, &Sys::State) -> bool,
) -> f64 {
    let (mut lo, mut hi) = (0.0, h);
    while hi - lo > super::EVENT_TIME_TOLERANCE {
        let mid = 0.5 * (lo + hi);
        match integrator.state_within(sys, mid, stats) {
            Ok(y) if reached(sys, t + mid, &y) => hi = mid,
            Ok(_) => lo = mid,
            Err(_) => hi = mid,
        }
    }
    hi
}
