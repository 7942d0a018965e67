//! The run driver: steps an integrator, finds and locates events, keeps the
//! audit and the clearance, and decides the run's one outcome.

use std::time::Instant;

use super::audit::Auditor;
use super::books::{Books, StallWatch};
use super::clock::SampleClock;
use super::events::{StepScan, TheRobot};
use super::integrator::{Advance, Integrator};
use super::names::ObstacleNames;
use super::observer::Observer;
use super::outcome::{Event, EventKind, NumericalIssue, Outcome, Part, Sample};
use super::summary::{RobotResult, Stats, Summary};
use super::Limits;
use crate::dynamics::laws::paper as law;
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

pub(crate) struct Driver<'a, Sys: System, O: Observer> {
    sys: &'a Sys,
    scenario: &'a Scenario,
    names: ObstacleNames<'a>,
    observer: &'a mut O,
    wants_steps: bool,
    /// The samples between the accepted steps, and the latest one sent.
    clock: SampleClock,
    max_steps: u64,
    stats: Stats,
    books: Books,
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
        Driver {
            sys,
            scenario,
            names: ObstacleNames::new(scenario),
            wants_steps: observer.wants_steps(),
            clock: SampleClock::new(observer.sampling(), observer.wants_steps()),
            observer,
            max_steps: limits.max_steps,
            stats: Stats::default(),
            books: Books::new(
                Auditor::new(
                    sys.potential(),
                    initial_potential,
                    sys.target(),
                    f64::NEG_INFINITY,
                ),
                StallWatch::new(
                    limits,
                    sys.gain(),
                    initial_distance,
                    matches!(scenario.law, Law::Paper { .. }),
                ),
            ),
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
        let start = self.point(0.0, y, eval);
        self.record(&start);
        self.emit_sample(&start);
        let mut points = [start; 2];
        let (outcome, here) = self.integrate(integrator, &mut points);
        // Uniform samples end on a grid time; the final state comes last.
        self.emit_sample(here);
        let summary = self.summary(outcome, here, started.elapsed().as_secs_f64());
        self.observer.finish(&summary);
        summary
    }

    /// Runs from the point in `points` (both hold it) to the outcome, and
    /// the point where the run ended. The current point and the next one
    /// live in `points` and trade places by reference at every step, so a
    /// step copies no point.
    fn integrate<'p, I: Integrator<Sys>>(
        &mut self,
        integrator: &mut I,
        points: &'p mut [Point<Sys::State>; 2],
    ) -> (Outcome, &'p Point<Sys::State>) {
        let [mut here, mut next] = points.each_mut();
        let outcome = self.steps(integrator, &mut here, &mut next);
        (outcome, here)
    }

    /// The steps from `here`, with `next` the room for the next point.
    fn steps<'p, I: Integrator<Sys>>(
        &mut self,
        integrator: &mut I,
        here: &mut &'p mut Point<Sys::State>,
        next: &mut &'p mut Point<Sys::State>,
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
            let stats = &mut self.stats;
            let from = (here.t, &here.y);
            match integrator.advance(self.sys, from, &here.eval, t_max, stats, &mut next.eval) {
                Advance::Accepted { t, y, last } => {
                    if !y.is_finite() || !next.eval.rate.is_finite() {
                        return self.numerical_error(NumericalIssue::NotFinite, here);
                    }
                    self.place(next, t, y);
                    if let Some(outcome) = self.finish_step(integrator, here, next) {
                        return outcome;
                    }
                    if last {
                        return Outcome::Timeout {
                            t: here.t,
                            distance: here.distance,
                        };
                    }
                    let nearest = || here.eval.nearest;
                    if let Some(nearest) = self.books.stall.stalled(here.t, here.distance, nearest)
                    {
                        return Outcome::Stalled {
                            obstacle: nearest.map(|id| self.names.get(id)),
                            t: here.t,
                            position: here.position,
                        };
                    }
                }
                Advance::Blocked { h, obstacle } => {
                    return self.locate_collision(integrator, (here, next), h, obstacle)
                }
                Advance::Collided { obstacle } => return self.collide(here, obstacle),
                Advance::Failed(issue) => return self.numerical_error(issue, here),
            }
        }
    }

    fn point(&self, t: f64, y: Sys::State, eval: Evaluation<Sys::State>) -> Point<Sys::State> {
        let mut point = Point {
            t,
            y,
            eval,
            position: Vec2::zeros(),
            distance: 0.0,
            in_workspace: false,
        };
        self.place(&mut point, t, y);
        point
    }

    /// Puts `point` (whose `eval` is already the field there) at `(t, y)`.
    fn place(&self, point: &mut Point<Sys::State>, t: f64, y: Sys::State) {
        let position = self.sys.position(&y);
        point.t = t;
        point.y = y;
        point.position = position;
        point.distance = (position - self.sys.target()).norm();
        point.in_workspace = self.scenario.workspace.contains(position);
    }

    /// Emits the events of the step `here → next` in time order and moves to
    /// `next`, or to the located convergence point when the step crosses it;
    /// `next` is then the room for the following point. Inlined into the
    /// loop with the step without events, so that the common step calls no
    /// function of the driver's that saves and restores registers.
    #[inline(always)]
    fn finish_step<'p, I: Integrator<Sys>>(
        &mut self,
        integrator: &I,
        here: &mut &'p mut Point<Sys::State>,
        next: &mut &'p mut Point<Sys::State>,
    ) -> Option<Outcome> {
        self.find_events(integrator, here, next);
        if self.pending.is_empty() {
            self.advance_to(integrator, here, next);
            return None;
        }
        self.emit_pending(integrator, here, next)
    }

    /// [`finish_step`](Self::finish_step) for a step with events.
    #[inline(never)]
    fn emit_pending<'p, I: Integrator<Sys>>(
        &mut self,
        integrator: &I,
        here: &mut &'p mut Point<Sys::State>,
        next: &mut &'p mut Point<Sys::State>,
    ) -> Option<Outcome> {
        self.pending.sort_by(|a, b| a.0.total_cmp(&b.0));
        let converged_at = self
            .pending
            .iter()
            .position(|(_, kind)| *kind == EventKind::Converged);
        if let Some(index) = converged_at {
            self.pending.truncate(index + 1);
        }
        let pending = std::mem::take(&mut self.pending);
        // The samples inside the step are spaced over all of it, also when
        // the run ends at a convergence located inside it (as a fleet's).
        let h = next.t - here.t;
        let mut last_point = **next;
        for &(tau, kind) in &pending {
            let at = self.point_within(integrator, here, tau).unwrap_or(**next);
            self.emit_samples_due(integrator, (here, h), &at);
            self.emit_event(kind, &at);
            last_point = at;
        }
        self.pending = pending;
        if converged_at.is_some() {
            **next = last_point;
            self.move_to(here, next);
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
    /// samples on the way: the two trade places, `next` becoming the room
    /// for the following point.
    #[inline(always)]
    fn advance_to<'p, I: Integrator<Sys>>(
        &mut self,
        integrator: &I,
        here: &mut &'p mut Point<Sys::State>,
        next: &mut &'p mut Point<Sys::State>,
    ) {
        if self.wants_steps {
            self.emit_samples_due(integrator, (here, next.t - here.t), next);
        }
        self.move_to(here, next);
    }

    /// Moves from `here` to `next`, whose samples before it were sent: the
    /// two trade places, and the sample at `next` follows when samples
    /// follow the steps.
    #[inline(always)]
    fn move_to<'p>(
        &mut self,
        here: &mut &'p mut Point<Sys::State>,
        next: &mut &'p mut Point<Sys::State>,
    ) {
        self.books.path_length += (next.position - here.position).norm();
        std::mem::swap(here, next);
        self.record(here);
        if self.clock.follows_steps() {
            self.emit_sample(here);
        }
    }

    /// The samples between the steps that are due by `to` in the current
    /// step (from `from`, of size `h`), not yet sent ([`SampleClock`]): from
    /// the integrator's dense output, `to` itself when one falls on it.
    /// Out of line: most runs ask for none.
    #[inline(never)]
    fn emit_samples_due<I: Integrator<Sys>>(
        &mut self,
        integrator: &I,
        (from, h): (&Point<Sys::State>, f64),
        to: &Point<Sys::State>,
    ) {
        while let Some(t) = self.clock.next_due((from.t, h), to.t) {
            if t == to.t {
                self.send_sample(to);
            } else if let Some(sample) = self.interpolated(integrator, from, t) {
                self.send_sample(&sample);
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
    #[inline(always)]
    fn record(&mut self, here: &Point<Sys::State>) {
        let (law, target) = (here.eval.law, self.sys.target());
        let potential = || law.potential(here.position, target);
        let rate = law.lyapunov_rate(here.position, target, self.sys.gain());
        self.books.record(
            (here.t, here.position, here.distance),
            (potential, rate),
            here.eval.nearest,
            here.eval.min_r,
        );
    }

    /// Fills `pending` with the events of the step `from → to`, each with its
    /// located offset `tau` into the step. Inlined into the loop like
    /// [`finish_step`](Self::finish_step); the zones' scan, rare, is not.
    #[inline(always)]
    fn find_events<I: Integrator<Sys>>(
        &mut self,
        integrator: &I,
        from: &Point<Sys::State>,
        to: &Point<Sys::State>,
    ) {
        self.pending.clear();
        let target = (
            self.sys.target(),
            self.scenario.target.radius,
            self.scenario.solver.tolerance(),
        );
        let pending = &mut self.pending;
        let mut found = |tau, kind| pending.push((tau, kind));
        let mut scan = step_scan(integrator, self.sys, &mut self.stats, from, to);
        scan.target_events(target, (from.distance, to.distance), &mut found);
        let workspace = &self.scenario.workspace;
        scan.workspace_exit(workspace, (from.in_workspace, to.in_workspace), &mut found);
        if from.eval.zones != to.eval.zones {
            self.find_zone_events(integrator, from, to);
        }
    }

    /// Adds to `pending` the sensing-zone events of the step `from → to`,
    /// whose ends lie in different zones.
    #[inline(never)]
    fn find_zone_events<I: Integrator<Sys>>(
        &mut self,
        integrator: &I,
        from: &Point<Sys::State>,
        to: &Point<Sys::State>,
    ) {
        let mut scan = step_scan(integrator, self.sys, &mut self.stats, from, to);
        let nearby = &mut self.nearby;
        nearby.clear();
        self.sys
            .obstacles_near(from.t, scan.h, &from.y, &to.y, nearby);
        let pending = &mut self.pending;
        let mut found = |tau, kind| pending.push((tau, kind));
        scan.zone_events(((from.t, &from.y), (to.t, &to.y)), nearby, &mut found);
    }

    /// The step of size `h` from `here` ran into `obstacle`: finds the last
    /// free instant within it, emits the events up to there, and collides
    /// (with the first obstacle met, which bisection may find to be another).
    fn locate_collision<'p, I: Integrator<Sys>>(
        &mut self,
        integrator: &I,
        (here, next): (
            &mut &'p mut Point<Sys::State>,
            &mut &'p mut Point<Sys::State>,
        ),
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
            **next = last_free;
            if let Some(outcome) = self.finish_step(integrator, here, next) {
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

    /// Out of line: a run collides once, and its body (the arm's contact
    /// point) kept the common step's loop from being laid out as before.
    #[inline(never)]
    fn collide(&mut self, here: &Point<Sys::State>, obstacle: ObstacleId) -> Outcome {
        let body_contact = self.sys.body_contact(here.t, &here.y, obstacle);
        let (part, position) = match body_contact {
            Some(contact) => {
                self.books.note_contact(obstacle, here.t, contact);
                (Part::Body, contact)
            }
            None => (Part::Tip, here.position),
        };
        let kind = EventKind::Collision {
            obstacle,
            part,
            contact: position,
        };
        self.emit_event(kind, here);
        Outcome::Collision {
            obstacle: self.names.get(obstacle),
            t: here.t,
            position,
            part,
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

    /// Sends the sample at `here` unless one at or after it was sent.
    fn emit_sample(&mut self, here: &Point<Sys::State>) {
        if self.wants_steps && self.clock.is_unsent(here.t) {
            self.clock.sent(here.t);
            self.send_sample(here);
        }
    }

    fn send_sample(&mut self, here: &Point<Sys::State>) {
        let sample = self.sample(here);
        self.observer.step(&sample);
    }

    /// Sends the event, noting in the summary what it changes there.
    fn emit_event(&mut self, kind: EventKind, at: &Point<Sys::State>) {
        let explicit = self.scenario.workspace.explicit;
        self.books.note_event(kind, (at.t, at.position), explicit);
        let event = Event {
            kind,
            sample: self.sample(at),
        };
        self.observer.event(&event);
    }

    fn summary(&self, outcome: Outcome, here: &Point<Sys::State>, wall_time: f64) -> Summary {
        let books = &self.books;
        let clearance = books.clearance(&self.names, |c| self.sys.gap(c.t, c.position, c.obstacle));
        let path_ratio = path_ratio(&outcome, books.path_length, &self.shortest_path);
        Summary {
            scenario: self.scenario.name.clone(),
            robot: self.scenario.robot.kind_name().to_owned(),
            solver: self.scenario.solver.clone(),
            law: self.scenario.law,
            result: RobotResult {
                outcome,
                left_workspace: books.left_workspace,
                time_to_target: books.time_to_target,
                final_position: here.position,
                final_distance: here.distance,
                path_length: books.path_length,
                path_ratio,
                shortest_path: self.shortest_path.clone().ok(),
                shortest_path_missing: self.shortest_path.clone().err(),
                clearance,
                audit: books.audit(),
            },
            final_time: here.t,
            stats: self.stats,
            wall_time,
            robots: Vec::new(),
        }
    }
}

/// `path_length / shortest`, for a converged run with a shortest path.
pub(super) fn path_ratio(
    outcome: &Outcome,
    path_length: f64,
    shortest: &Result<f64, String>,
) -> Option<f64> {
    match shortest {
        Ok(shortest) if outcome.is_converged() && *shortest > 0.0 => Some(path_length / shortest),
        _ => None,
    }
}

/// The step `from → to` of `integrator` over `sys`, to scan for events.
fn step_scan<'a, Sys: System, I: Integrator<Sys>>(
    integrator: &'a I,
    sys: &'a Sys,
    stats: &'a mut Stats,
    from: &Point<Sys::State>,
    to: &Point<Sys::State>,
) -> StepScan<'a, Sys, I, TheRobot> {
    StepScan {
        integrator,
        sys,
        stats,
        robot: TheRobot,
        t: from.t,
        h: to.t - from.t,
    }
}
