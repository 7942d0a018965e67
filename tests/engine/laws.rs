//! Every law's trajectory against a second, independent implementation of
//! its formula (issue 11): plain scalar code written from the formulas
//! alone — its own rotations, its own nearest point (Newton on the boundary's
//! angle), its own QP (every edge foot and vertex, the nearest feasible one)
//! — integrated by a plain rk4 at `dt = 0.01` and compared with the
//! solver's samples to 1e-6.
//!
//! Walls are written out the same way: each kind's nearest point by its
//! own formula (a segment's clamped projection, an arc's angle test), and
//! at `x` a wall is the circle of radius `w` about that point, so every
//! law's formula applies to it unchanged (docs/laws.md).
//!
//! Under the CBF law the engine re-does an rk4 step whose end breaks the
//! integrated barrier condition in halves (`solver/rk4.rs`), and so does the
//! reference, by the same rule written out here: the sub-steps move the
//! trajectory by more than 1e-6 on the diagonal field (at speed 4, a plain
//! rk4 reference is 1.4e-6 off at `t = 2.81`), so a reference without them
//! would compare two integrators, not two implementations of the law.

use std::cell::Cell;

use navsim::dynamics::laws::cbf::STEP_MARGIN;
use navsim::dynamics::{PointMassSystem, System};
use navsim::model::{Curve, Law, Obstacle, Robot, Scenario, Turn, Vec2};
use navsim::solver::{simulate, Recorder};

use super::scenarios::{compiled, ellipse, fig1_like, point_mass, rk4, v, wall};

const DT: f64 = 0.01;

/// An obstacle as the formulas see it: semi-axes inflated by the robot
/// radius, its angle, and its sensing margin.
#[derive(Debug, Clone, Copy)]
struct Body {
    center: Vec2,
    a: f64,
    b: f64,
    cos: f64,
    sin: f64,
    d_max: f64,
}

impl Body {
    fn new(obstacle: &Obstacle, radius: f64, d_max: f64) -> Self {
        Body {
            center: obstacle.center,
            a: obstacle.semi_axes.x + radius,
            b: obstacle.semi_axes.y + radius,
            cos: obstacle.angle.cos(),
            sin: obstacle.angle.sin(),
            d_max: obstacle.d_max.unwrap_or(d_max),
        }
    }

    /// `x − o` in the ellipse's own axes.
    fn local(&self, x: Vec2) -> (f64, f64) {
        let (dx, dy) = (x.x - self.center.x, x.y - self.center.y);
        (
            self.cos * dx + self.sin * dy,
            -self.sin * dx + self.cos * dy,
        )
    }

    /// `(u/A)² + (w/B)²` for semi-axes `A`, `B`.
    fn form(&self, x: Vec2, a: f64, b: f64) -> f64 {
        let (u, w) = self.local(x);
        (u / a) * (u / a) + (w / b) * (w / b)
    }

    fn r(&self, x: Vec2) -> f64 {
        self.form(x, self.a, self.b) - 1.0
    }

    fn zone(&self, x: Vec2) -> f64 {
        self.form(x, self.a + self.d_max, self.b + self.d_max)
    }

    /// `∇R`: the local gradient `(2u/a², 2w/b²)` rotated back.
    fn grad_r(&self, x: Vec2) -> Vec2 {
        let (u, w) = self.local(x);
        let (gu, gw) = (2.0 * u / (self.a * self.a), 2.0 * w / (self.b * self.b));
        v(self.cos * gu - self.sin * gw, self.sin * gu + self.cos * gw)
    }

    /// The boundary point `(a cos θ, b sin θ)` (global) nearest to `x`: the
    /// best of 256 angles, then Newton on `(p(θ) − x) · p′(θ) = 0`.
    fn nearest(&self, x: Vec2) -> Vec2 {
        let (u, w) = self.local(x);
        let distance2 = |t: f64| (self.a * t.cos() - u).powi(2) + (self.b * t.sin() - w).powi(2);
        let mut theta = (0..256)
            .map(|k| k as f64 * std::f64::consts::TAU / 256.0)
            .min_by(|s, t| distance2(*s).total_cmp(&distance2(*t)))
            .unwrap();
        for _ in 0..50 {
            let (s, c) = theta.sin_cos();
            let (px, py) = (self.a * c - u, self.b * s - w);
            let (dx, dy) = (-self.a * s, self.b * c);
            let slope = px * dx + py * dy;
            let curvature = dx * dx + dy * dy + px * (-self.a * c) + py * (-self.b * s);
            theta -= slope / curvature;
        }
        let (pu, pw) = (self.a * theta.cos(), self.b * theta.sin());
        self.center + v(self.cos * pu - self.sin * pw, self.sin * pu + self.cos * pw)
    }
}

