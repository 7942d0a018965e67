//! Moving obstacles in the paper's law (issue 14, part 2): ellipses and
//! walls whose position and orientation follow the simulation time `t`.
//!
//! At time `t` a moving obstacle is the fixed obstacle it is at that
//! instant: the law (5) sums its term `α_l β_l / R_l` with the geometry of
//! `t`, evaluated at each integrator stage's own time. This is the law
//! applied to the instantaneous geometry; the paper's analysis (Theorem 2)
//! covers fixed obstacles only, so `L` may rise (a moving obstacle can push
//! the robot back) and the audit reports that as information.
//!
//! The terms go after the static ellipses' and walls', moving ellipses
//! first, each list in increasing source index: [`TermSum`] does the
//! arithmetic of the walls' own sum.
//!
//! **Spatial index.** With [`INDEX_MIN_MOVING`] or more moving obstacles,
//! each gets, per time window `[kΔ, (k+1)Δ]`, a box holding its sensing zone
//! at every time of the window: the interval bounds of its centre (or of
//! its curve's points) over the window ([`TimeExpr::bounds`], rigorous),
//! grown by its reach. A query at time `t` looks the point up in the grid of
//! `t`'s window, rebuilt when a query's time leaves it; candidates come
//! ascending, so the sum is the plain scan's to the last bit.
//!
//! An RP arm's body test ([`MovingField::first_touching_segment`]) reads
//! the same boxes from [`BOXES_MIN_MOVING`] moving obstacles on: only those whose box
//! meets the body's box are tested (through the grid from
//! [`INDEX_MIN_MOVING`] on), and the first one touching is the plain scan's.

use std::cell::RefCell;

use super::field::Probe;
use super::grid::{Aabb, ZoneGrid};
use super::shape::{EllipseShape, QuadraticForm};
use super::walls::{Sensed, TermSum, WallShape};
use super::ObstacleId;
use crate::model::{Curve, Obstacle, TimeExpr, Turn, Vec2, Wall};

/// From this many moving obstacles on, queries go through the swept-box
/// index; below, a plain scan is cheaper.
pub const INDEX_MIN_MOVING: usize = 32;

/// From this many moving obstacles on, the arm's body test skips those
/// whose swept box misses the body's; one obstacle alone gains nothing
/// from its box (`examples/moving/arm.nav`, whose one circle stays by the
/// body, ran +9 % instructions with it: docs/performance.md).
pub const BOXES_MIN_MOVING: usize = 2;

/// The length `Δ` of the index's time windows. An obstacle's box grows by
/// the distance it travels in a window, so `Δ` is short against the time an
/// obstacle takes to cross its own size at the speeds scenarios use (about
/// the robot's), and long against a step, so a run rebuilds the grid once
/// every `Δ / dt` steps.
pub const WINDOW: f64 = 0.5;

/// The longest adaptive step among moving obstacles
/// ([`super::System::max_step`]): an obstacle of reach 0.5 at speed 10
/// still takes two such steps to cross a point, so a collision or a zone
/// visit is seen at a stage or step end.
pub const MAX_STEP: f64 = 0.05;

/// Zone fingerprints of moving obstacles start here, apart from the static
/// ellipses' indices and the walls' keys.
const MOVING_KEY_BASE: u64 = 1 << 61;

/// Relative padding of a reach disk: the zone test evaluates `D < 1`, the
/// disk test `‖d‖² < reach²`; the padding keeps the disk from cutting a
/// zone point off by rounding.
const REACH_PAD: f64 = 1e-6;

/// A moving ellipse, inflated by the robot radius.
#[derive(Debug, Clone)]
struct MovingEllipse {
    /// Its index among the scenario's ellipses.
    id: usize,
    center: [TimeExpr; 2],
    /// `None` when only the centre moves: the forms are then fixed.
    angle: Option<TimeExpr>,
    /// The shape at `t = 0` (semi-axes inflated, `d_max`, body form).
    shape: EllipseShape,
    zone: QuadraticForm,
    /// `max(a, b) + d_max`, padded: the zone lies in the disk of this
    /// radius about the centre.
    reach: f64,
}

