//! One robot's books, kept alike by the single robot's driver and, robot by
//! robot, by the fleet's: path length, time to target, workspace exit, the
//! audit, the closest approach and the stall watch.

use super::audit::{Audit, Auditor};
use super::names::ObstacleNames;
use super::outcome::EventKind;
use super::summary::{Clearance, WorkspaceExit};
use super::Limits;
use crate::dynamics::ObstacleId;
use crate::model::Vec2;

/// The closest approach to an obstacle so far.
#[derive(Debug, Clone, Copy)]
pub(super) struct Closest {
    pub min_r: f64,
    pub obstacle: ObstacleId,
    pub t: f64,
    pub position: Vec2,
}

/// Watches for the distance to the target no longer falling meaningfully.
#[derive(Debug, Clone, Copy)]
pub(super) struct StallWatch {
    window: f64,
    keep: f64,
    floor: f64,
    /// Only a robot in a sensing zone can be held (the paper's law, which
    /// outside every zone moves straight at the target). The other laws'
    /// critical points may lie anywhere.
    in_zones_only: bool,
    since_t: f64,
    since_distance: f64,
}

impl StallWatch {
    /// The watch of a robot of gain `gain` starting `initial_distance` from
    /// its target.
    pub(super) fn new(
        limits: &Limits,
        gain: f64,
        initial_distance: f64,
        in_zones_only: bool,
    ) -> Self {
        StallWatch {
            window: limits.stall_window / gain,
            keep: 1.0 - limits.stall_progress,
            floor: 1e-12 * initial_distance,
            in_zones_only,
            since_t: 0.0,
            since_distance: initial_distance,
        }
    }

    /// Whether a full window has passed up to `t` in which the distance fell
    /// by less than the configured fraction (in a sensing zone, if
    /// `in_zones_only`); then `Some` of the obstacle holding the robot, the
    /// nearest one whose sensing zone it is in (`nearest()`), if any.
    #[inline]
    pub(super) fn stalled(
        &mut self,
        t: f64,
        distance: f64,
        nearest: impl FnOnce() -> Option<ObstacleId>,
    ) -> Option<Option<ObstacleId>> {
        if t - self.since_t < self.window {
            return None;
        }
        let crawling = distance > self.floor && distance > self.keep * self.since_distance;
        self.since_t = t;
        self.since_distance = distance;
        if !crawling {
            return None;
        }
        let nearest = nearest();
        let held = !self.in_zones_only || nearest.is_some();
        held.then_some(nearest)
    }
}

/// What a driver notes of one robot along its run.
#[derive(Debug, Clone)]
pub(super) struct Books {
    pub path_length: f64,
    pub time_to_target: Option<f64>,
    pub left_workspace: Option<WorkspaceExit>,
    audit: Auditor,
    closest: Option<Closest>,
    pub stall: StallWatch,
}

impl Books {
    pub(super) fn new(audit: Auditor, stall: StallWatch) -> Self {
        Books {
            path_length: 0.0,
            time_to_target: None,
            left_workspace: None,
            audit,
            closest: None,
            stall,
        }
    }

    /// Audit and clearance at an accepted point: the potential (`value()`,
    /// asked only for the potentials that are not `L`), `dL/dt`, and the nearest sensing
    /// zone's obstacle and `R`.
    #[inline]
    pub(super) fn record(
        &mut self,
        (t, position, distance): (f64, Vec2, f64),
        (value, rate): (impl FnOnce() -> f64, f64),
        nearest: Option<ObstacleId>,
        min_r: f64,
    ) {
        self.audit.record(t, position, distance, value);
        self.audit.record_rate(rate);
        if let Some(obstacle) = nearest {
            if self.closest.is_none_or(|c| min_r < c.min_r) {
                self.closest = Some(Closest {
                    min_r,
                    obstacle,
                    t,
                    position,
                });
            }
        }
    }

    /// A part other than the robot's position touched `obstacle` at
    /// `(t, position)` (an arm's body): that is the closest approach,
    /// `R = 0` there, whatever the position's own approach was.
    pub(super) fn note_contact(&mut self, obstacle: ObstacleId, t: f64, position: Vec2) {
        self.closest = Some(Closest {
            min_r: 0.0,
            obstacle,
            t,
            position,
        });
    }

    /// Notes what an event at `(t, position)` changes in the books: the first
    /// entry into the target, the first exit from a written workspace.
    pub(super) fn note_event(
        &mut self,
        kind: EventKind,
        (t, position): (f64, Vec2),
        explicit_workspace: bool,
    ) {
        match kind {
            EventKind::EnteredTarget if self.time_to_target.is_none() => {
                self.time_to_target = Some(t);
            }
            EventKind::LeftWorkspace if explicit_workspace && self.left_workspace.is_none() => {
                self.left_workspace = Some(WorkspaceExit { t, position });
            }
            _ => {}
        }
    }

    /// The closest approach, named, with the gap `gap(closest)` to it.
    pub(super) fn clearance(
        &self,
        names: &ObstacleNames<'_>,
        gap: impl FnOnce(&Closest) -> Option<f64>,
    ) -> Option<Clearance> {
        self.closest.map(|c| Clearance {
            min_r: c.min_r,
            obstacle: names.get(c.obstacle),
            t: c.t,
            position: c.position,
            gap: gap(&c),
        })
    }

    pub(super) fn audit(&self) -> Audit {
        self.audit.clone().finish()
    }
}
