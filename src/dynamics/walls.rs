//! Walls in the paper's law, by the minimum-distance technique (issue 14;
//! Raghuwaiya, Sharma & Vanualailai 2018): at a point `x` a wall of width
//! `w` about a curve `C` is the paper's circle of radius `w` centred at the
//! curve's nearest point `c(x)`. With `d = x − c(x)` and `δ = ‖d‖`:
//!
//! ```text
//! R_w = δ²/w² − 1                  (distance measure, > 0 outside)
//! D_w = δ²/(w + d_max)²            (sensing zone: D_w < 1)
//! f_w = d × (e − x)                (β_w = +1 if f_w ≤ 0, −1 if f_w > 0)
//! ```
//!
//! inflated like every obstacle: `w → w + r_p`. The forms are those of
//! [`QuadraticForm::ellipse`] with equal axes, evaluated on `d`, so a
//! zero-length segment is the paper's circle to the last bit. The terms go
//! through the very functions of [`super::laws::paper`].
//!
//! Walls are a plain list beside the ellipses' SIMD groups: a field without
//! walls pays one emptiness test. Each wall is first tested against its box
//! (the curve's bounding box grown by `w + d_max`), outside of which `D_w ≥ 1`
//! and nothing is computed. From [`INDEX_MIN_OBSTACLES`] walls on, those
//! boxes (padded) go into a [`ZoneGrid`] of their own, and a point visits
//! only the walls whose box may hold it, in increasing index, each still
//! tested against its exact box: the same terms in the same order as the
//! scan, so the same bits.

use super::field::{Probe, ZoneKey, INDEX_MIN_OBSTACLES};
use super::grid::{Aabb, ZoneGrid};
use super::laws::paper as law;
use super::shape::QuadraticForm;
use crate::model::{Curve, Turn, Vec2, Wall};

/// One wall, inflated, as the law sees it.
#[derive(Debug, Clone, PartialEq)]
pub struct WallShape {
    pub curve: Curve,
    /// `w + r_p`.
    pub width: f64,
    pub d_max: f64,
    /// `R_w = body.value(d) − 1`.
    body: QuadraticForm,
    /// `D_w = zone.value(d)`.
    zone: QuadraticForm,
    /// The curve's bounding box `(min, max)`.
    bounds: (Vec2, Vec2),
    /// The box outside which `D_w ≥ 1`.
    reach_min: Vec2,
    reach_max: Vec2,
}

impl WallShape {
    pub fn new(wall: &Wall, robot_radius: f64, scenario_d_max: f64) -> Self {
        let width = wall.width + robot_radius;
        let d_max = wall.effective_d_max(scenario_d_max);
        let (min, max) = wall.curve.bounds();
        let reach = Vec2::repeat(width + d_max);
        WallShape {
            curve: wall.curve.clone(),
            width,
            d_max,
            body: QuadraticForm::ellipse(width, width, 0.0),
            zone: QuadraticForm::ellipse(width + d_max, width + d_max, 0.0),
            bounds: (min, max),
            reach_min: min - reach,
            reach_max: max + reach,
        }
    }

    /// `d = x − c(x)`, the offset from the curve's nearest point.
    pub fn offset(&self, x: Vec2) -> Vec2 {
        x - self.curve.nearest(x)
    }

    /// `R_w(x)`.
    pub fn body_value(&self, x: Vec2) -> f64 {
        self.body.value(self.offset(x)) - 1.0
    }

    /// Whether the curve is defined: a motion may leave it NaN at a time.
    /// (Its bounds can't say: `min` and `max` pass NaN over.)
    pub fn is_finite(&self) -> bool {
        let finite = |p: &Vec2| p.iter().all(|c| c.is_finite());
        match &self.curve {
            Curve::Segment { from, to } => finite(from) && finite(to),
            Curve::Polyline { points, .. } => points.iter().all(finite),
            Curve::Arc {
                center,
                radius,
                from,
                to,
            } => finite(center) && radius.is_finite() && from.is_finite() && to.is_finite(),
        }
    }

    /// The same wall about `curve` (a moving wall at some time).
    pub fn moved_to(&self, curve: Curve) -> WallShape {
        let (min, max) = curve.bounds();
        let reach = Vec2::repeat(self.width + self.d_max);
        WallShape {
            curve,
            width: self.width,
            d_max: self.d_max,
            body: self.body,
            zone: self.zone,
            bounds: (min, max),
            reach_min: min - reach,
            reach_max: max + reach,
        }
    }

