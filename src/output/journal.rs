//! The case journal: `journal.jsonl` at the top of the output folder holds the case manifests of
//! the cases that wrote no file (`--traces none`, or a passing case with `--traces failed`), one
//! compact JSON line each, in case order.
//!
//! A case that writes traces keeps its manifest in its own folder
//! ([`super::manifest::case_manifest_path`]), next to the files it lists. A case without files
//! would need a folder, a temporary file and a rename for a manifest of a few hundred bytes;
//! in a 1,000-case sweep without traces that was about a tenth of the process's CPU time, more
//! than everything else around the physics. One append per case (one `write` system call of a
//! whole line) costs a few microseconds.
//!
//! A process killed while appending leaves at most one torn line, at the end: a line that does
//! not read back as a case manifest is ignored, so that case is not complete and runs again on
//! `--resume` ([`Journal::resume`] rewrites the file without it before appending).

use std::collections::BTreeMap;
use std::fs::{File, OpenOptions};
use std::io::Write;
use std::path::{Path, PathBuf};

use super::OutputError;
use super::atomic::write_atomic;
use super::manifest::CaseManifest;

/// The file name of the journal, at the top of the output folder.
pub const JOURNAL: &str = "journal.jsonl";

/// The journal of an output folder, open for appending. The file is made with the first line,
/// so a run whose cases all wrote traces has none.
#[derive(Debug)]
pub struct Journal {
    path: PathBuf,
    file: Option<File>,
}

/// The case manifests a journal holds that read back, by case id (a later line of the same id
/// wins).
pub type Entries = BTreeMap<String, CaseManifest>;

impl Journal {
    /// A new, empty journal in the output folder `out` (the caller has removed an earlier one).
    pub fn create(out: &Path) -> Journal {
        Journal {
            path: out.join(JOURNAL),
            file: None,
        }
    }

    /// The journal of a resumed run: the file is rewritten with `kept` (the complete cases the
    /// run takes over, in case order) and then appended to.
    pub fn resume<'a>(
        out: &Path,
        kept: impl IntoIterator<Item = &'a CaseManifest>,
    ) -> Result<Journal, OutputError> {
        let mut lines = Vec::new();
        for m in kept {
            lines.extend(line(m).map_err(|e| json_error(out, e))?);
        }
        Journal::start(out, &lines)
    }

    fn start(out: &Path, lines: &[u8]) -> Result<Journal, OutputError> {
        let mut j = Journal::create(out);
        match std::fs::remove_file(&j.path) {
            Err(e) if e.kind() != std::io::ErrorKind::NotFound => {
                return Err(OutputError::io(&j.path, "remove the old case journal", e));
            }
            _ => {}
        }
        if !lines.is_empty() {
            write_atomic(&j.path, lines)?;
            j.open()?;
        }
        Ok(j)
    }

    fn open(&mut self) -> Result<&mut File, OutputError> {
        if self.file.is_none() {
            let file = OpenOptions::new()
                .append(true)
                .create(true)
                .open(&self.path)
                .map_err(|e| OutputError::io(&self.path, "open the case journal", e))?;
            self.file = Some(file);
        }
        Ok(self.file.as_mut().expect("opened above"))
    }

    /// Appends one case manifest as a line, in one write.
    pub fn append(&mut self, m: &CaseManifest) -> Result<(), OutputError> {
        let bytes = line(m).map_err(|e| json_error(&self.path, e))?;
        self.append_line(&bytes)
    }

    /// Appends a line made by [`line`] (on the case's thread), in one write.
    pub fn append_line(&mut self, bytes: &[u8]) -> Result<(), OutputError> {
        self.open()?
            .write_all(bytes)
            .map_err(|e| OutputError::io(&self.path, "append to the case journal", e))
    }
}

/// The journal line of a case manifest: compact JSON and a newline.
pub fn line(m: &CaseManifest) -> Result<Vec<u8>, serde_json::Error> {
    let mut bytes = serde_json::to_vec(m)?;
    bytes.push(b'\n');
    Ok(bytes)
}

fn json_error(path: &Path, source: serde_json::Error) -> OutputError {
    OutputError::Json {
        path: path.to_path_buf(),
        source,
    }
}

/// The entries of the journal of `out` (none when there is no journal); lines that do not read
/// back (a torn last line) are skipped. An error names the file when it cannot be read.
pub fn read(out: &Path) -> Result<Entries, String> {
    let path = out.join(JOURNAL);
    let bytes = match std::fs::read(&path) {
        Ok(b) => b,
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => return Ok(Entries::new()),
        Err(e) => return Err(format!("{}: cannot read: {e}", path.display())),
    };
    let mut entries = Entries::new();
    for text in bytes.split(|b| *b == b'\n') {
        if let Ok(m) = serde_json::from_slice::<CaseManifest>(text) {
            entries.insert(m.id.clone(), m);
        }
    }
    Ok(entries)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::output::atomic::tests::scratch_dir;
    use crate::output::manifest::CASE_FORMAT;

    fn manifest(index: usize, id: &str) -> CaseManifest {
        CaseManifest {
            format: CASE_FORMAT.into(),
            index,
            id: id.into(),
            files: Vec::new(),
            record: serde_json::json!({"index": index, "id": id}),
            timing: None,
        }
    }

    #[test]
    fn appended_manifests_read_back_and_a_torn_line_is_skipped() {
        let dir = scratch_dir("journal_torn");
        let mut j = Journal::create(&dir);
        assert!(!dir.join(JOURNAL).exists(), "made with the first line");
        j.append(&manifest(0, "a")).unwrap();
        j.append(&manifest(1, "b")).unwrap();
        drop(j);
        let text = std::fs::read_to_string(dir.join(JOURNAL)).unwrap();
        assert_eq!(text.lines().count(), 2, "one line per case: {text}");
        let e = read(&dir).unwrap();
        assert_eq!(e.keys().collect::<Vec<_>>(), ["a", "b"]);
        assert_eq!(e["b"], manifest(1, "b"));
        // What a kill in the middle of the third write leaves.
        let third = line(&manifest(2, "c")).unwrap();
        let mut f = OpenOptions::new()
            .append(true)
            .open(dir.join(JOURNAL))
            .unwrap();
        f.write_all(&third[..third.len() / 2]).unwrap();
        drop(f);
        let e = read(&dir).unwrap();
        assert_eq!(
            e.keys().collect::<Vec<_>>(),
            ["a", "b"],
            "the torn line is no case"
        );
    }

    #[test]
    fn a_resumed_journal_holds_the_kept_cases_then_the_new_ones() {
        let dir = scratch_dir("journal_resume");
        let mut j = Journal::create(&dir);
        j.append(&manifest(0, "a")).unwrap();
        j.append_line(b"{\"format\":\"subsim-ca").unwrap();
        drop(j);
        let kept = read(&dir).unwrap();
        let mut j = Journal::resume(&dir, kept.values()).unwrap();
        j.append(&manifest(1, "b")).unwrap();
        drop(j);
        let text = std::fs::read_to_string(dir.join(JOURNAL)).unwrap();
        assert_eq!(text.lines().count(), 2, "the torn line is gone: {text}");
        assert_eq!(read(&dir).unwrap().len(), 2);
        assert!(read(&dir.join("nothing-here")).unwrap().is_empty());
        // Nothing kept: no journal until a case is appended.
        drop(Journal::resume(&dir, []).unwrap());
        assert!(!dir.join(JOURNAL).exists());
    }
}
