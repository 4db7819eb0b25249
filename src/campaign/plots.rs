//! Which cases of a manoeuvre the report draws the trace figures of. The campaign alone decides
//! (its `plots:` key, or the default rule on the swept keys when it has none), never the
//! results, so that the same cases are drawn every night and the figures of two runs can be
//! laid side by side. The choice is made at plan time and recorded in results.json
//! (`plotted`); a report of an older results.json applies [`default_plots`] to the recorded
//! parameters, which gives the same cases.
//!
//! The default rule: a manoeuvre of at most [`DEFAULT_PLOTS`] cases plots them all. A larger
//! one plots at most [`DEFAULT_PLOTS`]: the keys whose values differ between its cases are
//! ordered as the report orders them ([`order_keys`]: `speed_kn`, then deflections `*_deg`,
//! then the others by name; the first is the primary key), the values of each are sorted
//! (numbers by value, other values by their text), and the case nearest to each of these
//! targets is taken, skipping one already taken:
//!
//! 1. every key at its lowest value,
//! 2. every key at its highest value,
//! 3. every key at its middle value (the lower middle of an even count),
//! 4. the primary key at its highest value, the others at their lowest,
//! 5. the primary key at its lowest value, the others at their highest.
//!
//! "Nearest" counts, over the keys, how many places in the sorted values a case is from the
//! target; of equally near cases the first in case order is taken.

use std::cmp::Ordering;

use serde::{Deserialize, Serialize};
use serde_json::{Map, Value};
use serde_saphyr::{Location, Spanned};

use super::spec::{PlotPick, PlotsSpec};
use crate::yaml::nearest;

/// Most cases the default rule plots per manoeuvre.
pub const DEFAULT_PLOTS: usize = 4;

/// What chose a manoeuvre's plotted cases.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum ChosenBy {
    /// The manoeuvre's `plots:` key.
    Plots,
    /// The default rule ([`default_plots`]).
    Default,
}

/// A manoeuvre's plotted cases: their ids in case order, and what chose them.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Plotted {
    pub chosen_by: ChosenBy,
    pub cases: Vec<String>,
}

/// One problem of a `plots:` key: (position, YAML path, message).
pub type PlotProblem = (Location, String, String);

/// One case as `plots:` sees it: its id and the keys that distinguish it (sweep and explicit
/// case keys, in the order they name the case).
pub struct PlotCase {
    pub id: String,
    pub keys: Vec<(String, Value)>,
}

/// Orders parameter keys as the report names them: `speed_kn` first, then deflections
/// (`*_deg`), then the others, each group by name.
pub fn order_keys(keys: &mut [String]) {
    let rank = |k: &str| match k {
        "speed_kn" => 0,
        k if k.ends_with("_deg") => 1,
        _ => 2,
    };
    keys.sort_by(|a, b| rank(a).cmp(&rank(b)).then(a.cmp(b)));
}

/// The keys whose values differ between the cases `params` (a key only some cases have
/// counts), in [`order_keys`] order: what the default rule varies.
pub fn varying_keys(params: &[&Map<String, Value>]) -> Vec<String> {
    let Some(first) = params.first() else {
        return Vec::new();
    };
    let mut keys: Vec<String> = Vec::new();
    for p in &params[1..] {
        let differ = first
            .iter()
            .filter(|(k, v)| p.get(*k) != Some(*v))
            .map(|(k, _)| k)
            .chain(p.keys().filter(|k| !first.contains_key(*k)));
        for k in differ {
            if !keys.contains(k) {
                keys.push(k.clone());
            }
        }
    }
    order_keys(&mut keys);
    keys
}

/// Orders two parameter values: numbers by value, before any other value, which is ordered by
/// its JSON text.
pub fn cmp_values(a: &Value, b: &Value) -> Ordering {
    match (a.as_f64(), b.as_f64()) {
        (Some(x), Some(y)) => x.total_cmp(&y),
        (Some(_), None) => Ordering::Less,
        (None, Some(_)) => Ordering::Greater,
        _ => a.to_string().cmp(&b.to_string()),
    }
}

/// Whether two parameter values are the same (`12` and `12.0` are).
fn same_value(a: &Value, b: &Value) -> bool {
    match (a.as_f64(), b.as_f64()) {
        (Some(x), Some(y)) => x == y,
        _ => a == b,
    }
}

