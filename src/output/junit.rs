//! JUnit XML (`junit.xml`) for CI dashboards: one `<testsuite>` per manoeuvre, one
//! `<testcase name="CASE-ID: REQ-ID" classname="MANOEUVRE">` per case and requirement.
//!
//! This is the generic model and writer; how a campaign's verdicts map to test cases is
//! `campaign::junit`.
//!
//! The writer is deterministic: output depends only on the input, in input order; times are
//! printed with 3 decimals (s), a suite's and the report's time being the sum of their cases'.
//! Text and attributes are escaped (`& < > " '`, and line breaks and tabs in attributes);
//! characters that XML 1.0 cannot carry (control characters, U+FFFE, U+FFFF) become U+FFFD.

use std::fmt::Write as _;
use std::io::Write as _;
use std::path::Path;

use super::xml::{attribute as attr, text as text_content};
use super::{AtomicFile, OutputError, Spill, write_atomic};

/// A whole `junit.xml`: the `<testsuites>` element.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct JunitReport {
    /// Name of the run (e.g. the campaign's).
    pub name: String,
    pub suites: Vec<JunitSuite>,
}

/// One `<testsuite>`: the cases of one manoeuvre.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct JunitSuite {
    pub name: String,
    pub cases: Vec<JunitCase>,
}

/// One `<testcase>`.
#[derive(Debug, Clone, PartialEq)]
pub struct JunitCase {
    /// `CASE-ID: REQ-ID`.
    pub name: String,
    /// The manoeuvre's name.
    pub classname: String,
    /// Wall time [s] attributed to this test case (negative or non-finite is written as 0).
    /// Several requirements share one run: give the run's time to one of them, or split it, so
    /// that the suite's sum stays the run time.
    pub time_s: f64,
    pub outcome: JunitOutcome,
    /// Text for `<system-out>`.
    pub system_out: Option<String>,
}

/// What happened to a test case.
#[derive(Debug, Clone, PartialEq)]
pub enum JunitOutcome {
    Passed,
    /// `message` is the one-line summary (an attribute), `text` the details (element text).
    Failed {
        message: String,
        text: String,
    },
    Error {
        message: String,
    },
    Skipped {
        message: String,
    },
}

/// The counts written as attributes of `<testsuite>` and `<testsuites>`.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct JunitCounts {
    pub tests: usize,
    pub failures: usize,
    pub errors: usize,
    pub skipped: usize,
    pub time_s: f64,
}

impl JunitCounts {
    fn add(mut self, other: JunitCounts) -> JunitCounts {
        self.tests += other.tests;
        self.failures += other.failures;
        self.errors += other.errors;
        self.skipped += other.skipped;
        self.time_s += other.time_s;
        self
    }
}

impl JunitCase {
    /// The test case of requirement `requirement_id` on a case that errored (diverged, produced
    /// NaN, exceeded its step budget): `message` says what happened.
    pub fn errored(
        case_id: &str,
        manoeuvre: &str,
        requirement_id: &str,
        message: &str,
        time_s: f64,
    ) -> JunitCase {
        JunitCase {
            name: format!("{case_id}: {requirement_id}"),
            classname: manoeuvre.to_string(),
            time_s,
            outcome: JunitOutcome::Error {
                message: message.to_string(),
            },
            system_out: None,
        }
    }

    fn counts(&self) -> JunitCounts {
        let is = |b: bool| usize::from(b);
        JunitCounts {
            tests: 1,
            failures: is(matches!(self.outcome, JunitOutcome::Failed { .. })),
            errors: is(matches!(self.outcome, JunitOutcome::Error { .. })),
            skipped: is(matches!(self.outcome, JunitOutcome::Skipped { .. })),
            time_s: seconds(self.time_s),
        }
    }
}

impl JunitSuite {
    /// Counts and summed time of the suite's cases.
    pub fn counts(&self) -> JunitCounts {
        self.cases
            .iter()
            .map(JunitCase::counts)
            .fold(JunitCounts::default(), JunitCounts::add)
    }
}

impl JunitReport {
    /// An empty report.
    pub fn new(name: impl Into<String>) -> JunitReport {
        JunitReport {
            name: name.into(),
            suites: Vec::new(),
        }
    }

    /// Adds `case` to the suite named `suite`, which is created (after the existing ones) on
    /// first use.
    pub fn push(&mut self, suite: &str, case: JunitCase) {
        match self.suites.iter_mut().find(|s| s.name == suite) {
            Some(s) => s.cases.push(case),
            None => self.suites.push(JunitSuite {
                name: suite.to_string(),
                cases: vec![case],
            }),
        }
    }

