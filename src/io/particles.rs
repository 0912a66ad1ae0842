//! Particles CSV (DESIGN.md, "Formats"): header `x,y,r,target_r`, one disc a line,
//! shortest round-trip decimals, so writing and reading back gives identical `f64`s.
//!
//! Reading also accepts a file without the header, a header `x,y,r` (then each target
//! radius is the radius), `#` comments and blank lines.
//!
//! ```
//! use powerpack::io::particles::{parse_csv, write_csv};
//! use powerpack::optimize::{Packing, Particle};
//! let p = Packing::new(vec![Particle::new(0.1, 2.0, 0.3, 0.35)]);
//! let text = write_csv(&p);
//! assert_eq!(text, "x,y,r,target_r\n0.1,2.0,0.3,0.35\n");
//! assert_eq!(parse_csv(&text)?, p);
//! # Ok::<(), powerpack::io::particles::ParticlesError>(())
//! ```

use crate::optimize::{Packing, Particle};

/// The header line written.
pub const HEADER: &str = "x,y,r,target_r";

/// A malformed particles CSV; lines are 1-based.
#[derive(Debug, thiserror::Error, PartialEq)]
pub enum ParticlesError {
    #[error("line {line}: header `{found}` is neither `x,y,r,target_r` nor `x,y,r`")]
    Header { line: usize, found: String },
    #[error("line {line}: expected {expected} comma-separated fields, found {found}")]
    FieldCount {
        line: usize,
        expected: usize,
        found: usize,
    },
    #[error("line {line}, field {field}: `{text}` is not a number")]
    NotANumber {
        line: usize,
        field: &'static str,
        text: String,
    },
    #[error("line {line}, field {field}: {value} is not finite")]
    NotFinite {
        line: usize,
        field: &'static str,
        value: f64,
    },
    #[error("line {line}, field {field}: a radius must be > 0, found {value}")]
    NonPositiveRadius {
        line: usize,
        field: &'static str,
        value: f64,
    },
}

/// Writes the packing: [`HEADER`], then `x,y,r,target_r` per particle with `{:?}`
/// (shortest round-trip) decimals.
pub fn write_csv(packing: &Packing) -> String {
    let mut s = String::with_capacity(HEADER.len() + 1 + 48 * packing.particles.len());
    s.push_str(HEADER);
    s.push('\n');
    for p in &packing.particles {
        s.push_str(&format!("{:?},{:?},{:?},{:?}\n", p.x, p.y, p.r, p.target_r));
    }
    s
}

const FIELDS: [&str; 4] = ["x", "y", "r", "target_r"];

/// Reads a particles CSV. Values are checked to be finite with positive radii; the
/// geometric contract is [`Packing::validate`]'s job.
///
/// # Errors
/// The first bad line, by number.
pub fn parse_csv(text: &str) -> Result<Packing, ParticlesError> {
    let mut particles = Vec::new();
    let mut columns: Option<usize> = None;
    for (k, raw) in text.lines().enumerate() {
        let line = k + 1;
        let content = raw.split('#').next().unwrap_or("").trim();
        if content.is_empty() {
            continue;
        }
        let fields: Vec<&str> = content.split(',').map(str::trim).collect();
        if columns.is_none() {
            let is_header = fields.iter().any(|f| {
                f.starts_with(|c: char| c.is_ascii_alphabetic()) && f.parse::<f64>().is_err()
            });
            if is_header {
                let names: Vec<String> = fields.iter().map(|f| f.to_ascii_lowercase()).collect();
                columns = Some(match names.as_slice() {
                    [x, y, r, t] if [x, y, r, t] == FIELDS => 4,
                    [x, y, r] if [x, y, r] == FIELDS[..3] => 3,
                    _ => {
                        return Err(ParticlesError::Header {
                            line,
                            found: content.to_string(),
                        })
                    }
                });
                continue;
            }
            columns = Some(fields.len().clamp(3, 4));
        }
        let expected = columns.unwrap_or(4);
        if fields.len() != expected {
            return Err(ParticlesError::FieldCount {
                line,
                expected,
                found: fields.len(),
            });
        }
        let mut v = [0.0f64; 4];
        for (i, f) in fields.iter().enumerate() {
            let field = FIELDS[i];
            let value: f64 = f.parse().map_err(|_| ParticlesError::NotANumber {
                line,
                field,
                text: f.to_string(),
            })?;
            if !value.is_finite() {
                return Err(ParticlesError::NotFinite { line, field, value });
            }
            if i >= 2 && value <= 0.0 {
                return Err(ParticlesError::NonPositiveRadius { line, field, value });
            }
            v[i] = value;
        }
        if expected == 3 {
            v[3] = v[2];
        }
        particles.push(Particle::new(v[0], v[1], v[2], v[3]));
    }
    Ok(Packing::new(particles))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn three_column_files_and_errors() {
        let p = parse_csv("x,y,r\n1,2,3\n").unwrap();
        assert_eq!(p.particles, vec![Particle::new(1.0, 2.0, 3.0, 3.0)]);
        let p = parse_csv("# no header\n1,2,3,4\n\n5,6,7,8\n").unwrap();
        assert_eq!(p.len(), 2);
        assert_eq!(
            parse_csv("x,y,r,target_r\n1,2,3,4\n1,2,3\n").unwrap_err(),
            ParticlesError::FieldCount {
                line: 3,
                expected: 4,
                found: 3
            }
        );
        let e = parse_csv("x,y,r,target_r\n1,2,-3,4\n").unwrap_err();
        assert!(e.to_string().starts_with("line 2, field r:"), "{e}");
        let e = parse_csv("x,y,rad\n").unwrap_err();
        assert!(matches!(e, ParticlesError::Header { line: 1, .. }));
        let e = parse_csv("1,2,3,4\n1,zz,3,4\n").unwrap_err();
        assert!(matches!(
            e,
            ParticlesError::NotANumber {
                line: 2,
                field: "y",
                ..
            }
        ));
    }
}
