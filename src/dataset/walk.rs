//! Typed access to the YAML tree: mappings that remember which keys the loader asked for (so that
//! every other key is reported as unknown, with the nearest valid name), and conversions of single
//! nodes to numbers, integers, strings and booleans that report what they found instead.

use super::diagnostic::Diagnostic;
use crate::yaml::tree::{Node, Pos, SpannedNode, pos};

/// The problems found so far in one file, in the order found.
#[derive(Debug)]
pub(crate) struct Diagnostics {
    file: String,
    pub list: Vec<Diagnostic>,
}

impl Diagnostics {
    pub fn new(file: &str) -> Self {
        Diagnostics {
            file: file.to_string(),
            list: Vec::new(),
        }
    }

    pub fn push(&mut self, at: Pos, path: &str, message: impl Into<String>) {
        self.list.push(Diagnostic {
            file: self.file.clone(),
            line: at.line,
            column: at.column,
            path: path.to_string(),
            message: message.into(),
        });
    }

    /// The diagnostics in file order (line, then column; stable for equal positions).
    pub fn into_sorted(mut self) -> Vec<Diagnostic> {
        self.list.sort_by_key(|d| (d.line, d.column));
        self.list
    }
}

/// `parent.key` (or `key` at the top level).
pub(crate) fn join(parent: &str, key: &str) -> String {
    if parent.is_empty() {
        key.to_string()
    } else {
        format!("{parent}.{key}")
    }
}

/// A YAML mapping being read. Every key the loader looks up is remembered; [`MapReader::finish`]
/// then reports the keys nobody asked for.
pub(crate) struct MapReader<'a> {
    /// YAML path of the mapping ("" for the document, `mass`, `hull_sections[3]`).
    pub path: String,
    /// Position of the mapping: of the key that holds it (`mass:`), else of the mapping itself.
    pub pos: Pos,
    entries: &'a [(SpannedNode, SpannedNode)],
    asked: Vec<&'static str>,
    /// A stand-in for a section that is missing or not a mapping (already reported): lookups
    /// find nothing and report nothing.
    pub absent: bool,
}

impl<'a> MapReader<'a> {
    /// Reads `node` as a mapping placed at `at`, or reports what it is and returns an absent
    /// mapping.
    pub fn new(node: &'a SpannedNode, path: String, at: Pos, out: &mut Diagnostics) -> Self {
        match &node.value {
            Node::Map(entries) => MapReader {
                path,
                pos: at,
                entries,
                asked: Vec::new(),
                absent: false,
            },
            other => {
                out.push(
                    pos(node),
                    &path,
                    format!("expected a mapping of keys, found {}", other.describe()),
                );
                MapReader::absent(path, pos(node))
            }
        }
    }

    /// A stand-in for a mapping that is not there.
    pub fn absent(path: String, at: Pos) -> Self {
        MapReader {
            path,
            pos: at,
            entries: &[],
            asked: Vec::new(),
            absent: true,
        }
    }

    /// The YAML path of `key` in this mapping.
    pub fn key_path(&self, key: &str) -> String {
        join(&self.path, key)
    }

