//! Public-API tests of `powerpack::skeleton`: maximum inscribed circles against closed
//! forms, an independent brute-force LP, a dense-grid search and proptest invariants;
//! the straight skeleton against its own `validate()`, the MIC and CGAL's output.

use powerpack::predicates::{orient2d, Point2, Sign};
use powerpack::skeleton::exact::{line_clearance_exact, segment_clearance_exact};
use powerpack::skeleton::{
    convex_mic, disc_inside_convex, disc_inside_polygon, polygon_mic, polygon_mic_with, Circle,
    MicOptions, SkeletonArc, SkeletonError, WEIGHT_RANGE,
};
use proptest::prelude::*;
use rand::{Rng, SeedableRng};
use std::f64::consts::{PI, TAU};

/// Builds the unweighted skeleton of `ring` and checks it, planar and exact.
fn assert_valid_skeleton(ring: &[Point2]) {
    let sk = StraightSkeleton::new(ring, &[]).unwrap_or_else(|e| panic!("{ring:?}: {e}"));
    sk.validate().unwrap_or_else(|e| panic!("{ring:?}: {e}"));
    sk.validate_exact()
        .unwrap_or_else(|e| panic!("{ring:?}: {e}"));
}

#[path = "support/exact_skeleton.rs"]
mod exact_skeleton;
use exact_skeleton::assert_exact_skeleton;

fn regular(n: usize, radius: f64, phase: f64, cx: f64, cy: f64) -> Vec<Point2> {
    (0..n)
        .map(|i| {
            let a = phase + i as f64 * TAU / n as f64;
            Point2::new(cx + radius * a.cos(), cy + radius * a.sin())
        })
        .collect()
}

/// Convex hull (counterclockwise, collinear points dropped) by monotone chain with the
/// exact orientation predicate.
fn hull(mut pts: Vec<Point2>) -> Vec<Point2> {
    pts.sort_by(|a, b| (a.x, a.y).partial_cmp(&(b.x, b.y)).unwrap());
    pts.dedup();
    let mut lower: Vec<Point2> = Vec::new();
    for p in &pts {
        while lower.len() >= 2
            && orient2d(&lower[lower.len() - 2], &lower[lower.len() - 1], p) != Sign::Positive
        {
            lower.pop();
        }
        lower.push(*p);
    }
    let mut upper: Vec<Point2> = Vec::new();
    for p in pts.iter().rev() {
        while upper.len() >= 2
            && orient2d(&upper[upper.len() - 2], &upper[upper.len() - 1], p) != Sign::Positive
        {
            upper.pop();
        }
        upper.push(*p);
    }
    lower.pop();
    upper.pop();
    lower.extend(upper);
    lower
}

/// The independent, slow, obviously correct LP: every triple of edge lines defines a
/// candidate circle tangent to all three; keep the largest one that is feasible.
fn brute_lp(ring: &[Point2]) -> f64 {
    let n = ring.len();
    let lines: Vec<(f64, f64, f64)> = (0..n)
        .map(|i| {
            let (p, q) = (ring[i], ring[(i + 1) % n]);
            let (dx, dy) = (q.x - p.x, q.y - p.y);
            let l = dx.hypot(dy);
            let (ux, uy) = (-dy / l, dx / l);
            (ux, uy, ux * p.x + uy * p.y)
        })
        .collect();
    // Relative to the centroid, so the feasibility tolerance can be tight.
    let (ox, oy) = (
        ring.iter().map(|p| p.x).sum::<f64>() / n as f64,
        ring.iter().map(|p| p.y).sum::<f64>() / n as f64,
    );
    let lines: Vec<(f64, f64, f64)> = lines
        .iter()
        .map(|(ux, uy, b)| (*ux, *uy, b - ux * ox - uy * oy))
        .collect();
    let scale = ring
        .iter()
        .map(|p| (p.x - ox).abs().max((p.y - oy).abs()))
        .fold(0.0, f64::max);
    let mut best = f64::NEG_INFINITY;
    for i in 0..n {
        for j in i + 1..n {
            for k in j + 1..n {
                // u . x - r = b for the three lines, by Cramer's rule.
                let m = [lines[i], lines[j], lines[k]];
                let det3 = |c: [[f64; 3]; 3]| {
                    c[0][0] * (c[1][1] * c[2][2] - c[1][2] * c[2][1])
                        - c[0][1] * (c[1][0] * c[2][2] - c[1][2] * c[2][0])
                        + c[0][2] * (c[1][0] * c[2][1] - c[1][1] * c[2][0])
                };
                let a = m.map(|(ux, uy, _)| [ux, uy, -1.0]);
                let d = det3(a);
                if d.abs() < 1e-12 {
                    continue;
                }
                let col = |c: usize| {
                    let mut b = a;
                    for (row, l) in b.iter_mut().zip(m.iter()) {
                        row[c] = l.2;
                    }
                    det3(b) / d
                };
                let (x, y, r) = (col(0), col(1), col(2));
                let ok = lines
                    .iter()
                    .all(|(ux, uy, b)| ux * x + uy * y - b >= r - 1e-13 * scale);
                if ok && r > best {
                    best = r;
                }
            }
        }
    }
    best
}

fn signed_dist(outer: &[Point2], holes: &[Vec<Point2>], c: Point2) -> f64 {
    let mut inside = false;
    let mut d2 = f64::INFINITY;
    for ring in std::iter::once(outer).chain(holes.iter().map(|h| h.as_slice())) {
        let n = ring.len();
        for i in 0..n {
            let (a, b) = (ring[i], ring[(i + 1) % n]);
            if (a.y > c.y) != (b.y > c.y) && c.x < (b.x - a.x) * (c.y - a.y) / (b.y - a.y) + a.x {
                inside = !inside;
            }
            let (dx, dy) = (b.x - a.x, b.y - a.y);
            let t = (((c.x - a.x) * dx + (c.y - a.y) * dy) / (dx * dx + dy * dy)).clamp(0.0, 1.0);
            let (ex, ey) = (c.x - a.x - t * dx, c.y - a.y - t * dy);
            d2 = d2.min(ex * ex + ey * ey);
        }
    }
    if inside {
        d2.sqrt()
    } else {
        -d2.sqrt()
    }
}

/// Largest signed distance over a `k x k` grid of the bounding box, and the spacing.
fn grid_max(outer: &[Point2], holes: &[Vec<Point2>], k: usize) -> (f64, f64) {
    let (mut lo, mut hi) = ([f64::INFINITY; 2], [f64::NEG_INFINITY; 2]);
    for p in outer {
        lo = [lo[0].min(p.x), lo[1].min(p.y)];
        hi = [hi[0].max(p.x), hi[1].max(p.y)];
    }
    let h = ((hi[0] - lo[0]) / k as f64).max((hi[1] - lo[1]) / k as f64);
    let mut best = f64::NEG_INFINITY;
    for i in 0..=k {
        for j in 0..=k {
            let c = Point2::new(lo[0] + i as f64 * h, lo[1] + j as f64 * h);
            best = best.max(signed_dist(outer, holes, c));
        }
    }
    (best, h)
}

fn assert_convex_ok(ring: &[Point2], c: &Circle) {
    assert!(
        disc_inside_convex(ring, &c.center_approx, c.radius),
        "not inside: {c:?}"
    );
    // Again by the integer evaluation alone, with no float filter.
    let n = ring.len();
    for i in 0..n {
        let (p, q) = (&ring[i], &ring[(i + 1) % n]);
        if p != q {
            assert_ne!(
                line_clearance_exact(p, q, &c.center_approx, c.radius),
                Sign::Negative,
                "edge {i}: {c:?}"
            );
        }
    }
    assert!(c.radius > 0.0 && c.gap >= 0.0 && c.shrink >= 0.0);
    // The certified lower bounds lose a few ulps of the ring's extent.
    let extent = ring
        .iter()
        .map(|p| (p.x - c.center_approx.x).hypot(p.y - c.center_approx.y))
        .fold(0.0, f64::max);
    assert!(c.shrink <= 64.0 * f64::EPSILON * extent, "{c:?}");
}

#[test]
fn regular_ngons_radius_is_the_apothem() {
    for n in 3..=64 {
        for (radius, phase, cx, cy) in [
            (1.0, 0.0, 0.0, 0.0),
            (1000.0, 0.3, 1234.5, -987.25),
            (1e-3, 1.1, 0.5, 0.5),
        ] {
            let ring = regular(n, radius, phase, cx, cy);
            let c = convex_mic(&ring).unwrap();
            let apothem = radius * (PI / n as f64).cos();
            let rel = (c.radius - apothem).abs() / apothem;
            assert!(
                rel < 1e-12,
                "n={n} R={radius}: {} vs {apothem} ({rel:e})",
                c.radius
            );
            let off = (c.center_approx.x - cx).hypot(c.center_approx.y - cy);
            // The centre is unique; its float error scales with the size.
            assert!(off < 1e-9 * radius, "n={n}: centre off by {off:e}");
            assert_convex_ok(&ring, &c);
        }
    }
}

#[test]
fn triangles_match_the_incircle() {
    let mut rng = rand_pcg::Pcg64::seed_from_u64(11);
    for _ in 0..500 {
        let mut p: Vec<Point2> = (0..3)
            .map(|_| Point2::new(rng.gen_range(-10.0..10.0), rng.gen_range(-10.0..10.0)))
            .collect();
        match orient2d(&p[0], &p[1], &p[2]) {
            Sign::Zero => continue,
            Sign::Negative => p.swap(1, 2),
            Sign::Positive => {}
        }
        let (a, b, c) = (p[0], p[1], p[2]);
        let la = (b.x - c.x).hypot(b.y - c.y);
        let lb = (a.x - c.x).hypot(a.y - c.y);
        let lc = (a.x - b.x).hypot(a.y - b.y);
        let area = 0.5 * ((b.x - a.x) * (c.y - a.y) - (b.y - a.y) * (c.x - a.x));
        let s = la + lb + lc;
        let r = 2.0 * area / s;
        let ix = (la * a.x + lb * b.x + lc * c.x) / s;
        let iy = (la * a.y + lb * b.y + lc * c.y) / s;
        let m = convex_mic(&p).unwrap();
        // Skinny triangles are ill-conditioned: compare relative to the longest side.
        let scale = la.max(lb).max(lc);
        assert!((m.radius - r).abs() <= 1e-12 * scale, "{m:?} vs r = {r}");
        assert!((m.center_approx.x - ix).hypot(m.center_approx.y - iy) <= 1e-9 * scale);
        assert_convex_ok(&p, &m);
    }
}

#[test]
fn rectangles_half_short_side_centre_on_mid_segment() {
    for (w, h, x0, y0) in [
        (4.0, 1.0, 0.0, 0.0),
        (1.0, 3.0, -5.0, 2.5),
        (1e6, 1.0, 1e3, 7.0),
        (2.0, 2.0, 0.1, 0.2),
        (0.3, 0.7, 1e5, -1e5),
    ] {
        let ring = [
            Point2::new(x0, y0),
            Point2::new(x0 + w, y0),
            Point2::new(x0 + w, y0 + h),
            Point2::new(x0, y0 + h),
        ];
        let c = convex_mic(&ring).unwrap();
        // The rounded vertices define the true sides; the centre itself is an f64, so
        // the radius can be off by half an ulp of its coordinates.
        let (w, h) = (ring[1].x - ring[0].x, ring[2].y - ring[1].y);
        let short = f64::min(w, h);
        let ulp = f64::EPSILON * x0.abs().max(y0.abs()).max(w).max(h);
        assert!(
            (c.radius - short / 2.0).abs() <= 1e-12 * short + ulp,
            "{w}x{h}: {c:?}"
        );
        let (cx, cy) = (c.center_approx.x - x0, c.center_approx.y - y0);
        let tol = 1e-9 * w.max(h);
        if w >= h {
            assert!((cy - h / 2.0).abs() <= tol && cx >= h / 2.0 - tol && cx <= w - h / 2.0 + tol);
        } else {
            assert!((cx - w / 2.0).abs() <= tol && cy >= w / 2.0 - tol && cy <= h - w / 2.0 + tol);
        }
        assert_convex_ok(&ring, &c);
    }
}

/// Random convex rings, some with nearly collinear vertices and very short edges, the
/// way clipped power cells come out.
fn random_convex(rng: &mut impl Rng, kind: usize) -> Vec<Point2> {
    let n = rng.gen_range(3..14);
    let (cx, cy) = (rng.gen_range(-1e3..1e3), rng.gen_range(-1e3..1e3));
    let (ax, ay) = (rng.gen_range(0.1..50.0), rng.gen_range(0.1..50.0));
    let mut pts: Vec<Point2> = (0..n.max(3) * 3)
        .map(|_| {
            let t = rng.gen_range(0.0..TAU);
            Point2::new(cx + ax * t.cos(), cy + ay * t.sin())
        })
        .collect();
    let base = hull(pts.clone());
    let m = base.len();
    match kind % 3 {
        // Nearly collinear: edge midpoints pushed out by a relative 1e-13.
        1 => {
            for i in 0..m {
                let (p, q) = (base[i], base[(i + 1) % m]);
                let (mx, my) = (0.5 * (p.x + q.x), 0.5 * (p.y + q.y));
                let (nx, ny) = (q.y - p.y, p.x - q.x);
                pts.push(Point2::new(mx + 1e-13 * nx, my + 1e-13 * ny));
            }
        }
        // Very short edges: each vertex doubled by a tiny step along its edge.
        2 => {
            for i in 0..m {
                let (p, q) = (base[i], base[(i + 1) % m]);
                pts.push(Point2::new(
                    p.x + 1e-11 * (q.x - p.x),
                    p.y + 1e-11 * (q.y - p.y),
                ));
            }
        }
        _ => {}
    }
    hull(pts)
}

