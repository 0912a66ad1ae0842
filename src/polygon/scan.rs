//! A byte cursor for the text formats (WKT, SVG attributes) that knows its position.

use super::error::{DomainError, TextPosition};
use super::format::ShapeFormat;

pub(crate) struct Cursor<'a> {
    /// The whole document, for positions.
    doc: &'a str,
    /// Where the scanned text ends in `doc`.
    end: usize,
    pub(crate) i: usize,
    format: ShapeFormat,
}

impl<'a> Cursor<'a> {
    /// Scans `doc[start..end]`.
    pub(crate) fn new(doc: &'a str, start: usize, end: usize, format: ShapeFormat) -> Self {
        Cursor {
            doc,
            end,
            i: start,
            format,
        }
    }

    pub(crate) fn error_at(&self, at: usize, message: impl Into<String>) -> DomainError {
        DomainError::parse(
            self.format,
            Some(TextPosition::of_offset(self.doc, at)),
            message,
        )
    }

    pub(crate) fn error(&self, message: impl Into<String>) -> DomainError {
        self.error_at(self.i, message)
    }

    pub(crate) fn peek(&self) -> Option<u8> {
        (self.i < self.end).then(|| self.doc.as_bytes()[self.i])
    }

    pub(crate) fn at_end(&self) -> bool {
        self.i >= self.end
    }

    pub(crate) fn skip_ws(&mut self) {
        while self.peek().is_some_and(|c| c.is_ascii_whitespace()) {
            self.i += 1;
        }
    }

    /// The next few characters, for messages.
    pub(crate) fn found(&self) -> String {
        if self.at_end() {
            return "the end".to_string();
        }
        let rest = &self.doc[self.i..self.end];
        let word: String = rest.chars().take(12).collect();
        format!("`{word}`")
    }

    /// A decimal number `[+-]digits[.digits][e[+-]digits]` (also `.5`, `5.`); the
    /// exponent is taken only when digits follow it, so `2e` leaves the `e`.
    pub(crate) fn number(&mut self) -> Option<f64> {
        let b = self.doc.as_bytes();
        let start = self.i;
        let mut j = self.i;
        let digit = |j: usize| j < self.end && b[j].is_ascii_digit();
        if j < self.end && (b[j] == b'+' || b[j] == b'-') {
            j += 1;
        }
        let mut digits = 0;
        while digit(j) {
            j += 1;
            digits += 1;
        }
        if j < self.end && b[j] == b'.' {
            j += 1;
            while digit(j) {
                j += 1;
                digits += 1;
            }
        }
        if digits == 0 {
            return None;
        }
        if j < self.end && (b[j] == b'e' || b[j] == b'E') {
            let mut k = j + 1;
            if k < self.end && (b[k] == b'+' || b[k] == b'-') {
                k += 1;
            }
            if digit(k) {
                while digit(k) {
                    k += 1;
                }
                j = k;
            }
        }
        let value = self.doc[start..j].parse().ok()?;
        self.i = j;
        Some(value)
    }

    /// [`Cursor::number`] or an error naming `what`.
    pub(crate) fn expect_number(&mut self, what: &str) -> Result<f64, DomainError> {
        self.number()
            .ok_or_else(|| self.error(format!("expected {what}, found {}", self.found())))
    }

    /// Consumes `c` or fails.
    pub(crate) fn expect_byte(&mut self, c: u8) -> Result<(), DomainError> {
        if self.peek() == Some(c) {
            self.i += 1;
            Ok(())
        } else {
            Err(self.error(format!("expected `{}`, found {}", c as char, self.found())))
        }
    }

    /// An ASCII word of letters (empty if none).
    pub(crate) fn word(&mut self) -> &'a str {
        let start = self.i;
        while self.peek().is_some_and(|c| c.is_ascii_alphabetic()) {
            self.i += 1;
        }
        &self.doc[start..self.i]
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn numbers(s: &str) -> Vec<f64> {
        let mut c = Cursor::new(s, 0, s.len(), ShapeFormat::Svg);
        let mut out = Vec::new();
        loop {
            c.skip_ws();
            if c.peek() == Some(b',') {
                c.i += 1;
                c.skip_ws();
            }
            match c.number() {
                Some(v) => out.push(v),
                None => break,
            }
        }
        out
    }

    #[test]
    fn svg_style_numbers() {
        assert_eq!(numbers("1,2 -3.5e2"), vec![1.0, 2.0, -350.0]);
        assert_eq!(numbers("10-5.5.5"), vec![10.0, -5.5, 0.5]);
        assert_eq!(numbers("+.5 5. 1E+1"), vec![0.5, 5.0, 10.0]);
        let mut c = Cursor::new("2e", 0, 2, ShapeFormat::Svg);
        assert_eq!(c.number(), Some(2.0));
        assert_eq!(c.i, 1);
    }

    #[test]
    fn positions_are_line_and_column() {
        let doc = "ab\ncdé\nf";
        assert_eq!(
            TextPosition::of_offset(doc, 0),
            TextPosition { line: 1, column: 1 }
        );
        assert_eq!(
            TextPosition::of_offset(doc, doc.find('f').unwrap()),
            TextPosition { line: 3, column: 1 }
        );
        let after_e = doc.find('é').unwrap() + 'é'.len_utf8();
        assert_eq!(
            TextPosition::of_offset(doc, after_e),
            TextPosition { line: 2, column: 4 }
        );
    }
}
