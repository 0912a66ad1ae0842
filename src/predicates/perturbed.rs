//! Symbolic perturbation of the power tests.
//!
//! Scheme: every weighted point with index `i` has its weight replaced by
//! `w_i + eps^(i + 1)` for an infinitesimal `eps > 0`. Lower indices receive larger
//! perturbations, so among exact duplicates the first one is the heaviest and wins.
//! Positions are not perturbed: collinearity is real and the callers handle it as a
//! named case ([`power_test_collinear`]). The perturbation is a genuine change of the
//! weights, so every answer is the exact answer for one fixed nearby weighted point set,
//! and answers to different queries are consistent with each other.
//!
//! The power determinant is linear in each lifted coordinate `z_i = x_i^2 + y_i^2 - w_i`,
//! so the perturbed determinant is `D - sum_i eps^(i+1) * cofactor_i`. When `D` is zero
//! its sign is the sign of the first nonzero cofactor term in index order; each cofactor
//! is an exact `orient2d` (or a difference along a line). The result is never `Zero` when
//! `a, b, c` are not collinear (the cofactor of `d` is `orient2d(a, b, c)`), and for the
//! collinear test never `Zero` when the three positions are not all equal.

use super::{orient2d, power_test as exact_power, Point2, Sign, WeightedPoint};

/// First nonzero coefficient in increasing index order.
fn leading<const N: usize>(mut terms: [(usize, Sign); N]) -> Sign {
    terms.sort_unstable_by_key(|t| t.0);
    terms
        .iter()
        .map(|t| t.1)
        .find(|s| !s.is_zero())
        .unwrap_or(Sign::Zero)
}

/// The perturbed [`super::power_test`] of `p[3]` against `p[0], p[1], p[2]`, whose input
/// indices are `ids`. `Zero` only when all four positions are collinear.
pub fn power_test(p: [&WeightedPoint; 4], ids: [usize; 4]) -> Sign {
    let s = exact_power(p[0], p[1], p[2], p[3]);
    if s.is_zero() {
        resolve_power(p, ids)
    } else {
        s
    }
}

/// The tie-break of [`power_test`] once the unperturbed determinant is known to be zero.
pub(crate) fn resolve_power(p: [&WeightedPoint; 4], ids: [usize; 4]) -> Sign {
    let [a, b, c, d] = p.map(|q| q.position());
    let o = |x: &Point2, y: &Point2, z: &Point2| orient2d(x, y, z);
    // z_i -> z_i - eps_i; D = za O(bcd) - zb O(acd) + zc O(abd) - zd O(abc).
    leading([
        (ids[0], -o(&b, &c, &d)),
        (ids[1], o(&a, &c, &d)),
        (ids[2], -o(&a, &b, &d)),
        (ids[3], o(&a, &b, &c)),
    ])
}

/// The perturbed [`super::power_test_collinear`]: `c` against the edge `a b` of collinear
/// points, indices `ids`. `Zero` only if all three positions coincide.
pub fn power_test_collinear(p: [&WeightedPoint; 3], ids: [usize; 3]) -> Sign {
    let [a, b, c] = p;
    let s = super::power_test_collinear(a, b, c);
    if !s.is_zero() {
        return s;
    }
    let use_y = a.x == b.x;
    let t = |q: &WeightedPoint| if use_y { q.y } else { q.x };
    let (ta, tb, tc) = (t(a), t(b), t(c));
    // The lifted orientation gains eps_a (tb - tc) + eps_b (tc - ta) + eps_c (ta - tb),
    // and the test is minus that orientation times sign(tb - ta).
    let orient = leading([
        (ids[0], Sign::of(tb - tc)),
        (ids[1], Sign::of(tc - ta)),
        (ids[2], Sign::of(ta - tb)),
    ]);
    -orient.times(Sign::of(tb - ta))
}

/// For two weighted points at the same position: `Positive` when `a` is heavier after
/// perturbation (its lift is lower), `Negative` when `b` is. Never `Zero` for distinct ids.
pub fn heavier(a: &WeightedPoint, ida: usize, b: &WeightedPoint, idb: usize) -> Sign {
    match Sign::of(a.w - b.w) {
        Sign::Zero => Sign::of_i32((idb as i64 - ida as i64).signum() as i32),
        s => s,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn wp(x: f64, y: f64, w: f64) -> WeightedPoint {
        WeightedPoint::new(x, y, w)
    }

    #[test]
    fn cocircular_square_is_resolved_by_index() {
        let (a, b, c, d) = (
            wp(0.0, 0.0, 0.0),
            wp(1.0, 0.0, 0.0),
            wp(1.0, 1.0, 0.0),
            wp(0.0, 1.0, 0.0),
        );
        // d has the smallest index: it is the heaviest, so it conflicts.
        assert_eq!(power_test([&a, &b, &c, &d], [1, 2, 3, 0]), Sign::Positive);
        // d has the largest index: a (index 0) is heaviest; d sits above the plane.
        assert_eq!(power_test([&a, &b, &c, &d], [0, 1, 2, 3]), Sign::Negative);
    }

    #[test]
    fn exact_duplicate_first_index_wins() {
        let (a, b, c) = (wp(0.0, 0.0, 0.0), wp(4.0, 0.0, 0.0), wp(0.0, 4.0, 0.0));
        // A copy of c, tested against triangle a b c: conflicts only if it came first.
        let c2 = c;
        assert_eq!(power_test([&a, &b, &c, &c2], [1, 2, 3, 0]), Sign::Positive);
        assert_eq!(power_test([&a, &b, &c, &c2], [0, 1, 2, 3]), Sign::Negative);
        assert_eq!(heavier(&c, 3, &c2, 9), Sign::Positive);
        assert_eq!(heavier(&c, 3, &wp(0.0, 4.0, 1.0), 9), Sign::Negative);
    }

    #[test]
    fn collinear_ties_are_resolved() {
        // m lies exactly on the chord of a and b.
        let a = wp(0.0, 0.0, 0.0);
        let b = wp(2.0, 0.0, 0.0);
        let m = wp(1.0, 0.0, -1.0);
        assert_eq!(super::super::power_test_collinear(&a, &b, &m), Sign::Zero);
        // m first: heaviest, below the chord.
        assert_eq!(
            power_test_collinear([&a, &b, &m], [1, 2, 0]),
            Sign::Positive
        );
        // a first: a is the heaviest, its lift drops, the chord drops below m.
        let s = power_test_collinear([&a, &b, &m], [0, 1, 2]);
        assert_eq!(s, Sign::Negative);
        // Swapping a and b does not change the answer (same configuration).
        assert_eq!(power_test_collinear([&b, &a, &m], [1, 0, 2]), s);
    }
}
