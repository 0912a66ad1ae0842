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
///
/// Lines of ASCII text are split and read byte by byte, their numbers by
/// [`fast_float2`] (correctly rounded: the same values as `str::parse::<f64>`); a
/// field with any byte other than digits, signs, `.`, `e` or `E` (such as `inf`, `NaN`),
/// and any line with a non-ASCII character, goes through `str::parse` and Unicode
/// whitespace, as before.
pub fn parse(text: &str) -> Result<Vec<WeightedPoint>, PointsError> {
    let mut out = Vec::with_capacity(text.len() / 40);
    parse_each(text, 1, |p| out.push(p))?;
    Ok(out)
}

/// The points of `text` in order, each handed to `sink` (lines numbered from
/// `first_line`; the domain error's index counts the points of this text).
fn parse_each(
    text: &str,
    first_line: usize,
    mut sink: impl FnMut(WeightedPoint),
) -> Result<(), PointsError> {
    let bytes = text.as_bytes();
    let mut line = first_line;
    let mut at = 0;
    let mut count = 0;
    while at < bytes.len() {
        let end = memchr::memchr(b'\n', &bytes[at..]).map_or(bytes.len(), |k| at + k);
        let raw = &bytes[at..end];
        let p = if raw.is_ascii() {
            ascii_line_point(line, raw)?
        } else {
            // Cut at a `\n`, so on character boundaries.
            line_point(line, &text[at..end])?
        };
        if let Some(p) = p {
            domain::validate_weighted(count, &p)
                .map_err(|source| PointsError::Domain { line, source })?;
            count += 1;
            sink(p);
        }
        line += 1;
        at = end + 1;
    }
    Ok(())
}

/// The ASCII characters that `char::is_whitespace` accepts.
#[inline]
fn is_space(b: u8) -> bool {
    matches!(b, b' ' | b'\t' | b'\n' | b'\x0b' | b'\x0c' | b'\r')
}

/// One number field of an ASCII line: [`fast_float2`] when the field is made only of
/// the characters of decimal numbers (where it accepts exactly what `str::parse` does,
/// with the same, correctly rounded value: tested), `str::parse` otherwise.
#[inline]
fn parse_field(line: usize, f: &[u8]) -> Result<f64, PointsError> {
    let plain = f
        .iter()
        .all(|&b| b.is_ascii_digit() || matches!(b, b'.' | b'-' | b'+' | b'e' | b'E'));
    let value = if plain {
        fast_float2::parse::<f64, _>(f).ok()
    } else {
        std::str::from_utf8(f).ok().and_then(|s| s.parse().ok())
    };
    value.ok_or_else(|| PointsError::NotANumber {
        line,
        text: String::from_utf8_lossy(f).into_owned(),
    })
}

/// [`line_point`] for a line of ASCII bytes (its `\n` removed).
#[inline]
fn ascii_line_point(line: usize, raw: &[u8]) -> Result<Option<WeightedPoint>, PointsError> {
    let content = match memchr::memchr(b'#', raw) {
        Some(k) => &raw[..k],
        None => raw,
    };
    let mut fields: [&[u8]; 3] = [&[]; 3];
    let mut found = 0;
    let mut k = 0;
    let n = content.len();
    loop {
        while k < n && is_space(content[k]) {
            k += 1;
        }
        if k == n {
            break;
        }
        let start = k;
        while k < n && !is_space(content[k]) {
            k += 1;
        }
        if found < 3 {
            fields[found] = &content[start..k];
        }
        found += 1;
    }
    if found == 0 {
        return Ok(None);
    }
    if !(2..=3).contains(&found) {
        return Err(PointsError::FieldCount { line, found });
    }
    let x = parse_field(line, fields[0])?;
    let y = parse_field(line, fields[1])?;
    let w = if found == 3 {
        parse_field(line, fields[2])?
    } else {
        0.0
    };
    Ok(Some(WeightedPoint::new(x, y, w)))
}