#[test]
fn random_convex_matches_the_brute_force_lp() {
    let mut rng = rand_pcg::Pcg64::seed_from_u64(2024);
    let mut worst: f64 = 0.0;
    let mut worst_shrink: f64 = 0.0;
    for trial in 0..1500 {
        let ring = random_convex(&mut rng, trial);
        if ring.len() < 3 {
            continue;
        }
        let c = convex_mic(&ring).unwrap_or_else(|e| panic!("{e}: {ring:?}"));
        let expect = brute_lp(&ring);
        let rel = (c.radius - expect).abs() / expect;
        worst = worst.max(rel);
        worst_shrink = worst_shrink.max(c.shrink / c.radius);
        assert!(
            rel < 1e-9,
            "trial {trial}: {} vs {expect} ({rel:e}) {ring:?}",
            c.radius
        );
        assert_convex_ok(&ring, &c);
    }
    eprintln!("convex MIC vs brute-force LP: worst relative difference {worst:e}, worst relative shrink {worst_shrink:e}");
}

#[test]
fn convex_mic_metamorphic_translate_scale_rotate_start() {
    let mut rng = rand_pcg::Pcg64::seed_from_u64(5);
    for trial in 0..300 {
        let ring = random_convex(&mut rng, trial);
        // Exact transforms: translation of a ring snapped to a dyadic grid, scaling by
        // 2^k, rotation of the start vertex. Radius must agree to float accuracy.
        let grid = 2f64.powi(-30);
        let ring = hull(
            ring.iter()
                .map(|p| Point2::new((p.x / grid).round() * grid, (p.y / grid).round() * grid))
                .collect(),
        );
        let c = convex_mic(&ring).unwrap();
        let moved: Vec<Point2> = ring
            .iter()
            .map(|p| Point2::new(p.x + 3.0, p.y - 8.0))
            .collect();
        let scaled: Vec<Point2> = ring
            .iter()
            .map(|p| Point2::new(p.x * 0.25, p.y * 0.25))
            .collect();
        let mut rotated = ring.clone();
        rotated.rotate_left(trial % ring.len());
        let tol = 1e-10 * c.radius.max(1.0);
        assert!((convex_mic(&moved).unwrap().radius - c.radius).abs() <= tol);
        assert!((convex_mic(&scaled).unwrap().radius * 4.0 - c.radius).abs() <= tol);
        assert!((convex_mic(&rotated).unwrap().radius - c.radius).abs() <= tol);
        // Deterministic: same input, same bits.
        assert_eq!(convex_mic(&ring).unwrap(), c);
    }
}

#[test]
fn degenerate_rings() {
    // Repeated vertices and a closing duplicate are dropped.
    let ring = [
        Point2::new(0.0, 0.0),
        Point2::new(0.0, 0.0),
        Point2::new(1.0, 0.0),
        Point2::new(1.0, 1.0),
        Point2::new(0.0, 1.0),
        Point2::new(0.0, 0.0),
    ];
    let c = convex_mic(&ring).unwrap();
    assert!((c.radius - 0.5).abs() < 1e-15);
    // Exactly collinear extra vertices.
    let ring = [
        Point2::new(0.0, 0.0),
        Point2::new(0.5, 0.0),
        Point2::new(1.0, 0.0),
        Point2::new(1.0, 0.5),
        Point2::new(1.0, 1.0),
        Point2::new(0.0, 1.0),
    ];
    assert!((convex_mic(&ring).unwrap().radius - 0.5).abs() < 1e-15);
    // Tiny and huge magnitudes.
    for s in [1e-150, 1e-30, 1e30, 1e140] {
        let ring = regular(7, s, 0.2, 3.0 * s, -s);
        let c = convex_mic(&ring).unwrap();
        let apothem = s * (PI / 7.0).cos();
        assert!((c.radius - apothem).abs() < 1e-12 * apothem, "{s}: {c:?}");
        assert_convex_ok(&ring, &c);
    }
    // Zero area, too few points, out of domain.
    assert!(convex_mic(&[
        Point2::new(0.0, 0.0),
        Point2::new(1.0, 1.0),
        Point2::new(2.0, 2.0)
    ])
    .is_err());
    assert!(convex_mic(&[Point2::new(0.0, 0.0), Point2::new(1.0, 1.0)]).is_err());
    assert!(convex_mic(&[
        Point2::new(0.0, 0.0),
        Point2::new(1e200, 0.0),
        Point2::new(0.0, 1.0)
    ])
    .is_err());
}

/// A star-shaped ring: random radii at jittered, evenly spread angles (non-convex in
/// general; with `n >= 6` and `rmin >= 0.5` every edge stays 0.29 from the origin).
fn star(rng: &mut impl Rng, n: usize, rmin: f64) -> Vec<Point2> {
    (0..n)
        .map(|i| {
            let a = (i as f64 + rng.gen_range(0.0..0.8)) * TAU / n as f64;
            let r = rng.gen_range(rmin..1.0);
            Point2::new(r * a.cos(), r * a.sin())
        })
        .collect()
}

fn square_hole(cx: f64, cy: f64, s: f64) -> Vec<Point2> {
    // Clockwise, as holes are.
    vec![
        Point2::new(cx - s, cy - s),
        Point2::new(cx - s, cy + s),
        Point2::new(cx + s, cy + s),
        Point2::new(cx + s, cy - s),
    ]
}

#[test]
fn non_convex_matches_dense_grid() {
    let mut rng = rand_pcg::Pcg64::seed_from_u64(99);
    let mut max_gap: f64 = 0.0;
    for trial in 0..40 {
        let n = rng.gen_range(6..16);
        let outer = star(&mut rng, n, 0.5);
        let holes = if trial % 2 == 0 {
            vec![square_hole(
                rng.gen_range(-0.05..0.05),
                rng.gen_range(-0.05..0.05),
                0.1,
            )]
        } else {
            vec![]
        };
        let c = polygon_mic(&outer, &holes).unwrap();
        assert!(
            disc_inside_polygon(&outer, &holes, &c.center_approx, c.radius),
            "{c:?}"
        );
        for ring in std::iter::once(&outer).chain(holes.iter()) {
            for i in 0..ring.len() {
                let (p, q) = (&ring[i], &ring[(i + 1) % ring.len()]);
                let s = segment_clearance_exact(p, q, &c.center_approx, c.radius);
                assert_ne!(s, Sign::Negative, "trial {trial}");
            }
        }
        max_gap = max_gap.max(c.gap / c.radius);
        let (g, h) = grid_max(&outer, &holes, 400);
        // Grid points are candidates (so we are at least as good, up to float), and the
        // optimum is within a half diagonal of some grid point.
        assert!(
            c.radius >= g - 1e-12,
            "trial {trial}: {} < grid {g}",
            c.radius
        );
        assert!(
            c.radius <= g + h * 0.7072,
            "trial {trial}: {} > grid {g} + {h}",
            c.radius
        );
        assert!(c.gap <= 1e-8, "trial {trial}: gap {}", c.gap);
    }
    eprintln!("polygon_mic: largest reported gap / radius {max_gap:e}");
}

#[test]
fn polygon_mic_of_convex_input_is_convex_mic() {
    let ring = regular(9, 2.0, 0.1, 1.0, 1.0);
    let a = polygon_mic(&ring, &[]).unwrap();
    let b = convex_mic(&ring).unwrap();
    assert_eq!(a, b);
    // Clockwise input is normalised.
    let mut cw = ring.clone();
    cw.reverse();
    assert_eq!(polygon_mic(&cw, &[]).unwrap().radius, b.radius);
}

#[test]
fn annulus_like_square_with_hole() {
    // 10x10 square with a centred 2x2 hole: the disc sits in a corner region, tangent
    // to two outer sides and the hole's corner vertex (a point site).
    let outer = [
        Point2::new(0.0, 0.0),
        Point2::new(10.0, 0.0),
        Point2::new(10.0, 10.0),
        Point2::new(0.0, 10.0),
    ];
    let holes = vec![square_hole(5.0, 5.0, 1.0)];
    let c = polygon_mic(&outer, &holes).unwrap();
    // Centre (r, r), distance to (4, 4) is r: sqrt(2)(4 - r) = r.
    let r = 4.0 * 2f64.sqrt() / (1.0 + 2f64.sqrt());
    assert!((c.radius - r).abs() < 1e-9, "{c:?} vs {r}");
    assert!(disc_inside_polygon(
        &outer,
        &holes,
        &c.center_approx,
        c.radius
    ));
}

#[test]
fn budget_exhaustion_reports_a_larger_gap() {
    // A long thin channel gives a flat optimum: a tiny cell budget leaves a gap.
    let outer = [
        Point2::new(0.0, 0.0),
        Point2::new(100.0, 0.0),
        Point2::new(100.0, 1.0),
        Point2::new(50.0, 1.0),
        Point2::new(50.0, 0.9),
        Point2::new(0.0, 1.0),
    ];
    let opts = MicOptions::default().with_max_cells(50);
    let c = polygon_mic_with(&outer, &[], &opts).unwrap();
    assert!(disc_inside_polygon(&outer, &[], &c.center_approx, c.radius));
    let (g, _) = grid_max(&outer, &[], 2000);
    assert!(c.radius + c.gap >= g, "{c:?} grid {g}");
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(64))]

    #[test]
    fn prop_convex_disc_inside_and_optimal(seed in any::<u64>(), kind in 0usize..3) {
        let mut rng = rand_pcg::Pcg64::seed_from_u64(seed);
        let ring = random_convex(&mut rng, kind);
        prop_assume!(ring.len() >= 3);
        let c = convex_mic(&ring).unwrap();
        prop_assert!(disc_inside_convex(&ring, &c.center_approx, c.radius));
        let expect = brute_lp(&ring);
        prop_assert!(c.radius + c.gap >= expect * (1.0 - 1e-9));
    }

    #[test]
    fn prop_polygon_disc_inside_and_no_larger_disc(seed in any::<u64>(), n in 6usize..12, hole in any::<bool>()) {
        let mut rng = rand_pcg::Pcg64::seed_from_u64(seed);
        let outer = star(&mut rng, n, 0.5);
        let holes = if hole { vec![square_hole(0.0, 0.0, 0.1)] } else { vec![] };
        let c = polygon_mic(&outer, &holes).unwrap();
        prop_assert!(disc_inside_polygon(&outer, &holes, &c.center_approx, c.radius));
        let (g, _) = grid_max(&outer, &holes, 120);
        prop_assert!(g <= c.radius + c.gap + 1e-12, "grid found {} > {} + {}", g, c.radius, c.gap);
    }
}

// ---------------------------------------------------------------- straight skeleton

use powerpack::skeleton::StraightSkeleton;
use std::path::Path;

/// Clusters of nodes closer than `tol` in position and time, as (x, y, time).
fn clusters(nodes: &[(f64, f64, f64)], tol: f64) -> Vec<(f64, f64, f64)> {
    let mut out: Vec<(f64, f64, f64)> = Vec::new();
    for n in nodes {
        let close =
            |m: &(f64, f64, f64)| (m.0 - n.0).hypot(m.1 - n.1) <= tol && (m.2 - n.2).abs() <= tol;
        if !out.iter().any(close) {
            out.push(*n);
        }
    }
    out
}

#[path = "support/poly_case.rs"]
mod poly_case;
use poly_case::parse_poly;

#[test]
fn skeleton_matches_cgal_reference_cases() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("reference/ss2");
    let mut names: Vec<String> = std::fs::read_dir(root.join("cases"))
        .expect("reference/ss2/cases exists")
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .filter(|n| n.ends_with(".poly"))
        .collect();
    names.sort();
    assert!(names.len() >= 20, "only {} reference cases", names.len());
    let (mut with_holes, mut nonconvex) = (0, 0);
    for name in &names {
        let stem = name.trim_end_matches(".poly");
        let (outer, holes) =
            parse_poly(&std::fs::read_to_string(root.join("cases").join(name)).unwrap());
        with_holes += usize::from(!holes.is_empty());
        nonconvex += usize::from(stem.starts_with("nonconvex"));
        let expected = std::fs::read_to_string(root.join("expected").join(format!("{stem}.nodes")))
            .unwrap_or_else(|_| panic!("no CGAL output for {stem}"));
        let cgal: Vec<(f64, f64, f64)> = expected
            .lines()
            .skip(1)
            .map(|l| {
                let v: Vec<f64> = l.split_whitespace().map(|t| t.parse().unwrap()).collect();
                (v[0], v[1], v[2])
            })
            .collect();
        let sk = StraightSkeleton::new(&outer, &holes).unwrap_or_else(|e| panic!("{stem}: {e}"));
        sk.validate().unwrap_or_else(|e| panic!("{stem}: {e}"));
        let checked = sk
            .validate_exact()
            .unwrap_or_else(|e| panic!("{stem}: {e}"));
        // Every event node is checked exactly, also those of a borrowed time.
        assert_eq!(checked, sk.interior_nodes().count(), "{stem}");
        assert!(sk.float_fallbacks().none(), "{stem}");
        let ours: Vec<(f64, f64, f64)> = sk
            .interior_nodes()
            .map(|n| (n.position_approx.x, n.position_approx.y, n.time))
            .collect();
        let size = outer
            .iter()
            .map(|p| p.x.abs().max(p.y.abs()))
            .fold(0.0, f64::max);
        // CGAL keeps coincident nodes of simultaneous events (n - 2 at a regular
        // n-gon's centre); we merge them. Compare the multisets of distinct nodes.
        let tol = 1e-7 * size;
        let (a, b) = (clusters(&cgal, tol), clusters(&ours, tol));
        if stem.starts_with("known_diff_") {
            // A convention for a degenerate event, not an error on either side (see
            // reference/regen_ss2.sh). Edges 5 and 10 lie on one line; when edges 6..9
            // between them are gone, the zero-length wavefront edge 6 sits between two
            // coincident offset lines (D = T = 0: concurrent at all times). We remove it
            // and move the vertex of 5 and 10 along their common normal (node on lines
            // 5, 10, 14 at t = 4.6658); CGAL keeps edge 6, whose vertex then slides along
            // the common line (node on lines 5, 6, 10, 12 at t = 4.5677). The other 11
            // nodes agree.
            let common = a.iter().filter(|n| {
                b.iter()
                    .any(|m| (m.0 - n.0).hypot(m.1 - n.1) <= tol && (m.2 - n.2).abs() <= tol)
            });
            assert_eq!(a.len(), b.len(), "{stem}: CGAL {a:?}\nours {b:?}");
            assert_eq!(
                common.count() + 1,
                a.len(),
                "{stem}: CGAL {a:?}\nours {b:?}"
            );
            continue;
        }
        assert_eq!(a.len(), b.len(), "{stem}: CGAL {a:?}\nours {b:?}");
        let mut used = vec![false; b.len()];
        for n in &a {
            let hit = (0..b.len()).find(|&k| {
                !used[k] && (b[k].0 - n.0).hypot(b[k].1 - n.1) <= tol && (b[k].2 - n.2).abs() <= tol
            });
            match hit {
                Some(k) => used[k] = true,
                None => panic!("{stem}: CGAL node {n:?} not found in ours {b:?}"),
            }
        }
    }
    assert!(with_holes >= 3 && nonconvex >= 5);
}

