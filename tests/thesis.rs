//! Reproduce the thesis: every figure of `reference/flipper_topolino/thesis_reported.yaml` from
//! the runs of `campaigns/thesis.yaml` (docs/model.md Sec. 14 inputs), within the stated tolerance of
//! the independent reference implementation's value.

use std::path::PathBuf;

use subsim::campaign::plan::load_campaign;
use subsim::campaign::thesis::{markdown, thesis_table};

#[test]
fn every_reported_thesis_figure_is_reproduced_within_tolerance() {
    let root = PathBuf::from(env!("CARGO_MANIFEST_DIR"));
    let campaign =
        load_campaign(&root.join("campaigns/thesis.yaml")).expect("thesis campaign is valid");
    let text =
        std::fs::read_to_string(root.join("reference/flipper_topolino/thesis_reported.yaml"))
            .unwrap();
    let reported: serde_json::Value = serde_saphyr::from_str(&text).unwrap();
    let rows = thesis_table(&campaign, &reported).expect("table");
    eprintln!("{}", markdown(&rows));
    assert_eq!(rows.len(), 38, "every quantity of the file");
    let misses: Vec<String> = rows
        .iter()
        .filter(|r| !r.pass)
        .map(|r| {
            format!(
                "{} {}: subsim {} vs reference {} (tol {})",
                r.manoeuvre, r.quantity, r.subsim, r.reference, r.tol
            )
        })
        .collect();
    assert!(misses.is_empty(), "{}", misses.join("\n"));
    assert_eq!(
        rows.iter().filter(|r| !r.reached).count(),
        2,
        "two thesis figures are known not to be reached"
    );
}
