//! Compiling a generated file of 100 000 obstacles written out one per line
//! (target: under 0.5 s in release on the project machine).

use criterion::{criterion_group, criterion_main, Criterion};

/// A 317 × 316 grid of small ellipses, alternately rotated, with free space
/// between them, and the robot and target in the free corridors.
fn hundred_thousand_obstacles() -> String {
    let mut source = String::from(
        "scenario \"grid\" {\n  robot point_mass { start = (-1, -1) }\n  target { center = (400, 400)  radius = 0.5 }\n  d_max = 0.2\n",
    );
    let mut count = 0;
    'rows: for row in 0..317 {
        for column in 0..316 {
            if count == 100_000 {
                break 'rows;
            }
            let angle = if (row + column) % 2 == 0 { 0 } else { 45 };
            source.push_str(&format!(
                "  ellipse {{ center = ({column}.5, {row}.5)  axes = (0.3, 0.2)  angle = {angle}deg }}\n"
            ));
            count += 1;
        }
    }
    source.push_str("}\n");
    source
}

fn compile(c: &mut Criterion) {
    let source = hundred_thousand_obstacles();
    let compiled =
        navsim::model::compile("grid.nav", source.as_bytes()).expect("the grid is valid");
    assert_eq!(compiled.file.scenarios[0].obstacles.len(), 100_000);
    assert!(compiled.warnings.is_empty());
    let mut group = c.benchmark_group("compile");
    group.sample_size(10);
    group.bench_function("100k_obstacles", |b| {
        b.iter(|| navsim::model::compile("grid.nav", source.as_bytes()))
    });
    group.finish();
}

criterion_group!(benches, compile);
criterion_main!(benches);
