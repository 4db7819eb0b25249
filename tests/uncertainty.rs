//! Uncertainty campaigns (issue 12): the `uncertainty` block is validated with located errors
//! and resolves keys and patterns against the vessel file; every case runs its nominal vessel
//! plus the sampled ones, reports P(pass) with its Wilson bound, quantiles and the failed
//! samples, writes `uncertainty/<case id>.csv`, and does so bit for bit whatever `--jobs`.

mod common;

use std::path::{Path, PathBuf};

use common::{root, stderr, subsim, tempdir};
use subsim::campaign::plan::{CampaignError, load_campaign};

/// A campaign file in `dir` with `body` after the vessel line.
fn campaign_file(dir: &Path, body: &str) -> PathBuf {
    let vessel = root().join("coefficients/flipper_topolino.yaml");
    let path = dir.join("c.yaml");
    std::fs::write(&path, format!("vessel: {}\n{body}", vessel.display())).unwrap();
    path
}

const TURN: &str = "manoeuvres:
  - name: turn
    kind: turning_circle
    with: {speed_kn: 8, rudder_deg: 35, duration_s: 120}
    requirements:
      - {id: REQ-ADV, metric: advance_m, limit: \"<= 300 m\"}
";

fn problems(body: &str, name: &str) -> String {
    let dir = tempdir(name);
    match load_campaign(&campaign_file(&dir, body)) {
        Err(CampaignError::Invalid(list)) => list
            .iter()
            .map(ToString::to_string)
            .collect::<Vec<_>>()
            .join("\n"),
        Err(e) => panic!("not a validation error: {e}"),
        Ok(_) => panic!("accepted:\n{body}"),
    }
}

#[test]
fn uncertainty_block_resolves_keys_patterns_and_overrides() {
    let dir = tempdir("uncertainty-resolve");
    let body = format!(
        "uncertainty:
  samples: 16
  coefficients:
    \"hydrodynamics.M_*\": {{rel_sd: 0.1}}
    M_q: {{rel_range: 0.3}}
    cross_flow.Cd: {{rel_sd: 0.2}}
    mass.zG: {{range: [-0.40, -0.33]}}
  correlate: [[M_q, M_w, 0.5]]
{TURN}"
    );
    let c = load_campaign(&campaign_file(&dir, &body)).unwrap_or_else(|e| panic!("{e}"));
    let u = c.manoeuvres[0].uncertainty.as_ref().expect("a plan");
    assert_eq!(u.samples, 16);
    let keys = u.keys();
    assert!(keys.contains(&"hydrodynamics.M_q".to_string()));
    assert!(keys.contains(&"cross_flow.Cd".to_string()));
    assert!(keys.contains(&"mass.zG".to_string()));
    // the pattern covers only the non-zero M coefficients that enter the model
    for k in &keys {
        if let Some(name) = k.strip_prefix("hydrodynamics.") {
            assert!(name.starts_with("M_"), "{k}");
            assert_ne!(name, "M_xi", "not in the model");
            let v = c.vessel.vessel.data.hydro.get(name).unwrap();
            assert_ne!(v, 0.0, "{k}");
        }
    }
    let m_q = u
        .inputs
        .iter()
        .find(|i| i.key == "hydrodynamics.M_q")
        .unwrap();
    assert!(
        m_q.text.starts_with("uniform"),
        "the later entry wins: {}",
        m_q.text
    );
    assert_eq!(u.correlations.len(), 1);
}

#[test]
fn uncertainty_input_errors_are_located() {
    let text = problems(
        &format!(
            "uncertainty:
  samples: 0
  method: latin
  coefficients:
    M_qq: {{rel_sd: 0.1}}
    \"vortex.X*\": {{rel_sd: 0.1}}
    cross_flow.Cd: {{rel_sd: 0.1, sd: 0.2}}
    X_qabsq: {{rel_sd: 0.1}}
    Z_q: {{rel_sd: 0.1}}
  correlate: [[Z_q, Z_w, 0.3]]
{TURN}"
        ),
        "uncertainty-errors",
    );
    eprintln!("{text}");
    for expected in [
        "c.yaml:3:12: uncertainty.samples: expected an integer from 1",
        "uncertainty.method: unknown method `latin`",
        "uncertainty.coefficients.M_qq: unknown vessel-file key `hydrodynamics.M_qq`",
        "uncertainty.coefficients.vortex.X*: the pattern `vortex.X*` matches no key",
        "uncertainty.coefficients.cross_flow.Cd: cross_flow.Cd: expected exactly one of",
        "uncertainty.coefficients.X_qabsq: hydrodynamics.X_qabsq: its nominal value is 0",
        "uncertainty.correlate[0]: `hydrodynamics.Z_w` is not one of the uncertain coefficients",
    ] {
        assert!(text.contains(expected), "missing `{expected}` in\n{text}");
    }
    let text = problems(
        "manoeuvres:
  - name: turn
    kind: turning_circle
    with: {speed_kn: 8, rudder_deg: 35}
    requirements:
      - {id: REQ-ADV, metric: advance_m, limit: \"<= 300 m\", probability: \">= 0.9\"}
      - {id: REQ-TD, metric: tactical_diameter_m, limit: \"<= 300 m\", probability: \"0.9\"}
",
        "uncertainty-probability",
    );
    assert!(
        text.contains("manoeuvres[0].requirements[0].probability: a probability target needs an `uncertainty` block"),
        "{text}"
    );
    assert!(
        text.contains("requirements[1].probability: `0.9`: expected `>= P`"),
        "{text}"
    );
}

#[test]
fn uncertainty_block_is_in_the_schema() {
    let o = subsim(&["schema"]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let schema: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    let top = &schema["properties"]["uncertainty"];
    assert_eq!(top["properties"]["method"]["enum"][1], "sobol");
    let entry = &schema["properties"]["manoeuvres"]["items"]["properties"]["uncertainty"];
    assert_eq!(entry, top);
    assert!(schema["$defs"]["requirement"]["properties"]["probability"].is_object());
    let file = std::fs::read_to_string(root().join("docs/campaign.schema.json")).unwrap();
    let shipped: serde_json::Value = serde_json::from_str(&file).unwrap();
    assert_eq!(
        shipped, schema,
        "docs/campaign.schema.json is `subsim schema`"
    );
}
