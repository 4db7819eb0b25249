//! The HTML report as a user meets it: `subsim run` writes it, `subsim report` renders it again
//! from the files alone, a baseline shows the design iteration, and headless Chromium loads it
//! without console errors, shows a non-blank page and prints it to A4 with every manoeuvre
//! section heading kept with its content and no figure taller than a page.
//!
//! The Chromium checks need the Debian packages `chromium` and `poppler-utils`; without them
//! the test prints why and passes (CI installs them).

mod common;

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

use common::{Scratch, chromium, find_tool, pdf_pages};

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

fn subsim(args: &[&str], env: &[(&str, &str)]) -> Output {
    let mut cmd = Command::new(env!("CARGO_BIN_EXE_subsim"));
    cmd.args(args)
        .current_dir(root())
        .env_remove("SOURCE_DATE_EPOCH");
    for (k, v) in env {
        cmd.env(k, v);
    }
    cmd.output().expect("the subsim binary runs")
}

fn tempdir(name: &str) -> Scratch {
    common::scratch(&format!("report-{name}"))
}

fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

/// Runs `campaign` into `out`; returns the exit code.
fn run(campaign: &str, out: &Path, env: &[(&str, &str)]) -> i32 {
    let o = subsim(&["run", campaign, "--out", out.to_str().unwrap()], env);
    assert!(out.join("report.html").exists(), "{}", stderr(&o));
    o.status.code().unwrap()
}

fn read(path: &Path) -> String {
    std::fs::read_to_string(path).unwrap()
}

const EPOCH: (&str, &str) = ("SOURCE_DATE_EPOCH", "1797000000");
const THESIS_SECTIONS: [&str; 13] = [
    "straight-line",
    "bowplane-step",
    "acceleration",
    "turning-circle",
    "sternplane",
    "meander",
    "control-failure",
    "hydroplane-failure",
    "zigzag-horizontal",
    "zigzag-vertical",
    "step-horizontal",
    "step-vertical",
    "appendix-c-20kn",
];

#[test]
fn run_writes_a_self_contained_report_that_report_renders_again() {
    let out = tempdir("thesis");
    assert_eq!(run("campaigns/thesis.yaml", &out, &[EPOCH]), 0);
    let html = read(&out.join("report.html"));
    assert!(html.starts_with("<!DOCTYPE html>"));
    assert!(
        html.contains("2026-12-11 14:40 UTC"),
        "the date comes from SOURCE_DATE_EPOCH"
    );
    assert!(html.contains(">PASS<"));
    assert_eq!(html.matches("<section class=\"manoeuvre\"").count(), 13);
    for name in THESIS_SECTIONS {
        assert!(html.contains(&format!("id=\"m-{name}\"")), "{name}");
    }
    // Self-contained: no external resource, no network (the SVG namespace is a name only).
    let without_ns = html.replace("xmlns=\"http://www.w3.org/2000/svg\"", "");
    for needle in [
        "http://", "https://", "<link", "<img", "src=", "@import", "url(",
    ] {
        assert!(!without_ns.contains(needle), "found `{needle}`");
    }
    assert!(html.matches("<svg").count() >= 30);
    // Each listed case links to its traces, relative to the folder, and the links resolve.
    let links: Vec<&str> = html
        .split("href=\"cases/")
        .skip(1)
        .map(|rest| &rest[..rest.find('"').unwrap()])
        .collect();
    assert!(links.len() >= 26, "{}", links.len());
    for l in &links {
        let file = l.replace("&#x2F;", "/");
        assert!(out.join("cases").join(&file).is_file(), "{file}");
    }
    assert!(links.iter().any(|l| l.ends_with("trace.mcap")));
    // Metric names copy as written (no zero-width characters), paths as a reader writes them.
    assert!(!html.contains('\u{200b}'));
    assert!(!html.contains("/../"), "a path with a detour");
    assert!(html.contains("class=\"file\">coefficients/flipper_topolino.yaml"));
    // Every metric comparison the campaign asks for is a row (value, reference, difference,
    // tolerance, verdict), as every channel is.
    let asked = read(&root().join("campaigns/thesis.yaml"))
        .matches("      metrics:")
        .count();
    assert!(asked >= 2);
    assert_eq!(html.matches("<table class=\"metrics\">").count(), asked);
    assert!(html.contains("<td class=\"metric\">tactical_diameter_m</td>"));
    // Every compared channel is overlaid and has its error against time with the band.
    let results: serde_json::Value =
        serde_json::from_str(&read(&out.join("results.json"))).unwrap();
    let compared: usize = results["cases"]
        .as_array()
        .unwrap()
        .iter()
        .filter_map(|c| c["comparison"]["channels"].as_array())
        .map(Vec::len)
        .sum();
    assert!(compared >= 30, "{compared}");
    assert_eq!(
        html.matches("error against the reference").count(),
        compared
    );
    assert_eq!(html.matches("(solid) and of reference/").count(), compared);
    // The sign conventions, once, from the vessel's derivatives.
    assert_eq!(html.matches("<h2>Sign conventions</h2>").count(), 1);
    assert!(
        html.contains(
            "a positive rudder angle turns the boat to port, a negative one to starboard"
        )
    );
    assert!(html.contains("puts the bow down: the boat dives"));
    // Print layout.
    assert!(html.contains("@page { size: A4; margin: 12mm; }"));
    assert!(html.contains("figure { margin: 4mm 0; break-inside: avoid;"));
    assert!(html.contains("max-width: 100%; height: auto"));

    // Rendered again from the files: the same bytes for the same date.
    let again = subsim(&["report", out.to_str().unwrap()], &[EPOCH]);
    assert!(again.status.success(), "{}", stderr(&again));
    assert!(stderr(&again).contains("13 sections"), "{}", stderr(&again));
    assert_eq!(read(&out.join("report.html")), html);
    // A date given on the command line wins.
    let dated = subsim(
        &["report", out.to_str().unwrap(), "--date", "1 April 2027"],
        &[EPOCH],
    );
    assert!(dated.status.success());
    assert!(read(&out.join("report.html")).contains("1 April 2027"));
}

