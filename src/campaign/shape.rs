//! Every shape problem of a campaign file that serde refused: serde stops at the first error,
//! so the file is read again as a tree ([`crate::yaml::tree`]) and checked against the campaign
//! schema ([`super::schema::campaign_schema`]) by [`crate::yaml::schema_check`], which reports
//! every unknown key, wrong kind of value, missing key and duplicate key, each at its own
//! position with its YAML path.
//!
//! The serde error stays the reference: a file with one problem reads as serde puts it, with the
//! source snippet and the YAML path the schema check found; a serde error the schema does not
//! see (on a line where the schema check found nothing) is listed with the others.

use super::schema::campaign_schema;
use crate::yaml::schema_check::{self, SchemaProblem};
use crate::yaml::tree::{self, Pos};
use crate::yaml::{describe, describe_at, plain_message};

/// What is wrong with a campaign file that serde could not read: one described error (with its
/// snippet), or every shape problem in file order.
pub enum Unreadable {
    One(String),
    Many(Vec<SchemaProblem>),
}

/// The problems of `text` (the campaign file `file`), which serde refused with `e`.
pub fn unreadable(file: &str, text: &str, e: &serde_saphyr::Error) -> Unreadable {
    // A syntax error: the tree cannot be read either, and serde's message is the right one.
    let Ok(root) = tree::parse(text) else {
        return Unreadable::One(describe(file, e));
    };
    let mut problems = schema_check::check(&root, &campaign_schema());
    let serde_line = e.location().map(|l| l.line() as usize);
    let seen = |line: usize| problems.iter().any(|p| p.pos.line == line);
    match (problems.len(), serde_line) {
        (0, _) => return Unreadable::One(describe(file, e)),
        (1, Some(line)) if seen(line) => {
            return Unreadable::One(describe_at(file, e, &problems[0].path));
        }
        (_, Some(line)) if !seen(line) => {
            let column = e.location().map_or(1, |l| l.column() as usize);
            problems.push(SchemaProblem {
                pos: Pos { line, column },
                path: String::new(),
                message: plain_message(e),
            });
        }
        _ => {}
    }
    problems.sort();
    Unreadable::Many(problems)
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::path::Path;

    /// The campaign files of the repository (shipped, test and example campaigns).
    fn campaign_files() -> Vec<std::path::PathBuf> {
        let root = Path::new(env!("CARGO_MANIFEST_DIR"));
        let mut files = Vec::new();
        for dir in ["campaigns", "tests/campaigns", "examples/cluster"] {
            let Ok(entries) = std::fs::read_dir(root.join(dir)) else {
                continue;
            };
            for e in entries.flatten() {
                let p = e.path();
                if p.extension().is_some_and(|x| x == "yaml") {
                    files.push(p);
                }
            }
        }
        files.sort();
        files
    }

    #[test]
    fn every_campaign_of_the_repository_meets_the_schema() {
        let files = campaign_files();
        assert!(files.len() >= 6, "{files:?}");
        let schema = campaign_schema();
        for f in files {
            let text = std::fs::read_to_string(&f).unwrap();
            if !text.contains("manoeuvres:") {
                continue; // not a campaign
            }
            let root = tree::parse(&text).unwrap();
            let problems = schema_check::check(&root, &schema);
            assert!(problems.is_empty(), "{}: {problems:?}", f.display());
        }
    }

    fn unreadable_of(text: &str) -> String {
        let e = serde_saphyr::from_str_with_options::<super::super::spec::CampaignSpec>(
            text,
            crate::yaml::options(),
        )
        .unwrap_err();
        match unreadable("c.yaml", text, &e) {
            Unreadable::One(message) => message,
            Unreadable::Many(problems) => problems
                .iter()
                .map(|p| {
                    format!(
                        "c.yaml:{}:{}: {}: {}",
                        p.pos.line, p.pos.column, p.path, p.message
                    )
                })
                .collect::<Vec<_>>()
                .join("\n"),
        }
    }

    #[test]
    fn a_file_with_three_shape_problems_reports_three() {
        let text = "\
vessel: v.yaml
defaults: {depth_m: 200, sampel_s: 0.5}
manoeuvres:
  - name: tc
    kind: turning_circle
    with:
      speed_kn: five
    requirements:
      - {id: R1, metric: tactical_diameter_m, limit: \"<= 5 L\", bogus: 3}
";
        let message = unreadable_of(text);
        let lines: Vec<&str> = message.lines().collect();
        assert_eq!(lines.len(), 3, "{message}");
        assert!(
            lines[0].starts_with("c.yaml:2:26: defaults.sampel_s: unknown key `sampel_s`")
                && lines[0].ends_with("did you mean `sample_s`?"),
            "{message}"
        );
        assert_eq!(
            lines[1],
            "c.yaml:7:17: manoeuvres[0].with.speed_kn: expected a number, found the string \"five\""
        );
        assert!(
            lines[2].starts_with(
                "c.yaml:9:64: manoeuvres[0].requirements[0].bogus: unknown key `bogus`"
            ),
            "{message}"
        );
    }

    #[test]
    fn a_file_with_one_problem_reads_as_serde_puts_it_with_the_snippet() {
        let text =
            "vessel: v.yaml\nmanoeuvres:\n  - name: tc\n    kind: turning_circle\n    wiht: {}\n";
        let message = unreadable_of(text);
        assert!(
            message.starts_with("c.yaml:5:5: manoeuvres[0].wiht: unknown field `wiht`"),
            "{message}"
        );
        assert!(message.contains("did you mean `with`?"), "{message}");
        assert!(message.contains(" --> c.yaml:5:5"), "{message}");
    }

    #[test]
    fn a_syntax_error_is_serde_s_single_message() {
        let text = "vessel: v.yaml\nmanoeuvres: [\n";
        let message = unreadable_of(text);
        assert_eq!(
            message.lines().filter(|l| l.starts_with("c.yaml:")).count(),
            1,
            "{message}"
        );
    }
}
