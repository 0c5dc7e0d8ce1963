//! Plain-text per-vertex overlays: one number a line; `#` starts a comment, blank lines are skipped.

use super::{content_lines, parse_f64, push_f64, ParseError};

pub(crate) fn read_overlay(content: &[u8]) -> Result<Vec<f64>, ParseError> {
    let mut values = Vec::new();
    for item in content_lines(content) {
        let (line, text) = item?;
        let mut words = text.split(|c: char| c.is_ascii_whitespace() || c == ',');
        let w = words.next().unwrap_or("");
        if words.any(|w| !w.is_empty()) {
            return Err(ParseError::line(
                line,
                format!("expected one value, found {text:?}"),
            ));
        }
        let v =
            parse_f64(w).ok_or_else(|| ParseError::line(line, format!("{w:?} is not a number")))?;
        values.push(v);
    }
    if values.is_empty() {
        return Err(ParseError::file("the file holds no values"));
    }
    Ok(values)
}

pub(crate) fn write_overlay(values: &[f64]) -> Vec<u8> {
    let mut out = Vec::with_capacity(values.len() * 20);
    for &v in values {
        push_f64(&mut out, v);
        out.push(b'\n');
    }
    out
}
