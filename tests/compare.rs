//! Reference comparison through the public API (project issue 5): the legacy reader against the
//! CSV siblings of `reference/flipper_topolino/`, the band and tube verdicts, and discrepancy
//! localisation finding a coefficient factor planted in a reference run.

use std::path::{Path, PathBuf};

use subsim::compare::{
    ChannelCheck, Comparison, LegacyUnits, ReferenceSeries, Tolerance, Variant, apply_to_vessel,
    coefficients_of_equation, compare, compare_channel, localise, metric_check, read_legacy,
    read_reference,
};
use subsim::dataset::load_vessel;
use subsim::manoeuvre::thesis::{ThesisRun, thesis_setup};
use subsim::output::read_trace_csv;
use subsim::physics::dynamics::ModelOptions;
use subsim::physics::sample::Sample;
use subsim::physics::simulate::{Outcome, simulate};
use subsim::physics::vessel::Vessel;

fn reference_dir() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("reference/flipper_topolino")
}

fn scratch(name: &str) -> PathBuf {
    let dir = Path::new(env!("CARGO_TARGET_TMPDIR")).join(name);
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).expect("create scratch dir");
    dir
}

fn legacy_files() -> Vec<PathBuf> {
    let mut files: Vec<PathBuf> = std::fs::read_dir(reference_dir())
        .expect("reference dir")
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| p.to_string_lossy().ends_with(".legacy.txt"))
        .collect();
    files.sort();
    files
}

/// Both files print 6 significant digits; two roundings of one value differ by at most one unit
/// in the 6th digit, i.e. 1e-5 relative.
fn assert_same_within_rounding(a: &ReferenceSeries, b: &ReferenceSeries, what: &str) -> f64 {
    assert_eq!(a.times, b.times, "{what}: times");
    let mut worst: f64 = 0.0;
    for (name, x) in &a.channels {
        let y = b
            .channel(name)
            .unwrap_or_else(|| panic!("{what}: {name} missing"));
        for (k, (p, q)) in x.iter().zip(y).enumerate() {
            let scale = p.abs().max(q.abs());
            let d = (p - q).abs();
            assert!(
                d <= 1e-5 * scale + 1e-300,
                "{what}: {name} at t = {}: {p} vs {q}",
                a.times[k]
            );
            if scale > 0.0 {
                worst = worst.max(d / scale);
            }
        }
    }
    worst
}

#[test]
fn legacy_files_equal_their_csv_siblings() {
    let files = legacy_files();
    assert_eq!(files.len(), 3, "{files:?}");
    for legacy in files {
        let name = legacy.to_string_lossy().replace(".legacy.txt", ".csv");
        let from_legacy = read_legacy(&legacy, None).expect("legacy");
        let samples = read_trace_csv(&name).expect("csv");
        let from_csv = ReferenceSeries::from_samples(&samples);
        assert_eq!(from_legacy.channels.len(), 21);
        assert_eq!(from_legacy.len(), samples.len());
        let worst = assert_same_within_rounding(&from_legacy, &from_csv, &name);
        eprintln!("{}: worst relative difference {worst:e}", legacy.display());
        // The auto-detecting reader gives the same tables.
        assert_eq!(read_reference(&legacy, None).expect("auto"), from_legacy);
        assert_eq!(read_reference(&name, None).expect("auto csv"), from_csv);
    }
}

