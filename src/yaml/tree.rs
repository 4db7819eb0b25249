//! The YAML document as a tree of nodes that keep their source position.
//!
//! serde stops at the first error, but a data file must report all of its problems at once
//! (docs/vessel-format.md Sec. 5). So the file is first deserialized into this schema-free tree, each node
//! wrapped in serde-saphyr's [`Spanned`], and the loader then walks the tree with its own checks.

use std::fmt;

use serde::de::{self, Deserialize, Deserializer, MapAccess, SeqAccess, Visitor};
use serde_saphyr::{DuplicateKeyPolicy, NonFiniteFloatPolicy, Spanned};

/// A 1-based line and column in the file.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Default)]
pub struct Pos {
    pub line: usize,
    pub column: usize,
}

/// One YAML node with its position.
pub type SpannedNode = Spanned<Node>;

/// A YAML value after the core-schema resolution done by serde-saphyr.
#[derive(Debug, Clone, PartialEq)]
pub enum Node {
    /// `~`, `null` or an empty value.
    Null,
    Bool(bool),
    /// An integer scalar (`62`, `-3`).
    Int(i128),
    /// A float scalar (`62.0`, `-2.8877e-05`, `.nan`, `.inf`).
    Float(f64),
    /// A string scalar, quoted or plain.
    Str(String),
    Seq(Vec<SpannedNode>),
    /// Entries in file order; duplicate keys are kept so that the loader can report them.
    Map(Vec<(SpannedNode, SpannedNode)>),
}

impl Node {
    /// What the node is, for "expected a number, found ..." messages.
    pub fn describe(&self) -> String {
        match self {
            Node::Null => "nothing (null)".to_string(),
            Node::Bool(b) => format!("the boolean `{b}`"),
            Node::Int(i) => format!("the integer `{i}`"),
            Node::Float(x) => format!("the number `{}`", yaml_float(*x)),
            Node::Str(s) => format!("the string {s:?}"),
            Node::Seq(_) => "a list".to_string(),
            Node::Map(_) => "a mapping".to_string(),
        }
    }
}

/// A float as YAML spells it (`.nan`, `.inf`, `-.inf`, or Rust's shortest round-trip form).
fn yaml_float(x: f64) -> String {
    if x.is_nan() {
        ".nan".to_string()
    } else if x.is_infinite() {
        if x > 0.0 { ".inf" } else { "-.inf" }.to_string()
    } else {
        format!("{x:?}")
    }
}

/// The position of a node (where it is used, for aliases the alias).
pub fn pos(node: &SpannedNode) -> Pos {
    Pos {
        line: usize::try_from(node.referenced.line()).unwrap_or(usize::MAX),
        column: usize::try_from(node.referenced.column()).unwrap_or(usize::MAX),
    }
}

/// A YAML syntax (or resource-budget) error: where and what.
#[derive(Debug, Clone, PartialEq)]
pub struct SyntaxError {
    pub pos: Pos,
    pub message: String,
}

/// Parses one YAML document into a tree. Duplicate keys are passed through (the loader reports
/// them together with everything else); non-finite floats reach the tree so that the loader can
/// name the key that holds them; only `true`/`false` are booleans (YAML 1.2).
pub fn parse(text: &str) -> Result<SpannedNode, SyntaxError> {
    let mut options = crate::yaml::options();
    options.duplicate_keys = DuplicateKeyPolicy::PassThrough;
    options.non_finite_float_policy = NonFiniteFloatPolicy::PassThrough;
    options.with_snippet = false;
    serde_saphyr::from_str_with_options::<SpannedNode>(text, options).map_err(|e| {
        let location = e.location();
        SyntaxError {
            pos: location.map_or(Pos { line: 1, column: 1 }, |l| Pos {
                line: usize::try_from(l.line()).unwrap_or(usize::MAX),
                column: usize::try_from(l.column()).unwrap_or(usize::MAX),
            }),
            message: plain_message(&e.to_string()),
        }
    })
}

/// The error text without serde-saphyr's trailing " at line X column Y" (the diagnostic carries
/// the position itself).
fn plain_message(text: &str) -> String {
    let first = text.lines().next().unwrap_or(text).trim();
    if first.contains("multiple YAML documents") {
        // serde-saphyr's text names its own API; say what is wrong with the file instead.
        return "a data file holds one YAML document, found another one (`---`)".to_string();
    }
    match first.rfind(" at line ") {
        Some(i) => crate::yaml::product_words(&first[..i]),
        None => crate::yaml::product_words(first),
    }
}

impl<'de> Deserialize<'de> for Node {
    fn deserialize<D: Deserializer<'de>>(deserializer: D) -> Result<Node, D::Error> {
        deserializer.deserialize_any(NodeVisitor)
    }
}

struct NodeVisitor;

impl<'de> Visitor<'de> for NodeVisitor {
    type Value = Node;

