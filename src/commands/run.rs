//! `subsim run CAMPAIGN.yaml`: validate the whole campaign, take the output folder
//! ([`super::outdir`]), run its cases in parallel (with `--resume`, only those not complete),
//! judge the requirements, write the case folders with their manifests, junit.xml,
//! timings.json, report.html and, last, results.json, and print a summary. `subsim merge` is
//! in [`super::merge`].

use std::collections::{BTreeMap, BTreeSet};
use std::io::{IsTerminal, Write};
use std::path::{Path, PathBuf};
use std::time::Instant;

use sha2::{Digest, Sha256};

use super::outdir::ManifestIn;
use super::{CommandError, outdir};
use crate::campaign::envelope;
use crate::campaign::envelope::file::{EnvelopeFile, SpeedEnvelope};
use crate::campaign::envelope::run::{SearchRef, run_searches, searches};
use crate::campaign::files::{CaseFiles, RunFiles, canonical};
use crate::campaign::plan::{Campaign, DEFAULT_MAX_CASES, PlanLimits, load_campaign_within};
use crate::campaign::record::{CaseRecord, Totals, people};
use crate::campaign::results::{CaseTiming, Results, Timings};
use crate::campaign::runner::{CaseResult, run_cases_in_order};
use crate::campaign::spec::TraceMode;
use crate::output::journal::{self, Journal};
use crate::output::manifest::{
    CASE_FORMAT, CaseManifest, InputFile, MANIFEST, ManifestFile, RUN_FORMAT, RunManifest,
    Selection, case_manifest_path,
};
use crate::output::{OutputError, write_json_atomic};

/// Options of `subsim run`.
#[derive(Debug, Clone)]
pub struct RunOptions {
    pub campaign: PathBuf,
    /// Output folder (default `out/<campaign file stem>`).
    pub out: Option<PathBuf>,
    /// Worker threads (default: all cores).
    pub jobs: Option<usize>,
    /// Only cases whose id matches (`*` and `?` wildcards; without them, a substring).
    pub filter: Option<String>,
    /// Print the resolved cases and stop.
    pub list: bool,
    /// `K/N`: run the cases whose index i has i mod N = K.
    pub shard: Option<String>,
    /// A previous run's output folder for the report's design-iteration section.
    pub baseline: Option<PathBuf>,
    /// Which cases write their traces (overrides the campaign's `traces:`).
    pub traces: Option<TraceMode>,
    /// `--sample K`: run sample K of the uncertainty design alone, with its trace.
    pub sample: Option<usize>,
    /// Most cases the campaign may have (default [`DEFAULT_MAX_CASES`]).
    pub max_cases: Option<u64>,
    /// Wall-clock limit of each case [s] (none by default; not deterministic when it fires).
    pub case_timeout_s: Option<f64>,
    /// Continue the run in `out` (same campaign, inputs and selection): run only the cases
    /// without a complete case manifest.
    pub resume: bool,
}

/// What `subsim run` returns: the exit code and the printed summary.
#[derive(Debug)]
pub struct RunReport {
    pub exit_code: u8,
    pub out: PathBuf,
}

/// `*`/`?` glob match, or substring match when the pattern has no wildcard.
///
/// The glob is matched with two cursors and one backtrack point, the position just after the
/// last `*` seen: a mismatch retries from there with the star taking one more character. Each
/// step advances the id cursor or the backtrack point, so the work is at most
/// (pattern length + 1) x (id length + 1) steps, whatever the number of stars.
pub fn matches(pattern: &str, id: &str) -> bool {
    if !pattern.contains(['*', '?']) {
        return id.contains(pattern);
    }
    let p: Vec<char> = pattern.chars().collect();
    let s: Vec<char> = id.chars().collect();
    let (mut pi, mut si) = (0, 0);
    // (pattern index just after the last `*`, id index that star's match ends at)
    let mut star: Option<(usize, usize)> = None;
    while si < s.len() {
        match p.get(pi) {
            Some('*') => {
                pi += 1;
                star = Some((pi, si));
            }
            Some(&c) if c == '?' || c == s[si] => {
                pi += 1;
                si += 1;
            }
            _ => match star {
                Some((after, end)) => {
                    pi = after;
                    si = end + 1;
                    star = Some((after, end + 1));
                }
                None => return false,
            },
        }
    }
    p[pi..].iter().all(|&c| c == '*')
}

