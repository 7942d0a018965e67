//! The run driver of a fleet: steps the one system of all robots
//! ([`FleetSystem`]) and keeps each robot's books — its target events,
//! sensing-zone events, collisions (with an obstacle or with robot `b`,
//! located in time), clearance, stall watch, audit, path length, time to
//! target and outcome.
//!
//! A robot that has its outcome is stopped and stays an obstacle for the
//! others: converged, it is parked at its located convergence point
//! (within the tolerance of its target), and its events later in that
//! step are dropped, as the single robot's; collided, it stays at the
//! located point of contact, its path length counting the stretch from
//! its step's start to there. A collision stops the robot at that
//! point from the start of the step it happened in, and the step is taken
//! again for the others (so rk4 keeps its grid `n · dt`): the others see the
//! stopped robot at most one step early. The run ends when every robot has
//! its outcome (at the located convergence or contact of the last one, as
//! the single robot's), or at `t_max` (`timeout` for those still moving).
//!
//! Samples come one per robot ([`Sample::robot`]) at the accepted steps
//! (and, for [`super::Sampling::StepsAndWithin`], evenly spaced inside each from
//! the integrator's dense output), or at the uniform times `k · dt` of
//! [`super::Sampling::Uniform`] from the dense output, in time order with the
//! events, a stopped robot held where it stopped, and the final state
//! last. The samples inside a step cut short by a collision are sent up to
//! the contact, and the step taken again sends only those after it. Each
//! robot's books ([`Books`]) and event scan ([`StepScan`]) are the single
//! robot's.

use std::time::Instant;

use super::audit::Auditor;
use super::books::{Books, StallWatch};
use super::clock::SampleClock;
use super::driver::path_ratio;
use super::events::{StepScan, Watched};
use super::integrator::{Advance, Integrator};
use super::names::ObstacleNames;
use super::observer::Observer;
use super::outcome::{Event, EventKind, NumericalIssue, Outcome, Part, Sample};
use super::summary::{RobotResult, RobotSummary, Stats, Summary, WorkspaceExit};
use super::{Audit, Limits, EVENT_TIME_TOLERANCE};
use crate::dynamics::laws::paper as law;
use crate::dynamics::{
    FleetState, FleetSystem, LawValue, ObstacleId, Potential, Probe, State, System,
};
use crate::model::{Scenario, Target, Vec2, MAX_ROBOTS};

/// Robot `i`'s sample at an instant, the obstacle of the nearest sensing
/// zone holding it, and its law's value there ([`FleetDriver::look`]).
type Look = (Sample, Option<ObstacleId>, LawValue);

/// One robot of the fleet and its books.
struct Member {
    label: String,
    target: Target,
    outcome: Option<Outcome>,
    /// Where it stopped, once it has its outcome.
    parked: Option<Vec2>,
    books: Books,
    /// The length of its own shortest path, or why there is none.
    shortest_path: Result<f64, String>,
}

/// Robot `i` of the fleet, for the shared event scan.
#[derive(Debug, Clone, Copy)]
struct Robot(usize);

impl Watched<FleetSystem> for Robot {
    #[inline(always)]
    fn position(self, _: &FleetSystem, y: &FleetState) -> Vec2 {
        y.position(self.0)
    }

    #[inline(always)]
    fn probe(self, sys: &FleetSystem, t: f64, y: &FleetState, obstacle: ObstacleId) -> Probe {
        sys.probe_for(t, y, self.0, obstacle)
    }
}

pub(crate) struct FleetDriver<'a, O: Observer> {
    sys: FleetSystem,
    scenario: &'a Scenario,
    names: ObstacleNames<'a>,
    observer: &'a mut O,
    members: Vec<Member>,
    stats: Stats,
    max_steps: u64,
    pending: Vec<(f64, usize, EventKind)>,
    /// Reused buffer for the obstacles an event scan probes.
    nearby: Vec<ObstacleId>,
    wants_steps: bool,
    /// The samples between the accepted steps, and the latest instant
    /// sent: none is sent twice, and a step taken again after a collision
    /// sends none before it.
    clock: SampleClock,
}

