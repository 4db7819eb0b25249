use approx::assert_abs_diff_eq;

use super::*;
use crate::manoeuvre::start::KNOT;

const TOL: f64 = 1e-12;

/// The IMO 10/10 first-overshoot limit.
const IMO_OVERSHOOT: &str = "<= clamp(5 + 0.5*L/V, 10, 20) deg";

fn ctx(length_m: f64, approach_speed_mps: f64) -> Context {
    Context {
        length_m,
        approach_speed_mps,
    }
}

fn bound(text: &str, metric: &str, c: Context) -> Bound {
    Limit::parse(text, metric)
        .unwrap_or_else(|e| panic!("`{text}` on `{metric}`: {e}"))
        .evaluate(&c)
        .unwrap_or_else(|e| panic!("{e}"))
}

fn at_most(text: &str, metric: &str, c: Context) -> f64 {
    match bound(text, metric, c) {
        Bound::AtMost { value } => value,
        b => panic!("`{text}`: expected <=, got {b:?}"),
    }
}

fn error(text: &str, metric: &str) -> LimitError {
    match Limit::parse(text, metric) {
        Ok(l) => panic!("`{text}` on `{metric}` parsed: {l:?}"),
        Err(e) => e,
    }
}

#[test]
fn imo_overshoot_limit_is_clamped_between_10_and_20_deg() {
    // L = 60 m; V chosen for L/V = 5, 20, 40 s.
    for (l_over_v, expected) in [(5.0, 10.0), (20.0, 15.0), (40.0, 20.0)] {
        let c = ctx(60.0, 60.0 / l_over_v);
        let value = at_most(IMO_OVERSHOOT, "first_overshoot_deg", c);
        assert_abs_diff_eq!(value, expected, epsilon = TOL);
    }
}

#[test]
fn five_ship_lengths() {
    let c = ctx(62.0, 5.0);
    assert_abs_diff_eq!(
        at_most("<= 5 L", "tactical_diameter_m", c),
        310.0,
        epsilon = TOL
    );
    assert_abs_diff_eq!(at_most("<=5L", "advance_m", c), 310.0, epsilon = TOL);
    assert_abs_diff_eq!(at_most("<= 5 L m", "advance_m", c), 310.0, epsilon = TOL);
    let l = Limit::parse("<= 5 L", "tactical_diameter_m").expect("parses");
    assert_eq!(l.unit_origin(), UnitOrigin::FromLength);
    assert_eq!(l.limit_unit(), Unit::Metre);
    assert_eq!(l.unit(), Unit::Metre);
}

/// The ballast metrics' units: kg and m3, which convert only into themselves.
#[test]
fn mass_and_volume_limits() {
    let c = ctx(62.0, 5.0);
    assert_abs_diff_eq!(at_most("<= 500 kg", "air_used_kg", c), 500.0, epsilon = TOL);
    assert_abs_diff_eq!(at_most("<= 40 m3", "max_blown_m3", c), 40.0, epsilon = TOL);
    assert!(Limit::parse("<= 40", "final_flooded_m3").is_err());
    assert!(Limit::parse("<= 40 m", "final_flooded_m3").is_err());
    assert!(Limit::parse("<= 40 m3", "air_used_kg").is_err());
    let e = Limit::parse("<= 40 kilogram", "air_used_kg")
        .unwrap_err()
        .to_string();
    assert!(e.contains("did you mean `kg`?"), "{e}");
}