/// [`parse`] on every core: the text is cut at line ends into pieces of about a
/// megabyte; their lines are counted, and each piece is parsed at once into its own
/// stretch of one vector of that many points, then the stretches are moved together in
/// order (a no-op when every line holds a point). Any bad line sends the whole text back
/// through [`parse`], so the error (first bad line, its number) is the sequential one.
///
/// Takes the text and frees it as soon as it is parsed: the peak is the text and the
/// points (24 bytes a line), with no other copy of them.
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
        match memchr::memchr(b'\n', &bytes[at..]) {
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
    // Lines of each piece (a last line without its `\n` counts too): at most one point
    // each.
    let lines: Vec<usize> = bounds
        .par_windows(2)
        .map(|w| {
            let piece = &bytes[w[0]..w[1]];
            memchr::memchr_iter(b'\n', piece).count()
                + usize::from(piece.last().is_some_and(|&b| b != b'\n'))
        })
        .collect();
    let mut out = vec![WeightedPoint::default(); lines.iter().sum()];
    let mut stretches = Vec::with_capacity(lines.len());
    let mut rest = out.as_mut_slice();
    for &count in &lines {
        let (stretch, tail) = rest.split_at_mut(count);
        stretches.push(stretch);
        rest = tail;
    }
    let counts: Result<Vec<usize>, PointsError> = bounds
        .par_windows(2)
        .zip(stretches)
        .map(|(w, stretch)| {
            let mut k = 0;
            parse_each(&text[w[0]..w[1]], 1, |p| {
                stretch[k] = p;
                k += 1;
            })?;
            Ok(k)
        })
        .collect();
    let Ok(counts) = counts else {
        return parse(&text);
    };
    drop(text);
    // Move the stretches together.
    let (mut from, mut to) = (0, 0);
    for (&count, &room) in counts.iter().zip(&lines) {
        if from != to {
            out.copy_within(from..from + count, to);
        }
        from += room;
        to += count;
    }
    out.truncate(to);
    out.shrink_to_fit();
    Ok(out)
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
    if let Some(p) = line_point(line, raw)? {
        domain::validate_weighted(out.len(), &p)
            .map_err(|source| PointsError::Domain { line, source })?;
        out.push(p);
    }
    Ok(())
}

