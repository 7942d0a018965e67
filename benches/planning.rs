//! The shortest path (`navsim::planning`) on fields from `navsim gen`:
//! 15 obstacles (the batch fields' upper end, computed once per field) and
//! 100. `cargo bench --bench planning`.

use std::hint::black_box;

use criterion::{criterion_group, criterion_main, BenchmarkId, Criterion};
use navsim::dynamics::EllipseShape;
use navsim::gen::{generate, GenSettings, ObstacleCount};
use navsim::model::{Scenario, Vec2};
use navsim::planning::shortest_path;

/// Start, goal and inflated obstacles of a generated field.
fn field(count: usize) -> (Vec2, Vec2, Vec<EllipseShape>) {
    let settings = GenSettings {
        seed: 2027,
        obstacles: ObstacleCount {
            min: count,
            max: count,
        },
        ..GenSettings::default()
    };
    let scenario: Scenario = generate(&settings, 0)
        .expect("the field fits its workspace")
        .scenario;
    let radius = scenario.robot.radius();
    let shapes = scenario
        .obstacles
        .iter()
        .map(|o| EllipseShape::new(o, radius, scenario.d_max))
        .collect();
    (scenario.robot.start(), scenario.target.center, shapes)
}

fn shortest_path_by_field_size(c: &mut Criterion) {
    let mut group = c.benchmark_group("shortest_path");
    for count in [15, 100] {
        let (start, goal, obstacles) = field(count);
        group.bench_with_input(BenchmarkId::from_parameter(count), &obstacles, |b, o| {
            b.iter(|| shortest_path(black_box(start), black_box(goal), o, &[]))
        });
    }
    group.finish();
}

criterion_group!(benches, shortest_path_by_field_size);
criterion_main!(benches);
