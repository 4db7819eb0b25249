//! Runs the planned cases on `jobs` threads and hands their results over in case order,
//! whatever the number of threads: every case is computed by one thread from its own inputs
//! only, so the results are bit-identical for any `--jobs`.
//!
//! The threads take the cases in order from one counter, so the cases in flight are neighbours
//! and a finished case waits only for the few before it: [`run_cases_in_order`] holds at most a
//! handful of finished cases, not the whole campaign, which lets the caller stream results.json
//! and junit.xml while the cases run (memory flat in the number of cases).
//!
//! Each case is prepared on its thread when it runs ([`Campaign::prepared`]; validation
//! prepared it before, to check it, and kept nothing), keeps its samples in memory while it runs (the metrics need them), is judged, and
//! then writes `cases/<id>/trace.csv` and `trace.mcap` (atomic files) if the campaign's
//! [`TraceMode`] keeps its trace: deciding after the verdicts costs nothing for `--traces failed`
//! (no temporary trace files to delete), and the write time is measured apart from the physics.
//! What outlives the case is its [`CaseResult`]: the [`CaseRecord`], the wall time and the
//! stage times.

use std::collections::BTreeMap;
use std::path::Path;
use std::sync::Mutex;
use std::sync::atomic::{AtomicUsize, Ordering};
use std::time::Instant;

use serde_json::{Map, Value};

pub use super::case_result::{CaseResult, StageTimes};
use super::evaluate::case_metrics;
use super::plan::{Campaign, Case};
pub use super::record::CaseOutcome;
use super::record::CaseRecord;
use super::reference::{LocalisationReport, ReferencePlan, reference_samples};
use super::requirement::{Severity, Status, Verdict, evaluate, judge_early_end_of};
use super::spec::TraceMode;
use super::uncertainty::plan::UncertaintyPlan;
use super::uncertainty::record::{
    SampleResult, UncertaintyRecord, apply_targets, summarise, write_csv,
};
use crate::compare::{Variant, apply_to_vessel, compare, localise, metric_check};
use crate::dataset::keys::with_values;
use crate::metrics::Metrics;
use crate::output::{CsvTraceWriter, FileSum, McapTraceWriter, OutputError};
use crate::physics::integrator::Counters;
use crate::physics::sample::Sample;
use crate::physics::simulate::Outcome;
use crate::physics::vessel::Vessel;

/// Runs `cases` (indices of a subset of the campaign's cases, e.g. one shard) on `jobs`
/// threads, writing case folders under `out/cases/`, and returns their results in the order of
/// `cases`; `progress` is called once per finished case (any order). Each case is resolved on
/// its thread ([`Campaign::case`]).
pub fn run_cases(
    campaign: &Campaign,
    cases: &[usize],
    out: &Path,
    jobs: usize,
    progress: &(dyn Fn(usize, usize, &CaseResult) + Sync),
) -> Vec<CaseResult> {
    let mut results = Vec::with_capacity(cases.len());
    run_cases_in_order(campaign, cases, out, jobs, progress, &|r| r, &mut |r| {
        results.push(r)
    });
    results
}

