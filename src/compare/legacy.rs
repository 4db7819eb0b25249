//! Reading reference files: the legacy simulator's whitespace matrix and subsim's own trace CSV,
//! both into a [`ReferenceSeries`].
//!
//! Legacy layout (thesis Sec. 6, docs/model.md Sec. 12): one row per sample, 24 whitespace-separated
//! numbers in the order of [`LEGACY_COLUMNS`]
//! (`t x0 y0 z0 psi d1 d2 d3 d4 u v phi ds dr V -psi -ds beta theta r db Q n J`). The units come
//! from a `#` header line naming every column with its unit in brackets
//! (`# t[s] x0[m] ... r[deg/s] ... Q[Nm] n[rpm] J[-]`), or, for a file without one, from a
//! [`LegacyUnits`] map given by the caller; when both are present they must agree.
//!
//! - `-psi` and `-ds` are the sign-flipped copies of `psi` and `ds` the legacy program printed
//!   for its plots. They are parsed (a malformed number there is still an error) but not kept:
//!   `psi` and `ds` carry the same information.
//! - A header line is a `#` line before the first data row whose first word is `t` or starts with
//!   `t[`; other `#` lines are comments. Blank lines, `\r\n` line ends and a UTF-8 byte-order mark
//!   are accepted.
//! - Times must be finite and strictly increasing; every value must be a finite number.
//!
//! A trace CSV follows the same rules (at least one data row, finite values, strictly increasing
//! times; [`check_trace_rows`]), its errors naming the file, the line and the column's header.
//!
//! Every error names the file, the 1-based line and the column (1-based index and legacy name).

use std::path::{Path, PathBuf};

use super::series::ReferenceSeries;
use super::trace_rows::check_trace_rows;
use super::units::{LEGACY_COLUMNS, LegacyUnits, Unit};
use crate::output::{OutputError, parse_trace_csv};

