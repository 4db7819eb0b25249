//! What a metric of a run that ended early (surfaced, at the depth limit, diverged) is worth: the
//! one table of how every metric a kind computes moves as a run goes on ([`Growth`]), and from it
//! what a value computed on the shortened run says of the value the full run would have had
//! ([`EarlyValue`]).
//!
//! - A metric that can only grow as the run goes on (a maximum, a largest change) is a lower
//!   bound: the full run's value is at least it.
//! - One that can only shrink (a minimum) is an upper bound.
//! - One fixed at an event (the advance at 90 deg of heading change, the first overshoot, the
//!   time of the arrest) is exact once the event happened; before it, it is "not reached"
//!   anyway.
//! - The time of an event from t = 0 not reached before the end is at least the end time; a
//!   duration from a start event to a later one (`time_to_90_s`, from the rudder order) not
//!   finished is at least the end time less the start, when the start happened (the family
//!   records it, [`Metrics::start_of`]), and "not reached" when it did not.
//! - Any other (a final value, a mean, an RMS, a share of the run, a signed change, a list of
//!   the events so far) is "not reached": the shortened run does not say what it would be.
//!
//! A name missing from [`GROWTH`] has no [`growth`]; `every_metric_a_kind_computes_is_classified`
//! in [`crate::campaign::evaluate`] fails when a family adds a name without a row here.

use serde::{Deserialize, Serialize};

use super::value::{MetricValue, Metrics};

/// How a metric's value can move as the run goes on.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Growth {
    /// Can only grow (a maximum, a largest change): the value so far is a lower bound.
    Grows,
    /// Can only shrink (a minimum): the value so far is an upper bound.
    Shrinks,
    /// Fixed once its defining event happened (and "not reached" before it).
    AtEvent,
    /// The simulation time of an event, from t = 0 (`..._at_s`, and `time_to_90pct_s` of a
    /// change ordered at the start): exact once the event happened; in a run that ended
    /// before it, at least the time the run ended (an event that never comes is later than
    /// any time).
    EventTime,
    /// A duration from a start event to a later one (`time_to_90_s` from the rudder order,
    /// `time_to_check_yaw_s` from the first execute, `time_to_arrest_depth_rate_s` from the
    /// counter manoeuvre or the failure): exact once the end event happened; in a run that
    /// ended after the start but before the end, at least the end time less the start (the
    /// family records the start, [`Metrics::insert_duration`]); "not reached" when the start
    /// had not happened either.
    Duration,
    /// Anything else: the value so far says nothing of the full run's.
    Other,
}

use Growth::{AtEvent, Duration, EventTime, Grows, Other, Shrinks};

