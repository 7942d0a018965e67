//! Following files on disk for `--watch`: the one implementation behind
//! `navsim run --watch` (the terminal view and headless) and
//! `navsim batch --watch`.
//!
//! Editors save in several ways: in place; by writing a temporary file and
//! renaming it over the original (an atomic save); or, as vim does, by
//! renaming the original to a backup and writing a new file. A watch on the
//! file itself would be lost with its inode at the first rename, so the
//! watcher watches each file's *directory* and matches events by file name.
//! After each burst of events it reads the file again and reports it only
//! when its contents changed (by hash), or it went missing, or came back:
//! a save that changes nothing, or a neighbour's save, re-runs nothing.
//!
//! Bursts are merged by `notify-debouncer-mini`: one save is several events
//! (create, write, rename, chmod) that must become one re-run. The full
//! debouncer's extra, stitching a rename's two halves together by file id,
//! is not needed when the file is re-read by name after every burst.

use std::collections::hash_map::DefaultHasher;
use std::ffi::OsString;
use std::hash::{Hash, Hasher};
use std::path::{Path, PathBuf};
use std::sync::mpsc::{self, Receiver, RecvTimeoutError};
use std::time::Duration;

use notify_debouncer_mini::notify::{self, RecommendedWatcher, RecursiveMode};
use notify_debouncer_mini::{new_debouncer, DebounceEventResult, Debouncer};

use crate::batch::inputs;

/// How long a file must be quiet before its burst of events counts as one
/// save: long enough for an editor's write-and-rename, short enough to feel
/// immediate.
pub const DEBOUNCE: Duration = Duration::from_millis(150);

/// Watches the directories of some files and reports their changes.
pub struct FileWatcher {
    /// Kept alive: dropping it ends the watch.
    _debouncer: Debouncer<RecommendedWatcher>,
    events: Receiver<DebounceEventResult>,
    files: Vec<Followed>,
}

/// One watched file and what was last reported of it.
struct Followed {
    /// As given on the command line: what messages call it and what is read.
    path: PathBuf,
    /// Its directory, canonical, as the watcher names event paths.
    directory: PathBuf,
    name: OsString,
    seen: Seen,
}

/// What was last reported of a file: its contents only by hash.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Seen {
    Contents(u64),
    Missing,
    Unreadable,
}

/// A watched file whose state differs from what was last reported.
#[derive(Debug)]
pub struct Change {
    pub path: PathBuf,
    pub state: FileState,
}

/// What a watched file holds now.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum FileState {
    Contents(Vec<u8>),
    /// Deleted or renamed away: watching goes on for it to come back.
    Missing,
    /// There, but it cannot be read (the reason).
    Unreadable(String),
}

/// Why a watch could not start.
#[derive(Debug, thiserror::Error)]
pub enum WatchError {
    #[error("--watch follows files, and standard input is none")]
    Stdin,
    #[error("cannot watch the directory of {path}: {error}")]
    Directory { path: String, error: std::io::Error },
    #[error("cannot watch {path}: {error}")]
    Notify { path: String, error: notify::Error },
}

impl FileWatcher {
    /// Starts following `paths`; returns the watcher and the state of every
    /// file now (in order), which the first run uses. Watching first and
    /// reading after means no save between the two is ever missed.
    pub fn start(paths: &[PathBuf]) -> Result<(FileWatcher, Vec<Change>), WatchError> {
        let (sender, events) = mpsc::channel();
        let mut debouncer =
            new_debouncer(DEBOUNCE, sender).map_err(|error| WatchError::Notify {
                path: String::from("the file system"),
                error,
            })?;
        let mut files: Vec<Followed> = Vec::new();
        for path in paths {
            let followed = Followed::new(path)?;
            let watched = files.iter().any(|f| f.directory == followed.directory);
            if !watched {
                debouncer
                    .watcher()
                    .watch(&followed.directory, RecursiveMode::NonRecursive)
                    .map_err(|error| WatchError::Notify {
                        path: path.display().to_string(),
                        error,
                    })?;
            }
            files.push(followed);
        }
        let mut watcher = FileWatcher {
            _debouncer: debouncer,
            events,
            files,
        };
        let now = watcher
            .files
            .iter_mut()
            .filter_map(|file| file.recheck(true))
            .collect();
        Ok((watcher, now))
    }

