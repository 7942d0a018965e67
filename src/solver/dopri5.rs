//! Dormand–Prince 5(4) with error control, a PI step-size controller and
//! dense output (Hairer, Nørsett & Wanner, *Solving ODEs I*, II.4–II.6, and
//! their DOPRI5 code).
//!
//! A stage inside an obstacle (where the field is undefined) rejects the step
//! and halves it; when the step falls below the floor that way, the robot is
//! at the obstacle and the run ends as a collision. When it falls below the
//! floor for the error test, the run ends as a numerical error.
//!
//! A step that passes the error test but breaks what the law promises in
//! continuous time ([`System::keeps_promise`]: the CBF filter's barriers) is
//! rejected and halved too, at most [`MAX_PROMISE_HALVINGS`] times in a row,
//! as rk4 re-does such a step in halves: the error test bounds the local
//! error to the tolerances, not to the barrier's margin.

use super::integrator::{Advance, Integrator};
use super::outcome::NumericalIssue;
use super::summary::Stats;
use crate::dynamics::{Evaluation, ObstacleId, State, System};

// Butcher tableau.
/// How often in a row a step that keeps to the tolerances but breaks the
/// law's promise may be halved, rk4's cap (`MAX_HALVINGS`): what still
/// breaks it then is not truncation error, and the step is kept.
const MAX_PROMISE_HALVINGS: u32 = 8;

/// The stages' times as fractions of the step (`c_i` of the tableau).
const C2: f64 = 1.0 / 5.0;
const C3: f64 = 3.0 / 10.0;
const C4: f64 = 4.0 / 5.0;
const C5: f64 = 8.0 / 9.0;
const A21: f64 = 1.0 / 5.0;
const A31: f64 = 3.0 / 40.0;
const A32: f64 = 9.0 / 40.0;
const A41: f64 = 44.0 / 45.0;
const A42: f64 = -56.0 / 15.0;
const A43: f64 = 32.0 / 9.0;
const A51: f64 = 19372.0 / 6561.0;
const A52: f64 = -25360.0 / 2187.0;
const A53: f64 = 64448.0 / 6561.0;
const A54: f64 = -212.0 / 729.0;
const A61: f64 = 9017.0 / 3168.0;
const A62: f64 = -355.0 / 33.0;
const A63: f64 = 46732.0 / 5247.0;
const A64: f64 = 49.0 / 176.0;
const A65: f64 = -5103.0 / 18656.0;
const A71: f64 = 35.0 / 384.0;
const A73: f64 = 500.0 / 1113.0;
const A74: f64 = 125.0 / 192.0;
const A75: f64 = -2187.0 / 6784.0;
const A76: f64 = 11.0 / 84.0;
// Error estimate: fifth-order minus embedded fourth-order weights.
const E1: f64 = 71.0 / 57600.0;
const E3: f64 = -71.0 / 16695.0;
const E4: f64 = 71.0 / 1920.0;
const E5: f64 = -17253.0 / 339200.0;
const E6: f64 = 22.0 / 525.0;
const E7: f64 = -1.0 / 40.0;
// Dense output of order 4 (Shampine's), as in DOPRI5's CONTD5.
const D1: f64 = -12715105075.0 / 11282082432.0;
const D3: f64 = 87487479700.0 / 32700410799.0;
const D4: f64 = -10690763975.0 / 1880347072.0;
const D5: f64 = 701980252875.0 / 199316789632.0;
const D6: f64 = -1453857185.0 / 822651844.0;
const D7: f64 = 69997945.0 / 29380423.0;

/// Step-size control constants of DOPRI5: safety factor, bounds on the
/// change per step, and the PI controller's β (Gustafsson's stabilisation).
const SAFETY: f64 = 0.9;
const MIN_FACTOR: f64 = 0.2;
const MAX_FACTOR: f64 = 10.0;
const PI_BETA: f64 = 0.04;

#[derive(Debug, Clone)]
pub(crate) struct Dopri5<St> {
    rtol: f64,
    atol: f64,
    min_step: f64,
    /// The next step size to try; `None` before the first step.
    h: Option<f64>,
    /// The previous accepted error, for the PI controller.
    previous_error: f64,
    /// The last accepted step: its size and the dense-output coefficients.
    dense: Option<(f64, [St; 5])>,
}

/// The stages of one attempted step.
struct Trial<St> {
    y: St,
    eval: Evaluation<St>,
    error: f64,
    dense: [St; 5],
}

impl<St: State> Dopri5<St> {
    pub(crate) fn new(rtol: f64, atol: f64, min_step: f64) -> Self {
        Dopri5 {
            rtol,
            atol,
            min_step,
            h: None,
            previous_error: 1e-4,
            dense: None,
        }
    }

    /// Hairer's scaled RMS norm of `v` against the tolerances at `y0`, `y1`.
    fn norm(&self, v: &St, y0: &St, y1: &St) -> f64 {
        let (v, y0, y1) = (v.components(), y0.components(), y1.components());
        let sum: f64 = v
            .iter()
            .zip(y0.iter().zip(y1))
            .map(|(vi, (a, b))| {
                let scale = self.atol + self.rtol * a.abs().max(b.abs());
                (vi / scale).powi(2)
            })
            .sum();
        (sum / v.len() as f64).sqrt()
    }

