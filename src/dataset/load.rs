//! The loader's entry points and the types it returns.

use std::collections::BTreeMap;
use std::path::Path;

use sha2::{Digest, Sha256};

use crate::physics::vessel::{DeriveError, Vessel};

pub use super::diagnostic::Diagnostic;
use super::walk::Diagnostics;
use super::{read, validate};

/// Why a data file could not be loaded.
#[derive(Debug, thiserror::Error)]
pub enum DatasetError {
    /// The file could not be read.
    #[error("{file}: cannot read the vessel data file: {source}")]
    Io {
        file: String,
        #[source]
        source: std::io::Error,
    },
    /// The file was read but is not a valid data set; every problem found is listed.
    #[error("{}", invalid_summary(file, diagnostics))]
    Invalid {
        file: String,
        diagnostics: Vec<Diagnostic>,
    },
}

fn invalid_summary(file: &str, diagnostics: &[Diagnostic]) -> String {
    let n = diagnostics.len();
    let mut text = format!(
        "{file}: invalid vessel data set ({n} problem{})",
        if n == 1 { "" } else { "s" }
    );
    for d in diagnostics {
        text.push('\n');
        text.push_str(&d.to_string());
    }
    text
}

/// A validated vessel with what the file says about itself.
#[derive(Debug, Clone)]
pub struct LoadedVessel {
    /// The validated data set with every derived quantity.
    pub vessel: Vessel,
    /// Warnings (docs/vessel-format.md Sec. 5): reported, loading continued.
    pub warnings: Vec<Diagnostic>,
    /// Hydrodynamic keys absent from the file, defaulted to 0, in the order of the key table.
    pub defaulted: Vec<String>,
    /// The `provenance` section: label -> origin of the value (empty when absent).
    pub provenance: BTreeMap<String, String>,
    /// `vessel.description`.
    pub description: Option<String>,
    /// `vessel.sources`.
    pub sources: Vec<String>,
    /// SHA-256 of the file's bytes, lower-case hex.
    pub sha256: String,
}

/// Reads, checks and derives a vessel from a data file (format: `docs/vessel-format.md`).
/// Diagnostics name the file as `path` is written.
pub fn load_vessel(path: &Path) -> Result<LoadedVessel, DatasetError> {
    let file = path.display().to_string();
    let bytes = crate::yaml::read_input(path, crate::yaml::MAX_VESSEL_BYTES).map_err(|source| {
        DatasetError::Io {
            file: file.clone(),
            source,
        }
    })?;
    let text = match std::str::from_utf8(&bytes) {
        Ok(text) => text,
        Err(e) => {
            let valid = &bytes[..e.valid_up_to()];
            let line = 1 + valid.iter().filter(|&&b| b == b'\n').count();
            let line_start = valid.iter().rposition(|&b| b == b'\n').map_or(0, |i| i + 1);
            let column = 1 + String::from_utf8_lossy(&valid[line_start..])
                .chars()
                .count();
            let mut out = Diagnostics::new(&file);
            out.push(
                crate::yaml::tree::Pos { line, column },
                "",
                "the file is not UTF-8 text",
            );
            return Err(DatasetError::Invalid {
                file,
                diagnostics: out.into_sorted(),
            });
        }
    };
    load_text(text, &file, sha256_hex(&bytes))
}

/// As [`load_vessel`], for text already in memory; `file_name` is used in the diagnostics.
pub fn parse_vessel(text: &str, file_name: &str) -> Result<LoadedVessel, DatasetError> {
    load_text(text, file_name, sha256_hex(text.as_bytes()))
}

fn load_text(text: &str, file: &str, sha256: String) -> Result<LoadedVessel, DatasetError> {
    let mut errors = Diagnostics::new(file);
    let invalid = |errors: Diagnostics| DatasetError::Invalid {
        file: file.to_string(),
        diagnostics: errors.into_sorted(),
    };
    let root = match crate::yaml::tree::parse(text) {
        Ok(root) => root,
        Err(e) => {
            errors.push(e.pos, "", format!("YAML syntax error: {}", e.message));
            return Err(invalid(errors));
        }
    };
    // Pass 1: structure and types (rules 1-2). Pass 2: values (rules 3-7, warnings).
    let read = read::read(&root, &mut errors);
    let mut warnings = Diagnostics::new(file);
    validate::validate(&read, &mut errors, &mut warnings);
    if !errors.list.is_empty() {
        return Err(invalid(errors));
    }
    let read::Read {
        data,
        defaulted,
        provenance,
        description,
        sources,
        ..
    } = read;
    // Rules 5 and 6 have been checked, so this cannot fail; report it properly if it does.
    let mut vessel = Vessel::new(data).map_err(|e| {
        let path = match e {
            DeriveError::SingularInertia => "hydrodynamics",
            DeriveError::NoSelfPropulsion => "propeller.kt",
        };
        errors.push(
            crate::yaml::tree::Pos { line: 1, column: 1 },
            path,
            e.to_string(),
        );
        invalid(std::mem::replace(&mut errors, Diagnostics::new(file)))
    })?;
    crate::physics::ballast::attach(&mut vessel);
    Ok(LoadedVessel {
        vessel,
        warnings: warnings.into_sorted(),
        defaulted,
        provenance,
        description,
        sources,
        sha256,
    })
}

fn sha256_hex(bytes: &[u8]) -> String {
    Sha256::digest(bytes)
        .iter()
        .map(|b| format!("{b:02x}"))
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    fn diagnostic() -> Diagnostic {
        Diagnostic {
            file: "flipper_topolino.yaml".into(),
            line: 12,
            column: 3,
            path: "hydrodynamics.X_qabq".into(),
            message: "unknown key, did you mean `X_qabsq`?".into(),
        }
    }

    #[test]
    fn diagnostic_displays_file_line_column_path_message() {
        assert_eq!(
            diagnostic().to_string(),
            "flipper_topolino.yaml:12:3: hydrodynamics.X_qabq: unknown key, did you mean `X_qabsq`?"
        );
        let whole = Diagnostic {
            path: String::new(),
            message: "YAML syntax error: x".into(),
            ..diagnostic()
        };
        assert_eq!(
            whole.to_string(),
            "flipper_topolino.yaml:12:3: YAML syntax error: x"
        );
    }

    #[test]
    fn invalid_lists_every_diagnostic_on_its_own_line() {
        let second = Diagnostic {
            line: 40,
            path: "mass.kxx".into(),
            message: "must be > 0, found -1".into(),
            ..diagnostic()
        };
        let e = DatasetError::Invalid {
            file: "flipper_topolino.yaml".into(),
            diagnostics: vec![diagnostic(), second],
        };
        let text = e.to_string();
        let lines: Vec<&str> = text.lines().collect();
        assert_eq!(lines.len(), 3);
        assert_eq!(
            lines[0],
            "flipper_topolino.yaml: invalid vessel data set (2 problems)"
        );
        assert!(lines[1].starts_with("flipper_topolino.yaml:12:3: hydrodynamics.X_qabq:"));
        assert_eq!(
            lines[2],
            "flipper_topolino.yaml:40:3: mass.kxx: must be > 0, found -1"
        );
    }

    #[test]
    fn sha256_is_lower_case_hex() {
        assert_eq!(
            sha256_hex(b"abc"),
            "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad"
        );
    }

    #[test]
    fn missing_file_is_an_io_error_naming_the_file() {
        let e = load_vessel(Path::new("no/such/vessel.yaml")).unwrap_err();
        assert!(matches!(e, DatasetError::Io { .. }));
        assert!(
            e.to_string()
                .starts_with("no/such/vessel.yaml: cannot read")
        );
    }
}
