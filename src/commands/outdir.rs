//! A run owns its output folder (docs/campaign-format.md "Run and case manifests"): before
//! anything runs it refuses a non-empty folder that no subsim run made, clears what an earlier
//! run left in one that one made (with `--resume`: all but the complete cases), removes the
//! debris of killed processes, and writes its run manifest.

use std::path::{Path, PathBuf};

use super::CommandError;
use crate::output::journal::{Entries, JOURNAL};
use crate::output::manifest::{
    CASE_FORMAT, CaseManifest, MANIFEST, RunManifest, case_manifest_path, is_debris, read_json,
    verify_files,
};
use crate::output::{OutputError, write_json_atomic};

fn io(path: &Path, action: &str, e: std::io::Error) -> CommandError {
    CommandError::Output(OutputError::io(path, action, e))
}

/// The entries of folder `dir` (none when it does not exist).
fn entries(dir: &Path) -> Result<Vec<PathBuf>, CommandError> {
    match std::fs::read_dir(dir) {
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => Ok(Vec::new()),
        Err(e) => Err(io(dir, "list the output folder", e)),
        Ok(list) => {
            let mut v = Vec::new();
            for e in list {
                v.push(e.map_err(|e| io(dir, "list the output folder", e))?.path());
            }
            v.sort();
            Ok(v)
        }
    }
}

/// Removes a file or a folder with what it holds.
pub fn remove(path: &Path) -> Result<(), CommandError> {
    let result = match std::fs::symlink_metadata(path) {
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => return Ok(()),
        Err(e) => Err(e),
        Ok(m) if m.is_dir() => std::fs::remove_dir_all(path),
        Ok(_) => std::fs::remove_file(path),
    };
    result.map_err(|e| io(path, "remove what an earlier run left", e))
}

/// Removes the temporary and spill files of killed processes under `dir`, at any depth.
pub fn remove_debris(dir: &Path) -> Result<(), CommandError> {
    for path in entries(dir)? {
        let name = path
            .file_name()
            .map(|n| n.to_string_lossy().into_owned())
            .unwrap_or_default();
        if is_debris(&name) {
            remove(&path)?;
        } else if path.is_dir() {
            remove_debris(&path)?;
        }
    }
    Ok(())
}

/// Whether a folder without a run manifest was made by a subsim version from before run
/// manifests: it holds a results.json with a `subsim_version`.
fn made_by_older_subsim(out: &Path) -> bool {
    read_json::<serde_json::Value>(&out.join("results.json"))
        .ok()
        .flatten()
        .is_some_and(|v| v.get("subsim_version").is_some())
}

/// Takes the output folder `out` for a run described by `manifest`: creates it, refuses a
/// non-empty one no subsim run made (exit 2), clears an earlier run's outputs and writes
/// `manifest`. With `resume` and an earlier manifest equal to `manifest`, keeps the case
/// folders, the case journal and the uncertainty files (the caller checks which cases are complete) and returns
/// `true`; a different one is refused (exit 2). `what` names the command in messages.
pub fn take(
    out: &Path,
    manifest: &RunManifest,
    resume: bool,
    what: &str,
) -> Result<bool, CommandError> {
    std::fs::create_dir_all(out).map_err(|e| io(out, "create the output folder", e))?;
    let present = entries(out)?;
    let manifest_path = out.join(MANIFEST);
    let mut resuming = false;
    if !present.is_empty() {
        let old: Option<RunManifest> = match read_json(&manifest_path) {
            Ok(m) => m,
            Err(e) => {
                return Err(CommandError::Input(format!(
                    "{what}: {}: the folder is not empty and its {MANIFEST} is not a subsim run \
                     manifest ({e}); give an empty or new --out, or empty this one",
                    out.display()
                )));
            }
        };
        if old.is_none() && !made_by_older_subsim(out) {
            return Err(CommandError::Input(format!(
                "{what}: {}: the folder is not empty and no subsim run made it (it has no \
                 {MANIFEST}); give an empty or new --out, or empty this one",
                out.display()
            )));
        }
        if resume {
            match &old {
                Some(old) if old == manifest => resuming = true,
                Some(old) => {
                    return Err(CommandError::Input(format!(
                        "--resume: {} records another run ({}); run without --resume to start \
                         again",
                        manifest_path.display(),
                        difference(old, manifest)
                    )));
                }
                None => {
                    return Err(CommandError::Input(format!(
                        "--resume: {} has no {MANIFEST} (made by an older subsim); run without \
                         --resume to start again",
                        out.display()
                    )));
                }
            }
        }
        // results.json first: its presence marks a complete folder.
        remove(&out.join("results.json"))?;
        let kept: &[&str] = if resuming {
            &[
                MANIFEST,
                JOURNAL,
                "cases",
                crate::campaign::uncertainty::record::FOLDER,
            ]
        } else {
            &[MANIFEST]
        };
        for path in present {
            let name = path.file_name().map(|n| n.to_string_lossy().into_owned());
            if !name.is_some_and(|n| kept.contains(&n.as_str())) {
                remove(&path)?;
            }
        }
        remove_debris(out)?;
    }
    if !resuming {
        write_json_atomic(&manifest_path, manifest)?;
    }
    Ok(resuming)
}