    /// Counts and summed time of all suites.
    pub fn counts(&self) -> JunitCounts {
        self.suites
            .iter()
            .map(JunitSuite::counts)
            .fold(JunitCounts::default(), JunitCounts::add)
    }

    /// The report as a JUnit XML document (UTF-8, final newline).
    pub fn to_xml(&self) -> String {
        let mut x = String::from("<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n");
        open(&mut x, 0, "testsuites", &self.name, self.counts());
        for suite in &self.suites {
            open(&mut x, 1, "testsuite", &suite.name, suite.counts());
            for case in &suite.cases {
                write_case(&mut x, case);
            }
            x.push_str("  </testsuite>\n");
        }
        x.push_str("</testsuites>\n");
        x
    }
}

/// A `junit.xml` written case by case: each test case's XML goes to a spill file as it comes
/// (only the counts stay in memory), and [`JunitStream::commit`] assembles the document, byte
/// for byte what [`JunitReport::to_xml`] gives for the same cases, and writes it atomically.
#[derive(Debug)]
pub struct JunitStream {
    name: String,
    /// Name, the counts of each of its cases in order, and its parts of the spill.
    suites: Vec<StreamSuite>,
    spill: Spill,
    xml: String,
}

#[derive(Debug)]
struct StreamSuite {
    name: String,
    counts: Vec<JunitCounts>,
    parts: Vec<(u64, u64)>,
}

impl JunitStream {
    /// A document named `name` with the (possibly empty) suites `suites` in this order, its
    /// spill file in `dir`.
    pub fn new(name: &str, suites: &[String], dir: &Path) -> Result<JunitStream, OutputError> {
        Ok(JunitStream {
            name: name.to_string(),
            suites: suites
                .iter()
                .map(|s| StreamSuite {
                    name: s.clone(),
                    counts: Vec::new(),
                    parts: Vec::new(),
                })
                .collect(),
            spill: Spill::create(dir, "junit.xml")?,
            xml: String::new(),
        })
    }

    /// Adds `case` to the suite named `suite`, which is created (after the existing ones) on
    /// first use, as [`JunitReport::push`] does.
    pub fn push(&mut self, suite: &str, case: &JunitCase) -> Result<(), OutputError> {
        let at = match self.suites.iter().position(|s| s.name == suite) {
            Some(i) => i,
            None => {
                self.suites.push(StreamSuite {
                    name: suite.to_string(),
                    counts: Vec::new(),
                    parts: Vec::new(),
                });
                self.suites.len() - 1
            }
        };
        self.xml.clear();
        write_case(&mut self.xml, case);
        let start = self.spill.len();
        self.spill.append(self.xml.as_bytes())?;
        let end = self.spill.len();
        let s = &mut self.suites[at];
        s.counts.push(case.counts());
        match s.parts.last_mut() {
            Some(last) if last.1 == start => last.1 = end,
            _ => s.parts.push((start, end)),
        }
        Ok(())
    }

    /// Writes the document to `path` atomically.
    pub fn commit(mut self, path: impl AsRef<Path>) -> Result<(), OutputError> {
        let path = path.as_ref();
        let suite_counts: Vec<JunitCounts> = self
            .suites
            .iter()
            .map(|s| {
                s.counts
                    .iter()
                    .copied()
                    .fold(JunitCounts::default(), JunitCounts::add)
            })
            .collect();
        let total = suite_counts
            .iter()
            .copied()
            .fold(JunitCounts::default(), JunitCounts::add);
        let mut file = AtomicFile::create(path)?;
        let mut x = String::from("<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n");
        open(&mut x, 0, "testsuites", &self.name, total);
        let io = |e: std::io::Error| OutputError::io(path, "write", e);
        for (suite, counts) in self.suites.iter().zip(suite_counts) {
            open(&mut x, 1, "testsuite", &suite.name, counts);
            file.write_all(x.as_bytes()).map_err(io)?;
            x.clear();
            for &(start, end) in &suite.parts {
                self.spill.copy_range(start, end, &mut file)?;
            }
            x.push_str("  </testsuite>\n");
        }
        x.push_str("</testsuites>\n");
        file.write_all(x.as_bytes()).map_err(io)?;
        file.commit()
    }
}

