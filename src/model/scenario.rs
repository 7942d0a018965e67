//! The validated, typed scenario model: what every later stage consumes.
//!
//! A value of these types is only ever produced by [`crate::model::compile`]
//! (or built by hand in tests), and it guarantees what the syntax tree does
//! not: defaults applied, angles in radians, loops and sweeps unrolled, every
//! number finite, every positive quantity positive, and every obstacle
//! carrying the byte span of the text it came from. The solver and the
//! front-ends never look at syntax.

use nalgebra::Vector2;
use serde::{Deserialize, Serialize};

/// A point or a vector of the plane, in workspace units.
pub type Vec2 = Vector2<f64>;

pub use crate::syntax::Span;

use super::motion::Motion;

/// Every scenario of one compiled `.nav` file, in source order.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ScenarioFile {
    pub scenarios: Vec<Scenario>,
}

impl ScenarioFile {
    /// The file's one scenario, for what takes a single scenario from a
    /// text (tests, benches); an error naming them when there are several.
    pub fn only_scenario(self) -> Result<Scenario, NotOneScenario> {
        let mut scenarios = self.scenarios;
        match scenarios.len() {
            1 => Ok(scenarios.remove(0)),
            0 => Err(NotOneScenario::None),
            _ => Err(NotOneScenario::Several(
                scenarios
                    .into_iter()
                    .map(|scenario| scenario.name)
                    .collect(),
            )),
        }
    }
}

/// Why [`ScenarioFile::only_scenario`] found no single scenario.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub enum NotOneScenario {
    #[error("the file holds no scenario")]
    None,
    #[error("the file holds {} scenarios ({}), not one", .0.len(), .0.join(", "))]
    Several(Vec<String>),
}

/// One scenario (or one instance of a swept scenario), ready to simulate.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Scenario {
    /// `fig1`, or `fig1[d_max=2,speed=0.5]` for a sweep instance.
    pub name: String,
    /// The values bound by `sweep` for this instance, in declaration order;
    /// empty when the scenario has no sweep.
    pub sweep: Vec<SweepValue>,
    /// The robot, or for a fleet its first robot (as a point mass), kept so
    /// that what needs one start, radius or target (the default workspace,
    /// warnings, drawings) reads it as before.
    pub robot: Robot,
    /// The scenario's `target`, or for a fleet its first robot's.
    pub target: Target,
    /// The robots of a fleet (`robot point_mass "a" { … target { … } }`),
    /// in source order; empty for the single-robot form, which `robot` and
    /// `target` describe alone. A front-end that runs a scenario must run
    /// every robot of a non-empty fleet ([`crate::solver::simulate`] does)
    /// or refuse it: never robot 0 alone.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub fleet: Vec<FleetRobot>,
    /// The scenario-wide sensing margin `d_max` (> 0), Definition 3.
    pub d_max: f64,
    /// Fixed obstacles in source order (loops unrolled).
    pub obstacles: Vec<Obstacle>,
    /// Walls (segments, polylines, arcs) in source order; a list of their
    /// own so that the ellipse field and its consumers stay as they are.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub walls: Vec<Wall>,
    pub workspace: Workspace,
    pub solver: SolverSettings,
    /// The navigation law the robot runs (the paper's unless a `law` block
    /// or `--law` chooses another).
    pub law: Law,
    /// The whole `scenario "…" { … }` block.
    pub span: Span,
}

/// The most robots one fleet may have: the engine's state is a fixed-size
/// `Copy` vector of `2 · MAX_ROBOTS` numbers (see `dynamics::fleet`).
pub const MAX_ROBOTS: usize = 16;

/// One robot of a fleet: a labelled point mass with its own target.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct FleetRobot {
    pub label: String,
    pub robot: PointMass,
    pub target: Target,
    /// The robot's block in the source.
    pub span: Span,
}

impl Scenario {
    /// Whether this scenario has several robots (a fleet, even of one).
    pub fn is_fleet(&self) -> bool {
        !self.fleet.is_empty()
    }
}

/// One `NAME = value` binding of a sweep instance.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SweepValue {
    pub name: String,
    pub value: f64,
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "snake_case")]
pub enum Robot {
    PointMass(PointMass),
    RpArm(RpArm),
}

