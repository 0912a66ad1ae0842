//! Particle-size distributions (PSD): the law the sampled radii must follow.
//!
//! A [`Psd`] is a finite mixture of disjoint pieces, each a fraction and a radius
//! interval `[lo, hi]`; a degenerate interval `lo == hi` is a point mass. The fractions
//! are on the PSD's [`Basis`]: by **count** (the default, and every preset) the radius is
//! uniform in each piece; by **mass** (a sieve curve, "% passing by mass") the *mass* is
//! uniform in radius over each piece. In 2D the mass of a disc is proportional to `r^2`
//! per unit thickness (area times density), so by mass a piece's count density goes as
//! `1 / r^2`. Either way the cumulative distribution on the PSD's own basis is piecewise
//! linear (with jumps at point masses), which is exactly what both input forms describe:
//!
//! - the spec string `p1:a1-b1,p2:a2-b2,...` ([`Psd::parse`]; paper eq. 10 is
//!   `0.5:20-30,0.4:30-80,0.1:80-150`) or a preset name ([`PRESETS`]);
//! - a CSV of the cumulative distribution, `radius,F` or `diameter,passing` per line
//!   ([`Psd::from_cdf_csv`]).
//!
//! [`Psd::cdf`], [`Psd::quantile`], [`Psd::sample`], [`Psd::bin_probabilities`] and the
//! means are the law of one particle's radius, by count, whatever the basis: a sampler
//! that draws radii from them follows the mass fractions of a mass-basis PSD.
//! [`Psd::with_basis`] reads the same fractions on another basis; [`Psd::cdf_in`],
//! [`Psd::bin_probabilities_in`] and [`Psd::bin_fractions_in`] answer on either basis.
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

/// What a PSD's fractions count: particles, or their mass (in 2D, `r^2` per unit
/// thickness).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash, serde::Serialize)]
#[serde(rename_all = "lowercase")]
pub enum Basis {
    /// Fractions of the number of particles (the default; every preset).
    #[default]
    Count,
    /// Fractions of the total mass, a disc's mass taken as `r^2` (per unit thickness
    /// and density): a sieve curve's "% passing by mass".
    Mass,
}

impl fmt::Display for Basis {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(match self {
            Basis::Count => "count",
            Basis::Mass => "mass",
        })
    }
}

impl std::str::FromStr for Basis {
    type Err = PsdError;
    fn from_str(s: &str) -> Result<Basis, PsdError> {
        match s.trim().to_ascii_lowercase().as_str() {
            "count" | "number" => Ok(Basis::Count),
            "mass" | "weight" => Ok(Basis::Mass),
            _ => Err(PsdError::UnknownBasis {
                found: s.trim().to_string(),
            }),
        }
    }
}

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
         probabilities are fractions (by count, or by mass with basis mass)"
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
    #[error(
        "line {line}: the CDF must end at F = 1 (within 1e-9), found F = {value} \
         (for percentages name the column `passing%` or `percent`)"
    )]
    CdfEnd { line: usize, value: f64 },
    #[error(
        "unknown PSD preset `{name}`; known presets: {known} \
         (or give a spec like `0.5:20-30,0.5:30-80`)"
    )]
    UnknownPreset { name: String, known: String },
    #[error("unknown PSD basis `{found}`; the basis is `count` or `mass`")]
    UnknownBasis { found: String },
    #[error("line {line}: a second `basis` field ({second}); the first said {first}")]
    DuplicateBasis {
        line: usize,
        first: Basis,
        second: Basis,
    },
    #[error(
        "line {line}, column {column}: unknown column `{found}`; the first column is \
         `radius` (or `r`) or `diameter` (or `d`)"
    )]
    UnknownColumn {
        line: usize,
        column: usize,
        found: String,
    },
    #[error(
        "the PSD file says basis {file} but {asked} was asked for; drop one or make \
         them agree"
    )]
    BasisConflict { file: Basis, asked: Basis },
    #[error(
        "preset `{name}` is by count and keeps that meaning; a {asked}-basis PSD is a \
         spec or a file (e.g. `--psd 0.3:20-30,0.7:30-80 --psd-basis mass`)"
    )]
    PresetBasis { name: String, asked: Basis },
    #[error("cannot read PSD file {path}: {source}")]
    Io {
        path: String,
        source: std::io::Error,
    },
}

