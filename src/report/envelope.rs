//! The "Safe operating envelope" section, from `envelope.json` in the output folder alone
//! (absent file: no section): one diagram per searched key, speed [kn] across and the searched
//! key (e.g. the start depth [m]) up, each manoeuvre's safe band shaded in its colour with its
//! boundary curves, so that several casualties overlay into the boat's operating envelope, the
//! requirement limits in the key's unit drawn as lines; and a table of the bands, the
//! boundaries (last safe and first unsafe value, the criterion that failed) and the runs spent
//! against the grid at the resolution.

use serde::Serialize;

use super::figures::{Figure, SWEEP_H, render};
use crate::campaign::envelope::file::{EnvelopeFile, ManoeuvreEnvelope, SpeedEnvelope};
use crate::campaign::envelope::search::Band;
use crate::campaign::record::people;
use crate::plot::{Area, LegendPosition, LimitLine, LineChart, Series};
use crate::report::record::split_unit;

/// Most limit lines on one diagram.
const MAX_LIMITS: usize = 6;

/// The section as the template sees it.
#[derive(Debug, Clone, Serialize, PartialEq)]
pub struct EnvelopeView {
    /// E.g. `47 runs against grids of 423 at the resolution (11 %)`.
    pub summary: String,
    pub diagrams: Vec<Figure>,
    pub rows: Vec<EnvelopeRow>,
    pub notes: Vec<String>,
}

/// One row of the table: a manoeuvre at one speed.
#[derive(Debug, Clone, Serialize, PartialEq)]
pub struct EnvelopeRow {
    pub manoeuvre: String,
    /// E.g. `depth_m [m]`.
    pub search: String,
    /// [kn].
    pub speed: String,
    /// E.g. `31.43 .. 292.6 m`, or `none`.
    pub bands: String,
    /// E.g. `safe 292.6 m / unsafe 293.9 m: REQ-DEEP: value ...`, one per boundary.
    pub boundaries: Vec<String>,
    pub runs: usize,
    pub grid_runs: usize,
    /// [%].
    pub ratio: String,
}

/// The section of the output folder `dir`: `Ok(None)` without envelope.json; `Err` (a note for
/// the report) when the file cannot be read.
pub fn envelope_view(dir: &std::path::Path) -> Result<Option<EnvelopeView>, String> {
    let file = EnvelopeFile::read(dir).map_err(|e| e.to_string())?;
    Ok(file.map(|f| view(&f)))
}

/// The view of `file`.
pub fn view(file: &EnvelopeFile) -> EnvelopeView {
    let mut notes = Vec::new();
    let mut diagrams = Vec::new();
    // One diagram per searched key and unit, in campaign order of first appearance.
    let mut keys: Vec<(&str, &str)> = Vec::new();
    for m in &file.manoeuvres {
        if !keys.contains(&(m.search.as_str(), m.unit.as_str())) {
            keys.push((m.search.as_str(), m.unit.as_str()));
        }
    }
    for (search, unit) in keys {
        let group: Vec<(usize, &ManoeuvreEnvelope)> = file
            .manoeuvres
            .iter()
            .enumerate()
            .filter(|(_, m)| m.search == search && m.unit == unit)
            .collect();
        match diagram(search, unit, &group) {
            Ok(f) => diagrams.push(f),
            Err(e) => notes.push(e),
        }
    }
    let rows = file
        .manoeuvres
        .iter()
        .flat_map(|m| m.speeds.iter().map(move |s| row(m, s)))
        .collect();
    let summary = format!(
        "{} run{} against grids of {} at the resolution ({} %)",
        file.runs,
        if file.runs == 1 { "" } else { "s" },
        file.grid_runs,
        people(100.0 * file.runs as f64 / file.grid_runs.max(1) as f64)
    );
    EnvelopeView {
        summary,
        diagrams,
        rows,
        notes,
    }
}