/// A reference file that cannot be read.
#[derive(Debug, thiserror::Error)]
pub enum ReferenceError {
    #[error("{}: cannot read: {source}", path.display())]
    Io {
        path: PathBuf,
        #[source]
        source: std::io::Error,
    },
    /// A problem at one place of a legacy file. `column` is 1-based; `name` is the legacy
    /// column name, `None` past the last column.
    #[error("{}:{line}: {}: {message}", path.display(), column_label(*column, name.as_deref()))]
    Legacy {
        path: PathBuf,
        line: usize,
        column: usize,
        name: Option<String>,
        message: String,
    },
    /// A problem with a reference file as a whole (no data, no units).
    #[error("{}: {message}", path.display())]
    LegacyFile { path: PathBuf, message: String },
    /// A value of a trace-CSV reference that breaks the rules of a legacy file's rows (a
    /// non-finite number, a time not after the one before). `column` is 1-based; `name` is the
    /// header's name of the column.
    #[error("{}:{line}: column {column} `{name}`: {message}", path.display())]
    TraceRow {
        path: PathBuf,
        line: usize,
        column: usize,
        name: &'static str,
        message: String,
    },
    /// A malformed trace CSV (the message names file, line and column).
    #[error(transparent)]
    Trace(#[from] OutputError),
}

fn column_label(column: usize, name: Option<&str>) -> String {
    match name {
        Some(name) => format!("column {column} `{name}`"),
        None => format!("column {column}"),
    }
}

/// Read a reference file of either layout: a trace CSV (first line `t_s,...`) or a legacy
/// matrix. `units` is used for a legacy file (see [`parse_legacy`]) and ignored for a CSV, whose
/// header fixes its units.
pub fn read_reference(
    path: impl AsRef<Path>,
    units: Option<&LegacyUnits>,
) -> Result<ReferenceSeries, ReferenceError> {
    let path = path.as_ref();
    let text = read_text(path)?;
    let first = text
        .trim_start_matches('\u{feff}')
        .lines()
        .find(|l| !l.trim().is_empty())
        .unwrap_or_default();
    if first.trim_start().starts_with("t_s") {
        let samples = parse_trace_csv(text.as_bytes(), path)?;
        check_trace_rows(&text).map_err(|d| match d.line {
            Some(line) => ReferenceError::TraceRow {
                path: path.to_path_buf(),
                line,
                column: d.column,
                name: d.name,
                message: d.message,
            },
            None => ReferenceError::LegacyFile {
                path: path.to_path_buf(),
                message: d.message,
            },
        })?;
        Ok(ReferenceSeries::from_samples(&samples))
    } else {
        parse_legacy(&text, path, units)
    }
}

/// The text of a reference file, read within [`crate::yaml::MAX_REFERENCE_BYTES`].
fn read_text(path: &Path) -> Result<String, ReferenceError> {
    let io = |source| ReferenceError::Io {
        path: path.to_path_buf(),
        source,
    };
    let bytes = crate::yaml::read_input(path, crate::yaml::MAX_REFERENCE_BYTES).map_err(io)?;
    String::from_utf8(bytes).map_err(|e| {
        io(std::io::Error::new(
            std::io::ErrorKind::InvalidData,
            format!("not UTF-8 text (byte {})", e.utf8_error().valid_up_to() + 1),
        ))
    })
}

/// Read a legacy file (see the module docs).
pub fn read_legacy(
    path: impl AsRef<Path>,
    units: Option<&LegacyUnits>,
) -> Result<ReferenceSeries, ReferenceError> {
    let path = path.as_ref();
    let text = read_text(path)?;
    parse_legacy(&text, path, units)
}

/// Parse legacy text; `origin` names the file in errors. `units` gives the units of a file
/// without a header line; with a header, a `units` that disagrees with it is an error.
pub fn parse_legacy(
    text: &str,
    origin: &Path,
    units: Option<&LegacyUnits>,
) -> Result<ReferenceSeries, ReferenceError> {
    let at = |line: usize, index: usize, message: String| ReferenceError::Legacy {
        path: origin.to_path_buf(),
        line,
        column: index + 1,
        name: LEGACY_COLUMNS.get(index).map(|c| c.name.to_string()),
        message,
    };
    let mut header: Option<LegacyUnits> = None;
    let mut data_seen = false;
    let mut columns: Vec<Vec<f64>> = vec![Vec::new(); LEGACY_COLUMNS.len()];
    for (i, raw) in text.lines().enumerate() {
        let line_no = i + 1;
        let raw = if i == 0 {
            raw.trim_start_matches('\u{feff}')
        } else {
            raw
        };
        let line = raw.trim();
        if line.is_empty() {
            continue;
        }
        if let Some(rest) = line.strip_prefix('#') {
            if !is_header(rest) {
                continue;
            }
            if header.is_some() || data_seen {
                let what = if data_seen {
                    "a column header line after the first data row"
                } else {
                    "a second column header line"
                };
                return Err(at(line_no, 0, what.into()));
            }
            let found = parse_header(rest).map_err(|(index, m)| at(line_no, index, m))?;
            if let Some(given) = units
                && let Some(k) = (0..LEGACY_COLUMNS.len()).find(|&k| given.unit(k) != found.unit(k))
            {
                return Err(at(
                    line_no,
                    k,
                    format!(
                        "the header says `{}`, the units given by the caller say `{}`",
                        found.unit(k),
                        given.unit(k)
                    ),
                ));
            }
            header = Some(found);
            continue;
        }
        let Some(units) = header.as_ref().or(units) else {
            return Err(ReferenceError::LegacyFile {
                path: origin.to_path_buf(),
                message: format!(
                    "line {line_no}: data before any `#` header line naming the units \
                     (`# t[s] x0[m] ...`), and no units map was given"
                ),
            });
        };
        data_seen = true;
        let n_fields = line.split_whitespace().count();
        let mut fields = line.split_whitespace();
        for (k, column) in columns.iter_mut().enumerate() {
            let Some(field) = fields.next() else {
                return Err(at(
                    line_no,
                    k,
                    format!(
                        "missing: the row has {n_fields} fields, expected {}",
                        LEGACY_COLUMNS.len()
                    ),
                ));
            };
            let x: f64 = field
                .parse()
                .map_err(|_| at(line_no, k, format!("`{field}` is not a number")))?;
            if !x.is_finite() {
                return Err(at(line_no, k, format!("`{field}` is not a finite number")));
            }
            column.push(units.unit(k).to_internal(x));
        }
        if fields.next().is_some() {
            return Err(at(
                line_no,
                LEGACY_COLUMNS.len(),
                format!(
                    "the row has {n_fields} fields, expected {}",
                    LEGACY_COLUMNS.len()
                ),
            ));
        }
        let t = &columns[0];
        if let [.., before, now] = t[..]
            && now <= before
        {
            return Err(at(
                line_no,
                0,
                format!("t = {now} s does not come after the previous row's t = {before} s"),
            ));
        }
    }
    if columns[0].is_empty() {
        return Err(ReferenceError::LegacyFile {
            path: origin.to_path_buf(),
            message: "no data rows".into(),
        });
    }
    let mut columns = columns.into_iter();
    let times = columns.next().unwrap_or_default();
    let channels = LEGACY_COLUMNS[1..]
        .iter()
        .zip(columns)
        .filter_map(|(c, values)| c.channel.map(|name| (name.to_string(), values)))
        .collect();
    Ok(ReferenceSeries { times, channels })
}

/// Whether the text after a `#` is the column header (first word `t` or `t[...]`).
fn is_header(rest: &str) -> bool {
    rest.split_whitespace()
        .next()
        .is_some_and(|w| w == "t" || w.starts_with("t["))
}

/// Words of a header line; a bracket keeps its blanks (`Q[N m]` is one word).
fn header_words(rest: &str) -> Vec<&str> {
    let mut words = Vec::new();
    let mut start = None;
    let mut depth = 0usize;
    for (i, ch) in rest.char_indices() {
        match ch {
            '[' => {
                depth += 1;
                start.get_or_insert(i);
            }
            ']' => {
                depth = depth.saturating_sub(1);
                start.get_or_insert(i);
            }
            c if c.is_whitespace() && depth == 0 => {
                if let Some(s) = start.take() {
                    words.push(&rest[s..i]);
                }
            }
            _ => {
                start.get_or_insert(i);
            }
        }
    }
    if let Some(s) = start {
        words.push(&rest[s..]);
    }
    words
}

/// The units a header line names; errors carry the 0-based column index.
fn parse_header(rest: &str) -> Result<LegacyUnits, (usize, String)> {
    let words = header_words(rest);
    let mut units = [Unit::Dimensionless; 24];
    for (k, column) in LEGACY_COLUMNS.iter().enumerate() {
        let Some(word) = words.get(k) else {
            return Err((
                k,
                format!(
                    "the header ends after {k} columns, expected `{}[{}]` next",
                    column.name, column.standard_unit
                ),
            ));
        };
        let (name, unit_text) = match word.split_once('[') {
            Some((name, rest)) => match rest.strip_suffix(']') {
                Some(unit) => (name, unit),
                None => return Err((k, format!("header `{word}`: no closing `]`"))),
            },
            None => {
                return Err((
                    k,
                    format!(
                        "header `{word}` names no unit, expected `{}[<unit>]`",
                        column.name
                    ),
                ));
            }
        };
        if name != column.name {
            return Err((
                k,
                format!(
                    "header column {} is `{name}`, expected `{}` (the legacy order is \
                     t x0 y0 z0 psi d1 d2 d3 d4 u v phi ds dr V -psi -ds beta theta r db Q n J)",
                    k + 1,
                    column.name
                ),
            ));
        }
        let unit: Unit = unit_text.parse().map_err(|e| (k, format!("{e}")))?;
        if unit.quantity() != column.quantity {
            return Err((
                k,
                format!(
                    "`{unit}` is {}, but `{}` is {}",
                    unit.quantity(),
                    column.name,
                    column.quantity
                ),
            ));
        }
        units[k] = unit;
    }
    if let Some(extra) = words.get(LEGACY_COLUMNS.len()) {
        return Err((
            LEGACY_COLUMNS.len(),
            format!("unexpected header word `{extra}` after `J[-]`"),
        ));
    }
    Ok(LegacyUnits::from_array(units))
}

#[cfg(test)]
mod tests {
    use super::*;

