//! One located problem of a data file ([`Diagnostic`]), in a leaf file: the loader returns them
//! and the typed tree access ([`super::walk`]) collects them.

use std::fmt;

/// One problem in a data file, located by line, column and YAML path.
///
/// Displays as `file:line:column: path: message`, e.g.
/// ``flipper_topolino.yaml:12:3: hydrodynamics.X_qabq: unknown key, did you mean `X_qabsq`?``.
/// Lines and columns are 1-based; list indices in paths are 0-based (`hull_sections[0]` is the
/// first section). A missing key is reported at the position of the mapping that should hold it.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Diagnostic {
    /// The file name as given to the loader.
    pub file: String,
    /// 1-based line.
    pub line: usize,
    /// 1-based column (in characters).
    pub column: usize,
    /// YAML path of the value concerned (`hydrodynamics.X_qabq`, `hull_sections[3].breadth`);
    /// empty for problems of the document as a whole (YAML syntax).
    pub path: String,
    /// What is wrong.
    pub message: String,
}

impl fmt::Display for Diagnostic {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}:{}:{}: ", self.file, self.line, self.column)?;
        if !self.path.is_empty() {
            write!(f, "{}: ", self.path)?;
        }
        f.write_str(&self.message)
    }
}
