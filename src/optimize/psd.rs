//! Particle-size distributions (PSD): the law the sampled radii must follow.
//!
//! A [`Psd`] is a finite mixture of disjoint pieces, each a probability (by count) and a
//! radius interval `[lo, hi]` in which the radius is uniform; a degenerate interval
//! `lo == hi` is a point mass. Its cumulative distribution is therefore piecewise linear
//! (with jumps at point masses), which is exactly what both input forms describe:
//!
//! - the spec string `p1:a1-b1,p2:a2-b2,...` ([`Psd::parse`]; paper eq. 10 is
//!   `0.5:20-30,0.4:30-80,0.1:80-150`) or a preset name ([`PRESETS`]);
//! - a CSV of the cumulative distribution, `radius,F` per line ([`Psd::from_cdf_csv`]).
//!
//! ```
//! use powerpack::optimize::Psd;
//! let psd = Psd::parse("paper")?;
//! assert_eq!(psd.to_string(), "0.5:20-30,0.4:30-80,0.1:80-150");
//! assert_eq!(psd.cdf(30.0), 0.5);
//! assert_eq!(psd.quantile(0.5), 30.0);
//! assert_eq!((psd.min_radius(), psd.max_radius()), (20.0, 150.0));
//! # Ok::<(), powerpack::optimize::PsdError>(())
//! ```

use std::fmt;
use std::path::Path;

/// How far the probabilities of a spec may sum from 1, and how far a CDF may start
/// from 0 or end from 1.
pub const PROBABILITY_TOLERANCE: f64 = 1e-9;

/// The named presets, `(name, spec)`.
///
/// - `paper`: the paper's eq. 10;
/// - `small-rich`: more small particles (the paper's Fig. 9 shows these pack denser);
/// - `mono40`: every radius 40 (a point mass);
/// - `uniform`: one interval over the paper's whole range;
/// - `trimodal`: three narrow peaks (our choice for the paper's three-peak case of
///   Fig. 9, whose exact values the paper does not give): 40% in 20-25, 35% in 55-65,
///   25% in 120-135, spanning the same range as `paper`.
pub const PRESETS: &[(&str, &str)] = &[
    ("paper", "0.5:20-30,0.4:30-80,0.1:80-150"),
    ("small-rich", "0.7:20-30,0.2:30-80,0.1:80-150"),
    ("mono40", "1:40-40"),
    ("uniform", "1:20-150"),
    ("trimodal", "0.4:20-25,0.35:55-65,0.25:120-135"),
];

/// Where in the input a value came from: the 1-based interval of a spec, or the 1-based
/// line of a CDF file.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Location {
    Interval(usize),
    Line(usize),
}

impl fmt::Display for Location {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Location::Interval(k) => write!(f, "interval {k}"),
            Location::Line(k) => write!(f, "line {k}"),
        }
    }
}

/// Why a particle-size distribution was rejected. Every message names the place.
#[derive(Debug, thiserror::Error)]
pub enum PsdError {
    #[error("empty particle-size distribution: {what}")]
    Empty { what: &'static str },
    #[error("line {line}, column {column}: expected {expected}, found `{found}`")]
    Syntax {
        line: usize,
        column: usize,
        found: String,
        expected: &'static str,
    },
    #[error(
        "the probabilities sum to {sum}, but they must sum to 1 (within 1e-9); \
         probabilities are fractions by count"
    )]
    ProbabilitySum { sum: f64 },
    #[error("interval {interval}: probability {value} is not a finite number in [0, 1]")]
    BadProbability { interval: usize, value: f64 },
    #[error("{location}: radius {value} is not a positive finite number")]
    BadRadius { location: Location, value: f64 },
    #[error("interval {interval} ({lo}-{hi}) is inverted: its lower end is above its upper end")]
    InvertedInterval { interval: usize, lo: f64, hi: f64 },
    #[error(
        "intervals {first} ({first_lo}-{first_hi}) and {second} ({second_lo}-{second_hi}) \
         overlap; intervals may touch but not overlap"
    )]
    Overlap {
        first: usize,
        first_lo: f64,
        first_hi: f64,
        second: usize,
        second_lo: f64,
        second_hi: f64,
    },
    #[error(
        "line {line}: {what} decreases from {previous} to {value}; a CDF must be non-decreasing"
    )]
    CdfNotMonotone {
        line: usize,
        what: &'static str,
        previous: f64,
        value: f64,
    },
    #[error("line {line}: the CDF must start at F = 0 (within 1e-9), found F = {value}")]
    CdfStart { line: usize, value: f64 },
    #[error("line {line}: the CDF must end at F = 1 (within 1e-9), found F = {value}")]
    CdfEnd { line: usize, value: f64 },
    #[error(
        "unknown PSD preset `{name}`; known presets: {known} \
         (or give a spec like `0.5:20-30,0.5:30-80`)"
    )]
    UnknownPreset { name: String, known: String },
    #[error("cannot read PSD file {path}: {source}")]
    Io {
        path: String,
        source: std::io::Error,
    },
}