/// Rounded regular n-gons: the float vertices are not exactly regular, so the exact
/// event times differ (by about 1e-16) and the skeleton keeps up to n - 2 distinct nodes
/// at the centre, as CGAL's does. They form one cluster at the centre, at the apothem.
#[test]
fn skeleton_regular_ngons_one_centre_cluster() {
    for n in 3..=40 {
        let ring = regular(n, 5.0, 0.37 * n as f64, -2.0, 7.0);
        let sk = StraightSkeleton::new(&ring, &[]).unwrap();
        sk.validate().unwrap_or_else(|e| panic!("n={n}: {e}"));
        let inner: Vec<_> = sk.interior_nodes().collect();
        assert!(
            !inner.is_empty() && inner.len() <= n - 2,
            "n={n}: {inner:?}"
        );
        let apothem = 5.0 * (PI / n as f64).cos();
        for node in &inner {
            assert!((node.time - apothem).abs() < 1e-9 * apothem, "n={n}");
            let off = (node.position_approx.x + 2.0).hypot(node.position_approx.y - 7.0);
            assert!(off < 1e-9, "n={n}: {node:?}");
        }
        // A tree: n input vertices, n arcs from them, inner nodes joined by the rest.
        assert_eq!(sk.arcs.len(), n + inner.len() - 1, "n={n}");
    }
}

/// Exactly simultaneous events with irrational times: exact ties give one node each.
#[test]
fn skeleton_exact_ties_merge_into_one_node() {
    let p = |v: &[(f64, f64)]| {
        v.iter()
            .map(|&(x, y)| Point2::new(x, y))
            .collect::<Vec<_>>()
    };
    // A rhombus has an incircle: all four sides (length sqrt 5) reach the centre at
    // t = 2 / sqrt 5 at once.
    let rhombus = p(&[(2.0, 0.0), (0.0, 1.0), (-2.0, 0.0), (0.0, -1.0)]);
    let sk = StraightSkeleton::new(&rhombus, &[]).unwrap();
    sk.validate().unwrap();
    let inner: Vec<_> = sk.interior_nodes().collect();
    assert_eq!(inner.len(), 1, "{inner:?}");
    assert!((inner[0].time - 2.0 / 5f64.sqrt()).abs() < 1e-15);
    assert_eq!(sk.arcs.len(), 4);
    // The same rhombus scaled by 2^-3 and moved (exact transforms): still one node.
    let moved: Vec<Point2> = rhombus
        .iter()
        .map(|q| Point2::new(q.x * 0.125 + 1e3, q.y * 0.125 - 7.5))
        .collect();
    assert_eq!(
        StraightSkeleton::new(&moved, &[])
            .unwrap()
            .interior_nodes()
            .count(),
        1
    );
    // A regular-octagon-like ring with the square's symmetry and sqrt 2 edge lengths:
    // every event comes in an exact group of four (or one at the centre). No two nodes
    // may be closer than float noise: exact ties were merged, distinct events are apart.
    for (a, b) in [(3.0, 1.0), (5.0, 2.0), (7.0, 3.0), (2.0, 1.0)] {
        let ring = p(&[
            (a, b),
            (b, a),
            (-b, a),
            (-a, b),
            (-a, -b),
            (-b, -a),
            (b, -a),
            (a, -b),
        ]);
        let sk = StraightSkeleton::new(&ring, &[]).unwrap();
        sk.validate().unwrap_or_else(|e| panic!("({a}, {b}): {e}"));
        let inner: Vec<(f64, f64, f64)> = sk
            .interior_nodes()
            .map(|n| (n.position_approx.x, n.position_approx.y, n.time))
            .collect();
        assert_eq!(
            clusters(&inner, 1e-9).len(),
            inner.len(),
            "({a}, {b}): {inner:?}"
        );
        assert!(inner.len() == 1 || inner.len() % 4 == 0 || inner.len() % 4 == 1);
        // Invariant under the quarter turn (x, y) -> (-y, x).
        for &(x, y, t) in &inner {
            assert!(
                inner
                    .iter()
                    .any(|m| (m.0 + y).hypot(m.1 - x) < 1e-12 && (m.2 - t).abs() < 1e-12),
                "({a}, {b}): {inner:?}"
            );
        }
    }
}

/// Mirror-symmetric tips (stress trials 9643, 10946 and 18658): the two edges at the tip
/// collapse at one instant, where four offset lines meet. Processing one edge event
/// leaves the other edge with zero length but growing; it must still go (the wavefront
/// polygon has no zero-length edge), so the arcs of the tip and of both its neighbours
/// end at one node. Kept, the edge grew again and its neighbour's arc ran through that
/// node, which the planar check saw as a crossing. CGAL agrees (reference cases
/// `grid_regress_tip_collapse_*`).
#[test]
fn skeleton_tip_whose_two_edges_collapse_at_once() {
    let cases: [(usize, &[(f64, f64)]); 3] = [
        (
            7,
            &[
                (24.0, 0.0),
                (18.0, 9.0),
                (12.0, 12.0),
                (3.0, 12.0),
                (-3.0, 15.0),
                (-9.0, 18.0),
                (-9.0, 6.0),
                (-24.0, 6.0),
                (-12.0, -3.0),
                (-21.0, -15.0),
                (-9.0, -15.0),
                (-3.0, -18.0),
                (6.0, -18.0),
                (9.0, -12.0),
                (21.0, -9.0),
            ],
        ),
        (
            0,
            &[
                (4.5, 0.0),
                (2.0, 1.0),
                (2.5, 3.5),
                (0.5, 3.0),
                (-1.0, 2.5),
                (-2.0, 2.0),
                (-2.5, 0.5),
                (-2.5, -0.5),
                (-2.0, -1.5),
                (-1.5, -3.5),
                (0.5, -3.0),
                (2.5, -3.5),
                (2.0, -1.0),
            ],
        ),
        (
            8,
            &[
                (12.0, 0.0),
                (12.0, 6.0),
                (9.0, 12.0),
                (3.0, 12.0),
                (-3.0, 21.0),
                (-9.0, 18.0),
                (-21.0, 15.0),
                (-12.0, 3.0),
                (-24.0, -6.0),
                (-9.0, -6.0),
                (-9.0, -12.0),
                (-3.0, -18.0),
                (6.0, -24.0),
                (18.0, -21.0),
                (24.0, -12.0),
            ],
        ),
    ];
    for (tip, v) in cases {
        let ring = pts(v);
        assert_valid_skeleton(&ring);
        let sk = StraightSkeleton::new(&ring, &[]).unwrap();
        let m = ring.len();
        let end = |i: usize| {
            let node = sk
                .nodes
                .iter()
                .position(|n| n.input_vertex == Some(i))
                .unwrap();
            let arcs: Vec<_> = sk.arcs.iter().filter(|a| a.from == node).collect();
            assert_eq!(arcs.len(), 1, "{ring:?}");
            arcs[0].to
        };
        let at = end(tip);
        assert_eq!(end((tip + m - 1) % m), at, "{ring:?}");
        assert_eq!(end((tip + 1) % m), at, "{ring:?}");
        // The tip's node: three arcs in, one out (the vertex of the two outer lines).
        assert_eq!(
            sk.arcs
                .iter()
                .filter(|a| a.from == at || a.to == at)
                .count(),
            4,
            "{ring:?}"
        );
    }
}

/// A corridor of height 2 whose top wall steps up by `d` halfway: at t = 1 the bottom
/// line meets the lower top piece (a zero-width spike), and the ring left is flat on
/// the right but `d` thick on the left, which collapses at t = 1 + d / 2 (CGAL: nodes
/// (1 + d/2, 1 + d/2), (4 - d/2, 1 + d/2), (4, 1), (9, 1)). The float flatness test
/// (mean width below 1e-9 times the size) called that ring flat for d <= 1e-8 and ended
/// the left room at t = 1; the exact test does not.
#[test]
fn skeleton_thin_ring_after_a_spike_is_not_flat() {
    for d in [1e-3, 1e-8, 1e-10, 1e-12] {
        let ring = pts(&[
            (0.0, 0.0),
            (10.0, 0.0),
            (10.0, 2.0),
            (5.0, 2.0),
            (5.0, 2.0 + d),
            (0.0, 2.0 + d),
        ]);
        assert_valid_skeleton(&ring);
        let sk = StraightSkeleton::new(&ring, &[]).unwrap();
        let h = ((2.0 + d) - 2.0) / 2.0;
        let deep = sk.deepest_node().unwrap();
        assert!((deep.time - (1.0 + h)).abs() <= 1e-15, "d = {d}: {deep:?}");
        assert!(deep.time > 1.0, "d = {d}: {deep:?}");
        let inner: Vec<_> = sk.interior_nodes().collect();
        assert_eq!(inner.len(), 4, "d = {d}: {inner:?}");
        for (x, y, t) in [
            (1.0 + h, 1.0 + h, 1.0 + h),
            (4.0 - h, 1.0 + h, 1.0 + h),
            (4.0, 1.0, 1.0),
            (9.0, 1.0, 1.0),
        ] {
            assert!(
                inner
                    .iter()
                    .any(|n| (n.position_approx.x - x).abs() <= 1e-14
                        && (n.position_approx.y - y).abs() <= 1e-14
                        && (n.time - t).abs() <= 1e-14),
                "d = {d}: no node ({x}, {y}, {t}) in {inner:?}"
            );
        }
    }
}

/// A (2 + d) x 2 rectangle: its flat ring at t = 1 ends at two nodes, (1, 1) and
/// (1 + d, 1), joined by the ridge. The float clustering (points within 1e-9 times the
/// size are one) merged them for d <= 1e-10, a node then off the offset lines of the
/// short edge; the exact one keeps them apart down to one ulp.
#[test]
fn skeleton_flat_ring_keeps_nodes_apart_by_a_hair() {
    for d in [1e-3, 1e-10, 1e-12, 2.0 * f64::EPSILON] {
        let w = 2.0 + d;
        let h = (w - 2.0) / 2.0;
        let ring = pts(&[(0.0, 0.0), (w, 0.0), (w, 2.0), (0.0, 2.0)]);
        assert_valid_skeleton(&ring);
        let sk = StraightSkeleton::new(&ring, &[]).unwrap();
        let mut inner: Vec<(f64, f64, f64)> = sk
            .interior_nodes()
            .map(|n| (n.position_approx.x, n.position_approx.y, n.time))
            .collect();
        inner.sort_by(|a, b| a.0.total_cmp(&b.0));
        assert_eq!(inner.len(), 2, "d = {d}: {inner:?}");
        for &(x, y, t) in &inner {
            assert!(
                (y - 1.0).abs() <= 1e-15 && (t - 1.0).abs() <= 1e-15,
                "d = {d}: {inner:?}"
            );
            assert!((x - 1.0).abs() <= 1e-15 || (x - 1.0 - 2.0 * h).abs() <= 1e-15);
        }
        let gap = inner[1].0 - inner[0].0;
        assert!(
            (gap - 2.0 * h).abs() <= 0.25 * 2.0 * h,
            "d = {d}: {inner:?}"
        );
        assert_eq!(sk.arcs.len(), 5, "d = {d}");
    }
}

#[test]
fn skeleton_deepest_node_is_the_convex_mic() {
    let mut rng = rand_pcg::Pcg64::seed_from_u64(77);
    for trial in 0..400 {
        let ring = random_convex(&mut rng, trial);
        let sk = StraightSkeleton::new(&ring, &[]).unwrap_or_else(|e| panic!("{trial}: {e}"));
        sk.validate()
            .unwrap_or_else(|e| panic!("trial {trial}: {e}: {ring:?}"));
        let deep = sk.deepest_node().unwrap();
        let mic = convex_mic(&ring).unwrap();
        let rel = (deep.time - mic.radius).abs() / mic.radius;
        assert!(
            rel < 1e-9,
            "trial {trial}: skeleton {} vs MIC {}",
            deep.time,
            mic.radius
        );
        // The centre is unique unless the optimum is a segment (parallel edges): then
        // the skeleton's node must still be a Chebyshev centre, i.e. as deep.
        let depth = signed_dist(&ring, &[], deep.position_approx);
        assert!(
            (depth - mic.radius).abs() < 1e-8 * mic.radius.max(1.0),
            "trial {trial}"
        );
    }
}

#[test]
fn skeleton_non_convex_and_holes_validate() {
    let mut rng = rand_pcg::Pcg64::seed_from_u64(8);
    for trial in 0..200 {
        let n = rng.gen_range(6..30);
        let outer = star(&mut rng, n, 0.5);
        let holes = match trial % 3 {
            0 => vec![],
            1 => vec![square_hole(
                rng.gen_range(-0.05..0.05),
                rng.gen_range(-0.05..0.05),
                0.1,
            )],
            _ => vec![
                square_hole(-0.12, 0.0, 0.05),
                vec![
                    Point2::new(0.08, -0.05),
                    Point2::new(0.1, 0.1),
                    Point2::new(0.2, 0.0),
                ],
            ],
        };
        let sk = StraightSkeleton::new(&outer, &holes).unwrap_or_else(|e| panic!("{trial}: {e}"));
        sk.validate()
            .unwrap_or_else(|e| panic!("trial {trial}: {e}\n{outer:?}\n{holes:?}"));
        // Unit weights: every node's time is its distance to the boundary, at most
        // the MIC radius; the deepest node is a disc inside the polygon.
        let deep = sk.deepest_node().unwrap();
        let mic = polygon_mic(&outer, &holes).unwrap();
        assert!(deep.time <= mic.radius + mic.gap + 1e-9, "trial {trial}");
    }
}

