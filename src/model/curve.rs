//! The nearest point of a wall's curve (issue 14's minimum-distance
//! technique): one function per kind of [`Curve`], used by validation, by
//! the control law (`crate::dynamics::walls`) and by the front-ends.
//!
//! Ties are broken towards the start of the curve: on a polyline the earlier
//! segment wins, on an arc the `from` end, so that the nearest point, and
//! with it the law's `β`, is a function of the position alone.

use std::f64::consts::TAU;

use super::{Curve, Vec2, Wall};

impl Curve {
    /// The point of the curve nearest to `p`.
    pub fn nearest(&self, p: Vec2) -> Vec2 {
        match self {
            Curve::Segment { from, to } => nearest_on_segment(*from, *to, p),
            Curve::Polyline { points, closed } => nearest_on_polyline(points, *closed, p),
            &Curve::Arc {
                center,
                radius,
                from,
                to,
            } => nearest_on_arc(center, radius, from, to, p),
        }
    }

    /// The squared smallest distance between the curve and the segment
    /// `p`–`q` (an RP arm's body, a shortest path's edge): 0 when they meet.
    pub fn squared_distance_to_segment(&self, p: Vec2, q: Vec2) -> f64 {
        let to_curve = |x: Vec2| (x - self.nearest(x)).norm_squared();
        let from_ends = to_curve(p).min(to_curve(q));
        if p == q {
            return from_ends;
        }
        let to_segment = |x: Vec2| squared_distance_to_segment(x, p, q);
        let segment_to_segment = |(from, to): (Vec2, Vec2)| match segments_cross(p, q, from, to) {
            true => 0.0,
            false => to_segment(from).min(to_segment(to)),
        };
        match *self {
            Curve::Segment { from, to } => from_ends.min(segment_to_segment((from, to))),
            Curve::Polyline { ref points, closed } => chain(points, closed)
                .map(segment_to_segment)
                .fold(from_ends, f64::min),
            Curve::Arc {
                center,
                radius,
                from,
                to,
            } => {
                let arc = ArcSpine {
                    center,
                    radius,
                    from,
                    sweep: arc_sweep(from, to),
                };
                if arc.meets_segment(p, q) {
                    return 0.0;
                }
                arc.candidates(p, q)
                    .into_iter()
                    .map(to_segment)
                    .fold(from_ends, f64::min)
            }
        }
    }

    /// The segments of a segment or polyline, in order (a closed polyline
    /// ends with the one back to its first point); none for an arc.
    pub fn segments(&self) -> Vec<(Vec2, Vec2)> {
        match self {
            Curve::Segment { from, to } => vec![(*from, *to)],
            Curve::Polyline { points, closed } => chain(points, *closed).collect(),
            Curve::Arc { .. } => Vec::new(),
        }
    }

    /// Points along the curve, at most `spacing` apart (every vertex of a
    /// chain included), for drawing and for sampled geometry checks.
    pub fn sample(&self, spacing: f64) -> Vec<Vec2> {
        match self {
            &Curve::Arc {
                center,
                radius,
                from,
                to,
            } => {
                let sweep = arc_sweep(from, to);
                let count = ((sweep * radius / spacing).ceil() as usize).clamp(1, 4096);
                (0..=count)
                    .map(|i| {
                        let angle = from + sweep * i as f64 / count as f64;
                        center + radius * Vec2::new(angle.cos(), angle.sin())
                    })
                    .collect()
            }
            _ => {
                let mut points = Vec::new();
                for (a, b) in self.segments() {
                    let count = (((b - a).norm() / spacing).ceil() as usize).clamp(1, 4096);
                    points.extend((0..count).map(|i| a + (b - a) * (i as f64 / count as f64)));
                }
                points.extend(self.segments().last().map(|&(_, b)| b));
                points
            }
        }
    }

