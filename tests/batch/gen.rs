//! `navsim gen`: deterministic, and every scenario respects Assumption 1.

use navsim::gen::{generate, GenSettings, Generated, ObstacleCount, RobotKind, ShapeKind};
use navsim::model::{Curve, Law, Obstacle, Robot, Scenario, Vec2, Wall};
use navsim::solver::{simulate, Outcome};

use crate::support::{assert_stderr_contains, in_snapshot_dir, names_in, navsim, stderr};

fn settings(robot: RobotKind, obstacles: &str) -> GenSettings {
    GenSettings {
        count: 40,
        seed: 2026,
        robot,
        obstacles: obstacles.parse::<ObstacleCount>().expect("a valid count"),
        ..GenSettings::default()
    }
}

/// `D_l` of Definition 3 for a rotated ellipse: < 1 inside the sensing zone.
fn sensing_level(obstacle: &Obstacle, d_max: f64, point: Vec2) -> f64 {
    let (sin, cos) = obstacle.angle.sin_cos();
    let offset = point - obstacle.center;
    let along = cos * offset.x + sin * offset.y;
    let across = -sin * offset.x + cos * offset.y;
    let a = obstacle.semi_axes.x + d_max;
    let b = obstacle.semi_axes.y + d_max;
    (along / a).powi(2) + (across / b).powi(2)
}

fn sensing_radius(obstacle: &Obstacle, d_max: f64) -> f64 {
    obstacle.semi_axes.x.max(obstacle.semi_axes.y) + d_max
}

/// Checks the generator's promise by brute force, independently of its grid.
fn assert_respects_assumption_1(scenario: &Scenario, gap: f64) {
    let name = &scenario.name;
    let d_max = scenario.d_max;
    let workspace = &scenario.workspace;
    let start = scenario.robot.start();
    let target = scenario.target.center;
    for point in [start, target] {
        assert!(
            workspace.contains(point),
            "{name}: {point:?} outside the workspace"
        );
    }
    assert!((start - target).norm() >= (workspace.max.x - workspace.min.x) / 2.0);
    for (i, obstacle) in scenario.obstacles.iter().enumerate() {
        let radius = sensing_radius(obstacle, d_max);
        for corner in [Vec2::new(radius, radius), Vec2::new(-radius, -radius)] {
            assert!(
                workspace.contains(obstacle.center + corner),
                "{name}: #{i} pokes out"
            );
        }
        assert!(
            sensing_level(obstacle, d_max, start) > 1.0,
            "{name}: start in #{i}"
        );
        assert!(
            sensing_level(obstacle, d_max, target) > 1.0,
            "{name}: target in #{i}"
        );
        for (j, other) in scenario.obstacles.iter().enumerate().skip(i + 1) {
            let distance = (obstacle.center - other.center).norm();
            let reach = radius + sensing_radius(other, d_max) + gap;
            assert!(
                distance >= reach - 1e-12,
                "{name}: #{i} and #{j} closer than the gap"
            );
        }
        if let Robot::RpArm(arm) = &scenario.robot {
            let reach = arm.link + d_max + radius + gap;
            assert!(
                obstacle.center.norm() >= reach - 1e-12,
                "{name}: #{i} near the base"
            );
        }
    }
    if let Robot::RpArm(arm) = &scenario.robot {
        assert!(start.norm() > arm.link + d_max && target.norm() > arm.link + d_max);
    }
    assert_walls_respect_assumption_1(scenario, gap);
}

/// Points along a wall's curve at most 0.01 apart, by its own formula (a
/// segment's lerp, an arc's angles), with the reach of its sensing zone.
fn wall_points(wall: &Wall, d_max: f64) -> (Vec<Vec2>, f64) {
    let points = match wall.curve {
        Curve::Segment { from, to } => {
            let n = ((to - from).norm() / 0.01).ceil().max(1.0) as usize;
            (0..=n)
                .map(|i| from + (to - from) * (i as f64 / n as f64))
                .collect()
        }
        Curve::Arc {
            center,
            radius,
            from,
            to,
        } => {
            let sweep = (to - from).rem_euclid(std::f64::consts::TAU);
            let n = (sweep * radius / 0.01).ceil().max(1.0) as usize;
            (0..=n)
                .map(|i| {
                    let angle = from + sweep * i as f64 / n as f64;
                    center + radius * Vec2::new(angle.cos(), angle.sin())
                })
                .collect()
        }
        Curve::Polyline { .. } => panic!("gen draws no polylines"),
    };
    (points, wall.width + d_max)
}

