//! The files of a run: results.json, timings.json and junit.xml (the verdicts mapped by
//! [`super::junit`]).
//!
//! They are written as the cases finish, in case order ([`RunFiles`]): each case's record,
//! test cases and timing go to spill files in the output folder, only the totals stay in
//! memory, and at the end each file is assembled (its head, then the spilled cases) into a
//! temporary file renamed into place. The bytes are those of serializing the whole [`Results`]
//! and [`Timings`] at once (pretty JSON, each case record in canonical form), so a streamed run,
//! a merge ([`write_all`]) and any number of threads give the same files.

use std::io::Write;
use std::path::{Path, PathBuf};

use serde::Serialize;

use super::case_result::CaseResult;
use super::junit::case_tests;
use super::record::{CaseRecord, CaseStatus, Totals};
use super::results::{CaseTiming, Results, Timings};
use crate::output::junit::{JunitCase, JunitStream};
use crate::output::{AtomicFile, OutputError, Spill};

/// What one case adds to the files, made on the case's thread (serializing in parallel).
#[derive(Debug)]
pub struct CaseFiles {
    /// The record as an element of results.json's `cases` (indented, no separator).
    json: String,
    manoeuvre: String,
    tests: Vec<JunitCase>,
    /// The entry of timings.json's `cases`, when the case ran in this process.
    timing: Option<String>,
    /// The lines the run's summary prints for a case that did not pass (empty when it did).
    summary: String,
    record_totals: Totals,
}

impl CaseFiles {
    /// The parts of a case that just ran, whose record in canonical form is `value` (from
    /// [`canonical`], which the case manifest shares).
    pub fn of(r: &CaseResult, value: &serde_json::Value) -> Result<CaseFiles, OutputError> {
        let mut files = CaseFiles::of_value(&r.record, value)?;
        let timing = CaseTiming::of(r);
        files.timing = Some(element(&timing, "timings.json")?);
        Ok(files)
    }

    /// The parts of a case record (results.json and junit.xml; no timing).
    pub fn of_record(c: &CaseRecord) -> Result<CaseFiles, OutputError> {
        CaseFiles::of_value(c, &canonical(c)?)
    }

    /// The parts of record `c`, `value` its canonical form.
    fn of_value(c: &CaseRecord, value: &serde_json::Value) -> Result<CaseFiles, OutputError> {
        let mut summary = String::new();
        if c.status() != CaseStatus::Pass {
            summary = format!("{:<6} {}: {}\n", c.status(), c.id, c.outcome.describe());
            for v in c.verdicts.iter().filter(|v| v.fails_campaign()) {
                summary.push_str(&format!("         {}: {}\n", v.id, v.summary()));
            }
        }
        let mut record_totals = Totals::default();
        record_totals.add(c);
        Ok(CaseFiles {
            json: element(value, "results.json")?,
            manoeuvre: c.manoeuvre.clone(),
            tests: case_tests(c),
            timing: None,
            summary,
            record_totals,
        })
    }
}

/// A case record in canonical form: through `serde_json::Value`, whose objects keep their keys
/// sorted.
pub fn canonical(c: &CaseRecord) -> Result<serde_json::Value, OutputError> {
    serde_json::to_value(c).map_err(|source| OutputError::Json {
        path: PathBuf::from("results.json"),
        source,
    })
}

/// `value` as pretty JSON indented as an element of a top-level object's array (4 spaces; JSON
/// text never holds a raw line break, so indenting every line is exact).
fn element(value: &impl Serialize, file: &str) -> Result<String, OutputError> {
    let text = serde_json::to_string_pretty(value).map_err(|source| OutputError::Json {
        path: PathBuf::from(file),
        source,
    })?;
    let mut out = String::with_capacity(text.len() + text.len() / 8);
    for (i, line) in text.split('\n').enumerate() {
        if i > 0 {
            out.push('\n');
        }
        out.push_str("    ");
        out.push_str(line);
    }
    Ok(out)
}

/// A JSON array of elements written to a spill file one at a time.
#[derive(Debug)]
struct SpilledArray {
    spill: Spill,
    items: usize,
}

impl SpilledArray {
    fn new(dir: &Path, name: &str) -> Result<SpilledArray, OutputError> {
        Ok(SpilledArray {
            spill: Spill::create(dir, name)?,
            items: 0,
        })
    }

    fn push(&mut self, element: &str) -> Result<(), OutputError> {
        if self.items > 0 {
            self.spill.append(b",\n")?;
        }
        self.spill.append(element.as_bytes())?;
        self.items += 1;
        Ok(())
    }

    /// Writes `head` (whose last field is the empty array `cases`) as pretty JSON to `path`
    /// atomically, with the spilled elements as that array.
    fn write(&mut self, path: &Path, head: &impl Serialize) -> Result<(), OutputError> {
        self.write_pending(path, head)?.commit()
    }

