//! The RP arm among moving ellipses (issue 14, part 2): a run against an
//! independent scalar rk4 of the arm's equations (6)–(7) with a moving
//! circle's term, rk4 against dopri5 on the example, and a circle running
//! into an end-effector that barely moves, located in time.

use super::moving::assert_rammed;
use super::scenarios::compiled;
use navsim::dynamics::{ObstacleId, RpArmSystem};
use navsim::model::{Robot, SolverSettings, Vec2};
use navsim::solver::{simulate, simulate_system, Limits, Outcome, Recorder};

/// The arm of Fig. 4 and a circle of radius 1 moving down-right across
/// the end-effector's way, `c(t) = (−6 + t/2, 12 − t/2)`.
fn crossing(solver: &str) -> navsim::model::Scenario {
    compiled(&format!(
        r#"scenario "arm_crossing" {{
          robot rp_arm {{ link = 5  start = (4.3, 8.4)  speed = 1 }}
          target {{ center = (-9.3, -1.9)  radius = 0.5 }}
          d_max = 1.5
          circle "crosser" {{ center = (-6 + 0.5 * t, 12 - 0.5 * t)  radius = 1 }}
          {solver}
        }}"#
    ))
}

/// `β = 1` if `f ≤ 0`, else `−1`.
pub(super) fn beta(f: f64) -> f64 {
    if f <= 0.0 {
        1.0
    } else {
        -1.0
    }
}

/// `(ṙ, θ̇)` of the arm of Fig. 4 (link 5, start (4.3, 8.4), target
/// (−9.3, −1.9), `d_max = 1.5`, speed 1) at joint state `y`, by the formulas
/// written out on scalars: the end-effector `x = (ℓ + r)(cos θ, sin θ)`;
/// the obstacles' part of `S`, `terms(x, e − x)`; the link's
/// `(d_max − r) β0 / r` for `r < d_max`, `β0` from `f0 = p2 cos θ − p1 sin θ`;
/// `u` by (4) and (6).
pub(super) fn fig4_scalar_rate(y: [f64; 2], terms: impl Fn([f64; 2], [f64; 2]) -> f64) -> [f64; 2] {
    let (link, d_max, e) = (5.0, 1.5, [-9.3, -1.9]);
    let k = 1.0 / ((4.3f64 + 9.3).powi(2) + (8.4f64 + 1.9).powi(2)).sqrt();
    let (r, theta) = (y[0], y[1]);
    let (s, c) = theta.sin_cos();
    let x = [(link + r) * c, (link + r) * s];
    let (gx, gy) = (e[0] - x[0], e[1] - x[1]);
    let mut sum = terms(x, [gx, gy]);
    if r < d_max {
        sum += (d_max - r) * beta(e[1] * c - e[0] * s) / r;
    }
    let scale = k / (1.0 + sum * sum).sqrt();
    let u = [scale * (gx - gy * sum), scale * (gy + gx * sum)];
    [u[0] * c + u[1] * s, (u[1] * c - u[0] * s) / (link + r)]
}

/// The moving circle's term at `x` and time `t` (goal offset `g`):
/// `R = d² − 1`, `D = d²/(1 + d_max)²`, `β` from `f = d × g`, term
/// `(1 − D) β / R` for `D < 1`.
fn crosser_term(t: f64, x: [f64; 2], g: [f64; 2]) -> f64 {
    let (dx, dy) = (x[0] - (-6.0 + 0.5 * t), x[1] - (12.0 - 0.5 * t));
    let d2 = dx * dx + dy * dy;
    let zone = d2 / ((1.0 + 1.5) * (1.0 + 1.5));
    match zone < 1.0 {
        true => (1.0 - zone) * beta(dx * g[1] - dy * g[0]) / (d2 - 1.0),
        false => 0.0,
    }
}

/// The joint path of Fig. 4's arm by the classical rk4 of `rate(t, y)`,
/// every step stored.
pub(super) fn scalar_rk4(
    steps: usize,
    dt: f64,
    rate: impl Fn(f64, [f64; 2]) -> [f64; 2],
) -> Vec<[f64; 2]> {
    let add = |y: [f64; 2], k: [f64; 2], h: f64| [y[0] + h * k[0], y[1] + h * k[1]];
    let mut y = [(4.3f64.hypot(8.4)) - 5.0, 8.4f64.atan2(4.3)];
    let mut path = vec![y];
    for n in 0..steps {
        let t = n as f64 * dt;
        let k1 = rate(t, y);
        let k2 = rate(t + dt / 2.0, add(y, k1, dt / 2.0));
        let k3 = rate(t + dt / 2.0, add(y, k2, dt / 2.0));
        let k4 = rate(t + dt, add(y, k3, dt));
        y = std::array::from_fn(|i| y[i] + dt / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]));
        path.push(y);
    }
    path
}

