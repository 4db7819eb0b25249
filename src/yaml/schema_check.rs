//! Checks a YAML tree ([`super::tree`]) against a JSON Schema and reports every problem, each
//! with its YAML path (`manoeuvres[1].with.speed_kn`) and the position of the offending key or
//! value, in the product's words.
//!
//! serde stops at the first error of a file; the campaign loader runs this check when serde
//! fails, so that a file with three problems reports three. It understands the part of JSON
//! Schema (draft 2020-12) that the campaign schema uses: `type`, `const`, `enum`, `properties`,
//! `required`, `additionalProperties` (false or a schema), `minProperties`, `items`,
//! `prefixItems`, `minItems`, `maxItems`, `minimum`, `maximum`, `exclusiveMinimum`,
//! `exclusiveMaximum`, `oneOf`, `allOf`, `if`/`then`/`else` and local `$ref`s. `pattern` is not
//! checked (the campaign's own checks report names and ids with their rules). Keywords it does
//! not know are annotations to it (`description`, `default`, `title`).
//!
//! `oneOf`: a value that matches one alternative passes. Otherwise, when no alternative accepts
//! the value's kind (text where a number or a mapping is expected), the problem is "expected A or
//! B"; when some do, the problems of the one with the fewest are reported.

use serde_json::Value;

use super::nearest;
use super::tree::{Node, Pos, SpannedNode, pos};

/// One problem: where, the YAML path of the key or value, and what is wrong.
#[derive(Debug, Clone, PartialEq, Eq, PartialOrd, Ord)]
pub struct SchemaProblem {
    pub pos: Pos,
    pub path: String,
    pub message: String,
}

/// Every problem of `root` against `schema`, in file order.
pub fn check(root: &SpannedNode, schema: &Value) -> Vec<SchemaProblem> {
    let mut c = Checker {
        root: schema,
        out: Vec::new(),
        depth: 0,
    };
    c.node(root, schema, "");
    c.out.sort();
    c.out.dedup();
    c.out
}

/// Deepest schema nesting followed (`$ref` chains included); a schema deeper than this is a bug
/// of the schema, not of the file, and is not followed further.
const MAX_DEPTH: usize = 64;

struct Checker<'s> {
    root: &'s Value,
    out: Vec<SchemaProblem>,
    depth: usize,
}

/// A child path: `a.b`, `a[2]`.
fn key_path(path: &str, key: &str) -> String {
    if path.is_empty() {
        key.to_string()
    } else {
        format!("{path}.{key}")
    }
}

impl<'s> Checker<'s> {
    fn problem(&mut self, at: Pos, path: &str, message: String) {
        self.out.push(SchemaProblem {
            pos: at,
            path: path.to_string(),
            message,
        });
    }

    /// Whether `node` satisfies `schema`, without reporting.
    fn passes(&mut self, node: &SpannedNode, schema: &'s Value, path: &str) -> bool {
        self.problems_of(node, schema, path).is_empty()
    }

    /// The problems `node` has against `schema`, not reported.
    fn problems_of(
        &mut self,
        node: &SpannedNode,
        schema: &'s Value,
        path: &str,
    ) -> Vec<SchemaProblem> {
        let saved = std::mem::take(&mut self.out);
        self.node(node, schema, path);
        std::mem::replace(&mut self.out, saved)
    }

