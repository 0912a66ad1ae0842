//! The canonical triangulation text (DESIGN.md): sorted sections, indices into the input,
//! counterclockwise faces rotated so the smallest index comes first, faces sorted.
//!
//! ```text
//! n_input N
//! dimension D
//! vertices K      (K lines, ascending)
//! hidden H        (H lines, ascending)
//! faces F         (F lines "a b c")
//! ```

use crate::power::RegularTriangulation;
use rayon::prelude::*;
use std::fmt;
use std::io::{self, Write};
use std::ops::Range;

/// The content of a triangulation text file.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct TriangulationText {
    pub n_input: usize,
    pub dimension: i32,
    pub vertices: Vec<usize>,
    pub hidden: Vec<usize>,
    pub faces: Vec<[usize; 3]>,
}

/// A malformed triangulation text.
#[derive(Debug, thiserror::Error)]
#[error("triangulation text, line {line}: {message}")]
pub struct TextError {
    pub line: usize,
    pub message: String,
}

/// Rotates a counterclockwise triangle so its smallest index comes first.
pub fn canonical_face([a, b, c]: [usize; 3]) -> [usize; 3] {
    if a <= b && a <= c {
        [a, b, c]
    } else if b <= a && b <= c {
        [b, c, a]
    } else {
        [c, a, b]
    }
}

/// Writes the canonical text of `t`, byte for byte what
/// `TriangulationText::of(&t).to_string()` gives, without building it in memory
/// (consumes `t` to sort its faces in its place, see
/// [`RegularTriangulation::into_sorted_triangles`]).
///
/// The lines are formatted with `itoa` into buffers, a few hundred thousand at a time on
/// every core, and written in order ([`Lines::write`]), so the output is the same bytes
/// as line-by-line `writeln!`.
pub fn write_canonical<W: Write + ?Sized>(t: RegularTriangulation, w: &mut W) -> io::Result<()> {
    write_canonical_sized(t, w, TASK_ITEMS, BATCH_TASKS)
}

/// [`write_canonical`] with `task` items per formatting task and `batch` tasks between
/// writes (tests use small ones to cross many boundaries).
fn write_canonical_sized<W: Write + ?Sized>(
    t: RegularTriangulation,
    w: &mut W,
    task: usize,
    batch: usize,
) -> io::Result<()> {
    let n = t.num_sites();
    let vertices = (0..n).into_par_iter().filter(|&i| t.is_vertex(i)).count();
    let mut lines = Lines::default();
    writeln!(w, "n_input {n}")?;
    writeln!(w, "dimension {}", t.dimension())?;
    writeln!(w, "vertices {vertices}")?;
    lines.write(w, n, task, batch, |range, out| {
        let mut num = itoa::Buffer::new();
        for i in range.filter(|&i| t.is_vertex(i)) {
            out.extend_from_slice(num.format(i).as_bytes());
            out.push(b'\n');
        }
    })?;
    writeln!(w, "hidden {}", n - vertices)?;
    lines.write(w, n, task, batch, |range, out| {
        let mut num = itoa::Buffer::new();
        for i in range.filter(|&i| !t.is_vertex(i)) {
            out.extend_from_slice(num.format(i).as_bytes());
            out.push(b'\n');
        }
    })?;
    let faces = t.into_sorted_triangles();
    writeln!(w, "faces {}", faces.len())?;
    lines.write(w, faces.len(), task, batch, |range, out| {
        let mut num = itoa::Buffer::new();
        for [a, b, c] in &faces[range] {
            out.extend_from_slice(num.format(*a).as_bytes());
            out.push(b' ');
            out.extend_from_slice(num.format(*b).as_bytes());
            out.push(b' ');
            out.extend_from_slice(num.format(*c).as_bytes());
            out.push(b'\n');
        }
    })
}

/// Items formatted by one task of [`Lines::write`].
const TASK_ITEMS: usize = 1 << 15;
/// Tasks formatted at once before their text is written: the text in memory stays at a
/// few megabytes, whatever the output's size.
const BATCH_TASKS: usize = 8;

