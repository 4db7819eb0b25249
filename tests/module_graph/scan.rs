//! Reads the library's source files and resolves their module references to files.

use std::collections::{BTreeMap, BTreeSet};
use std::path::Path;

#[derive(Debug, Clone, PartialEq)]
enum Tok {
    Ident(String),
    /// `::`
    Sep,
    Punct(char),
}

/// Tokens of `src` with their line, comments and string/char literals left out.
fn tokens(src: &str) -> Vec<(Tok, usize)> {
    let c: Vec<char> = src.chars().collect();
    let (mut out, mut i, mut line) = (Vec::new(), 0, 1);
    let at = |k: usize| c.get(k).copied().unwrap_or('\0');
    while i < c.len() {
        let start = i;
        let ch = c[i];
        if ch == '/' && at(i + 1) == '/' {
            while i < c.len() && c[i] != '\n' {
                i += 1;
            }
        } else if ch == '/' && at(i + 1) == '*' {
            let mut depth = 0;
            while i < c.len() {
                if c[i] == '/' && at(i + 1) == '*' {
                    depth += 1;
                    i += 2;
                } else if c[i] == '*' && at(i + 1) == '/' {
                    depth -= 1;
                    i += 2;
                    if depth == 0 {
                        break;
                    }
                } else {
                    i += 1;
                }
            }
        } else if ch == '"' {
            i = skip_string(&c, i + 1);
        } else if ch == '\'' {
            i = if at(i + 1) == '\\' {
                let mut k = i + 2;
                while k < c.len() && c[k] != '\'' {
                    k += 1;
                }
                k + 1
            } else if at(i + 2) == '\'' {
                i + 3
            } else {
                i + 1 // a lifetime; its name follows as an identifier
            };
        } else if ch.is_alphabetic() || ch == '_' {
            while i < c.len() && (c[i].is_alphanumeric() || c[i] == '_') {
                i += 1;
            }
            let word: String = c[start..i].iter().collect();
            let raw = matches!(word.as_str(), "r" | "br" | "cr");
            if raw && (at(i) == '"' || (at(i) == '#' && matches!(at(i + 1), '"' | '#'))) {
                let mut hashes = 0;
                while at(i) == '#' {
                    hashes += 1;
                    i += 1;
                }
                i += 1;
                while i < c.len() && !(c[i] == '"' && (1..=hashes).all(|k| at(i + k) == '#')) {
                    i += 1;
                }
                i += 1 + hashes;
            } else if matches!(word.as_str(), "b" | "c") && at(i) == '"' {
                i = skip_string(&c, i + 1);
            } else if word == "r" && at(i) == '#' {
                i += 1; // a raw identifier: `r#type`
            } else {
                out.push((Tok::Ident(word), line));
            }
        } else if ch == ':' && at(i + 1) == ':' {
            out.push((Tok::Sep, line));
            i += 2;
        } else {
            if !ch.is_whitespace() {
                out.push((Tok::Punct(ch), line));
            }
            i += 1;
        }
        line += c[start..i.min(c.len())]
            .iter()
            .filter(|&&x| x == '\n')
            .count();
    }
    out
}

/// The index after the closing quote of a string whose body starts at `i`.
fn skip_string(c: &[char], mut i: usize) -> usize {
    while i < c.len() && c[i] != '"' {
        i += if c[i] == '\\' { 2 } else { 1 };
    }
    i + 1
}

/// The paths of a `use` tree starting at `i` (after `use`), each with its `as` alias.
fn use_tree(
    t: &[(Tok, usize)],
    i: &mut usize,
    mut path: Vec<String>,
    out: &mut Vec<(Vec<String>, Option<String>)>,
) {
    loop {
        match t.get(*i).map(|x| &x.0) {
            Some(Tok::Ident(s)) => {
                path.push(s.clone());
                *i += 1;
            }
            Some(Tok::Punct('*')) => {
                *i += 1;
                path.push("*".into());
                out.push((path, None));
                return;
            }
            Some(Tok::Punct('{')) => {
                *i += 1;
                while !matches!(t.get(*i).map(|x| &x.0), Some(Tok::Punct('}')) | None) {
                    use_tree(t, i, path.clone(), out);
                    if t.get(*i).map(|x| &x.0) == Some(&Tok::Punct(',')) {
                        *i += 1;
                    }
                }
                *i += 1;
                return;
            }
            Some(Tok::Sep) => *i += 1,
            _ => {
                let mut alias = None;
                if let Some(Tok::Ident(a)) = t.get(*i).map(|x| &x.0)
                    && a == "as"
                {
                    if let Some(Tok::Ident(name)) = t.get(*i + 1).map(|x| &x.0) {
                        alias = Some(name.clone());
                    }
                    *i += 2;
                }
                if !path.is_empty() {
                    out.push((path, alias));
                }
                return;
            }
        }
    }
}