/// The sternplane file rewritten without header, with psi in rad, r in rad/s, V in kn, Q in kNm
/// and n in rps, read back with a units map.
#[test]
fn headerless_file_with_a_units_map() {
    let source = reference_dir().join("sternplane.legacy.txt");
    let text = std::fs::read_to_string(&source).expect("read");
    let rows: Vec<String> = text
        .lines()
        .filter(|l| !l.starts_with('#'))
        .map(|l| {
            let mut v: Vec<f64> = l
                .split_whitespace()
                .map(|x| x.parse().expect("num"))
                .collect();
            v[4] = v[4].to_radians();
            v[19] = v[19].to_radians();
            v[14] /= 1852.0 / 3600.0;
            v[21] /= 1000.0;
            v[22] /= 60.0;
            v.iter()
                .map(|x| format!("{x:e}"))
                .collect::<Vec<_>>()
                .join("\t")
        })
        .collect();
    let path = scratch("headerless").join("sternplane.txt");
    std::fs::write(&path, rows.join("\n")).expect("write");

    let units = LegacyUnits::from_pairs([
        ("psi", "rad"),
        ("r", "rad/s"),
        ("V", "kn"),
        ("Q", "kNm"),
        ("n", "rps"),
    ])
    .expect("units");
    let headerless = read_legacy(&path, Some(&units)).expect("headerless");
    let with_header = read_legacy(&source, None).expect("header");
    let worst = assert_same_within_rounding(&headerless, &with_header, "headerless");
    assert!(worst < 1e-14, "{worst:e}");

    let e = read_legacy(&path, None).expect_err("no units");
    assert!(e.to_string().contains("no units map was given"), "{e}");
    // The standard units read this file as degrees: psi comes out 57.3 times too small.
    let wrong = read_legacy(&path, Some(&LegacyUnits::standard())).expect("parses");
    let (a, b) = (wrong.channel("psi_deg"), with_header.channel("psi_deg"));
    let last = |c: Option<&[f64]>| c.and_then(|c| c.last().copied()).unwrap_or(f64::NAN);
    approx::assert_relative_eq!(
        last(a) * 180.0 / std::f64::consts::PI,
        last(b),
        max_relative = 1e-12
    );
}

#[test]
fn bad_unit_names_file_line_and_column() {
    let dir = scratch("bad_unit");
    let text =
        std::fs::read_to_string(reference_dir().join("turning_circle.legacy.txt")).expect("read");
    let path = dir.join("turn.legacy.txt");
    std::fs::write(&path, text.replacen("n[rpm]", "n[Hz]", 1)).expect("write");
    let e = read_legacy(&path, None).expect_err("bad unit").to_string();
    assert!(
        e.starts_with(&format!(
            "{}:1: column 23 `n`: unknown unit `Hz`",
            path.display()
        )),
        "{e}"
    );
    let e = LegacyUnits::from_pairs([("n", "Hz")]).expect_err("bad unit in the map");
    assert!(
        e.to_string()
            .starts_with("units map: `n`: unknown unit `Hz`"),
        "{e}"
    );
}

#[test]
fn wrong_column_count_names_file_line_and_column() {
    let dir = scratch("column_count");
    let text =
        std::fs::read_to_string(reference_dir().join("acceleration.legacy.txt")).expect("read");
    let mut lines: Vec<String> = text.lines().map(String::from).collect();
    // Line 5 loses its last field (J).
    let short: Vec<&str> = lines[4].split_whitespace().take(23).collect();
    lines[4] = short.join(" ");
    let path = dir.join("accel.legacy.txt");
    std::fs::write(&path, lines.join("\n")).expect("write");
    let e = read_legacy(&path, None).expect_err("short row").to_string();
    assert_eq!(
        e,
        format!(
            "{}:5: column 24 `J`: missing: the row has 23 fields, expected 24",
            path.display()
        )
    );
}

fn series(times: &[f64], name: &str, values: &[f64]) -> ReferenceSeries {
    let mut s = ReferenceSeries {
        times: times.to_vec(),
        ..ReferenceSeries::default()
    };
    s.channels.insert(name.to_string(), values.to_vec());
    s
}

fn samples_of(times: &[f64], set: impl Fn(&mut Sample, f64)) -> Vec<Sample> {
    times
        .iter()
        .map(|&t| {
            let mut s = Sample {
                t,
                ..Sample::default()
            };
            set(&mut s, t);
            s
        })
        .collect()
}

#[test]
fn identical_series_pass_with_zero_error() {
    let samples = read_trace_csv(reference_dir().join("turning_circle.csv")).expect("csv");
    let reference = ReferenceSeries::from_samples(&samples);
    let checks: Vec<ChannelCheck> = reference
        .channels
        .keys()
        .map(|c| ChannelCheck {
            channel: c.clone(),
            tolerance: Tolerance::Band { abs: 0.0 },
        })
        .collect();
    let result = compare("turning_circle.csv", &samples, &reference, &checks).expect("compare");
    assert_eq!(result.channels.len(), 25);
    assert!(result.pass);
    for c in &result.channels {
        assert_eq!(
            (c.max_abs_error, c.rms_error, c.points_outside),
            (0.0, 0.0, 0),
            "{c:?}"
        );
    }
}

