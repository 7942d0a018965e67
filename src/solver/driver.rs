//! The run driver: steps an integrator, finds and locates events, keeps the
//! audit and the clearance, and decides the run's one outcome.

use std::time::Instant;

use super::audit::Auditor;
use super::integrator::{locate, Advance, Integrator};
use super::names::ObstacleNames;
use super::observer::{Observer, Sampling};
use super::outcome::{Event, EventKind, NumericalIssue, Outcome, Sample};
use super::summary::{Clearance, Stats, Summary, WorkspaceExit};
use super::Limits;
use crate::dynamics::laws::paper::{self as law, beta};
use crate::dynamics::{Evaluation, ObstacleId, State, System};
use crate::model::{Law, Scenario, Vec2};

/// Events and crossings are located to this many time units.
pub const EVENT_TIME_TOLERANCE: f64 = 1e-9;

/// One accepted point of the trajectory with what the driver derives from it.
#[derive(Debug, Clone, Copy)]
struct Point<St> {
    t: f64,
    y: St,
    eval: Evaluation<St>,
    position: Vec2,
    distance: f64,
    /// Whether `position` lies in the workspace, found once per point (a
    /// step's end is the next one's start).
    in_workspace: bool,
}

/// The closest approach to an obstacle so far.
#[derive(Debug, Clone, Copy)]
struct Closest {
    min_r: f64,
    obstacle: ObstacleId,
    t: f64,
    position: Vec2,
}

/// Watches for the distance to the target no longer falling meaningfully.
#[derive(Debug, Clone, Copy)]
struct StallWatch {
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
    /// Whether a full window has passed in which the distance fell by less
    /// than the configured fraction (in a sensing zone, if `in_zones_only`);
    /// then `Some` of the obstacle holding the robot, the nearest one whose
    /// sensing zone it is in, if any.
    fn stalled<St>(&mut self, here: &Point<St>) -> Option<Option<ObstacleId>> {
        if here.t - self.since_t < self.window {
            return None;
        }
        let crawling =
            here.distance > self.floor && here.distance > self.keep * self.since_distance;
        self.since_t = here.t;
        self.since_distance = here.distance;
        let held = !self.in_zones_only || here.eval.nearest.is_some();
        (crawling && held).then_some(here.eval.nearest)
    }
}

/// Where the uniform samples of [`Sampling::Uniform`] stand.
#[derive(Debug, Clone, Copy)]
struct UniformClock {
    interval: f64,
    /// The index `k` of the next sample time `k · interval`.
    next: u64,
}

impl UniformClock {
    fn next_time(&self) -> f64 {
        self.next as f64 * self.interval
    }
}

pub(crate) struct Driver<'a, Sys: System, O: Observer> {
    sys: &'a Sys,
    scenario: &'a Scenario,
    names: ObstacleNames,
    observer: &'a mut O,
    wants_steps: bool,
    /// `None` when samples follow the accepted steps.
    uniform: Option<UniformClock>,
    /// Interpolated samples sent inside each accepted step
    /// ([`Sampling::StepsAndWithin`]).
    samples_within_step: usize,
    /// The time of the last sample sent, so no instant is sent twice.
    last_sample_t: Option<f64>,
    max_steps: u64,
    stats: Stats,
    path_length: f64,
    time_to_target: Option<f64>,
    left_workspace: Option<WorkspaceExit>,
    audit: Auditor,
    closest: Option<Closest>,
    stall: StallWatch,
    /// Reused buffer for the obstacles an event scan probes.
    nearby: Vec<ObstacleId>,
    pending: Vec<(f64, EventKind)>,
    /// The shortest path's length, or why it is missing.
    shortest_path: Result<f64, String>,
}