#[test]
fn plain_limits_with_units() {
    let c = ctx(62.0, 5.0);
    assert_eq!(
        bound("<= 350 m", "tactical_diameter_m", c),
        Bound::AtMost { value: 350.0 }
    );
    assert_eq!(
        bound("< 10 deg", "first_overshoot_deg", c),
        Bound::Below { value: 10.0 }
    );
    assert_eq!(
        bound("> 3 s", "time_to_90_s", c),
        Bound::Above { value: 3.0 }
    );
    assert_eq!(
        bound("≥ 9 kn", "final_speed_kn", c),
        Bound::AtLeast { value: 9.0 }
    );
    assert_eq!(
        bound("<= 120 rpm", "max_shaft_rpm", c),
        Bound::AtMost { value: 120.0 }
    );
    assert_eq!(
        bound("<= 40 kNm", "max_torque_knm", c),
        Bound::AtMost { value: 40.0 }
    );
    assert_eq!(
        bound("<= 40 kN m", "max_torque_knm", c),
        Bound::AtMost { value: 40.0 }
    );
    assert_eq!(
        bound("<= 1.5e1 %", "speed_loss_pct", c),
        Bound::AtMost { value: 15.0 }
    );
    assert_eq!(
        bound("<= 0.3", "overshoot_ratio", c),
        Bound::AtMost { value: 0.3 }
    );
    assert_eq!(
        bound("<= .3 -", "overshoot_ratio", c),
        Bound::AtMost { value: 0.3 }
    );
}

#[test]
fn knots_and_metres_per_second_convert_both_ways() {
    let c = ctx(62.0, 5.0);
    match bound(">= 9 kn", "final_speed_mps", c) {
        Bound::AtLeast { value } => assert_abs_diff_eq!(value, 9.0 * KNOT, epsilon = TOL),
        b => panic!("{b:?}"),
    }
    assert_abs_diff_eq!(
        at_most("<= 5 m/s", "final_speed_kn", c),
        5.0 / KNOT,
        epsilon = 1e-9
    );
    // Purely in V: m/s, converted to the knots of the metric.
    match bound(">= 0.9 V", "final_speed_kn", c) {
        Bound::AtLeast { value } => assert_abs_diff_eq!(value, 4.5 / KNOT, epsilon = 1e-9),
        b => panic!("{b:?}"),
    }
    // Percent and dimensionless.
    assert_abs_diff_eq!(at_most("<= 5 %", "overshoot_ratio", c), 0.05, epsilon = TOL);
    assert_abs_diff_eq!(
        at_most("<= 0.05 -", "speed_loss_pct", c),
        5.0,
        epsilon = TOL
    );
}

#[test]
fn ranges_in_both_spellings() {
    let c = ctx(62.0, 5.0);
    let expected = Bound::Between {
        low: 10.0,
        high: 20.0,
    };
    assert_eq!(bound("between 10 and 20 deg", "heel_deg", c), expected);
    assert_eq!(bound("10 .. 20 deg", "heel_deg", c), expected);
    assert_eq!(bound("10..20deg", "heel_deg", c), expected);
    match bound("between 4 L and 5 L", "advance_m", c) {
        Bound::Between { low, high } => {
            assert_abs_diff_eq!(low, 248.0, epsilon = TOL);
            assert_abs_diff_eq!(high, 310.0, epsilon = TOL);
        }
        b => panic!("{b:?}"),
    }
}

#[test]
fn arithmetic_precedence_and_functions() {
    let c = ctx(60.0, 4.0);
    let v = |text: &str| at_most(&format!("{text} -"), "ratio", c);
    assert_abs_diff_eq!(v("<= 1 + 2 * 3"), 7.0, epsilon = TOL);
    assert_abs_diff_eq!(v("<= (1 + 2) * 3"), 9.0, epsilon = TOL);
    assert_abs_diff_eq!(v("<= 8 - 2 - 1"), 5.0, epsilon = TOL);
    assert_abs_diff_eq!(v("<= 8 / 2 / 2"), 2.0, epsilon = TOL);
    assert_abs_diff_eq!(v("<= -2 * -3"), 6.0, epsilon = TOL);
    assert_abs_diff_eq!(v("<= --2"), 2.0, epsilon = TOL);
    assert_abs_diff_eq!(v("<= +2"), 2.0, epsilon = TOL);
    // Implicit multiplication binds tighter than `/`.
    assert_abs_diff_eq!(v("<= 120 / 2 L"), 1.0, epsilon = TOL);
    assert_abs_diff_eq!(v("<= L / V"), 15.0, epsilon = TOL);
    assert_abs_diff_eq!(v("<= min(3, 1, 2)"), 1.0, epsilon = TOL);
    assert_abs_diff_eq!(v("<= max(3, 1, 2)"), 3.0, epsilon = TOL);
    assert_abs_diff_eq!(v("<= clamp(-5, 0, 1)"), 0.0, epsilon = TOL);
    assert_abs_diff_eq!(v("<= max(min(L, 2 V), 1)"), 8.0, epsilon = TOL);
}