/// A 1 deg heading step between the reference samples at 9.5 s and 10 s; subsim (sampled every
/// 0.01 s) steps 0.3 s later.
#[test]
fn a_shifted_step_fails_a_band_but_passes_a_tube() {
    let times: Vec<f64> = (0..=40).map(|k| 0.5 * f64::from(k)).collect();
    let step = |t: f64, at: f64| if t >= at { 1f64.to_radians() } else { 0.0 };
    let values: Vec<f64> = times.iter().map(|&t| step(t, 10.0)).collect();
    let reference = series(&times, "psi_deg", &values);
    let fine: Vec<f64> = (0..=2000).map(|k| 0.01 * f64::from(k)).collect();
    let samples = samples_of(&fine, |s, t| s.psi = step(t, 10.3));

    let band = compare_channel(
        &samples,
        &reference,
        "psi_deg",
        Tolerance::Band { abs: 0.1 },
    )
    .expect("band");
    assert!(!band.pass);
    assert_eq!(band.points_outside, 1);
    approx::assert_relative_eq!(band.max_abs_error, 1.0, max_relative = 1e-12);
    assert_eq!(band.worst_t_s, 10.0);
    assert_eq!(band.unit, "deg");

    let tube = Tolerance::Tube { dy: 0.1, dt: 0.5 };
    let tube = compare_channel(&samples, &reference, "psi_deg", tube).expect("tube");
    assert!(tube.pass, "{tube:?}");
    assert_eq!(tube.max_abs_error, band.max_abs_error);

    // A tube narrower than the ramp between 9.5 s and 10 s: at t = 10 s the reference within
    // [9.8, 10.2] s is >= 0.6 deg, subsim is at 0.
    let narrow = Tolerance::Tube { dy: 0.1, dt: 0.2 };
    let narrow = compare_channel(&samples, &reference, "psi_deg", narrow).expect("narrow");
    assert!(!narrow.pass);
    assert_eq!(narrow.points_outside, 1);
}

#[test]
fn rms_by_hand() {
    let times = [0.0, 1.0, 2.0, 3.0];
    let reference = series(&times, "z0_m", &[0.0, 1.0, 2.0, 3.0]);
    // Given on a coarser grid (0, 2, 3 s): resampled at 1 s to 1.5 m by linear interpolation.
    let samples = samples_of(&[0.0, 2.0, 3.0], |s, t| {
        s.z0 = [0.0, 3.0, 2.0][(t as usize).saturating_sub(1)]
    });
    let c = compare_channel(&samples, &reference, "z0_m", Tolerance::Band { abs: 0.6 })
        .expect("compare");
    // errors 0, 0.5, 1, -1: RMS = sqrt(2.25 / 4) = 0.75
    approx::assert_relative_eq!(c.rms_error, 0.75, max_relative = 1e-15);
    assert_eq!((c.max_abs_error, c.worst_t_s), (1.0, 2.0));
    assert_eq!((c.points_outside, c.pass, c.unit.as_str()), (2, false, "m"));
}