/// One piece: probability `p` (by count), radius uniform in `[lo, hi]`, `cum` the mass
/// of the pieces before it.
#[derive(Clone, Copy, Debug, PartialEq)]
struct Piece {
    lo: f64,
    hi: f64,
    p: f64,
    cum: f64,
}

impl Piece {
    fn is_point(&self) -> bool {
        self.lo == self.hi
    }

    /// The fraction of this piece's mass at radii `<= r` (`< r` when `strict`).
    fn fraction_below(&self, r: f64, strict: bool) -> f64 {
        if self.is_point() {
            let counts = if strict { r > self.lo } else { r >= self.lo };
            f64::from(u8::from(counts))
        } else {
            ((r - self.lo) / (self.hi - self.lo)).clamp(0.0, 1.0)
        }
    }
}

/// A particle-size distribution: disjoint pieces sorted by radius, radius uniform in
/// each (see the module documentation). Probabilities are kept as given; every query
/// divides by their sum (within 1e-9 of 1), so the distribution is consistent.
#[derive(Clone, Debug, PartialEq)]
pub struct Psd {
    pieces: Vec<Piece>,
    total: f64,
}

/// A raw piece before validation of the whole set: 1-based source index.
struct Raw {
    index: usize,
    lo: f64,
    hi: f64,
    p: f64,
}

impl Psd {
    /// Parses a spec string `p1:a1-b1,p2:a2-b2,...` or a preset name ([`PRESETS`]).
    /// Whitespace around items and numbers is ignored; the intervals may come in any
    /// order, must not overlap (touching is fine) and may be degenerate (`1:40-40`);
    /// probabilities of 0 are accepted and dropped.
    ///
    /// # Errors
    /// [`PsdError::Syntax`] with the column of the bad item, [`PsdError::BadProbability`],
    /// [`PsdError::BadRadius`], [`PsdError::InvertedInterval`], [`PsdError::Overlap`],
    /// [`PsdError::ProbabilitySum`], [`PsdError::UnknownPreset`] (text without `:`),
    /// [`PsdError::Empty`].
    pub fn parse(spec: &str) -> Result<Psd, PsdError> {
        let text = spec.trim();
        if text.is_empty() {
            return Err(PsdError::Empty {
                what: "the spec is blank",
            });
        }
        if !text.contains(':') {
            return Psd::preset(text).ok_or_else(|| PsdError::UnknownPreset {
                name: text.to_string(),
                known: preset_names().join(", "),
            });
        }
        let mut raws = Vec::new();
        let mut offset = 0;
        for (k, item) in spec.split(',').enumerate() {
            let column = offset + 1 + (item.len() - item.trim_start().len());
            offset += item.len() + 1;
            raws.push(parse_item(k + 1, item, column)?);
        }
        Psd::from_raw(raws)
    }

    /// A PSD from `(lo, hi, probability)` triples, validated as [`Psd::parse`] does
    /// (errors name the 1-based position in `bins`).
    ///
    /// # Errors
    /// [`PsdError::BadProbability`], [`PsdError::BadRadius`],
    /// [`PsdError::InvertedInterval`], [`PsdError::Overlap`],
    /// [`PsdError::ProbabilitySum`], or [`PsdError::Empty`] for no bins.
    pub fn from_bins(bins: &[(f64, f64, f64)]) -> Result<Psd, PsdError> {
        if bins.is_empty() {
            return Err(PsdError::Empty { what: "no bins" });
        }
        let raws = bins
            .iter()
            .enumerate()
            .map(|(k, &(lo, hi, p))| check_interval(k + 1, lo, hi, p))
            .collect::<Result<Vec<Raw>, PsdError>>()?;
        Psd::from_raw(raws)
    }