impl<'a, O: Observer> FleetDriver<'a, O> {
    pub(crate) fn new(scenario: &'a Scenario, limits: &Limits, observer: &'a mut O) -> Self {
        let sys = FleetSystem::new(scenario);
        let initial = sys.initial_state();
        let members = scenario
            .fleet
            .iter()
            .enumerate()
            .map(|(i, robot)| {
                let start = robot.robot.start;
                let e = robot.target.center;
                let audit = Auditor::new(
                    sys.potential(),
                    initial_potential(&sys, &initial, i),
                    e,
                    f64::NEG_INFINITY,
                );
                let stall = StallWatch::new(limits, sys.gain_of(i), (start - e).norm(), true);
                Member {
                    label: robot.label.clone(),
                    target: robot.target.clone(),
                    outcome: None,
                    parked: None,
                    books: Books::new(audit, stall),
                    shortest_path: super::planned_shortest_path(limits, || {
                        super::robot_shortest_path(scenario, &robot.robot, e)
                    }),
                }
            })
            .collect();
        FleetDriver {
            sys,
            scenario,
            names: ObstacleNames::new(scenario),
            members,
            stats: Stats::default(),
            max_steps: limits.max_steps,
            pending: Vec::new(),
            nearby: Vec::new(),
            wants_steps: observer.wants_steps(),
            clock: SampleClock::new(observer.sampling(), observer.wants_steps()),
            observer,
        }
    }

    pub(crate) fn run<I: Integrator<FleetSystem>>(mut self, integrator: &mut I) -> Summary {
        let started = Instant::now();
        self.observer.start(self.scenario);
        let (mut t, mut y) = (0.0, self.sys.initial_state());
        self.record(t, &y);
        self.emit_unsent_samples(t, &y);
        for i in 0..self.members.len() {
            if self.distance(&y, i) <= self.scenario.solver.tolerance() {
                self.emit_event(i, EventKind::Converged, t, &y);
                self.finish_robot(i, Outcome::Converged { t }, y.position(i));
            }
        }
        self.integrate(integrator, &mut t, &mut y);
        // Uniform samples end on a grid time; the final state comes last.
        self.emit_unsent_samples(t, &y);
        let summary = self.summary(t, &y, started.elapsed().as_secs_f64());
        self.observer.finish(&summary);
        summary
    }

    fn integrate<I: Integrator<FleetSystem>>(
        &mut self,
        integrator: &mut I,
        t: &mut f64,
        y: &mut FleetState,
    ) {
        let t_max = self.scenario.solver.t_max();
        let mut eval = self.sys.evaluate(*t, y);
        let mut next_eval = eval;
        self.stats.evaluations += 1;
        while self.members.iter().any(|m| m.outcome.is_none()) {
            if self.stats.steps + self.stats.rejected >= self.max_steps {
                return self.end_all(*t, y, |t, position, _| Outcome::NumericalError {
                    reason: NumericalIssue::StepLimit,
                    t,
                    position,
                });
            }
            let stats = &mut self.stats;
            let advance =
                integrator.advance(&self.sys, (*t, y), &eval, t_max, stats, &mut next_eval);
            match advance {
                Advance::Accepted {
                    t: next_t,
                    y: next,
                    last,
                } => {
                    if !next.is_finite() || !next_eval.rate.is_finite() {
                        return self.not_finite(*t, y);
                    }
                    let (end, stopped) = self.finish_step(integrator, (*t, y), (next_t, &next));
                    (*t, *y) = end;
                    eval = match stopped {
                        true => self.sys.evaluate(*t, y),
                        false => next_eval,
                    };
                    self.record(*t, y);
                    if last {
                        return self
                            .end_all(*t, y, |t, _, distance| Outcome::Timeout { t, distance });
                    }
                    self.watch_stalls(*t, y);
                }
                Advance::Blocked { h, obstacle } => {
                    let (free, obstacle) = self.last_free_instant(integrator, (*t, h), obstacle);
                    let Ok(contact) = integrator.state_within(&self.sys, free, &mut self.stats)
                    else {
                        return self.not_finite(*t, y);
                    };
                    let stretch = (free, contact);
                    let Some(end) = self.stop_in_step(integrator, (*t, y), stretch, obstacle)
                    else {
                        return self.not_finite(*t, y);
                    };
                    if self.moving().next().is_none() {
                        // The last robot moving stopped: the run ends at
                        // its located contact or arrival, as the single
                        // robot's.
                        *t = end;
                        return;
                    }
                    eval = self.sys.evaluate(*t, y);
                }
                Advance::Collided { obstacle } => {
                    let stretch = (0.0, *y);
                    if self
                        .stop_in_step(integrator, (*t, y), stretch, obstacle)
                        .is_none()
                    {
                        return self.not_finite(*t, y);
                    }
                    eval = self.sys.evaluate(*t, y);
                }
                Advance::Failed(reason) => {
                    return self.end_all(*t, y, |t, position, _| Outcome::NumericalError {
                        reason,
                        t,
                        position,
                    })
                }
            }
        }
    }

