//! The sign decisions of the restricted diagram and the MIC behind one trait, so that
//! the stress suite can run the very same code with [`super::naive`] signs
//! ([`Naive`]) and compare. The engine uses [`Exact`] only; both are zero-sized and
//! monomorphised, so the exact paths compile to the direct calls.

use super::{naive, Point2, Sign, WeightedPoint};

pub(crate) trait Kernel {
    /// `true` for the engine. `false` also drops what has no float counterpart: the
    /// exact fallbacks of constructions and the MIC's exact certification.
    const EXACT: bool;
    fn orient2d(a: &Point2, b: &Point2, c: &Point2) -> Sign;
    fn power_test(
        a: &WeightedPoint,
        b: &WeightedPoint,
        c: &WeightedPoint,
        d: &WeightedPoint,
    ) -> Sign;
    fn power_compare(q: &Point2, a: &WeightedPoint, b: &WeightedPoint) -> Sign;
    fn power_compare_at_crossing(
        q0: &Point2,
        q1: &Point2,
        a: &WeightedPoint,
        b: &WeightedPoint,
        c: &WeightedPoint,
    ) -> Sign;
    fn power_center_in_rings(
        rings: &[&[Point2]],
        a: &WeightedPoint,
        b: &WeightedPoint,
        c: &WeightedPoint,
    ) -> bool;
    fn orient_at_crossing(
        p0: &Point2,
        p1: &Point2,
        q0: &Point2,
        q1: &Point2,
        a: &WeightedPoint,
        b: &WeightedPoint,
    ) -> Sign;
}

/// The engine's exact predicates.
pub(crate) struct Exact;

/// Plain float predicates: the stress suite's naive variant only.
pub(crate) struct Naive;

impl Kernel for Exact {
    const EXACT: bool = true;
    #[inline]
    fn orient2d(a: &Point2, b: &Point2, c: &Point2) -> Sign {
        super::orient2d(a, b, c)
    }
    #[inline]
    fn power_test(
        a: &WeightedPoint,
        b: &WeightedPoint,
        c: &WeightedPoint,
        d: &WeightedPoint,
    ) -> Sign {
        super::power_test(a, b, c, d)
    }
    #[inline]
    fn power_compare(q: &Point2, a: &WeightedPoint, b: &WeightedPoint) -> Sign {
        super::power_compare(q, a, b)
    }
    #[inline]
    fn power_compare_at_crossing(
        q0: &Point2,
        q1: &Point2,
        a: &WeightedPoint,
        b: &WeightedPoint,
        c: &WeightedPoint,
    ) -> Sign {
        super::power_compare_at_crossing(q0, q1, a, b, c)
    }
    #[inline]
    fn power_center_in_rings(
        rings: &[&[Point2]],
        a: &WeightedPoint,
        b: &WeightedPoint,
        c: &WeightedPoint,
    ) -> bool {
        super::power_center_in_rings(rings, a, b, c)
    }
    #[inline]
    fn orient_at_crossing(
        p0: &Point2,
        p1: &Point2,
        q0: &Point2,
        q1: &Point2,
        a: &WeightedPoint,
        b: &WeightedPoint,
    ) -> Sign {
        super::orient_at_crossing(p0, p1, q0, q1, a, b)
    }
}

impl Kernel for Naive {
    const EXACT: bool = false;
    fn orient2d(a: &Point2, b: &Point2, c: &Point2) -> Sign {
        naive::orient2d(a, b, c)
    }
    fn power_test(
        a: &WeightedPoint,
        b: &WeightedPoint,
        c: &WeightedPoint,
        d: &WeightedPoint,
    ) -> Sign {
        naive::power_test(a, b, c, d)
    }
    fn power_compare(q: &Point2, a: &WeightedPoint, b: &WeightedPoint) -> Sign {
        naive::power_compare(q, a, b)
    }
    fn power_compare_at_crossing(
        q0: &Point2,
        q1: &Point2,
        a: &WeightedPoint,
        b: &WeightedPoint,
        c: &WeightedPoint,
    ) -> Sign {
        naive::power_compare_at_crossing(q0, q1, a, b, c)
    }
    fn power_center_in_rings(
        rings: &[&[Point2]],
        a: &WeightedPoint,
        b: &WeightedPoint,
        c: &WeightedPoint,
    ) -> bool {
        naive::power_center_in_rings(rings, a, b, c)
    }
    fn orient_at_crossing(
        p0: &Point2,
        p1: &Point2,
        q0: &Point2,
        q1: &Point2,
        a: &WeightedPoint,
        b: &WeightedPoint,
    ) -> Sign {
        naive::orient_at_crossing(p0, p1, q0, q1, a, b)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::{Rng, SeedableRng};

    // On small integers every float step of the naive formulas is exact, so the two
    // kernels must agree: the naive variant fails through rounding, not through a slip
    // in its formulas.
    #[test]
    fn naive_agrees_with_exact_where_floats_are_exact() {
        let mut rng = rand_pcg::Pcg64::seed_from_u64(9);
        let mut int = |r: i32| rng.gen_range(-r..=r) as f64;
        for _ in 0..20_000 {
            let mut wp = || WeightedPoint::new(int(20), int(20), int(40));
            let (a, b, c) = (wp(), wp(), wp());
            let (q0, q1) = (Point2::new(int(20), int(20)), Point2::new(int(20), int(20)));
            assert_eq!(
                Naive::power_compare(&q0, &a, &b),
                Exact::power_compare(&q0, &a, &b)
            );
            let (s0, s1) = (
                Exact::power_compare(&q0, &a, &b),
                Exact::power_compare(&q1, &a, &b),
            );
            if s0 != s1 && !(s0.is_zero() && s1.is_zero()) {
                assert_eq!(
                    Naive::power_compare_at_crossing(&q0, &q1, &a, &b, &c),
                    Exact::power_compare_at_crossing(&q0, &q1, &a, &b, &c)
                );
            }
        }
    }

    #[test]
    fn naive_power_center_in_rings_agrees_off_the_boundary() {
        // The power centre of three unweighted points is their circumcentre.
        let sq = [
            Point2::new(0.0, 0.0),
            Point2::new(4.0, 0.0),
            Point2::new(4.0, 4.0),
            Point2::new(0.0, 4.0),
        ];
        let hole = [
            Point2::new(1.5, 1.5),
            Point2::new(1.5, 2.5),
            Point2::new(2.5, 2.5),
            Point2::new(2.5, 1.5),
        ];
        let rings: [&[Point2]; 2] = [&sq, &hole];
        let w = |x: f64, y: f64| WeightedPoint::new(x, y, 0.0);
        for (tri, inside) in [
            ([w(0.0, 0.0), w(2.0, 0.0), w(0.0, 2.0)], true), // centre (1, 1)
            ([w(1.0, 1.0), w(3.0, 1.0), w(1.0, 3.0)], false), // (2, 2), in the hole
            ([w(8.0, 0.0), w(12.0, 0.0), w(8.0, 4.0)], false), // (10, 2), outside
        ] {
            let [a, b, c] = tri;
            assert_eq!(Exact::power_center_in_rings(&rings, &a, &b, &c), inside);
            assert_eq!(Naive::power_center_in_rings(&rings, &a, &b, &c), inside);
        }
    }
}