fn with_unit(x: f64, unit: &str) -> String {
    if unit.is_empty() {
        people(x)
    } else {
        format!("{} {unit}", people(x))
    }
}

fn row(m: &ManoeuvreEnvelope, s: &SpeedEnvelope) -> EnvelopeRow {
    let bands = if s.bands.is_empty() {
        match &s.all_unsafe {
            Some(why) => format!("none ({why})"),
            None => "none".into(),
        }
    } else {
        s.bands
            .iter()
            .map(|b| format!("{} .. {}", people(b.from), with_unit(b.to, &m.unit)))
            .collect::<Vec<_>>()
            .join(", ")
    };
    EnvelopeRow {
        manoeuvre: m.name.clone(),
        search: axis_label(&m.search, &m.unit),
        speed: people(s.speed_kn),
        bands,
        boundaries: s
            .boundaries
            .iter()
            .map(|b| {
                format!(
                    "safe {} / unsafe {}: {}",
                    with_unit(b.safe, &m.unit),
                    with_unit(b.unsafe_, &m.unit),
                    b.failed
                )
            })
            .collect(),
        runs: s.runs,
        grid_runs: s.grid_runs,
        ratio: people(100.0 * s.run_ratio),
    }
}

fn axis_label(search: &str, unit: &str) -> String {
    if unit.is_empty() {
        search.to_string()
    } else {
        format!("{search} [{unit}]")
    }
}

/// The diagram of the manoeuvres `group` (with their index, for the colour), which all search
/// `search` in `unit`.
fn diagram(
    search: &str,
    unit: &str,
    group: &[(usize, &ManoeuvreEnvelope)],
) -> Result<Figure, String> {
    let name = quantity(search);
    let title = format!("Safe operating envelope: {search} ({name})");
    let mut chart = LineChart::new(title, "speed [kn]", axis_label(&name, unit));
    // A depth grows downwards, as on every depth plot of the report.
    chart.invert_y = unit == "m" && search.contains("depth");
    chart.legend = LegendPosition::Auto;
    let all_speeds: Vec<f64> = group
        .iter()
        .flat_map(|(_, m)| m.speeds.iter().map(|s| s.speed_kn))
        .collect();
    let half = strip_half_width(&all_speeds);
    let mut limits: Vec<(String, Vec<String>, f64)> = Vec::new();
    // Several casualties over the same speeds, one band each: the boat's operating envelope is
    // where all of them are safe. It alone is shaded; each casualty draws its boundaries.
    let overall = combined(group);
    if let Some(points) = &overall {
        chart.areas.push(Area {
            points: points.clone(),
            colour: group.len(),
        });
    }
    for (colour, m) in group {
        let mut speeds: Vec<&SpeedEnvelope> = m.speeds.iter().collect();
        speeds.sort_by(|a, b| a.speed_kn.total_cmp(&b.speed_kn));
        let bands = speeds.iter().map(|s| s.bands.len()).max().unwrap_or(0);
        for b in 0..bands {
            let edge = |pick: fn(&Band) -> f64| {
                speeds
                    .iter()
                    .map(|s| (s.speed_kn, s.bands.get(b).map_or(f64::NAN, pick)))
                    .collect::<Vec<_>>()
            };
            let (lower, upper) = (edge(|x| x.from), edge(|x| x.to));
            let whole = speeds.len() >= 2 && speeds.iter().all(|s| s.bands.len() == bands);
            let boundary = |points: &[(f64, f64)]| found(points, m.range, whole, half);
            if overall.is_some() {
                // the combined envelope is shaded instead
            } else if whole {
                let mut points = lower.clone();
                points.extend(upper.iter().rev());
                chart.areas.push(Area {
                    points,
                    colour: *colour,
                });
            } else {
                for ((x, lo), (_, hi)) in lower.iter().zip(&upper) {
                    if lo.is_finite() && hi.is_finite() {
                        chart.areas.push(Area {
                            points: vec![
                                (x - half, *lo),
                                (x + half, *lo),
                                (x + half, *hi),
                                (x - half, *hi),
                            ],
                            colour: *colour,
                        });
                    }
                }
            }
            let name = if b == 0 {
                m.name.clone()
            } else {
                String::new()
            };
            chart
                .series
                .push(Series::new(name, boundary(&upper)).with_colour(*colour));
            chart
                .series
                .push(Series::new("", boundary(&lower)).with_colour(*colour));
        }
        for s in &speeds {
            for l in &s.limits {
                // one line per limit value, naming the requirements that set it
                match limits
                    .iter_mut()
                    .find(|(t, _, v)| *t == l.limit && *v == l.value)
                {
                    Some((_, ids, _)) if !ids.contains(&l.id) => ids.push(l.id.clone()),
                    Some(_) => {}
                    None => limits.push((l.limit.clone(), vec![l.id.clone()], l.value)),
                }
            }
        }
    }
    for (limit, ids, value) in limits.into_iter().take(MAX_LIMITS) {
        let named = if ids.len() > 2 {
            format!("{}, {} and {} more", ids[0], ids[1], ids.len() - 2)
        } else {
            ids.join(", ")
        };
        chart
            .y_limits
            .push(LimitLine::new(value, format!("{limit} ({named})")));
    }
    let names: Vec<&str> = group.iter().map(|(_, m)| m.name.as_str()).collect();
    let range = group
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |r, (_, m)| {
            (r.0.min(m.range[0]), r.1.max(m.range[1]))
        });
    let caption = format!(
        "Safe band of the {name} ({search}) against speed for {}: {}; each manoeuvre's boundaries in its colour, the last safe value found on either side of its band (none where the band reaches an end of the searched range, {} .. {}); limits in {} drawn as red dashed lines.",
        names.join(", "),
        if overall.is_some() {
            "shaded where every one of them is safe (the combined envelope)"
        } else {
            "shaded"
        },
        with_unit(range.0, ""),
        with_unit(range.1, unit),
        if unit.is_empty() {
            "the key's unit"
        } else {
            unit
        }
    );
    render(&chart, SWEEP_H, caption)
}