#[test]
fn a_missing_trace_is_a_note_not_a_failure() {
    let out = tempdir("missing");
    run("campaigns/thesis.yaml", &out, &[]);
    std::fs::remove_file(out.join("cases/turning-circle/trace.csv")).unwrap();
    std::fs::write(out.join("cases/meander/trace.csv"), "t_s,garbage\n1,2\n").unwrap();
    let o = subsim(&["report", out.to_str().unwrap()], &[]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    assert!(
        stderr(&o).contains("note: turning-circle: no trace"),
        "{}",
        stderr(&o)
    );
    let html = read(&out.join("report.html"));
    assert!(html.contains("turning-circle: no trace (completed)"));
    assert!(html.contains("meander: trace unreadable"));
    // The other sections keep their figures.
    assert!(html.contains("zigzag-horizontal: zig-zag heading change and rudder"));
}

#[test]
fn report_of_a_folder_without_results_is_bad_input() {
    let out = tempdir("empty");
    let o = subsim(&["report", out.to_str().unwrap()], &[]);
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).contains("results.json"), "{}", stderr(&o));
    let o = subsim(
        &[
            "run",
            "campaigns/thesis.yaml",
            "--out",
            out.to_str().unwrap(),
            "--baseline",
            "/nonexistent",
        ],
        &[],
    );
    assert_eq!(o.status.code(), Some(2));
    assert!(
        !out.join("results.json").exists(),
        "nothing runs with a bad baseline"
    );
}

#[test]
fn nightly_report_has_sweep_plots_and_a_requirement_row_per_verdict() {
    let out = tempdir("nightly");
    assert_eq!(run("campaigns/nightly.yaml", &out, &[]), 1);
    let html = read(&out.join("report.html"));
    let results: serde_json::Value =
        serde_json::from_str(&read(&out.join("results.json"))).unwrap();
    let verdicts: usize = results["cases"]
        .as_array()
        .unwrap()
        .iter()
        .map(|c| c["verdicts"].as_array().unwrap().len())
        .sum();
    let table = &html[html.find("id=\"requirement-table\"").unwrap()..];
    let table = &table[..table.find("</table>").unwrap()];
    assert_eq!(table.matches("<tr class=").count(), verdicts);
    assert!(html.contains(">FAIL<"));
    for class in ["status pass", "status fail", "status advisory"] {
        assert!(table.contains(class), "{class}");
    }
    // One sweep plot per requirement of a swept manoeuvre, traces of at most 4 cases.
    assert!(html.contains("turning-circle: REQ-TURN-01 tactical_diameter_m against speed [kn]"));
    assert!(html.contains("stern-plane-jam: REQ-JAM-02 max_abs_theta_deg against speed [kn]"));
    let turning = section(&html, "turning-circle");
    assert_eq!(turning.matches("<td>yes</td>").count(), 4);
    assert!(turning.contains("turning-circle: horizontal track"));
    // The appendix lists the gains of every steered case, as results.json records them.
    let steered = results["cases"]
        .as_array()
        .unwrap()
        .iter()
        .filter(|c| c["autopilot"]["gains"]["method"] == "lqr")
        .count();
    assert!(steered > 0);
    let gains = &html[html.find("<h3>Autopilot gains</h3>").expect("gains table")..];
    let gains = &gains[..gains.find("</table>").unwrap()];
    assert_eq!(gains.matches("<td>lqr</td>").count(), steered);
}