#[test]
fn weighted_skeleton_validates_and_scales() {
    let ring = regular(7, 3.0, 0.2, 0.0, 0.0);
    // Uniform weight 2: same graph, times halved.
    let a = StraightSkeleton::new(&ring, &[]).unwrap();
    let b = StraightSkeleton::with_weights(&ring, &[], &[2.0; 7]).unwrap();
    b.validate().unwrap();
    assert!((a.deepest_node().unwrap().time - 2.0 * b.deepest_node().unwrap().time).abs() < 1e-12);
    // One fast edge pushes the deepest node away from it.
    let mut w = [1.0; 7];
    w[0] = 3.0;
    let c = StraightSkeleton::with_weights(&ring, &[], &w).unwrap();
    c.validate().unwrap();
    let rect = [
        Point2::new(0.0, 0.0),
        Point2::new(6.0, 0.0),
        Point2::new(6.0, 2.0),
        Point2::new(0.0, 2.0),
    ];
    let d = StraightSkeleton::with_weights(&rect, &[], &[1.0, 1.0, 3.0, 1.0]).unwrap();
    d.validate().unwrap();
    // Bottom at speed 1 and top at 3 meet at y = 0.5, time 0.5.
    let deep = d.deepest_node().unwrap();
    assert!((deep.time - 0.5).abs() < 1e-12 && (deep.position_approx.y - 0.5).abs() < 1e-12);
    assert!(StraightSkeleton::with_weights(&rect, &[], &[1.0, 0.0, 1.0, 1.0]).is_err());
    assert!(StraightSkeleton::with_weights(&rect, &[], &[1.0; 3]).is_err());
}

fn pts(v: &[(f64, f64)]) -> Vec<Point2> {
    v.iter().map(|&(x, y)| Point2::new(x, y)).collect()
}

/// Collinear edges of different weights: the wavefront has a step there, which moves
/// along the perpendicular at the shared vertex (a wall, line `n + k`). Each ring failed
/// `validate()` before walls: nodes off their offset lines, or (the second) the two
/// sides of the step crossing other arcs.
#[test]
fn weighted_collinear_edges_make_a_step_on_the_perpendicular() {
    let ring = pts(&[(0.0, 0.0), (1.0, 0.0), (2.0, 0.0), (2.0, 2.0), (0.0, 2.0)]);
    for w in [[1.0, 3.0, 1.0, 1.0, 1.0], [3.0, 1.0, 1.0, 1.0, 1.0]] {
        let sk = StraightSkeleton::with_weights(&ring, &[], &w).unwrap();
        sk.validate().unwrap();
        sk.validate_exact().unwrap();
        assert_eq!(sk.wall_vertex(5), Some(1));
        assert_eq!(sk.wall_vertex(4), None);
        // Vertex 1 starts both sides of the step, both on x = 1.
        let from1: Vec<_> = sk.arcs.iter().filter(|a| a.from == 1).collect();
        assert_eq!(from1.len(), 2, "{w:?}");
        for a in from1 {
            assert!(a.left_edge == 5 || a.right_edge == 5);
            assert!((sk.nodes[a.to].position_approx.x - 1.0).abs() < 1e-12);
        }
        // Bottom (speed 1 on the slow side), top and left meet at (1, 1) at time 1.
        let deep = sk.deepest_node().unwrap();
        assert!((deep.time - 1.0).abs() < 1e-12);
        assert!((deep.position_approx.x - 1.0).abs() < 1e-12);
    }
    for (ring, w) in [
        (
            pts(&[(-4.0, -1.0), (-1.0, -4.0), (2.0, -4.0), (7.0, -4.0)]),
            vec![1.0, 1.0, 3.0, 1.0],
        ),
        (
            pts(&[(7.0, 0.0), (2.0, 3.0), (-3.0, 6.0), (-5.0, -8.0)]),
            vec![1.0, 2.0, 1.0, 1.0],
        ),
    ] {
        let sk = StraightSkeleton::with_weights(&ring, &[], &w).unwrap();
        sk.validate().unwrap_or_else(|e| panic!("{ring:?}: {e}"));
        sk.validate_exact().unwrap();
    }
}

/// Vertex events: two wavefront vertices meeting head-on at one point, processed as a
/// split at an end of a front. Minimised from `stress_counts_integer_stars` runs where
/// the wavefront stopped: the first (before this fix) joined again the two rings its
/// vertex event had just split, a vertex born there "hitting" the other ring at the
/// shared point; the others (with only the rule against that) split the wrong one of
/// the two fronts at a reflex vertex, leaving a zero-length piece that grows.
#[test]
fn skeleton_vertex_events_at_front_ends() {
    let rings: [&[(f64, f64)]; 4] = [
        &[
            (5.0, 6.0),
            (-2.0, 8.0),
            (-2.0, 3.0),
            (-5.0, 3.0),
            (-8.0, 0.0),
            (-8.0, -4.0),
            (-2.0, -3.0),
            (-2.0, -9.0),
            (4.0, -5.0),
            (5.0, -3.0),
        ],
        &[
            (2.5, 0.0),
            (2.5, 2.5),
            (0.0, 2.5),
            (-3.0, 3.0),
            (-2.5, 0.0),
            (-3.0, -3.0),
            (2.5, -2.5),
        ],
        &[
            (12.0, 0.0),
            (12.0, 12.0),
            (0.0, 24.0),
            (-18.0, 18.0),
            (-15.0, 0.0),
            (-18.0, -18.0),
            (12.0, -12.0),
        ],
        &[
            (2.5, 0.0),
            (4.0, 2.0),
            (-0.5, 2.5),
            (-4.0, 2.0),
            (-2.0, 0.0),
            (-4.0, -2.0),
            (4.0, -2.0),
        ],
    ];
    for ring in rings {
        assert_valid_skeleton(&pts(ring));
    }
}

/// Weights follow the input's edges also when a ring comes in the wrong orientation and
/// is reversed: the rectangle's right edge at speed 2, given counterclockwise (its edge
/// 1) and clockwise (its edge 2), has the nodes (1, 1) and (2, 1) at t = 1 both ways.
#[test]
fn weights_follow_the_input_edges_of_a_reversed_ring() {
    let ccw = pts(&[(0.0, 0.0), (4.0, 0.0), (4.0, 2.0), (0.0, 2.0)]);
    let cw = pts(&[(0.0, 0.0), (0.0, 2.0), (4.0, 2.0), (4.0, 0.0)]);
    for (ring, w) in [(ccw, [1.0, 2.0, 1.0, 1.0]), (cw, [1.0, 1.0, 2.0, 1.0])] {
        let sk = assert_exact_skeleton(&ring, &[], &w, &format!("{ring:?}"));
        let mut got: Vec<(f64, f64, f64)> = sk
            .interior_nodes()
            .map(|n| (n.position_approx.x, n.position_approx.y, n.time))
            .collect();
        got.sort_by(|a, b| a.partial_cmp(b).unwrap());
        assert_eq!(got.len(), 2, "{ring:?}: {got:?}");
        for (g, want) in got.iter().zip([(1.0, 1.0, 1.0), (2.0, 1.0, 1.0)]) {
            let d = (g.0 - want.0).abs() + (g.1 - want.1).abs() + (g.2 - want.2).abs();
            assert!(d < 1e-12, "{ring:?}: {got:?}");
        }
    }
}

/// Parallel edges of one direction and different weights whose offset lines meet (the
/// faster catches up), or a wall reached by a parallel edge whose stretch beyond has no
/// length then: the new vertex between them is a step again, with a wall through the
/// event point (its line built from the event's three lines, so still exact). These failed before: a node off its offset
/// lines, then (the last two) an Euler count with steps that lived for an instant.
#[test]
fn weighted_parallel_edges_meeting_make_a_step_at_the_event() {
    for (ring, w) in [
        (
            pts(&[
                (9.0, 27.0),
                (-18.0, -12.0),
                (-3.0, -12.0),
                (6.0, -15.0),
                (18.0, -15.0),
            ]),
            vec![1.0, 1.0, 1.0, 3.0, 1.0],
        ),
        (
            pts(&[
                (-15.0, 3.0),
                (-12.0, -3.0),
                (-12.0, -9.0),
                (-9.0, -15.0),
                (15.0, -6.0),
            ]),
            vec![1.0, 1.0, 3.0, 1.0, 1.0],
        ),
        (
            pts(&[
                (12.0, 12.0),
                (-18.0, 18.0),
                (-18.0, 0.0),
                (-18.0, -18.0),
                (0.0, -18.0),
                (12.0, -12.0),
            ]),
            vec![1.0, 1.0, 3.0, 3.0, 1.0, 2.0],
        ),
        (
            pts(&[
                (6.0, 0.0),
                (5.0, 2.0),
                (2.0, 8.0),
                (-7.0, -1.0),
                (-5.0, -8.0),
                (-1.0, -8.0),
                (2.0, -8.0),
                (6.0, -3.0),
            ]),
            vec![2.0, 1.0, 1.0, 1.0, 1.0, 3.0, 1.0, 3.0],
        ),
    ] {
        let sk = StraightSkeleton::with_weights(&ring, &[], &w).unwrap();
        sk.validate().unwrap_or_else(|e| panic!("{ring:?}: {e}"));
        sk.validate_exact()
            .unwrap_or_else(|e| panic!("{ring:?}: {e}"));
    }
    // The first: bottom-left (speed 1) and bottom-right (speed 3) lines meet at t = 1.5,
    // y = -10.5, where the edge between them ends.
    let sk = StraightSkeleton::with_weights(
        &pts(&[
            (9.0, 27.0),
            (-18.0, -12.0),
            (-3.0, -12.0),
            (6.0, -15.0),
            (18.0, -15.0),
        ]),
        &[],
        &[1.0, 1.0, 1.0, 3.0, 1.0],
    )
    .unwrap();
    assert!(sk
        .interior_nodes()
        .any(|n| (n.time - 1.5).abs() < 1e-12 && (n.position_approx.y + 10.5).abs() < 1e-12));
}

/// Parallel edges of one direction that become neighbours at an event without a point
/// of its own (stress trials 4292, 12016, 13056 unweighted; 19793, 1861, 15437 with
/// weights): an edge whose three lines meet at all times, next to a spike that zips up
/// at the time of another event. The wall of the new vertex passes where two lines meet
/// at that time, exactly; before, the vertex was float and so were its events, the
/// zipping of the spike beside it and the flatness and clustering of its ring (in the
/// weighted ones, a ring covered by two antiparallel walls of speed 0). No float
/// decision is left, and `validate_exact` checks every event node, also those of a
/// borrowed time (at the point of two lines of the vertex that made them).
#[test]
fn skeleton_parallel_edges_meeting_at_a_borrowed_time_are_exact() {
    let unit = |n: usize| vec![1.0; n];
    let cases: Vec<(Vec<Point2>, Vec<f64>)> = vec![
        (
            pts(&[
                (4.0, 0.0),
                (4.0, 2.0),
                (2.5, 3.0),
                (1.0, 3.5),
                (-1.0, 4.5),
                (-1.0, 1.5),
                (-3.0, 1.5),
                (-3.0, 0.0),
                (-2.0, -1.0),
                (-1.0, -1.5),
                (-1.0, -3.5),
                (0.5, -2.5),
                (2.0, -2.5),
                (2.5, -1.5),
            ]),
            unit(14),
        ),
        (
            pts(&[
                (12.0, 0.0),
                (12.0, 6.0),
                (15.0, 18.0),
                (6.0, 24.0),
                (-6.0, 24.0),
                (-6.0, 9.0),
                (-18.0, 9.0),
                (-24.0, 0.0),
                (-15.0, -9.0),
                (-6.0, -9.0),
                (-6.0, -21.0),
                (3.0, -15.0),
                (18.0, -21.0),
                (18.0, -9.0),
            ]),
            unit(14),
        ),
        (
            pts(&[
                (5.0, 0.0),
                (6.0, 3.0),
                (2.0, 3.0),
                (2.0, 9.0),
                (-1.0, 6.0),
                (-3.0, 4.0),
                (-5.0, 2.0),
                (-6.0, 0.0),
                (-5.0, -3.0),
                (-3.0, -4.0),
                (-1.0, -4.0),
                (2.0, -7.0),
                (2.0, -3.0),
                (6.0, -3.0),
            ]),
            unit(14),
        ),
        (
            pts(&[
                (2.5, 0.0),
                (2.5, 1.5),
                (1.5, 2.0),
                (0.0, 2.0),
                (-1.0, 3.5),
                (-2.0, 1.5),
                (-2.5, 0.5),
                (-4.0, -1.0),
                (-2.5, -2.5),
                (-1.0, -3.5),
                (0.5, -3.5),
                (2.5, -3.5),
                (2.5, -1.5),
            ]),
            vec![
                2.0, 2.0, 2.0, 1.0, 3.0, 1.0, 1.0, 1.0, 2.0, 2.0, 3.0, 3.0, 1.0,
            ],
        ),
        (
            pts(&[
                (12.0, 0.0),
                (12.0, 9.0),
                (3.0, 24.0),
                (-12.0, 24.0),
                (-12.0, 3.0),
                (-12.0, -3.0),
                (-12.0, -18.0),
                (3.0, -21.0),
                (15.0, -12.0),
            ]),
            vec![2.0, 1.0, 1.0, 3.0, 1.0, 3.0, 3.0, 3.0, 3.0],
        ),
        (
            pts(&[
                (3.5, 0.0),
                (2.5, 1.5),
                (2.0, 3.0),
                (0.0, 2.0),
                (-1.0, 1.5),
                (-2.0, 1.0),
                (-4.5, 0.0),
                (-2.0, -1.0),
                (-1.5, -2.5),
                (0.0, -2.5),
                (2.0, -3.5),
                (1.5, -1.0),
            ]),
            vec![1.0, 1.0, 3.0, 1.0, 3.0, 3.0, 1.0, 3.0, 3.0, 1.0, 1.0, 1.0],
        ),
    ];
    for (ring, w) in &cases {
        let sk = StraightSkeleton::with_weights(ring, &[], w).unwrap();
        assert!(
            sk.float_fallbacks().none(),
            "{ring:?} {w:?}: {:?}",
            sk.float_fallbacks()
        );
        sk.validate().unwrap_or_else(|e| panic!("{ring:?}: {e}"));
        let checked = sk
            .validate_exact()
            .unwrap_or_else(|e| panic!("{ring:?}: {e}"));
        assert_eq!(checked, sk.interior_nodes().count(), "{ring:?} {w:?}");
    }
}

