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
//! **Other laws** (`law apf`, `cbf`, `navigation`) steer robot `i` among
//! the same fixed and moving obstacles with every other robot `j` as one
//! more fixed ellipse of the instant: the circle of radius `ρ = r_i + r_j`
//! about `x_j`, `R_ij = ‖x_i − x_j‖²/ρ² − 1`, whose `d_max` is the
//! scenario's. The CBF filter's constraint of robot `j` carries no `∂R/∂t`:
//! it is *reciprocal* (L. Wang, A. D. Ames, M. Egerstedt, "Safety barrier
//! certificates for collisions-free multirobot systems", IEEE T-RO 33(3),
//! 2017): `R_ij = R_ji`, robot `i` keeps `∇_{x_i}R · u_i ≥ −γR` and robot
//! `j` keeps `∇_{x_j}R · u_j ≥ −γR`, so `dR/dt ≥ −2γR` and the pair stays
//! apart, without either robot knowing the other's command (which would be
//! circular: each one's `u` is the other's QP's input). A stopped robot has
//! `u_j = 0` and `−γR ≥ −2γR` still. The step check keeps
//! `R_ij(to) + B ≥ e^{−2γh} (R_ij(from) + B)` for every pair.
//!
//! A robot that has its outcome is *stopped*: its rate is zero and it stays
//! where it is, still an obstacle for the others (converged: parked at its
//! located convergence point, within the tolerance of its target;
//! collided: where it hit).
//!
//! The state is a fixed-capacity `Copy` vector ([`FleetState`], room for
//! [`MAX_ROBOTS`] robots) rather than a heap vector: the integrators take
//! `State: Copy`, and relaxing that to `Clone` would put a clone on every
//! stage of the single robot's hot path too. Beyond `MAX_ROBOTS` the
//! compiler reports `navsim::too_many_robots`.

use std::cell::{RefCell, RefMut};
use std::ops::{Add, Mul, Sub};

use super::field::{ObstacleField, Probe, ZoneKey};
use super::laws::apf::Apf;
use super::laws::cbf::{self, Cbf};
use super::laws::navigation::{self, Navigation};
use super::laws::paper as law;
use super::laws::{self as laws, Obstacles, Steering};
use super::moving::{self, MovingField};
use super::point_mass::{
    first_inside, first_inside_wall, static_part, undefined_obstacle, StaticIds,
    CBF_COLLISION_DEPTH, NEVER_NEAR,
};
use super::shape::QuadraticForm;
use super::walls::{self, WallField};
use super::{EllipseShape, Evaluation, LawValue, ObstacleId, Potential, State, System};
use crate::model::{Law, Scenario, Vec2, MAX_ROBOTS};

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
    /// Under a law other than the paper's, robot `j` as the circle of
    /// radius `radius + r_j` about the origin, by `j`.
    circles: Vec<EllipseShape>,
    /// Under a law other than the paper's, the static ellipses and then one
    /// slot per other robot: [`FleetSystem::seen_ellipses`] rewrites the
    /// slots at each stage rather than allocating the list anew.
    seen: RefCell<Vec<EllipseShape>>,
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

/// What robot `i`'s law commands at one point, as the driver reports it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RobotSteering {
    pub velocity: Vec2,
    /// The turning angle `ε`.
    pub epsilon: f64,
    /// The law's value: the audit's potential and `dL/dt` come from it.
    pub law: LawValue,
}

/// Fingerprint ids of robots start here, above the walls'.
const ROBOT_KEY_BASE: u64 = 3 << 61;

/// A law other than the paper's, as every robot of the fleet runs it.
#[derive(Debug, Clone)]
enum OtherLaw {
    Apf(Apf),
    Cbf(Cbf),
    Navigation(Navigation, navigation::Workspace),
}

/// What robot `i`'s law commands at one point: its velocity, the law's
/// value, and the obstacle the law says it is inside.
#[derive(Debug, Clone, Copy)]
struct Command {
    velocity: Vec2,
    law: LawValue,
    inside: Option<ObstacleId>,
}

impl Command {
    /// A law other than the paper's where a moving obstacle's geometry is
    /// undefined: NaN, a numerical error, as for the single robot.
    const UNDEFINED: Command = Command {
        velocity: Steering::UNDEFINED.velocity,
        law: LawValue::Other {
            velocity: Steering::UNDEFINED.velocity,
            potential: Steering::UNDEFINED.potential,
        },
        inside: None,
    };
}

