//! Property tests (proptest) of the four readers of user input, besides the mutation fuzzer of
//! tests/fuzz.rs: inputs generated from the readers' own vocabulary (limit tokens, YAML
//! fragments, numbers of every size, reference-file lines) must give `Ok` or a located `Err`,
//! never a panic; a limit that parses evaluates without panicking for any L and V, and every
//! error of a campaign names the file. The case counts are fixed and the generator's seed is
//! proptest's deterministic default, so the run is bounded (a few seconds in release builds).

mod common;

use proptest::prelude::*;
use proptest::test_runner::{Config, RngAlgorithm, TestRng, TestRunner};

use common::{root, tempdir};
use subsim::campaign::limit::{Context, Limit};

/// A runner with `cases` cases and a fixed seed: the same inputs every run.
fn runner(cases: u32) -> TestRunner {
    let config = Config {
        cases,
        failure_persistence: None,
        ..Config::default()
    };
    TestRunner::new_with_rng(config, TestRng::deterministic_rng(RngAlgorithm::ChaCha))
}

/// Tokens limits are written with, hostile ones included.
const LIMIT_TOKENS: &[&str] = &[
    "<=", ">=", "<", ">", "==", "between", "and", "..", "(", ")", ",", "+", "-", "*", "/", "^",
    "L", "V", "clamp", "min", "max", "abs", "sqrt", "5", "0", "0.5", "1e308", "-1e308", "1e-320",
    "nan", "inf", "m", "deg", "s", "kn", "m/s", "rpm", "kNm", "%", "-", " ", "é", "\u{0}",
];

fn limit_text() -> impl Strategy<Value = String> {
    prop::collection::vec(prop::sample::select(LIMIT_TOKENS), 0..40).prop_map(|t| t.join(" "))
}

#[test]
fn any_limit_text_parses_or_is_refused_and_evaluates_for_any_boat() {
    let metrics = [
        "tactical_diameter_m",
        "first_overshoot_deg",
        "time_to_90_s",
        "advance_L",
    ];
    runner(4000)
        .run(
            &(limit_text(), 0..metrics.len(), any::<f64>(), any::<f64>()),
            |(text, m, length_m, approach_speed_mps)| {
                match Limit::parse(&text, metrics[m]) {
                    Ok(limit) => {
                        let _ = limit.evaluate(&Context {
                            length_m,
                            approach_speed_mps,
                        });
                    }
                    // A refused limit says where: its column lies within the text.
                    Err(e) => prop_assert!(e.column <= text.chars().count() + 1, "{e}"),
                }
                Ok(())
            },
        )
        .unwrap();
}

/// Values a campaign key may be given, well-formed or not.
fn yaml_value() -> impl Strategy<Value = String> {
    prop_oneof![
        any::<i64>().prop_map(|i| i.to_string()),
        any::<f64>().prop_map(|x| format!("{x:?}")),
        prop::sample::select(vec![
            "true",
            "off",
            "~",
            "''",
            "[]",
            "{}",
            "[1, 2]",
            "\"<= 5 L\"",
            ".nan",
            "-.inf",
            "1e999",
            "*a",
            "&a 3",
            "!!str 5",
            "[[0, 10], [100, -10]]",
            "{depth: hold}",
        ])
        .prop_map(str::to_string),
    ]
}

/// Keys of campaigns and manoeuvres, valid and misspelt.
const KEYS: &[&str] = &[
    "speed_kn",
    "rudder_deg",
    "duration_s",
    "depth_m",
    "sample_s",
    "rtol",
    "deflection_deg",
    "switch_deg",
    "executes",
    "plane",
    "control",
    "ruder_deg",
    "steps",
    "cross_flow",
    "",
];

/// A line of the source snippet under an error (`3 |   - name: m0`, `  |`, ` --> c.yaml:3:5`).
fn snippet_line(l: &str) -> bool {
    let t = l.trim_start();
    let digits = t.trim_start_matches(|c: char| c.is_ascii_digit());
    t.starts_with('|')
        || t.starts_with("-->")
        || (digits.len() < t.len() && digits.starts_with(" |"))
}