/// A path found in a file: where it occurs (the module, with inline modules) and what it says.
struct Use {
    scope: Vec<String>,
    path: Vec<String>,
    /// Name it binds if it is an item of a `use` (the alias or the last segment).
    binds: Option<String>,
    is_pub_use: bool,
    /// Inside a `#[cfg(test)]` module (or a file declared so).
    in_test: bool,
    line: usize,
}

struct File {
    label: String,
    defs: BTreeSet<String>,
    uses: Vec<Use>,
    /// Child files declared `#[cfg(test)] mod name;`.
    test_children: BTreeSet<String>,
}

/// Scans one file of module `module`; returns the file and the inline modules it declares.
fn scan(label: &str, module: &[String], src: &str) -> (File, Vec<Vec<String>>) {
    let t = tokens(src);
    let ident = |k: usize| match t.get(k) {
        Some((Tok::Ident(s), _)) => Some(s.as_str()),
        _ => None,
    };
    let punct = |k: usize, p: char| t.get(k).map(|x| &x.0) == Some(&Tok::Punct(p));
    let sep = |k: usize| t.get(k).map(|x| &x.0) == Some(&Tok::Sep);
    let mut file = File {
        label: label.into(),
        defs: BTreeSet::new(),
        uses: Vec::new(),
        test_children: BTreeSet::new(),
    };
    let mut stack = Vec::<(String, usize, bool)>::new();
    let (mut inline, mut depth, mut cfg_test) = (Vec::new(), 0, false);
    let mut i = 0;
    while i < t.len() {
        let scope: Vec<String> = module
            .iter()
            .cloned()
            .chain(stack.iter().map(|s| s.0.clone()))
            .collect();
        let in_test = stack.iter().any(|s| s.2);
        let line = t[i].1;
        if punct(i, '#') && punct(i + 1, '[') {
            // An attribute: note `#[cfg(test)]` for the item it annotates and skip it.
            cfg_test |=
                ident(i + 2) == Some("cfg") && ident(i + 4) == Some("test") && punct(i + 5, ')');
            let mut open = 0;
            i += 1;
            while i < t.len() {
                open += usize::from(punct(i, '['));
                open -= usize::from(punct(i, ']'));
                i += 1;
                if open == 0 {
                    break;
                }
            }
            continue;
        }
        let visibility = matches!(ident(i), Some("pub" | "crate" | "super" | "in"))
            || punct(i, '(')
            || punct(i, ')');
        let was_test = cfg_test;
        cfg_test &= visibility;
        match (&t[i].0, ident(i + 1)) {
            (Tok::Ident(k), Some(name)) if k == "mod" && punct(i + 2, '{') => {
                stack.push((name.to_string(), depth, was_test));
                inline.push(scope.iter().cloned().chain([name.to_string()]).collect());
                i += 2;
                continue;
            }
            (Tok::Ident(k), Some(name)) if k == "mod" && was_test => {
                file.test_children.insert(name.to_string());
            }
            (Tok::Ident(k), _) if k == "use" => {
                let is_pub = ident(i.wrapping_sub(1)) == Some("pub")
                    || (punct(i.wrapping_sub(1), ')')
                        && (2..6).any(|b| {
                            punct(i.wrapping_sub(b), '(')
                                && ident(i.wrapping_sub(b + 1)) == Some("pub")
                        }));
                let mut found = Vec::new();
                i += 1;
                use_tree(&t, &mut i, Vec::new(), &mut found);
                for (mut path, alias) in found {
                    if path.len() > 1 && path.last().is_some_and(|s| s == "self") {
                        path.pop(); // `use a::{self, B}`
                    }
                    let binds = alias.or_else(|| path.last().cloned());
                    let (scope, is_pub_use) = (scope.clone(), is_pub);
                    file.uses.push(Use {
                        scope,
                        path,
                        binds,
                        is_pub_use,
                        in_test,
                        line,
                    });
                }
                continue;
            }
            (Tok::Ident(k), Some(name))
                if matches!(
                    k.as_str(),
                    "struct" | "enum" | "fn" | "trait" | "type" | "const" | "static" | "union"
                ) =>
            {
                file.defs.insert(name.to_string());
            }
            (Tok::Ident(k), _) if k == "macro_rules" && punct(i + 1, '!') => {
                if let Some(name) = ident(i + 2) {
                    file.defs.insert(name.to_string());
                }
            }
            (Tok::Ident(first), _)
                if sep(i + 1) && !sep(i.wrapping_sub(1)) && !punct(i.wrapping_sub(1), '$') =>
            {
                let mut path = vec![first.clone()];
                while sep(i + 1) && ident(i + 2).is_some() {
                    path.push(ident(i + 2).unwrap_or_default().to_string());
                    i += 2;
                }
                file.uses.push(Use {
                    scope,
                    path,
                    binds: None,
                    is_pub_use: false,
                    in_test,
                    line,
                });
            }
            (Tok::Punct('{'), _) => depth += 1,
            (Tok::Punct('}'), _) => {
                depth = depth.saturating_sub(1);
                if stack.last().is_some_and(|s| s.1 == depth) {
                    stack.pop();
                }
            }
            _ => {}
        }
        i += 1;
    }
    (file, inline)
}

