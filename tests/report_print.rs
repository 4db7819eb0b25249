//! The report on paper and as Chromium builds it.
//!
//! Printed: headless Chromium prints report.html to A4, poppler's `pdftotext -layout` and
//! `pdftoppm` read each page back, and each page is checked:
//! - no heading (h2-h4) alone at the foot of a page (alone: followed on its page by nothing,
//!   or only by text while its content goes on over the page), no table header at the foot
//!   without a row under it, and no table that starts with a single row at the foot of a page
//!   and goes on over it;
//! - no page but the last more than half empty (inked down to less than half the page area);
//! - no two neighbouring header cells whose texts run together into one word.
//!
//! on the thesis campaign (reference comparison), the nightly campaign rerun on a variant with
//! the rudder derivatives scaled by 0.8 with `--baseline` and `--history` (a long requirement
//! table, design iteration, trend, autopilot gains), and the envelope and uncertainty test
//! campaigns. The checks themselves are tried on made-up pages that break each rule.
//!
//! In Chromium's DOM: the per-requirement roll-up lists the requirements with failures first,
//! in the order rollup.rs promises, with the counts of results.json; the "failures only"
//! filter hides passing rows on screen and in print, with a printed line saying how many it
//! left out; a table the reader sorted on screen prints in the report's order (failures
//! first) and has the reader's order back after the print.
//!
//! Needs the Debian packages `chromium` and `poppler-utils`; without them each test prints
//! why and passes (CI installs them).

mod common;

use std::path::{Path, PathBuf};
use std::process::Command;

use common::{
    chromium, chromium_bin, find_tool, pdf_pages, root, run_into, scratch, stderr, subsim,
    vessel_variant,
};

/// The headings and table headers the page holds (from report.html, figures left out).
#[derive(Debug, Default)]
struct Layout {
    /// The text of every h2, h3 and h4, whitespace collapsed.
    headings: Vec<String>,
    /// The header cells of every table with a `<thead>`.
    headers: Vec<Vec<String>>,
}

/// The printed pages: each page's non-empty lines as `pdftotext -layout` lays them out, and
/// how far down the page area it is inked (0 at the top margin, 1 at the bottom margin).
#[derive(Debug, Default)]
struct Printed {
    pages: Vec<Vec<String>>,
    fills: Vec<f64>,
}

/// `s` without the elements `<tag ...>...</tag>`.
fn without(s: &str, tag: &str) -> String {
    let (open, close) = (format!("<{tag}"), format!("</{tag}>"));
    let mut out = String::with_capacity(s.len());
    let mut rest = s;
    while let Some(at) = rest.find(&open) {
        out.push_str(&rest[..at]);
        match rest[at..].find(&close) {
            Some(end) => rest = &rest[at + end + close.len()..],
            None => {
                rest = "";
                break;
            }
        }
    }
    out.push_str(rest);
    out
}

/// The text of an HTML fragment: tags dropped, entities decoded, whitespace collapsed.
fn text(html: &str) -> String {
    let mut out = String::new();
    let mut in_tag = false;
    for ch in html.chars() {
        match ch {
            '<' => {
                in_tag = true;
                out.push(' ');
            }
            '>' => in_tag = false,
            c if !in_tag => out.push(c),
            _ => {}
        }
    }
    let out = out
        .replace("&lt;", "<")
        .replace("&gt;", ">")
        .replace("&quot;", "\"")
        .replace("&#39;", "'")
        .replace("&#x27;", "'")
        .replace("&#x2F;", "/")
        .replace("&amp;", "&");
    words(&out)
}

/// Whitespace collapsed to single spaces.
fn words(s: &str) -> String {
    s.split_whitespace().collect::<Vec<_>>().join(" ")
}

/// The inner HTML of every `<tag ...>...</tag>` in `html`.
fn elements<'h>(html: &'h str, tag: &str) -> Vec<&'h str> {
    let (open, close) = (format!("<{tag}"), format!("</{tag}>"));
    let mut found = Vec::new();
    let mut rest = html;
    while let Some(at) = rest.find(&open) {
        let after = &rest[at + open.len()..];
        // `<th` must not match `<thead`.
        if !after.starts_with(['>', ' ']) {
            rest = after;
            continue;
        }
        let Some(start) = after.find('>') else { break };
        let inner = &after[start + 1..];
        let Some(end) = inner.find(&close) else { break };
        found.push(&inner[..end]);
        rest = &inner[end + close.len()..];
    }
    found
}