/// Unweighted integer rings with vertices between collinear edges, minimised from
/// `stress_counts_integer_stars` failures (Euler count off, faces not closing, the
/// wavefront stopping) when the events of such vertices were float-decided. The vertex
/// now slides along the wall through it, an exact line of speed 0.
#[test]
fn skeleton_collinear_vertices_are_decided_exactly() {
    let rings: [&[(f64, f64)]; 6] = [
        &[
            (6.0, 0.0),
            (6.0, 6.0),
            (-4.0, 4.0),
            (-5.0, 0.0),
            (-4.0, -4.0),
            (0.0, -4.0),
            (6.0, -6.0),
        ],
        &[
            (4.0, 0.0),
            (4.0, 4.0),
            (0.0, 5.0),
            (-5.0, 5.0),
            (-4.0, 0.0),
            (-5.0, -5.0),
            (4.0, -4.0),
        ],
        &[
            (2.0, 2.0),
            (0.0, 2.0),
            (-2.0, 2.0),
            (-3.5, 0.0),
            (-2.5, -2.5),
            (0.0, -2.0),
            (2.5, -2.5),
        ],
        &[
            (2.5, 1.5),
            (2.5, 3.5),
            (0.5, 4.0),
            (-1.5, 3.5),
            (-3.0, -2.5),
            (-1.5, -3.5),
            (0.5, -3.5),
            (2.5, -3.5),
            (4.0, -2.0),
        ],
        &[
            (2.0, 2.5),
            (0.5, 2.5),
            (-0.5, 2.5),
            (-3.0, 3.5),
            (-3.5, 0.0),
            (-2.5, -1.5),
            (-1.0, -1.5),
            (2.5, -3.0),
            (3.5, -1.5),
        ],
        &[
            (12.0, 0.0),
            (12.0, 6.0),
            (-6.0, 18.0),
            (-15.0, 3.0),
            (-27.0, -6.0),
            (-18.0, -15.0),
            (-6.0, -18.0),
            (3.0, -18.0),
            (12.0, -18.0),
            (15.0, -9.0),
        ],
    ];
    for ring in rings {
        assert_valid_skeleton(&pts(ring));
    }
}

#[test]
fn skeleton_degenerate_inputs() {
    // Collinear edges, a very short edge, near-parallel edges.
    for ring in [
        vec![
            Point2::new(0.0, 0.0),
            Point2::new(1.0, 0.0),
            Point2::new(2.0, 0.0),
            Point2::new(2.0, 1.0),
            Point2::new(1.0, 1.0),
            Point2::new(0.0, 1.0),
        ],
        vec![
            Point2::new(0.0, 0.0),
            Point2::new(4.0, 0.0),
            Point2::new(4.0, 3.0),
            Point2::new(3.999999, 3.000001),
            Point2::new(0.0, 3.5),
        ],
        vec![
            Point2::new(0.0, 0.0),
            Point2::new(10.0, 1e-9),
            Point2::new(20.0, 0.0),
            Point2::new(20.0, 1.0),
            Point2::new(0.0, 1.0),
        ],
    ] {
        let sk = StraightSkeleton::new(&ring, &[]).unwrap();
        sk.validate().unwrap_or_else(|e| panic!("{e}: {ring:?}"));
        let mic = polygon_mic(&ring, &[]).unwrap();
        assert!(sk.deepest_node().unwrap().time <= mic.radius + mic.gap + 1e-9);
    }
    // Repeated vertices are an error here (edge indices are the input's).
    let dup = [
        Point2::new(0.0, 0.0),
        Point2::new(0.0, 0.0),
        Point2::new(1.0, 0.0),
        Point2::new(0.0, 1.0),
    ];
    assert!(StraightSkeleton::new(&dup, &[]).is_err());
    let svg = StraightSkeleton::new(&regular(5, 1.0, 0.0, 0.0, 0.0), &[])
        .unwrap()
        .to_svg();
    assert!(svg.starts_with("<svg") && svg.contains("<line"));
}

/// Orthogonal and symmetric shapes on an integer grid: many simultaneous edge, split
/// and vertex events.
#[test]
fn skeleton_simultaneous_events_on_integer_grids() {
    let p = |v: &[(f64, f64)]| {
        v.iter()
            .map(|&(x, y)| Point2::new(x, y))
            .collect::<Vec<_>>()
    };
    let plus = p(&[
        (1.0, 0.0),
        (2.0, 0.0),
        (2.0, 1.0),
        (3.0, 1.0),
        (3.0, 2.0),
        (2.0, 2.0),
        (2.0, 3.0),
        (1.0, 3.0),
        (1.0, 2.0),
        (0.0, 2.0),
        (0.0, 1.0),
        (1.0, 1.0),
    ]);
    let stairs = p(&[
        (0.0, 0.0),
        (4.0, 0.0),
        (4.0, 1.0),
        (3.0, 1.0),
        (3.0, 2.0),
        (2.0, 2.0),
        (2.0, 3.0),
        (1.0, 3.0),
        (1.0, 4.0),
        (0.0, 4.0),
    ]);
    let h_shape = p(&[
        (0.0, 0.0),
        (1.0, 0.0),
        (1.0, 1.0),
        (2.0, 1.0),
        (2.0, 0.0),
        (3.0, 0.0),
        (3.0, 3.0),
        (2.0, 3.0),
        (2.0, 2.0),
        (1.0, 2.0),
        (1.0, 3.0),
        (0.0, 3.0),
    ]);
    let frame = p(&[(0.0, 0.0), (6.0, 0.0), (6.0, 6.0), (0.0, 6.0)]);
    let window = p(&[(2.0, 2.0), (2.0, 4.0), (4.0, 4.0), (4.0, 2.0)]);
    type Case = (&'static str, Vec<Point2>, Vec<Vec<Point2>>);
    let cases: Vec<Case> = vec![
        ("plus", plus, vec![]),
        ("stairs", stairs, vec![]),
        ("h", h_shape, vec![]),
        ("frame", frame, vec![window]),
        (
            "ring_12_6",
            regular(12, 10.0, 0.0, 0.0, 0.0),
            vec![{
                let mut h = regular(6, 4.0, 0.0, 0.0, 0.0);
                h.reverse();
                h
            }],
        ),
    ];
    for (name, outer, holes) in cases {
        let sk = StraightSkeleton::new(&outer, &holes).unwrap_or_else(|e| panic!("{name}: {e}"));
        sk.validate().unwrap_or_else(|e| panic!("{name}: {e}"));
        // Metamorphic: translating by integers and rotating the start vertex keep the
        // node multiset (moved).
        let moved: Vec<Point2> = outer
            .iter()
            .map(|q| Point2::new(q.x + 7.0, q.y - 3.0))
            .collect();
        let mh: Vec<Vec<Point2>> = holes
            .iter()
            .map(|h| {
                h.iter()
                    .map(|q| Point2::new(q.x + 7.0, q.y - 3.0))
                    .collect()
            })
            .collect();
        let mut rot = moved.clone();
        rot.rotate_left(1);
        let sk2 = StraightSkeleton::new(&rot, &mh).unwrap();
        sk2.validate()
            .unwrap_or_else(|e| panic!("{name} moved: {e}"));
        let key = |s: &StraightSkeleton, dx: f64, dy: f64| {
            let mut v: Vec<(i64, i64, i64)> = s
                .interior_nodes()
                .map(|n| {
                    let r = |x: f64| (x * 1e6).round() as i64;
                    (
                        r(n.position_approx.x + dx),
                        r(n.position_approx.y + dy),
                        r(n.time),
                    )
                })
                .collect();
            v.sort();
            v
        };
        assert_eq!(key(&sk, 7.0, -3.0), key(&sk2, 0.0, 0.0), "{name}");
    }
}

#[test]
fn skeleton_random_integer_star_polygons() {
    let mut rng = rand_pcg::Pcg64::seed_from_u64(31);
    let (mut built, mut rejected, mut few) = (0, 0, 0);
    for trial in 0..300 {
        // Integer radii and a coarse set of angles snapped to a grid: collinear edges
        // and equal event times are frequent.
        let n = rng.gen_range(5..16);
        let ring: Vec<Point2> = (0..n)
            .map(|i| {
                let a = i as f64 * TAU / n as f64;
                let r = rng.gen_range(4..10) as f64;
                Point2::new((r * a.cos()).round(), (r * a.sin()).round())
            })
            .collect();
        let mut ring2: Vec<Point2> = Vec::new();
        for q in ring {
            if ring2.last() != Some(&q) {
                ring2.push(q);
            }
        }
        while ring2.len() > 1 && ring2.first() == ring2.last() {
            ring2.pop();
        }
        if ring2.len() < 3 {
            few += 1;
            continue;
        }
        // Rounding can make the star touch or cross itself, or flatten it: such input is
        // rejected by the exact input check before the build, and only that is accepted.
        // A build error (NoProgress, EnclosedByWalls) fails.
        match StraightSkeleton::new(&ring2, &[]) {
            Ok(sk) => {
                sk.validate()
                    .unwrap_or_else(|e| panic!("trial {trial}: {e}: {ring2:?}"));
                built += 1;
            }
            Err(e @ (SkeletonError::NotSimple(_) | SkeletonError::ZeroArea { .. })) => {
                eprintln!("trial {trial}: rejected: {e}");
                rejected += 1;
            }
            Err(e) => panic!("trial {trial}: {e}: {ring2:?}"),
        }
    }
    eprintln!("built {built}, rejected {rejected}, fewer than 3 vertices {few}");
    assert_eq!(built + rejected + few, 300);
    // All 300 build with this seed; a few rejected inputs would be acceptable.
    assert!(built >= 290, "only {built} of 300 trials built");
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(96))]

    /// Random convex rings (some with nearly collinear vertices or very short edges) and
    /// star-shaped rings (some with holes), unit or random weights: the skeleton
    /// validates, and every event node lies exactly on the offset lines of the edges of
    /// its arcs at its time (its time is its distance to them over their weights).
    #[test]
    fn prop_skeleton_validates_and_node_times_are_exact(
        seed in any::<u64>(),
        kind in 0usize..6,
        weighted in any::<bool>(),
    ) {
        let mut rng = rand_pcg::Pcg64::seed_from_u64(seed);
        let (outer, holes) = if kind < 3 {
            (random_convex(&mut rng, kind), vec![])
        } else {
            let n = rng.gen_range(6..20);
            let holes = if kind == 5 { vec![square_hole(0.0, 0.0, 0.1)] } else { vec![] };
            (star(&mut rng, n, 0.5), holes)
        };
        prop_assume!(outer.len() >= 3);
        let m = outer.len() + holes.iter().map(|h| h.len()).sum::<usize>();
        let w: Vec<f64> = (0..m)
            .map(|_| if weighted { rng.gen_range(0.5..2.0) } else { 1.0 })
            .collect();
        let sk = StraightSkeleton::with_weights(&outer, &holes, &w).unwrap();
        let checked = sk.validate_exact();
        prop_assert!(checked.is_ok(), "{:?}", checked);
        // Nearly collinear edges at different speeds meet at a point that runs away at
        // about (weight difference) / angle, 1e13 here: the float positions (not the
        // structure, checked exactly above) are then too far off for the float check.
        if !(weighted && (kind == 1 || kind == 2)) {
            prop_assert!(sk.validate().is_ok(), "{:?}", sk.validate());
        }
        // Every event node is checked exactly: a three-line event, or a node of a
        // borrowed time with two lines through it.
        prop_assert_eq!(checked.unwrap(), sk.interior_nodes().count());
        prop_assert!(sk.float_fallbacks().none(), "{:?}", sk.float_fallbacks());
    }
}

/// One polygon of `stress_counts_integer_stars`: an integer star ring (scaled by 1, 3 or
/// 1/2) and its weights (integers 1..3 when `trial % 4 == 1`, else 1); `None` when the
/// ring has fewer than 3 distinct vertices. Trial `k` of a seed is the `k`-th call on
/// that seed's generator.
fn stress_star(rng: &mut rand_pcg::Pcg64, trial: usize) -> Option<(Vec<Point2>, Vec<f64>)> {
    let n = rng.gen_range(5..16);
    let scale = [1.0, 3.0, 0.5][trial % 3];
    let mut ring: Vec<Point2> = Vec::new();
    for i in 0..n {
        let a = i as f64 * TAU / n as f64;
        let r = rng.gen_range(4..10) as f64;
        let q = Point2::new((r * a.cos()).round() * scale, (r * a.sin()).round() * scale);
        if ring.last() != Some(&q) {
            ring.push(q);
        }
    }
    while ring.len() > 1 && ring.first() == ring.last() {
        ring.pop();
    }
    if ring.len() < 3 {
        return None;
    }
    let weighted = trial % 4 == 1;
    let w: Vec<f64> = (0..ring.len())
        .map(|_| {
            if weighted {
                rng.gen_range(1..4) as f64
            } else {
                1.0
            }
        })
        .collect();
    Some((ring, w))
}

