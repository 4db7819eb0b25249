//! Which metrics a case gets: the [`MetricFamily`] its manoeuvre kind declares (carried by the
//! manoeuvre's [`MetricHints`]), plus the extrema every review looks at (depth, pitch, heel, yaw rate).
//!
//! The list of metric names a kind offers is what the family returns on an empty run (every
//! family returns all its names, "not reached" when there is no data), so requirement validation
//! and the JSON schema cannot drift from what is computed.

use crate::manoeuvre::{Manoeuvre, MetricFamily, MetricHints, Plane as OrderPlane};
use crate::metrics::{
    AccelerationParams, ClosedLoopParams, FailureParams, MeanderParams, Metrics, Plane, Quantity,
    StepParams, TurningCircleParams, ZigZagParams, acceleration, closed_loop, extrema, failure,
    meander, steps, turning_circle, zigzag,
};
use crate::physics::sample::Sample;
use crate::physics::simulate::{RunSummary, SwitchRecord};

/// Every metric of a case of the manoeuvre described by `hints`.
pub fn case_metrics(
    length_m: f64,
    hints: &MetricHints,
    samples: &[Sample],
    summary: &RunSummary,
) -> Metrics {
    let saturated = summary
        .channels
        .iter()
        .position(|c| c == crate::autopilot::CHANNELS[crate::autopilot::SATURATED]);
    if hints.kind == crate::manoeuvre::Casualty::KIND {
        return casualty_metrics(length_m, hints, samples, summary, saturated);
    }
    family_metrics(length_m, hints, samples, &summary.switches, saturated, None)
}

/// The names of the metrics a case of the manoeuvre described by `hints` computes (most of
/// them "not reached" on a short run, none missing): what [`case_metrics`] returns on an empty
/// run, every family returning all its names when there is no data. A requirement on a metric
/// outside it could never be judged ([`super::requirement_checks`]).
pub fn case_metric_names(hints: &MetricHints) -> Vec<String> {
    let summary = RunSummary {
        outcome: crate::physics::simulate::Outcome::Completed,
        counters: Default::default(),
        switches: Vec::new(),
        t_end: 0.0,
        channels: Vec::new(),
        events: Vec::new(),
    };
    case_metrics(1.0, hints, &[], &summary)
        .names()
        .map(str::to_string)
        .collect()
}

/// The depth rate at which a boat at rest in depth has started to move off it after a failure
/// [m/s] (the arrest of a casualty is the first sign change of dz0/dt after it): above the
/// small opposite motion a stern-plane jam starts with (the planes' lift before the pitch
/// builds up: about 0.1 m/s at 6-16 kn for Flipper Topolino), below the sinking it causes.
pub const CASUALTY_DEPARTURE_MPS: f64 = 0.3;

/// The metrics of a casualty script: the failure family's, with the arrest of the depth rate
/// counted from the first failure event (the first that fired with a `jam` or `flood` action;
/// `failure_at_s`, "not reached" when none fired) and `counter_manoeuvre_at_s` the first event
/// that fired after it (the crew's or the automation's first reaction), plus the ballast's.
fn casualty_metrics(
    length_m: f64,
    hints: &MetricHints,
    samples: &[Sample],
    summary: &RunSummary,
    saturated: Option<usize>,
) -> Metrics {
    let failure = summary.events.iter().find(|e| e.failure).map(|e| e.t);
    let mut m = family_metrics(
        length_m,
        hints,
        samples,
        &summary.switches,
        saturated,
        Some(failure),
    );
    let reaction = failure.and_then(|tf| summary.events.iter().find(|e| e.t > tf).map(|e| e.t));
    m.insert("failure_at_s", failure);
    m.insert("counter_manoeuvre_at_s", reaction);
    m.extend(ballast_metrics(
        samples,
        &summary.channels,
        hints.has_ballast,
    ));
    m
}

