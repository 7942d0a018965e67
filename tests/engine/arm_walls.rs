//! The RP arm beside walls (issue 14): a run against an independent scalar
//! rk4 of the arm's equations (6)–(7) with a wall's circle term, both turn
//! rules, rk4 against dopri5 on the example, and the arm's body (from the
//! base to the end-effector) running into a wall and into a moving circle,
//! collisions located in time by both integrators.

use super::moving::assert_rammed;
use super::scenarios::compiled;
use navsim::dynamics::ObstacleId;
use navsim::model::{Scenario, SolverSettings, Vec2};
use navsim::solver::{simulate, Outcome, Recorder};

/// The arm of Fig. 4 and the wall "shelf", the segment (−5.5, 3.5)–(−3.5,
/// 5.5) of width 0.25 across the end-effector's way, under `law`.
fn shelf(law: &str, solver: &str) -> Scenario {
    compiled(&format!(
        r#"scenario "arm_shelf" {{
          robot rp_arm {{ link = 5  start = (4.3, 8.4)  speed = 1 }}
          target {{ center = (-9.3, -1.9)  radius = 0.5 }}
          d_max = 1.5
          segment "shelf" {{ from = (-5.5, 3.5)  to = (-3.5, 5.5)  width = 0.25 }}
          {law}
          {solver}
        }}"#
    ))
}

/// `(ṙ, θ̇)` at joint state `y` by the formulas written out on scalars: the
/// end-effector `x = (ℓ + r)(cos θ, sin θ)`; the wall's nearest point `c`
/// on the segment `a`–`b` (the projection clamped to it), `d = x − c`,
/// `R = ‖d‖²/w² − 1`, `D = ‖d‖²/(w + d_max)²`, `β` from `f = d × (e − x)`,
/// term `(1 − D) β / R` for `D < 1`; the link's `(d_max − r) β0 / r` for
/// `r < d_max`, `β0` from `f0 = p2 cos θ − p1 sin θ`; `u` by (4) and (6).
fn scalar_rate(y: [f64; 2]) -> [f64; 2] {
    let (link, d_max, width, e) = (5.0, 1.5, 0.25, [-9.3, -1.9]);
    let (a, b) = ([-5.5, 3.5], [-3.5, 5.5]);
    let k = 1.0 / ((4.3f64 + 9.3).powi(2) + (8.4f64 + 1.9).powi(2)).sqrt();
    let beta = |f: f64| if f <= 0.0 { 1.0 } else { -1.0 };
    let (r, theta) = (y[0], y[1]);
    let (s, c) = theta.sin_cos();
    let x = [(link + r) * c, (link + r) * s];
    let (gx, gy) = (e[0] - x[0], e[1] - x[1]);
    let (vx, vy) = (b[0] - a[0], b[1] - a[1]);
    let along = (((x[0] - a[0]) * vx + (x[1] - a[1]) * vy) / (vx * vx + vy * vy)).clamp(0.0, 1.0);
    let (dx, dy) = (x[0] - (a[0] + along * vx), x[1] - (a[1] + along * vy));
    let d2 = dx * dx + dy * dy;
    let zone = d2 / ((width + d_max) * (width + d_max));
    let mut sum = 0.0;
    if zone < 1.0 {
        sum += (1.0 - zone) * beta(dx * gy - dy * gx) / (d2 / (width * width) - 1.0);
    }
    if r < d_max {
        sum += (d_max - r) * beta(e[1] * c - e[0] * s) / r;
    }
    let scale = k / (1.0 + sum * sum).sqrt();
    let u = [scale * (gx - gy * sum), scale * (gy + gx * sum)];
    [u[0] * c + u[1] * s, (u[1] * c - u[0] * s) / (link + r)]
}

/// The joint path by the classical rk4, every step stored.
fn scalar_rk4(steps: usize, dt: f64) -> Vec<[f64; 2]> {
    let add = |y: [f64; 2], k: [f64; 2], h: f64| [y[0] + h * k[0], y[1] + h * k[1]];
    let mut y = [(4.3f64.hypot(8.4)) - 5.0, 8.4f64.atan2(4.3)];
    let mut path = vec![y];
    for _ in 0..steps {
        let k1 = scalar_rate(y);
        let k2 = scalar_rate(add(y, k1, dt / 2.0));
        let k3 = scalar_rate(add(y, k2, dt / 2.0));
        let k4 = scalar_rate(add(y, k3, dt));
        y = std::array::from_fn(|i| y[i] + dt / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]));
        path.push(y);
    }
    path
}

