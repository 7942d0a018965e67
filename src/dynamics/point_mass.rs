//! The point-mass robot of Section II, `ẋ = u`, under the law of Section V,
//! eq. (1)–(5), or under one of the other laws of [`super::laws`].

use nalgebra::Vector2;

use super::field::{ObstacleField, Probe};
use super::laws::apf::Apf;
use super::laws::cbf::Cbf;
use super::laws::navigation::{self, Navigation};
use super::laws::paper as law;
use super::laws::{Obstacles, Steering};
use super::moving::MovingField;
use super::walls::{self, TermSum, WallField, WallShape};
use super::EllipseShape;
use super::{Evaluation, LawValue, ObstacleId, Potential, System};
use crate::model::{Law, Obstacle, PointMass, Scenario, Vec2, Wall};

/// System (1): `ẋ = u1, ẏ = u2` with `u` from (4) or another law; the
/// state is `(x, y)`. `PAPER_LAW` says the law is the paper's in the type
/// itself ([`PointMassSystem::paper_law`]), so the step loop never tests it.
#[derive(Debug, Clone)]
pub struct PointMassSystem<const PAPER_LAW: bool = false> {
    start: Vec2,
    target: Vec2,
    gain: f64,
    field: ObstacleField,
    /// The walls, summed after the ellipses by every law.
    walls: WallField,
    /// The moving ellipses and walls, after the static ones in every law.
    moving: MovingField,
    /// Each static ellipse's and wall's index in the scenario, when some
    /// obstacle moves (the static fields then hold the others only); empty
    /// when nothing moves and the indices are the scenario's.
    static_ids: StaticIds,
    /// Neither walls nor moving obstacles: the law sums the ellipses only.
    ellipses_only: bool,
    /// `None` for the paper's law, which reads its sum `S` from the field
    /// (the field also applies its turn rule).
    other_law: Option<OtherLaw>,
}

/// The scenario's indices of the static fields' ellipses and walls.
#[derive(Debug, Clone, Default)]
pub(super) struct StaticIds {
    ellipses: Vec<usize>,
    walls: Vec<usize>,
}

impl StaticIds {
    /// The scenario's index of static ellipse `l` (itself when nothing moves).
    pub(super) fn ellipse(&self, l: usize) -> ObstacleId {
        ObstacleId::Ellipse(self.ellipses.get(l).copied().unwrap_or(l))
    }

    pub(super) fn wall(&self, w: usize) -> ObstacleId {
        ObstacleId::Wall(self.walls.get(w).copied().unwrap_or(w))
    }

    /// The static fields' index of `id`, `None` when it moves.
    pub(super) fn local(&self, id: ObstacleId, moving: &MovingField) -> Option<ObstacleId> {
        if moving.is_empty() {
            return Some(id);
        }
        let find = |ids: &[usize], i: usize| ids.binary_search(&i).ok();
        match id {
            ObstacleId::Ellipse(l) => find(&self.ellipses, l).map(ObstacleId::Ellipse),
            ObstacleId::Wall(w) => find(&self.walls, w).map(ObstacleId::Wall),
            other => Some(other),
        }
    }
}

/// A law other than the paper's, with what it precomputes; these take the
/// obstacles' shapes from the field.
#[derive(Debug, Clone)]
enum OtherLaw {
    /// With, per obstacle, `(a_max + ρ0_l)²`: beyond that distance from its
    /// centre no point is within `ρ0_l` of the ellipse, so it cannot repel.
    Apf(Apf, Vec<f64>),
    Cbf(Cbf),
    Navigation(Navigation, navigation::Workspace),
}

/// How deep into an obstacle the CBF filter may be at a step's end before it
/// counts as a collision. Its field is defined inside obstacles and, sliding
/// along a boundary, `R_l` shrinks like `e^{−γt}` until only the
/// integrator's error is left (about −1e-12 at `dt = 0.01`); anything
/// beyond this is a real breach. Stages are not checked.
pub(super) const CBF_COLLISION_DEPTH: f64 = 1e-9;

