//! Symbolic perturbation of the power tests.
//!
//! Scheme: the weight of the point with index `i` becomes
//! `w_i - eps1 * (x_i^2 + y_i^2) + eps2^(i + 1)` for infinitesimals `eps1 >> eps2 > 0`.
//!
//! - The `eps1` term lifts onto a slightly steeper paraboloid. A tie of the power test is
//!   then decided by the unweighted `incircle` of the same points: a site whose lift lies
//!   exactly on the lower hull (its power cell has zero area) stays a vertex. This is the
//!   choice CGAL's `Regular_triangulation_2` makes, so vertex sets agree with it.
//! - The `eps2` term breaks the remaining ties (cocircular points, exact duplicates) by
//!   input index: lower indices receive larger weights, so among exact duplicates the
//!   first one wins.
//!
//! Positions are not perturbed: collinearity is real and callers handle it as a named
//! case ([`power_test_collinear`]). The perturbation is a genuine change of the weights,
//! so every answer is exact for one fixed nearby weighted point set, and answers to
//! different queries are consistent with each other.
//!
//! The power determinant is linear in each lifted coordinate `z_i = x_i^2 + y_i^2 - w_i`.
//! Its `eps1` coefficient is the determinant with lifts `x^2 + y^2`, i.e. `incircle`; its
//! `eps2^(i+1)` coefficients are signed cofactors, each an exact `orient2d`. The result is
//! never `Zero` when `a, b, c` are not collinear (the cofactor of `d` is
//! `orient2d(a, b, c)`), and for the collinear test never `Zero` when the three positions
//! are not all equal.

use super::{
    incircle, orient2d, orient3d as exact_orient3d, power_test as exact_power, Point2, Point3,
    Sign, WeightedPoint,
};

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
    resolve_power_with(p, ids, orient2d)
}

/// [`resolve_power`] with a given exact `orient2d` (the plain float one is exact on the
/// small grid of [`super::on_exact_float_grid`]).
pub(crate) fn resolve_power_with(
    p: [&WeightedPoint; 4],
    ids: [usize; 4],
    o: impl Fn(&Point2, &Point2, &Point2) -> Sign,
) -> Sign {
    let [a, b, c, d] = p.map(|q| q.position());
    // With equal weights the power determinant is the incircle one, already zero.
    let equal_weights = p[1..].iter().all(|q| q.w == p[0].w);
    if !equal_weights {
        let delaunay = incircle(&a, &b, &c, &d);
        if !delaunay.is_zero() {
            return delaunay;
        }
    }
    // z_i -> z_i - eps_i; D = za O(bcd) - zb O(acd) + zc O(abd) - zd O(abc). The first
    // nonzero coefficient in increasing index order decides; evaluated lazily, since
    // the first one usually does.
    let mut order = [0, 1, 2, 3];
    order.sort_unstable_by_key(|&k| ids[k]);
    for k in order {
        let s = match k {
            0 => -o(&b, &c, &d),
            1 => o(&a, &c, &d),
            2 => -o(&a, &b, &d),
            _ => o(&a, &b, &c),
        };
        if !s.is_zero() {
            return s;
        }
    }
    Sign::Zero
}

