//! Public-API tests of the predicates layer: hard-case fixtures, metamorphic laws,
//! perturbation laws, and (with `--features gmp`) agreement with the GMP oracle.

use powerpack::predicates::{
    incircle, insphere, orient2d, orient3d, perturbed, power_test, power_test_collinear, Point2,
    Point3, Sign, WeightedPoint,
};
use proptest::prelude::*;

fn parse_sign(s: &str) -> Sign {
    match s {
        "-" => Sign::Negative,
        "0" => Sign::Zero,
        "+" => Sign::Positive,
        other => panic!("bad sign {other}"),
    }
}

fn wp(v: &[f64]) -> WeightedPoint {
    WeightedPoint::new(v[0], v[1], v[2])
}

/// Every fixture line, evaluated by the default predicates (and by the oracle when built).
#[test]
fn hard_case_fixtures() {
    let text = include_str!("fixtures/predicate_hard_cases.txt");
    let mut count = 0;
    for (lineno, line) in text.lines().enumerate() {
        let line = line.trim();
        if line.is_empty() || line.starts_with('#') {
            continue;
        }
        let parts: Vec<&str> = line.split_whitespace().collect();
        let name = parts[0];
        let expected = parse_sign(parts[parts.len() - 1]);
        let v: Vec<f64> = parts[1..parts.len() - 1]
            .iter()
            .map(|s| s.parse().unwrap())
            .collect();
        let p2 = |i: usize| Point2::new(v[2 * i], v[2 * i + 1]);
        let p3 = |i: usize| Point3::new(v[3 * i], v[3 * i + 1], v[3 * i + 2]);
        let w = |i: usize| wp(&v[3 * i..]);
        let got = match name {
            "orient2d" => orient2d(&p2(0), &p2(1), &p2(2)),
            "incircle" => incircle(&p2(0), &p2(1), &p2(2), &p2(3)),
            "power" => power_test(&w(0), &w(1), &w(2), &w(3)),
            "collinear" => power_test_collinear(&w(0), &w(1), &w(2)),
            "orient3d" => orient3d(&p3(0), &p3(1), &p3(2), &p3(3)),
            "insphere" => insphere(&p3(0), &p3(1), &p3(2), &p3(3), &p3(4)),
            other => panic!("line {}: unknown predicate {other}", lineno + 1),
        };
        assert_eq!(got, expected, "line {}: {line}", lineno + 1);
        #[cfg(feature = "gmp")]
        {
            use powerpack::predicates::oracle as o;
            let oracle = match name {
                "orient2d" => o::orient2d(&p2(0), &p2(1), &p2(2)),
                "incircle" => o::incircle(&p2(0), &p2(1), &p2(2), &p2(3)),
                "power" => o::power_test(&w(0), &w(1), &w(2), &w(3)),
                "collinear" => o::power_test_collinear(&w(0), &w(1), &w(2)),
                "orient3d" => o::orient3d(&p3(0), &p3(1), &p3(2), &p3(3)),
                _ => o::insphere(&p3(0), &p3(1), &p3(2), &p3(3), &p3(4)),
            };
            assert_eq!(oracle, expected, "oracle, line {}: {line}", lineno + 1);
        }
        count += 1;
    }
    assert!(count >= 25, "fixture file lost cases: {count}");
}