/// Writes `report` to `path` atomically.
pub fn write_junit(path: impl AsRef<Path>, report: &JunitReport) -> Result<(), OutputError> {
    write_atomic(path, report.to_xml().as_bytes())
}

/// `<tag name=".." tests=".." failures=".." errors=".." skipped=".." time="..">` on its own line.
fn open(x: &mut String, depth: usize, tag: &str, name: &str, c: JunitCounts) {
    x.push_str(&"  ".repeat(depth));
    let _ = writeln!(
        x,
        "<{tag} name=\"{}\" tests=\"{}\" failures=\"{}\" errors=\"{}\" skipped=\"{}\" time=\"{:.3}\">",
        attr(name),
        c.tests,
        c.failures,
        c.errors,
        c.skipped,
        c.time_s
    );
}

fn write_case(x: &mut String, case: &JunitCase) {
    let _ = write!(
        x,
        "    <testcase name=\"{}\" classname=\"{}\" time=\"{:.3}\"",
        attr(&case.name),
        attr(&case.classname),
        seconds(case.time_s)
    );
    let system_out = case.system_out.as_deref();
    if case.outcome == JunitOutcome::Passed && system_out.is_none() {
        x.push_str("/>\n");
        return;
    }
    x.push_str(">\n");
    match &case.outcome {
        JunitOutcome::Passed => {}
        JunitOutcome::Failed { message, text } if text.is_empty() => {
            let _ = writeln!(x, "      <failure message=\"{}\"/>", attr(message));
        }
        JunitOutcome::Failed { message, text } => {
            let _ = writeln!(
                x,
                "      <failure message=\"{}\">{}</failure>",
                attr(message),
                text_content(text)
            );
        }
        JunitOutcome::Error { message } => {
            let _ = writeln!(x, "      <error message=\"{}\"/>", attr(message));
        }
        JunitOutcome::Skipped { message } => {
            let _ = writeln!(x, "      <skipped message=\"{}\"/>", attr(message));
        }
    }
    if let Some(out) = system_out {
        let _ = writeln!(x, "      <system-out>{}</system-out>", text_content(out));
    }
    x.push_str("    </testcase>\n");
}

/// A time for the `time` attribute: finite and >= 0, else 0.
fn seconds(t: f64) -> f64 {
    if t.is_finite() && t > 0.0 { t } else { 0.0 }
}

#[cfg(test)]
pub(crate) mod tests {
    use quick_xml::events::Event;

    use super::*;
    use crate::output::atomic::tests::scratch_dir;

    /// An element parsed back by quick-xml: name, attributes (unescaped), children, text.
    #[derive(Debug, Default)]
    pub(crate) struct Element {
        pub(crate) name: String,
        pub(crate) attrs: Vec<(String, String)>,
        pub(crate) children: Vec<Element>,
        pub(crate) text: String,
    }

    impl Element {
        pub(crate) fn attr(&self, key: &str) -> &str {
            self.attrs
                .iter()
                .find(|(k, _)| k == key)
                .map_or_else(|| panic!("<{}> has no `{key}`", self.name), |(_, v)| v)
        }
        pub(crate) fn count(&self, key: &str) -> usize {
            self.attr(key).parse().expect("a count")
        }
        pub(crate) fn all(&self, name: &str) -> Vec<&Element> {
            self.children.iter().filter(|c| c.name == name).collect()
        }
    }

    fn element(start: &quick_xml::events::BytesStart) -> Element {
        let attrs = start
            .attributes()
            .map(|a| {
                let a = a.expect("well-formed attribute");
                let key = a.key.as_ref().to_string();
                let value = a
                    .normalized_value(quick_xml::XmlVersion::Implicit1_0)
                    .expect("valid escapes");
                (key, value.into_owned())
            })
            .collect();
        Element {
            name: start.name().as_ref().to_string(),
            attrs,
            ..Element::default()
        }
    }

