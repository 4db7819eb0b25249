//! The manifests that make an output folder checkable (docs/campaign-format.md "Run and case
//! manifests").
//!
//! - [`RunManifest`], `manifest.json` at the top of the folder, written before anything else:
//!   what run made the folder (the subsim version, the hashes of the campaign and its input
//!   files, the selection of cases). A folder with one was made by subsim, and `--resume`
//!   continues only a run whose manifest is the same.
//! - [`CaseManifest`], `cases/<id>/manifest.json`, written when a case is complete: the files it
//!   wrote with their sizes and XXH64 checksums ([`super::checksum`], computed while writing),
//!   its record and its timing. A case is complete when its manifest reads back and every file
//!   it lists is there with that size and checksum ([`verify_files`]).

use std::path::{Component, Path, PathBuf};

use serde::de::DeserializeOwned;
use serde::{Deserialize, Serialize};

use super::checksum::{FileSum, sum_file};

/// The file name of the run manifest (top of the output folder) and of a case manifest (in its
/// case folder).
pub const MANIFEST: &str = "manifest.json";
/// The `format` of a run manifest.
pub const RUN_FORMAT: &str = "subsim-run/1";
/// The `format` of a case manifest.
pub const CASE_FORMAT: &str = "subsim-case/1";

/// `manifest.json` of an output folder.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct RunManifest {
    pub format: String,
    pub subsim_version: String,
    /// The campaign's name and file (as given on the command line).
    pub campaign: String,
    pub campaign_file: String,
    /// Every input file the results depend on, with its SHA-256.
    pub inputs: Vec<InputFile>,
    /// Which cases the run writes, and how.
    pub selection: Selection,
    /// Cases the run writes.
    pub cases: usize,
}

/// One input file of a run.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct InputFile {
    /// `campaign`, `vessel` or `reference`.
    pub role: String,
    pub file: String,
    pub sha256: String,
}

/// The options of a run that decide what it writes.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Selection {
    pub filter: Option<String>,
    /// `K/N`, or `None` for the whole campaign (and a merge).
    pub shard: Option<String>,
    /// `all`, `failed` or `none`.
    pub traces: String,
    /// `--sample K`.
    pub sample: Option<usize>,
}

/// One file a case wrote: its path relative to the output folder (`/`-separated), size and
/// checksum.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ManifestFile {
    pub path: String,
    pub bytes: u64,
    /// XXH64 (seed 0) of the bytes, 16 hex digits.
    pub xxh64: String,
}

impl ManifestFile {
    /// The entry of the file `path` (relative to the output folder) with sum `sum`.
    pub fn new(path: &str, sum: FileSum) -> Self {
        ManifestFile {
            path: path.to_string(),
            bytes: sum.bytes,
            xxh64: sum.hex(),
        }
    }

    /// The file under the output folder `root`; `None` for a path that leaves it (absolute or
    /// with `..`).
    pub fn under(&self, root: &Path) -> Option<PathBuf> {
        let rel = Path::new(&self.path);
        rel.components()
            .all(|c| matches!(c, Component::Normal(_)))
            .then(|| root.join(rel))
    }
}

/// `cases/<id>/manifest.json`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct CaseManifest {
    pub format: String,
    pub index: usize,
    pub id: String,
    /// The files the case wrote (not the manifest itself), in the order written.
    pub files: Vec<ManifestFile>,
    /// The case's record, as results.json holds it.
    pub record: serde_json::Value,
    /// The case's entry of timings.json.
    #[serde(default)]
    pub timing: Option<serde_json::Value>,
}

/// The manifest of case `id` in the output folder `out`.
pub fn case_manifest_path(out: &Path, id: &str) -> PathBuf {
    out.join("cases").join(id).join(MANIFEST)
}

/// Reads a JSON file: `Ok(None)` when it does not exist, an error text naming the file when it
/// cannot be read or parsed.
pub fn read_json<T: DeserializeOwned>(path: &Path) -> Result<Option<T>, String> {
    let text = match std::fs::read_to_string(path) {
        Ok(t) => t,
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => return Ok(None),
        Err(e) => return Err(format!("{}: cannot read: {e}", path.display())),
    };
    serde_json::from_str(&text)
        .map(Some)
        .map_err(|e| format!("{}: not a subsim manifest: {e}", path.display()))
}