/// The ballast metrics of a casualty, from the ballast's trace channels: the largest total
/// blown volume and the total flooded volume at the end [m^3], and the air the banks gave
/// (first less last sample) [kg]. A run that left the ballast out (no valve opened, no hole)
/// of a vessel that has one (`has_ballast`) blew, flooded and used nothing: 0; without a
/// ballast section they are "not reached".
pub fn ballast_metrics(samples: &[Sample], channels: &[String], has_ballast: bool) -> Metrics {
    let cols = |prefix: &str, suffix: &str| -> Vec<usize> {
        channels
            .iter()
            .enumerate()
            .filter(|(_, c)| c.starts_with(prefix) && c.ends_with(suffix))
            .map(|(i, _)| i)
            .collect()
    };
    let (blown, flooded, air) = (
        cols("blown_", "_m3"),
        cols("flooded_", "_m3"),
        cols("air_", "_kg"),
    );
    let sum = |cols: &[usize], s: &Sample| -> f64 { cols.iter().map(|&i| s.extra[i]).sum() };
    let idle = (has_ballast && !samples.is_empty()).then_some(0.0);
    let mut m = Metrics::new();
    if blown.is_empty() {
        m.insert("max_blown_m3", idle);
        m.insert("final_flooded_m3", idle);
        m.insert("air_used_kg", idle);
        return m;
    }
    m.insert(
        "max_blown_m3",
        samples.iter().map(|s| sum(&blown, s)).reduce(f64::max),
    );
    m.insert("final_flooded_m3", samples.last().map(|s| sum(&flooded, s)));
    m.insert(
        "air_used_kg",
        samples
            .first()
            .zip(samples.last())
            .map(|(a, b)| sum(&air, a) - sum(&air, b)),
    );
    m
}

/// The closed-loop metrics' parameters of a case steered by the autopilot, if it is.
fn closed_loop_params(hints: &MetricHints, saturated: Option<usize>) -> Option<ClosedLoopParams> {
    if hints.ordered_depth_m.is_none() && hints.ordered_heading_rad.is_none() {
        return None;
    }
    Some(ClosedLoopParams {
        held_depth_m: hints
            .ordered_depth_m
            .filter(|_| hints.depth_target_m.is_none()),
        depth_target_m: hints.depth_target_m,
        heading_target_rad: hints.heading_target_rad,
        saturated_channel: saturated,
    })
}

fn family_metrics(
    length_m: f64,
    hints: &MetricHints,
    samples: &[Sample],
    switches: &[SwitchRecord],
    saturated: Option<usize>,
    failure_at_s: Option<Option<f64>>,
) -> Metrics {
    let mut m = match hints.family {
        MetricFamily::ClosedLoop => Metrics::new(),
        MetricFamily::Turning => turning_circle(
            samples,
            &TurningCircleParams {
                t_order: hints.order_time_s,
                length: Some(length_m),
                ..TurningCircleParams::default()
            },
        ),
        MetricFamily::Zigzag => {
            let plane = match hints.plane {
                Some(OrderPlane::Stern) => Plane::Vertical,
                _ => Plane::Horizontal,
            };
            let check = hints.check_angle_rad.unwrap_or(0.0);
            zigzag(samples, switches, &ZigZagParams::new(plane, check))
        }
        MetricFamily::Failure => failure(
            samples,
            switches,
            &FailureParams {
                t_counter: failure_at_s.unwrap_or(hints.scheduled_times_s.first().copied()),
                counter_given: failure_at_s.is_some(),
                departure_mps: if failure_at_s.is_some() {
                    CASUALTY_DEPARTURE_MPS
                } else {
                    0.0
                },
            },
        ),
        MetricFamily::Acceleration => {
            acceleration(samples, &AccelerationParams::new(hints.q_max_nm))
        }
        MetricFamily::Meander => meander(
            samples,
            switches,
            &MeanderParams {
                t_reset: None,
                ..MeanderParams::default()
            },
        ),
        MetricFamily::Steps => steps(samples, switches, &StepParams::default()),
    };
    if let Some(p) = closed_loop_params(hints, saturated) {
        m.extend(closed_loop(samples, &p));
    }
    for q in [
        Some(Quantity::DEPTH),
        Quantity::by_name("theta_deg"),
        Quantity::by_name("phi_deg"),
        Some(Quantity::YAW_RATE),
    ]
    .into_iter()
    .flatten()
    {
        m.extend(extrema(samples, q));
    }
    // Extremes every review reads, whatever the manoeuvre (kept from the family when it has them).
    let max_abs = |f: &dyn Fn(&Sample) -> f64| -> Option<f64> {
        samples.iter().map(f).map(f64::abs).reduce(f64::max)
    };
    let z_start = samples.first().map_or(0.0, |s| s.z0);
    let generic: [(&str, Option<f64>); 3] = [
        ("max_depth_change_m", max_abs(&|s| s.z0 - z_start)),
        ("max_abs_theta_deg", max_abs(&|s| s.theta.to_degrees())),
        ("max_abs_phi_deg", max_abs(&|s| s.phi.to_degrees())),
    ];
    for (name, value) in generic {
        if m.get(name).is_none() {
            m.insert(name, value);
        }
    }
    m
}

