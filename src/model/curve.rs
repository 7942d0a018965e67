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

    /// The smallest distance between the curve and the segment `a`–`b`
    /// (an RP arm's body): 0 when they cross.
    pub fn distance_to_segment(&self, a: Vec2, b: Vec2) -> f64 {
        match self {
            &Curve::Arc {
                center,
                radius,
                from,
                to,
            } => arc_to_segment(center, radius, (from, to), a, b),
            _ => self
                .segments()
                .into_iter()
                .map(|(p, q)| segment_to_segment(p, q, a, b))
                .fold(f64::INFINITY, f64::min),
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

/// The smallest distance between the segments `p`–`q` and `a`–`b`: 0 when
/// they cross, else that of an end of one to the other.
fn segment_to_segment(p: Vec2, q: Vec2, a: Vec2, b: Vec2) -> f64 {
    let cross = |o: Vec2, u: Vec2, w: Vec2| (u - o).perp(&(w - o));
    let (pa, pb) = (cross(p, q, a), cross(p, q, b));
    let (ap, aq) = (cross(a, b, p), cross(a, b, q));
    if pa * pb < 0.0 && ap * aq < 0.0 {
        return 0.0;
    }
    let to = |s: (Vec2, Vec2), x: Vec2| (x - nearest_on_segment(s.0, s.1, x)).norm();
    [to((a, b), p), to((a, b), q), to((p, q), a), to((p, q), b)]
        .into_iter()
        .fold(f64::INFINITY, f64::min)
}

/// The smallest distance between the arc (`center`, `radius`, `(from, to)`)
/// and the segment `a`–`b`. Along the segment the distance to the arc is
/// `| ‖x − c‖ − ρ |` where `x`'s direction is within the arc and the
/// distance to an end of the arc elsewhere, so its least value is among: the
/// segment's ends, the arc's ends against the segment, the segment's point
/// nearest to the centre, and the segment's crossings of the circle (0),
/// these two when their direction is within the arc.
fn arc_to_segment(center: Vec2, radius: f64, (from, to): (f64, f64), a: Vec2, b: Vec2) -> f64 {
    let on_circle = |angle: f64| center + radius * Vec2::new(angle.cos(), angle.sin());
    let within = |x: Vec2| {
        let offset = x - center;
        (offset.y.atan2(offset.x) - from).rem_euclid(TAU) <= arc_sweep(from, to)
    };
    let to_arc = |x: Vec2| (x - nearest_on_arc(center, radius, from, to, x)).norm();
    let to_segment = |x: Vec2| (x - nearest_on_segment(a, b, x)).norm();
    let mut least = [to_arc(a), to_arc(b), to_segment(on_circle(from)), to_segment(on_circle(to))]
        .into_iter()
        .fold(f64::INFINITY, f64::min);
    let foot = nearest_on_segment(a, b, center);
    if within(foot) {
        least = least.min(((foot - center).norm() - radius).abs());
    }
    // |a + s v − c|² = ρ²: s² |v|² + 2 s (v·d) + |d|² − ρ² = 0 with d = a − c.
    let (v, d) = (b - a, a - center);
    let (qa, qb, qc) = (v.norm_squared(), v.dot(&d), d.norm_squared() - radius * radius);
    let discriminant = qb * qb - qa * qc;
    if qa > 0.0 && discriminant >= 0.0 {
        let root = discriminant.sqrt();
        for s in [(-qb - root) / qa, (-qb + root) / qa] {
            if (0.0..=1.0).contains(&s) && within(a + v * s) {
                return 0.0;
            }
        }
    }
    least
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
