//! Fleets under the laws other than the paper's (`dynamics/fleet.rs`,
//! "Other laws"): a two-robot run against an independent scalar rk4 of the
//! APF and CBF formulas with the other robot as a circle of radius
//! `r_a + r_b`, rk4 against dopri5 on the corridor example under every law,
//! and the CBF filter's reciprocal constraints keeping swap4's robots apart.

use super::fleet::{classical_rk4, positions_of};
use super::scenarios::compiled;
use navsim::model::{Scenario, Vec2};
use navsim::solver::{simulate, Outcome, Recorder, Summary};

/// The laws of these tests, as `law` blocks.
const LAWS: [&str; 4] = ["paper {}", "apf {}", "cbf {}", "navigation {}"];

/// `fleet.rs`'s two robots nearly head-on (b 0.2 off a's line, radius 0.3
/// each, b at speed 0.8, `d_max = 1`) under `law`.
fn head_on(law: &str) -> Scenario {
    super::fleet::head_on(&format!(
        "law {law}\n  solver rk4 {{ dt = 0.01  t_max = 60 }}"
    ))
}

/// Robot `i`'s velocity at `x` with the other robot at `other`, by the
/// formulas written out on scalars (`ρ = 0.6`, `d_max = 1`, `k` the gain):
/// APF (`η = 1`, `ρ0 = d_max`): `u = k (e − x) + η (1/δ − 1/ρ0) (1/δ²) n`
/// with `δ = d − ρ` the gap and `n = (x − x_j)/d`, while `δ < ρ0`;
/// CBF (`γ = 1`): `u_nom = k (e − x)` projected onto
/// `∇R · u ≥ −γ R`, `R = d²/ρ² − 1`, `∇R = 2 (x − x_j)/ρ²`.
fn scalar_velocity(cbf: bool, x: [f64; 2], other: [f64; 2], e: [f64; 2], k: f64) -> [f64; 2] {
    let rho = 0.6;
    let (dx, dy) = (x[0] - other[0], x[1] - other[1]);
    let nominal = [k * (e[0] - x[0]), k * (e[1] - x[1])];
    let d = (dx * dx + dy * dy).sqrt();
    if !cbf {
        let gap = d - rho;
        if gap >= 1.0 {
            return nominal;
        }
        let push = (1.0 / gap - 1.0) / (gap * gap) / d;
        return [nominal[0] + push * dx, nominal[1] + push * dy];
    }
    let r = d * d / (rho * rho) - 1.0;
    let (ax, ay) = (2.0 * dx / (rho * rho), 2.0 * dy / (rho * rho));
    let slack = ax * nominal[0] + ay * nominal[1] + r;
    if slack >= 0.0 {
        return nominal;
    }
    let lift = -slack / (ax * ax + ay * ay);
    [nominal[0] + lift * ax, nominal[1] + lift * ay]
}

/// The two robots by the classical rk4 on a flat `[xa, ya, xb, yb]`.
fn scalar_rk4(cbf: bool, steps: usize, dt: f64) -> Vec<[f64; 4]> {
    let (ea, eb) = ([10.0, 0.0], [0.0, 0.2]);
    let (ka, kb) = (1.0 / 10.0, 0.8 / 10.0);
    let f = |y: [f64; 4]| {
        let a = scalar_velocity(cbf, [y[0], y[1]], [y[2], y[3]], ea, ka);
        let b = scalar_velocity(cbf, [y[2], y[3]], [y[0], y[1]], eb, kb);
        [a[0], a[1], b[0], b[1]]
    };
    classical_rk4([0.0, 0.0, 10.0, 0.2], steps, dt, f)
}

/// The worst distance of the fleet's run under `law` from the scalar rk4
/// while both robots move, and the robots' closest approach then.
fn against_scalar_rk4(law: &str, cbf: bool) -> (f64, f64, usize) {
    let mut recorder = Recorder::default();
    let summary = simulate(&head_on(law), &mut recorder);
    let reference = scalar_rk4(cbf, 6000, 0.01);
    let (a, b) = (positions_of(&recorder, 0), positions_of(&recorder, 1));
    let (mut worst, mut closest, mut compared) = (0.0f64, f64::INFINITY, 0);
    for (n, ((t, pa), (_, pb))) in a.iter().zip(&b).enumerate() {
        if summary.robots.iter().any(|r| r.result.outcome.t() < *t) {
            break;
        }
        let y = reference[n];
        assert!((t - n as f64 * 0.01).abs() < 1e-9, "{law}: step {n} at {t}");
        worst = worst.max((pa - Vec2::new(y[0], y[1])).norm());
        worst = worst.max((pb - Vec2::new(y[2], y[3])).norm());
        closest = closest.min((pa - pb).norm());
        compared = n;
    }
    (worst, closest, compared)
}

#[test]
fn two_robots_under_apf_and_cbf_follow_the_formulas_to_1e_6() {
    for (law, cbf) in [("apf {}", false), ("cbf {}", true)] {
        let (worst, closest, compared) = against_scalar_rk4(law, cbf);
        assert!(compared > 1000, "{law}: {compared} steps compared");
        assert!(
            worst < 1e-6,
            "{law}: the fleet is {worst} from the scalar rk4"
        );
        // The robots met: the other robot steered each one.
        assert!(closest < 1.6, "{law}: closest approach {closest}");
        assert!(closest > 0.6, "{law}: the disks touched: {closest}");
    }
}

