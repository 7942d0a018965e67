//! Walls (segments, polylines, arcs) in the paper's law: against the
//! paper's circle, against an independent evaluation of the formulas of
//! docs/language.md, and whole runs against a second integrator.

use navsim::dynamics::{LawValue, PointMassSystem, System};
use navsim::model::{Curve, Robot, Scenario, Vec2, Wall};
use navsim::solver::{simulate, ObstacleKind, Outcome};

use super::scenarios::*;

fn segment(from: Vec2, to: Vec2, width: f64) -> Wall {
    wall(Curve::Segment { from, to }, width)
}

fn with_walls(mut scenario: Scenario, walls: Vec<Wall>, radius: f64) -> Scenario {
    scenario.walls = walls;
    if let Robot::PointMass(robot) = &mut scenario.robot {
        robot.radius = radius;
    }
    scenario
}

fn system(scenario: &Scenario) -> PointMassSystem {
    let Robot::PointMass(robot) = &scenario.robot else {
        panic!("a point mass");
    };
    PointMassSystem::new(robot, scenario)
}

/// Points on a grid around `center`, `half` on each side.
fn grid(center: Vec2, half: f64, count: usize) -> impl Iterator<Item = Vec2> {
    (0..count).flat_map(move |i| {
        (0..count).map(move |j| {
            let step = 2.0 * half / (count - 1) as f64;
            center + v(-half + step * i as f64, -half + step * j as f64)
        })
    })
}

#[test]
fn a_zero_length_segment_is_the_papers_circle_bit_for_bit() {
    let (o, w) = (v(10.0, 9.0), 1.5);
    let (start, target) = (v(2.0, 3.0), v(20.0, 14.0));
    let solver = rk4(0.01, 100.0, 1e-3);
    let mut circle = ellipse(o, w, w);
    circle.d_max = None;
    let as_circle = with_walls(
        point_mass(start, target, vec![circle], solver.clone()),
        vec![],
        0.3,
    );
    let as_segment = with_walls(
        point_mass(start, target, vec![], solver),
        vec![segment(o, o, w)],
        0.3,
    );
    let (circle, segment) = (system(&as_circle), system(&as_segment));
    let mut in_zone = 0;
    for x in grid(o, 3.5, 41) {
        let (a, b) = (circle.evaluate(0.0, &x), segment.evaluate(0.0, &x));
        assert_eq!(a.rate, b.rate, "at {x}");
        assert_eq!(a.law, b.law, "at {x}");
        assert_eq!(a.min_r.to_bits(), b.min_r.to_bits(), "at {x}");
        assert_eq!(a.inside.is_some(), b.inside.is_some(), "at {x}");
        in_zone += usize::from(a.law != LawValue::Paper { sum: 0.0 });
    }
    assert!(in_zone > 300, "{in_zone} points in the sensing zone");
    let (a, b) = (
        simulate(&as_circle, &mut ()),
        simulate(&as_segment, &mut ()),
    );
    assert_eq!(a.result.final_position, b.result.final_position);
    assert_eq!(a.stats.steps, b.stats.steps);
}

/// The velocity (4) with `S` the sum of one term `α β / R`, written
/// directly from the paper: `u = v (cos(ξ + ε), sin(ξ + ε))`.
fn paper_velocity(x: Vec2, e: Vec2, start: Vec2, nearest: Vec2, w: f64, d_max: f64) -> Vec2 {
    let (dx, dy) = (x.x - nearest.x, x.y - nearest.y);
    let delta2 = dx * dx + dy * dy;
    let r = delta2 / (w * w) - 1.0;
    let d = delta2 / ((w + d_max) * (w + d_max));
    let f = dx * (e.y - x.y) - dy * (e.x - x.x);
    let beta = if f <= 0.0 { 1.0 } else { -1.0 };
    let sum = if d < 1.0 { (1.0 - d) * beta / r } else { 0.0 };
    let speed = (x - e).norm() / (start - e).norm();
    let angle = (e.y - x.y).atan2(e.x - x.x) + sum.atan();
    v(speed * angle.cos(), speed * angle.sin())
}