    fn resolve(&self, reference: &str) -> Option<&'s Value> {
        let pointer = reference.strip_prefix('#')?;
        self.root.pointer(pointer)
    }

    fn node(&mut self, node: &SpannedNode, schema: &'s Value, path: &str) {
        let Some(s) = schema.as_object() else {
            return; // `true`/`false` schemas are not used
        };
        if self.depth >= MAX_DEPTH {
            return;
        }
        self.depth += 1;
        if let Some(target) = s
            .get("$ref")
            .and_then(Value::as_str)
            .and_then(|r| self.resolve(r))
        {
            self.node(node, target, path);
        }
        if self.kind_and_value(node, s, path) {
            self.numbers(node, s, path);
            match &node.value {
                Node::Map(entries) => self.mapping(node, entries, s, path),
                Node::Seq(items) => self.list(node, items, s, path),
                _ => {}
            }
        }
        if let Some(all) = s.get("allOf").and_then(Value::as_array) {
            for sub in all {
                self.node(node, sub, path);
            }
        }
        if let Some(cond) = s.get("if") {
            let branch = if self.passes(node, cond, path) {
                s.get("then")
            } else {
                s.get("else")
            };
            if let Some(b) = branch {
                self.node(node, b, path);
            }
        }
        if let Some(alternatives) = s.get("oneOf").and_then(Value::as_array) {
            self.one_of(node, alternatives, path);
        }
        self.depth -= 1;
    }

    /// `type`, `const` and `enum`; false when the value is not of the expected kind (nothing
    /// below it is checked then).
    fn kind_and_value(
        &mut self,
        node: &SpannedNode,
        s: &serde_json::Map<String, Value>,
        path: &str,
    ) -> bool {
        if let Some(t) = s.get("type") {
            let types: Vec<&str> = match t {
                Value::String(one) => vec![one.as_str()],
                Value::Array(many) => many.iter().filter_map(Value::as_str).collect(),
                _ => Vec::new(),
            };
            if !types.is_empty() && !types.iter().any(|t| is_type(&node.value, t)) {
                let words: Vec<&str> = types.iter().map(|t| type_words(t)).collect();
                let message = format!(
                    "expected {}, found {}",
                    words.join(" or "),
                    node.value.describe()
                );
                self.problem(pos(node), path, message);
                return false;
            }
        }
        if let Some(c) = s.get("const")
            && !same(&node.value, c)
        {
            let message = format!("expected {}, found {}", literal(c), node.value.describe());
            self.problem(pos(node), path, message);
            return false;
        }
        if let Some(choices) = s.get("enum").and_then(Value::as_array)
            && !choices.iter().any(|c| same(&node.value, c))
        {
            let words: Vec<String> = choices.iter().map(literal).collect();
            let names: Vec<&str> = choices.iter().filter_map(Value::as_str).collect();
            let hint = match &node.value {
                Node::Str(text) => nearest(text, &names)
                    .map(|n| format!("; did you mean `{n}`?"))
                    .unwrap_or_default(),
                _ => String::new(),
            };
            let message = format!(
                "{} is not one of {}{hint}",
                literal_of(&node.value),
                words.join(", ")
            );
            self.problem(pos(node), path, message);
            return false;
        }
        true
    }

    /// `minimum`, `maximum`, `exclusiveMinimum`, `exclusiveMaximum`.
    fn numbers(&mut self, node: &SpannedNode, s: &serde_json::Map<String, Value>, path: &str) {
        let x = match node.value {
            Node::Int(i) => i as f64,
            Node::Float(x) => x,
            _ => return,
        };
        let bounds = [
            ("minimum", ">="),
            ("exclusiveMinimum", ">"),
            ("maximum", "<="),
            ("exclusiveMaximum", "<"),
        ];
        for (keyword, op) in bounds {
            let Some(b) = s.get(keyword).and_then(Value::as_f64) else {
                continue;
            };
            let ok = match keyword {
                "minimum" => x >= b,
                "exclusiveMinimum" => x > b,
                "maximum" => x <= b,
                _ => x < b,
            };
            if !ok {
                let message = format!("must be {op} {}, found {}", number(b), number(x));
                self.problem(pos(node), path, message);
            }
        }
    }

    fn mapping(
        &mut self,
        node: &SpannedNode,
        entries: &[(SpannedNode, SpannedNode)],
        s: &'s serde_json::Map<String, Value>,
        path: &str,
    ) {
        let properties = s.get("properties").and_then(Value::as_object);
        let additional = s.get("additionalProperties");
        let mut seen: Vec<&str> = Vec::new();
        for (k, v) in entries {
            let Node::Str(key) = &k.value else {
                let message = format!("a key must be text, found {}", k.value.describe());
                self.problem(pos(k), path, message);
                continue;
            };
            let child = key_path(path, key);
            if seen.contains(&key.as_str()) {
                let message = format!("duplicate key `{key}`: a key may appear once in a mapping");
                self.problem(pos(k), &child, message);
                continue;
            }
            seen.push(key);
            if let Some(sub) = properties.and_then(|p| p.get(key.as_str())) {
                self.node(v, sub, &child);
            } else if let Some(extra) = additional {
                if extra == &Value::Bool(false) {
                    let known: Vec<&str> = properties
                        .map(|p| p.keys().map(String::as_str).collect())
                        .unwrap_or_default();
                    let hint = nearest(key, &known)
                        .map(|n| format!("; did you mean `{n}`?"))
                        .unwrap_or_default();
                    let message = if known.is_empty() {
                        format!("unknown key `{key}`{hint}")
                    } else {
                        format!("unknown key `{key}` (keys: {}){hint}", known.join(", "))
                    };
                    self.problem(pos(k), &child, message);
                } else if extra.is_object() {
                    self.node(v, extra, &child);
                }
            }
        }
        if let Some(required) = s.get("required").and_then(Value::as_array) {
            for r in required.iter().filter_map(Value::as_str) {
                if !seen.contains(&r) {
                    let message = format!("missing key `{r}`");
                    self.problem(pos(node), path, message);
                }
            }
        }
        if let Some(min) = s.get("minProperties").and_then(Value::as_u64)
            && (seen.len() as u64) < min
        {
            let message = format!("expected at least {min} key(s), found {}", seen.len());
            self.problem(pos(node), path, message);
        }
    }

    fn list(
        &mut self,
        node: &SpannedNode,
        items: &[SpannedNode],
        s: &'s serde_json::Map<String, Value>,
        path: &str,
    ) {
        let n = items.len() as u64;
        if let Some(min) = s.get("minItems").and_then(Value::as_u64)
            && n < min
        {
            let message = format!("expected at least {min} item(s), found {n}");
            self.problem(pos(node), path, message);
        }
        if let Some(max) = s.get("maxItems").and_then(Value::as_u64)
            && n > max
        {
            let message = format!("expected at most {max} item(s), found {n}");
            self.problem(pos(node), path, message);
        }
        let prefix = s
            .get("prefixItems")
            .and_then(Value::as_array)
            .map_or(&[][..], Vec::as_slice);
        let rest = s.get("items");
        for (i, item) in items.iter().enumerate() {
            let child = format!("{path}[{i}]");
            if let Some(sub) = prefix.get(i).or(rest) {
                self.node(item, sub, &child);
            }
        }
    }

    fn one_of(&mut self, node: &SpannedNode, alternatives: &'s [Value], path: &str) {
        let mut best: Option<Vec<SchemaProblem>> = None;
        for alt in alternatives {
            let problems = self.problems_of(node, alt, path);
            if problems.is_empty() {
                return;
            }
            // An alternative that refused the value's kind or word at the value itself.
            let refused_kind = problems.len() == 1
                && problems[0].pos == pos(node)
                && problems[0].path == path
                && problems[0].message.starts_with("expected ");
            if !refused_kind && best.as_ref().is_none_or(|b| problems.len() < b.len()) {
                best = Some(problems);
            }
        }
        match best {
            Some(problems) => self.out.extend(problems),
            None => {
                let words: Vec<String> = alternatives.iter().map(describe_schema).collect();
                let message = format!(
                    "expected {}, found {}",
                    words.join(" or "),
                    node.value.describe()
                );
                self.problem(pos(node), path, message);
            }
        }
    }
}

