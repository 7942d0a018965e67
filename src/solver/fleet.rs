//! The run driver of a fleet: steps the one system of all robots
//! ([`FleetSystem`]) and keeps each robot's books — its target events,
//! sensing-zone events, collisions (with an obstacle or with robot `b`,
//! located in time), clearance, stall watch, audit, path length, time to
//! target and outcome.
//!
//! A robot that has its outcome is stopped and stays an obstacle for the
//! others: converged, it is parked where the step that reached its
//! tolerance ended (within the tolerance of its target); collided, it stays
//! at the located instant of contact. A collision stops the robot at that
//! point from the start of the step it happened in, and the step is taken
//! again for the others (so rk4 keeps its grid `n · dt`): the others see the
//! stopped robot at most one step early. The run ends when every robot has
//! its outcome, or at `t_max` (`timeout` for those still moving).
//!
//! Samples come at the accepted steps, one per robot ([`Sample::robot`]),
//! whatever [`super::Sampling`] the observer asks for; `left_workspace` is
//! not watched for fleets.

use std::time::Instant;

use super::audit::Auditor;
use super::integrator::{locate, Advance, Integrator};
use super::names::ObstacleNames;
use super::observer::Observer;
use super::outcome::{Event, EventKind, NumericalIssue, Outcome, Sample};
use super::summary::{Clearance, RobotSummary, Stats, Summary};
use super::{Audit, Limits, EVENT_TIME_TOLERANCE};
use crate::dynamics::laws::paper::{self as law, beta};
use crate::dynamics::{FleetState, FleetSystem, ObstacleId, Potential, State, System};
use crate::model::{Scenario, Target};

/// One robot's books.
struct Member {
    label: String,
    target: Target,
    outcome: Option<Outcome>,
    time_to_target: Option<f64>,
    path_length: f64,
    clearance: Option<Clearance>,
    audit: Auditor,
    /// The stall watch: a window of `window` time units, and the time and
    /// distance at its start.
    window: f64,
    since: (f64, f64),
}

pub(crate) struct FleetDriver<'a, O: Observer> {
    sys: FleetSystem,
    scenario: &'a Scenario,
    names: ObstacleNames,
    observer: &'a mut O,
    members: Vec<Member>,
    stats: Stats,
    max_steps: u64,
    /// A stall is a window in which the distance fell by less than this
    /// fraction of itself.
    stall_progress: f64,
    pending: Vec<(f64, usize, EventKind)>,
}

impl<'a, O: Observer> FleetDriver<'a, O> {
    pub(crate) fn new(scenario: &'a Scenario, limits: &Limits, observer: &'a mut O) -> Self {
        let sys = FleetSystem::new(scenario);
        let members = scenario
            .fleet
            .iter()
            .enumerate()
            .map(|(i, robot)| {
                let start = robot.robot.start;
                let e = robot.target.center;
                Member {
                    label: robot.label.clone(),
                    target: robot.target.clone(),
                    outcome: None,
                    time_to_target: None,
                    path_length: 0.0,
                    clearance: None,
                    audit: Auditor::new(
                        Potential::LyapunovUnpromised,
                        law::lyapunov(start, e),
                        e,
                        f64::NEG_INFINITY,
                    ),
                    window: limits.stall_window / sys.gain_of(i),
                    since: (0.0, (start - e).norm()),
                }
            })
            .collect();
        FleetDriver {
            sys,
            scenario,
            names: ObstacleNames::new(scenario),
            observer,
            members,
            stats: Stats::default(),
            max_steps: limits.max_steps,
            stall_progress: limits.stall_progress,
            pending: Vec::new(),
        }
    }

