//! Adversarial inputs: each generator aims at one way float geometry breaks
//! (cocircular and collinear sets, ties, duplicates, redundant sites, extreme magnitudes,
//! sites on the domain boundary, nearly degenerate domains). Cases are small (tens of
//! sites) so that a million of them is a practical run.

use crate::polygon::Domain;
use crate::predicates::{Point2, WeightedPoint};
use rand::seq::SliceRandom;
use rand::Rng;
use rand_pcg::Pcg64;

/// One stress input: weighted sites and the domain their diagram is restricted to.
#[derive(Clone, Debug)]
pub struct Case {
    pub sites: Vec<WeightedPoint>,
    pub domain: Domain,
}

/// A family of adversarial inputs.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Generator {
    /// Integer grids, equal weights: every cell of four is cocircular.
    IntGrid,
    /// Half-integer grids, equal weights.
    HalfGrid,
    /// Points on a circle, rounded to `f64`: cocircular up to one rounding.
    Circle,
    /// Collinear rows with some points nudged off by one ulp.
    NearCollinear,
    /// Clusters of duplicate positions, with and without weight ties.
    Duplicates,
    /// A few heavy sites hiding 99% of the others, some exactly on the lifted surface.
    HidingWeights,
    /// Grids, circles and rows scaled down to about 1e-150.
    Tiny,
    /// The same scaled up to about 1e150 (near the published limit 2^500).
    Huge,
    /// Sites on the vertices and edges of a random integer polygon with a hole.
    DomainBoundary,
    /// Domains with one-ulp needle spikes and holes one ulp apart.
    NeedleDomain,
}

impl Generator {
    /// Every generator, in table order.
    pub const ALL: [Generator; 10] = [
        Generator::IntGrid,
        Generator::HalfGrid,
        Generator::Circle,
        Generator::NearCollinear,
        Generator::Duplicates,
        Generator::HidingWeights,
        Generator::Tiny,
        Generator::Huge,
        Generator::DomainBoundary,
        Generator::NeedleDomain,
    ];

    /// The name used on the command line and in tables.
    pub fn name(self) -> &'static str {
        match self {
            Generator::IntGrid => "int-grid",
            Generator::HalfGrid => "half-grid",
            Generator::Circle => "circle",
            Generator::NearCollinear => "near-collinear",
            Generator::Duplicates => "duplicates",
            Generator::HidingWeights => "hiding-weights",
            Generator::Tiny => "tiny",
            Generator::Huge => "huge",
            Generator::DomainBoundary => "domain-boundary",
            Generator::NeedleDomain => "needle-domain",
        }
    }

    /// The generator with that name.
    pub fn from_name(name: &str) -> Option<Generator> {
        Generator::ALL.into_iter().find(|g| g.name() == name)
    }

    /// One case.
    pub fn generate(self, rng: &mut Pcg64) -> Case {
        match self {
            Generator::IntGrid => with_box(grid(rng, 1.0, false)),
            Generator::HalfGrid => with_box(grid(rng, 0.5, false)),
            Generator::Circle => circle(rng, false),
            Generator::NearCollinear => with_box(near_collinear(rng, false)),
            Generator::Duplicates => with_box(duplicates(rng)),
            Generator::HidingWeights => hiding_weights(rng),
            Generator::Tiny => {
                let s = tiny_scale(rng);
                scaled(rng, s)
            }
            Generator::Huge => {
                let s = huge_scale(rng);
                scaled(rng, s)
            }
            Generator::DomainBoundary => domain_boundary(rng),
            Generator::NeedleDomain => needle_domain(rng),
        }
    }
}

fn wp(x: f64, y: f64, w: f64) -> WeightedPoint {
    WeightedPoint::new(x, y, w)
}

/// A domain for site-only generators: the sites' bounding box, so that sites sit on
/// its boundary and corners (grown a little where the box would be flat).
fn with_box(sites: Vec<WeightedPoint>) -> Case {
    let domain = bbox_domain(&sites, 1.0);
    Case { sites, domain }
}

