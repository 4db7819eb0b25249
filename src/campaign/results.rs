//! The campaign's machine-readable outputs: `results.json` (the canonical record, byte-identical
//! from run to run: no wall times), `timings.json` (wall times) and `junit.xml` (one testsuite per
//! manoeuvre, one testcase per case x requirement; see [`super::junit`]). Shard outputs merge
//! into exactly what a single run writes.
//!
//! `results.json` is everything the report needs besides the traces: the case records
//! ([`CaseRecord`]) and a summary of the vessel data set ([`VesselSummary`]), so a report never
//! reads the vessel file again. Reading one back ([`Results::read`]) is strict: a field of the
//! wrong shape is an error naming the file and the JSON path (`cases[3].verdicts[0].status`).

use std::ops::ControlFlow;
use std::path::{Path, PathBuf};

use serde::{Deserialize, Serialize, Serializer};

pub use super::case_result::{CaseResult, StageTimes};
use super::plan::Campaign;
use super::plots::ChosenBy;
use super::record::{CaseRecord, Totals, totals};
use crate::physics::coefficients::COEFFICIENT_KEYS;
use crate::physics::vessel::Vessel;

/// `results.json`.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct Results {
    pub subsim_version: String,
    pub campaign: String,
    pub campaign_file: String,
    pub campaign_sha256: String,
    pub vessel: String,
    pub vessel_file: String,
    pub vessel_sha256: String,
    /// What the report shows of the data set (absent in records of older versions).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub vessel_summary: Option<VesselSummary>,
    /// Cases in the whole campaign (a shard holds fewer in `cases`).
    pub total_cases: usize,
    /// `K/N` for a shard, `None` for a full run or a merge.
    pub shard: Option<String>,
    pub totals: Totals,
    /// Analytic companions of the data set: linear stability criteria, stern-plane reversal
    /// speed (absent in records of older versions).
    #[serde(default)]
    pub analytic: serde_json::Value,
    /// Manoeuvre names in campaign order (JUnit suites and report sections follow it).
    pub manoeuvres: Vec<String>,
    /// Per manoeuvre, in campaign order, the cases whose traces the report draws, chosen by the
    /// campaign from the plan ([`super::plots`]), so that every run draws the same cases
    /// (absent from the results of earlier versions: the report then applies the default rule
    /// to the recorded parameters).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub plotted: Option<Vec<PlottedCases>>,
    /// The case records, by case index; each in canonical JSON form (keys sorted at every level).
    #[serde(serialize_with = "canonical")]
    pub cases: Vec<CaseRecord>,
}

/// The plotted cases of one manoeuvre.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct PlottedCases {
    pub manoeuvre: String,
    /// `plots` (the manoeuvre's `plots:` key) or `default` (the default rule).
    pub chosen_by: ChosenBy,
    /// Case ids, in case order.
    pub cases: Vec<String>,
}

/// The data set as the report's appendix summarises it, SI units.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct VesselSummary {
    pub name: String,
    /// Length L [m].
    pub length_m: f64,
    /// Largest breadth of the hull sections [m].
    pub beam_m: f64,
    /// Mass m [kg].
    pub mass_kg: f64,
    /// Weight minus buoyancy [N].
    pub weight_minus_buoyancy_n: f64,
    /// Centre of gravity (xG, yG, zG), body axes [m].
    pub cg_m: [f64; 3],
    /// Centre of buoyancy (xB, yB, zB), body axes [m].
    pub cb_m: [f64; 3],
    /// Propeller diameter [m].
    pub propeller_diameter_m: f64,
    /// Largest shaft speed [rpm].
    pub max_shaft_speed_rpm: f64,
    /// Largest shaft torque [N m].
    pub max_torque_nm: f64,
    /// Self-propulsion advance ratio J_ss [-].
    pub j_ss: f64,
    /// Stern-plane arrangement (`Cross`, `X`, ...).
    pub stern_configuration: String,
    /// Largest plane deflection [rad].
    pub max_deflection_rad: f64,
    /// The key coefficients ([`KEY_COEFFICIENTS`]) the data set has, in that order.
    pub coefficients: Vec<Coefficient>,
    /// Every non-zero hydrodynamic coefficient of the data set, in the order of the key table
    /// ([`COEFFICIENT_KEYS`]), so that a design iteration can say which values changed (absent
    /// from the results of earlier versions).
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub hydrodynamics: Vec<Coefficient>,
    /// The ballast section (docs/model.md Sec. 16), when the data set has one.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub ballast: Option<BallastSummary>,
}