/// Generators of weighted quadruples, from random to adversarial.
fn quad() -> impl Strategy<Value = [WeightedPoint; 4]> {
    let unit = -1.0f64..1.0;
    let random = proptest::array::uniform4((unit.clone(), unit.clone(), 0.0f64..0.5))
        .prop_map(|a| a.map(|(x, y, w)| WeightedPoint::new(x, y, w)));
    // Integer grids with small integer weights: many exact zeros.
    let grid = proptest::array::uniform4((-6i32..6, -6i32..6, 0i32..3))
        .prop_map(|a| a.map(|(x, y, w)| WeightedPoint::new(x as f64, y as f64, w as f64)));
    // Points rounded onto a circle, equal weights: nearly cocircular.
    let circle = (
        -10.0f64..10.0,
        -10.0f64..10.0,
        0.1f64..100.0,
        proptest::array::uniform4(0.0f64..std::f64::consts::TAU),
        -1.0f64..1.0,
    )
        .prop_map(|(cx, cy, r, t, w)| {
            t.map(|t| WeightedPoint::new(cx + r * t.cos(), cy + r * t.sin(), w))
        });
    // A cocircular integer square nudged by a few ulps in one coordinate.
    let nudged = (
        -1000i32..1000,
        -1000i32..1000,
        1i32..50,
        0usize..8,
        -3i32..4,
    )
        .prop_map(|(x, y, s, which, ulps)| {
            let (x, y, s) = (x as f64, y as f64, s as f64);
            let mut q = [
                WeightedPoint::new(x, y, 0.0),
                WeightedPoint::new(x + s, y, 0.0),
                WeightedPoint::new(x + s, y + s, 0.0),
                WeightedPoint::new(x, y + s, 0.0),
            ];
            let field = if which % 2 == 0 {
                &mut q[which / 2].x
            } else {
                &mut q[which / 2].y
            };
            for _ in 0..ulps.abs() {
                *field = if ulps > 0 {
                    next_up(*field)
                } else {
                    next_down(*field)
                };
            }
            q
        });
    let scaled = |k: f64| {
        prop_oneof![
            proptest::array::uniform4((-1.0f64..1.0, -1.0f64..1.0, 0.0f64..0.5))
                .prop_map(move |a| a.map(|(x, y, w)| WeightedPoint::new(x * k, y * k, w * k * k))),
            proptest::array::uniform4((-6i32..6, -6i32..6, 0i32..3)).prop_map(move |a| a
                .map(|(x, y, w)| WeightedPoint::new(x as f64 * k, y as f64 * k, w as f64 * k * k))),
        ]
    };
    prop_oneof![
        random,
        grid,
        circle,
        nudged,
        scaled(1e-150),
        scaled(1e150),
        scaled(1e-40),
    ]
}

fn next_up(v: f64) -> f64 {
    if v == 0.0 {
        f64::from_bits(1).max(1e-300)
    } else if v > 0.0 {
        f64::from_bits(v.to_bits() + 1)
    } else {
        f64::from_bits(v.to_bits() - 1)
    }
}

fn next_down(v: f64) -> f64 {
    -next_up(-v)
}

