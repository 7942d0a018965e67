//! `navsim gen`: random valid scenarios that respect the paper's Assumption 1.
//!
//! [`generate`] turns [`GenSettings`] and a file index into a [`Generated`]
//! scenario: the typed [`Scenario`] and the `.nav` text that compiles to it.
//! Each index draws from its own ChaCha stream of the seed, so file `i` is
//! the same whatever the count, the thread that made it, or the machine:
//! sampling uses only navsim's own mapping from the stream to numbers
//! ([`RandomStream`]) and IEEE arithmetic (no transcendental functions
//! decide anything), and every number is rounded to a short decimal before
//! any check, so the text and the model agree exactly.
//!
//! # What "valid" means here (our reading of Assumption 1)
//! Every obstacle is an ellipse whose sensing zone (semi-axes `a + d_max`,
//! `b + d_max`) lies inside the disk of radius `max(a, b) + d_max`. Those
//! disks keep at least [`GenSettings::gap`] apart from each other, from the
//! start point, from the target disk, from the workspace border (they lie
//! inside it) and, for the arm, from the link's own sensing disk of radius
//! `link + d_max` around the base. So sensing zones never overlap, the
//! robot starts and ends outside every sensing zone, and there is always a
//! corridor at least `gap` wide between any two zones.
//!
//! With `--shapes` some obstacles are walls ([`ShapeKind`]): a segment or
//! an arc of width `w`, whose sensing zone (the points within `w + d_max`
//! of its curve) lies inside the disk about the segment's midpoint or the
//! arc's centre of radius (half-length or arc radius) `+ w + d_max`; those
//! disks are placed like the ellipses', so the same promise holds.

mod draw;
mod nav_text;
mod placement;
mod wall_rules;

use std::fmt;
use std::str::FromStr;

use crate::model::{
    Curve, FleetRobot, Law, Motion, Obstacle, ObstacleShape, PointMass, Robot, RpArm, Scenario,
    SolverSettings, Target, TimeValue, Vec2, Wall, Workspace, MAX_ROBOTS,
};
pub use draw::RandomStream;
use placement::DiskGrid;
pub(crate) use wall_rules::{sensing_disk, wall_reaches, wall_sizes_fit, wall_widths};

/// The most obstacles one file may hold, the language's own limit.
pub const MAX_OBSTACLES: usize = 1_000_000;

/// How many draws one obstacle (or the start, or the target) may take
/// before the workspace is declared too crowded.
const ATTEMPTS_PER_PLACEMENT: usize = 10_000;

/// Settings of one `navsim gen` run; every field's default is documented.
#[derive(Debug, Clone, PartialEq)]
pub struct GenSettings {
    /// How many files the run writes; it sets the zero padding of the names.
    pub count: usize,
    /// Seed of the whole run (file `i` uses ChaCha stream `i` of it).
    pub seed: u64,
    /// Obstacles per file, drawn uniformly from the range.
    pub obstacles: ObstacleCount,
    /// `point_mass` (default) or `rp_arm`.
    pub robot: RobotKind,
    /// Side of the square workspace; `None` (default) picks
    /// [`GenSettings::default_workspace_side`] for the largest obstacle count.
    pub workspace: Option<f64>,
    /// The sensing margin written as the scenario's `d_max` (default 1).
    pub d_max: f64,
    /// Free space kept between any two sensing zones, start, target and
    /// border (default 0.5): the corridor Assumption 1 asks for.
    pub gap: f64,
    /// Semi-axes are drawn uniformly from `[min, max]` (default 0.5 to 2.5).
    pub semi_axes: (f64, f64),
    /// Radius of the target disk (default 0.5, as in the paper's figures).
    pub target_radius: f64,
    /// Point-mass robots per file (default 1: the single-robot form); more
    /// write a fleet of labelled robots `r0`, `r1`, … of radius
    /// [`FLEET_ROBOT_RADIUS`], each with its own target.
    pub robots: usize,
    /// The fraction of the ellipses that move (default 0): each chosen one
    /// swings back and forth along a random direction about its place,
    /// `center = c + A·u·sin(ω t)` with `A` its larger semi-axis, `u` a unit
    /// vector and `ω` in `[0.1, 0.5]`; at `t = 0` it is where Assumption 1
    /// put it, afterwards it may cross others' zones and the robot's way.
    pub moving: f64,
    /// The kinds each obstacle is drawn from, uniformly (default: ellipses
    /// only, which draws no kind at all, so the files are those of earlier
    /// releases).
    pub shapes: Vec<ShapeKind>,
}