#[test]
fn the_metric_unit_comes_from_the_name_suffix() {
    for (metric, unit) in [
        ("advance_m", Unit::Metre),
        ("first_overshoot_deg", Unit::Degree),
        ("time_to_90_s", Unit::Second),
        ("final_speed_kn", Unit::Knot),
        ("final_speed_mps", Unit::MetrePerSecond),
        ("max_rpm", Unit::Rpm),
        ("peak_torque_knm", Unit::KiloNewtonMetre),
        ("speed_loss_pct", Unit::Percent),
        ("air_used_kg", Unit::Kilogram),
        ("max_blown_m3", Unit::CubicMetre),
        ("final_flooded_m3", Unit::CubicMetre),
        ("overshoot_ratio", Unit::Dimensionless),
        ("m", Unit::Dimensionless),
    ] {
        assert_eq!(Unit::of_metric(metric), unit, "{metric}");
    }
}

/// Every message, with its column (1-based, in characters).
#[test]
fn error_messages_name_the_column() {
    let cases: [(&str, &str, usize, &str); 27] = [
        (
            "<= 5 *",
            "x",
            7,
            "expected a number, `L`, `V` or `(` at column 7, found the end of the limit",
        ),
        (
            "<= 5 * )",
            "x",
            8,
            "expected a number, `L`, `V` or `(` at column 8, found `)`",
        ),
        (
            "<=   l",
            "x",
            6,
            "expected a number, `L`, `V` or `(` at column 6, found `l`; did you mean `L`?",
        ),
        (
            "",
            "x",
            1,
            "expected a comparison (`<=`, `<`, `>=` or `>`) or a range (`a .. b` or \
             `between a and b`) at column 1, found the end of the limit",
        ),
        (
            "10 deg",
            "x_deg",
            1,
            "expected a comparison (`<=`, `<`, `>=` or `>`) or a range (`a .. b` or \
             `between a and b`) at column 1, found `10`",
        ),
        (
            "= 10",
            "x",
            1,
            "unexpected character `=` at column 1; a comparison is one of `<=`, `<`, `>=` or `>`",
        ),
        ("<= 5 # m", "x", 6, "unexpected character `#` at column 6"),
        (
            "<= 5. m",
            "x_m",
            5,
            "unexpected character `.` at column 5; a range is written `a .. b`",
        ),
        (
            "<= 1e999 m",
            "x_m",
            4,
            "number `1e999` is out of range at column 4",
        ),
        (
            "<= (1 + 2 m",
            "x_m",
            11,
            "expected `)` at column 11, found `m`",
        ),
        (
            "<= min(1 2) m",
            "x_m",
            10,
            "expected `,` or `)` at column 10, found `2`",
        ),
        (
            "<= min(1) m",
            "x_m",
            4,
            "`min` takes at least 2 arguments at column 4, found 1",
        ),
        (
            "<= 2 * clamp(1, 2) deg",
            "x_deg",
            8,
            "`clamp` takes exactly 3 arguments (x, lo, hi) at column 8, found 2",
        ),
        (
            "<= clamp(L, 20, 10) m",
            "x_m",
            4,
            "clamp: lower bound 20 is above upper bound 10 at column 4",
        ),
        (
            "<= sqrt(L) m",
            "x_m",
            4,
            "unknown function `sqrt` at column 4; the functions are min, max and clamp",
        ),
        (
            "<= 10 knots",
            "x_kn",
            7,
            "unknown unit `knots` at column 7; did you mean `kn`? (units: m, deg, s, kn, m/s, \
             rpm, kNm, kg, m3, % and - for dimensionless)",
        ),
        (
            "<= 10 kN",
            "x_knm",
            7,
            "unknown unit `kN` at column 7; did you mean `kNm`? (units: m, deg, s, kn, m/s, \
             rpm, kNm, kg, m3, % and - for dimensionless)",
        ),
        (
            "<= 10 m m",
            "x_m",
            9,
            "expected the end of the limit after its unit at column 9, found `m`",
        ),
        (
            "<= 5 L V",
            "x_m",
            8,
            "expected an operator (`+`, `-`, `*`, `/`), a unit or the end of the limit at \
             column 8, found `V`",
        ),
        (
            "10 deg .. 20 deg",
            "x_deg",
            4,
            "unit `deg` at column 4; a range has one unit, after its upper bound, e.g. \
             `10 .. 20 deg`",
        ),
        (
            "between 10 or 20 deg",
            "x_deg",
            12,
            "expected `and` at column 12, found `or`",
        ),
        (
            "<= 10 deg",
            "advance_m",
            7,
            "limit `<= 10 deg` has unit deg but metric `advance_m` is in m",
        ),
        (
            "<= 5 L",
            "first_overshoot_deg",
            4,
            "limit `<= 5 L` is in m (from `L`) but metric `first_overshoot_deg` is in deg",
        ),
        (
            "<= 0.5 -",
            "advance_m",
            8,
            "limit `<= 0.5 -` is dimensionless (`-`) but metric `advance_m` is in m",
        ),
        (
            "<= 3 m",
            "overshoot_ratio",
            6,
            "limit `<= 3 m` has unit m but metric `overshoot_ratio` is dimensionless",
        ),
        (
            "<= 10",
            "advance_m",
            6,
            "limit without unit: `<= 10` on metric `advance_m`, which is in m; write the unit \
             at the end, e.g. `<= 10 m`",
        ),
        (
            "<= 1/0 m",
            "advance_m",
            4,
            "the bound is inf, not a finite number at column 4",
        ),
    ];
    for (text, metric, column, message) in cases {
        let e = error(text, metric);
        assert_eq!(e.to_string(), message, "`{text}`");
        assert_eq!(e.column, column, "`{text}`: {e}");
    }
}

