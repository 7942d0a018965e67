//! `navsim run FILE --watch`: the file is followed by
//! [`crate::watch::FileWatcher`] and compiled again at every save.
//! Headless, each save prints its summary (a JSON one on a line of its
//! own) or its diagnostics on stderr; the terminal view restarts its run,
//! or shows the diagnostics over the last good run. Either ends with Ctrl-C
//! (headless with status 130, as `batch` does; the view with 0, as `q`).

use std::sync::atomic::Ordering;
use std::sync::mpsc::{self, Sender};
use std::time::Duration;

use super::{compile_laws, headless_laws, select, Exit, Format, Mode, RunArgs};
use crate::model::CompileOptions;
use crate::tui::{FileNews, FileProblem};
use crate::watch::{Change, FileState, FileWatcher};

/// How long a wait for a save lasts before Ctrl-C is looked at again.
const POLL: Duration = Duration::from_millis(100);

pub(in crate::cli) fn run(args: &RunArgs, mode: Mode) -> Exit {
    let each_options = match args.law.each_options(&args.overrides) {
        Ok(each_options) => each_options,
        Err(exit) => return exit,
    };
    // A file missing at the start is a typo more often than one about to
    // appear: refuse it as a run without `--watch` does, rather than wait
    // for ever. (A file deleted later is waited for: an editor's save.)
    if let Err(error) = super::super::check::read_input(&args.file) {
        eprintln!("navsim: {error}");
        return Exit::Usage;
    }
    let (watcher, now) = match FileWatcher::start(std::slice::from_ref(&args.file)) {
        Ok(started) => started,
        Err(error) => {
            eprintln!("navsim: {error}");
            return Exit::Usage;
        }
    };
    match mode {
        Mode::Headless => headless(args, &each_options, watcher, now),
        Mode::Interactive => interactive(args, each_options, watcher, now),
    }
}

/// One summary per save until Ctrl-C.
fn headless(
    args: &RunArgs,
    each_options: &[CompileOptions],
    mut watcher: FileWatcher,
    now: Vec<Change>,
) -> Exit {
    let interrupt = super::super::batch::catch_interrupt("navsim run", "Ctrl-C ends it at once");
    eprintln!("navsim: watching {} (Ctrl-C ends)", args.file.display());
    let mut summaries = 0;
    let mut changes = now;
    loop {
        for change in changes {
            summaries += headless_change(args, each_options, change, summaries);
        }
        if interrupt.load(Ordering::SeqCst) {
            return Exit::Interrupted;
        }
        changes = watcher.wait(POLL);
    }
}

/// Reports one change of the file; how many summaries it printed (0 or 1).
fn headless_change(
    args: &RunArgs,
    each_options: &[CompileOptions],
    change: Change,
    printed_before: usize,
) -> usize {
    let name = change.path.display().to_string();
    match change.state {
        FileState::Contents(bytes) => {
            let Ok((_, mut laws, index, _)) =
                select(args, Mode::Headless, name, &bytes, each_options)
            else {
                return 0;
            };
            // Text summaries apart by a blank line, as several laws' are.
            if printed_before > 0 && args.format != Some(Format::Json) {
                if args.trajectory_to_stdout() {
                    eprintln!();
                } else {
                    crate::cli::print_stdout("\n");
                }
            }
            headless_laws(args, &laws.swap_remove(index), true);
            1
        }
        FileState::Missing => {
            eprintln!("navsim: {name} is missing; watching for it to come back");
            0
        }
        FileState::Unreadable(error) => {
            eprintln!("navsim: cannot read {name}: {error}; watching on");
            0
        }
    }
}

/// The terminal view, fed the file's compiles from a thread of their own
/// (a large file never freezes the screen).
fn interactive(
    args: &RunArgs,
    each_options: Vec<CompileOptions>,
    mut watcher: FileWatcher,
    now: Vec<Change>,
) -> Exit {
    let (sender, news) = mpsc::channel();
    let label = args.file.display().to_string();
    let compiler = {
        let label = label.clone();
        move |sender: &Sender<FileNews>, changes: Vec<Change>| {
            changes
                .into_iter()
                .all(|change| sender.send(news_of(&label, change, &each_options)).is_ok())
        }
    };
    std::thread::spawn(move || {
        // Ends when the view is gone (a send fails); the process ends then.
        if !compiler(&sender, now) {
            return;
        }
        while compiler(&sender, watcher.wait(Duration::from_secs(1))) {}
    });
    match crate::tui::run_watched(&label, args.scenario.clone(), news) {
        Ok(()) => Exit::Success,
        Err(error) => {
            eprintln!("navsim: the terminal view failed: {error}");
            Exit::Usage
        }
    }
}

/// What the view is told of one change; nothing is printed, the view
/// owns the screen.
fn news_of(label: &str, change: Change, each_options: &[CompileOptions]) -> FileNews {
    match change.state {
        FileState::Contents(bytes) => match compile_laws(label, &bytes, each_options) {
            Ok((under_each_law, warnings)) => FileNews::Compiled {
                laws: super::by_scenario(under_each_law),
                warnings,
            },
            Err(diagnostics) => FileNews::Failed(FileProblem::Diagnostics(diagnostics)),
        },
        FileState::Missing => FileNews::Missing,
        FileState::Unreadable(error) => FileNews::Failed(FileProblem::Message(format!(
            "cannot read {label}: {error}"
        ))),
    }
}