/// A kind of obstacle `gen --shapes` may draw.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, clap::ValueEnum)]
#[value(rename_all = "snake_case")]
pub enum ShapeKind {
    Ellipse,
    /// A wall about a segment, its half-length drawn like a semi-axis.
    Segment,
    /// A wall about an arc sweeping 1 to 4.7 radians, its radius drawn like
    /// a semi-axis.
    Arc,
}

impl ShapeKind {
    pub fn name(self) -> &'static str {
        match self {
            ShapeKind::Ellipse => "ellipse",
            ShapeKind::Segment => "segment",
            ShapeKind::Arc => "arc",
        }
    }
}

/// The radius of every robot of a generated fleet.
pub const FLEET_ROBOT_RADIUS: f64 = 0.3;

impl Default for GenSettings {
    fn default() -> Self {
        GenSettings {
            count: 1,
            seed: 0,
            obstacles: ObstacleCount { min: 5, max: 5 },
            robot: RobotKind::PointMass,
            workspace: None,
            d_max: 1.0,
            gap: 0.5,
            semi_axes: (0.5, 2.5),
            target_radius: 0.5,
            moving: 0.0,
            shapes: vec![ShapeKind::Ellipse],
            robots: 1,
        }
    }
}

impl GenSettings {
    /// 30 (the paper's workspace) for up to 9 obstacles, then `10·√K`
    /// rounded up, which keeps about a third of the area inside sensing
    /// zones whatever K is.
    pub fn default_workspace_side(obstacles: usize) -> f64 {
        (10.0 * (obstacles as f64).sqrt()).ceil().max(30.0)
    }

    pub fn workspace_side(&self) -> f64 {
        self.workspace
            .unwrap_or_else(|| Self::default_workspace_side(self.obstacles.max))
    }

    /// `gen_0042.nav`: zero-padded to the width of the last index (at least 4).
    pub fn file_name(&self, index: usize) -> String {
        format!("{}.nav", self.scenario_name(index))
    }

    fn scenario_name(&self, index: usize) -> String {
        let width = self.count.saturating_sub(1).to_string().len().max(4);
        format!("gen_{index:0width$}")
    }
}

/// A fixed obstacle count `K`, or a range written `A..B` (half-open, as
/// the language's `for`) or `A..=B`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct ObstacleCount {
    /// Inclusive bounds.
    pub min: usize,
    pub max: usize,
}

impl FromStr for ObstacleCount {
    type Err = String;

    fn from_str(text: &str) -> Result<Self, String> {
        let number = |part: &str| {
            part.trim()
                .parse::<usize>()
                .map_err(|_| format!("`{part}` is not a whole number"))
        };
        let (min, max) = if let Some((low, high)) = text.split_once("..=") {
            (number(low)?, number(high)?)
        } else if let Some((low, high)) = text.split_once("..") {
            let (low, high) = (number(low)?, number(high)?);
            if high <= low {
                return Err(format!("the range {text} is empty (A..B excludes B)"));
            }
            (low, high - 1)
        } else {
            let count = number(text)?;
            (count, count)
        };
        if min > max {
            return Err(format!("the range {text} is empty"));
        }
        if max > MAX_OBSTACLES {
            return Err(format!("at most {MAX_OBSTACLES} obstacles per file"));
        }
        Ok(ObstacleCount { min, max })
    }
}

impl fmt::Display for ObstacleCount {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        if self.min == self.max {
            write!(f, "{}", self.min)
        } else {
            write!(f, "{}..={}", self.min, self.max)
        }
    }
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
#[value(rename_all = "snake_case")]
pub enum RobotKind {
    PointMass,
    RpArm,
}

impl RobotKind {
    pub fn name(self) -> &'static str {
        match self {
            RobotKind::PointMass => "point_mass",
            RobotKind::RpArm => "rp_arm",
        }
    }
}

/// One generated scenario: the model, and the `.nav` text that compiles to it.
#[derive(Debug, Clone, PartialEq)]
pub struct Generated {
    pub file_name: String,
    pub scenario: Scenario,
    pub text: String,
}

