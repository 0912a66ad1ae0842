//! LIGGGHTS `dump custom` text: frames of per-atom columns, read by column name.

/// A malformed dump; lines are 1-based.
#[derive(Debug, thiserror::Error, PartialEq)]
pub enum DumpError {
    #[error("dump line {line}: {what}")]
    Malformed { line: usize, what: String },
    #[error("dump has no column `{0}`")]
    MissingColumn(&'static str),
}

/// One atom of one frame, in the simulation's units (SI here).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Atom {
    pub id: u64,
    pub x: f64,
    pub y: f64,
    pub vx: f64,
    pub vy: f64,
    pub omegaz: f64,
    pub mass: f64,
    pub radius: f64,
}

/// One dumped time step.
#[derive(Debug, Clone, PartialEq)]
pub struct Frame {
    pub step: u64,
    pub atoms: Vec<Atom>,
}

const COLUMNS: [&str; 8] = ["id", "x", "y", "vx", "vy", "omegaz", "mass", "radius"];

/// Parses every frame of a `dump custom` file holding at least the columns
/// `id x y vx vy omegaz mass radius` (any order).
///
/// # Errors
/// The first malformed line, or a missing column.
pub fn parse(text: &str) -> Result<Vec<Frame>, DumpError> {
    let lines: Vec<&str> = text.lines().collect();
    let bad = |k: usize, what: &str| DumpError::Malformed {
        line: k + 1,
        what: what.to_string(),
    };
    let number = |k: usize| -> Result<u64, DumpError> {
        lines
            .get(k)
            .and_then(|l| l.trim().parse().ok())
            .ok_or_else(|| bad(k, "expected an integer"))
    };
    let mut frames = Vec::new();
    let mut k = 0;
    while k < lines.len() {
        if lines[k].trim().is_empty() {
            k += 1;
            continue;
        }
        if !lines[k].starts_with("ITEM: TIMESTEP") {
            return Err(bad(k, "expected `ITEM: TIMESTEP`"));
        }
        let step = number(k + 1)?;
        if !lines
            .get(k + 2)
            .is_some_and(|l| l.starts_with("ITEM: NUMBER OF ATOMS"))
        {
            return Err(bad(k + 2, "expected `ITEM: NUMBER OF ATOMS`"));
        }
        let n = usize::try_from(number(k + 3)?).map_err(|_| bad(k + 3, "too many atoms"))?;
        // The box bounds take one header line and three lines (one per dimension).
        let head = k + 8;
        let names: Vec<&str> = match lines.get(head) {
            Some(l) if l.starts_with("ITEM: ATOMS") => {
                l["ITEM: ATOMS".len()..].split_whitespace().collect()
            }
            _ => return Err(bad(head, "expected `ITEM: ATOMS ...`")),
        };
        let mut at = [0usize; 8];
        for (slot, want) in at.iter_mut().zip(COLUMNS) {
            *slot = names
                .iter()
                .position(|c| *c == want)
                .ok_or(DumpError::MissingColumn(want))?;
        }
        let mut atoms = Vec::with_capacity(n);
        for j in 0..n {
            let li = head + 1 + j;
            let line = lines.get(li).ok_or_else(|| bad(li, "dump ends early"))?;
            let f: Vec<&str> = line.split_whitespace().collect();
            if f.len() < names.len() {
                return Err(bad(li, "too few columns"));
            }
            let v = |c: usize| -> Result<f64, DumpError> {
                f[at[c]]
                    .parse::<f64>()
                    .ok()
                    .filter(|v| v.is_finite())
                    .ok_or_else(|| bad(li, &format!("`{}` is not a finite number", f[at[c]])))
            };
            let id = f[at[0]]
                .parse::<u64>()
                .map_err(|_| bad(li, "bad atom id"))?;
            atoms.push(Atom {
                id,
                x: v(1)?,
                y: v(2)?,
                vx: v(3)?,
                vy: v(4)?,
                omegaz: v(5)?,
                mass: v(6)?,
                radius: v(7)?,
            });
        }
        frames.push(Frame { step, atoms });
        k = head + 1 + n;
    }
    Ok(frames)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn frames_and_errors() {
        let text = "ITEM: TIMESTEP\n0\nITEM: NUMBER OF ATOMS\n2\nITEM: BOX BOUNDS ff ff pp\n\
                    0 1\n0 1\n-0.5 0.5\nITEM: ATOMS id radius x y vx vy omegaz mass\n\
                    2 0.1 0.5 0.5 0 0 0 1\n1 0.1 0.2 0.3 1 -1 2 1\n";
        let f = parse(text).unwrap();
        assert_eq!(f.len(), 1);
        assert_eq!(f[0].atoms[1].id, 1);
        assert_eq!(f[0].atoms[1].omegaz, 2.0);
        assert_eq!(f[0].atoms[0].radius, 0.1);
        let two = format!("{text}{text}");
        assert_eq!(parse(&two).unwrap().len(), 2);
        let e = parse(&text.replace("omegaz", "wz")).unwrap_err();
        assert_eq!(e, DumpError::MissingColumn("omegaz"));
        let e = parse(&text.replace("0.2 0.3", "0.2 nan")).unwrap_err();
        assert!(matches!(e, DumpError::Malformed { line: 11, .. }), "{e}");
        assert!(parse(&text[..text.len() - 10]).is_err());
    }
}