/// The polygon of trial `trial` of `stress_counts_integer_stars` with seed `seed`.
fn stress_trial(seed: u64, trial: usize) -> (Vec<Point2>, Vec<f64>) {
    replay(seed, trial, stress_star)
}

/// The random source and trial count of a stress run: `STRESS_SEED` (default 12345) and
/// `STRESS_TRIALS` (default 20 000).
fn stress_run() -> (rand_pcg::Pcg64, usize) {
    let env = |k: &str, d: u64| {
        std::env::var(k)
            .ok()
            .and_then(|v| v.parse().ok())
            .unwrap_or(d)
    };
    let rng = rand_pcg::Pcg64::seed_from_u64(env("STRESS_SEED", 12345));
    (rng, env("STRESS_TRIALS", 20000) as usize)
}

/// Trial `trial` of a stress generator with seed `seed`: the earlier trials drawn and
/// dropped, so the random sequence is the stress run's.
fn replay<T>(
    seed: u64,
    trial: usize,
    mut generate: impl FnMut(&mut rand_pcg::Pcg64, usize) -> Option<T>,
) -> T {
    let mut rng = rand_pcg::Pcg64::seed_from_u64(seed);
    for k in 0..trial {
        generate(&mut rng, k);
    }
    generate(&mut rng, trial).expect("the trial builds a polygon")
}

/// Trials 58353 and 69989 of seed 3 (weighted): two parallel edges of one direction
/// become neighbours (an edge between them collapses), which makes a step wall through
/// the event point, and at the same instant one of them collapses too. The wall then
/// has zero length between two lines that are not parallel; kept (it used to count as
/// growing from zero), both its vertices turned reflex and the ring inverted, so the
/// wavefront stopped with a triangle that never collapses. Trial 1481 of seed 5
/// (weighted) stopped too and builds with the same change alone.
#[test]
fn zero_length_wall_between_non_parallel_fronts_is_gone() {
    for (seed, trial) in [(3, 58353), (3, 69989), (5, 1481)] {
        let (ring, w) = stress_trial(seed, trial);
        assert_exact_skeleton(&ring, &[], &w, &format!("seed {seed} trial {trial}"));
    }
}

/// Trial 73277 of seed 3 and trial 9177 of seed 1 of `stress_counts_with_holes` (both
/// weighted) stopped: a moving edge became a collinear neighbour of a wall of its
/// direction and got a step there, so the region beyond the wall was left to fronts that
/// were gone, and a split cut off a ring of walls only. The moving edge now takes over
/// the wall's stretch. Trials 19165 and 33801 of seed 2, 71077 of seed 3 and 28413 and
/// 63601 of seed 4 fail `validate()` when it also does so where the ring collapses flat
/// along that stretch at the same instant (or the stretch beyond has no length).
#[test]
fn moving_edge_takes_over_the_wall_it_reaches() {
    let (ring, w) = stress_trial(3, 73277);
    assert_exact_skeleton(&ring, &[], &w, "seed 3 trial 73277");
    let (outer, holes, w) = stress_holes_trial(1, 9177);
    assert_exact_skeleton(&outer, &holes, &w, "holes seed 1 trial 9177");
    for (seed, trial) in [(2, 19165), (2, 33801), (3, 71077), (4, 28413), (4, 63601)] {
        let (ring, w) = stress_trial(seed, trial);
        assert_exact_skeleton(&ring, &[], &w, &format!("seed {seed} trial {trial}"));
    }
}

/// Trial 33813 of seed 1 (weighted): a spike is born on a step wall where a third front
/// ends exactly at the tip, so the spike zips up a front of zero length. That made a
/// second node at the tip's point, joined to it by an arc between antiparallel edges
/// (never merged), and the float position of the second node, 1e-15 off the wall,
/// crossed the arc on the wall's other side (`validate` failed, `validate_exact` not).
#[test]
fn spike_zipping_a_zero_length_front_ends_at_its_own_node() {
    let (ring, w) = stress_trial(1, 33813);
    assert_exact_skeleton(&ring, &[], &w, "seed 1 trial 33813");
}

/// Trial 85553 of seed 4 (weighted): three walls of steps end up enclosing a triangle on
/// their slow sides after every edge that would sweep it has collapsed. The build ends
/// with the typed error that says so (it used to be `NoProgress`, "a bug"); the known
/// gap of the step convention (see the module documentation of `skeleton::straight`).
#[test]
fn walls_enclosing_a_region_no_edge_sweeps_are_a_typed_error() {
    let (ring, w) = stress_trial(4, 85553);
    match StraightSkeleton::with_weights(&ring, &[], &w) {
        Err(SkeletonError::EnclosedByWalls { active: 3 }) => {}
        other => panic!("expected EnclosedByWalls with 3 vertices, got {other:?}"),
    }
    // The same ring at one speed builds.
    let sk = StraightSkeleton::new(&ring, &[]).unwrap();
    sk.validate().unwrap();
}

/// The inputs of a fixtures folder of `skeleton` fuzz inputs (`skeleton_input`), each
/// also on the integer grid (the fuzz grid, scale 1; they were found at 2^497).
fn fuzz_fixtures(folder: &str) -> Vec<(String, Vec<Point2>, HolesOf, Vec<f64>)> {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("tests/fixtures")
        .join(folder);
    let mut files: Vec<_> = std::fs::read_dir(&dir)
        .unwrap()
        .map(|e| e.unwrap().path())
        .collect();
    files.sort();
    let mut out = Vec::new();
    for f in files {
        let data = std::fs::read(&f).unwrap();
        let (outer, holes, w) = powerpack::stress::fuzz::skeleton_input(&data);
        let unit: Vec<Point2> = outer
            .iter()
            .map(|p| Point2::new(p.x * 2f64.powi(-497), p.y * 2f64.powi(-497)))
            .collect();
        assert!(unit
            .iter()
            .all(|p| p.x == p.x.trunc() && p.y == p.y.trunc()));
        let name = f.file_name().unwrap().to_string_lossy().into_owned();
        out.push((format!("{name} at 2^497"), outer, holes.clone(), w.clone()));
        out.push((format!("{name} at 1"), unit, holes, w));
    }
    out
}

/// A moving edge reaches the line of a wall of its direction while, at the same
/// instant, an antiparallel front elsewhere on that line collapses against the wall.
/// The step used to stay there (as if the whole ring collapsed flat along the stretch),
/// and the region beyond the wall, whose fronts were gone, was enclosed by walls:
/// `EnclosedByWalls` on these nearly convex 13-gons with 4 or 5 steps, found by the
/// `skeleton` fuzz target. The edge now takes over the wall's stretch and
/// sweeps it. The first is the 13-gon below on the integer grid.
#[test]
fn a_takeover_goes_on_past_a_flat_collapse_elsewhere_on_its_line() {
    let ring: Vec<Point2> = [
        (-8, -3),
        (-7, -3),
        (-7, -8),
        (-2, -8),
        (5, -8),
        (7, -8),
        (7, -3),
        (7, -1),
        (7, 0),
        (7, 3),
        (2, 7),
        (0, 7),
        (-8, 7),
    ]
    .iter()
    .map(|&(x, y)| Point2::new(f64::from(x), f64::from(y)))
    .collect();
    let w = [
        0.5, 0.5, 3.0, 0.5, 0.5, 1.0, 3.0, 0.5, 0.5, 1.5, 3.0, 1.5, 2.0,
    ];
    let sk = assert_exact_skeleton(&ring, &[], &w, "13-gon");
    // The square [-2, 0] x [-1, 1], enclosed before, is swept by the left edge (edge
    // 12, speed 2): from x = -2 at t = 3 to x = 0 at t = 4.
    let at = |x: f64, y: f64, t: f64| {
        sk.nodes
            .iter()
            .any(|n| n.position_approx == Point2::new(x, y) && n.time == t)
    };
    assert!(at(-2.0, -1.0, 3.0) && at(0.0, -1.0, 4.0), "{:?}", sk.nodes);
    let fixtures = fuzz_fixtures("skeleton_takeover");
    assert_eq!(fixtures.len(), 6);
    for (what, outer, holes, w) in fixtures {
        assert_exact_skeleton(&outer, &holes, &w, &what);
    }
}

/// The `skeleton` fuzz inputs that still end in `EnclosedByWalls` (2026-12-21, after
/// the fix above): nearly convex 13-gons with 5 steps each. The same gap as trial 85553
/// of seed 4, pinned: each ends in the typed error at its own scale and on the integer
/// grid, and builds with equal weights. A change of the step convention that sweeps
/// such regions makes this test fail, and then these are the inputs to check.
#[test]
fn fuzz_inputs_whose_walls_enclose_a_region_are_the_typed_error() {
    let fixtures = fuzz_fixtures("skeleton_enclosed");
    assert_eq!(fixtures.len(), 4);
    for (what, outer, holes, w) in fixtures {
        match StraightSkeleton::with_weights(&outer, &holes, &w) {
            Err(SkeletonError::EnclosedByWalls { .. }) => {}
            other => panic!("{what}: expected EnclosedByWalls, got {other:?}"),
        }
        StraightSkeleton::new(&outer, &holes)
            .unwrap()
            .validate()
            .unwrap();
    }
}

/// The holes of one polygon.
type HolesOf = Vec<Vec<Point2>>;

/// Rings that are not a polygon with holes are a typed error, checked exactly before
/// the build (a self-intersecting ring used to stop the wavefront with `NoProgress`, "a
/// bug", or build a skeleton with float decisions): a bow tie, a pentagram (it turns
/// left at every vertex, like a convex ring, but winds twice), a spike one ulp wide, a
/// hole outside the outer ring and a hole touching it.
#[test]
fn rings_that_are_not_a_polygon_are_a_typed_error() {
    let p =
        |v: &[(f64, f64)]| -> Vec<Point2> { v.iter().map(|&(x, y)| Point2::new(x, y)).collect() };
    let square = p(&[(0.0, 0.0), (4.0, 0.0), (4.0, 4.0), (0.0, 4.0)]);
    let pentagram: Vec<Point2> = (0..5)
        .map(|k| {
            let a = (2 * k) as f64 * TAU / 5.0;
            Point2::new(a.cos(), a.sin())
        })
        .collect();
    let spike = p(&[
        (5.0, 0.0),
        (4.0, 2.0),
        (4.0, 1.9999999999999998),
        (6.0, 7.0),
        (-3.0, 4.0),
    ]);
    let cases: Vec<(&str, Vec<Point2>, HolesOf)> = vec![
        (
            "bow tie",
            p(&[(0.0, 0.0), (2.0, 2.0), (2.0, 0.0), (0.0, 2.0)]),
            vec![],
        ),
        ("pentagram", pentagram, vec![]),
        ("spike", spike, vec![]),
        (
            "hole outside",
            square.clone(),
            vec![p(&[(5.0, 1.0), (5.0, 2.0), (6.0, 1.0)])],
        ),
        (
            "hole touching",
            square.clone(),
            vec![p(&[(0.0, 1.0), (1.0, 2.0), (1.0, 1.0)])],
        ),
    ];
    for (what, outer, holes) in cases {
        match StraightSkeleton::new(&outer, &holes) {
            Err(SkeletonError::NotSimple(m)) => assert!(!m.is_empty(), "{what}"),
            other => panic!("{what}: expected NotSimple, got {other:?}"),
        }
    }
    // The square itself, and a hole inside it, build.
    let hole = p(&[(1.0, 1.0), (1.0, 2.0), (2.0, 1.0)]);
    assert_exact_skeleton(&square, &[hole], &[1.0; 7], "square with a hole");
}

/// Offset times are distances over weights. Weights up to 2^960 times the extent
/// either way build and validate (one edge that slow or fast, or all: times up to 2^951
/// and down to 2^-950 on a unit L-shape);
/// beyond that the times would be no float (the first fuzz finding of the `skeleton`
/// target: weights of 5e-312 on a polygon of 3e150, whose time overflowed to
/// `f64::MAX`, and `validate` failed) and the weight is the typed error
/// `WeightOutOfRange`, naming the edge and the range.
#[test]
fn weights_whose_times_are_no_float_are_a_typed_error() {
    assert_eq!(WEIGHT_RANGE, 2f64.powi(960));
    let l_shape = |s: f64| -> Vec<Point2> {
        [(0.0, 0.0), (3.0, 0.0), (3.0, 2.0), (1.0, 2.0), (0.0, 2.0)]
            .iter()
            .map(|&(x, y)| Point2::new(x * s, y * s))
            .collect()
    };
    for (s, w) in [
        (1.0, 2f64.powi(-950)),
        (1.0, 2f64.powi(950)),
        (2f64.powi(490), 2f64.powi(-450)),
        (2f64.powi(-590), 2f64.powi(360)),
    ] {
        for k in 0..6 {
            // Edge k at weight w, or (k = 5) every edge.
            let ws: Vec<f64> = (0..5)
                .map(|i| if i == k || k == 5 { w } else { 1.0 })
                .collect();
            let what = format!("scale {s:e}, weight {w:e} on edge {k}");
            let sk = assert_exact_skeleton(&l_shape(s), &[], &ws, &what);
            let latest = sk.nodes.iter().map(|n| n.time).fold(0.0, f64::max);
            if k == 5 {
                // The L-shape's last event is at time 1 times s / w.
                assert_eq!(latest, s / w, "{what}");
            }
        }
    }
    for (s, w) in [
        (1.0, 2f64.powi(-962)),
        (1.0, 2f64.powi(962)),
        (2f64.powi(497), 5e-312),
    ] {
        let mut ws = vec![1.0; 5];
        ws[3] = w;
        match StraightSkeleton::with_weights(&l_shape(s), &[], &ws) {
            Err(SkeletonError::WeightOutOfRange {
                edge,
                value,
                min,
                max,
            }) => {
                assert_eq!((edge, value), (3, w));
                assert!(min > 0.0 && max > min && !(min..=max).contains(&w));
                let extent = 3.0 * s;
                let want = (extent / WEIGHT_RANGE, (extent * WEIGHT_RANGE).min(f64::MAX));
                assert_eq!((min, max), want);
            }
            other => panic!("scale {s:e}, weight {w:e}: expected WeightOutOfRange, got {other:?}"),
        }
    }
}