#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum GenError {
    #[error(
        "file {index}: could not place {what} after {ATTEMPTS_PER_PLACEMENT} tries \
         in a {side}×{side} workspace; give a larger --workspace or fewer obstacles"
    )]
    Crowded {
        index: usize,
        what: String,
        side: f64,
    },
    #[error("invalid settings: {0}")]
    Settings(String),
}

/// Generates file `index` of the run described by `settings`.
pub fn generate(settings: &GenSettings, index: usize) -> Result<Generated, GenError> {
    check_settings(settings)?;
    let mut random = RandomStream::new(settings.seed, index as u64);
    let layout = Layout::sample(settings, index, &mut random)?;
    let mut scenario = layout.scenario(settings.scenario_name(index));
    set_in_motion(&mut scenario, settings, index);
    let text = nav_text::render(&header(settings, index), &mut scenario);
    Ok(Generated {
        file_name: settings.file_name(index),
        scenario,
        text,
    })
}

/// Sets [`GenSettings::moving`] of the ellipses swinging, drawn from a
/// stream of their own so that the layout is the same with or without.
fn set_in_motion(scenario: &mut Scenario, settings: &GenSettings, index: usize) {
    if settings.moving <= 0.0 {
        return;
    }
    let mut random = RandomStream::new(settings.seed ^ MOVING_STREAM, index as u64);
    for obstacle in &mut scenario.obstacles {
        if random.unit() >= settings.moving {
            continue;
        }
        let direction = random.in_range(0.0..std::f64::consts::PI);
        let amplitude = obstacle.semi_axes.max();
        let (ax, ay) = (
            round_to(amplitude * direction.cos(), 1000.0),
            round_to(amplitude * direction.sin(), 1000.0),
        );
        let omega = round_to(random.in_range(SWING_FREQUENCIES), 100.0);
        let mut motion = Motion::default();
        motion.insert("center", swing(obstacle.center, Vec2::new(ax, ay), omega));
        obstacle.motion = Some(motion);
    }
}

/// The frequencies `ω` of gen's swings (rounded to hundredths, so both
/// ends may come out).
pub(crate) const SWING_FREQUENCIES: std::ops::Range<f64> = 0.1..0.5;

/// Gen's swing of a point about `center`: `c + a·sin(ω t)` in each
/// coordinate, written as gen writes it (the amplitudes `a` to
/// thousandths, `ω` to hundredths, as drawn).
pub(crate) fn swing(center: Vec2, amplitude: Vec2, omega: f64) -> TimeValue {
    let (cx, cy, ax, ay) = (center.x, center.y, amplitude.x, amplitude.y);
    let text = format!("({cx} + {ax}*sin({omega}*t), {cy} + {ay}*sin({omega}*t))");
    TimeValue::parse(&text).expect("a swing is a valid moving point")
}

/// Salt of the seed of the stream that chooses the moving ellipses.
const MOVING_STREAM: u64 = 0x6d6f_7669_6e67;

/// The comment atop each file: how to make it again.
fn header(settings: &GenSettings, index: usize) -> String {
    let workspace = match settings.workspace {
        Some(side) => format!(" --workspace {side}"),
        None => String::new(),
    };
    let (shapes, drawn) = match settings.shapes[..] {
        [ShapeKind::Ellipse] => (String::new(), "ellipses".to_owned()),
        _ => {
            let names: Vec<&str> = settings.shapes.iter().map(|kind| kind.name()).collect();
            let plural: Vec<String> = names.iter().map(|name| format!("{name}s")).collect();
            let drawn = match plural.split_last() {
                Some((last, [])) => last.clone(),
                Some((last, rest)) => format!("{} and {last}", rest.join(", ")),
                None => String::new(),
            };
            (format!(" --shapes {}", names.join(",")), drawn)
        }
    };
    let moving = match settings.moving > 0.0 {
        true => format!(" --moving {}", settings.moving),
        false => String::new(),
    };
    let robots = match settings.robots {
        1 => String::new(),
        count => format!(" --robots {count}"),
    };
    format!(
        "navsim gen --seed {} --obstacles {} --robot {}{workspace}{shapes}{moving}{robots}: file {index}\n\
         Random {drawn} whose sensing zones (d_max = {}) keep {} apart (Assumption 1).",
        settings.seed,
        settings.obstacles,
        settings.robot.name(),
        settings.d_max,
        settings.gap,
    )
}

