//! `report.pdf`: the written `report.html` printed to A4 by headless Chromium (`subsim report
//! DIR --pdf`, `subsim run ... --pdf`), so that a nightly mail can carry the report as a PDF.
//! The page's print CSS does the layout (A4, 12 mm margins, no orphaned heading or row);
//! Chromium adds no header or footer.
//!
//! Rules:
//! - The browser is `$SUBSIM_CHROMIUM` when set and not empty (a path, or a name looked up on
//!   `PATH`), else the first of [`BROWSERS`] found on `PATH`. No browser is an error that names
//!   what was looked for ([`PdfError::NoBrowser`]); subsim never downloads one.
//! - Chromium runs headless without its sandbox (CI containers often run as root, where the
//!   sandbox refuses to start; the page is subsim's own self-contained file with no script
//!   beyond the table sorter and no network access), with a fresh profile in a temporary
//!   folder that is removed afterwards, and at most [`TIMEOUT_S`] seconds (then it is killed).
//! - The PDF is printed to a temporary file in the output folder and renamed to `report.pdf`
//!   only when Chromium exited successfully and the file is a PDF (starts with `%PDF-`), so a
//!   reader never sees a half-written or stale-but-renamed file; the temporary file is removed
//!   on every failure.
//!
//! This module only runs a program and moves a file; it knows nothing of the report model.

use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};
use std::sync::atomic::{AtomicU64, Ordering};
use std::time::{Duration, Instant};

/// The flags headless Chromium runs with here (no sandbox: CI runs as root; no network, updates
/// or first-run dialogs; no header or footer on the printed pages). The browser tests use them
/// too.
pub const HEADLESS_FLAGS: &[&str] = &[
    "--headless",
    "--no-sandbox",
    "--disable-gpu",
    "--disable-background-networking",
    "--disable-component-update",
    "--disable-sync",
    "--no-first-run",
    "--no-default-browser-check",
    "--no-pdf-header-footer",
];

/// The environment variable that names the browser.
pub const BROWSER_ENV: &str = "SUBSIM_CHROMIUM";

/// The browser names looked for on `PATH`, in this order.
pub const BROWSERS: [&str; 3] = ["chromium", "chromium-browser", "google-chrome"];

/// Longest a browser may take to print [s].
pub const TIMEOUT_S: u64 = 300;

static NEXT_SEQ: AtomicU64 = AtomicU64::new(0);

/// Why the PDF could not be written (the command exits 4, an output failure).
#[derive(Debug, thiserror::Error)]
pub enum PdfError {
    /// No browser to print with.
    #[error(
        "{}: cannot print the report: {looked}; install Chromium (e.g. `apt-get install chromium`) or set {BROWSER_ENV} to the browser's path",
        pdf.display()
    )]
    NoBrowser { pdf: PathBuf, looked: String },
    /// The browser ran but did not print a PDF.
    #[error("{}: {browser} did not print the report: {why}", pdf.display())]
    Browser {
        pdf: PathBuf,
        browser: String,
        why: String,
    },
    /// A file operation failed.
    #[error("{}: cannot {action}: {source}", pdf.display())]
    Io {
        pdf: PathBuf,
        action: String,
        #[source]
        source: std::io::Error,
    },
}

/// The browser to print with: `$SUBSIM_CHROMIUM` (`env`), else the first of [`BROWSERS`] on
/// `path` (a `PATH` value). `Err` says what was looked for.
pub fn find_browser(
    env: Option<&std::ffi::OsStr>,
    path: Option<&std::ffi::OsStr>,
) -> Result<PathBuf, String> {
    let on_path = |name: &Path| -> Option<PathBuf> {
        if name.components().count() > 1 {
            return is_executable(name).then(|| name.to_path_buf());
        }
        std::env::split_paths(path?)
            .map(|d| d.join(name))
            .find(|p| is_executable(p))
    };
    match env.filter(|v| !v.is_empty()) {
        Some(v) => on_path(Path::new(v)).ok_or_else(|| {
            format!(
                "{BROWSER_ENV}={} is not an executable file (nor a program on PATH)",
                Path::new(v).display()
            )
        }),
        None => BROWSERS
            .iter()
            .find_map(|n| on_path(Path::new(n)))
            .ok_or_else(|| {
                format!(
                    "no headless Chromium found: none of {} is on PATH and {BROWSER_ENV} is not set",
                    BROWSERS.join(", ")
                )
            }),
    }
}