/// A wall as the formulas see it: its curve, and its width and sensing
/// margin, inflated like an ellipse.
struct WallBody {
    curve: Curve,
    width: f64,
    d_max: f64,
}

impl WallBody {
    /// The curve's point nearest to `x`, and the gap between the two
    /// nearest candidates (a polyline's segments, an arc's projection and
    /// ends): near zero on the medial axis, where the tie rule decides.
    fn nearest(&self, x: Vec2) -> (Vec2, f64) {
        let candidates: Vec<Vec2> = match &self.curve {
            Curve::Segment { from, to } => vec![foot(*from, *to, x)],
            Curve::Polyline { points, closed } => {
                let mut ends: Vec<Vec2> = points.clone();
                if *closed {
                    ends.push(points[0]);
                }
                ends.windows(2)
                    .map(|pair| foot(pair[0], pair[1], x))
                    .collect()
            }
            &Curve::Arc {
                center,
                radius,
                from,
                to,
            } => {
                let at = |angle: f64| center + radius * v(angle.cos(), angle.sin());
                let turn = std::f64::consts::TAU;
                let sweep = (to - from).rem_euclid(turn);
                let direction = (x.y - center.y).atan2(x.x - center.x);
                let mut candidates = vec![at(from), at(to)];
                if (direction - from).rem_euclid(turn) <= sweep {
                    candidates.insert(0, at(direction));
                }
                candidates
            }
        };
        let mut order: Vec<(f64, usize)> = candidates
            .iter()
            .enumerate()
            .map(|(i, c)| ((x - c).norm(), i))
            .collect();
        order.sort_by(|p, q| p.0.total_cmp(&q.0).then(p.1.cmp(&q.1)));
        let gap = order
            .get(1)
            .map_or(f64::INFINITY, |second| second.0 - order[0].0);
        (candidates[order[0].1], gap)
    }

    /// The circle of radius `w` about the nearest point: the wall at `x`.
    fn at(&self, x: Vec2) -> Body {
        Body {
            center: self.nearest(x).0,
            a: self.width,
            b: self.width,
            cos: 1.0,
            sin: 0.0,
            d_max: self.d_max,
        }
    }
}

/// The point of the segment `a`–`b` nearest to `x`.
fn foot(a: Vec2, b: Vec2, x: Vec2) -> Vec2 {
    let (ab, ax) = (b - a, x - a);
    let t = (ab.x * ax.x + ab.y * ax.y) / (ab.x * ab.x + ab.y * ab.y);
    a + ab * t.clamp(0.0, 1.0)
}

/// The law's velocity at `x`, and whether an obstacle changed it there.
type Command = (Vec2, bool);

struct Reference {
    /// The scenario, whose moving obstacles are read at each stage's time.
    scenario: Scenario,
    law: Law,
    ellipses: Vec<Body>,
    walls: Vec<WallBody>,
    target: Vec2,
    gain: f64,
    /// The workspace disk `(q_0, r_0)`, for the navigation function.
    world: (Vec2, f64),
}

impl Reference {
    fn new(scenario: &Scenario) -> Self {
        let Robot::PointMass(robot) = &scenario.robot else {
            panic!("a point mass")
        };
        let target = scenario.target.center;
        let (min, max) = (scenario.workspace.min, scenario.workspace.max);
        Reference {
            scenario: scenario.clone(),
            law: scenario.law,
            ellipses: scenario
                .obstacles
                .iter()
                .map(|o| Body::new(o, robot.radius, scenario.d_max))
                .collect(),
            walls: scenario
                .walls
                .iter()
                .map(|wall| WallBody {
                    curve: wall.curve.clone(),
                    width: wall.width + robot.radius,
                    d_max: wall.d_max.unwrap_or(scenario.d_max),
                })
                .collect(),
            target,
            gain: robot.speed / (robot.start - target).norm(),
            world: ((min + max) / 2.0, (max - min).norm() / 2.0),
        }
    }

