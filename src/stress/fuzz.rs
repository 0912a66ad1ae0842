//! Fuzz bodies: each takes raw bytes, builds an input from them, runs one part of the
//! engine and ends in its checks, panicking when a check fails. The cargo-fuzz targets
//! in `fuzz/` and the regression test `tests/fuzz_regressions.rs` call these, so a crash
//! input replays the same way in both.
//!
//! Bad input must come back as a typed error; only a failed check (or a panic inside
//! the engine) is a finding.

use super::check;
use crate::io::points;
use crate::optimize::psd::Psd;
use crate::polygon::{Domain, ShapeFormat};
use crate::power::RegularTriangulation;
use crate::predicates::{Point2, WeightedPoint};
use crate::skeleton::{SkeletonError, StraightSkeleton};
use crate::stress::generators::{next_down, next_up};

/// Sites at most this many per case, so that a fuzz iteration stays fast.
const MAX_SITES: usize = 96;

/// Reads bytes front to back; past the end every read is 0.
struct Bytes<'a> {
    data: &'a [u8],
    at: usize,
}

impl<'a> Bytes<'a> {
    fn new(data: &'a [u8]) -> Self {
        Bytes { data, at: 0 }
    }

    fn u8(&mut self) -> u8 {
        let b = self.data.get(self.at).copied().unwrap_or(0);
        self.at += 1;
        b
    }

    fn left(&self) -> usize {
        self.data.len().saturating_sub(self.at)
    }

    /// A small signed integer in `-8..=7` (4 bits).
    fn small(&mut self) -> f64 {
        (self.u8() % 16) as f64 - 8.0
    }
}

fn text_of(data: &[u8]) -> std::borrow::Cow<'_, str> {
    String::from_utf8_lossy(data)
}

/// Shape parsers: sniffed and each format forced. A parsed domain must re-validate.
pub fn shape(data: &[u8]) {
    let text = text_of(data);
    let parsed = std::iter::once(Domain::parse(&text)).chain(
        [
            ShapeFormat::ShapeJson,
            ShapeFormat::GeoJson,
            ShapeFormat::Wkt,
            ShapeFormat::Svg,
            ShapeFormat::Dxf,
        ]
        .into_iter()
        .map(|f| Domain::parse_as(&text, f))
        // DXF may be binary: the bytes as they are.
        .chain(std::iter::once(Domain::from_dxf(data))),
    );
    for d in parsed.flatten() {
        d.validate()
            .unwrap_or_else(|e| panic!("a parsed domain fails validate(): {e}"));
    }
}

/// The points parser; a parsed set (if small) is triangulated and validated.
pub fn points(data: &[u8]) {
    let Ok(pts) = points::parse(&text_of(data)) else {
        return;
    };
    if pts.len() > MAX_SITES {
        return;
    }
    let t = RegularTriangulation::new(&pts).expect("parsed points are in the input domain");
    check::check_triangulation(&t, pts.len()).unwrap_or_else(|e| panic!("{e}"));
}

/// The PSD spec parser and the cumulative-distribution CSV reader; a parsed PSD must
/// pass [`check::check_psd`].
pub fn psd(data: &[u8]) {
    let text = text_of(data);
    for p in [Psd::parse(&text), Psd::from_cdf_csv(&text)]
        .into_iter()
        .flatten()
    {
        check::check_psd(&p).unwrap_or_else(|e| panic!("{e}"));
    }
}

/// Sites on a small grid from the bytes: a mode byte picks the scale (integers,
/// halves, 2^-500 or 2^495 times them) and how weights are read, then three bytes a
/// site.
pub fn grid_sites(data: &[u8]) -> Vec<WeightedPoint> {
    let mut b = Bytes::new(data);
    let mode = b.u8();
    let scale = match mode % 4 {
        0 => 1.0,
        1 => 0.5,
        2 => 2f64.powi(-500),
        _ => 2f64.powi(495),
    };
    let mut out = Vec::new();
    while b.left() >= 3 && out.len() < MAX_SITES {
        let (x, y) = (b.small() * scale, b.small() * scale);
        let wb = b.u8();
        let w = match (mode / 4) % 3 {
            0 => 0.0,
            1 => (wb % 4) as f64 * scale * scale,
            _ => ((wb % 32) as f64 - 8.0) * 0.25 * scale * scale,
        };
        out.push(WeightedPoint::new(x, y, w));
    }
    out
}