    fn expecting(&self, f: &mut fmt::Formatter) -> fmt::Result {
        f.write_str("any YAML value")
    }

    fn visit_unit<E: de::Error>(self) -> Result<Node, E> {
        Ok(Node::Null)
    }

    fn visit_none<E: de::Error>(self) -> Result<Node, E> {
        Ok(Node::Null)
    }

    fn visit_some<D: Deserializer<'de>>(self, d: D) -> Result<Node, D::Error> {
        Node::deserialize(d)
    }

    fn visit_bool<E: de::Error>(self, v: bool) -> Result<Node, E> {
        Ok(Node::Bool(v))
    }

    fn visit_i64<E: de::Error>(self, v: i64) -> Result<Node, E> {
        Ok(Node::Int(i128::from(v)))
    }

    fn visit_u64<E: de::Error>(self, v: u64) -> Result<Node, E> {
        Ok(Node::Int(i128::from(v)))
    }

    fn visit_i128<E: de::Error>(self, v: i128) -> Result<Node, E> {
        Ok(Node::Int(v))
    }

    fn visit_u128<E: de::Error>(self, v: u128) -> Result<Node, E> {
        // Beyond i128 an integer is only meaningful as a (huge) float.
        Ok(i128::try_from(v).map_or(Node::Float(v as f64), Node::Int))
    }

    fn visit_f64<E: de::Error>(self, v: f64) -> Result<Node, E> {
        Ok(Node::Float(v))
    }

    fn visit_str<E: de::Error>(self, v: &str) -> Result<Node, E> {
        Ok(Node::Str(v.to_string()))
    }

    fn visit_string<E: de::Error>(self, v: String) -> Result<Node, E> {
        Ok(Node::Str(v))
    }

    fn visit_seq<A: SeqAccess<'de>>(self, mut seq: A) -> Result<Node, A::Error> {
        let mut items = Vec::new();
        while let Some(item) = seq.next_element::<SpannedNode>()? {
            items.push(item);
        }
        Ok(Node::Seq(items))
    }

    fn visit_map<A: MapAccess<'de>>(self, mut map: A) -> Result<Node, A::Error> {
        let mut entries = Vec::new();
        while let Some(key) = map.next_key::<SpannedNode>()? {
            let value = map.next_value::<SpannedNode>()?;
            entries.push((key, value));
        }
        Ok(Node::Map(entries))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn entries(node: &SpannedNode) -> &[(SpannedNode, SpannedNode)] {
        match &node.value {
            Node::Map(e) => e,
            other => panic!("not a mapping: {other:?}"),
        }
    }

    #[test]
    fn nodes_keep_line_and_column() {
        let root = parse("# comment\nenv:\n  rho: 1025.0\n  g: 9\n").unwrap();
        let (key, env) = &entries(&root)[0];
        assert_eq!(key.value, Node::Str("env".into()));
        assert_eq!(pos(key), Pos { line: 2, column: 1 });
        let (rho, value) = &entries(env)[0];
        assert_eq!(pos(rho), Pos { line: 3, column: 3 });
        assert_eq!(value.value, Node::Float(1025.0));
        assert_eq!(pos(value), Pos { line: 3, column: 8 });
        assert_eq!(entries(env)[1].1.value, Node::Int(9));
    }

    #[test]
    fn scalars_resolve_like_yaml_1_2() {
        let root = parse("a: '62'\nb: yes\nc: true\nd: .nan\ne: -.inf\nf:\ng: [1, x]\n").unwrap();
        let values: Vec<&Node> = entries(&root).iter().map(|(_, v)| &v.value).collect();
        assert_eq!(values[0], &Node::Str("62".into()));
        assert_eq!(values[1], &Node::Str("yes".into()));
        assert_eq!(values[2], &Node::Bool(true));
        assert!(matches!(values[3], Node::Float(x) if x.is_nan()));
        assert_eq!(values[4], &Node::Float(f64::NEG_INFINITY));
        assert_eq!(values[5], &Node::Null);
        assert!(matches!(values[6], Node::Seq(items) if items.len() == 2));
    }

    #[test]
    fn duplicate_keys_are_kept_for_the_loader() {
        let root = parse("a: 1\na: 2\n").unwrap();
        assert_eq!(entries(&root).len(), 2);
    }

    #[test]
    fn syntax_errors_carry_a_position() {
        let e = parse("a: 1\n b: 2\n").unwrap_err();
        assert_eq!(e.pos.line, 2);
        assert!(!e.message.contains(" at line "), "{}", e.message);
        let e = parse("a: 1\n---\nb: 2\n").unwrap_err();
        assert!(e.message.contains("one YAML document"), "{}", e.message);
    }

    #[test]
    fn describe_names_kind_and_value() {
        assert_eq!(Node::Float(f64::NAN).describe(), "the number `.nan`");
        assert_eq!(Node::Str("x".into()).describe(), "the string \"x\"");
        assert_eq!(Node::Null.describe(), "nothing (null)");
    }
}