    const HEADER: &str = "# t[s] x0[m] y0[m] z0[m] psi[deg] d1[deg] d2[deg] d3[deg] d4[deg] \
        u[m/s] v[m/s] phi[deg] ds[deg] dr[deg] V[m/s] -psi[deg] -ds[deg] beta[deg] theta[deg] \
        r[deg/s] db[deg] Q[Nm] n[rpm] J[-]";

    fn row(t: f64) -> String {
        let mut v: Vec<String> = (0..24).map(|k| format!("{k}")).collect();
        v[0] = format!("{t}");
        v.join(" ")
    }

    fn parse(text: &str, units: Option<&LegacyUnits>) -> Result<ReferenceSeries, String> {
        parse_legacy(text, Path::new("ref/x.legacy.txt"), units).map_err(|e| e.to_string())
    }

    #[test]
    fn reads_columns_into_trace_channels_in_si() {
        let text = format!(
            "\u{feff}{HEADER}\r\n# a comment\r\n{}\r\n\r\n{}",
            row(0.0),
            row(0.5)
        );
        let s = parse(&text, None).expect("parse");
        assert_eq!(s.times, [0.0, 0.5]);
        assert_eq!(s.channels.len(), 21);
        assert_eq!(s.channel("x0_m"), Some(&[1.0, 1.0][..]));
        assert_eq!(s.channel("psi_deg"), Some(&[4f64.to_radians(); 2][..]));
        assert_eq!(s.channel("delta4_deg"), Some(&[8f64.to_radians(); 2][..]));
        assert_eq!(s.channel("r_degps"), Some(&[19f64.to_radians(); 2][..]));
        assert_eq!(s.channel("deltab_deg"), Some(&[20f64.to_radians(); 2][..]));
        assert_eq!(s.channel("Q_Nm"), Some(&[21.0; 2][..]));
        assert_eq!(s.channel("n_rpm"), Some(&[22.0; 2][..]));
        assert_eq!(s.channel("J"), Some(&[23.0; 2][..]));
        assert!(s.channel("w_mps").is_none());
        // A header word may hold a blank inside its brackets.
        let spaced = HEADER.replace("Q[Nm]", "Q[kN m]");
        let s = parse(&format!("{spaced}\n{}", row(0.0)), None).expect("parse");
        assert_eq!(s.channel("Q_Nm"), Some(&[21000.0][..]));
    }

