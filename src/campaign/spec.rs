//! The campaign file exactly as written (pass 1 of parse -> validate -> plan): serde types that
//! mirror the YAML, with the source position of every value a later error may point at.
//!
//! ```yaml
//! vessel: ../coefficients/flipper_topolino.yaml      # relative to the campaign file
//! defaults: {depth_m: 200, duration_s: 600, start_trim: neutral}
//! manoeuvres:
//!   - name: turning-circle
//!     kind: turning_circle
//!     sweep: {speed_kn: [4, 8, 12, 16], rudder_deg: [-35, -20, 20, 35]}
//!     requirements:
//!       - {id: REQ-TURN-01, metric: tactical_diameter_m, limit: "<= 5 L", source: "IMO MSC.137(76) 5.3.1"}
//! ```

use std::fmt;

use serde::de::{Deserializer, MapAccess, Visitor};
use serde::{Deserialize, Serialize};
use serde_saphyr::Spanned;

pub use super::ordered_map::OrderedMap;
use super::reference::ReferenceSpec;
use super::requirement::RequirementSpec;

/// Keys of a case that are run settings, not manoeuvre keys.
pub const RUN_KEYS: &[&str] = &[
    "duration_s",
    "sample_s",
    "rtol",
    "fixed_step_s",
    "cross_flow",
    "vortex",
];

/// A YAML value with its position.
pub type SpannedValue = Spanned<serde_json::Value>;

/// The whole campaign file.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CampaignSpec {
    /// Campaign name (default: the file stem).
    pub name: Option<String>,
    /// Free text for the report.
    pub description: Option<String>,
    /// Vessel data file, relative to the campaign file.
    pub vessel: Spanned<String>,
    /// Settings every manoeuvre inherits unless it sets its own.
    #[serde(default)]
    pub defaults: Option<Spanned<DefaultsSpec>>,
    /// The manoeuvres, each swept into cases.
    pub manoeuvres: Vec<Spanned<ManoeuvreEntrySpec>>,
    /// Which cases keep `trace.csv` and `trace.mcap` (default `all`; `subsim run --traces`
    /// overrides it).
    #[serde(default)]
    pub traces: Option<TraceMode>,
    /// The uncertain coefficients every manoeuvre samples (issue 12; a manoeuvre's own block
    /// replaces it).
    #[serde(default)]
    pub uncertainty: Option<Spanned<UncertaintySpec>>,
    /// The work budget of every case (a manoeuvre's own `budget` replaces it).
    #[serde(default)]
    pub budget: Option<Spanned<BudgetSpec>>,
}

/// `budget: {rhs_evaluations: N}`: the work a case may do before it ends as "budget exceeded".
#[derive(Debug, Clone, Copy, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct BudgetSpec {
    /// Right-hand-side evaluations of the integrator (default
    /// [`crate::physics::solver::MAX_RHS_EVALS`]).
    pub rhs_evaluations: Option<u64>,
}

/// Which cases write their traces (`traces:` in the campaign, `--traces` on `subsim run`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Deserialize, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum TraceMode {
    /// Every case (the default).
    #[default]
    All,
    /// Only cases that failed a required criterion or did not complete (surfaced, depth limit,
    /// diverged, error).
    Failed,
    /// No case: the fastest run; the report draws no trace figures and says so.
    None,
}

impl TraceMode {
    /// The word used in the campaign file and on the command line.
    pub fn as_str(self) -> &'static str {
        match self {
            TraceMode::All => "all",
            TraceMode::Failed => "failed",
            TraceMode::None => "none",
        }
    }
}

impl std::str::FromStr for TraceMode {
    type Err = String;

    fn from_str(s: &str) -> Result<Self, Self::Err> {
        match s {
            "all" => Ok(TraceMode::All),
            "failed" => Ok(TraceMode::Failed),
            "none" => Ok(TraceMode::None),
            _ => Err(format!("`{s}`: expected one of all, failed, none")),
        }
    }
}

/// Run settings and start conditions shared by the manoeuvres.
#[derive(Debug, Clone, Default, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct DefaultsSpec {
    /// Duration [s].
    pub duration_s: Option<f64>,
    /// Output sample interval [s].
    pub sample_s: Option<f64>,
    /// Relative tolerance of the integrator.
    pub rtol: Option<f64>,
    /// Constant integration step [s] instead of the adaptive one.
    pub fixed_step_s: Option<f64>,
    /// Non-linear cross-flow drag on (default) or off.
    pub cross_flow: Option<bool>,
    /// Sail vortex on (default) or off.
    pub vortex: Option<bool>,
    /// Start depth [m] (a start key of every manoeuvre kind).
    pub depth_m: Option<f64>,
    /// Start heading [deg].
    pub heading_deg: Option<f64>,
    /// `zero` or `neutral`.
    pub start_trim: Option<String>,
    /// The run ends as "surfaced" above this depth [m].
    pub surface_limit_m: Option<f64>,
    /// The run ends at "depth limit" below this depth [m].
    pub depth_limit_m: Option<f64>,
    /// The autopilots (`off` or `{depth: hold, ...}`), for the kinds that take them.
    pub control: Option<crate::autopilot::ControlSpec>,
}