fn check_settings(settings: &GenSettings) -> Result<(), GenError> {
    let positive = |value: f64, name: &str| {
        if value.is_finite() && value > 0.0 {
            Ok(())
        } else {
            Err(GenError::Settings(format!("{name} must be positive")))
        }
    };
    positive(settings.workspace_side(), "the workspace side")?;
    positive(settings.d_max, "d_max")?;
    positive(settings.gap, "the gap")?;
    positive(settings.semi_axes.0, "the smallest semi-axis")?;
    positive(settings.target_radius, "the target radius")?;
    if !(0.0..=1.0).contains(&settings.moving) {
        return Err(GenError::Settings(
            "--moving must be a fraction from 0 to 1".into(),
        ));
    }
    if !(1..=MAX_ROBOTS).contains(&settings.robots) {
        return Err(GenError::Settings(format!(
            "--robots takes 1 to {MAX_ROBOTS} robots"
        )));
    }
    if settings.robots > 1 && settings.robot == RobotKind::RpArm {
        return Err(GenError::Settings(
            "a fleet (--robots > 1) is made of point masses, not rp_arm".into(),
        ));
    }
    if !(settings.semi_axes.1 >= settings.semi_axes.0 && settings.semi_axes.1.is_finite()) {
        return Err(GenError::Settings("the semi-axis range is empty".into()));
    }
    if settings.shapes.is_empty() {
        return Err(GenError::Settings("--shapes names no kind".into()));
    }
    let walls = settings
        .shapes
        .iter()
        .any(|&kind| kind != ShapeKind::Ellipse);
    if walls && settings.robot == RobotKind::RpArm {
        return Err(GenError::Settings(
            "an rp_arm can't avoid walls: give --shapes ellipse with --robot rp_arm".into(),
        ));
    }
    Ok(())
}

/// The sampled geometry of one scenario, before it is named and written.
struct Layout {
    min: Vec2,
    max: Vec2,
    robot: Robot,
    target: Vec2,
    d_max: f64,
    target_radius: f64,
    obstacles: Vec<(Vec2, Vec2, f64)>,
    /// The start and target of every robot of a fleet; empty for one robot.
    fleet: Vec<(Vec2, Vec2)>,
    walls: Vec<Wall>,
}

/// A wall's curve drawn for a width; `None` to draw again.
type DrawnCurve = Option<Curve>;

/// One drawn obstacle.
enum Drawn {
    /// `(center, semi_axes, angle)`.
    Ellipse(Vec2, Vec2, f64),
    Wall(Wall),
}

impl Layout {
    fn sample(
        settings: &GenSettings,
        index: usize,
        random: &mut RandomStream,
    ) -> Result<Layout, GenError> {
        let side = settings.workspace_side();
        let (min, max) = match settings.robot {
            RobotKind::PointMass => (Vec2::zeros(), Vec2::new(side, side)),
            RobotKind::RpArm => (Vec2::new(-side, -side) / 2.0, Vec2::new(side, side) / 2.0),
        };
        let mut sampler = Sampler {
            settings,
            index,
            random,
            min,
            max,
            // The arm's base and link, as a disk everything keeps clear of.
            base_keep_out: match settings.robot {
                RobotKind::PointMass => None,
                RobotKind::RpArm => Some(arm_link(side) + settings.d_max),
            },
            arm_body: None,
            grid: DiskGrid::new(
                min,
                max,
                (settings.semi_axes.1 + settings.d_max).max(settings.target_radius),
                settings.gap,
            ),
        };
        let fleet_radius = match settings.robots {
            1 => 0.0,
            _ => FLEET_ROBOT_RADIUS,
        };
        let (start, target) = sampler.start_and_target(fleet_radius)?;
        if settings.robot == RobotKind::RpArm {
            sampler.arm_body = Some(Curve::Segment {
                from: Vec2::zeros(),
                to: start,
            });
        }
        let mut fleet = Vec::new();
        if settings.robots > 1 {
            fleet.push((start, target));
            for _ in 1..settings.robots {
                fleet.push(sampler.start_and_target(fleet_radius)?);
            }
        }
        let count = sampler
            .random
            .count(settings.obstacles.min..=settings.obstacles.max);
        let (mut obstacles, mut walls) = (Vec::new(), Vec::new());
        for _ in 0..count {
            match sampler.shape()? {
                Drawn::Ellipse(center, semi_axes, angle) => {
                    obstacles.push((center, semi_axes, angle))
                }
                Drawn::Wall(wall) => walls.push(wall),
            }
        }
        let robot = match settings.robot {
            RobotKind::PointMass => Robot::PointMass(PointMass {
                start,
                speed: 1.0,
                radius: 0.0,
            }),
            RobotKind::RpArm => Robot::RpArm(RpArm {
                link: arm_link(side),
                start,
                speed: 1.0,
                max_extension: None,
            }),
        };
        Ok(Layout {
            min,
            max,
            robot,
            target,
            d_max: settings.d_max,
            target_radius: settings.target_radius,
            obstacles,
            walls,
            fleet,
        })
    }

