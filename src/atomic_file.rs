//! Output files that appear whole or not at all.

use std::fs::{self, File};
use std::io::{self, BufWriter, Write};
use std::path::{Path, PathBuf};

/// A file being written under a temporary name in its final directory;
/// [`AtomicFile::commit`] renames it into place. Dropped uncommitted (an
/// error, a panic), it removes itself, so a reader never sees half a file.
///
/// A destination that exists and is not a regular file (`/dev/null`, a
/// FIFO, a terminal) is written directly: renaming over it would replace
/// the device node with a plain file.
pub struct AtomicFile {
    writer: Option<BufWriter<File>>,
    /// `None` when writing straight into a special file.
    temporary: Option<PathBuf>,
    destination: PathBuf,
}

impl AtomicFile {
    pub fn create(destination: &Path) -> io::Result<AtomicFile> {
        let special = fs::metadata(destination).is_ok_and(|meta| !meta.is_file());
        if special {
            return Ok(AtomicFile {
                writer: Some(BufWriter::new(
                    fs::OpenOptions::new().write(true).open(destination)?,
                )),
                temporary: None,
                destination: destination.to_path_buf(),
            });
        }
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
            temporary: Some(temporary),
            destination: destination.to_path_buf(),
        })
    }

    /// Flushes what was written so far to the temporary file.
    pub fn flush(&mut self) -> io::Result<()> {
        self.writer_mut().flush()
    }

    pub fn commit(mut self) -> io::Result<()> {
        let writer = self.writer.take().expect("commit runs once");
        let file = writer.into_inner().map_err(|error| error.into_error())?;
        match &self.temporary {
            Some(temporary) => {
                file.sync_all()?;
                fs::rename(temporary, &self.destination)
            }
            None => Ok(()),
        }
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
        if let (Some(_), Some(temporary)) = (self.writer.take(), &self.temporary) {
            let _ = fs::remove_file(temporary);
        }
    }
}

/// Writes `bytes` to `destination` through a temporary file and a rename.
pub fn write_atomically(destination: &Path, bytes: &[u8]) -> io::Result<()> {
    let mut file = AtomicFile::create(destination)?;
    file.write_all(bytes)?;
    file.commit()
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::os::unix::fs::FileTypeExt;

    #[test]
    fn a_regular_file_is_replaced_whole_and_leaves_no_temporary() {
        let dir = tempfile::tempdir().expect("temp dir");
        let path = dir.path().join("rows.csv");
        fs::write(&path, "old").expect("write");
        write_atomically(&path, b"new rows").expect("atomic write");
        assert_eq!(fs::read_to_string(&path).expect("read"), "new rows");
        let names: Vec<_> = fs::read_dir(dir.path()).expect("list").collect();
        assert_eq!(names.len(), 1, "no temporary file left: {names:?}");
    }

    /// `--csv /dev/null` once renamed a plain file over the device node;
    /// a FIFO stands in for it here so the test cannot harm the machine.
    #[test]
    fn a_special_file_is_written_in_place_not_replaced() {
        let dir = tempfile::tempdir().expect("temp dir");
        let fifo = dir.path().join("pipe");
        let made = std::process::Command::new("mkfifo").arg(&fifo).status();
        assert!(made.is_ok_and(|status| status.success()), "mkfifo works");
        let reader = {
            let fifo = fifo.clone();
            std::thread::spawn(move || fs::read(fifo).expect("read the fifo"))
        };
        write_atomically(&fifo, b"through the pipe").expect("write into the fifo");
        assert_eq!(reader.join().expect("reader"), b"through the pipe");
        let kind = fs::symlink_metadata(&fifo)
            .expect("still there")
            .file_type();
        assert!(kind.is_fifo(), "the FIFO is still a FIFO");
    }
}