/// The HTML of one manoeuvre section.
fn section<'h>(html: &'h str, name: &str) -> &'h str {
    let start = html.find(&format!("id=\"m-{name}\"")).unwrap();
    let rest = &html[start..];
    &rest[..rest.find("</section>").unwrap()]
}

/// A campaign file in `dir` on the data set of the repository.
fn campaign(dir: &Path, name: &str, rudder: f64, limit: &str) -> String {
    let vessel = root().join("coefficients/flipper_topolino.yaml");
    let text = format!(
        "name: iteration\nvessel: {}\ndefaults: {{depth_m: 150, duration_s: 300}}\nmanoeuvres:\n  - name: turn\n    kind: turning_circle\n    with: {{rudder_deg: {rudder}}}\n    sweep: {{speed_kn: [4, 8]}}\n    requirements:\n      - {{id: REQ-TD, metric: tactical_diameter_m, limit: \"{limit}\"}}\n",
        vessel.display()
    );
    let path = dir.join(name);
    std::fs::write(&path, text).unwrap();
    path.display().to_string()
}

#[test]
fn baseline_shows_changed_inputs_new_failures_and_metric_deltas() {
    let dir = tempdir("iteration");
    let (old, new) = (dir.join("old"), dir.join("new"));
    // Hard rudder: tactical diameter about 109 m, within 2 L = 124 m.
    run(&campaign(&dir, "old.yaml", -35.0, "<= 2 L"), &old, &[]);
    // Less rudder: about 152 m, no longer within the limit.
    let path = campaign(&dir, "new.yaml", -20.0, "<= 2 L");
    let o = subsim(
        &[
            "run",
            &path,
            "--out",
            new.to_str().unwrap(),
            "--baseline",
            old.to_str().unwrap(),
        ],
        &[],
    );
    assert_eq!(o.status.code(), Some(1), "{}", stderr(&o));
    let html = read(&new.join("report.html"));
    let iteration = &html[html
        .find("id=\"iteration\"")
        .expect("a design-iteration section")..];
    let iteration = &iteration[..iteration.find("</section>").unwrap()];
    assert!(iteration.contains("campaign file (sha256)</td>"));
    assert!(iteration.contains("(changed)"));
    assert!(iteration.contains("Newly failing (2)"), "{iteration}");
    assert!(iteration.contains("Newly passing (0)"));
    assert!(iteration.contains("turn-speed_kn=4"));
    // Deltas, largest relative change first: the first listed is at least as large as the
    // tactical-diameter change.
    let deltas = &iteration[iteration.find("<h3>Metric deltas").unwrap()..];
    let rows: Vec<&str> = deltas.split("<tr><td>turn-speed").skip(1).collect();
    assert!(rows.len() > 10, "{}", rows.len());
    // The sort key of the last cell: the signed relative change.
    let relative = |row: &str| -> f64 {
        let key = &row[row.rfind("data-sort=\"").unwrap() + 11..];
        key[..key.find('"').unwrap()].parse::<f64>().unwrap().abs()
    };
    let td = rows
        .iter()
        .find(|r| r.contains("<td>tactical_diameter_m</td>"))
        .unwrap();
    assert!(relative(rows[0]) >= relative(td));
    // `subsim report --baseline` gives the same section.
    let o = subsim(
        &[
            "report",
            new.to_str().unwrap(),
            "--baseline",
            old.to_str().unwrap(),
        ],
        &[],
    );
    assert_eq!(o.status.code(), Some(1));
    assert!(read(&new.join("report.html")).contains("Newly failing (2)"));
}

// ---------------------------------------------------------------------------------------------
// Headless Chromium.