fn layout(html: &str) -> Layout {
    let body = without(&without(&without(html, "svg"), "style"), "script");
    let headings = ["h2", "h3", "h4"]
        .iter()
        .flat_map(|h| elements(&body, h))
        .map(text)
        .collect();
    let headers = elements(&body, "thead")
        .into_iter()
        .map(|head| elements(head, "th").into_iter().map(text).collect())
        .collect();
    Layout { headings, headers }
}

/// Index of the table whose header row `line` (whitespace collapsed) starts: the first two
/// header words, or the two run together.
fn header_of(l: &Layout, line: &str) -> Option<usize> {
    let t: Vec<&str> = line.split_whitespace().collect();
    l.headers.iter().position(|cells| {
        let w: Vec<&str> = cells.iter().flat_map(|c| c.split_whitespace()).collect();
        w.len() >= 2
            && ((t.len() >= 2 && t[..2] == w[..2])
                || t.first() == Some(&&*format!("{}{}", w[0], w[1])))
    })
}

/// Whether every word of `line` is a word of table `i`'s header (a wrapped header cell's
/// further line).
fn in_header(l: &Layout, i: usize, line: &str) -> bool {
    let w: Vec<&str> = l.headers[i]
        .iter()
        .flat_map(|c| c.split_whitespace())
        .collect();
    line.split_whitespace().all(|t| w.contains(&t))
}

/// Whether the page `lines` opens with table `i`'s header (repeated over a page break; a
/// wrapped header cell may put a line of header words above it).
fn opens_with_header(l: &Layout, i: usize, lines: &[String]) -> bool {
    lines
        .iter()
        .take(3)
        .map(|x| words(x))
        .take_while(|x| header_of(l, x).is_some() || in_header(l, i, x))
        .any(|x| header_of(l, &x) == Some(i))
}

/// Headings and table starts left alone at the foot of a page (module doc).
fn orphans(l: &Layout, p: &Printed) -> Vec<String> {
    let mut found = Vec::new();
    let pages = &p.pages;
    for (n, lines) in pages.iter().enumerate().take(pages.len().saturating_sub(1)) {
        let next = &pages[n + 1];
        let norm: Vec<String> = lines.iter().map(|x| words(x)).collect();
        let from = norm.len().saturating_sub(3);
        for (k, line) in norm.iter().enumerate().skip(from) {
            if !l.headings.contains(line) {
                continue;
            }
            let after = &norm[k + 1..];
            let table_follows = after.iter().any(|x| header_of(l, x).is_some());
            let next_opens_part = next.first().is_some_and(|x| l.headings.contains(&words(x)));
            if after.is_empty() || (!table_follows && !next_opens_part) {
                found.push(format!(
                    "page {}: heading \"{line}\" at the foot, followed by {after:?}",
                    n + 1
                ));
            }
        }
        let from = norm.len().saturating_sub(6);
        if let Some((k, i)) = norm
            .iter()
            .enumerate()
            .skip(from)
            .find_map(|(k, x)| header_of(l, x).map(|i| (k, i)))
        {
            let mut j = k + 1;
            while j < norm.len() && in_header(l, i, &norm[j]) {
                j += 1;
            }
            // A row's first line has two cells or more (gaps of 2+ spaces); a wrapped cell's
            // further lines mostly have one.
            let rows = lines[j..]
                .iter()
                .filter(|x| {
                    x.trim()
                        .split("  ")
                        .filter(|c| !c.trim().is_empty())
                        .count()
                        >= 2
                })
                .count();
            let goes_on = opens_with_header(l, i, next);
            if rows == 0 || (rows == 1 && goes_on) {
                found.push(format!(
                    "page {}: table \"{}\" at the foot with {rows} row(s){}",
                    n + 1,
                    norm[k],
                    if goes_on {
                        ", going on over the page"
                    } else {
                        ""
                    }
                ));
            }
        }
    }
    found
}