/// The fleet under the scenario's law.
#[derive(Debug, Clone)]
pub struct FleetSystem {
    members: Vec<Member>,
    /// `None` for the paper's law, which sums `S_i` in [`FleetSystem::view`].
    other_law: Option<OtherLaw>,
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
        let (turn, other_law) = match scenario.law {
            Law::Paper { turn } => (Some(turn), None),
            Law::Apf { eta, rho0 } => (None, Some(OtherLaw::Apf(Apf { eta, rho0 }))),
            Law::Cbf { gamma } => (None, Some(OtherLaw::Cbf(Cbf { gamma }))),
            Law::Navigation { kappa } => {
                let world = &scenario.workspace;
                let workspace = navigation::Workspace::from_rectangle(world.min, world.max);
                (
                    None,
                    Some(OtherLaw::Navigation(Navigation { kappa }, workspace)),
                )
            }
        };
        let (statics, static_ids) = static_part(scenario);
        let (obstacles, static_walls) = match &statics {
            Some((obstacles, walls)) => (&obstacles[..], &walls[..]),
            None => (&scenario.obstacles[..], &scenario.walls[..]),
        };
        let d_max = scenario.d_max;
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
                    circles: Vec::new(),
                    seen: RefCell::default(),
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
        if other_law.is_some() {
            for around in &mut surroundings {
                around.prepare_seen(&members, d_max);
            }
        }
        FleetSystem {
            members,
            other_law,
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

    /// The ellipses robot `i` at state `y` sees under a law other than the
    /// paper's: its fixed ones, then robot `j` (in increasing order,
    /// skipping `i`) as the circle of radius `r_i + r_j` about `x_j`,
    /// written into its surroundings' reused list.
    fn seen_ellipses(&self, y: &FleetState, i: usize) -> RefMut<'_, Vec<EllipseShape>> {
        let around = &self.surroundings[self.members[i].surroundings];
        let mut seen = around.seen.borrow_mut();
        let others = (0..self.len()).filter(|&j| j != i);
        for (slot, j) in seen[around.field.len()..].iter_mut().zip(others) {
            *slot = EllipseShape {
                center: y.position(j),
                ..around.circles[j]
            };
        }
        seen
    }

    /// Robot `i`'s obstacles at time `t` with `ellipses` for its fixed ones.
    fn obstacles_of<'a>(&'a self, i: usize, ellipses: &'a [EllipseShape], t: f64) -> Obstacles<'a> {
        let around = &self.surroundings[self.members[i].surroundings];
        Obstacles {
            ellipses,
            walls: around.walls.shapes(),
            moving: (!around.moving.is_empty()).then_some((&around.moving, t)),
        }
    }

    /// The obstacle at index `l` of robot `i`'s [`seen_ellipses`](Self::seen_ellipses).
    fn seen_ellipse_id(&self, i: usize, l: usize) -> ObstacleId {
        let around = &self.surroundings[self.members[i].surroundings];
        match l.checked_sub(around.field.len()) {
            None => self.static_ids.ellipse(l),
            Some(k) if k < i => ObstacleId::Robot(k),
            Some(k) => ObstacleId::Robot(k + 1),
        }
    }

    /// Robot `i`'s command under `other` at state `y` and time `t`, or the
    /// obstacle it is inside (for the CBF filter, whose field is defined
    /// inside obstacles, the one it breached by [`CBF_COLLISION_DEPTH`]).
    fn steer(&self, other: &OtherLaw, t: f64, y: &FleetState, i: usize) -> Command {
        let member = &self.members[i];
        let around = &self.surroundings[member.surroundings];
        let (x, e, gain) = (y.position(i), member.target, member.gain);
        let ellipses = self.seen_ellipses(y, i);
        let obstacles = self.obstacles_of(i, &ellipses, t);
        let steering = match other {
            OtherLaw::Apf(apf) => self.apf(apf, &obstacles, i, x, e, gain),
            OtherLaw::Cbf(cbf) => Ok(cbf.steer(x, e, gain, &obstacles)),
            OtherLaw::Navigation(navigation, world) => {
                let counts = (ellipses.len(), obstacles.walls.len());
                let ellipse = |l| self.seen_ellipse_id(i, l);
                let wall = |w| self.static_ids.wall(w);
                navigation
                    .steer(x, e, gain, world, &obstacles)
                    .map_err(|undefined| {
                        undefined_obstacle(undefined, counts, ellipse, wall, &around.moving)
                    })
            }
        };
        let inside = match other {
            OtherLaw::Cbf(_) => self.cbf_collision(&obstacles, i, x, t),
            _ => steering.err(),
        };
        let steering = steering.unwrap_or(Steering {
            velocity: Vec2::zeros(),
            potential: f64::NAN,
        });
        Command {
            velocity: steering.velocity,
            law: LawValue::Other {
                velocity: steering.velocity,
                potential: steering.potential,
            },
            inside,
        }
    }

