//! Several point masses in one scenario (issue 14, part 3), integrated
//! together as one system: one state vector, one step size.
//!
//! Robot `i` at `x_i` runs the paper's law, eq. (2)–(5), with its own target
//! `e_i`, gain `k_i` and radius `r_i`: its sum `S_i` runs over the static
//! ellipses and walls inflated by `r_i` (the same [`ObstacleField`] and
//! [`WallField`] the single robot uses, one pair per distinct radius,
//! shared by the robots of that radius), then over every other robot `j`,
//! seen as the paper's circle of radius `ρ = r_i + r_j` centred at `x_j`
//! with the scenario's `d_max`:
//!
//! ```text
//! R_ij = ‖x_i − x_j‖²/ρ² − 1          (> 0 while the disks are apart)
//! D_ij = ‖x_i − x_j‖²/(ρ + d_max)²    (sensing zone: D_ij < 1)
//! f_ij = (x_i − x_j) × (e_i − x_i)    (β_ij = +1 if f_ij ≤ 0, −1 if > 0)
//! S_i  = Σ_l α_l β_l / R_l  +  Σ_w …  +  Σ_{j ≠ i} (1 − D_ij) β_ij / R_ij
//! ```
//!
//! each term through [`laws::paper`]. Moving ellipses and walls come after
//! the walls, where they are at the stage's time (one [`MovingField`] per
//! distinct radius, as the single robot's). The circle is where robot `j` is at
//! the stage's own time: the paper's analysis covers fixed obstacles only,
//! so `L_i = ½‖x_i − e_i‖²` is not promised to fall ([`Potential::LyapunovUnpromised`]).
//!
//! A robot that has its outcome is *stopped*: its rate is zero and it stays
//! where it is, still an obstacle for the others (converged: parked at its
//! target; collided: where it hit).
//!
//! The state is a fixed-capacity `Copy` vector ([`FleetState`], room for
//! [`MAX_ROBOTS`] robots) rather than a heap vector: the integrators take
//! `State: Copy`, and relaxing that to `Clone` would put a clone on every
//! stage of the single robot's hot path too. Beyond `MAX_ROBOTS` the
//! compiler reports `navsim::too_many_robots`.

use std::ops::{Add, Mul, Sub};

use super::field::{ObstacleField, Probe, ZoneKey};
use super::laws::paper as law;
use super::moving::{self, MovingField};
use super::point_mass::{static_part, StaticIds, NEVER_NEAR};
use super::walls::{self, WallField};
use super::{Evaluation, LawValue, ObstacleId, Potential, State, System};
use crate::model::{Law, Scenario, Turn, Vec2, MAX_ROBOTS};

/// The positions of every robot, `(x_0, y_0, x_1, y_1, …)`, with room for
/// [`MAX_ROBOTS`]; the slots past `2 · len` stay zero.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FleetState {
    values: [f64; 2 * MAX_ROBOTS],
    len: usize,
}

impl FleetState {
    /// `len` robots at the origin.
    fn zeros(len: usize) -> Self {
        FleetState {
            values: [0.0; 2 * MAX_ROBOTS],
            len,
        }
    }

    /// Robot `i`'s position.
    pub fn position(&self, i: usize) -> Vec2 {
        Vec2::new(self.values[2 * i], self.values[2 * i + 1])
    }

    fn set_position(&mut self, i: usize, p: Vec2) {
        (self.values[2 * i], self.values[2 * i + 1]) = (p.x, p.y);
    }

    /// The number of robots.
    pub fn len(&self) -> usize {
        self.len
    }

    pub fn is_empty(&self) -> bool {
        self.len == 0
    }

    /// This state with robot `i` moved to `p`.
    pub fn with_position(mut self, i: usize, p: Vec2) -> Self {
        self.set_position(i, p);
        self
    }
}

impl Add for FleetState {
    type Output = Self;
    #[inline(always)]
    fn add(mut self, other: Self) -> Self {
        self.values
            .iter_mut()
            .zip(other.values)
            .for_each(|(a, b)| *a += b);
        self
    }
}