fn pos(p: &WeightedPoint) -> Point2 {
    p.position()
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(
        std::env::var("PROPTEST_CASES").ok().and_then(|s| s.parse().ok()).unwrap_or(3000)
    ))]

    /// Swapping two of a, b, c flips the power test; so does swapping d with one of them.
    #[test]
    fn power_test_is_antisymmetric(q in quad()) {
        let [a, b, c, d] = q;
        let s = power_test(&a, &b, &c, &d);
        prop_assert_eq!(power_test(&b, &a, &c, &d), -s);
        prop_assert_eq!(power_test(&a, &c, &b, &d), -s);
        prop_assert_eq!(power_test(&d, &b, &c, &a), -s);
        prop_assert_eq!(power_test(&b, &c, &a, &d), s);
    }

    /// Mirroring x flips every orientation; doubling coordinates and quadrupling weights
    /// (exact) keeps every sign.
    #[test]
    fn mirror_and_scale_laws(q in quad()) {
        let [a, b, c, d] = q;
        let s = power_test(&a, &b, &c, &d);
        let m = |p: &WeightedPoint| WeightedPoint::new(-p.x, p.y, p.w);
        prop_assert_eq!(power_test(&m(&a), &m(&b), &m(&c), &m(&d)), -s);
        let o = orient2d(&pos(&a), &pos(&b), &pos(&c));
        prop_assert_eq!(orient2d(&pos(&m(&a)), &pos(&m(&b)), &pos(&m(&c))), -o);
        if a.x.abs().max(a.y.abs()) < 1e149 && [b, c, d].iter().all(|p| p.x.abs().max(p.y.abs()) < 1e149) {
            let sc = |p: &WeightedPoint| WeightedPoint::new(2.0 * p.x, 2.0 * p.y, 4.0 * p.w);
            prop_assert_eq!(power_test(&sc(&a), &sc(&b), &sc(&c), &sc(&d)), s);
        }
    }

    /// Translating dyadic points by integers is exact and keeps the signs.
    #[test]
    fn integer_translation_keeps_signs(
        raw in proptest::array::uniform4((-4096i32..4096, -4096i32..4096, 0i32..64)),
        tx in -1000i32..1000, ty in -1000i32..1000,
    ) {
        let q = raw.map(|(x, y, w)| WeightedPoint::new(x as f64 / 64.0, y as f64 / 64.0, w as f64 / 4096.0));
        let t = |p: &WeightedPoint| WeightedPoint::new(p.x + tx as f64, p.y + ty as f64, p.w);
        let [a, b, c, d] = q;
        prop_assert_eq!(power_test(&t(&a), &t(&b), &t(&c), &t(&d)), power_test(&a, &b, &c, &d));
        prop_assert_eq!(orient2d(&pos(&t(&a)), &pos(&t(&b)), &pos(&t(&c))), orient2d(&pos(&a), &pos(&b), &pos(&c)));
    }

    /// The perturbed test is never zero off collinearity, agrees with the unperturbed one
    /// when that is nonzero, and any permutation of the four (point, index) pairs
    /// multiplies it by the permutation's parity.
    #[test]
    fn perturbation_laws(q in quad(), ids in Just([0usize, 1, 2, 3]).prop_shuffle()) {
        let [a, b, c, d] = q;
        let p = perturbed::power_test([&a, &b, &c, &d], ids);
        let base = power_test(&a, &b, &c, &d);
        if !base.is_zero() {
            prop_assert_eq!(p, base);
        }
        if !orient2d(&pos(&a), &pos(&b), &pos(&c)).is_zero() {
            prop_assert!(!p.is_zero());
        }
        let [i, j, k, l] = ids;
        prop_assert_eq!(perturbed::power_test([&b, &a, &c, &d], [j, i, k, l]), -p);
        prop_assert_eq!(perturbed::power_test([&d, &b, &c, &a], [l, j, k, i]), -p);
        prop_assert_eq!(perturbed::power_test([&c, &a, &b, &d], [k, i, j, l]), p);
    }

    /// Collinear perturbed test: nonzero unless positions coincide, symmetric in a, b.
    #[test]
    fn collinear_perturbation_laws(
        t0 in -20i32..20, gap in 1i32..20, flip in proptest::bool::ANY, t2 in -20i32..20,
        w in proptest::array::uniform3(-3i32..3),
        dir in 0usize..3, ids in Just([0usize, 1, 2]).prop_shuffle(),
    ) {
        let t = [t0, if flip { t0 - gap } else { t0 + gap }, t2];
        let (ux, uy) = [(1.0, 0.0), (0.0, 1.0), (1.0, -2.0)][dir];
        let p = |i: usize| WeightedPoint::new(t[i] as f64 * ux, t[i] as f64 * uy, w[i] as f64);
        let (a, b, c) = (p(0), p(1), p(2));
        let s = perturbed::power_test_collinear([&a, &b, &c], ids);
        prop_assert!(!s.is_zero());
        prop_assert_eq!(perturbed::power_test_collinear([&b, &a, &c], [ids[1], ids[0], ids[2]]), s);
        let base = power_test_collinear(&a, &b, &c);
        if !base.is_zero() {
            prop_assert_eq!(s, base);
        }
    }
}

#[cfg(feature = "gmp")]
mod against_oracle {
    use super::*;
    use powerpack::predicates::{self, filter, naive, oracle};

    fn p3(p: &WeightedPoint, z: f64) -> Point3 {
        Point3::new(p.x, p.y, z)
    }