/// Triangulation of grid sites, built at once and one insertion at a time: both must
/// validate, and (symbolic perturbation makes the result unique) agree.
pub fn triangulation(data: &[u8]) {
    let sites = grid_sites(data);
    let t = RegularTriangulation::new(&sites).expect("grid sites are in the input domain");
    check::check_triangulation(&t, sites.len()).unwrap_or_else(|e| panic!("batch: {e}"));
    let mut inc = RegularTriangulation::new(&[]).expect("no sites");
    for p in &sites {
        inc.insert(*p).expect("grid sites are in the input domain");
    }
    check::check_triangulation(&inc, sites.len()).unwrap_or_else(|e| panic!("incremental: {e}"));
    assert_eq!(
        t.vertices(),
        inc.vertices(),
        "batch and incremental vertices"
    );
    let canon = |t: &RegularTriangulation| {
        let mut f: Vec<[usize; 3]> = t
            .triangles()
            .into_iter()
            .map(|mut v| {
                let k = (0..3).min_by_key(|&k| v[k]).expect("three");
                v.rotate_left(k);
                v
            })
            .collect();
        f.sort_unstable();
        f
    };
    assert_eq!(canon(&t), canon(&inc), "batch and incremental triangles");
}

/// A domain from the bytes: a ring of 3 to 10 small-integer vertices times `scale`,
/// optionally one hole; `None` when it is not a valid polygon (a typed error, fine).
fn domain_from(b: &mut Bytes<'_>, scale: f64) -> Option<Domain> {
    let head = b.u8();
    let n = 3 + (head % 8) as usize;
    let outer: Vec<Point2> = (0..n)
        .map(|_| Point2::new(b.small() * scale, b.small() * scale))
        .collect();
    let holes = if head & 0x80 != 0 {
        let m = 3 + (b.u8() % 4) as usize;
        // Holes on a finer grid, so they fit inside small outer rings.
        vec![(0..m)
            .map(|_| Point2::new(b.small() * scale * 0.25, b.small() * scale * 0.25))
            .collect()]
    } else {
        vec![]
    };
    Domain::new(outer, holes).ok()
}

/// The domain and sites [`restricted`] reads from `data` (`None`: not a valid polygon).
pub fn restricted_input(data: &[u8]) -> Option<(Domain, Vec<WeightedPoint>)> {
    let mut b = Bytes::new(data);
    let scale = if b.u8() % 2 == 0 { 1.0 } else { 0.5 };
    let domain = domain_from(&mut b, scale)?;
    Some((domain, grid_sites(&data[b.at.min(data.len())..])))
}

/// Restricted diagram of grid sites in a small polygon: the triangulation validates,
/// the restricted diagram passes its checks, and the MICs of a few cells are certified.
pub fn restricted(data: &[u8]) {
    let Some((domain, sites)) = restricted_input(data) else {
        return;
    };
    let t = RegularTriangulation::new(&sites).expect("grid sites are in the input domain");
    check::check_triangulation(&t, sites.len()).unwrap_or_else(|e| panic!("{e}"));
    let d = t.restricted_to(&domain);
    check::check_restricted(&t, &domain, &d).unwrap_or_else(|e| panic!("{e}"));
    let mut tally = check::MicTally::default();
    check::check_cell_mics(&d, 8, &mut tally).unwrap_or_else(|e| panic!("{e}"));
}

/// MIC of a small polygon (integer vertices, or raw `f64` bits for wild magnitudes): it
/// must be certified inside exactly, or refused with a typed error.
pub fn mic(data: &[u8]) {
    let mut b = Bytes::new(data);
    let mode = b.u8();
    let domain = if mode % 2 == 0 {
        domain_from(
            &mut b,
            [1.0, 0.5, 2f64.powi(-500), 2f64.powi(497)][(mode as usize / 2) % 4],
        )
    } else {
        // Eight bytes a coordinate: any f64; the domain validation rejects bad ones.
        let n = 3 + (b.u8() % 6) as usize;
        let mut f = || {
            let mut w = [0u8; 8];
            w.iter_mut().for_each(|x| *x = b.u8());
            f64::from_le_bytes(w)
        };
        let ring: Vec<Point2> = (0..n).map(|_| Point2::new(f(), f())).collect();
        Domain::new(ring, vec![]).ok()
    };
    let Some(domain) = domain else {
        return;
    };
    let mut tally = check::MicTally::default();
    check::check_domain_mic(&domain, &mut tally).unwrap_or_else(|e| panic!("{e}"));
}