/// Runs `cases` like [`run_cases`], but hands each result on instead of collecting them: `map`
/// runs on the case's thread as soon as the case is done (e.g. to serialize its record), and
/// `each` receives what `map` made, once per case, in the order of `cases` (on whichever thread
/// completes the sequence, one call at a time).
pub fn run_cases_in_order<T: Send>(
    campaign: &Campaign,
    cases: &[usize],
    out: &Path,
    jobs: usize,
    progress: &(dyn Fn(usize, usize, &CaseResult) + Sync),
    map: &(dyn Fn(CaseResult) -> T + Sync),
    each: &mut (dyn FnMut(T) + Send),
) {
    struct InOrder<'e, T> {
        next: usize,
        waiting: BTreeMap<usize, T>,
        each: &'e mut (dyn FnMut(T) + Send),
    }
    let total = cases.len();
    let taken = AtomicUsize::new(0);
    let done = AtomicUsize::new(0);
    let order = Mutex::new(InOrder {
        next: 0,
        waiting: BTreeMap::new(),
        each,
    });
    // With uncertainty, the samples of one case share the threads (a case's N runs outweigh
    // its nominal one), and the cases run one after the other.
    let sampled = campaign.sample.is_none() && campaign.has_uncertainty(cases);
    let (outer, inner) = if sampled { (1, jobs.max(1)) } else { (jobs, 1) };
    let work = || {
        loop {
            let i = taken.fetch_add(1, Ordering::SeqCst);
            let Some(&index) = cases.get(i) else { break };
            let r = run_case_with(campaign, &campaign.case(index), Some(out), inner);
            let k = done.fetch_add(1, Ordering::SeqCst) + 1;
            progress(k, total, &r);
            let item = map(r);
            let mut o = order.lock().unwrap_or_else(|e| e.into_inner());
            o.waiting.insert(i, item);
            loop {
                let next = o.next;
                let Some(item) = o.waiting.remove(&next) else {
                    break;
                };
                (o.each)(item);
                o.next += 1;
            }
        }
    };
    on_threads(outer.clamp(1, total.max(1)), &work);
}

/// Runs `work` on `threads` threads (on this one when 1) until every copy returns: each takes
/// its items from a shared counter.
pub(crate) fn on_threads(threads: usize, work: &(dyn Fn() + Sync)) {
    if threads <= 1 {
        work();
    } else {
        std::thread::scope(|s| {
            for _ in 0..threads {
                s.spawn(work);
            }
        });
    }
}

/// Runs one case; never panics on numerics or I/O: failures are outcomes.
pub fn run_case(campaign: &Campaign, case: &Case, out: &Path) -> CaseResult {
    run_case_with(campaign, case, Some(out), 1)
}

/// Runs one case like [`run_case`]; with `out` = `None` it writes nothing (no case folder, no
/// trace, no samples): the runs of an envelope search, judged exactly like the campaign's
/// cases.
pub fn run_case_to(campaign: &Campaign, case: &Case, out: Option<&Path>) -> CaseResult {
    run_case_with(campaign, case, out, 1)
}

