//! Property tests of the control law at random points of random fields.

use navsim::dynamics::laws::paper as law;
use navsim::dynamics::ObstacleField;
use navsim::model::{Obstacle, Vec2};
use proptest::prelude::*;

use super::scenarios::{ellipse, v};

fn point() -> impl Strategy<Value = Vec2> {
    (-20.0..20.0f64, -20.0..20.0f64).prop_map(|(x, y)| v(x, y))
}

fn obstacle() -> impl Strategy<Value = Obstacle> {
    (
        point(),
        0.2..4.0f64,
        0.2..4.0f64,
        -3.2..3.2f64,
        proptest::option::of(0.1..3.0f64),
    )
        .prop_map(|(center, a, b, angle, d_max)| {
            let mut o = ellipse(center, a, b);
            o.angle = angle;
            o.d_max = d_max;
            o
        })
}

/// A robot position outside every obstacle, with the field's `S` there.
#[derive(Debug)]
struct FreePoint {
    x: Vec2,
    e: Vec2,
    gain: f64,
    sum: f64,
}

fn free_point() -> impl Strategy<Value = FreePoint> {
    (
        proptest::collection::vec(obstacle(), 0..6),
        point(),
        point(),
        0.0..1.0f64,
        0.1..5.0f64,
    )
        .prop_filter_map(
            "point inside an obstacle or on the target",
            |(obstacles, x, e, radius, gain)| {
                let field = ObstacleField::new(&obstacles, radius, 1.0);
                let sum = field.accumulate(x, e);
                let far_from_target = (x - e).norm() > 1e-6;
                (sum.inside.is_none() && far_from_target).then_some(FreePoint {
                    x,
                    e,
                    gain,
                    sum: sum.sum,
                })
            },
        )
}

fn angle_between(from: Vec2, to: Vec2) -> f64 {
    (from.x * to.y - from.y * to.x).atan2(from.dot(&to))
}

proptest! {
    #[test]
    fn speed_is_v(p in free_point()) {
        let u = law::velocity(p.x, p.e, p.gain, p.sum);
        let v = p.gain * (p.x - p.e).norm();
        prop_assert!((u.norm() - v).abs() <= 1e-12 * v.max(1.0), "‖u‖ = {}, v = {v}", u.norm());
    }

    #[test]
    fn velocity_is_the_goal_direction_rotated_by_epsilon(p in free_point()) {
        let u = law::velocity(p.x, p.e, p.gain, p.sum);
        let rotation = angle_between(p.e - p.x, u);
        let epsilon = law::turning_angle(p.sum);
        prop_assert!((rotation - epsilon).abs() < 1e-9, "rotated by {rotation}, ε = {epsilon}");
    }

    #[test]
    fn lyapunov_never_rises_along_the_field(p in free_point()) {
        let u = law::velocity(p.x, p.e, p.gain, p.sum);
        // dL/dt = (x − e) · ẋ, computed from the field itself.
        let rate = (p.x - p.e).dot(&u);
        prop_assert!(rate <= 1e-12 * (p.x - p.e).norm_squared() * p.gain, "dL/dt = {rate}");
    }

    /// Outside every zone the engine takes `k (e − x)`: the controllers (4)
    /// with `S = 0`, bit for bit, and the goal direction at speed `v`.
    #[test]
    fn the_free_space_velocity_is_the_law_with_no_term(
        x in point(), e in point(), gain in 0.1..5.0f64,
    ) {
        let free = law::velocity_outside_zones(x, e, gain);
        let general = law::velocity(x, e, gain, 0.0);
        prop_assert_eq!(free.x.to_bits(), general.x.to_bits());
        prop_assert_eq!(free.y.to_bits(), general.y.to_bits());
        let v = gain * (x - e).norm();
        prop_assert!((free.norm() - v).abs() <= 1e-12 * v.max(1.0));
    }

    #[test]
    fn analytic_lyapunov_rate_matches_a_finite_difference(p in free_point()) {
        let u = law::velocity(p.x, p.e, p.gain, p.sum);
        let h = 1e-6 / p.gain.max(1.0);
        let difference = (law::lyapunov(p.x + u * h, p.e) - law::lyapunov(p.x - u * h, p.e)) / (2.0 * h);
        let analytic = law::lyapunov_rate(p.x, p.e, p.gain, p.sum);
        let scale = p.gain * (p.x - p.e).norm_squared();
        prop_assert!((difference - analytic).abs() <= 1e-6 * scale.max(1e-3), "{difference} vs {analytic}");
    }
}

proptest! {
    #[test]
    fn every_kernel_gives_the_same_bits(
        obstacles in proptest::collection::vec(obstacle(), 0..40),
        x in point(),
        e in point(),
    ) {
        let fast = ObstacleField::new(&obstacles, 0.3, 1.5);
        let portable = fast.clone().with_portable_kernel();
        prop_assert_eq!(fast.accumulate(x, e), portable.accumulate(x, e));
        prop_assert_eq!(fast.accumulate_full(x, e), portable.accumulate_full(x, e));
    }
}

#[test]
fn the_paper_s_printed_u2_is_not_the_trigonometric_form() {
    // At x = (0, 0), e = (1, 1), S = 1: (4) gives u pointing along (0, 1)·v√2·…
    let (x, e, gain, sum) = (v(0.0, 0.0), v(1.0, 1.0), 1.0, 1.0);
    let u = law::velocity(x, e, gain, sum);
    let printed_u2 = gain * ((e.y - x.y) - (e.x - x.x) * sum) / (1.0 + sum * sum).sqrt();
    let xi_plus_eps = (e.y - x.y).atan2(e.x - x.x) + sum.atan();
    let speed = gain * (x - e).norm();
    assert!((u.y - speed * xi_plus_eps.sin()).abs() < 1e-12);
    assert!(
        (printed_u2 - speed * xi_plus_eps.sin()).abs() > 0.5,
        "printed {printed_u2}"
    );
}