    /// Writes the file like [`write`](Self::write) under its temporary name only (flushed, so
    /// complete on disk there); it takes its name on [`AtomicFile::commit`].
    fn write_pending(
        &mut self,
        path: &Path,
        head: &impl Serialize,
    ) -> Result<AtomicFile, OutputError> {
        let json = |source| OutputError::Json {
            path: path.to_path_buf(),
            source,
        };
        let text = serde_json::to_string_pretty(head).map_err(json)?;
        let Some(stem) = text.strip_suffix("\"cases\": []\n}") else {
            return Err(json(serde::ser::Error::custom(
                "the last field is not an empty `cases` array",
            )));
        };
        let io = |e| OutputError::io(path, "write", e);
        let mut file = AtomicFile::create(path)?;
        file.write_all(stem.as_bytes()).map_err(io)?;
        if self.items == 0 {
            file.write_all(b"\"cases\": []\n}\n").map_err(io)?;
        } else {
            file.write_all(b"\"cases\": [\n").map_err(io)?;
            self.spill.copy_all(&mut file)?;
            file.write_all(b"\n  ]\n}\n").map_err(io)?;
        }
        file.flush().map_err(io)?;
        Ok(file)
    }
}

/// results.json, junit.xml and timings.json of a run, fed case by case in case order.
#[derive(Debug)]
pub struct RunFiles {
    out: PathBuf,
    results: SpilledArray,
    timings: SpilledArray,
    junit: Option<JunitStream>,
    summary: Spill,
    totals: Totals,
}

impl RunFiles {
    /// Starts the files of campaign `campaign` (its manoeuvres `manoeuvres`, the suites of
    /// junit.xml) in the output folder `out`.
    pub fn new(out: &Path, campaign: &str, manoeuvres: &[String]) -> Result<RunFiles, OutputError> {
        Ok(RunFiles {
            out: out.to_path_buf(),
            results: SpilledArray::new(out, "results.json")?,
            timings: SpilledArray::new(out, "timings.json")?,
            junit: Some(JunitStream::new(campaign, manoeuvres, out)?),
            summary: Spill::create(out, "summary")?,
            totals: Totals::default(),
        })
    }

    /// Adds the next case (in case order).
    pub fn push(&mut self, c: &CaseFiles) -> Result<(), OutputError> {
        self.results.push(&c.json)?;
        if let Some(t) = &c.timing {
            self.timings.push(t)?;
        }
        if let Some(junit) = &mut self.junit {
            for t in &c.tests {
                junit.push(&c.manoeuvre, t)?;
            }
        }
        self.summary.append(c.summary.as_bytes())?;
        let t = c.record_totals;
        let s = &mut self.totals;
        s.cases += t.cases;
        s.errors += t.errors;
        s.fail += t.fail;
        s.pass += t.pass;
        s.verdicts_failed += t.verdicts_failed;
        s.verdicts_not_reached += t.verdicts_not_reached;
        Ok(())
    }

    /// Adds a timing that came without its case (a merge).
    pub fn push_timing(&mut self, t: &CaseTiming) -> Result<(), OutputError> {
        self.timings.push(&element(t, "timings.json")?)
    }

    /// The totals of the cases so far.
    pub fn totals(&self) -> Totals {
        self.totals
    }

    /// Writes junit.xml and results.json (`head`, see [`Results::head`], with the cases added);
    /// results.json is complete under its temporary name ([`PendingResults::path`]) and takes
    /// its name when the caller commits it, after every other output of the run: its presence
    /// marks a complete output folder.
    pub fn write_results(&mut self, head: &Results) -> Result<PendingResults, OutputError> {
        if let Some(junit) = self.junit.take() {
            junit.commit(self.out.join("junit.xml"))?;
        }
        let file = self
            .results
            .write_pending(&self.out.join("results.json"), head)?;
        Ok(PendingResults { file })
    }

    /// Writes timings.json (`head` with the timings added); may be called again.
    pub fn write_timings(&mut self, head: &Timings) -> Result<(), OutputError> {
        self.timings.write(&self.out.join("timings.json"), head)
    }

    /// Copies the summary lines of the cases that did not pass to `to`.
    pub fn copy_summary(&mut self, to: &mut dyn Write) -> Result<(), OutputError> {
        self.summary.copy_all(to)
    }
}

/// results.json written in full under its temporary name, waiting for the rest of the run.
#[derive(Debug)]
pub struct PendingResults {
    file: AtomicFile,
}

impl PendingResults {
    /// Where the complete results.json can be read before it is committed.
    pub fn path(&self) -> &Path {
        self.file.tmp_path()
    }

    /// Renames results.json into place.
    pub fn commit(self) -> Result<(), OutputError> {
        self.file.commit()
    }
}