/// The tank groups and compartments of a data set's ballast section.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct BallastSummary {
    pub tank_groups: Vec<TankGroupSummary>,
    pub compartments: Vec<CompartmentSummary>,
}

/// One main-ballast-tank group and its air bank.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct TankGroupSummary {
    pub name: String,
    /// Floodable volume V_k [m^3].
    pub volume_m3: f64,
    /// Air bank volume V_b [m^3].
    pub bank_volume_m3: f64,
    /// Initial bank pressure p_b0 [Pa].
    pub bank_pressure_pa: f64,
}

/// One floodable compartment.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct CompartmentSummary {
    pub name: String,
    /// Floodable volume V_c [m^3].
    pub volume_m3: f64,
    /// Compartment point a_c, body axes [m].
    pub at_m: [f64; 3],
}

/// One hydrodynamic coefficient of the data set (non-dimensional, as the file writes it).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Coefficient {
    pub key: String,
    pub value: f64,
}

/// Coefficients the summary keeps (the linear manoeuvring derivatives and the control
/// derivatives), where the data set format has them.
pub const KEY_COEFFICIENTS: [&str; 16] = [
    "X_uu", "X_udot", "Y_v", "Y_r", "N_v", "N_r", "Z_w", "Z_q", "M_w", "M_q", "Y_dr", "N_dr",
    "Z_ds", "M_ds", "Z_db", "M_db",
];

impl VesselSummary {
    /// The summary of the validated data set `v`.
    pub fn of(v: &Vessel) -> VesselSummary {
        let d = &v.data;
        let beam = d
            .hull_sections
            .iter()
            .map(|s| s.breadth)
            .fold(0.0, f64::max);
        VesselSummary {
            name: d.name.clone(),
            length_m: d.length,
            beam_m: beam,
            mass_kg: d.mass,
            weight_minus_buoyancy_n: d.weight - d.buoyancy,
            cg_m: d.cg,
            cb_m: d.cb,
            propeller_diameter_m: d.propeller.diameter,
            max_shaft_speed_rpm: d.propeller.n_max_rpm,
            max_torque_nm: d.propeller.q_max,
            j_ss: v.j_ss,
            stern_configuration: format!("{:?}", d.control_surfaces.stern_configuration),
            max_deflection_rad: d.control_surfaces.delta_max,
            coefficients: KEY_COEFFICIENTS
                .iter()
                .filter_map(|k| {
                    d.hydro.get(k).map(|value| Coefficient {
                        key: k.to_string(),
                        value,
                    })
                })
                .collect(),
            hydrodynamics: COEFFICIENT_KEYS
                .iter()
                .filter_map(|k| {
                    d.hydro
                        .get(k)
                        .filter(|value| *value != 0.0)
                        .map(|value| Coefficient {
                            key: k.to_string(),
                            value,
                        })
                })
                .collect(),
            ballast: d.ballast.as_ref().map(|b| BallastSummary {
                tank_groups: b
                    .tanks
                    .iter()
                    .map(|t| TankGroupSummary {
                        name: t.name.clone(),
                        volume_m3: t.volume,
                        bank_volume_m3: t.air.bottle_volume,
                        bank_pressure_pa: t.air.pressure,
                    })
                    .collect(),
                compartments: b
                    .compartments
                    .iter()
                    .map(|c| CompartmentSummary {
                        name: c.name.clone(),
                        volume_m3: c.volume,
                        at_m: c.at,
                    })
                    .collect(),
            }),
        }
    }
}