    /// The axis-aligned bounding box of the curve, `(min, max)`.
    pub fn bounds(&self) -> (Vec2, Vec2) {
        let points = match self {
            Curve::Segment { from, to } => vec![*from, *to],
            Curve::Polyline { points, .. } => points.clone(),
            // The arc's samples lie on it, so the box of the whole circle
            // is safe and simpler than the exact box of the arc.
            &Curve::Arc { center, radius, .. } => {
                vec![center.add_scalar(-radius), center.add_scalar(radius)]
            }
        };
        points.iter().fold(
            (Vec2::repeat(f64::INFINITY), Vec2::repeat(f64::NEG_INFINITY)),
            |(lo, hi), p| (lo.inf(p), hi.sup(p)),
        )
    }
}

impl Wall {
    /// The distance from `p` to the wall's curve.
    pub fn distance_to_curve(&self, p: Vec2) -> f64 {
        (p - self.curve.nearest(p)).norm()
    }
}

/// The consecutive segments of the chain through `points`, closing it when
/// `closed`.
fn chain(points: &[Vec2], closed: bool) -> impl Iterator<Item = (Vec2, Vec2)> + '_ {
    let closing = (closed && points.len() > 2).then(|| (points[points.len() - 1], points[0]));
    points.windows(2).map(|w| (w[0], w[1])).chain(closing)
}

/// The point of the segment `a`–`b` nearest to `p` (`a` when `a = b`).
fn nearest_on_segment(a: Vec2, b: Vec2, p: Vec2) -> Vec2 {
    let along = b - a;
    let length_squared = along.norm_squared();
    if length_squared == 0.0 {
        return a;
    }
    let t = ((p - a).dot(&along) / length_squared).clamp(0.0, 1.0);
    a + along * t
}

/// The point of the chain nearest to `p`; on a tie, the earlier segment's.
fn nearest_on_polyline(points: &[Vec2], closed: bool, p: Vec2) -> Vec2 {
    let mut best = points[0];
    let mut best_distance = f64::INFINITY;
    for (a, b) in chain(points, closed) {
        let candidate = nearest_on_segment(a, b, p);
        let distance = (p - candidate).norm_squared();
        if distance < best_distance {
            (best, best_distance) = (candidate, distance);
        }
    }
    best
}

/// An arc as its centre, radius, first angle and counter-clockwise sweep.
struct ArcSpine {
    center: Vec2,
    radius: f64,
    from: f64,
    sweep: f64,
}

impl ArcSpine {
    fn holds_direction(&self, direction: Vec2) -> bool {
        (direction.y.atan2(direction.x) - self.from).rem_euclid(TAU) <= self.sweep
    }

    /// True when the segment `p`–`q` (`p ≠ q`) meets the arc: where
    /// `|p + s (q − p) − c|² = ρ²` with `s ∈ [0, 1]`, in the arc's angles.
    fn meets_segment(&self, p: Vec2, q: Vec2) -> bool {
        let (along, offset) = (q - p, p - self.center);
        let a = along.norm_squared();
        let b = 2.0 * along.dot(&offset);
        let c = offset.norm_squared() - self.radius * self.radius;
        let discriminant = b * b - 4.0 * a * c;
        if discriminant < 0.0 {
            return false;
        }
        let root = discriminant.sqrt();
        [(-b - root) / (2.0 * a), (-b + root) / (2.0 * a)]
            .into_iter()
            .any(|s| (0.0..=1.0).contains(&s) && self.holds_direction(offset + along * s))
    }

    /// The arc's points where the nearest approach to a segment `p`–`q` it
    /// does not meet can lie, besides the segment's ends: the arc's ends,
    /// and its points whose tangent is parallel to the segment.
    fn candidates(&self, p: Vec2, q: Vec2) -> Vec<Vec2> {
        let unit = |angle: f64| {
            let (s, c) = angle.sin_cos();
            Vec2::new(c, s)
        };
        let normal = {
            let along = (q - p).normalize();
            Vec2::new(-along.y, along.x)
        };
        let mut points = vec![
            self.center + self.radius * unit(self.from),
            self.center + self.radius * unit(self.from + self.sweep),
        ];
        for direction in [normal, -normal] {
            if self.holds_direction(direction) {
                points.push(self.center + self.radius * direction);
            }
        }
        points
    }
}