    fn scenario(self, name: String) -> Scenario {
        let target = |center| Target {
            center,
            radius: self.target_radius,
        };
        let fleet: Vec<FleetRobot> = self
            .fleet
            .iter()
            .enumerate()
            .map(|(i, &(start, center))| FleetRobot {
                label: format!("r{i}"),
                robot: PointMass {
                    start,
                    speed: 1.0,
                    radius: FLEET_ROBOT_RADIUS,
                },
                target: target(center),
                span: Default::default(),
            })
            .collect();
        let robot = match fleet.first() {
            Some(first) => Robot::PointMass(first.robot.clone()),
            None => self.robot.clone(),
        };
        let distance = fleet
            .iter()
            .map(|r| (r.robot.start - r.target.center).norm())
            .fold((self.robot.start() - self.target).norm(), f64::max);
        Scenario {
            name,
            sweep: Vec::new(),
            law: Law::default(),
            solver: SolverSettings::Rk4 {
                dt: 0.01,
                t_max: time_limit(distance / self.robot.speed()),
                tolerance: 1e-3,
            },
            robot,
            target: target(self.target),
            d_max: self.d_max,
            walls: self.walls,
            fleet,
            obstacles: self
                .obstacles
                .into_iter()
                .map(|(center, semi_axes, angle)| Obstacle {
                    label: None,
                    shape: ObstacleShape::Ellipse,
                    center,
                    semi_axes,
                    angle,
                    d_max: None,
                    motion: None,
                    span: Default::default(),
                })
                .collect(),
            workspace: Workspace {
                min: self.min,
                max: self.max,
                explicit: true,
            },
            span: Default::default(),
        }
    }
}

/// The arm's fixed link: 5 as in the paper's Fig. 4, shorter in small workspaces.
fn arm_link(side: f64) -> f64 {
    (side / 6.0).min(5.0)
}

/// Simulated time allowed: 40 time units per unit of straight-line travel
/// time (rounded up to a hundred, at least 1000). Undisturbed, the robot
/// needs `T·ln(D/tolerance)` with `T = D/|v0|`, which is under `16·T` for
/// any workspace below 10⁴, so a timeout means a real detour or a stall.
fn time_limit(straight_travel_time: f64) -> f64 {
    ((40.0 * straight_travel_time / 100.0).ceil() * 100.0).max(1000.0)
}

struct Sampler<'a> {
    settings: &'a GenSettings,
    index: usize,
    random: &'a mut RandomStream,
    min: Vec2,
    max: Vec2,
    base_keep_out: Option<f64>,
    /// The arm's body at its start, from the base to the end-effector: the
    /// obstacles keep a gap clear of it (one across it does not compile,
    /// `navsim::arm_body_across_obstacle`). `None` for a point mass.
    arm_body: Option<Curve>,
    grid: DiskGrid,
}