impl PointMassSystem {
    pub fn new(robot: &PointMass, scenario: &Scenario) -> Self {
        let target = scenario.target.center;
        let turn = match scenario.law {
            Law::Paper { turn } => Some(turn),
            Law::Apf { .. } | Law::Cbf { .. } | Law::Navigation { .. } => None,
        };
        let (statics, static_ids) = static_part(scenario);
        let (obstacles, walls) = match &statics {
            Some((obstacles, walls)) => (&obstacles[..], &walls[..]),
            None => (&scenario.obstacles[..], &scenario.walls[..]),
        };
        let field = ObstacleField::new(obstacles, robot.radius, scenario.d_max).with_turn(turn);
        let walls = WallField::new(walls, robot.radius, scenario.d_max).with_turn(turn);
        let moving = MovingField::new(
            &scenario.obstacles,
            &scenario.walls,
            robot.radius,
            scenario.d_max,
        )
        .with_turn(turn);
        let other_law = match scenario.law {
            Law::Paper { .. } => None,
            Law::Apf { eta, rho0 } => {
                let apf = Apf { eta, rho0 };
                let reach = field
                    .shapes()
                    .iter()
                    .map(|shape| (shape.semi_axes.max() + apf.influence(shape)).powi(2))
                    .collect();
                Some(OtherLaw::Apf(apf, reach))
            }
            Law::Cbf { gamma } => Some(OtherLaw::Cbf(Cbf { gamma })),
            Law::Navigation { kappa } => Some(OtherLaw::Navigation(
                Navigation { kappa },
                navigation::Workspace::from_rectangle(
                    scenario.workspace.min,
                    scenario.workspace.max,
                ),
            )),
        };
        PointMassSystem {
            start: robot.start,
            target,
            gain: law::speed_gain(robot.speed, robot.start, target),
            field,
            ellipses_only: walls.is_empty() && moving.is_empty(),
            walls,
            moving,
            static_ids,
            other_law,
        }
    }

    /// The same system with its law chosen in its type: the paper's law
    /// becomes a `PointMassSystem<true>`, whose `rate` and `evaluate` hold
    /// no test of the law at all, so the law choice costs the paper's law
    /// nothing in the step loop (the solver dispatches once per run).
    pub fn with_law_chosen(self) -> ChosenLaw {
        if self.other_law.is_some() {
            return ChosenLaw::Other(self);
        }
        ChosenLaw::Paper(PointMassSystem {
            start: self.start,
            target: self.target,
            gain: self.gain,
            field: self.field,
            walls: self.walls,
            moving: self.moving,
            static_ids: self.static_ids,
            ellipses_only: self.ellipses_only,
            other_law: None,
        })
    }
}

/// A point-mass system whose law is fixed in its type, or any other law.
#[derive(Debug, Clone)]
pub enum ChosenLaw {
    Paper(PointMassSystem<true>),
    Other(PointMassSystem),
}