#[test]
fn more_errors_with_columns() {
    // Columns count characters, not bytes.
    let e = error("≤ 5 * ", "x");
    assert_eq!(e.column, 7);
    let e = error("<= 5 L", "speed_loss_pct");
    assert_eq!(e.column, 4);
    let e = error("<= 5", "speed_loss_pct");
    assert!(e.message.starts_with("limit without unit"), "{e}");
    assert_eq!(e.column, 5);
    let e = error("between 20 and 10 deg", "x_deg");
    assert_eq!(
        e.to_string(),
        "empty range: lower bound 20 is above upper bound 10 at column 9"
    );
    let deep = format!("<= {}1{} m", "(".repeat(40), ")".repeat(40));
    let e = error(&deep, "x_m");
    assert!(e.message.contains("nested more than 32 levels"), "{e}");
    let e = error(&format!("<= {}1 m", "-".repeat(100)), "x_m");
    assert!(e.message.contains("nested more than 32 levels"), "{e}");
    // Operator chains are not nested but build a tree as deep as they are long: capped by the
    // token count, at the column of the first token past the cap.
    for terms in [15_000, 100_000] {
        let chain = format!("<= {} m", vec!["1"; terms].join("+"));
        let e = error(&chain, "x_m");
        assert!(e.message.contains("longer than 200 tokens"), "{e}");
        assert_eq!(e.column, 4 + 199, "{e}"); // `<=` is the first token
    }
    let at_cap = format!("<= {} m", vec!["1"; 99].join("+"));
    // 199 tokens: `<=`, 99 numbers, 98 operators, the unit.
    assert!(Limit::parse(&at_cap, "x_m").is_ok());
}