/// What a searched key is, in words: `depth_m` is the start depth, `events.crew.delay_s` the
/// delay of the event `crew`; another key is named by its path without its unit suffix.
fn quantity(search: &str) -> String {
    let (base, _) = split_unit(search);
    let parts: Vec<&str> = base.split('.').collect();
    match parts.as_slice() {
        ["depth"] => "start depth".into(),
        ["events", event, "delay"] => format!("delay of {event}"),
        ["events", event, "at"] => format!("time of {event}"),
        _ => base.replace(['.', '_'], " "),
    }
}

/// The boundary line of one band edge `points` (speed, value): its values at the searched
/// `range`'s ends left out (the band reaches the end there: no boundary was found); over the
/// speeds when every speed has the band (`whole`), else a short line across each speed's
/// strip of half width `half` [kn].
fn found(points: &[(f64, f64)], range: [f64; 2], whole: bool, half: f64) -> Vec<(f64, f64)> {
    let at_end = |v: f64| v == range[0] || v == range[1];
    let kept = points
        .iter()
        .map(|&(x, v)| (x, if at_end(v) { f64::NAN } else { v }));
    if whole {
        kept.collect()
    } else {
        kept.filter(|(_, v)| v.is_finite())
            .flat_map(|(x, v)| [(x - half, v), (x + half, v), (f64::NAN, f64::NAN)])
            .collect()
    }
}