/// The perturbed [`super::power_test_collinear`]: `c` against the edge `a b` of collinear
/// points, indices `ids`. `Zero` only if all three positions coincide.
pub fn power_test_collinear(p: [&WeightedPoint; 3], ids: [usize; 3]) -> Sign {
    let [a, b, c] = p;
    let s = super::power_test_collinear(a, b, c);
    if !s.is_zero() {
        return s;
    }
    let unweighted = |q: &WeightedPoint| WeightedPoint::new(q.x, q.y, 0.0);
    let steeper = super::power_test_collinear(&unweighted(a), &unweighted(b), &unweighted(c));
    if !steeper.is_zero() {
        return steeper;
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

/// Orientation of four 3D points under Simulation of Simplicity (Edelsbrunner and
/// Mücke): coordinate `c` of the point with index `i` is moved by `eps^(2^(3 i + c))`, so
/// lower indices and earlier coordinates move more. The sign is that of
/// [`super::orient3d`] when nonzero; otherwise of the first nonzero coefficient of the
/// perturbed determinant `det [x y z 1]`, in decreasing order of its monomial. Never
/// `Zero` for four distinct indices.
pub fn orient3d(p: [&Point3; 4], ids: [usize; 4]) -> Sign {
    let s = exact_orient3d(p[0], p[1], p[2], p[3]);
    if !s.is_zero() {
        return s;
    }
    let base: [[f64; 4]; 4] = p.map(|q| [q.x, q.y, q.z, 1.0]);
    // Each monomial picks perturbed entries (row, column) in distinct rows and columns;
    // its coefficient is the determinant with those rows replaced by unit rows.
    let mut monomials: Vec<(Vec<usize>, Entries)> = Vec::with_capacity(72);
    let mut pick = Vec::new();
    collect_matchings(0, 0, &mut pick, &mut |entries| {
        if !entries.is_empty() {
            let mut ranks: Vec<usize> = entries.iter().map(|&(r, c)| 3 * ids[r] + c).collect();
            ranks.sort_unstable_by(|a, b| b.cmp(a));
            monomials.push((ranks, entries.to_vec()));
        }
    });
    // eps^(sum of 2^rank): larger terms have the lexicographically smaller descending
    // rank list.
    monomials.sort();
    for (_, entries) in &monomials {
        let mut m = base;
        for &(r, c) in entries {
            m[r] = [0.0; 4];
            m[r][c] = 1.0;
        }
        let s = super::exact::det4_sign(&m);
        if !s.is_zero() {
            return s;
        }
    }
    Sign::Zero
}

/// Perturbed matrix entries (row, column) chosen by one monomial.
type Entries = Vec<(usize, usize)>;

/// Calls `f` with every partial matching of rows 0..4 to columns 0..3 (as entry lists).
fn collect_matchings(
    row: usize,
    used_cols: u8,
    pick: &mut Vec<(usize, usize)>,
    f: &mut impl FnMut(&[(usize, usize)]),
) {
    if row == 4 {
        f(pick);
        return;
    }
    collect_matchings(row + 1, used_cols, pick, f);
    for c in 0..3 {
        if used_cols & (1 << c) == 0 {
            pick.push((row, c));
            collect_matchings(row + 1, used_cols | (1 << c), pick, f);
            pick.pop();
        }
    }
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
    fn sos_orient3d_is_never_zero_and_antisymmetric() {
        let pts = [
            Point3::new(0.0, 0.0, 0.0),
            Point3::new(1.0, 0.0, 0.0),
            Point3::new(0.0, 1.0, 0.0),
            Point3::new(1.0, 1.0, 0.0),
            Point3::new(2.0, 2.0, 0.0),
            Point3::new(0.0, 0.0, 0.0),
        ];
        // Coplanar, collinear and duplicate quadruples alike.
        for q in [[0, 1, 2, 3], [0, 3, 4, 1], [0, 5, 1, 2], [0, 3, 4, 5]] {
            let s = orient3d(q.map(|i| &pts[i]), q);
            assert!(!s.is_zero(), "{q:?}");
            let sw = [q[1], q[0], q[2], q[3]];
            assert_eq!(orient3d(sw.map(|i| &pts[i]), sw), -s, "{q:?}");
            let sw = [q[0], q[1], q[3], q[2]];
            assert_eq!(orient3d(sw.map(|i| &pts[i]), sw), -s, "{q:?}");
        }
    }

    #[test]
    fn zero_area_cells_are_kept() {
        // d inside triangle abc with its lift exactly on the plane: a tie that the
        // steeper paraboloid resolves as a conflict, whatever the indices.
        let (a, b, c) = (wp(0.0, 0.0, 0.0), wp(4.0, 0.0, 0.0), wp(0.0, 4.0, 0.0));
        // Plane through the lifts is z = 4x + 4y; d = (1, 1) has x^2 + y^2 - w = 8 for w = -6.
        let d = wp(1.0, 1.0, -6.0);
        assert_eq!(super::super::power_test(&a, &b, &c, &d), Sign::Zero);
        for ids in [[0, 1, 2, 3], [3, 2, 1, 0], [1, 3, 0, 2]] {
            assert_eq!(power_test([&a, &b, &c, &d], ids), Sign::Positive);
        }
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
        // Between a and b the steeper paraboloid puts m below the chord: m stays a vertex,
        // whatever the indices.
        assert_eq!(
            power_test_collinear([&a, &b, &m], [1, 2, 0]),
            Sign::Positive
        );
        assert_eq!(
            power_test_collinear([&a, &b, &m], [0, 1, 2]),
            Sign::Positive
        );
        assert_eq!(
            power_test_collinear([&b, &a, &m], [1, 0, 2]),
            Sign::Positive
        );
        // Beyond b on its chord: above after perturbation.
        let far = wp(3.0, 0.0, 3.0);
        assert_eq!(super::super::power_test_collinear(&a, &b, &far), Sign::Zero);
        assert_eq!(
            power_test_collinear([&a, &b, &far], [0, 1, 2]),
            Sign::Negative
        );
    }
}