    /// The files that changed, waiting up to `timeout` for a burst of
    /// events; empty when none came or nothing really changed.
    pub fn wait(&mut self, timeout: Duration) -> Vec<Change> {
        let first = match self.events.recv_timeout(timeout) {
            Ok(events) => events,
            Err(RecvTimeoutError::Timeout) => return Vec::new(),
            // The watcher's thread is gone: nothing more will come.
            Err(RecvTimeoutError::Disconnected) => {
                std::thread::sleep(timeout);
                return Vec::new();
            }
        };
        let mut touched = vec![false; self.files.len()];
        for events in std::iter::once(first).chain(self.events.try_iter()) {
            match events {
                Ok(events) => {
                    for event in events {
                        for (index, file) in self.files.iter().enumerate() {
                            touched[index] |= file.is_touched_by(&event.path);
                        }
                    }
                }
                // Lost events (a full queue): any file may have changed.
                Err(_) => touched.fill(true),
            }
        }
        let files = self.files.iter_mut().zip(touched);
        files
            .filter(|(_, touched)| *touched)
            .filter_map(|(file, _)| file.recheck(false))
            .collect()
    }
}

impl Followed {
    fn new(path: &Path) -> Result<Followed, WatchError> {
        if path.as_os_str() == "-" {
            return Err(WatchError::Stdin);
        }
        let directory_error = |error| WatchError::Directory {
            path: path.display().to_string(),
            error,
        };
        let name = path
            .file_name()
            .ok_or_else(|| directory_error(std::io::ErrorKind::InvalidInput.into()))?
            .to_owned();
        let parent = match path.parent() {
            Some(parent) if !parent.as_os_str().is_empty() => parent,
            _ => Path::new("."),
        };
        Ok(Followed {
            path: path.to_path_buf(),
            directory: parent.canonicalize().map_err(directory_error)?,
            name,
            seen: Seen::Missing,
        })
    }

    /// Whether an event at `path` may have changed this file: it names the
    /// file, or the directory itself (deleted, moved).
    fn is_touched_by(&self, path: &Path) -> bool {
        let names_file =
            path.parent() == Some(&self.directory) && path.file_name() == Some(&self.name);
        names_file || path == self.directory
    }

    /// Reads the file again; its change, if it differs from what was last
    /// reported (or `always`).
    fn recheck(&mut self, always: bool) -> Option<Change> {
        let state = state_of(&self.path);
        let seen = match &state {
            FileState::Contents(bytes) => Seen::Contents(hash_of(bytes)),
            FileState::Missing => Seen::Missing,
            FileState::Unreadable(_) => Seen::Unreadable,
        };
        if seen == self.seen && !always {
            return None;
        }
        self.seen = seen;
        Some(Change {
            path: self.path.clone(),
            state,
        })
    }
}

fn state_of(path: &Path) -> FileState {
    // A dangling link is missing too: `exists` follows links.
    if !path.exists() {
        return FileState::Missing;
    }
    match inputs::read(path).bytes {
        Ok(bytes) => FileState::Contents(bytes),
        Err(error) => FileState::Unreadable(error),
    }
}