/// Runs one case like [`run_case_to`]; with an output folder and an uncertainty block, also
/// its sampled vessels on `sample_threads` threads ([`super::uncertainty`]); with
/// `campaign.sample` = K, the vessel of sample K instead of the nominal one.
pub fn run_case_with(
    campaign: &Campaign,
    case: &Case,
    out: Option<&Path>,
    sample_threads: usize,
) -> CaseResult {
    let t0 = Instant::now();
    let plan = &campaign.manoeuvres[case.manoeuvre];
    let nominal = &campaign.vessel.vessel;
    // `--sample K`: the case runs sample K's vessel, trimmed on its own, nominal autopilot.
    let single = campaign.sample.zip(plan.uncertainty.as_ref());
    let sampled_vessel = single.map(|(k, u)| sample_vessel(nominal, u, k));
    let vessel = match &sampled_vessel {
        Some(Ok(v)) => v,
        _ => nominal,
    };
    let mut result = CaseRecord {
        index: case.index,
        id: case.id.clone(),
        manoeuvre: plan.name.clone(),
        kind: plan.kind.clone(),
        params: case.params.clone(),
        settings: settings(case),
        outcome: CaseOutcome::Error {
            message: String::new(),
        },
        metrics: Metrics::default(),
        bounds: BTreeMap::new(),
        verdicts: Vec::new(),
        counters: Counters::default(),
        trim: None,
        comparison: None,
        localisation: None,
        autopilot: None,
        uncertainty: single.map(|(k, u)| Box::new(UncertaintyRecord::of_sample(u, k))),
    };
    let mut stages = StageTimes::default();
    let done = |record: CaseRecord, stages: StageTimes| CaseResult {
        record,
        wall_s: t0.elapsed().as_secs_f64(),
        stages,
        files: Vec::new(),
        output_failure: None,
    };
    let prepared = match &sampled_vessel {
        None => campaign.prepared(case),
        Some(Ok(v)) => case.spec.prepare_designed(v, nominal, &case.run_settings()),
        Some(Err(e)) => Err(crate::manoeuvre::ManoeuvreError::Settings {
            kind: case.spec.kind(),
            message: e.clone(),
        }),
    };
    let prepared = match prepared {
        Ok(p) => p,
        Err(e) => {
            result.outcome = CaseOutcome::Error {
                message: e.to_string(),
            };
            result.verdicts = judge(campaign, case, &result.metrics, true);
            return done(result, stages);
        }
    };
    let dir = out.map(|out| out.join("cases").join(&case.id));
    let mut samples: Vec<Sample> =
        Vec::with_capacity(((case.duration_s / case.sample_s) as usize).min(1 << 16) + 2);
    let t_simulate = Instant::now();
    let ran = prepared.run(vessel, &mut |s| samples.push(*s));
    stages.simulate_s = t_simulate.elapsed().as_secs_f64();
    let summary = ran.summary;
    result.trim = ran
        .trim
        .as_ref()
        .and_then(|t| match serde_json::to_value(t) {
            Ok(Value::Object(m)) => Some(m),
            _ => None,
        });
    result.autopilot = ran
        .autopilot
        .as_ref()
        .and_then(|a| serde_json::to_value(a).ok());
    let t_metrics = Instant::now();
    result.counters = summary.counters;
    result.metrics = case_metrics(vessel.length(), &ran.metric_hints, &samples, &summary);
    let errored = matches!(
        summary.outcome,
        Outcome::Diverged { .. } | Outcome::BudgetExceeded { .. }
    );
    if let Some(r) = &plan.reference {
        let (comparison, localisation) = verify(
            campaign,
            case,
            r,
            &ran.metric_hints,
            &samples,
            &summary,
            &result.metrics,
        );
        result.comparison = Some(comparison);
        result.localisation = localisation;
    }
    result.outcome = summary.outcome.clone().into();
    result.verdicts = judge_run(campaign, case, &result.metrics, &summary.outcome, errored);
    result.bounds = early_bounds(campaign, case, &result.metrics, &result.outcome);
    stages.metrics_s = t_metrics.elapsed().as_secs_f64();
    let mut sample_error = None;
    let mut sample_trace_failure = None;
    let mut files = Vec::new();
    if let (Some(out), Some(u), None) = (out, &plan.uncertainty, campaign.sample) {
        let t_samples = Instant::now();
        let (runs, sample_files, trace_failure) =
            run_samples(campaign, case, u, out, sample_threads);
        files = sample_files;
        sample_trace_failure = trace_failure;
        let requirements = &plan.requirements;
        let summary = summarise(u, requirements, &result.verdicts, &runs);
        apply_targets(&mut result.verdicts, &summary);
        match write_csv(out, &case.id, u, requirements, &runs) {
            Ok(sum) => files.push((
                format!("{}/{}.csv", super::uncertainty::record::FOLDER, case.id),
                sum,
            )),
            Err(e) => sample_error = Some(e),
        }
        result.uncertainty = Some(Box::new(summary));
        stages.simulate_s += t_samples.elapsed().as_secs_f64();
    }
    let t_write = Instant::now();
    let written = match &dir {
        _ if sample_error.is_some() => Err(sample_error.take().expect("checked")),
        None => Ok(()),
        Some(dir) if keeps_trace(campaign.traces, &result) => {
            write_traces(dir, &samples, &summary.channels).map(|sums| {
                let base = format!("cases/{}", case.id);
                files.extend(names_of(&base, sums));
            })
        }
        // No trace: nothing to remove either, since the run cleared its output folder of
        // what it will not write (and --resume the folders of the cases it runs again).
        Some(_) => Ok(()),
    };
    let mut output_failure = sample_trace_failure;
    if let Err(e) = written {
        output_failure = Some(e.to_string());
        // A case whose trace cannot be written is an error, judged as one.
        result.outcome = CaseOutcome::Error {
            message: e.to_string(),
        };
        result.metrics = Metrics::default();
        result.counters = Counters::default();
        result.comparison = None;
        result.localisation = None;
        result.verdicts = judge(campaign, case, &result.metrics, true);
    }
    stages.write_s = t_write.elapsed().as_secs_f64();
    CaseResult {
        files,
        output_failure,
        ..done(result, stages)
    }
}

