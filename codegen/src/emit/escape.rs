//! How text that comes from outside the emitter — a model's path, its title, the
//! descriptions and units of its parameters and inputs — is written into each artefact.
//!
//! One rule per kind of place, and every such text goes through one of them:
//!
//! - [`rust_comment`]: a `//` or `///` line of generated Rust (also `#[doc]` strings,
//!   which the printer writes as `///` lines);
//! - [`matlab_comment`]: a `%` comment of the M-file;
//! - [`toml_string`]: a basic string of a `Cargo.toml`;
//! - [`markdown_text`] and [`markdown_code`]: running text and code spans of a Markdown
//!   document, [`markdown_cell`] a table cell;
//! - [`xml_attribute`]: an attribute value of `modelDescription.xml`;
//! - [`html_text`]: text and attribute values of an HTML page (`kanesim animate`), and
//!   [`json_in_script`]: JSON data inside its `<script>` element.
//!
//! Rust string literals are written by `quote`/`{:?}`, which escape every character
//! themselves; JSON by `serde_json`; CSV headers by the CSV writer's quoting.
//!
//! The common core is [`visible`]: a line break or any other character that could end a
//! comment, hide text (text-direction overrides) or that a format cannot hold (control
//! characters in XML) — the characters the language refuses in its strings,
//! [`is_hazardous`] — is written as a visible escape `\u{…}` (`\n`, `\r` and `\t` by
//! their short names), so the line stays one line and says what was there.

pub use modeldsl::is_hazardous;

/// `text` with every [hazardous](is_hazardous) character written as a visible escape
/// (`\n`, `\r`, `\t`, else `\u{XXXX}`), and a backslash that would start such an escape
/// doubled so that the escapes cannot be forged.
pub fn visible(text: &str) -> String {
    let mut out = String::with_capacity(text.len());
    for c in text.chars() {
        match c {
            '\n' => out.push_str("\\n"),
            '\r' => out.push_str("\\r"),
            '\t' => out.push_str("\\t"),
            '\\' => out.push_str("\\\\"),
            c if is_hazardous(c) => out.push_str(&format!("\\u{{{:04X}}}", c as u32)),
            c => out.push(c),
        }
    }
    out
}

/// `text` for a Rust line comment (`//`, `///`, `//!`): one line, no character rustc
/// refuses or warns about in a comment.
pub fn rust_comment(text: &str) -> String {
    visible(text)
}

/// `text` for a MATLAB/Octave `%` comment: one line. The comment's `%` is the caller's;
/// a block-comment marker (`%{` alone on a line) cannot arise because the text never
/// starts a line.
pub fn matlab_comment(text: &str) -> String {
    visible(text)
}

/// `text` as the contents of a TOML basic string (between `"` and `"`).
pub fn toml_string(text: &str) -> String {
    let mut out = String::with_capacity(text.len());
    for c in text.chars() {
        match c {
            '"' => out.push_str("\\\""),
            '\\' => out.push_str("\\\\"),
            '\n' => out.push_str("\\n"),
            '\r' => out.push_str("\\r"),
            '\t' => out.push_str("\\t"),
            c if c.is_control() => out.push_str(&format!("\\u{:04X}", c as u32)),
            c => out.push(c),
        }
    }
    out
}

/// `text` for running Markdown text: one line, hazardous characters made visible.
pub fn markdown_text(text: &str) -> String {
    visible(text)
}

/// `text` as a Markdown table cell: one line, and a `|` cannot end the cell.
pub fn markdown_cell(text: &str) -> String {
    visible(text).replace('|', "\\|")
}

/// `text` as a Markdown code span, backticks included: the fence is one backtick longer
/// than the longest run of backticks in the text, padded with spaces when the text
/// starts or ends with one.
pub fn markdown_code(text: &str) -> String {
    let body = visible(text);
    let mut longest = 0;
    let mut run = 0;
    for c in body.chars() {
        run = if c == '`' { run + 1 } else { 0 };
        longest = longest.max(run);
    }
    let fence = "`".repeat(longest + 1);
    if body.starts_with('`') || body.ends_with('`') {
        format!("{fence} {body} {fence}")
    } else {
        format!("{fence}{body}{fence}")
    }
}

/// `text` as an XML attribute value (between double quotes): markup characters as
/// entities, line breaks and tabs as character references, and characters XML 1.0
/// cannot hold at all made visible.
pub fn xml_attribute(text: &str) -> String {
    let mut out = String::with_capacity(text.len());
    for c in text.chars() {
        match c {
            '&' => out.push_str("&amp;"),
            '<' => out.push_str("&lt;"),
            '>' => out.push_str("&gt;"),
            '"' => out.push_str("&quot;"),
            '\'' => out.push_str("&apos;"),
            '\n' => out.push_str("&#10;"),
            '\r' => out.push_str("&#13;"),
            '\t' => out.push_str("&#9;"),
            c if is_hazardous(c) => out.push_str(&format!("\\u{{{:04X}}}", c as u32)),
            c => out.push(c),
        }
    }
    out
}

