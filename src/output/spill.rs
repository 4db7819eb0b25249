//! A spill file: bytes appended while a run goes on and copied, whole or in ranges, into the
//! real output at the end, so that what a large campaign writes about its cases (results.json's
//! records, junit.xml's test cases, timings.json's entries) waits on disk instead of in memory.
//!
//! The file is `.<name>.spill-<pid>-<seq>` in the output folder (the folder the outputs are
//! renamed into, so it is on the same file system) and is removed when the spill is dropped.

use std::fs::{File, OpenOptions};
use std::io::{self, BufWriter, Read, Seek, SeekFrom, Write};
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicU64, Ordering};

use super::OutputError;

static NEXT_SEQ: AtomicU64 = AtomicU64::new(0);

/// An append-only temporary file; removed on drop.
#[derive(Debug)]
pub struct Spill {
    path: PathBuf,
    file: BufWriter<File>,
    len: u64,
}

impl Spill {
    /// A new, empty spill file for the output `name` in the folder `dir`.
    pub fn create(dir: &Path, name: &str) -> Result<Spill, OutputError> {
        let seq = NEXT_SEQ.fetch_add(1, Ordering::Relaxed);
        let path = dir.join(format!(".{name}.spill-{}-{seq}", std::process::id()));
        let file = OpenOptions::new()
            .read(true)
            .write(true)
            .create(true)
            .truncate(true)
            .open(&path)
            .map_err(|e| OutputError::io(&path, "create a spill file", e))?;
        Ok(Spill {
            path,
            file: BufWriter::with_capacity(1 << 16, file),
            len: 0,
        })
    }

    /// Bytes written so far.
    pub fn len(&self) -> u64 {
        self.len
    }

    /// Whether nothing was written.
    pub fn is_empty(&self) -> bool {
        self.len == 0
    }

    /// Appends `bytes`.
    pub fn append(&mut self, bytes: &[u8]) -> Result<(), OutputError> {
        self.file
            .write_all(bytes)
            .map_err(|e| OutputError::io(&self.path, "write a spill file", e))?;
        self.len += bytes.len() as u64;
        Ok(())
    }

    /// Copies the bytes `start..end` to `to` (the spill stays as it is, appends may follow).
    pub fn copy_range(
        &mut self,
        start: u64,
        end: u64,
        to: &mut dyn Write,
    ) -> Result<(), OutputError> {
        let io_err = |e: io::Error| OutputError::io(&self.path, "read back a spill file", e);
        self.file.flush().map_err(io_err)?;
        let mut reader = File::open(&self.path).map_err(io_err)?;
        reader.seek(SeekFrom::Start(start)).map_err(io_err)?;
        let n = io::copy(&mut reader.take(end.saturating_sub(start)), to).map_err(io_err)?;
        if n != end.saturating_sub(start) {
            return Err(io_err(io::Error::new(
                io::ErrorKind::UnexpectedEof,
                "the spill file is shorter than what was written",
            )));
        }
        Ok(())
    }

    /// Copies everything written so far to `to`.
    pub fn copy_all(&mut self, to: &mut dyn Write) -> Result<(), OutputError> {
        self.copy_range(0, self.len, to)
    }
}

impl Drop for Spill {
    fn drop(&mut self) {
        let _ = std::fs::remove_file(&self.path);
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::output::atomic::tests::scratch_dir;

    #[test]
    fn ranges_come_back_as_written_and_the_file_goes_on_drop() {
        let dir = scratch_dir("spill");
        let mut s = Spill::create(&dir, "x").expect("spill");
        s.append(b"hello ").unwrap();
        s.append(b"world").unwrap();
        let mut out = Vec::new();
        s.copy_range(6, 11, &mut out).unwrap();
        s.append(b"!").unwrap();
        s.copy_all(&mut out).unwrap();
        assert_eq!(out, b"worldhello world!");
        assert_eq!(s.len(), 12);
        let path = s.path.clone();
        assert!(path.exists());
        drop(s);
        assert!(!path.exists());
    }
}