/// Pages but the last inked down to less than half their area.
fn half_empty(p: &Printed) -> Vec<String> {
    let n = p.fills.len();
    p.fills
        .iter()
        .enumerate()
        .take(n.saturating_sub(1))
        .filter(|(_, f)| **f < 0.5)
        .map(|(i, f)| {
            let first = p.pages.get(i + 1).and_then(|x| x.first()).map(|x| words(x));
            format!(
                "page {} inked to {:.0} % of its height (the next starts {first:?})",
                i + 1,
                f * 100.0
            )
        })
        .collect()
}

/// Neighbouring header cells whose texts run together in the printed text (the last word of
/// one and the first of the next as one word); also how many header pairs were looked at.
fn run_together(l: &Layout, p: &Printed) -> (Vec<String>, usize) {
    let printed: std::collections::HashSet<&str> = p
        .pages
        .iter()
        .flatten()
        .flat_map(|x| x.split_whitespace())
        .collect();
    let mut found = Vec::new();
    let mut pairs = 0;
    for cells in &l.headers {
        for pair in cells.windows(2) {
            let (Some(a), Some(b)) = (
                pair[0].split_whitespace().last(),
                pair[1].split_whitespace().next(),
            ) else {
                continue;
            };
            let letters = |w: &str| w.chars().all(char::is_alphabetic);
            let joined = format!("{a}{b}");
            let together = printed.contains(joined.as_str());
            // Only pairs of words, of a header that was printed.
            if !letters(a)
                || !letters(b)
                || !(together || printed.contains(a) || printed.contains(b))
            {
                continue;
            }
            pairs += 1;
            if together && !found.contains(&joined) {
                found.push(joined);
            }
        }
    }
    (found, pairs)
}

/// The poppler tools, or `None` (with a skip line) when one is missing.
fn poppler() -> Option<(PathBuf, PathBuf)> {
    match (find_tool(&["pdftotext"]), find_tool(&["pdftoppm"])) {
        (Some(t), Some(p)) => Some((t, p)),
        _ => {
            println!("SKIPPED: the PDF checks need poppler-utils (pdftotext, pdftoppm)");
            None
        }
    }
}

/// How far down the page area a greyscale PGM page (`P5`, 8 bit) is inked: the lowest row with
/// a pixel darker than light grey, as a fraction of the height between the 12 mm margins.
fn fill(pgm: &[u8]) -> f64 {
    let mut fields = Vec::new();
    let mut at = 0;
    while fields.len() < 4 {
        while pgm[at].is_ascii_whitespace() {
            at += 1;
        }
        let start = at;
        while !pgm[at].is_ascii_whitespace() {
            at += 1;
        }
        fields.push(String::from_utf8_lossy(&pgm[start..at]).into_owned());
    }
    assert_eq!(fields[0], "P5", "a greyscale page");
    let (w, h): (usize, usize) = (fields[1].parse().unwrap(), fields[2].parse().unwrap());
    let px = &pgm[at + 1..];
    let last = (0..h)
        .rev()
        .find(|y| px[y * w..(y + 1) * w].iter().any(|v| *v < 200))
        .unwrap_or(0) as f64;
    let margin = 12.0 / 297.0 * h as f64;
    (last - margin) / (h as f64 - 2.0 * margin)
}

/// Prints `page` to `out/name.pdf` and reads the pages back (module doc).
fn print(page: &Path, out: &Path, name: &str, tools: &(PathBuf, PathBuf)) -> Printed {
    let pdf = out.join(format!("{name}.pdf"));
    let o = chromium(page, &[&format!("--print-to-pdf={}", pdf.display())], out);
    assert!(pdf.is_file(), "no PDF: {}", stderr(&o));
    let t = Command::new(&tools.0)
        .arg("-layout")
        .arg(&pdf)
        .arg("-")
        .output()
        .unwrap();
    assert!(t.status.success(), "{}", stderr(&t));
    let text = String::from_utf8_lossy(&t.stdout).into_owned();
    let mut pages: Vec<Vec<String>> = text
        .split('\u{c}')
        .map(|p| {
            p.lines()
                .filter(|x| !x.trim().is_empty())
                .map(|x| x.trim_end().to_string())
                .collect()
        })
        .collect();
    let images = pdf_pages(
        &tools.1,
        &pdf,
        (out, &format!("{name}-page")),
        (30, "-gray"),
    );
    pages.truncate(images.len());
    assert_eq!(pages.len(), images.len(), "a text per page");
    let fills = images
        .iter()
        .map(|p| fill(&std::fs::read(p).unwrap()))
        .collect();
    Printed { pages, fills }
}