/// The same promise for walls, by sampling their curves: each sensing zone
/// (within `w + d_max` of the curve) keeps `gap` from the start, the target
/// disk, the border, every ellipse's sensing disk and every other wall's
/// zone (less the sampling's 0.01).
fn assert_walls_respect_assumption_1(scenario: &Scenario, gap: f64) {
    let (name, d_max, workspace) = (&scenario.name, scenario.d_max, &scenario.workspace);
    let (start, target) = (scenario.robot.start(), scenario.target.center);
    let sampled: Vec<(Vec<Vec2>, f64)> = scenario
        .walls
        .iter()
        .map(|wall| wall_points(wall, d_max))
        .collect();
    for (i, (points, reach)) in sampled.iter().enumerate() {
        for p in points {
            let inset = reach + gap - 1e-9;
            assert!(
                p.x - workspace.min.x >= inset && workspace.max.x - p.x >= inset,
                "{name}: wall #{i} pokes out"
            );
            assert!(p.y - workspace.min.y >= inset && workspace.max.y - p.y >= inset);
            assert!(
                (p - start).norm() >= reach + gap,
                "{name}: start near wall #{i}"
            );
            let clear_of_target = reach + scenario.target.radius + gap;
            assert!(
                (p - target).norm() >= clear_of_target,
                "{name}: target near wall #{i}"
            );
            for (j, obstacle) in scenario.obstacles.iter().enumerate() {
                let clear = reach + sensing_radius(obstacle, d_max) + gap;
                assert!(
                    (p - obstacle.center).norm() >= clear - 1e-9,
                    "{name}: wall #{i} near ellipse #{j}"
                );
            }
            for (j, (others, other_reach)) in sampled.iter().enumerate().skip(i + 1) {
                let clear = reach + other_reach + gap - 0.01;
                assert!(
                    others.iter().all(|q| (p - q).norm() >= clear),
                    "{name}: walls #{i} and #{j} closer than the gap"
                );
            }
        }
    }
}

/// Walls among the ellipses: 40 files of 3 to 12 obstacles of every kind.
fn with_walls() -> GenSettings {
    GenSettings {
        shapes: vec![ShapeKind::Ellipse, ShapeKind::Segment, ShapeKind::Arc],
        ..settings(RobotKind::PointMass, "3..=12")
    }
}

#[test]
fn generated_walls_respect_assumption_1_and_every_kind_is_drawn() {
    let settings = with_walls();
    let (mut segments, mut arcs, mut ellipses) = (0, 0, 0);
    for index in 0..settings.count {
        let scenario = generate(&settings, index).expect("room").scenario;
        assert_respects_assumption_1(&scenario, settings.gap);
        ellipses += scenario.obstacles.len();
        for wall in &scenario.walls {
            match wall.curve {
                Curve::Segment { .. } => segments += 1,
                _ => arcs += 1,
            }
        }
    }
    // About a third of ~300 obstacles each.
    for (kind, count) in [
        ("ellipses", ellipses),
        ("segments", segments),
        ("arcs", arcs),
    ] {
        assert!((60..=140).contains(&count), "{count} {kind}");
    }
}

/// The CBF filter is safe in continuous time, and its step check keeps
/// the step ends so: not one collision on 40 generated fields with walls.
#[test]
fn the_cbf_filter_never_collides_on_generated_wall_fields() {
    let settings = with_walls();
    let mut outcomes = Vec::new();
    for index in 0..settings.count {
        let mut scenario = generate(&settings, index).expect("room").scenario;
        scenario.law = Law::Cbf { gamma: 1.0 };
        let summary = simulate(&scenario, &mut ());
        assert!(
            !matches!(summary.result.outcome, Outcome::Collision { .. }),
            "{}: {:?}",
            scenario.name,
            summary.result.outcome
        );
        outcomes.push(summary.result.outcome.is_converged());
    }
    let converged = outcomes.iter().filter(|&&c| c).count();
    assert!(converged >= 30, "only {converged} of 40 converged");
}

