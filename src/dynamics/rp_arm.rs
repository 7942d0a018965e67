//! The planar RP manipulator of Section VIII, eq. (6)–(7).
//!
//! The joint state `(r, θ)` is integrated, not the Cartesian point: the
//! end-effector `x = ((ℓ + r) cos θ, (ℓ + r) sin θ)` gets the point-mass
//! velocity `u` of [`law::velocity`], and (6) maps it to joint rates
//!
//! ```text
//! ṙ = u1 cos θ + u2 sin θ,     θ̇ = (u2 cos θ − u1 sin θ) / (ℓ + r)      (6)
//! ```
//!
//! The sum `S` of (5) gets the artificial obstacle of Section VIII-B, the
//! first link's disk: `α0 = d_max − r` for `r < d_max`, `β0` from
//! `f0 = p2 cos θ − p1 sin θ`, term `α0 β0 / r` (with no ellipses this is
//! exactly (7)), plus the scenario's ellipses. A `max_extension` `r_max` is a
//! second artificial obstacle built the same way from the other side (navsim's
//! extension): `R = r_max − r`, `α = d_max − R` for `R < d_max`, and `β` with
//! the sign of `f0` reversed, since that obstacle lies outward.
//!
//! Walls (issue 14) are summed at the end-effector after the ellipses by
//! the point mass's [`WallField`] (the minimum distance technique), and
//! moving ellipses and walls after them, where they are at each stage's own
//! time, by its [`MovingField`]; the artificial obstacles come last.
//!
//! The law steers the end-effector only. The arm's body, the segment from
//! the base to the end-effector (both links), is checked against every
//! obstacle, fixed or moving, ellipse or wall: touching one is a collision
//! with it, located in time like the end-effector's (docs/engine.md).

use nalgebra::Vector2;

use super::field::{ObstacleField, Probe};
use super::laws::paper as law;
use super::moving::{self, MovingField};
use super::point_mass::{named_wall_terms, static_part, with_sensing, StaticIds, NEVER_NEAR};
use super::walls::WallField;
use super::{EllipseShape, Evaluation, LawValue, ObstacleId, Potential, System};
use crate::model::{Law, RpArm, Scenario, Turn, Vec2};

/// System (6) under the law (7) extended with ellipses; the state is `(r, θ)`.
#[derive(Debug, Clone)]
pub struct RpArmSystem {
    link: f64,
    initial: Vector2<f64>,
    max_extension: Option<f64>,
    link_obstacle: bool,
    target: Vec2,
    gain: f64,
    d_max: f64,
    /// The fixed ellipses (all of them when nothing moves).
    field: ObstacleField,
    /// The fixed walls, summed after the ellipses.
    walls: WallField,
    /// The moving ellipses, summed after the fixed ones.
    moving: MovingField,
    /// Each fixed ellipse's index in the scenario, when some obstacle moves.
    static_ids: StaticIds,
    /// No obstacle at all: the arm's body has nothing to touch, and the
    /// step skips its test with one branch.
    bare: bool,
}

/// One artificial obstacle's contribution at a joint state.
struct ArtificialTerm {
    term: f64,
    body: f64,
    in_zone: bool,
    beta: f64,
}

impl RpArmSystem {
    pub fn new(arm: &RpArm, scenario: &Scenario) -> Self {
        let target = scenario.target.center;
        let (r0, theta0) = arm.initial_joints();
        let turn = Some(paper_turn(scenario.law));
        let (statics, static_ids) = static_part(scenario);
        let (fixed, fixed_walls) = match &statics {
            Some((obstacles, walls)) => (&obstacles[..], &walls[..]),
            None => (&scenario.obstacles[..], &scenario.walls[..]),
        };
        let bare = scenario.obstacles.is_empty() && scenario.walls.is_empty();
        RpArmSystem {
            bare,
            link: arm.link,
            initial: Vector2::new(r0, theta0),
            max_extension: arm.max_extension,
            link_obstacle: true,
            target,
            gain: law::speed_gain(arm.speed, arm.start, target),
            d_max: scenario.d_max,
            field: ObstacleField::new(fixed, 0.0, scenario.d_max).with_turn(turn),
            walls: WallField::new(fixed_walls, 0.0, scenario.d_max).with_turn(turn),
            moving: MovingField::new(&scenario.obstacles, &scenario.walls, 0.0, scenario.d_max)
                .with_turn(turn),
            static_ids,
        }
    }

    /// The same arm without the link's artificial obstacle: the end-effector
    /// then follows the point-mass law exactly (a check of eq. (6)).
    pub fn without_link_obstacle(mut self) -> Self {
        self.link_obstacle = false;
        self
    }