#[test]
fn evaluation_errors_are_values_not_panics() {
    let l = Limit::parse("<= 0.5 * L / V s", "time_to_90_s").expect("parses");
    let e = l.evaluate(&ctx(60.0, 0.0)).expect_err("V = 0");
    assert_eq!(
        e.to_string(),
        "limit `<= 0.5 * L / V s` cannot be evaluated for L = 60 m, V = 0 m/s: the bound is inf, \
         not a finite number"
    );
    let l = Limit::parse("<= clamp(10, L, V) deg", "x_deg").expect("parses");
    let e = l.evaluate(&ctx(60.0, 5.0)).expect_err("lo > hi");
    assert!(
        e.reason.contains("lower bound 60 is above upper bound 5"),
        "{e}"
    );
    let l = Limit::parse("L .. V m/s", "x_mps").expect("parses");
    let e = l.evaluate(&ctx(60.0, 5.0)).expect_err("empty");
    assert!(e.reason.starts_with("empty range"), "{e}");
    // NaN is never swallowed by min/max.
    let l = Limit::parse("<= max(L, 3) m", "x_m").expect("parses");
    assert!(l.evaluate(&ctx(f64::NAN, 5.0)).is_err());
}

#[test]
fn bounds_admit_and_give_signed_margins() {
    let le = Bound::AtMost { value: 10.0 };
    assert!(le.admits(9.0) && le.admits(10.0) && !le.admits(11.0));
    assert_abs_diff_eq!(le.margin(9.0), 1.0);
    assert_abs_diff_eq!(le.margin(11.0), -1.0);
    let lt = Bound::Below { value: 10.0 };
    assert!(!lt.admits(10.0));
    assert_abs_diff_eq!(lt.margin(10.0), 0.0);
    let ge = Bound::AtLeast { value: 10.0 };
    assert!(ge.admits(10.0) && !ge.admits(9.0));
    assert_abs_diff_eq!(ge.margin(12.0), 2.0);
    assert_abs_diff_eq!(ge.margin(9.0), -1.0);
    let gt = Bound::Above { value: 10.0 };
    assert!(!gt.admits(10.0) && gt.admits(10.5));
    let r = Bound::Between {
        low: 10.0,
        high: 20.0,
    };
    assert!(r.admits(10.0) && r.admits(20.0) && !r.admits(21.0));
    assert_abs_diff_eq!(r.margin(12.0), 2.0);
    assert_abs_diff_eq!(r.margin(19.0), 1.0);
    assert_abs_diff_eq!(r.margin(25.0), -5.0);
    assert_abs_diff_eq!(r.margin(7.0), -3.0);
    assert!(!le.admits(f64::NAN));
}