/// The metric names a case of `kind` has: those of its registered metric family and the
/// extrema. A name that is not a kind has none (callers check the kind first).
pub fn metric_names(kind: &str) -> Vec<String> {
    let Some(info) = Manoeuvre::kind_info(kind) else {
        return Vec::new();
    };
    let mut names: Vec<String> = Vec::new();
    // A zig-zag's names depend on its plane: offer both. The closed-loop metrics come with the
    // autopilot: offered for every family whose kinds may steer (and the closed-loop kinds'
    // change metrics for them).
    let steers = !matches!(
        info.metric_family,
        MetricFamily::Failure | MetricFamily::Meander
    );
    let change = info.metric_family == MetricFamily::ClosedLoop;
    for plane in [None, Some(OrderPlane::Stern)] {
        let hints = MetricHints {
            plane,
            ordered_depth_m: steers.then_some(0.0),
            depth_target_m: (change && info.kind == "depth_change").then_some(0.0),
            heading_target_rad: (change && info.kind == "course_change").then_some(0.0),
            ..MetricHints::new(info.kind, info.metric_family)
        };
        let mut offered = family_metrics(1.0, &hints, &[], &[], Some(0), None);
        if info.kind == crate::manoeuvre::Casualty::KIND {
            offered.insert("failure_at_s", None);
            offered.extend(ballast_metrics(&[], &[], false));
        }
        for n in offered.names() {
            if !names.iter().any(|x| x == n) {
                names.push(n.to_string());
            }
        }
    }
    names
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_kind_has_the_metrics_of_its_family() {
        for info in Manoeuvre::REGISTRY {
            let names = metric_names(info.kind);
            let has = |n: &str| names.iter().any(|x| x == n);
            assert!(has("max_depth_change_m"), "{}: {names:?}", info.kind);
            let own = match info.metric_family {
                MetricFamily::Turning => "tactical_diameter_m",
                MetricFamily::Zigzag => "first_overshoot_deg",
                MetricFamily::Failure => "max_depth_excursion_m",
                MetricFamily::Acceleration => "time_to_90pct_speed_s",
                MetricFamily::Meander => "planes_reset_at_s",
                MetricFamily::Steps => "steady_depth_rate_mps",
                MetricFamily::ClosedLoop => "time_to_90pct_s",
            };
            assert!(has(own), "{}: no {own} in {names:?}", info.kind);
        }
    }

    #[test]
    fn every_metric_a_kind_computes_is_classified() {
        // A run that ended early makes each metric a bound, exact or not reached by this
        // table; a name a family adds without a row would be read as not reached unseen.
        for info in Manoeuvre::REGISTRY {
            for n in metric_names(info.kind) {
                assert!(
                    crate::metrics::growth(&n).is_some(),
                    "{}: metric `{n}` has no row in metrics::bound::GROWTH",
                    info.kind
                );
            }
        }
    }

    #[test]
    fn a_name_that_is_not_a_kind_has_no_metrics_instead_of_another_kinds() {
        assert!(metric_names("depth_chnage").is_empty());
        assert!(!metric_names("straight_line").is_empty());
    }
}

#[cfg(test)]
mod ballast_tests {
    use super::*;
    use crate::manoeuvre::RunSettings;

    #[test]
    fn a_casualty_reports_the_blown_and_flooded_volumes_of_its_channels() {
        let path = std::path::PathBuf::from(env!("CARGO_MANIFEST_DIR"))
            .join("coefficients/flipper_topolino.yaml");
        let v = crate::dataset::load_vessel(&path).unwrap().vessel;
        let m = Manoeuvre::from_kind_value(
            "casualty",
            &serde_json::json!({"speed_kn": 5, "depth_m": 100, "events": [
                {"at_s": 5, "flood": {"compartment": "engine_room", "hole_area_m2": 0.05}},
                {"at_s": 30, "blow": ["fwd", "aft"]}
            ]}),
        )
        .unwrap();
        let mut s = Vec::new();
        let run = m
            .prepare_and_run(&v, &RunSettings::new(120.0), &mut |x| s.push(*x))
            .unwrap();
        let c = &run.summary.channels;
        let m = case_metrics(v.data.length, &run.metric_hints, &s, &run.summary);
        let at = |name: &str| c.iter().position(|x| x == name).unwrap();
        let last = s.last().unwrap();
        let blown_end = last.extra[at("blown_fwd_m3")] + last.extra[at("blown_aft_m3")];
        let blown = m.number("max_blown_m3").unwrap();
        assert!(blown >= blown_end && blown_end > 0.0, "{blown} {blown_end}");
        let flooded = m.number("final_flooded_m3").unwrap();
        assert_eq!(flooded, last.extra[at("flooded_engine_room_m3")]);
        assert!(flooded > 0.0);
    }
}