    /// Every obstacle as an ellipse at `x` and time `t`: the ellipses, then
    /// each wall's circle about its nearest point (the moving ones where
    /// the model puts them at `t`, `Scenario::at`).
    fn bodies(&self, t: f64, x: Vec2) -> Vec<Body> {
        if self.scenario.has_moving_obstacles() {
            return Reference::new(&self.scenario.at(t)).bodies(t, x);
        }
        let walls = self.walls.iter().map(|wall| wall.at(x));
        self.ellipses.iter().copied().chain(walls).collect()
    }

    /// Whether `x` is within `margin` of a wall's medial axis.
    fn near_a_tie(&self, x: Vec2, margin: f64) -> bool {
        self.walls.iter().any(|wall| wall.nearest(x).1 < margin)
    }

    /// Whether `x` is within `margin` (relative) of where some obstacle's
    /// `β` of the paper's law flips: `f = (x − c) × (e − x)` or
    /// `∇R × (e − x)` near zero.
    fn near_a_turn(&self, x: Vec2, margin: f64) -> bool {
        let goal = self.target - x;
        let flat = |d: Vec2| (d.x * goal.y - d.y * goal.x).abs() < margin * d.norm() * goal.norm();
        self.bodies(0.0, x)
            .iter()
            .any(|body| flat(x - body.center) || flat(body.grad_r(x)))
    }

    fn command(&self, t: f64, x: Vec2) -> Command {
        match self.law {
            Law::Paper { turn } => self.paper(t, x, turn),
            Law::Apf { eta, rho0 } => self.apf(t, x, eta, rho0),
            Law::Cbf { gamma } => self.cbf(t, x, gamma),
            Law::Navigation { kappa } => self.navigation(t, x, kappa),
        }
    }

    /// `S = Σ α β / R` over the sensing zones, `u = k [(g1 − g2 S), (g2 + g1 S)] / √(1 + S²)`.
    fn paper(&self, t: f64, x: Vec2, turn: Turn) -> Command {
        let (g1, g2) = (self.target.x - x.x, self.target.y - x.y);
        let mut sum = 0.0;
        for body in &self.bodies(t, x) {
            let zone = body.zone(x);
            if zone >= 1.0 {
                continue;
            }
            let side = match turn {
                Turn::Centre => (x.x - body.center.x) * g2 - (x.y - body.center.y) * g1,
                Turn::Gradient => {
                    let gradient = body.grad_r(x);
                    gradient.x * g2 - gradient.y * g1
                }
            };
            let beta = if side <= 0.0 { 1.0 } else { -1.0 };
            sum += (1.0 - zone) * beta / body.r(x);
        }
        let scale = self.gain / (1.0 + sum * sum).sqrt();
        (
            v(scale * (g1 - g2 * sum), scale * (g2 + g1 * sum)),
            sum != 0.0,
        )
    }

    /// `u = k (e − x) + η Σ_{ρ < ρ0} (1/ρ − 1/ρ0) (1/ρ²) (x − c)/ρ`.
    fn apf(&self, t: f64, x: Vec2, eta: f64, rho0: Option<f64>) -> Command {
        let mut u = self.gain * (self.target - x);
        let mut engaged = false;
        for body in &self.bodies(t, x) {
            let rho0 = rho0.unwrap_or(body.d_max);
            let offset = x - body.nearest(x);
            let rho = offset.norm();
            if rho < rho0 {
                u += eta * (1.0 / rho - 1.0 / rho0) / (rho * rho) * (offset / rho);
                engaged = true;
            }
        }
        (u, engaged)
    }

    /// The nearest to `u_nom` of the candidates of a 2-D QP (u_nom, the
    /// foot on each edge, each vertex) that satisfies every
    /// `∇R · u + ∂R/∂t + γ R ≥ 0`.
    fn cbf(&self, t: f64, x: Vec2, gamma: f64) -> Command {
        let nominal = self.gain * (self.target - x);
        let rates = self.barrier_rates(t, x);
        let edges: Vec<(Vec2, f64)> = self
            .bodies(t, x)
            .iter()
            .zip(rates)
            .map(|(body, rate)| (body.grad_r(x), -gamma * body.r(x) - rate))
            .collect();
        let mut candidates = vec![nominal];
        for (i, &(a, b)) in edges.iter().enumerate() {
            candidates.push(nominal + (b - a.dot(&nominal)) / a.norm_squared() * a);
            for &(c, d) in &edges[..i] {
                let det = a.x * c.y - a.y * c.x;
                if det != 0.0 {
                    candidates.push(v((b * c.y - d * a.y) / det, (a.x * d - c.x * b) / det));
                }
            }
        }
        let feasible = |u: &Vec2| {
            edges.iter().all(|(a, b)| {
                let scale = b.abs() + a.norm() * (u.norm() + nominal.norm());
                a.dot(u) - b >= -1e-10 * scale
            })
        };
        let u = candidates
            .into_iter()
            .filter(feasible)
            .min_by(|p, q| (p - nominal).norm().total_cmp(&(q - nominal).norm()))
            .expect("u = 0 is feasible outside the obstacles");
        (u, u != nominal)
    }

