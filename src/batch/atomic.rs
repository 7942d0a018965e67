//! Output files that appear whole or not at all.

use std::fs::{self, File};
use std::io::{self, BufWriter, Write};
use std::path::{Path, PathBuf};

/// A file being written under a temporary name in its final directory;
/// [`AtomicFile::commit`] renames it into place. Dropped uncommitted (an
/// error, a panic), it removes itself, so a reader never sees half a file.
pub struct AtomicFile {
    writer: Option<BufWriter<File>>,
    temporary: PathBuf,
    destination: PathBuf,
}

impl AtomicFile {
    pub fn create(destination: &Path) -> io::Result<AtomicFile> {
        let file_name = destination
            .file_name()
            .ok_or_else(|| io::Error::new(io::ErrorKind::InvalidInput, "not a file path"))?;
        let mut temporary_name = std::ffi::OsString::from(".");
        temporary_name.push(file_name);
        temporary_name.push(format!(".{}.tmp", std::process::id()));
        let temporary = destination.with_file_name(temporary_name);
        let file = File::create(&temporary)?;
        Ok(AtomicFile {
            writer: Some(BufWriter::new(file)),
            temporary,
            destination: destination.to_path_buf(),
        })
    }

    /// Flushes what was written so far to the temporary file.
    pub fn flush(&mut self) -> io::Result<()> {
        self.writer_mut().flush()
    }

    pub fn commit(mut self) -> io::Result<()> {
        let writer = self.writer.take().expect("commit runs once");
        writer
            .into_inner()
            .map_err(|error| error.into_error())?
            .sync_all()?;
        fs::rename(&self.temporary, &self.destination)
    }

    fn writer_mut(&mut self) -> &mut BufWriter<File> {
        self.writer.as_mut().expect("written before commit")
    }
}

impl Write for AtomicFile {
    fn write(&mut self, bytes: &[u8]) -> io::Result<usize> {
        self.writer_mut().write(bytes)
    }
    fn flush(&mut self) -> io::Result<()> {
        AtomicFile::flush(self)
    }
}

impl Drop for AtomicFile {
    fn drop(&mut self) {
        if self.writer.take().is_some() {
            let _ = fs::remove_file(&self.temporary);
        }
    }
}

/// Writes `bytes` to `destination` through a temporary file and a rename.
pub fn write_atomically(destination: &Path, bytes: &[u8]) -> io::Result<()> {
    let mut file = AtomicFile::create(destination)?;
    file.write_all(bytes)?;
    file.commit()
}