    fn distance(&self, y: &FleetState, i: usize) -> f64 {
        (y.position(i) - self.sys.target_of(i)).norm()
    }

    /// The robots moving now, by index: a copy (no allocation), so that a
    /// loop over them may stop some.
    fn moving(&self) -> impl Iterator<Item = usize> {
        let moving: [bool; MAX_ROBOTS] =
            std::array::from_fn(|i| self.members.get(i).is_some_and(|m| m.outcome.is_none()));
        (0..self.members.len()).filter(move |&i| moving[i])
    }

    /// Emits the events of the accepted step `from → to` in time order, and
    /// the samples between them; the robots that converged in it get their
    /// outcome and are parked at their located convergence. The step's end
    /// with them parked — the last one's convergence when no robot moves
    /// on, where the run ends as the single robot's — and whether any was.
    fn finish_step<I: Integrator<FleetSystem>>(
        &mut self,
        integrator: &I,
        (t, from): (f64, &FleetState),
        (next_t, to): (f64, &FleetState),
    ) -> ((f64, FleetState), bool) {
        let h = next_t - t;
        self.gather_events(integrator, (t, from), (h, to), self.moving());
        let last_stop = self.emit_pending(integrator, (t, h), to);
        let to = self.held(*to);
        let end = match last_stop {
            Some(stop) if self.moving().next().is_none() => stop,
            _ => next_t,
        };
        self.emit_samples_due(integrator, (t, h), end, (end, to));
        for i in 0..self.members.len() {
            let moved = (to.position(i) - from.position(i)).norm();
            self.members[i].books.path_length += moved;
        }
        ((end, to), last_stop.is_some())
    }

    /// Fills `pending` with the events of `robots` in the stretch of the
    /// current step from `(t, from)` to `to`, `h` later, in time order; a
    /// robot's end at its located convergence, like the single robot's: its
    /// events later in the step never happen.
    fn gather_events<I: Integrator<FleetSystem>>(
        &mut self,
        integrator: &I,
        (t, from): (f64, &FleetState),
        (h, to): (f64, &FleetState),
        robots: impl Iterator<Item = usize>,
    ) {
        self.pending.clear();
        for i in robots {
            self.find_events(integrator, (t, from), (t + h, to), i);
        }
        self.pending.sort_by(|a, b| a.0.total_cmp(&b.0));
        let mut converged = [false; MAX_ROBOTS];
        self.pending.retain(|&(_, i, kind)| {
            let before = !converged[i];
            converged[i] |= kind == EventKind::Converged;
            before
        });
    }

    /// Emits `pending`, the events of the stretch of the current step from
    /// `t` to `to`, `h` later, with the samples due before each; a robot
    /// that converges gets its outcome there, its books recording the
    /// point (the single robot's last accepted point), and is parked. The
    /// last convergence's time, if any.
    fn emit_pending<I: Integrator<FleetSystem>>(
        &mut self,
        integrator: &I,
        (t, h): (f64, f64),
        to: &FleetState,
    ) -> Option<f64> {
        let pending = std::mem::take(&mut self.pending);
        let mut last_stop = None;
        for &(tau, i, kind) in &pending {
            let at = integrator
                .state_within(&self.sys, tau, &mut self.stats)
                .unwrap_or(*to);
            let at = self.held(at);
            self.emit_samples_due(integrator, (t, h), t + tau, (t + tau, at));
            self.emit_event(i, kind, t + tau, &at);
            if kind == EventKind::Converged {
                self.note_books(i, t + tau, &at);
                self.finish_robot(i, Outcome::Converged { t: t + tau }, at.position(i));
                last_stop = Some(t + tau);
            }
        }
        self.pending = pending;
        last_stop
    }