/// A moving wall's curve: the moving parts as trees (constant trees for the
/// parts that do not move).
#[derive(Debug, Clone)]
enum MovingCurve {
    Segment {
        from: [TimeExpr; 2],
        to: [TimeExpr; 2],
    },
    Arc {
        center: [TimeExpr; 2],
        radius: f64,
        from: TimeExpr,
        to: TimeExpr,
    },
}

#[derive(Debug, Clone)]
struct MovingWall {
    /// Its index among the scenario's walls.
    id: usize,
    curve: MovingCurve,
    /// The wall at `t = 0`, inflated.
    shape: WallShape,
}

/// The moving obstacles of a scenario as one robot sees them.
#[derive(Debug, Clone)]
pub struct MovingField {
    ellipses: Vec<MovingEllipse>,
    walls: Vec<MovingWall>,
    turn: Option<Turn>,
    lookup: Lookup,
    /// The swept boxes of the last time window queried. A run's system is
    /// its own, so the cell is never shared between threads.
    window: RefCell<Option<Window>>,
}

/// How a field's queries find the obstacles that may matter.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Lookup {
    /// Every obstacle, every query: the reference the others are tested
    /// against.
    Scan,
    /// Swept boxes for the arm's body test; the law's sums scan (from
    /// [`BOXES_MIN_MOVING`] to [`INDEX_MIN_MOVING`], where a scan is
    /// cheaper than a grid).
    Boxes,
    /// The swept boxes' grid for every query.
    Grid,
}

/// The index of one time window `[kΔ, (k+1)Δ]`: each obstacle's swept box
/// (`None`: unbounded), and their grid when the field is [`Lookup::Grid`].
#[derive(Debug, Clone)]
struct Window {
    k: i64,
    boxes: Vec<Option<Aabb>>,
    grid: Option<ZoneGrid>,
}

/// A moving obstacle's distance measure at one point and time: the
/// barrier `R`, its gradient in `x`, and its rate `∂R/∂t` at fixed `x`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TimedBarrier {
    pub value: f64,
    pub gradient: Vec2,
    pub rate: f64,
}

/// The relative time step `δ` of [`MovingField::barrier`]'s one-sided
/// difference, taken only where a motion's speed is unbounded (no error
/// bound holds there; the central difference this step was chosen for,
/// `∝ ε^{1/3}`, was the rate everywhere before the exact one).
pub const RATE_STEP: f64 = 6e-6;

/// The moving field's share of the law at one point.
pub type MovingSum = TermSum<ObstacleId>;

impl MovingField {
    /// The moving ones of `obstacles` and `walls` (source order) for a robot
    /// of radius `robot_radius` with scenario margin `d_max`.
    pub fn new(obstacles: &[Obstacle], walls: &[Wall], robot_radius: f64, d_max: f64) -> Self {
        let ellipses: Vec<MovingEllipse> = obstacles
            .iter()
            .enumerate()
            .filter_map(|(id, obstacle)| {
                let motion = obstacle.motion.as_ref()?;
                let shape = EllipseShape::new(obstacle, robot_radius, d_max);
                let (a, b) = (shape.semi_axes.x, shape.semi_axes.y);
                Some(MovingEllipse {
                    id,
                    center: motion.pair_exprs("center", obstacle.center),
                    angle: motion
                        .get("angle")
                        .map(|_| motion.number_expr("angle", 0.0)),
                    zone: QuadraticForm::ellipse(a + shape.d_max, b + shape.d_max, shape.angle),
                    reach: (a.max(b) + shape.d_max) * (1.0 + REACH_PAD),
                    shape,
                })
            })
            .collect();
        let walls: Vec<MovingWall> = walls
            .iter()
            .enumerate()
            .filter_map(|(id, wall)| {
                let motion = wall.motion.as_ref()?;
                let curve = match wall.curve {
                    Curve::Segment { from, to } => MovingCurve::Segment {
                        from: motion.pair_exprs("from", from),
                        to: motion.pair_exprs("to", to),
                    },
                    Curve::Arc {
                        center,
                        radius,
                        from,
                        to,
                    } => MovingCurve::Arc {
                        center: motion.pair_exprs("center", center),
                        radius,
                        from: motion.number_expr("from", from),
                        to: motion.number_expr("to", to),
                    },
                    // A polyline's points are constant (`motion.rs`).
                    Curve::Polyline { .. } => return None,
                };
                Some(MovingWall {
                    id,
                    curve,
                    shape: WallShape::new(wall, robot_radius, d_max),
                })
            })
            .collect();
        let lookup = match ellipses.len() + walls.len() {
            n if n >= INDEX_MIN_MOVING => Lookup::Grid,
            n if n >= BOXES_MIN_MOVING => Lookup::Boxes,
            _ => Lookup::Scan,
        };
        MovingField {
            ellipses,
            walls,
            turn: Some(Turn::Centre),
            lookup,
            window: RefCell::new(None),
        }
    }

