//! The spatial index and the free-space skip change no bit: evaluations and
//! whole runs with them equal those of the plain sum over every obstacle.

use navsim::dynamics::field::FieldSum;
use navsim::dynamics::{ObstacleField, PointMassSystem};
use navsim::gen::{generate, GenSettings, ObstacleCount, RandomStream, ShapeKind};
use navsim::model::{Robot, Scenario, Vec2};
use navsim::solver::{simulate_system, Limits, Recorder};

/// A generated scenario with `count` obstacles, each turned by a random
/// angle and every third given its own `d_max`, so the index sees rotated
/// boxes and per-obstacle margins.
fn crowded(count: usize, seed: u64) -> Scenario {
    let settings = GenSettings {
        seed,
        obstacles: ObstacleCount {
            min: count,
            max: count,
        },
        ..GenSettings::default()
    };
    let mut scenario = generate(&settings, 0)
        .expect("the default density fits")
        .scenario;
    let mut random = RandomStream::new(seed, 0);
    for (l, obstacle) in scenario.obstacles.iter_mut().enumerate() {
        obstacle.angle = random.in_range(-4.0..4.0);
        if l % 3 == 0 {
            obstacle.d_max = Some(random.in_range(0.1..3.0));
        }
    }
    scenario
}

fn point_mass(scenario: &Scenario) -> &navsim::model::PointMass {
    match &scenario.robot {
        Robot::PointMass(robot) => robot,
        Robot::RpArm(_) => panic!("gen makes point masses by default"),
    }
}

/// Compares the step-end evaluations of two fields at `p` bit for bit and
/// returns the first.
fn assert_bit_identical_at(
    field: &ObstacleField,
    reference: &ObstacleField,
    p: Vec2,
    e: Vec2,
) -> FieldSum {
    let (a, b) = (field.accumulate_full(p, e), reference.accumulate_full(p, e));
    assert_eq!(a.sum.to_bits(), b.sum.to_bits(), "S differs at {p:?}");
    assert_eq!(a.inside, b.inside, "inside differs at {p:?}");
    assert_eq!(a.detail.min_r.to_bits(), b.detail.min_r.to_bits());
    assert_eq!(
        (a.detail.nearest, a.detail.zones),
        (b.detail.nearest, b.detail.zones)
    );
    a
}

#[test]
fn field_evaluations_are_bit_identical_with_and_without_the_index() {
    let scenario = crowded(300, 7);
    let radius = 0.3;
    let indexed = ObstacleField::new(&scenario.obstacles, radius, scenario.d_max);
    let plain = indexed.clone().without_index();
    let e = scenario.target.center;
    let side = scenario.workspace.max - scenario.workspace.min;
    let mut random = RandomStream::new(1, 0);
    let mut in_some_zone = 0;
    for _ in 0..20_000 {
        let p = scenario.workspace.min + Vec2::new(random.unit() * side.x, random.unit() * side.y);
        let a = assert_bit_identical_at(&indexed, &plain, p, e);
        assert_eq!(indexed.accumulate(p, e), plain.accumulate(p, e));
        in_some_zone += usize::from(a.detail.nearest.is_some());
    }
    assert!(
        in_some_zone > 1000,
        "the probes should often be in a zone: {in_some_zone}"
    );
}

/// Everything a run produced, as text: `{:?}` prints each f64 so that it
/// reads back to the same bits, so equal text means equal runs.
fn run_text(system: &PointMassSystem, scenario: &Scenario) -> String {
    let mut recorder = Recorder::default();
    let mut summary = simulate_system(system, scenario, &Limits::default(), &mut recorder);
    summary.wall_time = 0.0;
    format!("{:?}\n{:?}\n{summary:?}", recorder.samples, recorder.events)
}

#[test]
fn whole_runs_are_bit_identical_with_and_without_the_index() {
    for seed in 0..3 {
        let scenario = crowded(150, seed);
        let indexed = PointMassSystem::new(point_mass(&scenario), &scenario);
        let plain = indexed.clone().without_index();
        let (a, b) = (run_text(&indexed, &scenario), run_text(&plain, &scenario));
        assert!(a.len() > 1000, "the run should have produced samples");
        assert!(
            a == b,
            "seed {seed}: the indexed run differs from the plain one"
        );
    }
}