    /// `D_w`, the side and `R_w` at `x` for target `e`, when `x` is in the
    /// wall's sensing zone.
    #[inline]
    pub fn sense(&self, x: Vec2, e: Vec2, turn: Option<Turn>) -> Option<Sensed> {
        if !self.may_sense(x) {
            return None;
        }
        let d = self.offset(x);
        let zone = self.zone.value(d);
        if zone >= 1.0 {
            return None;
        }
        Some(Sensed {
            zone,
            side: self.side(d, e - x, turn),
            body: self.body.value(d) - 1.0,
        })
    }

    /// `D_w − 1`, `f_w` and `R_w` at `x`.
    pub fn probe(&self, x: Vec2, e: Vec2, turn: Option<Turn>) -> Probe {
        let d = self.offset(x);
        Probe {
            zone: self.zone.value(d) - 1.0,
            side: self.side(d, e - x, turn),
            body: self.body.value(d) - 1.0,
        }
    }

    /// The Euclidean distance from `x` to the inflated wall (0 inside).
    pub fn gap(&self, x: Vec2) -> f64 {
        (self.offset(x).norm() - self.width).max(0.0)
    }

    /// The quantity whose sign gives `β_w` at offset `d` with goal offset
    /// `goal = e − x`: `f_w`, or `∇R_w × (e − x)` for `turn = "gradient"`
    /// (the same sign: `∇R_w = 2d/w²` points along `d`).
    fn side(&self, d: Vec2, goal: Vec2, turn: Option<Turn>) -> f64 {
        match turn {
            Some(Turn::Centre) => law::side(d, goal),
            Some(Turn::Gradient) => law::side(self.body.gradient(d), goal),
            None => 0.0,
        }
    }

    /// `(R_w(x), ∇R_w(x))` with `∇R_w = 2d/w²`: the gradient of the squared
    /// distance to the curve, valid wherever the nearest point is unique
    /// (it jumps across the medial axis of a concave wall).
    pub fn body_value_and_gradient(&self, x: Vec2) -> (f64, Vec2) {
        self.body_at_offset(self.offset(x))
    }

    /// `(R_w, ∇R_w)` at offset `d` from the curve's nearest point.
    pub fn body_at_offset(&self, d: Vec2) -> (f64, Vec2) {
        (self.body.value(d) - 1.0, self.body.gradient(d))
    }

    /// The Euclidean distance `ρ_w = δ − w` from `x` to the inflated wall
    /// (0 inside it) and the outward normal `n_w = d/δ` (0 on the curve,
    /// where no direction is outward).
    pub fn distance_and_normal(&self, x: Vec2) -> (f64, Vec2) {
        let d = self.offset(x);
        let delta = d.norm();
        let normal = if delta > 0.0 {
            d / delta
        } else {
            Vec2::zeros()
        };
        ((delta - self.width).max(0.0), normal)
    }

    /// Whether the segment `a`–`b` meets the inflated wall (an RP arm's
    /// body): the curve is within `w` of it. Its box is tested first.
    pub fn touches_segment(&self, a: Vec2, b: Vec2) -> bool {
        let (min, max) = (
            self.bounds.0.add_scalar(-self.width),
            self.bounds.1.add_scalar(self.width),
        );
        let (lo, hi) = (a.inf(&b), a.sup(&b));
        let boxes_meet = lo.x <= max.x && hi.x >= min.x && lo.y <= max.y && hi.y >= min.y;
        boxes_meet && self.curve.squared_distance_to_segment(a, b) <= self.width * self.width
    }

    /// Whether `x` is in the curve's box grown by `margin` (boundary
    /// included): outside it the curve is further than `margin` away.
    pub fn within(&self, x: Vec2, margin: f64) -> bool {
        let (min, max) = (
            self.bounds.0.add_scalar(-margin),
            self.bounds.1.add_scalar(margin),
        );
        x.x >= min.x && x.x <= max.x && x.y >= min.y && x.y <= max.y
    }

    /// Whether `x` is in the box outside of which `D_w ≥ 1`.
    fn may_sense(&self, x: Vec2) -> bool {
        x.x > self.reach_min.x
            && x.x < self.reach_max.x
            && x.y > self.reach_min.y
            && x.y < self.reach_max.y
    }
}

/// The walls of a scenario, with the turn rule of the law.
#[derive(Debug, Clone)]
pub struct WallField {
    shapes: Vec<WallShape>,
    turn: Option<Turn>,
    /// The walls' sensing boxes on a grid, with many walls.
    index: Option<ZoneGrid>,
}

/// What a list of obstacles adds at one point: the paper's sum continued
/// past the ones before, and the facts the solver keeps for events and
/// clearance, naming obstacles by `Id`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TermSum<Id> {
    pub sum: f64,
    /// The first obstacle (lowest index) with `R ≤ 0`.
    pub inside: Option<Id>,
    /// The smallest `R` among obstacles whose sensing zone holds the point.
    pub min_r: f64,
    pub nearest: Option<Id>,
    /// The fingerprint of the sensing zones holding the point.
    pub zones: ZoneKey,
}

