//! The shortest collision-free path from a start to a goal among inflated
//! ellipses and walls (the workspace ignored): the yardstick for
//! `path_ratio`.
//!
//! The method is the exact tangent graph. A shortest path among convex
//! obstacles is made of straight segments tangent to the obstacles it
//! passes and of arcs of their boundaries between touching points; it never
//! turns at a point where two overlapping obstacles cross (the free space
//! there is a wedge narrower than π, which a shortcut cuts). So the graph's
//! vertices are the start, the goal and every touching point of a line
//! through two of them — start or goal to an ellipse (closed form), and the
//! outer and inner common tangents of each pair of ellipses
//! ([`super::tangents`]) — that lies in no other obstacle. Its edges are the
//! straight segments that enter no obstacle, and the arcs between
//! neighbouring touching points of one ellipse that no other obstacle
//! covers (no boundary crossing inside the arc, its midpoint outside).
//! Every edge is collision-free, so every path of the graph is one, and the
//! shortest path is among them: A* (Euclidean distance to the goal, a
//! consistent estimate) finds it, testing a segment against the obstacles
//! only when it would improve a vertex.
//!
//! Walls enter as the circles of their convex boundary parts, wrapped like
//! ellipses but never obstacles themselves: every vertex and edge is tested
//! against the walls' true pieces instead ([`super::walls`]). Where an
//! arc's outer circle meets its end cap, a path passes from one to the
//! other without a tangent between, so that point is a vertex of both.
//!
//! Error bound: the touching points are bisected to 1e-13 rad, which moves a
//! length only at second order (a tangent is where the length is
//! stationary); arcs are integrated by adaptive Gauss–Legendre to 1e-13 of
//! a semi-axis; a segment may graze an obstacle by 1e-9
//! in `R`, which shortens it by a relative amount far below 1e-9. The
//! stated [`ERROR_BOUND`], 1e-9 relative, is tested against closed forms
//! and against circumscribed and inscribed polygons. Tangents or crossings
//! closer together than the sampling in [`super::roots`] resolves could be
//! missed; the sampling adapts to the ellipses' aspect ratios, and along a
//! boundary tested against a wall, to the wall's width.
//!
//! Only obstacles that can touch a path of length `L` matter: such a path
//! lies in the ellipse `|x − start| + |x − goal| ≤ L`. The search takes
//! the obstacles that may meet it for `L` = 1.5 × the straight line; when
//! the path found is longer, that length (× 1.5) sets the next budget.
//! Without a path among the nearer obstacles there is none among all.
//!
//! Cost: `O(n²)` tangent searches and, in the worst case, `O(n³)` segment
//! tests among the `n` boundaries that matter (a wall counts its circles); A* usually tests far fewer.
//! More than [`MAX_OBSTACLES`] of them are refused with
//! [`ShortestPathError::TooManyObstacles`].

use std::cmp::Ordering;
use std::collections::{BinaryHeap, HashSet};
use std::f64::consts::TAU;

use super::boundary::Boundary;
use super::tangents::{common_tangents, crossings, point_tangents};
use super::walls::{wall_pieces, Circle, Junction, WallPiece};
use crate::dynamics::walls::WallShape;
use crate::dynamics::EllipseShape;
use crate::model::Vec2;

/// The relative error bound every computed length carries.
pub const ERROR_BOUND: f64 = 1e-9;

/// The most obstacles that may matter (lie near enough to the start and
/// the goal) for the shortest path to be computed.
pub const MAX_OBSTACLES: usize = 500;

/// The first length budget over the straight line, and each next one over
/// the path found among the obstacles the last one took.
const BUDGET_FACTOR: f64 = 1.5;

/// The shortest collision-free path and how far its length can be off.
#[derive(Debug, Clone, PartialEq)]
pub struct ShortestPath {
    pub length: f64,
    /// A polyline along the path, from start to goal, for drawing: its arcs
    /// are drawn by circumscribed polygons, so it stays outside the
    /// obstacles and is slightly longer than `length`.
    pub points: Vec<Vec2>,
    /// Relative: the true length is within `length · (1 ± error_bound)`.
    pub error_bound: f64,
}

