//! `envelope.json`: the envelopes a run found, written atomically into the output folder next
//! to results.json, with the same campaign and vessel identity. Every value of the searched key
//! (range, resolution, bands, boundaries) is in the key's `unit`; speeds are in kn.
//!
//! A shard writes the searches it ran (`shard: "K/N"`, `total_searches` of the whole
//! campaign); [`merge`] puts the parts of all shards together and refuses a missing or doubled
//! search, like `subsim merge` does for cases.

use std::path::{Path, PathBuf};

use serde::{Deserialize, Serialize};

use super::plan::EnvelopePlan;
use super::search::{Band, Boundary, Found};
use crate::campaign::plan::Campaign;
use crate::output::{OutputError, write_json_atomic};

/// The file name in the output folder.
pub const FILE: &str = "envelope.json";

/// `envelope.json`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct EnvelopeFile {
    pub subsim_version: String,
    pub campaign: String,
    pub campaign_sha256: String,
    pub vessel: String,
    pub vessel_sha256: String,
    /// `K/N` for a shard, `None` for a full run or a merge.
    pub shard: Option<String>,
    /// Searches (manoeuvre x speed) of the whole campaign.
    pub total_searches: usize,
    /// Runs spent by the searches held, and runs of the grids at their resolutions.
    pub runs: usize,
    pub grid_runs: usize,
    /// One entry per manoeuvre with an envelope, in campaign order.
    pub manoeuvres: Vec<ManoeuvreEnvelope>,
}

/// The envelope of one manoeuvre.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ManoeuvreEnvelope {
    pub name: String,
    pub kind: String,
    /// The searched key path (`depth_m`, `events.crew.delay_s`).
    pub search: String,
    /// Its unit.
    pub unit: String,
    /// `[LO, HI]` [unit].
    pub range: [f64; 2],
    /// [unit].
    pub resolution: f64,
    pub coarse: usize,
    /// The searches held, by search number.
    pub speeds: Vec<SpeedEnvelope>,
}

/// The envelope at one speed.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SpeedEnvelope {
    /// Search number in campaign order.
    pub search: usize,
    /// [kn].
    pub speed_kn: f64,
    /// Safe bands, ascending [unit].
    pub bands: Vec<Band>,
    /// Each boundary: the last safe value, the first unsafe one [unit], and why it is unsafe.
    pub boundaries: Vec<Boundary>,
    /// Runs spent.
    pub runs: usize,
    /// Runs of the grid at the resolution over the range.
    pub grid_runs: usize,
    /// `runs / grid_runs`.
    pub run_ratio: f64,
    /// Why, when every coarse point is unsafe.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub all_unsafe: Option<String>,
    /// The requirement limits in the searched key's unit, as the first run evaluated them.
    #[serde(default)]
    pub limits: Vec<LimitMark>,
}

impl SpeedEnvelope {
    /// The record of search `search` at `speed_kn`.
    pub fn new(search: usize, speed_kn: f64, f: Found, limits: Vec<LimitMark>) -> SpeedEnvelope {
        SpeedEnvelope {
            search,
            speed_kn,
            run_ratio: f.runs as f64 / f.grid_runs.max(1) as f64,
            bands: f.bands,
            boundaries: f.boundaries,
            runs: f.runs,
            grid_runs: f.grid_runs,
            all_unsafe: f.all_unsafe,
            limits,
        }
    }
}

/// A requirement limit drawn on the envelope diagram.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct LimitMark {
    /// Requirement id.
    pub id: String,
    pub metric: String,
    /// The limit as written.
    pub limit: String,
    /// The evaluated limit [unit of the searched key].
    pub value: f64,
}

/// Why envelope files cannot be read or merged.
#[derive(Debug, thiserror::Error)]
pub enum EnvelopeError {
    #[error("{}: cannot read: {source}", path.display())]
    Io {
        path: PathBuf,
        source: std::io::Error,
    },
    #[error("{}: not a subsim envelope.json: {source}", path.display())]
    Shape {
        path: PathBuf,
        source: serde_json::Error,
    },
    /// The parts do not add up to the campaign's searches.
    #[error("merge: {0}")]
    Merge(String),
}