    /// Khatib's field at `x` among `obstacles` (robot `i`'s), or the
    /// obstacle `x` is inside, where the field is undefined.
    fn apf(
        &self,
        apf: &Apf,
        obstacles: &Obstacles,
        i: usize,
        x: Vec2,
        e: Vec2,
        gain: f64,
    ) -> Result<Steering, ObstacleId> {
        if let Some(l) = first_inside(obstacles.ellipses, x, 0.0) {
            return Err(self.seen_ellipse_id(i, l));
        }
        if let Some(w) = first_inside_wall(obstacles.walls, x, 0.0) {
            return Err(self.static_ids.wall(w));
        }
        let mut steering = apf.steer(x, e, gain, obstacles.ellipses, obstacles.walls);
        if let Some((moving, t)) = obstacles.moving {
            if let Some(id) = moving.first_inside(t, x, 0.0) {
                return Err(id);
            }
            apf.add_repulsions(&mut steering, x, moving.ellipses_at(t), moving.walls_at(t));
        }
        Ok(steering)
    }

    /// The obstacle of `obstacles` (robot `i`'s at `x` and time `t`) the
    /// CBF filter has breached: `R ≤ −`[`CBF_COLLISION_DEPTH`].
    fn cbf_collision(
        &self,
        obstacles: &Obstacles,
        i: usize,
        x: Vec2,
        t: f64,
    ) -> Option<ObstacleId> {
        let depth = -CBF_COLLISION_DEPTH;
        first_inside(obstacles.ellipses, x, depth)
            .map(|l| self.seen_ellipse_id(i, l))
            .or_else(|| {
                first_inside_wall(obstacles.walls, x, depth).map(|w| self.static_ids.wall(w))
            })
            .or_else(|| {
                obstacles
                    .moving
                    .and_then(|(moving, _)| moving.first_inside(t, x, depth))
            })
    }

    /// Whether some moving obstacle's geometry is undefined at time `t`
    /// ([`MovingField::undefined_at`]; every robot's surroundings move alike).
    fn motion_undefined_at(&self, t: f64) -> bool {
        let moving = self.surroundings.first().map(|around| &around.moving);
        moving.is_some_and(|moving| !moving.is_empty() && moving.undefined_at(t))
    }

    /// Robot `i`'s command at state `y` and time `t`, where it sees `view`.
    fn command(&self, t: f64, y: &FleetState, i: usize, view: &RobotView) -> Command {
        match &self.other_law {
            None => Command {
                velocity: self.velocity_of(y, i, view.sum),
                law: LawValue::Paper { sum: view.sum },
                inside: view.inside,
            },
            Some(_) if self.stopped[i] => Command {
                velocity: Vec2::zeros(),
                ..self.command_of_law(t, y, i)
            },
            Some(_) => self.command_of_law(t, y, i),
        }
    }

    fn command_of_law(&self, t: f64, y: &FleetState, i: usize) -> Command {
        let other = self
            .other_law
            .as_ref()
            .expect("a law other than the paper's");
        self.steer(other, t, y, i)
    }

    /// Robot `i`'s command at state `y` and time `t`, where it sees `view`:
    /// its velocity (zero once it is stopped), its turning angle `ε` (the
    /// paper's (5) for its law) and the law's value there.
    pub fn steering_of(&self, t: f64, y: &FleetState, i: usize, view: &RobotView) -> RobotSteering {
        let command = self.command(t, y, i, view);
        let velocity = command.velocity;
        let epsilon = match self.other_law {
            None => law::turning_angle(view.sum),
            Some(_) => laws::turning_angle(self.members[i].target - y.position(i), velocity),
        };
        RobotSteering {
            velocity,
            epsilon,
            law: command.law,
        }
    }

    /// The moving robot nearest to leaving the navigation law's world disk
    /// at `y` (the smallest `β_0`), under that law: the one a blocked step
    /// that left the disk took out.
    pub fn nearest_to_world_edge(&self, y: &FleetState) -> Option<usize> {
        let Some(OtherLaw::Navigation(_, world)) = &self.other_law else {
            return None;
        };
        let beta_0 = |i: usize| world.value(y.position(i));
        (0..self.len())
            .filter(|&i| !self.stopped[i])
            .min_by(|&a, &b| beta_0(a).total_cmp(&beta_0(b)))
    }

    /// What robot `i` sees at state `y` and time `t`, in full.
    pub fn robot_view(&self, t: f64, y: &FleetState, i: usize) -> RobotView {
        self.view::<true>(t, y, i)
    }

