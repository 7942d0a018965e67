//! The audit: does the law's potential fall monotonically? For the paper's
//! law that is `L = ½‖x − e‖²`, as Theorem 2 claims; for the others it is
//! their own potential (APF's `U`, the navigation function `φ`), and for the
//! CBF filter, which has none, `L` again, with no promise made.

use serde::Serialize;

use crate::dynamics::Potential;
use crate::model::Vec2;

/// The audit's verdict for one run.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Audit {
    /// Which function was watched.
    pub potential: Potential,
    /// True when it never rose between accepted steps by more than the
    /// rounding error of computing it.
    pub monotonic: bool,
    /// How many steps saw it rise.
    pub rises: u64,
    pub largest_rise: Option<Rise>,
    /// The largest analytic `dL/dt` seen (of `L`, whatever the potential):
    /// Theorem 2 says it is ≤ 0 under the paper's law.
    pub max_rate: f64,
}

#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Rise {
    /// The potential after the step minus before.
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
    pub(crate) fn new(
        potential: Potential,
        initial_value: f64,
        target: Vec2,
        initial_rate: f64,
    ) -> Self {
        Auditor {
            previous: initial_value,
            target_norm: target.lp_norm(1),
            audit: Audit {
                potential,
                monotonic: true,
                rises: 0,
                largest_rise: None,
                max_rate: initial_rate,
            },
        }
    }

    /// Records the potential at the end of a step, given as `L = ½ distance²`
    /// for `L` and as `value()` for the others (computed only for them: the
    /// paper's law pays nothing for a value it would not read). A rise counts when it exceeds
    /// the rounding error of computing the function: for `L`, what rounding
    /// the position to the nearest double can do, bounded by
    /// `4 ε ‖x − e‖ (‖x‖₁ + ‖e‖₁)`; for `U` and `φ`, which sum or exponentiate
    /// many rounded terms, `64 ε |V|`. Below that the sign of a difference of
    /// two computed values means nothing.
    #[inline]
    pub(crate) fn record(
        &mut self,
        t: f64,
        position: Vec2,
        distance: f64,
        value: impl FnOnce() -> f64,
    ) {
        let lyapunov = self.audit.potential.is_lyapunov();
        let current = match lyapunov {
            true => 0.5 * distance * distance,
            false => value(),
        };
        let rise = current - self.previous;
        self.previous = current;
        if rise <= 0.0 {
            return;
        }
        // The floor only matters for a rise, rare enough to pay for it then.
        let floor = match lyapunov {
            true => 4.0 * f64::EPSILON * distance * (position.lp_norm(1) + self.target_norm),
            false => 64.0 * f64::EPSILON * current.abs(),
        };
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
