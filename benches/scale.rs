//! Scale benchmarks for issue 6: an rk4 step in a field of 100 000
//! obstacles over a 1000×1000 workspace against a step among 10, and
//! compiling the 100 000-obstacle file (spatial index included), and an
//! rk4 step among 1000 walls (segments and arcs, issue 14) with the walls'
//! index and without it.
//!
//! `cargo bench --bench scale`. Both fields come from `navsim gen`'s library
//! with the same density settings, so the robot meets obstacles at the
//! same rate in both; the step figure is the run's time over its steps.

use std::hint::black_box;
use std::time::Duration;

use criterion::{criterion_group, criterion_main, BenchmarkId, Criterion, Throughput};
use navsim::dynamics::PointMassSystem;
use navsim::gen::{generate, GenSettings, Generated, ObstacleCount, ShapeKind};
use navsim::model::{Robot, Scenario, SolverSettings};
use navsim::solver::{simulate_system, Limits};

/// Steps per measured run: long enough to cross many sensing zones.
const STEPS: u64 = 20_000;

/// `count` obstacles scattered over a `side`×`side` workspace, semi-axes
/// 0.1–0.6, `d_max` 0.4: for 100 000 over 1000×1000, about a fifth of the
/// area lies in sensing zones.
fn field(count: usize, side: f64) -> Generated {
    let settings = GenSettings {
        seed: 3,
        obstacles: ObstacleCount {
            min: count,
            max: count,
        },
        workspace: Some(side),
        d_max: 0.4,
        gap: 0.1,
        semi_axes: (0.1, 0.6),
        ..GenSettings::default()
    };
    generate(&settings, 0).expect("the field fits its workspace")
}

/// The generated scenario, run for [`STEPS`] rk4 steps of 0.01 without
/// stopping at the target.
fn fixed_steps(mut scenario: Scenario) -> Scenario {
    scenario.solver = SolverSettings::Rk4 {
        dt: 0.01,
        t_max: STEPS as f64 * 0.01,
        tolerance: 1e-300,
    };
    scenario
}

fn system(scenario: &Scenario) -> PointMassSystem {
    let Robot::PointMass(robot) = &scenario.robot else {
        unreachable!("gen makes point masses by default")
    };
    PointMassSystem::new(robot, scenario)
}

/// The runs exclude setup (the field and its index are built once), so the
/// figure is the cost of the steps alone.
/// Limits that time the steps only: the shortest path the driver plans
/// first (about 1 ms among 10 obstacles, 10 ms among 100 000) has its own
/// bench (`planning`).
fn steps_only() -> Limits {
    Limits {
        shortest_path: false,
        ..Limits::default()
    }
}

fn rk4_step_by_field_size(c: &mut Criterion) {
    let mut group = c.benchmark_group("rk4_step_in_field");
    group.measurement_time(Duration::from_secs(5));
    let limits = steps_only();
    for (count, side) in [(10, 10.0), (10, 32.0), (100_000, 1000.0)] {
        let scenario = fixed_steps(field(count, side).scenario);
        let indexed = system(&scenario);
        let steps = simulate_system(&indexed, &scenario, &limits, &mut ())
            .stats
            .steps;
        group.throughput(Throughput::Elements(steps));
        group.bench_with_input(
            BenchmarkId::new("indexed", format!("{count}_over_{side}")),
            &scenario,
            |b, s| b.iter(|| simulate_system(&indexed, black_box(s), &limits, &mut ())),
        );
        if count > 1000 {
            let plain = indexed.clone().without_index();
            group.sample_size(10);
            group.bench_with_input(BenchmarkId::new("plain", count), &scenario, |b, s| {
                b.iter(|| simulate_system(&plain, black_box(s), &limits, &mut ()))
            });
        }
    }
    group.finish();
}

/// 1000 walls over 100×100, the density of the 100 000-ellipse field.
fn rk4_step_among_walls(c: &mut Criterion) {
    let mut group = c.benchmark_group("rk4_step_among_walls");
    group.measurement_time(Duration::from_secs(5));
    let limits = steps_only();
    let settings = GenSettings {
        shapes: vec![ShapeKind::Segment, ShapeKind::Arc],
        seed: 3,
        obstacles: ObstacleCount {
            min: 1000,
            max: 1000,
        },
        workspace: Some(100.0),
        d_max: 0.4,
        gap: 0.1,
        semi_axes: (0.1, 0.6),
        ..GenSettings::default()
    };
    let walls = fixed_steps(generate(&settings, 0).expect("the walls fit").scenario);
    assert_eq!(walls.walls.len(), 1000);
    let indexed = system(&walls);
    let steps = simulate_system(&indexed, &walls, &limits, &mut ())
        .stats
        .steps;
    group.throughput(Throughput::Elements(steps));
    let plain = indexed.clone().without_index();
    for (name, system) in [("indexed", &indexed), ("plain", &plain)] {
        group.bench_with_input(BenchmarkId::new(name, 1000), &walls, |b, s| {
            b.iter(|| simulate_system(system, black_box(s), &limits, &mut ()))
        });
    }
    group.finish();
}

fn compile_large_field(c: &mut Criterion) {
    let text = field(100_000, 1000.0).text;
    let mut group = c.benchmark_group("compile");
    group.sample_size(10);
    let compile = || {
        navsim::model::compile("field.nav", black_box(text.as_bytes()))
            .expect("gen output compiles")
    };
    group.bench_function("100k_obstacles_with_index", |b| {
        b.iter(|| system(&compile().file.scenarios[0]))
    });
    let scenario = compile().file.scenarios.swap_remove(0);
    group.bench_function("100k_obstacles_index_only", |b| {
        b.iter(|| system(black_box(&scenario)))
    });
    group.finish();
}

criterion_group!(
    benches,
    rk4_step_by_field_size,
    rk4_step_among_walls,
    compile_large_field
);
criterion_main!(benches);