/// Every metric name a manoeuvre kind computes, with how it moves as the run goes on.
pub const GROWTH: &[(&str, Growth)] = &[
    // extrema of every case (depth, pitch, heel, yaw rate) and the generic largest changes
    ("max_depth_m", Grows),
    ("min_depth_m", Shrinks),
    ("max_theta_deg", Grows),
    ("min_theta_deg", Shrinks),
    ("max_phi_deg", Grows),
    ("min_phi_deg", Shrinks),
    ("max_yaw_rate_degps", Grows),
    ("min_yaw_rate_degps", Shrinks),
    ("max_depth_change_m", Grows),
    ("max_abs_theta_deg", Grows),
    ("max_abs_phi_deg", Grows),
    // turning circle
    ("turn_direction", Other),
    ("advance_m", AtEvent),
    ("transfer_m", AtEvent),
    ("time_to_90_s", Duration),
    ("tactical_diameter_m", AtEvent),
    ("time_to_180_s", Duration),
    ("steady_yaw_rate_degps", Other),
    ("steady_turning_diameter_m", Other),
    ("speed_approach_kn", AtEvent),
    ("speed_final_kn", Other),
    ("speed_loss_kn", Other),
    ("speed_loss_pct", Other),
    ("steady_drift_angle_deg", Other),
    ("steady_heel_deg", Other),
    ("max_heel_deg", Grows),
    ("final_depth_change_m", Other),
    ("advance_L", AtEvent),
    ("tactical_diameter_L", AtEvent),
    ("steady_turning_diameter_L", Other),
    // zig-zag, both planes
    ("execute_times_s", Other),
    ("time_to_first_execute_s", Duration),
    ("track_at_first_execute_m", AtEvent),
    ("overshoots_deg", Other),
    ("first_overshoot_deg", AtEvent),
    ("second_overshoot_deg", AtEvent),
    ("times_to_check_s", Other),
    ("time_to_check_yaw_s", Duration),
    ("time_to_check_pitch_s", Duration),
    ("periods_s", Other),
    ("period_s", Duration),
    ("heading_peaks_deg", Other),
    ("pitch_peaks_deg", Other),
    ("depth_overshoots_m", Other),
    ("first_depth_overshoot_m", AtEvent),
    // control-system and hydroplane failure, casualty
    ("max_depth_excursion_m", Other),
    ("max_depth_excursion_at_s", Other),
    ("max_abs_theta_at_s", Other),
    ("counter_manoeuvre_at_s", EventTime),
    ("depth_rate_arrested_at_s", EventTime),
    ("time_to_arrest_depth_rate_s", Duration),
    ("final_depth_m", Other),
    ("final_theta_deg", Other),
    ("failure_at_s", EventTime),
    ("max_blown_m3", Grows),
    ("final_flooded_m3", Other),
    ("air_used_kg", Grows),
    // acceleration
    ("final_speed_kn", Other),
    ("time_to_90pct_speed_s", Other),
    ("torque_limited_from_s", EventTime),
    ("torque_limited_until_s", Other),
    ("rpm_at_torque_limit", AtEvent),
    ("max_torque_kNm", Grows),
    // step responses, straight line
    ("step_starts_s", Other),
    ("steady_theta_deg", Other),
    ("steady_depth_rate_mps", Other),
    ("depth_change_m", Other),
    ("heading_change_deg", Other),
    ("J_steady", Other),
    ("Q_steady_kNm", Other),
    // meander
    ("planes_reset_at_s", EventTime),
    ("pitch_peaks_after_reset_deg", Other),
    ("pitch_peak_times_after_reset_s", Other),
    ("pitch_log_decrement", Other),
    ("pitch_oscillation_decays", Other),
    // closed loop (autopilot)
    ("max_depth_error_m", Grows),
    ("rms_depth_error_m", Other),
    ("max_abs_stern_deg", Grows),
    ("max_abs_bow_deg", Grows),
    ("plane_saturation_pct", Other),
    ("depth_overshoot_m", Grows),
    ("heading_overshoot_deg", Grows),
    ("time_to_90pct_s", EventTime),
    ("settling_time_s", Other),
];

/// How metric `name` moves as the run goes on; `None` for a name not in [`GROWTH`].
pub fn growth(name: &str) -> Option<Growth> {
    GROWTH.iter().find(|(n, _)| *n == name).map(|(_, g)| *g)
}

/// What a value computed on a run that ended early is.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum EarlyValue {
    /// The full run's value is at least this one (`≥`).
    Lower,
    /// The full run's value is at most this one (`≤`).
    Upper,
    /// The value says nothing of the full run's: shown and judged as not reached.
    NotReached,
}

impl EarlyValue {
    /// The symbol people read before a bound: `≥`, `≤`; none when not reached.
    pub fn symbol(self) -> &'static str {
        match self {
            EarlyValue::Lower => "≥",
            EarlyValue::Upper => "≤",
            EarlyValue::NotReached => "",
        }
    }

    /// `lower`, `upper` or `not_reached`: the results.json spelling, and the report's CSS
    /// class suffix.
    pub fn as_str(self) -> &'static str {
        match self {
            EarlyValue::Lower => "lower",
            EarlyValue::Upper => "upper",
            EarlyValue::NotReached => "not_reached",
        }
    }
}

/// What the value of metric `name`, computed on a run that ended early, is: `None` when it is
/// exact (an event metric whose event happened). A name without a [`growth`] is taken as not
/// reached, the reading that claims nothing (a test keeps every computed name classified).
pub fn early_value(name: &str) -> Option<EarlyValue> {
    match growth(name) {
        Some(Grows) => Some(EarlyValue::Lower),
        Some(Shrinks) => Some(EarlyValue::Upper),
        Some(AtEvent | EventTime | Duration) => None,
        Some(Other) | None => Some(EarlyValue::NotReached),
    }
}

/// What metric `name` is worth when its event did not happen before a run ended early at
/// `t_end` [s], `metrics` being the run's: a lower bound `t_end` for an event time
/// ([`Growth::EventTime`]); a lower bound `t_end` less the start for a duration whose start
/// event happened ([`Growth::Duration`], the start from [`Metrics::start_of`]); `None` (not
/// reached) for a duration that had not started and every other metric, whose value the
/// shortened run does not bound.
pub fn unreached_bound(name: &str, t_end: f64, metrics: &Metrics) -> Option<(EarlyValue, f64)> {
    match growth(name)? {
        EventTime => Some((EarlyValue::Lower, t_end)),
        Duration => {
            let t0 = metrics.start_of(name)?;
            Some((EarlyValue::Lower, (t_end - t0).max(0.0)))
        }
        _ => None,
    }
}

