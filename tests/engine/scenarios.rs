//! Scenarios built by hand, independent of the language front end.

use navsim::model::{
    Curve, Obstacle, ObstacleShape, PointMass, Robot, RpArm, Scenario, SolverSettings, Span,
    Target, Vec2, Wall, Workspace,
};

pub(crate) fn v(x: f64, y: f64) -> Vec2 {
    Vec2::new(x, y)
}

pub(crate) fn rk4(dt: f64, t_max: f64, tolerance: f64) -> SolverSettings {
    SolverSettings::Rk4 {
        dt,
        t_max,
        tolerance,
    }
}

pub(crate) fn dopri5(rtol: f64, atol: f64, t_max: f64, tolerance: f64) -> SolverSettings {
    SolverSettings::Dopri5 {
        rtol,
        atol,
        t_max,
        tolerance,
    }
}

pub(crate) fn ellipse(center: Vec2, a: f64, b: f64) -> Obstacle {
    Obstacle {
        label: None,
        shape: ObstacleShape::Ellipse,
        center,
        semi_axes: v(a, b),
        angle: 0.0,
        d_max: None,
        motion: None,
        span: Span::default(),
    }
}

/// A wall of `width` about `curve`, with the scenario's `d_max`.
pub(crate) fn wall(curve: Curve, width: f64) -> Wall {
    Wall {
        label: None,
        curve,
        width,
        d_max: None,
        motion: None,
        span: Span::default(),
    }
}

pub(crate) fn point_mass(
    start: Vec2,
    target: Vec2,
    obstacles: Vec<Obstacle>,
    solver: SolverSettings,
) -> Scenario {
    Scenario {
        name: "hand".to_owned(),
        sweep: Vec::new(),
        law: Default::default(),
        robot: Robot::PointMass(PointMass {
            start,
            speed: 1.0,
            radius: 0.0,
        }),
        target: Target {
            center: target,
            radius: 0.1,
        },
        d_max: 1.0,
        obstacles,
        walls: Vec::new(),
        fleet: Vec::new(),
        workspace: Workspace {
            min: v(-100.0, -100.0),
            max: v(100.0, 100.0),
            explicit: true,
        },
        solver,
        span: Span::default(),
    }
}

pub(crate) fn rp_arm(start: Vec2, target: Vec2, link: f64, solver: SolverSettings) -> Scenario {
    let mut scenario = point_mass(start, target, Vec::new(), solver);
    scenario.robot = Robot::RpArm(RpArm {
        link,
        start,
        speed: 1.0,
        max_extension: None,
    });
    scenario
}

/// A field like the paper's Fig. 1: from (5, 5) to (25, 25) past ellipses.
pub(crate) fn fig1_like(solver: SolverSettings) -> Scenario {
    point_mass(
        v(5.0, 5.0),
        v(25.0, 25.0),
        vec![
            ellipse(v(10.0, 10.5), 2.0, 1.0),
            ellipse(v(15.0, 14.0), 1.0, 2.0),
            ellipse(v(20.0, 21.0), 1.5, 1.5),
        ],
        solver,
    )
}

/// The only scenario of a `.nav` text that compiles (named `test.nav` in
/// its diagnostics).
pub(crate) fn compiled(text: &str) -> Scenario {
    let compiled = navsim::model::compile("test.nav", text.as_bytes())
        .unwrap_or_else(|diagnostics| panic!("{diagnostics}"));
    compiled
        .file
        .only_scenario()
        .unwrap_or_else(|error| panic!("{error}"))
}