impl<const PAPER_LAW: bool> PointMassSystem<PAPER_LAW> {
    /// Every obstacle as the other laws see it at time `t`.
    fn obstacles_at(&self, t: f64) -> Obstacles<'_> {
        Obstacles {
            ellipses: self.field.shapes(),
            walls: self.walls.shapes(),
            moving: (!self.moving.is_empty()).then_some((&self.moving, t)),
        }
    }

    /// The command of `other` at `x` and time `t`, or the obstacle `x` is
    /// inside (for the CBF filter, whose field is defined inside obstacles,
    /// never: its collisions are judged at step ends).
    fn steer(&self, other: &OtherLaw, t: f64, x: Vec2) -> Result<Steering, ObstacleId> {
        let (e, gain, obstacles) = (self.target, self.gain, self.obstacles_at(t));
        let ids = &self.static_ids;
        match other {
            OtherLaw::Apf(apf, reach) => {
                let candidates = || {
                    obstacles
                        .ellipses
                        .iter()
                        .zip(reach)
                        .enumerate()
                        .filter(move |(_, (shape, &r2))| (x - shape.center).norm_squared() < r2)
                };
                if let Some((l, _)) =
                    candidates().find(|(_, (shape, _))| shape.body_value(x) <= 0.0)
                {
                    return Err(ids.ellipse(l));
                }
                if let Some(w) = first_inside_wall(obstacles.walls, x, 0.0) {
                    return Err(ids.wall(w));
                }
                let ellipses = candidates().map(|(_, (shape, _))| shape);
                let steering = apf.steer(x, e, gain, ellipses, obstacles.walls);
                match self.moving.is_empty() {
                    true => Ok(steering),
                    false => self.apf_among_moving(apf, steering, t, x),
                }
            }
            OtherLaw::Cbf(cbf) => Ok(cbf.steer(x, e, gain, &obstacles)),
            OtherLaw::Navigation(navigation, world) => navigation
                .steer(x, e, gain, world, &obstacles)
                .map_err(|undefined| self.undefined_at(undefined)),
        }
    }

    /// `steering` of the fixed obstacles with the repulsions of the moving
    /// ones at time `t` added, or the moving obstacle `x` is inside. Out of
    /// line, so that the fixed obstacles' loop stays as it was inlined.
    #[inline(never)]
    fn apf_among_moving(
        &self,
        apf: &Apf,
        mut steering: Steering,
        t: f64,
        x: Vec2,
    ) -> Result<Steering, ObstacleId> {
        let moving = &self.moving;
        if let Some(id) = moving.first_inside(t, x, 0.0) {
            return Err(id);
        }
        apf.add_repulsions(&mut steering, x, moving.ellipses_at(t), moving.walls_at(t));
        Ok(steering)
    }

    /// The obstacle the navigation function is undefined in, from its
    /// index among the ellipses or the walls (the static ones, then the
    /// moving ones).
    fn undefined_at(&self, undefined: navigation::Undefined) -> ObstacleId {
        let ids = &self.static_ids;
        let counts = (self.field.len(), self.walls.len());
        let ellipse = |l| ids.ellipse(l);
        undefined_obstacle(undefined, counts, ellipse, |w| ids.wall(w), &self.moving)
    }

    /// The full evaluation under a law other than the paper's at time `t`:
    /// its command and potential, with the fields' sensing-zone facts for
    /// events and clearance.
    fn evaluate_other(&self, other: &OtherLaw, t: f64, x: Vec2) -> Evaluation<Vec2> {
        let field = self.field.accumulate_full(x, self.target);
        // Once per step, at its end: a geometry undefined there ends the
        // run at the step that reached it, as the paper's NaN sum does.
        let undefined = !self.moving.is_empty() && self.moving.undefined_at(t);
        let steered = match undefined {
            true => Ok(Steering::UNDEFINED),
            false => self.steer(other, t, x),
        };
        let (steering, inside) = match steered {
            Ok(steering) => (steering, None),
            Err(id) => (
                Steering {
                    velocity: Vec2::zeros(),
                    potential: f64::NAN,
                },
                Some(id),
            ),
        };
        let inside = match other {
            OtherLaw::Cbf(_) => self.cbf_collision(t, x),
            _ => inside,
        };
        let ids = &self.static_ids;
        let mut evaluation = Evaluation {
            rate: steering.velocity,
            law: LawValue::Other {
                velocity: steering.velocity,
                potential: steering.potential,
            },
            inside,
            min_r: field.detail.min_r,
            nearest: field.detail.nearest.map(|l| ids.ellipse(l)),
            zones: field.detail.zones,
        };
        // The walls' and moving obstacles' sums of the paper's terms are
        // not this law's, nor is their collision rule the CBF filter's:
        // only their nearest obstacle and sensing zones are kept.
        if !self.walls.is_empty() {
            evaluation = with_sensing(evaluation, &self.wall_terms(0.0, x));
        }
        if !self.moving.is_empty() {
            let moving = self.moving.accumulate(t, 0.0, x, self.target);
            evaluation = with_sensing(evaluation, &moving);
        }
        evaluation
    }

    /// The walls' terms continuing `sum` at `x`, named by scenario index.
    fn wall_terms(&self, sum: f64, x: Vec2) -> TermSum<ObstacleId> {
        named_wall_terms(&self.walls, &self.static_ids, sum, x, self.target)
    }

    /// The obstacle the CBF filter has breached at `x` and time `t`: `R ≤ −`
    /// [`CBF_COLLISION_DEPTH`], static ellipses, static walls, then the
    /// moving obstacles.
    fn cbf_collision(&self, t: f64, x: Vec2) -> Option<ObstacleId> {
        let (depth, ids) = (-CBF_COLLISION_DEPTH, &self.static_ids);
        first_inside(self.field.shapes(), x, depth)
            .map(|l| ids.ellipse(l))
            .or_else(|| first_inside_wall(self.walls.shapes(), x, depth).map(|w| ids.wall(w)))
            // Tested for emptiness here, so that a field where nothing
            // moves pays no call (39 instructions a step: docs/performance.md).
            .or_else(|| match self.moving.is_empty() {
                true => None,
                false => self.moving.first_inside(t, x, depth),
            })
    }

    /// The same system summing over every obstacle at every evaluation: the
    /// reference its spatial index is tested against.
    pub fn without_index(self) -> Self {
        PointMassSystem {
            field: self.field.without_index(),
            moving: self.moving.without_index(),
            walls: self.walls.without_index(),
            ..self
        }
    }

    /// The same system scanning every obstacle even in free space: the
    /// reference the field's free-space skip is tested against.
    pub fn without_free_space_skip(self) -> Self {
        PointMassSystem {
            field: self.field.without_free_space_skip(),
            ..self
        }
    }
}

