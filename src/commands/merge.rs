//! `subsim merge --out DIR SHARD_DIR...`: combines the output folders of `subsim run --shard
//! K/N` into exactly what a single run writes.
//!
//! Every shard is checked before anything is written: its run manifest (the same campaign,
//! inputs and selection as the others), its results.json (present: the shard completed), and
//! for each of its cases the case manifest (its own file, or its line of the case journal),
//! whose files must be there with their sizes and checksums. Only the files the case manifests list are copied: the debris of killed
//! processes and stray files stay behind (with a warning for the stray ones).

use std::collections::BTreeSet;
use std::path::{Path, PathBuf};

use super::outdir::ManifestIn;
use super::{CommandError, outdir};
use crate::campaign::envelope;
use crate::campaign::envelope::file::EnvelopeFile;
use crate::campaign::files::write_all;
use crate::campaign::record::CaseRecord;
use crate::campaign::results::{Results, Timings};
use crate::output::OutputError;
use crate::output::journal::{self, JOURNAL, Journal};
use crate::output::manifest::{
    CaseManifest, MANIFEST, RunManifest, case_manifest_path, is_debris, read_json,
};

/// One checked shard: its folder and the manifests of its cases, with where each was found.
struct Shard {
    dir: PathBuf,
    cases: Vec<(CaseManifest, ManifestIn)>,
}

/// Runs `subsim merge --out DIR SHARD_DIR...`.
pub fn merge(out: &Path, shards: &[PathBuf]) -> Result<u8, CommandError> {
    if shards.is_empty() {
        return Err(CommandError::Input(
            "merge: give at least one shard folder".into(),
        ));
    }
    let mut merged: Option<Results> = None;
    let mut run: Option<RunManifest> = None;
    let mut checked = Vec::new();
    let mut timings = Timings::default();
    let out_abs = std::fs::canonicalize(out).ok();
    for dir in shards {
        if out_abs.is_some() && std::fs::canonicalize(dir).ok() == out_abs {
            return Err(CommandError::Input(format!(
                "merge: --out {} is one of the shard folders",
                out.display()
            )));
        }
        let manifest = shard_manifest(dir)?;
        let r = Results::read(&dir.join("results.json"))
            .map_err(|e| CommandError::Input(e.to_string()))?;
        match &run {
            Some(first) if !same_run(first, &manifest) => {
                return Err(CommandError::Input(format!(
                    "merge: {}: this shard ran another campaign, inputs, selection or subsim \
                     version than {}",
                    dir.display(),
                    shards[0].display()
                )));
            }
            Some(_) => {}
            None => run = Some(manifest),
        }
        if let Some(m) = &merged
            && (m.campaign_sha256 != r.campaign_sha256
                || m.vessel_sha256 != r.vessel_sha256
                || m.subsim_version != r.subsim_version)
        {
            return Err(CommandError::Input(format!(
                "{}: this shard ran another campaign, vessel or subsim version",
                dir.display()
            )));
        }
        checked.push(check_cases(dir, &r.cases)?);
        let t: Timings = std::fs::read_to_string(dir.join("timings.json"))
            .ok()
            .and_then(|s| serde_json::from_str(&s).ok())
            .unwrap_or_default();
        timings.wall_s = timings.wall_s.max(t.wall_s);
        timings.jobs += t.jobs;
        timings.cases.extend(t.cases);
        match &mut merged {
            None => merged = Some(r),
            Some(m) => m.cases.extend(r.cases),
        }
    }
    let (Some(mut m), Some(mut run)) = (merged, run) else {
        return Err(CommandError::Input(
            "merge: give at least one shard folder".into(),
        ));
    };
    m.cases.sort_by_key(|c: &CaseRecord| c.index);
    check_coverage(&m)?;
    m.shard = None;
    m.retotal();
    run.selection.shard = None;
    run.cases = m.cases.len();
    outdir::take(out, &run, false, "merge")?;
    for shard in &checked {
        copy_cases(shard, out)?;
    }
    // The journalled cases of all shards, in case order, in the merged folder's journal.
    let mut journalled: Vec<&CaseManifest> = checked
        .iter()
        .flat_map(|s| &s.cases)
        .filter(|(_, found)| *found == ManifestIn::Journal)
        .map(|(m, _)| m)
        .collect();
    journalled.sort_by_key(|m| m.index);
    Journal::resume(out, journalled)?;
    merge_envelopes(out, shards)?;
    write_all(out, &m, &timings)?;
    eprintln!(
        "merged {} shard(s): {} of {} cases -> {}",
        shards.len(),
        m.cases.len(),
        m.total_cases,
        out.display()
    );
    Ok(m.totals.exit_code())
}

/// The run manifest of shard folder `dir`.
fn shard_manifest(dir: &Path) -> Result<RunManifest, CommandError> {
    let path = dir.join(MANIFEST);
    match read_json::<RunManifest>(&path) {
        Ok(Some(m)) => Ok(m),
        Ok(None) => Err(CommandError::Input(format!(
            "merge: {}: no {MANIFEST}: not the output folder of a subsim run (or of one older \
             than run manifests); run the shard again",
            dir.display()
        ))),
        Err(e) => Err(CommandError::Input(format!("merge: {e}"))),
    }
}

/// Whether two shard manifests are shards of one run: equal but for the shard and its cases.
fn same_run(a: &RunManifest, b: &RunManifest) -> bool {
    let strip = |m: &RunManifest| {
        let mut m = m.clone();
        m.selection.shard = None;
        m.cases = 0;
        m
    };
    strip(a) == strip(b)
}