/// The default rule (module documentation): the positions, in case order, of at most `max` of
/// `n` cases, from the values `value(case, key)` of the varying `keys` (primary key first;
/// `None`: the case has no such key). Depends on the parameters only.
pub fn default_plots<'v>(
    n: usize,
    keys: &[String],
    value: &dyn Fn(usize, &str) -> Option<&'v Value>,
    max: usize,
) -> Vec<usize> {
    if n <= max {
        return (0..n).collect();
    }
    let null = Value::Null;
    // Per key, the sorted distinct values, and each case's place among them.
    let ranks: Vec<(usize, Vec<usize>)> = keys
        .iter()
        .map(|k| {
            let mut values: Vec<&Value> = (0..n).map(|c| value(c, k).unwrap_or(&null)).collect();
            values.sort_by(|a, b| cmp_values(a, b));
            values.dedup_by(|a, b| same_value(a, b));
            let place = (0..n)
                .map(|c| {
                    let v = value(c, k).unwrap_or(&null);
                    values
                        .binary_search_by(|x| cmp_values(x, v))
                        .unwrap_or_else(|at| at)
                })
                .collect();
            (values.len(), place)
        })
        .collect();
    let target = |primary: fn(usize) -> usize, others: fn(usize) -> usize| -> Vec<usize> {
        ranks
            .iter()
            .enumerate()
            .map(|(j, (m, _))| if j == 0 { primary(*m) } else { others(*m) })
            .collect()
    };
    let low = |_: usize| 0;
    let high = |m: usize| m - 1;
    let middle = |m: usize| (m - 1) / 2;
    let targets = [
        target(low, low),
        target(high, high),
        target(middle, middle),
        target(high, low),
        target(low, high),
    ];
    let mut picked: Vec<usize> = Vec::with_capacity(max);
    for t in &targets {
        if picked.len() == max {
            break;
        }
        let distance = |c: usize| -> usize {
            ranks
                .iter()
                .zip(t)
                .map(|((_, place), want)| place[c].abs_diff(*want))
                .sum()
        };
        let nearest = (0..n).min_by_key(|&c| (distance(c), c));
        if let Some(c) = nearest
            && !picked.contains(&c)
        {
            picked.push(c);
        }
    }
    picked.sort_unstable();
    picked
}

/// The positions, in case order, of the cases `plots` selects among `cases` (the manoeuvre's
/// cases in order), or every problem of it; `at` is the manoeuvre's YAML path.
pub fn chosen(
    at: &str,
    plots: &Spanned<PlotsSpec>,
    cases: &[PlotCase],
) -> Result<Vec<usize>, Vec<PlotProblem>> {
    let picks = match &plots.value {
        PlotsSpec::All => return Ok((0..cases.len()).collect()),
        PlotsSpec::None => return Ok(Vec::new()),
        PlotsSpec::Picks(picks) => picks,
    };
    let mut swept: Vec<&str> = Vec::new();
    for c in cases {
        for (k, _) in &c.keys {
            if !swept.contains(&k.as_str()) {
                swept.push(k);
            }
        }
    }
    let mut problems = Vec::new();
    let mut selected = vec![false; cases.len()];
    for (i, pick) in picks.iter().enumerate() {
        let path = format!("{at}.plots[{i}]");
        match &pick.value {
            PlotPick::Id(id) => match cases.iter().position(|c| &c.id == id) {
                Some(c) => selected[c] = true,
                None => {
                    let ids: Vec<&str> = cases.iter().map(|c| c.id.as_str()).collect();
                    let hint = nearest(id, &ids)
                        .map(|s| format!("; did you mean `{s}`?"))
                        .unwrap_or_default();
                    problems.push((
                        pick.referenced,
                        path,
                        format!("no case of this manoeuvre has the id `{id}`{hint}"),
                    ));
                }
            },
            PlotPick::Keys(keys) => {
                if keys.0.is_empty() {
                    problems.push((
                        pick.referenced,
                        path,
                        "expected at least one swept key and its value (`plots: all` plots every case)".into(),
                    ));
                    continue;
                }
                let before = problems.len();
                for (k, v) in &keys.0 {
                    check_key(&mut problems, &path, (k, v), &swept, cases);
                }
                if problems.len() > before {
                    continue;
                }
                let matching = |c: &PlotCase| {
                    keys.0.iter().all(|(k, v)| {
                        c.keys
                            .iter()
                            .any(|(ck, cv)| ck == k && same_value(cv, &v.value))
                    })
                };
                let mut any = false;
                for (c, case) in cases.iter().enumerate() {
                    if matching(case) {
                        selected[c] = true;
                        any = true;
                    }
                }
                if !any {
                    let wanted: Vec<String> = keys
                        .0
                        .iter()
                        .map(|(k, v)| format!("{k} = {}", text(&v.value)))
                        .collect();
                    problems.push((
                        pick.referenced,
                        path,
                        format!("no case has {}", wanted.join(" and ")),
                    ));
                }
            }
        }
    }
    if problems.is_empty() {
        Ok((0..cases.len()).filter(|&c| selected[c]).collect())
    } else {
        Err(problems)
    }
}