    /// The preset of that name, if any ([`PRESETS`]).
    pub fn preset(name: &str) -> Option<Psd> {
        PRESETS
            .iter()
            .find(|(n, _)| *n == name)
            .map(|(_, spec)| Psd::parse(spec).expect("presets are valid specs"))
    }

    /// Reads a piecewise-linear cumulative distribution: one `radius,F` a line (comma or
    /// whitespace separated), radii positive and non-decreasing, `F` non-decreasing from
    /// 0 to 1 (each end within 1e-9). Two lines with the same radius make a jump (a point
    /// mass). `#` starts a comment; blank lines and a first line starting with a letter
    /// (a header) are skipped.
    ///
    /// # Errors
    /// [`PsdError::Syntax`], [`PsdError::BadRadius`], [`PsdError::CdfNotMonotone`],
    /// [`PsdError::CdfStart`], [`PsdError::CdfEnd`] naming the line (1-based), or
    /// [`PsdError::Empty`] for fewer than two points.
    pub fn from_cdf_csv(text: &str) -> Result<Psd, PsdError> {
        let mut points: Vec<(usize, f64, f64)> = Vec::new();
        let mut seen_content = false;
        for (k, raw) in text.lines().enumerate() {
            let line = k + 1;
            let content = raw.split('#').next().unwrap_or("").trim();
            if content.is_empty() {
                continue;
            }
            let first = !seen_content;
            seen_content = true;
            if first && content.starts_with(|c: char| c.is_ascii_alphabetic()) {
                let numeric = content
                    .split(|c: char| c == ',' || c.is_whitespace())
                    .filter(|f| !f.is_empty())
                    .all(|f| f.parse::<f64>().is_ok());
                if !numeric {
                    continue; // a header such as `radius,F`
                }
            }
            let fields: Vec<&str> = content
                .split(|c: char| c == ',' || c.is_whitespace())
                .filter(|f| !f.is_empty())
                .collect();
            if fields.len() != 2 {
                return Err(PsdError::Syntax {
                    line,
                    column: column_of(raw, content),
                    found: content.to_string(),
                    expected: "`radius,F`",
                });
            }
            let number = |f: &str| {
                f.parse::<f64>().map_err(|_| PsdError::Syntax {
                    line,
                    column: column_of(raw, f),
                    found: f.to_string(),
                    expected: "a number",
                })
            };
            let (r, cf) = (number(fields[0])?, number(fields[1])?);
            if !(r.is_finite() && r > 0.0) {
                return Err(PsdError::BadRadius {
                    location: Location::Line(line),
                    value: r,
                });
            }
            if !cf.is_finite() {
                return Err(PsdError::Syntax {
                    line,
                    column: column_of(raw, fields[1]),
                    found: fields[1].to_string(),
                    expected: "a finite F",
                });
            }
            if let Some(&(_, pr, pf)) = points.last() {
                if r < pr {
                    return Err(PsdError::CdfNotMonotone {
                        line,
                        what: "the radius",
                        previous: pr,
                        value: r,
                    });
                }
                if cf < pf {
                    return Err(PsdError::CdfNotMonotone {
                        line,
                        what: "F",
                        previous: pf,
                        value: cf,
                    });
                }
            } else if cf.abs() > PROBABILITY_TOLERANCE {
                return Err(PsdError::CdfStart { line, value: cf });
            }
            points.push((line, r, cf));
        }
        let &(last_line, _, last_f) = points.last().ok_or(PsdError::Empty {
            what: "the CDF has no points",
        })?;
        if points.len() < 2 {
            return Err(PsdError::Empty {
                what: "the CDF needs at least two points",
            });
        }
        if (last_f - 1.0).abs() > PROBABILITY_TOLERANCE {
            return Err(PsdError::CdfEnd {
                line: last_line,
                value: last_f,
            });
        }
        // Snap the ends (each within the tolerance) so the increments sum to 1.
        points[0].2 = 0.0;
        let n = points.len();
        points[n - 1].2 = 1.0;
        let mut raws: Vec<Raw> = Vec::new();
        for (k, w) in points.windows(2).enumerate() {
            let ((_, r0, f0), (_, r1, f1)) = (w[0], w[1]);
            let p = f1 - f0;
            if p <= 0.0 {
                continue;
            }
            // Consecutive jumps at one radius are one point mass.
            match raws.last_mut() {
                Some(last) if r0 == r1 && last.lo == r0 && last.hi == r0 => last.p += p,
                _ => raws.push(Raw {
                    index: k + 1,
                    lo: r0,
                    hi: r1,
                    p,
                }),
            }
        }
        Psd::from_raw(raws)
    }

