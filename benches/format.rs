//! Formatting a generated file of 100 000 obstacles (`navsim gen --count 1
//! --obstacles 100000`, 7.6 MB; target: under 1 s in release on the
//! project machine), from the unaligned text and from its own output.

use criterion::{criterion_group, criterion_main, Criterion};
use navsim::format::format_source;
use navsim::gen::{generate, GenSettings, ObstacleCount};

fn format(c: &mut Criterion) {
    let settings = GenSettings {
        obstacles: ObstacleCount {
            min: 100_000,
            max: 100_000,
        },
        ..GenSettings::default()
    };
    let canonical = generate(&settings, 0).expect("generates").text;
    // The same file before alignment: one blank wherever there were several.
    let unaligned = canonical
        .split(' ')
        .filter(|word| !word.is_empty())
        .collect::<Vec<_>>()
        .join(" ");
    assert_eq!(format_source(&unaligned).as_ref(), Ok(&canonical));
    let mut group = c.benchmark_group("format");
    group.sample_size(10);
    group.bench_function("100k_obstacles_unaligned", |b| {
        b.iter(|| format_source(&unaligned))
    });
    group.bench_function("100k_obstacles_canonical", |b| {
        b.iter(|| format_source(&canonical))
    });
    group.finish();
}

criterion_group!(benches, format);
criterion_main!(benches);
