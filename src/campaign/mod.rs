//! Requirement campaigns, in documented passes: parse ([`spec`]: the YAML as written, with
//! positions) -> validate and plan ([`plan`]: every problem at once, then the ordered, fully
//! resolved cases) -> run ([`runner`]: parallel, ordered by case; [`case_result`]: what a case
//! leaves) -> record ([`results`]: the results.json record; [`files`]: results.json,
//! timings.json, junit.xml).
//!
//! - [`record`]: one case's record ([`record::CaseRecord`]) and the rules every reader of it
//!   shares: its pass / fail / error status, the totals, the outcome text, the exit code.
//! - [`junit`]: how the verdicts of the records map to JUnit test cases.
//!
//! - [`limit`]: the limit strings of requirements (`"<= 5 L"`, `">= 9 kn"`,
//!   `"<= clamp(5 + 0.5*L/V, 10, 20) deg"`): grammar, parser, units, evaluation per case.
//! - [`requirement`]: a requirement as written ([`requirement::RequirementSpec`]), validated
//!   ([`requirement::Requirement`]), and its [`requirement::Verdict`] on one case's metric value.
//! - [`requirement_checks`]: every requirement checked against every case at plan time (its
//!   limit evaluates, the case computes its metric).
//! - [`case_keys`]: the keys a manoeuvre gives its cases, checked against its kind's table.
//! - [`evaluate`]: which metrics a case of each manoeuvre kind gets.
//! - [`plots`]: which cases the report draws the traces of (`plots:`, or the default rule).
//! - [`schema`]: the JSON Schema of the format (`subsim schema`); `shape` checks a file serde
//!   refused against it, to report every shape problem at once.

pub mod case;
pub mod case_keys;
pub mod case_result;
pub mod envelope;
pub mod evaluate;
pub mod files;
pub mod junit;
pub mod limit;
mod ordered_map;
pub mod outcome;
pub mod param_table;
pub mod plan;
pub mod plots;
pub mod record;
pub mod reference;
pub mod requirement;
pub mod requirement_checks;
pub mod results;
pub mod runner;
pub mod schema;
mod shape;
pub mod spec;
pub mod thesis;
pub mod uncertainty;