pub use super::shard::parse_shard;

/// The indices of the cases selected by filter and shard, in campaign order. Only a filter
/// needs the cases' ids, so only then is each case resolved.
pub fn select(
    campaign: &Campaign,
    filter: Option<&str>,
    shard: Option<(usize, usize)>,
) -> Vec<usize> {
    (0..campaign.case_count())
        .filter(|&i| shard.is_none_or(|(k, n)| i % n == k))
        .filter(|&i| filter.is_none_or(|f| matches(f, &campaign.case(i).id)))
        .collect()
}

/// Runs `subsim run`.
pub fn run_campaign(opts: &RunOptions) -> Result<RunReport, CommandError> {
    let t0 = Instant::now();
    let shard = opts.shard.as_deref().map(parse_shard).transpose()?;
    if opts.jobs == Some(0) {
        return Err(CommandError::Input("--jobs: expected at least 1".into()));
    }
    if opts.max_cases == Some(0) {
        return Err(CommandError::Input(
            "--max-cases: expected at least 1".into(),
        ));
    }
    if let Some(s) = opts.case_timeout_s
        && !(s > 0.0 && s < 1e9)
    {
        return Err(CommandError::Input(format!(
            "--case-timeout-s: expected a number of seconds > 0, found {s}"
        )));
    }
    let limits = PlanLimits {
        max_cases: opts.max_cases.unwrap_or(DEFAULT_MAX_CASES),
        case_timeout_s: opts.case_timeout_s,
    };
    let mut campaign = load_campaign_within(&opts.campaign, &limits)
        .map_err(|e| CommandError::Input(e.to_string()))?;
    if let Some(traces) = opts.traces {
        campaign.traces = traces;
    }
    for w in &campaign.vessel.warnings {
        eprintln!("warning: {w}");
    }
    campaign.sample = opts.sample;
    let cases = select(&campaign, opts.filter.as_deref(), shard);
    if let Some(k) = opts.sample {
        check_sample(&campaign, &cases, k)?;
    }
    let all_searches = searches(&campaign);
    let chosen = if opts.sample.is_some() {
        Vec::new()
    } else {
        select_searches(&all_searches, opts.filter.as_deref(), shard)
    };
    if cases.is_empty() && chosen.is_empty() && !(shard.is_some() && opts.filter.is_none()) {
        return Err(CommandError::Input(format!(
            "{}: no case selected{}",
            opts.campaign.display(),
            opts.filter
                .as_deref()
                .map(|f| format!(" by --filter {f}"))
                .unwrap_or_default()
        )));
    }
    // Report (src/report): a bad baseline is bad input, found before any case runs.
    if let Some(old) = &opts.baseline {
        crate::report::read_results(old)?;
    }
    let out = opts.out.clone().unwrap_or_else(|| {
        let stem = opts
            .campaign
            .file_stem()
            .map_or("campaign".into(), |s| s.to_string_lossy().into_owned());
        match opts.sample {
            Some(k) => PathBuf::from("out").join(format!("{stem}-sample-{k}")),
            None => PathBuf::from("out").join(stem),
        }
    });
    if opts.list {
        print_list(&campaign, &cases);
        for s in &chosen {
            println!(
                "envelope  {} ({} over {:?} {})",
                s.id(),
                s.plan.search_text,
                [s.plan.range.lo, s.plan.range.hi],
                s.plan.unit
            );
        }
        return Ok(RunReport { exit_code: 0, out });
    }
    let shard_text = shard.map(|(k, n)| format!("{k}/{n}"));
    let manifest = run_manifest(
        &campaign,
        opts.filter.clone(),
        shard_text.clone(),
        cases.len(),
    );
    if let Some(old) = &opts.baseline
        && std::fs::canonicalize(old).ok() == std::fs::canonicalize(&out).ok()
    {
        return Err(CommandError::Input(format!(
            "--baseline {}: the run's own output folder, which the run empties first; copy it \
             elsewhere and give that",
            old.display()
        )));
    }
    let resuming = outdir::take(&out, &manifest, opts.resume, "run")?;
    // With --resume, the complete cases are taken from their manifests; the others run.
    let (mut reused, todo, mut journal) = if resuming {
        resumable(&out, &campaign, &cases)?
    } else {
        (BTreeMap::new(), cases.clone(), Journal::create(&out))
    };
    if resuming {
        eprintln!(
            "resume: {} of {} case(s) complete in {}; running {}",
            reused.len(),
            cases.len(),
            out.display(),
            todo.len()
        );
    }
    let jobs = threads(opts.jobs);
    let terminal = std::io::stderr().is_terminal();
    let progress = |k: usize, n: usize, r: &CaseResult| {
        let r = &r.record;
        // One write per line: stderr is unbuffered, and a formatted line written piece by
        // piece costs a system call per piece (11 per case).
        let line = if terminal {
            let end = if k == n { "\n" } else { "" };
            format!("\r[{k}/{n}] {:<60}{end}", truncate(&r.id, 60))
        } else {
            format!(
                "[{k}/{n}] {}: {} ({})\n",
                r.id,
                r.status(),
                r.outcome.describe()
            )
        };
        let _ = std::io::stderr().lock().write_all(line.as_bytes());
    };
    // The cases' records, test cases and timings stream to spill files in the output folder
    // as the cases finish (in case order); only the totals stay in memory.
    let mut files = RunFiles::new(&out, &campaign.name, &manoeuvre_names(&campaign))?;
    let mut failed: Option<CommandError> = None;
    let finish_case = |r: CaseResult| -> Result<Finished, CommandError> {
        if let Some(why) = &r.output_failure {
            return Err(CommandError::OutputFailed(why.clone()));
        }
        let value = canonical(&r.record)?;
        let parts = CaseFiles::of(&r, &value)?;
        let line = keep_case_manifest(&out, &r, value)?;
        Ok((r.record.index, parts, line))
    };
    run_cases_in_order(
        &campaign,
        &todo,
        &out,
        jobs,
        &progress,
        &finish_case,
        &mut |c| {
            if failed.is_none()
                && let Err(e) = c.and_then(|(index, parts, line)| {
                    if let Some(line) = line {
                        journal.append_line(&line)?;
                    }
                    push_reused(&mut files, &mut reused, Some(index))?;
                    Ok(files.push(&parts)?)
                })
            {
                failed = Some(e);
            }
        },
    );
    if let Some(e) = failed {
        return Err(e);
    }
    push_reused(&mut files, &mut reused, None)?;
    // The envelope searches, after the cases, on the same threads.
    let envelope = if campaign.envelopes.is_empty() {
        outdir::remove_stale_envelope(&out)?;
        None
    } else {
        let progress = |k: usize, n: usize, s: &SearchRef, e: &SpeedEnvelope| {
            eprintln!("[envelope {k}/{n}] {}: {} run(s)", s.id(), e.runs);
        };
        let found = run_searches(&campaign, &chosen, jobs, &progress);
        let file = EnvelopeFile::new(&campaign, shard_text.clone(), found);
        file.write(&out)?;
        Some(file)
    };
    let totals = files.totals();
    // results.json is complete under its temporary name; it takes its name last, once every
    // other output of the run is written.
    let results = files.write_results(&Results::head(&campaign, shard_text, totals))?;
    let mut timings = Timings {
        wall_s: t0.elapsed().as_secs_f64(),
        jobs,
        report_s: 0.0,
        cases: Vec::new(),
    };
    files.write_timings(&timings)?;
    print_summary(&mut files, &totals, timings.wall_s, &out)?;
    if let Some(file) = &envelope {
        print_envelope(file, &out);
    }
    // The report needs the output folder only: the plan is not kept beside it.
    drop(cases);
    drop(todo);
    drop(chosen);
    drop(all_searches);
    drop(campaign);
    // Report (src/report): rendered from the files just written, not from `results`.
    let report_opts = crate::report::ReportOptions {
        baseline: opts.baseline.clone(),
        results_file: Some(results.path().to_path_buf()),
        ..Default::default()
    };
    let t_report = Instant::now();
    let (report, rendered) = crate::report::write_report(&out, &report_opts)?;
    // timings.json again, now with the report's time and the whole run's.
    timings.report_s = t_report.elapsed().as_secs_f64();
    timings.wall_s = t0.elapsed().as_secs_f64();
    files.write_timings(&timings)?;
    drop(files);
    results.commit()?;
    for n in &rendered.notes {
        eprintln!("note: {n}");
    }
    for c in &rendered.changes {
        eprintln!("{c}");
    }
    eprintln!("report: {}", report.display());
    Ok(RunReport {
        exit_code: totals.exit_code(),
        out,
    })
}