/// Why there is no shortest path to report.
#[derive(Debug, Clone, Copy, PartialEq, Eq, thiserror::Error)]
pub enum ShortestPathError {
    #[error("the start lies in obstacle #{obstacle}")]
    StartInside { obstacle: usize },
    #[error("the goal lies in obstacle #{obstacle}")]
    GoalInside { obstacle: usize },
    #[error("the start lies in wall #{wall}")]
    StartInsideWall { wall: usize },
    #[error("the goal lies in wall #{wall}")]
    GoalInsideWall { wall: usize },
    #[error("no collision-free path joins the start to the goal")]
    NoPath,
    #[error("{count} obstacles near the way (a wall counts its circles) are more than the {limit} a shortest path is computed among")]
    TooManyObstacles { count: usize, limit: usize },
}

/// The shortest path, or `None` when there is none or it was not computed;
/// [`try_shortest_path`] says which.
pub fn shortest_path(
    start: Vec2,
    goal: Vec2,
    obstacles: &[EllipseShape],
    walls: &[WallShape],
) -> Option<ShortestPath> {
    try_shortest_path(start, goal, obstacles, walls).ok()
}

/// The shortest path from `start` to `goal` among the closed `obstacles`
/// and `walls` (touching a boundary is allowed, entering is not; a start or
/// goal with `R ≤ 0` is inside, as the solver's collision rule has it).
pub fn try_shortest_path(
    start: Vec2,
    goal: Vec2,
    obstacles: &[EllipseShape],
    walls: &[WallShape],
) -> Result<ShortestPath, ShortestPathError> {
    check_outside(start, goal, obstacles, walls)?;
    let all_pieces: Vec<WallPiece> = walls.iter().flat_map(wall_pieces).collect();
    let mut budget = BUDGET_FACTOR * (goal - start).norm();
    loop {
        let near: Vec<EllipseShape> = obstacles
            .iter()
            .filter(|o| may_touch((o.center, o.semi_axes.max()), start, goal, budget))
            .copied()
            .collect();
        let near_pieces: Vec<WallPiece> = all_pieces
            .iter()
            .filter(|piece| may_touch(piece.reach(), start, goal, budget))
            .cloned()
            .collect();
        let circles = distinct_circles(&near_pieces);
        let count = near.len() + circles.len();
        if count > MAX_OBSTACLES {
            return Err(ShortestPathError::TooManyObstacles {
                count,
                limit: MAX_OBSTACLES,
            });
        }
        let everything = near.len() == obstacles.len() && near_pieces.len() == all_pieces.len();
        let path = TangentGraph::new(start, goal, &near, &circles, near_pieces)
            .search()
            .ok_or(ShortestPathError::NoPath)?;
        if path.length <= budget || everything {
            return Ok(path);
        }
        budget = BUDGET_FACTOR * path.length;
    }
}

/// The start and the goal are outside every obstacle and wall.
fn check_outside(
    start: Vec2,
    goal: Vec2,
    obstacles: &[EllipseShape],
    walls: &[WallShape],
) -> Result<(), ShortestPathError> {
    let inside = |x: Vec2| obstacles.iter().position(|o| o.body_value(x) <= 0.0);
    let inside_wall = |x: Vec2| walls.iter().position(|w| w.body_value(x) <= 0.0);
    if let Some(obstacle) = inside(start) {
        return Err(ShortestPathError::StartInside { obstacle });
    }
    if let Some(obstacle) = inside(goal) {
        return Err(ShortestPathError::GoalInside { obstacle });
    }
    if let Some(wall) = inside_wall(start) {
        return Err(ShortestPathError::StartInsideWall { wall });
    }
    if let Some(wall) = inside_wall(goal) {
        return Err(ShortestPathError::GoalInsideWall { wall });
    }
    Ok(())
}

