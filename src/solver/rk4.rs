//! The classical fixed-step fourth-order Runge–Kutta scheme, as the paper
//! integrates system (1).
//!
//! Times are `t_n = n · dt` (not accumulated sums), and the run ends at the
//! first `n` with `n · dt ≥ t_max`.

use super::integrator::{Advance, Integrator};
use super::summary::Stats;
use crate::dynamics::{ObstacleId, System};

#[derive(Debug, Clone)]
pub(crate) struct Rk4<St> {
    dt: f64,
    /// Index of the last accepted step, and of the step that reaches `t_end`.
    n: u64,
    n_last: u64,
    /// The start `y_n` and slope `k1 = f(y_n)` of the current step.
    start: Option<(St, St)>,
}

/// The number of steps to reach `t_end`: the first `n` with `n · dt ≥ t_end`,
/// forgiving the rounding of `t_end / dt` (so `dt = 0.01, t_max = 1` is 100).
fn last_step(dt: f64, t_end: f64) -> u64 {
    (t_end / dt - 1e-9).ceil().max(1.0) as u64
}

impl<St> Rk4<St> {
    pub(crate) fn new(dt: f64, t_end: f64) -> Self {
        Rk4 {
            dt,
            n: 0,
            n_last: last_step(dt, t_end),
            start: None,
        }
    }
}

impl<St: crate::dynamics::State> Rk4<St> {
    /// One rk4 step of size `h` from `y` with slope `k1`; fails when a stage
    /// lands inside an obstacle, where the field is undefined.
    #[inline(always)]
    fn step<Sys: System<State = St>>(sys: &Sys, y: &St, k1: &St, h: f64) -> Result<St, ObstacleId> {
        let half = 0.5 * h;
        let k2 = sys.rate(&(*y + *k1 * half))?;
        let k3 = sys.rate(&(*y + k2 * half))?;
        let k4 = sys.rate(&(*y + k3 * h))?;
        Ok(*y + (*k1 + k2 * 2.0 + k3 * 2.0 + k4) * (h / 6.0))
    }
}

impl<Sys: System> Integrator<Sys> for Rk4<Sys::State> {
    #[inline]
    fn advance(
        &mut self,
        sys: &Sys,
        _t: f64,
        y: &Sys::State,
        eval: &crate::dynamics::Evaluation<Sys::State>,
        _t_end: f64,
        stats: &mut Stats,
    ) -> Advance<Sys::State> {
        let h = self.dt;
        self.start = Some((*y, eval.rate));
        stats.evaluations += 3;
        let next = match Self::step(sys, y, &eval.rate, h) {
            Ok(next) => next,
            Err(obstacle) => return Advance::Blocked { h, obstacle },
        };
        let end = sys.evaluate(&next);
        stats.evaluations += 1;
        if let Some(obstacle) = end.inside {
            return Advance::Blocked { h, obstacle };
        }
        self.n += 1;
        stats.steps += 1;
        Advance::Accepted {
            t: self.n as f64 * self.dt,
            y: next,
            eval: end,
            last: self.n >= self.n_last,
        }
    }

    fn state_within(
        &self,
        sys: &Sys,
        tau: f64,
        stats: &mut Stats,
    ) -> Result<Sys::State, ObstacleId> {
        let Some((y, k1)) = &self.start else {
            unreachable!("state_within is only called after advance");
        };
        stats.evaluations += 3;
        Self::step(sys, y, k1, tau)
    }
}