/// Writes each case through `serde_json::Value`, whose objects keep their keys sorted: the form
/// results.json has always had.
fn canonical<S: Serializer>(cases: &[CaseRecord], s: S) -> Result<S::Ok, S::Error> {
    let values = cases
        .iter()
        .map(serde_json::to_value)
        .collect::<Result<Vec<_>, _>>()
        .map_err(serde::ser::Error::custom)?;
    values.serialize(s)
}

/// Why a `results.json` cannot be read.
#[derive(Debug, thiserror::Error)]
pub enum ResultsError {
    #[error("{}: cannot read: {source}", path.display())]
    Io {
        path: PathBuf,
        #[source]
        source: std::io::Error,
    },
    /// Not JSON, or not the shape of a results record; `at` is the JSON path of the problem.
    #[error("{}: not a subsim results.json: at `{at}`: {message}", path.display())]
    Shape {
        path: PathBuf,
        at: String,
        message: String,
    },
}

/// `timings.json`: wall times, which differ between runs.
#[derive(Debug, Clone, Serialize, Deserialize, Default)]
pub struct Timings {
    /// The whole `subsim run`, from start to the report written [s].
    pub wall_s: f64,
    pub jobs: usize,
    /// Rendering the report [s] (0 for a merge, which renders none).
    #[serde(default)]
    pub report_s: f64,
    pub cases: Vec<CaseTiming>,
}

/// One case's wall time and how it divides into stages.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct CaseTiming {
    pub id: String,
    /// The whole case [s].
    pub wall_s: f64,
    /// Integration, sampling included [s].
    #[serde(default)]
    pub simulate_s: f64,
    /// Metrics, reference comparison and localisation, verdicts [s].
    #[serde(default)]
    pub metrics_s: f64,
    /// Writing trace.csv and trace.mcap (0 when the case keeps no trace) [s].
    #[serde(default)]
    pub write_s: f64,
}

impl CaseTiming {
    /// The timing of a case that just ran.
    pub fn of(r: &CaseResult) -> CaseTiming {
        CaseTiming {
            id: r.record.id.clone(),
            wall_s: r.wall_s,
            simulate_s: r.stages.simulate_s,
            metrics_s: r.stages.metrics_s,
            write_s: r.stages.write_s,
        }
    }
}

impl Results {
    /// The record of `results` (sorted by case index) of `campaign`.
    pub fn new(campaign: &Campaign, results: &[CaseResult], shard: Option<String>) -> Results {
        let cases: Vec<CaseRecord> = results.iter().map(|r| r.record.clone()).collect();
        Results {
            totals: totals(&cases),
            cases,
            ..Results::head(campaign, shard, Totals::default())
        }
    }

    /// Everything of the record of a run of `campaign` but its cases (`cases` empty), with the
    /// totals `totals` of those cases: what [`super::files::RunFiles`] writes around the case
    /// records it streamed.
    pub fn head(campaign: &Campaign, shard: Option<String>, totals: Totals) -> Results {
        Results {
            subsim_version: env!("CARGO_PKG_VERSION").to_string(),
            campaign: campaign.name.clone(),
            campaign_file: campaign.file.display().to_string(),
            campaign_sha256: campaign.sha256.clone(),
            vessel: campaign.vessel.vessel.data.name.clone(),
            vessel_file: campaign.vessel_file.display().to_string(),
            vessel_sha256: campaign.vessel.sha256.clone(),
            vessel_summary: Some(VesselSummary::of(&campaign.vessel.vessel)),
            total_cases: campaign.case_count(),
            shard,
            totals,
            analytic: serde_json::to_value(crate::metrics::analytic(&campaign.vessel.vessel))
                .unwrap_or_default(),
            manoeuvres: campaign.manoeuvres.iter().map(|m| m.name.clone()).collect(),
            plotted: Some(
                campaign
                    .manoeuvres
                    .iter()
                    .map(|m| PlottedCases {
                        manoeuvre: m.name.clone(),
                        chosen_by: m.plotted.chosen_by,
                        cases: m.plotted.cases.clone(),
                    })
                    .collect(),
            ),
            cases: Vec::new(),
        }
    }