#[cfg(test)]
mod casualty_tests {
    use super::*;
    use crate::manoeuvre::RunSettings;

    fn casualty_metrics_of(keys: serde_json::Value, duration_s: f64) -> Metrics {
        let path = std::path::PathBuf::from(env!("CARGO_MANIFEST_DIR"))
            .join("coefficients/flipper_topolino.yaml");
        let v = crate::dataset::load_vessel(&path).unwrap().vessel;
        let m = Manoeuvre::from_kind_value("casualty", &keys).unwrap();
        let mut s = Vec::new();
        let run = m
            .prepare_and_run(&v, &RunSettings::new(duration_s), &mut |x| s.push(*x))
            .unwrap();
        case_metrics(v.data.length, &run.metric_hints, &s, &run.summary)
    }

    #[test]
    fn the_arrest_is_counted_from_the_first_failure_event() {
        let m = casualty_metrics_of(
            serde_json::json!({"speed_kn": 12, "depth_m": 150, "start_trim": "neutral",
                "surface_limit_m": 2, "events": [
                {"name": "order", "at_s": 3, "rpm": 110},
                {"name": "jam", "at_s": 10, "jam": {"mode": "stern", "deg": 35}},
                {"name": "react", "after": "jam", "delay_s": 5, "bow_deg": -20, "rpm": 60},
                {"name": "blow", "when": "depth_change_m > 40", "blow": ["fwd", "aft"]}
            ]}),
            300.0,
        );
        let n = |k: &str| m.number(k).unwrap_or_else(|| panic!("{k}: {m:?}"));
        assert_eq!(n("failure_at_s"), 10.0);
        assert_eq!(n("counter_manoeuvre_at_s"), 15.0);
        let arrested = n("depth_rate_arrested_at_s");
        assert_eq!(n("time_to_arrest_depth_rate_s"), arrested - 10.0);
        // the dive the jam started is arrested at its deepest point (the blow brings the boat
        // up from there)
        let deepest = n("max_depth_m");
        assert!(deepest > 190.0, "{deepest}");
        assert!(n("max_depth_excursion_m") < 0.0, "it ends on the surface");
        assert!(arrested > 40.0 && arrested < 120.0, "{arrested}");
        assert!(n("air_used_kg") > 0.0);
    }

    #[test]
    fn a_script_that_blows_and_floods_nothing_used_nothing() {
        let m = casualty_metrics_of(
            serde_json::json!({"speed_kn": 8, "depth_m": 150, "events": [
                {"at_s": 10, "jam": {"mode": "stern", "deg": 5}}
            ]}),
            60.0,
        );
        let n = |k: &str| m.number(k).unwrap_or_else(|| panic!("{k}: {m:?}"));
        // 0, not "not reached", on a vessel with a ballast section
        assert_eq!(n("air_used_kg"), 0.0);
        assert_eq!(n("max_blown_m3"), 0.0);
        assert_eq!(n("final_flooded_m3"), 0.0);
    }

    #[test]
    fn a_script_without_a_failure_has_no_arrest() {
        let m = casualty_metrics_of(
            serde_json::json!({"speed_kn": 8, "depth_m": 150, "events": [
                {"at_s": 3, "stern_deg": 10}
            ]}),
            100.0,
        );
        assert!(m.get("failure_at_s").is_some() && m.number("failure_at_s").is_none());
        assert!(m.number("depth_rate_arrested_at_s").is_none());
        assert!(m.number("max_depth_change_m").unwrap() > 1.0);
    }

    #[test]
    fn the_air_used_is_what_the_banks_gave() {
        let m = casualty_metrics_of(
            serde_json::json!({"speed_kn": 5, "depth_m": 100, "events": [
                {"name": "blow", "at_s": 5, "blow": ["fwd"]},
                {"after": "blow", "delay_s": 4, "stop_blow": ["fwd"]}
            ]}),
            40.0,
        );
        let air = m.number("air_used_kg").unwrap();
        // 4 s of choked flow at about 100 m: of the order of 4 x 20 kg/s, much less than a bank
        assert!(air > 40.0 && air < 200.0, "{air}");
        assert!(m.number("max_blown_m3").unwrap() > 1.0);
    }
}