/// Prints `dir/report.html` and asserts every rule of the module doc; returns the pages.
fn assert_prints_well(dir: &Path, name: &str, tools: &(PathBuf, PathBuf)) -> Printed {
    let html = std::fs::read_to_string(dir.join("report.html")).unwrap();
    let l = layout(&html);
    let p = print(&dir.join("report.html"), dir, name, tools);
    let fills: Vec<String> = p.fills.iter().map(|f| format!("{f:.2}")).collect();
    println!(
        "{name}: {} pages inked to {}",
        p.pages.len(),
        fills.join(" ")
    );
    assert!(p.pages.len() > 2, "{name}: {} pages", p.pages.len());
    let (joined, pairs) = run_together(&l, &p);
    assert!(pairs > 10, "{name}: only {pairs} header pairs looked at");
    let mut problems = orphans(&l, &p);
    problems.extend(half_empty(&p));
    problems.extend(
        joined
            .iter()
            .map(|j| format!("header cells run together: {j}")),
    );
    assert!(problems.is_empty(), "{name}: {problems:#?}");
    p
}

/// A campaign like `campaigns/nightly.yaml` in `dir`, on the vessel file `vessel`.
fn nightly_on(dir: &Path, name: &str, vessel: &Path) -> PathBuf {
    let text = std::fs::read_to_string(root().join("campaigns/nightly.yaml")).unwrap();
    let mut replaced = false;
    let text: Vec<String> = text
        .lines()
        .map(|line| {
            if line.starts_with("vessel:") {
                replaced = true;
                format!("vessel: {}", vessel.display())
            } else {
                line.to_string()
            }
        })
        .collect();
    assert!(replaced, "the nightly campaign names its vessel file");
    let path = dir.join(name);
    std::fs::write(&path, text.join("\n") + "\n").unwrap();
    path
}

/// The tools of these tests, or `None` with a skip line.
fn tools() -> Option<(PathBuf, PathBuf)> {
    if chromium_bin().is_none() {
        println!("SKIPPED: chromium is not installed (apt-get install -y chromium poppler-utils)");
        return None;
    }
    poppler()
}

#[test]
fn the_thesis_report_prints_without_orphans_or_half_empty_pages() {
    let Some(tools) = tools() else { return };
    let dir = scratch("print-thesis");
    let out = dir.join("out");
    let o = run_into(&root().join("campaigns/thesis.yaml"), &out, &[]);
    assert!(out.join("report.html").is_file(), "{}", stderr(&o));
    let p = assert_prints_well(&out, "thesis", &tools);
    // The reference comparison is among the pages checked.
    assert!(
        p.pages
            .iter()
            .flatten()
            .any(|x| words(x) == "Reference comparison"),
        "no reference comparison printed"
    );
}

#[test]
fn a_design_iteration_with_a_trend_prints_without_orphans_or_half_empty_pages() {
    let Some(tools) = tools() else { return };
    let dir = scratch("print-iteration");
    let v0 = vessel_variant(&dir, "v0.yaml", &[]);
    let v1 = vessel_variant(
        &dir,
        "v1.yaml",
        &[
            ("Y_dr", 0.8),
            ("N_dr", 0.8),
            ("Y_dr_eta", 0.8),
            ("N_dr_eta", 0.8),
        ],
    );
    let (n1, n2, now) = (dir.join("n1"), dir.join("n2"), dir.join("now"));
    for (out, vessel, name) in [(&n1, &v0, "c1.yaml"), (&n2, &v0, "c2.yaml")] {
        let o = run_into(&nightly_on(&dir, name, vessel), out, &[]);
        assert!(out.join("results.json").is_file(), "{}", stderr(&o));
    }
    let o = run_into(&nightly_on(&dir, "c3.yaml", &v1), &now, &[]);
    assert!(now.join("results.json").is_file(), "{}", stderr(&o));
    let o = subsim(&[
        "report",
        now.to_str().unwrap(),
        "--baseline",
        n2.to_str().unwrap(),
        "--history",
        n1.to_str().unwrap(),
    ]);
    assert!(o.status.code().is_some_and(|c| c <= 1), "{}", stderr(&o));
    let p = assert_prints_well(&now, "iteration", &tools);
    let printed: Vec<String> = p.pages.iter().flatten().map(|x| words(x)).collect();
    for part in [
        "Design iteration",
        "Trend across runs",
        "By requirement",
        "Autopilot gains",
    ] {
        assert!(printed.iter().any(|x| x == part), "{part} not printed");
    }
}