/// False when no path from `start` to `goal` of length `budget` or less
/// can touch what lies in the disk `(center, radius)`: each point `x` of it
/// has `|x − start| + |x − goal| ≥ |c − start| + |c − goal| − 2 radius`.
fn may_touch((center, radius): Circle, start: Vec2, goal: Vec2, budget: f64) -> bool {
    (center - start).norm() + (center - goal).norm() - 2.0 * radius <= budget
}

/// The circles of the pieces' boundaries, each once: walls meeting at a
/// corner, or a polyline's segments at a vertex, share a cap, and two equal
/// circles have no common tangents to find.
fn distinct_circles(pieces: &[WallPiece]) -> Vec<Circle> {
    let mut seen = HashSet::new();
    pieces
        .iter()
        .flat_map(WallPiece::circles)
        .filter(|&(c, r)| seen.insert([c.x, c.y, r].map(f64::to_bits)))
        .collect()
}

const START: usize = 0;
const GOAL: usize = 1;

struct Vertex {
    position: Vec2,
    /// The boundary the vertex touches (none for the start and the goal).
    on: Option<usize>,
}

/// A straight candidate edge, tested against the obstacles when first used.
struct Segment {
    ends: [usize; 2],
    clear: Option<bool>,
}

#[derive(Debug, Clone, Copy)]
enum Step {
    Straight { segment: usize },
    Around { obstacle: usize, from: f64, to: f64 },
}

#[derive(Debug, Clone, Copy)]
struct Edge {
    to: usize,
    length: f64,
    step: Step,
}

struct TangentGraph {
    /// What a path may wrap: the ellipses, then the walls' circles.
    boundaries: Vec<Boundary>,
    /// How many of `boundaries` are ellipses, obstacles themselves; the
    /// circles after them only trace the walls, which `pieces` are.
    ellipses: usize,
    pieces: Vec<WallPiece>,
    vertices: Vec<Vertex>,
    edges: Vec<Vec<Edge>>,
    segments: Vec<Segment>,
    /// Per boundary, its touching points: `(parameter, vertex)`.
    touching: Vec<Vec<(f64, usize)>>,
}

impl TangentGraph {
    fn new(
        start: Vec2,
        goal: Vec2,
        obstacles: &[EllipseShape],
        circles: &[Circle],
        pieces: Vec<WallPiece>,
    ) -> Self {
        let boundaries: Vec<Boundary> = obstacles
            .iter()
            .map(Boundary::new)
            .chain(circles.iter().map(|&(c, r)| Boundary::circle(c, r)))
            .collect();
        let count = boundaries.len();
        let mut graph = TangentGraph {
            boundaries,
            ellipses: obstacles.len(),
            pieces,
            vertices: Vec::new(),
            edges: Vec::new(),
            segments: Vec::new(),
            touching: vec![Vec::new(); count],
        };
        graph.add_vertex(start, None);
        graph.add_vertex(goal, None);
        graph.add_segment(START, GOAL);
        for first in 0..count {
            graph.add_endpoint_tangents(first);
            for second in first + 1..count {
                graph.add_common_tangents(first, second);
            }
        }
        graph.add_junctions(circles);
        for obstacle in 0..count {
            graph.add_arcs(obstacle);
        }
        graph
    }

    fn add_vertex(&mut self, position: Vec2, on: Option<usize>) -> usize {
        self.vertices.push(Vertex { position, on });
        self.edges.push(Vec::new());
        self.vertices.len() - 1
    }

    /// The touching point at `t` on boundary `on`, when no obstacle holds it.
    fn free_point(&self, on: usize, t: f64) -> Option<Vec2> {
        let point = self.boundaries[on].point(t);
        self.is_free(point, on).then_some(point)
    }

    /// True when `point`, on boundary `on`, lies in no ellipse but that one
    /// and in no wall.
    fn is_free(&self, point: Vec2, on: usize) -> bool {
        let in_ellipse = self.boundaries[..self.ellipses]
            .iter()
            .enumerate()
            .any(|(other, boundary)| other != on && boundary.contains(point));
        !in_ellipse && !self.pieces.iter().any(|piece| piece.covers(point))
    }

