//! The events of one robot in one accepted step, found and located alike by
//! both drivers: the single robot's system is watched as [`TheRobot`], a
//! fleet's robot `i` as the fleet driver's own [`Watched`] robot.

use super::integrator::{locate, Integrator};
use super::outcome::EventKind;
use super::summary::Stats;
use crate::dynamics::laws::paper::beta;
use crate::dynamics::{ObstacleId, Probe, System};
use crate::model::{Vec2, Workspace};

/// One robot of a system: where it is in a state, and how it sees an
/// obstacle there.
pub(super) trait Watched<Sys: System>: Copy {
    fn position(self, sys: &Sys, y: &Sys::State) -> Vec2;
    fn probe(self, sys: &Sys, t: f64, y: &Sys::State, obstacle: ObstacleId) -> Probe;
}

/// A state with its time.
type Timed<'s, St> = (f64, &'s St);

/// The one robot of a single robot's system.
#[derive(Debug, Clone, Copy)]
pub(super) struct TheRobot;

impl<Sys: System> Watched<Sys> for TheRobot {
    #[inline(always)]
    fn position(self, sys: &Sys, y: &Sys::State) -> Vec2 {
        sys.position(y)
    }

    #[inline(always)]
    fn probe(self, sys: &Sys, t: f64, y: &Sys::State, obstacle: ObstacleId) -> Probe {
        sys.probe(t, y, obstacle)
    }
}

/// The current step (from `t`, of size `h`) of `integrator` over `sys`,
/// for one robot; each event found goes to `found` with its offset into
/// the step.
pub(super) struct StepScan<'a, Sys: System, I, R> {
    pub integrator: &'a I,
    pub sys: &'a Sys,
    pub stats: &'a mut Stats,
    pub robot: R,
    pub t: f64,
    pub h: f64,
}

impl<Sys: System, I: Integrator<Sys>, R: Watched<Sys>> StepScan<'_, Sys, I, R> {
    fn locate(&mut self, reached: impl Fn(&Sys, f64, &Sys::State) -> bool) -> f64 {
        let (sys, stats) = (self.sys, &mut *self.stats);
        locate(self.integrator, sys, stats, (self.t, self.h), reached)
    }

    /// Entering the target disk of radius `radius` about `target`, and
    /// converging (coming within `tolerance`), from the distances to the
    /// target at the step's two ends. Inlined into both drivers' common
    /// step (two comparisons; `locate` stays out of line).
    #[inline(always)]
    pub(super) fn target_events(
        &mut self,
        (target, radius, tolerance): (Vec2, f64, f64),
        (before, after): (f64, f64),
        found: &mut impl FnMut(f64, EventKind),
    ) {
        let robot = self.robot;
        let within = |r: f64| {
            move |sys: &Sys, _: f64, y: &Sys::State| (robot.position(sys, y) - target).norm() <= r
        };
        if before > radius && after <= radius {
            found(self.locate(within(radius)), EventKind::EnteredTarget);
        }
        if after <= tolerance {
            found(self.locate(within(tolerance)), EventKind::Converged);
        }
    }

    /// Leaving `workspace`, from whether the step's ends lie in it.
    #[inline(always)]
    pub(super) fn workspace_exit(
        &mut self,
        workspace: &Workspace,
        (was_in, is_in): (bool, bool),
        found: &mut impl FnMut(f64, EventKind),
    ) {
        if was_in && !is_in {
            let robot = self.robot;
            let tau = self.locate(|sys, _, y| !workspace.contains(robot.position(sys, y)));
            found(tau, EventKind::LeftWorkspace);
        }
    }

    /// Sensing-zone entries and exits and `β` switches of each of
    /// `obstacles`, found by probing it at both ends of the step (`from`,
    /// `to`, each with its time).
    pub(super) fn zone_events(
        &mut self,
        (from, to): (Timed<'_, Sys::State>, Timed<'_, Sys::State>),
        obstacles: &[ObstacleId],
        found: &mut impl FnMut(f64, EventKind),
    ) {
        let robot = self.robot;
        for &obstacle in obstacles {
            let before = robot.probe(self.sys, from.0, from.1, obstacle);
            let after = robot.probe(self.sys, to.0, to.1, obstacle);
            let (was_in, is_in) = (before.zone < 0.0, after.zone < 0.0);
            if was_in != is_in {
                let tau =
                    self.locate(|sys, t, y| (robot.probe(sys, t, y, obstacle).zone < 0.0) == is_in);
                let kind = match is_in {
                    true => EventKind::EnteredSensingZone { obstacle },
                    false => EventKind::LeftSensingZone { obstacle },
                };
                found(tau, kind);
            }
            let new_beta = beta(after.side);
            if (was_in || is_in) && beta(before.side) != new_beta {
                let tau = self
                    .locate(|sys, t, y| beta(robot.probe(sys, t, y, obstacle).side) == new_beta);
                let beta = new_beta as i8;
                found(tau, EventKind::BetaSwitched { obstacle, beta });
            }
        }
    }
}