impl Robot {
    /// The initial position of the point mass, or of the arm's end-effector.
    pub fn start(&self) -> Vec2 {
        match self {
            Robot::PointMass(p) => p.start,
            Robot::RpArm(a) => a.start,
        }
    }
    /// `|v0|`, the initial speed (> 0).
    pub fn speed(&self) -> f64 {
        match self {
            Robot::PointMass(p) => p.speed,
            Robot::RpArm(a) => a.speed,
        }
    }
    /// The protective radius `r_p` by which obstacles are inflated (0 for the arm).
    pub fn radius(&self) -> f64 {
        match self {
            Robot::PointMass(p) => p.radius,
            Robot::RpArm(_) => 0.0,
        }
    }
    /// `point_mass` or `rp_arm`, as written in the language.
    pub fn kind_name(&self) -> &'static str {
        match self {
            Robot::PointMass(_) => "point_mass",
            Robot::RpArm(_) => "rp_arm",
        }
    }
}

/// The point-mass robot of Section II: a disk of radius `r_p` at `(x, y)`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct PointMass {
    pub start: Vec2,
    /// `|v0|` (default 1, > 0).
    pub speed: f64,
    /// The protective radius `r_p` (default 0, ≥ 0).
    pub radius: f64,
}

/// The planar RP manipulator of Section VIII, anchored at the origin.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct RpArm {
    /// `ℓ`, the fixed length of the revolute first link (> 0).
    pub link: f64,
    /// The end-effector's start; `r(0) = ‖start‖ − ℓ > 0`, `θ(0) = atan2`.
    pub start: Vec2,
    /// `|v0|` of the end-effector (default 1, > 0).
    pub speed: f64,
    /// Upper bound on the prismatic extension `r`, when the arm has one.
    pub max_extension: Option<f64>,
}

impl RpArm {
    /// The initial joint state `(r(0), θ(0))`, eq. (6).
    pub fn initial_joints(&self) -> (f64, f64) {
        (
            self.start.norm() - self.link,
            self.start.y.atan2(self.start.x),
        )
    }
}

/// The target disk `T` of Definition 1.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Target {
    /// The equilibrium point `e = (p1, p2)`.
    pub center: Vec2,
    /// `r_t` (default 0.1, > 0).
    pub radius: f64,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum ObstacleShape {
    Ellipse,
    Circle,
}

/// A fixed elliptical obstacle `FO_l` of Definition 2, possibly rotated.
///
/// A circle is an ellipse with equal semi-axes; `shape` only records how it
/// was written.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Obstacle {
    pub label: Option<String>,
    pub shape: ObstacleShape,
    /// `(o_1l, o_2l)`.
    pub center: Vec2,
    /// The semi-axes `(a_l, b_l)` before inflation by the robot radius (> 0).
    pub semi_axes: Vec2,
    /// Rotation of the `a` axis from the x axis, radians (0 = the paper's case).
    pub angle: f64,
    /// This obstacle's own sensing margin, overriding the scenario's.
    pub d_max: Option<f64>,
    /// How `center` and `angle` follow the time, when they do (the fields
    /// above then hold their values at `t = 0`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub motion: Option<Motion>,
    /// The obstacle's block in the source.
    pub span: Span,
}

impl Obstacle {
    /// The label when it has one, else `#index` (0-based, source order).
    pub fn display_name(&self, index: usize) -> String {
        match &self.label {
            Some(label) => format!("\"{label}\""),
            None => format!("#{index}"),
        }
    }
    /// The sensing margin in force for this obstacle.
    pub fn effective_d_max(&self, scenario_d_max: f64) -> f64 {
        self.d_max.unwrap_or(scenario_d_max)
    }
}

/// A wall (issue 14): the points within `width` of a curve, avoided by the
/// minimum-distance technique (the paper's law sees, at each point, a
/// circle of radius `width` about the nearest point of the curve).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Wall {
    pub label: Option<String>,
    pub curve: Curve,
    /// `w` (> 0): the distance from the curve to the wall's surface, half
    /// the wall's thickness, before inflation by the robot radius.
    pub width: f64,
    /// This wall's own sensing margin, overriding the scenario's.
    pub d_max: Option<f64>,
    /// How a segment's ends or an arc's centre and angles follow the time,
    /// when they do (`curve` then holds the curve at `t = 0`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub motion: Option<Motion>,
    /// The wall's block in the source.
    pub span: Span,
}