/// The reached numbers of `metrics` (of a run that ended early) that are not exact, with what
/// each is; lists, labels, flags and metrics not reached are left out (they are never judged).
pub fn early_values(metrics: &Metrics) -> Vec<(String, EarlyValue)> {
    metrics
        .iter()
        .filter(|(_, v)| matches!(v, MetricValue::Number(_)))
        .filter_map(|(n, _)| early_value(n).map(|e| (n.to_string(), e)))
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn an_event_time_not_reached_is_at_least_the_end_of_the_run() {
        let none = Metrics::new();
        assert_eq!(
            unreached_bound("depth_rate_arrested_at_s", 30.0, &none),
            Some((EarlyValue::Lower, 30.0))
        );
        assert_eq!(
            early_value("depth_rate_arrested_at_s"),
            None,
            "exact when reached"
        );
        // a duration whose start is not recorded, and an event metric that is not a time,
        // stay unbounded
        assert_eq!(
            unreached_bound("time_to_arrest_depth_rate_s", 30.0, &none),
            None
        );
        assert_eq!(unreached_bound("advance_m", 30.0, &none), None);
        assert_eq!(unreached_bound("max_depth_m", 30.0, &none), None);
        for (name, g) in GROWTH {
            if matches!(g, EventTime | Duration) {
                assert!(name.ends_with("_s"), "{name}: a time is in s");
            }
        }
    }

    #[test]
    fn a_duration_started_but_not_finished_is_at_least_the_end_less_its_start() {
        // A casualty cut by the depth limit at 30 s: the arrest counted from the failure at
        // 11 s is at least 19 s; a turn cut before its order has no time to 90 deg at all.
        let mut m = Metrics::new();
        m.insert_duration("time_to_arrest_depth_rate_s", Some(11.0), None);
        m.insert_duration("time_to_90_s", None, None);
        assert_eq!(
            unreached_bound("time_to_arrest_depth_rate_s", 30.0, &m),
            Some((EarlyValue::Lower, 19.0))
        );
        assert_eq!(unreached_bound("time_to_90_s", 30.0, &m), None);
        // exact once finished, like any event metric
        assert_eq!(early_value("time_to_arrest_depth_rate_s"), None);
        // a start recorded for a name that is not a duration bounds nothing
        m.record_start("final_depth_m", Some(11.0));
        assert_eq!(unreached_bound("final_depth_m", 30.0, &m), None);
        // the time to 90 % of a change ordered at t = 0 is an event time
        assert_eq!(
            unreached_bound("time_to_90pct_s", 30.0, &Metrics::new()),
            Some((EarlyValue::Lower, 30.0))
        );
        for d in [
            "time_to_90_s",
            "time_to_180_s",
            "time_to_first_execute_s",
            "time_to_check_yaw_s",
            "time_to_check_pitch_s",
            "period_s",
            "time_to_arrest_depth_rate_s",
        ] {
            assert_eq!(growth(d), Some(Duration), "{d}");
        }
    }

    #[test]
    fn maxima_are_lower_bounds_minima_upper_events_exact_the_rest_not_reached() {
        assert_eq!(early_value("max_depth_m"), Some(EarlyValue::Lower));
        assert_eq!(early_value("max_depth_change_m"), Some(EarlyValue::Lower));
        assert_eq!(early_value("min_depth_m"), Some(EarlyValue::Upper));
        assert_eq!(early_value("first_overshoot_deg"), None);
        assert_eq!(early_value("final_depth_m"), Some(EarlyValue::NotReached));
        assert_eq!(
            early_value("no_such_metric_m"),
            Some(EarlyValue::NotReached)
        );
    }

    #[test]
    fn each_name_has_one_row() {
        for (i, (n, _)) in GROWTH.iter().enumerate() {
            assert!(
                GROWTH[i + 1..].iter().all(|(m, _)| m != n),
                "{n} twice in the table"
            );
        }
    }

    #[test]
    fn only_reached_numbers_that_are_not_exact_are_listed() {
        let mut m = Metrics::new();
        m.insert("max_depth_m", 310.0);
        m.insert("min_depth_m", None::<f64>);
        m.insert("first_overshoot_deg", 4.0);
        m.insert("final_depth_m", 300.0);
        m.insert("overshoots_deg", vec![4.0]);
        assert_eq!(
            early_values(&m),
            [
                ("max_depth_m".to_string(), EarlyValue::Lower),
                ("final_depth_m".to_string(), EarlyValue::NotReached),
            ]
        );
    }
}