    /// Reads a PSD file: a `.csv` file is a CDF ([`Psd::from_cdf_csv`]); any other file
    /// holding a `:` is a spec (lines are joined with `,`, a trailing `,` on a line is
    /// allowed, `#` comments are dropped), a single word a
    /// preset name, and anything else a CDF.
    ///
    /// # Errors
    /// [`PsdError::Io`] if it cannot be read, else what the chosen parser reports.
    pub fn from_file(path: impl AsRef<Path>) -> Result<Psd, PsdError> {
        let path = path.as_ref();
        let text = std::fs::read_to_string(path).map_err(|source| PsdError::Io {
            path: path.display().to_string(),
            source,
        })?;
        let is_csv = path
            .extension()
            .is_some_and(|e| e.eq_ignore_ascii_case("csv"));
        let stripped: Vec<&str> = text
            .lines()
            .map(|l| {
                l.split('#')
                    .next()
                    .unwrap_or("")
                    .trim()
                    .trim_end_matches(',')
            })
            .filter(|l| !l.is_empty())
            .collect();
        let joined = stripped.join(",");
        if is_csv {
            Psd::from_cdf_csv(&text)
        } else if joined.contains(':') || (stripped.len() == 1 && !joined.contains(',')) {
            Psd::parse(&joined)
        } else {
            Psd::from_cdf_csv(&text)
        }
    }

    fn from_raw(mut raws: Vec<Raw>) -> Result<Psd, PsdError> {
        let sum: f64 = raws.iter().map(|r| r.p).sum();
        if (sum - 1.0).abs() > PROBABILITY_TOLERANCE || !sum.is_finite() {
            return Err(PsdError::ProbabilitySum { sum });
        }
        raws.retain(|r| r.p > 0.0);
        raws.sort_by(|a, b| a.lo.total_cmp(&b.lo).then(a.hi.total_cmp(&b.hi)));
        for w in raws.windows(2) {
            let (a, b) = (&w[0], &w[1]);
            let both_points = a.lo == a.hi && b.lo == b.hi && a.lo == b.lo;
            if b.lo < a.hi || both_points {
                let (first, second) = if a.index < b.index { (a, b) } else { (b, a) };
                return Err(PsdError::Overlap {
                    first: first.index,
                    first_lo: first.lo,
                    first_hi: first.hi,
                    second: second.index,
                    second_lo: second.lo,
                    second_hi: second.hi,
                });
            }
        }
        let mut cum = 0.0;
        let pieces = raws
            .iter()
            .map(|r| {
                let piece = Piece {
                    lo: r.lo,
                    hi: r.hi,
                    p: r.p,
                    cum,
                };
                cum += r.p;
                piece
            })
            .collect();
        Ok(Psd { pieces, total: cum })
    }

    /// A radius drawn by inverse-transform sampling: [`Psd::quantile`] of one uniform
    /// `[0, 1)` draw. Deterministic for a seeded generator.
    pub fn sample(&self, rng: &mut impl rand::Rng) -> f64 {
        self.quantile(rng.gen::<f64>())
    }

    /// The generalised inverse of [`Psd::cdf`]: the smallest radius `r` with
    /// `cdf(r) >= u`, interpolated linearly in its piece. `u` is clamped to `[0, 1]`
    /// (0 gives the minimum radius, 1 the maximum); NaN gives NaN.
    pub fn quantile(&self, u: f64) -> f64 {
        if u.is_nan() {
            return f64::NAN;
        }
        let target = u.clamp(0.0, 1.0) * self.total;
        let k = self
            .pieces
            .partition_point(|pc| pc.cum + pc.p < target)
            .min(self.pieces.len() - 1);
        let pc = &self.pieces[k];
        if pc.is_point() {
            return pc.lo;
        }
        let t = ((target - pc.cum) / pc.p).clamp(0.0, 1.0);
        (pc.lo + t * (pc.hi - pc.lo)).clamp(pc.lo, pc.hi)
    }

    /// `P(radius <= r)`: 0 below the minimum, exactly 1 from the maximum on; NaN gives
    /// NaN.
    pub fn cdf(&self, r: f64) -> f64 {
        self.mass_below(r, false)
    }

    /// `P(radius < r)`, the left limit of [`Psd::cdf`] (they differ at point masses).
    pub fn cdf_left(&self, r: f64) -> f64 {
        self.mass_below(r, true)
    }