fn hash_of(bytes: &[u8]) -> u64 {
    let mut hasher = DefaultHasher::new();
    bytes.hash(&mut hasher);
    hasher.finish()
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::time::Instant;

    /// The changes within `seconds`, waiting for at least one: generous,
    /// so a loaded machine is not a failure.
    fn next_changes(watcher: &mut FileWatcher, seconds: u64) -> Vec<Change> {
        let deadline = Instant::now() + Duration::from_secs(seconds);
        while Instant::now() < deadline {
            let changes = watcher.wait(Duration::from_millis(200));
            if !changes.is_empty() {
                return changes;
            }
        }
        Vec::new()
    }

    /// A directory with `a.nav` holding `text`, watched; its state now.
    fn watched(text: &str) -> (tempfile::TempDir, PathBuf, FileWatcher, Vec<Change>) {
        let dir = tempfile::tempdir().expect("temp dir");
        let file = dir.path().join("a.nav");
        std::fs::write(&file, text).expect("write");
        let (watcher, now) = FileWatcher::start(std::slice::from_ref(&file)).expect("watch");
        (dir, file, watcher, now)
    }

    fn states(changes: &[Change]) -> Vec<FileState> {
        changes.iter().map(|change| change.state.clone()).collect()
    }

    #[test]
    fn an_edit_in_place_a_rename_over_and_a_deletion_are_followed() {
        let (dir, file, mut watcher, now) = watched("one");
        assert_eq!(states(&now), [FileState::Contents(b"one".to_vec())]);

        std::fs::write(&file, "two").expect("write");
        let changes = next_changes(&mut watcher, 30);
        assert_eq!(states(&changes), [FileState::Contents(b"two".to_vec())]);

        // An atomic save: a temporary file renamed over the original.
        let temporary = dir.path().join(".a.nav.tmp");
        std::fs::write(&temporary, "three").expect("write");
        std::fs::rename(&temporary, &file).expect("rename");
        let changes = next_changes(&mut watcher, 30);
        assert_eq!(states(&changes), [FileState::Contents(b"three".to_vec())]);

        std::fs::remove_file(&file).expect("remove");
        assert_eq!(
            states(&next_changes(&mut watcher, 30)),
            [FileState::Missing]
        );
        std::fs::write(&file, "three").expect("write");
        assert_eq!(
            states(&next_changes(&mut watcher, 30)),
            [FileState::Contents(b"three".to_vec())],
            "coming back counts, even with the contents it had"
        );
    }

    /// vim's default save: the file renamed to a backup, a new one written.
    #[test]
    fn a_backup_rename_and_a_new_file_are_followed() {
        let (dir, file, mut watcher, _) = watched("one");
        std::fs::rename(&file, dir.path().join("a.nav~")).expect("rename");
        std::fs::write(&file, "two").expect("write");
        // One burst or two (missing, then back): it ends with the new text.
        let mut seen = states(&next_changes(&mut watcher, 30));
        if seen == [FileState::Missing] {
            seen.extend(states(&next_changes(&mut watcher, 30)));
        }
        assert_eq!(seen.last(), Some(&FileState::Contents(b"two".to_vec())));
        assert!(seen.len() <= 2, "{seen:?}");
    }

    #[test]
    fn a_save_that_changes_nothing_and_a_neighbour_are_not_changes() {
        let (dir, file, mut watcher, _) = watched("same");
        std::fs::write(&file, "same").expect("write");
        std::fs::write(dir.path().join("b.nav"), "other").expect("write");
        // Then a real change, so the test waits for the watcher, not a clock.
        std::fs::write(&file, "changed").expect("write");
        let changes = next_changes(&mut watcher, 30);
        assert_eq!(states(&changes), [FileState::Contents(b"changed".to_vec())]);
    }

    #[test]
    fn standard_input_and_a_missing_directory_cannot_be_watched() {
        assert!(matches!(
            FileWatcher::start(&[PathBuf::from("-")]),
            Err(WatchError::Stdin)
        ));
        let missing = PathBuf::from("/no/such/directory/a.nav");
        let error = FileWatcher::start(&[missing]).err().expect("an error");
        assert!(
            error.to_string().contains("/no/such/directory/a.nav"),
            "{error}"
        );
    }
}