/// A case taken from its manifest by `--resume`: its parts of the run's files and its timing.
type Reused = (CaseFiles, Option<CaseTiming>);

/// What `--resume` takes over: the complete cases by index, the cases to run, and the case
/// journal to append to.
type Resumed = (BTreeMap<usize, Reused>, Vec<usize>, Journal);

/// A finished case on its way to the run's files: its index, its parts of them, and its line
/// of the case journal when it wrote no file.
type Finished = (usize, CaseFiles, Option<Vec<u8>>);

/// With `--resume`: the complete cases of `cases` in `out` (by index), the cases to run again,
/// whose folders are removed (case folders of no selected case go too), and the case journal,
/// rewritten with the complete cases it held.
fn resumable(out: &Path, campaign: &Campaign, cases: &[usize]) -> Result<Resumed, CommandError> {
    let ids: BTreeSet<String> = cases.iter().map(|&i| campaign.case(i).id).collect();
    if let Ok(list) = std::fs::read_dir(out.join("cases")) {
        for e in list.flatten() {
            if !ids.contains(e.file_name().to_string_lossy().as_ref()) {
                outdir::remove(&e.path())?;
            }
        }
    }
    let journal = journal::read(out).map_err(CommandError::Input)?;
    let mut journalled = Vec::new();
    let mut reused = BTreeMap::new();
    let mut todo = Vec::new();
    for c in cases.iter().map(|&i| campaign.case(i)) {
        let taken = outdir::complete_case(out, c.index, &c.id, &journal).and_then(|(m, found)| {
            let record: CaseRecord = serde_json::from_value(m.record.clone())
                .map_err(|e| format!("the record in its manifest: {e}"))?;
            let timing = m
                .timing
                .clone()
                .and_then(|t| serde_json::from_value(t).ok());
            let parts = CaseFiles::of_record(&record).map_err(|e| e.to_string())?;
            if found == ManifestIn::Journal {
                journalled.push(m);
            }
            Ok((parts, timing))
        });
        match taken {
            Ok(r) => {
                reused.insert(c.index, r);
            }
            Err(why) => {
                if out.join("cases").join(&c.id).exists() || journal.contains_key(&c.id) {
                    eprintln!("resume: case {} runs again: {why}", c.id);
                }
                outdir::remove(&out.join("cases").join(&c.id))?;
                todo.push(c.index);
            }
        }
    }
    let journal = Journal::resume(out, &journalled)?;
    Ok((reused, todo, journal))
}