/// The outline of the combined envelope of `group`: at each speed, from the deepest lower to
/// the shallowest upper boundary of its casualties, when there are two or more, all at the same
/// two or more speeds with one band each, and the bands overlap at every speed.
fn combined(group: &[(usize, &ManoeuvreEnvelope)]) -> Option<Vec<(f64, f64)>> {
    if group.len() < 2 {
        return None;
    }
    fn sorted(m: &ManoeuvreEnvelope) -> Vec<&SpeedEnvelope> {
        let mut v: Vec<&SpeedEnvelope> = m.speeds.iter().collect();
        v.sort_by(|a, b| a.speed_kn.total_cmp(&b.speed_kn));
        v
    }
    let first = sorted(group[0].1);
    if first.len() < 2 {
        return None;
    }
    let mut lower = Vec::with_capacity(first.len());
    let mut upper = Vec::with_capacity(first.len());
    for (k, s0) in first.iter().enumerate() {
        let (mut lo, mut hi) = (f64::NEG_INFINITY, f64::INFINITY);
        for (_, m) in group {
            let speeds = sorted(m);
            let s = speeds.get(k).filter(|s| s.speed_kn == s0.speed_kn)?;
            let [band] = s.bands.as_slice() else {
                return None;
            };
            lo = lo.max(band.from);
            hi = hi.min(band.to);
        }
        if lo > hi {
            return None;
        }
        lower.push((s0.speed_kn, lo));
        upper.push((s0.speed_kn, hi));
    }
    lower.extend(upper.into_iter().rev());
    Some(lower)
}