impl<'a, Sys: System, O: Observer> Driver<'a, Sys, O> {
    pub(crate) fn new(
        sys: &'a Sys,
        scenario: &'a Scenario,
        limits: &Limits,
        shortest_path: Result<f64, String>,
        observer: &'a mut O,
    ) -> Self {
        let start = sys.position(&sys.initial_state());
        let initial_distance = (start - sys.target()).norm();
        let initial_potential = match sys.potential().is_lyapunov() {
            true => law::lyapunov(start, sys.target()),
            false => {
                let eval = sys.evaluate(0.0, &sys.initial_state());
                eval.law.potential(start, sys.target())
            }
        };
        let uniform = match observer.sampling() {
            // `t = 0` is sent before the first step.
            Sampling::Uniform(interval) if interval > 0.0 => {
                Some(UniformClock { interval, next: 1 })
            }
            Sampling::Uniform(_) | Sampling::Steps | Sampling::StepsAndWithin(_) => None,
        };
        let samples_within_step = match observer.sampling() {
            Sampling::StepsAndWithin(count) => count,
            Sampling::Uniform(_) | Sampling::Steps => 0,
        };
        Driver {
            sys,
            scenario,
            names: ObstacleNames::new(scenario),
            wants_steps: observer.wants_steps(),
            uniform,
            samples_within_step,
            last_sample_t: None,
            observer,
            max_steps: limits.max_steps,
            stats: Stats::default(),
            path_length: 0.0,
            time_to_target: None,
            left_workspace: None,
            audit: Auditor::new(
                sys.potential(),
                initial_potential,
                sys.target(),
                f64::NEG_INFINITY,
            ),
            closest: None,
            stall: StallWatch {
                window: limits.stall_window / sys.gain(),
                keep: 1.0 - limits.stall_progress,
                floor: 1e-12 * initial_distance,
                in_zones_only: matches!(scenario.law, Law::Paper { .. }),
                since_t: 0.0,
                since_distance: initial_distance,
            },
            nearby: Vec::new(),
            pending: Vec::new(),
            shortest_path,
        }
    }

    pub(crate) fn run<I: Integrator<Sys>>(mut self, integrator: &mut I) -> Summary {
        let started = Instant::now();
        self.observer.start(self.scenario);
        let y = self.sys.initial_state();
        let eval = self.sys.evaluate(0.0, &y);
        self.stats.evaluations += 1;
        let mut here = self.point(0.0, y, eval);
        self.record(&here);
        self.emit_sample(&here);
        let outcome = self.integrate(integrator, &mut here);
        // Uniform samples end on a grid time; the final state comes last.
        self.emit_sample(&here);
        let summary = self.summary(outcome, &here, started.elapsed().as_secs_f64());
        self.observer.finish(&summary);
        summary
    }

    fn integrate<I: Integrator<Sys>>(
        &mut self,
        integrator: &mut I,
        here: &mut Point<Sys::State>,
    ) -> Outcome {
        if let Some(obstacle) = here.eval.inside {
            return self.collide(here, obstacle);
        }
        if here.distance <= self.scenario.target.radius {
            self.emit_event(EventKind::EnteredTarget, here);
        }
        if here.distance <= self.scenario.solver.tolerance() {
            self.emit_event(EventKind::Converged, here);
            return Outcome::Converged { t: here.t };
        }
        let t_max = self.scenario.solver.t_max();
        loop {
            if self.stats.steps + self.stats.rejected >= self.max_steps {
                return self.numerical_error(NumericalIssue::StepLimit, here);
            }
            match integrator.advance(
                self.sys,
                here.t,
                &here.y,
                &here.eval,
                t_max,
                &mut self.stats,
            ) {
                Advance::Accepted { t, y, eval, last } => {
                    if !y.is_finite() || !eval.rate.is_finite() {
                        return self.numerical_error(NumericalIssue::NotFinite, here);
                    }
                    let next = self.point(t, y, eval);
                    if let Some(outcome) = self.finish_step(integrator, here, next) {
                        return outcome;
                    }
                    if last {
                        return Outcome::Timeout {
                            t: here.t,
                            distance: here.distance,
                        };
                    }
                    if let Some(nearest) = self.stall.stalled(here) {
                        return Outcome::Stalled {
                            obstacle: nearest.map(|id| self.names.get(id)),
                            t: here.t,
                            position: here.position,
                        };
                    }
                }
                Advance::Blocked { h, obstacle } => {
                    return self.locate_collision(integrator, here, h, obstacle)
                }
                Advance::Collided { obstacle } => return self.collide(here, obstacle),
                Advance::Failed(issue) => return self.numerical_error(issue, here),
            }
        }
    }

    fn point(&self, t: f64, y: Sys::State, eval: Evaluation<Sys::State>) -> Point<Sys::State> {
        let position = self.sys.position(&y);
        Point {
            t,
            y,
            eval,
            position,
            distance: (position - self.sys.target()).norm(),
            in_workspace: self.scenario.workspace.contains(position),
        }
    }