    /// A copy of everything but the cases (`cases` empty).
    pub fn clone_head(&self) -> Results {
        Results {
            subsim_version: self.subsim_version.clone(),
            campaign: self.campaign.clone(),
            campaign_file: self.campaign_file.clone(),
            campaign_sha256: self.campaign_sha256.clone(),
            vessel: self.vessel.clone(),
            vessel_file: self.vessel_file.clone(),
            vessel_sha256: self.vessel_sha256.clone(),
            vessel_summary: self.vessel_summary.clone(),
            total_cases: self.total_cases,
            shard: self.shard.clone(),
            totals: self.totals,
            analytic: self.analytic.clone(),
            manoeuvres: self.manoeuvres.clone(),
            plotted: self.plotted.clone(),
            cases: Vec::new(),
        }
    }

    /// Recomputes `totals` from the cases (after a merge).
    pub fn retotal(&mut self) {
        self.totals = totals(&self.cases);
    }

    /// The campaign's exit code (0, 1 or 3: [`Totals::exit_code`]) of the cases held.
    pub fn exit_code(&self) -> u8 {
        totals(&self.cases).exit_code()
    }

    /// Reads a `results.json`.
    pub fn read(path: &Path) -> Result<Results, ResultsError> {
        let file = std::fs::File::open(path).map_err(|source| ResultsError::Io {
            path: path.to_path_buf(),
            source,
        })?;
        // Read through a buffer rather than into one string: the text of a large sweep would
        // sit in memory beside its records.
        let de = &mut serde_json::Deserializer::from_reader(std::io::BufReader::new(file));
        serde_path_to_error::deserialize(de).map_err(|e| shape(path, &e))
    }

    /// Parses the text of a `results.json`; `path` names it in errors.
    pub fn parse(path: &Path, text: &str) -> Result<Results, ResultsError> {
        let de = &mut serde_json::Deserializer::from_str(text);
        serde_path_to_error::deserialize(de).map_err(|e| shape(path, &e))
    }
}

impl Results {
    /// Reads a `results.json` one case record at a time, for a reader that need not hold them
    /// all (the report of a large sweep): `each` gets the records in file order, and the rest
    /// of the file is returned with no cases. Errors as [`Results::read`]; a case record of the
    /// wrong shape is reported at its JSON path (`cases[3].verdicts[0].status`) before `each`
    /// sees it.
    pub fn read_each(
        path: &Path,
        each: &mut dyn FnMut(CaseRecord),
    ) -> Result<Results, ResultsError> {
        let de = &mut serde_json::Deserializer::from_reader(Results::open(path)?);
        let mut track = serde_path_to_error::Track::new();
        let mut stopped = false;
        let each = &mut |c| {
            each(c);
            ControlFlow::Continue(())
        };
        let head = serde::de::DeserializeSeed::deserialize(
            Streamed {
                each,
                stopped: &mut stopped,
            },
            serde_path_to_error::Deserializer::new(&mut *de, &mut track),
        )
        .and_then(|head| de.end().map(|()| head))
        .map_err(|e| shape(path, &serde_path_to_error::Error::new(track.path(), e)))?;
        // The fields besides the cases are few and small: read as a value, then typed.
        serde_path_to_error::deserialize(serde_json::Value::Object(head))
            .map_err(|e| shape(path, &e))
    }