/// Reused text buffers for [`Lines::write`].
#[derive(Default)]
struct Lines {
    bufs: Vec<Vec<u8>>,
}

impl Lines {
    /// Writes the text of items `0..count` in order: `fill(range, out)` appends the text
    /// of the items in `range` to `out`. Ranges of `task` items are filled at once on
    /// every core, `batch` of them between writes.
    fn write<W: Write + ?Sized>(
        &mut self,
        w: &mut W,
        count: usize,
        task: usize,
        batch: usize,
        fill: impl Fn(Range<usize>, &mut Vec<u8>) + Sync,
    ) -> io::Result<()> {
        let step = task * batch;
        for start in (0..count).step_by(step) {
            let end = count.min(start + step);
            let ranges: Vec<Range<usize>> = (start..end)
                .step_by(task)
                .map(|a| a..end.min(a + task))
                .collect();
            let tasks = ranges.len();
            if self.bufs.len() < tasks {
                self.bufs.resize_with(tasks, Vec::new);
            }
            self.bufs[..tasks]
                .par_iter_mut()
                .zip(ranges)
                .for_each(|(out, range)| {
                    out.clear();
                    fill(range, out);
                });
            for out in &self.bufs[..tasks] {
                w.write_all(out)?;
            }
        }
        Ok(())
    }
}

impl TriangulationText {
    /// The canonical text of a triangulation.
    pub fn of(t: &RegularTriangulation) -> Self {
        let mut faces: Vec<[usize; 3]> = t.triangles().into_iter().map(canonical_face).collect();
        faces.sort_unstable();
        TriangulationText {
            n_input: t.num_sites(),
            dimension: t.dimension(),
            vertices: t.vertices(),
            hidden: t.hidden(),
            faces,
        }
    }

    /// Parses the text format.
    pub fn parse(text: &str) -> Result<Self, TextError> {
        let mut lines = text
            .lines()
            .enumerate()
            .filter(|(_, l)| !l.trim().is_empty());
        let mut header = |name: &str| -> Result<(usize, i64), TextError> {
            let (k, l) = lines.next().ok_or(TextError {
                line: 0,
                message: format!("missing `{name}`"),
            })?;
            let mut it = l.split_whitespace();
            let bad = || TextError {
                line: k + 1,
                message: format!("expected `{name} <count>`, found `{l}`"),
            };
            if it.next() != Some(name) {
                return Err(bad());
            }
            let v = it.next().and_then(|s| s.parse().ok()).ok_or_else(bad)?;
            Ok((k + 1, v))
        };
        let (_, n_input) = header("n_input")?;
        let (_, dimension) = header("dimension")?;
        let mut lines = text
            .lines()
            .enumerate()
            .filter(|(_, l)| !l.trim().is_empty())
            .skip(2);
        let mut list = |name: &str, width: usize| -> Result<Vec<Vec<usize>>, TextError> {
            let (k, l) = lines.next().ok_or(TextError {
                line: 0,
                message: format!("missing `{name}`"),
            })?;
            let mut it = l.split_whitespace();
            let count: usize = match (it.next(), it.next().and_then(|s| s.parse().ok())) {
                (Some(n), Some(c)) if n == name => c,
                _ => {
                    return Err(TextError {
                        line: k + 1,
                        message: format!("expected `{name} <count>`"),
                    })
                }
            };
            // `count` comes from the file: reserve no more than the text could hold (a
            // row takes at least two bytes), so a huge count is an early end, not an
            // allocation failure.
            let mut out = Vec::with_capacity(count.min(text.len() / 2));
            for _ in 0..count {
                let (k, l) = lines.next().ok_or(TextError {
                    line: 0,
                    message: format!("`{name}` ends early"),
                })?;
                let row: Option<Vec<usize>> =
                    l.split_whitespace().map(|s| s.parse().ok()).collect();
                match row {
                    Some(r) if r.len() == width => out.push(r),
                    _ => {
                        return Err(TextError {
                            line: k + 1,
                            message: format!("expected {width} indices"),
                        })
                    }
                }
            }
            Ok(out)
        };
        let vertices = list("vertices", 1)?.into_iter().map(|r| r[0]).collect();
        let hidden = list("hidden", 1)?.into_iter().map(|r| r[0]).collect();
        let faces = list("faces", 3)?
            .into_iter()
            .map(|r| [r[0], r[1], r[2]])
            .collect();
        Ok(TriangulationText {
            n_input: n_input as usize,
            dimension: dimension as i32,
            vertices,
            hidden,
            faces,
        })
    }
}