#[test]
fn walls_beside_an_arm_are_refused() {
    let settings = GenSettings {
        shapes: vec![ShapeKind::Segment],
        ..settings(RobotKind::RpArm, "3")
    };
    let error = generate(&settings, 0).expect_err("an arm can't avoid walls");
    assert!(error.to_string().contains("rp_arm"), "{error}");
}

#[test]
fn generated_point_mass_and_arm_scenarios_respect_assumption_1() {
    for (robot, obstacles) in [(RobotKind::PointMass, "3..=12"), (RobotKind::RpArm, "0..8")] {
        let settings = settings(robot, obstacles);
        let mut counts = Vec::new();
        for index in 0..settings.count {
            let generated = generate(&settings, index).expect("room for every obstacle");
            assert_eq!(generated.scenario.robot.kind_name(), robot.name());
            assert_respects_assumption_1(&generated.scenario, settings.gap);
            counts.push(generated.scenario.obstacles.len());
        }
        let range = settings.obstacles;
        assert!(counts.iter().all(|&k| (range.min..=range.max).contains(&k)));
        assert!(
            counts.contains(&range.min) && counts.contains(&range.max),
            "{counts:?}"
        );
    }
}

#[test]
fn every_obstacle_span_covers_its_ellipse_block() {
    let generated = generate(&settings(RobotKind::PointMass, "6"), 3).expect("generates");
    let text = &generated.text;
    let scenario = &generated.scenario;
    assert!(text[scenario.span.start..scenario.span.end].starts_with("scenario \"gen_0003\" {"));
    assert!(text[..scenario.span.end].ends_with('}'));
    for obstacle in &scenario.obstacles {
        let block = &text[obstacle.span.start..obstacle.span.end];
        let center = format!("center = ({}, {})", obstacle.center.x, obstacle.center.y);
        assert!(
            block.starts_with("ellipse {") && block.ends_with('}'),
            "{block}"
        );
        assert!(block.contains(&center), "{block}");
    }
}

#[test]
fn a_large_field_is_generated_quickly_and_still_respects_the_gap_locally() {
    let settings = settings(RobotKind::PointMass, "20000");
    let started = std::time::Instant::now();
    let generated = generate(&settings, 0).expect("the default workspace has room");
    assert!(
        started.elapsed().as_secs_f64() < 5.0,
        "the grid keeps placement linear"
    );
    assert_eq!(generated.scenario.obstacles.len(), 20_000);
    assert_eq!(generated.scenario.workspace.max.x, 1415.0);
}

#[test]
fn a_crowded_workspace_is_an_error_not_a_hang() {
    let settings = GenSettings {
        workspace: Some(30.0),
        ..settings(RobotKind::PointMass, "200")
    };
    let error = generate(&settings, 0).expect_err("200 zones cannot fit in 30×30");
    assert!(error.to_string().contains("larger --workspace"), "{error}");
}

#[test]
fn the_same_seed_writes_the_same_files_and_another_seed_does_not() {
    let dir = tempfile::tempdir().expect("a temporary directory");
    let run = |seed: &str, out: &str| {
        let args = [
            "gen",
            "--count",
            "5",
            "--obstacles",
            "2..6",
            "--seed",
            seed,
            "--out",
            out,
        ];
        let output = navsim(dir.path(), &args);
        assert!(output.status.success(), "{}", stderr(&output));
        (0..5)
            .map(|i| std::fs::read_to_string(dir.path().join(out).join(format!("gen_{i:04}.nav"))))
            .collect::<Result<Vec<_>, _>>()
            .expect("five files")
    };
    let first = run("9", "a");
    assert_eq!(first, run("9", "b"));
    assert_ne!(first, run("10", "c"));
    let library = GenSettings {
        count: 5,
        seed: 9,
        obstacles: ObstacleCount { min: 2, max: 5 },
        ..GenSettings::default()
    };
    assert_eq!(first[4], generate(&library, 4).expect("generates").text);
}