    /// `y` with every stopped robot where it stopped.
    fn held(&self, mut y: FleetState) -> FleetState {
        for (i, member) in self.members.iter().enumerate() {
            if let Some(parked) = member.parked {
                y = y.with_position(i, parked);
            }
        }
        y
    }

    /// The samples asked for between the steps that are due by `until` in
    /// the current step (from `t`, of size `h`), whose state at `end.0` is
    /// `end.1`: the uniform times, or the evenly spaced instants inside the
    /// step not yet sampled.
    fn emit_samples_due<I: Integrator<FleetSystem>>(
        &mut self,
        integrator: &I,
        (t, h): (f64, f64),
        until: f64,
        end: (f64, FleetState),
    ) {
        while let Some(s) = self.clock.next_due((t, h), until) {
            self.emit_sample_within(integrator, t, s, end);
        }
    }

    /// Every robot's sample at `s` in the current step from `t`, whose
    /// state at `end.0` is `end.1`: from the integrator's dense output,
    /// every stopped robot held where it stopped. Sampling is output, not
    /// work: it is not counted in the run's statistics.
    fn emit_sample_within<I: Integrator<FleetSystem>>(
        &mut self,
        integrator: &I,
        t: f64,
        s: f64,
        end: (f64, FleetState),
    ) {
        let state = match s == end.0 {
            true => Ok(end.1),
            false => integrator.state_within(&self.sys, s - t, &mut Stats::default()),
        };
        if let Ok(state) = state {
            let state = self.held(state);
            self.emit_samples(s, &state);
        }
    }

    /// Adds robot `i`'s events in the step to `pending`: its target, its
    /// workspace exit, its sensing zones.
    fn find_events<I: Integrator<FleetSystem>>(
        &mut self,
        integrator: &I,
        (t, from): (f64, &FleetState),
        (next_t, to): (f64, &FleetState),
        i: usize,
    ) {
        let target = (
            self.sys.target_of(i),
            self.members[i].target.radius,
            self.scenario.solver.tolerance(),
        );
        let distances = (self.distance(from, i), self.distance(to, i));
        let workspace = &self.scenario.workspace;
        let ends_in = (
            workspace.contains(from.position(i)),
            workspace.contains(to.position(i)),
        );
        let mut nearby = std::mem::take(&mut self.nearby);
        nearby.clear();
        self.sys
            .obstacles_near_robot((t, next_t), (from, to), i, &mut nearby);
        let pending = &mut self.pending;
        let mut found = |tau, kind| pending.push((tau, i, kind));
        let mut scan = StepScan {
            integrator,
            sys: &self.sys,
            stats: &mut self.stats,
            robot: Robot(i),
            t,
            h: next_t - t,
        };
        scan.target_events(target, distances, &mut found);
        scan.workspace_exit(workspace, ends_in, &mut found);
        scan.zone_events(((t, from), (next_t, to)), &nearby, &mut found);
        self.nearby = nearby;
    }

    /// The last offset into the step from `t` of size `h`, blocked by
    /// `obstacle`, at which the state and the stages leading to it are
    /// free, to [`EVENT_TIME_TOLERANCE`], and the obstacle met just after.
    fn last_free_instant<I: Integrator<FleetSystem>>(
        &mut self,
        integrator: &I,
        (t, h): (f64, f64),
        mut obstacle: ObstacleId,
    ) -> (f64, ObstacleId) {
        let (mut lo, mut hi) = (0.0, h);
        while hi - lo > EVENT_TIME_TOLERANCE {
            let mid = 0.5 * (lo + hi);
            let free = integrator
                .state_within(&self.sys, mid, &mut self.stats)
                .and_then(|y| self.sys.rate(t + mid, &y));
            self.stats.evaluations += 1;
            match free {
                Ok(_) => lo = mid,
                Err(id) => {
                    obstacle = id;
                    hi = mid;
                }
            }
        }
        (lo, obstacle)
    }

