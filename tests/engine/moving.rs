//! Moving obstacles (issue 14, part 2): runs against a second integrator,
//! collisions of an obstacle running into a robot that barely moves, the
//! swept-box index against the plain scan, and the audit's wording.

use super::scenarios::compiled;
use navsim::dynamics::{PointMassSystem, Potential, System};
use navsim::model::{Law, Robot, Scenario, SolverSettings, Vec2};
use navsim::solver::{simulate, simulate_system, Limits, ObstacleKind, Outcome, Part, Recorder};

pub(super) fn example(name: &str) -> Scenario {
    let path = format!("{}/examples/moving/{name}", env!("CARGO_MANIFEST_DIR"));
    compiled(&std::fs::read_to_string(path).expect("the example exists"))
}

pub(super) fn system(scenario: &Scenario) -> PointMassSystem {
    let Robot::PointMass(robot) = &scenario.robot else {
        panic!("a point mass");
    };
    PointMassSystem::new(robot, scenario)
}

fn with_solver(mut scenario: Scenario, solver: SolverSettings) -> Scenario {
    scenario.solver = solver;
    scenario
}

/// The outcome's time and place (the end of the run for a convergence).
fn ending(scenario: &Scenario) -> (String, f64, Vec2) {
    let summary = simulate(scenario, &mut Recorder::default());
    let kind = format!("{:?}", summary.result.outcome)
        .split(' ')
        .next()
        .unwrap_or_default()
        .to_owned();
    (kind, summary.final_time, summary.result.final_position)
}

#[test]
fn the_moving_examples_agree_between_rk4_and_dopri5() {
    for name in ["crossing.nav", "rotating.nav", "door.nav"] {
        assert_integrators_agree(name, &example(name));
    }
}

/// `scenario` ends the same way under rk4 (`dt = 0.005`) and a tight
/// dopri5: the same kind of outcome, at the same time and place to 1e-5.
pub(super) fn assert_integrators_agree(name: &str, scenario: &Scenario) {
    let t_max = scenario.solver.t_max();
    let tolerance = scenario.solver.tolerance();
    let rk4 = with_solver(
        scenario.clone(),
        SolverSettings::Rk4 {
            dt: 0.005,
            t_max,
            tolerance,
        },
    );
    let dopri5 = with_solver(
        scenario.clone(),
        SolverSettings::Dopri5 {
            rtol: 1e-10,
            atol: 1e-12,
            t_max,
            tolerance,
        },
    );
    let (a, b) = (ending(&rk4), ending(&dopri5));
    assert_eq!(a.0, b.0, "{name}: {a:?} vs {b:?}");
    assert!((a.1 - b.1).abs() < 1e-5, "{name}: t {a:?} vs {b:?}");
    assert!((a.2 - b.2).norm() < 1e-5, "{name}: position {a:?} vs {b:?}");
}

/// A circle of radius 1 sweeping along y = 5 at speed 2 into a robot of
/// radius 0.5 that crawls at 1e-6: the contact is at `|c(t) − x| = 1.5`,
/// `c(t) = (−4 + 2t, 5)`, so at `t = (5 − 1.5 + 4) / 2 = 3.75`.
#[test]
fn an_obstacle_running_into_a_robot_that_stands_still_is_a_located_collision() {
    assert_rammed(
        "robot point_mass { start = (5, 5)  speed = 1e-6  radius = 0.5 }
         target { center = (5, 9)  radius = 0.1 }
         d_max = 1
         circle \"ram\" { center = (-4 + 2*t, 5)  radius = 1 }",
        3.75,
        Vec2::new(5.0, 5.0),
    );
}

/// Runs the scenario of `body` under rk4 and dopri5 and checks that each
/// ends in a collision with its circle "ram" (the first obstacle) at time
/// `contact` (to 1e-6) where the robot stood, `at` (to 1e-5).
pub(super) fn assert_rammed(body: &str, contact: f64, at: Vec2) {
    assert_rammed_by(body, (ObstacleKind::Circle, "ram"), contact, at);
}

/// [`assert_rammed`] by the first obstacle of its kind, of kind and label
/// `rammer`, with the robot's position.
pub(super) fn assert_rammed_by(body: &str, rammer: (ObstacleKind, &str), contact: f64, at: Vec2) {
    assert_part_rammed_by(body, rammer, contact, (Part::Tip, at));
}

