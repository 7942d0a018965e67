//! Every input the fuzzer ever broke navsim with (`tests/fixtures/regressions/`):
//! each compiles to diagnostics or scenarios, and each scenario runs to a
//! defined outcome, in bounded time.

use std::sync::mpsc;
use std::time::Duration;

use navsim::solver::{simulate_with, Limits};

use crate::support::{assert_summary_defined, NoNan};

/// Far more than any of these needs in a debug build; a hang fails instead
/// of stalling the suite.
const WALL_LIMIT: Duration = Duration::from_secs(30);

/// The fuzz target's own step bound.
const MAX_STEPS: u64 = 3_000;

fn compile_and_run(bytes: Vec<u8>) {
    let Ok(compiled) = navsim::model::compile("regression.nav", &bytes) else {
        return;
    };
    navsim::model::render_plain(&compiled.warnings);
    let limits = Limits {
        max_steps: MAX_STEPS,
        ..Limits::default()
    };
    for scenario in &compiled.file.scenarios {
        let summary = simulate_with(scenario, &limits, &mut NoNan::default());
        assert_summary_defined(&summary);
    }
}

#[test]
fn every_fuzz_regression_compiles_and_runs_in_bounded_time() {
    let mut files: Vec<_> = std::fs::read_dir("tests/fixtures/regressions")
        .expect("the regressions directory exists")
        .flatten()
        .map(|entry| entry.path())
        .collect();
    files.sort();
    assert!(!files.is_empty(), "no regression fixtures");
    for path in files {
        let bytes = std::fs::read(&path).expect("a readable fixture");
        let (done, finished) = mpsc::channel();
        let worker = std::thread::spawn(move || {
            compile_and_run(bytes);
            let _ = done.send(());
        });
        match finished.recv_timeout(WALL_LIMIT) {
            Ok(()) => worker.join().expect("joined"),
            // The worker panicked: join gives its message.
            Err(mpsc::RecvTimeoutError::Disconnected) => {
                if let Err(panic) = worker.join() {
                    std::panic::resume_unwind(panic);
                }
            }
            Err(mpsc::RecvTimeoutError::Timeout) => {
                panic!("{} still running after {WALL_LIMIT:?}", path.display())
            }
        }
    }
}
