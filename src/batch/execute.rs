//! Runs the entries of a plan on a rayon pool and hands their rows back in
//! run-list order, whatever the thread count.
//!
//! Workers take entries in list order from a shared counter, so rows finish
//! roughly in order and the reorder buffer holds only about `jobs` rows: a
//! batch of any size runs in bounded memory (no trajectories are kept; the
//! engine runs with the `()` observer).

use std::collections::BTreeMap;
use std::panic::{self, AssertUnwindSafe};
use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};
use std::sync::mpsc::{self, RecvTimeoutError};
use std::sync::Arc;
use std::time::Duration;

use super::plan::{Entry, Run};
use super::row::Row;
use crate::solver;

/// How often the collecting thread looks at the interrupt flag.
const POLL: Duration = Duration::from_millis(50);

/// The entries to run, each with its position in the whole run list.
pub(super) type Work = Arc<Vec<(usize, Entry)>>;

/// How the batch ended.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Ending {
    /// Every entry has its row.
    Complete,
    /// Ctrl-C: the rows that had finished were delivered, the rest never will be.
    Interrupted,
}

/// Runs `work` on the threads of `pool`. `finished` sees each row as soon as it
/// is done (for progress); `deliver` gets them in list order. When
/// `interrupt` is raised, the rows finished so far are delivered (in
/// order, skipping the missing ones) and the call returns at once, leaving
/// runs in progress to die with the process.
pub(super) fn execute<E>(
    pool: &rayon::ThreadPool,
    work: Work,
    interrupt: Arc<AtomicBool>,
    mut finished: impl FnMut(&Row),
    mut deliver: impl FnMut(Row) -> Result<(), E>,
) -> Result<Ending, E> {
    let total = work.len();
    let (sender, receiver) = mpsc::channel::<(usize, Row)>();
    let next = Arc::new(AtomicUsize::new(0));
    for _ in 0..pool.current_num_threads().min(total) {
        let (work, next, interrupt, sender) = (
            work.clone(),
            next.clone(),
            interrupt.clone(),
            sender.clone(),
        );
        pool.spawn(move || loop {
            let position = next.fetch_add(1, Ordering::Relaxed);
            if position >= work.len() || interrupt.load(Ordering::Relaxed) {
                break;
            }
            let (run_index, entry) = &work[position];
            if sender.send((position, row_of(*run_index, entry))).is_err() {
                break;
            }
        });
    }
    drop(sender);

    let mut waiting = BTreeMap::new();
    let mut delivered = 0;
    while delivered < total {
        match receiver.recv_timeout(POLL) {
            Ok((position, row)) => {
                finished(&row);
                waiting.insert(position, row);
                while let Some(row) = waiting.remove(&delivered) {
                    deliver(row)?;
                    delivered += 1;
                }
            }
            Err(RecvTimeoutError::Timeout) => {}
            Err(RecvTimeoutError::Disconnected) => break,
        }
        if interrupt.load(Ordering::Relaxed) {
            for (position, row) in receiver.try_iter() {
                finished(&row);
                waiting.insert(position, row);
            }
            for row in waiting.into_values() {
                deliver(row)?;
            }
            return Ok(Ending::Interrupted);
        }
    }
    Ok(Ending::Complete)
}

/// The row of one entry: an invalid file's and an unsupported run's at
/// once, a scenario's after simulating it.
fn row_of(run_index: usize, entry: &Entry) -> Row {
    match entry {
        Entry::Invalid(invalid) => Row::invalid(run_index, invalid),
        Entry::Run(run) => match &run.refused {
            Some(reason) => Row::unsupported(run_index, run, reason),
            None => simulated(run_index, run),
        },
    }
}

/// The row of a run the robot can make, after simulating it. A panic in
/// the engine becomes an `internal_error` row instead of taking the batch
/// down.
fn simulated(run_index: usize, run: &Run) -> Row {
    match panic::catch_unwind(AssertUnwindSafe(|| {
        solver::simulate(&run.scenario, &mut ())
    })) {
        Ok(summary) => Row::finished(run_index, run, summary),
        Err(payload) => {
            let message = payload
                .downcast_ref::<&str>()
                .map(|text| text.to_string())
                .or_else(|| payload.downcast_ref::<String>().cloned())
                .unwrap_or_else(|| "the engine panicked".to_string());
            Row::crashed(run_index, run, &message)
        }
    }
}