/// The point of one line, if any, not yet checked against the input domain (any line
/// ending is trimmed with the other whitespace).
fn line_point(line: usize, raw: &str) -> Result<Option<WeightedPoint>, PointsError> {
    let content = raw.split('#').next().unwrap_or("").trim();
    if content.is_empty() {
        return Ok(None);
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
    Ok(Some(WeightedPoint::new(v[0], v[1], v[2])))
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
mod fast_parse_tests {
    use super::*;
    use rand::{Rng, SeedableRng};

    /// The reference: `str::parse` on the field.
    fn std_field(f: &str) -> Option<f64> {
        f.parse::<f64>().ok()
    }

    fn fast_field(f: &str) -> Option<f64> {
        parse_field(1, f.as_bytes()).ok()
    }

    fn same(f: &str) {
        let (a, b) = (std_field(f), fast_field(f));
        match (a, b) {
            (Some(a), Some(b)) if a.is_nan() && b.is_nan() => {}
            (Some(a), Some(b)) => assert_eq!(a.to_bits(), b.to_bits(), "`{f}`"),
            (None, None) => {}
            _ => panic!("`{f}`: str::parse {a:?}, fast {b:?}"),
        }
    }

    #[test]
    fn fields_parse_as_str_parse_does_on_edge_cases() {
        for f in [
            "0",
            "-0",
            "+0",
            "0.0",
            "-0.0",
            "00012",
            "1",
            "-1",
            "+1",
            ".5",
            "5.",
            "-.5",
            "+.5e-3",
            "1e5",
            "1E5",
            "1e+5",
            "1e-5",
            "1e308",
            "1.7976931348623157e308",
            "1.7976931348623159e308",
            "1e309",
            "-1e309",
            "4.9e-324",
            "5e-324",
            "2e-324",
            "3e-324",
            "1e-400",
            "2.2250738585072011e-308",
            "2.2250738585072014e-308",
            "9007199254740993",
            "9007199254740992.5",
            "0.1",
            "0.30000000000000004",
            "123456789012345678901234567890",
            "0.000000000000000000000000000001",
            "1.00000000000000011102230246251565404236316680908203125",
            "1.00000000000000011102230246251565404236316680908203124",
            "1.00000000000000011102230246251565404236316680908203126",
            "7.2057594037927933e16",
            "1e0000000000000000000001",
            "1e-0000000000000000001",
            "",
            ".",
            "-",
            "+",
            "e",
            "e5",
            ".e5",
            "1e",
            "1e+",
            "1e-",
            "--1",
            "+-1",
            "1..2",
            "1.2.3",
            "1e5e5",
            "1e5.5",
            "1-2",
            "1+",
            "0x10",
            "1_000",
            "inf",
            "-inf",
            "Infinity",
            "NaN",
            "nan",
            "+nan",
            "infinit",
            "1f",
            "1d",
            " 1",
            "1 ",
        ] {
            same(f);
        }
    }

    #[test]
    fn fields_parse_as_str_parse_does_on_random_strings() {
        let mut rng = rand_pcg::Pcg64::seed_from_u64(23);
        let alphabet = b"0123456789.-+eE";
        for _ in 0..300_000 {
            let len = rng.gen_range(0..14);
            let f: String = (0..len)
                .map(|_| {
                    // Digits most often, so that many strings are numbers.
                    let k = if rng.gen_bool(0.6) {
                        rng.gen_range(0..10)
                    } else {
                        rng.gen_range(0..alphabet.len())
                    };
                    alphabet[k] as char
                })
                .collect();
            same(&f);
        }
    }

    #[test]
    fn fields_parse_as_str_parse_does_on_random_floats() {
        let mut rng = rand_pcg::Pcg64::seed_from_u64(1);
        for k in 0..200_000 {
            let v = if k % 2 == 0 {
                f64::from_bits(rng.gen::<u64>())
            } else {
                rng.gen::<f64>() * 10f64.powi(rng.gen_range(-30..30))
            };
            if !v.is_finite() {
                continue;
            }
            for f in [
                format!("{v:?}"),
                format!("{v:e}"),
                format!("{v:.3}"),
                format!("{v:.17e}"),
                format!("{v:.25e}"),
                format!("{:.20}", v.abs().fract()),
            ] {
                same(&f);
            }
        }
    }

    /// The reference: the whole text through `str::lines` and [`parse_line`] (the parser
    /// before the byte-wise one).
    fn parse_by_lines(text: &str) -> Result<Vec<WeightedPoint>, PointsError> {
        let mut out = Vec::new();
        for (k, raw) in text.lines().enumerate() {
            parse_line(k + 1, raw, &mut out)?;
        }
        Ok(out)
    }

    #[test]
    fn texts_parse_as_line_by_line_does() {
        let mut rng = rand_pcg::Pcg64::seed_from_u64(7);
        let pieces = [
            "1", "-2.5", "3e-7", ".5", "x", "#", "# c", " ", "\t", "\r", "\x0b", "\x0c", "\u{a0}",
            "\u{2003}", "é", "inf", "NaN", "1e999", "0.1", "7", "\n", "\n", "\n", "\r\n", "1 2",
            "3 4 5", "1e",
        ];
        for _ in 0..20_000 {
            let n = rng.gen_range(0..12);
            let mut text = String::new();
            for _ in 0..n {
                text.push_str(pieces[rng.gen_range(0..pieces.len())]);
                if rng.gen_bool(0.5) {
                    text.push(' ');
                }
            }
            let (a, b) = (parse_by_lines(&text), parse(&text));
            match (&a, &b) {
                (Ok(a), Ok(b)) => assert_eq!(a, b, "{text:?}"),
                (Err(a), Err(b)) => assert_eq!(a.to_string(), b.to_string(), "{text:?}"),
                _ => panic!("{text:?}: {a:?} / {b:?}"),
            }
        }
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
        // No final line end, a non-ASCII line, blank lines at a piece's start and end.
        let mut other = text.replacen("\n170000 ", "\n\u{a0}170000 ", 1);
        let cut = (1 << 20) + other[1 << 20..].find('\n').unwrap() + 1;
        other.insert_str(cut, "\n\n\n# é\n\n");
        let other = other.trim_end().to_string();
        let (a, b) = (
            parse_parallel(other.clone()).unwrap(),
            parse(&other).unwrap(),
        );
        assert_eq!(a.len(), 200_000);
        assert_eq!(a, b);
        assert_eq!(a.capacity(), a.len());
        let bad = text.replacen("150000 ", "150000 x ", 1);
        let line = bad.lines().position(|l| l.starts_with("150000 ")).unwrap() + 1;
        match parse_parallel(bad.clone()) {
            Err(PointsError::FieldCount { line: l, found: 4 }) => assert_eq!(l, line),
            other => panic!("{other:?}"),
        }
        let bad = text.replacen("150000 ", "150000 1e+ ", 1);
        match parse_parallel(bad) {
            Err(PointsError::FieldCount { line: l, found: 4 }) => assert_eq!(l, line),
            other => panic!("{other:?}"),
        }
        let bad = text.replacen("\n150000 ", "\n150000.5.5 ", 1);
        match parse_parallel(bad) {
            Err(PointsError::NotANumber { line: l, text }) => {
                assert_eq!((l, text.as_str()), (line, "150000.5.5"))
            }
            other => panic!("{other:?}"),
        }
    }
}
