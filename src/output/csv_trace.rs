//! `trace.csv`: one header line ([`CSV_HEADER`]) and one row per sample, columns as in
//! [`CHANNELS`], in file units (deg, deg/s), numbers in shortest round-trip form ([`Num`]).
//!
//! The reader accepts the same layout at any precision (the reference series use 6 significant
//! digits), `\n` or `\r\n` line ends, a UTF-8 byte-order mark, surrounding blanks in fields and
//! blank lines; anything else is an error naming file, line and column.

use std::fs::File;
use std::io::{BufRead, BufReader, Write};
use std::path::Path;

use super::atomic::AtomicFile;
use super::buffers;
use super::channels::{CHANNELS, CSV_HEADER, Num, NumBuffer};
use super::checksum::FileSum;
use super::{OutputError, TraceSink, check_extra_channels};
use crate::physics::sample::{N_EXTRA_CHANNELS, Sample};

/// Streams samples to a trace CSV; the file appears under its name on [`finish`](TraceSink::finish)
/// (or [`commit`](Self::commit)).
///
/// The text is assembled in memory and handed to the file in one write on commit. A column whose
/// value has the same bits as in the previous row reuses that row's text instead of formatting
/// the number again (the control surfaces, the propeller speed and other held values change
/// rarely); the bytes are those of [`Num`] either way.
pub struct CsvTraceWriter {
    file: AtomicFile,
    rows: u64,
    /// The file's text so far.
    text: Vec<u8>,
    /// ryu's digit buffer, reused for every number.
    digits: NumBuffer,
    /// Per column: the previous row's value (bits) and its text.
    previous: Vec<Column>,
    /// Number of extra channels after the 26.
    n_extra: usize,
}

/// The last value written in a column and its text (at most 24 bytes: [`Num`]'s longest).
#[derive(Clone, Copy)]
struct Column {
    bits: u64,
    len: u8,
    text: [u8; 24],
}

impl Column {
    /// A column with no previous row (`len` 0: every number has some text).
    const EMPTY: Column = Column {
        bits: 0,
        len: 0,
        text: [0; 24],
    };
}

impl std::fmt::Debug for CsvTraceWriter {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("CsvTraceWriter")
            .field("file", &self.file)
            .field("rows", &self.rows)
            .finish_non_exhaustive()
    }
}

impl CsvTraceWriter {
    /// Start writing `path` (no fsync on commit), the 26 channels only.
    pub fn create(path: impl AsRef<Path>) -> Result<Self, OutputError> {
        Self::from_file(AtomicFile::create(path)?)
    }

    /// Start writing `path` for a run with the extra channels `extra` (header names as given,
    /// [`Sample::extra`] in this order, written as they are), appended after the 26 columns.
    pub fn create_with_channels(
        path: impl AsRef<Path>,
        extra: &[String],
    ) -> Result<Self, OutputError> {
        Self::with_channels(AtomicFile::create(path)?, extra)
    }

    /// Write into an already opened atomic file (e.g. one with `sync_on_commit(true)`).
    pub fn from_file(file: AtomicFile) -> Result<Self, OutputError> {
        Self::with_channels(file, &[])
    }

    /// Write into an already opened atomic file, with the extra channels `extra`.
    pub fn with_channels(file: AtomicFile, extra: &[String]) -> Result<Self, OutputError> {
        check_extra_channels(file.path(), extra)?;
        let mut text = buffers::take(256 << 10);
        text.extend_from_slice(CSV_HEADER.as_bytes());
        for name in extra {
            text.push(b',');
            text.extend_from_slice(name.as_bytes());
        }
        text.push(b'\n');
        Ok(CsvTraceWriter {
            file,
            rows: 0,
            text,
            digits: NumBuffer::new(),
            previous: vec![Column::EMPTY; CHANNELS.len() + extra.len()],
            n_extra: extra.len(),
        })
    }

    /// The final path.
    pub fn path(&self) -> &Path {
        self.file.path()
    }

    /// Rows written so far.
    pub fn rows(&self) -> u64 {
        self.rows
    }