    /// The same field choosing `β` by `turn` (`None`: no turning).
    pub fn with_turn(mut self, turn: Option<Turn>) -> Self {
        self.turn = turn;
        self
    }

    /// The same field scanning every moving obstacle at every query: the
    /// reference its index is tested against.
    pub fn without_index(mut self) -> Self {
        self.lookup = Lookup::Scan;
        self
    }

    pub fn len(&self) -> usize {
        self.ellipses.len() + self.walls.len()
    }

    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// The moving obstacles, ellipses then walls, each in source order.
    pub fn ids(&self) -> impl Iterator<Item = ObstacleId> + '_ {
        let ellipses = self.ellipses.iter().map(|m| ObstacleId::Ellipse(m.id));
        ellipses.chain(self.walls.iter().map(|m| ObstacleId::Wall(m.id)))
    }

    /// The sum `sum + Σ α β / R` over the moving obstacles whose sensing
    /// zone holds `x` at time `t`, with target `e`.
    pub fn accumulate(&self, t: f64, sum: f64, x: Vec2, e: Vec2) -> MovingSum {
        let mut acc = MovingSum::starting_at(sum);
        let mut add = |k: usize| {
            if let Some(sensed) = self.sense(k, t, x, e) {
                acc.add(self.id(k), MOVING_KEY_BASE + k as u64, sensed);
            }
        };
        self.for_each_near(t, t, x, x, &mut add);
        acc
    }

    /// Visits, ascending, the moving obstacles (by position in [`ids`](Self::ids))
    /// whose sensing zone may hold `p` or `q` at some time of `[t0, t1]`.
    pub fn for_each_near(&self, t0: f64, t1: f64, p: Vec2, q: Vec2, visit: &mut dyn FnMut(usize)) {
        if self.lookup != Lookup::Grid {
            (0..self.len()).for_each(visit);
            return;
        }
        self.in_window(t0, t1, |window| {
            match window.and_then(|w| w.grid.as_ref()) {
                Some(grid) => grid.for_each_near_either(p, q, visit),
                None => (0..self.len()).for_each(visit),
            }
        });
    }

    /// `query` of the window holding `[t0, t1]`, built if the last query's
    /// was another; of `None` for a span across windows, or a time no
    /// window holds (NaN, huge): there every obstacle may matter.
    fn in_window<R>(&self, t0: f64, t1: f64, query: impl FnOnce(Option<&Window>) -> R) -> R {
        let k = (t0 / WINDOW).floor();
        let fits = k.abs() < 1e15 && t1 <= (k + 1.0) * WINDOW;
        if !fits {
            return query(None);
        }
        let k = k as i64;
        if self
            .window
            .borrow()
            .as_ref()
            .is_none_or(|window| window.k != k)
        {
            *self.window.borrow_mut() = Some(self.window(k));
        }
        query(self.window.borrow().as_ref())
    }

    /// The grid of window `k`: each obstacle's box over `[kΔ, (k+1)Δ]`.
    fn window(&self, k: i64) -> Window {
        let (t0, t1) = (k as f64 * WINDOW, (k + 1) as f64 * WINDOW);
        let ellipses = self.ellipses.iter().map(|m| {
            let (lo, hi) = pair_bounds(&m.center, t0, t1);
            grown(lo, hi, m.reach)
        });
        let walls = self.walls.iter().map(|m| {
            let reach = (m.shape.width + m.shape.d_max) * (1.0 + REACH_PAD);
            match &m.curve {
                MovingCurve::Segment { from, to } => {
                    let (a, b) = (pair_bounds(from, t0, t1), pair_bounds(to, t0, t1));
                    grown(a.0.inf(&b.0), a.1.sup(&b.1), reach)
                }
                MovingCurve::Arc { center, radius, .. } => {
                    let (lo, hi) = pair_bounds(center, t0, t1);
                    grown(lo, hi, reach + radius * (1.0 + REACH_PAD))
                }
            }
        });
        let boxes: Vec<Option<Aabb>> = ellipses.chain(walls).collect();
        let grid = (self.lookup == Lookup::Grid).then(|| ZoneGrid::over_boxes(&boxes));
        Window { k, boxes, grid }
    }

    /// The id of the `k`-th moving obstacle (in [`ids`](Self::ids)).
    pub fn id(&self, k: usize) -> ObstacleId {
        match self.ellipses.get(k) {
            Some(m) => ObstacleId::Ellipse(m.id),
            None => ObstacleId::Wall(self.walls[k - self.ellipses.len()].id),
        }
    }

    /// The position in [`ids`](Self::ids) of `id`, when it moves.
    fn position(&self, id: ObstacleId) -> Option<usize> {
        match id {
            ObstacleId::Ellipse(l) => self.ellipses.iter().position(|m| m.id == l),
            ObstacleId::Wall(w) => self
                .walls
                .iter()
                .position(|m| m.id == w)
                .map(|k| k + self.ellipses.len()),
            _ => None,
        }
    }

    /// Obstacle `k` at time `t`, sensed at `x`.
    #[inline]
    fn sense(&self, k: usize, t: f64, x: Vec2, e: Vec2) -> Option<Sensed> {
        match self.ellipses.get(k) {
            Some(m) => {
                let center = at(&m.center, t);
                let d = x - center;
                // Outside the reach disk the zone test fails anyway; it
                // saves a rotating ellipse its sine and cosine. A centre a
                // motion leaves undefined (NaN) is not outside: its NaN
                // terms end the run as a numerical error.
                if d.norm_squared() >= m.reach * m.reach {
                    return None;
                }
                let (body, zone) = m.forms(t);
                let zone_value = zone.value(d);
                if zone_value >= 1.0 {
                    return None;
                }
                Some(Sensed {
                    zone: zone_value,
                    side: self.ellipse_side(body, d, e - x),
                    body: body.value(d) - 1.0,
                })
            }
            None => {
                let wall = self.wall_at(k, t);
                match wall.is_finite() {
                    true => wall.sense(x, e, self.turn),
                    // Undefined at `t`: NaN terms, a numerical error.
                    false => Some(Sensed {
                        zone: f64::NAN,
                        side: f64::NAN,
                        body: f64::NAN,
                    }),
                }
            }
        }
    }

    /// The quantity whose sign gives `β` for an ellipse with body `body` at
    /// offset `d` (as the static field's `side`).
    fn ellipse_side(&self, body: QuadraticForm, d: Vec2, goal: Vec2) -> f64 {
        use super::laws::paper as law;
        match self.turn {
            Some(Turn::Centre) => law::side(d, goal),
            Some(Turn::Gradient) => law::side(body.gradient(d), goal),
            None => 0.0,
        }
    }

    /// Moving wall `k` (a position in [`ids`](Self::ids)) at time `t`.
    fn wall_at(&self, k: usize, t: f64) -> WallShape {
        let m = &self.walls[k - self.ellipses.len()];
        let curve = match &m.curve {
            MovingCurve::Segment { from, to } => Curve::Segment {
                from: at(from, t),
                to: at(to, t),
            },
            MovingCurve::Arc {
                center,
                radius,
                from,
                to,
            } => Curve::Arc {
                center: at(center, t),
                radius: *radius,
                from: from.at(t),
                to: to.at(t),
            },
        };
        m.shape.moved_to(curve)
    }

    /// Moving ellipse `k` at time `t`, as the other code sees an ellipse.
    fn ellipse_at(&self, k: usize, t: f64) -> EllipseShape {
        let m = &self.ellipses[k];
        let (body, _) = m.forms(t);
        EllipseShape {
            center: at(&m.center, t),
            angle: m.angle.as_ref().map_or(m.shape.angle, |angle| angle.at(t)),
            body,
            ..m.shape
        }
    }

    /// The moving ellipses at time `t`, in the order of [`ids`](Self::ids).
    pub fn ellipses_at(&self, t: f64) -> impl Iterator<Item = EllipseShape> + '_ {
        (0..self.ellipses.len()).map(move |k| self.ellipse_at(k, t))
    }

    /// The moving walls at time `t`, in the order of [`ids`](Self::ids).
    pub fn walls_at(&self, t: f64) -> impl Iterator<Item = WallShape> + '_ {
        (self.ellipses.len()..self.len()).map(move |k| self.wall_at(k, t))
    }

    /// How many of the moving obstacles are ellipses (they come first in
    /// [`ids`](Self::ids)).
    pub fn ellipse_count(&self) -> usize {
        self.ellipses.len()
    }

    /// Whether some moving obstacle's geometry is undefined at time `t`: a
    /// motion left its centre, angle or curve NaN (`sqrt(1 − t)` after
    /// `t = 1`). The one answer every law reads: the paper's sum turns NaN
    /// through [`Self::accumulate`]'s terms, the other laws' evaluation at a
    /// step's end is [`Steering::UNDEFINED`](super::laws::Steering::UNDEFINED),
    /// so each run ends as a numerical error (not finite) at the step that
    /// reaches `t`.
    pub fn undefined_at(&self, t: f64) -> bool {
        let ellipse = |m: &MovingEllipse| {
            let angle = m.angle.as_ref().map_or(0.0, |angle| angle.at(t));
            !(at(&m.center, t).iter().all(|c| c.is_finite()) && angle.is_finite())
        };
        self.ellipses.iter().any(ellipse)
            || (self.ellipses.len()..self.len()).any(|k| !self.wall_at(k, t).is_finite())
    }

    /// The first moving obstacle (in [`ids`](Self::ids)) the segment `a`–`b`
    /// touches at time `t` (an RP arm's body), ellipses then walls: the
    /// first of those whose swept box meets the segment's.
    pub fn first_touching_segment(&self, t: f64, a: Vec2, b: Vec2) -> Option<ObstacleId> {
        let touching = |k: usize| self.touches_segment(k, t, a, b);
        let scan = || (0..self.len()).find(|&k| touching(k));
        let first = match self.lookup {
            Lookup::Scan => scan(),
            Lookup::Boxes | Lookup::Grid => match Aabb::padded(a.inf(&b), a.sup(&b)) {
                Some(segment_box) => self.in_window(t, t, |window| match window {
                    Some(window) => window.first_meeting(&segment_box, touching),
                    None => scan(),
                }),
                None => scan(),
            },
        };
        Some(self.id(first?))
    }

    /// Whether moving obstacle `k` touches the segment `a`–`b` at time `t`.
    #[inline]
    fn touches_segment(&self, k: usize, t: f64, a: Vec2, b: Vec2) -> bool {
        match k < self.ellipses.len() {
            true => self.ellipse_at(k, t).touches_segment(a, b),
            false => self.wall_at(k, t).touches_segment(a, b),
        }
    }

    /// The first moving obstacle (in [`ids`](Self::ids)) with `R(x) ≤ depth`
    /// at time `t`, each wall tested against its box first.
    pub fn first_inside(&self, t: f64, x: Vec2, depth: f64) -> Option<ObstacleId> {
        let ellipse = (0..self.ellipses.len()).find(|&k| self.body_value(k, t, x) <= depth);
        let inside_wall = |&k: &usize| {
            let wall = self.wall_at(k, t);
            wall.within(x, wall.width) && wall.body_value(x) <= depth
        };
        let k = ellipse.or_else(|| (self.ellipses.len()..self.len()).find(inside_wall))?;
        Some(self.id(k))
    }

    /// `R(x)` of moving obstacle `k` (a position in [`ids`](Self::ids)) at time `t`.
    pub fn body_value(&self, k: usize, t: f64, x: Vec2) -> f64 {
        match self.ellipses.get(k) {
            Some(m) => m.forms(t).0.value(x - at(&m.center, t)) - 1.0,
            None => self.wall_at(k, t).body_value(x),
        }
    }

    /// `R`, `∇R` and `∂R/∂t` (at fixed `x`) of moving obstacle `k` at `x`
    /// and time `t`: the time-varying barrier of the CBF filter. `R` depends
    /// on `t` through the obstacle's pose alone, so `∂R/∂t = −∇R · v` with
    /// `v` the velocity of the obstacle's point at `x`: for an ellipse the
    /// rigid motion's `ċ + θ̇ J (x − c)` ([`MovingEllipse::velocity_at`]),
    /// for a wall that of the curve's nearest point
    /// ([`MovingCurve::velocity_at`]), the velocities exact from the
    /// motion's trees ([`TimeExpr::at_with_rate`]). Where the motion's
    /// speed is unbounded at `t` (`sqrt(t)` at `t = 0`), the rate is the
    /// mean one over the next `δ =` [`RATE_STEP`]`·max(1, |t|)`,
    /// `(R(t + δ) − R(t)) / δ`.
    pub fn barrier(&self, k: usize, t: f64, x: Vec2) -> TimedBarrier {
        let (value, gradient, velocity) = match self.ellipses.get(k) {
            Some(m) => {
                let shape = self.ellipse_at(k, t);
                let velocity = m.velocity_at(t, x - shape.center);
                (shape.body_value(x), shape.body_gradient(x), velocity)
            }
            None => {
                let (wall, curve) = (
                    self.wall_at(k, t),
                    &self.walls[k - self.ellipses.len()].curve,
                );
                let nearest = wall.curve.nearest(x);
                let (value, gradient) = wall.body_at_offset(x - nearest);
                (value, gradient, curve.velocity_at(t, nearest))
            }
        };
        let exact = -gradient.dot(&velocity);
        let rate = match exact.is_finite() {
            true => exact,
            false => {
                let delta = RATE_STEP * t.abs().max(1.0);
                (self.body_value(k, t + delta, x) - value) / delta
            }
        };
        TimedBarrier {
            value,
            gradient,
            rate,
        }
    }

    /// `D − 1`, `f` and `R` of moving obstacle `id` at `x` and time `t`;
    /// `None` when `id` does not move.
    pub fn probe(&self, t: f64, id: ObstacleId, x: Vec2, e: Vec2) -> Option<Probe> {
        let k = self.position(id)?;
        if k >= self.ellipses.len() {
            return Some(self.wall_at(k, t).probe(x, e, self.turn));
        }
        let m = &self.ellipses[k];
        let d = x - at(&m.center, t);
        let (body, zone) = m.forms(t);
        Some(Probe {
            zone: zone.value(d) - 1.0,
            side: self.ellipse_side(body, d, e - x),
            body: body.value(d) - 1.0,
        })
    }

    /// The Euclidean distance from `x` to moving obstacle `id` (inflated)
    /// at time `t`; `None` when `id` does not move.
    pub fn gap(&self, t: f64, id: ObstacleId, x: Vec2) -> Option<f64> {
        let k = self.position(id)?;
        Some(match k < self.ellipses.len() {
            true => self.ellipse_at(k, t).nearest(x).distance,
            false => self.wall_at(k, t).gap(x),
        })
    }
}