/// [`assert_rammed_by`] touching with `part` at `at`.
pub(super) fn assert_part_rammed_by(
    body: &str,
    rammer: (ObstacleKind, &str),
    contact: f64,
    (part, at): (Part, Vec2),
) {
    for solver in ["rk4 { dt = 0.01  t_max = 20 }", "dopri5 { t_max = 20 }"] {
        let scenario = compiled(&format!("scenario \"hit\" {{ {body}\n solver {solver} }}"));
        let summary = simulate(&scenario, &mut Recorder::default());
        let Outcome::Collision {
            obstacle,
            t,
            position,
            part: touched,
        } = &summary.result.outcome
        else {
            panic!("{solver}: {:?}", summary.result.outcome);
        };
        assert_eq!(*touched, part, "{solver}");
        assert_eq!(
            (obstacle.kind, obstacle.index, obstacle.label.as_deref()),
            (rammer.0, Some(0), Some(rammer.1))
        );
        assert!((t - contact).abs() < 1e-6, "{solver}: t = {t}");
        assert!((position - at).norm() < 1e-5, "{solver}: {position}");
    }
}

/// Everything a run produced, as text (`{:?}` of each f64 reads back to
/// the same bits).
fn run_text(system: &PointMassSystem, scenario: &Scenario) -> String {
    let mut recorder = Recorder::default();
    let mut summary = simulate_system(system, scenario, &Limits::default(), &mut recorder);
    summary.wall_time = 0.0;
    format!("{:?}\n{:?}\n{summary:?}", recorder.samples, recorder.events)
}

/// A field of 64 moving circles and segments crossing the robot's way (and
/// a few fixed ones), enough for the swept-box index.
fn swarm(seed: usize) -> Scenario {
    compiled(&format!(
        "scenario \"swarm\" {{
           workspace {{ min = (0, 0)  max = (40, 40) }}
           robot point_mass {{ start = (2, 20)  radius = 0.2 }}
           target {{ center = (38, 20)  radius = 0.3 }}
           d_max = 1
           for i in 0..8 {{
             for j in 0..6 {{
               circle {{ center = (5 + 4.3*i + 1.5*sin(0.3*t + i + {seed}), 3 + 6.5*j + 2*cos(0.2*t*(1 + j/7)))  radius = 0.4 + 0.05*j }}
             }}
             segment {{ from = (6 + 4*i, 36 + sin(t + i))  to = (7 + 4*i, 37)  width = 0.2 }}
             ellipse {{ center = (7 + 4*i, 12 - 0.3*t)  axes = (0.8, 0.3)  angle = 0.4*t + i }}
             circle {{ center = (4 + 4.5*i, 30)  radius = 0.3 }}
           }}
           solver rk4 {{ dt = 0.01  t_max = 120 }}
         }}"
    ))
}

#[test]
fn whole_runs_are_bit_identical_with_and_without_the_swept_box_index() {
    let mut saw_zones = 0;
    for seed in 0..3 {
        let scenario = swarm(seed);
        let indexed = system(&scenario);
        let plain = indexed.clone().without_index();
        let (a, b) = (run_text(&indexed, &scenario), run_text(&plain, &scenario));
        assert!(a.len() > 1000, "the run should have produced samples");
        saw_zones += a.matches("EnteredSensingZone").count();
        assert!(
            a == b,
            "seed {seed}: the indexed run differs from the plain one"
        );
    }
    assert!(
        saw_zones > 3,
        "the runs should meet moving obstacles: {saw_zones}"
    );
}

#[test]
fn evaluations_are_bit_identical_with_and_without_the_swept_box_index() {
    let scenario = swarm(1);
    let indexed = system(&scenario);
    let plain = indexed.clone().without_index();
    let mut in_zone = 0;
    for k in 0..40_000 {
        let t = k as f64 * 0.0031;
        let p = Vec2::new((k * 37 % 400) as f64 * 0.1, (k * 91 % 400) as f64 * 0.1);
        let (a, b) = (indexed.evaluate(t, &p), plain.evaluate(t, &p));
        assert_eq!(format!("{a:?}"), format!("{b:?}"), "t = {t}, p = {p}");
        assert_eq!(indexed.rate(t, &p), plain.rate(t, &p));
        in_zone += usize::from(a.nearest.is_some());
    }
    assert!(
        in_zone > 1000,
        "the probes should often be in a zone: {in_zone}"
    );
}