impl Sub for FleetState {
    type Output = Self;
    #[inline(always)]
    fn sub(mut self, other: Self) -> Self {
        self.values
            .iter_mut()
            .zip(other.values)
            .for_each(|(a, b)| *a -= b);
        self
    }
}

impl Mul<f64> for FleetState {
    type Output = Self;
    #[inline(always)]
    fn mul(mut self, factor: f64) -> Self {
        self.values.iter_mut().for_each(|a| *a *= factor);
        self
    }
}

impl State for FleetState {
    /// Only the robots' own slots: dopri5's error norm averages over them.
    fn components(&self) -> &[f64] {
        &self.values[..2 * self.len]
    }
}

/// The obstacles as robots of one radius see them: the static ellipses and
/// walls, and the moving ones.
#[derive(Debug, Clone)]
struct Surroundings {
    radius: f64,
    field: ObstacleField,
    walls: WallField,
    moving: MovingField,
}

/// One robot of the fleet.
#[derive(Debug, Clone)]
struct Member {
    start: Vec2,
    target: Vec2,
    gain: f64,
    radius: f64,
    /// Its [`Surroundings`], by index.
    surroundings: usize,
}

/// What robot `i`'s law sees at one point.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RobotView {
    /// `S_i`.
    pub sum: f64,
    /// The first obstacle (ellipses, then walls, then robots) the robot is
    /// inside.
    pub inside: Option<ObstacleId>,
    /// The smallest `R` among the sensing zones holding it, and whose.
    pub min_r: f64,
    pub nearest: Option<ObstacleId>,
    pub zones: ZoneKey,
}

/// Fingerprint ids of robots start here, above the walls'.
const ROBOT_KEY_BASE: u64 = 3 << 61;

/// The fleet under the paper's law (the compiler refuses other laws:
/// `navsim::law_with_robots`).
#[derive(Debug, Clone)]
pub struct FleetSystem {
    members: Vec<Member>,
    surroundings: Vec<Surroundings>,
    /// The scenario's indices of the static fields' ellipses and walls.
    static_ids: StaticIds,
    d_max: f64,
    /// Robots that have their outcome, by index.
    stopped: [bool; MAX_ROBOTS],
}

impl FleetSystem {
    /// The fleet of `scenario` (its `fleet` list; at most [`MAX_ROBOTS`]).
    pub fn new(scenario: &Scenario) -> Self {
        let turn = match scenario.law {
            Law::Paper { turn } => turn,
            Law::Apf { .. } | Law::Cbf { .. } | Law::Navigation { .. } => Turn::Centre,
        };
        let (statics, static_ids) = static_part(scenario);
        let (obstacles, static_walls) = match &statics {
            Some((obstacles, walls)) => (&obstacles[..], &walls[..]),
            None => (&scenario.obstacles[..], &scenario.walls[..]),
        };
        let (d_max, turn) = (scenario.d_max, Some(turn));
        let mut surroundings: Vec<Surroundings> = Vec::new();
        let mut members = Vec::new();
        for robot in scenario.fleet.iter().take(MAX_ROBOTS) {
            let radius = robot.robot.radius;
            let shared = surroundings.iter().position(|s| s.radius == radius);
            let index = shared.unwrap_or_else(|| {
                let moving = MovingField::new(&scenario.obstacles, &scenario.walls, radius, d_max);
                surroundings.push(Surroundings {
                    radius,
                    field: ObstacleField::new(obstacles, radius, d_max).with_turn(turn),
                    walls: WallField::new(static_walls, radius, d_max).with_turn(turn),
                    moving: moving.with_turn(turn),
                });
                surroundings.len() - 1
            });
            let target = robot.target.center;
            members.push(Member {
                start: robot.robot.start,
                target,
                gain: law::speed_gain(robot.robot.speed, robot.robot.start, target),
                radius,
                surroundings: index,
            });
        }
        FleetSystem {
            members,
            surroundings,
            static_ids,
            d_max,
            stopped: [false; MAX_ROBOTS],
        }
    }

    /// The number of robots.
    pub fn len(&self) -> usize {
        self.members.len()
    }

    pub fn is_empty(&self) -> bool {
        self.members.is_empty()
    }

    /// Robot `i`'s target centre `e_i`.
    pub fn target_of(&self, i: usize) -> Vec2 {
        self.members[i].target
    }

