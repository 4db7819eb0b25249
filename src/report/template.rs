//! The Tera templates of `templates/`, compiled into the binary (`include_str!`) and registered
//! by name, and the report date.
//!
//! The page is written in pieces, in this order ([`super::page`]): `report.html` (head, cover,
//! `baseline.html`, `history.html` with `--history`, and `requirements.html`, the requirement
//! table up to its rows), `requirement_rows.html` (the rows of one case, once per case),
//! `requirements_end.html`; per manoeuvre the parts of `section.html` (`part`: `head`, the
//! case table's `cases_head`, `case_rows.html`, `cases_end`, then `figures`, the cases not
//! plotted as `unplotted_head`, `unplotted_rows.html`, `unplotted_end`, and `end`; the table
//! comes before the figures for a manoeuvre of at most 6 cases, at the end for a larger one);
//! `sections.html` (`comparison.html`, then `envelope.html` when the output folder has an
//! envelope.json and `uncertainty.html` when its cases ran uncertainty samples),
//! `appendix.html` (up to the solver counter rows), `counter_rows.html` (once per case),
//! `autopilots.html`, `autopilot_rows.html` (once per steered case) and `report_end.html`, which
//! inlines `sort.js`; `report.html` inlines `report.css`. Each piece ends exactly where the next
//! begins, so some files have no final newline. Templates whose names end in `.html` are
//! HTML-escaped; the SVGs are inserted with `| safe` (they come from [`crate::plot`], never from
//! user text: titles and labels inside them are escaped by plotters).

use std::time::{SystemTime, UNIX_EPOCH};

use tera::Tera;

use super::error::ReportError;

/// The templates, by name.
pub const TEMPLATES: [(&str, &str); 21] = [
    ("report.html", include_str!("../../templates/report.html")),
    ("cover.html", include_str!("../../templates/cover.html")),
    (
        "baseline.html",
        include_str!("../../templates/baseline.html"),
    ),
    ("history.html", include_str!("../../templates/history.html")),
    (
        "requirements.html",
        include_str!("../../templates/requirements.html"),
    ),
    (
        "requirement_rows.html",
        include_str!("../../templates/requirement_rows.html"),
    ),
    (
        "requirements_end.html",
        include_str!("../../templates/requirements_end.html"),
    ),
    (
        "sections.html",
        include_str!("../../templates/sections.html"),
    ),
    ("section.html", include_str!("../../templates/section.html")),
    (
        "case_rows.html",
        include_str!("../../templates/case_rows.html"),
    ),
    (
        "unplotted_rows.html",
        include_str!("../../templates/unplotted_rows.html"),
    ),
    (
        "comparison.html",
        include_str!("../../templates/comparison.html"),
    ),
    (
        "appendix.html",
        include_str!("../../templates/appendix.html"),
    ),
    (
        "envelope.html",
        include_str!("../../templates/envelope.html"),
    ),
    (
        "uncertainty.html",
        include_str!("../../templates/uncertainty.html"),
    ),
    (
        "counter_rows.html",
        include_str!("../../templates/counter_rows.html"),
    ),
    (
        "autopilots.html",
        include_str!("../../templates/autopilots.html"),
    ),
    (
        "autopilot_rows.html",
        include_str!("../../templates/autopilot_rows.html"),
    ),
    (
        "report_end.html",
        include_str!("../../templates/report_end.html"),
    ),
    ("report.css", include_str!("../../templates/report.css")),
    ("sort.js", include_str!("../../templates/sort.js")),
];

/// A Tera instance with every template registered.
pub fn engine() -> Result<Tera, ReportError> {
    let mut tera = Tera::new();
    tera.add_raw_templates(TEMPLATES)
        .map_err(|e| ReportError::Template(e.to_string()))?;
    Ok(tera)
}

/// The date printed on a report: `SOURCE_DATE_EPOCH` (seconds since 1970-01-01 UTC, for
/// reproducible output) when set and valid, else now; as `YYYY-MM-DD HH:MM UTC`.
pub fn report_date() -> String {
    let epoch = std::env::var("SOURCE_DATE_EPOCH")
        .ok()
        .and_then(|s| s.trim().parse::<i64>().ok())
        .unwrap_or_else(|| {
            SystemTime::now()
                .duration_since(UNIX_EPOCH)
                .map_or(0, |d| d.as_secs() as i64)
        });
    utc_text(epoch)
}

/// Seconds since 1970-01-01 UTC as `YYYY-MM-DD HH:MM UTC` (proleptic Gregorian calendar).
pub fn utc_text(epoch: i64) -> String {
    let days = epoch.div_euclid(86_400);
    let secs = epoch.rem_euclid(86_400);
    // Days to civil date (H. Hinnant, "chrono-compatible low-level date algorithms").
    let z = days + 719_468;
    let era = z.div_euclid(146_097);
    let doe = z.rem_euclid(146_097);
    let yoe = (doe - doe / 1460 + doe / 36_524 - doe / 146_096) / 365;
    let doy = doe - (365 * yoe + yoe / 4 - yoe / 100);
    let mp = (5 * doy + 2) / 153;
    let day = doy - (153 * mp + 2) / 5 + 1;
    let month = if mp < 10 { mp + 3 } else { mp - 9 };
    let year = yoe + era * 400 + i64::from(month <= 2);
    format!(
        "{year:04}-{month:02}-{day:02} {:02}:{:02} UTC",
        secs / 3600,
        secs % 3600 / 60
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn dates_in_utc() {
        assert_eq!(utc_text(0), "1970-01-01 00:00 UTC");
        assert_eq!(utc_text(951_782_400), "2000-02-29 00:00 UTC");
        assert_eq!(utc_text(1_796_999_999), "2026-12-11 14:39 UTC");
        assert_eq!(utc_text(-1), "1969-12-31 23:59 UTC");
    }

    #[test]
    fn every_template_parses() {
        let tera = engine().unwrap();
        for (name, _) in TEMPLATES {
            assert!(tera.get_template_names().any(|n| n == name), "{name}");
        }
    }
}