impl DefaultsSpec {
    /// The start keys that go into every case's manoeuvre keys unless the case sets them.
    pub fn start_keys(&self) -> Vec<(&'static str, serde_json::Value)> {
        let mut v = Vec::new();
        let num = |x: f64| serde_json::Value::from(x);
        if let Some(x) = self.depth_m {
            v.push(("depth_m", num(x)));
        }
        if let Some(x) = self.heading_deg {
            v.push(("heading_deg", num(x)));
        }
        if let Some(x) = &self.start_trim {
            v.push(("start_trim", serde_json::Value::from(x.clone())));
        }
        if let Some(x) = self.surface_limit_m {
            v.push(("surface_limit_m", num(x)));
        }
        if let Some(x) = self.depth_limit_m {
            v.push(("depth_limit_m", num(x)));
        }
        if let Some(c) = &self.control
            && let Ok(x) = serde_json::to_value(c)
        {
            v.push(("control", x));
        }
        v
    }

    /// `self` with every unset field taken from `base`.
    pub fn or(&self, base: &DefaultsSpec) -> DefaultsSpec {
        DefaultsSpec {
            duration_s: self.duration_s.or(base.duration_s),
            sample_s: self.sample_s.or(base.sample_s),
            rtol: self.rtol.or(base.rtol),
            fixed_step_s: self.fixed_step_s.or(base.fixed_step_s),
            cross_flow: self.cross_flow.or(base.cross_flow),
            vortex: self.vortex.or(base.vortex),
            depth_m: self.depth_m.or(base.depth_m),
            heading_deg: self.heading_deg.or(base.heading_deg),
            start_trim: self.start_trim.clone().or_else(|| base.start_trim.clone()),
            surface_limit_m: self.surface_limit_m.or(base.surface_limit_m),
            depth_limit_m: self.depth_limit_m.or(base.depth_limit_m),
            control: self.control.clone().or_else(|| base.control.clone()),
        }
    }
}

/// One manoeuvre of the campaign.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ManoeuvreEntrySpec {
    /// Name; case ids start with it.
    pub name: Spanned<String>,
    /// Manoeuvre kind (`turning_circle`, `zigzag`, ...).
    pub kind: Spanned<String>,
    /// Keys of the kind common to every case; may also hold the run keys of [`RUN_KEYS`]
    /// (`duration_s`, ...), which override `defaults` for this manoeuvre.
    #[serde(default)]
    pub with: OrderedMap<SpannedValue>,
    /// Keys swept over lists of values (cartesian product, first key slowest).
    #[serde(default)]
    pub sweep: OrderedMap<Spanned<Vec<serde_json::Value>>>,
    /// Explicit cases (each a mapping of keys); combined with `sweep` if both are given.
    #[serde(default)]
    pub cases: Vec<Spanned<OrderedMap<SpannedValue>>>,
    /// Requirement criteria checked on every case.
    #[serde(default)]
    pub requirements: Vec<Spanned<RequirementSpec>>,
    /// A legacy simulator's output to compare the (single) case with.
    pub reference: Option<Spanned<ReferenceSpec>>,
    /// The safe operating envelope to search, besides the cases ([`super::envelope`]).
    #[serde(default)]
    pub envelope: Option<Spanned<EnvelopeSpec>>,
    /// The uncertain coefficients of this manoeuvre's cases, replacing the campaign's block.
    #[serde(default)]
    pub uncertainty: Option<Spanned<UncertaintySpec>>,
    /// The work budget of this manoeuvre's cases (replaces the campaign's `budget`).
    #[serde(default)]
    pub budget: Option<Spanned<BudgetSpec>>,
    /// Which cases the report draws the trace figures of (default: a fixed rule on the swept
    /// keys, [`super::plots::default_plots`]).
    #[serde(default)]
    pub plots: Option<Spanned<PlotsSpec>>,
}

/// `plots: all`, `plots: none` or `plots: [PICK, ...]`: the cases whose traces a manoeuvre's
/// figures draw, chosen in the campaign so that the same cases are drawn every night.
#[derive(Debug, Clone)]
pub enum PlotsSpec {
    /// Every case of the manoeuvre.
    All,
    /// No case: the section has only its sweep figures.
    None,
    /// The cases each pick selects, in case order (an empty list is `none`).
    Picks(Vec<Spanned<PlotPick>>),
}