/// Adds the reused cases before case index `before` (all with `None`) to the run's files.
fn push_reused(
    files: &mut RunFiles,
    reused: &mut BTreeMap<usize, Reused>,
    before: Option<usize>,
) -> Result<(), CommandError> {
    while let Some(entry) = reused.first_entry() {
        if before.is_some_and(|b| *entry.key() >= b) {
            break;
        }
        let (parts, timing) = entry.remove();
        files.push(&parts)?;
        if let Some(t) = &timing {
            files.push_timing(t)?;
        }
    }
    Ok(())
}

/// Keeps the manifest of a finished case: the files it wrote with their sizes and checksums
/// (computed as they were written), its record and its timing. A case that wrote files gets
/// `cases/<id>/manifest.json` beside them; one that wrote none gets a line of the case journal
/// instead (returned, to be appended in case order), which spares it a folder and a rename.
fn keep_case_manifest(
    out: &Path,
    r: &CaseResult,
    record: serde_json::Value,
) -> Result<Option<Vec<u8>>, CommandError> {
    let json = |e| {
        CommandError::Output(OutputError::Json {
            path: PathBuf::from(MANIFEST),
            source: e,
        })
    };
    let timing = CaseTiming::of(r);
    let m = CaseManifest {
        format: CASE_FORMAT.into(),
        index: r.record.index,
        id: r.record.id.clone(),
        files: r
            .files
            .iter()
            .map(|(path, sum)| ManifestFile::new(path, *sum))
            .collect(),
        record,
        timing: Some(serde_json::to_value(&timing).map_err(json)?),
    };
    if m.files.is_empty() {
        return Ok(Some(journal::line(&m).map_err(json)?));
    }
    let path = case_manifest_path(out, &r.record.id);
    if let Some(dir) = path.parent() {
        std::fs::create_dir_all(dir)
            .map_err(|e| OutputError::io(dir, "create the case folder", e))?;
    }
    write_json_atomic(&path, &m)?;
    Ok(None)
}