    #[test]
    fn header_errors_name_line_and_column() {
        let bad = HEADER.replace("psi[deg] d1", "psi[furlong] d1");
        assert_eq!(
            parse(&format!("{bad}\n"), None).expect_err("unit"),
            "ref/x.legacy.txt:1: column 5 `psi`: unknown unit `furlong` (known: s, m, deg, rad, \
             deg/s, rad/s, m/s, kn, Nm, kNm, rpm, rps, -)"
        );
        let bad = HEADER.replace("r[deg/s]", "r[deg]");
        assert_eq!(
            parse(&format!("{bad}\n"), None).expect_err("quantity"),
            "ref/x.legacy.txt:1: column 20 `r`: `deg` is an angle, but `r` is an angular rate"
        );
        let bad = HEADER.replace("d2[deg] d3", "d3[deg] d2");
        let e = parse(&format!("\n{bad}\n"), None).expect_err("order");
        assert!(
            e.starts_with(
                "ref/x.legacy.txt:2: column 7 `d2`: header column 7 is `d3`, expected `d2`"
            ),
            "{e}"
        );
        let bad = HEADER.replace(" J[-]", "");
        let e = parse(&format!("{bad}\n"), None).expect_err("short");
        assert_eq!(
            e,
            "ref/x.legacy.txt:1: column 24 `J`: the header ends after 23 columns, expected `J[-]` next"
        );
        let e = parse(&format!("{HEADER} T[N]\n"), None).expect_err("long");
        assert_eq!(
            e,
            "ref/x.legacy.txt:1: column 25: unexpected header word `T[N]` after `J[-]`"
        );
        let bad = HEADER.replace("x0[m]", "x0");
        let e = parse(&format!("{bad}\n"), None).expect_err("no unit");
        assert_eq!(
            e,
            "ref/x.legacy.txt:1: column 2 `x0`: header `x0` names no unit, expected `x0[<unit>]`"
        );
        let e = parse(&format!("{HEADER}\n{}\n{HEADER}\n", row(0.0)), None).expect_err("2nd");
        assert_eq!(
            e,
            "ref/x.legacy.txt:3: column 1 `t`: a column header line after the first data row"
        );
    }

