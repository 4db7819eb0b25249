//! `subsim run CAMPAIGN.yaml` and `subsim merge`: validate the whole campaign, run its cases in
//! parallel, judge the requirements, write results.json, timings.json, junit.xml and the case
//! folders, and print a summary.

use std::io::{IsTerminal, Write};
use std::path::{Path, PathBuf};
use std::time::Instant;

use super::CommandError;
use crate::campaign::envelope;
use crate::campaign::envelope::file::{EnvelopeFile, SpeedEnvelope};
use crate::campaign::envelope::run::{SearchRef, run_searches, searches};
use crate::campaign::files::{CaseFiles, RunFiles, write_all};
use crate::campaign::plan::{Campaign, Case, DEFAULT_MAX_CASES, PlanLimits, load_campaign_within};
use crate::campaign::record::{CaseRecord, Totals, people};
use crate::campaign::results::{Results, Timings};
use crate::campaign::runner::{CaseResult, run_cases_in_order};
use crate::campaign::spec::TraceMode;
use crate::output::OutputError;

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

/// Parses `K/N`.
pub fn parse_shard(s: &str) -> Result<(usize, usize), CommandError> {
    let bad = || {
        CommandError::Input(format!(
            "--shard {s}: expected K/N with 0 <= K < N, e.g. 0/4"
        ))
    };
    let (k, n) = s.split_once('/').ok_or_else(bad)?;
    let (k, n): (usize, usize) = (
        k.trim().parse().map_err(|_| bad())?,
        n.trim().parse().map_err(|_| bad())?,
    );
    if n == 0 || k >= n {
        return Err(bad());
    }
    Ok((k, n))
}

/// The cases selected by filter and shard, in campaign order.
pub fn select<'c>(
    campaign: &'c Campaign,
    filter: Option<&str>,
    shard: Option<(usize, usize)>,
) -> Vec<&'c Case> {
    campaign
        .cases
        .iter()
        .filter(|c| filter.is_none_or(|f| matches(f, &c.id)))
        .filter(|c| shard.is_none_or(|(k, n)| c.index % n == k))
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
    std::fs::create_dir_all(&out).map_err(|source| {
        CommandError::Output(OutputError::Io {
            path: out.clone(),
            action: "create the output folder".into(),
            source,
        })
    })?;
    let jobs = threads(opts.jobs);
    let terminal = std::io::stderr().is_terminal();
    let progress = |k: usize, n: usize, r: &CaseResult| {
        let r = &r.record;
        let mut e = std::io::stderr().lock();
        if terminal {
            let _ = write!(e, "\r[{k}/{n}] {:<60}", truncate(&r.id, 60));
            if k == n {
                let _ = writeln!(e);
            }
        } else {
            let _ = writeln!(
                e,
                "[{k}/{n}] {}: {} ({})",
                r.id,
                r.status(),
                r.outcome.describe()
            );
        }
    };
    // The cases' records, test cases and timings stream to spill files in the output folder
    // as the cases finish (in case order); only the totals stay in memory.
    let mut files = RunFiles::new(&out, &campaign.name, &manoeuvre_names(&campaign))?;
    let mut failed: Option<OutputError> = None;
    run_cases_in_order(
        &campaign,
        &cases,
        &out,
        jobs,
        &progress,
        &|r| CaseFiles::of(&r),
        &mut |c| {
            if failed.is_none()
                && let Err(e) = c.and_then(|c| files.push(&c))
            {
                failed = Some(e);
            }
        },
    );
    if let Some(e) = failed {
        return Err(e.into());
    }
    let shard_text = shard.map(|(k, n)| format!("{k}/{n}"));
    // The envelope searches, after the cases, on the same threads.
    let envelope = if campaign.envelopes.is_empty() {
        remove_stale_envelope(&out)?;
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
    files.write_results(&Results::head(&campaign, shard_text, totals))?;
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
    drop(chosen);
    drop(all_searches);
    drop(campaign);
    // Report (src/report): rendered from the files just written, not from `results`.
    let report_opts = crate::report::ReportOptions {
        baseline: opts.baseline.clone(),
        ..Default::default()
    };
    let t_report = Instant::now();
    let (report, rendered) = crate::report::write_report(&out, &report_opts)?;
    // timings.json again, now with the report's time and the whole run's.
    timings.report_s = t_report.elapsed().as_secs_f64();
    timings.wall_s = t0.elapsed().as_secs_f64();
    files.write_timings(&timings)?;
    for n in &rendered.notes {
        eprintln!("note: {n}");
    }
    eprintln!("report: {}", report.display());
    Ok(RunReport {
        exit_code: totals.exit_code(),
        out,
    })
}