/// One resolved reference from a file to another file.
pub struct Ref {
    pub from: String,
    pub to: String,
    pub at: String,
    /// From test code (a `#[cfg(test)]` module or file).
    pub in_test: bool,
}

/// The files of the library, keyed by module path (`campaign::runner`), and their references.
pub struct Crate {
    /// The top-level modules declared in `src/lib.rs`.
    pub top: BTreeSet<String>,
    files: BTreeMap<String, File>,
    /// Every module, file or inline, and the file (key) it lives in.
    modules: BTreeMap<Vec<String>, String>,
    pub refs: Vec<Ref>,
}

fn key(module: &[String]) -> String {
    module.join("::")
}

fn top_of(key: &str) -> &str {
    key.split("::").next().unwrap_or_default()
}

impl Crate {
    /// Reads `src/lib.rs`'s top-level modules and every file under them.
    pub fn read(src: &Path) -> Crate {
        let lib = std::fs::read_to_string(src.join("lib.rs")).expect("src/lib.rs readable");
        let t = tokens(&lib);
        let mut sources = Vec::new();
        for w in t.windows(3) {
            if let [
                (Tok::Ident(m), _),
                (Tok::Ident(name), _),
                (Tok::Punct(';'), _),
            ] = w
                && m == "mod"
            {
                let file = src.join(format!("{name}.rs"));
                if file.exists() {
                    sources.push((vec![name.clone()], file));
                }
                walk(&src.join(name), std::slice::from_ref(name), &mut sources);
            }
        }
        let root = src.parent().unwrap_or(src);
        let texts: Vec<(String, Vec<String>, String)> = sources
            .into_iter()
            .map(|(module, path)| {
                let text = std::fs::read_to_string(&path).expect("source readable");
                let label = path
                    .strip_prefix(root)
                    .unwrap_or(&path)
                    .display()
                    .to_string();
                (label, module, text)
            })
            .collect();
        Crate::build(texts)
    }

    /// A crate from `(module path, source)` pairs (for testing the scanner).
    pub fn from_sources(sources: &[(&str, &str)]) -> Crate {
        Crate::build(
            sources
                .iter()
                .map(|(m, s)| {
                    (
                        m.to_string(),
                        m.split("::").map(String::from).collect(),
                        s.to_string(),
                    )
                })
                .collect(),
        )
    }

