//! The module graph of the library: no import cycle between the top-level modules, no module
//! importing from a layer above its own ([`LAYERS`], the order of the table in `src/lib.rs`), and
//! no circle of files inside a module.
//!
//! A reference is a `crate::`, `super::`, `self::` or child-module path in code (a `use` item or a
//! path in an expression or type); comments, doc comments and string literals are skipped. A name
//! that a file re-exports (`pub use child::Name`) is followed to the file defining it, and the
//! re-export itself is not an edge, so a `mod.rs` that only re-exports is not in a circle with its
//! children.
//!
//! Print the graph (Markdown edge list with reference counts):
//! `cargo test --release --test module_graph -- --ignored --nocapture`

#[path = "module_graph/scan.rs"]
mod scan;

use std::collections::{BTreeMap, BTreeSet};

use scan::{Crate, cycles};

/// The top-level modules, lowest layer first. A module may reference only modules listed before
/// it. `autopilot` may not be declared yet; a module declared in `src/lib.rs` but missing here
/// fails the test.
const LAYERS: &[&str] = &[
    "yaml",
    "physics",
    "dataset",
    "output",
    "linear",
    "autopilot",
    "manoeuvre",
    "metrics",
    "compare",
    "campaign",
    "plot",
    "report",
    "commands",
];

fn library() -> Crate {
    Crate::read(&std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("src"))
}

fn rank(module: &str) -> Option<usize> {
    LAYERS.iter().position(|m| *m == module)
}

/// Markdown edge list of the top-level graph.
fn top_level_table(edges: &BTreeMap<(String, String), usize>) -> String {
    let mut s = String::from("| from | to | references |\n|---|---|---|\n");
    for ((a, b), n) in edges {
        s += &format!("| {a} | {b} | {n} |\n");
    }
    s
}

#[test]
fn every_declared_module_has_a_layer() {
    let lib = library();
    let missing: Vec<&String> = lib.top.iter().filter(|m| rank(m).is_none()).collect();
    assert!(
        missing.is_empty(),
        "modules without a layer in LAYERS: {missing:?}"
    );
}

#[test]
fn no_module_imports_from_a_layer_above_it() {
    let lib = library();
    let edges = lib.top_level_edges();
    let upward: Vec<String> = edges
        .iter()
        .filter(|((a, b), _)| rank(b) >= rank(a))
        .map(|((a, b), n)| format!("{a} -> {b} ({n}): {}", lib.examples(a, b, true).join(", ")))
        .collect();
    assert!(
        upward.is_empty(),
        "imports from a layer above (or the same):\n{}\n\n{}",
        upward.join("\n"),
        top_level_table(&edges)
    );
}

#[test]
fn no_cycle_between_top_level_modules() {
    let lib = library();
    let edges = lib.top_level_edges();
    let found = cycles(edges.keys());
    assert!(
        found.is_empty(),
        "cycles: {found:?}\n\n{}",
        top_level_table(&edges)
    );
}

/// Circles of files that are known and not yet broken up (each sorted). The test fails on any
/// other circle, and on a listed circle that no longer exists, so the list only shrinks.
const KNOWN_CIRCLES: &[&[&str]] = &[];

#[test]
fn no_circle_of_files_inside_a_module() {
    let lib = library();
    let edges: BTreeSet<(String, String)> = lib
        .file_edges()
        .into_keys()
        .filter(|(a, b)| a.split("::").next() == b.split("::").next())
        .collect();
    let known: Vec<Vec<String>> = KNOWN_CIRCLES
        .iter()
        .map(|c| c.iter().map(|f| f.to_string()).collect())
        .collect();
    let all = cycles(edges.iter());
    let gone: Vec<&Vec<String>> = known.iter().filter(|c| !all.contains(c)).collect();
    assert!(
        gone.is_empty(),
        "no longer circles, remove from KNOWN_CIRCLES: {gone:?}"
    );
    let found: Vec<Vec<String>> = all.into_iter().filter(|c| !known.contains(c)).collect();
    let detail: Vec<String> = found
        .iter()
        .flat_map(|c| {
            edges
                .iter()
                .filter(move |(x, y)| c.contains(x) && c.contains(y))
                .map(|(x, y)| format!("{x} -> {y}: {}", lib.examples(x, y, false).join(", ")))
        })
        .collect();
    assert!(
        found.is_empty(),
        "circles of files: {found:?}\n{}",
        detail.join("\n")
    );
}