impl Window {
    /// The least `k` with `touching(k)` among the obstacles whose box
    /// meets `region` (every obstacle touching something in `region` is
    /// one of them). The grid's cells hold a box once each, and a box in
    /// several cells is met again: the least is kept, not the first seen.
    fn first_meeting(&self, region: &Aabb, touching: impl Fn(usize) -> bool) -> Option<usize> {
        let meets = |k: usize| self.boxes[k].is_none_or(|b| b.overlaps(region));
        let Some(grid) = &self.grid else {
            return (0..self.boxes.len()).find(|&k| meets(k) && touching(k));
        };
        let mut first: Option<usize> = None;
        grid.for_each_overlapping(region, |k| {
            if first.is_none_or(|f| k < f) && meets(k) && touching(k) {
                first = Some(k);
            }
        });
        first
    }
}

impl MovingCurve {
    /// The velocity at time `t` of the curve's point `p` (on the curve at
    /// `t`) as the curve moves: a segment's point at `s ∈ [0, 1]` along it
    /// moves by `A' + s (B' − A')`, an arc's at the fraction `s` of its sweep
    /// by `C' + J (p − C) (from' + s (to' − from'))`. The nearest point's
    /// own slide along the curve is not in it: `δ²` is least there, so the
    /// slide changes it only to second order (Danskin's theorem), and at an
    /// end the end's own motion carries it.
    fn velocity_at(&self, t: f64, p: Vec2) -> Vec2 {
        match self {
            MovingCurve::Segment { from, to } => {
                let ((a, a_rate), (b, b_rate)) = (with_rate(from, t), with_rate(to, t));
                let along = b - a;
                let length_squared = along.norm_squared();
                let s = match length_squared > 0.0 {
                    true => ((p - a).dot(&along) / length_squared).clamp(0.0, 1.0),
                    false => 0.0,
                };
                a_rate + (b_rate - a_rate) * s
            }
            MovingCurve::Arc {
                center, from, to, ..
            } => {
                let (c, c_rate) = with_rate(center, t);
                let ((from, from_rate), (to, to_rate)) = (from.at_with_rate(t), to.at_with_rate(t));
                let offset = p - c;
                let s = sweep_fraction(offset.y.atan2(offset.x), from, to);
                c_rate + Vec2::new(-offset.y, offset.x) * (from_rate + s * (to_rate - from_rate))
            }
        }
    }
}