#[test]
fn bounds_serialize_with_their_operator() {
    let json = serde_json::to_string(&Bound::AtMost { value: 310.0 }).expect("json");
    assert_eq!(json, r#"{"op":"<=","value":310.0}"#);
    let r = Bound::Between {
        low: 1.0,
        high: 2.0,
    };
    let json = serde_json::to_string(&r).expect("json");
    assert_eq!(json, r#"{"op":"between","low":1.0,"high":2.0}"#);
    assert_eq!(serde_json::from_str::<Bound>(&json).expect("back"), r);
    assert_eq!(r.to_string(), "1 .. 2");
    assert_eq!(Bound::Above { value: 0.1 + 0.2 }.to_string(), "> 0.3");
}

#[test]
fn numbers_for_people() {
    assert_eq!(format_number(310.00000000000006), "310");
    assert_eq!(format_number(-102.34567), "-102.346");
    assert_eq!(format_number(-0.0001), "-1.000e-4");
    assert_eq!(format_number(-0.0), "0");
    assert_eq!(format_number(2.5e13), "2.500e13");
    assert_eq!(format_number(f64::INFINITY), "inf");
}

/// A tiny linear congruential generator: fixed seed, so the "fuzz" run is reproducible.
struct Lcg(u64);

impl Lcg {
    fn next(&mut self) -> u64 {
        self.0 = self
            .0
            .wrapping_mul(6_364_136_223_846_793_005)
            .wrapping_add(1_442_695_040_888_963_407);
        self.0 >> 33
    }

    fn below(&mut self, n: usize) -> usize {
        (self.next() % n as u64) as usize
    }
}

/// Random strings never panic the parser or the evaluator, and every error's column lies within
/// the string (or just past its end). Three kinds: pieces of the limit alphabet (and a few
/// strangers) in any order; a comparison followed by random expression pieces; valid limits
/// with one character deleted, doubled or replaced.
#[test]
fn random_strings_never_panic() {
    const PIECES: [&str; 40] = [
        "<=", "<", ">=", ">", "≤", "..", "between", "and", " ", " ", "1", "0", "5", "0.5", ".",
        "e", "1e3", "L", "V", "l", "(", ")", ",", "+", "-", "*", "/", "min", "max", "clamp", "m",
        "deg", "s", "kn", "m/s", "kN", "%", "é", "\u{0}", "=",
    ];
    const EXPR: [&str; 16] = [
        "1", "0", "2.5", "L", "V", "5 L", "(", ")", ",", "+", "-", "*", "/", "min(", "max(",
        "clamp(",
    ];
    const VALID: [&str; 6] = [
        IMO_OVERSHOOT,
        "<= 5 L",
        ">= 9 kn",
        "between 10 and 20 deg",
        "10 .. 20 %",
        "<= max(min(L, 2 V), 1) m/s",
    ];
    const METRICS: [&str; 5] = [
        "advance_m",
        "first_overshoot_deg",
        "final_speed_mps",
        "ratio",
        "loss_pct",
    ];
    const STRANGERS: [char; 8] = ['(', ')', '.', '-', 'é', '\u{0}', '9', ' '];
    let mut rng = Lcg(0x5eed_5ab5);
    let contexts = [
        ctx(62.0, 5.0),
        ctx(0.0, 0.0),
        ctx(f64::NAN, -1.0),
        ctx(f64::INFINITY, 1e-300),
    ];
    let mut parsed = 0;
    for round in 0..30_000 {
        let n = 1 + rng.below(12);
        let text: String = match round % 3 {
            0 => (0..n).map(|_| PIECES[rng.below(PIECES.len())]).collect(),
            1 => {
                let body: Vec<&str> = (0..n).map(|_| EXPR[rng.below(EXPR.len())]).collect();
                format!("<= {} {}", body.join(" "), ["m", "deg", ""][rng.below(3)])
            }
            _ => {
                let mut chars: Vec<char> = VALID[rng.below(VALID.len())].chars().collect();
                let at = rng.below(chars.len());
                match rng.below(3) {
                    0 => {
                        chars.remove(at);
                    }
                    1 => chars.insert(at, chars[at]),
                    _ => chars[at] = STRANGERS[rng.below(STRANGERS.len())],
                }
                chars.into_iter().collect()
            }
        };
        let metric = METRICS[rng.below(METRICS.len())];
        match Limit::parse(&text, metric) {
            Ok(limit) => {
                parsed += 1;
                for c in &contexts {
                    if let Ok(b) = limit.evaluate(c) {
                        let _ = (b.admits(1.0), b.margin(1.0), b.to_string());
                    }
                }
            }
            Err(e) => {
                let len = text.chars().count();
                assert!(
                    (1..=len + 1).contains(&e.column),
                    "`{text}`: column {} outside 1..={}: {e}",
                    e.column,
                    len + 1
                );
            }
        }
    }
    assert!(parsed > 500, "only {parsed} random limits parsed");
}