    /// Append one row.
    pub fn write_sample(&mut self, s: &Sample) -> Result<(), OutputError> {
        let values = CHANNELS
            .iter()
            .map(|c| c.value(s))
            .chain(s.extra[..self.n_extra].iter().copied());
        for (i, (x, column)) in values.zip(self.previous.iter_mut()).enumerate() {
            if i > 0 {
                self.text.push(b',');
            }
            if column.len == 0 || x.to_bits() != column.bits {
                let t = Num(x).text(&mut self.digits).as_bytes();
                column.bits = x.to_bits();
                column.len = t.len() as u8;
                column.text[..t.len()].copy_from_slice(t);
            }
            // The whole fixed-size buffer, then cut to the text: an inline copy of 24 bytes
            // instead of a call to memmove for a few bytes (same bytes written).
            let at = self.text.len();
            self.text.extend_from_slice(&column.text);
            self.text.truncate(at + usize::from(column.len));
        }
        self.text.push(b'\n');
        self.rows += 1;
        Ok(())
    }

    /// Write the text, flush and move the file into place.
    pub fn commit(self) -> Result<(), OutputError> {
        self.commit_summed().map(|_| ())
    }

    /// Commits like [`commit`](Self::commit) and returns the file's size and checksum,
    /// computed from the text in memory.
    pub fn commit_summed(self) -> Result<FileSum, OutputError> {
        let CsvTraceWriter { mut file, text, .. } = self;
        let written = file
            .write_all(&text)
            .map_err(|e| OutputError::io(file.path(), "write", e));
        buffers::give(text);
        written?;
        file.commit_summed()
    }
}

impl TraceSink for CsvTraceWriter {
    fn write(&mut self, s: &Sample) -> Result<(), OutputError> {
        self.write_sample(s)
    }

    fn finish(self: Box<Self>) -> Result<(), OutputError> {
        (*self).commit()
    }
}

/// Read a trace CSV (the layout [`CsvTraceWriter`] writes) into SI samples.
pub fn read_trace_csv(path: impl AsRef<Path>) -> Result<Vec<Sample>, OutputError> {
    let path = path.as_ref();
    let file = File::open(path).map_err(|e| OutputError::io(path, "open", e))?;
    parse_trace_csv(BufReader::new(file), path)
}

/// The names of the extra channels of a trace CSV (the header's columns after the 26), read from
/// its header line alone.
pub fn read_trace_channels(path: impl AsRef<Path>) -> Result<Vec<String>, OutputError> {
    let path = path.as_ref();
    let file = File::open(path).map_err(|e| OutputError::io(path, "open", e))?;
    let mut line = String::new();
    BufReader::new(file)
        .read_line(&mut line)
        .map_err(|e| OutputError::io(path, "read line 1", e))?;
    let text = line.trim_end_matches(['\n', '\r']);
    let text = text.strip_prefix('\u{feff}').unwrap_or(text);
    check_header(text, path, 1)?;
    Ok(text
        .split(',')
        .skip(CHANNELS.len())
        .map(|c| c.trim().to_string())
        .collect())
}

/// Parse a trace CSV from `reader`; `origin` is the file name used in error messages.
pub fn parse_trace_csv<R: BufRead>(
    mut reader: R,
    origin: &Path,
) -> Result<Vec<Sample>, OutputError> {
    let mut samples = Vec::new();
    let mut line = String::new();
    let mut line_no = 0usize;
    let mut header_seen = false;
    let mut n_extra = 0;
    loop {
        line.clear();
        line_no += 1;
        let n = reader
            .read_line(&mut line)
            .map_err(|e| OutputError::io(origin, format!("read line {line_no}"), e))?;
        if n == 0 {
            break;
        }
        let mut text = line.trim_end_matches(['\n', '\r']);
        if line_no == 1 {
            text = text.strip_prefix('\u{feff}').unwrap_or(text);
        }
        if text.trim().is_empty() {
            continue;
        }
        if header_seen {
            samples.push(parse_row(text, origin, line_no, n_extra)?);
        } else {
            n_extra = check_header(text, origin, line_no)?;
            header_seen = true;
        }
    }
    if header_seen {
        Ok(samples)
    } else {
        Err(OutputError::EmptyCsv {
            path: origin.to_path_buf(),
        })
    }
}

fn csv_error(origin: &Path, line: usize, column: &str, message: String) -> OutputError {
    OutputError::Csv {
        path: origin.to_path_buf(),
        line,
        column: column.to_string(),
        message,
    }
}