    /// The crossing filter on near-degenerate inputs: the third site's weight is set so
    /// that its bisector with `a` passes (up to rounding) through the float crossing, at
    /// scales from 1e-100 to 1e100. Whenever the filter decides, GMP agrees.
    #[test]
    fn crossing_filter_matches_oracle_near_degeneracy() {
        use rand::{Rng, SeedableRng};
        let mut rng = rand_pcg::Pcg64::seed_from_u64(11);
        let (mut decided, mut total) = (0, 0);
        for n in 0..200_000 {
            let scale = 10f64.powi(rng.gen_range(-100..=100));
            let mut pt = || Point2::new(rng.gen::<f64>() * scale, rng.gen::<f64>() * scale);
            let (q0, q1, pa, pb, pc) = (pt(), pt(), pt(), pt(), pt());
            let a = WeightedPoint::new(pa.x, pa.y, 0.0);
            let b = WeightedPoint::new(pb.x, pb.y, 0.0);
            let pow =
                |p: &Point2, s: &WeightedPoint| (p.x - s.x).powi(2) + (p.y - s.y).powi(2) - s.w;
            let (f0, f1) = (pow(&q0, &a) - pow(&q0, &b), pow(&q1, &a) - pow(&q1, &b));
            if f0.signum() == f1.signum() {
                continue;
            }
            let t = f0 / (f0 - f1);
            let x = Point2::new(q0.x + t * (q1.x - q0.x), q0.y + t * (q1.y - q0.y));
            // pow_c(x) = pow_a(x): w_c = |x - c|^2 - pow_a(x), nudged by a few ulps.
            let w = (x.x - pc.x).powi(2) + (x.y - pc.y).powi(2) - pow(&x, &a);
            let w = w * (1.0 + f64::EPSILON * (n % 7) as f64 - 3.0 * f64::EPSILON);
            let c = WeightedPoint::new(pc.x, pc.y, w);
            if oracle::power_compare(&q0, &a, &b) == oracle::power_compare(&q1, &a, &b) {
                continue;
            }
            total += 1;
            if let Some(s) = filter::power_compare_at_crossing(&q0, &q1, &a, &b, &c) {
                decided += 1;
                assert_eq!(
                    s,
                    oracle::power_compare_at_crossing(&q0, &q1, &a, &b, &c),
                    "{q0:?} {q1:?} {a:?} {b:?} {c:?}"
                );
            }
        }
        assert!(total > 50_000 && decided > 0, "{decided} of {total}");
    }