/// Checks one `key: value` of a pick: the key is swept and the value is one of its values.
fn check_key(
    problems: &mut Vec<PlotProblem>,
    path: &str,
    (k, v): (&String, &Spanned<Value>),
    swept: &[&str],
    cases: &[PlotCase],
) {
    let path = format!("{path}.{k}");
    if !swept.contains(&k.as_str()) {
        let message = if swept.is_empty() {
            format!(
                "`{k}` is not swept: this manoeuvre sweeps no key (write `plots: all`, `plots: none` or its case id)"
            )
        } else {
            let hint = nearest(k, swept)
                .map(|s| format!("; did you mean `{s}`?"))
                .unwrap_or_default();
            format!(
                "`{k}` is not swept in this manoeuvre{hint} (swept keys: {})",
                swept.join(", ")
            )
        };
        problems.push((v.referenced, path, message));
        return;
    }
    let mut values: Vec<&Value> = Vec::new();
    for c in cases {
        for (ck, cv) in &c.keys {
            if ck == k && !values.iter().any(|x| same_value(x, cv)) {
                values.push(cv);
            }
        }
    }
    if !values.iter().any(|x| same_value(x, &v.value)) {
        let listed: Vec<String> = values.iter().map(|x| text(x)).collect();
        problems.push((
            v.referenced,
            path,
            format!(
                "`{}` is not a value of `{k}` in this manoeuvre (values: {})",
                text(&v.value),
                listed.join(", ")
            ),
        ));
    }
}