    #[test]
    fn row_errors_name_line_and_column() {
        let short: Vec<String> = row(0.5).split(' ').take(23).map(String::from).collect();
        let e = parse(
            &format!("{HEADER}\n{}\n{}\n", row(0.0), short.join(" ")),
            None,
        )
        .expect_err("short");
        assert_eq!(
            e,
            "ref/x.legacy.txt:3: column 24 `J`: missing: the row has 23 fields, expected 24"
        );
        let e = parse(&format!("{HEADER}\n{} 24\n", row(0.0)), None).expect_err("long");
        assert_eq!(
            e,
            "ref/x.legacy.txt:2: column 25: the row has 25 fields, expected 24"
        );
        let bad = row(0.0).replace(" 12 ", " 1,2 ");
        let e = parse(&format!("{HEADER}\n{bad}\n"), None).expect_err("number");
        assert_eq!(
            e,
            "ref/x.legacy.txt:2: column 13 `ds`: `1,2` is not a number"
        );
        let bad = row(0.0).replace(" 15 ", " nan ");
        let e = parse(&format!("{HEADER}\n{bad}\n"), None).expect_err("nan");
        assert_eq!(
            e,
            "ref/x.legacy.txt:2: column 16 `-psi`: `nan` is not a finite number"
        );
        let e = parse(&format!("{HEADER}\n{}\n{}\n", row(1.0), row(1.0)), None).expect_err("time");
        assert_eq!(
            e,
            "ref/x.legacy.txt:3: column 1 `t`: t = 1 s does not come after the previous row's t = 1 s"
        );
    }

    #[test]
    fn units_come_from_the_header_or_the_caller() {
        let e = parse(&format!("{}\n", row(0.0)), None).expect_err("no units");
        assert_eq!(
            e,
            "ref/x.legacy.txt: line 1: data before any `#` header line naming the units \
             (`# t[s] x0[m] ...`), and no units map was given"
        );
        let units = LegacyUnits::from_pairs([("psi", "rad"), ("n", "rps")]).expect("units");
        let s = parse(&format!("{}\n", row(0.0)), Some(&units)).expect("headerless");
        assert_eq!(s.channel("psi_deg"), Some(&[4.0][..]));
        assert_eq!(s.channel("n_rpm"), Some(&[22.0 * 60.0][..]));
        let e = parse(&format!("{HEADER}\n{}\n", row(0.0)), Some(&units)).expect_err("clash");
        assert_eq!(
            e,
            "ref/x.legacy.txt:1: column 5 `psi`: the header says `deg`, the units given by the \
             caller say `rad`"
        );
        let same = LegacyUnits::standard();
        assert!(parse(&format!("{HEADER}\n{}\n", row(0.0)), Some(&same)).is_ok());
        assert_eq!(
            parse(&format!("{HEADER}\n\n"), None).expect_err("empty"),
            "ref/x.legacy.txt: no data rows"
        );
    }
}
