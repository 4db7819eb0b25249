//! The parameters of one manoeuvre's cases, each distinct value stored once: what the default
//! rule of the plotted cases ([`super::plots::default_plots`]) needs of a sweep of thousands
//! of cases, in a few bytes per case instead of a map of every parameter per case.

use serde_json::{Map, Value};

/// Marks a key a case does not have.
const ABSENT: u32 = u32::MAX;

/// Case parameters as value numbers, per key.
#[derive(Debug, Clone, Default)]
pub struct ParamTable {
    /// The keys, in order of first appearance.
    keys: Vec<String>,
    /// Per key, its distinct values, in order of first appearance.
    values: Vec<Vec<Value>>,
    /// Per case, per key (as far as the keys known when it was added), its value's number.
    cases: Vec<Vec<u32>>,
}

impl ParamTable {
    /// Adds the parameters of the next case.
    pub fn push(&mut self, params: &Map<String, Value>) {
        let mut row = vec![ABSENT; self.keys.len()];
        for (k, v) in params {
            let key = match self.keys.iter().position(|x| x == k) {
                Some(at) => at,
                None => {
                    self.keys.push(k.clone());
                    self.values.push(Vec::new());
                    row.push(ABSENT);
                    self.keys.len() - 1
                }
            };
            let values = &mut self.values[key];
            let number = match values.iter().position(|x| x == v) {
                Some(at) => at,
                None => {
                    values.push(v.clone());
                    values.len() - 1
                }
            };
            row[key] = number as u32;
        }
        self.cases.push(row);
    }

    /// Cases added.
    pub fn len(&self) -> usize {
        self.cases.len()
    }

    /// Whether no case was added.
    pub fn is_empty(&self) -> bool {
        self.cases.is_empty()
    }

    /// The value of parameter `key` of case `case`, if it has one.
    pub fn get(&self, case: usize, key: &str) -> Option<&Value> {
        let k = self.keys.iter().position(|x| x == key)?;
        let number = self.number(case, k);
        (number != ABSENT).then(|| &self.values[k][number as usize])
    }

    fn number(&self, case: usize, key: usize) -> u32 {
        self.cases[case].get(key).copied().unwrap_or(ABSENT)
    }

    /// The keys some case has with another value than the first case (or that only some
    /// cases have), in the report's order ([`super::plots::order_keys`]): the same as
    /// [`super::plots::varying_keys`] of the parameter maps.
    pub fn varying_keys(&self) -> Vec<String> {
        let mut keys: Vec<String> = (0..self.keys.len())
            .filter(|&k| {
                let first = self.cases.first().map_or(ABSENT, |_| self.number(0, k));
                (1..self.cases.len()).any(|c| self.number(c, k) != first)
            })
            .map(|k| self.keys[k].clone())
            .collect();
        super::plots::order_keys(&mut keys);
        keys
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::campaign::plots::varying_keys;
    use serde_json::json;

    fn map(v: Value) -> Map<String, Value> {
        v.as_object().unwrap().clone()
    }

    #[test]
    fn the_table_answers_as_the_maps_do() {
        let params = [
            map(json!({"speed_kn": 4, "rudder_deg": -35, "depth_m": 100})),
            map(json!({"speed_kn": 4, "rudder_deg": 35, "depth_m": 100})),
            map(json!({"speed_kn": 8.0, "rudder_deg": 35, "depth_m": 100})),
            // An explicit case with a key the others lack, and without one they have.
            map(json!({"speed_kn": 8.0, "rudder_deg": 35, "label": "x"})),
        ];
        let mut table = ParamTable::default();
        for p in &params {
            table.push(p);
        }
        assert_eq!(table.len(), 4);
        let refs: Vec<&Map<String, Value>> = params.iter().collect();
        assert_eq!(table.varying_keys(), varying_keys(&refs));
        assert_eq!(
            table.varying_keys(),
            ["speed_kn", "rudder_deg", "depth_m", "label"]
        );
        for (c, p) in params.iter().enumerate() {
            for k in ["speed_kn", "rudder_deg", "depth_m", "label", "none"] {
                assert_eq!(table.get(c, k), p.get(k), "case {c} key {k}");
            }
        }
        // 4 and 4.0 are different JSON values, kept apart as the maps keep them.
        let mut two = ParamTable::default();
        two.push(&map(json!({"speed_kn": 4})));
        two.push(&map(json!({"speed_kn": 4.0})));
        assert_eq!(two.varying_keys(), ["speed_kn"]);
    }

    #[test]
    fn a_single_case_or_none_varies_in_nothing() {
        let mut table = ParamTable::default();
        assert!(table.is_empty() && table.varying_keys().is_empty());
        table.push(&map(json!({"speed_kn": 4})));
        assert!(table.varying_keys().is_empty());
    }
}
