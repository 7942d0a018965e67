//! The point-mass robot of Section II, `ẋ = u`, under the law of Section V,
//! eq. (1)–(5), or under one of the other laws of [`super::laws`].

use nalgebra::Vector2;

use super::field::{ObstacleField, Probe};
use super::laws::apf::Apf;
use super::laws::cbf::Cbf;
use super::laws::navigation::{self, Navigation};
use super::laws::paper as law;
use super::laws::Steering;
use super::walls::{self, WallField};
use super::EllipseShape;
use super::{Evaluation, LawValue, ObstacleId, Potential, System};
use crate::model::{Law, PointMass, Scenario, Vec2};

/// System (1): `ẋ = u1, ẏ = u2` with `u` from (4) or another law; the
/// state is `(x, y)`.
#[derive(Debug, Clone)]
pub struct PointMassSystem {
    start: Vec2,
    target: Vec2,
    gain: f64,
    field: ObstacleField,
    /// The walls, summed after the ellipses (by the paper's law only: the
    /// compiler refuses walls under the other laws).
    walls: WallField,
    /// `None` for the paper's law, which reads its sum `S` from the field
    /// (the field also applies its turn rule).
    other_law: Option<OtherLaw>,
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
        let field =
            ObstacleField::new(&scenario.obstacles, robot.radius, scenario.d_max).with_turn(turn);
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
            walls: WallField::new(&scenario.walls, robot.radius, scenario.d_max).with_turn(turn),
            other_law,
        }
    }

    /// The command of `other` at `x`, or the obstacle `x` is inside (for
    /// the CBF filter, whose field is defined inside obstacles, never: its
    /// collisions are judged at step ends).
    fn steer(&self, other: &OtherLaw, x: Vec2) -> Result<Steering, ObstacleId> {
        let (e, gain, shapes) = (self.target, self.gain, self.field.shapes());
        match other {
            OtherLaw::Apf(apf, reach) => {
                let candidates = || {
                    shapes
                        .iter()
                        .zip(reach)
                        .enumerate()
                        .filter(move |(_, (shape, &r2))| (x - shape.center).norm_squared() < r2)
                };
                if let Some((l, _)) =
                    candidates().find(|(_, (shape, _))| shape.body_value(x) <= 0.0)
                {
                    return Err(ObstacleId::Ellipse(l));
                }
                Ok(apf.steer(x, e, gain, candidates().map(|(_, (shape, _))| shape)))
            }
            OtherLaw::Cbf(cbf) => Ok(cbf.steer(x, e, gain, shapes)),
            OtherLaw::Navigation(navigation, world) => navigation
                .steer(x, e, gain, world, shapes)
                .map_err(|undefined| match undefined {
                    navigation::Undefined::InsideObstacle(l) => ObstacleId::Ellipse(l),
                    navigation::Undefined::OutsideWorkspace => ObstacleId::WorkspaceDisk,
                }),
        }
    }

    /// The full evaluation under a law other than the paper's: its command
    /// and potential, with the field's sensing-zone facts for events and
    /// clearance.
    fn evaluate_other(&self, other: &OtherLaw, x: Vec2) -> Evaluation<Vec2> {
        let field = self.field.accumulate_full(x, self.target);
        let (steering, inside) = match self.steer(other, x) {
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
            OtherLaw::Cbf(_) => {
                first_inside(self.field.shapes(), x, -CBF_COLLISION_DEPTH).map(ObstacleId::Ellipse)
            }
            _ => inside,
        };
        Evaluation {
            rate: steering.velocity,
            law: LawValue::Other {
                velocity: steering.velocity,
                potential: steering.potential,
            },
            inside,
            min_r: field.detail.min_r,
            nearest: field.detail.nearest.map(ObstacleId::Ellipse),
            zones: field.detail.zones,
        }
    }

    /// The same system summing over every obstacle at every evaluation: the
    /// reference its spatial index is tested against.
    pub fn without_index(self) -> Self {
        PointMassSystem {
            field: self.field.without_index(),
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

impl System for PointMassSystem {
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
        match self.other_law {
            None => Potential::Lyapunov,
            Some(OtherLaw::Apf(..)) => Potential::ApfPotential,
            Some(OtherLaw::Cbf(_)) => Potential::LyapunovUnpromised,
            Some(OtherLaw::Navigation(..)) => Potential::NavigationFunction,
        }
    }

    #[inline(always)]
    fn rate(&self, _t: f64, y: &Vec2) -> Result<Vec2, ObstacleId> {
        if let Some(other) = &self.other_law {
            return self.steer(other, *y).map(|steering| steering.velocity);
        }
        let field = self.field.accumulate(*y, self.target);
        match field.inside {
            Some(l) => Err(ObstacleId::Ellipse(l)),
            None if self.walls.is_empty() => {
                Ok(law::velocity(*y, self.target, self.gain, field.sum))
            }
            None => {
                let walls = self.walls.accumulate(field.sum, *y, self.target);
                match walls.inside {
                    Some(w) => Err(ObstacleId::Wall(w)),
                    None => Ok(law::velocity(*y, self.target, self.gain, walls.sum)),
                }
            }
        }
    }

    #[inline(always)]
    fn evaluate(&self, _t: f64, y: &Vec2) -> Evaluation<Vec2> {
        if let Some(other) = &self.other_law {
            return self.evaluate_other(other, *y);
        }
        let field = self.field.accumulate_full(*y, self.target);
        let evaluation = Evaluation {
            rate: law::velocity(*y, self.target, self.gain, field.sum),
            law: LawValue::Paper { sum: field.sum },
            inside: field.inside.map(ObstacleId::Ellipse),
            min_r: field.detail.min_r,
            nearest: field.detail.nearest.map(ObstacleId::Ellipse),
            zones: field.detail.zones,
        };
        if self.walls.is_empty() {
            return evaluation;
        }
        self.with_walls(*y, evaluation)
    }

    #[inline(always)]
    fn keeps_promise(&self, _t: f64, from: &Vec2, to: &Vec2, h: f64) -> bool {
        match &self.other_law {
            Some(OtherLaw::Cbf(cbf)) => cbf.keeps_barriers(self.field.shapes(), *from, *to, h),
            _ => true,
        }
    }

    fn obstacles(&self) -> Vec<ObstacleId> {
        let walls = (0..self.walls.len()).map(ObstacleId::Wall);
        (0..self.field.len())
            .map(ObstacleId::Ellipse)
            .chain(walls)
            .collect()
    }

    fn obstacles_near(&self, _t: f64, _h: f64, a: &Vec2, b: &Vec2, out: &mut Vec<ObstacleId>) {
        self.field
            .for_each_near_either(*a, *b, |l| out.push(ObstacleId::Ellipse(l)));
        out.extend((0..self.walls.len()).map(ObstacleId::Wall));
    }

    fn probe(&self, _t: f64, y: &Vec2, obstacle: ObstacleId) -> Probe {
        match obstacle {
            ObstacleId::Ellipse(l) => self.field.probe(l, *y, self.target),
            ObstacleId::Wall(w) => self.walls.probe(w, *y, self.target),
            // A point mass alone has no artificial obstacles nor other
            // robots: never near one.
            ObstacleId::Link
            | ObstacleId::MaxExtension
            | ObstacleId::WorkspaceDisk
            | ObstacleId::Robot(_) => Probe {
                zone: f64::INFINITY,
                side: 0.0,
                body: f64::INFINITY,
            },
        }
    }

    fn gap(&self, _t: f64, position: Vec2, obstacle: ObstacleId) -> Option<f64> {
        match obstacle {
            ObstacleId::Ellipse(l) => self.field.gap(l, position),
            ObstacleId::Wall(w) => self.walls.gap(w, position),
            ObstacleId::Link
            | ObstacleId::MaxExtension
            | ObstacleId::WorkspaceDisk
            | ObstacleId::Robot(_) => None,
        }
    }
}

impl PointMassSystem {
    /// The paper's `evaluation` of the ellipses at `x`, completed with the
    /// walls' terms, collision and sensing zones.
    fn with_walls(&self, x: Vec2, evaluation: Evaluation<Vec2>) -> Evaluation<Vec2> {
        // The other laws are refused beside walls when the model is built
        // (`navsim::law_with_walls`), so only the paper's sum meets them.
        let LawValue::Paper { sum } = evaluation.law else {
            return evaluation;
        };
        let walls = self.walls.accumulate(sum, x, self.target);
        let nearer = walls.min_r < evaluation.min_r;
        Evaluation {
            rate: law::velocity(x, self.target, self.gain, walls.sum),
            law: LawValue::Paper { sum: walls.sum },
            inside: evaluation.inside.or(walls.inside.map(ObstacleId::Wall)),
            min_r: evaluation.min_r.min(walls.min_r),
            nearest: match nearer {
                true => walls.nearest.map(ObstacleId::Wall),
                false => evaluation.nearest,
            },
            zones: walls::combined_zones(evaluation.zones, walls.zones),
        }
    }
}

/// The first obstacle (lowest index) with `R_l(x) ≤ depth`.
fn first_inside(shapes: &[EllipseShape], x: Vec2, depth: f64) -> Option<usize> {
    shapes.iter().position(|shape| shape.body_value(x) <= depth)
}
