//! A small mutation fuzzer over the four readers of user input: the campaign file (through the
//! whole validation and planning), the vessel file, the limit grammar and the reference files
//! (legacy matrix and trace CSV). Each target starts from valid seeds (the shipped files and the
//! regression corpus of `tests/regressions/`), applies a few random edits (deleted or duplicated
//! spans, inserted YAML and grammar tokens, hostile numbers, swapped lines, stray bytes) and
//! checks that the reader returns, `Ok` or `Err`, without panicking.
//!
//! The random stream has a fixed seed and every target a fixed number of iterations, capped by a
//! few seconds of wall-clock time so the whole test stays well under a minute in release builds;
//! the first panicking input is written to the temporary folder and shown in the failure.

mod common;

use std::panic::{AssertUnwindSafe, catch_unwind};
use std::path::{Path, PathBuf};
use std::time::{Duration, Instant};

use common::{root, tempdir};
use subsim::campaign::limit::{Context, Limit};

/// splitmix64: a small, good enough, reproducible random stream.
struct Rng(u64);

impl Rng {
    fn next(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9e37_79b9_7f4a_7c15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
        z ^ (z >> 31)
    }

    fn below(&mut self, n: usize) -> usize {
        (self.next() % n.max(1) as u64) as usize
    }

    fn pick<'a, T>(&mut self, items: &'a [T]) -> &'a T {
        &items[self.below(items.len())]
    }
}

/// Tokens worth inserting into YAML: structure, YAML 1.1 words, anchors, tags, hostile numbers.
#[rustfmt::skip]
const YAML_TOKENS: &[&str] = &[
    ":", ": ", "- ", "-", "[", "]", "{", "}", ",", "\n", "\n  ", "  ", "\t", "#", "'", "\"",
    "&a ", "*a", "<<: *a", "!!str ", "!!binary ", "? ", "|", ">", "---\n", "...\n", "yes", "no",
    "off", "on", "~", "null", "true", "1e9", "-1e8", "1e308", "-0", "0", ".nan", ".inf", "NaN",
    "99999999999999999999", "0x1F", "0o17", "\u{feff}", "é", "\u{0}", "\\", "/", "..", ".",
    "duration_s", "speed_kn", "sweep", "cases", "with", "requirements", "limit", "metric",
    "control", "depth", "hold", "events", "at_s", "n_points",
];

/// Tokens of the limit grammar, and some that are not.
#[rustfmt::skip]
const LIMIT_TOKENS: &[&str] = &[
    "<=", "<", ">=", ">", "≤", "≥", "between", "and", "..", "L", "V", "min", "max", "clamp", "(",
    ")", ",", "+", "-", "*", "/", "5", "0", "0.5", ".5", "1e3", "1e400", "-1e-400", "62", "m",
    "deg", "s", "kn", "m/s", "rpm", "kNm", "kN m", "%", "kg", "m3", " ", "  ", "x", "é", "e",
    "E+", "nan", "inf",
];

/// Hostile numbers for the reference readers.
#[rustfmt::skip]
const NUMBERS: &[&str] = &[
    "0", "-0", "1", "1e9", "-1e8", "1e308", "1e309", "NaN", "nan", "inf", "-inf", "", " ", "1,2",
    "0x10", "+", "1e", ".", "e5",
];

/// `seed` with 1 to 4 random edits.
fn mutate(rng: &mut Rng, seed: &[u8], tokens: &[&str]) -> Vec<u8> {
    let mut b = seed.to_vec();
    for _ in 0..1 + rng.below(4) {
        let at = rng.below(b.len() + 1);
        match rng.below(7) {
            0 => {
                let end = (at + 1 + rng.below(16)).min(b.len());
                b.drain(at.min(end)..end);
            }
            1 | 2 => {
                let t = rng.pick(tokens).as_bytes().to_vec();
                b.splice(at..at, t);
            }
            3 if !b.is_empty() => {
                let i = rng.below(b.len());
                b[i] = (rng.next() & 0xff) as u8;
            }
            4 => {
                // duplicate a span
                let end = (at + 1 + rng.below(64)).min(b.len());
                let span = b[at.min(end)..end].to_vec();
                b.splice(at..at, span);
            }
            5 => {
                // swap two lines
                let text = String::from_utf8_lossy(&b).into_owned();
                let mut lines: Vec<&str> = text.split('\n').collect();
                if lines.len() > 1 {
                    let (i, j) = (rng.below(lines.len()), rng.below(lines.len()));
                    lines.swap(i, j);
                }
                b = lines.join("\n").into_bytes();
            }
            _ => {
                // replace a number with a hostile one
                let digits: Vec<usize> = (0..b.len()).filter(|&i| b[i].is_ascii_digit()).collect();
                if !digits.is_empty() {
                    let i = *rng.pick(&digits);
                    let mut end = i;
                    while end < b.len() && (b[end].is_ascii_digit() || b[end] == b'.') {
                        end += 1;
                    }
                    let t = rng.pick(NUMBERS).as_bytes().to_vec();
                    b.splice(i..end, t);
                }
            }
        }
    }
    b
}