/// The largest joint difference between a recorded run and the scalar
/// rk4 at the steps (event rows fall between them), and how many steps
/// were compared.
fn worst_against_reference(recorder: &Recorder, reference: &[[f64; 2]], dt: f64) -> (f64, usize) {
    let mut compared = 0;
    let mut worst: f64 = 0.0;
    for sample in &recorder.samples {
        let n = (sample.t / dt).round() as usize;
        if (sample.t - n as f64 * dt).abs() > 1e-9 {
            continue;
        }
        let (r, theta) = sample.joints.expect("an arm reports its joints");
        let error = (r - reference[n][0])
            .abs()
            .max((theta - reference[n][1]).abs());
        worst = worst.max(error);
        compared += 1;
    }
    (worst, compared)
}

/// Both turn rules: for a wall `∇R_w = 2d/w²` points along `d`, so they
/// choose the same `β_w`, and the link's `β0` is the paper's `f0` either way.
#[test]
fn an_arm_beside_a_wall_follows_the_formulas_to_1e_6_under_both_turn_rules() {
    let dt = 0.01;
    let reference = scalar_rk4(3000, dt);
    for law in ["", r#"law paper { turn = "gradient" }"#] {
        let scenario = shelf(law, "solver rk4 { dt = 0.01  t_max = 30 }");
        let mut recorder = Recorder::default();
        simulate(&scenario, &mut recorder);
        let (worst, compared) = worst_against_reference(&recorder, &reference, dt);
        assert!(compared > 2900, "{law}: {compared} steps compared");
        assert!(
            worst < 1e-6,
            "{law}: the arm is {worst} from the scalar rk4"
        );
        // The wall did matter: its zone was entered and left on the way.
        let shelf = Some(ObstacleId::Wall(0));
        let kinds: Vec<_> = recorder
            .events
            .iter()
            .filter(|e| e.kind.obstacle() == shelf)
            .map(|e| e.kind.name())
            .collect();
        assert!(
            kinds.contains(&"entered_sensing_zone") && kinds.contains(&"left_sensing_zone"),
            "{law}: {kinds:?}"
        );
    }
}

/// The end of a run of `scenario` under `solver`: the outcome's time, the
/// final position and the outcome's kind.
fn ending(scenario: &Scenario, solver: SolverSettings) -> (f64, Vec2, &'static str) {
    let mut scenario = scenario.clone();
    scenario.solver = solver;
    let summary = simulate(&scenario, &mut Recorder::default());
    (
        summary.outcome.t(),
        summary.final_position,
        summary.outcome.kind_name(),
    )
}

#[test]
fn the_arm_walls_example_agrees_between_rk4_and_dopri5() {
    let path = format!("{}/examples/walls/arm.nav", env!("CARGO_MANIFEST_DIR"));
    let source = std::fs::read_to_string(path).expect("the example exists");
    let file = navsim::model::compile("arm.nav", source.as_bytes()).expect("it compiles");
    assert_eq!(file.file.scenarios.len(), 2);
    for scenario in &file.file.scenarios {
        let (t_max, tolerance) = (scenario.solver.t_max(), scenario.solver.tolerance());
        let rk4 = ending(
            scenario,
            SolverSettings::Rk4 {
                dt: 0.005,
                t_max,
                tolerance,
            },
        );
        let dopri5 = ending(
            scenario,
            SolverSettings::Dopri5 {
                rtol: 1e-10,
                atol: 1e-12,
                t_max,
                tolerance,
            },
        );
        assert_eq!(rk4.2, dopri5.2, "{}: {rk4:?} vs {dopri5:?}", scenario.name);
        assert!(
            (rk4.0 - dopri5.0).abs() < 1e-5,
            "{}: {rk4:?} vs {dopri5:?}",
            scenario.name
        );
        assert!(
            (rk4.1 - dopri5.1).norm() < 1e-5,
            "{}: {rk4:?} vs {dopri5:?}",
            scenario.name
        );
    }
}

