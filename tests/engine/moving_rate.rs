//! The CBF filter's exact `∂R/∂t` among moving obstacles
//! (`MovingField::barrier`): against a sixth-order central difference of
//! `R` in time for every motion kind the language has, and the filter's
//! constraints along its runs on the moving examples.

use super::moving::{example, system};
use super::scenarios::compiled;
use navsim::dynamics::moving::MovingField;
use navsim::dynamics::System;
use navsim::model::{Law, Robot, Scenario, Vec2};
use navsim::solver::{simulate, Outcome, Recorder};

/// The moving obstacles of `scenario` as its point mass sees them.
fn moving_field(scenario: &Scenario) -> MovingField {
    let Robot::PointMass(robot) = &scenario.robot else {
        panic!("a point mass");
    };
    MovingField::new(
        &scenario.obstacles,
        &scenario.walls,
        robot.radius,
        scenario.d_max,
    )
}

/// `∂R/∂t` of moving obstacle `k` at `x` and `t`, by the sixth-order
/// central difference of step `h` (error `h⁶/140 · |∂⁷R/∂t⁷|`).
fn sixth_order_rate(field: &MovingField, k: usize, t: f64, x: Vec2, h: f64) -> f64 {
    let d = |j: f64| field.body_value(k, t + j * h, x) - field.body_value(k, t - j * h, x);
    (45.0 * d(1.0) - 9.0 * d(2.0) + d(3.0)) / (60.0 * h)
}

/// The difference's rate where `R` is smooth in time about `t`: where the
/// steps 2e-3 and 1e-3 agree to 1e-10 (relative, or absolute below 1),
/// beside the rounding of a large `R`, `≈ 1e-13 |R|` at these steps. A
/// kink of the motion (`min(t, 40)` at 40) or a jump of a wall's nearest
/// point within `3h` of `t` makes them differ by far more.
fn smooth_rate(field: &MovingField, k: usize, t: f64, x: Vec2) -> Option<f64> {
    let coarse = sixth_order_rate(field, k, t, x, 2e-3);
    let fine = sixth_order_rate(field, k, t, x, 1e-3);
    let rounding = 1e-12 * field.body_value(k, t, x).abs();
    ((coarse - fine).abs() <= 1e-10 * fine.abs().max(1.0) + rounding).then_some(fine)
}

/// Whether `rate` is the difference's `expected` to 1e-8 (relative, or
/// absolute below 1), beside the difference's own rounding for a large `R`.
fn agrees(rate: f64, expected: f64, value: f64) -> bool {
    (rate - expected).abs() <= 1e-8 * expected.abs().max(1.0) + 1e-12 * value.abs()
}

/// Every motion the language has: a translating circle, a turning
/// ellipse, one both translating and turning, a segment whose ends move
/// differently, and an arc whose centre and both ends move.
const EVERY_MOTION: &str = "scenario \"every motion\" {
    robot point_mass { start = (0, 0)  speed = 1  radius = 0.2 }
    target { center = (30, 0)  radius = 0.3 }
    d_max = 1
    circle \"translating\" { center = (4 + 2*sin(0.7*t), 3 - 0.5*t)  radius = 1 }
    ellipse \"turning\" { center = (10, 5)  axes = (3, 0.5)  angle = 0.4*t + 0.1*t^2 }
    ellipse \"both\" { center = (16 + cos(t), 5 + 0.3*t)  axes = (2, 1)  angle = atan(t) }
    segment \"swinging\" { from = (3 + t, -4)  to = (3 + 3*cos(0.5*t), -4 + 3*sin(0.5*t))  width = 0.2 }
    arc \"opening\" { center = (12 + 0.5*t, -5)  radius = 3  from = -60deg - 0.2*t  to = 60deg + 0.3*t  width = 0.2 }
    law cbf {}
  }";