    fn mass_below(&self, r: f64, strict: bool) -> f64 {
        if r.is_nan() {
            return f64::NAN;
        }
        if r > self.max_radius() || (!strict && r == self.max_radius()) {
            return 1.0;
        }
        let k = self
            .pieces
            .partition_point(|pc| if strict { pc.lo < r } else { pc.lo <= r });
        if k == 0 {
            return 0.0;
        }
        let pc = &self.pieces[k - 1];
        ((pc.cum + pc.p * pc.fraction_below(r, strict)) / self.total).clamp(0.0, 1.0)
    }

    /// `E[pi r^2]`, exactly per piece: `pi (lo^2 + lo hi + hi^2) / 3` for a uniform
    /// radius in `[lo, hi]`.
    pub fn mean_disc_area(&self) -> f64 {
        let m2: f64 = self
            .pieces
            .iter()
            .map(|pc| pc.p * (pc.lo * pc.lo + pc.lo * pc.hi + pc.hi * pc.hi) / 3.0)
            .sum();
        std::f64::consts::PI * m2 / self.total
    }

    /// `E[r]`.
    pub fn mean_radius(&self) -> f64 {
        let m: f64 = self
            .pieces
            .iter()
            .map(|pc| pc.p * 0.5 * (pc.lo + pc.hi))
            .sum();
        m / self.total
    }

    /// The smallest radius with positive probability.
    pub fn min_radius(&self) -> f64 {
        self.pieces[0].lo
    }

    /// The largest radius with positive probability.
    pub fn max_radius(&self) -> f64 {
        self.pieces[self.pieces.len() - 1].hi
    }

    /// The pieces `(lo, hi, probability)`, sorted by radius, probabilities as given
    /// (they sum to 1 within 1e-9).
    pub fn bins(&self) -> Vec<(f64, f64, f64)> {
        self.pieces.iter().map(|pc| (pc.lo, pc.hi, pc.p)).collect()
    }

    /// The bin (index into [`Psd::bins`]) a radius counts in: a point mass at exactly
    /// `r` first, else the interval with `lo <= r < hi`, else an interval ending at `r`
    /// (so the top of the range counts). `None` outside every bin (below the minimum,
    /// above the maximum, in a gap, NaN). The decision is on the exact values.
    pub fn bin_index(&self, r: f64) -> Option<usize> {
        let point = self
            .pieces
            .iter()
            .position(|pc| pc.is_point() && pc.lo == r);
        point
            .or_else(|| {
                self.pieces
                    .iter()
                    .position(|pc| !pc.is_point() && pc.lo <= r && r < pc.hi)
            })
            .or_else(|| {
                self.pieces
                    .iter()
                    .position(|pc| !pc.is_point() && r == pc.hi)
            })
    }

    /// The fraction of `radii` (by count) in each bin of [`Psd::bins`]; radii outside
    /// every bin count in none, so the fractions may sum to less than 1. All zero for
    /// no radii.
    pub fn bin_fractions(&self, radii: &[f64]) -> Vec<f64> {
        let mut counts = vec![0usize; self.pieces.len()];
        for &r in radii {
            if let Some(k) = self.bin_index(r) {
                counts[k] += 1;
            }
        }
        let n = radii.len().max(1) as f64;
        counts.into_iter().map(|c| c as f64 / n).collect()
    }

    /// The probability of each bin, normalised to sum to 1 (the expected value of
    /// [`Psd::bin_fractions`]).
    pub fn bin_probabilities(&self) -> Vec<f64> {
        self.pieces.iter().map(|pc| pc.p / self.total).collect()
    }
}

/// [`Psd::parse`], for `str::parse` and command-line parsers.
impl std::str::FromStr for Psd {
    type Err = PsdError;
    fn from_str(s: &str) -> Result<Psd, PsdError> {
        Psd::parse(s)
    }
}

/// The preset names, in [`PRESETS`] order.
pub fn preset_names() -> Vec<&'static str> {
    PRESETS.iter().map(|(n, _)| *n).collect()
}

/// The canonical spec string: pieces sorted by radius, shortest round-trip decimals,
/// no spaces. [`Psd::parse`] reads it back to an equal `Psd`.
impl fmt::Display for Psd {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        for (k, pc) in self.pieces.iter().enumerate() {
            if k > 0 {
                f.write_str(",")?;
            }
            write!(f, "{}:{}-{}", pc.p, pc.lo, pc.hi)?;
        }
        Ok(())
    }
}