/// Checks every case of a shard against its case manifest: the manifest is there, names the
/// case, holds the record results.json holds, and lists files that are all there, with their
/// sizes and checksums.
fn check_cases(dir: &Path, cases: &[CaseRecord]) -> Result<Shard, CommandError> {
    let journal = journal::read(dir)
        .map_err(|e| CommandError::Input(format!("merge: {}: {e}", dir.display())))?;
    let mut manifests = Vec::with_capacity(cases.len());
    for c in cases {
        let bad = |why: String| {
            CommandError::Input(format!("merge: {}: case {}: {why}", dir.display(), c.id))
        };
        let (m, found) = outdir::complete_case(dir, c.index, &c.id, &journal).map_err(bad)?;
        let record = serde_json::to_value(c).map_err(|e| bad(e.to_string()))?;
        if m.record != record {
            let manifest = match found {
                ManifestIn::Folder => case_manifest_path(dir, &c.id).display().to_string(),
                ManifestIn::Journal => format!("line in {JOURNAL}"),
            };
            return Err(bad(format!(
                "its {manifest} and results.json hold different records"
            )));
        }
        manifests.push((m, found));
    }
    Ok(Shard {
        dir: dir.to_path_buf(),
        cases: manifests,
    })
}

/// Exactly the cases 0..total_cases, each once: a missing or doubled shard is an error, not a
/// silently smaller campaign.
fn check_coverage(m: &Results) -> Result<(), CommandError> {
    let indices: Vec<usize> = m.cases.iter().map(|c| c.index).collect();
    let expected: Vec<usize> = (0..m.total_cases).collect();
    if indices == expected {
        return Ok(());
    }
    let missing: Vec<usize> = expected
        .iter()
        .filter(|i| !indices.contains(i))
        .copied()
        .collect();
    Err(CommandError::Input(format!(
        "merge: the shards hold {} case(s) for a campaign of {}{}{}",
        indices.len(),
        m.total_cases,
        if missing.is_empty() {
            String::new()
        } else {
            format!("; missing case indices {missing:?}")
        },
        if indices.windows(2).any(|w| w[0] == w[1]) {
            "; some cases appear twice"
        } else {
            ""
        }
    )))
}

/// Copies the files the case manifests of `shard` list, and the manifests, into `out`; warns
/// of the files under its `cases/` and uncertainty folders that no manifest lists.
fn copy_cases(shard: &Shard, out: &Path) -> Result<(), CommandError> {
    let mut listed = BTreeSet::new();
    for (m, found) in &shard.cases {
        let manifest = format!("cases/{}/{MANIFEST}", m.id);
        let own = (*found == ManifestIn::Folder).then_some(manifest.as_str());
        for rel in m.files.iter().map(|f| f.path.as_str()).chain(own) {
            copy_file(&shard.dir, out, rel)?;
            listed.insert(rel.to_string());
        }
    }
    let mut present = Vec::new();
    for top in ["cases", crate::campaign::uncertainty::record::FOLDER] {
        files_under(&shard.dir, top, &mut present);
    }
    for rel in present.iter().filter(|r| !listed.contains(*r)) {
        let name = rel.rsplit('/').next().unwrap_or(rel);
        if !is_debris(name) {
            eprintln!(
                "warning: {}: no case manifest lists this file; not merged",
                shard.dir.join(rel).display()
            );
        }
    }
    Ok(())
}

/// The files under `root/rel`, at any depth, as `/`-separated paths relative to `root`.
fn files_under(root: &Path, rel: &str, into: &mut Vec<String>) {
    let Ok(list) = std::fs::read_dir(root.join(rel)) else {
        return;
    };
    for e in list.flatten() {
        let child = format!("{rel}/{}", e.file_name().to_string_lossy());
        if e.path().is_dir() {
            files_under(root, &child, into);
        } else {
            into.push(child);
        }
    }
}

/// Copies `from/rel` to `to/rel`, creating its folders.
fn copy_file(from: &Path, to: &Path, rel: &str) -> Result<(), CommandError> {
    let (src, dst) = (from.join(rel), to.join(rel));
    let io = |path: &Path, action: &str, source| {
        CommandError::Output(OutputError::io(path, action, source))
    };
    if let Some(dir) = dst.parent() {
        std::fs::create_dir_all(dir).map_err(|e| io(dir, "create the folder", e))?;
    }
    std::fs::copy(&src, &dst).map_err(|e| io(&dst, &format!("copy {} here", src.display()), e))?;
    Ok(())
}

/// Merges the shards' envelope.json into `out` (nothing when no shard has one).
fn merge_envelopes(out: &Path, shards: &[PathBuf]) -> Result<(), CommandError> {
    let mut parts = Vec::new();
    for dir in shards {
        match EnvelopeFile::read(dir) {
            Ok(Some(f)) => parts.push(f),
            Ok(None) => {}
            Err(e) => return Err(CommandError::Input(e.to_string())),
        }
    }
    if parts.is_empty() {
        return outdir::remove_stale_envelope(out).map_err(CommandError::Output);
    }
    if parts.len() != shards.len() {
        return Err(CommandError::Input(format!(
            "merge: {} of {} shard folders have no {}",
            shards.len() - parts.len(),
            shards.len(),
            envelope::file::FILE
        )));
    }
    let merged = envelope::file::merge(parts).map_err(|e| CommandError::Input(e.to_string()))?;
    merged.write(out)?;
    Ok(())
}