/// Runs `target` on `iterations` mutations of the seeds (at most `budget` of wall-clock time);
/// returns the number of inputs tried. Panics with the first input that made `target` panic,
/// written to `dir`.
fn fuzz(
    name: &str,
    seeds: &[Vec<u8>],
    tokens: &[&str],
    (iterations, budget): (usize, Duration),
    dir: &Path,
    target: &mut dyn FnMut(&[u8]),
) -> usize {
    let mut rng = Rng(0x5eed_0013 ^ name.len() as u64);
    let started = Instant::now();
    let mut tried = 0;
    // The seeds themselves first, then their mutations.
    for k in 0..seeds.len() + iterations {
        if started.elapsed() > budget {
            break;
        }
        let input = match seeds.get(k) {
            Some(s) => s.clone(),
            None => {
                let seed = rng.pick(seeds).clone();
                mutate(&mut rng, &seed, tokens)
            }
        };
        tried += 1;
        if catch_unwind(AssertUnwindSafe(|| target(&input))).is_err() {
            let file = dir.join(format!("{name}-panic.bin"));
            std::fs::write(&file, &input).unwrap();
            panic!(
                "{name}: input {k} panicked (written to {}):\n{}",
                file.display(),
                String::from_utf8_lossy(&input)
            );
        }
    }
    tried
}

fn read(path: &Path) -> Vec<u8> {
    std::fs::read(path).unwrap()
}

/// The corpus campaigns (`tests/regressions/*.yaml`), the large ones left out.
fn corpus_campaigns() -> Vec<PathBuf> {
    let mut files: Vec<PathBuf> = std::fs::read_dir(root().join("tests/regressions"))
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|x| x == "yaml"))
        .filter(|p| std::fs::metadata(p).unwrap().len() < 4096)
        .collect();
    files.sort();
    files
}

#[test]
fn the_campaign_reader_never_panics() {
    let dir = tempdir("fuzz-campaign");
    let corpus = root().join("tests/regressions");
    let vessel = root().join("coefficients/flipper_topolino.yaml");
    // The seeds name the vessel by its absolute path; the mutated file sits beside the corpus's
    // reference files (copied) so that a reference still resolves.
    for f in std::fs::read_dir(&corpus).unwrap() {
        let p = f.unwrap().path();
        if p.extension().is_some_and(|x| x == "csv") {
            std::fs::copy(&p, dir.join(p.file_name().unwrap())).unwrap();
        }
    }
    let absolute = |text: &[u8]| {
        String::from_utf8_lossy(text)
            .replace(
                "../../coefficients/flipper_topolino.yaml",
                &vessel.display().to_string(),
            )
            .into_bytes()
    };
    let mut seeds: Vec<Vec<u8>> = corpus_campaigns()
        .iter()
        .map(|p| absolute(&read(p)))
        .collect();
    seeds.push(
        format!(
            "vessel: {}\ndefaults: {{depth_m: 150, duration_s: 30, start_trim: neutral}}\nmanoeuvres:\n  - name: turn\n    kind: turning_circle\n    sweep: {{speed_kn: [4, 8], rudder_deg: [-20, 20]}}\n    requirements:\n      - {{id: R1, metric: tactical_diameter_m, limit: \"<= clamp(5 + 0.5*L/V, 3, 6) L\"}}\n  - name: zz\n    kind: zigzag\n    with: {{plane: vertical, deflection_deg: 5, switch_deg: 5, speed_kn: 8, control: off}}\n    cases: [{{executes: 3}}, {{executes: 5}}]\n  - name: jam\n    kind: casualty\n    with: {{speed_kn: 8, depth_m: 150, events: [{{name: jam, at_s: 5, jam: {{mode: stern, deg: 20}}}}, {{after: jam, delay_s: 5, bow_deg: 20}}]}}\n",
            vessel.display()
        )
        .into_bytes(),
    );
    let file = dir.join("c.yaml");
    let tried = fuzz(
        "campaign",
        &seeds,
        YAML_TOKENS,
        (3000, Duration::from_secs(12)),
        &dir,
        &mut |input| {
            std::fs::write(&file, input).unwrap();
            let _ = subsim::campaign::plan::load_campaign(&file);
        },
    );
    assert!(tried > seeds.len(), "{tried}");
}