/// The run manifest of a run of `cases` cases of `campaign` (its input files hashed).
fn run_manifest(
    campaign: &Campaign,
    filter: Option<String>,
    shard: Option<String>,
    cases: usize,
) -> RunManifest {
    let mut inputs = vec![
        InputFile {
            role: "campaign".into(),
            file: campaign.file.display().to_string(),
            sha256: campaign.sha256.clone(),
        },
        InputFile {
            role: "vessel".into(),
            file: campaign.vessel_file.display().to_string(),
            sha256: campaign.vessel.sha256.clone(),
        },
    ];
    let references: BTreeSet<&str> = campaign
        .manoeuvres
        .iter()
        .filter_map(|m| m.reference.as_ref().map(|r| r.file.as_str()))
        .collect();
    for file in references {
        let sha256 = std::fs::read(file)
            .map(|bytes| hex(&Sha256::digest(&bytes)))
            .unwrap_or_else(|e| format!("unreadable: {e}"));
        inputs.push(InputFile {
            role: "reference".into(),
            file: file.to_string(),
            sha256,
        });
    }
    RunManifest {
        format: RUN_FORMAT.into(),
        subsim_version: env!("CARGO_PKG_VERSION").into(),
        campaign: campaign.name.clone(),
        campaign_file: campaign.file.display().to_string(),
        inputs,
        selection: Selection {
            filter,
            shard,
            traces: match campaign.traces {
                TraceMode::All => "all",
                TraceMode::Failed => "failed",
                TraceMode::None => "none",
            }
            .into(),
            sample: campaign.sample,
        },
        cases,
    }
}

fn hex(bytes: &[u8]) -> String {
    bytes.iter().map(|b| format!("{b:02x}")).collect()
}

/// `--sample K` needs every selected case to have an uncertainty design with more than K
/// samples.
fn check_sample(campaign: &Campaign, cases: &[usize], k: usize) -> Result<(), CommandError> {
    for c in cases.iter().map(|&i| campaign.case(i)) {
        match &campaign.manoeuvres[c.manoeuvre].uncertainty {
            None => {
                return Err(CommandError::Input(format!(
                    "--sample {k}: case {} has no uncertainty block (select cases with --filter)",
                    c.id
                )));
            }
            Some(u) if k >= u.samples => {
                return Err(CommandError::Input(format!(
                    "--sample {k}: case {} has samples 0 to {}",
                    c.id,
                    u.samples - 1
                )));
            }
            Some(_) => {}
        }
    }
    Ok(())
}

/// The worker threads of a run: `--jobs`, at most the threads the machine runs at once (its
/// available parallelism, which counts CPU quotas); more would only share the same cores, and
/// 10,000 threads took 250 times longer than 2. A larger `--jobs` is clamped, with a warning.
/// Without `--jobs`, the available parallelism.
fn threads(jobs: Option<usize>) -> usize {
    let available = std::thread::available_parallelism().map_or(1, |n| n.get());
    match jobs {
        Some(j) if j > available => {
            eprintln!(
                "warning: --jobs {j}: more than the {available} thread(s) this machine runs at once; using {available}"
            );
            available
        }
        Some(j) => j,
        None => available,
    }
}

fn truncate(s: &str, n: usize) -> &str {
    match s.char_indices().nth(n) {
        Some((i, _)) => &s[..i],
        None => s,
    }
}

fn print_list(campaign: &Campaign, cases: &[usize]) {
    let mut out = std::io::stdout().lock();
    let _ = writeln!(
        out,
        "{}: {} of {} cases (vessel {})",
        campaign.name,
        cases.len(),
        campaign.case_count(),
        campaign.vessel.vessel.data.name
    );
    for c in cases.iter().map(|&i| campaign.case(i)) {
        let m = &campaign.manoeuvres[c.manoeuvre];
        let params = serde_json::Value::Object(c.params.clone());
        let _ = writeln!(
            out,
            "{:>4}  {}  {} {}  duration {} s, {} requirement(s)",
            c.index,
            c.id,
            m.kind,
            params,
            c.duration_s,
            m.requirements.len()
        );
    }
}