fn is_executable(p: &Path) -> bool {
    use std::os::unix::fs::PermissionsExt;
    std::fs::metadata(p).is_ok_and(|m| m.is_file() && m.permissions().mode() & 0o111 != 0)
}

/// Removes a file or folder when dropped (best effort), unless disarmed.
struct Scratch(Option<PathBuf>);

impl Drop for Scratch {
    fn drop(&mut self) {
        if let Some(p) = self.0.take() {
            let _ = if p.is_dir() {
                std::fs::remove_dir_all(&p)
            } else {
                std::fs::remove_file(&p)
            };
        }
    }
}

/// Prints `dir/report.html` to `dir/report.pdf` with the browser of the environment
/// ([`find_browser`]); returns the PDF's path.
pub fn write_pdf(dir: &Path) -> Result<PathBuf, PdfError> {
    let pdf = dir.join("report.pdf");
    let browser = find_browser(
        std::env::var_os(BROWSER_ENV).as_deref(),
        std::env::var_os("PATH").as_deref(),
    )
    .map_err(|looked| PdfError::NoBrowser {
        pdf: pdf.clone(),
        looked,
    })?;
    print_pdf(&browser, &dir.join("report.html"), &pdf)?;
    Ok(pdf)
}

/// Prints the page `html` to `pdf` with `browser`, atomically (module doc).
pub fn print_pdf(browser: &Path, html: &Path, pdf: &Path) -> Result<(), PdfError> {
    let io = |action: &str, source| PdfError::Io {
        pdf: pdf.to_path_buf(),
        action: action.to_string(),
        source,
    };
    let page = std::path::absolute(html).map_err(|e| io("resolve the page's path", e))?;
    if !page.is_file() {
        return Err(io(
            &format!("print `{}`", page.display()),
            std::io::Error::new(std::io::ErrorKind::NotFound, "no such page"),
        ));
    }
    let seq = NEXT_SEQ.fetch_add(1, Ordering::Relaxed);
    let tag = format!("{}-{seq}", std::process::id());
    let mut tmp_name = pdf.file_name().unwrap_or_default().to_os_string();
    tmp_name.push(format!(".tmp-{tag}"));
    let tmp = std::path::absolute(pdf.with_file_name(tmp_name))
        .map_err(|e| io("resolve the temporary file's path", e))?;
    let profile = std::env::temp_dir().join(format!("subsim-chromium-{tag}"));
    let _profile = Scratch(Some(profile.clone()));
    let mut tmp_guard = Scratch(Some(tmp.clone()));
    let name = browser.display().to_string();
    let failed = |why: String| PdfError::Browser {
        pdf: pdf.to_path_buf(),
        browser: name.clone(),
        why,
    };

    let mut child = Command::new(browser)
        .args(HEADLESS_FLAGS)
        .arg(format!("--user-data-dir={}", profile.display()))
        .arg(format!("--print-to-pdf={}", tmp.display()))
        .arg(url_of(&page))
        .stdin(Stdio::null())
        .stdout(Stdio::null())
        .stderr(Stdio::piped())
        .spawn()
        .map_err(|e| failed(format!("cannot start it: {e}")))?;
    // The messages are read on a thread so that a chatty browser never blocks on a full pipe.
    let stderr = child.stderr.take();
    let log = std::thread::spawn(move || {
        let mut text = String::new();
        if let Some(mut s) = stderr {
            let _ = std::io::Read::read_to_string(&mut s, &mut text);
        }
        text
    });
    let t0 = Instant::now();
    let status = loop {
        match child.try_wait() {
            Ok(Some(status)) => break status,
            Ok(None) if t0.elapsed() > Duration::from_secs(TIMEOUT_S) => {
                let _ = child.kill();
                let _ = child.wait();
                return Err(failed(format!("no PDF after {TIMEOUT_S} s (killed)")));
            }
            Ok(None) => std::thread::sleep(Duration::from_millis(50)),
            Err(e) => return Err(failed(format!("cannot wait for it: {e}"))),
        }
    };
    let log = log.join().unwrap_or_default();
    let tail = || {
        let lines: Vec<&str> = log.lines().filter(|l| !l.trim().is_empty()).collect();
        let tail = lines[lines.len().saturating_sub(3)..].join(" | ");
        if tail.is_empty() {
            String::new()
        } else {
            format!(" ({tail})")
        }
    };
    if !status.success() {
        return Err(failed(format!("it exited with {status}{}", tail())));
    }
    let mut head = [0u8; 5];
    let is_pdf = std::fs::File::open(&tmp)
        .and_then(|mut f| std::io::Read::read_exact(&mut f, &mut head))
        .is_ok()
        && &head == b"%PDF-";
    if !is_pdf {
        return Err(failed(format!("it wrote no PDF file{}", tail())));
    }
    std::fs::rename(&tmp, pdf)
        .map_err(|e| io(&format!("rename `{}` into place", tmp.display()), e))?;
    tmp_guard.0 = None;
    Ok(())
}