    /// Hands the case records of a `results.json` that [`Results::read_each`] read before to
    /// `each` again, in file order; faster, as a reader that read the file before need not
    /// track JSON paths (an error names the file and the position only).
    pub fn read_each_again(
        path: &Path,
        each: &mut dyn FnMut(CaseRecord),
    ) -> Result<(), ResultsError> {
        Results::read_each_until(path, &mut |c| {
            each(c);
            ControlFlow::Continue(())
        })
    }

    /// As [`Results::read_each_again`], but the pass ends, without reading the rest of the
    /// file, at the first record for which `each` breaks: for a reader that wants the records
    /// of a stretch of case indices (one manoeuvre's cases).
    pub fn read_each_until(
        path: &Path,
        each: &mut dyn FnMut(CaseRecord) -> ControlFlow<()>,
    ) -> Result<(), ResultsError> {
        let de = &mut serde_json::Deserializer::from_reader(Results::open(path)?);
        let mut stopped = false;
        let read = serde::de::DeserializeSeed::deserialize(
            Streamed {
                each,
                stopped: &mut stopped,
            },
            &mut *de,
        )
        .and_then(|_| de.end());
        match read {
            Err(_) if stopped => Ok(()),
            read => read.map_err(|e| ResultsError::Shape {
                path: path.to_path_buf(),
                at: String::new(),
                message: e.to_string(),
            }),
        }
    }

    fn open(path: &Path) -> Result<std::io::BufReader<std::fs::File>, ResultsError> {
        let file = std::fs::File::open(path).map_err(|source| ResultsError::Io {
            path: path.to_path_buf(),
            source,
        })?;
        Ok(std::io::BufReader::new(file))
    }
}

/// The top level of a `results.json` whose `cases` go to a callback one by one; the other
/// fields are kept as JSON values (with an empty `cases` array when the file has the key).
struct Streamed<'f> {
    each: &'f mut dyn FnMut(CaseRecord) -> ControlFlow<()>,
    /// Set when `each` broke off the pass (which then ends in an error to unwind the parser).
    stopped: &'f mut bool,
}

impl<'de> serde::de::DeserializeSeed<'de> for Streamed<'_> {
    type Value = serde_json::Map<String, serde_json::Value>;

    fn deserialize<D: serde::Deserializer<'de>>(self, d: D) -> Result<Self::Value, D::Error> {
        d.deserialize_map(self)
    }
}

impl<'de> serde::de::Visitor<'de> for Streamed<'_> {
    type Value = serde_json::Map<String, serde_json::Value>;

    fn expecting(&self, f: &mut std::fmt::Formatter) -> std::fmt::Result {
        f.write_str("a results.json object")
    }

    fn visit_map<A: serde::de::MapAccess<'de>>(self, mut map: A) -> Result<Self::Value, A::Error> {
        let mut head = serde_json::Map::new();
        while let Some(key) = map.next_key::<String>()? {
            if key == "cases" {
                map.next_value_seed(EachCase {
                    each: &mut *self.each,
                    stopped: &mut *self.stopped,
                })?;
                head.insert(key, serde_json::Value::Array(Vec::new()));
            } else {
                head.insert(key, map.next_value()?);
            }
        }
        Ok(head)
    }
}

/// The `cases` array, handed on record by record.
struct EachCase<'f> {
    each: &'f mut dyn FnMut(CaseRecord) -> ControlFlow<()>,
    stopped: &'f mut bool,
}

impl<'de> serde::de::DeserializeSeed<'de> for EachCase<'_> {
    type Value = ();

    fn deserialize<D: serde::Deserializer<'de>>(self, d: D) -> Result<(), D::Error> {
        d.deserialize_seq(self)
    }
}