impl EnvelopeFile {
    /// The file of `campaign` holding `speeds` (one per search run), for shard `shard`.
    pub fn new(campaign: &Campaign, shard: Option<String>, speeds: Vec<SpeedEnvelope>) -> Self {
        let total_searches = campaign.envelopes.iter().map(|e| e.speeds_kn.len()).sum();
        let mut manoeuvres: Vec<ManoeuvreEnvelope> =
            campaign.envelopes.iter().map(manoeuvre_head).collect();
        // Search numbers run through the envelopes in order.
        let mut first = 0;
        let starts: Vec<usize> = campaign
            .envelopes
            .iter()
            .map(|e| {
                let s = first;
                first += e.speeds_kn.len();
                s
            })
            .collect();
        for s in speeds {
            if let Some(m) = starts.iter().rposition(|&start| start <= s.search) {
                manoeuvres[m].speeds.push(s);
            }
        }
        let mut file = EnvelopeFile {
            subsim_version: env!("CARGO_PKG_VERSION").to_string(),
            campaign: campaign.name.clone(),
            campaign_sha256: campaign.sha256.clone(),
            vessel: campaign.vessel.vessel.data.name.clone(),
            vessel_sha256: campaign.vessel.sha256.clone(),
            shard,
            total_searches,
            runs: 0,
            grid_runs: 0,
            manoeuvres,
        };
        file.retotal();
        file
    }

    /// Recomputes `runs` and `grid_runs` from the speeds held.
    fn retotal(&mut self) {
        let all = self.manoeuvres.iter().flat_map(|m| &m.speeds);
        (self.runs, self.grid_runs) = all.fold((0, 0), |(r, g), s| (r + s.runs, g + s.grid_runs));
    }

    /// Writes `dir/envelope.json` atomically.
    pub fn write(&self, dir: &Path) -> Result<(), OutputError> {
        write_json_atomic(dir.join(FILE), self)
    }

    /// Reads `dir/envelope.json`; `Ok(None)` when the folder has none.
    pub fn read(dir: &Path) -> Result<Option<EnvelopeFile>, EnvelopeError> {
        let path = dir.join(FILE);
        let text = match std::fs::read_to_string(&path) {
            Ok(t) => t,
            Err(e) if e.kind() == std::io::ErrorKind::NotFound => return Ok(None),
            Err(source) => return Err(EnvelopeError::Io { path, source }),
        };
        serde_json::from_str(&text)
            .map(Some)
            .map_err(|source| EnvelopeError::Shape { path, source })
    }
}

fn manoeuvre_head(e: &EnvelopePlan) -> ManoeuvreEnvelope {
    ManoeuvreEnvelope {
        name: e.name.clone(),
        kind: e.kind.clone(),
        search: e.search_text.clone(),
        unit: e.unit.clone(),
        range: [e.range.lo, e.range.hi],
        resolution: e.range.resolution,
        coarse: e.range.coarse,
        speeds: Vec::new(),
    }
}

/// The shards' parts put together: every search of the campaign exactly once.
pub fn merge(parts: Vec<EnvelopeFile>) -> Result<EnvelopeFile, EnvelopeError> {
    let mut parts = parts.into_iter();
    let Some(mut merged) = parts.next() else {
        return Err(EnvelopeError::Merge("no envelope.json to merge".into()));
    };
    for part in parts {
        if part.campaign_sha256 != merged.campaign_sha256
            || part.vessel_sha256 != merged.vessel_sha256
            || part.manoeuvres.len() != merged.manoeuvres.len()
        {
            return Err(EnvelopeError::Merge(
                "the envelope.json files come from different campaigns or vessels".into(),
            ));
        }
        for (m, p) in merged.manoeuvres.iter_mut().zip(part.manoeuvres) {
            m.speeds.extend(p.speeds);
        }
    }
    let mut numbers = Vec::new();
    for m in &mut merged.manoeuvres {
        m.speeds.sort_by_key(|s| s.search);
        numbers.extend(m.speeds.iter().map(|s| s.search));
    }
    numbers.sort_unstable();
    let expected: Vec<usize> = (0..merged.total_searches).collect();
    if numbers != expected {
        let missing: Vec<usize> = expected
            .iter()
            .filter(|i| !numbers.contains(i))
            .copied()
            .collect();
        let doubled = numbers.windows(2).any(|w| w[0] == w[1]);
        return Err(EnvelopeError::Merge(format!(
            "the shards hold {} envelope search(es) for a campaign of {}{}{}",
            numbers.len(),
            merged.total_searches,
            if missing.is_empty() {
                String::new()
            } else {
                format!("; missing searches {missing:?}")
            },
            if doubled {
                "; some searches appear twice"
            } else {
                ""
            }
        )));
    }
    merged.shard = None;
    merged.retotal();
    Ok(merged)
}
