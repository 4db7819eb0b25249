//! Running the envelope searches: one search per (manoeuvre, speed), numbered in campaign order
//! (manoeuvres in file order, speeds in the order written), shared out to `--shard K/N` by
//! number (search j goes to shard j mod N) and run on `jobs` threads that take the searches in
//! order from one counter, like the cases ([`crate::campaign::runner`]). Each search is
//! sequential and depends on its own inputs only, so envelope.json is bit-identical for any
//! `--jobs`.
//!
//! A run of a search is a case of the manoeuvre ([`EnvelopePlan::case_at`]) run through the same
//! path as every case (prepare, simulate, metrics, judge: [`run_case_to`]) without traces; it is
//! safe when its record fails no required criterion and did not error (a diverged run is
//! unsafe, its outcome the reason).

use std::sync::Mutex;
use std::sync::atomic::{AtomicUsize, Ordering};

use super::file::{LimitMark, SpeedEnvelope};
use super::plan::EnvelopePlan;
use super::search::{Safety, search};
use crate::campaign::limit::Bound;
use crate::campaign::plan::Campaign;
use crate::campaign::record::{CaseOutcome, CaseRecord};
use crate::campaign::runner::run_case_to;

/// One search: a speed of a manoeuvre's envelope.
#[derive(Debug, Clone, Copy)]
pub struct SearchRef<'c> {
    /// Number in campaign order (shards and merges count by it).
    pub index: usize,
    /// Index into [`Campaign::envelopes`].
    pub envelope: usize,
    pub plan: &'c EnvelopePlan,
    /// Speed [kn].
    pub speed_kn: f64,
}

impl SearchRef<'_> {
    /// `<manoeuvre>-envelope-speed_kn=<v>`, what `--filter` matches.
    pub fn id(&self) -> String {
        format!("{}-envelope-speed_kn={}", self.plan.name, self.speed_kn)
    }
}

/// Every search of `campaign`, in campaign order.
pub fn searches(campaign: &Campaign) -> Vec<SearchRef<'_>> {
    let mut out = Vec::new();
    for (envelope, plan) in campaign.envelopes.iter().enumerate() {
        for &speed_kn in &plan.speeds_kn {
            out.push(SearchRef {
                index: out.len(),
                envelope,
                plan,
                speed_kn,
            });
        }
    }
    out
}

/// Whether a judged run is safe, and if not why: the first failed required criterion
/// (`"<id>: <summary>"`, with the outcome when the run did not complete), or the error.
pub fn safety_of(record: &CaseRecord) -> Safety {
    if record.outcome.is_error() {
        return Safety::Unsafe(record.outcome.describe());
    }
    match record.verdicts.iter().find(|v| v.fails_campaign()) {
        None => Safety::Safe,
        Some(v) => {
            let ended = match record.outcome {
                CaseOutcome::Completed => String::new(),
                ref o => format!(" ({})", o.describe()),
            };
            Safety::Unsafe(format!("{}: {}{ended}", v.id, v.summary()))
        }
    }
}

/// The limits of `record`'s verdicts in the searched key's unit `unit` (e.g. `max_depth_m <=
/// 300 m` when the start depth is searched): the lines of the envelope diagram.
fn limits_in(record: &CaseRecord, unit: &str) -> Vec<LimitMark> {
    let mut out = Vec::new();
    for v in &record.verdicts {
        if v.unit.symbol() != unit {
            continue;
        }
        let values = match v.limit {
            Some(Bound::AtMost { value })
            | Some(Bound::Below { value })
            | Some(Bound::AtLeast { value })
            | Some(Bound::Above { value }) => vec![value],
            Some(Bound::Between { low, high }) => vec![low, high],
            None => Vec::new(),
        };
        for value in values {
            out.push(LimitMark {
                id: v.id.clone(),
                metric: v.metric.clone(),
                limit: v.limit_text.clone(),
                value,
            });
        }
    }
    out
}

/// Runs one search.
pub fn run_search(campaign: &Campaign, s: &SearchRef) -> SpeedEnvelope {
    let mut limits: Option<Vec<LimitMark>> = None;
    let found = search(
        &s.plan.range,
        &mut |value| match s.plan.case_at(s.speed_kn, value) {
            Ok(case) => {
                let record = run_case_to(campaign, &case, None).record;
                if limits.is_none() {
                    limits = Some(limits_in(&record, &s.plan.unit));
                }
                safety_of(&record)
            }
            Err(e) => Safety::Unsafe(format!("error: {e}")),
        },
    );
    SpeedEnvelope::new(s.index, s.speed_kn, found, limits.unwrap_or_default())
}

/// Runs `selected` on `jobs` threads; returns their envelopes in the order of `selected`;
/// `progress` is called once per finished search (any order).
pub fn run_searches(
    campaign: &Campaign,
    selected: &[SearchRef],
    jobs: usize,
    progress: &(dyn Fn(usize, usize, &SearchRef, &SpeedEnvelope) + Sync),
) -> Vec<SpeedEnvelope> {
    let total = selected.len();
    let taken = AtomicUsize::new(0);
    let done = AtomicUsize::new(0);
    let slots: Mutex<Vec<Option<SpeedEnvelope>>> = Mutex::new(vec![None; total]);
    let work = || {
        loop {
            let i = taken.fetch_add(1, Ordering::SeqCst);
            let Some(s) = selected.get(i) else { break };
            let found = run_search(campaign, s);
            let k = done.fetch_add(1, Ordering::SeqCst) + 1;
            progress(k, total, s, &found);
            slots.lock().unwrap_or_else(|e| e.into_inner())[i] = Some(found);
        }
    };
    crate::campaign::runner::on_threads(jobs.clamp(1, total.max(1)), &work);
    slots
        .into_inner()
        .unwrap_or_else(|e| e.into_inner())
        .into_iter()
        .flatten()
        .collect()
}
