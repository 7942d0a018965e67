//! The files a front-end reads: paths as given, directories searched for
//! `.nav` files, `-` for standard input, each read by [`read`] with the one
//! size limit.

use std::io::{self, Read};
use std::path::{Path, PathBuf};

use crate::model::MAX_FILE_BYTES;

/// One scenario file's name (as messages and rows show it) and contents.
#[derive(Debug)]
pub struct Input {
    pub name: String,
    /// The bytes, or why they could not be read.
    pub bytes: Result<Vec<u8>, String>,
}

/// A path on the command line that names no scenario file.
#[derive(Debug, thiserror::Error)]
pub enum MissingInput {
    #[error("{path}: {error}")]
    Unreadable { path: String, error: io::Error },
    #[error("{path}: no .nav files below this directory")]
    EmptyDirectory { path: String },
}

/// The display name of standard input.
pub const STDIN_NAME: &str = "<stdin>";

/// Every input named by `paths`, in order (see [`each`]), or the first
/// path that names none.
pub fn collect(paths: &[PathBuf]) -> Result<Vec<Input>, MissingInput> {
    each(paths).collect()
}

/// Every input named by `paths`, in order, each read when the iterator
/// reaches it: a directory contributes every `.nav` file below it, sorted
/// by path so that the order never depends on the file system; `-` reads
/// standard input (once, however often named). A path that names no
/// scenario file stands as an `Err` in its place, and the others follow.
pub fn each(paths: &[PathBuf]) -> impl Iterator<Item = Result<Input, MissingInput>> + '_ {
    files(paths).map(|file| file.map(|path| read(&path)))
}

/// The files [`each`] reads, as paths (`-` for standard input), unread: for
/// a command that writes them back (`navsim fmt`) or watches them.
pub fn files(paths: &[PathBuf]) -> impl Iterator<Item = Result<PathBuf, MissingInput>> + '_ {
    let mut stdin_named = false;
    paths
        .iter()
        .filter(move |path| !(is_stdin(path) && std::mem::replace(&mut stdin_named, true)))
        .flat_map(|path| files_named_by(path))
}

/// Reads the file at `path`, or standard input for `-`, up to one byte more
/// than [`MAX_FILE_BYTES`]: so an endless input (`yes | navsim check -`)
/// stops there, and compiling reports it as too large.
pub fn read(path: &Path) -> Input {
    if is_stdin(path) {
        return Input {
            name: STDIN_NAME.to_string(),
            bytes: read_limited(io::stdin().lock()).map_err(|error| error.to_string()),
        };
    }
    Input {
        name: path.display().to_string(),
        bytes: std::fs::File::open(path)
            .and_then(read_limited)
            .map_err(|error| error.to_string()),
    }
}

fn read_limited(source: impl Read) -> io::Result<Vec<u8>> {
    let mut bytes = Vec::new();
    source
        .take(MAX_FILE_BYTES as u64 + 1)
        .read_to_end(&mut bytes)?;
    Ok(bytes)
}

/// Whether `path` is `-`, which names standard input.
pub fn is_stdin(path: &Path) -> bool {
    path.as_os_str() == "-"
}

/// The files one command-line path names: itself, standard input, or the
/// `.nav` files below a directory.
fn files_named_by(path: &Path) -> Vec<Result<PathBuf, MissingInput>> {
    if is_stdin(path) {
        return vec![Ok(path.to_path_buf())];
    }
    let metadata = match std::fs::metadata(path) {
        Ok(metadata) => metadata,
        Err(error) => {
            return vec![Err(MissingInput::Unreadable {
                path: path.display().to_string(),
                error,
            })]
        }
    };
    if !metadata.is_dir() {
        return vec![Ok(path.to_path_buf())];
    }
    let mut found = Vec::new();
    nav_files_below(path, &mut found);
    if found.is_empty() {
        return vec![Err(MissingInput::EmptyDirectory {
            path: path.display().to_string(),
        })];
    }
    found.sort();
    found.into_iter().map(Ok).collect()
}

/// Appends the `.nav` files below `dir`, and any directory that cannot be
/// listed (which then reads as an error). Symbolic links to directories are
/// not followed, so there are no cycles.
fn nav_files_below(dir: &Path, found: &mut Vec<PathBuf>) {
    let Ok(entries) = std::fs::read_dir(dir) else {
        found.push(dir.to_path_buf());
        return;
    };
    for entry in entries.flatten() {
        let path = entry.path();
        let Ok(file_type) = entry.file_type() else {
            continue;
        };
        if file_type.is_dir() {
            nav_files_below(&path, found);
        } else if path.extension().is_some_and(|extension| extension == "nav") {
            found.push(path);
        }
    }
}