    /// The current step from `(t, y)` is cut short at `contact`, its last
    /// free state `free` into it, `met` the obstacle met just after. The robot nearest to contact there and the
    /// robot it hit each get their events up to the contact and collide,
    /// their books recording the contact as the single robot's last step
    /// ends at its last free point — unless one of them converged first:
    /// then only those converge, and the others take the step again. The
    /// stopped robots' positions are written into `y`; the time of the last
    /// stop, or `None` when no robot is near anything (a blocked step
    /// nobody explains).
    fn stop_in_step<I: Integrator<FleetSystem>>(
        &mut self,
        integrator: &I,
        (t, y): (f64, &mut FleetState),
        (free, contact): (f64, FleetState),
        met: ObstacleId,
    ) -> Option<f64> {
        let at = (t + free, self.held(contact));
        let hit = self.in_contact(at, met)?;
        let robots = hit.iter().map(|&(robot, _)| robot);
        self.gather_events(integrator, (t, y), (free, &at.1), robots);
        let converging = |robot| {
            self.pending
                .iter()
                .any(|&(_, i, kind)| i == robot && kind == EventKind::Converged)
        };
        let converged: Vec<usize> = hit.iter().map(|h| h.0).filter(|&i| converging(i)).collect();
        if !converged.is_empty() {
            self.pending.retain(|(_, i, _)| converged.contains(i));
        }
        let last_convergence = self.emit_pending(integrator, (t, free), &at.1);
        self.emit_samples_due(integrator, (t, free), at.0, at);
        if converged.is_empty() {
            for &(robot, obstacle) in &hit {
                self.note_books(robot, at.0, &at.1);
                self.collide(robot, obstacle, at);
            }
        }
        for &(robot, _) in &hit {
            if let Some(parked) = self.members[robot].parked {
                // The stretch from the step's start to where it stopped,
                // as the single robot's last step ends there.
                self.members[robot].books.path_length += (parked - y.position(robot)).norm();
                *y = y.with_position(robot, parked);
            }
        }
        Some(last_convergence.unwrap_or(at.0))
    }

    /// The robot nearest to contact at `contact` (time `t`), with what it
    /// met, and the robot it hit if that one still moves. The world disk,
    /// when `met` just after, is no sensing zone: the robot nearest its
    /// edge left it; when no robot is in a sensing zone, the robot nearest
    /// to `met` met it. `None` when nothing explains the contact.
    fn in_contact(
        &self,
        (t, contact): (f64, FleetState),
        met: ObstacleId,
    ) -> Option<Vec<(usize, ObstacleId)>> {
        let left_the_disk = match met {
            ObstacleId::WorkspaceDisk => self.sys.nearest_to_world_edge(&contact),
            _ => None,
        };
        let culprit = left_the_disk.map(|i| (i, ObstacleId::WorkspaceDisk));
        let met_by = || Some((self.sys.nearest_to(t, &contact, met)?, met));
        let (i, obstacle) = culprit
            .or_else(|| self.sys.closest_contact(t, &contact))
            .or_else(met_by)?;
        let mut hit = vec![(i, obstacle)];
        if let ObstacleId::Robot(j) = obstacle {
            if self.members[j].outcome.is_none() {
                hit.push((j, ObstacleId::Robot(i)));
            }
        }
        Some(hit)
    }

    /// `robot` collides with `obstacle` at `(t, contact)` and stops there.
    fn collide(&mut self, robot: usize, obstacle: ObstacleId, (t, contact): (f64, FleetState)) {
        // A fleet's robots are point masses: their position touched.
        let part = Part::Tip;
        let position = contact.position(robot);
        let kind = EventKind::Collision {
            obstacle,
            part,
            contact: position,
        };
        self.emit_event(robot, kind, t, &contact);
        let obstacle = self.names.get(obstacle);
        let outcome = Outcome::Collision {
            obstacle,
            t,
            position,
            part,
        };
        self.finish_robot(robot, outcome, position);
    }

    /// Robot `i` has its outcome and stops at `position`.
    fn finish_robot(&mut self, i: usize, outcome: Outcome, position: Vec2) {
        self.members[i].outcome = Some(outcome);
        self.members[i].parked = Some(position);
        self.sys.stop(i);
    }

    /// Gives every robot still moving the outcome `outcome(t, position,
    /// distance)`.
    fn end_all(&mut self, t: f64, y: &FleetState, outcome: impl Fn(f64, Vec2, f64) -> Outcome) {
        for i in self.moving() {
            let result = outcome(t, y.position(i), self.distance(y, i));
            self.finish_robot(i, result, y.position(i));
        }
    }