/// `--sample K` needs every selected case to have an uncertainty design with more than K
/// samples.
fn check_sample(campaign: &Campaign, cases: &[&Case], k: usize) -> Result<(), CommandError> {
    for c in cases {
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

fn print_list(campaign: &Campaign, cases: &[&Case]) {
    let mut out = std::io::stdout().lock();
    let _ = writeln!(
        out,
        "{}: {} of {} cases (vessel {})",
        campaign.name,
        cases.len(),
        campaign.cases.len(),
        campaign.vessel.vessel.data.name
    );
    for c in cases {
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

/// Removes an envelope.json an earlier run left, so that the report never shows an envelope
/// the campaign no longer has.
fn remove_stale_envelope(out: &Path) -> Result<(), OutputError> {
    let path = out.join(envelope::file::FILE);
    match std::fs::remove_file(&path) {
        Err(e) if e.kind() != std::io::ErrorKind::NotFound => Err(OutputError::io(
            &path,
            "remove the previous run's envelope",
            e,
        )),
        _ => Ok(()),
    }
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
        return remove_stale_envelope(out).map_err(CommandError::Output);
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
        let mut e = std::io::stderr().lock();
        files.copy_summary(&mut e)?;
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

/// Runs `subsim merge --out DIR SHARD_DIR...`.
pub fn merge(out: &Path, shards: &[PathBuf]) -> Result<u8, CommandError> {
    if shards.is_empty() {
        return Err(CommandError::Input(
            "merge: give at least one shard folder".into(),
        ));
    }
    let mut merged: Option<Results> = None;
    let mut timings = Timings::default();
    let out_abs = std::fs::canonicalize(out).ok();
    for dir in shards {
        if out_abs.is_some() && std::fs::canonicalize(dir).ok() == out_abs {
            return Err(CommandError::Input(format!(
                "merge: --out {} is one of the shard folders",
                out.display()
            )));
        }
        let r = Results::read(&dir.join("results.json"))
            .map_err(|e| CommandError::Input(e.to_string()))?;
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
        let t: Timings = std::fs::read_to_string(dir.join("timings.json"))
            .ok()
            .and_then(|s| serde_json::from_str(&s).ok())
            .unwrap_or_default();
        timings.wall_s = timings.wall_s.max(t.wall_s);
        timings.jobs += t.jobs;
        timings.cases.extend(t.cases);
        copy_cases(&dir.join("cases"), &out.join("cases"))?;
        copy_files(
            &dir.join(crate::campaign::uncertainty::record::FOLDER),
            &out.join(crate::campaign::uncertainty::record::FOLDER),
        )?;
        match &mut merged {
            None => merged = Some(r),
            Some(m) => m.cases.extend(r.cases),
        }
    }
    let Some(mut m) = merged else {
        return Err(CommandError::Input(
            "merge: give at least one shard folder".into(),
        ));
    };
    m.cases.sort_by_key(|c: &CaseRecord| c.index);
    // Exactly the cases 0..total_cases, each once: a missing or doubled shard is an error, not a
    // silently smaller campaign.
    let indices: Vec<usize> = m.cases.iter().map(|c| c.index).collect();
    let expected: Vec<usize> = (0..m.total_cases).collect();
    if indices != expected {
        let missing: Vec<usize> = expected
            .iter()
            .filter(|i| !indices.contains(i))
            .copied()
            .collect();
        return Err(CommandError::Input(format!(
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
        )));
    }
    m.shard = None;
    m.retotal();
    std::fs::create_dir_all(out).map_err(|source| {
        CommandError::Output(OutputError::Io {
            path: out.to_path_buf(),
            action: "create the output folder".into(),
            source,
        })
    })?;
    write_all(out, &m, &timings)?;
    merge_envelopes(out, shards)?;
    eprintln!(
        "merged {} shard(s): {} of {} cases -> {}",
        shards.len(),
        m.cases.len(),
        m.total_cases,
        out.display()
    );
    Ok(m.totals.exit_code())
}

/// Copies the files of folder `from` (if it exists) into `to`.
fn copy_files(from: &Path, to: &Path) -> Result<(), CommandError> {
    let Ok(entries) = std::fs::read_dir(from) else {
        return Ok(());
    };
    let io = |path: &Path, source| {
        CommandError::Output(OutputError::Io {
            path: path.to_path_buf(),
            action: "cannot copy".into(),
            source,
        })
    };
    std::fs::create_dir_all(to).map_err(|s| io(to, s))?;
    for e in entries {
        let e = e.map_err(|s| io(from, s))?;
        std::fs::copy(e.path(), to.join(e.file_name())).map_err(|s| io(&e.path(), s))?;
    }
    Ok(())
}

fn copy_cases(from: &Path, to: &Path) -> Result<(), CommandError> {
    let Ok(entries) = std::fs::read_dir(from) else {
        return Ok(());
    };
    let io = |path: &Path, source| {
        CommandError::Output(OutputError::Io {
            path: path.to_path_buf(),
            action: "copy".into(),
            source,
        })
    };
    for e in entries {
        let e = e.map_err(|s| io(from, s))?;
        let target = to.join(e.file_name());
        std::fs::create_dir_all(&target).map_err(|s| io(&target, s))?;
        for f in std::fs::read_dir(e.path()).map_err(|s| io(&e.path(), s))? {
            let f = f.map_err(|s| io(&e.path(), s))?;
            if f.path().is_dir() {
                // the kept traces of an uncertainty case's samples: samples/<i>/
                copy_cases(&f.path(), &target.join(f.file_name()))?;
            } else {
                std::fs::copy(f.path(), target.join(f.file_name()))
                    .map_err(|s| io(&f.path(), s))?;
            }
        }
    }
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