/// `file://` URL of an absolute path, with the characters a URL path cannot hold escaped.
fn url_of(path: &Path) -> String {
    let mut url = String::from("file://");
    for b in path.to_string_lossy().bytes() {
        match b {
            b'A'..=b'Z' | b'a'..=b'z' | b'0'..=b'9' | b'/' | b'-' | b'_' | b'.' | b'~' => {
                url.push(b as char)
            }
            _ => url.push_str(&format!("%{b:02X}")),
        }
    }
    url
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::ffi::OsStr;

    #[test]
    fn the_override_wins_and_a_missing_browser_is_named() {
        // /bin/sh exists everywhere: found by path and by name on PATH.
        let sh = find_browser(Some(OsStr::new("/bin/sh")), None).unwrap();
        assert_eq!(sh, PathBuf::from("/bin/sh"));
        let by_name = find_browser(Some(OsStr::new("sh")), Some(OsStr::new("/bin"))).unwrap();
        assert_eq!(by_name, PathBuf::from("/bin/sh"));
        let e = find_browser(Some(OsStr::new("/nonexistent/chrome")), None).unwrap_err();
        assert!(e.contains("SUBSIM_CHROMIUM=/nonexistent/chrome"), "{e}");
        // An empty override is no override.
        let e = find_browser(Some(OsStr::new("")), Some(OsStr::new("/nonexistent"))).unwrap_err();
        assert!(
            e.contains("chromium, chromium-browser, google-chrome"),
            "{e}"
        );
        let e = find_browser(None, None).unwrap_err();
        assert!(e.contains("none of chromium"), "{e}");
    }

    #[test]
    fn urls_escape_what_a_path_may_hold() {
        assert_eq!(
            url_of(Path::new("/tmp/a b/r#1%.html")),
            "file:///tmp/a%20b/r%231%25.html"
        );
    }

    #[test]
    fn a_browser_that_prints_nothing_leaves_no_file() {
        let dir = std::env::temp_dir().join(format!("subsim-pdf-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let html = dir.join("report.html");
        std::fs::write(&html, "<html></html>").unwrap();
        let pdf = dir.join("report.pdf");
        // `true` exits 0 without writing anything.
        let t = find_browser(
            Some(OsStr::new("true")),
            std::env::var_os("PATH").as_deref(),
        );
        if let Ok(t) = t {
            let e = print_pdf(&t, &html, &pdf).unwrap_err();
            assert!(e.to_string().contains("wrote no PDF file"), "{e}");
        }
        let left: Vec<_> = std::fs::read_dir(&dir).unwrap().flatten().collect();
        assert_eq!(left.len(), 1, "only the page is left: {left:?}");
        std::fs::remove_dir_all(&dir).unwrap();
    }
}