fn squared_distance_to_segment(x: Vec2, from: Vec2, to: Vec2) -> f64 {
    (x - nearest_on_segment(from, to, x)).norm_squared()
}

/// True when the segments `p`–`q` and `a`–`b` cross at a point inside both
/// (a touching end shows as a zero distance from it instead).
fn segments_cross(p: Vec2, q: Vec2, a: Vec2, b: Vec2) -> bool {
    let side = |o: Vec2, d: Vec2, x: Vec2| (d - o).perp(&(x - o));
    side(p, q, a) * side(p, q, b) < 0.0 && side(a, b, p) * side(a, b, q) < 0.0
}

/// `(to − from) mod 2π`, the angle an arc sweeps counter-clockwise.
pub(super) fn arc_sweep(from: f64, to: f64) -> f64 {
    (to - from).rem_euclid(TAU)
}

/// The point of the arc nearest to `p`: the radial projection when `p`'s
/// direction falls within the arc, else the nearer end (`from` on a tie,
/// and for `p` at the centre, where every point of the arc is as near).
fn nearest_on_arc(center: Vec2, radius: f64, from: f64, to: f64, p: Vec2) -> Vec2 {
    let on_circle = |angle: f64| center + radius * Vec2::new(angle.cos(), angle.sin());
    let offset = p - center;
    if offset == Vec2::zeros() {
        return on_circle(from);
    }
    let direction = offset.y.atan2(offset.x);
    if (direction - from).rem_euclid(TAU) <= arc_sweep(from, to) {
        return center + offset * (radius / offset.norm());
    }
    let (start, end) = (on_circle(from), on_circle(to));
    if (p - end).norm_squared() < (p - start).norm_squared() {
        end
    } else {
        start
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn v(x: f64, y: f64) -> Vec2 {
        Vec2::new(x, y)
    }

    #[test]
    fn a_segment_projects_inside_and_clamps_to_its_ends() {
        let (a, b) = (v(0.0, 0.0), v(4.0, 0.0));
        assert_eq!(nearest_on_segment(a, b, v(1.5, 3.0)), v(1.5, 0.0));
        assert_eq!(nearest_on_segment(a, b, v(-2.0, 1.0)), a);
        assert_eq!(nearest_on_segment(a, b, v(9.0, -1.0)), b);
        assert_eq!(nearest_on_segment(a, a, v(9.0, -1.0)), a);
    }

    #[test]
    fn a_polyline_tie_goes_to_the_earlier_segment() {
        // An L: (0,0)→(2,0)→(2,2). The point (1,1) is 1 from both legs.
        let curve = Curve::Polyline {
            points: vec![v(0.0, 0.0), v(2.0, 0.0), v(2.0, 2.0)],
            closed: false,
        };
        assert_eq!(curve.nearest(v(1.0, 1.0)), v(1.0, 0.0));
        assert_eq!(curve.nearest(v(1.0, 1.5)), v(2.0, 1.5));
        // Closing adds the segment back to (0,0), which is nearer here.
        let closed = Curve::Polyline {
            points: vec![v(0.0, 0.0), v(2.0, 0.0), v(2.0, 2.0)],
            closed: true,
        };
        assert_eq!(closed.nearest(v(0.5, 1.5)), v(1.0, 1.0));
    }

    #[test]
    fn an_arc_runs_counter_clockwise_from_from_to_to_across_zero() {
        let arc = Curve::Arc {
            center: v(0.0, 0.0),
            radius: 2.0,
            from: (-60f64).to_radians(),
            to: 60f64.to_radians(),
        };
        // Angle 0 is on this arc (it crosses 0): the radial projection.
        assert_eq!(arc.nearest(v(5.0, 0.0)), v(2.0, 0.0));
        // Angle 180° is not: the nearer end, or `from` on the tie.
        let from_end = v(1.0, -(3f64).sqrt());
        let to_end = v(1.0, (3f64).sqrt());
        let left = arc.nearest(v(-5.0, 0.0));
        assert!((left - from_end).norm() < 1e-12, "{left}");
        let upper_left = arc.nearest(v(-5.0, 0.1));
        assert!((upper_left - to_end).norm() < 1e-12, "{upper_left}");
        // The opposite arc, from 60° to 300°, does not hold angle 0.
        let opposite = Curve::Arc {
            center: v(0.0, 0.0),
            radius: 2.0,
            from: 60f64.to_radians(),
            to: 300f64.to_radians(),
        };
        assert!((opposite.nearest(v(-5.0, 0.0)) - v(-2.0, 0.0)).norm() < 1e-12);
        assert!((opposite.nearest(v(5.0, 0.2)) - to_end).norm() < 1e-12);
        assert_eq!(arc.nearest(v(0.0, 0.0)), arc.nearest(v(-5.0, 0.0)));
    }

    /// The least distance from the curve to points of the segment `a`–`b`
    /// 10 000 steps apart along it: an upper bound on the exact distance,
    /// within a step's length of it.
    fn sampled_distance(curve: &Curve, a: Vec2, b: Vec2) -> f64 {
        (0..=10_000)
            .map(|i| a + (b - a) * (i as f64 / 10_000.0))
            .map(|p| (p - curve.nearest(p)).norm())
            .fold(f64::INFINITY, f64::min)
    }

    #[test]
    fn a_segments_distance_to_a_curve_is_the_least_over_its_points() {
        let arc = |from: f64, to: f64| Curve::Arc {
            center: v(1.0, -1.0),
            radius: 3.0,
            from: from.to_radians(),
            to: to.to_radians(),
        };
        let curves = [
            Curve::Segment {
                from: v(-1.0, 2.0),
                to: v(4.0, 3.0),
            },
            Curve::Polyline {
                points: vec![v(0.0, 0.0), v(3.0, 1.0), v(2.0, 4.0)],
                closed: true,
            },
            arc(20.0, 160.0),
            arc(200.0, 30.0),
            arc(100.0, 110.0),
        ];
        let segments = [
            (v(0.0, 0.0), v(6.0, 5.0)),
            (v(-4.0, 6.0), v(-3.0, 7.0)),
            (v(1.0, -1.0), v(1.5, -0.5)),
            (v(-5.0, -1.0), v(7.0, -1.0)),
            (v(2.0, 2.5), v(2.0, 2.5)),
        ];
        for curve in &curves {
            for &(a, b) in &segments {
                let exact = curve.squared_distance_to_segment(a, b).sqrt();
                let sampled = sampled_distance(curve, a, b);
                let step = (b - a).norm() / 10_000.0;
                assert!(
                    exact <= sampled + 1e-12 && exact >= sampled - step - 1e-12,
                    "{curve:?} to {a}–{b}: {exact} vs sampled {sampled}"
                );
            }
        }
        // Crossing segments are 0 apart, parallel ones their offset.
        let wall = Curve::Segment {
            from: v(0.0, 0.0),
            to: v(4.0, 0.0),
        };
        assert_eq!(
            wall.squared_distance_to_segment(v(1.0, -1.0), v(2.0, 1.0)),
            0.0
        );
        assert_eq!(
            wall.squared_distance_to_segment(v(1.0, 2.0), v(3.0, 2.0)),
            4.0
        );
    }

    #[test]
    fn samples_stay_on_the_curve_and_end_at_its_ends() {
        let arc = Curve::Arc {
            center: v(1.0, 1.0),
            radius: 3.0,
            from: 0.0,
            to: 1.0,
        };
        let samples = arc.sample(0.1);
        assert!(samples.len() > 30);
        for p in &samples {
            assert!(((p - v(1.0, 1.0)).norm() - 3.0).abs() < 1e-12);
        }
        let polyline = Curve::Polyline {
            points: vec![v(0.0, 0.0), v(1.0, 0.0), v(1.0, 1.0)],
            closed: false,
        };
        let samples = polyline.sample(0.25);
        assert_eq!(samples.first(), Some(&v(0.0, 0.0)));
        assert_eq!(samples.last(), Some(&v(1.0, 1.0)));
        assert_eq!(samples.len(), 9);
    }
}