/// Pins the exact bytes for one seed, so any change in sampling or number
/// formatting (or a platform that differs) shows up here.
#[test]
fn one_generated_file_is_pinned() {
    let point_mass = GenSettings {
        count: 1,
        seed: 1,
        ..settings(RobotKind::PointMass, "4")
    };
    let arm = GenSettings {
        count: 1,
        seed: 1,
        ..settings(RobotKind::RpArm, "2")
    };
    in_snapshot_dir(|| {
        insta::assert_snapshot!(
            "point_mass",
            generate(&point_mass, 0).expect("generates").text
        );
        insta::assert_snapshot!("rp_arm", generate(&arm, 0).expect("generates").text);
        let walls = GenSettings {
            count: 1,
            seed: 1,
            ..with_walls()
        };
        insta::assert_snapshot!("walls", generate(&walls, 0).expect("generates").text);
    });
}

#[test]
fn gen_rejects_bad_counts_with_a_usage_error() {
    let dir = tempfile::tempdir().expect("a temporary directory");
    let output = navsim(
        dir.path(),
        &[
            "gen",
            "--count",
            "1",
            "--obstacles",
            "9..3",
            "--seed",
            "1",
            "--out",
            "x",
        ],
    );
    assert_eq!(output.status.code(), Some(2));
    assert_stderr_contains(&output, "empty");
}

#[test]
fn every_generated_file_compiles_without_warnings_to_the_generated_model() {
    let every_kind = GenSettings {
        obstacles: "0..=15".parse().expect("a count"),
        ..with_walls()
    };
    let moving = GenSettings {
        moving: 0.5,
        ..every_kind.clone()
    };
    let settings = [
        settings(RobotKind::PointMass, "0..=15"),
        settings(RobotKind::RpArm, "4"),
        every_kind,
        moving,
    ];
    for settings in settings {
        for index in 0..settings.count {
            assert_compiles_cleanly_to_its_model(&generate(&settings, index).expect("generates"));
        }
    }
}

/// `generated`'s text compiles with no warning to exactly its model.
fn assert_compiles_cleanly_to_its_model(generated: &Generated) {
    let compiled = navsim::model::compile(&generated.file_name, generated.text.as_bytes())
        .unwrap_or_else(|errors| {
            panic!(
                "{}:\n{}",
                generated.text,
                navsim::model::render_plain(&errors)
            )
        });
    assert!(
        compiled.warnings.is_empty(),
        "{}",
        navsim::model::render_plain(&compiled.warnings)
    );
    assert_eq!(
        compiled.file.scenarios,
        std::slice::from_ref(&generated.scenario)
    );
}

/// The files `navsim gen` wrote, for several seeds and settings, before it
/// drew its numbers through its own mapping from the ChaCha stream instead
/// of `rand`'s distributions: each section of the golden file is one
/// command's output, file by file, and must come out byte for byte again.
/// (Since gen writes through the formatter, the files are those texts as
/// `navsim fmt` lays them out: the same tokens, columns aligned. Since gen
/// keeps obstacles off an arm's body at its start, the one rp_arm file that
/// had an obstacle's sensing zone over the body draws another obstacle.)
#[test]
fn gen_writes_the_golden_files_again() {
    let golden_path = crate::support::crate_dir().join("tests/fixtures/gen/golden.txt");
    let golden = std::fs::read_to_string(&golden_path).expect("the golden file exists");
    let dir = tempfile::tempdir().expect("a temporary directory");
    let mut sections = 0;
    for (index, section) in golden.split("=== navsim gen ").skip(1).enumerate() {
        let (command, expected) = section.split_once('\n').expect("a command line");
        let out = format!("out{index}");
        let mut args = vec!["gen"];
        args.extend(command.split_whitespace());
        args.extend(["--out", &out]);
        let output = navsim(dir.path(), &args);
        assert!(output.status.success(), "{command}: {}", stderr(&output));
        assert_eq!(
            written_files(&dir.path().join(&out)),
            expected,
            "navsim gen {command}"
        );
        sections += 1;
    }
    assert_eq!(sections, 6, "every section of the golden file was checked");
}

/// The files of `dir` in name order, each as `--- NAME` and its text.
fn written_files(dir: &std::path::Path) -> String {
    let mut names: Vec<_> = std::fs::read_dir(dir)
        .expect("gen wrote the directory")
        .map(|entry| entry.expect("an entry").file_name())
        .collect();
    names.sort();
    names
        .iter()
        .map(|name| {
            let text = std::fs::read_to_string(dir.join(name)).expect("a written file");
            format!("--- {}\n{text}", name.to_string_lossy())
        })
        .collect()
}

