//! The checks a trace-CSV reference passes besides its layout (which
//! [`parse_trace_csv`](crate::output::parse_trace_csv) checks): at least one data row, every
//! value of the trace channels a finite number, and strictly increasing times, the same rules
//! as a legacy file's rows, with the line and the column of the first value that breaks one.

use crate::physics::channels::CHANNELS;

/// Where a trace CSV breaks a rule: the 1-based line and column, the column's header name
/// (`None` for a problem of the file as a whole, such as no data rows) and what is wrong.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct RowDefect {
    pub line: Option<usize>,
    pub column: usize,
    pub name: &'static str,
    pub message: String,
}

/// Checks the rows of a trace CSV whose layout is valid: the first non-blank line is the
/// header, the others are data rows of at least [`CHANNELS`]`.len()` numbers.
pub fn check_trace_rows(text: &str) -> Result<(), RowDefect> {
    let mut header_seen = false;
    let mut rows = 0usize;
    let mut before: Option<f64> = None;
    for (i, raw) in text.lines().enumerate() {
        if raw.trim().is_empty() {
            continue;
        }
        if !header_seen {
            header_seen = true;
            continue;
        }
        rows += 1;
        let line = Some(i + 1);
        for (k, (field, channel)) in raw.split(',').zip(CHANNELS.iter()).enumerate() {
            let field = field.trim();
            let defect = |message: String| RowDefect {
                line,
                column: k + 1,
                name: channel.name,
                message,
            };
            let Ok(x) = field.parse::<f64>() else {
                return Err(defect(format!("`{field}` is not a number")));
            };
            if !x.is_finite() {
                return Err(defect(format!("`{field}` is not a finite number")));
            }
            if k == 0 {
                if let Some(b) = before
                    && x <= b
                {
                    return Err(defect(format!(
                        "t = {x} s does not come after the previous row's t = {b} s"
                    )));
                }
                before = Some(x);
            }
        }
    }
    if rows == 0 {
        return Err(RowDefect {
            line: None,
            column: 0,
            name: "",
            message: "no data rows: the file has only its header line".into(),
        });
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::output::CSV_HEADER;

    fn row(t: &str) -> String {
        let mut v = vec!["0"; CHANNELS.len()];
        v[0] = t;
        v.join(",")
    }

    fn check(rows: &[String]) -> Result<(), RowDefect> {
        check_trace_rows(&format!("{CSV_HEADER}\n{}\n", rows.join("\n")))
    }

    #[test]
    fn rows_need_finite_values_and_increasing_times() {
        assert_eq!(check(&[row("0"), row("0.5")]), Ok(()));
        let e = check(&[row("0"), row("0")]).unwrap_err();
        assert_eq!((e.line, e.column, e.name), (Some(3), 1, "t_s"));
        assert_eq!(
            e.message,
            "t = 0 s does not come after the previous row's t = 0 s"
        );
        let e = check(&[row("1"), row("0.5")]).unwrap_err();
        assert_eq!(e.line, Some(3));
        for bad in ["NaN", "inf", "-inf"] {
            let e = check(&[row(bad)]).unwrap_err();
            assert_eq!((e.line, e.column), (Some(2), 1), "{bad}");
            assert_eq!(e.message, format!("`{bad}` is not a finite number"));
        }
        let mut r = row("0");
        r = r.replacen(",0", ",nan", 3);
        let e = check(&[r]).unwrap_err();
        assert_eq!((e.line, e.column), (Some(2), 2));
        let e = check(&[]).unwrap_err();
        assert_eq!(e.line, None);
        assert!(e.message.starts_with("no data rows"));
    }
}