/// One piece: fraction `p` on the PSD's basis, radius in `[lo, hi]`, `cum` the
/// fraction of the pieces before it; `c` and `ccum` the same by count, normalised to 1.
#[derive(Clone, Copy, Debug, PartialEq)]
struct Piece {
    lo: f64,
    hi: f64,
    p: f64,
    cum: f64,
    c: f64,
    ccum: f64,
}

impl Piece {
    fn is_point(&self) -> bool {
        self.lo == self.hi
    }

    /// The fraction of this piece's particles (by count) at radii `<= r` (`< r` when
    /// `strict`), its fractions being on `basis`.
    fn fraction_below(&self, r: f64, strict: bool, basis: Basis) -> f64 {
        if self.is_point() {
            let counts = if strict { r > self.lo } else { r >= self.lo };
            return f64::from(u8::from(counts));
        }
        let r = r.clamp(self.lo, self.hi);
        match basis {
            Basis::Count => (r - self.lo) / (self.hi - self.lo),
            // count density ~ 1 / r^2: (1/lo - 1/r) / (1/lo - 1/hi)
            Basis::Mass => (self.hi * (r - self.lo) / (r * (self.hi - self.lo))).clamp(0.0, 1.0),
        }
    }

    /// The fraction of this piece's mass (`r^2`) at radii `<= r` (`< r` when `strict`).
    fn mass_fraction_below(&self, r: f64, strict: bool, basis: Basis) -> f64 {
        if self.is_point() {
            return self.fraction_below(r, strict, basis);
        }
        let r = r.clamp(self.lo, self.hi);
        match basis {
            // mass density ~ r^2: (r^3 - lo^3) / (hi^3 - lo^3)
            Basis::Count => {
                let cube = |x: f64| x * x * x;
                ((cube(r) - cube(self.lo)) / (cube(self.hi) - cube(self.lo))).clamp(0.0, 1.0)
            }
            Basis::Mass => (r - self.lo) / (self.hi - self.lo),
        }
    }

    /// This piece's weight on `to` per unit of its fraction on `from`: a count-basis
    /// piece's mass is `E[r^2] = (lo^2 + lo hi + hi^2) / 3` per particle, and a
    /// mass-basis piece holds `1 / (lo hi)` particles per unit mass (`E[r^2] = lo hi`
    /// under the `1 / r^2` count density). Point masses agree with both.
    /// Its natural logarithm (finite for any positive finite radii, where the weight
    /// itself may overflow).
    fn ln_weight(&self, from: Basis, to: Basis) -> f64 {
        let (lo, hi) = (self.lo, self.hi);
        match (from, to) {
            // hi^2 (q^2 + q + 1) / 3 with q = lo / hi in (0, 1]
            (Basis::Count, Basis::Mass) => {
                let q = lo / hi;
                2.0 * hi.ln() + ((q * q + q + 1.0) / 3.0).ln()
            }
            (Basis::Mass, Basis::Count) => -(lo.ln() + hi.ln()),
            _ => 0.0,
        }
    }

    /// `E[r^2]` and `E[r]` of one particle of this piece (by count).
    fn moments(&self, basis: Basis) -> (f64, f64) {
        let (lo, hi) = (self.lo, self.hi);
        if self.is_point() {
            return (lo * lo, lo);
        }
        match basis {
            Basis::Count => ((lo * lo + lo * hi + hi * hi) / 3.0, 0.5 * (lo + hi)),
            Basis::Mass => (lo * hi, lo * hi * (hi / lo).ln() / (hi - lo)),
        }
    }
}

