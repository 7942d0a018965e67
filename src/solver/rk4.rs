//! The classical fixed-step fourth-order Runge–Kutta scheme, as the paper
//! integrates system (1).
//!
//! Times are `t_n = n · dt` (not accumulated sums), and the run ends at the
//! first `n` with `n · dt ≥ t_max`.
//!
//! A step whose end breaks what the law promises in continuous time
//! ([`System::keeps_promise`]: the CBF filter's barriers) is re-done as two
//! half steps, each halved again while it still breaks it, at most
//! [`MAX_HALVINGS`] times; the output grid stays `n · dt`. Under the other
//! laws every step is kept as it is.

use super::integrator::{Advance, Integrator};
use super::summary::Stats;
use crate::dynamics::{Evaluation, ObstacleId, System};

/// How often a step that breaks the law's promise may be halved: sub-steps
/// of `dt / 256` cut rk4's `O(h⁵)` truncation error per unit of time by
/// `256⁴ ≈ 4·10⁹`. A step still breaking it then is kept: what is left is
/// not truncation error (a filter breaking its own constraints, or rounding
/// when `γ·h` is tiny), and the run reports what it does.
const MAX_HALVINGS: u32 = 8;

#[derive(Debug, Clone)]
pub(crate) struct Rk4<St> {
    dt: f64,
    /// Index of the last accepted step, and of the step that reaches `t_end`.
    n: u64,
    n_last: u64,
    /// The start `t_n`, `y_n` and slope `k1 = f(t_n, y_n)` of the current step.
    start: Option<(f64, St, St)>,
    /// When the current step was re-done in sub-steps: each one's offset
    /// into the step, start and slope, in time order; empty otherwise.
    pieces: Vec<(f64, St, St)>,
}

/// The number of steps to reach `t_end`: the first `n` with `n · dt ≥ t_end`,
/// forgiving the rounding of `t_end / dt` (so `dt = 0.01, t_max = 1` is 100).
fn last_step(dt: f64, t_end: f64) -> u64 {
    (t_end / dt - 1e-9).ceil().max(1.0) as u64
}

/// `t_n = n · dt`. A step count fits an `i64`, which converts to `f64` in
/// one instruction on x86-64 (a `u64` takes a branchy sequence), with the
/// same result.
#[inline(always)]
fn grid_time(n: u64, dt: f64) -> f64 {
    n as i64 as f64 * dt
}

impl<St> Rk4<St> {
    pub(crate) fn new(dt: f64, t_end: f64) -> Self {
        Rk4 {
            dt,
            n: 0,
            n_last: last_step(dt, t_end),
            start: None,
            pieces: Vec::new(),
        }
    }
}

impl<St: crate::dynamics::State> Rk4<St> {
    /// One rk4 step of size `h` from `y` at time `t` with slope `k1`; fails
    /// when a stage lands inside an obstacle, where the field is undefined.
    #[inline(always)]
    fn step<Sys: System<State = St>>(
        sys: &Sys,
        t: f64,
        y: &St,
        k1: &St,
        h: f64,
    ) -> Result<St, ObstacleId> {
        let half = 0.5 * h;
        let k2 = sys.rate(t + half, &(*y + *k1 * half))?;
        let k3 = sys.rate(t + half, &(*y + k2 * half))?;
        let k4 = sys.rate(t + h, &(*y + k3 * h))?;
        Ok(*y + (*k1 + k2 * 2.0 + k3 * 2.0 + k4) * (h / 6.0))
    }

    /// The step of size `h` from `y` at time `t`, re-done in halves when its
    /// end breaks the law's promise (see the module's doc).
    fn kept_step<Sys: System<State = St>>(
        &mut self,
        sys: &Sys,
        (t, y): (f64, &St),
        k1: &St,
        h: f64,
        stats: &mut Stats,
    ) -> Result<St, ObstacleId> {
        self.pieces.clear();
        stats.evaluations += 3;
        let next = Self::step(sys, t, y, k1, h)?;
        if sys.keeps_promise(t, y, &next, h) {
            return Ok(next);
        }
        self.halves(sys, t, (*y, *k1), 0.0, h, 1, stats)
    }

    /// The sub-step of size `h` at `offset` into the step from `start` (at
    /// time `t`), as two halves, each halved again (to `depth`
    /// [`MAX_HALVINGS`]) while it breaks the law's promise; the sub-steps
    /// kept go to `pieces`.
    #[allow(clippy::too_many_arguments)]
    fn halves<Sys: System<State = St>>(
        &mut self,
        sys: &Sys,
        t: f64,
        start: (St, St),
        offset: f64,
        h: f64,
        depth: u32,
        stats: &mut Stats,
    ) -> Result<St, ObstacleId> {
        let half = 0.5 * h;
        let middle = self.sub_step(sys, t, start, offset, half, depth, stats)?;
        stats.evaluations += 1;
        let slope = sys.rate(t + offset + half, &middle)?;
        self.sub_step(sys, t, (middle, slope), offset + half, half, depth, stats)
    }

    /// One sub-step, kept when it keeps the promise or is as short as
    /// halving goes, else split again.
    #[allow(clippy::too_many_arguments)]
    fn sub_step<Sys: System<State = St>>(
        &mut self,
        sys: &Sys,
        t: f64,
        (y, k1): (St, St),
        offset: f64,
        h: f64,
        depth: u32,
        stats: &mut Stats,
    ) -> Result<St, ObstacleId> {
        stats.evaluations += 3;
        let end = Self::step(sys, t + offset, &y, &k1, h)?;
        if depth >= MAX_HALVINGS || sys.keeps_promise(t + offset, &y, &end, h) {
            self.pieces.push((offset, y, k1));
            return Ok(end);
        }
        self.halves(sys, t, (y, k1), offset, h, depth + 1, stats)
    }
}

impl<Sys: System> Integrator<Sys> for Rk4<Sys::State> {
    #[inline(always)]
    fn advance(
        &mut self,
        sys: &Sys,
        (t, y): (f64, &Sys::State),
        eval: &Evaluation<Sys::State>,
        _t_end: f64,
        stats: &mut Stats,
        end: &mut Evaluation<Sys::State>,
    ) -> Advance<Sys::State> {
        let h = self.dt;
        self.start = Some((t, *y, eval.rate));
        let next = match self.kept_step(sys, (t, y), &eval.rate, h, stats) {
            Ok(next) => next,
            Err(obstacle) => return Advance::Blocked { h, obstacle },
        };
        // The grid time `n · dt`, not `t + h`, so no rounding accumulates.
        let t_next = grid_time(self.n + 1, self.dt);
        *end = sys.evaluate(t_next, &next);
        stats.evaluations += 1;
        if let Some(obstacle) = end.inside {
            return Advance::Blocked { h, obstacle };
        }
        self.n += 1;
        stats.steps += 1;
        Advance::Accepted {
            t: t_next,
            y: next,
            last: self.n >= self.n_last,
        }
    }

    fn state_within(
        &self,
        sys: &Sys,
        tau: f64,
        stats: &mut Stats,
    ) -> Result<Sys::State, ObstacleId> {
        let Some((t, y, k1)) = &self.start else {
            unreachable!("state_within is only called after advance");
        };
        stats.evaluations += 3;
        // Within a step re-done in sub-steps, from the start of the one
        // holding `tau`, so the dense output follows the kept trajectory.
        match self.pieces.iter().rev().find(|(offset, ..)| *offset <= tau) {
            Some((offset, y, k1)) => Self::step(sys, t + offset, y, k1, tau - offset),
            None => Self::step(sys, *t, y, k1, tau),
        }
    }
}
