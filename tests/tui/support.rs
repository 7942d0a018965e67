//! Hand-built scenarios, synthetic runs and helpers to read drawn buffers.

use std::sync::mpsc;

use navsim::model::{
    Obstacle, ObstacleShape, PointMass, Robot, Scenario, SolverSettings, Span, Target, Vec2,
    Workspace,
};
use navsim::solver::Sample;
use navsim::tui::{App, Feed, Launcher, Severity, Theme, TraceEnd, TraceEvent};
use ratatui::buffer::Buffer;

pub(crate) fn circle(label: &str, center: (f64, f64), radius: f64) -> Obstacle {
    Obstacle {
        label: Some(label.into()),
        shape: ObstacleShape::Circle,
        center: Vec2::new(center.0, center.1),
        semi_axes: Vec2::repeat(radius),
        angle: 0.0,
        d_max: None,
        motion: None,
        span: Span::default(),
    }
}

/// A point mass from `start` to `target` among `obstacles`, in `[0, 30]²`.
pub(crate) fn point_mass(
    name: &str,
    start: (f64, f64),
    target: (f64, f64),
    obstacles: Vec<Obstacle>,
) -> Scenario {
    Scenario {
        name: name.into(),
        sweep: Vec::new(),
        law: Default::default(),
        robot: Robot::PointMass(PointMass {
            start: Vec2::new(start.0, start.1),
            speed: 1.0,
            radius: 0.0,
        }),
        target: Target {
            center: Vec2::new(target.0, target.1),
            radius: 0.5,
        },
        d_max: 1.0,
        obstacles,
        walls: Vec::new(),
        fleet: Vec::new(),
        workspace: Workspace {
            min: Vec2::zeros(),
            max: Vec2::repeat(30.0),
            explicit: true,
        },
        solver: SolverSettings::default(),
        span: Span::default(),
    }
}

/// A straight run at the rate of eq. (3), sampled every `dt` up to `t_end`,
/// with one event halfway and a converged end. Not the engine: a fixture
/// whose every value is known.
pub(crate) fn straight_run(scenario: &Scenario, dt: f64, t_end: f64) -> Vec<Feed> {
    let start = scenario.robot.start();
    let target = scenario.target.center;
    let d0 = (start - target).norm();
    let rate = scenario.robot.speed() / d0;
    let steps = (t_end / dt).round() as usize;
    let mut feed: Vec<Feed> = (0..=steps)
        .map(|k| {
            let t = k as f64 * dt;
            let offset = (start - target) * (-rate * t).exp();
            let lyapunov = 0.5 * offset.norm_squared();
            Feed::Point(Sample {
                t,
                position: target + offset,
                joints: None,
                lyapunov,
                lyapunov_rate: -2.0 * rate * lyapunov,
                epsilon: 0.0,
                speed: rate * offset.norm(),
                min_r: f64::INFINITY,
                robot: None,
            })
        })
        .collect();
    feed.insert(
        steps / 2 + 1,
        Feed::Event(TraceEvent {
            t: (steps / 2) as f64 * dt,
            text: "halfway".into(),
            severity: Severity::Info,
        }),
    );
    feed.push(Feed::Finished(TraceEnd {
        outcome: "converged".into(),
        severity: Severity::Success,
        final_time: steps as f64 * dt,
    }));
    feed
}

/// A launcher that hands every scenario a finished straight run at once and
/// counts the launches.
pub(crate) fn straight_launcher(
    dt: f64,
    t_end: f64,
    launches: std::rc::Rc<std::cell::Cell<usize>>,
) -> Launcher {
    Box::new(move |scenario: &Scenario| {
        launches.set(launches.get() + 1);
        let (sender, receiver) = mpsc::channel();
        for message in straight_run(scenario, dt, t_end) {
            sender.send(message).expect("the receiver is alive");
        }
        receiver
    })
}