/// The trace files of a folder `base` (relative to the output folder) with their sums.
fn names_of(base: &str, sums: [FileSum; 2]) -> Vec<(String, FileSum)> {
    let [csv, mcap] = sums;
    vec![
        (format!("{base}/trace.csv"), csv),
        (format!("{base}/trace.mcap"), mcap),
    ]
}

/// The vessel of run `r` of an uncertainty plan: the nominal data set with the sampled values,
/// derived again; the error text when those values make no valid vessel.
fn sample_vessel(nominal: &Vessel, u: &UncertaintyPlan, r: usize) -> Result<Vessel, String> {
    let values = u.run_point(r);
    let changes: Vec<(&str, f64)> = u
        .inputs
        .iter()
        .map(|i| i.key.as_str())
        .zip(values.iter().copied())
        .collect();
    with_values(nominal, &changes).map_err(|e| format!("the sampled vessel is not valid: {e}"))
}

/// Runs every sampled vessel of `case` ([`UncertaintyPlan::runs`]) on `threads` threads and
/// returns their results in run order; the first `u.traces` samples write their traces to
/// `cases/<id>/samples/<i>/` (the files written, with their sums, come second; the first trace
/// that could not be written, third).
fn run_samples(
    campaign: &Campaign,
    case: &Case,
    u: &UncertaintyPlan,
    out: &Path,
    threads: usize,
) -> (Vec<SampleResult>, Vec<(String, FileSum)>, Option<String>) {
    let runs = u.runs();
    let next = AtomicUsize::new(0);
    type Slot = Mutex<Option<(SampleResult, Option<Result<[FileSum; 2], String>>)>>;
    let slots: Vec<Slot> = (0..runs).map(|_| Mutex::new(None)).collect();
    let work = || {
        loop {
            let r = next.fetch_add(1, Ordering::SeqCst);
            if r >= runs {
                break;
            }
            let dir = (r < u.traces).then(|| {
                out.join("cases")
                    .join(&case.id)
                    .join("samples")
                    .join(r.to_string())
            });
            let s = run_sample(campaign, case, u, r, dir.as_deref());
            *slots[r].lock().unwrap_or_else(|e| e.into_inner()) = Some(s);
        }
    };
    on_threads(threads.clamp(1, runs.max(1)), &work);
    let mut files = Vec::new();
    let mut trace_failure = None;
    let results = slots
        .into_iter()
        .enumerate()
        .map(|(r, s)| {
            let (result, sums) = s
                .into_inner()
                .unwrap_or_else(|e| e.into_inner())
                .unwrap_or_else(|| {
                    let failed = failed_sample(campaign, case, Vec::new(), "not run".into());
                    (failed, None)
                });
            match sums {
                Some(Ok(sums)) => {
                    files.extend(names_of(&format!("cases/{}/samples/{r}", case.id), sums));
                }
                Some(Err(e)) => {
                    trace_failure.get_or_insert(e);
                }
                None => {}
            }
            result
        })
        .collect();
    (results, files, trace_failure)
}

/// A sampled run that gave no trajectory: every criterion not reached.
fn failed_sample(campaign: &Campaign, case: &Case, values: Vec<f64>, why: String) -> SampleResult {
    let verdicts = judge(campaign, case, &Metrics::default(), true);
    SampleResult {
        values,
        metrics: verdicts.iter().map(|v| v.value).collect(),
        statuses: verdicts.iter().map(|v| v.status).collect(),
        failure: Some(why),
    }
}

