//! Atomic file replacement: write to a temporary file in the target directory, rename on commit.
//!
//! The temporary name is `<file name>.tmp-<pid>-<seq>`: the pid keeps concurrent processes apart,
//! the per-process sequence number keeps two writers of one process apart (e.g. two worker
//! threads mis-configured to the same output path each produce a complete file; the last rename
//! wins instead of both interleaving into one temporary file). Being in the same directory makes the
//! rename atomic on POSIX file systems.

use std::fs::File;
use std::io::{self, BufWriter, Seek, SeekFrom, Write};
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicU64, Ordering};

use serde::Serialize;

use super::OutputError;
use super::checksum::{FileSum, Xxh64};

static NEXT_SEQ: AtomicU64 = AtomicU64::new(0);

/// A file being written that appears under its final name only on [`commit`](Self::commit).
///
/// Buffered; implements [`Write`] and [`Seek`]. Dropping it uncommitted deletes the temporary
/// file (best effort), so the final name is either untouched or holds a complete file.
#[derive(Debug)]
pub struct AtomicFile {
    final_path: PathBuf,
    tmp_path: PathBuf,
    /// `None` once committed.
    file: Option<BufWriter<File>>,
    sync: bool,
    /// The checksum of the bytes written, fed as they are written; `None` once a seek made the
    /// bytes differ from the stream (the file is then summed from disk on commit).
    hasher: Option<Xxh64>,
}

impl AtomicFile {
    /// Start writing `path`. The parent directory must exist. Nothing is synced to disk on commit
    /// unless [`sync_on_commit`](Self::sync_on_commit) is set.
    pub fn create(path: impl AsRef<Path>) -> Result<Self, OutputError> {
        let final_path = path.as_ref().to_path_buf();
        let Some(name) = final_path.file_name() else {
            return Err(OutputError::io(
                &final_path,
                "create",
                io::Error::new(io::ErrorKind::InvalidInput, "the path has no file name"),
            ));
        };
        let seq = NEXT_SEQ.fetch_add(1, Ordering::Relaxed);
        let mut tmp_name = name.to_os_string();
        tmp_name.push(format!(".tmp-{}-{seq}", std::process::id()));
        let tmp_path = final_path.with_file_name(tmp_name);
        let file = File::create(&tmp_path).map_err(|e| {
            OutputError::io(
                &final_path,
                format!("create temporary file `{}`", tmp_path.display()),
                e,
            )
        })?;
        Ok(AtomicFile {
            final_path,
            tmp_path,
            file: Some(BufWriter::new(file)),
            sync: false,
            hasher: Some(Xxh64::new()),
        })
    }

    /// Whether [`commit`](Self::commit) fsyncs the file and its directory (durable against power
    /// loss, slow when thousands of cases each write several files). Default `false`.
    pub fn sync_on_commit(mut self, sync: bool) -> Self {
        self.sync = sync;
        self
    }

    /// The final path.
    pub fn path(&self) -> &Path {
        &self.final_path
    }

    /// The temporary path being written.
    pub fn tmp_path(&self) -> &Path {
        &self.tmp_path
    }

    /// Flush, optionally fsync, and rename the temporary file to the final name (replacing any
    /// existing file). On error the temporary file is removed.
    pub fn commit(self) -> Result<(), OutputError> {
        self.commit_summed().map(|_| ())
    }

    /// Commits like [`commit`](Self::commit) and returns the size and checksum of the file,
    /// computed from the bytes as they were written (the file is not read back).
    pub fn commit_summed(mut self) -> Result<FileSum, OutputError> {
        let Some(buffered) = self.file.take() else {
            return Err(self.error("commit", io::Error::other("file already committed")));
        };
        let result = self.finish_file(buffered);
        if result.is_err() {
            let _ = std::fs::remove_file(&self.tmp_path);
        }
        result
    }

    fn finish_file(&self, buffered: BufWriter<File>) -> Result<FileSum, OutputError> {
        let file = buffered
            .into_inner()
            .map_err(|e| self.error("write", e.into_error()))?;
        if self.sync {
            file.sync_all().map_err(|e| self.error("sync", e))?;
        }
        drop(file);
        let sum = match &self.hasher {
            Some(h) => h.sum(),
            None => super::checksum::sum_file(&self.tmp_path)
                .map_err(|e| self.error("read back to checksum", e))?,
        };
        std::fs::rename(&self.tmp_path, &self.final_path).map_err(|e| {
            self.error(
                format!("rename `{}` into place", self.tmp_path.display()),
                e,
            )
        })?;
        if self.sync {
            sync_parent_dir(&self.final_path).map_err(|e| self.error("sync its directory", e))?;
        }
        Ok(sum)
    }