    /// Emits the events of the step `here → next` in time order and moves to
    /// `next`, or to the located convergence point when the step crosses it.
    fn finish_step<I: Integrator<Sys>>(
        &mut self,
        integrator: &I,
        here: &mut Point<Sys::State>,
        next: Point<Sys::State>,
    ) -> Option<Outcome> {
        self.find_events(integrator, here, &next);
        if self.pending.is_empty() {
            self.advance_to(integrator, here, next);
            return None;
        }
        self.pending.sort_by(|a, b| a.0.total_cmp(&b.0));
        let converged_at = self
            .pending
            .iter()
            .position(|(_, kind)| *kind == EventKind::Converged);
        if let Some(index) = converged_at {
            self.pending.truncate(index + 1);
        }
        let pending = std::mem::take(&mut self.pending);
        let mut last_point = next;
        for &(tau, kind) in &pending {
            let at = self.point_within(integrator, here, tau).unwrap_or(next);
            self.emit_uniform_samples(integrator, here, &at);
            self.emit_event(kind, &at);
            last_point = at;
        }
        self.pending = pending;
        if converged_at.is_some() {
            self.advance_to(integrator, here, last_point);
            return Some(Outcome::Converged { t: here.t });
        }
        self.advance_to(integrator, here, next);
        None
    }

    /// The accepted point `tau` into the current step.
    fn point_within<I: Integrator<Sys>>(
        &mut self,
        integrator: &I,
        here: &Point<Sys::State>,
        tau: f64,
    ) -> Option<Point<Sys::State>> {
        let y = integrator
            .state_within(self.sys, tau, &mut self.stats)
            .ok()?;
        let eval = self.sys.evaluate(here.t + tau, &y);
        self.stats.evaluations += 1;
        Some(self.point(here.t + tau, y, eval))
    }

    /// Moves from `here` to `next` within the current step, sending the
    /// samples on the way.
    fn advance_to<I: Integrator<Sys>>(
        &mut self,
        integrator: &I,
        here: &mut Point<Sys::State>,
        next: Point<Sys::State>,
    ) {
        if self.wants_steps {
            self.emit_uniform_samples(integrator, here, &next);
            self.emit_samples_within(integrator, here, next.t);
        }
        self.path_length += (next.position - here.position).norm();
        *here = next;
        self.record(here);
        if self.uniform.is_none() {
            self.emit_sample(here);
        }
    }

    /// The uniform samples due after `from` up to `to` (both in the current
    /// step), from the integrator's dense output; `to` itself when it falls
    /// on a sample time. Sampling is output, not work: it is not counted in
    /// the run's statistics.
    fn emit_uniform_samples<I: Integrator<Sys>>(
        &mut self,
        integrator: &I,
        from: &Point<Sys::State>,
        to: &Point<Sys::State>,
    ) {
        if !self.wants_steps {
            return;
        }
        while let Some(t) = self.uniform.map(|clock| clock.next_time()) {
            if t > to.t {
                break;
            }
            if let Some(clock) = &mut self.uniform {
                clock.next += 1;
            }
            if t == to.t {
                self.emit_sample(to);
            } else if let Some(sample) = self.interpolated(integrator, from, t) {
                self.emit_sample(&sample);
            }
        }
    }

    /// The observer's evenly spaced interpolated samples strictly between
    /// `here` and `t_next`, which lie within the current step.
    fn emit_samples_within<I: Integrator<Sys>>(
        &mut self,
        integrator: &I,
        here: &Point<Sys::State>,
        t_next: f64,
    ) {
        let count = self.samples_within_step;
        let h = t_next - here.t;
        for i in 1..=count {
            let t = here.t + h * i as f64 / (count + 1) as f64;
            if let Some(within) = self.interpolated(integrator, here, t) {
                self.emit_sample(&within);
            }
        }
    }

    /// The state at `t` within the current step, from the integrator's dense
    /// output. Sampling is output, not work: it is not counted in the run's
    /// statistics.
    fn interpolated<I: Integrator<Sys>>(
        &self,
        integrator: &I,
        from: &Point<Sys::State>,
        t: f64,
    ) -> Option<Point<Sys::State>> {
        let y = integrator
            .state_within(self.sys, t - from.t, &mut Stats::default())
            .ok()?;
        let eval = self.sys.evaluate(t, &y);
        Some(self.point(t, y, eval))
    }