    fn build(sources: Vec<(String, Vec<String>, String)>) -> Crate {
        let mut c = Crate {
            top: BTreeSet::new(),
            files: BTreeMap::new(),
            modules: BTreeMap::new(),
            refs: Vec::new(),
        };
        for (label, module, text) in sources {
            let (file, inline) = scan(&label, &module, &text);
            c.top.insert(module[0].clone());
            for m in inline {
                c.modules.insert(m, key(&module));
            }
            c.modules.insert(module.clone(), key(&module));
            c.files.insert(key(&module), file);
        }
        let mut refs = Vec::new();
        for (from, file) in &c.files {
            let test_file = c.is_test_file(from);
            for u in &file.uses {
                let Some(abs) = c.absolute(&u.scope, &u.path) else {
                    continue;
                };
                let Some(to) = c.resolve(&abs, 0) else {
                    continue;
                };
                let own = c.modules[&u.scope].as_str();
                let below = to.starts_with(&format!("{own}::"));
                if to == *from || (u.is_pub_use && below) {
                    continue; // a re-export of a child is no dependency of the parent
                }
                let at = format!("{}:{}", file.label, u.line);
                let in_test = test_file || u.in_test;
                let from = from.clone();
                refs.push(Ref {
                    from,
                    to,
                    at,
                    in_test,
                });
            }
        }
        c.refs = refs;
        c
    }

    /// The absolute module path of `path` written in `scope`, if it names a module of the crate.
    fn absolute(&self, scope: &[String], path: &[String]) -> Option<Vec<String>> {
        let first = path.first()?.as_str();
        let abs: Vec<String> = match first {
            "crate" => path[1..].to_vec(),
            "self" => scope.iter().chain(&path[1..]).cloned().collect(),
            "super" => {
                let ups = path.iter().take_while(|s| *s == "super").count();
                let base = scope.get(..scope.len().checked_sub(ups)?)?;
                base.iter().chain(&path[ups..]).cloned().collect()
            }
            _ => {
                let child: Vec<String> = scope.iter().chain(&path[..1]).cloned().collect();
                if !self.modules.contains_key(&child) {
                    return None;
                }
                scope.iter().chain(path).cloned().collect()
            }
        };
        (!abs.is_empty()).then_some(abs)
    }

    /// The file defining what the absolute path `abs` names.
    fn resolve(&self, abs: &[String], depth: usize) -> Option<String> {
        let k = (1..=abs.len())
            .rev()
            .find(|k| self.modules.contains_key(&abs[..*k]))?;
        let module = &abs[..k];
        match abs.get(k) {
            Some(name) if name != "*" && depth < 8 => Some(self.resolve_name(module, name, depth)),
            _ => Some(self.modules[module].clone()),
        }
    }

    /// The file defining `name` as seen in `module`: through its `use` items to the definition.
    fn resolve_name(&self, module: &[String], name: &str, depth: usize) -> String {
        let here = self.modules[module].clone();
        let file = &self.files[&here];
        let bound = file
            .uses
            .iter()
            .filter(|u| u.scope == module)
            .find(|u| u.binds.as_deref() == Some(name));
        if let Some(u) = bound {
            return self
                .absolute(&u.scope, &u.path)
                .and_then(|a| self.resolve(&a, depth + 1))
                .unwrap_or(here);
        }
        if file.defs.contains(name) {
            return here;
        }
        for u in file
            .uses
            .iter()
            .filter(|u| u.scope == module && u.path.last().is_some_and(|s| s == "*"))
        {
            let Some(glob) = self.absolute(&u.scope, &u.path[..u.path.len() - 1]) else {
                continue;
            };
            let Some(g) = self.modules.get(&glob) else {
                continue;
            };
            let gf = &self.files[g];
            if gf.defs.contains(name) || gf.uses.iter().any(|x| x.binds.as_deref() == Some(name)) {
                let mut path = glob.clone();
                path.push(name.to_string());
                return self.resolve(&path, depth + 1).unwrap_or(here);
            }
        }
        here
    }