    /// The same arm summing over every obstacle at every evaluation: the
    /// reference its spatial indices are tested against.
    pub fn without_index(self) -> Self {
        RpArmSystem {
            field: self.field.without_index(),
            walls: self.walls.without_index(),
            moving: self.moving.without_index(),
            ..self
        }
    }

    /// `f0 = p2 cos θ − p1 sin θ`.
    fn f0(&self, theta: f64) -> f64 {
        let (s, c) = theta.sin_cos();
        self.target.y * c - self.target.x * s
    }

    /// An artificial obstacle with distance measure `body` (> 0 outside) and
    /// indicator value `side`, built like Section VIII-B.
    fn artificial(&self, body: f64, side: f64) -> ArtificialTerm {
        let in_zone = body < self.d_max;
        let beta = law::beta(side);
        let term = if in_zone {
            (self.d_max - body) * beta / body
        } else {
            0.0
        };
        ArtificialTerm {
            term,
            body,
            in_zone,
            beta,
        }
    }

    /// The link disk (if enabled) and the max-extension circle (if any).
    fn artificial_terms(&self, y: &Vector2<f64>) -> [Option<(ObstacleId, ArtificialTerm)>; 2] {
        let f0 = self.f0(y.y);
        [
            self.link_obstacle
                .then(|| (ObstacleId::Link, self.artificial(y.x, f0))),
            self.max_extension
                .map(|r_max| (ObstacleId::MaxExtension, self.artificial(r_max - y.x, -f0))),
        ]
    }

    /// The artificial obstacles this arm has, in event-scan order.
    fn artificial_ids(&self) -> impl Iterator<Item = ObstacleId> {
        let link = self.link_obstacle.then_some(ObstacleId::Link);
        let max_extension = self.max_extension.map(|_| ObstacleId::MaxExtension);
        link.into_iter().chain(max_extension)
    }

    /// The first obstacle the arm's body, the segment from the base to the
    /// end-effector `p`, touches at time `t`: fixed ellipses, fixed walls,
    /// then the moving ones.
    #[inline]
    fn body_collision(&self, t: f64, p: Vec2) -> Option<ObstacleId> {
        if self.bare {
            return None;
        }
        self.body_collision_among_obstacles(t, p)
    }

    /// [`Self::body_collision`] when there are obstacles: out of line, so
    /// that a bare arm's step keeps only the branch.
    #[inline(never)]
    fn body_collision_among_obstacles(&self, t: f64, p: Vec2) -> Option<ObstacleId> {
        let (base, ids) = (Vec2::zeros(), &self.static_ids);
        let touching = |shape: &EllipseShape| shape.touches_segment(base, p);
        let ellipse = self.field.shapes().iter().position(touching);
        let wall = || {
            let walls = self.walls.shapes();
            let w = walls
                .iter()
                .position(|wall| wall.touches_segment(base, p))?;
            Some(ids.wall(w))
        };
        let moving = || match self.moving.is_empty() {
            true => None,
            false => self.moving.first_touching_segment(t, base, p),
        };
        ellipse
            .map(|l| ids.ellipse(l))
            .or_else(wall)
            .or_else(moving)
    }

    /// The point `s p` of the body (`s ∈ [0, 1]`, `p` the end-effector)
    /// nearest `obstacle` at time `t`, and its gap: the best of
    /// [`CONTACT_SAMPLES`] points along it, refined by golden sections
    /// between its neighbours (the gap along a segment is unimodal for an
    /// ellipse or a straight wall, and nearly so near a contact).
    fn nearest_on_body(&self, t: f64, p: Vec2, obstacle: ObstacleId) -> Option<(f64, f64)> {
        let gap = |s: f64| self.gap(t, p * s, obstacle).unwrap_or(f64::INFINITY);
        let n = CONTACT_SAMPLES as f64;
        let best = (0..=CONTACT_SAMPLES)
            .map(|i| (i as f64 / n, gap(i as f64 / n)))
            .min_by(|a, b| a.1.total_cmp(&b.1))?;
        let (mut lo, mut hi) = ((best.0 - 1.0 / n).max(0.0), (best.0 + 1.0 / n).min(1.0));
        const INVERSE_PHI: f64 = 0.618_033_988_749_894_8;
        for _ in 0..GOLDEN_SECTIONS {
            let (a, b) = (hi - INVERSE_PHI * (hi - lo), lo + INVERSE_PHI * (hi - lo));
            match gap(a) <= gap(b) {
                true => hi = b,
                false => lo = a,
            }
        }
        let s = 0.5 * (lo + hi);
        let refined = (s, gap(s));
        Some(match refined.1 <= best.1 {
            true => refined,
            false => best,
        })
    }