/// Run `r` of the uncertainty plan on `case`: its vessel trimmed on its own, the autopilot of
/// the nominal vessel, judged like the case; metrics and verdicts only (the trajectory is
/// dropped, or written to `trace_dir`, whose files' sums come second).
fn run_sample(
    campaign: &Campaign,
    case: &Case,
    u: &UncertaintyPlan,
    r: usize,
    trace_dir: Option<&Path>,
) -> (SampleResult, Option<Result<[FileSum; 2], String>>) {
    let nominal = &campaign.vessel.vessel;
    let values = u.run_point(r);
    let vessel = match sample_vessel(nominal, u, r) {
        Ok(v) => v,
        Err(e) => return (failed_sample(campaign, case, values, e), None),
    };
    let prepared = match case
        .spec
        .prepare_designed(&vessel, nominal, &case.run_settings())
    {
        Ok(p) => p,
        Err(e) => {
            let why = format!("cannot be prepared: {e}");
            return (failed_sample(campaign, case, values, why), None);
        }
    };
    let mut samples: Vec<Sample> =
        Vec::with_capacity(((case.duration_s / case.sample_s) as usize).min(1 << 16) + 2);
    let ran = prepared.run(&vessel, &mut |s| samples.push(*s));
    let metrics = case_metrics(vessel.length(), &ran.metric_hints, &samples, &ran.summary);
    let outcome = &ran.summary.outcome;
    let errored = matches!(outcome, Outcome::Diverged { .. });
    let verdicts = judge_run(campaign, case, &metrics, outcome, errored);
    let mut failure = errored.then(|| CaseOutcome::from(outcome.clone()).describe());
    let mut sums = None;
    if let Some(dir) = trace_dir {
        match write_traces(dir, &samples, &ran.summary.channels) {
            Ok(s) => sums = Some(Ok(s)),
            Err(e) => {
                failure = Some(e.to_string());
                sums = Some(Err(e.to_string()));
            }
        }
    }
    let result = SampleResult {
        values,
        metrics: verdicts.iter().map(|v| v.value).collect(),
        statuses: verdicts.iter().map(|v| v.status).collect(),
        failure,
    };
    (result, sums)
}

/// The run settings of `case` as results.json records them.
fn settings(case: &Case) -> Map<String, Value> {
    let json = serde_json::json!({
        "duration_s": case.duration_s,
        "sample_s": case.sample_s,
        "rtol": case.rtol,
        "fixed_step_s": case.fixed_step_s,
        "cross_flow": case.cross_flow,
        "vortex": case.vortex,
    });
    match json {
        Value::Object(m) => m,
        _ => Map::new(),
    }
}

/// Whether a judged case keeps its trace under `mode`: `failed` keeps the cases that failed a
/// required criterion or did not complete.
fn keeps_trace(mode: TraceMode, result: &CaseRecord) -> bool {
    match mode {
        TraceMode::All => true,
        TraceMode::Failed => {
            result.fails_required() || !matches!(result.outcome, CaseOutcome::Completed)
        }
        TraceMode::None => false,
    }
}

/// Writes `trace.csv` and `trace.mcap` of `samples`, whose extra channels are named `channels`,
/// into the case folder `dir`; their sizes and checksums, computed from the bytes in memory.
fn write_traces(
    dir: &Path,
    samples: &[Sample],
    channels: &[String],
) -> Result<[FileSum; 2], OutputError> {
    std::fs::create_dir_all(dir).map_err(|source| OutputError::Io {
        path: dir.to_path_buf(),
        action: "create the case folder".into(),
        source,
    })?;
    let mut csv = CsvTraceWriter::create_with_channels(dir.join("trace.csv"), channels)?;
    let mut mcap = McapTraceWriter::create_with_channels(dir.join("trace.mcap"), channels)?;
    for s in samples {
        csv.write_sample(s)?;
        mcap.write_sample(s)?;
    }
    Ok([csv.commit_summed()?, mcap.commit_summed()?])
}