/// A ring of `n` vertices on the small grid times `scale`, each coordinate moved by
/// 0 to 3 ulps when `nudge` is set; with `star` the vertices are taken in angular order
/// around their mean (a star-shaped ring, most often simple), else as read.
fn skeleton_ring(b: &mut Bytes<'_>, n: usize, scale: f64, star: bool, nudge: bool) -> Vec<Point2> {
    let moved = |v: f64, b: &mut Bytes<'_>| {
        let mut v = v;
        if nudge && v != 0.0 {
            let k = b.u8();
            for _ in 0..k % 4 {
                v = if k & 0x80 != 0 {
                    next_up(v)
                } else {
                    next_down(v)
                };
            }
        }
        v
    };
    let mut ring: Vec<Point2> = (0..n)
        .map(|_| {
            let (x, y) = (b.small() * scale, b.small() * scale);
            Point2::new(moved(x, b), moved(y, b))
        })
        .collect();
    if star {
        let (mx, my) = ring.iter().fold((0.0, 0.0), |(x, y), p| {
            (x + p.x / n as f64, y + p.y / n as f64)
        });
        ring.sort_by(|p, q| {
            let a = (p.y - my).atan2(p.x - mx);
            let c = (q.y - my).atan2(q.x - mx);
            a.total_cmp(&c)
        });
    }
    ring
}

/// The outer ring, holes and weights [`skeleton`] reads from `data`.
pub fn skeleton_input(data: &[u8]) -> (Vec<Point2>, Vec<Vec<Point2>>, Vec<f64>) {
    let mut b = Bytes::new(data);
    let mode = b.u8();
    let scale = [1.0, 0.5, 2f64.powi(-500), 2f64.powi(497)][(mode % 4) as usize];
    let (star, nudge) = (mode & 0x10 == 0, mode & 0x20 != 0);
    let head = b.u8();
    let outer = skeleton_ring(&mut b, 3 + (head % 12) as usize, scale, star, nudge);
    let holes: Vec<Vec<Point2>> = (0..(head >> 4) % 3)
        .map(|_| {
            let m = 3 + (b.u8() % 5) as usize;
            skeleton_ring(&mut b, m, scale * 0.25, true, nudge)
        })
        .collect();
    let edges = outer.len() + holes.iter().map(Vec::len).sum::<usize>();
    let weights: Vec<f64> = match (mode >> 6) % 4 {
        0 => vec![1.0; edges],
        3 => (0..edges)
            .map(|_| {
                let mut w = [0u8; 8];
                w.iter_mut().for_each(|x| *x = b.u8());
                f64::from_le_bytes(w)
            })
            .collect(),
        _ => (0..edges)
            .map(|_| [0.5, 1.0, 1.5, 2.0, 3.0][(b.u8() % 5) as usize])
            .collect(),
    };
    (outer, holes, weights)
}

/// Straight skeleton of a small polygon: up to 14 vertices on the small grid (collinear
/// and parallel edges, exact ties), up to two holes on a grid four times finer, the
/// coordinates optionally nudged by a few ulps, at scales 1, 2^-500 or 2^497, with equal
/// weights, weights from {1/2, 1, 3/2, 2, 3} or raw `f64` bits. A build must pass
/// `validate()` and `validate_exact()`; a refusal must be a typed error about the input,
/// or [`SkeletonError::EnclosedByWalls`] (the known gap of steps). `NoProgress` and
/// `Invalid` are findings.
pub fn skeleton(data: &[u8]) {
    let (outer, holes, weights) = skeleton_input(data);
    let sk = match StraightSkeleton::with_weights(&outer, &holes, &weights) {
        Ok(sk) => sk,
        Err(SkeletonError::NoProgress { active }) => {
            panic!("the wavefront stopped with {active} active vertices")
        }
        Err(SkeletonError::Invalid(e)) => panic!("the build's own check failed: {e}"),
        Err(_) => return,
    };
    sk.validate().unwrap_or_else(|e| panic!("validate(): {e}"));
    sk.validate_exact()
        .unwrap_or_else(|e| panic!("validate_exact(): {e}"));
}

/// A fuzz body: bytes in, panics on a finding.
pub type FuzzBody = fn(&[u8]);

/// Every fuzz body by target name (as in `fuzz/fuzz_targets/`).
pub const TARGETS: [(&str, FuzzBody); 7] = [
    ("shape_parse", shape),
    ("points_parse", points),
    ("psd_parse", psd),
    ("triangulation_grid", triangulation),
    ("restricted", restricted),
    ("mic", mic),
    ("skeleton", skeleton),
];