/// Whether a node is of JSON Schema type `t`.
fn is_type(node: &Node, t: &str) -> bool {
    match t {
        "string" => matches!(node, Node::Str(_)),
        "number" => matches!(node, Node::Int(_) | Node::Float(_)),
        "integer" => matches!(node, Node::Int(_)),
        "boolean" => matches!(node, Node::Bool(_)),
        "array" => matches!(node, Node::Seq(_)),
        "object" => matches!(node, Node::Map(_)),
        "null" => matches!(node, Node::Null),
        _ => true,
    }
}

fn type_words(t: &str) -> &'static str {
    match t {
        "string" => "text",
        "number" => "a number",
        "integer" => "a whole number",
        "boolean" => "`true` or `false`",
        "array" => "a list",
        "object" => "a mapping",
        "null" => "nothing",
        _ => "a value",
    }
}

/// What an alternative of a `oneOf` accepts, for "expected A or B".
fn describe_schema(s: &Value) -> String {
    if let Some(c) = s.get("const") {
        return literal(c);
    }
    if let Some(choices) = s.get("enum").and_then(Value::as_array) {
        let words: Vec<String> = choices.iter().map(literal).collect();
        return format!("one of {}", words.join(", "));
    }
    if s.get("type").and_then(Value::as_str) == Some("object")
        && let Some(required) = s.get("required").and_then(Value::as_array)
    {
        let keys: Vec<String> = required
            .iter()
            .filter_map(Value::as_str)
            .map(|k| format!("`{k}`"))
            .collect();
        if !keys.is_empty() {
            return format!("a mapping with {}", keys.join(", "));
        }
    }
    match s.get("type").and_then(Value::as_str) {
        Some(t) => type_words(t).to_string(),
        None => "a value".to_string(),
    }
}

/// A schema literal as written in a campaign: `off`, `5`, `true`.
fn literal(v: &Value) -> String {
    match v {
        Value::String(s) => format!("`{s}`"),
        other => format!("`{other}`"),
    }
}