    fn not_finite(&mut self, t: f64, y: &FleetState) {
        self.end_all(t, y, |t, position, _| Outcome::NumericalError {
            reason: NumericalIssue::NotFinite,
            t,
            position,
        });
    }

    /// Stalls: a moving robot in a sensing zone whose distance fell by less
    /// than the configured fraction over a full window.
    fn watch_stalls(&mut self, t: f64, y: &FleetState) {
        for i in self.moving() {
            let distance = self.distance(y, i);
            let sys = &self.sys;
            let nearest = || sys.robot_view(t, y, i).nearest;
            let Some(nearest) = self.members[i].books.stall.stalled(t, distance, nearest) else {
                continue;
            };
            let obstacle = nearest.map(|id| self.names.get(id));
            let position = y.position(i);
            let outcome = Outcome::Stalled {
                obstacle,
                t,
                position,
            };
            self.finish_robot(i, outcome, position);
        }
    }

    /// Clearance and audit of every moving robot at an accepted point, and
    /// the samples when they follow the steps: one view of each robot.
    fn record(&mut self, t: f64, y: &FleetState) {
        let steps = self.wants_steps && self.clock.follows_steps();
        for i in 0..self.members.len() {
            let moving = self.members[i].outcome.is_none();
            if !moving && !steps {
                continue;
            }
            let look = self.look(i, t, y);
            if moving {
                self.write_books(i, t, y, &look);
            }
            if steps {
                self.observer.step(&look.0);
            }
        }
        if steps {
            self.clock.sent(t);
        }
    }

    /// Robot `i`'s audit and clearance at `(t, y)`, where it stops.
    fn note_books(&mut self, i: usize, t: f64, y: &FleetState) {
        let look = self.look(i, t, y);
        self.write_books(i, t, y, &look);
    }

    /// Robot `i`'s audit and clearance at `(t, y)`, where it looks as `look`.
    fn write_books(&mut self, i: usize, t: f64, y: &FleetState, look: &Look) {
        let (sample, nearest, law) = look;
        let (position, distance) = (sample.position, self.distance(y, i));
        let e = self.sys.target_of(i);
        let value = || law.potential(position, e);
        self.members[i].books.record(
            (t, position, distance),
            (value, sample.lyapunov_rate),
            *nearest,
            sample.min_r,
        );
    }

    /// Robot `i`'s sample at `(t, y)`, the obstacle of the nearest sensing
    /// zone holding it, and its law's value there.
    fn look(&self, i: usize, t: f64, y: &FleetState) -> Look {
        let view = self.sys.robot_view(t, y, i);
        let (position, e) = (y.position(i), self.sys.target_of(i));
        let steering = self.sys.steering_of(t, y, i, &view);
        let distance = (position - e).norm();
        let sample = Sample {
            t,
            position,
            joints: None,
            lyapunov: 0.5 * distance * distance,
            lyapunov_rate: (position - e).dot(&steering.velocity),
            epsilon: steering.epsilon,
            speed: steering.velocity.norm(),
            min_r: view.min_r,
            robot: Some(i),
        };
        (sample, view.nearest, steering.law)
    }

    /// Every robot's sample at `(t, y)`.
    fn emit_samples(&mut self, t: f64, y: &FleetState) {
        for i in 0..self.members.len() {
            let sample = self.look(i, t, y).0;
            self.observer.step(&sample);
        }
        self.clock.sent(t);
    }

    /// Every robot's sample at `(t, y)`, the start or the end of the run,
    /// unless samples at or after `t` were sent.
    fn emit_unsent_samples(&mut self, t: f64, y: &FleetState) {
        if self.wants_steps && self.clock.is_unsent(t) {
            self.emit_samples(t, y);
        }
    }

    fn emit_event(&mut self, i: usize, kind: EventKind, t: f64, y: &FleetState) {
        let explicit = self.scenario.workspace.explicit;
        self.members[i]
            .books
            .note_event(kind, (t, y.position(i)), explicit);
        let event = Event {
            kind,
            sample: self.look(i, t, y).0,
        };
        self.observer.event(&event);
    }