    fn error(&self, action: impl Into<String>, e: io::Error) -> OutputError {
        OutputError::io(&self.final_path, action, e)
    }

    fn inner(&mut self) -> io::Result<&mut BufWriter<File>> {
        self.file
            .as_mut()
            .ok_or_else(|| io::Error::other("file already committed"))
    }
}

#[cfg(unix)]
fn sync_parent_dir(path: &Path) -> io::Result<()> {
    let dir = match path.parent() {
        Some(p) if !p.as_os_str().is_empty() => p,
        _ => Path::new("."),
    };
    File::open(dir)?.sync_all()
}

#[cfg(not(unix))]
fn sync_parent_dir(_path: &Path) -> io::Result<()> {
    Ok(())
}

impl Write for AtomicFile {
    fn write(&mut self, buf: &[u8]) -> io::Result<usize> {
        let n = self.inner()?.write(buf)?;
        if let Some(h) = &mut self.hasher {
            h.update(&buf[..n]);
        }
        Ok(n)
    }
    fn write_all(&mut self, buf: &[u8]) -> io::Result<()> {
        self.inner()?.write_all(buf)?;
        if let Some(h) = &mut self.hasher {
            h.update(buf);
        }
        Ok(())
    }
    fn flush(&mut self) -> io::Result<()> {
        self.inner()?.flush()
    }
}

impl Seek for AtomicFile {
    fn seek(&mut self, pos: SeekFrom) -> io::Result<u64> {
        // Bytes may be overwritten: the stream no longer is the file.
        self.hasher = None;
        self.inner()?.seek(pos)
    }
}

impl Drop for AtomicFile {
    fn drop(&mut self) {
        if let Some(buffered) = self.file.take() {
            // Discard buffered bytes without writing them, then remove the temporary file.
            let (file, _unwritten) = buffered.into_parts();
            drop(file);
            let _ = std::fs::remove_file(&self.tmp_path);
        }
    }
}

/// Replace `path` atomically with `bytes` (no fsync).
pub fn write_atomic(path: impl AsRef<Path>, bytes: &[u8]) -> Result<(), OutputError> {
    let mut file = AtomicFile::create(path)?;
    file.write_all(bytes)
        .map_err(|e| OutputError::io(file.path(), "write", e))?;
    file.commit()
}

/// Replace `path` atomically with `value` as pretty-printed JSON and a final newline.
///
/// Deterministic: struct fields keep declaration order, maps should be `BTreeMap` (serde_json's
/// own `Map` is sorted too), floats are printed in shortest round-trip form; NaN and infinities
/// become `null`.
pub fn write_json_atomic<T: Serialize + ?Sized>(
    path: impl AsRef<Path>,
    value: &T,
) -> Result<(), OutputError> {
    let path = path.as_ref();
    let mut bytes = serde_json::to_vec_pretty(value).map_err(|source| OutputError::Json {
        path: path.to_path_buf(),
        source,
    })?;
    bytes.push(b'\n');
    write_atomic(path, &bytes)
}

#[cfg(test)]
pub(crate) mod tests {
    use super::*;
    use std::collections::BTreeMap;

    /// A fresh, empty directory under the target dir for one test.
    pub(crate) fn scratch_dir(name: &str) -> PathBuf {
        let dir = std::env::temp_dir()
            .join(format!("subsim-output-tests-{}", std::process::id()))
            .join(name);
        let _ = std::fs::remove_dir_all(&dir);
        std::fs::create_dir_all(&dir).expect("create scratch dir");
        dir
    }

    fn names_in(dir: &Path) -> Vec<String> {
        let mut names: Vec<String> = std::fs::read_dir(dir)
            .expect("read dir")
            .filter_map(|e| e.ok())
            .map(|e| e.file_name().to_string_lossy().into_owned())
            .collect();
        names.sort();
        names
    }

    #[test]
    fn commit_renames_into_place() {
        let dir = scratch_dir("atomic_commit");
        let path = dir.join("a.txt");
        let mut f = AtomicFile::create(&path).expect("create");
        f.write_all(b"hello").expect("write");
        assert!(!path.exists(), "nothing under the final name before commit");
        let tmp_name = f
            .tmp_path()
            .file_name()
            .map(|n| n.to_string_lossy().into_owned())
            .unwrap_or_default();
        assert!(
            tmp_name.starts_with(&format!("a.txt.tmp-{}-", std::process::id())),
            "{tmp_name}"
        );
        assert_eq!(f.tmp_path().parent(), Some(dir.as_path()));
        f.commit().expect("commit");
        assert_eq!(std::fs::read(&path).expect("read"), b"hello");
        assert_eq!(names_in(&dir), ["a.txt"]);
    }