fn bbox_domain(sites: &[WeightedPoint], unit: f64) -> Domain {
    let (mut lo, mut hi) = (
        Point2::new(f64::MAX, f64::MAX),
        Point2::new(f64::MIN, f64::MIN),
    );
    for p in sites {
        lo = Point2::new(lo.x.min(p.x), lo.y.min(p.y));
        hi = Point2::new(hi.x.max(p.x), hi.y.max(p.y));
    }
    if sites.is_empty() {
        (lo, hi) = (Point2::new(0.0, 0.0), Point2::new(unit, unit));
    }
    if hi.x - lo.x <= 0.0 {
        (lo.x, hi.x) = (lo.x - unit, hi.x + unit);
    }
    if hi.y - lo.y <= 0.0 {
        (lo.y, hi.y) = (lo.y - unit, hi.y + unit);
    }
    let ring = vec![lo, Point2::new(hi.x, lo.y), hi, Point2::new(lo.x, hi.y)];
    Domain::new(ring, vec![]).expect("a box with positive sides is a valid domain")
}

/// A shuffled `k x m` grid with spacing `step` (times 1, 2 or 3), equal weights; a few
/// points may be missing. `small` keeps it near the origin (for scaling).
fn grid(rng: &mut Pcg64, step: f64, small: bool) -> Vec<WeightedPoint> {
    let (k, m) = (rng.gen_range(1..=7), rng.gen_range(1..=7));
    let s = step * rng.gen_range(1..=3) as f64;
    let (ox, oy) = if small {
        (0.0, 0.0)
    } else {
        (
            step * rng.gen_range(-1000..=1000) as f64,
            step * rng.gen_range(-1000..=1000) as f64,
        )
    };
    let w = *[0.0, 1.0, 0.25, s * s].choose(rng).expect("non-empty");
    let drop = rng.gen_bool(0.3);
    let mut pts: Vec<WeightedPoint> = (0..k)
        .flat_map(|i| (0..m).map(move |j| (i, j)))
        .filter(|_| !drop || rng.gen_bool(0.85))
        .map(|(i, j)| wp(ox + s * i as f64, oy + s * j as f64, w))
        .collect();
    pts.shuffle(rng);
    pts
}

/// `n` points on a circle, rounded; the domain is the circle's polygon (sites on its
/// vertices) or its bounding box.
fn circle(rng: &mut Pcg64, small: bool) -> Case {
    let sites = circle_sites(rng, small);
    let domain = if sites.len() >= 3 && rng.gen_bool(0.5) {
        let ring: Vec<Point2> = sites.iter().map(|p| p.position()).collect();
        Domain::new(ring, vec![]).unwrap_or_else(|_| bbox_domain(&sites, 1.0))
    } else {
        bbox_domain(&sites, 1.0)
    };
    Case { sites, domain }
}

fn circle_sites(rng: &mut Pcg64, small: bool) -> Vec<WeightedPoint> {
    let n = rng.gen_range(3..=40);
    let r = if small {
        rng.gen_range(1.0..10.0)
    } else {
        *[1.0, 1000.0, 1e6, rng.gen_range(0.1..1e4)]
            .choose(rng)
            .expect("non-empty")
    };
    let (cx, cy) = if small {
        (0.0, 0.0)
    } else {
        (
            rng.gen_range(-100..=100) as f64,
            rng.gen_range(-100..=100) as f64,
        )
    };
    let phase = if rng.gen_bool(0.5) {
        0.0
    } else {
        rng.gen_range(0.0..std::f64::consts::TAU)
    };
    let w = if rng.gen_bool(0.5) { 0.0 } else { r * r * 0.01 };
    let mut pts: Vec<WeightedPoint> = (0..n)
        .map(|k| {
            let a = phase + std::f64::consts::TAU * k as f64 / n as f64;
            wp(cx + r * a.cos(), cy + r * a.sin(), w)
        })
        .collect();
    if rng.gen_bool(0.3) {
        // The centre, whose weight decides whether it is hidden.
        pts.push(wp(cx, cy, w));
    }
    pts
}

