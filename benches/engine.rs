//! Engine benchmarks: the rk4 point-mass step at q = 1…1000 obstacles (the
//! workloads of `../shared/bench/`: one ellipse near the path, the rest far
//! away), a whole Fig. 1-sized run, and the whole 10 M-step runs of
//! `../shared/bench/q1.nav` and `q10.nav` (`whole_run`, about 2 s each).
//!
//! `cargo bench --bench engine`; the figure to compare with the C reference
//! is the time per run divided by its steps (printed as `ns/step`).

use std::hint::black_box;
use std::time::Duration;

use criterion::{criterion_group, criterion_main, BenchmarkId, Criterion, Throughput};
use navsim::gen::RandomStream;
use navsim::model::{
    Obstacle, ObstacleShape, PointMass, Robot, Scenario, SolverSettings, Span, Target, Vec2,
    Workspace,
};
use navsim::solver::simulate;

fn ellipse(center: Vec2, a: f64, b: f64) -> Obstacle {
    Obstacle {
        label: None,
        shape: ObstacleShape::Ellipse,
        center,
        semi_axes: Vec2::new(a, b),
        angle: 0.0,
        d_max: None,
        motion: None,
        span: Span::default(),
    }
}

/// `q` obstacles as in `qN.nav`: one near the path from (5, 5) to (25, 25),
/// the others 100–1000 units away; `steps` rk4 steps of 1e-4, never converging.
fn workload(q: usize, steps: u64) -> Scenario {
    let mut random = RandomStream::new(q as u64, 0);
    let mut obstacles = vec![ellipse(Vec2::new(12.0, 12.9), 1.0, 0.6)];
    while obstacles.len() < q {
        let radius = random.in_range(100.0..1000.0);
        let angle = random.in_range(0.0..std::f64::consts::TAU);
        let center = Vec2::new(radius * f64::cos(angle), radius * f64::sin(angle));
        obstacles.push(ellipse(
            center,
            random.in_range(0.5..2.0),
            random.in_range(0.5..2.0),
        ));
    }
    Scenario {
        name: format!("q{q}"),
        sweep: Vec::new(),
        law: Default::default(),
        robot: Robot::PointMass(PointMass {
            start: Vec2::new(5.0, 5.0),
            speed: 1.0,
            radius: 0.0,
        }),
        target: Target {
            center: Vec2::new(25.0, 25.0),
            radius: 0.5,
        },
        d_max: 0.5,
        walls: Vec::new(),
        fleet: Vec::new(),
        obstacles,
        workspace: Workspace {
            min: Vec2::new(-2000.0, -2000.0),
            max: Vec2::new(2000.0, 2000.0),
            explicit: true,
        },
        solver: SolverSettings::Rk4 {
            dt: 1e-4,
            t_max: steps as f64 * 1e-4,
            tolerance: 1e-300,
        },
        span: Span::default(),
    }
}

fn rk4_steps(c: &mut Criterion) {
    let mut group = c.benchmark_group("rk4_step");
    group.measurement_time(Duration::from_secs(3));
    let steps = 20_000;
    for q in [1, 10, 100, 1000] {
        let scenario = workload(q, steps);
        group.throughput(Throughput::Elements(steps));
        group.bench_with_input(BenchmarkId::from_parameter(q), &scenario, |b, s| {
            b.iter(|| simulate(black_box(s), &mut ()))
        });
    }
    group.finish();
}

/// A Fig. 1-sized run: (5, 5) to (25, 25) past three ellipses, about 29 000 steps.
fn fig1_run(c: &mut Criterion) {
    let mut scenario = workload(1, 0);
    scenario.obstacles = vec![
        ellipse(Vec2::new(10.0, 10.5), 2.0, 1.0),
        ellipse(Vec2::new(15.0, 14.0), 1.0, 2.0),
        ellipse(Vec2::new(20.0, 21.0), 1.5, 1.5),
    ];
    scenario.d_max = 1.0;
    scenario.solver = SolverSettings::Rk4 {
        dt: 0.01,
        t_max: 1000.0,
        tolerance: 1e-3,
    };
    c.bench_function("fig1_like_run", |b| {
        b.iter(|| simulate(black_box(&scenario), &mut ()))
    });
}

/// The whole 10 M-step runs of `../shared/bench/q1.nav` and `q10.nav`, the
/// figure issue 11 compares with `ref_rk4 run qN.txt simd`; the directory
/// can be named by `NAVSIM_BENCH_DIR`, and the runs are skipped where the
/// files are missing.
fn whole_bench_runs(c: &mut Criterion) {
    let mut group = c.benchmark_group("whole_run");
    group.sample_size(10);
    for q in [1, 10] {
        let dir = std::env::var("NAVSIM_BENCH_DIR")
            .unwrap_or_else(|_| format!("{}/../shared/bench", env!("CARGO_MANIFEST_DIR")));
        let path = format!("{dir}/q{q}.nav");
        let Ok(source) = std::fs::read(&path) else {
            eprintln!("whole_run/q{q}: {path} not found, skipped");
            continue;
        };
        let compiled = navsim::model::compile(&path, &source).expect("the bench file is valid");
        let scenario = compiled.file.scenarios[0].clone();
        group.bench_with_input(BenchmarkId::from_parameter(q), &scenario, |b, s| {
            b.iter(|| simulate(black_box(s), &mut ()))
        });
    }
    group.finish();
}

criterion_group!(benches, rk4_steps, fig1_run, whole_bench_runs);
criterion_main!(benches);