/// Mean and variance of the luminance of an 8-bit PNG.
fn png_stats(path: &Path) -> (f64, f64) {
    let decoder = png::Decoder::new(std::io::BufReader::new(std::fs::File::open(path).unwrap()));
    let mut reader = decoder.read_info().unwrap();
    let mut buf = vec![0; reader.output_buffer_size().unwrap()];
    let info = reader.next_frame(&mut buf).unwrap();
    let channels = info.color_type.samples();
    let lum: Vec<f64> = buf[..info.buffer_size()]
        .chunks(channels)
        .map(|p| {
            if channels >= 3 {
                0.299 * f64::from(p[0]) + 0.587 * f64::from(p[1]) + 0.114 * f64::from(p[2])
            } else {
                f64::from(p[0])
            }
        })
        .collect();
    let mean = lum.iter().sum::<f64>() / lum.len() as f64;
    let var = lum.iter().map(|l| (l - mean).powi(2)).sum::<f64>() / lum.len() as f64;
    (mean, var)
}

/// The largest height [px] a figure takes at the A4 print width (210 mm - 2 x 12 mm margins,
/// 96 px per inch), from the `<svg width height>` of the page.
fn tallest_printed_figure(html: &str) -> f64 {
    let print_width = (210.0 - 24.0) / 25.4 * 96.0;
    let attr = |tag: &str, name: &str| -> f64 {
        let at = tag.find(&format!(" {name}=\"")).unwrap() + name.len() + 3;
        tag[at..at + tag[at..].find('"').unwrap()].parse().unwrap()
    };
    html.split("<svg ")
        .skip(1)
        .map(|rest| {
            let tag = format!(" {}", &rest[..rest.find('>').unwrap()]);
            let (w, h) = (attr(&tag, "width"), attr(&tag, "height"));
            h * (print_width / w).min(1.0)
        })
        .fold(0.0, f64::max)
}

#[test]
fn chromium_loads_shows_and_prints_the_report() {
    let Some(_) = find_tool(&["chromium", "chromium-browser", "google-chrome"]) else {
        println!("SKIPPED: chromium is not installed (apt-get install -y chromium poppler-utils)");
        return;
    };
    let out = tempdir("chromium");
    run("campaigns/nightly.yaml", &out, &[EPOCH]);
    let page = out.join("report.html");
    let html = read(&page);

    // Loads without a console message (errors included) and the sorting script ran.
    let dom = chromium(&page, &["--dump-dom"], &out);
    let log = stderr(&dom);
    let console: Vec<&str> = log.lines().filter(|l| l.contains(":CONSOLE")).collect();
    assert!(console.is_empty(), "console output: {console:#?}");
    let dom_text = String::from_utf8_lossy(&dom.stdout);
    assert!(
        dom_text.contains("data-sortable=\"ready\""),
        "the table sorter did not run"
    );

    // A screenshot is not blank.
    let shot = out.join("shot.png");
    let o = chromium(
        &page,
        &[
            "--window-size=1280,2400",
            &format!("--screenshot={}", shot.display()),
        ],
        &out,
    );
    assert!(shot.exists(), "{}", stderr(&o));
    let (mean, var) = png_stats(&shot);
    println!("screenshot: mean luminance {mean:.1}, variance {var:.0}");
    assert!(
        var > 200.0 && mean < 250.0,
        "blank screenshot? mean {mean}, variance {var}"
    );

    // Printed to A4: more pages than sections.
    let pdf = out.join("report.pdf");
    let o = chromium(&page, &[&format!("--print-to-pdf={}", pdf.display())], &out);
    assert!(pdf.exists(), "{}", stderr(&o));
    let sections = html.matches("<section class=\"manoeuvre\"").count();
    assert_eq!(
        sections, 9,
        "one section per manoeuvre of the nightly campaign"
    );
    assert!(tallest_printed_figure(&html) < 0.85 * 273.0 / 25.4 * 96.0);
    let (Some(pdfinfo), Some(pdftotext), Some(pdftoppm)) = (
        find_tool(&["pdfinfo"]),
        find_tool(&["pdftotext"]),
        find_tool(&["pdftoppm"]),
    ) else {
        println!("SKIPPED: the PDF checks need poppler-utils (pdfinfo, pdftotext, pdftoppm)");
        return;
    };
    let info = Command::new(pdfinfo).arg(&pdf).output().unwrap();
    let info = String::from_utf8_lossy(&info.stdout);
    let pages: usize = info
        .lines()
        .find_map(|l| l.strip_prefix("Pages:"))
        .and_then(|n| n.trim().parse().ok())
        .expect("pdfinfo gives the page count");
    assert!(
        pages > sections + 1,
        "{pages} pages for {sections} sections"
    );
    assert!(info.contains("(A4)"), "A4 pages: {info}");
    // Every section heading is printed, and never as the last line of its page (a section
    // starts a new page only when the page so far is about half full; tests/report_print.rs
    // checks the page layout in detail).
    let texts: Vec<Vec<String>> = (1..=pages)
        .map(|p| {
            let t = Command::new(&pdftotext)
                .args(["-f", &p.to_string(), "-l", &p.to_string(), "-layout"])
                .arg(&pdf)
                .arg("-")
                .output()
                .unwrap();
            String::from_utf8_lossy(&t.stdout)
                .lines()
                .map(str::trim)
                .filter(|l| !l.is_empty())
                .map(str::to_string)
                .collect()
        })
        .collect();
    for name in [
        "turning-circle",
        "zigzag-10-10",
        "meander",
        "stern-plane-jam",
        "hydroplane-jam",
    ] {
        let heading =
            |l: &String| l.starts_with(&format!("{name} ")) && l.split_whitespace().count() == 2;
        let at = texts
            .iter()
            .find_map(|t| t.iter().position(heading).map(|i| (i, t.len())));
        assert!(
            matches!(at, Some((i, n)) if i + 1 < n),
            "section {name}: heading missing or alone at the foot of a page: {at:?}"
        );
    }
    // Every page rendered to pixels shows something, and most pages carry a figure or a table
    // (darker on average than a page of a few lines of text).
    let rendered = pdf_pages(&pdftoppm, &pdf, (&out, "page"), (20, "-png"));
    assert_eq!(rendered.len(), pages, "one PNG per PDF page");
    let mut dense = 0;
    for p in &rendered {
        let (mean, var) = png_stats(p);
        println!(
            "{}: mean luminance {mean:.1}, variance {var:.0}",
            p.display()
        );
        assert!(
            var > 10.0,
            "{}: blank page (mean {mean}, variance {var})",
            p.display()
        );
        if var > 100.0 && mean < 252.0 {
            dense += 1;
        }
    }
    assert!(
        2 * dense >= rendered.len(),
        "only {dense} of {} pages carry figures or tables",
        rendered.len()
    );
}