/// 1-based column of `part` (a subslice of `line`) within `line`.
fn column_of(line: &str, part: &str) -> usize {
    let start = part.as_ptr() as usize;
    let base = line.as_ptr() as usize;
    if start >= base && start <= base + line.len() {
        start - base + 1
    } else {
        1
    }
}

/// Parses one `p:lo-hi` item of a spec; `column` is where its text starts (1-based).
fn parse_item(index: usize, item: &str, column: usize) -> Result<Raw, PsdError> {
    let syntax = |found: &str, expected| PsdError::Syntax {
        line: 1,
        column,
        found: found.trim().to_string(),
        expected,
    };
    let trimmed = item.trim();
    if trimmed.is_empty() {
        return Err(syntax(item, "an interval `p:lo-hi`"));
    }
    let (p_text, range) = trimmed
        .split_once(':')
        .ok_or_else(|| syntax(item, "an interval `p:lo-hi`"))?;
    let p: f64 = p_text
        .trim()
        .parse()
        .map_err(|_| syntax(p_text, "a probability before `:`"))?;
    let range = range.trim();
    let sep = find_range_separator(range).ok_or_else(|| syntax(range, "a range `lo-hi`"))?;
    let (lo_text, hi_text) = (&range[..sep], &range[sep + 1..]);
    let lo: f64 = lo_text
        .trim()
        .parse()
        .map_err(|_| syntax(lo_text, "a number (the lower radius)"))?;
    let hi: f64 = hi_text
        .trim()
        .parse()
        .map_err(|_| syntax(hi_text, "a number (the upper radius)"))?;
    check_interval(index, lo, hi, p)
}

/// Checks one interval's values; `index` is 1-based.
fn check_interval(index: usize, lo: f64, hi: f64, p: f64) -> Result<Raw, PsdError> {
    if !(p.is_finite() && (0.0..=1.0).contains(&p)) {
        return Err(PsdError::BadProbability {
            interval: index,
            value: p,
        });
    }
    for value in [lo, hi] {
        if !(value.is_finite() && value > 0.0) {
            return Err(PsdError::BadRadius {
                location: Location::Interval(index),
                value,
            });
        }
    }
    if lo > hi {
        return Err(PsdError::InvertedInterval {
            interval: index,
            lo,
            hi,
        });
    }
    Ok(Raw { index, lo, hi, p })
}

/// The byte index of the `-` between the two radii: the first `-` that is neither
/// the sign of the first number nor the sign of an exponent (`1e-3-2e-3`).
fn find_range_separator(range: &str) -> Option<usize> {
    let bytes = range.as_bytes();
    let mut seen_digit = false;
    for (i, &b) in bytes.iter().enumerate() {
        match b {
            b'-' if seen_digit && !matches!(bytes[i - 1], b'e' | b'E') => return Some(i),
            b'-' | b' ' | b'\t' | b'+' => {}
            _ => seen_digit = true,
        }
    }
    None
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn separator_skips_signs_and_exponents() {
        assert_eq!(find_range_separator("20-30"), Some(2));
        assert_eq!(find_range_separator("-5-10"), Some(2));
        assert_eq!(find_range_separator("1e-3-2e-3"), Some(4));
        assert_eq!(find_range_separator(" 20 - 30"), Some(4));
        assert_eq!(find_range_separator("20"), None);
    }

    #[test]
    fn point_masses_jump_in_the_cdf() {
        let psd = Psd::parse("0.5:10-10,0.5:10-20").unwrap();
        assert_eq!(psd.cdf_left(10.0), 0.0);
        assert_eq!(psd.cdf(10.0), 0.5);
        assert_eq!(psd.quantile(0.25), 10.0);
        assert_eq!(psd.quantile(0.75), 15.0);
        assert_eq!(psd.bin_index(10.0), Some(0));
        assert_eq!(psd.bin_index(10.5), Some(1));
        assert_eq!(psd.bin_index(20.0), Some(1));
        assert_eq!(psd.bin_index(20.5), None);
    }

    #[test]
    fn cdf_csv_jumps_merge_into_one_point_mass() {
        let psd = Psd::from_cdf_csv("10,0\n10,0.25\n10,0.5\n20,1\n").unwrap();
        assert_eq!(psd.bins(), vec![(10.0, 10.0, 0.5), (10.0, 20.0, 0.5)]);
    }
}