/// A node as a literal, for "`x` is not one of".
fn literal_of(n: &Node) -> String {
    match n {
        Node::Str(s) => format!("`{s}`"),
        Node::Int(i) => format!("`{i}`"),
        Node::Float(x) => format!("`{}`", number(*x)),
        Node::Bool(b) => format!("`{b}`"),
        other => other.describe(),
    }
}

fn number(x: f64) -> String {
    if x.fract() == 0.0 && x.abs() < 1e15 {
        format!("{x:.0}")
    } else {
        format!("{x}")
    }
}

/// Whether a node equals a JSON literal (numbers by value: `5` equals `5.0`).
fn same(n: &Node, v: &Value) -> bool {
    match (n, v) {
        (Node::Str(a), Value::String(b)) => a == b,
        (Node::Bool(a), Value::Bool(b)) => a == b,
        (Node::Int(a), Value::Number(b)) => b.as_f64() == Some(*a as f64),
        (Node::Float(a), Value::Number(b)) => b.as_f64() == Some(*a),
        (Node::Null, Value::Null) => true,
        _ => false,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use serde_json::json;

    fn problems(yaml: &str, schema: &Value) -> Vec<String> {
        let root = super::super::tree::parse(yaml).unwrap();
        check(&root, schema)
            .into_iter()
            .map(|p| format!("{}:{}: {}: {}", p.pos.line, p.pos.column, p.path, p.message))
            .collect()
    }

    fn schema() -> Value {
        json!({
            "type": "object", "required": ["vessel", "items"], "additionalProperties": false,
            "properties": {
                "vessel": {"type": "string"},
                "mode": {"enum": ["all", "none"]},
                "count": {"type": "integer", "minimum": 1},
                "control": {"oneOf": [{"const": "off"}, {"type": "object",
                    "additionalProperties": false, "properties": {"depth": {"type": "number"}}}]},
                "items": {"type": "array", "minItems": 1, "items": {"$ref": "#/$defs/item"}}
            },
            "$defs": {"item": {"type": "object", "required": ["name"], "additionalProperties": false,
                "properties": {"name": {"type": "string"}, "kind": {"type": "string"}, "with": {"type": "object"}},
                "allOf": [{"if": {"properties": {"kind": {"const": "a"}}, "required": ["kind"]},
                           "then": {"properties": {"with": {"additionalProperties": false,
                               "properties": {"speed_kn": {"type": "number"}}}}}}]}}
        })
    }

    #[test]
    fn a_valid_document_has_no_problems() {
        let yaml = "vessel: v.yaml\nmode: all\ncount: 2\ncontrol: off\nitems:\n  - {name: x, kind: a, with: {speed_kn: 5}}\n";
        assert_eq!(problems(yaml, &schema()), Vec::<String>::new());
    }

    #[test]
    fn every_problem_is_reported_at_its_own_position() {
        let yaml = "\
vesel: v.yaml
mode: some
count: 0
control: of
items:
  - name: x
    kind: a
    with: {speed_kn: five, sped_kn: 3}
  - kind: b
    with: {anything: 1}
";
        assert_eq!(
            problems(yaml, &schema()),
            vec![
                "1:1: : missing key `vessel`",
                "1:1: vesel: unknown key `vesel` (keys: control, count, items, mode, vessel); did you mean `vessel`?",
                "2:7: mode: `some` is not one of `all`, `none`",
                "3:8: count: must be >= 1, found 0",
                "4:10: control: expected `off` or a mapping, found the string \"of\"",
                "8:22: items[0].with.speed_kn: expected a number, found the string \"five\"",
                "8:28: items[0].with.sped_kn: unknown key `sped_kn` (keys: speed_kn); did you mean `speed_kn`?",
                "9:5: items[1]: missing key `name`",
            ]
        );
    }

    #[test]
    fn duplicate_keys_and_short_lists_are_reported() {
        let yaml = "vessel: a\nvessel: b\nitems: []\n";
        assert_eq!(
            problems(yaml, &schema()),
            vec![
                "2:1: vessel: duplicate key `vessel`: a key may appear once in a mapping",
                "3:8: items: expected at least 1 item(s), found 0",
            ]
        );
    }

    #[test]
    fn a_one_of_reports_the_closest_alternative() {
        let yaml = "vessel: a\ncontrol: {depth: x}\nitems: [{name: n}]\n";
        assert_eq!(
            problems(yaml, &schema()),
            vec!["2:18: control.depth: expected a number, found the string \"x\""]
        );
    }
}