/// Rows of collinear points (horizontal, vertical or diagonal), a few nudged off their
/// line by one ulp.
fn near_collinear(rng: &mut Pcg64, small: bool) -> Vec<WeightedPoint> {
    let rows = rng.gen_range(1..=4);
    let span = if small { 8 } else { 1000 };
    let mut pts = Vec::new();
    for _ in 0..rows {
        let m = rng.gen_range(3..=15);
        let c = rng.gen_range(-span..=span) as f64;
        let kind = rng.gen_range(0..3);
        for _ in 0..m {
            let t = rng.gen_range(-span..=span) as f64 * if small { 0.5 } else { 1.0 };
            let (mut x, mut y) = match kind {
                0 => (t, c),
                1 => (c, t),
                _ => (t, t + c),
            };
            if rng.gen_bool(0.3) {
                if rng.gen_bool(0.5) {
                    y = nudge(y, rng);
                } else {
                    x = nudge(x, rng);
                }
            }
            pts.push(wp(x, y, 0.0));
        }
    }
    pts
}

/// The next `f64` above finite `v` (`f64::next_up` needs a newer toolchain than the
/// crate's minimum).
pub fn next_up(v: f64) -> f64 {
    if v == 0.0 {
        return f64::from_bits(1);
    }
    let b = v.to_bits();
    f64::from_bits(if v > 0.0 { b + 1 } else { b - 1 })
}

/// The next `f64` below finite `v`.
pub fn next_down(v: f64) -> f64 {
    -next_up(-v)
}

/// `v` moved by one ulp up or down (zero stays: one ulp of it is subnormal, outside the
/// input domain).
fn nudge(v: f64, rng: &mut Pcg64) -> f64 {
    if v == 0.0 {
        v
    } else if rng.gen_bool(0.5) {
        next_up(v)
    } else {
        next_down(v)
    }
}

/// Clusters of duplicates (same position, tied or distinct weights, `-0.0` and `0.0`)
/// among a few scattered points.
fn duplicates(rng: &mut Pcg64) -> Vec<WeightedPoint> {
    let mut pts = Vec::new();
    for _ in 0..rng.gen_range(1..=6) {
        let (x, y) = (
            rng.gen_range(-20..=20) as f64,
            rng.gen_range(-20..=20) as f64,
        );
        let tie = rng.gen_bool(0.5);
        let w0 = rng.gen_range(0..=4) as f64;
        for _ in 0..rng.gen_range(2..=8) {
            let w = if tie { w0 } else { rng.gen_range(0..=4) as f64 };
            // Signed zeros are the same position.
            let x = if x == 0.0 && rng.gen_bool(0.5) {
                -0.0
            } else {
                x
            };
            pts.push(wp(x, y, w));
        }
    }
    for _ in 0..rng.gen_range(0..=10) {
        pts.push(wp(
            rng.gen_range(-20..=20) as f64,
            rng.gen_range(-20..=20) as f64,
            rng.gen_range(0..=4) as f64,
        ));
    }
    pts.shuffle(rng);
    pts
}