impl<const PAPER_LAW: bool> System for PointMassSystem<PAPER_LAW> {
    type State = Vector2<f64>;

    fn initial_state(&self) -> Vec2 {
        self.start
    }

    fn position(&self, y: &Vec2) -> Vec2 {
        *y
    }

    fn target(&self) -> Vec2 {
        self.target
    }

    fn gain(&self) -> f64 {
        self.gain
    }

    fn potential(&self) -> Potential {
        let fixed = self.moving.is_empty();
        match (&self.other_law, fixed) {
            (None, true) => Potential::Lyapunov,
            (None, false) => Potential::LyapunovMovingObstacles,
            (Some(OtherLaw::Apf(..)), true) => Potential::ApfPotential,
            (Some(OtherLaw::Apf(..)), false) => Potential::ApfPotentialMovingObstacles,
            (Some(OtherLaw::Cbf(_)), _) => Potential::LyapunovUnpromised,
            (Some(OtherLaw::Navigation(..)), true) => Potential::NavigationFunction,
            (Some(OtherLaw::Navigation(..)), false) => Potential::NavigationFunctionMovingObstacles,
        }
    }

    #[inline(always)]
    fn rate(&self, t: f64, y: &Vec2) -> Result<Vec2, ObstacleId> {
        if let (false, Some(other)) = (PAPER_LAW, &self.other_law) {
            return self.steer(other, t, *y).map(|steering| steering.velocity);
        }
        if self.in_free_space(y) {
            return Ok(law::velocity_outside_zones(*y, self.target, self.gain));
        }
        let field = self.field.accumulate(*y, self.target);
        match field.inside {
            Some(l) => Err(self.static_ids.ellipse(l)),
            None if self.ellipses_only => Ok(law::velocity(*y, self.target, self.gain, field.sum)),
            None => self.rate_beyond_ellipses(t, *y, field.sum),
        }
    }