/// Manoeuvre kinds, one of them unknown.
const KINDS: &[&str] = &[
    "turning_circle",
    "zigzag",
    "straight_line",
    "step_response",
    "casualty",
    "x",
];

#[test]
fn any_generated_campaign_loads_or_names_the_file_of_every_problem() {
    let dir = tempdir("properties-campaign");
    let vessel = root().join("coefficients/flipper_topolino.yaml");
    let file = dir.join("c.yaml");
    let entry = (
        prop::sample::select(KINDS),
        prop::collection::vec((prop::sample::select(KEYS), yaml_value()), 0..5),
        prop::collection::vec((prop::sample::select(KEYS), yaml_value()), 0..2),
        limit_text(),
    );
    runner(300)
        .run(&prop::collection::vec(entry, 1..3), |entries| {
            let mut text = format!("vessel: {}\nmanoeuvres:\n", vessel.display());
            for (i, (kind, with, sweep, limit)) in entries.iter().enumerate() {
                text.push_str(&format!("  - name: m{i}\n    kind: {kind}\n    with:\n"));
                for (k, v) in with {
                    text.push_str(&format!("      {k}: {v}\n"));
                }
                if !sweep.is_empty() {
                    text.push_str("    sweep:\n");
                    for (k, v) in sweep {
                        text.push_str(&format!("      {k}: [{v}]\n"));
                    }
                }
                text.push_str(&format!(
                    "    requirements:\n      - {{id: R{i}, metric: advance_m, limit: {limit:?}}}\n"
                ));
            }
            std::fs::write(&file, &text).unwrap();
            if let Err(e) = subsim::campaign::plan::load_campaign(&file) {
                let message = e.to_string();
                for line in message.lines().filter(|l| !snippet_line(l)) {
                    prop_assert!(
                        line.contains("c.yaml") || line.contains(".yaml:"),
                        "a problem without its file: {line}\n{text}"
                    );
                }
            }
            Ok(())
        })
        .unwrap();
}

#[test]
fn any_value_in_any_line_of_the_vessel_file_is_read_or_refused_at_a_line() {
    let text = std::fs::read_to_string(root().join("coefficients/flipper_topolino.yaml")).unwrap();
    let lines: Vec<&str> = text.lines().collect();
    runner(400)
        .run(&(0..lines.len(), yaml_value()), |(at, value)| {
            let mut edited: Vec<String> = lines.iter().map(|l| l.to_string()).collect();
            if let Some((key, _)) = edited[at].split_once(':') {
                edited[at] = format!("{key}: {value}");
            }
            let edited = edited.join("\n");
            if let Err(e) = subsim::dataset::parse_vessel(&edited, "boat.yaml") {
                prop_assert!(e.to_string().contains("boat.yaml:"), "{e}");
            }
            Ok(())
        })
        .unwrap();
}

#[test]
fn any_reference_file_of_numbers_and_words_is_read_or_refused() {
    let dir = tempdir("properties-reference");
    let file = dir.join("ref.txt");
    let cell = prop_oneof![
        any::<f64>().prop_map(|x| format!("{x}")),
        prop::sample::select(vec!["nan", "1e999", "-", "t_s", "# t[s]", "", "\u{feff}"])
            .prop_map(str::to_string),
    ];
    let line = prop::collection::vec(cell, 0..30);
    let separator = prop::sample::select(vec![" ", ",", "\t"]);
    runner(400)
        .run(
            &(prop::collection::vec(line, 0..20), separator),
            |(rows, sep)| {
                let text: Vec<String> = rows.iter().map(|r| r.join(sep)).collect();
                std::fs::write(&file, text.join("\n")).unwrap();
                let _ = subsim::compare::read_reference(&file, None);
                Ok(())
            },
        )
        .unwrap();
}