/// Not a pass/fail test: builds and prints trial `STRESS_TRIAL` of seed `STRESS_SEED`.
#[test]
#[ignore]
fn stress_one() {
    let env = |k: &str| std::env::var(k).unwrap().parse::<u64>().unwrap();
    let (ring, w) = stress_trial(env("STRESS_SEED"), env("STRESS_TRIAL") as usize);
    print_build(&ring, &[], &w);
}

/// Not a pass/fail test: builds and prints trial `STRESS_TRIAL` of seed `STRESS_SEED` of
/// `stress_counts_nudged_stars`.
#[test]
#[ignore]
fn stress_nudged_one() {
    let env = |k: &str| std::env::var(k).unwrap().parse::<u64>().unwrap();
    let (ring, w) = replay(
        env("STRESS_SEED"),
        env("STRESS_TRIAL") as usize,
        nudged_star,
    );
    print_build(&ring, &[], &w);
}

/// Prints a build's input and its checks (and with `STRESS_FACES` each face's area).
fn print_build(outer: &[Point2], holes: &[Vec<Point2>], w: &[f64]) {
    eprintln!("{outer:?}\n{holes:?}\n{w:?}");
    match StraightSkeleton::with_weights(outer, holes, w) {
        Err(e) => eprintln!("error: {e}"),
        Ok(sk) => {
            eprintln!("validate: {:?}", sk.validate());
            eprintln!("validate_exact: {:?}", sk.validate_exact());
            eprintln!("float: {:?}", sk.float_fallbacks());
            if std::env::var_os("STRESS_FACES").is_some() {
                for f in &sk.faces {
                    let p: Vec<Point2> = f
                        .nodes
                        .iter()
                        .map(|&k| sk.nodes[k].position_approx)
                        .collect();
                    let a: f64 = (0..p.len())
                        .map(|i| {
                            let (u, v) = (p[i], p[(i + 1) % p.len()]);
                            u.x * v.y - v.x * u.y
                        })
                        .sum::<f64>()
                        / 2.0;
                    eprintln!("face {}: area {a} nodes {:?}", f.edge, f.nodes);
                }
                for (k, a) in sk.arcs.iter().enumerate() {
                    eprintln!("arc {k}: {a:?}");
                }
                for (k, n) in sk.nodes.iter().enumerate() {
                    eprintln!("node {k}: {n:?}");
                }
            }
        }
    }
}

/// Counts how often the skeleton of harsh random input (integer
/// star polygons: collinear edges and exact ties everywhere; a quarter with integer
/// weights 1..3, so parallel edges at different speeds) fails `validate()` /
/// `validate_exact()` or stops, and how many builds decided something in floats (per
/// kind of [`powerpack::skeleton::FloatFallbacks`]), and fails unless the run has the
/// outcome [`StressTally::finish`] asserts. Run with
/// `cargo test --release --test skeleton stress_counts -- --ignored --nocapture`
/// (`STRESS_SEED` and `STRESS_TRIALS` change the seed 12345 and the 20 000 trials;
/// `STRESS_SHOW_FLOAT` prints the builds with float decisions).
#[test]
#[ignore]
fn stress_counts_integer_stars() {
    stress_counts_stars(stress_star);
}

/// `stress_counts_integer_stars` on the same stars with every
/// coordinate (and every weight of a weighted star) moved by up to 4 units of its last
/// place, relative: collinear edges become nearly collinear, parallel ones nearly
/// parallel, equal weights nearly equal and exact ties near ties, which the filters
/// cannot decide. `cargo test --release --test skeleton stress_counts_nudged_stars --
/// --ignored --nocapture` (`STRESS_SEED`, `STRESS_TRIALS` as there).
#[test]
#[ignore]
fn stress_counts_nudged_stars() {
    stress_counts_stars(nudged_star);
}

/// Trials 2, 29 and 253 of `stress_counts_nudged_stars` at its default seed: nearly
/// collinear edges (and nearly equal weights) whose vertices race along them. Node
/// positions and times taken from the vertices' tracks were off their offset lines by up
/// to 0.6 (the extent is about 30) though `validate_exact` passed; an event's time is now
/// its `T / D` and its point where its two least parallel lines meet (in double-double
/// where even those are nearly parallel).
#[test]
fn nearly_collinear_edges_keep_their_nodes_on_their_lines() {
    for trial in [2, 29, 253] {
        let (ring, w) = replay(12345, trial, nudged_star);
        assert_exact_skeleton(&ring, &[], &w, &format!("nudged trial {trial}"));
    }
}

/// Trials of `stress_counts_nudged_stars` at its default seed with an event of three
/// offset lines so nearly parallel that even double-double loses the point (off its
/// lines by up to 0.05 on an extent of about 30): times and points are now rounded from
/// the exact values there.
#[test]
fn nodes_of_three_nearly_parallel_lines_are_rounded_from_exact_values() {
    let trials = [
        3253, 3771, 4306, 6404, 8332, 9688, 10021, 10219, 12258, 15500, 16820, 18009, 18727,
    ];
    for trial in trials {
        let (ring, w) = replay(12345, trial, nudged_star);
        assert_exact_skeleton(&ring, &[], &w, &format!("nudged trial {trial}"));
    }
}

/// Trials of `stress_counts_nudged_stars` at its default seed where a vertex passes
/// within about 1e-16 of another event's node: the node's float position then lies on
/// either side of the vertex's arc, which `validate` took for a crossing.
#[test]
fn a_node_on_another_arc_is_not_a_crossing() {
    for trial in [471, 4631, 6955, 19596] {
        let (ring, w) = replay(12345, trial, nudged_star);
        assert_exact_skeleton(&ring, &[], &w, &format!("nudged trial {trial}"));
    }
}

/// Stars of [`stress_star`] (some nudged, half weighted) and of [`stress_holes`] (with
/// holes) scaled to the ends of the input domain (magnitudes 2.4e-181 to 3.3e150), and
/// weights scaled far from 1: the builds are exact at any scale, and `validate` runs its
/// float checks on a copy scaled by a power of two (at 1e-170 the products of two
/// coordinates underflowed, and every build failed it).
#[test]
fn tiny_and_huge_polygons_validate() {
    let mut rng = rand_pcg::Pcg64::seed_from_u64(99);
    let scales = [
        3e-181,
        1e-170,
        2f64.powi(-500),
        3.7e-7,
        2f64.powi(480),
        2e149,
    ];
    let weight_scales = [1.0, 2f64.powi(-300), 2f64.powi(300), 1e-100];
    for trial in 0..240 {
        let Some((ring, w)) = stress_star(&mut rng, trial) else {
            continue;
        };
        let s = scales[trial % scales.len()];
        let ws = weight_scales[(trial / scales.len()) % weight_scales.len()];
        let nudged = trial % 3 == 0;
        let mut k = |x: f64| {
            if nudged {
                x * (1.0 + rng.gen_range(-4..=4) as f64 * f64::EPSILON)
            } else {
                x
            }
        };
        let ring: Vec<Point2> = ring
            .iter()
            .map(|p| Point2::new(k(p.x * s), k(p.y * s)))
            .collect();
        let w: Vec<f64> = w.iter().map(|x| k(x * ws)).collect();
        assert_exact_skeleton(
            &ring,
            &[],
            &w,
            &format!("trial {trial} at {s:e}, weights {ws:e}"),
        );
    }
    // With holes (not nudged: the scaled rings stay a valid domain).
    for trial in 0..120 {
        let Some((outer, holes, w)) = stress_holes(&mut rng, trial) else {
            continue;
        };
        let s = scales[trial % scales.len()];
        let ws = weight_scales[(trial / scales.len()) % weight_scales.len()];
        let at = |r: &[Point2]| -> Vec<Point2> {
            r.iter().map(|p| Point2::new(p.x * s, p.y * s)).collect()
        };
        let holes: Vec<Vec<Point2>> = holes.iter().map(|h| at(h)).collect();
        let w: Vec<f64> = w.iter().map(|x| x * ws).collect();
        let what = format!("holes trial {trial} at {s:e}, weights {ws:e}");
        assert_exact_skeleton(&at(&outer), &holes, &w, &what);
    }
}

/// A star of [`stress_star`], each coordinate and weight times `1 + k eps` for a random
/// `k` in -4..=4.
fn nudged_star(rng: &mut rand_pcg::Pcg64, trial: usize) -> Option<(Vec<Point2>, Vec<f64>)> {
    let (ring, w) = stress_star(rng, trial)?;
    let mut nudge = |x: f64| x * (1.0 + rng.gen_range(-4..=4) as f64 * f64::EPSILON);
    let ring: Vec<Point2> = ring
        .iter()
        .map(|p| Point2::new(nudge(p.x), nudge(p.y)))
        .collect();
    let weighted = trial % 4 == 1;
    let w = w
        .iter()
        .map(|&x| if weighted { nudge(x) } else { x })
        .collect();
    Some((ring, w))
}

/// `stress_counts_integer_stars` on stars where about a third of
/// the vertices have a twin 1 to 3 ulps away in x, y or both: edges of 1e-16 next to
/// long ones, at every angle. Twins that make the ring cross itself are dropped before
/// the build (as `Domain::new` decides). `cargo test --release --test skeleton
/// stress_counts_short_edges -- --ignored --nocapture` (`STRESS_SEED`, `STRESS_TRIALS` as
/// there).
#[test]
#[ignore]
fn stress_counts_short_edges() {
    stress_counts_stars(short_edge_star);
}

/// A star of [`stress_star`] with twins (see `stress_counts_short_edges`); `None` when
/// the twins make it cross itself.
fn short_edge_star(rng: &mut rand_pcg::Pcg64, trial: usize) -> Option<(Vec<Point2>, Vec<f64>)> {
    let (ring, w) = stress_star(rng, trial)?;
    let step = |x: f64, up: bool| {
        if x == 0.0 {
            x
        } else if (x > 0.0) == up {
            f64::from_bits(x.to_bits() + 1)
        } else {
            f64::from_bits(x.to_bits() - 1)
        }
    };
    let (mut out, mut ws) = (Vec::new(), Vec::new());
    for (p, &wp) in ring.iter().zip(&w) {
        out.push(*p);
        ws.push(wp);
        if rng.gen_bool(0.3) {
            let mut q = *p;
            for _ in 0..rng.gen_range(1..4) {
                match rng.gen_range(0..4) {
                    0 => q.x = step(q.x, true),
                    1 => q.y = step(q.y, true),
                    2 => q.x = step(q.x, false),
                    _ => (q.x, q.y) = (step(q.x, true), step(q.y, false)),
                }
            }
            if q != *p {
                out.push(q);
                ws.push(wp);
            }
        }
    }
    powerpack::polygon::Domain::new(out.clone(), vec![]).ok()?;
    Some((out, ws))
}

/// What a skeleton stress run counted, and the outcome the README documents for every
/// run: every build valid (`validate()` and `validate_exact()`), no float decision, every
/// event node checked exactly, at least half the trials made a polygon, and no typed
/// error but `EnclosedByWalls` on a weighted polygon (walls of steps enclosing a region
/// that no edge sweeps; README, "Straight skeleton"). `NoProgress` (a bug) or a rejected
/// input fails the run.
#[derive(Default)]
struct StressTally {
    trials: usize,
    /// Trials whose generator made a polygon.
    built: usize,
    ok: usize,
    invalid: usize,
    /// `NoProgress`: the wavefront stopped.
    no_progress: usize,
    /// `EnclosedByWalls` on weighted / unweighted polygons.
    enclosed_weighted: usize,
    enclosed_unweighted: usize,
    /// Any other typed error (the input rejected).
    rejected: usize,
    /// Builds with at least one float decision of each kind, and with any.
    float: [usize; 7],
    /// Event nodes, and those `validate_exact` checks.
    nodes: usize,
    checked: usize,
}

impl StressTally {
    /// Counts one build of trial `trial` (weighted or not).
    fn add(
        &mut self,
        trial: usize,
        weighted: bool,
        built: Result<StraightSkeleton, SkeletonError>,
        show: &dyn Fn() -> String,
    ) {
        self.built += 1;
        match built {
            Err(e @ SkeletonError::EnclosedByWalls { .. }) => {
                eprintln!(
                    "trial {trial} (weighted {weighted}): stopped: {e}: {}",
                    show()
                );
                if weighted {
                    self.enclosed_weighted += 1;
                } else {
                    self.enclosed_unweighted += 1;
                }
            }
            Err(e @ SkeletonError::NoProgress { .. }) => {
                eprintln!(
                    "trial {trial} (weighted {weighted}): stopped: {e}: {}",
                    show()
                );
                self.no_progress += 1;
            }
            Err(e) => {
                eprintln!("trial {trial}: rejected: {e}: {}", show());
                self.rejected += 1;
            }
            Ok(sk) => {
                let f = sk.float_fallbacks();
                let kinds = [
                    f.vertices,
                    f.events,
                    f.spike_zips,
                    f.flatness,
                    f.clusters,
                    f.rotations,
                ];
                for (c, k) in self.float.iter_mut().zip(kinds) {
                    *c += usize::from(k > 0);
                }
                self.float[6] += usize::from(!f.none());
                if std::env::var_os("STRESS_SHOW_FLOAT").is_some() && !f.none() {
                    eprintln!("float trial {trial}: {f:?}: {}", show());
                }
                self.nodes += sk.interior_nodes().count();
                let exact = sk.validate_exact();
                self.checked += *exact.as_ref().unwrap_or(&0);
                let valid = sk.validate();
                if valid.is_ok() && exact.is_ok() {
                    self.ok += 1;
                } else {
                    eprintln!(
                        "trial {trial} (weighted {weighted}): {valid:?} / {exact:?}: {}",
                        show()
                    );
                    self.invalid += 1;
                }
            }
        }
    }