    /// File-level edges with their reference counts.
    /// Whether the file is compiled for tests only (declared `#[cfg(test)] mod`, or inside one).
    fn is_test_file(&self, key: &str) -> bool {
        let module: Vec<String> = key.split("::").map(String::from).collect();
        (1..module.len()).any(|k| {
            let parent = &self.files[&self.modules[&module[..k]]];
            parent.test_children.contains(&module[k])
        })
    }

    /// File-level edges of code outside tests, with their reference counts. (Test code may use
    /// any file of its module; the top-level graph counts it too.)
    pub fn file_edges(&self) -> BTreeMap<(String, String), usize> {
        let mut edges = BTreeMap::new();
        for r in self.refs.iter().filter(|r| !r.in_test) {
            *edges.entry((r.from.clone(), r.to.clone())).or_default() += 1;
        }
        edges
    }

    /// Edges between top-level modules with their reference counts.
    pub fn top_level_edges(&self) -> BTreeMap<(String, String), usize> {
        let mut edges = BTreeMap::new();
        for r in self
            .refs
            .iter()
            .filter(|r| top_of(&r.from) != top_of(&r.to))
        {
            *edges
                .entry((top_of(&r.from).to_string(), top_of(&r.to).to_string()))
                .or_default() += 1;
        }
        edges
    }

    /// Up to three places where file (or, with `top`, module) `a` references `b`.
    pub fn examples(&self, a: &str, b: &str, top: bool) -> Vec<String> {
        let pick = |k: &str| {
            if top {
                top_of(k).to_string()
            } else {
                k.to_string()
            }
        };
        self.refs
            .iter()
            .filter(|r| pick(&r.from) == a && pick(&r.to) == b)
            .take(3)
            .map(|r| r.at.clone())
            .collect()
    }
}

fn walk(dir: &Path, module: &[String], out: &mut Vec<(Vec<String>, std::path::PathBuf)>) {
    let Ok(entries) = std::fs::read_dir(dir) else {
        return;
    };
    let mut entries: Vec<_> = entries.filter_map(Result::ok).map(|e| e.path()).collect();
    entries.sort();
    for path in entries {
        let stem = path
            .file_stem()
            .and_then(|s| s.to_str())
            .unwrap_or_default()
            .to_string();
        let mut child = module.to_vec();
        if path.is_dir() {
            child.push(stem);
            walk(&path, &child, out);
        } else if path.extension().is_some_and(|e| e == "rs") {
            if stem != "mod" {
                child.push(stem);
            }
            out.push((child, path));
        }
    }
}

/// The strongly connected components with more than one node, each sorted, in sorted order.
pub fn cycles<'a>(edges: impl Iterator<Item = &'a (String, String)>) -> Vec<Vec<String>> {
    let mut next: BTreeMap<&str, Vec<&str>> = BTreeMap::new();
    for (a, b) in edges {
        next.entry(a).or_default().push(b);
        next.entry(b).or_default();
    }
    // Kosaraju's algorithm: nodes in order of finishing, then the reversed graph in that order.
    fn finish<'a>(
        n: &'a str,
        g: &BTreeMap<&'a str, Vec<&'a str>>,
        seen: &mut BTreeSet<&'a str>,
        order: &mut Vec<&'a str>,
    ) {
        if seen.insert(n) {
            for m in &g[n] {
                finish(m, g, seen, order);
            }
            order.push(n);
        }
    }
    let (mut seen, mut order) = (BTreeSet::new(), Vec::new());
    for n in next.keys() {
        finish(n, &next, &mut seen, &mut order);
    }
    let mut back: BTreeMap<&str, Vec<&str>> = next.keys().map(|n| (*n, Vec::new())).collect();
    for (a, bs) in &next {
        for b in bs {
            back.entry(b).or_default().push(a);
        }
    }
    let mut seen = BTreeSet::new();
    let mut found = Vec::new();
    for n in order.into_iter().rev() {
        let mut component = Vec::new();
        finish(n, &back, &mut seen, &mut component);
        if component.len() > 1 {
            let mut c: Vec<String> = component.into_iter().map(String::from).collect();
            c.sort();
            found.push(c);
        }
    }
    found.sort();
    found
}
