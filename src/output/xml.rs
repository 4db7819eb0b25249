//! XML escaping, for every writer of XML or SVG text (JUnit, the report's charts): the five
//! special characters, line breaks and tabs in attributes as character references, and any
//! character XML 1.0 cannot carry replaced by U+FFFD.

/// `s` escaped for a double-quoted attribute value (`& < > " '`, line breaks and tabs as
/// character references, so that attribute-value normalisation keeps them).
pub fn attribute(s: &str) -> String {
    escape(s, true)
}

/// `s` escaped for element text (`& < >`, and a bare CR as a reference).
pub fn text(s: &str) -> String {
    escape(s, false)
}

fn escape(s: &str, in_attribute: bool) -> String {
    let mut out = String::with_capacity(s.len());
    for c in s.chars() {
        match c {
            '&' => out.push_str("&amp;"),
            '<' => out.push_str("&lt;"),
            '>' => out.push_str("&gt;"),
            '"' if in_attribute => out.push_str("&quot;"),
            '\'' if in_attribute => out.push_str("&apos;"),
            // Attribute-value normalization would turn these into spaces; a bare CR in text
            // would become LF.
            '\n' if in_attribute => out.push_str("&#10;"),
            '\t' if in_attribute => out.push_str("&#9;"),
            '\r' => out.push_str("&#13;"),
            c if is_xml_char(c) => out.push(c),
            _ => out.push('\u{FFFD}'),
        }
    }
    out
}

/// Whether XML 1.0 can carry `c` (production `Char`; Rust chars are never surrogates).
fn is_xml_char(c: char) -> bool {
    matches!(c, '\t' | '\n' | '\r' | '\u{20}'..='\u{FFFD}' | '\u{10000}'..)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn text_and_attributes_escape_what_each_must() {
        assert_eq!(text("a < b & \"c\"\r"), "a &lt; b &amp; \"c\"&#13;");
        assert_eq!(
            attribute("it's \"x\"\n\t>"),
            "it&apos;s &quot;x&quot;&#10;&#9;&gt;"
        );
        assert_eq!(text("bell\u{7}"), "bell\u{FFFD}");
    }
}