    #[test]
    fn dropped_uncommitted_leaves_nothing() {
        let dir = scratch_dir("atomic_drop");
        let path = dir.join("a.bin");
        {
            let mut f = AtomicFile::create(&path).expect("create");
            f.write_all(&[7u8; 100_000]).expect("write");
        }
        assert!(names_in(&dir).is_empty(), "{:?}", names_in(&dir));
    }

    #[test]
    fn dropped_uncommitted_keeps_the_old_file() {
        let dir = scratch_dir("atomic_keep_old");
        let path = dir.join("run.json");
        write_atomic(&path, b"old").expect("first write");
        {
            let mut f = AtomicFile::create(&path).expect("create");
            f.write_all(b"new but unfinished").expect("write");
        }
        assert_eq!(std::fs::read(&path).expect("read"), b"old");
        assert_eq!(names_in(&dir), ["run.json"]);
    }

    #[test]
    fn commit_replaces_and_syncs() {
        let dir = scratch_dir("atomic_replace");
        let path = dir.join("x");
        write_atomic(&path, b"one").expect("write");
        let mut f = AtomicFile::create(&path)
            .expect("create")
            .sync_on_commit(true);
        f.write_all(b"two").expect("write");
        f.commit().expect("commit");
        assert_eq!(std::fs::read(&path).expect("read"), b"two");
    }

    #[test]
    fn seek_back_and_patch() {
        let dir = scratch_dir("atomic_seek");
        let path = dir.join("s");
        let mut f = AtomicFile::create(&path).expect("create");
        f.write_all(b"abcdef").expect("write");
        f.seek(SeekFrom::Start(1)).expect("seek");
        f.write_all(b"XY").expect("write");
        f.seek(SeekFrom::End(0)).expect("seek");
        f.write_all(b"!").expect("write");
        let sum = f.commit_summed().expect("commit");
        assert_eq!(std::fs::read(&path).expect("read"), b"aXYdef!");
        assert_eq!(sum, super::super::checksum::sum_of(b"aXYdef!"));
    }

    #[test]
    fn the_sum_of_a_commit_is_that_of_the_bytes_on_disk() {
        let dir = scratch_dir("atomic_sum");
        let path = dir.join("t.csv");
        let mut f = AtomicFile::create(&path).expect("create");
        for i in 0..1000 {
            writeln!(f, "{i},{}", i * i).expect("write");
        }
        let sum = f.commit_summed().expect("commit");
        let on_disk = super::super::checksum::sum_file(&path).expect("read");
        assert_eq!(sum, on_disk);
        assert_eq!(sum.bytes, std::fs::metadata(&path).expect("meta").len());
    }

    #[test]
    fn missing_directory_is_an_error_naming_the_file() {
        let dir = scratch_dir("atomic_missing_dir");
        let path = dir.join("no/such/dir/trace.csv");
        let err = AtomicFile::create(&path).expect_err("no dir");
        assert_eq!(err.path(), path);
        assert!(err.to_string().contains("trace.csv"), "{err}");
    }

    #[derive(Serialize)]
    struct Record {
        case: &'static str,
        passed: bool,
        metrics: BTreeMap<&'static str, f64>,
        bad: f64,
    }

    #[test]
    fn json_is_pretty_ordered_and_deterministic() {
        let dir = scratch_dir("atomic_json");
        let metrics = [("tactical_diameter_m", 412.5), ("advance_m", 300.25)]
            .into_iter()
            .collect();
        let record = Record {
            case: "turn",
            passed: true,
            metrics,
            bad: f64::NAN,
        };
        let (a, b) = (dir.join("a.json"), dir.join("b.json"));
        write_json_atomic(&a, &record).expect("write a");
        write_json_atomic(&b, &record).expect("write b");
        let text = std::fs::read_to_string(&a).expect("read");
        assert_eq!(
            text,
            "{\n  \"case\": \"turn\",\n  \"passed\": true,\n  \"metrics\": {\n    \
             \"advance_m\": 300.25,\n    \"tactical_diameter_m\": 412.5\n  },\n  \
             \"bad\": null\n}\n"
        );
        assert_eq!(std::fs::read(&b).expect("read"), text.as_bytes());
    }
}
