//! The same cases plotted every night: the campaign's `plots:` chooses the cases whose traces a
//! section draws, whatever the results, and the failing cases it does not plot are listed
//! under the figures with links to their traces.

mod common;

use std::path::Path;

use common::{run_into, scratch, stderr, vessel_variant};

/// A turning-circle sweep of `vessel` with a `plots:` choice: the 15 deg turns of the boat with
/// its rudder derivatives scaled by 0.8 fail the tactical diameter limit, the shipped boat's
/// pass (about 181 m against 202 m).
fn campaign(dir: &Path, vessel: &Path) -> std::path::PathBuf {
    let text = format!(
        "vessel: {}
defaults: {{depth_m: 150, duration_s: 400, start_trim: neutral}}
manoeuvres:
  - name: turn
    kind: turning_circle
    sweep: {{speed_kn: [6, 10], rudder_deg: [-30, -15, 15, 30]}}
    plots: [{{speed_kn: 10, rudder_deg: 30}}, turn-speed_kn=6-rudder_deg=-15]
    requirements:
      - {{id: REQ-TD, metric: tactical_diameter_m, limit: \"<= 190 m\"}}
",
        vessel.display()
    );
    let path = dir.join(format!(
        "campaign-{}.yaml",
        vessel.file_stem().unwrap().to_string_lossy()
    ));
    std::fs::write(&path, text).unwrap();
    path
}

/// The texts between `open` and the next `close` in `html`.
fn between<'a>(html: &'a str, open: &str, close: &str) -> Vec<&'a str> {
    html.split(open)
        .skip(1)
        .filter_map(|rest| rest.split(close).next())
        .collect()
}

/// What a report says about its plotted cases: the ids it names as plotted, the case-table rows
/// marked as plotted (their traces drawn), and the listed unplotted cases with their links.
struct Plots {
    named: Vec<String>,
    drawn: Vec<String>,
    unplotted: Vec<(String, Vec<String>)>,
    html: String,
}

fn plots_of(out: &Path) -> Plots {
    let html = std::fs::read_to_string(out.join("report.html")).unwrap();
    let named = between(&html, "<span class=\"plotted-case\">", "</span>")
        .into_iter()
        .map(str::to_string)
        .collect();
    let drawn = html
        .split("<tr")
        .filter(|row| row.contains("<td>yes</td>"))
        .filter_map(|row| between(row, "<td>", "</td>").first().map(|s| s.to_string()))
        .collect();
    let unplotted = between(&html, "<li class=\"unplotted-case\" data-case=\"", "</li>")
        .into_iter()
        .map(|item| {
            let id = item.split('"').next().unwrap().to_string();
            let links = between(item, "href=\"", "\"")
                .into_iter()
                .map(str::to_string)
                .collect();
            (id, links)
        })
        .collect();
    Plots {
        named,
        drawn,
        unplotted,
        html,
    }
}

#[test]
fn two_nights_with_different_failures_plot_the_cases_the_campaign_names() {
    let dir = scratch("report-plots");
    let shipped = common::root().join("coefficients/flipper_topolino.yaml");
    let weak = vessel_variant(&dir, "weak_rudder.yaml", &[("Y_dr", 0.8), ("N_dr", 0.8)]);
    let chosen = [
        "turn-speed_kn=6-rudder_deg=-15",
        "turn-speed_kn=10-rudder_deg=30",
    ];
    let mut nights = Vec::new();
    for (name, vessel) in [("good", &shipped), ("weak", &weak)] {
        let out = dir.join(name);
        let o = run_into(&campaign(&dir, vessel), &out, &["--jobs", "2"]);
        assert!(
            matches!(o.status.code(), Some(0 | 1)),
            "{name}: {}",
            stderr(&o)
        );
        nights.push((out, o.status.code()));
    }
    let (good, weak) = (plots_of(&nights[0].0), plots_of(&nights[1].0));
    // the nights differ: the weak rudder fails every 15 deg turn, the shipped one none
    assert_eq!((nights[0].1, nights[1].1), (Some(0), Some(1)));
    for night in [&good, &weak] {
        assert_eq!(night.named, chosen, "the ids the report names as plotted");
        assert_eq!(night.drawn, chosen, "the cases whose traces are drawn");
        assert!(night.html.contains("names under plots:"));
    }
    assert!(good.unplotted.is_empty(), "{:?}", good.unplotted);
    // the failing 15 deg turns but the plotted one, each with links that resolve
    let listed: Vec<&str> = weak.unplotted.iter().map(|(id, _)| id.as_str()).collect();
    assert_eq!(
        listed,
        [
            "turn-speed_kn=6-rudder_deg=15",
            "turn-speed_kn=10-rudder_deg=-15",
            "turn-speed_kn=10-rudder_deg=15"
        ]
    );
    for (id, links) in &weak.unplotted {
        assert_eq!(
            links,
            &[
                format!("cases/{id}/trace.csv"),
                format!("cases/{id}/trace.mcap")
            ]
        );
        for href in links {
            assert!(nights[1].0.join(href).is_file(), "{href} resolves");
        }
    }
    assert!(weak.html.contains("figures are chosen by the campaign"));
}

#[test]
fn a_plotted_case_without_its_trace_is_still_named_and_said_to_have_none() {
    let dir = scratch("report-plots-traces");
    let weak = vessel_variant(&dir, "weak_rudder.yaml", &[("Y_dr", 0.8), ("N_dr", 0.8)]);
    let out = dir.join("out");
    let o = run_into(&campaign(&dir, &weak), &out, &["--traces", "failed"]);
    assert_eq!(o.status.code(), Some(1), "{}", stderr(&o));
    let night = plots_of(&out);
    // the 10 kn, 30 deg turn passes and keeps no trace: still the campaign's choice
    assert_eq!(
        night.named,
        [
            "turn-speed_kn=6-rudder_deg=-15",
            "turn-speed_kn=10-rudder_deg=30"
        ]
    );
    assert_eq!(night.drawn, ["turn-speed_kn=6-rudder_deg=-15"]);
    assert!(
        night
            .html
            .contains("turn-speed_kn=10-rudder_deg=30: no trace"),
        "the report says the plotted case has no trace"
    );
}