/// The largest joint difference between a recorded run and `reference` at
/// the steps (event rows fall between them), and how many were compared.
pub(super) fn worst_against(recorder: &Recorder, reference: &[[f64; 2]], dt: f64) -> (f64, usize) {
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

#[test]
fn an_arm_among_a_moving_circle_follows_the_formulas_to_1e_6() {
    let dt = 0.01;
    let scenario = crossing("solver rk4 { dt = 0.01  t_max = 30 }");
    let mut recorder = Recorder::default();
    simulate(&scenario, &mut recorder);
    let rate = |t, y| fig4_scalar_rate(y, |x, g| crosser_term(t, x, g));
    let reference = scalar_rk4(3000, dt, rate);
    let (worst, compared) = worst_against(&recorder, &reference, dt);
    assert!(compared > 2900, "{compared} steps compared");
    assert!(worst < 1e-6, "the arm is {worst} from the scalar rk4");
    // The circle did matter: its zone was entered and left on the way.
    assert_zone_visited(&recorder, ObstacleId::Ellipse(0));
}

/// The run entered and left `obstacle`'s sensing zone.
pub(super) fn assert_zone_visited(recorder: &Recorder, obstacle: ObstacleId) {
    let kinds: Vec<_> = recorder
        .events
        .iter()
        .filter(|e| e.kind.obstacle() == Some(obstacle))
        .map(|e| e.kind.name())
        .collect();
    assert!(
        kinds.contains(&"entered_sensing_zone") && kinds.contains(&"left_sensing_zone"),
        "{obstacle:?}: {kinds:?}"
    );
}

#[test]
fn the_moving_arm_example_agrees_between_rk4_and_dopri5() {
    let path = format!("{}/examples/moving/arm.nav", env!("CARGO_MANIFEST_DIR"));
    let scenario = compiled(&std::fs::read_to_string(path).expect("the example exists"));
    let (t_max, tolerance) = (scenario.solver.t_max(), scenario.solver.tolerance());
    let ending = |solver| {
        let mut scenario = scenario.clone();
        scenario.solver = solver;
        let summary = simulate(&scenario, &mut Recorder::default());
        let Outcome::Converged { t } = summary.result.outcome else {
            panic!("{:?}", summary.result.outcome);
        };
        (t, summary.result.final_position, summary.result.clearance)
    };
    let rk4 = ending(SolverSettings::Rk4 {
        dt: 0.005,
        t_max,
        tolerance,
    });
    let dopri5 = ending(SolverSettings::Dopri5 {
        rtol: 1e-10,
        atol: 1e-12,
        t_max,
        tolerance,
    });
    assert!((rk4.0 - dopri5.0).abs() < 1e-5, "t {rk4:?} vs {dopri5:?}");
    assert!((rk4.1 - dopri5.1).norm() < 1e-5, "{rk4:?} vs {dopri5:?}");
}

/// A circle of radius 1 sweeping along y = 6 at speed 2 into the
/// end-effector at (0, 6) (link 5, r = 1) that crawls at 1e-6: contact at
/// `|c(t) − x| = 1`, `c(t) = (−6 + 2t, 6)`, so at `t = 2.5`.
#[test]
fn a_circle_running_into_the_end_effector_is_a_located_collision() {
    assert_rammed(
        "robot rp_arm { link = 5  start = (0, 6)  speed = 1e-6 }
         target { center = (0, 9) }
         d_max = 0.5
         circle \"ram\" { center = (-6 + 2*t, 6)  radius = 1 }",
        2.5,
        Vec2::new(0.0, 6.0),
    );
}

/// The arm of Fig. 4 among 40 moving circles (the swept-box index's
/// threshold is 32) on two rings about the base, turning and breathing,
/// beyond the end-effector's reach (it stays within 9.5 of the base, the
/// circles' bodies beyond 9.7), so that their zones reach its way but none
/// crosses its body; the end-effector meets them at the end of its way, by
/// the target (the run, cut at t = 100, would converge at t ≈ 168.3).
fn arm_swarm() -> navsim::model::Scenario {
    compiled(
        r#"scenario "arm_swarm" {
          robot rp_arm { link = 5  start = (4.3, 8.4)  speed = 1 }
          target { center = (-9.3, -1.9)  radius = 0.5 }
          d_max = 1.5
          for i in 0..20 {
            circle { center = ((10.1 + 0.1*sin(0.5*t + i))*cos(0.314*i + 0.01*t), (10.1 + 0.1*sin(0.5*t + i))*sin(0.314*i + 0.01*t))  radius = 0.3 }
            circle { center = (11.2*cos(0.314*i + 0.15 - 0.02*t), 11.2*sin(0.314*i + 0.15 - 0.02*t))  radius = 0.6 }
          }
          solver rk4 { dt = 0.01  t_max = 100 }
        }"#,
    )
}

