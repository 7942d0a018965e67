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
//! each term through [`laws::paper`]. The circle is where robot `j` is at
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

/// The static obstacles as robots of one radius see them.
#[derive(Debug, Clone)]
struct Surroundings {
    radius: f64,
    field: ObstacleField,
    walls: WallField,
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
        let mut surroundings: Vec<Surroundings> = Vec::new();
        let mut members = Vec::new();
        for robot in scenario.fleet.iter().take(MAX_ROBOTS) {
            let radius = robot.robot.radius;
            let shared = surroundings.iter().position(|s| s.radius == radius);
            let index = shared.unwrap_or_else(|| {
                surroundings.push(Surroundings {
                    radius,
                    field: ObstacleField::new(&scenario.obstacles, radius, scenario.d_max)
                        .with_turn(Some(turn)),
                    walls: WallField::new(&scenario.walls, radius, scenario.d_max)
                        .with_turn(Some(turn)),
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
            d_max: scenario.d_max,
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

    /// What robot `i` sees at state `y`; `FULL` also finds the nearest
    /// sensing zone and the zones' fingerprint (once per step).
    #[inline(always)]
    fn view<const FULL: bool>(&self, y: &FleetState, i: usize) -> RobotView {
        let member = &self.members[i];
        let (x, e) = (y.position(i), member.target);
        let around = &self.surroundings[member.surroundings];
        let field = match FULL {
            true => around.field.accumulate_full(x, e),
            false => around.field.accumulate(x, e),
        };
        let mut view = RobotView {
            sum: field.sum,
            inside: field.inside.map(ObstacleId::Ellipse),
            min_r: field.detail.min_r,
            nearest: field.detail.nearest.map(ObstacleId::Ellipse),
            zones: field.detail.zones,
        };
        if !around.walls.is_empty() {
            let walls = around.walls.accumulate(view.sum, x, e);
            view.sum = walls.sum;
            view.inside = view.inside.or(walls.inside.map(ObstacleId::Wall));
            if walls.min_r < view.min_r {
                (view.min_r, view.nearest) = (walls.min_r, walls.nearest.map(ObstacleId::Wall));
            }
            view.zones = walls::combined_zones(view.zones, walls.zones);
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

    /// What robot `i` sees at state `y`, in full.
    pub fn robot_view(&self, y: &FleetState, i: usize) -> RobotView {
        self.view::<true>(y, i)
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

    /// The moving robot and obstacle nearest to contact at `y` (the
    /// smallest `R` among the moving robots' surroundings): which robot
    /// hit what, once a collision is located just past `y`.
    pub fn closest_contact(&self, y: &FleetState) -> Option<(usize, ObstacleId)> {
        (0..self.len())
            .filter(|&i| !self.stopped[i])
            .filter_map(|i| {
                let view = self.robot_view(y, i);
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

    /// `D − 1`, `f` and `R` of `obstacle` as robot `i` sees it at `y`.
    pub fn probe_for(&self, y: &FleetState, i: usize, obstacle: ObstacleId) -> Probe {
        let member = &self.members[i];
        let (x, e) = (y.position(i), member.target);
        let around = &self.surroundings[member.surroundings];
        match obstacle {
            ObstacleId::Ellipse(l) => around.field.probe(l, x, e),
            ObstacleId::Wall(w) => around.walls.probe(w, x, e),
            ObstacleId::Robot(j) => self.robot_probe(i, y, j),
            ObstacleId::Link | ObstacleId::MaxExtension | ObstacleId::WorkspaceDisk => Probe {
                zone: f64::INFINITY,
                side: 0.0,
                body: f64::INFINITY,
            },
        }
    }

    /// The Euclidean distance from robot `i` at `y` to `obstacle`
    /// (inflated by `r_i`; for robot `j`, the gap between the two disks).
    pub fn gap_for(&self, y: &FleetState, i: usize, obstacle: ObstacleId) -> Option<f64> {
        let member = &self.members[i];
        let x = y.position(i);
        let around = &self.surroundings[member.surroundings];
        match obstacle {
            ObstacleId::Ellipse(l) => around.field.gap(l, x),
            ObstacleId::Wall(w) => around.walls.gap(w, x),
            ObstacleId::Robot(j) => {
                let rho = member.radius + self.members[j].radius;
                Some(((x - y.position(j)).norm() - rho).max(0.0))
            }
            ObstacleId::Link | ObstacleId::MaxExtension | ObstacleId::WorkspaceDisk => None,
        }
    }

    /// The obstacles robot `i`'s zone events are about: every ellipse near
    /// its two positions, every wall, every other robot.
    pub fn obstacles_near_robot(
        &self,
        (a, b): (&FleetState, &FleetState),
        i: usize,
        out: &mut Vec<ObstacleId>,
    ) {
        let around = &self.surroundings[self.members[i].surroundings];
        around
            .field
            .for_each_near_either(a.position(i), b.position(i), |l| {
                out.push(ObstacleId::Ellipse(l))
            });
        out.extend((0..around.walls.len()).map(ObstacleId::Wall));
        out.extend((0..self.len()).filter(|&j| j != i).map(ObstacleId::Robot));
    }
}

/// The fleet as one [`System`] for the integrators. What a `System` says
/// of *the* robot (`position`, `target`, `gain`, `probe`, `gap`) is about
/// robot 0; the fleet's driver asks per robot ([`FleetSystem::robot_view`],
/// [`FleetSystem::probe_for`], [`FleetSystem::gap_for`]).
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
    fn rate(&self, _t: f64, y: &FleetState) -> Result<FleetState, ObstacleId> {
        let mut rate = FleetState::zeros(self.len());
        for i in (0..self.len()).filter(|&i| !self.stopped[i]) {
            let view = self.view::<false>(y, i);
            if let Some(obstacle) = view.inside {
                return Err(obstacle);
            }
            rate.set_position(i, self.velocity_of(y, i, view.sum));
        }
        Ok(rate)
    }

    fn evaluate(&self, _t: f64, y: &FleetState) -> Evaluation<FleetState> {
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
            let view = self.robot_view(y, i);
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

    fn obstacles(&self) -> Vec<ObstacleId> {
        let Some(around) = self.surroundings.first() else {
            return Vec::new();
        };
        (0..around.field.len())
            .map(ObstacleId::Ellipse)
            .chain((0..around.walls.len()).map(ObstacleId::Wall))
            .chain((0..self.len()).map(ObstacleId::Robot))
            .collect()
    }

    fn probe(&self, _t: f64, y: &FleetState, obstacle: ObstacleId) -> Probe {
        self.probe_for(y, 0, obstacle)
    }

    /// The gap to a static obstacle (a robot's moves: see [`FleetSystem::gap_for`]).
    fn gap(&self, _t: f64, position: Vec2, obstacle: ObstacleId) -> Option<f64> {
        match obstacle {
            ObstacleId::Robot(_) => None,
            _ => self.gap_for(
                &self.initial_state().with_position(0, position),
                0,
                obstacle,
            ),
        }
    }
}