    /// Joint rates (6) from the end-effector velocity `u`.
    fn joint_rates(&self, y: &Vector2<f64>, u: Vec2) -> Vector2<f64> {
        let (s, c) = y.y.sin_cos();
        Vector2::new(u.x * c + u.y * s, (u.y * c - u.x * s) / (self.link + y.x))
    }
}

/// Points along the body [`RpArmSystem::nearest_on_body`] compares first.
const CONTACT_SAMPLES: usize = 64;

/// Golden sections after them: `0.618^60 · 2/64` is far below `f64`'s
/// resolution of the body's length.
const GOLDEN_SECTIONS: usize = 60;

/// A body point this much nearer the base than the end-effector (as a
/// fraction of the body's length, and nearer the obstacle) makes a
/// collision the body's: a touch at the end-effector itself is its own.
const BODY_CONTACT_MARGIN: f64 = 1e-6;

/// The arm runs the paper's law with either turn rule; compilation refuses
/// other laws on it, and a scenario built by hand with one runs the paper's
/// rule (the summary says so: `solver::simulate` reports the law it ran).
fn paper_turn(law: Law) -> Turn {
    match law {
        Law::Paper { turn } => turn,
        Law::Apf { .. } | Law::Cbf { .. } | Law::Navigation { .. } => Turn::Centre,
    }
}

/// Fingerprint id of an artificial obstacle, distinct from every ellipse's.
fn artificial_key(q: usize, id: ObstacleId) -> u64 {
    match id {
        ObstacleId::MaxExtension => q as u64 + 1,
        _ => q as u64,
    }
}

impl System for RpArmSystem {
    type State = Vector2<f64>;

    fn initial_state(&self) -> Vector2<f64> {
        self.initial
    }

    fn position(&self, y: &Vector2<f64>) -> Vec2 {
        let (s, c) = y.y.sin_cos();
        (self.link + y.x) * Vec2::new(c, s)
    }

    fn joints(&self, y: &Vector2<f64>) -> Option<(f64, f64)> {
        Some((y.x, y.y))
    }

    fn target(&self) -> Vec2 {
        self.target
    }

    fn gain(&self) -> f64 {
        self.gain
    }

    fn potential(&self) -> Potential {
        match self.moving.is_empty() {
            true => Potential::Lyapunov,
            false => Potential::LyapunovMovingObstacles,
        }
    }

    fn rate(&self, t: f64, y: &Vector2<f64>) -> Result<Vector2<f64>, ObstacleId> {
        let p = self.position(y);
        let field = self.field.accumulate(p, self.target);
        if let Some(l) = field.inside {
            return Err(self.static_ids.ellipse(l));
        }
        let mut sum = field.sum;
        if !self.walls.is_empty() {
            let walls = named_wall_terms(&self.walls, &self.static_ids, sum, p, self.target);
            if let Some(id) = walls.inside {
                return Err(id);
            }
            sum = walls.sum;
        }
        if !self.moving.is_empty() {
            let moving = self.moving.accumulate(t, sum, p, self.target);
            if let Some(id) = moving.inside {
                return Err(id);
            }
            sum = moving.sum;
        }
        for (id, a) in self.artificial_terms(y).into_iter().flatten() {
            if a.body <= 0.0 {
                return Err(id);
            }
            sum += a.term;
        }
        if let Some(id) = self.body_collision(t, p) {
            return Err(id);
        }
        Ok(self.joint_rates(y, law::velocity(p, self.target, self.gain, sum)))
    }

    fn evaluate(&self, t: f64, y: &Vector2<f64>) -> Evaluation<Vector2<f64>> {
        let p = self.position(y);
        let field = self.field.accumulate_full(p, self.target);
        let ids = &self.static_ids;
        let mut eval = Evaluation {
            rate: Vector2::zeros(),
            law: LawValue::Paper { sum: 0.0 },
            inside: field.inside.map(|l| ids.ellipse(l)),
            min_r: field.detail.min_r,
            nearest: field.detail.nearest.map(|l| ids.ellipse(l)),
            zones: field.detail.zones,
        };
        let mut sum = field.sum;
        if !self.walls.is_empty() {
            let walls = named_wall_terms(&self.walls, ids, sum, p, self.target);
            eval = with_sensing(eval, &walls);
            eval.inside = eval.inside.or(walls.inside);
            sum = walls.sum;
        }
        if !self.moving.is_empty() {
            let moving = self.moving.accumulate(t, sum, p, self.target);
            eval = with_sensing(eval, &moving);
            eval.inside = eval.inside.or(moving.inside);
            sum = moving.sum;
        }
        for (id, a) in self.artificial_terms(y).into_iter().flatten() {
            if a.body <= 0.0 && eval.inside.is_none() {
                eval.inside = Some(id);
            }
            if a.in_zone {
                sum += a.term;
                eval.zones
                    .insert(artificial_key(self.field.len(), id), a.beta);
                if a.body < eval.min_r {
                    eval.min_r = a.body;
                    eval.nearest = Some(id);
                }
            }
        }
        eval.inside = eval.inside.or_else(|| self.body_collision(t, p));
        eval.law = LawValue::Paper { sum };
        eval.rate = self.joint_rates(y, law::velocity(p, self.target, self.gain, sum));
        eval
    }