#[test]
fn an_arm_runs_bit_identically_with_and_without_the_swept_box_index() {
    let scenario = arm_swarm();
    let Robot::RpArm(arm) = &scenario.robot else {
        panic!("an arm");
    };
    let indexed = RpArmSystem::new(arm, &scenario);
    let plain = indexed.clone().without_index();
    let run_text = |system: &RpArmSystem| {
        let mut recorder = Recorder::default();
        let mut summary = simulate_system(system, &scenario, &Limits::default(), &mut recorder);
        summary.wall_time = 0.0;
        format!("{:?}\n{:?}\n{summary:?}", recorder.samples, recorder.events)
    };
    let (a, b) = (run_text(&indexed), run_text(&plain));
    let zones = a.matches("EnteredSensingZone { obstacle: Ellipse").count();
    assert!(zones > 2, "the arm should meet moving circles: {zones}");
    assert!(a == b, "the indexed run differs from the plain one");
}

/// The arm of Fig. 4 among `2 n` moving circles that sweep through its
/// body (`n = 20`: 40, through the swept-box grid; `n = 5`: 10, through the
/// boxes alone): two rings about the base, inside the link's length (radius 3)
/// and inside its reach (radius 7), turning at `ω` against each other,
/// each with a gap about the arm's first angle `θ0 ≈ 1.097` so that the
/// start is free.
fn body_swarm(omega: f64, n: usize) -> navsim::model::Scenario {
    compiled(&format!(
        r#"scenario "body_swarm" {{
          robot rp_arm {{ link = 5  start = (4.3, 8.4)  speed = 1 }}
          target {{ center = (-9.3, -1.9)  radius = 0.5 }}
          d_max = 1.5
          for i in 0..{n} {{
            circle {{ center = (3*cos(1.8 + 0.26*i + {omega}*t), 3*sin(1.8 + 0.26*i + {omega}*t))  radius = 0.3 }}
            circle {{ center = (7*cos(1.7 + 0.27*i - {omega}*t), 7*sin(1.7 + 0.27*i - {omega}*t))  radius = 0.4 }}
          }}
          solver rk4 {{ dt = 0.01  t_max = 60 }}
        }}"#
    ))
}

fn body_swarm_arm(scenario: &navsim::model::Scenario) -> RpArmSystem {
    let Robot::RpArm(arm) = &scenario.robot else {
        panic!("an arm");
    };
    RpArmSystem::new(arm, scenario)
}

/// The body test through the swept boxes (and their grid from 32 moving
/// obstacles on) finds the obstacle the plain scan finds, at every state
/// of a lattice of times and joint states, many of which touch a circle
/// with the body only (the end-effector is outside every circle's body
/// there).
#[test]
fn the_indexed_body_test_finds_the_plain_scans_obstacle() {
    for n in [20, 5] {
        assert_body_tests_agree(&body_swarm(0.05, n));
    }
}

fn assert_body_tests_agree(scenario: &navsim::model::Scenario) {
    use navsim::dynamics::System;
    let indexed = body_swarm_arm(scenario);
    let plain = indexed.clone().without_index();
    let (mut states, mut body_hits) = (0, 0);
    for t in [0.0, 0.3, 1.7, 5.2, 9.9, 37.45] {
        for r in [0.5, 2.2, 4.4] {
            for step in 0..252 {
                let y = nalgebra::Vector2::new(r, step as f64 * 0.025);
                let (a, b) = (indexed.rate(t, &y), plain.rate(t, &y));
                assert_eq!(a, b, "t = {t}, y = {y:?}");
                let end_effector_inside = |id| indexed.probe(t, &y, id).body <= 0.0;
                if let Err(id) = a {
                    body_hits += usize::from(!end_effector_inside(id));
                }
                states += 1;
            }
        }
    }
    assert!(body_hits > 50, "{body_hits} body hits in {states} states");
}

/// Whole runs among the body swarm, at three speeds of the rings and two
/// sizes, are the same to the last bit with and without the swept boxes,
/// and end as collisions.
#[test]
fn an_arm_among_a_swarm_hitting_its_body_runs_bit_identically_with_and_without_the_index() {
    for (omega, n) in [(0.05, 20), (0.2, 20), (-0.3, 20), (0.2, 5)] {
        let scenario = body_swarm(omega, n);
        let indexed = body_swarm_arm(&scenario);
        let plain = indexed.clone().without_index();
        let run_text = |system: &RpArmSystem| {
            let mut recorder = Recorder::default();
            let mut summary = simulate_system(system, &scenario, &Limits::default(), &mut recorder);
            summary.wall_time = 0.0;
            let collided = matches!(summary.result.outcome, Outcome::Collision { .. });
            (
                format!("{:?}\n{:?}\n{summary:?}", recorder.samples, recorder.events),
                collided,
            )
        };
        let (a, b) = (run_text(&indexed), run_text(&plain));
        assert!(a.1, "ω = {omega}: the swarm should hit the arm");
        assert!(
            a == b,
            "ω = {omega}: the indexed run differs from the plain one"
        );
    }
}