#[test]
fn the_vessel_reader_never_panics() {
    let dir = tempdir("fuzz-vessel");
    let seeds = vec![read(&root().join("coefficients/flipper_topolino.yaml"))];
    let tried = fuzz(
        "vessel",
        &seeds,
        YAML_TOKENS,
        (3000, Duration::from_secs(12)),
        &dir,
        &mut |input| {
            let text = String::from_utf8_lossy(input);
            let _ = subsim::dataset::parse_vessel(&text, "boat.yaml");
        },
    );
    assert!(tried > 1, "{tried}");
}

#[test]
fn the_limit_grammar_never_panics() {
    let dir = tempdir("fuzz-limit");
    let metrics = [
        "tactical_diameter_m",
        "first_overshoot_deg",
        "time_to_90_s",
        "speed_final_kn",
        "steady_depth_rate_mps",
        "advance_L",
        "plane_saturation_pct",
        "air_used_kg",
    ];
    let contexts = [
        (62.0, 4.0),
        (62.0, 0.0),
        (0.0, 0.0),
        (f64::NAN, 1.0),
        (f64::INFINITY, -1.0),
        (1e308, 1e-308),
    ];
    let seeds: Vec<Vec<u8>> = [
        "<= 5 L",
        ">= 9 kn",
        "<= clamp(5 + 0.5*L/V, 10, 20) deg",
        "between 10 and 20 deg",
        "10 .. 20 deg",
        "< max(1, min(L, V), 3) s",
        "<= 1/0 L",
        "<= L/(L-62)",
        "<= -(-(-(1))) m",
    ]
    .iter()
    .map(|s| s.as_bytes().to_vec())
    .collect();
    let mut k = 0usize;
    let tried = fuzz(
        "limit",
        &seeds,
        LIMIT_TOKENS,
        (100_000, Duration::from_secs(6)),
        &dir,
        &mut |input| {
            k += 1;
            let text = String::from_utf8_lossy(input);
            if let Ok(limit) = Limit::parse(&text, metrics[k % metrics.len()]) {
                let (length_m, approach_speed_mps) = contexts[k % contexts.len()];
                let _ = limit.evaluate(&Context {
                    length_m,
                    approach_speed_mps,
                });
            }
        },
    );
    assert!(tried > 1000, "{tried}");
    // Random token strings besides the mutations of valid limits.
    let mut rng = Rng(13);
    for _ in 0..50_000 {
        let n = 1 + rng.below(40);
        let text: String = (0..n).map(|_| *rng.pick(LIMIT_TOKENS)).collect();
        let r = catch_unwind(|| {
            Limit::parse(&text, "tactical_diameter_m").map(|l| {
                l.evaluate(&Context {
                    length_m: 62.0,
                    approach_speed_mps: 0.0,
                })
            })
        });
        assert!(r.is_ok(), "`{text}` panicked");
    }
}

#[test]
fn the_reference_readers_never_panic() {
    let dir = tempdir("fuzz-reference");
    let legacy = read(&root().join("reference/flipper_topolino/sternplane.legacy.txt"));
    let legacy: Vec<u8> = String::from_utf8_lossy(&legacy)
        .lines()
        .take(40)
        .collect::<Vec<_>>()
        .join("\n")
        .into_bytes();
    let csv = read(&root().join("reference/flipper_topolino/sternplane.csv"));
    let csv: Vec<u8> = String::from_utf8_lossy(&csv)
        .lines()
        .take(40)
        .collect::<Vec<_>>()
        .join("\n")
        .into_bytes();
    let seeds = vec![legacy, csv];
    let file = dir.join("ref.txt");
    let tried = fuzz(
        "reference",
        &seeds,
        &[
            " ", ",", "\n", "#", "# t[s]", "t_s,", "\r\n", "\u{feff}", "nan", "1e999", "-",
        ],
        (20_000, Duration::from_secs(8)),
        &dir,
        &mut |input| {
            std::fs::write(&file, input).unwrap();
            let _ = subsim::compare::read_reference(&file, None);
        },
    );
    assert!(tried > 100, "{tried}");
}