impl Sampler<'_> {
    /// Start and target at least half the workspace apart, both clear of the
    /// arm's link; each becomes a disk the obstacles keep away from. A
    /// robot of a fleet (`robot_radius > 0`) also keeps its start and
    /// target a gap away from the other robots' (the grid), so that no two
    /// disks overlap at the start nor at the targets.
    fn start_and_target(&mut self, robot_radius: f64) -> Result<(Vec2, Vec2), GenError> {
        let target_radius = self.settings.target_radius;
        let apart = robot_radius > 0.0;
        let start = self.retry("the start", |s| {
            let point = s.point_inside(robot_radius);
            let fits = !apart || s.grid.fits(point, robot_radius);
            (fits && s.keeps_clear(point, robot_radius)).then_some(point)
        })?;
        self.grid.insert(start, robot_radius);
        let min_distance = (self.max.x - self.min.x) / 2.0;
        let target = self.retry("the target", |s| {
            let point = s.point_inside(target_radius);
            let far = (point - start).norm_squared() >= min_distance * min_distance;
            let fits = !apart || s.grid.fits(point, target_radius.max(robot_radius));
            (far && fits && s.keeps_clear(point, target_radius)).then_some(point)
        })?;
        self.grid.insert(target, target_radius);
        Ok((start, target))
    }

    /// One obstacle of a kind drawn from the settings' shapes (no draw
    /// when there is only one kind).
    fn shape(&mut self) -> Result<Drawn, GenError> {
        let kinds = &self.settings.shapes;
        let kind = match kinds.len() {
            1 => kinds[0],
            n => kinds[self.random.count(0..=n - 1)],
        };
        match kind {
            ShapeKind::Ellipse => {
                let (center, semi_axes, angle) = self.ellipse()?;
                Ok(Drawn::Ellipse(center, semi_axes, angle))
            }
            ShapeKind::Segment => self.wall("a segment", Self::segment).map(Drawn::Wall),
            ShapeKind::Arc => self.wall("an arc", Self::arc).map(Drawn::Wall),
        }
    }

    /// One ellipse `(center, semi_axes, angle)` whose sensing disk fits.
    fn ellipse(&mut self) -> Result<(Vec2, Vec2, f64), GenError> {
        let (smallest, largest) = self.settings.semi_axes;
        let d_max = self.settings.d_max;
        let obstacle = self.retry("an obstacle", |s| {
            let semi_axes = Vec2::new(
                round_to(s.random.in_closed_range(smallest..=largest), 100.0),
                round_to(s.random.in_closed_range(smallest..=largest), 100.0),
            );
            let angle = round_to(s.random.in_range(0.0..std::f64::consts::PI), 1000.0);
            let radius = semi_axes.x.max(semi_axes.y) + d_max;
            let center = s.point_inside(radius);
            let clear = s.keeps_clear(center, radius) && s.grid.fits(center, radius);
            clear.then_some((center, semi_axes, angle, radius))
        })?;
        let (center, semi_axes, angle, radius) = obstacle;
        self.grid.insert(center, radius);
        Ok((center, semi_axes, angle))
    }

    /// One wall whose sensing disk ([`sensing_disk`]) fits: `curve` draws,
    /// for a width `w`, a curve reaching at most the largest semi-axis less
    /// `w` from the disk's centre, so every disk is within the grid's
    /// largest radius.
    fn wall(
        &mut self,
        what: &str,
        curve: fn(&mut Self, f64) -> DrawnCurve,
    ) -> Result<Wall, GenError> {
        let d_max = self.settings.d_max;
        let (wall, center, radius) = self.retry(what, |s| {
            let width = round_to(s.random.in_closed_range(wall_widths(s.settings)), 100.0);
            let wall = Wall {
                label: None,
                curve: curve(s, width)?,
                width,
                d_max: None,
                motion: None,
                span: Default::default(),
            };
            let (center, radius) = sensing_disk(&wall, d_max);
            let clear = s.keeps_clear(center, radius) && s.grid.fits(center, radius);
            clear.then_some((wall, center, radius))
        })?;
        self.grid.insert(center, radius);
        Ok(wall)
    }

    /// A segment through a centre, half as long as a semi-axis less
    /// `width`: its ends are the centre plus and minus an offset drawn in
    /// a square (no angle, so no transcendental function), rounded to
    /// hundredths, and its half-length is measured on the rounded ends.
    fn segment(&mut self, width: f64) -> DrawnCurve {
        let reaches = wall_reaches(self.settings, width);
        let longest = *reaches.end();
        let mut offset = || round_to(self.random.in_closed_range(-longest..=longest), 100.0);
        let half = Vec2::new(offset(), offset());
        let center = self.point_inside(half.norm() + width + self.settings.d_max);
        let (from, to) = (round(center + half), round(center - half));
        reaches
            .contains(&((from - to).norm() / 2.0))
            .then_some(Curve::Segment { from, to })
    }

    /// An arc about a centre with a radius drawn like a semi-axis less
    /// `width`, from an angle in `[0, 2π)` sweeping 1 to 4.7 radians, every
    /// number rounded to thousandths of a radian.
    fn arc(&mut self, width: f64) -> DrawnCurve {
        let radius = round_to(
            self.random
                .in_closed_range(wall_reaches(self.settings, width)),
            100.0,
        );
        let from = round_to(self.random.in_range(0.0..std::f64::consts::TAU), 1000.0);
        let sweep = self.random.in_closed_range(ARC_SWEEPS);
        let to = match round_to(from + sweep, 1000.0) {
            to if to >= std::f64::consts::TAU => round_to(to - std::f64::consts::TAU, 1000.0),
            to => to,
        };
        let center = self.point_inside(radius + width + self.settings.d_max);
        (radius > 0.0).then_some(Curve::Arc {
            center,
            radius,
            from,
            to,
        })
    }

    /// A point whose disk of `radius` plus the gap lies inside the workspace,
    /// rounded to hundredths (so it may fall outside; callers check the fit).
    fn point_inside(&mut self, radius: f64) -> Vec2 {
        let inset = radius + self.settings.gap;
        let coordinate = |random: &mut RandomStream, low: f64, high: f64| {
            if low < high {
                round_to(random.in_range(low..high), 100.0)
            } else {
                f64::NAN // no room: every check against NaN fails
            }
        };
        let x = coordinate(self.random, self.min.x + inset, self.max.x - inset);
        let y = coordinate(self.random, self.min.y + inset, self.max.y - inset);
        Vec2::new(x, y)
    }

    fn keeps_clear(&self, center: Vec2, radius: f64) -> bool {
        let inside_workspace = center.x - radius >= self.min.x
            && center.x + radius <= self.max.x
            && center.y - radius >= self.min.y
            && center.y + radius <= self.max.y;
        let clear = match self.base_keep_out {
            None => true,
            Some(keep_out) => {
                let reach = keep_out + radius + self.settings.gap;
                center.norm_squared() >= reach * reach
            }
        };
        let off_body = self.arm_body.as_ref().is_none_or(|body| {
            let reach = radius + self.settings.gap;
            (center - body.nearest(center)).norm_squared() >= reach * reach
        });
        inside_workspace && clear && off_body
    }

    fn retry<T>(
        &mut self,
        what: &str,
        mut attempt: impl FnMut(&mut Self) -> Option<T>,
    ) -> Result<T, GenError> {
        (0..ATTEMPTS_PER_PLACEMENT)
            .find_map(|_| attempt(self))
            .ok_or_else(|| GenError::Crowded {
                index: self.index,
                what: what.to_string(),
                side: self.max.x - self.min.x,
            })
    }
}