/// The curve a wall surrounds; its nearest-point geometry is in
/// `curve.rs`, the one place per kind.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(tag = "shape", rename_all = "snake_case")]
pub enum Curve {
    /// The segment from `from` to `to` (a zero-length one is a point).
    Segment { from: Vec2, to: Vec2 },
    /// The chain through `points` (two or more), back to the first when
    /// `closed`.
    Polyline { points: Vec<Vec2>, closed: bool },
    /// The arc of the circle about `center` with `radius` (> 0), running
    /// counter-clockwise from angle `from` to `to` (radians), sweeping
    /// `(to − from) mod 2π` (> 0).
    Arc {
        center: Vec2,
        radius: f64,
        from: f64,
        to: f64,
    },
}

impl Wall {
    /// The label when it has one, else `wall#index` (0-based among walls),
    /// as the run's outputs name it.
    pub fn display_name(&self, index: usize) -> String {
        match &self.label {
            Some(label) => format!("\"{label}\""),
            None => format!("wall#{index}"),
        }
    }
    /// The sensing margin in force for this wall.
    pub fn effective_d_max(&self, scenario_d_max: f64) -> f64 {
        self.d_max.unwrap_or(scenario_d_max)
    }
}

impl Curve {
    /// `segment`, `polyline` or `arc`, as written in the language.
    pub fn kind_name(&self) -> &'static str {
        match self {
            Curve::Segment { .. } => "segment",
            Curve::Polyline { .. } => "polyline",
            Curve::Arc { .. } => "arc",
        }
    }
}

/// The axis-aligned rectangle the robot is meant to stay in.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Workspace {
    pub min: Vec2,
    pub max: Vec2,
    /// False when the rectangle was derived (bounding box plus a margin).
    pub explicit: bool,
}

impl Workspace {
    pub fn contains(&self, p: Vec2) -> bool {
        p.x >= self.min.x && p.x <= self.max.x && p.y >= self.min.y && p.y <= self.max.y
    }
}

/// A navigation law and its parameters: the `law` block. Each law's formula
/// is in its own file under `src/dynamics/laws/`; `docs/laws.md` compares them.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(tag = "name", rename_all = "snake_case")]
pub enum Law {
    /// The paper's law, eq. (2)–(5), with the rule that chooses the side to
    /// turn to.
    Paper { turn: Turn },
    /// Khatib's artificial potential field (1986): gain `eta` (> 0) and
    /// influence distance `rho0` (> 0; each obstacle's `d_max` when absent).
    Apf { eta: f64, rho0: Option<f64> },
    /// A control-barrier-function safety filter (Ames et al. 2017) with
    /// class-K gain `gamma` (> 0).
    Cbf { gamma: f64 },
    /// The Rimon–Koditschek navigation function (1992) with exponent
    /// `kappa` (> 0).
    Navigation { kappa: f64 },
}

/// How the paper's law picks `β_l`, the side it turns to at obstacle `l`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Turn {
    /// The paper's rule, from `f_l = (x − o_l) × (e − x)`.
    #[default]
    Centre,
    /// From `g_l = ∇R_l × (e − x)`: the side the boundary slopes away to.
    Gradient,
}

impl Default for Law {
    fn default() -> Self {
        Law::Paper { turn: Turn::Centre }
    }
}

impl Law {
    pub const DEFAULT_ETA: f64 = 1.0;
    pub const DEFAULT_GAMMA: f64 = 1.0;
    pub const DEFAULT_KAPPA: f64 = 4.0;

    /// `paper`, `apf`, `cbf` or `navigation`, as written in the language.
    pub fn name(&self) -> &'static str {
        match self {
            Law::Paper { .. } => "paper",
            Law::Apf { .. } => "apf",
            Law::Cbf { .. } => "cbf",
            Law::Navigation { .. } => "navigation",
        }
    }
}

impl Turn {
    /// `centre` or `gradient`, as written in the language.
    pub fn name(self) -> &'static str {
        match self {
            Turn::Centre => "centre",
            Turn::Gradient => "gradient",
        }
    }
}