/// Writes junit.xml, timings.json and results.json (last) of `results` and `timings` into
/// `out`.
pub fn write_all(out: &Path, results: &Results, timings: &Timings) -> Result<(), OutputError> {
    let mut files = RunFiles::new(out, &results.campaign, &results.manoeuvres)?;
    for c in &results.cases {
        files.push(&CaseFiles::of_record(c)?)?;
    }
    for t in &timings.cases {
        files.push_timing(t)?;
    }
    let pending = files.write_results(&results.clone_head())?;
    files.write_timings(&Timings {
        cases: Vec::new(),
        ..timings.clone()
    })?;
    pending.commit()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::campaign::junit::junit_report;
    use crate::output::write_json_atomic;

    fn results() -> Results {
        let verdict = |status: &str| {
            serde_json::json!({"id": "R1", "metric": "advance_m", "unit": "m", "value": 1.5,
                "limit": {"op": "<=", "value": 2.0}, "limit_text": "<= 2 m", "margin": 0.5,
                "status": status, "severity": "required", "note": "a <note> & \"quote\""})
        };
        let case = |i: usize, m: &str, outcome: serde_json::Value, verdicts| {
            serde_json::json!({"index": i, "id": format!("{m}-{i}"), "manoeuvre": m,
                "kind": "turning_circle", "params": {"speed_kn": 4, "rudder_deg": -35.5},
                "outcome": outcome, "verdicts": verdicts,
                "metrics": {"advance_m": 1.5, "tactical_diameter_m": null}})
        };
        let done = serde_json::json!({"kind": "completed"});
        serde_json::from_value(serde_json::json!({
        "subsim_version": "0.1.0", "campaign": "c & d", "campaign_file": "c.yaml",
        "campaign_sha256": "11", "vessel": "v", "vessel_file": "v.yaml",
        "vessel_sha256": "aa", "total_cases": 4, "shard": null,
        "totals": {"cases": 3, "fail": 1, "pass": 1, "errors": 1},
        "manoeuvres": ["turn", "empty", "zig"],
        "cases": [
            case(0, "turn", done.clone(), serde_json::json!([verdict("pass")])),
            case(1, "zig", done, serde_json::json!([verdict("fail")])),
            case(2, "turn", serde_json::json!({"kind": "diverged", "t": 1.25,
                "reason": "non-finite state"}), serde_json::json!([])),
        ]}))
        .expect("a results record")
    }

    #[test]
    fn the_streamed_files_are_the_whole_records_serialized_at_once() {
        let dir = std::env::temp_dir().join(format!("subsim-files-{}", std::process::id()));
        let (streamed, whole) = (dir.join("streamed"), dir.join("whole"));
        for d in [&streamed, &whole] {
            let _ = std::fs::remove_dir_all(d);
            std::fs::create_dir_all(d).expect("dir");
        }
        let r = results();
        let timings = Timings {
            wall_s: 1.5,
            jobs: 2,
            report_s: 0.25,
            cases: vec![CaseTiming {
                id: "turn-0".into(),
                wall_s: 0.125,
                simulate_s: 0.1,
                metrics_s: 0.0,
                write_s: 1e-3,
            }],
        };
        write_all(&streamed, &r, &timings).expect("streamed");
        write_json_atomic(whole.join("results.json"), &r).expect("results");
        write_json_atomic(whole.join("timings.json"), &timings).expect("timings");
        crate::output::junit::write_junit(whole.join("junit.xml"), &junit_report(&r))
            .expect("junit");
        for f in ["results.json", "timings.json", "junit.xml"] {
            let a = std::fs::read_to_string(streamed.join(f)).expect("streamed file");
            let b = std::fs::read_to_string(whole.join(f)).expect("whole file");
            assert_eq!(a, b, "{f}");
        }
        let mut names: Vec<_> = std::fs::read_dir(&streamed)
            .expect("dir")
            .map(|e| e.expect("entry").file_name())
            .collect();
        names.sort();
        assert_eq!(
            names,
            ["junit.xml", "results.json", "timings.json"],
            "no spill left"
        );
        // No case at all: the empty arrays of a whole record.
        let empty = Results {
            cases: Vec::new(),
            ..r.clone_head()
        };
        let no_timings = Timings {
            cases: Vec::new(),
            ..timings
        };
        write_all(&streamed, &empty, &no_timings).expect("streamed");
        write_json_atomic(whole.join("results.json"), &empty).expect("results");
        write_json_atomic(whole.join("timings.json"), &no_timings).expect("timings");
        for f in ["results.json", "timings.json"] {
            let a = std::fs::read_to_string(streamed.join(f)).expect("streamed file");
            let b = std::fs::read_to_string(whole.join(f)).expect("whole file");
            assert_eq!(a, b, "{f}");
        }
        let _ = std::fs::remove_dir_all(&dir);
    }
}
