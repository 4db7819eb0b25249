//! Helpers shared by the integration tests that run the `subsim` binary.
#![allow(dead_code)]

pub mod probe;

use std::path::PathBuf;
use std::process::{Command, Output};

/// The project root.
pub fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

/// Runs the `subsim` binary in the project root.
pub fn subsim(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_subsim"))
        .args(args)
        .current_dir(root())
        .output()
        .expect("the subsim binary runs")
}

/// A fresh, empty temporary folder named after the test.
pub fn tempdir(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("subsim-test-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

/// The process's standard error as text.
pub fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

/// `subsim run CAMPAIGN --out OUT EXTRA...`.
pub fn run_into(campaign: &std::path::Path, out: &std::path::Path, extra: &[&str]) -> Output {
    let mut args = vec![
        "run",
        campaign.to_str().expect("a UTF-8 path"),
        "--out",
        out.to_str().expect("a UTF-8 path"),
    ];
    args.extend_from_slice(extra);
    subsim(&args)
}

/// A campaign body (after the vessel line) with one case that completes and one that diverges
/// (20 kn, rudder hard over, 10 s fixed steps).
pub const ONE_OK_ONE_DIVERGING: &str = r#"manoeuvres:
  - name: ok
    kind: turning_circle
    with: {speed_kn: 5, rudder_deg: -20, duration_s: 100}
    requirements:
      - {id: REQ-1, metric: advance_m, limit: "<= 200 m"}
  - name: blows-up
    kind: turning_circle
    with: {speed_kn: 20, rudder_deg: -35, duration_s: 100, fixed_step_s: 10}
    requirements:
      - {id: REQ-2, metric: advance_m, limit: "<= 200 m"}
"#;

/// The first of `names` found on `PATH`.
pub fn find_tool(names: &[&str]) -> Option<PathBuf> {
    let path = std::env::var_os("PATH")?;
    names.iter().find_map(|n| {
        std::env::split_paths(&path)
            .map(|d| d.join(n))
            .find(|p| p.is_file())
    })
}

/// The headless browser, when one is installed.
pub fn chromium_bin() -> Option<PathBuf> {
    find_tool(&["chromium", "chromium-browser", "google-chrome"])
}

/// Runs headless Chromium on the file `page` with `extra` arguments (`--dump-dom`,
/// `--print-to-pdf=...`), with a profile folder in `scratch`.
pub fn chromium(page: &std::path::Path, extra: &[&str], scratch: &std::path::Path) -> Output {
    let bin = chromium_bin().expect("chromium is installed");
    let profile = scratch.join(format!("profile-{}", extra.len()));
    Command::new(bin)
        .args(subsim::report::pdf::HEADLESS_FLAGS)
        .args(["--enable-logging=stderr", "--v=0"])
        .arg(format!("--user-data-dir={}", profile.display()))
        .args(extra)
        .arg(format!("file://{}", page.display()))
        .output()
        .expect("chromium runs")
}

/// A copy of the repository's vessel file in `dir` (named `name`) with each hydrodynamic
/// coefficient of `scaled` multiplied by its factor; panics when a key is not in the file.
pub fn vessel_variant(dir: &std::path::Path, name: &str, scaled: &[(&str, f64)]) -> PathBuf {
    let text = std::fs::read_to_string(root().join("coefficients/flipper_topolino.yaml")).unwrap();
    let mut found = vec![false; scaled.len()];
    let lines: Vec<String> = text
        .lines()
        .map(|line| {
            for (i, (key, factor)) in scaled.iter().enumerate() {
                // `  KEY: VALUE` in the hydrodynamics block (the provenance block's values
                // are text, not numbers).
                if let Some(v) = line.strip_prefix(&format!("  {key}: "))
                    && let Ok(x) = v.trim().parse::<f64>()
                {
                    found[i] = true;
                    return format!("  {key}: {:?}", x * factor);
                }
            }
            line.to_string()
        })
        .collect();
    assert!(
        found.iter().all(|f| *f),
        "keys {scaled:?} not all in the vessel file"
    );
    let path = dir.join(name);
    std::fs::write(&path, lines.join("\n") + "\n").unwrap();
    path
}

/// A scratch folder, removed when the test passes (kept for a look when it fails).
pub struct Scratch(PathBuf);

impl std::ops::Deref for Scratch {
    type Target = std::path::Path;
    fn deref(&self) -> &std::path::Path {
        &self.0
    }
}

impl Drop for Scratch {
    fn drop(&mut self) {
        if !std::thread::panicking() {
            let _ = std::fs::remove_dir_all(&self.0);
        }
    }
}

/// A fresh, empty [`Scratch`] folder named after the test.
pub fn scratch(name: &str) -> Scratch {
    Scratch(tempdir(name))
}

/// The results.json of the output folder `out`, as JSON.
pub fn results(out: &std::path::Path) -> serde_json::Value {
    serde_json::from_str(&std::fs::read_to_string(out.join("results.json")).unwrap()).unwrap()
}

/// The case `id` of results `r`.
pub fn case<'a>(r: &'a serde_json::Value, id: &str) -> &'a serde_json::Value {
    r["cases"]
        .as_array()
        .unwrap()
        .iter()
        .find(|c| c["id"] == id)
        .unwrap_or_else(|| panic!("no case {id}"))
}