/// Compares a finished case with its legacy reference, and localises the discrepancy when asked.
fn verify(
    campaign: &Campaign,
    case: &Case,
    r: &ReferencePlan,
    hints: &crate::manoeuvre::MetricHints,
    samples: &[Sample],
    summary: &crate::physics::simulate::RunSummary,
    metrics: &Metrics,
) -> (Value, Option<Value>) {
    let vessel = &campaign.vessel.vessel;
    let mut comparison = match compare(&r.file, samples, &r.series, &r.checks) {
        Ok(c) => c,
        Err(e) => {
            let v = serde_json::json!({"reference_file": r.file, "pass": false, "error": e.to_string()});
            return (v, None);
        }
    };
    if !r.metrics.is_empty() {
        let reference_metrics = case_metrics(
            vessel.length(),
            hints,
            &reference_samples(&r.series),
            summary,
        );
        for (name, tol, value) in &r.metrics {
            let ours = metrics.number(name).unwrap_or(f64::NAN);
            let theirs = value
                .or_else(|| reference_metrics.number(name))
                .unwrap_or(f64::NAN);
            comparison.push_metric(metric_check(name, ours, theirs, *tol));
        }
    }
    let localisation = r.localise.as_ref().map(|candidates| {
        let channels: Vec<String> = r.checks.iter().map(|c| c.channel.clone()).collect();
        let run = |variant: &Variant| -> Result<Vec<Sample>, String> {
            let mut settings = case.run_settings();
            let v = apply_to_vessel(variant, vessel, &mut settings.options)
                .map_err(|e| e.to_string())?;
            let mut out = Vec::new();
            let ran = case
                .spec
                .prepare_and_run(&v, &settings, &mut |x| out.push(*x))
                .map_err(|e| e.to_string())?;
            match ran.summary.outcome {
                Outcome::Diverged { t, reason } => Err(format!("diverged at t = {t} s: {reason}")),
                Outcome::BudgetExceeded { t, reason } => {
                    Err(format!("budget exceeded at t = {t} s: {reason}"))
                }
                _ => Ok(out),
            }
        };
        match localise(&run, &r.series, &channels, candidates) {
            Ok(ranked) => serde_json::to_value(LocalisationReport {
                channels,
                candidates: ranked,
            })
            .unwrap_or(Value::Null),
            Err(e) => serde_json::json!({"error": e.to_string()}),
        }
    });
    (
        serde_json::to_value(&comparison).unwrap_or(Value::Null),
        localisation,
    )
}

/// A case run in memory (no files): its samples, summary and metrics.
#[derive(Debug)]
pub struct InMemoryRun {
    pub samples: Vec<Sample>,
    pub summary: crate::physics::simulate::RunSummary,
    pub metrics: Metrics,
}

/// Runs one case without writing anything (for comparisons, the thesis table and tests).
pub fn run_in_memory(campaign: &Campaign, case: &Case) -> Result<InMemoryRun, String> {
    let vessel = &campaign.vessel.vessel;
    let prepared = campaign.prepared(case).map_err(|e| e.to_string())?;
    let mut samples =
        Vec::with_capacity(((case.duration_s / case.sample_s) as usize).min(1 << 16) + 2);
    let ran = prepared.run(vessel, &mut |s| samples.push(*s));
    let summary = ran.summary;
    let metrics = case_metrics(vessel.length(), &ran.metric_hints, &samples, &summary);
    Ok(InMemoryRun {
        samples,
        summary,
        metrics,
    })
}

/// The verdicts of every requirement of the case's manoeuvre. A metric that was not reached
/// (the run surfaced or reached the depth limit first, or errored) is `not_reached`, which fails
/// a required criterion.
/// The limit rule of a casualty run (issue 10): one that ends at the depth limit has passed its
/// collapse margin and fails every required criterion, whatever the truncated metric says; one
/// that ends at the surface limit has surfaced, the recovery an emergency blow aims for: a
/// surfaced boat goes no deeper, so its metrics are those of the run up to then and are judged
/// on their values, except a criterion on the shallowest point (`min_depth_m`: broaching),
/// which fails. Each verdict so decided says which limit ended the run.
pub fn casualty_limits(verdicts: &mut [Verdict], outcome: &Outcome) {
    for v in verdicts {
        match *outcome {
            Outcome::DepthLimit { t } if v.severity == Severity::Required => {
                v.status = Status::Fail;
                // the truncated metric's margin says nothing of the case
                v.margin = None;
                v.note = Some(format!(
                    "the run ended at the depth limit at t = {} s: past the collapse margin, \
                     every required criterion fails",
                    super::record::people(t)
                ));
            }
            Outcome::Surfaced { t } if v.metric == "min_depth_m" => {
                v.status = Status::Fail;
                v.note = Some(format!(
                    "the boat broached: the run ended at the surface limit at t = {} s",
                    super::record::people(t)
                ));
            }
            _ => {}
        }
    }
}

