//! What a run produces: samples of the state, events, and exactly one outcome.

use std::fmt::{self, Display, Formatter};

use serde::Serialize;

use super::names::ObstacleRef;
use crate::dynamics::ObstacleId;
use crate::model::Vec2;
use crate::number::{Sig, SigPoint};

/// The state of a run at one instant, as observers see it.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Sample {
    pub t: f64,
    /// The point mass, or the arm's end-effector.
    pub position: Vec2,
    /// `(r, θ)` for the RP arm.
    pub joints: Option<(f64, f64)>,
    /// `L = ½ ‖x − e‖²`.
    pub lyapunov: f64,
    /// The analytic `dL/dt = −v ‖x − e‖ / √(1 + S²)` of Theorem 2.
    pub lyapunov_rate: f64,
    /// The turning angle `ε = atan S`, eq. (5).
    pub epsilon: f64,
    /// `v = |v0| ‖x − e‖ / ‖x(0) − e‖`, eq. (2): the robot's speed `‖u‖`.
    pub speed: f64,
    /// The smallest `R_l` among obstacles whose sensing zone contains the
    /// point; `+∞` (JSON `null`) when it is in none.
    pub min_r: f64,
    /// Which robot of a fleet (0-based, source order); `None` for one robot.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub robot: Option<usize>,
}

impl Sample {
    /// The numbers of a trajectory row, in the CSV header's order:
    /// `t, x, y, L, dL_dt, eps, speed, min_R` (the arm's joints apart).
    pub fn values(&self) -> [f64; 8] {
        [
            self.t,
            self.position.x,
            self.position.y,
            self.lyapunov,
            self.lyapunov_rate,
            self.epsilon,
            self.speed,
            self.min_r,
        ]
    }
}

/// Something that happened at a located instant.
#[derive(Debug, Clone, PartialEq)]
pub struct Event {
    pub kind: EventKind,
    /// The state at the event (time located to 1e-9).
    pub sample: Sample,
}

impl Event {
    pub fn t(&self) -> f64 {
        self.sample.t
    }
    /// Where it happened: a collision's contact point (which for the
    /// arm's body is not the end-effector's [`Sample::position`]), else the
    /// robot's position.
    pub fn position(&self) -> Vec2 {
        match self.kind {
            EventKind::Collision { contact, .. } => contact,
            _ => self.sample.position,
        }
    }
}

#[derive(Debug, Clone, Copy, PartialEq)]
pub enum EventKind {
    /// `‖x − e‖ ≤ r_t`, the target disk of Definition 1.
    EnteredTarget,
    /// `‖x − e‖ ≤ tolerance`: the run ends converged.
    Converged,
    EnteredSensingZone {
        obstacle: ObstacleId,
    },
    LeftSensingZone {
        obstacle: ObstacleId,
    },
    /// `β_l` changed sign inside the sensing zone; `beta` is the new value.
    BetaSwitched {
        obstacle: ObstacleId,
        beta: i8,
    },
    /// The robot reached an obstacle (`R_l ≤ 0`, or `r ≤ 0` for the arm)
    /// with `part`, which touched at `contact`: the robot's position for
    /// the tip, the body's point nearest the obstacle for the arm's body
    /// (the outcome's `position`).
    Collision {
        obstacle: ObstacleId,
        part: Part,
        contact: Vec2,
    },
    /// The robot crossed the workspace boundary outwards.
    LeftWorkspace,
}

impl EventKind {
    /// `entered_target`, `converged`, `entered_sensing_zone`,
    /// `left_sensing_zone`, `beta_switched`, `collision` (`body_collision`
    /// for an arm's body), `left_workspace`: the trajectory CSV's `event`
    /// column.
    pub fn name(&self) -> &'static str {
        match self {
            EventKind::EnteredTarget => "entered_target",
            EventKind::Converged => "converged",
            EventKind::EnteredSensingZone { .. } => "entered_sensing_zone",
            EventKind::LeftSensingZone { .. } => "left_sensing_zone",
            EventKind::BetaSwitched { .. } => "beta_switched",
            EventKind::Collision {
                part: Part::Tip, ..
            } => "collision",
            EventKind::Collision {
                part: Part::Body, ..
            } => "body_collision",
            EventKind::LeftWorkspace => "left_workspace",
        }
    }

    /// The obstacle the event is about, if any.
    pub fn obstacle(&self) -> Option<ObstacleId> {
        match *self {
            EventKind::EnteredSensingZone { obstacle }
            | EventKind::LeftSensingZone { obstacle }
            | EventKind::BetaSwitched { obstacle, .. }
            | EventKind::Collision { obstacle, .. } => Some(obstacle),
            EventKind::EnteredTarget | EventKind::Converged | EventKind::LeftWorkspace => None,
        }
    }
}

/// The part of the robot that touched an obstacle.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Part {
    /// The robot's position: the point mass, the arm's end-effector.
    Tip,
    /// The RP arm's body, the segment from its base to the end-effector.
    Body,
}