/// A random walk of `steps` steps from `start` through `scenario`'s
/// workspace grown by `margin` on every side, in steps short enough that the free-space skip's disks
/// serve many points and long enough that the walk enters and leaves zones
/// again and again: at every point, and between points, `field` gives
/// `reference`'s very bits. Returns the leftmost point's `x`.
fn walk_is_bit_identical(
    scenario: &Scenario,
    field: &ObstacleField,
    reference: &ObstacleField,
    start: Vec2,
    steps: usize,
    margin: f64,
) -> f64 {
    let e = scenario.target.center;
    let margin = Vec2::repeat(margin);
    let (min, max) = (
        scenario.workspace.min - margin,
        scenario.workspace.max + margin,
    );
    let mut random = RandomStream::new(2, 0);
    let mut p = start;
    let (mut in_zone, mut zone_changes, mut was_in) = (0, 0, false);
    let mut leftmost = p.x;
    for _ in 0..steps {
        let step = Vec2::new(random.in_range(-1.0..1.0), random.in_range(-1.0..1.0)) * 0.05;
        p = (p + step).sup(&min).inf(&max);
        leftmost = leftmost.min(p.x);
        let a = assert_bit_identical_at(field, reference, p, e);
        let nudged = p + step * 0.5;
        assert_eq!(field.accumulate(nudged, e), reference.accumulate(nudged, e));
        let is_in = a.detail.nearest.is_some();
        in_zone += usize::from(is_in);
        zone_changes += usize::from(is_in != was_in);
        was_in = is_in;
    }
    assert!(
        in_zone > steps / 100 && zone_changes > steps / 1000,
        "the walk should often enter zones: {in_zone} points in one, {zone_changes} entries and exits"
    );
    leftmost
}

/// A field too small for the index: the skip against the scan.
#[test]
fn field_evaluations_are_bit_identical_with_and_without_the_free_space_skip() {
    let scenario = crowded(24, 3);
    let skipping = ObstacleField::new(&scenario.obstacles, 0.3, scenario.d_max);
    let scanning = skipping.clone().without_free_space_skip();
    let centre = (scenario.workspace.min + scenario.workspace.max) * 0.5;
    walk_is_bit_identical(&scenario, &skipping, &scanning, centre, 200_000, 0.0);
}

/// A field with an index, whose skip looks for the boxes near the walk in
/// the grid, with one zone too large for the cells (returned everywhere),
/// and a walk from beside the leftmost obstacle, in and out of the grid: the index
/// and its skip against the scan.
#[test]
fn field_evaluations_through_the_index_are_bit_identical_with_the_skip() {
    let mut scenario = crowded(300, 8);
    scenario.obstacles[0].center = scenario.workspace.max;
    scenario.obstacles[0].d_max = Some(60.0);
    let leftmost = scenario.obstacles[1..]
        .iter()
        .map(|o| o.center)
        .min_by(|a, b| a.x.total_cmp(&b.x))
        .expect("300 obstacles");
    // Left of this no sensing zone reaches, nor the grid over their boxes.
    let grid_edge = (scenario.obstacles.iter())
        .map(|o| o.center.x - o.semi_axes.max() - o.effective_d_max(scenario.d_max) - 0.3)
        .fold(f64::INFINITY, f64::min);
    let indexed = ObstacleField::new(&scenario.obstacles, 0.3, scenario.d_max);
    let plain = indexed.clone().without_index();
    let start = leftmost - Vec2::new(3.0, 0.0);
    let reached = walk_is_bit_identical(&scenario, &indexed, &plain, start, 100_000, 30.0);
    assert!(
        reached < grid_edge - 1.0,
        "the walk stayed on the grid: {reached} against {grid_edge}"
    );
}