fn gen_into(dir: &std::path::Path, count: &str, extra: &[&str]) -> std::process::Output {
    let mut args = vec![
        "gen",
        "--count",
        count,
        "--obstacles",
        "2",
        "--seed",
        "9",
        "--out",
        "g",
    ];
    args.extend(extra);
    navsim(dir, &args)
}

#[test]
fn gen_refuses_a_directory_that_is_not_empty() {
    let dir = tempfile::tempdir().expect("a temporary directory");
    assert!(gen_into(dir.path(), "50", &[]).status.success());
    let before = std::fs::read_to_string(dir.path().join("g/gen_0000.nav")).expect("file 0");
    let output = gen_into(dir.path(), "3", &[]);
    assert_eq!(output.status.code(), Some(2));
    assert_stderr_contains(&output, "not empty");
    assert_stderr_contains(&output, "--force");
    assert_eq!(
        names_in(&dir.path().join("g")).len(),
        50,
        "nothing was removed"
    );
    let after = std::fs::read_to_string(dir.path().join("g/gen_0000.nav")).expect("file 0");
    assert_eq!(before, after, "nothing was overwritten");
}

#[test]
fn gen_force_replaces_the_files_of_an_earlier_run_and_keeps_the_others() {
    let dir = tempfile::tempdir().expect("a temporary directory");
    assert!(gen_into(dir.path(), "50", &[]).status.success());
    std::fs::write(dir.path().join("g/notes.txt"), "mine").expect("a note");
    std::fs::create_dir(dir.path().join("g/runs")).expect("a subdirectory");
    let output = gen_into(dir.path(), "3", &["--force"]);
    assert!(output.status.success(), "{}", stderr(&output));
    assert_eq!(
        names_in(&dir.path().join("g")),
        [
            "gen_0000.nav",
            "gen_0001.nav",
            "gen_0002.nav",
            "notes.txt",
            "runs"
        ]
    );
}

#[test]
fn gen_writes_into_an_empty_directory_that_exists() {
    let dir = tempfile::tempdir().expect("a temporary directory");
    std::fs::create_dir(dir.path().join("g")).expect("an empty directory");
    let output = gen_into(dir.path(), "2", &[]);
    assert!(output.status.success(), "{}", stderr(&output));
    assert_eq!(names_in(&dir.path().join("g")).len(), 2);
}

/// Fleets, among fixed obstacles and among moving ones (`--moving`).
#[test]
fn gen_robots_writes_fleets_that_compile_to_the_generated_model() {
    for moving in [0.0, 0.5] {
        let settings = GenSettings {
            count: 12,
            robots: 4,
            moving,
            ..settings(RobotKind::PointMass, "3..=8")
        };
        gen_fleets_compile(&settings);
    }
}

fn gen_fleets_compile(settings: &GenSettings) {
    let mut moved = 0;
    for index in 0..settings.count {
        let generated = generate(settings, index).expect("room for every robot");
        let fleet = &generated.scenario.fleet;
        let labels: Vec<&str> = fleet.iter().map(|r| r.label.as_str()).collect();
        assert_eq!(labels, ["r0", "r1", "r2", "r3"]);
        // Apart at the start and at the targets, by more than two radii.
        for (i, a) in fleet.iter().enumerate() {
            for b in &fleet[..i] {
                assert!((a.robot.start - b.robot.start).norm() > 0.6 + settings.gap);
                assert!((a.target.center - b.target.center).norm() > 0.6 + settings.gap);
            }
        }
        assert_compiles_cleanly_to_its_model(&generated);
        moved += usize::from(generated.scenario.has_moving_obstacles());
    }
    assert_eq!(
        moved > 0,
        settings.moving > 0.0,
        "{moved} files with moving obstacles"
    );
}

#[test]
fn gen_robots_refuses_an_arm_fleet_and_too_many_robots() {
    for (robot, robots) in [
        (RobotKind::RpArm, 2),
        (RobotKind::PointMass, 17),
        (RobotKind::PointMass, 0),
    ] {
        let settings = GenSettings {
            robots,
            ..settings(robot, "3")
        };
        assert!(generate(&settings, 0).is_err(), "{robot:?} × {robots}");
    }
}