    /// Each obstacle's `∂R/∂t` at fixed `x`: 0 when nothing moves, else the
    /// five-point difference `(−R(t + 2δ) + 8R(t + δ) − 8R(t − δ) + R(t − 2δ)) / 12δ`
    /// with `δ = 1e-3` (error `O(δ⁴)`, about 1e-12 here: a different
    /// formula from the engine's central difference).
    fn barrier_rates(&self, t: f64, x: Vec2) -> Vec<f64> {
        let count = self.ellipses.len() + self.walls.len();
        if !self.scenario.has_moving_obstacles() {
            return vec![0.0; count];
        }
        let delta = 1e-3;
        let r = |s: f64| -> Vec<f64> {
            self.bodies(t + s * delta, x)
                .iter()
                .map(|b| b.r(x))
                .collect()
        };
        let (far_late, late, early, far_early) = (r(2.0), r(1.0), r(-1.0), r(-2.0));
        (0..count)
            .map(|i| {
                (-far_late[i] + 8.0 * late[i] - 8.0 * early[i] + far_early[i]) / (12.0 * delta)
            })
            .collect()
    }

    /// `w = −2 (x − e) + (γ/κ) (−2 (x − q_0)/β_0 + Σ ∇R/R)`, `u = k ‖x − e‖ w/‖w‖`.
    fn navigation(&self, t: f64, x: Vec2, kappa: f64) -> Command {
        let (q0, r0) = self.world;
        let gamma = (x - self.target).norm_squared();
        let beta0 = r0 * r0 - (x - q0).norm_squared();
        let mut barrier = -2.0 * (x - q0) / beta0;
        for body in &self.bodies(t, x) {
            barrier += body.grad_r(x) / body.r(x);
        }
        let w = -2.0 * (x - self.target) + gamma / kappa * barrier;
        (self.gain * gamma.sqrt() * w / w.norm(), true)
    }

    /// `n` rk4 steps of `DT` from `start`, and whether an obstacle changed
    /// the command at any stage.
    fn integrate(&self, start: Vec2, n: usize) -> (Vec<Vec2>, bool) {
        let engaged = Cell::new(false);
        let mut states = vec![start];
        for step in 0..n {
            let x = *states.last().unwrap();
            states.push(self.kept_step(step as f64 * DT, x, DT, 0, &engaged));
        }
        (states, engaged.get())
    }

    /// The rk4 step of size `h` from `x` at time `t`; under the CBF law,
    /// while its end breaks `R(t + h) + B ≥ e^{−γh} (R(t) + B)` for some
    /// obstacle (a moving one seen as `min(R, 1)`), the same in two halves,
    /// each checked again, down to `DT / 2⁸`.
    fn kept_step(&self, t: f64, x: Vec2, h: f64, depth: u32, engaged: &Cell<bool>) -> Vec2 {
        let end = self.rk4_step(t, x, h, engaged);
        let Law::Cbf { gamma } = self.law else {
            return end;
        };
        let decay = (-gamma * h).exp();
        // A moving barrier is checked saturated at 1, `min(R, 1)`.
        let moves = self.scenario.obstacles.iter().map(|o| o.moves());
        let moves = moves.chain(self.scenario.walls.iter().map(|w| w.moves()));
        let seen = |moves: bool, r: f64| if moves { r.min(1.0) } else { r };
        let kept = self
            .bodies(t + h, end)
            .iter()
            .zip(&self.bodies(t, x))
            .zip(moves)
            .all(|((late, early), moves)| {
                seen(moves, late.r(end)) + STEP_MARGIN
                    >= decay * (seen(moves, early.r(x)) + STEP_MARGIN)
            });
        if kept || depth == 8 {
            return end;
        }
        let middle = self.kept_step(t, x, h / 2.0, depth + 1, engaged);
        self.kept_step(t + h / 2.0, middle, h / 2.0, depth + 1, engaged)
    }