/// Checks the 26 columns of the header and returns the number of extra channels after them
/// (named, at most [`N_EXTRA_CHANNELS`]).
fn check_header(text: &str, origin: &Path, line: usize) -> Result<usize, OutputError> {
    let mut found = text.split(',').map(str::trim);
    for (i, expected) in CHANNELS.iter().map(|c| c.name).enumerate() {
        match found.next() {
            Some(name) if name == expected => {}
            Some(name) => {
                return Err(csv_error(
                    origin,
                    line,
                    expected,
                    format!(
                        "header column {} is `{name}`, expected `{expected}` (the header must be `{CSV_HEADER}`)",
                        i + 1
                    ),
                ));
            }
            None => {
                return Err(csv_error(
                    origin,
                    line,
                    expected,
                    format!(
                        "header ends after {i} columns, expected `{expected}` next (the header must be `{CSV_HEADER}`)"
                    ),
                ));
            }
        }
    }
    let mut n_extra = 0;
    for name in found {
        n_extra += 1;
        let column = CHANNELS.len() + n_extra;
        if name.is_empty() || n_extra > N_EXTRA_CHANNELS {
            return Err(csv_error(
                origin,
                line,
                name,
                format!(
                    "unexpected header column {column} after `Q_Nm` (the header must be `{CSV_HEADER}`, then at most {N_EXTRA_CHANNELS} named extra channels)"
                ),
            ));
        }
    }
    Ok(n_extra)
}

fn parse_row(
    text: &str,
    origin: &Path,
    line: usize,
    n_extra: usize,
) -> Result<Sample, OutputError> {
    let mut s = Sample::default();
    let mut fields = text.split(',');
    for (i, channel) in CHANNELS.iter().enumerate() {
        let Some(raw) = fields.next() else {
            return Err(csv_error(
                origin,
                line,
                channel.name,
                format!(
                    "missing: the row has {i} fields, expected {}",
                    CHANNELS.len()
                ),
            ));
        };
        let field = raw.trim();
        if field.is_empty() {
            return Err(csv_error(
                origin,
                line,
                channel.name,
                "empty field".to_string(),
            ));
        }
        let v: f64 = field.parse().map_err(|_| {
            csv_error(
                origin,
                line,
                channel.name,
                format!("`{field}` is not a number"),
            )
        })?;
        channel.set_value(&mut s, v);
    }
    let expected = CHANNELS.len() + n_extra;
    for k in 0..n_extra {
        let field = fields.next().map(str::trim).unwrap_or("");
        let column = format!("extra channel {}", k + 1);
        s.extra[k] = field.parse().map_err(|_| {
            csv_error(
                origin,
                line,
                &column,
                format!("`{field}` is not a number (the row must have {expected} fields)"),
            )
        })?;
    }
    let extra = fields.count();
    if extra > 0 {
        return Err(csv_error(
            origin,
            line,
            "Q_Nm",
            format!(
                "the row has {} fields, expected {expected} (extra fields after the last column)",
                expected + extra,
            ),
        ));
    }
    Ok(s)
}

#[cfg(test)]
pub(crate) mod tests {
    use super::*;
    use crate::output::atomic::tests::scratch_dir;

    /// xorshift64*: a deterministic, dependency-free source of test values.
    pub(crate) struct Rng(u64);

    impl Rng {
        pub(crate) fn next_f64(&mut self) -> f64 {
            self.0 ^= self.0 >> 12;
            self.0 ^= self.0 << 25;
            self.0 ^= self.0 >> 27;
            let bits = self.0.wrapping_mul(0x2545_f491_4f6c_dd1d);
            (bits >> 11) as f64 / (1u64 << 53) as f64
        }
        /// A value of random sign with magnitude spread over 10^-8 .. 10^6.
        fn wide(&mut self) -> f64 {
            let sign = if self.next_f64() < 0.5 { -1.0 } else { 1.0 };
            sign * 10f64.powf(self.next_f64() * 14.0 - 8.0)
        }
    }

    pub(crate) fn random_samples(seed: u64, n: usize) -> Vec<Sample> {
        let mut rng = Rng(seed);
        (0..n)
            .map(|k| {
                let mut s = Sample::default();
                for c in CHANNELS.iter().skip(1) {
                    c.set_value(&mut s, rng.wide());
                }
                s.t = k as f64 * 0.5;
                s
            })
            .collect()
    }

    fn write_csv(path: &Path, samples: &[Sample]) {
        let mut w = CsvTraceWriter::create(path).expect("create");
        for s in samples {
            w.write_sample(s).expect("write");
        }
        assert_eq!(w.rows(), samples.len() as u64);
        w.commit().expect("commit");
    }

    fn assert_close(a: f64, b: f64, rel: f64, what: &str) {
        let scale = a.abs().max(b.abs());
        assert!(
            (a - b).abs() <= rel * scale || a.to_bits() == b.to_bits(),
            "{what}: {a:e} vs {b:e}"
        );
    }