    #[inline(always)]
    fn evaluate(&self, t: f64, y: &Vec2) -> Evaluation<Vec2> {
        if let (false, Some(other)) = (PAPER_LAW, &self.other_law) {
            return self.evaluate_other(other, t, *y);
        }
        if self.in_free_space(y) {
            let rate = law::velocity_outside_zones(*y, self.target, self.gain);
            return Evaluation::paper_outside_zones(rate);
        }
        let mut evaluation = self.paper_among_ellipses(y);
        if !self.ellipses_only {
            self.complete_beyond_ellipses(t, *y, &mut evaluation);
        }
        evaluation
    }

    #[inline(always)]
    fn keeps_promise(&self, t: f64, from: &Vec2, to: &Vec2, h: f64) -> bool {
        if PAPER_LAW {
            return true;
        }
        match &self.other_law {
            Some(OtherLaw::Cbf(cbf)) => cbf.keeps_barriers(&self.obstacles_at(t), *from, *to, h),
            _ => true,
        }
    }

    fn max_step(&self) -> f64 {
        match self.moving.is_empty() {
            true => f64::INFINITY,
            false => super::moving::MAX_STEP,
        }
    }

    fn obstacles(&self) -> Vec<ObstacleId> {
        let ids = &self.static_ids;
        let walls = (0..self.walls.len()).map(|w| ids.wall(w));
        (0..self.field.len())
            .map(|l| ids.ellipse(l))
            .chain(walls)
            .chain(self.moving.ids())
            .collect()
    }

    fn obstacles_near(&self, t: f64, h: f64, a: &Vec2, b: &Vec2, out: &mut Vec<ObstacleId>) {
        let ids = &self.static_ids;
        self.field
            .for_each_near_either(*a, *b, |l| out.push(ids.ellipse(l)));
        self.walls
            .for_each_near_either(*a, *b, |w| out.push(ids.wall(w)));
        if !self.moving.is_empty() {
            let moving = &self.moving;
            moving.for_each_near(t, t + h, *a, *b, &mut |k| out.push(moving.id(k)));
        }
    }

    fn probe(&self, t: f64, y: &Vec2, obstacle: ObstacleId) -> Probe {
        let Some(local) = self.static_ids.local(obstacle, &self.moving) else {
            let probe = self.moving.probe(t, obstacle, *y, self.target);
            return probe.unwrap_or(NEVER_NEAR);
        };
        match local {
            ObstacleId::Ellipse(l) => self.field.probe(l, *y, self.target),
            ObstacleId::Wall(w) => self.walls.probe(w, *y, self.target),
            // A point mass alone has no artificial obstacles nor other
            // robots: never near one.
            ObstacleId::Link
            | ObstacleId::MaxExtension
            | ObstacleId::WorkspaceDisk
            | ObstacleId::Robot(_) => NEVER_NEAR,
        }
    }

    fn gap(&self, t: f64, position: Vec2, obstacle: ObstacleId) -> Option<f64> {
        let Some(local) = self.static_ids.local(obstacle, &self.moving) else {
            return self.moving.gap(t, obstacle, position);
        };
        match local {
            ObstacleId::Ellipse(l) => self.field.gap(l, position),
            ObstacleId::Wall(w) => self.walls.gap(w, position),
            ObstacleId::Link
            | ObstacleId::MaxExtension
            | ObstacleId::WorkspaceDisk
            | ObstacleId::Robot(_) => None,
        }
    }
}

/// The probe of an obstacle the robot can never be near (a point mass has
/// no artificial obstacles).
pub(super) const NEVER_NEAR: Probe = Probe {
    zone: f64::INFINITY,
    side: 0.0,
    body: f64::INFINITY,
};