/// The verdict of requirement `id` of case `c`.
pub fn verdict<'a>(c: &'a serde_json::Value, id: &str) -> &'a serde_json::Value {
    c["verdicts"]
        .as_array()
        .unwrap()
        .iter()
        .find(|v| v["id"] == id)
        .unwrap_or_else(|| panic!("no verdict {id} in {}", c["id"]))
}

/// The inline SVG documents of the page whose title contains `title`.
pub fn svg_figures<'h>(html: &'h str, title: &str) -> Vec<&'h str> {
    html.split("<svg ")
        .skip(1)
        .map(|rest| &rest[..rest.find("</svg>").unwrap_or(rest.len())])
        .filter(|svg| {
            svg.lines()
                .any(|l| l.contains("class=\"title\"") && l.contains(title))
        })
        .collect()
}

/// The body rows of the table HTML `table` (from its opening tag on), each cell as its text
/// (inner tags dropped, `&gt;` unescaped, trimmed) and its class attribute.
pub fn body_rows(table: &str) -> Vec<Vec<(String, String)>> {
    let body = &table[table.find("<tbody>").expect("a table body")..];
    body.split("<tr")
        .skip(1)
        .map(|row| {
            row.split("<td")
                .skip(1)
                .map(|cell| {
                    let open = &cell[..cell.find('>').unwrap()];
                    let class = open
                        .split("class=\"")
                        .nth(1)
                        .and_then(|c| c.split('"').next())
                        .unwrap_or("")
                        .to_string();
                    let inner = &cell[cell.find('>').unwrap() + 1..];
                    let inner = &inner[..inner.find("</td>").unwrap()];
                    let mut text = String::new();
                    let mut tag = false;
                    for ch in inner.chars() {
                        match ch {
                            '<' => tag = true,
                            '>' => tag = false,
                            c if !tag => text.push(c),
                            _ => {}
                        }
                    }
                    (text.replace("&gt;", ">").trim().to_string(), class)
                })
                .collect()
        })
        .collect()
}

/// Renders every page of `pdf` to an image with `pdftoppm` (`format`: `-png`, `-gray`, ...; at
/// `dpi`) as `<dir>/<stem>-<n>.<ext>`, and returns the images in page order.
pub fn pdf_pages(
    pdftoppm: &std::path::Path,
    pdf: &std::path::Path,
    (dir, stem): (&std::path::Path, &str),
    (dpi, format): (u32, &str),
) -> Vec<PathBuf> {
    let o = Command::new(pdftoppm)
        .args(["-r", &dpi.to_string(), format])
        .arg(pdf)
        .arg(dir.join(stem))
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", stderr(&o));
    let mut images: Vec<PathBuf> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| {
            p.file_name()
                .unwrap()
                .to_string_lossy()
                .starts_with(&format!("{stem}-"))
        })
        .collect();
    images.sort();
    images
}