    /// Robot `i`'s velocity `u_i` for the sum `sum` at state `y` (zero once
    /// it is stopped).
    fn velocity_of(&self, y: &FleetState, i: usize, sum: f64) -> Vec2 {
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

    /// The moving robot nearest to `obstacle` at `y` and time `t` (the
    /// smallest `R`), other than the obstacle itself: which robot met it,
    /// when a collision located just past `y` finds no robot in a sensing
    /// zone (a stage of a long step went in, not the state).
    pub fn nearest_to(&self, t: f64, y: &FleetState, obstacle: ObstacleId) -> Option<usize> {
        (0..self.len())
            .filter(|&i| !self.stopped[i] && obstacle != ObstacleId::Robot(i))
            .map(|i| (self.probe_for(t, y, i, obstacle).body, i))
            .filter(|(r, _)| r.is_finite())
            .min_by(|a, b| a.0.total_cmp(&b.0))
            .map(|(_, i)| i)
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

impl Surroundings {
    /// The robots' circles as these robots see them, and room for all but
    /// one of them after the static ellipses.
    fn prepare_seen(&mut self, members: &[Member], d_max: f64) {
        self.circles = members
            .iter()
            .map(|member| {
                let rho = self.radius + member.radius;
                EllipseShape {
                    center: Vec2::zeros(),
                    semi_axes: Vec2::new(rho, rho),
                    angle: 0.0,
                    d_max,
                    body: QuadraticForm::ellipse(rho, rho, 0.0),
                }
            })
            .collect();
        let seen = self.seen.get_mut();
        seen.extend_from_slice(self.field.shapes());
        seen.extend(self.circles.iter().skip(1));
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

    /// The function each robot's audit watches, for every robot alike:
    /// `L` under the paper's law and the CBF filter, APF's `U` and the
    /// navigation function `φ` under theirs, which rise when another robot
    /// closes in (each robot is a moving obstacle for the others).
    fn potential(&self) -> Potential {
        match self.other_law {
            None | Some(OtherLaw::Cbf(_)) => Potential::LyapunovUnpromised,
            Some(OtherLaw::Apf(_)) => Potential::ApfPotentialMovingObstacles,
            Some(OtherLaw::Navigation(..)) => Potential::NavigationFunctionMovingObstacles,
        }
    }

    #[inline]
    fn rate(&self, t: f64, y: &FleetState) -> Result<FleetState, ObstacleId> {
        let mut rate = FleetState::zeros(self.len());
        if let Some(other) = &self.other_law {
            for i in (0..self.len()).filter(|&i| !self.stopped[i]) {
                let command = self.steer(other, t, y, i);
                match (other, command.inside) {
                    (OtherLaw::Cbf(_), _) | (_, None) => rate.set_position(i, command.velocity),
                    (_, Some(obstacle)) => return Err(obstacle),
                }
            }
            return Ok(rate);
        }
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
        // From no robot near anything, each robot's view folded in below.
        let mut evaluation = Evaluation::paper_outside_zones(rate);
        // Once per step, at its end, as for the single robot: a geometry a
        // motion leaves undefined there ends the run at the step that
        // reached it (the paper's sum turns NaN by itself).
        let undefined = self.other_law.is_some() && self.motion_undefined_at(t);
        for i in 0..self.len() {
            let view = self.robot_view(t, y, i);
            let command = match undefined && !self.stopped[i] {
                true => Command::UNDEFINED,
                false => self.command(t, y, i, &view),
            };
            if i == 0 {
                evaluation.law = command.law;
            }
            if self.stopped[i] {
                continue;
            }
            rate.set_position(i, command.velocity);
            evaluation.inside = evaluation.inside.or(command.inside);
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

    /// The CBF filter's step check (the module's doc): every moving
    /// robot's fixed and moving barriers as the single robot's, and every
    /// pair's `R_ij` with the decay `e^{−2γh}` of the reciprocal split.
    fn keeps_promise(&self, t: f64, from: &FleetState, to: &FleetState, h: f64) -> bool {
        let Some(OtherLaw::Cbf(filter)) = &self.other_law else {
            return true;
        };
        let moving = || (0..self.len()).filter(|&i| !self.stopped[i]);
        let own = moving().all(|i| {
            let around = &self.surroundings[self.members[i].surroundings];
            let obstacles = self.obstacles_of(i, around.field.shapes(), t);
            filter.keeps_barriers(&obstacles, from.position(i), to.position(i), h)
        });
        let decay = (-2.0 * filter.gamma * h).exp();
        let margin = cbf::STEP_MARGIN;
        own && moving().all(|i| {
            (0..self.len()).filter(|&j| j != i).all(|j| {
                let before = self.robot_probe(i, from, j).body;
                let after = self.robot_probe(i, to, j).body;
                after + margin >= decay * (before + margin)
            })
        })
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