    fn add_touching(&mut self, obstacle: usize, t: f64, point: Vec2) -> usize {
        let vertex = self.add_vertex(point, Some(obstacle));
        self.touching[obstacle].push((t.rem_euclid(TAU), vertex));
        vertex
    }

    fn add_segment(&mut self, from: usize, to: usize) {
        let length = (self.vertices[to].position - self.vertices[from].position).norm();
        let segment = self.segments.len();
        self.segments.push(Segment {
            ends: [from, to],
            clear: None,
        });
        let step = Step::Straight { segment };
        self.edges[from].push(Edge { to, length, step });
        self.edges[to].push(Edge {
            to: from,
            length,
            step,
        });
    }

    fn add_endpoint_tangents(&mut self, obstacle: usize) {
        for endpoint in [START, GOAL] {
            let position = self.vertices[endpoint].position;
            for t in point_tangents(position, &self.boundaries[obstacle]) {
                if let Some(point) = self.free_point(obstacle, t) {
                    let vertex = self.add_touching(obstacle, t, point);
                    self.add_segment(endpoint, vertex);
                }
            }
        }
    }

    fn add_common_tangents(&mut self, first: usize, second: usize) {
        for tangent in common_tangents(&self.boundaries[first], &self.boundaries[second]) {
            let ends = (
                self.free_point(first, tangent.first),
                self.free_point(second, tangent.second),
            );
            if let (Some(p), Some(q)) = ends {
                let from = self.add_touching(first, tangent.first, p);
                let to = self.add_touching(second, tangent.second, q);
                self.add_segment(from, to);
            }
        }
    }

    /// The junctions of the bands' outer circles with their end caps, as
    /// vertices touching both, where they are free.
    fn add_junctions(&mut self, circles: &[Circle]) {
        let index = |circle: Circle| {
            let k = circles.iter().position(|&c| c == circle);
            self.ellipses + k.expect("every piece's circles are among the circles")
        };
        let junctions: Vec<(usize, usize, Junction)> = self
            .pieces
            .iter()
            .flat_map(WallPiece::junctions)
            .map(|junction| (index(junction.cap), index(junction.outer), junction))
            .collect();
        for (cap, outer, junction) in junctions {
            if self.is_free(junction.point, cap) {
                let vertex = self.add_touching(cap, junction.angle, junction.point);
                self.touching[outer].push((junction.angle.rem_euclid(TAU), vertex));
            }
        }
    }

    /// Joins each touching point of `obstacle` to the next one round the
    /// boundary, both ways, where no other obstacle covers the arc between.
    fn add_arcs(&mut self, obstacle: usize) {
        let mut touching = std::mem::take(&mut self.touching[obstacle]);
        if touching.len() < 2 {
            return;
        }
        touching.sort_by(|a, b| a.0.total_cmp(&b.0));
        let boundary = &self.boundaries[obstacle];
        let overlapping: Vec<usize> = (0..self.ellipses)
            .filter(|&other| other != obstacle && boundary.may_overlap(&self.boundaries[other]))
            .collect();
        let crossed: Vec<f64> = overlapping
            .iter()
            .flat_map(|&other| crossings(boundary, &self.boundaries[other]))
            .chain(
                self.pieces
                    .iter()
                    .flat_map(|piece| piece.crossings(boundary)),
            )
            .map(|t| t.rem_euclid(TAU))
            .collect();
        let mut arcs = Vec::new();
        for (k, &(from, start)) in touching.iter().enumerate() {
            let (next, end) = touching[(k + 1) % touching.len()];
            let to = if k + 1 == touching.len() {
                next + TAU
            } else {
                next
            };
            let crosses = crossed
                .iter()
                .any(|&c| (from < c && c < to) || (from < c + TAU && c + TAU < to));
            let middle = boundary.point(0.5 * (from + to));
            let covered = overlapping
                .iter()
                .any(|&other| self.boundaries[other].contains(middle))
                || self.pieces.iter().any(|piece| piece.covers(middle));
            if !crosses && !covered {
                arcs.push((start, end, from, to, boundary.arc_length(from, to)));
            }
        }
        for (start, end, from, to, length) in arcs {
            let around = |from, to| Step::Around { obstacle, from, to };
            self.edges[start].push(Edge {
                to: end,
                length,
                step: around(from, to),
            });
            self.edges[end].push(Edge {
                to: start,
                length,
                step: around(to, from),
            });
        }
    }

