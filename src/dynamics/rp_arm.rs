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

use nalgebra::Vector2;

use super::field::{ObstacleField, Probe};
use super::laws::paper as law;
use super::{Evaluation, LawValue, ObstacleId, Potential, System};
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
    field: ObstacleField,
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
        RpArmSystem {
            link: arm.link,
            initial: Vector2::new(r0, theta0),
            max_extension: arm.max_extension,
            link_obstacle: true,
            target,
            gain: law::speed_gain(arm.speed, arm.start, target),
            d_max: scenario.d_max,
            field: ObstacleField::new(&scenario.obstacles, 0.0, scenario.d_max)
                .with_turn(Some(paper_turn(scenario.law))),
        }
    }

    /// The same arm without the link's artificial obstacle: the end-effector
    /// then follows the point-mass law exactly (a check of eq. (6)).
    pub fn without_link_obstacle(mut self) -> Self {
        self.link_obstacle = false;
        self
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

    /// Joint rates (6) from the end-effector velocity `u`.
    fn joint_rates(&self, y: &Vector2<f64>, u: Vec2) -> Vector2<f64> {
        let (s, c) = y.y.sin_cos();
        Vector2::new(u.x * c + u.y * s, (u.y * c - u.x * s) / (self.link + y.x))
    }
}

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
        Potential::Lyapunov
    }

    fn rate(&self, _t: f64, y: &Vector2<f64>) -> Result<Vector2<f64>, ObstacleId> {
        let p = self.position(y);
        let field = self.field.accumulate(p, self.target);
        if let Some(l) = field.inside {
            return Err(ObstacleId::Ellipse(l));
        }
        let mut sum = field.sum;
        for (id, a) in self.artificial_terms(y).into_iter().flatten() {
            if a.body <= 0.0 {
                return Err(id);
            }
            sum += a.term;
        }
        Ok(self.joint_rates(y, law::velocity(p, self.target, self.gain, sum)))
    }

    fn evaluate(&self, _t: f64, y: &Vector2<f64>) -> Evaluation<Vector2<f64>> {
        let p = self.position(y);
        let field = self.field.accumulate_full(p, self.target);
        let mut eval = Evaluation {
            rate: Vector2::zeros(),
            law: LawValue::Paper { sum: 0.0 },
            inside: field.inside.map(ObstacleId::Ellipse),
            min_r: field.detail.min_r,
            nearest: field.detail.nearest.map(ObstacleId::Ellipse),
            zones: field.detail.zones,
        };
        let mut sum = field.sum;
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
        eval.law = LawValue::Paper { sum };
        eval.rate = self.joint_rates(y, law::velocity(p, self.target, self.gain, sum));
        eval
    }

    fn obstacles(&self) -> Vec<ObstacleId> {
        let mut ids: Vec<_> = (0..self.field.len()).map(ObstacleId::Ellipse).collect();
        ids.extend(self.artificial_ids());
        ids
    }

    fn obstacles_near(
        &self,
        _t: f64,
        _h: f64,
        a: &Vector2<f64>,
        b: &Vector2<f64>,
        out: &mut Vec<ObstacleId>,
    ) {
        let (pa, pb) = (self.position(a), self.position(b));
        self.field
            .for_each_near_either(pa, pb, |l| out.push(ObstacleId::Ellipse(l)));
        out.extend(self.artificial_ids());
    }

    fn probe(&self, _t: f64, y: &Vector2<f64>, obstacle: ObstacleId) -> Probe {
        match obstacle {
            ObstacleId::Ellipse(l) => return self.field.probe(l, self.position(y), self.target),
            // The compiler refuses walls beside an arm: never near one.
            ObstacleId::Wall(_) => {
                return Probe {
                    zone: f64::INFINITY,
                    side: 0.0,
                    body: f64::INFINITY,
                }
            }
            _ => {}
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

    fn gap(&self, _t: f64, position: Vec2, obstacle: ObstacleId) -> Option<f64> {
        let reach = position.norm();
        match obstacle {
            ObstacleId::Ellipse(l) => self.field.gap(l, position),
            ObstacleId::Link => Some(reach - self.link),
            ObstacleId::MaxExtension => self.max_extension.map(|r_max| self.link + r_max - reach),
            ObstacleId::WorkspaceDisk | ObstacleId::Wall(_) | ObstacleId::Robot(_) => None,
        }
    }
}