    /// Prints the counts, then asserts the documented outcome.
    fn finish(&self) {
        let f = &self.float;
        eprintln!(
            "trials {}, built {}: ok {}, invalid {}, NoProgress {}, EnclosedByWalls {} \
             ({} weighted), rejected {}",
            self.trials,
            self.built,
            self.ok,
            self.invalid,
            self.no_progress,
            self.enclosed_weighted + self.enclosed_unweighted,
            self.enclosed_weighted,
            self.rejected
        );
        eprintln!(
            "builds with float decisions: {} (vertices {}, events {}, spike zips {}, \
             flatness {}, clusters {}, rotations {})",
            f[6], f[0], f[1], f[2], f[3], f[4], f[5]
        );
        eprintln!(
            "event nodes checked exactly: {} of {}",
            self.checked, self.nodes
        );
        assert!(
            self.built * 2 >= self.trials && self.built > 0,
            "only {} of {} trials made a polygon",
            self.built,
            self.trials
        );
        assert_eq!(self.invalid, 0, "invalid builds");
        assert_eq!(f[6], 0, "builds with float decisions");
        assert_eq!(self.no_progress, 0, "NoProgress (the wavefront stopped)");
        assert_eq!(
            self.enclosed_unweighted, 0,
            "EnclosedByWalls on an unweighted polygon (no steps)"
        );
        assert_eq!(self.rejected, 0, "inputs rejected with a typed error");
        assert_eq!(self.checked, self.nodes, "event nodes not checked exactly");
        assert_eq!(
            self.ok + self.enclosed_weighted,
            self.built,
            "builds unaccounted for"
        );
    }
}

/// The counts of `stress_counts_integer_stars` for the polygons of `generate`, and the
/// outcome of [`StressTally::finish`] asserted. Trials whose generator makes no polygon
/// (fewer than 3 distinct vertices, a ring the twins make cross itself) are not built.
fn stress_counts_stars(
    mut generate: impl FnMut(&mut rand_pcg::Pcg64, usize) -> Option<(Vec<Point2>, Vec<f64>)>,
) {
    let (mut rng, trials) = stress_run();
    let mut tally = StressTally {
        trials,
        ..StressTally::default()
    };
    for trial in 0..trials {
        let Some((ring, w)) = generate(&mut rng, trial) else {
            continue;
        };
        let built = StraightSkeleton::with_weights(&ring, &[], &w);
        tally.add(trial, trial % 4 == 1, built, &|| format!("{ring:?} {w:?}"));
    }
    tally.finish();
}

type HolesCase = (Vec<Point2>, Vec<Vec<Point2>>, Vec<f64>);

/// One polygon of `stress_counts_with_holes`: an integer star ring with one to three
/// small integer star holes and its weights (integers 1..3 when `trial % 4 == 1`, else
/// 1); `None` when the rings do not make a valid `Domain` (holes that cross the outer
/// ring or each other). Trial `k` of a seed is the `k`-th call on that seed's generator.
fn stress_holes(rng: &mut rand_pcg::Pcg64, trial: usize) -> Option<HolesCase> {
    use powerpack::polygon::Domain;
    let star = |rng: &mut rand_pcg::Pcg64, c: (f64, f64), r: std::ops::Range<i32>, n: usize| {
        let mut ring: Vec<Point2> = Vec::new();
        for i in 0..n {
            let a = i as f64 * TAU / n as f64;
            let k = rng.gen_range(r.clone()) as f64;
            let q = Point2::new(c.0 + (k * a.cos()).round(), c.1 + (k * a.sin()).round());
            if ring.last() != Some(&q) && ring.first() != Some(&q) {
                ring.push(q);
            }
        }
        ring
    };
    let n = rng.gen_range(6..16);
    let outer = star(rng, (0.0, 0.0), 8..14, n);
    let holes: Vec<Vec<Point2>> = (0..rng.gen_range(1..4))
        .map(|_| {
            let c = (rng.gen_range(-5..6) as f64, rng.gen_range(-5..6) as f64);
            let n = rng.gen_range(3..8);
            star(rng, c, 1..4, n)
        })
        .collect();
    let domain = Domain::new(outer, holes).ok()?;
    let edges: usize = domain.rings().map(|r| r.len()).sum();
    let weighted = trial % 4 == 1;
    let w: Vec<f64> = (0..edges)
        .map(|_| {
            if weighted {
                rng.gen_range(1..4) as f64
            } else {
                1.0
            }
        })
        .collect();
    let holes: Vec<Vec<Point2>> = domain.holes().iter().map(|h| h.to_vec()).collect();
    Some((domain.outer().to_vec(), holes, w))
}

/// The polygon of trial `trial` of `stress_counts_with_holes` with seed `seed`.
fn stress_holes_trial(seed: u64, trial: usize) -> HolesCase {
    replay(seed, trial, stress_holes)
}

/// Trials 25236 and 78440 of seed 1 and 73046 and 88751 of seed 2 of
/// `stress_counts_with_holes` (unweighted; trial 9156 of seed 1 stopped too and builds
/// with the same change): a reflex vertex of one hole meets a reflex vertex of another
/// hole exactly, head-on. The hit was at an end of a front whose piece
/// there would not shrink, and the front on the other side of that end was not
/// approached at all, so no event took it: the two holes passed through each other and
/// the wavefront stopped. The node counts are CGAL's (reference/build/ss2) where given.
#[test]
fn reflex_vertices_meeting_head_on_are_a_vertex_event() {
    for (seed, trial, cgal) in [
        (1, 25236, Some(14)),
        (1, 78440, Some(16)),
        (2, 73046, Some(22)),
        (2, 88751, None),
        (1, 9156, Some(24)),
    ] {
        let (outer, holes, w) = stress_holes_trial(seed, trial);
        let what = format!("seed {seed} trial {trial}");
        let sk = assert_exact_skeleton(&outer, &holes, &w, &what);
        if let Some(n) = cgal {
            assert_eq!(sk.interior_nodes().count(), n, "{what}");
        }
    }
}

/// Trials 15685, 20217 and 74273 of seed 1 of `stress_counts_with_holes` (weighted): a
/// fast edge's front is split by a hole's reflex vertex and closes again behind the hole,
/// so its face reaches around the hole. The two parts of the front meet along an arc with
/// that face on both sides; traced as a simple cycle, the face missed that arc and the
/// hole's side and did not close.
#[test]
fn face_reaching_around_a_hole_runs_along_the_arc_between_its_parts_twice() {
    for trial in [15685, 20217, 74273] {
        let (outer, holes, w) = stress_holes_trial(1, trial);
        let what = format!("seed 1 trial {trial}");
        let sk = assert_exact_skeleton(&outer, &holes, &w, &what);
        let both_sides: Vec<&SkeletonArc> = sk
            .arcs
            .iter()
            .filter(|a| a.left_edge == a.right_edge)
            .collect();
        assert!(!both_sides.is_empty(), "{what}");
        for a in both_sides {
            let face = &sk.faces[a.left_edge];
            let runs = |p: usize, q: usize| {
                let m = face.nodes.len();
                (0..m).any(|k| face.nodes[k] == p && face.nodes[(k + 1) % m] == q)
            };
            assert!(runs(a.from, a.to) && runs(a.to, a.from), "{what}: {face:?}");
        }
    }
}

/// Not a pass/fail test: builds and prints trial `STRESS_TRIAL` of seed `STRESS_SEED` of
/// `stress_counts_with_holes`.
#[test]
#[ignore]
fn stress_holes_one() {
    let env = |k: &str| std::env::var(k).unwrap().parse::<u64>().unwrap();
    let (outer, holes, w) = stress_holes_trial(env("STRESS_SEED"), env("STRESS_TRIAL") as usize);
    print_build(&outer, &holes, &w);
}

/// Like `stress_counts_integer_stars`, for integer star polygons
/// with one to three small integer star holes (validated as a domain first, so holes that
/// cross the outer ring or each other are skipped), a quarter of them weighted.
/// `cargo test --release --test skeleton stress_counts_with_holes -- --ignored --nocapture`
/// (`STRESS_SEED`, `STRESS_TRIALS` as there; one trial: `stress_holes_one`).
#[test]
#[ignore]
fn stress_counts_with_holes() {
    stress_counts_holes(stress_holes);
}

/// `stress_counts_with_holes` with every coordinate (and every
/// weight of a weighted polygon) moved as in `stress_counts_nudged_stars` (polygons the
/// nudge makes invalid are skipped). `cargo test --release --test skeleton
/// stress_counts_nudged_with_holes -- --ignored --nocapture` (`STRESS_SEED`,
/// `STRESS_TRIALS` as there; one trial: `stress_nudged_holes_one`).
#[test]
#[ignore]
fn stress_counts_nudged_with_holes() {
    stress_counts_holes(nudged_holes);
}

/// Not a pass/fail test: builds and prints trial `STRESS_TRIAL` of seed `STRESS_SEED` of
/// `stress_counts_nudged_with_holes`.
#[test]
#[ignore]
fn stress_nudged_holes_one() {
    let env = |k: &str| std::env::var(k).unwrap().parse::<u64>().unwrap();
    let (outer, holes, w) = replay(
        env("STRESS_SEED"),
        env("STRESS_TRIAL") as usize,
        nudged_holes,
    );
    print_build(&outer, &holes, &w);
}

/// Trials of `stress_counts_nudged_with_holes` (unweighted) where a flat ring collapses
/// (antiparallel fronts meet) next to a vertex between nearly parallel lines, which
/// races along them: its float track put its node up to 0.25 off (nodes off their lines,
/// arcs crossing). Nodes of a collapse, and of a wall's takeover, now come from the
/// vertex's lines.
#[test]
fn vertices_racing_along_nearly_parallel_lines_are_placed_from_their_lines() {
    for (seed, trial) in [(1, 79343), (2, 69523), (3, 45006), (3, 46930)] {
        let (outer, holes, w) = replay(seed, trial, nudged_holes);
        assert_exact_skeleton(&outer, &holes, &w, &format!("seed {seed} trial {trial}"));
    }
}

/// A polygon of [`stress_holes`], each coordinate and weight times `1 + k eps` for a
/// random `k` in -4..=4; `None` when that makes the rings invalid.
fn nudged_holes(rng: &mut rand_pcg::Pcg64, trial: usize) -> Option<HolesCase> {
    let (outer, holes, w) = stress_holes(rng, trial)?;
    let mut nudge = |x: f64| x * (1.0 + rng.gen_range(-4..=4) as f64 * f64::EPSILON);
    let mut ring = |r: &[Point2]| -> Vec<Point2> {
        r.iter()
            .map(|p| Point2::new(nudge(p.x), nudge(p.y)))
            .collect()
    };
    let outer = ring(&outer);
    let holes: Vec<Vec<Point2>> = holes.iter().map(|h| ring(h)).collect();
    let weighted = trial % 4 == 1;
    let w = w
        .iter()
        .map(|&x| if weighted { nudge(x) } else { x })
        .collect();
    powerpack::polygon::Domain::new(outer.clone(), holes.clone()).ok()?;
    Some((outer, holes, w))
}

/// The counts of `stress_counts_with_holes` for the polygons of `generate`, and the
/// outcome of [`StressTally::finish`] asserted. Trials whose rings make no valid `Domain`
/// (holes that cross the outer ring or each other) are not built.
fn stress_counts_holes(mut generate: impl FnMut(&mut rand_pcg::Pcg64, usize) -> Option<HolesCase>) {
    let (mut rng, trials) = stress_run();
    let mut tally = StressTally {
        trials,
        ..StressTally::default()
    };
    for trial in 0..trials {
        let Some((outer, holes, w)) = generate(&mut rng, trial) else {
            continue;
        };
        let built = StraightSkeleton::with_weights(&outer, &holes, &w);
        tally.add(trial, trial % 4 == 1, built, &|| {
            format!("{outer:?} {holes:?} {w:?}")
        });
    }
    tally.finish();
}

/// A ring whose edges are bent by 1e-13 (kind 1 of `random_convex`): the LP once lost
/// 8e-6 of the radius at the badly placed bisector of two nearly collinear edges, below
/// what its gap claimed (proptest seed 16436494094231016921).
#[test]
fn convex_mic_is_optimal_with_nearly_collinear_edges() {
    let mut rng = rand_pcg::Pcg64::seed_from_u64(16436494094231016921);
    let ring = random_convex(&mut rng, 1);
    let c = convex_mic(&ring).unwrap();
    assert!(disc_inside_convex(&ring, &c.center_approx, c.radius));
    let expect = brute_lp(&ring);
    assert!(
        c.radius + c.gap >= expect * (1.0 - 1e-9),
        "{} + {} < {expect}",
        c.radius,
        c.gap
    );
}

/// 90 000 random convex rings (30 000 seeds, each kind of `random_convex`): every MIC
/// inside, and its radius plus gap at least the brute-force LP optimum (relative 1e-9).
/// About 25 s in release; CI runs it with the other `stress_counts` sets.
#[test]
#[ignore]
fn stress_counts_convex_mic_against_brute_force() {
    let (mut rings, mut short) = (0, 0);
    let mut worst: f64 = f64::INFINITY;
    for seed in 0..30_000u64 {
        for kind in 0..3 {
            let mut rng = rand_pcg::Pcg64::seed_from_u64(seed.wrapping_mul(0x9E37_79B9_7F4A_7C15));
            let ring = random_convex(&mut rng, kind);
            if ring.len() < 3 {
                continue;
            }
            rings += 1;
            let c = convex_mic(&ring).unwrap();
            assert!(
                disc_inside_convex(&ring, &c.center_approx, c.radius),
                "seed {seed} kind {kind}"
            );
            let ratio = (c.radius + c.gap) / brute_lp(&ring);
            worst = worst.min(ratio);
            short += usize::from(ratio < 1.0 - 1e-9);
        }
    }
    eprintln!("{rings} convex rings: worst (radius + gap) / optimum {worst}, {short} short");
    assert!(rings >= 80_000, "{rings}");
    assert_eq!(short, 0, "worst ratio {worst}");
}