/// Where `angle` lies in the arc's sweep from `from` to `to`
/// counter-clockwise, as a fraction in `[0, 1]`; an angle outside (an end
/// rounded past itself) is at the nearer end, and a sweep of 0 at `from`.
fn sweep_fraction(angle: f64, from: f64, to: f64) -> f64 {
    use std::f64::consts::TAU;
    let (sweep, along) = ((to - from).rem_euclid(TAU), (angle - from).rem_euclid(TAU));
    match along <= sweep {
        true if sweep > 0.0 => along / sweep,
        true => 0.0,
        false if TAU - along < along - sweep => 0.0,
        false => 1.0,
    }
}

impl MovingEllipse {
    /// The velocity at time `t` of the body's point at offset `d` from its
    /// centre: `ċ + θ̇ J d`, with `J d = (−d_y, d_x)` the quarter turn.
    fn velocity_at(&self, t: f64, d: Vec2) -> Vec2 {
        let (_, center_rate) = with_rate(&self.center, t);
        let turn_rate = self.angle.as_ref().map_or(0.0, |a| a.at_with_rate(t).1);
        center_rate + Vec2::new(-d.y, d.x) * turn_rate
    }

    /// The body's and the zone's forms at time `t`.
    #[inline]
    fn forms(&self, t: f64) -> (QuadraticForm, QuadraticForm) {
        let Some(angle) = &self.angle else {
            return (self.shape.body, self.zone);
        };
        let (angle, (a, b), d_max) = (
            angle.at(t),
            (self.shape.semi_axes.x, self.shape.semi_axes.y),
            self.shape.d_max,
        );
        (
            QuadraticForm::ellipse(a, b, angle),
            QuadraticForm::ellipse(a + d_max, b + d_max, angle),
        )
    }
}