/// The paper's `dL/dt = −k‖x − e‖²/√(1 + S²)` holds pointwise whatever the
/// obstacles do, so `L` falls among moving obstacles too; the summary says
/// that the promise it does not keep is Theorem 2's collision avoidance.
#[test]
fn the_audit_says_which_promise_moving_obstacles_void() {
    let scenario = example("crossing.nav");
    assert_eq!(
        system(&scenario).potential(),
        Potential::LyapunovMovingObstacles
    );
    let summary = simulate(&scenario, &mut Recorder::default());
    assert!(summary.result.audit.monotonic, "{:?}", summary.result.audit);
    assert!(!summary.result.audit.potential.promised());
    let text = summary.to_string();
    assert!(
        text.contains("as (4) makes it among moving obstacles too; Theorem 2's collision-free promise covers fixed ones only")
            && text.contains("obstacles move here, which the paper's promise of collision-free convergence does not cover"),
        "{text}"
    );
}

#[test]
fn a_scenario_without_moving_obstacles_keeps_the_papers_promise() {
    let scenario = compiled(
        "scenario \"still\" {
           robot point_mass { start = (0, 0) }
           target { center = (10, 0.3) }
           d_max = 1
           circle { center = (5, 0)  radius = 1 }
         }",
    );
    assert_eq!(system(&scenario).potential(), Potential::Lyapunov);
}

/// The three laws besides the paper's; the navigation function at
/// `κ = 16`, since at `κ = 4` it stalls on `door.nav` at a critical point
/// (as with the door fixed open), where dopri5's step collapses on the
/// field's direction flip (5 min of debug steps to its cap; not a moving
/// obstacle's doing).
fn other_laws() -> [Law; 3] {
    [
        Law::Apf {
            eta: 1.0,
            rho0: None,
        },
        Law::Cbf { gamma: 1.0 },
        Law::Navigation { kappa: 16.0 },
    ]
}

/// Each other law on each moving example, rk4 at `dt = 0.005` against
/// dopri5 at `rtol = 1e-10`, over the first 30 units of time (the
/// encounters with the moving obstacles; the rest is the slow approach of
/// the target).
#[test]
fn every_law_agrees_between_rk4_and_dopri5_on_the_moving_examples() {
    let t_max = 30.0;
    for law in other_laws() {
        for name in ["crossing.nav", "rotating.nav", "door.nav"] {
            let mut scenario = example(name);
            scenario.law = law;
            let tolerance = scenario.solver.tolerance();
            let rk4 = SolverSettings::Rk4 {
                dt: 0.005,
                t_max,
                tolerance,
            };
            let dopri5 = SolverSettings::Dopri5 {
                rtol: 1e-10,
                atol: 1e-12,
                t_max,
                tolerance,
            };
            let a = ending(&with_solver(scenario.clone(), rk4));
            let b = ending(&with_solver(scenario, dopri5));
            assert_eq!(a.0, b.0, "{law} {name}: {a:?} vs {b:?}");
            assert!((a.1 - b.1).abs() < 1e-5, "{law} {name}: t {a:?} vs {b:?}");
            assert!(
                (a.2 - b.2).norm() < 1e-5,
                "{law} {name}: position {a:?} vs {b:?}"
            );
        }
    }
}

/// The CBF filter keeps clear of the crossing circle, the turning blade
/// and the closing door, where the paper's law hits the first two: its
/// time-varying barriers never fall below the step check's margin.
#[test]
fn the_cbf_filter_never_collides_on_the_moving_examples() {
    for name in ["crossing.nav", "rotating.nav", "door.nav"] {
        let mut scenario = example(name);
        scenario.law = Law::Cbf { gamma: 1.0 };
        let mut recorder = Recorder::default();
        let summary = simulate(&scenario, &mut recorder);
        assert!(
            !matches!(summary.result.outcome, Outcome::Collision { .. }),
            "{name}: {:?}",
            summary.result.outcome
        );
        let clearance = summary
            .result
            .clearance
            .as_ref()
            .expect("it meets the obstacles");
        assert!(clearance.min_r > 0.0, "{name}: {clearance:?}");
    }
}