    /// True when the segment enters no obstacle but the ones it touches.
    fn segment_is_clear(&mut self, segment: usize) -> bool {
        if let Some(clear) = self.segments[segment].clear {
            return clear;
        }
        let [from, to] = self.segments[segment].ends.map(|v| &self.vertices[v]);
        let touched = [from.on, to.on];
        let clear = !self.boundaries[..self.ellipses]
            .iter()
            .enumerate()
            .any(|(k, boundary)| {
                !touched.contains(&Some(k)) && boundary.blocks(from.position, to.position)
            })
            && !self
                .pieces
                .iter()
                .any(|piece| piece.blocks(from.position, to.position));
        self.segments[segment].clear = Some(clear);
        clear
    }

    /// A* from the start to the goal.
    fn search(mut self) -> Option<ShortestPath> {
        let goal = self.vertices[GOAL].position;
        let estimate = |graph: &Self, v: usize| (graph.vertices[v].position - goal).norm();
        let count = self.vertices.len();
        let mut distance = vec![f64::INFINITY; count];
        let mut came_from: Vec<Option<(usize, Step)>> = vec![None; count];
        let mut settled = vec![false; count];
        let mut queue = BinaryHeap::new();
        distance[START] = 0.0;
        queue.push(Queued {
            priority: estimate(&self, START),
            vertex: START,
        });
        while let Some(Queued { vertex, .. }) = queue.pop() {
            if std::mem::replace(&mut settled[vertex], true) {
                continue;
            }
            if vertex == GOAL {
                return Some(self.path(&came_from, distance[GOAL]));
            }
            for k in 0..self.edges[vertex].len() {
                let edge = self.edges[vertex][k];
                let reached = distance[vertex] + edge.length;
                if settled[edge.to] || reached >= distance[edge.to] {
                    continue;
                }
                if let Step::Straight { segment } = edge.step {
                    if !self.segment_is_clear(segment) {
                        continue;
                    }
                }
                distance[edge.to] = reached;
                came_from[edge.to] = Some((vertex, edge.step));
                queue.push(Queued {
                    priority: reached + estimate(&self, edge.to),
                    vertex: edge.to,
                });
            }
        }
        None
    }

    /// The path A* found, drawn as a polyline.
    fn path(&self, came_from: &[Option<(usize, Step)>], length: f64) -> ShortestPath {
        let mut steps = Vec::new();
        let mut vertex = GOAL;
        while let Some((previous, step)) = came_from[vertex] {
            steps.push((step, vertex));
            vertex = previous;
        }
        let mut points = vec![self.vertices[START].position];
        for (step, vertex) in steps.into_iter().rev() {
            match step {
                Step::Straight { .. } => points.push(self.vertices[vertex].position),
                Step::Around { obstacle, from, to } => {
                    self.boundaries[obstacle].draw_arc(from, to, &mut points)
                }
            }
        }
        ShortestPath {
            length,
            points,
            error_bound: ERROR_BOUND,
        }
    }
}

/// A vertex in A*'s queue; the smallest priority comes out first.
struct Queued {
    priority: f64,
    vertex: usize,
}

impl PartialEq for Queued {
    fn eq(&self, other: &Self) -> bool {
        self.cmp(other) == Ordering::Equal
    }
}

impl Eq for Queued {}

impl PartialOrd for Queued {
    fn partial_cmp(&self, other: &Self) -> Option<Ordering> {
        Some(self.cmp(other))
    }
}

impl Ord for Queued {
    fn cmp(&self, other: &Self) -> Ordering {
        other.priority.total_cmp(&self.priority)
    }
}