    /// Robot `i`'s gain `k_i = |v0_i| / ‖x_i(0) − e_i‖`.
    pub fn gain_of(&self, i: usize) -> f64 {
        self.members[i].gain
    }

    /// Stops robot `i` where it is: its rate is zero from now on.
    pub fn stop(&mut self, i: usize) {
        self.stopped[i] = true;
    }

    pub fn is_stopped(&self, i: usize) -> bool {
        self.stopped[i]
    }

    /// `(D − 1, f, R)` of robot `j` as robot `i` at `x_i` sees it.
    fn robot_probe(&self, i: usize, y: &FleetState, j: usize) -> Probe {
        let x = y.position(i);
        let d = x - y.position(j);
        let rho = self.members[i].radius + self.members[j].radius;
        let reach = rho + self.d_max;
        let distance2 = d.norm_squared();
        Probe {
            zone: distance2 / (reach * reach) - 1.0,
            side: law::side(d, self.members[i].target - x),
            body: distance2 / (rho * rho) - 1.0,
        }
    }

    /// What robot `i` sees at state `y` and time `t`; `FULL` also finds the
    /// nearest sensing zone and the zones' fingerprint (once per step).
    #[inline(always)]
    fn view<const FULL: bool>(&self, t: f64, y: &FleetState, i: usize) -> RobotView {
        let member = &self.members[i];
        let (x, e) = (y.position(i), member.target);
        let around = &self.surroundings[member.surroundings];
        let ids = &self.static_ids;
        let field = match FULL {
            true => around.field.accumulate_full(x, e),
            false => around.field.accumulate(x, e),
        };
        let mut view = RobotView {
            sum: field.sum,
            inside: field.inside.map(|l| ids.ellipse(l)),
            min_r: field.detail.min_r,
            nearest: field.detail.nearest.map(|l| ids.ellipse(l)),
            zones: field.detail.zones,
        };
        if !around.walls.is_empty() {
            let walls = around.walls.accumulate(view.sum, x, e);
            let wall = |w| ids.wall(w);
            view.add(
                walls.sum,
                walls.inside.map(wall),
                walls.min_r,
                walls.nearest.map(wall),
            );
            view.zones = walls::combined_zones(view.zones, walls.zones);
        }
        if !around.moving.is_empty() {
            let moving = around.moving.accumulate(t, view.sum, x, e);
            view.add(moving.sum, moving.inside, moving.min_r, moving.nearest);
            view.zones = walls::combined_zones(view.zones, moving.zones);
        }
        for j in (0..self.members.len()).filter(|&j| j != i) {
            let probe = self.robot_probe(i, y, j);
            if probe.zone >= 0.0 {
                continue;
            }
            if probe.body <= 0.0 && view.inside.is_none() {
                view.inside = Some(ObstacleId::Robot(j));
            }
            // For a circle both turn rules agree: `∇R` points along `x_i − x_j`.
            let beta = law::beta(probe.side);
            view.sum += law::avoidance_term(probe.zone + 1.0, beta, probe.body);
            if FULL {
                if probe.body < view.min_r {
                    (view.min_r, view.nearest) = (probe.body, Some(ObstacleId::Robot(j)));
                }
                view.zones.insert(ROBOT_KEY_BASE + j as u64, beta);
            }
        }
        view
    }

    /// What robot `i` sees at state `y` and time `t`, in full.
    pub fn robot_view(&self, t: f64, y: &FleetState, i: usize) -> RobotView {
        self.view::<true>(t, y, i)
    }

    /// Robot `i`'s velocity `u_i` for the sum `sum` at state `y` (zero once
    /// it is stopped).
    pub fn velocity_of(&self, y: &FleetState, i: usize, sum: f64) -> Vec2 {
        match self.stopped[i] {
            true => Vec2::zeros(),
            false => {
                let member = &self.members[i];
                law::velocity(y.position(i), member.target, member.gain, sum)
            }
        }
    }