/// The law as `--law` takes it back: `paper`, `paper { turn = "gradient" }`,
/// `apf { eta = 2  rho0 = 1 }`; parameters at their defaults are left out.
impl std::fmt::Display for Law {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        let mut parameters: Vec<String> = Vec::new();
        match *self {
            Law::Paper { turn } if turn != Turn::default() => {
                parameters.push(format!("turn = \"{}\"", turn.name()));
            }
            Law::Paper { .. } => {}
            Law::Apf { eta, rho0 } => {
                if eta != Law::DEFAULT_ETA {
                    parameters.push(format!("eta = {eta}"));
                }
                if let Some(rho0) = rho0 {
                    parameters.push(format!("rho0 = {rho0}"));
                }
            }
            Law::Cbf { gamma } if gamma != Law::DEFAULT_GAMMA => {
                parameters.push(format!("gamma = {gamma}"));
            }
            Law::Navigation { kappa } if kappa != Law::DEFAULT_KAPPA => {
                parameters.push(format!("kappa = {kappa}"));
            }
            Law::Cbf { .. } | Law::Navigation { .. } => {}
        }
        write!(f, "{}", self.name())?;
        if !parameters.is_empty() {
            write!(f, " {{ {} }}", parameters.join("  "))?;
        }
        Ok(())
    }
}

/// Integrator choice and its settings, each with a documented default.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(tag = "method", rename_all = "snake_case")]
pub enum SolverSettings {
    /// The classical fixed-step fourth-order Runge–Kutta scheme the paper uses.
    Rk4 {
        /// Step size (default 0.01, > 0).
        dt: f64,
        /// Simulated time limit (default 1000, > 0).
        t_max: f64,
        /// Distance from the target centre that counts as converged (default 1e-3, > 0).
        tolerance: f64,
    },
    /// Dormand–Prince 5(4) with error control.
    Dopri5 {
        /// Relative tolerance (default 1e-8, > 0).
        rtol: f64,
        /// Absolute tolerance (default 1e-10, > 0).
        atol: f64,
        /// Simulated time limit (default 1000, > 0).
        t_max: f64,
        /// Distance from the target centre that counts as converged (default 1e-3, > 0).
        tolerance: f64,
    },
}

impl Default for SolverSettings {
    fn default() -> Self {
        SolverSettings::Rk4 {
            dt: SolverSettings::DEFAULT_DT,
            t_max: SolverSettings::DEFAULT_T_MAX,
            tolerance: SolverSettings::DEFAULT_TOLERANCE,
        }
    }
}

impl SolverSettings {
    pub const DEFAULT_DT: f64 = 0.01;
    pub const DEFAULT_T_MAX: f64 = 1000.0;
    pub const DEFAULT_TOLERANCE: f64 = 1e-3;
    pub const DEFAULT_RTOL: f64 = 1e-8;
    pub const DEFAULT_ATOL: f64 = 1e-10;
    /// The solver's default cap on integrator steps (`solver::Limits`),
    /// here so that validation can warn when `t_max / dt` exceeds it.
    pub const MAX_STEPS: u64 = 100_000_000;

    pub fn t_max(&self) -> f64 {
        match self {
            SolverSettings::Rk4 { t_max, .. } | SolverSettings::Dopri5 { t_max, .. } => *t_max,
        }
    }
    pub fn tolerance(&self) -> f64 {
        match self {
            SolverSettings::Rk4 { tolerance, .. } | SolverSettings::Dopri5 { tolerance, .. } => {
                *tolerance
            }
        }
    }
    /// `rk4` or `dopri5`, as written in the language.
    pub fn method_name(&self) -> &'static str {
        match self {
            SolverSettings::Rk4 { .. } => "rk4",
            SolverSettings::Dopri5 { .. } => "dopri5",
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn file(text: &str) -> ScenarioFile {
        crate::model::compile("test.nav", text.as_bytes())
            .unwrap_or_else(|diagnostics| panic!("{diagnostics}"))
            .file
    }

    const ONE: &str = r#"scenario "one" {
        d_max = 1
        robot point_mass { start = (0, 0) }
        target { center = (10, 0) }
      }"#;

    #[test]
    fn only_scenario_takes_the_one_and_names_several() {
        assert_eq!(file(ONE).only_scenario().map(|s| s.name), Ok("one".into()));
        let swept = r#"scenario "two" {
            sweep d in [1, 2]
            d_max = d
            robot point_mass { start = (0, 0) }
            target { center = (10, 0) }
          }"#;
        let error = file(swept).only_scenario().expect_err("two instances");
        assert_eq!(
            error.to_string(),
            "the file holds 2 scenarios (two[d=1], two[d=2]), not one"
        );
        let none = ScenarioFile { scenarios: vec![] };
        assert_eq!(none.only_scenario(), Err(NotOneScenario::None));
    }
}