/// The envelope searches selected by filter (on their ids) and shard (on their numbers).
pub fn select_searches<'c>(
    all: &[SearchRef<'c>],
    filter: Option<&str>,
    shard: Option<(usize, usize)>,
) -> Vec<SearchRef<'c>> {
    all.iter()
        .filter(|s| filter.is_none_or(|f| matches(f, &s.id())))
        .filter(|s| shard.is_none_or(|(k, n)| s.index % n == k))
        .copied()
        .collect()
}

/// One line per speed: the safe bands, the boundaries, and the runs against the grid.
fn print_envelope(file: &EnvelopeFile, out: &Path) {
    for m in &file.manoeuvres {
        for s in &m.speeds {
            let bands = if s.bands.is_empty() {
                "no safe value".to_string()
            } else {
                s.bands
                    .iter()
                    .map(|b| format!("{}..{} {}", people(b.from), people(b.to), m.unit))
                    .collect::<Vec<_>>()
                    .join(", ")
            };
            eprintln!(
                "envelope {} at {} kn: {} safe {bands}; {} run(s) against a grid of {} ({:.0} %)",
                m.name,
                people(s.speed_kn),
                m.search,
                s.runs,
                s.grid_runs,
                100.0 * s.run_ratio
            );
        }
    }
    eprintln!(
        "envelope: {} run(s) against grids of {}: {}",
        file.runs,
        file.grid_runs,
        out.join(envelope::file::FILE).display()
    );
}

/// The manoeuvre names in campaign order (the suites of junit.xml).
fn manoeuvre_names(campaign: &Campaign) -> Vec<String> {
    campaign.manoeuvres.iter().map(|m| m.name.clone()).collect()
}

/// Prints the cases that did not pass (with their failed criteria), then the totals table.
fn print_summary(
    files: &mut RunFiles,
    t: &Totals,
    wall_s: f64,
    out: &Path,
) -> Result<(), OutputError> {
    {
        let mut e = std::io::BufWriter::new(std::io::stderr().lock());
        files.copy_summary(&mut e)?;
        let _ = e.flush();
    }
    eprintln!("+-------+------+------+--------+-----------+");
    eprintln!("| cases | pass | fail | errors | wall time |");
    eprintln!("+-------+------+------+--------+-----------+");
    eprintln!(
        "| {:>5} | {:>4} | {:>4} | {:>6} | {:>7.2} s |",
        t.cases, t.pass, t.fail, t.errors, wall_s
    );
    eprintln!("+-------+------+------+--------+-----------+");
    eprintln!("results: {}", out.join("results.json").display());
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::matches;

    #[test]
    fn glob_matches_stars_question_marks_and_substrings() {
        assert!(matches("turn", "turning-circle-speed_kn=8"));
        assert!(!matches("zig", "turning-circle-speed_kn=8"));
        assert!(matches("turning-*", "turning-circle-speed_kn=8"));
        assert!(matches("*speed_kn=8", "turning-circle-speed_kn=8"));
        assert!(!matches("*speed_kn=1", "turning-circle-speed_kn=12"));
        assert!(matches("*speed_kn=1?", "turning-circle-speed_kn=12"));
        assert!(matches("t*c*e-*=8", "turning-circle-speed_kn=8"));
        assert!(!matches("t*c*e-*=9", "turning-circle-speed_kn=8"));
        assert!(matches("*", ""));
        assert!(!matches("?", ""));
        assert!(matches("a*b*c", "aXbYbZc"));
        assert!(!matches("a*b*c", "aXbYbZ"));
        assert!(matches("**a**", "bab"));
    }

    #[test]
    fn many_stars_against_a_long_id_answer_without_backtracking_blowup() {
        // 30 stars and a final letter that never matches: exponential for a recursive
        // matcher, (31 x 10,001) steps here.
        let pattern = format!("{}x", "*".repeat(30));
        let id = "a".repeat(10_000);
        assert!(!matches(&pattern, &id));
        let id_x = format!("{id}x");
        assert!(matches(&pattern, &id_x));
        let alternating = format!("{}b", "*a".repeat(30));
        assert!(!matches(&alternating, &id));
    }
}
