//! Weighted points: one `x y w` per line, whitespace separated; `#` starts a comment;
//! blank lines are ignored. The weight may be omitted (`x y` means weight 0).

use crate::predicates::{domain, InputError, WeightedPoint};

/// A malformed points file.
#[derive(Debug, thiserror::Error)]
pub enum PointsError {
    #[error("line {line}: expected `x y [w]`, found {found} field(s)")]
    FieldCount { line: usize, found: usize },
    #[error("line {line}: `{text}` is not a number")]
    NotANumber { line: usize, text: String },
    #[error("line {line}: {source}")]
    Domain { line: usize, source: InputError },
}

/// Parses the points format. The error names the first bad line (1-based).
pub fn parse(text: &str) -> Result<Vec<WeightedPoint>, PointsError> {
    let mut out = Vec::new();
    for (k, raw) in text.lines().enumerate() {
        parse_line(k + 1, raw, &mut out)?;
    }
    Ok(out)
}

/// [`parse`] on every core: the text is cut at line ends into pieces of about a
/// megabyte, parsed at once and joined in order. Any bad line sends the whole text back
/// through [`parse`], so the error (first bad line, its number) is the sequential one.
///
/// Takes the text and frees it before joining the pieces, so the peak is the text and
/// the points, or the points twice, whichever is larger.
pub fn parse_parallel(text: String) -> Result<Vec<WeightedPoint>, PointsError> {
    use rayon::prelude::*;
    const PIECE: usize = 1 << 20;
    if text.len() < 2 * PIECE {
        return parse(&text);
    }
    let bytes = text.as_bytes();
    let mut bounds = vec![0];
    let mut at = PIECE;
    while at < bytes.len() {
        match bytes[at..].iter().position(|&b| b == b'\n') {
            Some(k) => {
                at += k + 1;
                bounds.push(at);
                at += PIECE;
            }
            None => break,
        }
    }
    if *bounds.last().expect("starts with 0") < bytes.len() {
        bounds.push(bytes.len());
    }
    let pieces: Result<Vec<Vec<WeightedPoint>>, PointsError> = bounds
        .par_windows(2)
        .map(|w| parse(&text[w[0]..w[1]]))
        .collect();
    match pieces {
        Ok(pieces) => {
            drop(text);
            Ok(pieces.concat())
        }
        Err(_) => parse(&text),
    }
}

/// [`parse`] reading line by line, so a large file is never held in memory whole. The
/// outer error is a read failure (including invalid UTF-8), the inner one a bad line.
pub fn parse_reader<R: std::io::BufRead>(
    mut reader: R,
) -> std::io::Result<Result<Vec<WeightedPoint>, PointsError>> {
    let mut out = Vec::new();
    let mut buf = String::new();
    let mut line = 0;
    loop {
        buf.clear();
        if reader.read_line(&mut buf)? == 0 {
            return Ok(Ok(out));
        }
        line += 1;
        if let Err(e) = parse_line(line, &buf, &mut out) {
            return Ok(Err(e));
        }
    }
}

/// Parses one line (any line ending is trimmed with the other whitespace) onto `out`.
fn parse_line(line: usize, raw: &str, out: &mut Vec<WeightedPoint>) -> Result<(), PointsError> {
    let content = raw.split('#').next().unwrap_or("").trim();
    if content.is_empty() {
        return Ok(());
    }
    let mut fields = [""; 3];
    let mut found = 0;
    for f in content.split_whitespace() {
        if found < 3 {
            fields[found] = f;
        }
        found += 1;
    }
    if !(2..=3).contains(&found) {
        return Err(PointsError::FieldCount { line, found });
    }
    let mut v = [0.0f64; 3];
    for (slot, f) in v.iter_mut().zip(&fields[..found]) {
        *slot = f.parse().map_err(|_| PointsError::NotANumber {
            line,
            text: f.to_string(),
        })?;
    }
    let p = WeightedPoint::new(v[0], v[1], v[2]);
    domain::validate_weighted(out.len(), &p)
        .map_err(|source| PointsError::Domain { line, source })?;
    out.push(p);
    Ok(())
}

/// Writes points in the same format, shortest round-trip decimals.
pub fn write(points: &[WeightedPoint]) -> String {
    let mut s = String::new();
    for p in points {
        s.push_str(&format!("{:?} {:?} {:?}\n", p.x, p.y, p.w));
    }
    s
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn parses_comments_blanks_and_optional_weight() {
        let pts = parse("# header\n1 2 3\n\n 4.5 -6 # no weight\n").unwrap();
        assert_eq!(
            pts,
            vec![
                WeightedPoint::new(1.0, 2.0, 3.0),
                WeightedPoint::new(4.5, -6.0, 0.0)
            ]
        );
    }

    #[test]
    fn errors_name_the_line() {
        let e = parse("1 2 3\n1 2 3 4\n").unwrap_err();
        assert!(matches!(e, PointsError::FieldCount { line: 2, found: 4 }));
        let e = parse("1 2 3\n\n1 x 3\n").unwrap_err();
        assert!(e.to_string().starts_with("line 3:"), "{e}");
        let e = parse("1 2 NaN\n").unwrap_err();
        assert!(matches!(e, PointsError::Domain { line: 1, .. }), "{e}");
        let e = parse("1 1e200 0\n").unwrap_err();
        assert!(e.to_string().contains("outside the input domain"), "{e}");
    }

    #[test]
    fn reader_agrees_with_parse() {
        let text = "# h\r\n1 2 3\r\n\n 4.5 -6 # c\n7 8";
        let r = parse_reader(text.as_bytes()).unwrap().unwrap();
        assert_eq!(r, parse(text).unwrap());
        let e = parse_reader("1 2\n1 2 3 4\n".as_bytes())
            .unwrap()
            .unwrap_err();
        assert!(matches!(e, PointsError::FieldCount { line: 2, found: 4 }));
        assert!(parse_reader(&b"1 2\n\xff 3\n"[..]).is_err());
    }

    #[test]
    fn write_round_trips() {
        let pts = vec![
            WeightedPoint::new(0.1, 1e-100, -3.0),
            WeightedPoint::new(1.0 / 3.0, 2.0, 0.0),
        ];
        assert_eq!(parse(&write(&pts)).unwrap(), pts);
    }
}

#[cfg(test)]
mod parallel_tests {
    use super::*;

    /// Large enough to be cut into pieces: the same points as the sequential parse, and
    /// a bad line far into the text gets its own line number.
    #[test]
    fn the_parallel_parse_is_the_sequential_one() {
        let mut text = String::new();
        for k in 0..200_000u32 {
            text.push_str(&format!("{} {}.5 {}\n", k, k % 977, k % 13));
            if k % 1000 == 0 {
                text.push_str("# a comment\n\n");
            }
        }
        assert!(text.len() > 2 << 20, "{}", text.len());
        assert_eq!(parse_parallel(text.clone()).unwrap(), parse(&text).unwrap());
        let bad = text.replacen("150000 ", "150000 x ", 1);
        let line = bad.lines().position(|l| l.starts_with("150000 ")).unwrap() + 1;
        match parse_parallel(bad.clone()) {
            Err(PointsError::FieldCount { line: l, found: 4 }) => assert_eq!(l, line),
            other => panic!("{other:?}"),
        }
    }
}