    /// The ordering of crossings along a bisector near degeneracy: `p1` is placed (up to
    /// rounding) on the line through `p0` and the float crossing, at scales from 1e-100 to
    /// 1e100. The default predicate and, when it decides, the filter agree with GMP.
    #[test]
    fn orient_at_crossing_matches_oracle_near_degeneracy() {
        use rand::{Rng, SeedableRng};
        let mut rng = rand_pcg::Pcg64::seed_from_u64(12);
        let (mut decided, mut total) = (0, 0);
        for n in 0..20_000 {
            let scale = 10f64.powi(rng.gen_range(-100..=100));
            let mut pt = || Point2::new(rng.gen::<f64>() * scale, rng.gen::<f64>() * scale);
            let (q0, q1, pa, pb, p0) = (pt(), pt(), pt(), pt(), pt());
            let a = WeightedPoint::new(pa.x, pa.y, 0.0);
            let b = WeightedPoint::new(pb.x, pb.y, 0.0);
            if oracle::power_compare(&q0, &a, &b) == oracle::power_compare(&q1, &a, &b) {
                continue;
            }
            let pow =
                |p: &Point2, s: &WeightedPoint| (p.x - s.x).powi(2) + (p.y - s.y).powi(2) - s.w;
            let (f0, f1) = (pow(&q0, &a) - pow(&q0, &b), pow(&q1, &a) - pow(&q1, &b));
            let t = f0 / (f0 - f1);
            let x = Point2::new(q0.x + t * (q1.x - q0.x), q0.y + t * (q1.y - q0.y));
            // p1 = p0 + k (x - p0), k near 2, with a few ulps of noise.
            let k = 2.0 + f64::EPSILON * (n % 5) as f64;
            let p1 = Point2::new(p0.x + k * (x.x - p0.x), p0.y + k * (x.y - p0.y));
            total += 1;
            let want = oracle::orient_at_crossing(&p0, &p1, &q0, &q1, &a, &b);
            assert_eq!(
                predicates::orient_at_crossing(&p0, &p1, &q0, &q1, &a, &b),
                want
            );
            if let Some(s) = filter::orient_at_crossing(&p0, &p1, &q0, &q1, &a, &b) {
                decided += 1;
                assert_eq!(s, want, "{p0:?} {p1:?} {q0:?} {q1:?} {a:?} {b:?}");
            }
        }
        assert!(total > 5_000 && decided > 0, "{decided} of {total}");
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(
            std::env::var("PROPTEST_CASES").ok().and_then(|s| s.parse().ok()).unwrap_or(3000)
        ))]

        /// The default predicates and the filters agree with GMP on every generator.
        #[test]
        fn predicates_match_oracle(q in quad()) {
            let [a, b, c, d] = q;
            let want = oracle::power_test(&a, &b, &c, &d);
            prop_assert_eq!(power_test(&a, &b, &c, &d), want);
            if let Some(s) = filter::power_test(&a, &b, &c, &d) {
                prop_assert_eq!(s, want);
            }
            let (pa, pb, pc, pd) = (pos(&a), pos(&b), pos(&c), pos(&d));
            prop_assert_eq!(orient2d(&pa, &pb, &pc), oracle::orient2d(&pa, &pb, &pc));
            prop_assert_eq!(incircle(&pa, &pb, &pc, &pd), oracle::incircle(&pa, &pb, &pc, &pd));
            // 3D predicates on points built from the same coordinates (weights as z).
            let (qa, qb, qc, qd) = (p3(&a, a.w), p3(&b, b.w), p3(&c, c.w), p3(&d, d.w));
            let qe = Point3::new(d.y, a.x, c.y);
            prop_assert_eq!(orient3d(&qa, &qb, &qc, &qd), oracle::orient3d(&qa, &qb, &qc, &qd));
            prop_assert_eq!(insphere(&qa, &qb, &qc, &qd, &qe), oracle::insphere(&qa, &qb, &qc, &qd, &qe));
            // Collinear variant on a, b and the projection of c onto the x axis through a.
            let cc = WeightedPoint::new(c.x, a.y, c.w);
            let bb = WeightedPoint::new(b.x, a.y, b.w);
            if bb.x != a.x {
                prop_assert_eq!(power_test_collinear(&a, &bb, &cc), oracle::power_test_collinear(&a, &bb, &cc));
            }
            let _ = naive::power_test(&a, &b, &c, &d);
            // Power comparisons at an input point and at a segment's bisector crossing.
            prop_assert_eq!(predicates::power_compare(&pd, &a, &b), oracle::power_compare(&pd, &a, &b));
            let (s0, s1) = (predicates::power_compare(&pc, &a, &b), predicates::power_compare(&pd, &a, &b));
            // Disc separation with radii from the weights (square roots are inexact,
            // which is fine: the test compares the same f64 radii).
            let (ra, rb) = (a.w.abs().sqrt(), b.w.abs().sqrt());
            prop_assert_eq!(predicates::disc_separation(&pa, ra, &pb, rb), oracle::disc_separation(&pa, ra, &pb, rb));
            // The segment c d crosses the bisector of a and b when the signs differ.
            if s0 != s1 {
                prop_assert_eq!(
                    predicates::power_compare_at_crossing(&pc, &pd, &a, &b, &d),
                    oracle::power_compare_at_crossing(&pc, &pd, &a, &b, &d)
                );
                prop_assert_eq!(
                    predicates::orient_at_crossing(&pa, &pb, &pc, &pd, &a, &b),
                    oracle::orient_at_crossing(&pa, &pb, &pc, &pd, &a, &b)
                );
            }
        }
    }
}

/// The static bound refuses spans where underflow could exceed it, and where it is given,
/// it agrees with the exact sign on random quadruples of such points.
#[test]
fn static_power_bound_is_safe() {
    use powerpack::predicates::filter::{power_det, static_power_bound};
    assert!(static_power_bound(1e-160, 1e300).is_none());
    assert!(static_power_bound(f64::MAX, 0.0).is_none());
    let bound = static_power_bound(1.0, 0.01).unwrap();
    let mut rng = rand_pcg::Pcg64::seed_from_u64(3);
    use rand::{Rng, SeedableRng};
    for _ in 0..200_000 {
        let q: [WeightedPoint; 4] = std::array::from_fn(|_| {
            WeightedPoint::new(rng.gen(), rng.gen(), 0.01 * rng.gen::<f64>())
        });
        let det = power_det(&q[0], &q[1], &q[2], &q[3]);
        if det.abs() > bound {
            assert_eq!(Sign::of(det), power_test(&q[0], &q[1], &q[2], &q[3]));
        }
    }
}