    #[test]
    fn header_line_is_exact() {
        let dir = scratch_dir("csv_header");
        let path = dir.join("trace.csv");
        write_csv(&path, &[]);
        let text = std::fs::read_to_string(&path).expect("read");
        assert_eq!(
            text,
            "t_s,x0_m,y0_m,z0_m,phi_deg,theta_deg,psi_deg,u_mps,v_mps,w_mps,p_degps,q_degps,\
             r_degps,delta1_deg,delta2_deg,delta3_deg,delta4_deg,deltab_deg,n_rpm,V_mps,dr_deg,\
             ds_deg,beta_deg,J,T_N,Q_Nm\n"
        );
        assert!(read_trace_csv(&path).expect("read back").is_empty());
    }

    #[test]
    fn rows_are_in_file_units() {
        let dir = scratch_dir("csv_units");
        let path = dir.join("trace.csv");
        let s = Sample {
            t: 0.5,
            z0: 200.0,
            psi: std::f64::consts::PI,
            q: -std::f64::consts::FRAC_PI_2,
            n: 49.875,
            ..Sample::default()
        };
        write_csv(&path, &[s]);
        let text = std::fs::read_to_string(&path).expect("read");
        let row = text.lines().nth(1).expect("one row");
        assert_eq!(
            row,
            "0.5,0,0,200,0,0,180,0,0,0,0,-90,0,0,0,0,0,0,49.875,0,0,0,0,0,0,0"
        );
    }

    #[test]
    fn round_trip_within_1e_12_relative() {
        let dir = scratch_dir("csv_round_trip");
        let path = dir.join("trace.csv");
        let mut samples = random_samples(0x5eed, 500);
        samples.push(Sample {
            t: 1e6,
            phi: -0.0,
            n: f64::NAN,
            thrust: f64::INFINITY,
            ..Sample::default()
        });
        write_csv(&path, &samples);
        let back = read_trace_csv(&path).expect("read back");
        assert_eq!(back.len(), samples.len());
        for (k, (a, b)) in samples.iter().zip(&back).enumerate() {
            for c in &CHANNELS {
                let (x, y) = (c.si(a), c.si(b));
                if x.is_nan() {
                    assert!(y.is_nan(), "row {k} {}", c.name);
                } else {
                    assert_close(x, y, 1e-12, &format!("row {k} {}", c.name));
                }
            }
        }
        // Non-angle channels are bit-exact; angles only pass through one deg<->rad rounding.
        assert_eq!(back[3].x0.to_bits(), samples[3].x0.to_bits());
    }

    #[test]
    fn two_writes_are_byte_identical() {
        let dir = scratch_dir("csv_determinism");
        let samples = random_samples(42, 200);
        let (a, b) = (dir.join("a.csv"), dir.join("b.csv"));
        write_csv(&a, &samples);
        write_csv(&b, &samples);
        let (a, b) = (std::fs::read(a).expect("a"), std::fs::read(b).expect("b"));
        assert!(!a.is_empty());
        assert_eq!(a, b);
    }

    #[test]
    fn unfinished_writer_leaves_nothing() {
        let dir = scratch_dir("csv_unfinished");
        let path = dir.join("trace.csv");
        {
            let mut w: Box<dyn TraceSink> = Box::new(CsvTraceWriter::create(&path).expect("c"));
            for s in random_samples(1, 50) {
                w.write(&s).expect("write");
            }
        }
        assert!(!path.exists());
        assert_eq!(std::fs::read_dir(&dir).expect("dir").count(), 0);
    }

    fn parse(text: &str) -> Result<Vec<Sample>, OutputError> {
        parse_trace_csv(text.as_bytes(), Path::new("ref/case.csv"))
    }

    fn row_of(values: &[&str]) -> String {
        values.join(",")
    }