    fn rk4_step(&self, t: f64, x: Vec2, h: f64, engaged: &Cell<bool>) -> Vec2 {
        let rate = |t: f64, x: Vec2| {
            let (u, near) = self.command(t, x);
            engaged.set(engaged.get() | near);
            u
        };
        let k1 = rate(t, x);
        let k2 = rate(t + h / 2.0, x + k1 * (h / 2.0));
        let k3 = rate(t + h / 2.0, x + k2 * (h / 2.0));
        let k4 = rate(t + h, x + k3 * h);
        x + (k1 + 2.0 * k2 + 2.0 * k3 + k4) * (h / 6.0)
    }
}

/// The solver's run of `scenario` under `law` against the reference, at
/// every sample on the step grid.
fn assert_matches_reference(mut scenario: Scenario, law: Law) {
    scenario.law = law;
    let mut recorder = Recorder::default();
    let summary = simulate(&scenario, &mut recorder);
    let last = recorder.samples.last().unwrap().t;
    let steps = (last / DT).floor() as usize;
    assert!(
        steps >= 500,
        "{law}: only {steps} steps, {:?}",
        summary.result.outcome
    );
    let reference = Reference::new(&scenario);
    let (states, engaged) = reference.integrate(scenario.robot.start(), steps);
    assert!(engaged, "{law}: no obstacle ever changed the command");
    let mut compared = 0;
    for sample in &recorder.samples {
        let n = (sample.t / DT).round();
        if (sample.t - n * DT).abs() > 1e-9 {
            continue;
        }
        let error = (sample.position - states[n as usize]).norm();
        assert!(error < 1e-6, "{law}: t = {}: off by {error:e}", sample.t);
        compared += 1;
    }
    assert!(
        compared >= steps,
        "{law}: compared {compared} of {steps} steps"
    );
}

/// Three axis-aligned ellipses across the diagonal, at speed 4.
fn diagonal() -> Scenario {
    let mut scenario = fig1_like(rk4(DT, 12.0, 1e-3));
    if let Robot::PointMass(robot) = &mut scenario.robot {
        robot.speed = 4.0;
    }
    scenario
}

/// Rotated ellipses with their own `d_max`, a robot of radius 0.3, and a
/// workspace the navigation function's disk is tight around.
fn rotated() -> Scenario {
    let mut first = ellipse(v(4.0, 1.0), 1.5, 0.6);
    first.angle = 0.5;
    first.d_max = Some(1.2);
    let mut second = ellipse(v(8.0, 2.8), 0.8, 1.4);
    second.angle = -0.4;
    let obstacles = vec![first, second, ellipse(v(6.5, -1.5), 1.0, 1.0)];
    let mut scenario = point_mass(v(0.0, 0.0), v(12.0, 3.0), obstacles, rk4(DT, 15.0, 1e-3));
    if let Robot::PointMass(robot) = &mut scenario.robot {
        robot.speed = 2.0;
        robot.radius = 0.3;
    }
    scenario.workspace.min = v(-3.0, -6.0);
    scenario.workspace.max = v(15.0, 8.0);
    scenario
}

fn laws() -> [Law; 5] {
    [
        Law::Paper { turn: Turn::Centre },
        Law::Paper {
            turn: Turn::Gradient,
        },
        Law::Apf {
            eta: 1.0,
            rho0: None,
        },
        Law::Cbf { gamma: 1.0 },
        Law::Navigation { kappa: 4.0 },
    ]
}

#[test]
fn every_law_matches_its_reference_on_the_diagonal_field() {
    for law in laws() {
        assert_matches_reference(diagonal(), law);
    }
}

#[test]
fn every_law_matches_its_reference_on_the_rotated_field() {
    for law in laws() {
        assert_matches_reference(rotated(), law);
    }
}

#[test]
fn apf_with_its_own_influence_distance_and_gain_matches_its_reference() {
    let law = Law::Apf {
        eta: 0.5,
        rho0: Some(1.5),
    };
    assert_matches_reference(rotated(), law);
}