/// A circle overtakes the robot from behind at three times its speed. The
/// robot moves away from it, so a fixed barrier (`∇R · u ≥ −γR`) would not
/// constrain it and it would be hit; the rate `∂R/∂t < 0` of the approaching
/// barrier makes the filter sidestep or outrun it.
#[test]
fn the_cbf_filter_escapes_an_obstacle_that_overtakes_it() {
    let scenario = compiled(
        "scenario \"overtaken\" {
           robot point_mass { start = (0, 0)  speed = 0.5  radius = 0.2 }
           target { center = (10, 0)  radius = 0.2 }
           d_max = 1
           circle \"chaser\" { center = (-4 + 1.5 * t, 0.3)  radius = 1 }
           law cbf { gamma = 1 }
           solver rk4 { dt = 0.01  t_max = 30 }
         }",
    );
    let summary = simulate(&scenario, &mut Recorder::default());
    assert!(
        !matches!(summary.result.outcome, Outcome::Collision { .. }),
        "{:?}",
        summary.result.outcome
    );
}

/// Among moving obstacles the potentials of APF and of the navigation
/// function are the instant's: their rises are information, not a broken
/// promise, and the summary says so.
#[test]
fn the_audit_does_not_promise_u_or_phi_among_moving_obstacles() {
    let expected = [
        Potential::ApfPotentialMovingObstacles,
        Potential::LyapunovUnpromised,
        Potential::NavigationFunctionMovingObstacles,
    ];
    for (law, potential) in other_laws().into_iter().zip(expected) {
        let mut scenario = example("crossing.nav");
        scenario.law = law;
        assert_eq!(system(&scenario).potential(), potential, "{law}");
        assert!(!potential.promised(), "{law}");
    }
    let mut scenario = example("crossing.nav");
    scenario.law = other_laws()[0];
    scenario.solver = SolverSettings::Rk4 {
        dt: 0.01,
        t_max: 12.0,
        tolerance: 1e-3,
    };
    let summary = simulate(&scenario, &mut Recorder::default());
    assert!(summary.result.audit.rises > 0, "{:?}", summary.result.audit);
    let text = summary.to_string();
    assert!(
        text.contains("allowed, the law does not promise it falls"),
        "{text}"
    );
}

/// A motion undefined from some time on (`sqrt(1 − t)` after `t = 1`) ends
/// the run as a numerical error there, as docs/language.md promises, even
/// far from the robot: a NaN position is nowhere, so it is not "outside the
/// sensing zone" either. For a moving ellipse and a moving wall alike, under
/// every law (each reads `MovingField::undefined_at`) and both integrators.
#[test]
fn a_motion_undefined_from_some_time_on_is_a_numerical_error_under_every_law() {
    let laws = ["", "law apf {}", "law cbf {}", "law navigation {}"];
    let obstacles = [
        "ellipse { center = (sqrt(1 - t), 50)  axes = (1, 1) }",
        "segment { from = (sqrt(1 - t), 50)  to = (5, 50)  width = 0.5 }",
    ];
    let solvers = ["rk4 { dt = 0.01  t_max = 50 }", "dopri5 { t_max = 50 }"];
    let cases = laws.iter().flat_map(|law| {
        let pairs = obstacles
            .iter()
            .flat_map(|o| solvers.iter().map(move |s| (o, s)));
        pairs.map(move |(obstacle, solver)| (law, obstacle, solver))
    });
    for (law, obstacle, solver) in cases {
        let scenario = compiled(&format!(
            "scenario \"undefined\" {{ robot point_mass {{ start = (0, 0)  speed = 1 }}
               target {{ center = (20, 0)  radius = 0.5 }}  d_max = 1  {obstacle}
               {law} solver {solver} }}"
        ));
        let summary = simulate(&scenario, &mut ());
        let case = format!("{law:?} {obstacle} {solver}");
        let Outcome::NumericalError { reason, t, .. } = summary.result.outcome else {
            panic!("{case}: {:?}", summary.result.outcome);
        };
        assert_eq!(reason, navsim::solver::NumericalIssue::NotFinite, "{case}");
        // The step that reaches past t = 1 fails: rk4's is 0.01 long,
        // dopri5's at most `moving::MAX_STEP` = 0.05.
        assert!(t <= 1.0 && t > 1.0 - 0.051, "{case}: at t = {t}");
    }
}