impl<const PAPER_LAW: bool> PointMassSystem<PAPER_LAW> {
    /// Whether `y` is in the field's free space, where no sensing zone of
    /// any obstacle holds it (walls and moving obstacles have no free-space
    /// skip, so only fields of static ellipses have one): nearly every
    /// evaluation of a run, which then needs no sum.
    #[inline(always)]
    fn in_free_space(&self, y: &Vec2) -> bool {
        self.ellipses_only && self.field.in_free_space(*y)
    }

    /// The paper's evaluation at `y` of the static ellipses alone.
    #[inline(always)]
    fn paper_among_ellipses(&self, y: &Vec2) -> Evaluation<Vec2> {
        let field = self.field.accumulate_full(*y, self.target);
        let ids = &self.static_ids;
        Evaluation {
            rate: law::velocity(*y, self.target, self.gain, field.sum),
            law: LawValue::Paper { sum: field.sum },
            inside: field.inside.map(|l| ids.ellipse(l)),
            min_r: field.detail.min_r,
            nearest: field.detail.nearest.map(|l| ids.ellipse(l)),
            zones: field.detail.zones,
        }
    }

    /// The rate at `x` and time `t` once the static ellipses gave `sum`:
    /// the walls' terms, then the moving obstacles'.
    fn rate_beyond_ellipses(&self, t: f64, x: Vec2, sum: f64) -> Result<Vec2, ObstacleId> {
        let walls = self.walls.accumulate(sum, x, self.target);
        if let Some(w) = walls.inside {
            return Err(self.static_ids.wall(w));
        }
        let mut sum = walls.sum;
        if !self.moving.is_empty() {
            let moving = self.moving.accumulate(t, sum, x, self.target);
            if let Some(id) = moving.inside {
                return Err(id);
            }
            sum = moving.sum;
        }
        Ok(law::velocity(x, self.target, self.gain, sum))
    }

    /// Completes the paper's `evaluation` of the static ellipses at `x` and
    /// time `t` with the walls' and the moving obstacles' terms, collisions
    /// and sensing zones.
    #[inline(never)]
    fn complete_beyond_ellipses(&self, t: f64, x: Vec2, evaluation: &mut Evaluation<Vec2>) {
        *evaluation = self.beyond_ellipses(t, x, *evaluation);
    }

    /// The paper's `evaluation` of the static ellipses at `x` and time `t`,
    /// completed with the walls' and the moving obstacles' terms,
    /// collisions and sensing zones.
    fn beyond_ellipses(&self, t: f64, x: Vec2, evaluation: Evaluation<Vec2>) -> Evaluation<Vec2> {
        // The other laws complete their evaluation in `evaluate_other`,
        // so only the paper's sum comes here.
        let LawValue::Paper { sum } = evaluation.law else {
            return evaluation;
        };
        let walls = self.wall_terms(sum, x);
        let evaluation = completed(x, self, evaluation, walls);
        if self.moving.is_empty() {
            return evaluation;
        }
        let moving = self.moving.accumulate(t, walls.sum, x, self.target);
        completed(x, self, evaluation, moving)
    }
}

/// `evaluation` with the terms of `more` (whose sum continues its own).
fn completed<const PAPER_LAW: bool>(
    x: Vec2,
    system: &PointMassSystem<PAPER_LAW>,
    evaluation: Evaluation<Vec2>,
    more: TermSum<ObstacleId>,
) -> Evaluation<Vec2> {
    Evaluation {
        rate: law::velocity(x, system.target, system.gain, more.sum),
        law: LawValue::Paper { sum: more.sum },
        inside: evaluation.inside.or(more.inside),
        ..with_sensing(evaluation, &more)
    }
}