impl Part {
    /// A collision's JSON names the part only when it is the body, so that
    /// every other output reads as before.
    fn is_tip(&self) -> bool {
        *self == Part::Tip
    }

    /// `with`, or `of the arm's body with`: how a collision's text names it.
    pub fn preposition(self) -> &'static str {
        match self {
            Part::Tip => "with",
            Part::Body => "of the arm's body with",
        }
    }
}

/// Why a run could not be integrated further.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum NumericalIssue {
    /// The state or the vector field became NaN or infinite.
    NotFinite,
    /// dopri5's step size fell below the floor.
    StepUnderflow,
    /// The hard cap on integrator steps ([`super::Limits::max_steps`]) was
    /// reached before `t_max`.
    StepLimit,
}

impl Display for NumericalIssue {
    fn fmt(&self, f: &mut Formatter<'_>) -> fmt::Result {
        f.write_str(match self {
            NumericalIssue::NotFinite => "the state became NaN or infinite",
            NumericalIssue::StepUnderflow => "the step size fell below the floor",
            NumericalIssue::StepLimit => "the hard cap on steps was reached",
        })
    }
}

/// How a run ended: exactly one per run.
#[derive(Debug, Clone, PartialEq, Serialize)]
#[serde(tag = "kind", rename_all = "snake_case")]
pub enum Outcome {
    /// `‖x − e‖ ≤ tolerance` at time `t`.
    Converged { t: f64 },
    /// The robot hit `obstacle` at `t`, `position`: with `part`, where
    /// that part touched (the arm's body: the point of the body nearest
    /// the obstacle, not the end-effector).
    Collision {
        obstacle: ObstacleRef,
        t: f64,
        position: Vec2,
        #[serde(skip_serializing_if = "Part::is_tip")]
        part: Part,
    },
    /// The distance to the target stopped falling meaningfully, while the
    /// robot was held by `obstacle` (the nearest one whose sensing zone it
    /// is in), or by nothing in particular (a critical point of a law's
    /// potential away from every zone).
    Stalled {
        obstacle: Option<ObstacleRef>,
        t: f64,
        position: Vec2,
    },
    /// `t_max` reached first, `distance` from the target.
    Timeout { t: f64, distance: f64 },
    NumericalError {
        reason: NumericalIssue,
        t: f64,
        position: Vec2,
    },
}

impl Outcome {
    /// When the run ended.
    pub fn t(&self) -> f64 {
        match *self {
            Outcome::Converged { t }
            | Outcome::Collision { t, .. }
            | Outcome::Stalled { t, .. }
            | Outcome::Timeout { t, .. }
            | Outcome::NumericalError { t, .. } => t,
        }
    }

    pub fn is_converged(&self) -> bool {
        matches!(self, Outcome::Converged { .. })
    }

    /// `converged`, `collision`, `stalled`, `timeout` or `numerical_error`.
    pub fn kind_name(&self) -> &'static str {
        match self {
            Outcome::Converged { .. } => "converged",
            Outcome::Collision { .. } => "collision",
            Outcome::Stalled { .. } => "stalled",
            Outcome::Timeout { .. } => "timeout",
            Outcome::NumericalError { .. } => "numerical_error",
        }
    }
}

/// The outcome without its time and place: `collision with "wall"`,
/// `collision of the arm's body with "post"`.
pub struct Headline<'a>(&'a Outcome);

impl Outcome {
    /// What happened, without when and where: for a status line that shows
    /// the time already. The full [`Display`] starts with it.
    pub fn headline(&self) -> Headline<'_> {
        Headline(self)
    }
}

impl Display for Headline<'_> {
    fn fmt(&self, f: &mut Formatter<'_>) -> fmt::Result {
        match self.0 {
            Outcome::Converged { .. } => f.write_str("converged"),
            Outcome::Collision { obstacle, part, .. } => {
                write!(f, "collision {} {obstacle}", part.preposition())
            }
            Outcome::Stalled {
                obstacle: Some(obstacle),
                ..
            } => write!(f, "stalled by {obstacle}"),
            Outcome::Stalled { obstacle: None, .. } => f.write_str("stalled"),
            Outcome::Timeout { .. } => f.write_str("timeout"),
            Outcome::NumericalError { reason, .. } => write!(f, "numerical error ({reason})"),
        }
    }
}

/// The outcome in one line, as every front-end shows it: the
/// [`headline`](Outcome::headline), then when and where —
/// `collision with "wall" at t = 2.9149, (1.03913, -0.994586)`.
impl Display for Outcome {
    fn fmt(&self, f: &mut Formatter<'_>) -> fmt::Result {
        write!(f, "{} at t = ", self.headline())?;
        match self {
            Outcome::Converged { t } => write!(f, "{}", Sig(*t)),
            Outcome::Timeout { t, distance } => {
                write!(f, "{} (t_max), {} from the target", Sig(*t), Sig(*distance))
            }
            Outcome::Collision { t, position, .. }
            | Outcome::Stalled { t, position, .. }
            | Outcome::NumericalError { t, position, .. } => {
                write!(f, "{}, {}", Sig(*t), SigPoint(*position))
            }
        }
    }
}