    pub(crate) fn run<I: Integrator<FleetSystem>>(mut self, integrator: &mut I) -> Summary {
        let started = Instant::now();
        self.observer.start(self.scenario);
        let (mut t, mut y) = (0.0, self.sys.initial_state());
        self.record(t, &y);
        for i in 0..self.members.len() {
            if self.distance(&y, i) <= self.scenario.solver.tolerance() {
                self.emit_event(i, EventKind::Converged, t, &y);
                self.finish_robot(i, Outcome::Converged { t });
            }
        }
        self.integrate(integrator, &mut t, &mut y);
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
        self.stats.evaluations += 1;
        while self.members.iter().any(|m| m.outcome.is_none()) {
            if self.stats.steps + self.stats.rejected >= self.max_steps {
                return self.end_all(*t, y, |t, position, _| Outcome::NumericalError {
                    reason: NumericalIssue::StepLimit,
                    t,
                    position,
                });
            }
            let advance = integrator.advance(&self.sys, *t, y, &eval, t_max, &mut self.stats);
            match advance {
                Advance::Accepted {
                    t: next_t,
                    y: next,
                    eval: next_eval,
                    last,
                } => {
                    if !next.is_finite() || !next_eval.rate.is_finite() {
                        return self.not_finite(*t, y);
                    }
                    let stopped = self.finish_step(integrator, (*t, y), (next_t, &next));
                    (*t, *y) = (next_t, next);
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
                Advance::Blocked { h, .. } => {
                    let tau = self.last_free_instant(integrator, *t, h);
                    let Ok(contact) = integrator.state_within(&self.sys, tau, &mut self.stats)
                    else {
                        return self.not_finite(*t, y);
                    };
                    if !self.collide_at(*t + tau, &contact, y) {
                        return self.not_finite(*t, y);
                    }
                    eval = self.sys.evaluate(*t, y);
                }
                Advance::Collided { .. } => {
                    let here = *y;
                    if !self.collide_at(*t, &here, y) {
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

    fn moving(&self) -> impl Iterator<Item = usize> + '_ {
        (0..self.members.len()).filter(|&i| self.members[i].outcome.is_none())
    }

    /// Emits the events of the accepted step `from → to` in time order; the
    /// robots that converged in it get their outcome and are stopped at
    /// `to`. Whether any was.
    fn finish_step<I: Integrator<FleetSystem>>(
        &mut self,
        integrator: &I,
        (t, from): (f64, &FleetState),
        (next_t, to): (f64, &FleetState),
    ) -> bool {
        self.pending.clear();
        let h = next_t - t;
        let tolerance = self.scenario.solver.tolerance();
        for i in self.moving().collect::<Vec<_>>() {
            let (before, after) = (self.distance(from, i), self.distance(to, i));
            let radius = self.members[i].target.radius;
            let e = self.sys.target_of(i);
            let within = |r: f64| {
                move |_: &FleetSystem, _: f64, y: &FleetState| (y.position(i) - e).norm() <= r
            };
            if before > radius && after <= radius {
                let tau = self.locate(integrator, t, h, within(radius));
                self.pending.push((tau, i, EventKind::EnteredTarget));
            }
            if after <= tolerance {
                let tau = self.locate(integrator, t, h, within(tolerance));
                self.pending.push((tau, i, EventKind::Converged));
            }
            self.find_zone_events(integrator, (t, from), (next_t, to), i);
        }
        self.pending.sort_by(|a, b| a.0.total_cmp(&b.0));
        let pending = std::mem::take(&mut self.pending);
        let mut stopped = false;
        for &(tau, i, kind) in &pending {
            let at = integrator
                .state_within(&self.sys, tau, &mut self.stats)
                .unwrap_or(*to);
            self.emit_event(i, kind, t + tau, &at);
            if kind == EventKind::Converged {
                self.finish_robot(i, Outcome::Converged { t: t + tau });
                stopped = true;
            }
        }
        self.pending = pending;
        for i in 0..self.members.len() {
            let moved = (to.position(i) - from.position(i)).norm();
            self.members[i].path_length += moved;
        }
        stopped
    }

    /// Robot `i`'s sensing-zone entries, exits and `β` switches in the step.
    fn find_zone_events<I: Integrator<FleetSystem>>(
        &mut self,
        integrator: &I,
        (t, from): (f64, &FleetState),
        (next_t, to): (f64, &FleetState),
        i: usize,
    ) {
        let h = next_t - t;
        let mut nearby = Vec::new();
        self.sys.obstacles_near_robot((from, to), i, &mut nearby);
        for obstacle in nearby {
            let before = self.sys.probe_for(from, i, obstacle);
            let after = self.sys.probe_for(to, i, obstacle);
            let (was_in, is_in) = (before.zone < 0.0, after.zone < 0.0);
            if was_in != is_in {
                let tau = self.locate(integrator, t, h, |sys, _, y| {
                    (sys.probe_for(y, i, obstacle).zone < 0.0) == is_in
                });
                let kind = match is_in {
                    true => EventKind::EnteredSensingZone { obstacle },
                    false => EventKind::LeftSensingZone { obstacle },
                };
                self.pending.push((tau, i, kind));
            }
            let new_beta = beta(after.side);
            if (was_in || is_in) && beta(before.side) != new_beta {
                let tau = self.locate(integrator, t, h, |sys, _, y| {
                    beta(sys.probe_for(y, i, obstacle).side) == new_beta
                });
                let beta = new_beta as i8;
                self.pending
                    .push((tau, i, EventKind::BetaSwitched { obstacle, beta }));
            }
        }
    }

    /// The first offset into the current step at which `reached` holds
    /// ([`locate`], as the single robot's driver does).
    fn locate<I: Integrator<FleetSystem>>(
        &mut self,
        integrator: &I,
        t: f64,
        h: f64,
        reached: impl Fn(&FleetSystem, f64, &FleetState) -> bool,
    ) -> f64 {
        locate(integrator, &self.sys, &mut self.stats, (t, h), reached)
    }

    /// The last offset into a blocked step of size `h` at which the state
    /// and the stages leading to it are free, to [`EVENT_TIME_TOLERANCE`].
    fn last_free_instant<I: Integrator<FleetSystem>>(
        &mut self,
        integrator: &I,
        t: f64,
        h: f64,
    ) -> f64 {
        let (mut lo, mut hi) = (0.0, h);
        while hi - lo > EVENT_TIME_TOLERANCE {
            let mid = 0.5 * (lo + hi);
            let free = integrator
                .state_within(&self.sys, mid, &mut self.stats)
                .and_then(|y| self.sys.rate(t + mid, &y));
            self.stats.evaluations += 1;
            match free {
                Ok(_) => lo = mid,
                Err(_) => hi = mid,
            }
        }
        lo
    }

    /// The robot nearest to contact at `contact` (time `t`) collides, and
    /// the robot it hit too; both are stopped there, and `y` (the step's
    /// start) is updated with their positions. False when no robot is
    /// near anything (a blocked step nobody explains).
    fn collide_at(&mut self, t: f64, contact: &FleetState, y: &mut FleetState) -> bool {
        let Some((i, obstacle)) = self.sys.closest_contact(contact) else {
            return false;
        };
        let mut hit = vec![(i, obstacle)];
        if let ObstacleId::Robot(j) = obstacle {
            if self.members[j].outcome.is_none() {
                hit.push((j, ObstacleId::Robot(i)));
            }
        }
        for (robot, obstacle) in hit {
            self.emit_event(robot, EventKind::Collision { obstacle }, t, contact);
            let position = contact.position(robot);
            *y = y.with_position(robot, position);
            let obstacle = self.names.get(obstacle);
            self.finish_robot(
                robot,
                Outcome::Collision {
                    obstacle,
                    t,
                    position,
                },
            );
        }
        true
    }

    fn finish_robot(&mut self, i: usize, outcome: Outcome) {
        self.members[i].outcome = Some(outcome);
        self.sys.stop(i);
    }

    /// Gives every robot still moving the outcome `outcome(t, position,
    /// distance)`.
    fn end_all(
        &mut self,
        t: f64,
        y: &FleetState,
        outcome: impl Fn(f64, crate::model::Vec2, f64) -> Outcome,
    ) {
        for i in self.moving().collect::<Vec<_>>() {
            let result = outcome(t, y.position(i), self.distance(y, i));
            self.finish_robot(i, result);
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
        for i in self.moving().collect::<Vec<_>>() {
            let distance = self.distance(y, i);
            let member = &mut self.members[i];
            if t - member.since.0 < member.window {
                continue;
            }
            let crawling = distance > (1.0 - self.stall_progress) * member.since.1;
            member.since = (t, distance);
            let Some(nearest) = self.sys.robot_view(y, i).nearest.filter(|_| crawling) else {
                continue;
            };
            let position = y.position(i);
            let obstacle = Some(self.names.get(nearest));
            self.finish_robot(
                i,
                Outcome::Stalled {
                    obstacle,
                    t,
                    position,
                },
            );
        }
    }

    /// Clearance and audit of every moving robot at an accepted point, and
    /// the samples.
    fn record(&mut self, t: f64, y: &FleetState) {
        for i in self.moving().collect::<Vec<_>>() {
            let view = self.sys.robot_view(y, i);
            let (position, distance) = (y.position(i), self.distance(y, i));
            let e = self.sys.target_of(i);
            let rate = (position - e).dot(&self.sys.velocity_of(y, i, view.sum));
            let gap = view.nearest.and_then(|id| self.sys.gap_for(y, i, id));
            let member = &mut self.members[i];
            member.audit.record(t, position, distance, 0.0);
            member.audit.record_rate(rate);
            if let Some(obstacle) = view.nearest {
                if member
                    .clearance
                    .as_ref()
                    .is_none_or(|c| view.min_r < c.min_r)
                {
                    member.clearance = Some(Clearance {
                        min_r: view.min_r,
                        obstacle: self.names.get(obstacle),
                        t,
                        position,
                        gap,
                    });
                }
            }
        }
        self.emit_samples(t, y);
    }

    fn sample(&self, i: usize, t: f64, y: &FleetState) -> Sample {
        let view = self.sys.robot_view(y, i);
        let (position, e) = (y.position(i), self.sys.target_of(i));
        let velocity = self.sys.velocity_of(y, i, view.sum);
        let distance = (position - e).norm();
        Sample {
            t,
            position,
            joints: None,
            lyapunov: 0.5 * distance * distance,
            lyapunov_rate: (position - e).dot(&velocity),
            epsilon: law::turning_angle(view.sum),
            speed: velocity.norm(),
            min_r: view.min_r,
            robot: Some(i),
        }
    }

    fn emit_samples(&mut self, t: f64, y: &FleetState) {
        if !self.observer.wants_steps() {
            return;
        }
        for i in 0..self.members.len() {
            let sample = self.sample(i, t, y);
            self.observer.step(&sample);
        }
    }

    fn emit_event(&mut self, i: usize, kind: EventKind, t: f64, y: &FleetState) {
        if kind == EventKind::EnteredTarget && self.members[i].time_to_target.is_none() {
            self.members[i].time_to_target = Some(t);
        }
        let event = Event {
            kind,
            sample: self.sample(i, t, y),
        };
        self.observer.event(&event);
    }

    fn summary(&self, t: f64, y: &FleetState, wall_time: f64) -> Summary {
        let robots: Vec<RobotSummary> = self
            .members
            .iter()
            .enumerate()
            .map(|(i, member)| RobotSummary {
                label: member.label.clone(),
                outcome: member.outcome.clone().unwrap_or(Outcome::Timeout {
                    t,
                    distance: self.distance(y, i),
                }),
                time_to_target: member.time_to_target,
                final_position: y.position(i),
                final_distance: self.distance(y, i),
                path_length: member.path_length,
                clearance: member.clearance.clone(),
                audit: member.audit.clone().finish(),
            })
            .collect();
        let last_arrival = robots
            .iter()
            .map(|r| r.outcome.is_converged().then(|| r.outcome.t()))
            .try_fold(0.0_f64, |latest, t| t.map(|t| latest.max(t)));
        let outcome = match last_arrival {
            Some(t) => Outcome::Converged { t },
            None => robots
                .iter()
                .map(|r| r.outcome.clone())
                .find(|o| !o.is_converged())
                .unwrap_or(Outcome::Timeout {
                    t,
                    distance: f64::NAN,
                }),
        };
        let time_to_target = robots
            .iter()
            .map(|r| r.time_to_target)
            .try_fold(0.0_f64, |latest, t| t.map(|t| latest.max(t)));
        Summary {
            scenario: self.scenario.name.clone(),
            robot: "point_mass".to_owned(),
            solver: self.scenario.solver.clone(),
            law: self.scenario.law,
            outcome,
            left_workspace: None,
            time_to_target,
            final_time: t,
            final_position: y.position(0),
            final_distance: robots.iter().map(|r| r.final_distance).fold(0.0, f64::max),
            stats: self.stats,
            path_length: robots.iter().map(|r| r.path_length).sum(),
            shortest_path: None,
            shortest_path_missing: Some("not computed for a fleet".to_owned()),
            path_ratio: None,
            clearance: robots
                .iter()
                .filter_map(|r| r.clearance.clone())
                .min_by(|a, b| a.min_r.total_cmp(&b.min_r)),
            audit: merged_audit(robots.iter().map(|r| &r.audit)),
            wall_time,
            robots,
        }
    }
}

/// The fleet's audit: monotonic when every robot's was, all rises counted,
/// the largest rise and rate of any robot.
fn merged_audit<'r>(audits: impl Iterator<Item = &'r Audit>) -> Audit {
    let mut merged = Audit {
        potential: Potential::LyapunovUnpromised,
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