/// Four heavy corner sites over about a hundred light ones. The corners' lifts lie in
/// one horizontal plane, so a light site of weight `x^2 + y^2 - 2a^2 + W` is exactly on
/// the lifted surface; some are placed exactly there, some one unit above or below.
fn hiding_weights(rng: &mut Pcg64) -> Case {
    let a = rng.gen_range(4..=64) as f64;
    let big = a * a * rng.gen_range(2..=50) as f64;
    let mut pts: Vec<WeightedPoint> = [(-a, -a), (a, -a), (a, a), (-a, a)]
        .iter()
        .map(|&(x, y)| wp(x, y, big))
        .collect();
    let light = rng.gen_range(60..=120);
    let ai = a as i64;
    for _ in 0..light {
        let (x, y) = (
            rng.gen_range(-ai + 1..ai) as f64,
            rng.gen_range(-ai + 1..ai) as f64,
        );
        let on = x * x + y * y - 2.0 * a * a + big;
        let w = match rng.gen_range(0..4) {
            0 => on,
            1 => on - 1.0,
            _ => rng.gen_range(0.0..a),
        };
        pts.push(wp(x, y, w));
    }
    // One light site that is not hidden keeps the hidden share near 99%.
    if rng.gen_bool(0.5) {
        pts.push(wp(0.0, 0.0, 2.0 * big));
    }
    pts.shuffle(rng);
    with_box(pts)
}

fn tiny_scale(rng: &mut Pcg64) -> f64 {
    *[1e-150, 2f64.powi(-500), 3e-150]
        .choose(rng)
        .expect("non-empty")
}

fn huge_scale(rng: &mut Pcg64) -> f64 {
    // Base coordinates stay within about 24 in magnitude: times this, within 2^500.
    *[1e149, 2f64.powi(495), 1.2e149]
        .choose(rng)
        .expect("non-empty")
}

/// A small grid, circle or set of rows, scaled by `s` (weights by `s^2`), then a few
/// coordinates nudged by one ulp at the new scale.
fn scaled(rng: &mut Pcg64, s: f64) -> Case {
    let base = match rng.gen_range(0..4) {
        0 => grid(rng, 1.0, true),
        1 => grid(rng, 0.5, true),
        2 => circle_sites(rng, true),
        _ => near_collinear(rng, true),
    };
    let mut sites: Vec<WeightedPoint> = base
        .iter()
        .map(|p| wp(p.x * s, p.y * s, p.w * s * s))
        .collect();
    for p in sites.iter_mut() {
        if rng.gen_bool(0.1) {
            p.y = nudge(p.y, rng);
        }
    }
    let domain = bbox_domain(&sites, s);
    Case { sites, domain }
}

/// A star-shaped polygon with integer vertices.
fn star_ring(rng: &mut Pcg64, n: usize, r: f64) -> Vec<Point2> {
    let mut angles: Vec<f64> = (0..n)
        .map(|_| rng.gen_range(0.0..std::f64::consts::TAU))
        .collect();
    angles.sort_by(f64::total_cmp);
    angles
        .iter()
        .map(|a| {
            let rr = r * rng.gen_range(0.4..1.0);
            Point2::new((rr * a.cos()).round(), (rr * a.sin()).round())
        })
        .collect()
}

/// Sites on every vertex of a random integer polygon (with a square hole half the time)
/// and on its edges at exact dyadic fractions, plus a few inside.
fn domain_boundary(rng: &mut Pcg64) -> Case {
    let domain = loop {
        let n = rng.gen_range(3..=12);
        let outer = star_ring(rng, n, 100.0);
        let holes = if rng.gen_bool(0.5) {
            let h = rng.gen_range(2..=8) as f64;
            vec![vec![
                Point2::new(-h, -h),
                Point2::new(-h, h),
                Point2::new(h, h),
                Point2::new(h, -h),
            ]]
        } else {
            vec![]
        };
        if let Ok(d) = Domain::new(outer, holes) {
            break d;
        }
    };
    let w = if rng.gen_bool(0.5) { 0.0 } else { 4.0 };
    let mut sites = Vec::new();
    for ring in domain.rings() {
        let n = ring.len();
        for m in 0..n {
            let (a, b) = (ring[m], ring[(m + 1) % n]);
            sites.push(wp(a.x, a.y, w));
            // Small integers times k/8 are exact: the site is exactly on the edge.
            for _ in 0..rng.gen_range(0..=2) {
                let t = rng.gen_range(1..8) as f64 / 8.0;
                sites.push(wp(a.x + (b.x - a.x) * t, a.y + (b.y - a.y) * t, w));
            }
        }
    }
    let (lo, hi) = domain.bbox();
    for _ in 0..rng.gen_range(0..=10) {
        sites.push(wp(
            rng.gen_range(lo.x..=hi.x).round(),
            rng.gen_range(lo.y..=hi.y).round(),
            if rng.gen_bool(0.5) {
                w
            } else {
                rng.gen_range(0.0..50.0)
            },
        ));
    }
    sites.shuffle(rng);
    Case { sites, domain }
}