#[test]
fn the_crate_docs_list_the_modules_in_layer_order() {
    let lib_rs = std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/src/lib.rs"))
        .expect("src/lib.rs readable");
    let listed: Vec<&str> = lib_rs
        .lines()
        .filter(|l| l.starts_with("//! |"))
        .filter_map(|l| l.rsplit("[`").next()?.split('`').next())
        .filter(|m| rank(m).is_some())
        .collect();
    let declared = library().top;
    let expected: Vec<&str> = LAYERS
        .iter()
        .copied()
        .filter(|m| declared.contains(*m))
        .collect();
    assert_eq!(
        listed, expected,
        "the module table of src/lib.rs, lowest layer first"
    );
}

#[test]
#[ignore = "prints the module graph"]
fn print_module_graph() {
    let lib = library();
    println!("{}", top_level_table(&lib.top_level_edges()));
    let mut by_module: BTreeMap<String, Vec<String>> = BTreeMap::new();
    for ((a, b), n) in lib.file_edges() {
        let top = a.split("::").next().unwrap_or_default().to_string();
        if b.split("::").next() == Some(top.as_str()) {
            by_module
                .entry(top)
                .or_default()
                .push(format!("{a} -> {b} ({n})"));
        }
    }
    for (m, lines) in by_module {
        println!("{m}: {}", lines.join("; "));
    }
}

#[test]
fn the_scanner_skips_comments_and_strings_and_follows_re_exports() {
    let lib = Crate::from_sources(&[
        ("a", "pub mod x;\npub mod y;\npub use x::Shared;"),
        (
            "a::x",
            "/// [`crate::b::B`]\npub struct Shared; // crate::b\nconst S: &str = \"crate::b\";",
        ),
        (
            "a::y",
            "use super::Shared;\nuse crate::{b::B, c};\nfn f() { r#\"crate::d\"#; '\"'; }",
        ),
        ("b", "pub struct B;"),
        ("c", "pub fn c() { crate::a::y::f(); }"),
    ]);
    let edges: Vec<(String, String)> = lib.file_edges().into_keys().collect();
    let want = [
        ("a::y", "a::x"),
        ("a::y", "b"),
        ("a::y", "c"),
        ("c", "a::y"),
    ];
    let want: Vec<(String, String)> = want
        .iter()
        .map(|(a, b)| (a.to_string(), b.to_string()))
        .collect();
    assert_eq!(edges, want);
    let top = lib.top_level_edges();
    assert_eq!(
        cycles(top.keys()),
        vec![vec!["a".to_string(), "c".to_string()]]
    );
}

#[test]
fn inline_modules_resolve_super_to_their_file() {
    let lib = Crate::from_sources(&[
        ("a", "pub mod x;\npub mod y;"),
        (
            "a::x",
            "pub fn f() {}\nmod inner { use super::f; use super::super::y::g; }",
        ),
        (
            "a::y",
            "pub fn g() {}\n#[cfg(test)]\nmod tests { use crate::a::x::f; }",
        ),
    ]);
    let edges: Vec<(String, String)> = lib.file_edges().into_keys().collect();
    assert_eq!(edges, vec![("a::x".to_string(), "a::y".to_string())]);
    assert!(
        lib.refs
            .iter()
            .any(|r| r.from == "a::y" && r.to == "a::x" && r.in_test)
    );
}