/// A particle-size distribution: disjoint pieces sorted by radius (see the module
/// documentation). Fractions are kept as given, on [`Psd::basis`]; every query divides
/// by their sum (within 1e-9 of 1), so the distribution is consistent.
#[derive(Clone, Debug, PartialEq)]
pub struct Psd {
    pieces: Vec<Piece>,
    total: f64,
    basis: Basis,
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
    /// mass). `#` starts a comment; blank lines are skipped.
    ///
    /// A first line starting with a letter is a header naming the columns: the first
    /// `radius` (or `r`, `radii`) or `diameter` (or `d`, `dia`, `diameters`), whose values
    /// are then halved; a second column whose name holds `%` or `percent` is in percent
    /// (`diameter,passing%`). A line `basis = mass` (or `basis: count`, `basis,mass`)
    /// anywhere sets [`Psd::basis`]; without one the CDF is by count.
    ///
    /// # Errors
    /// [`PsdError::Syntax`], [`PsdError::BadRadius`], [`PsdError::CdfNotMonotone`],
    /// [`PsdError::CdfStart`], [`PsdError::CdfEnd`], [`PsdError::UnknownColumn`],
    /// [`PsdError::UnknownBasis`], [`PsdError::DuplicateBasis`] naming the line
    /// (1-based), or [`PsdError::Empty`] for fewer than two points.
    pub fn from_cdf_csv(text: &str) -> Result<Psd, PsdError> {
        let basis = basis_field(text)?.map_or(Basis::Count, |(b, _)| b);
        let mut points: Vec<(usize, f64, f64)> = Vec::new();
        let mut seen_content = false;
        let (mut size_scale, mut f_unit) = (1.0, 1.0);
        for (k, raw) in text.lines().enumerate() {
            let line = k + 1;
            let content = raw.split('#').next().unwrap_or("").trim();
            if content.is_empty() || basis_line(content).is_some() {
                continue;
            }
            let first = !seen_content;
            seen_content = true;
            if first && content.starts_with(|c: char| c.is_ascii_alphabetic()) {
                let names: Vec<&str> = content
                    .split(|c: char| c == ',' || c == ';' || c.is_whitespace())
                    .filter(|f| !f.is_empty())
                    .collect();
                if !names.iter().all(|f| f.parse::<f64>().is_ok()) {
                    // a header such as `radius,F` or `diameter,passing%`
                    let size = names[0].to_ascii_lowercase();
                    size_scale = match size.as_str() {
                        "radius" | "radii" | "r" => 1.0,
                        "diameter" | "diameters" | "d" | "dia" => 0.5,
                        _ => {
                            return Err(PsdError::UnknownColumn {
                                line,
                                column: column_of(raw, names[0]),
                                found: names[0].to_string(),
                            })
                        }
                    };
                    let rest = content[names[0].len()..].to_ascii_lowercase();
                    if rest.contains('%') || rest.contains("percent") {
                        f_unit = 100.0;
                    }
                    continue;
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
            let (size, passing) = (number(fields[0])?, number(fields[1])?);
            // F stays in its unit (1 or 100) until the increments, so 60 - 20 % is 0.4.
            let (r, cf) = (size * size_scale, passing);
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
            } else if (cf / f_unit).abs() > PROBABILITY_TOLERANCE {
                return Err(PsdError::CdfStart {
                    line,
                    value: cf / f_unit,
                });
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
        if (last_f / f_unit - 1.0).abs() > PROBABILITY_TOLERANCE {
            return Err(PsdError::CdfEnd {
                line: last_line,
                value: last_f / f_unit,
            });
        }
        // Snap the ends (each within the tolerance) so the increments sum to 1.
        points[0].2 = 0.0;
        let n = points.len();
        points[n - 1].2 = f_unit;
        let mut raws: Vec<Raw> = Vec::new();
        for (k, w) in points.windows(2).enumerate() {
            let ((_, r0, f0), (_, r1, f1)) = (w[0], w[1]);
            let p = (f1 - f0) / f_unit;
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
        Ok(Psd::from_raw(raws)?.with_basis(basis))
    }

    /// Reads a PSD file: a `.csv` file is a CDF ([`Psd::from_cdf_csv`]); any other file
    /// holding a `:` is a spec (lines are joined with `,`, a trailing `,` on a line is
    /// allowed, `#` comments are dropped), a single word a
    /// preset name, and anything else a CDF. In every form a line `basis = mass` (or
    /// `basis: count`, `basis,mass`) sets [`Psd::basis`] (count without one); a preset
    /// stays by count ([`PsdError::PresetBasis`] if the file says mass).
    ///
    /// # Errors
    /// [`PsdError::Io`] if it cannot be read, else what the chosen parser reports.
    pub fn from_file(path: impl AsRef<Path>) -> Result<Psd, PsdError> {
        Psd::from_file_with_field(path.as_ref()).map(|(psd, _, _)| psd)
    }

    /// A PSD from a command-line argument: a file if `arg` names one
    /// ([`Psd::from_file`]), else a spec or preset ([`Psd::parse`]); `basis` (a
    /// `--psd-basis`) reads the fractions on that basis.
    ///
    /// # Errors
    /// What the parsers report; [`PsdError::BasisConflict`] when the file's `basis`
    /// field says otherwise than `basis`; [`PsdError::PresetBasis`] for a preset asked
    /// by mass (presets keep their meaning, by count).
    pub fn from_arg(arg: &str, basis: Option<Basis>) -> Result<Psd, PsdError> {
        if Path::new(arg).is_file() {
            let (psd, field, preset) = Psd::from_file_with_field(Path::new(arg))?;
            return match (field, basis, preset) {
                (Some(file), Some(asked), _) if file != asked => {
                    Err(PsdError::BasisConflict { file, asked })
                }
                (None, Some(Basis::Mass), Some(name)) => Err(PsdError::PresetBasis {
                    name,
                    asked: Basis::Mass,
                }),
                (None, Some(asked), None) => Ok(psd.with_basis(asked)),
                _ => Ok(psd),
            };
        }
        let psd = Psd::parse(arg)?;
        match basis {
            Some(Basis::Mass) if !arg.contains(':') => Err(PsdError::PresetBasis {
                name: arg.trim().to_string(),
                asked: Basis::Mass,
            }),
            Some(b) => Ok(psd.with_basis(b)),
            None => Ok(psd),
        }
    }

    /// The PSD of a file, its `basis` field and, for a file naming a preset, the name.
    #[allow(clippy::type_complexity)]
    fn from_file_with_field(path: &Path) -> Result<(Psd, Option<Basis>, Option<String>), PsdError> {
        let text = std::fs::read_to_string(path).map_err(|source| PsdError::Io {
            path: path.display().to_string(),
            source,
        })?;
        let is_csv = path
            .extension()
            .is_some_and(|e| e.eq_ignore_ascii_case("csv"));
        let basis = basis_field(&text)?;
        let stripped: Vec<&str> = text
            .lines()
            .filter(|l| basis_line(l.split('#').next().unwrap_or("").trim()).is_none())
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
        let field = basis.map(|(b, _)| b);
        let preset =
            (!is_csv && !joined.contains(':') && stripped.len() == 1 && !joined.contains(','))
                .then(|| joined.trim().to_string());
        let psd = if is_csv {
            Psd::from_cdf_csv(&text)?
        } else if joined.contains(':') || (stripped.len() == 1 && !joined.contains(',')) {
            let psd = Psd::parse(&joined)?;
            match field {
                Some(Basis::Mass) if !joined.contains(':') => {
                    return Err(PsdError::PresetBasis {
                        name: joined.trim().to_string(),
                        asked: Basis::Mass,
                    })
                }
                Some(b) => psd.with_basis(b),
                None => psd,
            }
        } else {
            Psd::from_cdf_csv(&text)?
        };
        Ok((psd, field, preset))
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
                    c: 0.0,
                    ccum: 0.0,
                };
                cum += r.p;
                piece
            })
            .collect();
        Ok(Psd {
            pieces,
            total: cum,
            basis: Basis::Count,
        }
        .with_basis(Basis::Count))
    }

    /// The same distribution with every radius times `factor` (fractions and basis
    /// kept): what `sample --count N` packs.
    ///
    /// # Errors
    /// [`PsdError::BadRadius`] when a scaled radius is not a positive finite number.
    pub fn scaled(&self, factor: f64) -> Result<Psd, PsdError> {
        let bins: Vec<(f64, f64, f64)> = self
            .bins()
            .into_iter()
            .map(|(lo, hi, p)| (lo * factor, hi * factor, p / self.total))
            .collect();
        Ok(Psd::from_bins(&bins)?.with_basis(self.basis))
    }

    /// The basis of the fractions: [`Basis::Count`] unless a file's `basis` field or
    /// [`Psd::with_basis`] said [`Basis::Mass`].
    pub fn basis(&self) -> Basis {
        self.basis
    }

    /// The same fractions and intervals read on `basis`: by mass, each bin's fraction
    /// is of the total mass (`r^2` per unit thickness in 2D) and the mass is uniform in
    /// radius over the bin. Not a conversion: `Psd::parse("0.5:20-30,0.5:30-80")` by
    /// mass has far more particles in 20-30 than by count.
    #[must_use]
    pub fn with_basis(mut self, basis: Basis) -> Psd {
        self.basis = basis;
        let weights = self.relative_weights(basis, Basis::Count);
        let sum: f64 = weights.iter().sum();
        let mut ccum = 0.0;
        for (pc, w) in self.pieces.iter_mut().zip(weights) {
            pc.c = w / sum;
            pc.ccum = ccum;
            ccum += pc.c;
        }
        self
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
        let (target, k) = match self.basis {
            Basis::Count => {
                let target = u.clamp(0.0, 1.0) * self.total;
                let k = self.pieces.partition_point(|pc| pc.cum + pc.p < target);
                (target, k)
            }
            Basis::Mass => {
                let target = u.clamp(0.0, 1.0);
                (
                    target,
                    self.pieces.partition_point(|pc| pc.ccum + pc.c < target),
                )
            }
        };
        let pc = &self.pieces[k.min(self.pieces.len() - 1)];
        if pc.is_point() {
            return pc.lo;
        }
        let (lo, hi) = (pc.lo, pc.hi);
        let r = match self.basis {
            Basis::Count => lo + ((target - pc.cum) / pc.p).clamp(0.0, 1.0) * (hi - lo),
            // the inverse of (1/lo - 1/r) / (1/lo - 1/hi) = t
            Basis::Mass => {
                let t = ((target - pc.ccum) / pc.c).clamp(0.0, 1.0);
                let t = if t.is_nan() { 0.0 } else { t };
                lo * hi / (hi - t * (hi - lo))
            }
        };
        r.clamp(lo, hi)
    }

    /// `P(radius <= r)` by count: 0 below the minimum, exactly 1 from the maximum on;
    /// NaN gives NaN.
    pub fn cdf(&self, r: f64) -> f64 {
        self.below(r, false, Basis::Count)
    }

    /// `P(radius < r)` by count, the left limit of [`Psd::cdf`] (they differ at point
    /// masses).
    pub fn cdf_left(&self, r: f64) -> f64 {
        self.below(r, true, Basis::Count)
    }

    /// The fraction on `on` (of the particles, or of their mass) at radii `<= r`.
    pub fn cdf_in(&self, r: f64, on: Basis) -> f64 {
        self.below(r, false, on)
    }

    /// The left limit of [`Psd::cdf_in`].
    pub fn cdf_left_in(&self, r: f64, on: Basis) -> f64 {
        self.below(r, true, on)
    }

    fn below(&self, r: f64, strict: bool, on: Basis) -> f64 {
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
        let probs = self.bin_probabilities_in(on);
        let before: f64 = probs[..k - 1].iter().sum();
        let pc = &self.pieces[k - 1];
        let inside = match on {
            Basis::Count => pc.fraction_below(r, strict, self.basis),
            Basis::Mass => pc.mass_fraction_below(r, strict, self.basis),
        };
        if on == Basis::Count && self.basis == Basis::Count {
            return ((pc.cum + pc.p * inside) / self.total).clamp(0.0, 1.0);
        }
        (before + probs[k - 1] * inside).clamp(0.0, 1.0)
    }

    /// `E[pi r^2]` of one particle, exactly per piece: `pi (lo^2 + lo hi + hi^2) / 3`
    /// for a count-basis piece, `pi lo hi` for a mass-basis one.
    pub fn mean_disc_area(&self) -> f64 {
        if self.basis == Basis::Count {
            let m2: f64 = self
                .pieces
                .iter()
                .map(|pc| pc.p * (pc.lo * pc.lo + pc.lo * pc.hi + pc.hi * pc.hi) / 3.0)
                .sum();
            return std::f64::consts::PI * m2 / self.total;
        }
        let m2: f64 = self
            .pieces
            .iter()
            .map(|pc| pc.c * pc.moments(self.basis).0)
            .sum();
        std::f64::consts::PI * m2
    }

    /// `E[r]` of one particle (by count).
    pub fn mean_radius(&self) -> f64 {
        if self.basis == Basis::Count {
            let m: f64 = self
                .pieces
                .iter()
                .map(|pc| pc.p * 0.5 * (pc.lo + pc.hi))
                .sum();
            return m / self.total;
        }
        self.pieces
            .iter()
            .map(|pc| pc.c * pc.moments(self.basis).1)
            .sum()
    }

    /// The smallest radius with positive probability.
    pub fn min_radius(&self) -> f64 {
        self.pieces[0].lo
    }

    /// The largest radius with positive probability.
    pub fn max_radius(&self) -> f64 {
        self.pieces[self.pieces.len() - 1].hi
    }

    /// The pieces `(lo, hi, fraction)`, sorted by radius, fractions as given, on
    /// [`Psd::basis`] (they sum to 1 within 1e-9).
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
        self.bin_fractions_in(radii, Basis::Count)
    }