/// The point of a pair of trees at `t`.
#[inline]
fn at(pair: &[TimeExpr; 2], t: f64) -> Vec2 {
    Vec2::new(pair[0].at(t), pair[1].at(t))
}

/// The point of a pair of trees at `t` and its velocity there.
fn with_rate(pair: &[TimeExpr; 2], t: f64) -> (Vec2, Vec2) {
    let ((x, dx), (y, dy)) = (pair[0].at_with_rate(t), pair[1].at_with_rate(t));
    (Vec2::new(x, y), Vec2::new(dx, dy))
}

/// The box of a pair of trees over `[t0, t1]`, `(lo, hi)`.
fn pair_bounds(pair: &[TimeExpr; 2], t0: f64, t1: f64) -> (Vec2, Vec2) {
    let (x, y) = (pair[0].bounds(t0, t1), pair[1].bounds(t0, t1));
    (Vec2::new(x.0, y.0), Vec2::new(x.1, y.1))
}

/// `[lo, hi]` grown by `reach` on every side, and by a little more than
/// the rounding of the zone tests, or `None` (everywhere) when it is not
/// finite.
fn grown(lo: Vec2, hi: Vec2, reach: f64) -> Option<Aabb> {
    let magnitude = lo.abs().sup(&hi.abs()).max();
    let pad = Vec2::repeat(reach * (1.0 + REACH_PAD) + magnitude * 8.0 * f64::EPSILON);
    let (min, max) = (lo - pad, hi + pad);
    let finite = min.iter().chain(max.iter()).all(|c| c.is_finite());
    finite.then_some(Aabb { min, max })
}