/// One entry of a `plots:` list.
#[derive(Debug, Clone)]
pub enum PlotPick {
    /// A case id (`turn-speed_kn=8-rudder_deg=20`).
    Id(String),
    /// Swept keys and values (`{speed_kn: 16, rudder_deg: 35}`): every case with those values
    /// (the keys not named may take any value).
    Keys(OrderedMap<SpannedValue>),
}

impl<'de> Deserialize<'de> for PlotsSpec {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        struct V_;
        impl<'de> Visitor<'de> for V_ {
            type Value = PlotsSpec;
            fn expecting(&self, f: &mut fmt::Formatter) -> fmt::Result {
                f.write_str(
                    "`all`, `none` or a list of case ids and mappings of swept keys to values",
                )
            }
            fn visit_str<E: serde::de::Error>(self, s: &str) -> Result<PlotsSpec, E> {
                match s {
                    "all" => Ok(PlotsSpec::All),
                    "none" => Ok(PlotsSpec::None),
                    _ => Err(E::invalid_value(serde::de::Unexpected::Str(s), &self)),
                }
            }
            fn visit_seq<A: serde::de::SeqAccess<'de>>(
                self,
                mut seq: A,
            ) -> Result<PlotsSpec, A::Error> {
                let mut picks = Vec::new();
                while let Some(p) = seq.next_element::<Spanned<PlotPick>>()? {
                    picks.push(p);
                }
                Ok(PlotsSpec::Picks(picks))
            }
        }
        d.deserialize_any(V_)
    }
}

impl<'de> Deserialize<'de> for PlotPick {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        struct V_;
        impl<'de> Visitor<'de> for V_ {
            type Value = PlotPick;
            fn expecting(&self, f: &mut fmt::Formatter) -> fmt::Result {
                f.write_str("a case id or a mapping of swept keys to values")
            }
            fn visit_str<E: serde::de::Error>(self, s: &str) -> Result<PlotPick, E> {
                Ok(PlotPick::Id(s.to_string()))
            }
            fn visit_map<A: MapAccess<'de>>(self, mut map: A) -> Result<PlotPick, A::Error> {
                let mut out = Vec::new();
                while let Some((k, v)) = map.next_entry::<String, SpannedValue>()? {
                    out.push((k, v));
                }
                Ok(PlotPick::Keys(OrderedMap(out)))
            }
        }
        d.deserialize_any(V_)
    }
}

/// `envelope: {speeds_kn: [...], search: depth_m, range: [LO, HI], resolution: R, coarse: 8}`.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct EnvelopeSpec {
    /// One search per speed [kn].
    pub speeds_kn: Spanned<Vec<f64>>,
    /// The searched key: a manoeuvre key (`depth_m`) or one inside a named event
    /// (`events.<name>.delay_s`).
    pub search: Spanned<String>,
    /// `[LO, HI]`, in the unit of the searched key.
    pub range: Spanned<Vec<f64>>,
    /// Bisection stops at this interval, in the unit of the searched key.
    pub resolution: Spanned<f64>,
    /// Evenly spaced first samples, LO and HI included (default 8).
    #[serde(default)]
    pub coarse: Option<Spanned<i64>>,
}

/// `uncertainty: {samples: N, method: lhs, seed: S, confidence: 0.95, traces: K,
/// coefficients: {KEY_OR_PATTERN: DISTRIBUTION, ...}, correlate: [[A, B, RHO], ...]}`
/// ([`super::uncertainty`]).
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct UncertaintySpec {
    /// The number of sampled vessels N (with `method: sobol`, the base samples).
    pub samples: Spanned<i64>,
    /// `lhs` (default), `sobol` or `random`.
    #[serde(default)]
    pub method: Option<Spanned<String>>,
    /// The seed of the design's random stream (default 1).
    #[serde(default)]
    pub seed: Option<Spanned<u64>>,
    /// The confidence of the lower bound of P(pass) (default 0.95).
    #[serde(default)]
    pub confidence: Option<Spanned<f64>>,
    /// The first K samples keep their traces (default 0).
    #[serde(default)]
    pub traces: Option<Spanned<i64>>,
    /// Vessel-file key or glob pattern -> distribution.
    pub coefficients: Spanned<OrderedMap<Spanned<DistributionSpec>>>,
    /// `[keyA, keyB, rho]` triples: the correlation of the normal scores of two inputs.
    #[serde(default)]
    pub correlate: Vec<Spanned<Vec<serde_json::Value>>>,
}

/// The distribution of one uncertain coefficient: exactly one of the keys.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct DistributionSpec {
    /// Normal about the nominal value, sd = rel_sd |nominal|.
    pub rel_sd: Option<f64>,
    /// Uniform within +-rel_range |nominal| of the nominal value.
    pub rel_range: Option<f64>,
    /// Normal about the nominal value with this sd (in the key's unit).
    pub sd: Option<f64>,
    /// Uniform on [lo, hi] (absolute values in the key's unit).
    pub range: Option<Vec<f64>>,
}