    /// The fraction of `radii` in each bin of [`Psd::bins`], by count or by mass (each
    /// disc weighing `r^2`, of the total over all the radii); radii outside every bin
    /// count in none. All zero for no radii (or no mass).
    pub fn bin_fractions_in(&self, radii: &[f64], on: Basis) -> Vec<f64> {
        let weight = |r: f64| match on {
            Basis::Count => 1.0,
            Basis::Mass => r * r,
        };
        let mut sums = vec![0.0; self.pieces.len()];
        let mut total = 0.0;
        for &r in radii {
            total += weight(r);
            if let Some(k) = self.bin_index(r) {
                sums[k] += weight(r);
            }
        }
        if total.is_nan() || total <= 0.0 {
            return vec![0.0; self.pieces.len()];
        }
        sums.into_iter().map(|c| c / total).collect()
    }

    /// The probability of each bin by count, normalised to sum to 1 (the expected value
    /// of [`Psd::bin_fractions`]), whatever the basis.
    pub fn bin_probabilities(&self) -> Vec<f64> {
        self.bin_probabilities_in(Basis::Count)
    }

    /// The fraction of each bin on `on`, normalised to sum to 1: on the PSD's own
    /// basis the fractions as given; by count for a mass-basis PSD each bin's fraction
    /// over `lo hi`, by mass for a count-basis one each times `(lo^2 + lo hi + hi^2) / 3`.
    pub fn bin_probabilities_in(&self, on: Basis) -> Vec<f64> {
        if on == self.basis {
            return self.pieces.iter().map(|pc| pc.p / self.total).collect();
        }
        if on == Basis::Count {
            return self.pieces.iter().map(|pc| pc.c).collect();
        }
        let w = self.relative_weights(self.basis, on);
        let sum: f64 = w.iter().sum();
        w.into_iter().map(|x| x / sum).collect()
    }