/// Removes an envelope.json an earlier run left, so that the report never shows an envelope
/// the campaign no longer has.
pub fn remove_stale_envelope(out: &Path) -> Result<(), OutputError> {
    let path = out.join(crate::campaign::envelope::file::FILE);
    match std::fs::remove_file(&path) {
        Err(e) if e.kind() != std::io::ErrorKind::NotFound => Err(OutputError::io(
            &path,
            "remove the previous run's envelope",
            e,
        )),
        _ => Ok(()),
    }
}

/// What differs between two run manifests, in words.
fn difference(old: &RunManifest, new: &RunManifest) -> String {
    if old.subsim_version != new.subsim_version {
        return format!(
            "subsim {} there, {} here",
            old.subsim_version, new.subsim_version
        );
    }
    if old.campaign_file != new.campaign_file {
        return format!(
            "campaign file {} there, {} here",
            old.campaign_file, new.campaign_file
        );
    }
    for n in &new.inputs {
        match old
            .inputs
            .iter()
            .find(|o| o.role == n.role && o.file == n.file)
        {
            Some(o) if o.sha256 != n.sha256 => {
                return format!("{} {} changed since (sha256 differs)", n.role, n.file);
            }
            None => return format!("{} {} is new", n.role, n.file),
            _ => {}
        }
    }
    if old.inputs.len() != new.inputs.len() {
        return "the input files differ".into();
    }
    if old.selection != new.selection {
        return format!(
            "selection {} there, {} here",
            serde_json::to_string(&old.selection).unwrap_or_default(),
            serde_json::to_string(&new.selection).unwrap_or_default()
        );
    }
    "its manifest differs".into()
}

/// Where a complete case's manifest was found.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ManifestIn {
    /// `cases/<id>/manifest.json`, beside the case's files.
    Folder,
    /// A line of the case journal (a case that wrote no file).
    Journal,
}

/// The case manifest of case `index`/`id` in `out` when the case is complete: the manifest (its
/// own file, else its line of the case journal, `journal` as read by
/// [`crate::output::journal::read`]) names this case, and every file it lists is there with
/// its size and checksum. Otherwise the reason, in words.
pub fn complete_case(
    out: &Path,
    index: usize,
    id: &str,
    journal: &Entries,
) -> Result<(CaseManifest, ManifestIn), String> {
    let path = case_manifest_path(out, id);
    let (m, found, source) = match read_json::<CaseManifest>(&path)? {
        Some(m) => (m, ManifestIn::Folder, path.display().to_string()),
        None => match journal.get(id) {
            Some(m) => (m.clone(), ManifestIn::Journal, JOURNAL.to_string()),
            None => return Err("no case manifest".to_string()),
        },
    };
    if m.format != CASE_FORMAT || m.index != index || m.id != id {
        return Err(format!("{source}: the manifest of another case or format"));
    }
    verify_files(out, &m.files)?;
    Ok((m, found))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::output::manifest::{RUN_FORMAT, Selection};

    fn manifest(traces: &str) -> RunManifest {
        RunManifest {
            format: RUN_FORMAT.into(),
            subsim_version: "0".into(),
            campaign: "c".into(),
            campaign_file: "c.yaml".into(),
            inputs: Vec::new(),
            selection: Selection {
                filter: None,
                shard: None,
                traces: traces.into(),
                sample: None,
            },
            cases: 1,
        }
    }

    fn scratch(name: &str) -> PathBuf {
        let d = std::env::temp_dir().join(format!("subsim-outdir-{}-{name}", std::process::id()));
        let _ = std::fs::remove_dir_all(&d);
        d
    }

    #[test]
    fn a_foreign_folder_is_refused_and_an_own_one_cleared() {
        let d = scratch("own");
        std::fs::create_dir_all(&d).unwrap();
        std::fs::write(d.join("thesis.docx"), b"x").unwrap();
        let e = take(&d, &manifest("all"), false, "run").unwrap_err();
        assert_eq!(e.exit_code(), 2);
        assert!(e.to_string().contains("no subsim run made it"), "{e}");
        std::fs::remove_file(d.join("thesis.docx")).unwrap();
        assert!(!take(&d, &manifest("all"), false, "run").unwrap());
        std::fs::create_dir_all(d.join("cases/old")).unwrap();
        std::fs::write(d.join("cases/old/trace.csv"), b"x").unwrap();
        std::fs::write(d.join("results.json"), b"{}").unwrap();
        std::fs::write(d.join("junit.xml.tmp-12-3"), b"x").unwrap();
        assert!(!take(&d, &manifest("all"), false, "run").unwrap());
        assert_eq!(entries(&d).unwrap(), [d.join(MANIFEST)]);
        // --resume keeps the cases of the same run, refuses another run's folder.
        std::fs::create_dir_all(d.join("cases/a")).unwrap();
        std::fs::write(d.join("cases/a/trace.csv.tmp-1-2"), b"x").unwrap();
        std::fs::write(d.join("report.html"), b"x").unwrap();
        assert!(take(&d, &manifest("all"), true, "run").unwrap());
        assert_eq!(entries(&d).unwrap(), [d.join("cases"), d.join(MANIFEST)]);
        assert!(entries(&d.join("cases/a")).unwrap().is_empty());
        let e = take(&d, &manifest("none"), true, "run").unwrap_err();
        assert!(
            e.to_string().contains("records another run (selection"),
            "{e}"
        );
        let _ = std::fs::remove_dir_all(&d);
    }
}