/// Half the width of a per-speed strip [kn]: a third of the closest speed spacing, 0.3 kn for
/// one speed.
fn strip_half_width(speeds: &[f64]) -> f64 {
    let mut s: Vec<f64> = speeds.to_vec();
    s.sort_by(f64::total_cmp);
    s.dedup();
    s.windows(2)
        .map(|w| w[1] - w[0])
        .fold(f64::INFINITY, f64::min)
        .min(0.9)
        / 3.0
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::campaign::envelope::file::LimitMark;
    use crate::campaign::envelope::search::Boundary;

    /// A casualty's start-depth envelope over 10-310 m with the searches `speeds`.
    fn depth_envelope(name: &str, speeds: Vec<SpeedEnvelope>) -> ManoeuvreEnvelope {
        ManoeuvreEnvelope {
            name: name.into(),
            kind: "casualty".into(),
            search: "depth_m".into(),
            unit: "m".into(),
            range: [10.0, 310.0],
            resolution: 2.0,
            coarse: 8,
            speeds,
        }
    }

    fn speed(search: usize, speed_kn: f64, from: f64, to: f64) -> SpeedEnvelope {
        SpeedEnvelope {
            search,
            speed_kn,
            bands: vec![Band { from, to }],
            boundaries: vec![Boundary {
                safe: to,
                unsafe_: to + 1.0,
                failed: "REQ-DEEP: value 300.2 m, limit <= 300 m".into(),
            }],
            runs: 12,
            grid_runs: 100,
            run_ratio: 0.12,
            all_unsafe: None,
            limits: vec![LimitMark {
                id: "REQ-DEEP".into(),
                metric: "max_depth_m".into(),
                limit: "<= 300 m".into(),
                value: 300.0,
            }],
        }
    }

    #[test]
    fn two_casualties_overlay_on_one_depth_diagram_with_the_limit() {
        let m = |name: &str, first: usize| {
            depth_envelope(
                name,
                vec![
                    speed(first, 4.0, 30.0, 290.0),
                    speed(first + 1, 8.0, 30.0, 250.0),
                ],
            )
        };
        let file = EnvelopeFile {
            subsim_version: "0".into(),
            campaign: "c".into(),
            campaign_sha256: String::new(),
            vessel: "v".into(),
            vessel_sha256: String::new(),
            shard: None,
            total_searches: 4,
            runs: 48,
            grid_runs: 400,
            manoeuvres: vec![m("jam", 0), m("flood", 2)],
        };
        let v = view(&file);
        assert_eq!(v.diagrams.len(), 1, "{:?}", v.notes);
        assert_eq!(v.rows.len(), 4);
        assert_eq!(v.rows[0].bands, "30 .. 290 m");
        assert!(v.rows[0].boundaries[0].starts_with("safe 290 m / unsafe 291 m: REQ-DEEP"));
        let svg = &v.diagrams[0].svg;
        assert_eq!(
            svg.matches("<polygon").count(),
            1,
            "the combined envelope alone is shaded"
        );
        assert!(svg.contains("REQ-DEEP"), "the limit is drawn");
        assert!(v.summary.starts_with("48 runs against grids of 400"));
    }

    #[test]
    fn the_combined_envelope_is_where_every_casualty_is_safe() {
        let m = |name: &str, bands: [(f64, f64); 2]| {
            depth_envelope(
                name,
                vec![
                    speed(0, 8.0, bands[1].0, bands[1].1),
                    speed(1, 4.0, bands[0].0, bands[0].1),
                ],
            )
        };
        let dive = m("dive", [(20.0, 290.0), (20.0, 230.0)]);
        let rise = m("rise", [(20.0, 300.0), (90.0, 300.0)]);
        let outline = combined(&[(0, &dive), (1, &rise)]).unwrap();
        assert_eq!(
            outline,
            vec![(4.0, 20.0), (8.0, 90.0), (8.0, 230.0), (4.0, 290.0)]
        );
        // no overlap at a speed: nothing is safe there, no combined band is drawn
        let deep = m("deep", [(250.0, 300.0), (250.0, 300.0)]);
        assert!(combined(&[(0, &dive), (1, &deep)]).is_none());
        // one casualty alone is its own band
        assert!(combined(&[(0, &dive)]).is_none());
    }

    #[test]
    fn boundaries_are_drawn_where_they_were_found_and_the_axis_names_the_quantity() {
        // A band from the range's shallow end: only its deep side is a boundary.
        let whole = found(&[(4.0, 10.0), (8.0, 10.0)], [10.0, 310.0], true, 0.3);
        assert!(whole.iter().all(|p| p.1.is_nan()), "{whole:?}");
        let deep = found(&[(4.0, 290.0), (8.0, 250.0)], [10.0, 310.0], true, 0.3);
        assert_eq!(deep, vec![(4.0, 290.0), (8.0, 250.0)]);
        // One speed: a line across its strip, not a dot.
        let one = found(&[(6.0, 53.0)], [0.0, 120.0], false, 0.3);
        assert_eq!(one.len(), 3);
        assert!((one[0].0 - 5.7).abs() < 1e-12 && (one[1].0 - 6.3).abs() < 1e-12);
        assert_eq!((one[0].1, one[1].1), (53.0, 53.0));
        assert!(one[2].0.is_nan(), "a break after each strip");
        assert_eq!(quantity("depth_m"), "start depth");
        assert_eq!(quantity("events.crew.delay_s"), "delay of crew");
        assert_eq!(
            quantity("events.flood.hole_area_m2"),
            "events flood hole area m2"
        );

        let file = EnvelopeFile {
            subsim_version: "0".into(),
            campaign: "c".into(),
            campaign_sha256: String::new(),
            vessel: "v".into(),
            vessel_sha256: String::new(),
            shard: None,
            total_searches: 2,
            runs: 24,
            grid_runs: 200,
            manoeuvres: vec![depth_envelope(
                "jam",
                vec![speed(0, 4.0, 10.0, 290.0), speed(1, 8.0, 10.0, 250.0)],
            )],
        };
        let v = view(&file);
        let svg = &v.diagrams[0].svg;
        assert!(svg.contains("start depth [m]"), "the y axis");
        assert!(svg.contains("Safe operating envelope: depth_m (start depth)"));
        let curves = svg
            .lines()
            .filter(|l| l.starts_with("<polyline") && l.contains("class=\"series\""))
            .count();
        assert_eq!(curves, 1, "the deep boundary only: the band reaches 10 m");
    }
}