/// Two clusters 120 apart, many cells of empty grid between them: a disk
/// remembered in the gap, where no box lies within a cell's edge, must
/// still stop at that edge, or it would reach over the second cluster.
#[test]
fn a_disk_in_empty_cells_reaches_no_farther_than_a_cell_edge() {
    let scenario = crowded(64, 1);
    let mut obstacles = scenario.obstacles.clone();
    let shift = Vec2::new(
        scenario.workspace.max.x - scenario.workspace.min.x + 120.0,
        0.0,
    );
    obstacles.extend(scenario.obstacles.iter().map(|o| {
        let mut far = o.clone();
        far.center += shift;
        far
    }));
    let indexed = ObstacleField::new(&obstacles, 0.3, scenario.d_max);
    let plain = indexed.clone().without_index();
    let e = scenario.target.center;
    let y = 0.5 * (scenario.workspace.min.y + scenario.workspace.max.y);
    let (from, to) = (scenario.workspace.min.x, scenario.workspace.max.x + shift.x);
    let mut in_far_zones = 0;
    for i in 0..=20_000 {
        let p = Vec2::new(from + (to - from) * i as f64 / 20_000.0, y);
        let a = assert_bit_identical_at(&indexed, &plain, p, e);
        in_far_zones += usize::from(a.detail.nearest.is_some() && p.x > shift.x);
    }
    assert!(
        in_far_zones > 10,
        "the line should cross zones of the far cluster: {in_far_zones}"
    );
}

#[test]
fn whole_runs_are_bit_identical_with_and_without_the_free_space_skip() {
    for seed in 0..4 {
        let scenario = crowded(12 + 5 * seed as usize, seed);
        let skipping = PointMassSystem::new(point_mass(&scenario), &scenario);
        let scanning = skipping.clone().without_free_space_skip();
        let (a, b) = (
            run_text(&skipping, &scenario),
            run_text(&scanning, &scenario),
        );
        assert!(a.contains("EnteredSensingZone"), "seed {seed}: no zone met");
        assert!(
            a == b,
            "seed {seed}: the run with the free-space skip differs from the plain one"
        );
    }
}

/// A generated field of `count` obstacles of every kind: about two thirds
/// walls, far more than the index's threshold of 32.
fn walled(count: usize, seed: u64) -> Scenario {
    let settings = GenSettings {
        seed,
        obstacles: ObstacleCount {
            min: count,
            max: count,
        },
        shapes: vec![ShapeKind::Ellipse, ShapeKind::Segment, ShapeKind::Arc],
        ..GenSettings::default()
    };
    let scenario = generate(&settings, 0).expect("fits").scenario;
    assert!(scenario.walls.len() >= 64, "{} walls", scenario.walls.len());
    scenario
}

#[test]
fn wall_evaluations_are_bit_identical_with_and_without_the_index() {
    use navsim::dynamics::System;
    let scenario = walled(300, 5);
    let indexed = PointMassSystem::new(point_mass(&scenario), &scenario);
    let plain = indexed.clone().without_index();
    let side = scenario.workspace.max - scenario.workspace.min;
    let mut random = RandomStream::new(4, 0);
    let mut near_a_wall = 0;
    for _ in 0..20_000 {
        let p = scenario.workspace.min + Vec2::new(random.unit() * side.x, random.unit() * side.y);
        let (a, b) = (indexed.evaluate(0.0, &p), plain.evaluate(0.0, &p));
        assert_eq!(format!("{a:?}"), format!("{b:?}"), "at {p:?}");
        near_a_wall += usize::from(matches!(
            a.nearest,
            Some(navsim::dynamics::ObstacleId::Wall(_))
        ));
    }
    assert!(near_a_wall > 1000, "{near_a_wall} probes near a wall");
}

#[test]
fn whole_runs_among_walls_are_bit_identical_with_and_without_the_index() {
    for seed in 0..3 {
        let scenario = walled(150, seed);
        let indexed = PointMassSystem::new(point_mass(&scenario), &scenario);
        let plain = indexed.clone().without_index();
        let (a, b) = (run_text(&indexed, &scenario), run_text(&plain, &scenario));
        assert!(a.len() > 1000, "the run should have produced samples");
        assert!(a == b, "seed {seed}: the indexed run differs");
    }
}