    /// Parses `xml` (end names checked) into its root element.
    pub(crate) fn parse(xml: &str) -> Element {
        let mut reader = quick_xml::Reader::from_str(xml);
        let mut stack = vec![Element::default()];
        loop {
            match reader.read_event().expect("well-formed XML") {
                Event::Start(s) => stack.push(element(&s)),
                Event::Empty(s) => {
                    let e = element(&s);
                    stack.last_mut().expect("open").children.push(e);
                }
                Event::End(_) => {
                    let mut done = stack.pop().expect("open");
                    if done.text.trim().is_empty() {
                        done.text.clear(); // indentation between child elements
                    }
                    stack.last_mut().expect("parent").children.push(done);
                }
                Event::Text(t) => {
                    let text = t.xml10_content();
                    stack.last_mut().expect("open").text.push_str(&text);
                }
                Event::GeneralRef(r) => {
                    let c = match r.resolve_char_ref().expect("char ref") {
                        Some(c) => c.to_string(),
                        None => quick_xml::escape::resolve_predefined_entity(&r)
                            .expect("predefined entity")
                            .to_string(),
                    };
                    stack.last_mut().expect("open").text.push_str(&c);
                }
                Event::Eof => break,
                _ => {}
            }
        }
        assert_eq!(stack.len(), 1, "unclosed elements");
        let mut root = stack.pop().expect("document");
        assert_eq!(root.children.len(), 1, "one root element");
        root.children.pop().expect("root")
    }

    fn case(name: &str, outcome: JunitOutcome, time_s: f64) -> JunitCase {
        JunitCase {
            name: name.to_string(),
            classname: "turning_circle".to_string(),
            time_s,
            outcome,
            system_out: None,
        }
    }

    const NASTY: &str = "value <12> & \"quoted\" 'single'\nline\ttab";

    fn sample_report() -> JunitReport {
        let mut r = JunitReport::new("turn & zigzag");
        r.push(
            "turning_circle",
            case("C1: REQ-1", JunitOutcome::Passed, 1.5),
        );
        r.push(
            "zigzag_10_10",
            case(
                "C2: REQ-2",
                JunitOutcome::Failed {
                    message: NASTY.to_string(),
                    text: format!("details {NASTY}"),
                },
                2.25,
            ),
        );
        r.push(
            "turning_circle",
            case(
                "C3: REQ-1",
                JunitOutcome::Skipped {
                    message: "advisory, not met: <&\">".to_string(),
                },
                0.0,
            ),
        );
        r.push(
            "turning_circle",
            case(
                "C4: REQ-1",
                JunitOutcome::Error {
                    message: "diverged at t = 12 s".to_string(),
                },
                f64::NAN,
            ),
        );
        r.push(
            "zigzag_10_10",
            case(
                "C5: REQ-2",
                JunitOutcome::Failed {
                    message: "m".to_string(),
                    text: String::new(),
                },
                -1.0,
            ),
        );
        r
    }

    #[test]
    fn counts_in_attributes_match_the_test_cases() {
        let report = sample_report();
        let root = parse(&report.to_xml());
        assert_eq!(root.name, "testsuites");
        assert_eq!(root.attr("name"), "turn & zigzag");
        assert_eq!(
            (
                root.count("tests"),
                root.count("failures"),
                root.count("errors"),
                root.count("skipped")
            ),
            (5, 2, 1, 1)
        );
        assert_eq!(root.attr("time"), "3.750");
        let suites = root.all("testsuite");
        let names: Vec<&str> = suites.iter().map(|s| s.attr("name")).collect();
        assert_eq!(names, ["turning_circle", "zigzag_10_10"]);
        for suite in &suites {
            let cases = suite.all("testcase");
            let with = |child: &str| cases.iter().filter(|c| !c.all(child).is_empty()).count();
            assert_eq!(suite.count("tests"), cases.len());
            assert_eq!(suite.count("failures"), with("failure"));
            assert_eq!(suite.count("errors"), with("error"));
            assert_eq!(suite.count("skipped"), with("skipped"));
        }
        assert_eq!(suites[0].attr("time"), "1.500");
        assert_eq!(suites[1].attr("time"), "2.250");
        let times: Vec<&str> = suites[0]
            .all("testcase")
            .iter()
            .map(|c| c.attr("time"))
            .collect();
        assert_eq!(times, ["1.500", "0.000", "0.000"]);
        let c = report.counts();
        assert_eq!((c.tests, c.failures, c.errors, c.skipped), (5, 2, 1, 1));
    }

    #[test]
    fn messages_survive_escaping() {
        let root = parse(&sample_report().to_xml());
        let failed = root.all("testsuite")[1].all("testcase")[0];
        assert_eq!(failed.attr("name"), "C2: REQ-2");
        let failure = failed.all("failure")[0];
        assert_eq!(failure.attr("message"), NASTY);
        assert_eq!(failure.text, format!("details {NASTY}"));
        let skipped = root.all("testsuite")[0].all("testcase")[1].all("skipped")[0];
        assert_eq!(skipped.attr("message"), "advisory, not met: <&\">");
    }