    /// Hairer's starting step (HINIT): an explicit Euler probe of the
    /// second derivative.
    fn initial_step<Sys: System<State = St>>(
        &self,
        sys: &Sys,
        (t, y): (f64, &St),
        k1: &St,
        span: f64,
        stats: &mut Stats,
    ) -> f64 {
        let d0 = self.norm(y, y, y);
        let d1 = self.norm(k1, y, y);
        let h0 = if d0 < 1e-10 || d1 < 1e-10 {
            1e-6
        } else {
            0.01 * d0 / d1
        };
        stats.evaluations += 1;
        let Ok(k2) = sys.rate(t + h0, &(*y + *k1 * h0)) else {
            return h0.min(span);
        };
        let d2 = self.norm(&(k2 - *k1), y, y) / h0;
        let h1 = if d1.max(d2) <= 1e-15 {
            (h0 * 1e-3).max(1e-6)
        } else {
            (0.01 / d1.max(d2)).powf(0.2)
        };
        (100.0 * h0).min(h1).min(span)
    }

    fn trial<Sys: System<State = St>>(
        &self,
        sys: &Sys,
        (t, y): (f64, &St),
        k1: &St,
        h: f64,
        stats: &mut Stats,
    ) -> Result<Trial<St>, ObstacleId> {
        stats.evaluations += 6;
        let k2 = sys.rate(t + C2 * h, &(*y + *k1 * (h * A21)))?;
        let k3 = sys.rate(t + C3 * h, &(*y + (*k1 * A31 + k2 * A32) * h))?;
        let k4 = sys.rate(t + C4 * h, &(*y + (*k1 * A41 + k2 * A42 + k3 * A43) * h))?;
        let k5 = sys.rate(
            t + C5 * h,
            &(*y + (*k1 * A51 + k2 * A52 + k3 * A53 + k4 * A54) * h),
        )?;
        let k6 = sys.rate(
            t + h,
            &(*y + (*k1 * A61 + k2 * A62 + k3 * A63 + k4 * A64 + k5 * A65) * h),
        )?;
        let y1 = *y + (*k1 * A71 + k3 * A73 + k4 * A74 + k5 * A75 + k6 * A76) * h;
        let eval = sys.evaluate(t + h, &y1);
        if let Some(obstacle) = eval.inside {
            return Err(obstacle);
        }
        let k7 = eval.rate;
        let err = (*k1 * E1 + k3 * E3 + k4 * E4 + k5 * E5 + k6 * E6 + k7 * E7) * h;
        let step = y1 - *y;
        let bend = *k1 * h - step;
        let dense = [
            *y,
            step,
            bend,
            step - k7 * h - bend,
            (*k1 * D1 + k3 * D3 + k4 * D4 + k5 * D5 + k6 * D6 + k7 * D7) * h,
        ];
        Ok(Trial {
            error: self.norm(&err, y, &y1),
            y: y1,
            eval,
            dense,
        })
    }
}

impl<Sys: System> Integrator<Sys> for Dopri5<Sys::State> {
    fn advance(
        &mut self,
        sys: &Sys,
        (t, y): (f64, &Sys::State),
        eval: &Evaluation<Sys::State>,
        t_end: f64,
        stats: &mut Stats,
        end: &mut Evaluation<Sys::State>,
    ) -> Advance<Sys::State> {
        let span = t_end - t;
        let mut h = match self.h {
            Some(h) => h,
            None => self.initial_step(sys, (t, y), &eval.rate, span, stats),
        }
        .min(sys.max_step());
        let mut rejected_before = false;
        let mut promise_halvings = 0;
        loop {
            let last = h >= span;
            if last {
                h = span;
            }
            if h < self.min_step {
                return Advance::Failed(NumericalIssue::StepUnderflow);
            }
            match self.trial(sys, (t, y), &eval.rate, h, stats) {
                Err(obstacle) => {
                    stats.rejected += 1;
                    rejected_before = true;
                    h *= 0.5;
                    if h < self.min_step {
                        return Advance::Collided { obstacle };
                    }
                }
                Ok(trial) if !trial.error.is_finite() || !trial.y.is_finite() => {
                    return Advance::Failed(NumericalIssue::NotFinite);
                }
                Ok(trial)
                    if trial.error <= 1.0
                        && promise_halvings < MAX_PROMISE_HALVINGS
                        && !sys.keeps_promise(t, y, &trial.y, h) =>
                {
                    stats.rejected += 1;
                    rejected_before = true;
                    promise_halvings += 1;
                    h *= 0.5;
                }
                Ok(trial) => {
                    let growth = trial.error.powf(0.2 - 0.75 * PI_BETA);
                    if trial.error <= 1.0 {
                        let factor = (growth / self.previous_error.powf(PI_BETA) / SAFETY)
                            .clamp(1.0 / MAX_FACTOR, 1.0 / MIN_FACTOR);
                        let mut next = h / factor;
                        if rejected_before {
                            next = next.min(h);
                        }
                        self.previous_error = trial.error.max(1e-4);
                        self.h = Some(next);
                        self.dense = Some((h, trial.dense));
                        stats.steps += 1;
                        *end = trial.eval;
                        return Advance::Accepted {
                            t: if last { t_end } else { t + h },
                            y: trial.y,
                            last,
                        };
                    }
                    stats.rejected += 1;
                    rejected_before = true;
                    h /= (growth / SAFETY).min(1.0 / MIN_FACTOR);
                }
            }
        }
    }

    fn state_within(
        &self,
        _sys: &Sys,
        tau: f64,
        _stats: &mut Stats,
    ) -> Result<Sys::State, ObstacleId> {
        let Some((h, [r1, r2, r3, r4, r5])) = &self.dense else {
            unreachable!("state_within is only called after an accepted step");
        };
        let s = tau / h;
        let s1 = 1.0 - s;
        Ok(*r1 + (*r2 + (*r3 + (*r4 + *r5 * s1) * s) * s1) * s)
    }
}