    fn zeros(n: usize) -> Vec<&'static str> {
        vec!["0"; n]
    }

    #[test]
    fn reads_reference_style_text() {
        let mut row = zeros(26);
        row[0] = "0.5";
        row[6] = "6.13028e-05";
        row[18] = "49.8756";
        let text = format!("\u{feff}{CSV_HEADER}\r\n{}\r\n\r\n", row_of(&row));
        let samples = parse(&text).expect("parse");
        assert_eq!(samples.len(), 1);
        assert_eq!(samples[0].t, 0.5);
        assert_eq!(samples[0].n, 49.8756);
        assert_close(samples[0].psi, 6.13028e-05f64.to_radians(), 1e-15, "psi");
        // no trailing newline, blanks around fields
        let text = format!("{CSV_HEADER}\n {} ", row_of(&zeros(26)));
        assert_eq!(parse(&text).expect("parse").len(), 1);
    }

    fn message(r: Result<Vec<Sample>, OutputError>) -> String {
        match r {
            Ok(v) => panic!("expected an error, parsed {} samples", v.len()),
            Err(e) => e.to_string(),
        }
    }

    #[test]
    fn reader_errors_name_file_line_and_column() {
        let good = row_of(&zeros(26));

        let mut bad = zeros(26);
        bad[6] = "abc";
        let text = format!("{CSV_HEADER}\n{good}\n{}\n", row_of(&bad));
        assert_eq!(
            message(parse(&text)),
            "ref/case.csv:3: column `psi_deg`: `abc` is not a number"
        );

        let mut empty = zeros(26);
        empty[25] = "";
        let text = format!("{CSV_HEADER}\n{}\n", row_of(&empty));
        assert_eq!(
            message(parse(&text)),
            "ref/case.csv:2: column `Q_Nm`: empty field"
        );

        let text = format!("{CSV_HEADER}\n{}\n", row_of(&zeros(24)));
        assert_eq!(
            message(parse(&text)),
            "ref/case.csv:2: column `T_N`: missing: the row has 24 fields, expected 26"
        );

        let text = format!("{CSV_HEADER}\n{}\n", row_of(&zeros(28)));
        assert_eq!(
            message(parse(&text)),
            "ref/case.csv:2: column `Q_Nm`: the row has 28 fields, expected 26 (extra fields \
             after the last column)"
        );
    }

    #[test]
    fn header_errors_say_what_was_expected() {
        let renamed = CSV_HEADER.replace("psi_deg", "psi");
        let m = message(parse(&format!("{renamed}\n")));
        assert!(
            m.starts_with(
                "ref/case.csv:1: column `psi_deg`: header column 7 is `psi`, expected `psi_deg`"
            ),
            "{m}"
        );

        let short = CSV_HEADER.trim_end_matches(",Q_Nm");
        let m = message(parse(&format!("{short}\n")));
        assert!(
            m.starts_with("ref/case.csv:1: column `Q_Nm`: header ends after 25 columns"),
            "{m}"
        );

        let long = format!(
            "{CSV_HEADER},{}",
            vec!["x_m"; N_EXTRA_CHANNELS + 1].join(",")
        );
        let m = message(parse(&format!("{long}\n")));
        assert!(
            m.starts_with("ref/case.csv:1: column `x_m`: unexpected header column 43"),
            "{m}"
        );
        let unnamed = format!("{CSV_HEADER},");
        let m = message(parse(&format!("{unnamed}\n")));
        assert!(m.contains("unexpected header column 27"), "{m}");
    }

    /// Extra channels after the 26 columns (contributions, autopilot) are read into
    /// `Sample::extra`, and a row must carry every one of them.
    #[test]
    fn extra_channels_are_read_back() {
        let header = format!("{CSV_HEADER},ap_ds_deg,ap_saturated");
        let mut row = zeros(26);
        row.push("1.5");
        row.push("1");
        let samples = parse(&format!("{header}\n{}\n", row_of(&row))).unwrap();
        assert_eq!(samples[0].extra[0], 1.5);
        assert_eq!(samples[0].extra[1], 1.0);
        let m = message(parse(&format!("{header}\n{}\n", row_of(&zeros(27)))));
        assert!(m.contains("extra channel 2"), "{m}");

        // The legacy layout is not a trace CSV.
        let m = message(parse("# t[s] x0[m] y0[m]\n"));
        assert!(m.starts_with("ref/case.csv:1: column `t_s`:"), "{m}");

        assert_eq!(
            message(parse("\n\n")),
            format!("ref/case.csv: empty file, expected the header line `{CSV_HEADER}`")
        );
    }

    #[test]
    fn missing_file_is_an_error_naming_it() {
        let dir = scratch_dir("csv_missing");
        let path = dir.join("nope.csv");
        let err = read_trace_csv(&path).expect_err("missing");
        assert_eq!(err.path(), path);
        assert!(err.to_string().contains("nope.csv: cannot open"), "{err}");
    }

    #[test]
    fn invalid_utf8_is_an_error_naming_the_line() {
        let mut bytes = format!("{CSV_HEADER}\n").into_bytes();
        bytes.extend_from_slice(b"0,\xff\n");
        let err = parse_trace_csv(bytes.as_slice(), Path::new("x.csv")).expect_err("utf8");
        assert!(
            err.to_string().starts_with("x.csv: cannot read line 2"),
            "{err}"
        );
    }
}
