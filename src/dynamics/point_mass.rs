//! The point-mass robot of Section II under the law of Section V, eq. (1)–(5).

use nalgebra::Vector2;

use super::field::{ObstacleField, Probe};
use super::laws::paper as law;
use super::{Evaluation, ObstacleId, Potential, System};
use crate::model::{Law, PointMass, Scenario, Vec2};

/// System (1): `ẋ = u1, ẏ = u2` with `u` from (4); the state is `(x, y)`.
#[derive(Debug, Clone)]
pub struct PointMassSystem {
    start: Vec2,
    target: Vec2,
    gain: f64,
    field: ObstacleField,
}

impl PointMassSystem {
    pub fn new(robot: &PointMass, scenario: &Scenario) -> Self {
        let target = scenario.target.center;
        let Law::Paper { turn } = scenario.law else {
            todo!()
        };
        PointMassSystem {
            start: robot.start,
            target,
            gain: law::speed_gain(robot.speed, robot.start, target),
            field: ObstacleField::new(&scenario.obstacles, robot.radius, scenario.d_max)
                .with_turn(Some(turn)),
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
        Potential::Lyapunov
    }

    #[inline(always)]
    fn rate(&self, y: &Vec2) -> Result<Vec2, ObstacleId> {
        let field = self.field.accumulate(*y, self.target);
        match field.inside {
            Some(l) => Err(ObstacleId::Ellipse(l)),
            None => Ok(law::velocity(*y, self.target, self.gain, field.sum)),
        }
    }

    #[inline(always)]
    fn evaluate(&self, y: &Vec2) -> Evaluation<Vec2> {
        let field = self.field.accumulate_full(*y, self.target);
        let velocity = law::velocity(*y, self.target, self.gain, field.sum);
        Evaluation {
            rate: velocity,
            velocity,
            potential: law::lyapunov(*y, self.target),
            paper_sum: Some(field.sum),
            lyapunov_rate: law::lyapunov_rate(*y, self.target, self.gain, field.sum),
            inside: field.inside.map(ObstacleId::Ellipse),
            min_r: field.detail.min_r,
            nearest: field.detail.nearest.map(ObstacleId::Ellipse),
            zones: field.detail.zones,
        }
    }

    fn obstacles(&self) -> Vec<ObstacleId> {
        (0..self.field.len()).map(ObstacleId::Ellipse).collect()
    }

    fn obstacles_near(&self, a: &Vec2, b: &Vec2, out: &mut Vec<ObstacleId>) {
        self.field
            .for_each_near_either(*a, *b, |l| out.push(ObstacleId::Ellipse(l)));
    }

    fn probe(&self, y: &Vec2, obstacle: ObstacleId) -> Probe {
        match obstacle {
            ObstacleId::Ellipse(l) => self.field.probe(l, *y, self.target),
            // A point mass has no artificial obstacles: never near one.
            ObstacleId::Link | ObstacleId::MaxExtension | ObstacleId::WorkspaceDisk => Probe {
                zone: f64::INFINITY,
                side: 0.0,
                body: f64::INFINITY,
            },
        }
    }

    fn gap(&self, position: Vec2, obstacle: ObstacleId) -> Option<f64> {
        match obstacle {
            ObstacleId::Ellipse(l) => self.field.gap(l, position),
            ObstacleId::Link | ObstacleId::MaxExtension | ObstacleId::WorkspaceDisk => None,
        }
    }
}