#[test]
fn a_comparison_field_of_a_case_gets_a_reference_section() {
    let out = tempdir("comparison");
    run("campaigns/thesis.yaml", &out, &[]);
    // The thesis campaign compares its open-loop runs with the legacy reference files.
    assert!(read(&out.join("report.html")).contains("id=\"comparisons\""));
    // What the comparison stage writes into a case of results.json (here against the case's
    // own trace as the reference file).
    let path = out.join("results.json");
    let mut results: serde_json::Value = serde_json::from_str(&read(&path)).unwrap();
    let reference = out.join("cases/turning-circle/trace.csv");
    let case = results["cases"]
        .as_array_mut()
        .unwrap()
        .iter_mut()
        .find(|c| c["id"] == "turning-circle")
        .unwrap();
    case["comparison"] = serde_json::json!({
        "reference_file": reference.display().to_string(), "pass": false,
        "channels": [
            {"channel": "psi_deg", "unit": "deg", "max_abs_error": 0.25, "rms_error": 0.1,
             "worst_t_s": 120.5, "tolerance": 0.5, "pass": true},
            {"channel": "x0_m", "unit": "m", "max_abs_error": 3.5, "rms_error": 1.2,
             "worst_t_s": 300, "tolerance": 2, "pass": false}],
        "overlays": [{"channel": "psi_deg"}, {"channel": "y0"}]});
    std::fs::write(&path, serde_json::to_string_pretty(&results).unwrap()).unwrap();
    let o = subsim(&["report", out.to_str().unwrap()], &[]);
    // The injected comparison fails, and a failed comparison fails the campaign (exit 1).
    assert_eq!(o.status.code(), Some(1), "{}", stderr(&o));
    let html = read(&out.join("report.html"));
    let section = &html[html
        .find("id=\"comparisons\"")
        .expect("a comparison section")..];
    assert!(section.contains("<td>x0_m</td><td>m</td><td class=\"num\">3.5</td>"));
    assert!(section.contains("turning-circle: psi_deg against the reference"));
    assert!(section.contains("turning-circle: y0_m against the reference"));
    assert!(section.contains("<span class=\"status fail\">FAIL</span>"));
}
