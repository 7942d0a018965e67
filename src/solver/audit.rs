//! The Lyapunov audit: does `L = ½‖x − e‖²` fall monotonically, as Theorem 2
//! claims?

use serde::Serialize;

use crate::model::Vec2;

/// The audit's verdict for one run.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Audit {
    /// True when `L` never rose between accepted steps by more than the
    /// rounding error of computing it.
    pub monotonic: bool,
    /// How many steps saw `L` rise.
    pub rises: u64,
    pub largest_rise: Option<Rise>,
    /// The largest analytic `dL/dt` seen: Theorem 2 says it is ≤ 0.
    pub max_rate: f64,
}

#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Rise {
    /// `L` after the step minus `L` before.
    pub amount: f64,
    /// The time at the end of the step and where the robot was.
    pub t: f64,
    pub position: Vec2,
}

/// Accumulates the audit one step at a time.
#[derive(Debug, Clone)]
pub(crate) struct Auditor {
    previous: f64,
    /// `‖e‖₁`, for the rounding floor.
    target_norm: f64,
    audit: Audit,
}

impl Auditor {
    pub(crate) fn new(initial_lyapunov: f64, target: Vec2, initial_rate: f64) -> Self {
        Auditor {
            previous: initial_lyapunov,
            target_norm: target.lp_norm(1),
            audit: Audit {
                monotonic: true,
                rises: 0,
                largest_rise: None,
                max_rate: initial_rate,
            },
        }
    }

    /// Records `L = ½ distance²` at the end of a step. A rise counts when it
    /// exceeds what rounding the position to the nearest double can do to
    /// `L`, bounded by `4 ε ‖x − e‖ (‖x‖₁ + ‖e‖₁)`: below that the sign of a
    /// difference of two computed `L` means nothing.
    pub(crate) fn record(&mut self, t: f64, position: Vec2, distance: f64) {
        let lyapunov = 0.5 * distance * distance;
        let rise = lyapunov - self.previous;
        self.previous = lyapunov;
        if rise <= 0.0 {
            return;
        }
        let floor = 4.0 * f64::EPSILON * distance * (position.lp_norm(1) + self.target_norm);
        if rise > floor {
            self.audit.monotonic = false;
            self.audit.rises += 1;
            if self
                .audit
                .largest_rise
                .as_ref()
                .is_none_or(|r| rise > r.amount)
            {
                self.audit.largest_rise = Some(Rise {
                    amount: rise,
                    t,
                    position,
                });
            }
        }
    }

    pub(crate) fn record_rate(&mut self, rate: f64) {
        self.audit.max_rate = self.audit.max_rate.max(rate);
    }

    pub(crate) fn finish(self) -> Audit {
        self.audit
    }
}