    #[test]
    fn escaping_covers_markup_and_characters_xml_cannot_carry() {
        assert_eq!(attr("<&\">'"), "&lt;&amp;&quot;&gt;&apos;");
        assert_eq!(text_content("<&\">'"), "&lt;&amp;\"&gt;'");
        assert_eq!(attr("a\nb\tc\rd"), "a&#10;b&#9;c&#13;d");
        assert_eq!(text_content("a\nb\tc\rd"), "a\nb\tc&#13;d");
        assert_eq!(
            attr("nul\u{0} bell\u{7} \u{FFFF}"),
            "nul\u{FFFD} bell\u{FFFD} \u{FFFD}"
        );
        assert_eq!(text_content("]]> ü ⚓ 😀"), "]]&gt; ü ⚓ 😀");
    }

    #[test]
    fn output_is_deterministic_and_exact() {
        let mut r = JunitReport::new("c");
        r.push("turning_circle", case("C1: R1", JunitOutcome::Passed, 0.5));
        let mut with_out = case(
            "C1: R2",
            JunitOutcome::Skipped {
                message: "advisory".to_string(),
            },
            0.0,
        );
        with_out.system_out = Some("a < b".to_string());
        r.push("turning_circle", with_out);
        let xml = r.to_xml();
        assert_eq!(xml, r.clone().to_xml());
        assert_eq!(
            xml,
            "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n\
             <testsuites name=\"c\" tests=\"2\" failures=\"0\" errors=\"0\" skipped=\"1\" time=\"0.500\">\n\
             \x20 <testsuite name=\"turning_circle\" tests=\"2\" failures=\"0\" errors=\"0\" skipped=\"1\" time=\"0.500\">\n\
             \x20   <testcase name=\"C1: R1\" classname=\"turning_circle\" time=\"0.500\"/>\n\
             \x20   <testcase name=\"C1: R2\" classname=\"turning_circle\" time=\"0.000\">\n\
             \x20     <skipped message=\"advisory\"/>\n\
             \x20     <system-out>a &lt; b</system-out>\n\
             \x20   </testcase>\n\
             \x20 </testsuite>\n\
             </testsuites>\n"
        );
    }

    #[test]
    fn an_empty_report_is_well_formed() {
        let root = parse(&JunitReport::new("none").to_xml());
        assert_eq!((root.count("tests"), root.attr("time")), (0, "0.000"));
    }

    #[test]
    fn writes_the_file_atomically() {
        let dir = scratch_dir("junit_write");
        let path = dir.join("junit.xml");
        let report = sample_report();
        write_junit(&path, &report).expect("write");
        let back = std::fs::read_to_string(&path).expect("read");
        assert_eq!(back, report.to_xml());
        let names: Vec<_> = std::fs::read_dir(&dir)
            .expect("dir")
            .map(|e| e.expect("entry").file_name())
            .collect();
        assert_eq!(names, ["junit.xml"]);
    }

    #[test]
    fn the_stream_writes_what_the_report_writes() {
        let dir = scratch_dir("junit_stream");
        let path = dir.join("junit.xml");
        // Suites declared up front (one stays empty), cases of two suites interleaved.
        let declared = ["empty".to_string(), "zigzag_10_10".to_string()];
        let mut report = JunitReport::new("turn & zigzag");
        for name in &declared {
            report.suites.push(JunitSuite {
                name: name.clone(),
                cases: Vec::new(),
            });
        }
        let mut stream = JunitStream::new("turn & zigzag", &declared, &dir).expect("stream");
        let sample = sample_report();
        let order = ["C1", "C2", "C3", "C4", "C5"];
        for id in order {
            let (suite, case) = sample
                .suites
                .iter()
                .find_map(|s| {
                    s.cases
                        .iter()
                        .find(|c| c.name.starts_with(id))
                        .map(|c| (s.name.clone(), c.clone()))
                })
                .expect("a sample case");
            stream.push(&suite, &case).expect("push");
            report.push(&suite, case);
        }
        stream.commit(&path).expect("commit");
        let back = std::fs::read_to_string(&path).expect("read");
        assert_eq!(back, report.to_xml());
        assert!(
            back.contains("<testsuite name=\"empty\" tests=\"0\""),
            "{back}"
        );
        let names: Vec<_> = std::fs::read_dir(&dir)
            .expect("dir")
            .map(|e| e.expect("entry").file_name())
            .collect();
        assert_eq!(names, ["junit.xml"], "the spill file is gone");
    }
}