/// The verdicts of a case whose run ended as `outcome`: judged on the metrics, then on what a
/// run that ended early can say of them ([`judge_early_end_of`]: bounds and values not reached;
/// a surfaced casualty's metrics are final), then by the casualty's limit rule.
fn judge_run(
    campaign: &Campaign,
    case: &Case,
    metrics: &Metrics,
    outcome: &Outcome,
    errored: bool,
) -> Vec<Verdict> {
    let casualty = campaign.manoeuvres[case.manoeuvre].kind == crate::manoeuvre::Casualty::KIND;
    let mut verdicts = judge(campaign, case, metrics, errored);
    judge_early_end_of(&mut verdicts, &outcome.clone().into(), casualty, metrics);
    if casualty {
        casualty_limits(&mut verdicts, outcome);
    }
    verdicts
}

/// The metrics of a case that ended early that are bounds or not reached (empty when it
/// completed, or is a casualty that surfaced: its metrics are final).
fn early_bounds(
    campaign: &Campaign,
    case: &Case,
    metrics: &Metrics,
    outcome: &CaseOutcome,
) -> BTreeMap<String, crate::metrics::EarlyValue> {
    let casualty = campaign.manoeuvres[case.manoeuvre].kind == crate::manoeuvre::Casualty::KIND;
    match outcome {
        CaseOutcome::Completed | CaseOutcome::Error { .. } => Default::default(),
        CaseOutcome::Surfaced { .. } if casualty => Default::default(),
        _ => crate::metrics::early_values(metrics).into_iter().collect(),
    }
}

fn judge(campaign: &Campaign, case: &Case, metrics: &Metrics, errored: bool) -> Vec<Verdict> {
    let ctx =
        super::requirement_checks::case_context(campaign.vessel.vessel.length(), &case.params);
    campaign.manoeuvres[case.manoeuvre]
        .requirements
        .iter()
        .map(|r| {
            let value = if errored {
                None
            } else {
                metrics.number(&r.metric)
            };
            evaluate(r, value, &ctx)
        })
        .collect()
}

#[cfg(test)]
mod casualty_limit_tests {
    use super::*;
    use crate::campaign::limit::Bound;

    fn verdict(metric: &str, severity: Severity, status: Status) -> Verdict {
        Verdict {
            id: format!("R-{metric}"),
            metric: metric.into(),
            unit: crate::campaign::limit::Unit::Metre,
            value: Some(120.0),
            limit: Some(Bound::AtMost { value: 300.0 }),
            limit_text: "<= 300 m".into(),
            margin: Some(180.0),
            status,
            severity,
            source: None,
            note: None,
            bound: None,
            ended: None,
        }
    }

    #[test]
    fn a_casualty_at_the_depth_limit_fails_every_required_criterion() {
        let mut v = vec![
            verdict("max_depth_m", Severity::Required, Status::Pass),
            verdict("air_used_kg", Severity::Required, Status::Pass),
            verdict("max_abs_theta_deg", Severity::Advisory, Status::Pass),
        ];
        casualty_limits(&mut v, &Outcome::DepthLimit { t: 42.0 });
        assert_eq!(v[0].status, Status::Fail);
        assert_eq!(v[1].status, Status::Fail);
        assert!(v[0].margin.is_none());
        assert!(
            v[0].note
                .as_deref()
                .unwrap()
                .contains("depth limit at t = 42 s")
        );
        // an advisory criterion is judged on its value, as always
        assert_eq!(v[2].status, Status::Pass);
    }

    #[test]
    fn a_surfaced_casualty_fails_only_its_broaching_criterion() {
        let mut v = vec![
            verdict("max_depth_m", Severity::Required, Status::Pass),
            verdict("min_depth_m", Severity::Required, Status::Pass),
        ];
        casualty_limits(&mut v, &Outcome::Surfaced { t: 300.5 });
        assert_eq!(v[0].status, Status::Pass);
        assert_eq!(v[1].status, Status::Fail);
        assert!(v[1].note.as_deref().unwrap().contains("surface limit"));
        let before = v.clone();
        casualty_limits(&mut v, &Outcome::Completed);
        assert_eq!(v, before);
    }
}
