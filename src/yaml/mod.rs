//! YAML error messages in one shape: `file:line:column: message`, with the source snippet that
//! serde-saphyr draws and, for a misspelt key, the nearest valid name; and the bounded read of
//! the input files ([`read_input`]).

use std::io::Read;
use std::path::Path;

pub mod schema_check;
pub mod tree;

/// Largest campaign file read [bytes] (8 MiB).
pub const MAX_CAMPAIGN_BYTES: u64 = 8 << 20;
/// Largest vessel data file read [bytes] (8 MiB).
pub const MAX_VESSEL_BYTES: u64 = 8 << 20;
/// Largest reference file read [bytes] (64 MiB).
pub const MAX_REFERENCE_BYTES: u64 = 64 << 20;

/// Reads an input file of at most `max_bytes` bytes. What is not a regular file (a directory,
/// a device such as `/dev/zero`, a FIFO, a socket) is refused from its metadata, before it is
/// opened (opening a FIFO would wait for a writer); a larger file is refused from its size, and
/// a file that grows while it is read stops at `max_bytes + 1` bytes and is refused too. The
/// errors are `std::io::Error`s of kind `InvalidInput` whose text says what is wrong.
pub fn read_input(path: &Path, max_bytes: u64) -> std::io::Result<Vec<u8>> {
    let meta = std::fs::metadata(path)?;
    if !meta.is_file() {
        return Err(invalid(format!(
            "not a regular file ({})",
            file_kind(&meta.file_type())
        )));
    }
    let too_large = |size: u64| {
        invalid(format!(
            "the file has {size} bytes, more than the {} MiB an input file may have",
            max_bytes >> 20
        ))
    };
    if meta.len() > max_bytes {
        return Err(too_large(meta.len()));
    }
    let mut bytes = Vec::with_capacity(meta.len() as usize);
    std::fs::File::open(path)?
        .take(max_bytes + 1)
        .read_to_end(&mut bytes)?;
    if bytes.len() as u64 > max_bytes {
        return Err(too_large(bytes.len() as u64));
    }
    Ok(bytes)
}

fn invalid(message: String) -> std::io::Error {
    std::io::Error::new(std::io::ErrorKind::InvalidInput, message)
}

/// What a file that is not a regular file is, for an error message.
fn file_kind(t: &std::fs::FileType) -> &'static str {
    #[cfg(unix)]
    {
        use std::os::unix::fs::FileTypeExt;
        if t.is_char_device() {
            return "a character device";
        }
        if t.is_block_device() {
            return "a block device";
        }
        if t.is_fifo() {
            return "a FIFO";
        }
        if t.is_socket() {
            return "a socket";
        }
    }
    if t.is_dir() {
        "a directory"
    } else {
        "not a file"
    }
}

/// The options every input YAML file is read with: only `true` and `false` are booleans (the
/// YAML 1.1 words `yes`, `no`, `on`, `off`, `y`, `n` are strings, so `control: off` is the word
/// `off`, and `cross_flow: yes` is an error rather than `true`), in campaigns as in vessel files.
pub fn options() -> serde_saphyr::Options {
    let mut options = serde_saphyr::Options::default();
    options.strict_booleans = true;
    options
}

/// Describes a serde-saphyr error for a user: `file:line:column: message` followed by the
/// snippet, with "did you mean" added to unknown-field errors.
pub fn describe(file: &str, e: &serde_saphyr::Error) -> String {
    describe_at(file, e, "")
}

/// [`describe`] with the YAML path of the key or value the error is about, when the caller knows
/// it: `file:line:column: path: message` and the snippet.
pub fn describe_at(file: &str, e: &serde_saphyr::Error, path: &str) -> String {
    let text = e.to_string();
    let mut lines = text.lines();
    let first = lines.next().unwrap_or_default();
    let message = reader_message(first);
    let words = product_words(message);
    let raw = message;
    let message = with_suggestion(&words);
    let position = e
        .location()
        .map(|l| format!("{}:{}", l.line(), l.column()))
        .map_or_else(String::new, |p| format!("{p}:"));
    // The snippet repeats the reader's message under the caret: in the product's words too.
    let snippet: Vec<String> = lines
        .map(|l| l.replace("<input>", file).replace(raw, &words))
        .collect();
    let message = if path.is_empty() {
        message
    } else {
        format!("{path}: {message}")
    };
    if snippet.is_empty() {
        format!("{file}:{position} {message}")
    } else {
        format!("{file}:{position} {message}\n{}", snippet.join("\n"))
    }
}