#[test]
fn envelope_uncertainty_and_localisation_reports_print_without_orphans_or_half_empty_pages() {
    let Some(tools) = tools() else { return };
    let dir = scratch("print-envelope-uncertainty");
    for (campaign, part) in [
        ("envelope", "Safe operating envelope"),
        ("uncertainty", "Uncertainty"),
        ("localise", "Discrepancy localisation"),
    ] {
        let out = dir.join(campaign);
        let o = run_into(
            &root().join(format!("tests/campaigns/{campaign}.yaml")),
            &out,
            &[],
        );
        assert!(out.join("report.html").is_file(), "{}", stderr(&o));
        let p = assert_prints_well(&out, campaign, &tools);
        assert!(
            p.pages.iter().flatten().any(|x| words(x) == part),
            "{campaign}: {part} not printed"
        );
    }
}

/// Made-up pages for the checks: `lines` per page, and the fill of each.
fn pages(lines: &[&[&str]], fills: &[f64]) -> Printed {
    Printed {
        pages: lines
            .iter()
            .map(|p| p.iter().map(|x| x.to_string()).collect())
            .collect(),
        fills: fills.to_vec(),
    }
}

#[test]
fn the_checks_find_what_they_look_for() {
    let html = "<h2>Requirements</h2><h3>By case</h3><p>One row per case.</p>\
        <table><thead><tr><th>Case</th><th>Requirement</th><th class=\"num\">Value</th></tr></thead>\
        <tbody><tr><td>a</td></tr></tbody></table><svg><text>Case</text></svg>\
        <h3>Newly failing (0)</h3><p>None.</p><h3>Next</h3>";
    let l = layout(html);
    assert_eq!(
        l.headings,
        ["Requirements", "By case", "Newly failing (0)", "Next"]
    );
    assert_eq!(l.headers, [vec!["Case", "Requirement", "Value"]]);
    let header = " Case     Requirement    Value";
    let row = |c: &str| format!(" {c}        REQ-1          3 m");
    let (r1, r2, r3) = (row("c1"), row("c2"), row("c3"));
    let full = [0.9, 0.9, 0.9];

    // A heading as the last line; a heading whose paragraph is all that follows it while its
    // table goes on over the page.
    let p = pages(&[&["text", "By case"], &[header, &r1, &r2]], &full[..2]);
    assert_eq!(orphans(&l, &p).len(), 1, "{:?}", orphans(&l, &p));
    let p = pages(
        &[
            &["text", "By case", "One row per case."],
            &[header, &r1, &r2],
        ],
        &full[..2],
    );
    assert_eq!(orphans(&l, &p).len(), 1, "{:?}", orphans(&l, &p));
    // A heading with its whole (short) content, the next page opening the next part: fine.
    let p = pages(
        &[&["text", "Newly failing (0)", "None."], &["Next", "text"]],
        &full[..2],
    );
    assert_eq!(orphans(&l, &p), Vec::<String>::new());
    // A table header without a row at the foot; one row at the foot with the rest over the
    // page (even when a wrapped header puts a line above the repeated header).
    let p = pages(&[&["text", header], &[header, &r1, &r2]], &full[..2]);
    assert_eq!(orphans(&l, &p).len(), 1, "{:?}", orphans(&l, &p));
    let p = pages(
        &[
            &["text", header, &r1, " c1 more"],
            &[" Value", header, &r2, &r3],
        ],
        &full[..2],
    );
    assert_eq!(orphans(&l, &p).len(), 1, "{:?}", orphans(&l, &p));
    // Two rows at the foot, or a one-row table that ends there: fine.
    let p = pages(&[&["text", header, &r1, &r2], &[header, &r3]], &full[..2]);
    assert_eq!(orphans(&l, &p), Vec::<String>::new());
    let p = pages(&[&["text", header, &r1], &["Next"]], &full[..2]);
    assert_eq!(orphans(&l, &p), Vec::<String>::new());

    // Half empty: any page but the last.
    let p = pages(&[&["a"], &["b"], &["c"]], &[0.9, 0.45, 0.1]);
    assert_eq!(half_empty(&p).len(), 1, "{:?}", half_empty(&p));
    assert!(
        half_empty(&p)[0].starts_with("page 2 "),
        "{:?}",
        half_empty(&p)
    );

    // Header texts run together.
    let p = pages(&[&[" CaseRequirement   Value", &r1]], &[0.9]);
    assert_eq!(
        run_together(&l, &p),
        (vec!["CaseRequirement".to_string()], 2)
    );
    let p = pages(&[&[header, &r1]], &[0.9]);
    assert_eq!(run_together(&l, &p), (vec![], 2));

    // The ink of a made-up page: a dark row at three quarters of the page area.
    let (w, h) = (10usize, 297usize);
    let mut pgm = format!("P5\n{w} {h}\n255\n").into_bytes();
    let mut px = vec![255u8; w * h];
    let y = 12 + (273.0 * 0.75) as usize;
    px[y * w + 3] = 0;
    pgm.extend(px);
    assert!((fill(&pgm) - 0.75).abs() < 0.01, "{}", fill(&pgm));
}

