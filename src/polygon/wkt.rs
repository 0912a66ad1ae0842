//! WKT `POLYGON ((x y, ...), (x y, ...))`: the first ring is the outer one. Keywords are
//! case-insensitive; `Z`, `M`, `ZM` and extra ordinates are accepted and dropped.

use super::error::DomainError;
use super::format::ShapeFormat;
use super::scan::Cursor;
use super::Domain;
use crate::predicates::Point2;

impl Domain {
    /// Reads a WKT `POLYGON`.
    ///
    /// # Errors
    /// [`DomainError::Parse`] with line and column, or a validation error of
    /// [`Domain::new`].
    pub fn from_wkt(text: &str) -> Result<Domain, DomainError> {
        let mut rings = parse(text)?.into_iter();
        let outer = rings.next().unwrap_or_default();
        Domain::new(outer, rings.collect())
    }
}

fn parse(text: &str) -> Result<Vec<Vec<Point2>>, DomainError> {
    let mut c = Cursor::new(text, 0, text.len(), ShapeFormat::Wkt);
    c.skip_ws();
    let start = c.i;
    let keyword = c.word();
    if !keyword.eq_ignore_ascii_case("POLYGON") {
        let found = if keyword.is_empty() {
            c.found()
        } else {
            format!("`{keyword}`")
        };
        let hint = if keyword.eq_ignore_ascii_case("MULTIPOLYGON") {
            " (a domain is one polygon)"
        } else {
            ""
        };
        return Err(c.error_at(start, format!("expected POLYGON, found {found}{hint}")));
    }
    c.skip_ws();
    let tag_at = c.i;
    let tag = c.word();
    if tag.eq_ignore_ascii_case("EMPTY") {
        return Err(c.error_at(tag_at, "POLYGON EMPTY has no outer ring"));
    }
    if !(tag.is_empty() || ["Z", "M", "ZM"].iter().any(|t| tag.eq_ignore_ascii_case(t))) {
        return Err(c.error_at(tag_at, format!("expected `(`, Z, M or ZM, found `{tag}`")));
    }
    c.skip_ws();
    c.expect_byte(b'(')?;
    let mut rings = Vec::new();
    loop {
        c.skip_ws();
        c.expect_byte(b'(')?;
        rings.push(ring(&mut c)?);
        c.skip_ws();
        match c.peek() {
            Some(b',') => c.i += 1,
            Some(b')') => {
                c.i += 1;
                break;
            }
            _ => return Err(c.error(format!("expected `,` or `)`, found {}", c.found()))),
        }
    }
    c.skip_ws();
    if c.peek() == Some(b';') {
        c.i += 1;
        c.skip_ws();
    }
    if !c.at_end() {
        return Err(c.error(format!("unexpected {} after the polygon", c.found())));
    }
    Ok(rings)
}

/// Points up to and including the closing `)`.
fn ring(c: &mut Cursor<'_>) -> Result<Vec<Point2>, DomainError> {
    let mut points = Vec::new();
    loop {
        c.skip_ws();
        let x = c.expect_number("an x coordinate")?;
        c.skip_ws();
        let y = c.expect_number("a y coordinate")?;
        points.push(Point2::new(x, y));
        // Up to two more ordinates (z, m), ignored.
        for _ in 0..2 {
            c.skip_ws();
            if c.number().is_none() {
                break;
            }
        }
        c.skip_ws();
        match c.peek() {
            Some(b',') => c.i += 1,
            Some(b')') => {
                c.i += 1;
                return Ok(points);
            }
            _ => return Err(c.error(format!("expected `,` or `)`, found {}", c.found()))),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn polygon_with_hole_and_dimensions() {
        let d = Domain::from_wkt(
            "polygon z ((0 0 1, 10 0 1, 10 10 1, 0 10 1, 0 0 1),\n (2 2 0, 2 4 0, 4 4 0, 2 2 0));",
        )
        .unwrap();
        assert_eq!(d.outer().len(), 4);
        assert_eq!(d.holes().len(), 1);
        assert_eq!(d.area(), 98.0);
    }

    #[test]
    fn errors_say_where() {
        let e = Domain::from_wkt("POLYGON ((0 0, 1 0,\n 1 x, 0 0))").unwrap_err();
        assert_eq!(
            e.to_string(),
            "WKT, line 2, column 4: expected a y coordinate, found `x, 0 0))`"
        );
        let e = Domain::from_wkt("MULTIPOLYGON (((0 0, 1 0, 1 1)))").unwrap_err();
        assert!(e.to_string().contains("one polygon"), "{e}");
        let e = Domain::from_wkt("POLYGON EMPTY").unwrap_err();
        assert!(e.to_string().contains("EMPTY"), "{e}");
        let e = Domain::from_wkt("POLYGON ((0 0, 1 0, 1 1)) x").unwrap_err();
        assert!(e.to_string().contains("after the polygon"), "{e}");
    }
}