/// Compares the engine's rate with [`paper_velocity`] at every grid point
/// outside the inflated wall; returns how many lay in the sensing zone.
fn compare_with_formulas(scenario: &Scenario, nearest: impl Fn(Vec2) -> Vec2, w: f64) -> usize {
    let sys = system(scenario);
    let (start, e) = (scenario.robot.start(), scenario.target.center);
    let mut in_zone = 0;
    for x in grid(v(10.0, 10.0), 6.0, 61) {
        let c = nearest(x);
        let delta = (x - c).norm();
        if delta <= w * (1.0 + 1e-9) {
            // Grid points on the boundary itself may round either way.
            let clearly_inside = delta < w * (1.0 - 1e-9);
            assert!(
                !clearly_inside || sys.rate(0.0, &x).is_err(),
                "inside at {x}"
            );
            continue;
        }
        let expected = paper_velocity(x, e, start, c, w, scenario.d_max);
        let rate = sys.rate(0.0, &x).expect("outside the wall");
        assert!(
            (rate - expected).norm() < 1e-12,
            "at {x}: {rate} vs {expected}"
        );
        in_zone += usize::from(sys.evaluate(0.0, &x).law != LawValue::Paper { sum: 0.0 });
    }
    in_zone
}

#[test]
fn the_segment_law_is_the_formula_at_its_nearest_point() {
    let (a, b, w) = (v(7.0, 6.0), v(13.0, 12.0), 0.8);
    let scenario = with_walls(
        point_mass(v(1.0, 15.0), v(19.0, 4.0), vec![], rk4(0.01, 10.0, 1e-3)),
        vec![segment(a, b, 0.5)],
        0.3,
    );
    // The nearest point by the normal equations, clamped to the ends.
    let nearest = |x: Vec2| {
        let t = ((x.x - a.x) * (b.x - a.x) + (x.y - a.y) * (b.y - a.y)) / 72.0;
        let t = t.clamp(0.0, 1.0);
        v(a.x + t * 6.0, a.y + t * 6.0)
    };
    assert!(compare_with_formulas(&scenario, nearest, w) > 500);
}

#[test]
fn the_arc_law_is_the_formula_at_its_nearest_point() {
    let (o, rho, w) = (v(10.0, 10.0), 4.0, 0.6);
    // Counter-clockwise from −60° to 60°: the arc opens to the left.
    let (from, to) = ((-60f64).to_radians(), 60f64.to_radians());
    let arc = Curve::Arc {
        center: o,
        radius: rho,
        from,
        to,
    };
    let scenario = with_walls(
        point_mass(v(10.0, 10.5), v(19.0, 10.0), vec![], rk4(0.01, 10.0, 1e-3)),
        vec![wall(arc, 0.6)],
        0.0,
    );
    let nearest = |x: Vec2| {
        let d = x - o;
        // The direction relative to `from`, by rotating `d` back by `from`.
        let (s, c) = from.sin_cos();
        let relative = (c * d.y - s * d.x).atan2(c * d.x + s * d.y);
        let relative = if relative < 0.0 {
            relative + std::f64::consts::TAU
        } else {
            relative
        };
        if relative <= to - from {
            return o + d / d.norm() * rho;
        }
        let ends = [from, to].map(|angle| o + v(angle.cos(), angle.sin()) * rho);
        if (x - ends[1]).norm() < (x - ends[0]).norm() {
            ends[1]
        } else {
            ends[0]
        }
    };
    assert!(compare_with_formulas(&scenario, nearest, w) > 500);
}

/// A corridor with a bend, as one polyline each side, run by both
/// integrators.
fn bent_corridor(solver: navsim::model::SolverSettings) -> Scenario {
    let polyline = |points: Vec<Vec2>| {
        wall(
            Curve::Polyline {
                points,
                closed: false,
            },
            0.2,
        )
    };
    let mut scenario = point_mass(v(1.0, 1.0), v(12.0, 9.0), vec![], solver);
    scenario.d_max = 0.8;
    with_walls(
        scenario,
        vec![
            polyline(vec![v(0.0, 3.0), v(7.0, 3.0), v(7.0, 11.0)]),
            polyline(vec![v(0.0, -1.0), v(11.0, -1.0), v(11.0, 6.0)]),
        ],
        0.2,
    )
}