/// The corridor example under `law` with `solver`.
fn corridor(law: &str, solver: &str) -> Summary {
    let source = std::fs::read_to_string("examples/robots/corridor.nav").expect("the example");
    let rk4 = "solver rk4 { dt = 0.01  t_max = 300 }";
    assert!(source.contains(rk4), "the example's solver moved");
    let source = source.replace(rk4, &format!("law {law}\n  {solver}"));
    simulate(&compiled(&source), &mut Recorder::default())
}

#[test]
fn rk4_and_dopri5_agree_on_the_corridor_under_every_law_to_1e_5() {
    for law in LAWS {
        let rk4 = corridor(law, "solver rk4 { dt = 0.01  t_max = 300 }");
        let dopri5 = corridor(
            law,
            "solver dopri5 { rtol = 1e-10  atol = 1e-12  t_max = 300 }",
        );
        assert_eq!(rk4.robots.len(), 2);
        for (a, b) in rk4.robots.iter().zip(&dopri5.robots) {
            let (a, b) = (&a.result, &b.result);
            assert!(a.outcome.is_converged(), "{law}: {}", a.outcome);
            assert!(b.outcome.is_converged(), "{law}: {}", b.outcome);
            let (ta, tb) = (a.time_to_target.expect("a"), b.time_to_target.expect("b"));
            assert!((ta - tb).abs() < 1e-5, "{law}: {ta} vs {tb}");
            let (fa, fb) = (a.outcome.t(), b.outcome.t());
            assert!((fa - fb).abs() < 1e-5, "{law}: converged at {fa} and {fb}");
        }
    }
}

#[test]
fn the_cbf_filter_keeps_swap4s_robots_apart() {
    let source = std::fs::read_to_string("examples/robots/swap4.nav").expect("the example");
    let source = source.replace("solver rk4", "law cbf {}\n  solver rk4");
    let mut recorder = Recorder::default();
    let summary = simulate(&compiled(&source), &mut recorder);
    assert_eq!(summary.robots.len(), 4);
    for robot in &summary.robots {
        assert!(
            !matches!(robot.result.outcome, Outcome::Collision { .. }),
            "{}",
            robot.result.outcome
        );
    }
    let paths: Vec<_> = (0..4).map(|i| positions_of(&recorder, i)).collect();
    let steps = paths.iter().map(Vec::len).min().expect("four paths");
    assert!(steps > 100, "{steps} steps");
    let pairs = (0..4).flat_map(|i| (i + 1..4).map(move |j| (i, j)));
    let closest = pairs
        .flat_map(|(i, j)| (0..steps).map(move |n| (i, j, n)))
        .map(|(i, j, n)| (paths[i][n].1 - paths[j][n].1).norm())
        .fold(f64::INFINITY, f64::min);
    // The disks (radius 0.4 each) never overlapped at a step end, to the
    // filter's collision depth.
    assert!(closest > 0.8 - 1e-6, "closest approach {closest}");
    assert!(closest < 0.9, "the robots never met: {closest}");
}

/// A motion undefined from `t = 1` on (`sqrt(1 − t)`), far from both
/// robots, ends a fleet's run as a numerical error at the step that
/// reaches past it, under every law and both integrators, for a moving
/// ellipse and a moving wall alike: the fleet reads
/// `MovingField::undefined_at` as the single robot does.
#[test]
fn a_motion_undefined_from_some_time_on_ends_a_fleet_as_a_numerical_error_under_every_law() {
    let obstacles = [
        "ellipse { center = (sqrt(1 - t), 50)  axes = (1, 1) }",
        "segment { from = (sqrt(1 - t), 50)  to = (5, 50)  width = 0.5 }",
    ];
    let solvers = ["rk4 { dt = 0.01  t_max = 50 }", "dopri5 { t_max = 50 }"];
    for law in LAWS {
        for (obstacle, solver) in obstacles.iter().flat_map(|o| solvers.map(|s| (o, s))) {
            let scenario = compiled(&format!(
                r#"scenario "undefined" {{
                  d_max = 1
                  robot point_mass "a" {{ start = (0, 0)  radius = 0.3  target {{ center = (20, 0) }} }}
                  robot point_mass "b" {{ start = (20, 3)  radius = 0.3  target {{ center = (0, 3) }} }}
                  {obstacle}
                  law {law}  solver {solver}
                }}"#
            ));
            let summary = simulate(&scenario, &mut Recorder::default());
            let case = format!("{law} {obstacle} {solver}");
            assert_eq!(summary.robots.len(), 2, "{case}");
            for robot in &summary.robots {
                let Outcome::NumericalError { reason, t, .. } = robot.result.outcome else {
                    panic!("{case}: {:?}", robot.result.outcome);
                };
                assert_eq!(reason, navsim::solver::NumericalIssue::NotFinite, "{case}");
                // rk4's step is 0.01 long, dopri5's at most `moving::MAX_STEP` = 0.05.
                assert!(t <= 1.0 && t > 1.0 - 0.051, "{case}: at t = {t}");
            }
        }
    }
}