    /// The value of `key` (its first occurrence), or `None`; `key` becomes a known key.
    pub fn get(&mut self, key: &'static str) -> Option<&'a SpannedNode> {
        self.entry(key).map(|(_, v)| v)
    }

    /// As [`MapReader::get`], with the position of the key (where a list or mapping value is
    /// reported, rather than at its first item).
    pub fn entry(&mut self, key: &'static str) -> Option<(Pos, &'a SpannedNode)> {
        self.asked.push(key);
        self.entries
            .iter()
            .find(|(k, _)| matches!(&k.value, Node::Str(s) if s == key))
            .map(|(k, v)| (pos(k), v))
    }

    /// As [`MapReader::get`], reporting a missing key at the position of this mapping.
    pub fn require(&mut self, key: &'static str, out: &mut Diagnostics) -> Option<&'a SpannedNode> {
        self.require_entry(key, out).map(|(_, v)| v)
    }

    /// As [`MapReader::entry`], reporting a missing key at the position of this mapping.
    pub fn require_entry(
        &mut self,
        key: &'static str,
        out: &mut Diagnostics,
    ) -> Option<(Pos, &'a SpannedNode)> {
        let entry = self.entry(key);
        if entry.is_none() && !self.absent {
            out.push(self.pos, &self.key_path(key), "required key is missing");
        }
        entry
    }

    /// Reports every key that was not asked for (with the nearest known key), repeated keys and
    /// keys that are not strings.
    pub fn finish(self, out: &mut Diagnostics) {
        check_keys(self.entries, &self.path, out, Some(&self.asked));
    }
}

/// Reports repeated and non-string keys of a mapping and, when `known` is given, unknown keys.
pub(crate) fn check_keys(
    entries: &[(SpannedNode, SpannedNode)],
    path: &str,
    out: &mut Diagnostics,
    known: Option<&[&'static str]>,
) {
    for (i, (key, _)) in entries.iter().enumerate() {
        let Node::Str(name) = &key.value else {
            out.push(
                pos(key),
                path,
                format!("keys must be names, found {}", key.value.describe()),
            );
            continue;
        };
        let path = join(path, name);
        let first = entries[..i]
            .iter()
            .find(|(k, _)| matches!(&k.value, Node::Str(s) if s == name));
        if let Some((first, _)) = first {
            out.push(
                pos(key),
                &path,
                format!("duplicate key (first given at line {})", pos(first).line),
            );
        } else if let Some(known) = known
            && !known.contains(&name.as_str())
        {
            out.push(pos(key), &path, unknown_key_message(name, known));
        }
    }
}

fn unknown_key_message(name: &str, known: &[&str]) -> String {
    if let Some(near) = nearest(name, known) {
        format!("unknown key, did you mean `{near}`?")
    } else if known.len() <= 12 {
        let list: Vec<String> = known.iter().map(|k| format!("`{k}`")).collect();
        format!("unknown key, expected one of {}", list.join(", "))
    } else {
        "unknown key (see docs/vessel-format.md for the valid keys)".to_string()
    }
}

pub(crate) use crate::yaml::nearest;

/// A finite number (YAML integer or float; not a quoted string, not `.nan` or `.inf`).
pub(crate) fn finite(node: &SpannedNode, path: &str, out: &mut Diagnostics) -> Option<f64> {
    let message = match &node.value {
        Node::Int(i) => return Some(*i as f64),
        Node::Float(x) if x.is_finite() => return Some(*x),
        Node::Float(_) => format!("expected a finite number, found {}", node.value.describe()),
        Node::Str(_) => format!(
            "expected a number, found {} (quoted values are strings, not numbers)",
            node.value.describe()
        ),
        other => format!("expected a number, found {}", other.describe()),
    };
    out.push(pos(node), path, message);
    None
}

/// A YAML integer.
pub(crate) fn integer(node: &SpannedNode, path: &str, out: &mut Diagnostics) -> Option<i128> {
    if let Node::Int(i) = node.value {
        return Some(i);
    }
    out.push(
        pos(node),
        path,
        format!("expected an integer, found {}", node.value.describe()),
    );
    None
}

/// A string.
pub(crate) fn string(node: &SpannedNode, path: &str, out: &mut Diagnostics) -> Option<String> {
    if let Node::Str(s) = &node.value {
        return Some(s.clone());
    }
    out.push(
        pos(node),
        path,
        format!("expected a string, found {}", node.value.describe()),
    );
    None
}

/// `true` or `false`.
pub(crate) fn boolean(node: &SpannedNode, path: &str, out: &mut Diagnostics) -> Option<bool> {
    if let Node::Bool(b) = node.value {
        return Some(b);
    }
    out.push(
        pos(node),
        path,
        format!(
            "expected `true` or `false`, found {}",
            node.value.describe()
        ),
    );
    None
}

/// The items of a list.
pub(crate) fn list<'a>(
    node: &'a SpannedNode,
    path: &str,
    out: &mut Diagnostics,
) -> Option<&'a [SpannedNode]> {
    if let Node::Seq(items) = &node.value {
        return Some(items);
    }
    out.push(
        pos(node),
        path,
        format!("expected a list, found {}", node.value.describe()),
    );
    None
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn edit_distance_counts_single_edits() {
        use crate::yaml::edit_distance;
        assert_eq!(edit_distance("X_qabq", "X_qabsq"), 1);
        assert_eq!(edit_distance("kxz", "kzx"), 1);
        assert_eq!(edit_distance("", "abc"), 3);
        assert_eq!(edit_distance("kitten", "sitting"), 3);
        assert_eq!(edit_distance("same", "same"), 0);
    }

    #[test]
    fn nearest_suggests_only_close_names() {
        let keys = ["X_qabsq", "X_qq", "X_udot", "Cd", "rho"];
        assert_eq!(nearest("X_qabq", &keys), Some("X_qabsq"));
        assert_eq!(nearest("x_udot", &keys), Some("X_udot"));
        assert_eq!(nearest("cd", &keys), Some("Cd"));
        assert_eq!(nearest("rh", &keys), Some("rho"));
        assert_eq!(nearest("completely_else", &keys), None);
    }

    #[test]
    fn unknown_key_lists_small_sections() {
        assert_eq!(
            unknown_key_message("zzz", &["rho", "g"]),
            "unknown key, expected one of `rho`, `g`"
        );
    }
}