    fn robot_summary(&self, i: usize, t: f64, y: &FleetState) -> RobotSummary {
        let member = &self.members[i];
        let books = &member.books;
        let outcome = member.outcome.clone().unwrap_or(Outcome::Timeout {
            t,
            distance: self.distance(y, i),
        });
        let clearance = books.clearance(&self.names, |c| {
            self.sys.gap_at(c.t, i, c.position, c.obstacle, c.min_r)
        });
        RobotSummary {
            label: member.label.clone(),
            result: RobotResult {
                path_ratio: path_ratio(&outcome, books.path_length, &member.shortest_path),
                outcome,
                left_workspace: books.left_workspace,
                time_to_target: books.time_to_target,
                final_position: y.position(i),
                final_distance: self.distance(y, i),
                path_length: books.path_length,
                shortest_path: member.shortest_path.clone().ok(),
                shortest_path_missing: member.shortest_path.clone().err(),
                clearance,
                audit: books.audit(),
            },
        }
    }

    fn summary(&self, t: f64, y: &FleetState, wall_time: f64) -> Summary {
        let robots: Vec<RobotSummary> = (0..self.members.len())
            .map(|i| self.robot_summary(i, t, y))
            .collect();
        let last_arrival = robots
            .iter()
            .map(|r| {
                r.result
                    .outcome
                    .is_converged()
                    .then(|| r.result.outcome.t())
            })
            .try_fold(0.0_f64, |latest, t| t.map(|t| latest.max(t)));
        let outcome = match last_arrival {
            Some(t) => Outcome::Converged { t },
            None => robots
                .iter()
                .map(|r| r.result.outcome.clone())
                .find(|o| !o.is_converged())
                .unwrap_or(Outcome::Timeout {
                    t,
                    distance: f64::NAN,
                }),
        };
        let time_to_target = robots
            .iter()
            .map(|r| r.result.time_to_target)
            .try_fold(0.0_f64, |latest, t| t.map(|t| latest.max(t)));
        Summary {
            scenario: self.scenario.name.clone(),
            robot: "point_mass".to_owned(),
            solver: self.scenario.solver.clone(),
            law: self.scenario.law,
            result: RobotResult {
                outcome,
                left_workspace: first_exit(&robots),
                time_to_target,
                final_position: y.position(0),
                final_distance: robots
                    .iter()
                    .map(|r| r.result.final_distance)
                    .fold(0.0, f64::max),
                path_length: robots.iter().map(|r| r.result.path_length).sum(),
                shortest_path: None,
                shortest_path_missing: Some("per robot, see `robots`".to_owned()),
                path_ratio: None,
                clearance: robots
                    .iter()
                    .filter_map(|r| r.result.clearance.clone())
                    .min_by(|a, b| a.min_r.total_cmp(&b.min_r)),
                audit: merged_audit(self.sys.potential(), robots.iter().map(|r| &r.result.audit)),
            },
            final_time: t,
            stats: self.stats,
            wall_time,
            robots,
        }
    }
}

/// The first time a robot left the written workspace.
fn first_exit(robots: &[RobotSummary]) -> Option<WorkspaceExit> {
    robots
        .iter()
        .filter_map(|r| r.result.left_workspace)
        .min_by(|a, b| a.t.total_cmp(&b.t))
}

/// The fleet's audit: monotonic when every robot's was, all rises counted,
/// the largest rise and rate of any robot.
fn merged_audit<'r>(potential: Potential, audits: impl Iterator<Item = &'r Audit>) -> Audit {
    let mut merged = Audit {
        potential,
        monotonic: true,
        rises: 0,
        largest_rise: None,
        max_rate: f64::NEG_INFINITY,
    };
    for audit in audits {
        merged.monotonic &= audit.monotonic;
        merged.rises += audit.rises;
        merged.max_rate = merged.max_rate.max(audit.max_rate);
        if let Some(rise) = &audit.largest_rise {
            if merged
                .largest_rise
                .as_ref()
                .is_none_or(|r| rise.amount > r.amount)
            {
                merged.largest_rise = Some(rise.clone());
            }
        }
    }
    merged
}

/// Robot `i`'s potential at the start `y`: `L`, or its law's own.
fn initial_potential(sys: &FleetSystem, y: &FleetState, i: usize) -> f64 {
    let (start, e) = (y.position(i), sys.target_of(i));
    match sys.potential().is_lyapunov() {
        true => law::lyapunov(start, e),
        false => {
            let view = sys.robot_view(0.0, y, i);
            sys.steering_of(0.0, y, i, &view).law.potential(start, e)
        }
    }
}