#[test]
fn tolerances_are_converted_from_the_channel_unit() {
    let times: Vec<f64> = (0..=10).map(f64::from).collect();
    let mut reference = series(&times, "psi_deg", &[0.3; 11]);
    reference.channels.insert("r_degps".into(), vec![0.01; 11]);
    reference.channels.insert("n_rpm".into(), vec![50.0; 11]);
    let samples = samples_of(&times, |s, _| {
        s.psi = 0.3 + 0.2f64.to_radians();
        s.r = 0.01 - 0.05f64.to_radians();
        s.n = 50.3;
    });
    let check = |channel: &str, tolerance| ChannelCheck {
        channel: channel.into(),
        tolerance,
    };
    let band = |abs| Tolerance::Band { abs };
    let checks = [
        check("psi_deg", band(0.25)),
        check("r_degps", Tolerance::Tube { dy: 0.06, dt: 1.0 }),
        check("psi_deg", band(0.15)),
        check("n_rpm", band(0.2)),
    ];
    let mut result: Comparison = compare("x.csv", &samples, &reference, &checks).expect("compare");
    let verdicts: Vec<(bool, usize)> = result
        .channels
        .iter()
        .map(|c| (c.pass, c.points_outside))
        .collect();
    assert_eq!(verdicts, [(true, 0), (true, 0), (false, 11), (false, 11)]);
    approx::assert_relative_eq!(result.channels[0].max_abs_error, 0.2, max_relative = 1e-12);
    approx::assert_relative_eq!(result.channels[1].rms_error, 0.05, max_relative = 1e-12);
    approx::assert_relative_eq!(result.channels[3].max_abs_error, 0.3, max_relative = 1e-9);
    assert_eq!(result.channels[1].unit, "deg/s");
    assert!(!result.pass);

    result.channels.truncate(2);
    result.pass = true;
    result.push_metric(metric_check("advance_m", 123.2, 123.071, 0.5));
    assert!(result.pass);
    result.push_metric(metric_check("speed_at_200s_kn", 4.86, 4.84, 0.01));
    assert!(!result.pass);
    let json = serde_json::to_value(&result).expect("json");
    assert_eq!(json["reference_file"], "x.csv");
    assert_eq!(json["channels"][0]["tolerance"]["kind"], "band");
    assert_eq!(json["channels"][1]["tolerance"]["dt"], 1.0);
    assert_eq!(json["metrics"][1]["pass"], false);
    for key in [
        "channel",
        "unit",
        "max_abs_error",
        "rms_error",
        "worst_t_s",
        "tolerance",
        "pass",
        "points_outside",
    ] {
        assert!(json["channels"][0].get(key).is_some(), "{key}");
    }
}

#[test]
fn a_run_that_does_not_cover_the_reference_is_an_error() {
    let times = [0.0, 1.0, 2.0];
    let reference = series(&times, "z0_m", &[0.0; 3]);
    let samples = samples_of(&[0.0, 1.0], |_, _| {});
    let e = compare_channel(&samples, &reference, "z0_m", Tolerance::Band { abs: 1.0 })
        .expect_err("short run");
    assert_eq!(
        e.to_string(),
        "subsim's samples span [0, 1] s but the reference needs [0, 2] s"
    );
}

fn flipper() -> Vessel {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("coefficients/flipper_topolino.yaml");
    load_vessel(&path).expect("data set").vessel
}

/// The stern-plane manoeuvre of thesis Sec. 6.5 with `variant` applied to `vessel`.
fn sternplane(vessel: &Vessel, variant: &Variant) -> Result<Vec<Sample>, String> {
    let mut options = ModelOptions::default();
    let vessel = apply_to_vessel(variant, vessel, &mut options).map_err(|e| e.to_string())?;
    let (mut setup, mut schedule) = thesis_setup(&vessel, ThesisRun::Sternplane, false);
    setup.options = options;
    let mut samples = Vec::new();
    let summary = simulate(&vessel, &setup, &mut schedule, &mut |s| samples.push(*s));
    match summary.outcome {
        Outcome::Completed => Ok(samples),
        other => Err(other.to_string()),
    }
}

#[test]
fn every_coefficient_of_one_equation() {
    let vessel = flipper();
    let x = coefficients_of_equation('X', &vessel.data.hydro);
    assert!(x.contains(&"X_dsds") && x.contains(&"X_uu"), "{x:?}");
    assert!(x.iter().all(|k| k.starts_with("X_")));
    assert!(
        !x.contains(&"X_rrxi"),
        "keys outside the model are not candidates"
    );
    assert!(
        x.iter()
            .all(|k| vessel.data.hydro.get(k).is_some_and(|v| v != 0.0))
    );
    let m = coefficients_of_equation('M', &vessel.data.hydro);
    assert!(m.contains(&"M_ds") && !m.iter().any(|k| k.starts_with("X_")));
    eprintln!("X: {} keys, M: {} keys", x.len(), m.len());
}