    /// The moving robot and obstacle nearest to contact at `y` and time `t`
    /// (the smallest `R` among the moving robots' surroundings): which
    /// robot hit what, once a collision is located just past `y`.
    pub fn closest_contact(&self, t: f64, y: &FleetState) -> Option<(usize, ObstacleId)> {
        (0..self.len())
            .filter(|&i| !self.stopped[i])
            .filter_map(|i| {
                let view = self.robot_view(t, y, i);
                let id = view.inside.or(view.nearest)?;
                let r = if view.inside.is_some() {
                    f64::NEG_INFINITY
                } else {
                    view.min_r
                };
                Some((r, i, id))
            })
            .min_by(|a, b| a.0.total_cmp(&b.0))
            .map(|(_, i, id)| (i, id))
    }

    /// `D − 1`, `f` and `R` of `obstacle` as robot `i` sees it at `y` and
    /// time `t`.
    pub fn probe_for(&self, t: f64, y: &FleetState, i: usize, obstacle: ObstacleId) -> Probe {
        let member = &self.members[i];
        let (x, e) = (y.position(i), member.target);
        let around = &self.surroundings[member.surroundings];
        let Some(local) = self.static_ids.local(obstacle, &around.moving) else {
            return around.moving.probe(t, obstacle, x, e).unwrap_or(NEVER_NEAR);
        };
        match local {
            ObstacleId::Ellipse(l) => around.field.probe(l, x, e),
            ObstacleId::Wall(w) => around.walls.probe(w, x, e),
            ObstacleId::Robot(j) => self.robot_probe(i, y, j),
            ObstacleId::Link | ObstacleId::MaxExtension | ObstacleId::WorkspaceDisk => NEVER_NEAR,
        }
    }

    /// The Euclidean distance from robot `i` at `position` and time `t` to
    /// `obstacle` (inflated by `r_i`), whose `R` there is `r`: for robot
    /// `j`, the gap between the two disks, `ρ (√(1 + R) − 1)` with
    /// `ρ = r_i + r_j`, as `R = ‖x_i − x_j‖²/ρ² − 1`.
    pub fn gap_at(
        &self,
        t: f64,
        i: usize,
        position: Vec2,
        obstacle: ObstacleId,
        r: f64,
    ) -> Option<f64> {
        let member = &self.members[i];
        let around = &self.surroundings[member.surroundings];
        let Some(local) = self.static_ids.local(obstacle, &around.moving) else {
            return around.moving.gap(t, obstacle, position);
        };
        match local {
            ObstacleId::Ellipse(l) => around.field.gap(l, position),
            ObstacleId::Wall(w) => around.walls.gap(w, position),
            ObstacleId::Robot(j) => {
                let rho = member.radius + self.members[j].radius;
                Some((rho * ((1.0 + r).sqrt() - 1.0)).max(0.0))
            }
            ObstacleId::Link | ObstacleId::MaxExtension | ObstacleId::WorkspaceDisk => None,
        }
    }

    /// The obstacles robot `i`'s zone events in the step `t0 → t1` are
    /// about: every ellipse near its two positions, every wall, every
    /// moving obstacle whose zone may reach them, every other robot.
    pub fn obstacles_near_robot(
        &self,
        (t0, t1): (f64, f64),
        (a, b): (&FleetState, &FleetState),
        i: usize,
        out: &mut Vec<ObstacleId>,
    ) {
        let around = &self.surroundings[self.members[i].surroundings];
        let (ids, p, q) = (&self.static_ids, a.position(i), b.position(i));
        around
            .field
            .for_each_near_either(p, q, |l| out.push(ids.ellipse(l)));
        out.extend((0..around.walls.len()).map(|w| ids.wall(w)));
        let moving = &around.moving;
        if !moving.is_empty() {
            moving.for_each_near(t0, t1, p, q, &mut |k| out.push(moving.id(k)));
        }
        out.extend((0..self.len()).filter(|&j| j != i).map(ObstacleId::Robot));
    }
}

impl RobotView {
    /// The view with a further sum `sum` (which includes the view's), and
    /// the obstacle inside, the smallest `R` and its obstacle of the terms
    /// added; an earlier obstacle inside, or an equal `R`, stays.
    #[inline(always)]
    fn add(
        &mut self,
        sum: f64,
        inside: Option<ObstacleId>,
        min_r: f64,
        nearest: Option<ObstacleId>,
    ) {
        self.sum = sum;
        self.inside = self.inside.or(inside);
        if min_r < self.min_r {
            (self.min_r, self.nearest) = (min_r, nearest);
        }
    }
}