/// The rotated field with a segment across the way, an arc's convex back
/// and a bent polyline below the path (with its own `d_max`).
fn walled() -> Scenario {
    let mut scenario = rotated();
    let mut bend = wall(
        Curve::Polyline {
            points: vec![v(1.5, -3.0), v(3.0, -2.2), v(4.5, -3.5)],
            closed: false,
        },
        0.15,
    );
    bend.d_max = Some(1.5);
    scenario.walls = vec![
        wall(
            Curve::Segment {
                from: v(10.0, 0.5),
                to: v(10.6, 4.5),
            },
            0.2,
        ),
        wall(
            Curve::Arc {
                center: v(1.5, 2.5),
                radius: 1.2,
                from: 200f64.to_radians(),
                to: 340f64.to_radians(),
            },
            0.1,
        ),
        bend,
    ];
    scenario
}

/// Each law's command at the points of a grid over the walled field
/// against the reference's, to 1e-12 relative, away from the boundaries
/// (where `ρ = δ − w` cancels), from the walls' medial axes (where the
/// nearest point is a tie) and from where the paper's `β` flips; at enough
/// of them the walls change it. (The target, where the navigation law's
/// direction is undefined, is skipped.)
#[test]
fn every_laws_command_beside_walls_is_the_formula_at_every_point() {
    for law in laws() {
        let mut scenario = walled();
        scenario.law = law;
        let Robot::PointMass(robot) = &scenario.robot else {
            unreachable!()
        };
        let system = PointMassSystem::new(robot, &scenario);
        let reference = Reference::new(&scenario);
        let without_walls = Reference {
            walls: Vec::new(),
            ..Reference::new(&scenario)
        };
        let (mut compared, mut walls_matter) = (0, 0);
        for i in 1..180 {
            for j in 1..140 {
                let x = v(-3.0 + 0.1 * i as f64, -6.0 + 0.1 * j as f64);
                let clear = reference.bodies(0.0, x).iter().all(|body| body.r(x) > 1e-2);
                let at_target = (x - scenario.target.center).norm() < 1e-9;
                let ambiguous = reference.near_a_tie(x, 1e-6) || reference.near_a_turn(x, 1e-9);
                if !clear || ambiguous || at_target {
                    continue;
                }
                let rate = system.rate(0.0, &x).expect("outside every obstacle");
                let (expected, _) = reference.command(0.0, x);
                let error = (rate - expected).norm();
                assert!(
                    error <= 1e-12 * (1.0 + expected.norm()),
                    "{law} at {x}: {rate} vs {expected}"
                );
                compared += 1;
                let (unwalled, _) = without_walls.command(0.0, x);
                walls_matter += usize::from((unwalled - expected).norm() > 1e-9);
            }
        }
        assert!(compared > 15_000, "{law}: {compared} points");
        assert!(walls_matter > 500, "{law}: walls change {walls_matter}");
    }
}

#[test]
fn every_law_matches_its_reference_beside_walls() {
    for law in laws() {
        assert_matches_reference(walled(), law);
    }
    let law = Law::Apf {
        eta: 0.5,
        rho0: Some(1.5),
    };
    assert_matches_reference(walled(), law);
}

/// Crossing the diagonal among moving obstacles: a circle rising across the
/// path, an ellipse turning about its centre, a fixed ellipse, and a
/// segment wall sliding down beside the target.
fn moving() -> Scenario {
    compiled(
        "scenario \"moving\" {
           workspace { min = (-3, -6)  max = (15, 8) }
           robot point_mass { start = (0, 0)  speed = 2  radius = 0.2 }
           target { center = (12, 3)  radius = 0.2 }
           d_max = 1
           circle \"riser\" { center = (4, -4 + 0.8 * t)  radius = 1 }
           ellipse \"turner\" { center = (8, 1.8)  axes = (1.4, 0.5)  angle = 0.4 * t }
           ellipse { center = (6, -1.5)  axes = (1, 1) }
           segment \"slider\" { from = (10.5, 6 - 0.3 * t)  to = (10.5, 4.2 - 0.3 * t)  width = 0.1 }
           solver rk4 { dt = 0.01  t_max = 12  tolerance = 1e-3 }
         }",
    )
}

/// Every law among moving obstacles against its reference, which reads
/// each obstacle at the stage's time and (for the CBF filter) differentiates
/// `R` in time by its own five-point formula.
#[test]
fn every_law_matches_its_reference_among_moving_obstacles() {
    for law in laws() {
        assert_matches_reference(moving(), law);
    }
}