/// A reference made with X_dsds x 4: of six candidates the tool must single out X_dsds, find
/// the factor, and explain almost all of the mismatch.
#[test]
fn localise_finds_a_planted_coefficient_factor() {
    let vessel = flipper();
    let planted = Variant::ScaleCoefficient {
        key: "X_dsds".into(),
        factor: 4.0,
    };
    let reference = ReferenceSeries::from_samples(&sternplane(&vessel, &planted).expect("ref"));
    let channels: Vec<String> = ["u_mps", "V_mps", "theta_deg", "z0_m", "x0_m"]
        .map(String::from)
        .to_vec();
    let candidates = [
        Variant::scale("X_dsds"),
        Variant::scale("M_ds"),
        Variant::scale("Z_ds"),
        Variant::scale("X_uu"),
        Variant::CrossFlowOff,
        Variant::VortexOff,
    ];
    let run = |v: &Variant| sternplane(&vessel, v);
    let ranked = localise(&run, &reference, &channels, &candidates).expect("localise");
    for c in &ranked {
        eprintln!(
            "{:<18} factor {:>9} residual {:.3e} baseline {:.3e} explained {:.6} ({} runs)",
            c.variant.to_string(),
            c.best_factor.map_or("-".into(), |f| format!("{f:.6}")),
            c.residual,
            c.baseline,
            c.explained,
            c.runs
        );
    }
    let top = &ranked[0];
    assert!(
        matches!(&top.variant, Variant::ScaleCoefficient { key, .. } if key == "X_dsds"),
        "{ranked:?}"
    );
    let factor = top.best_factor.expect("a factor");
    assert!((factor / 4.0 - 1.0).abs() < 0.05, "{factor}");
    assert!(top.explained > 0.9, "{}", top.explained);
    assert!(top.baseline > 0.0);
    assert!(ranked.iter().all(|c| c.runs <= 30 && c.error.is_none()));
    assert!(ranked[1].explained < top.explained);
    assert!(!top.at_bound);
    // X_uu fits best at the lower end of the range here: reported as a bound, not a fit.
    let x_uu = ranked
        .iter()
        .find(|c| matches!(&c.variant, Variant::ScaleCoefficient { key, .. } if key == "X_uu"));
    assert!(x_uu.is_some_and(|c| c.at_bound), "{x_uu:?}");
}

/// A toy model (z0 = k t) whose "run" fails for one variant: the failure is an infinite
/// residual of that candidate, and the others are still ranked.
#[test]
fn localise_survives_failed_runs() {
    let times: Vec<f64> = (0..=20).map(f64::from).collect();
    let reference = series(
        &times,
        "z0_m",
        &times.iter().map(|t| 3.0 * t).collect::<Vec<_>>(),
    );
    let run = |v: &Variant| match v {
        Variant::Unmodified => Ok(samples_of(&times, |s, t| s.z0 = t)),
        Variant::ScaleCoefficient { factor, .. } => {
            let k = *factor;
            Ok(samples_of(&times, move |s, t| s.z0 = k * t))
        }
        Variant::VortexOff => Ok(samples_of(&times, |s, t| s.z0 = 0.5 * t)),
        Variant::CrossFlowOff => Err("diverged at t = 3 s".to_string()),
    };
    let channels = ["z0_m".to_string()];
    let candidates = [
        Variant::CrossFlowOff,
        Variant::VortexOff,
        Variant::scale("Z_w"),
    ];
    let ranked = localise(&run, &reference, &channels, &candidates).expect("localise");
    assert!(matches!(
        ranked[0].variant,
        Variant::ScaleCoefficient { .. }
    ));
    approx::assert_relative_eq!(
        ranked[0].best_factor.unwrap_or(0.0),
        3.0,
        max_relative = 1e-3
    );
    approx::assert_relative_eq!(ranked[1].explained, -0.25, max_relative = 1e-12);
    assert_eq!(ranked[2].variant, Variant::CrossFlowOff);
    assert_eq!(ranked[2].residual, f64::INFINITY);
    assert_eq!(ranked[2].error.as_deref(), Some("diverged at t = 3 s"));

    let unknown = localise(&run, &reference, &["psi".to_string()], &candidates);
    assert!(unknown.is_err());
}