/// The fleet as one [`System`] for the integrators. What a `System` says
/// of *the* robot (`position`, `target`, `gain`, `probe`, `gap`) is about
/// robot 0; the fleet's driver asks per robot ([`FleetSystem::robot_view`],
/// [`FleetSystem::probe_for`], [`FleetSystem::gap_at`]).
impl System for FleetSystem {
    type State = FleetState;

    fn initial_state(&self) -> FleetState {
        let mut y = FleetState::zeros(self.len());
        for (i, member) in self.members.iter().enumerate() {
            y.set_position(i, member.start);
        }
        y
    }

    fn position(&self, y: &FleetState) -> Vec2 {
        y.position(0)
    }

    fn target(&self) -> Vec2 {
        self.target_of(0)
    }

    fn gain(&self) -> f64 {
        self.gain_of(0)
    }

    fn potential(&self) -> Potential {
        Potential::LyapunovUnpromised
    }

    #[inline]
    fn rate(&self, t: f64, y: &FleetState) -> Result<FleetState, ObstacleId> {
        let mut rate = FleetState::zeros(self.len());
        for i in (0..self.len()).filter(|&i| !self.stopped[i]) {
            let view = self.view::<false>(t, y, i);
            if let Some(obstacle) = view.inside {
                return Err(obstacle);
            }
            rate.set_position(i, self.velocity_of(y, i, view.sum));
        }
        Ok(rate)
    }

    fn evaluate(&self, t: f64, y: &FleetState) -> Evaluation<FleetState> {
        let mut rate = FleetState::zeros(self.len());
        let mut evaluation = Evaluation {
            rate,
            law: LawValue::Paper { sum: 0.0 },
            inside: None,
            min_r: f64::INFINITY,
            nearest: None,
            zones: ZoneKey::default(),
        };
        for i in 0..self.len() {
            let view = self.robot_view(t, y, i);
            if i == 0 {
                evaluation.law = LawValue::Paper { sum: view.sum };
            }
            if self.stopped[i] {
                continue;
            }
            rate.set_position(i, self.velocity_of(y, i, view.sum));
            evaluation.inside = evaluation.inside.or(view.inside);
            if view.min_r < evaluation.min_r {
                (evaluation.min_r, evaluation.nearest) = (view.min_r, view.nearest);
            }
            // Each robot's zones under its own key, so that two robots
            // trading places in one zone still change the fingerprint.
            let own = ZoneKey {
                members: view.zones.members.rotate_left(i as u32),
                turning_right: view.zones.turning_right.rotate_left(i as u32),
            };
            evaluation.zones = walls::combined_zones(evaluation.zones, own);
        }
        evaluation.rate = rate;
        evaluation
    }

    fn max_step(&self) -> f64 {
        match self.surroundings.iter().all(|s| s.moving.is_empty()) {
            true => f64::INFINITY,
            false => moving::MAX_STEP,
        }
    }

    fn obstacles(&self) -> Vec<ObstacleId> {
        let Some(around) = self.surroundings.first() else {
            return Vec::new();
        };
        let ids = &self.static_ids;
        (0..around.field.len())
            .map(|l| ids.ellipse(l))
            .chain((0..around.walls.len()).map(|w| ids.wall(w)))
            .chain(around.moving.ids())
            .chain((0..self.len()).map(ObstacleId::Robot))
            .collect()
    }

    fn probe(&self, t: f64, y: &FleetState, obstacle: ObstacleId) -> Probe {
        self.probe_for(t, y, 0, obstacle)
    }

    /// The gap to a fixed or moving obstacle (a robot's moves: see
    /// [`FleetSystem::gap_at`]).
    fn gap(&self, t: f64, position: Vec2, obstacle: ObstacleId) -> Option<f64> {
        match obstacle {
            ObstacleId::Robot(_) => None,
            _ => self.gap_at(t, 0, position, obstacle, f64::NAN),
        }
    }
}