/// A square with a needle spike one ulp wide (outward or inward) and two holes one ulp
/// apart, one of them one ulp from the outer boundary; sites at random, on the needle
/// and on the holes' corners.
fn needle_domain(rng: &mut Pcg64) -> Case {
    let l = *[64.0, 1000.0, 3.0].choose(rng).expect("non-empty");
    let m = l * rng.gen_range(0.2..0.8);
    let (m0, m1) = (m, next_up(m));
    let h = l * rng.gen_range(0.1..0.5);
    let outward = rng.gen_bool(0.5);
    let with_holes = rng.gen_bool(0.7);
    let mut outer = vec![
        Point2::new(0.0, 0.0),
        Point2::new(l, 0.0),
        Point2::new(l, l),
    ];
    if outward {
        // Top edge, right to left: up the needle and back down.
        outer.extend([
            Point2::new(m1, l),
            Point2::new(m, l + h),
            Point2::new(m0, l),
        ]);
    } else {
        // A slit into the square from the top edge: down one side and up the other.
        outer.extend([
            Point2::new(m1, l),
            Point2::new(m, l - h),
            Point2::new(m0, l),
        ]);
    }
    outer.push(Point2::new(0.0, l));
    let mut holes = Vec::new();
    if with_holes {
        // Two squares in the lower half: gap of one ulp between them, and the right one
        // one ulp from the outer ring's right edge.
        let y0 = l * 0.1;
        let y1 = l * 0.4;
        let g = l * rng.gen_range(0.4..0.7);
        let x0 = l * 0.1;
        let x3 = next_down(l);
        holes.push(vec![
            Point2::new(x0, y0),
            Point2::new(x0, y1),
            Point2::new(g, y1),
            Point2::new(g, y0),
        ]);
        holes.push(vec![
            Point2::new(next_up(g), y0),
            Point2::new(next_up(g), y1),
            Point2::new(x3, y1),
            Point2::new(x3, y0),
        ]);
    }
    let domain = match Domain::new(outer.clone(), holes) {
        Ok(d) => d,
        Err(_) => Domain::new(outer, vec![]).expect("the needle square is simple"),
    };
    let mut sites = Vec::new();
    for _ in 0..rng.gen_range(3..=30) {
        sites.push(wp(
            rng.gen_range(0.0..l),
            rng.gen_range(0.0..l + h),
            rng.gen_range(0.0..l),
        ));
    }
    // In and on the needle.
    sites.push(wp(m, l + if outward { h * 0.5 } else { -h * 0.5 }, 0.0));
    sites.push(wp(m, if outward { l + h } else { l - h }, 0.0));
    for hole in domain.holes() {
        for p in hole.iter().filter(|_| rng.gen_bool(0.5)) {
            sites.push(wp(p.x, p.y, 0.0));
        }
    }
    sites.shuffle(rng);
    Case { sites, domain }
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::SeedableRng;

    #[test]
    fn every_generator_makes_valid_inputs() {
        let mut rng = Pcg64::seed_from_u64(7);
        for g in Generator::ALL {
            for _ in 0..50 {
                let c = g.generate(&mut rng);
                crate::predicates::domain::validate_weighted_points(&c.sites)
                    .unwrap_or_else(|e| panic!("{}: {e}", g.name()));
                c.domain.validate().unwrap();
            }
        }
    }

    #[test]
    fn names_round_trip() {
        for g in Generator::ALL {
            assert_eq!(Generator::from_name(g.name()), Some(g));
        }
    }
}