/// One requirement's totals from results.json, in the order of first appearance.
#[derive(Debug)]
struct Expected {
    id: String,
    advisory: bool,
    failed: usize,
    total: usize,
}

#[test]
fn the_rollup_lists_failures_first_with_the_counts_and_the_filter_prints_what_it_shows() {
    let Some(_) = chromium_bin() else {
        println!("SKIPPED: chromium is not installed (apt-get install -y chromium poppler-utils)");
        return;
    };
    let dir = scratch("print-rollup");
    let out = dir.join("out");
    let o = run_into(&root().join("campaigns/nightly.yaml"), &out, &[]);
    assert!(out.join("report.html").is_file(), "{}", stderr(&o));

    // The roll-up rollup.rs promises, from results.json: required requirements with failures,
    // then advisory ones with failures, each by failures (most first), then those every case
    // met; ties in the order the requirements first appear (by case index).
    let results: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("results.json")).unwrap()).unwrap();
    let mut cases: Vec<&serde_json::Value> = results["cases"].as_array().unwrap().iter().collect();
    cases.sort_by_key(|c| c["index"].as_u64().unwrap());
    let mut expected: Vec<Expected> = Vec::new();
    for v in cases.iter().flat_map(|c| c["verdicts"].as_array().unwrap()) {
        let id = v["id"].as_str().unwrap();
        let at = match expected.iter().position(|e| e.id == id) {
            Some(i) => i,
            None => {
                expected.push(Expected {
                    id: id.to_string(),
                    advisory: v["severity"] == "advisory",
                    failed: 0,
                    total: 0,
                });
                expected.len() - 1
            }
        };
        expected[at].total += 1;
        if v["status"] != "pass" {
            expected[at].failed += 1;
        }
    }
    let group = |e: &Expected| match (e.failed > 0, e.advisory) {
        (true, false) => 0,
        (true, true) => 1,
        (false, _) => 2,
    };
    // A stable sort keeps the first-appearance order among ties.
    expected.sort_by_key(|e| {
        (
            group(e),
            if e.failed > 0 {
                usize::MAX - e.failed
            } else {
                0
            },
        )
    });
    for g in 0..3 {
        assert!(
            expected.iter().any(|e| group(e) == g),
            "the nightly campaign has requirements of each kind (group {g}): {expected:?}"
        );
    }

    // The roll-up as Chromium built the page.
    let page = out.join("report.html");
    let dom = chromium(&page, &["--dump-dom"], &dir);
    let dom = String::from_utf8_lossy(&dom.stdout).into_owned();
    let table = &dom[dom.find("id=\"rollup-table\"").expect("a roll-up table")..];
    let body = &table[table.find("<tbody>").unwrap()..table.find("</tbody>").unwrap()];
    let rows: Vec<(String, String, String)> = body
        .split("<tr ")
        .skip(1)
        .map(|row| {
            let attr = |name: &str| {
                let at = row.find(&format!("{name}=\"")).unwrap() + name.len() + 2;
                row[at..at + row[at..].find('"').unwrap()].to_string()
            };
            let cells = elements(row, "td");
            (attr("data-requirement"), attr("class"), text(cells[3]))
        })
        .collect();
    let want: Vec<(String, String, String)> = expected
        .iter()
        .map(|e| {
            let class = match group(e) {
                0 => "fail",
                1 => "advisory",
                _ => "pass",
            };
            (
                e.id.clone(),
                class.to_string(),
                format!("{} / {}", e.failed, e.total),
            )
        })
        .collect();
    assert_eq!(rows, want, "the roll-up's order or counts");

    // The per-case table in its default order: the rows not met first, each part in case
    // order, none hidden.
    let table = &dom[dom.find("id=\"requirement-table\"").unwrap()..];
    let body = &table[table.find("<tbody>").unwrap()..table.find("</tbody>").unwrap()];
    let verdicts: Vec<(bool, u64)> = body
        .split("<tr ")
        .skip(1)
        .map(|row| {
            let tag = &row[..row.find('>').unwrap()];
            assert!(!tag.contains("hidden"), "a hidden row: {tag}");
            let at = row.find("data-sort=\"").unwrap() + 11;
            let index = row[at..at + row[at..].find('"').unwrap()].parse().unwrap();
            (row.starts_with("class=\"pass\""), index)
        })
        .collect();
    let count: usize = expected.iter().map(|e| e.total).sum();
    assert_eq!(verdicts.len(), count, "a row per verdict");
    let mut sorted = verdicts.clone();
    sorted.sort();
    assert_eq!(
        verdicts, sorted,
        "not met first, then met, each in case order"
    );

    // "failures only" ticked: passing rows are hidden on screen and in print, and a line
    // above the table, printed, says how many were left out.
    let html = std::fs::read_to_string(&page).unwrap();
    let tick = "<script>document.getElementById(\"failures-only\").click();</script>\n</body>";
    assert!(html.contains("</body>"));
    let ticked = out.join("ticked.html");
    std::fs::write(&ticked, html.replace("</body>", tick)).unwrap();
    let dom = chromium(&ticked, &["--dump-dom"], &dir);
    let dom = String::from_utf8_lossy(&dom.stdout).into_owned();
    let hidden = dom
        .split("<tr ")
        .map(|row| &row[..row.find('>').unwrap_or(0)])
        .filter(|tag| tag.starts_with("class=\"pass\"") && tag.contains(" hidden=\"\""))
        .count();
    let passing = verdicts.iter().filter(|(pass, _)| *pass).count();
    assert_eq!(
        hidden, passing,
        "the filter hides the passing rows on screen"
    );
    let shown = count - passing;
    let note = format!(
        "Showing failures only: {shown} of {count} rows; the {passing} that met their requirement are left out"
    );
    assert!(dom.contains(&note), "no line `{note}`");
    let Some(tools) = poppler() else { return };
    let plain = print(&page, &dir, "plain", &tools);
    let filtered = print(&ticked, &dir, "ticked", &tools);
    let printed = |p: &Printed| {
        p.pages
            .iter()
            .flatten()
            .map(|x| words(x))
            .collect::<Vec<_>>()
    };
    let (plain, filtered) = (printed(&plain), printed(&filtered));
    assert!(
        filtered
            .iter()
            .any(|x| x.starts_with("Showing failures only:")),
        "the filter's line is not printed"
    );
    assert!(
        !plain.iter().any(|x| x.contains("Showing failures only")),
        "the line without the filter"
    );
    // A passing row of the requirement table (its verdict cell `pass`) is printed without
    // the filter and not with it.
    let pass_rows = |lines: &[String]| lines.iter().filter(|x| x.ends_with(" pass")).count();
    assert!(
        pass_rows(&plain) >= passing,
        "{} pass rows",
        pass_rows(&plain)
    );
    assert!(
        pass_rows(&filtered) + passing <= pass_rows(&plain),
        "printed with the filter: {} pass rows of {}",
        pass_rows(&filtered),
        pass_rows(&plain)
    );
}

