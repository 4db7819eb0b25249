//! Prints the thesis reproduction table (docs/thesis.md): every figure of
//! `reference/flipper_topolino/thesis_reported.yaml` against subsim's value for the same run of
//! `campaigns/thesis.yaml`, plus the analytic companions of the data set.
//!
//! `cargo run --release --example thesis_table > docs/thesis-table.md`

use std::path::PathBuf;

use subsim::campaign::plan::load_campaign;
use subsim::campaign::thesis::{markdown, thesis_table};

fn main() {
    let root = PathBuf::from(env!("CARGO_MANIFEST_DIR"));
    let campaign = match load_campaign(&root.join("campaigns/thesis.yaml")) {
        Ok(c) => c,
        Err(e) => {
            eprintln!("error: {e}");
            std::process::exit(2);
        }
    };
    let path = root.join("reference/flipper_topolino/thesis_reported.yaml");
    let reported: serde_json::Value = match std::fs::read_to_string(&path)
        .map_err(|e| e.to_string())
        .and_then(|t| serde_saphyr::from_str(&t).map_err(|e| e.to_string()))
    {
        Ok(v) => v,
        Err(e) => {
            eprintln!("error: {}: {e}", path.display());
            std::process::exit(2);
        }
    };
    match thesis_table(&campaign, &reported) {
        Ok(rows) => {
            print!("{}", markdown(&rows));
            let a = subsim::metrics::analytic(&campaign.vessel.vessel);
            println!("\nAnalytic companions of the data set (linear coefficients):\n");
            for (name, value) in a.iter() {
                println!(
                    "- `{name}`: {}",
                    serde_json::to_string(value).unwrap_or_default()
                );
            }
            if rows.iter().any(|r| !r.pass) {
                std::process::exit(1);
            }
        }
        Err(e) => {
            eprintln!("error: {e}");
            std::process::exit(2);
        }
    }
}
