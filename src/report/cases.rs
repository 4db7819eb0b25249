//! The case records of a `results.json`, read one at a time in case order: the report goes
//! through them a few times (totals and sweep points, plotted cases, table rows) and holds one
//! record at a time, not the whole campaign.

use std::ops::ControlFlow;
use std::path::{Path, PathBuf};

use crate::campaign::record::CaseRecord;
use crate::campaign::results::{Results, ResultsError};

/// The case records of one results file, by case index.
#[derive(Debug)]
pub struct Cases {
    /// The file the records are read from, once per pass.
    file: Option<PathBuf>,
    /// The records, when they are held in memory: given so (a test, a baseline comparison), or
    /// read from a file that does not list them by case index (then sorted here).
    held: Vec<CaseRecord>,
}

impl Cases {
    /// Reads `file` once: `first` gets the records as they come (a record of the wrong shape
    /// is an error naming its JSON path); returns the rest of the file (with no cases), the
    /// records to go through again, and whether `first` saw them all in case order. When it
    /// did not (a file put together by hand), the records are read into memory and sorted, and
    /// the caller starts again from [`Cases::for_each`]; only such records are held.
    pub fn open(
        file: &Path,
        first: &mut dyn FnMut(&CaseRecord),
    ) -> Result<(Results, Cases, bool), ResultsError> {
        let mut last: Option<usize> = None;
        let mut in_order = true;
        let head = Results::read_each(file, &mut |c| {
            in_order &= last.is_none_or(|l| l <= c.index);
            last = Some(c.index);
            if in_order {
                first(&c);
            }
        })?;
        if in_order {
            let cases = Cases {
                file: Some(file.to_path_buf()),
                held: Vec::new(),
            };
            return Ok((head, cases, true));
        }
        let mut all = Results::read(file)?;
        Ok((head, Cases::held(std::mem::take(&mut all.cases)), false))
    }

    /// Records held in memory, sorted by case index here.
    pub fn held(mut cases: Vec<CaseRecord>) -> Cases {
        cases.sort_by_key(|c| c.index);
        Cases {
            file: None,
            held: cases,
        }
    }

    /// Calls `each` with the records by case index until it breaks; the rest of the file is
    /// not read (a section's rows need the records up to its last case only).
    pub fn for_each_until(
        &self,
        each: &mut dyn FnMut(&CaseRecord) -> ControlFlow<()>,
    ) -> Result<(), ResultsError> {
        match &self.file {
            Some(file) => Results::read_each_until(file, &mut |c| each(&c)),
            None => {
                for c in &self.held {
                    if each(c).is_break() {
                        break;
                    }
                }
                Ok(())
            }
        }
    }

    /// Calls `each` with every record, by case index.
    pub fn for_each(&self, each: &mut dyn FnMut(&CaseRecord)) -> Result<(), ResultsError> {
        match &self.file {
            Some(file) => Results::read_each_again(file, &mut |c| each(&c)),
            None => {
                self.held.iter().for_each(each);
                Ok(())
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn records_out_of_case_order_are_sorted() {
        let dir = std::env::temp_dir().join(format!("subsim-cases-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let file = dir.join("results.json");
        let case = |i: usize| {
            format!(
                r#"{{"index": {i}, "id": "c{i}", "manoeuvre": "m", "outcome": {{"kind": "completed"}}}}"#
            )
        };
        let text = format!(
            r#"{{"subsim_version": "0.1.0", "campaign": "c", "campaign_file": "c.yaml",
            "campaign_sha256": "11", "vessel": "v", "vessel_file": "v.yaml", "vessel_sha256": "aa",
            "total_cases": 3, "shard": null, "totals": {{}}, "manoeuvres": ["m"],
            "cases": [{}, {}, {}]}}"#,
            case(0),
            case(2),
            case(1)
        );
        std::fs::write(&file, text).unwrap();
        let mut first = Vec::new();
        let (head, cases, in_order) = Cases::open(&file, &mut |c| first.push(c.index)).unwrap();
        assert!(!in_order);
        assert_eq!(first, [0, 2]);
        assert_eq!(head.manoeuvres, ["m"]);
        let mut again = Vec::new();
        cases.for_each(&mut |c| again.push(c.index)).unwrap();
        assert_eq!(again, [0, 1, 2]);
        let mut until = Vec::new();
        cases
            .for_each_until(&mut |c| {
                until.push(c.index);
                if c.index >= 1 {
                    ControlFlow::Break(())
                } else {
                    ControlFlow::Continue(())
                }
            })
            .unwrap();
        assert_eq!(until, [0, 1]);
        std::fs::remove_dir_all(&dir).unwrap();
    }

    #[test]
    fn a_pass_that_breaks_does_not_read_the_rest_of_the_file() {
        let dir = std::env::temp_dir().join(format!("subsim-until-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let file = dir.join("results.json");
        // The third record is of the wrong shape: a pass that ends at the second never sees it.
        let text = r#"{"subsim_version": "0.1.0", "cases": [
            {"index": 0, "id": "c0", "manoeuvre": "m", "outcome": {"kind": "completed"}},
            {"index": 1, "id": "c1", "manoeuvre": "m", "outcome": {"kind": "completed"}},
            {"index": "two", "id": "c2"}]}"#;
        std::fs::write(&file, text).unwrap();
        let mut seen = Vec::new();
        Results::read_each_until(&file, &mut |c| {
            seen.push(c.index);
            if c.index == 1 {
                ControlFlow::Break(())
            } else {
                ControlFlow::Continue(())
            }
        })
        .unwrap();
        assert_eq!(seen, [0, 1]);
        // Read on, the same file is an error naming it.
        let err = Results::read_each_until(&file, &mut |_| ControlFlow::Continue(())).unwrap_err();
        assert!(err.to_string().contains("results.json"), "{err}");
        std::fs::remove_dir_all(&dir).unwrap();
    }
}