/// The message of the first line of a serde-saphyr error, without its `error: line X column Y: `
/// head.
fn reader_message(first: &str) -> &str {
    let message = first.strip_prefix("error: ").unwrap_or(first);
    message
        .split_once(": ")
        .filter(|(head, _)| head.starts_with("line "))
        .map_or(message, |(_, m)| m)
}

/// A serde-saphyr error's message alone, in the product's words, with "did you mean" for a
/// misspelt key: no position (the caller places it), no snippet, no trailing " at line X".
pub fn plain_message(e: &serde_saphyr::Error) -> String {
    let text = e.to_string();
    let message = reader_message(text.lines().next().unwrap_or_default());
    let message = message
        .rfind(" at line ")
        .map_or(message, |i| &message[..i]);
    with_suggestion(&product_words(message))
}

/// A YAML reader's message in the product's words: the reader's advice to its own programmer
/// ("set DuplicateKeyPolicy in Options", "use from_str_multiple", "use Option<String>",
/// "rejected by the configured policy") replaced by what is wrong with the file.
pub fn product_words(message: &str) -> String {
    if message.contains("multiple YAML documents") || message.contains("multiple found") {
        return "the file holds one YAML document, found another one (`---`)".to_string();
    }
    if let Some(rest) = message.strip_prefix("duplicate mapping key") {
        let key = rest
            .split_once(", set DuplicateKeyPolicy")
            .map_or("", |(k, _)| k)
            .trim_start_matches(':')
            .trim();
        return if key.is_empty() || key == "''" {
            "duplicate key: a key may appear once in a mapping".to_string()
        } else {
            format!("duplicate key `{key}`: a key may appear once in a mapping")
        };
    }
    if message.contains("cannot deserialize null into string") {
        return "expected text, found nothing (an empty value)".to_string();
    }
    if message.contains("cannot deserialize null; use Option<char>") {
        return "expected a character, found nothing (an empty value)".to_string();
    }
    if let Some(rest) = message.strip_prefix("non-finite float ")
        && let Some(value) = rest.strip_suffix(" rejected by the configured policy")
    {
        return format!("{value} is not a finite number");
    }
    if message.contains("merge keys are not allowed by configured policy") {
        return "YAML merge keys (`<<`) are not allowed".to_string();
    }
    message
        .replace(" by configured policy", "")
        .replace(" by the configured policy", "")
}

/// The 1-based line and column (in characters) of the first byte of `bytes` that is not
/// UTF-8, if there is one.
pub fn first_invalid_utf8(bytes: &[u8]) -> Option<(usize, usize)> {
    let e = std::str::from_utf8(bytes).err()?;
    let valid = &bytes[..e.valid_up_to()];
    let line = 1 + valid.iter().filter(|&&b| b == b'\n').count();
    let start = valid.iter().rposition(|&b| b == b'\n').map_or(0, |i| i + 1);
    let column = 1 + std::str::from_utf8(&valid[start..]).map_or(0, |t| t.chars().count());
    Some((line, column))
}

/// Adds "did you mean `x`?" to serde's "unknown field `a`, expected one of `b`, `c`" messages.
pub fn with_suggestion(message: &str) -> String {
    let Some(rest) = message.strip_prefix("unknown field `") else {
        return message.to_string();
    };
    let Some((bad, expected)) = rest.split_once('`') else {
        return message.to_string();
    };
    let candidates: Vec<&str> = expected.split('`').skip(1).step_by(2).collect();
    match nearest(bad, &candidates) {
        Some(best) => format!("{message}; did you mean `{best}`?"),
        None => message.to_string(),
    }
}