#[test]
fn rk4_and_dopri5_agree_on_a_bent_corridor() {
    let fine = simulate(&bent_corridor(rk4(0.001, 200.0, 1e-3)), &mut ()).result;
    let adaptive = simulate(&bent_corridor(dopri5(1e-10, 1e-12, 200.0, 1e-3)), &mut ()).result;
    assert!(fine.outcome.is_converged(), "{:?}", fine.outcome);
    assert!(adaptive.outcome.is_converged(), "{:?}", adaptive.outcome);
    let gap = (fine.final_position - adaptive.final_position).norm();
    assert!(gap < 1e-5, "{gap:e}");
}

#[test]
fn a_robot_driven_into_a_wall_collides_with_that_wall() {
    // The target sits just behind a long wall: the law turns along it but
    // the wall's far end is out of reach of a robot that must not move away.
    let mut scenario = point_mass(v(5.0, 2.0), v(5.0, 8.0), vec![], rk4(0.01, 200.0, 1e-3));
    scenario.d_max = 0.5;
    let scenario = with_walls(
        scenario,
        vec![segment(v(-40.0, 5.0), v(40.0, 5.0), 0.3)],
        0.0,
    );
    let summary = simulate(&scenario, &mut ());
    let held_by = match &summary.result.outcome {
        Outcome::Collision { obstacle, .. } => Some(obstacle),
        Outcome::Stalled { obstacle, .. } => obstacle.as_ref(),
        other => panic!("{other:?}"),
    };
    let held_by = held_by.expect("held by the wall");
    assert_eq!(
        (held_by.kind, held_by.name.as_str()),
        (ObstacleKind::Segment, "wall#0")
    );
    assert!(summary.result.final_position.y < 5.0 - 0.3 + 1e-9);
}

/// The scenario of `examples/walls/NAME.nav`.
fn wall_example(name: &str) -> Scenario {
    let path = format!("{}/examples/walls/{name}.nav", env!("CARGO_MANIFEST_DIR"));
    let bytes = std::fs::read(&path).expect("the example exists");
    let compiled = navsim::model::compile(&path, &bytes).expect("the example compiles");
    assert!(compiled.warnings.is_empty(), "{name} warns");
    compiled
        .file
        .only_scenario()
        .unwrap_or_else(|error| panic!("{name}: {error}"))
}

#[test]
fn the_room_and_the_bend_converge_and_the_u_trap_holds_the_robot() {
    for name in ["room", "bend"] {
        let summary = simulate(&wall_example(name), &mut ());
        assert!(
            summary.result.outcome.is_converged(),
            "{name}: {:?}",
            summary.result.outcome
        );
    }
    let summary = simulate(&wall_example("u_trap"), &mut ());
    let Outcome::Stalled {
        obstacle: Some(obstacle),
        position,
        ..
    } = &summary.result.outcome
    else {
        panic!("{:?}", summary.result.outcome);
    };
    assert_eq!(obstacle.name, "U");
    // Against the bottom of the U (y = 3 + 0.2 + r_p 0.2), short of the target.
    assert!((position.y - 3.4).abs() < 1e-2, "{position}");
}

/// Every law through the bent corridor: rk4 at a fine step against dopri5
/// at tight tolerances, to 1e-5 at the end and at the same outcome.
#[test]
fn every_law_agrees_between_integrators_in_a_bent_corridor() {
    use navsim::model::Law;
    let laws = [
        Law::Apf {
            eta: 1.0,
            rho0: None,
        },
        Law::Cbf { gamma: 1.0 },
        Law::Navigation { kappa: 4.0 },
    ];
    for law in laws {
        let run = |solver| {
            let mut scenario = bent_corridor(solver);
            scenario.law = law;
            simulate(&scenario, &mut ())
        };
        let fine = run(rk4(0.001, 200.0, 1e-3));
        let adaptive = run(dopri5(1e-10, 1e-12, 200.0, 1e-3));
        assert_eq!(
            std::mem::discriminant(&fine.result.outcome),
            std::mem::discriminant(&adaptive.result.outcome),
            "{law}"
        );
        let gap = (fine.result.final_position - adaptive.result.final_position).norm();
        assert!(gap < 1e-5, "{law}: {gap:e}");
    }
}