/// A value as the campaign writes it (a string without quotes).
fn text(v: &Value) -> String {
    match v {
        Value::String(s) => s.clone(),
        other => other.to_string(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use serde_json::json;

    /// The params of a sweep, first key slowest.
    fn sweep(keys: &[(&str, &[f64])]) -> Vec<Map<String, Value>> {
        let mut out = vec![Map::new()];
        for (k, values) in keys {
            out = out
                .into_iter()
                .flat_map(|m| {
                    values.iter().map(move |v| {
                        let mut m = m.clone();
                        m.insert(k.to_string(), json!(v));
                        m
                    })
                })
                .collect();
        }
        for m in &mut out {
            m.insert("depth_m".into(), json!(150));
        }
        out
    }

    fn rule(params: &[Map<String, Value>]) -> Vec<usize> {
        let refs: Vec<&Map<String, Value>> = params.iter().collect();
        let keys = varying_keys(&refs);
        default_plots(params.len(), &keys, &|c, k| params[c].get(k), DEFAULT_PLOTS)
    }

    fn labels(params: &[Map<String, Value>], picked: &[usize]) -> Vec<String> {
        picked
            .iter()
            .map(|&c| {
                let p = &params[c];
                format!("{}/{}", p["speed_kn"], p["rudder_deg"])
            })
            .collect()
    }

    #[test]
    fn the_default_rule_takes_the_corners_and_the_middle_of_the_sweep() {
        let params = sweep(&[
            ("rudder_deg", &[-35.0, -20.0, -10.0, 10.0, 20.0, 35.0]),
            ("speed_kn", &[4.0, 8.0, 12.0, 16.0]),
        ]);
        let picked = rule(&params);
        // speed is the primary key although the rudder is swept first
        assert_eq!(
            labels(&params, &picked),
            ["4.0/-35.0", "16.0/-35.0", "8.0/-10.0", "16.0/35.0"]
        );
        // the same cases in another order of the sweep keys
        let swapped = sweep(&[
            ("speed_kn", &[4.0, 8.0, 12.0, 16.0]),
            ("rudder_deg", &[-35.0, -20.0, -10.0, 10.0, 20.0, 35.0]),
        ]);
        let mut a = labels(&params, &picked);
        let mut b = labels(&swapped, &rule(&swapped));
        a.sort();
        b.sort();
        assert_eq!(a, b);
    }

    #[test]
    fn a_small_manoeuvre_plots_every_case_and_one_key_its_ends_and_middle() {
        let params = sweep(&[("speed_kn", &[4.0, 8.0, 12.0])]);
        assert_eq!(rule(&params), [0, 1, 2]);
        let params = sweep(&[("speed_kn", &[16.0, 4.0, 6.0, 8.0, 10.0, 12.0, 14.0])]);
        // lowest (4), highest (16), middle of 7 values (10); targets 4 and 5 repeat them
        let speeds: Vec<f64> = rule(&params)
            .iter()
            .map(|&c| params[c]["speed_kn"].as_f64().unwrap())
            .collect();
        assert_eq!(speeds, [16.0, 4.0, 10.0]);
        // nothing varies: the first case
        let same: Vec<Map<String, Value>> = (0..6).map(|_| sweep(&[]).remove(0)).collect();
        assert_eq!(rule(&same), [0]);
    }

    #[test]
    fn explicit_cases_off_the_grid_take_the_nearest() {
        let params: Vec<Map<String, Value>> = [(4, 10), (8, 20), (12, 30), (16, 20), (6, 35)]
            .iter()
            .map(|(s, r)| {
                let mut m = Map::new();
                m.insert("speed_kn".into(), json!(s));
                m.insert("rudder_deg".into(), json!(r));
                m
            })
            .collect();
        // ranks (speed of 4, 6, 8, 12, 16; rudder of 10, 20, 30, 35): all low (0, 0) is case 0;
        // all high (4, 3) is no case: (12, 30) and (16, 20) are both 2 places away, the first
        // in case order wins; the middle (2, 1) is (8, 20); (4, 0) is nearest (16, 20)
        let picked = rule(&params);
        assert_eq!(picked, [0, 1, 2, 3]);
        // the rule is a function of the parameters: called again, the same
        assert_eq!(rule(&params), picked);
    }

    fn plots(yaml: &str) -> Spanned<PlotsSpec> {
        serde_saphyr::from_str::<Spanned<PlotsSpec>>(yaml).unwrap()
    }

    fn cases() -> Vec<PlotCase> {
        let mut out = Vec::new();
        for s in [4, 8, 12] {
            for r in [-35, 35] {
                out.push(PlotCase {
                    id: format!("turn-speed_kn={s}-rudder_deg={r}"),
                    keys: vec![
                        ("speed_kn".into(), json!(s)),
                        ("rudder_deg".into(), json!(r)),
                    ],
                });
            }
        }
        out
    }

    #[test]
    fn plots_select_by_id_and_by_swept_values() {
        let c = cases();
        assert_eq!(chosen("m", &plots("all"), &c).unwrap(), [0, 1, 2, 3, 4, 5]);
        assert!(chosen("m", &plots("none"), &c).unwrap().is_empty());
        assert!(chosen("m", &plots("[]"), &c).unwrap().is_empty());
        let picked = chosen(
            "m",
            &plots(
                "[{speed_kn: 12.0}, turn-speed_kn=4-rudder_deg=35, {speed_kn: 8, rudder_deg: -35}]",
            ),
            &c,
        )
        .unwrap();
        assert_eq!(picked, [1, 2, 4, 5]);
    }

    #[test]
    fn every_bad_pick_is_named_at_its_value() {
        let c = cases();
        let text = "[{speed_kn: 13}, {depht_m: 100}, turn-speed_kn=4-rudder_deg=36, {}]";
        let problems = chosen("manoeuvres[0]", &plots(text), &c).unwrap_err();
        let found: Vec<(u64, u64, &str, &str)> = problems
            .iter()
            .map(|(l, p, m)| (l.line(), l.column(), p.as_str(), m.as_str()))
            .collect();
        assert_eq!(found.len(), 4, "{found:?}");
        assert_eq!(
            found[0],
            (
                1,
                13,
                "manoeuvres[0].plots[0].speed_kn",
                "`13` is not a value of `speed_kn` in this manoeuvre (values: 4, 8, 12)"
            )
        );
        assert_eq!((found[1].0, found[1].1), (1, 28));
        assert_eq!(found[1].2, "manoeuvres[0].plots[1].depht_m");
        assert!(
            found[1].3.starts_with(
                "`depht_m` is not swept in this manoeuvre (swept keys: speed_kn, rudder_deg)"
            ),
            "{}",
            found[1].3
        );
        assert_eq!(found[2].2, "manoeuvres[0].plots[2]");
        assert!(
            found[2]
                .3
                .contains("did you mean `turn-speed_kn=4-rudder_deg=35`?"),
            "{}",
            found[2].3
        );
        assert!(found[3].3.starts_with("expected at least one swept key"));
    }

    #[test]
    fn a_combination_no_case_has_is_named() {
        let mut c = cases();
        c.remove(0); // no 4 kn, -35 deg case (explicit cases need not be a grid)
        let problems = chosen("m", &plots("[{speed_kn: 4, rudder_deg: -35}]"), &c).unwrap_err();
        assert_eq!(
            problems[0].2,
            "no case has speed_kn = 4 and rudder_deg = -35"
        );
        assert!(
            serde_saphyr::from_str::<Spanned<PlotsSpec>>("some")
                .unwrap_err()
                .to_string()
                .contains("expected `all`, `none` or a list")
        );
    }
}