impl fmt::Display for TriangulationText {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        writeln!(f, "n_input {}", self.n_input)?;
        writeln!(f, "dimension {}", self.dimension)?;
        writeln!(f, "vertices {}", self.vertices.len())?;
        for v in &self.vertices {
            writeln!(f, "{v}")?;
        }
        writeln!(f, "hidden {}", self.hidden.len())?;
        for v in &self.hidden {
            writeln!(f, "{v}")?;
        }
        writeln!(f, "faces {}", self.faces.len())?;
        for [a, b, c] in &self.faces {
            writeln!(f, "{a} {b} {c}")?;
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::predicates::WeightedPoint;

    #[test]
    fn streamed_text_matches_display() {
        let random: Vec<WeightedPoint> = (0..500u64)
            .map(|i| {
                let h = |k: u64| ((i * 2654435761 + k * 40503) % 10007) as f64 / 10007.0;
                WeightedPoint::new(h(1), h(2), 0.01 * h(3))
            })
            .collect();
        let grid: Vec<WeightedPoint> = (0..100)
            .map(|i| WeightedPoint::new((i % 10) as f64, (i / 10) as f64, 1.0))
            .collect();
        let line: Vec<WeightedPoint> = (0..5)
            .map(|i| WeightedPoint::new(i as f64, 2.0 * i as f64, 0.0))
            .collect();
        let one = vec![WeightedPoint::new(1.0, 1.0, 0.0); 3];
        let mut heavy = random.clone();
        for p in heavy.iter_mut().step_by(3) {
            p.w = 0.2;
        }
        let dup = vec![
            WeightedPoint::new(0.0, 0.0, 0.0),
            WeightedPoint::new(1.0, 0.0, 0.0),
            WeightedPoint::new(0.0, 0.0, 1.0),
            WeightedPoint::new(0.0, 1.0, 0.0),
            WeightedPoint::new(1.0, 0.0, 0.0),
        ];
        for pts in [random, heavy, grid, line, one, dup, Vec::new()] {
            let t = RegularTriangulation::new(&pts).unwrap();
            let want = TriangulationText::of(&t).to_string();
            // The default sizes, and small ones that cut every section into many tasks
            // and batches (sizes that divide the counts and sizes that do not).
            for (task, batch) in [(TASK_ITEMS, BATCH_TASKS), (1, 1), (7, 3), (10, 5), (64, 1)] {
                let mut got = Vec::new();
                write_canonical_sized(t.clone(), &mut got, task, batch).unwrap();
                assert_eq!(String::from_utf8(got).unwrap(), want, "{task} {batch}");
            }
        }
    }

    #[test]
    fn a_huge_count_in_the_text_is_an_error_not_an_abort() {
        let pts: Vec<WeightedPoint> = (0..4)
            .map(|i| WeightedPoint::new((i % 2) as f64, (i / 2) as f64 + 0.1 * i as f64, 0.0))
            .collect();
        let text = TriangulationText::of(&RegularTriangulation::new(&pts).unwrap()).to_string();
        assert!(TriangulationText::parse(&text).is_ok());
        for name in ["vertices", "hidden", "faces"] {
            let huge: String = text
                .lines()
                .map(|l| match l.split_whitespace().next() {
                    Some(n) if n == name => format!("{name} {}\n", 1u64 << 40),
                    _ => format!("{l}\n"),
                })
                .collect();
            assert_ne!(huge, text, "{name}");
            // The next list's header is a malformed row, or the text ends early.
            assert!(TriangulationText::parse(&huge).is_err(), "{name}");
        }
    }
}