/// The arm at `(0, 8)` (link 5, `r = 3`) crawling at 1e-6 while its body,
/// the segment from the origin to `(0, 8)`, is driven into: contact where
/// the obstacle first meets the line `x = 0` between `y = 0` and `y = 8`.
const CRAWLING_ARM: &str = "robot rp_arm { link = 5  start = (0, 8)  speed = 1e-6 }
     target { center = (0, 9)  radius = 0.1 }
     d_max = 0.5";

/// A circle of radius 1 sweeping along `y = 4` at speed 2 into the body:
/// `c(t) = (−6 + 2t, 4)` meets `x = 0` at `t = 2.5`; the end-effector, 4
/// above, is never within 3 of it.
#[test]
fn a_moving_circle_running_into_the_arms_body_is_a_located_collision() {
    assert_rammed(
        &format!("{CRAWLING_ARM} circle \"ram\" {{ center = (-6 + 2*t, 4)  radius = 1 }}"),
        2.5,
        Vec2::new(0.0, 8.0),
    );
}

/// A vertical segment of width 0.5 sweeping right along `x = −4 + t`,
/// spanning `y ∈ [2, 3]`: its inflated body meets the arm's at `x = −0.5`,
/// `t = 3.5`, under both integrators; the end-effector is 5 above.
#[test]
fn a_wall_driven_into_the_arms_body_is_a_located_collision() {
    for solver in ["rk4 { dt = 0.01  t_max = 20 }", "dopri5 { t_max = 20 }"] {
        let scenario = compiled(&format!(
            "scenario \"hit\" {{ {CRAWLING_ARM}
               segment \"sweeper\" {{ from = (-4 + t, 2)  to = (-4 + t, 3)  width = 0.5 }}
               solver {solver} }}"
        ));
        let summary = simulate(&scenario, &mut Recorder::default());
        let Outcome::Collision {
            obstacle,
            t,
            position,
        } = &summary.outcome
        else {
            panic!("{solver}: {:?}", summary.outcome);
        };
        assert_eq!(obstacle.label.as_deref(), Some("sweeper"), "{solver}");
        assert!((t - 3.5).abs() < 1e-6, "{solver}: t = {t}");
        assert!(
            (position - Vec2::new(0.0, 8.0)).norm() < 1e-5,
            "{solver}: {position}"
        );
    }
}

/// The example's `arm_post`: the end-effector passes outside the post and
/// the body sweeps into its near end (−5.5, 1.5): at the collision the
/// end-effector is clear of the post, and the body (the segment from the
/// origin to it) is `w = 0.25` from that end, to the location's precision.
#[test]
fn a_link_driven_into_a_fixed_wall_is_a_collision_of_the_body() {
    let path = format!("{}/examples/walls/arm.nav", env!("CARGO_MANIFEST_DIR"));
    let source = std::fs::read_to_string(path).expect("the example exists");
    let file = navsim::model::compile("arm.nav", source.as_bytes()).expect("it compiles");
    let post = file.file.scenarios.iter().find(|s| s.name == "arm_post");
    let summary = simulate(post.expect("arm_post"), &mut Recorder::default());
    let Outcome::Collision {
        obstacle, position, ..
    } = &summary.outcome
    else {
        panic!("{:?}", summary.outcome);
    };
    assert_eq!(obstacle.label.as_deref(), Some("post"));
    let (a, b) = (Vec2::new(-7.0, 1.0), Vec2::new(-5.5, 1.5));
    let along = ((position - a).dot(&(b - a)) / (b - a).norm_squared()).clamp(0.0, 1.0);
    let end_effector_gap = (position - (a + (b - a) * along)).norm() - 0.25;
    assert!(
        end_effector_gap > 0.2,
        "the end-effector touched: {end_effector_gap}"
    );
    let direction = position / position.norm();
    let body_to_end = (b - direction * b.dot(&direction)).norm();
    assert!(
        (body_to_end - 0.25).abs() < 1e-6,
        "body {body_to_end} from the post's end"
    );
}
