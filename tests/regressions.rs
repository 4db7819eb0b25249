//! The regression corpus of `tests/regressions/`: reproducers of hostile or careless input, each
//! a campaign whose leading comment lines say how to run it and what must happen:
//!
//! ```yaml
//! # args: --list                  arguments after `subsim run FILE --out DIR` (optional)
//! # exit: 2                       the exit code
//! # expect: FILE:8:9: yaml.path: message    a line standard error must contain (repeatable)
//! # expect-stdout: text           a text standard output must contain (repeatable)
//! ```
//!
//! The campaigns name the shipped vessel by its path relative to the corpus folder, and the
//! fuzz test (`tests/fuzz.rs`) starts its campaign mutations from them.

mod common;

use common::{root, stderr, subsim, tempdir};

/// The corpus campaigns, in name order.
fn corpus() -> Vec<std::path::PathBuf> {
    let mut files: Vec<_> = std::fs::read_dir(root().join("tests/regressions"))
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|x| x == "yaml"))
        .collect();
    files.sort();
    files
}

#[test]
fn every_reproducer_of_the_corpus_behaves_as_its_header_says() {
    let dir = tempdir("regressions");
    let files = corpus();
    assert!(files.len() >= 15, "{files:?}");
    let mut failures = Vec::new();
    for file in &files {
        let text = std::fs::read_to_string(file).unwrap();
        let directive = |key: &str| -> Vec<String> {
            text.lines()
                .take_while(|l| l.starts_with('#'))
                .filter_map(|l| l.strip_prefix(&format!("# {key}: ")))
                .map(str::to_string)
                .collect()
        };
        let out = dir.join(file.file_stem().unwrap());
        let mut args = vec![
            "run".to_string(),
            file.display().to_string(),
            "--out".to_string(),
            out.display().to_string(),
        ];
        for a in directive("args") {
            args.extend(a.split_whitespace().map(str::to_string));
        }
        let exit: Vec<i32> = directive("exit")
            .iter()
            .map(|e| e.parse().unwrap())
            .collect();
        assert_eq!(exit.len(), 1, "{}: one `# exit:` line", file.display());
        let args: Vec<&str> = args.iter().map(String::as_str).collect();
        let started = std::time::Instant::now();
        let o = subsim(&args);
        let (e, stdout) = (stderr(&o), String::from_utf8_lossy(&o.stdout).into_owned());
        let name = file.file_name().unwrap().to_string_lossy();
        if o.status.code() != Some(exit[0]) {
            failures.push(format!(
                "{name}: exit {:?}, expected {}: {e}",
                o.status.code(),
                exit[0]
            ));
        }
        for want in directive("expect") {
            if !e.contains(&want) {
                failures.push(format!("{name}: stderr lacks `{want}`:\n{e}"));
            }
        }
        for want in directive("expect-stdout") {
            if !stdout.contains(&want) {
                failures.push(format!("{name}: stdout lacks `{want}`"));
            }
        }
        if started.elapsed().as_secs() > 30 {
            failures.push(format!("{name}: took {:?}", started.elapsed()));
        }
    }
    assert!(failures.is_empty(), "{}", failures.join("\n\n"));
}