    fn max_step(&self) -> f64 {
        match self.moving.is_empty() {
            true => f64::INFINITY,
            false => moving::MAX_STEP,
        }
    }

    fn obstacles(&self) -> Vec<ObstacleId> {
        let ids = &self.static_ids;
        let mut all: Vec<_> = (0..self.field.len()).map(|l| ids.ellipse(l)).collect();
        all.extend((0..self.walls.len()).map(|w| ids.wall(w)));
        all.extend(self.moving.ids());
        all.extend(self.artificial_ids());
        all
    }

    fn obstacles_near(
        &self,
        t: f64,
        h: f64,
        a: &Vector2<f64>,
        b: &Vector2<f64>,
        out: &mut Vec<ObstacleId>,
    ) {
        let (pa, pb, ids) = (self.position(a), self.position(b), &self.static_ids);
        self.field
            .for_each_near_either(pa, pb, |l| out.push(ids.ellipse(l)));
        self.walls
            .for_each_near_either(pa, pb, |w| out.push(ids.wall(w)));
        if !self.moving.is_empty() {
            let moving = &self.moving;
            moving.for_each_near(t, t + h, pa, pb, &mut |k| out.push(moving.id(k)));
        }
        out.extend(self.artificial_ids());
    }

    fn probe(&self, t: f64, y: &Vector2<f64>, obstacle: ObstacleId) -> Probe {
        let (p, e) = (self.position(y), self.target);
        let Some(local) = self.static_ids.local(obstacle, &self.moving) else {
            return self.moving.probe(t, obstacle, p, e).unwrap_or(NEVER_NEAR);
        };
        match local {
            ObstacleId::Ellipse(l) => return self.field.probe(l, p, e),
            ObstacleId::Wall(w) => return self.walls.probe(w, p, e),
            // An arm alone has no other robots: never near one.
            ObstacleId::WorkspaceDisk | ObstacleId::Robot(_) => return NEVER_NEAR,
            ObstacleId::Link | ObstacleId::MaxExtension => {}
        }
        let f0 = self.f0(y.y);
        let (body, side) = match obstacle {
            ObstacleId::MaxExtension => (self.max_extension.unwrap_or(f64::INFINITY) - y.x, -f0),
            _ => (y.x, f0),
        };
        Probe {
            zone: body - self.d_max,
            side,
            body,
        }
    }

    /// The body's point nearest `obstacle` when it is nearer than the
    /// end-effector and not at it; the artificial obstacles (joint limits)
    /// are the end-effector's.
    fn body_contact(&self, t: f64, y: &Vector2<f64>, obstacle: ObstacleId) -> Option<Vec2> {
        if matches!(obstacle, ObstacleId::Link | ObstacleId::MaxExtension) {
            return None;
        }
        let p = self.position(y);
        let tip = self.gap(t, p, obstacle)?;
        let (s, nearest) = self.nearest_on_body(t, p, obstacle)?;
        let body = s < 1.0 - BODY_CONTACT_MARGIN && nearest < tip;
        body.then(|| p * s)
    }

    fn gap(&self, t: f64, position: Vec2, obstacle: ObstacleId) -> Option<f64> {
        let Some(local) = self.static_ids.local(obstacle, &self.moving) else {
            return self.moving.gap(t, obstacle, position);
        };
        let reach = position.norm();
        match local {
            ObstacleId::Ellipse(l) => self.field.gap(l, position),
            ObstacleId::Wall(w) => self.walls.gap(w, position),
            ObstacleId::Link => Some(reach - self.link),
            ObstacleId::MaxExtension => self.max_extension.map(|r_max| self.link + r_max - reach),
            ObstacleId::WorkspaceDisk | ObstacleId::Robot(_) => None,
        }
    }
}