/// The candidate closest to `word`, if it is close enough to be a likely misspelling: at most
/// max(1, len/3) edits, ignoring case (a pure case difference counts as the smallest distance).
pub fn nearest<'k>(word: &str, candidates: &[&'k str]) -> Option<&'k str> {
    let lower = word.to_lowercase();
    let limit = (word.chars().count() / 3).max(1);
    candidates
        .iter()
        .map(|c| {
            let d = edit_distance(&lower, &c.to_lowercase());
            // Break ties towards the candidate that also matches the case.
            (d, edit_distance(word, c), *c)
        })
        .filter(|(d, _, _)| *d <= limit)
        .min_by_key(|(d, exact, _)| (*d, *exact))
        .map(|(_, _, c)| c)
}

/// Optimal-string-alignment distance: insertions, deletions, substitutions and transpositions of
/// adjacent characters each cost 1 (`kxz` -> `kzx` is one edit).
pub fn edit_distance(a: &str, b: &str) -> usize {
    let a: Vec<char> = a.chars().collect();
    let b: Vec<char> = b.chars().collect();
    // rows[i][j] = distance between a[..i] and b[..j]; three rows are enough.
    let mut before = vec![0usize; b.len() + 1];
    let mut prev: Vec<usize> = (0..=b.len()).collect();
    let mut cur = vec![0usize; b.len() + 1];
    for i in 1..=a.len() {
        cur[0] = i;
        for j in 1..=b.len() {
            let cost = usize::from(a[i - 1] != b[j - 1]);
            let mut d = (prev[j] + 1).min(cur[j - 1] + 1).min(prev[j - 1] + cost);
            if i > 1 && j > 1 && a[i - 1] == b[j - 2] && a[i - 2] == b[j - 1] {
                d = d.min(before[j - 2] + 1);
            }
            cur[j] = d;
        }
        std::mem::swap(&mut before, &mut prev);
        std::mem::swap(&mut prev, &mut cur);
    }
    prev[b.len()]
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn suggests_the_nearest_field() {
        let m = with_suggestion("unknown field `bow_dge`, expected one of `t_s`, `bow_deg`, `rpm`");
        assert!(m.ends_with("did you mean `bow_deg`?"), "{m}");
        assert_eq!(
            with_suggestion("unknown field `zzzzzz`, expected `t_s`"),
            "unknown field `zzzzzz`, expected `t_s`"
        );
    }

    #[test]
    fn error_names_file_line_and_column() {
        #[derive(Debug, serde::Deserialize)]
        #[serde(deny_unknown_fields)]
        #[allow(dead_code)]
        struct S {
            t_s: f64,
        }
        let e = serde_saphyr::from_str::<Vec<S>>("- {t_s: 1}\n- {t_z: 2}\n").unwrap_err();
        let d = describe("s.yaml", &e);
        assert!(d.starts_with("s.yaml:2:"), "{d}");
        assert!(
            d.contains("unknown field `t_z`") && d.contains("did you mean `t_s`?"),
            "{d}"
        );
    }

    #[test]
    fn messages_speak_of_the_file_not_of_the_library() {
        #[derive(Debug, serde::Deserialize)]
        #[allow(dead_code)]
        struct S {
            a: String,
        }
        for (text, want) in [
            (
                "a: x\na: y\n",
                "duplicate key `a`: a key may appear once in a mapping",
            ),
            ("a: x\n---\na: y\n", "the file holds one YAML document"),
            ("a: ~\n", "expected text, found nothing"),
        ] {
            let e = serde_saphyr::from_str_with_options::<S>(text, options()).unwrap_err();
            let d = describe("s.yaml", &e);
            assert!(d.contains(want), "{text:?}: {d}");
            for library in [
                "DuplicateKeyPolicy",
                "from_str_multiple",
                "Option<",
                "policy",
            ] {
                assert!(!d.contains(library), "{text:?}: {d}");
            }
        }
        assert_eq!(first_invalid_utf8(b"ab\ncd\xffe"), Some((2, 3)));
        assert_eq!(first_invalid_utf8(b"\xc3\xa9\xff"), Some((1, 2)));
    }

    #[test]
    fn edit_distance_counts_transpositions_once() {
        assert_eq!(edit_distance("abc", "acb"), 1);
        assert_eq!(edit_distance("kitten", "sitting"), 3);
    }
}
