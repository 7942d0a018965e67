//! The shortest path (`navsim::planning`) on fields from `navsim gen`:
//! 15 ellipses (the batch fields' upper end, computed once per run) and
//! 100; 15 obstacles drawn among ellipses, segments and arcs; and the whole
//! walled compare set (`gen --count 200 --obstacles 5..15 --shapes
//! ellipse,segment,arc`, each field once). `cargo bench --bench planning`.

use std::hint::black_box;

use criterion::{criterion_group, criterion_main, BenchmarkId, Criterion};
use navsim::dynamics::walls::WallShape;
use navsim::dynamics::EllipseShape;
use navsim::gen::{generate, GenSettings, ObstacleCount, ShapeKind};
use navsim::model::{Scenario, Vec2};
use navsim::planning::shortest_path;

/// Start, goal, inflated obstacles and walls of a generated field.
struct Field {
    start: Vec2,
    goal: Vec2,
    obstacles: Vec<EllipseShape>,
    walls: Vec<WallShape>,
}

impl Field {
    fn solve(&self) -> Option<f64> {
        let (start, goal) = (black_box(self.start), black_box(self.goal));
        shortest_path(start, goal, &self.obstacles, &self.walls).map(|path| path.length)
    }
}

fn fields(count: usize, min: usize, max: usize, shapes: Vec<ShapeKind>) -> Vec<Field> {
    let settings = GenSettings {
        seed: 2027,
        obstacles: ObstacleCount { min, max },
        shapes,
        ..GenSettings::default()
    };
    (0..count)
        .map(|index| {
            let scenario: Scenario = generate(&settings, index)
                .expect("the field fits its workspace")
                .scenario;
            let radius = scenario.robot.radius();
            Field {
                start: scenario.robot.start(),
                goal: scenario.target.center,
                obstacles: scenario
                    .obstacles
                    .iter()
                    .map(|o| EllipseShape::new(o, radius, scenario.d_max))
                    .collect(),
                walls: scenario
                    .walls
                    .iter()
                    .map(|w| WallShape::new(w, radius, scenario.d_max))
                    .collect(),
            }
        })
        .collect()
}

fn shortest_path_by_field_size(c: &mut Criterion) {
    let mut group = c.benchmark_group("shortest_path");
    for count in [15, 100] {
        let field = fields(1, count, count, GenSettings::default().shapes).remove(0);
        group.bench_with_input(BenchmarkId::from_parameter(count), &field, |b, f| {
            b.iter(|| f.solve())
        });
    }
    group.finish();
}

fn shortest_path_among_walls(c: &mut Criterion) {
    let mixed = || vec![ShapeKind::Ellipse, ShapeKind::Segment, ShapeKind::Arc];
    let mut group = c.benchmark_group("shortest_path_walls");
    group.sample_size(10);
    let field = fields(1, 15, 15, mixed()).remove(0);
    group.bench_function("15", |b| b.iter(|| field.solve()));
    let compare_set = fields(200, 5, 14, mixed());
    group.bench_function("compare_set_200", |b| {
        b.iter(|| compare_set.iter().map(Field::solve).count())
    });
    group.finish();
}

criterion_group!(
    benches,
    shortest_path_by_field_size,
    shortest_path_among_walls
);
criterion_main!(benches);
