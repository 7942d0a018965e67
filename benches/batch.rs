//! Batch throughput against the thread count (issue 5: 200 generated
//! scenarios of 20 obstacles on 2 jobs take at most 0.6× the time of 1 job).
//!
//! `cargo bench --bench batch`. The files are those of
//! `navsim gen --count 200 --obstacles 20 --seed 2026`, written to a
//! temporary directory; results go to a JSONL file there (the table would
//! flood criterion's output). The ratio is the `jobs_2` mean over the
//! `jobs_1` mean.

use std::sync::atomic::AtomicBool;
use std::sync::Arc;

use criterion::{criterion_group, criterion_main, BenchmarkId, Criterion};
use navsim::batch::{self, BatchConfig, Shard};
use navsim::gen::{generate, GenSettings, ObstacleCount};

fn write_scenarios(dir: &std::path::Path) {
    let settings = GenSettings {
        count: 200,
        seed: 2026,
        obstacles: ObstacleCount { min: 20, max: 20 },
        ..GenSettings::default()
    };
    for index in 0..settings.count {
        let generated = generate(&settings, index).expect("gen settings are valid");
        std::fs::write(dir.join(generated.file_name), generated.text)
            .expect("temp dir is writable");
    }
}

fn batch_scaling(c: &mut Criterion) {
    let dir = tempfile::tempdir().expect("a temporary directory");
    write_scenarios(dir.path());
    let mut group = c.benchmark_group("batch_200_scenarios_20_obstacles");
    group.sample_size(10);
    for jobs in [1, 2] {
        let config = BatchConfig {
            paths: vec![dir.path().to_path_buf()],
            jobs,
            jsonl: Some(dir.path().join("rows.jsonl")),
            csv: None,
            markdown: None,
            sets: Vec::new(),
            law: None,
            shard: Shard::WHOLE,
        };
        group.bench_with_input(BenchmarkId::new("jobs", jobs), &config, |b, config| {
            b.iter(|| {
                let report = batch::run(config, Arc::new(AtomicBool::new(false)))
                    .expect("the generated batch runs");
                assert_eq!(report.tally.total(), 200);
            })
        });
    }
    group.finish();
}

criterion_group!(benches, batch_scaling);
criterion_main!(benches);