/// What the walls add at one point (walls named by their index).
pub type WallSum = TermSum<usize>;

/// One obstacle sensed at a point: `D`, the turn rule's side (`f`) and `R`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Sensed {
    pub zone: f64,
    pub side: f64,
    pub body: f64,
}

impl<Id: Copy> TermSum<Id> {
    /// Nothing added yet to `sum`.
    pub fn starting_at(sum: f64) -> Self {
        TermSum {
            sum,
            inside: None,
            min_r: f64::INFINITY,
            nearest: None,
            zones: ZoneKey::default(),
        }
    }

    /// Adds the term `α β / R` of obstacle `id` (fingerprint `key`), sensed
    /// inside its zone.
    #[inline]
    pub fn add(&mut self, id: Id, key: u64, sensed: Sensed) {
        let Sensed { zone, side, body } = sensed;
        if body <= 0.0 && self.inside.is_none() {
            self.inside = Some(id);
        }
        let beta = law::beta(side);
        self.sum += law::avoidance_term(zone, beta, body);
        if body < self.min_r {
            (self.min_r, self.nearest) = (body, Some(id));
        }
        self.zones.insert(key, beta);
    }
}

/// Fingerprint ids of walls start here, far above any ellipse's index.
const WALL_KEY_BASE: u64 = 1 << 62;

impl WallField {
    pub fn new(walls: &[Wall], robot_radius: f64, d_max: f64) -> Self {
        let shapes: Vec<WallShape> = walls
            .iter()
            .map(|wall| WallShape::new(wall, robot_radius, d_max))
            .collect();
        let index = (shapes.len() >= INDEX_MIN_OBSTACLES).then(|| {
            let boxes: Vec<Option<Aabb>> = shapes
                .iter()
                .map(|shape| Aabb::padded(shape.reach_min, shape.reach_max))
                .collect();
            ZoneGrid::over_boxes(&boxes)
        });
        WallField {
            shapes,
            turn: Some(Turn::Centre),
            index,
        }
    }

    /// The same walls without their spatial index: every evaluation scans
    /// them all. The reference the index is tested against.
    pub fn without_index(mut self) -> Self {
        self.index = None;
        self
    }

    /// Visits, ascending and without repeats, every wall whose sensing zone
    /// may hold `p` or `q` (every wall without an index).
    pub fn for_each_near_either(&self, p: Vec2, q: Vec2, visit: impl FnMut(usize)) {
        match &self.index {
            Some(index) => index.for_each_near_either(p, q, visit),
            None => (0..self.shapes.len()).for_each(visit),
        }
    }

    /// The same walls choosing `β_w` by `turn` (`None`: no turning).
    pub fn with_turn(mut self, turn: Option<Turn>) -> Self {
        self.turn = turn;
        self
    }

    pub fn len(&self) -> usize {
        self.shapes.len()
    }

    pub fn is_empty(&self) -> bool {
        self.shapes.is_empty()
    }

    pub fn shapes(&self) -> &[WallShape] {
        &self.shapes
    }

    /// The sum `sum + Σ_w α_w β_w / R_w` over the walls whose sensing zone
    /// holds `x`, in increasing wall index, with target `e`.
    pub fn accumulate(&self, sum: f64, x: Vec2, e: Vec2) -> WallSum {
        let mut acc = WallSum::starting_at(sum);
        let mut add = |w: usize| {
            if let Some(sensed) = self.shapes[w].sense(x, e, self.turn) {
                acc.add(w, WALL_KEY_BASE + w as u64, sensed);
            }
        };
        match &self.index {
            Some(grid) => grid.candidates(x).for_each(&mut add),
            None => (0..self.shapes.len()).for_each(&mut add),
        }
        acc
    }

    /// `D_w − 1`, `f_w` and `R_w` of wall `index` at `x`.
    pub fn probe(&self, index: usize, x: Vec2, e: Vec2) -> Probe {
        self.shapes[index].probe(x, e, self.turn)
    }

    /// The Euclidean distance from `x` to the inflated wall `index` (0
    /// inside it).
    pub fn gap(&self, index: usize, x: Vec2) -> Option<f64> {
        Some(self.shapes.get(index)?.gap(x))
    }
}

/// Adds the walls' fingerprint to the ellipses'.
pub fn combined_zones(ellipses: ZoneKey, walls: ZoneKey) -> ZoneKey {
    ZoneKey {
        members: ellipses.members.wrapping_add(walls.members),
        turning_right: ellipses.turning_right.wrapping_add(walls.turning_right),
    }
}