/// Run at load after `sort.js`: sorts the per-case requirement table by its first column
/// (case id) and writes the order of its rows (their places in the report's order) into a
/// `pre` as they stand after the sort, during a print (between beforeprint and afterprint)
/// and after it, with the header's sort mark each time.
const SORT_AND_PRINT: &str = r#"<script>
(function () {
  var table = document.getElementById('requirement-table');
  var header = table.tHead.rows[0].cells[0];
  function order() {
    return Array.prototype.map.call(table.tBodies[0].rows, function (r) {
      return r.getAttribute('data-default-order');
    }).join(',') + ' | ' + header.getAttribute('aria-sort');
  }
  header.click();
  var lines = ['sorted ' + order()];
  window.dispatchEvent(new Event('beforeprint'));
  lines.push('printing ' + order());
  window.dispatchEvent(new Event('afterprint'));
  lines.push('after ' + order());
  var pre = document.createElement('pre');
  pre.id = 'sort-orders';
  pre.textContent = lines.join('\n');
  document.body.appendChild(pre);
})();
</script>"#;

#[test]
fn a_table_sorted_on_screen_prints_in_the_reports_order_and_returns_to_the_readers() {
    let Some(_) = chromium_bin() else {
        println!("SKIPPED: chromium is not installed (apt-get install -y chromium poppler-utils)");
        return;
    };
    let dir = scratch("print-sorted");
    let out = dir.join("out");
    let o = run_into(&root().join("campaigns/nightly.yaml"), &out, &[]);
    let page = out.join("report.html");
    assert!(page.is_file(), "{}", stderr(&o));
    let html = std::fs::read_to_string(&page).unwrap();

    // In the DOM: the reader's order on screen, the report's (failures first) while printing,
    // the reader's again after.
    let probe = out.join("sorted-probe.html");
    std::fs::write(
        &probe,
        html.replace("</body>", &format!("{SORT_AND_PRINT}\n</body>")),
    )
    .unwrap();
    let dom = chromium(&probe, &["--dump-dom"], &dir);
    let dom = String::from_utf8_lossy(&dom.stdout).into_owned();
    let at = dom.find("<pre id=\"sort-orders\">").expect("the probe ran");
    let body = &dom[at..];
    let body = &body[body.find('>').unwrap() + 1..body.find("</pre>").unwrap()];
    let orders: Vec<(Vec<usize>, &str)> = body
        .lines()
        .map(|l| {
            let (rows, mark) = l.split_once(' ').unwrap().1.split_once(" | ").unwrap();
            (rows.split(',').map(|r| r.parse().unwrap()).collect(), mark)
        })
        .collect();
    let [sorted, printing, after] = orders.as_slice() else {
        panic!("{body}")
    };
    let report_order: Vec<usize> = (0..sorted.0.len()).collect();
    assert!(report_order.len() > 50, "{body}");
    assert_ne!(sorted.0, report_order, "the sort changed the order");
    assert_eq!(sorted.1, "ascending");
    assert_eq!(printing.0, report_order, "printed in the report's order");
    assert_eq!(printing.1, "null", "no sort mark in print");
    assert_eq!(after, sorted, "the reader's order back after the print");

    // On paper: a page sorted before it was printed (as `--print-to-pdf` of it does) prints
    // as the page that was never sorted.
    let Some(tools) = poppler() else { return };
    let sort = "<script>document.getElementById(\"requirement-table\").tHead.rows[0].cells[0].click();</script>\n</body>";
    let sorted_page = out.join("sorted.html");
    std::fs::write(&sorted_page, html.replace("</body>", sort)).unwrap();
    let plain = print(&page, &dir, "plain", &tools);
    let sorted = print(&sorted_page, &dir, "sorted", &tools);
    assert_eq!(
        plain.pages, sorted.pages,
        "the screen's sort changed the print"
    );
}