    /// Each piece's fraction on `from` times its weight on `to`, up to a common factor
    /// (the largest is 1: no overflow, and not all zero, for any finite radii).
    fn relative_weights(&self, from: Basis, to: Basis) -> Vec<f64> {
        if from == to {
            return self.pieces.iter().map(|pc| pc.p).collect();
        }
        let ln: Vec<f64> = self
            .pieces
            .iter()
            .map(|pc| pc.p.ln() + pc.ln_weight(from, to))
            .collect();
        let top = ln.iter().copied().fold(f64::NEG_INFINITY, f64::max);
        ln.into_iter().map(|l| (l - top).exp()).collect()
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

/// The value of a `basis` line (`basis = mass`, `basis: count`, `basis,mass`,
/// `basis mass`; the key case-insensitive), unparsed; `None` for any other line.
fn basis_line(content: &str) -> Option<&str> {
    let head = content.get(..5)?;
    if !head.eq_ignore_ascii_case("basis") {
        return None;
    }
    let rest = &content[5..];
    let rest = rest.trim_start();
    let rest = rest
        .strip_prefix(['=', ':', ','])
        .unwrap_or(rest)
        .trim()
        .trim_end_matches(',');
    (!rest.is_empty() && !rest.starts_with(|c: char| c.is_ascii_digit())).then_some(rest)
}

/// The `basis` field of a PSD file and its 1-based line, if it has one.
fn basis_field(text: &str) -> Result<Option<(Basis, usize)>, PsdError> {
    let mut found: Option<(Basis, usize)> = None;
    for (k, raw) in text.lines().enumerate() {
        let content = raw.split('#').next().unwrap_or("").trim();
        if let Some(value) = basis_line(content) {
            let basis: Basis = value.parse()?;
            if let Some((first, _)) = found {
                return Err(PsdError::DuplicateBasis {
                    line: k + 1,
                    first,
                    second: basis,
                });
            }
            found = Some((basis, k + 1));
        }
    }
    Ok(found)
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