    /// Audit and clearance bookkeeping for an accepted point.
    fn record(&mut self, here: &Point<Sys::State>) {
        let (law, target) = (here.eval.law, self.sys.target());
        let potential = law.potential(here.position, target);
        self.audit
            .record(here.t, here.position, here.distance, potential);
        self.audit
            .record_rate(law.lyapunov_rate(here.position, target, self.sys.gain()));
        if let Some(obstacle) = here.eval.nearest {
            if self.closest.is_none_or(|c| here.eval.min_r < c.min_r) {
                self.closest = Some(Closest {
                    min_r: here.eval.min_r,
                    obstacle,
                    t: here.t,
                    position: here.position,
                });
            }
        }
    }

    /// Fills `pending` with the events of the step `from → to`, each with its
    /// located offset `tau` into the step.
    fn find_events<I: Integrator<Sys>>(
        &mut self,
        integrator: &I,
        from: &Point<Sys::State>,
        to: &Point<Sys::State>,
    ) {
        self.pending.clear();
        let h = to.t - from.t;
        let target = self.sys.target();
        let tolerance = self.scenario.solver.tolerance();
        let radius = self.scenario.target.radius;
        if from.distance > radius && to.distance <= radius {
            let tau = self.locate(integrator, from.t, h, |sys, _, y| {
                (sys.position(y) - target).norm() <= radius
            });
            self.pending.push((tau, EventKind::EnteredTarget));
        }
        if to.distance <= tolerance {
            let tau = self.locate(integrator, from.t, h, |sys, _, y| {
                (sys.position(y) - target).norm() <= tolerance
            });
            self.pending.push((tau, EventKind::Converged));
        }
        let workspace = &self.scenario.workspace;
        if from.in_workspace && !to.in_workspace {
            let tau = self.locate(integrator, from.t, h, |sys, _, y| {
                !workspace.contains(sys.position(y))
            });
            self.pending.push((tau, EventKind::LeftWorkspace));
        }
        if from.eval.zones != to.eval.zones {
            self.find_zone_events(integrator, from, to);
        }
    }

    /// Sensing-zone entries and exits and `β` switches, found by probing
    /// every obstacle near the step at both of its ends.
    fn find_zone_events<I: Integrator<Sys>>(
        &mut self,
        integrator: &I,
        from: &Point<Sys::State>,
        to: &Point<Sys::State>,
    ) {
        let h = to.t - from.t;
        let mut nearby = std::mem::take(&mut self.nearby);
        nearby.clear();
        self.sys
            .obstacles_near(from.t, h, &from.y, &to.y, &mut nearby);
        for &obstacle in &nearby {
            let before = self.sys.probe(from.t, &from.y, obstacle);
            let after = self.sys.probe(to.t, &to.y, obstacle);
            let (was_in, is_in) = (before.zone < 0.0, after.zone < 0.0);
            if was_in != is_in {
                let tau = self.locate(integrator, from.t, h, |sys, t, y| {
                    (sys.probe(t, y, obstacle).zone < 0.0) == is_in
                });
                let kind = if is_in {
                    EventKind::EnteredSensingZone { obstacle }
                } else {
                    EventKind::LeftSensingZone { obstacle }
                };
                self.pending.push((tau, kind));
            }
            let new_beta = beta(after.side);
            if (was_in || is_in) && beta(before.side) != new_beta {
                let tau = self.locate(integrator, from.t, h, |sys, t, y| {
                    beta(sys.probe(t, y, obstacle).side) == new_beta
                });
                self.pending.push((
                    tau,
                    EventKind::BetaSwitched {
                        obstacle,
                        beta: new_beta as i8,
                    },
                ));
            }
        }
        self.nearby = nearby;
    }

    /// The first offset into the current step (from time `t`, of size `h`)
    /// at which `reached` holds ([`locate`]).
    fn locate<I: Integrator<Sys>>(
        &mut self,
        integrator: &I,
        t: f64,
        h: f64,
        reached: impl Fn(&Sys, f64, &Sys::State) -> bool,
    ) -> f64 {
        locate(integrator, self.sys, &mut self.stats, (t, h), reached)
    }