#[test]
fn the_exact_rate_is_the_time_derivative_of_every_motion_kind() {
    let field = moving_field(&compiled(EVERY_MOTION));
    assert_eq!(field.len(), 5);
    let (mut checked, mut skipped) = (0, 0);
    for k in 0..field.len() {
        for t in [0.3, 1.7, 4.2] {
            for (i, j) in (0..36).flat_map(|i| (0..30).map(move |j| (i, j))) {
                let x = Vec2::new(-2.0 + 0.7 * i as f64, -10.0 + 0.7 * j as f64);
                let Some(expected) = smooth_rate(&field, k, t, x) else {
                    skipped += 1;
                    continue;
                };
                let barrier = field.barrier(k, t, x);
                assert!(
                    agrees(barrier.rate, expected, barrier.value),
                    "obstacle {k} at t = {t}, x = {x:?}: {barrier:?} vs {expected}"
                );
                checked += 1;
            }
        }
    }
    // The nearest point of the arc jumps across its medial axis (the
    // bisector of its gap): few grid points lie within 3h of it.
    assert!(skipped * 200 <= checked, "{skipped} skipped of {checked}");
}

/// Along the filter's runs on the moving examples, at every step end: the
/// commanded `u` keeps every moving constraint `∇R · u + ∂R/∂t + γ R ≥ 0`
/// with the difference's rate (to 1e-9 of the terms' size), and the exact
/// rate the filter used agrees with it ([`agrees`]).
#[test]
fn the_cbf_filter_keeps_every_moving_constraint_along_its_runs() {
    let gamma = 1.0;
    for name in ["crossing.nav", "rotating.nav", "door.nav"] {
        let mut scenario = example(name);
        scenario.law = Law::Cbf { gamma };
        let mut recorder = Recorder::default();
        simulate(&scenario, &mut recorder);
        let (sys, field) = (system(&scenario), moving_field(&scenario));
        let (mut checked, mut skipped) = (0, 0);
        for sample in &recorder.samples {
            let (t, x) = (sample.t, sample.position);
            let u = sys.rate(t, &x).expect("the filter is defined everywhere");
            for k in 0..field.len() {
                let barrier = field.barrier(k, t, x);
                let Some(rate) = smooth_rate(&field, k, t, x) else {
                    skipped += 1;
                    continue;
                };
                assert!(
                    agrees(barrier.rate, rate, barrier.value),
                    "{name} at t = {t}: {barrier:?} vs {rate}"
                );
                let slack = barrier.gradient.dot(&u) + rate + gamma * barrier.value;
                let size =
                    rate.abs() + gamma * barrier.value.abs() + barrier.gradient.norm() * u.norm();
                assert!(
                    slack >= -1e-9 * size,
                    "{name} at t = {t}: slack {slack} of {size}"
                );
                checked += 1;
            }
        }
        assert!(checked > 1000, "{name}: {checked}");
        // Where `R` barely changes (the stalled robot of `rotating.nav`)
        // the differences' rounding may exceed the smoothness test.
        assert!(
            skipped * 100 <= checked,
            "{name}: {skipped} of {checked} skipped"
        );
    }
}

/// A bar of length 6 turning at 0.4 about its middle, under dopri5. The
/// old central difference (`δ = 6e-6 · max(1, |t|)`) erred by
/// `δ²/6 · |∂³R/∂t³|`, about 2e-9 at t = 7.7, above the step check's room
/// `γ B = 2e-10` per unit of time: every step failed the check, and the run
/// ended in step underflow at t = 7.73. With the exact rate it runs on.
#[test]
fn a_turning_bar_under_dopri5_keeps_its_steps() {
    let summary = simulate(&compiled(TURNING_BAR), &mut Recorder::default());
    let Outcome::Timeout { t, .. } = summary.result.outcome else {
        panic!("{:?}", summary.result.outcome);
    };
    assert_eq!(t, 20.0);
    let clearance = summary.result.clearance.expect("it meets the bar");
    assert!(clearance.min_r > 0.0, "{clearance:?}");
}

const TURNING_BAR: &str = "scenario \"bar\" {
    robot point_mass { start = (2, 10)  speed = 1.0  radius = 0.2 }
    target { center = (18, 10)  radius = 0.3 }
    d_max = 1
    segment \"bar\" { from = (10 + 3*cos(0.4*t), 10 + 3*sin(0.4*t))  to = (10 - 3*cos(0.4*t), 10 - 3*sin(0.4*t))  width = 0.2 }
    law cbf { gamma = 2 }
    solver dopri5 { t_max = 20 }
  }";