/// The sweeps `(to − from) mod 2π` gen draws arcs with, radians.
pub(crate) const ARC_SWEEPS: std::ops::RangeInclusive<f64> = 1.0..=4.7;

/// Both coordinates rounded to hundredths.
pub(crate) fn round(point: Vec2) -> Vec2 {
    Vec2::new(round_to(point.x, 100.0), round_to(point.y, 100.0))
}

/// `value` rounded to a multiple of `1/scale`, never `-0`, so that its
/// shortest decimal form parses back to exactly the same `f64`.
pub(crate) fn round_to(value: f64, scale: f64) -> f64 {
    (value * scale).round() / scale + 0.0
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn obstacle_counts_parse_like_the_language_ranges() {
        assert_eq!("7".parse(), Ok(ObstacleCount { min: 7, max: 7 }));
        assert_eq!("5..10".parse(), Ok(ObstacleCount { min: 5, max: 9 }));
        assert_eq!("5..=10".parse(), Ok(ObstacleCount { min: 5, max: 10 }));
        assert!("5..5".parse::<ObstacleCount>().is_err());
        assert!("ten".parse::<ObstacleCount>().is_err());
        assert!("2000000".parse::<ObstacleCount>().is_err());
    }

    #[test]
    fn rounded_numbers_print_as_short_decimals() {
        assert_eq!(round_to(-0.0001, 100.0).to_string(), "0");
        assert_eq!(round_to(12.3456, 100.0).to_string(), "12.35");
        assert_eq!(round_to(0.1 + 0.2, 1000.0).to_string(), "0.3");
    }

    #[test]
    fn time_limit_rounds_up_to_a_hundred_with_a_floor() {
        assert_eq!(time_limit(1.0), 1000.0);
        assert_eq!(time_limit(30.01), 1300.0);
    }
}
