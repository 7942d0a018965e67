//! The files a batch reads: paths as given, directories searched for
//! `.nav` files, `-` for standard input.

use std::io::{self, Read};
use std::path::{Path, PathBuf};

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

/// Every input named by `paths`, in order: a directory contributes every
/// `.nav` file below it, sorted by path so that the order never depends on
/// the file system; `-` reads standard input (once, however often named).
pub fn collect(paths: &[PathBuf]) -> Result<Vec<Input>, MissingInput> {
    let mut inputs = Vec::new();
    let mut stdin_read = false;
    for path in paths {
        if path.as_os_str() == "-" {
            if !stdin_read {
                inputs.push(read_stdin());
                stdin_read = true;
            }
            continue;
        }
        let metadata = std::fs::metadata(path).map_err(|error| MissingInput::Unreadable {
            path: path.display().to_string(),
            error,
        })?;
        if metadata.is_dir() {
            let mut found = Vec::new();
            nav_files_below(path, &mut found);
            if found.is_empty() {
                return Err(MissingInput::EmptyDirectory {
                    path: path.display().to_string(),
                });
            }
            found.sort();
            inputs.extend(found.iter().map(|file| read_file(file)));
        } else {
            inputs.push(read_file(path));
        }
    }
    Ok(inputs)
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

fn read_file(path: &Path) -> Input {
    Input {
        name: path.display().to_string(),
        bytes: std::fs::read(path).map_err(|error| error.to_string()),
    }
}

fn read_stdin() -> Input {
    let mut bytes = Vec::new();
    let read = io::stdin().lock().read_to_end(&mut bytes);
    Input {
        name: STDIN_NAME.to_string(),
        bytes: read.map(|_| bytes).map_err(|error| error.to_string()),
    }
}
