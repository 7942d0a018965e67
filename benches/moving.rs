//! Moving obstacles (issue 14): a field of 1000 moving circles, each
//! wobbling about its own grid point (amplitude 2, its own phase), and a
//! whole run of 1 M rk4 steps across it. The robot's diagonal keeps 3.5
//! from every grid point, so it never enters a zone: the figure is what
//! carrying 1000 moving obstacles costs a step (the swept-box index's query
//! and its rebuild every 0.5 time units). Issue 14 asks for under 10 s.
//!
//! `cargo bench --bench moving`.

use std::hint::black_box;
use std::time::Duration;

use criterion::{criterion_group, criterion_main, Criterion};
use navsim::model::{self, Scenario};
use navsim::solver::simulate;

/// 1000 moving circles; `steps` rk4 steps of 1e-4 that never converge.
fn field(steps: u64) -> Scenario {
    let text = format!(
        "scenario \"moving1000\" {{
           workspace {{ min = (-10, -10)  max = (410, 260) }}
           robot point_mass {{ start = (5, 5) }}
           target {{ center = (25, 25)  radius = 0.5 }}
           d_max = 0.5
           for i in 0..40 {{
             for j in 0..25 {{
               circle {{ center = (10*i + 7.5 + 2*sin(0.5*t + i), 10*j + 2.5 + 2*cos(0.3*t + j))  radius = 0.5 }}
             }}
           }}
           solver rk4 {{ dt = 1e-4  t_max = {}  tolerance = 1e-300 }}
         }}",
        steps as f64 * 1e-4
    );
    let compiled = model::compile("moving1000.nav", text.as_bytes()).expect("the field compiles");
    compiled
        .file
        .only_scenario()
        .unwrap_or_else(|error| panic!("{error}"))
}

fn whole_run(c: &mut Criterion) {
    let mut group = c.benchmark_group("moving");
    group.sample_size(10);
    group.measurement_time(Duration::from_secs(20));
    let scenario = field(1_000_000);
    group.bench_function("1000_moving_1M_rk4_steps", |b| {
        b.iter(|| {
            let summary = simulate(black_box(&scenario), &mut ());
            assert_eq!(
                summary.stats.steps, 1_000_000,
                "{:?}",
                summary.result.outcome
            );
            summary
        })
    });
    group.finish();
}

criterion_group!(benches, whole_run);
criterion_main!(benches);