/// Two straight scenarios, with a finished run of 100 s sampled every 0.5 s.
pub(crate) fn two_scenario_app() -> (App, std::rc::Rc<std::cell::Cell<usize>>) {
    let launches = std::rc::Rc::new(std::cell::Cell::new(0));
    let scenarios = vec![
        point_mass(
            "first",
            (5.0, 5.0),
            (25.0, 25.0),
            vec![circle("big", (15.0, 14.0), 3.0)],
        ),
        point_mass("second", (25.0, 5.0), (5.0, 25.0), Vec::new()),
    ];
    let app = App::new(
        "two.nav",
        scenarios,
        0,
        Theme::plain(),
        straight_launcher(0.5, 100.0, launches.clone()),
    );
    (app, launches)
}

/// The buffer's text, one string per row.
pub(crate) fn rows(buffer: &Buffer) -> Vec<String> {
    let area = buffer.area;
    (area.top()..area.bottom())
        .map(|y| {
            (area.left()..area.right())
                .map(|x| buffer[(x, y)].symbol())
                .collect()
        })
        .collect()
}

/// The positions `(x, y)` in dots of every braille dot set in the buffer.
pub(crate) fn braille_dots(buffer: &Buffer) -> Vec<(u32, u32)> {
    // Unicode braille: bit k of the offset from U+2800 is dot k+1 in the
    // order (0,0) (0,1) (0,2) (1,0) (1,1) (1,2) (0,3) (1,3).
    const DOTS: [(u32, u32); 8] = [
        (0, 0),
        (0, 1),
        (0, 2),
        (1, 0),
        (1, 1),
        (1, 2),
        (0, 3),
        (1, 3),
    ];
    let area = buffer.area;
    let mut dots = Vec::new();
    for y in area.top()..area.bottom() {
        for x in area.left()..area.right() {
            let Some(c) = buffer[(x, y)].symbol().chars().next() else {
                continue;
            };
            let code = c as u32;
            if (0x2801..=0x28FF).contains(&code) {
                for (bit, (dx, dy)) in DOTS.iter().enumerate() {
                    if (code - 0x2800) & (1 << bit) != 0 {
                        dots.push((u32::from(x) * 2 + dx, u32::from(y) * 4 + dy));
                    }
                }
            }
        }
    }
    dots
}

/// Snapshots of this test binary live in `tests/snapshots/`, named `tui_*`.
pub(crate) fn snapshot(name: &str, value: &str) {
    let mut settings = insta::Settings::clone_current();
    settings.set_snapshot_path("../snapshots");
    settings.set_prepend_module_to_snapshot(false);
    settings.bind(|| insta::assert_snapshot!(format!("tui_{name}"), value));
}

/// An app whose runs are simulated by the real engine on this thread, so
/// every frame is the same on every machine.
pub(crate) fn engine_app(file_label: &str, scenarios: Vec<Scenario>) -> App {
    let launcher: Launcher = Box::new(navsim::tui::simulate_to_feed);
    App::new(file_label, scenarios, 0, Theme::plain(), launcher)
}

/// The scenarios of an example file, compiled by the real front end.
pub(crate) fn example(file: &str) -> Vec<Scenario> {
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("examples")
        .join(file);
    let bytes = std::fs::read(&path).expect("the example exists");
    match navsim::model::compile(file, &bytes) {
        Ok(compiled) => compiled.file.scenarios,
        Err(diagnostics) => panic!("{file} compiles: {diagnostics:?}"),
    }
}

/// A small file for `--watch` tests: one scenario `name`, a point mass
/// past one pillar, quick to run even in a debug build.
pub(crate) fn watched_source(name: &str) -> String {
    format!(
        "scenario \"{name}\" {{
  workspace {{ min = (0, 0)  max = (12, 6) }}
  robot point_mass {{ start = (1, 3)  speed = 1 }}
  target {{ center = (11, 3)  radius = 0.2 }}
  d_max = 1
  ellipse \"pillar\" {{ center = (6, 3.4)  axes = (1, 1) }}
  solver rk4 {{ dt = 0.01  t_max = 100 }}
}}
"
    )
}

/// A file for `--watch` tests that does not compile: the target's radius
/// is negative.
pub(crate) const BROKEN_SOURCE: &str = "scenario \"broken\" {
  robot point_mass { start = (1, 3)  speed = 1 }
  target { center = (11, 3)  radius = -1 }
  d_max = 1
}
";