/// `evaluation` with the nearest obstacle and the sensing zones of `more`
/// added (the earlier one first on a tie).
pub(super) fn with_sensing(
    evaluation: Evaluation<Vec2>,
    more: &TermSum<ObstacleId>,
) -> Evaluation<Vec2> {
    let nearer = more.min_r < evaluation.min_r;
    Evaluation {
        min_r: evaluation.min_r.min(more.min_r),
        nearest: match nearer {
            true => more.nearest,
            false => evaluation.nearest,
        },
        zones: walls::combined_zones(evaluation.zones, more.zones),
        ..evaluation
    }
}

/// The terms of `walls` continuing `sum` at `x` for target `e`, named by
/// their scenario index through `ids`.
pub(super) fn named_wall_terms(
    walls: &WallField,
    ids: &StaticIds,
    sum: f64,
    x: Vec2,
    e: Vec2,
) -> TermSum<ObstacleId> {
    let terms = walls.accumulate(sum, x, e);
    TermSum {
        sum: terms.sum,
        inside: terms.inside.map(|w| ids.wall(w)),
        min_r: terms.min_r,
        nearest: terms.nearest.map(|w| ids.wall(w)),
        zones: terms.zones,
    }
}

/// A scenario's static ellipses and walls.
pub(super) type StaticLists = (Vec<Obstacle>, Vec<Wall>);

/// The scenario's static ellipses and walls, with their indices, when some
/// obstacle moves; `None` when nothing does (the fields then take the
/// scenario's lists as they are).
pub(super) fn static_part(scenario: &Scenario) -> (Option<StaticLists>, StaticIds) {
    let moves =
        scenario.obstacles.iter().any(Obstacle::moves) || scenario.walls.iter().any(Wall::moves);
    if !moves {
        return (None, StaticIds::default());
    }
    let (ellipse_ids, obstacles): (Vec<usize>, Vec<Obstacle>) = scenario
        .obstacles
        .iter()
        .enumerate()
        .filter(|(_, o)| !o.moves())
        .map(|(l, o)| (l, o.clone()))
        .unzip();
    let (wall_ids, walls): (Vec<usize>, Vec<Wall>) = scenario
        .walls
        .iter()
        .enumerate()
        .filter(|(_, w)| !w.moves())
        .map(|(w, wall)| (w, wall.clone()))
        .unzip();
    let ids = StaticIds {
        ellipses: ellipse_ids,
        walls: wall_ids,
    };
    (Some((obstacles, walls)), ids)
}

/// The obstacle the navigation function is undefined in, from its index
/// among the ellipses or the walls: the `counts.0` fixed ellipses (named by
/// `ellipse`) then the moving ones, the `counts.1` fixed walls (named by
/// `wall`) then the moving ones.
pub(super) fn undefined_obstacle(
    undefined: navigation::Undefined,
    (ellipses, walls): (usize, usize),
    ellipse: impl Fn(usize) -> ObstacleId,
    wall: impl Fn(usize) -> ObstacleId,
    moving: &MovingField,
) -> ObstacleId {
    match undefined {
        navigation::Undefined::InsideObstacle(l) if l < ellipses => ellipse(l),
        navigation::Undefined::InsideObstacle(l) => moving.id(l - ellipses),
        navigation::Undefined::InsideWall(w) if w < walls => wall(w),
        navigation::Undefined::InsideWall(w) => moving.id(moving.ellipse_count() + w - walls),
        navigation::Undefined::OutsideWorkspace => ObstacleId::WorkspaceDisk,
    }
}

/// The first obstacle (lowest index) with `R_l(x) ≤ depth`.
pub(super) fn first_inside(shapes: &[EllipseShape], x: Vec2, depth: f64) -> Option<usize> {
    shapes.iter().position(|shape| shape.body_value(x) <= depth)
}

/// The first wall (lowest index) with `R_w(x) ≤ depth` (`depth ≤ 0`), each
/// tested against its box first.
pub(super) fn first_inside_wall(walls: &[WallShape], x: Vec2, depth: f64) -> Option<usize> {
    walls
        .iter()
        .position(|wall| wall.within(x, wall.width) && wall.body_value(x) <= depth)
}