/// `text` as HTML text or a double-quoted attribute value: markup characters as
/// entities, and [hazardous](is_hazardous) characters made [visible].
pub fn html_text(text: &str) -> String {
    let mut out = String::with_capacity(text.len());
    for c in visible(text).chars() {
        match c {
            '&' => out.push_str("&amp;"),
            '<' => out.push_str("&lt;"),
            '>' => out.push_str("&gt;"),
            '"' => out.push_str("&quot;"),
            '\'' => out.push_str("&#39;"),
            c => out.push(c),
        }
    }
    out
}

/// JSON text (as `serde_json` writes it) made safe as the contents of a `<script>`
/// element: `<`, `>` and `&` as `\u003c`, `\u003e`, `\u0026` (so neither `</script`
/// nor `<!--` can occur), and the line separators U+2028 and U+2029 as `\u2028` and
/// `\u2029`. Outside strings JSON has none of these characters, and inside a string
/// each escape reads back as the character, so `JSON.parse` gives the same value.
pub fn json_in_script(json: &str) -> String {
    let mut out = String::with_capacity(json.len());
    for c in json.chars() {
        match c {
            '<' => out.push_str("\\u003c"),
            '>' => out.push_str("\\u003e"),
            '&' => out.push_str("\\u0026"),
            '\u{2028}' => out.push_str("\\u2028"),
            '\u{2029}' => out.push_str("\\u2029"),
            c => out.push(c),
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn line_breaks_and_hidden_characters_become_visible() {
        assert_eq!(visible("a\nb\r\tc"), "a\\nb\\r\\tc");
        assert_eq!(
            visible("x\u{0}y\u{1b}z\u{7f}"),
            "x\\u{0000}y\\u{001B}z\\u{007F}"
        );
        assert_eq!(visible("\u{202E}evil\u{2028}"), "\\u{202E}evil\\u{2028}");
        assert_eq!(visible("C:\\n"), "C:\\\\n");
        assert_eq!(visible("µ·√ plain"), "µ·√ plain");
        for c in (0u32..0x110000).filter_map(char::from_u32) {
            let line = visible(&c.to_string());
            assert!(!line.chars().any(is_hazardous), "{c:?}");
        }
    }

    #[test]
    fn each_artefact_keeps_its_quoting() {
        assert_eq!(toml_string("a\"b\\c\nd"), "a\\\"b\\\\c\\nd");
        assert_eq!(toml_string("\u{1}"), "\\u0001");
        assert_eq!(markdown_cell("a|b\nc"), "a\\|b\\nc");
        assert_eq!(markdown_code("a`b"), "``a`b``");
        assert_eq!(markdown_code("`x"), "`` `x ``");
        assert_eq!(markdown_code("plain"), "`plain`");
        assert_eq!(
            xml_attribute("<a href=\"x\">&'\n\u{0}"),
            "&lt;a href=&quot;x&quot;&gt;&amp;&apos;&#10;\\u{0000}"
        );
    }

    #[test]
    fn html_keeps_markup_out() {
        assert_eq!(
            html_text("<b a=\"x\">&'\n"),
            "&lt;b a=&quot;x&quot;&gt;&amp;&#39;\\n"
        );
        assert_eq!(
            json_in_script("{\"a\":\"</script><!--\u{2028}&\"}"),
            r#"{"a":"\u003c/script\u003e\u003c!--\u2028\u0026"}"#
        );
    }

    /// Reads back the escapes of a JSON string's contents: `\\` and `\uXXXX`.
    fn unescape(s: &str) -> String {
        let mut out = String::new();
        let mut it = s.chars();
        while let Some(c) = it.next() {
            if c != '\\' {
                out.push(c);
                continue;
            }
            match it.next() {
                Some('u') => {
                    let hex: String = it.by_ref().take(4).collect();
                    let code = u32::from_str_radix(&hex, 16).unwrap();
                    out.push(char::from_u32(code).unwrap());
                }
                Some(other) => out.push(other),
                None => panic!("a lone backslash"),
            }
        }
        out
    }

    proptest::proptest! {
        #[test]
        fn neither_the_script_nor_the_markup_can_be_ended(text in "\\PC*", raw in ".*") {
            for s in [text, raw] {
                // As inside a JSON string: a backslash is doubled.
                let json = s.replace('\\', "\\\\");
                let safe = json_in_script(&json);
                let forbidden = ['<', '>', '&', '\u{2028}', '\u{2029}'];
                proptest::prop_assert!(!safe.contains(forbidden), "{safe:?}");
                proptest::prop_assert_eq!(unescape(&safe), s.clone());
                let html = html_text(&s);
                proptest::prop_assert!(!html.contains(['<', '>', '"', '\'']), "{html:?}");
                proptest::prop_assert!(!html.chars().any(is_hazardous));
            }
        }
    }
}