impl<'de> serde::de::Visitor<'de> for EachCase<'_> {
    type Value = ();

    fn expecting(&self, f: &mut std::fmt::Formatter) -> std::fmt::Result {
        f.write_str("an array of case records")
    }

    fn visit_seq<A: serde::de::SeqAccess<'de>>(self, mut seq: A) -> Result<(), A::Error> {
        while let Some(c) = seq.next_element::<CaseRecord>()? {
            if (self.each)(c).is_break() {
                *self.stopped = true;
                return Err(serde::de::Error::custom("pass ended by the reader"));
            }
        }
        Ok(())
    }
}

fn shape(path: &Path, e: &serde_path_to_error::Error<serde_json::Error>) -> ResultsError {
    ResultsError::Shape {
        path: path.to_path_buf(),
        at: e.path().to_string(),
        message: e.inner().to_string(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_vessel_summary_records_the_ballast_section() {
        let path = std::path::PathBuf::from(env!("CARGO_MANIFEST_DIR"))
            .join("coefficients/flipper_topolino.yaml");
        let mut v = crate::dataset::load_vessel(&path).unwrap().vessel;
        let b = VesselSummary::of(&v).ballast.expect("a ballast section");
        let names: Vec<&str> = b.tank_groups.iter().map(|t| t.name.as_str()).collect();
        assert_eq!(names, ["fwd", "aft"]);
        let data = v.data.ballast.as_ref().unwrap();
        assert_eq!(b.tank_groups[1].volume_m3, data.tanks[1].volume);
        assert_eq!(b.compartments[0].name, "engine_room");
        assert_eq!(b.compartments[0].at_m, data.compartments[0].at);
        // without the section the summary has no `ballast` field at all
        v.data.ballast = None;
        let json = serde_json::to_value(VesselSummary::of(&v)).unwrap();
        assert!(json.get("ballast").is_none());
    }

    #[test]
    fn a_bad_record_names_the_file_and_the_json_path() {
        let path = Path::new("out/results.json");
        let text = r#"{"subsim_version": "0.1.0", "campaign": "c", "campaign_file": "c.yaml",
            "campaign_sha256": "11", "vessel": "v", "vessel_file": "v.yaml", "vessel_sha256": "aa",
            "total_cases": 1, "shard": null, "totals": {}, "manoeuvres": ["m"],
            "cases": [{"index": 0, "id": "c", "manoeuvre": "m", "outcome": {"kind": "completed"},
                "counters": {"steps": "many"}}]}"#;
        let e = Results::parse(path, text).expect_err("steps is not a number");
        let m = e.to_string();
        assert!(
            m.starts_with("out/results.json: not a subsim results.json: at `cases[0].counters.steps`: invalid type"),
            "{m}"
        );
        let dir = std::env::temp_dir().join(format!("subsim-read-each-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let file = dir.join("results.json");
        std::fs::write(&file, text).unwrap();
        let e = Results::read_each(&file, &mut |_| {}).expect_err("steps is not a number");
        assert!(
            e.to_string()
                .contains("not a subsim results.json: at `cases[0].counters.steps`: invalid type"),
            "{e}"
        );
        let good = text.replace(r#""counters": {"steps": "many"}"#, r#""kind": "k""#);
        std::fs::write(&file, &good).unwrap();
        let mut steps = Vec::new();
        let head = Results::read_each(&file, &mut |c| steps.push(c.counters.steps)).unwrap();
        let whole = Results::parse(path, &good).unwrap();
        assert_eq!(steps, [0]);
        assert!(head.cases.is_empty());
        assert_eq!(
            (head.campaign, head.manoeuvres),
            (whole.campaign, whole.manoeuvres)
        );
        std::fs::remove_dir_all(&dir).unwrap();
        let e = Results::parse(path, "{").expect_err("not JSON");
        assert!(e.to_string().starts_with("out/results.json: "), "{e}");
        let e = Results::read(Path::new("/nonexistent/results.json")).expect_err("no file");
        assert!(
            e.to_string()
                .starts_with("/nonexistent/results.json: cannot read"),
            "{e}"
        );
    }
}