/// Checks every file of `files` under `root` against its size and checksum; the first that
/// differs, as a text naming the file and what differs.
pub fn verify_files(root: &Path, files: &[ManifestFile]) -> Result<(), String> {
    for f in files {
        let Some(path) = f.under(root) else {
            return Err(format!(
                "`{}`: a manifest path must stay inside the output folder",
                f.path
            ));
        };
        let len = match std::fs::metadata(&path) {
            Ok(m) if m.is_file() => m.len(),
            Ok(_) => return Err(format!("{}: not a file", path.display())),
            Err(e) => {
                return Err(format!(
                    "{}: missing ({e}); its case manifest lists it",
                    path.display()
                ));
            }
        };
        if len != f.bytes {
            return Err(format!(
                "{}: {len} bytes, its case manifest says {} (truncated or changed after the run)",
                path.display(),
                f.bytes
            ));
        }
        let sum = sum_file(&path).map_err(|e| format!("{}: cannot read: {e}", path.display()))?;
        if sum.hex() != f.xxh64 {
            return Err(format!(
                "{}: checksum xxh64 {}, its case manifest says {} (changed after the run)",
                path.display(),
                sum.hex(),
                f.xxh64
            ));
        }
    }
    Ok(())
}

/// Whether `name` is the temporary file of an atomic write (`<name>.tmp-<pid>-<seq>`) or a spill
/// file (`.<name>.spill-<pid>-<seq>`): debris of a process that was killed.
pub fn is_debris(name: &str) -> bool {
    let numbered = |tail: &str| {
        tail.split_once('-').is_some_and(|(pid, seq)| {
            !pid.is_empty()
                && !seq.is_empty()
                && pid.bytes().all(|b| b.is_ascii_digit())
                && seq.bytes().all(|b| b.is_ascii_digit())
        })
    };
    [".tmp-", ".spill-"].iter().any(|mark| {
        name.rfind(mark)
            .is_some_and(|at| at > 0 && numbered(&name[at + mark.len()..]))
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::output::atomic::tests::scratch_dir;
    use crate::output::checksum::sum_of;

    #[test]
    fn debris_names_are_those_of_temporary_and_spill_files() {
        assert!(is_debris("trace.csv.tmp-1234-0"));
        assert!(is_debris(".results.json.spill-77-12"));
        assert!(!is_debris("trace.csv"));
        assert!(!is_debris("notes.tmp-final"));
        assert!(!is_debris("a.tmp-12-"));
        assert!(!is_debris(".tmp-1-2"));
    }

    #[test]
    fn verification_names_missing_truncated_and_changed_files() {
        let dir = scratch_dir("manifest_verify");
        std::fs::create_dir_all(dir.join("cases/a")).unwrap();
        std::fs::write(dir.join("cases/a/trace.csv"), b"t,x\n0,1\n").unwrap();
        let good = ManifestFile::new("cases/a/trace.csv", sum_of(b"t,x\n0,1\n"));
        verify_files(&dir, std::slice::from_ref(&good)).expect("intact");
        std::fs::write(dir.join("cases/a/trace.csv"), b"t,x\n0,").unwrap();
        let e = verify_files(&dir, std::slice::from_ref(&good)).unwrap_err();
        assert!(
            e.contains("trace.csv: 6 bytes, its case manifest says 8"),
            "{e}"
        );
        std::fs::write(dir.join("cases/a/trace.csv"), b"t,x\n0,2\n").unwrap();
        let e = verify_files(&dir, std::slice::from_ref(&good)).unwrap_err();
        assert!(e.contains("checksum xxh64"), "{e}");
        std::fs::remove_file(dir.join("cases/a/trace.csv")).unwrap();
        let e = verify_files(&dir, std::slice::from_ref(&good)).unwrap_err();
        assert!(e.contains("trace.csv: missing"), "{e}");
        let outside = ManifestFile::new("../x", sum_of(b""));
        assert!(verify_files(&dir, &[outside]).is_err());
    }
}