    /// The step of size `h` from `here` ran into `obstacle`: finds the last
    /// free instant within it, emits the events up to there, and collides
    /// (with the first obstacle met, which bisection may find to be another).
    fn locate_collision<I: Integrator<Sys>>(
        &mut self,
        integrator: &I,
        here: &mut Point<Sys::State>,
        h: f64,
        mut obstacle: ObstacleId,
    ) -> Outcome {
        let (mut lo, mut hi) = (0.0, h);
        while hi - lo > EVENT_TIME_TOLERANCE {
            let mid = 0.5 * (lo + hi);
            match self.free_state_within(integrator, here.t, mid) {
                Ok(()) => lo = mid,
                Err(id) => {
                    obstacle = id;
                    hi = mid;
                }
            }
        }
        if let Some(last_free) = self.point_within(integrator, here, lo) {
            if let Some(outcome) = self.finish_step(integrator, here, last_free) {
                return outcome;
            }
        }
        self.collide(here, obstacle)
    }

    /// Whether the state `tau` into the step from time `t` and every stage
    /// leading to it lie outside all obstacles.
    fn free_state_within<I: Integrator<Sys>>(
        &mut self,
        integrator: &I,
        t: f64,
        tau: f64,
    ) -> Result<(), ObstacleId> {
        let y = integrator.state_within(self.sys, tau, &mut self.stats)?;
        self.stats.evaluations += 1;
        self.sys.rate(t + tau, &y).map(|_| ())
    }

    fn collide(&mut self, here: &Point<Sys::State>, obstacle: ObstacleId) -> Outcome {
        self.emit_event(EventKind::Collision { obstacle }, here);
        Outcome::Collision {
            obstacle: self.names.get(obstacle),
            t: here.t,
            position: here.position,
        }
    }

    fn numerical_error(&self, reason: NumericalIssue, here: &Point<Sys::State>) -> Outcome {
        Outcome::NumericalError {
            reason,
            t: here.t,
            position: here.position,
        }
    }

    fn sample(&self, here: &Point<Sys::State>) -> Sample {
        let (law, target, gain) = (here.eval.law, self.sys.target(), self.sys.gain());
        Sample {
            t: here.t,
            position: here.position,
            joints: self.sys.joints(&here.y),
            lyapunov: 0.5 * here.distance * here.distance,
            lyapunov_rate: law.lyapunov_rate(here.position, target, gain),
            epsilon: law.turning_angle(here.position, target),
            speed: law.velocity(here.position, target, gain).norm(),
            min_r: here.eval.min_r,
            robot: None,
        }
    }

    fn emit_sample(&mut self, here: &Point<Sys::State>) {
        if self.wants_steps && self.last_sample_t != Some(here.t) {
            self.last_sample_t = Some(here.t);
            let sample = self.sample(here);
            self.observer.step(&sample);
        }
    }

    /// Sends the event, noting in the summary what it changes there.
    fn emit_event(&mut self, kind: EventKind, at: &Point<Sys::State>) {
        match kind {
            EventKind::EnteredTarget if self.time_to_target.is_none() => {
                self.time_to_target = Some(at.t);
            }
            EventKind::LeftWorkspace
                if self.scenario.workspace.explicit && self.left_workspace.is_none() =>
            {
                self.left_workspace = Some(WorkspaceExit {
                    t: at.t,
                    position: at.position,
                });
            }
            _ => {}
        }
        let event = Event {
            kind,
            sample: self.sample(at),
        };
        self.observer.event(&event);
    }

    fn summary(&self, outcome: Outcome, here: &Point<Sys::State>, wall_time: f64) -> Summary {
        let clearance = self.closest.map(|c| Clearance {
            min_r: c.min_r,
            obstacle: self.names.get(c.obstacle),
            t: c.t,
            position: c.position,
            gap: self.sys.gap(c.t, c.position, c.obstacle),
        });
        let path_ratio = match &self.shortest_path {
            Ok(shortest) if outcome.is_converged() && *shortest > 0.0 => {
                Some(self.path_length / shortest)
            }
            _ => None,
        };
        Summary {
            scenario: self.scenario.name.clone(),
            robot: self.scenario.robot.kind_name().to_owned(),
            solver: self.scenario.solver.clone(),
            law: self.scenario.law,
            outcome,
            left_workspace: self.left_workspace,
            time_to_target: self.time_to_target,
            final_time: here.t,
            final_position: here.position,
            final_distance: here.distance,
            stats: self.stats,
            path_length: self.path_length,
            path_ratio,
            shortest_path: self.shortest_path.clone().ok(),
            shortest_path_missing: self.shortest_path.clone().err(),
            clearance,
            audit: self.audit.clone().finish(),
            wall_time,
            robots: Vec::new(),
        }
    }
}
