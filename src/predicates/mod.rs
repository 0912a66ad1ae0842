//! Exact geometric predicates: the only place where topology looks at coordinates.
//!
//! Every function here returns a [`Sign`] that is exact for all inputs in the published
//! [`domain`]. Three exactness levels exist side by side:
//!
//! - [`naive`]: plain float determinants. Fast and sometimes wrong; benchmarks and the
//!   stress comparison only.
//! - the functions of this module (the default): a float filter with a derived error
//!   bound, then an exact integer fallback ([`bigint`]) that never allocates. The
//!   classical predicates wrap `robust` (Shewchuk's adaptive predicates) inside the
//!   magnitude band where those are exact, and use the integer fallback outside it.
//! - [`oracle`] (cargo feature `gmp`): an independent evaluation on GMP rationals, the
//!   reference in tests.
//!
//! Catalogue:
//! - [`orient2d`], [`orient3d`], [`incircle`], [`insphere`]: the classical predicates;
//! - [`power_test`]: the in-power-circle test of regular triangulations;
//! - [`power_test_collinear`]: its restriction to three collinear weighted points;
//! - [`disc_separation`]: whether two discs overlap; [`disc_separation_shifted`]: a disc
//!   and a periodic image of another;
//! - [`power_compare`], [`power_compare_at_crossing`]: which site is nearer in power
//!   distance at an input point, or where a segment crosses a power bisector;
//! - [`perturbed`]: the symbolic perturbation that makes the power tests never zero;
//! - [`domain`]: input bounds, validators and the [`InputError`] type;
//! - [`on_exact_float_grid`]: inputs on which the naive kernel is already exact;
//! - [`filter`]: the float filters alone, for measuring how often they decide.

mod bigint;
pub mod domain;
mod exact;
pub mod filter;
pub(crate) mod kernel;
pub mod naive;
#[cfg(feature = "gmp")]
pub mod oracle;
pub mod perturbed;
mod sign;

pub(crate) use bigint::decompose;
pub use domain::{Field, InputError};
pub use sign::Sign;

/// A point of the plane.
#[derive(Clone, Copy, Debug, PartialEq, Default)]
pub struct Point2 {
    pub x: f64,
    pub y: f64,
}

impl Point2 {
    pub const fn new(x: f64, y: f64) -> Self {
        Point2 { x, y }
    }
}

/// A point of space.
#[derive(Clone, Copy, Debug, PartialEq, Default)]
pub struct Point3 {
    pub x: f64,
    pub y: f64,
    pub z: f64,
}

impl Point3 {
    pub const fn new(x: f64, y: f64, z: f64) -> Self {
        Point3 { x, y, z }
    }
}

/// A weighted point of the plane: a circle of squared radius `w` centred at `(x, y)`.
/// Its power distance to `p` is `|p - (x, y)|^2 - w`; its lift is `(x, y, x^2 + y^2 - w)`.
#[derive(Clone, Copy, Debug, PartialEq, Default)]
pub struct WeightedPoint {
    pub x: f64,
    pub y: f64,
    pub w: f64,
}

impl WeightedPoint {
    pub const fn new(x: f64, y: f64, w: f64) -> Self {
        WeightedPoint { x, y, w }
    }

    pub const fn position(&self) -> Point2 {
        Point2 {
            x: self.x,
            y: self.y,
        }
    }
}

/// Exponents of the band where `robust` is exact: with every nonzero magnitude in
/// `[2^-140, 2^140]`, all of Shewchuk's products (degree at most 5, lowest bit at least
/// `2^(5 * (-140 - 52))`) stay normal and far from overflow. Weights have twice the degree.
const BAND_EXP: i32 = 140;

#[inline]
fn in_band(v: f64, degree: i32) -> bool {
    let biased = ((v.to_bits() >> 52) & 0x7ff) as i32;
    // Zero has biased exponent 0 and is always fine.
    v == 0.0 || (biased - 1023).abs() <= BAND_EXP * degree
}

#[inline]
fn all_in_band(coords: &[f64]) -> bool {
    coords.iter().all(|&v| in_band(v, 1))
}

#[inline]
fn rc(p: &Point2) -> robust::Coord<f64> {
    robust::Coord { x: p.x, y: p.y }
}

#[inline]
fn rc3(p: &Point3) -> robust::Coord3D<f64> {
    robust::Coord3D {
        x: p.x,
        y: p.y,
        z: p.z,
    }
}

/// Orientation of the triangle `a, b, c`: `Positive` when counterclockwise (`c` left of
/// the directed line `a -> b`), `Negative` when clockwise, `Zero` when collinear.
#[inline]
pub fn orient2d(a: &Point2, b: &Point2, c: &Point2) -> Sign {
    match filter::orient2d(a, b, c) {
        Some(s) => s,
        None => orient2d_fallback(a, b, c),
    }
}

/// The rare exact part of [`orient2d`], out of line so the filter inlines into walks.
#[cold]
#[inline(never)]
fn orient2d_fallback(a: &Point2, b: &Point2, c: &Point2) -> Sign {
    // Near-collinear or collinear: the exact integer path is cheap for grid-like values
    // and handles everything outside robust's band.
    if !all_in_band(&[a.x, a.y, b.x, b.y, c.x, c.y]) || exact::orient2d_is_small(a, b, c) {
        return exact::orient2d(a, b, c);
    }
    if all_in_band(&[a.x, a.y, b.x, b.y, c.x, c.y]) {
        Sign::of(robust::orient2d(rc(a), rc(b), rc(c)))
    } else {
        exact::orient2d(a, b, c)
    }
}

/// Orientation of `d` against the plane through `a, b, c`: `Positive` when `d` lies below
/// it, where "below" means `a, b, c` appear counterclockwise seen from above (Shewchuk's
/// convention); `Zero` when coplanar.
pub fn orient3d(a: &Point3, b: &Point3, c: &Point3, d: &Point3) -> Sign {
    if all_in_band(&[a.x, a.y, a.z, b.x, b.y, b.z, c.x, c.y, c.z, d.x, d.y, d.z]) {
        Sign::of(robust::orient3d(rc3(a), rc3(b), rc3(c), rc3(d)))
    } else {
        exact::orient3d(a, b, c, d)
    }
}

/// `Positive` when `d` lies inside the circle through the counterclockwise `a, b, c`,
/// `Negative` outside, `Zero` on it. For clockwise `a, b, c` the sign is reversed.
pub fn incircle(a: &Point2, b: &Point2, c: &Point2, d: &Point2) -> Sign {
    if all_in_band(&[a.x, a.y, b.x, b.y, c.x, c.y, d.x, d.y]) {
        Sign::of(robust::incircle(rc(a), rc(b), rc(c), rc(d)))
    } else {
        let w = |p: &Point2| WeightedPoint::new(p.x, p.y, 0.0);
        exact::power_test(&w(a), &w(b), &w(c), &w(d))
    }
}

/// `Positive` when `e` lies inside the sphere through `a, b, c, d`, which must be
/// positively oriented (`orient3d(a, b, c, d) == Positive`); `Zero` when cospherical.
pub fn insphere(a: &Point3, b: &Point3, c: &Point3, d: &Point3, e: &Point3) -> Sign {
    if all_in_band(&[
        a.x, a.y, a.z, b.x, b.y, b.z, c.x, c.y, c.z, d.x, d.y, d.z, e.x, e.y, e.z,
    ]) {
        Sign::of(robust::insphere(rc3(a), rc3(b), rc3(c), rc3(d), rc3(e)))
    } else {
        exact::insphere(a, b, c, d, e)
    }
}

/// The power test of regular triangulations, the weighted `incircle`.
///
/// It is the sign of
/// ```text
/// | ax-dx  ay-dy  (ax-dx)^2 + (ay-dy)^2 - (wa-wd) |
/// | bx-dx  by-dy  (bx-dx)^2 + (by-dy)^2 - (wb-wd) |
/// | cx-dx  cy-dy  (cx-dx)^2 + (cy-dy)^2 - (wc-wd) |
/// ```
/// which equals the orientation of the lifted points `(x, y, x^2 + y^2 - w)`. For
/// counterclockwise `a, b, c` it is `Positive` when the lift of `d` lies strictly below
/// the plane through the lifts of `a, b, c` (`d` is in conflict: the triangle is not
/// regular once `d` is added), `Negative` above, `Zero` on it. With zero weights it is
/// [`incircle`]. The determinant is evaluated from `x, y, w` directly, never from a
/// rounded lifted coordinate.
#[inline]
pub fn power_test(
    a: &WeightedPoint,
    b: &WeightedPoint,
    c: &WeightedPoint,
    d: &WeightedPoint,
) -> Sign {
    match filter::power_test(a, b, c, d) {
        Some(s) => s,
        None => exact::power_test(a, b, c, d),
    }
}

/// Whether a weighted point lies on the small integer grid where plain float
/// `orient2d` and power determinants are exact: integer coordinates of magnitude at most
/// 2^11 and integer weights of magnitude at most 2^22. Every intermediate of those
/// determinants is then an integer below 2^53 (differences below 2^12, lifts below 2^26,
/// minors below 2^25, products below 2^51, sums of three below 2^53), so no rounding
/// happens and the [`naive`] kernel is exact. Structures check this once for all their
/// inputs and then skip the filters.
pub fn on_exact_float_grid(p: &WeightedPoint) -> bool {
    let int = |v: f64, max: f64| v.abs() <= max && v == v.trunc();
    int(p.x, 2048.0) && int(p.y, 2048.0) && int(p.w, 4_194_304.0)
}

/// Which of two weighted points is nearer to `q` in power distance: the sign of
/// `pow_a(q) - pow_b(q)` with `pow_p(q) = |q - p|^2 - w_p`. `Negative` when `a` is nearer,
/// `Zero` on their power bisector.
#[inline]
pub fn power_compare(q: &Point2, a: &WeightedPoint, b: &WeightedPoint) -> Sign {
    filter::power_compare(q, a, b).unwrap_or_else(|| exact::power_compare(q, a, b))
}

/// `(pow_a(q) - pow_b(q)) * 2^scale` evaluated exactly, then rounded once: a
/// construction for when the float evaluation cancels (sites far from `q`, or `q` near
/// their bisector).
pub(crate) fn power_difference_rounded_scaled(
    q: &Point2,
    a: &WeightedPoint,
    b: &WeightedPoint,
    scale: i32,
) -> f64 {
    exact::power_difference_rounded_scaled(q, a, b, scale)
}

/// [`power_compare`] of `a` and `c` at the point where the segment `q0 q1` crosses the
/// power bisector of `a` and `b`, decided on the input values (the crossing point is
/// never rounded). The segment must cross that bisector: `power_compare` of `a` and `b`
/// must not have the same nonzero sign at both ends, nor be zero at both.
pub fn power_compare_at_crossing(
    q0: &Point2,
    q1: &Point2,
    a: &WeightedPoint,
    b: &WeightedPoint,
    c: &WeightedPoint,
) -> Sign {
    filter::power_compare_at_crossing(q0, q1, a, b, c)
        .unwrap_or_else(|| exact::power_compare_at_crossing(q0, q1, a, b, c))
}

/// [`orient2d`] of `p0, p1` and the point where the segment `q0 q1` crosses the power
/// bisector of `a` and `b`, decided on the input values (the crossing point is never
/// rounded). The segment must cross that bisector, as for
/// [`power_compare_at_crossing`]. The restricted diagram orders crossings along a
/// bisector with it.
pub fn orient_at_crossing(
    p0: &Point2,
    p1: &Point2,
    q0: &Point2,
    q1: &Point2,
    a: &WeightedPoint,
    b: &WeightedPoint,
) -> Sign {
    filter::orient_at_crossing(p0, p1, q0, q1, a, b)
        .unwrap_or_else(|| exact::orient_at_crossing(p0, p1, q0, q1, a, b))
}

/// Whether two discs overlap: the sign of `|a - b|^2 - (ra + rb)^2`, exactly. `Negative`
/// means they overlap, `Zero` that they touch, `Positive` that they are apart.
pub fn disc_separation(a: &Point2, ra: f64, b: &Point2, rb: f64) -> Sign {
    let (dx, dy, r) = (a.x - b.x, a.y - b.y, ra + rb);
    let (d2, r2) = (dx * dx + dy * dy, r * r);
    // The difference carries at most five roundings per term (gamma_5 < 6u), and
    // magnitudes above 1e-290 make any underflow loss negligible.
    let bound = 6.0 * f64::EPSILON * 0.5 * (d2 + r2);
    let f = d2 - r2;
    if bound.is_finite() && d2 + r2 > 1e-290 {
        if f > bound {
            return Sign::Positive;
        }
        if -f > bound {
            return Sign::Negative;
        }
    }
    exact::disc_separation(a, ra, b, rb)
}

/// [`disc_separation`] of `a` and the image of `b` moved by `shift` (a periodic image):
/// the sign of `|a - (b + shift)|^2 - (ra + rb)^2`, exactly, with `b + shift` never
/// rounded. `Negative` means the disc at `a` overlaps that image.
pub fn disc_separation_shifted(a: &Point2, ra: f64, b: &Point2, rb: f64, shift: &Point2) -> Sign {
    if shift.x == 0.0 && shift.y == 0.0 {
        return disc_separation(a, ra, b, rb);
    }
    let (dx, dy, r) = (a.x - b.x - shift.x, a.y - b.y - shift.y, ra + rb);
    let (d2, r2) = (dx * dx + dy * dy, r * r);
    // Each difference takes two roundings, off by at most 2.01 u (|a| + |b| + |shift|)
    // per axis, so its square is off by at most 4.1 u m^2 + O(u^2) (m that sum); the
    // squares and sums add at most five roundings (6 u (d2 + r2), as in
    // `disc_separation`). The bound below is twice that.
    let (mx, my) = (
        a.x.abs() + b.x.abs() + shift.x.abs(),
        a.y.abs() + b.y.abs() + shift.y.abs(),
    );
    let bound = 8.0 * f64::EPSILON * (mx * mx + my * my + d2 + r2);
    let f = d2 - r2;
    if bound.is_finite() && d2 + r2 > 1e-290 {
        if f > bound {
            return Sign::Positive;
        }
        if -f > bound {
            return Sign::Negative;
        }
    }
    exact::disc_separation_shifted(a, ra, b, rb, shift)
}

/// Whether the power centre of the non-collinear `a, b, c` (the point with equal power
/// distance to all three) lies inside the polygon with the given rings (outer
/// counterclockwise, holes clockwise), decided exactly without rounding the centre. The
/// centre must not lie on a ring.
pub fn power_center_in_rings(
    rings: &[&[Point2]],
    a: &WeightedPoint,
    b: &WeightedPoint,
    c: &WeightedPoint,
) -> bool {
    rings
        .iter()
        .map(|r| exact::winding_of_power_center(r, a, b, c))
        .sum::<i32>()
        != 0
}

/// The power test restricted to a line: for collinear `a, b, c` with `a` and `b` at
/// different positions, `Positive` when the lift of `c` lies strictly below the line
/// through the lifts of `a` and `b` (`c` conflicts with the edge `ab`), `Negative` above,
/// `Zero` on it. Where `c` lies along the line (between `a` and `b` or not) does not
/// matter. The result is meaningless for non-collinear inputs.
pub fn power_test_collinear(a: &WeightedPoint, b: &WeightedPoint, c: &WeightedPoint) -> Sign {
    let use_y = a.x == b.x;
    let (ta, tb) = if use_y { (a.y, b.y) } else { (a.x, b.x) };
    let direction = if tb > ta {
        Sign::Positive
    } else {
        Sign::Negative
    };
    -exact::lifted_line_orient(a, b, c, use_y).times(direction)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn exact_fallback_agrees_with_robust_in_band() {
        use rand::{Rng, SeedableRng};
        let mut rng = rand_pcg::Pcg64::seed_from_u64(7);
        for _ in 0..2000 {
            let mut p3 = || Point3::new(rng.gen(), rng.gen(), rng.gen());
            let (a, b, c, d, e) = (p3(), p3(), p3(), p3(), p3());
            let o = Sign::of(robust::orient3d(rc3(&a), rc3(&b), rc3(&c), rc3(&d)));
            assert_eq!(exact::orient3d(&a, &b, &c, &d), o);
            let s = Sign::of(robust::insphere(
                rc3(&a),
                rc3(&b),
                rc3(&c),
                rc3(&d),
                rc3(&e),
            ));
            assert_eq!(exact::insphere(&a, &b, &c, &d, &e), s);
            let p2 = |p: Point3| Point2::new(p.x, p.y);
            let (a2, b2, c2, d2) = (p2(a), p2(b), p2(c), p2(d));
            let o2 = Sign::of(robust::orient2d(rc(&a2), rc(&b2), rc(&c2)));
            assert_eq!(exact::orient2d(&a2, &b2, &c2), o2);
            let ic = Sign::of(robust::incircle(rc(&a2), rc(&b2), rc(&c2), rc(&d2)));
            let w = |p: Point2| WeightedPoint::new(p.x, p.y, 0.0);
            assert_eq!(exact::power_test(&w(a2), &w(b2), &w(c2), &w(d2)), ic);
        }
    }

    #[test]
    fn power_test_sign_convention() {
        let a = WeightedPoint::new(0.0, 0.0, 0.0);
        let b = WeightedPoint::new(1.0, 0.0, 0.0);
        let c = WeightedPoint::new(0.0, 1.0, 0.0);
        // Inside the circumcircle: conflict.
        assert_eq!(
            power_test(&a, &b, &c, &WeightedPoint::new(0.5, 0.5, 0.0)),
            Sign::Positive
        );
        // Cocircular.
        assert_eq!(
            power_test(&a, &b, &c, &WeightedPoint::new(1.0, 1.0, 0.0)),
            Sign::Zero
        );
        // Cocircular but heavier: conflict; lighter: none.
        assert_eq!(
            power_test(&a, &b, &c, &WeightedPoint::new(1.0, 1.0, 0.1)),
            Sign::Positive
        );
        assert_eq!(
            power_test(&a, &b, &c, &WeightedPoint::new(1.0, 1.0, -0.1)),
            Sign::Negative
        );
    }

    #[test]
    fn collinear_power_test_ignores_order_along_the_line() {
        let a = WeightedPoint::new(0.0, 0.0, 0.0);
        let b = WeightedPoint::new(2.0, 0.0, 0.0);
        // Midpoint of equal-weight circles: lift 1 below chord at height 2.
        let m = WeightedPoint::new(1.0, 0.0, 0.0);
        assert_eq!(power_test_collinear(&a, &b, &m), Sign::Positive);
        assert_eq!(power_test_collinear(&b, &a, &m), Sign::Positive);
        // Beyond b, unweighted: above the chord.
        let far = WeightedPoint::new(3.0, 0.0, 0.0);
        assert_eq!(power_test_collinear(&a, &b, &far), Sign::Negative);
        // Beyond b, very heavy: below.
        let heavy = WeightedPoint::new(3.0, 0.0, 100.0);
        assert_eq!(power_test_collinear(&a, &b, &heavy), Sign::Positive);
        // Vertical line uses y.
        let va = WeightedPoint::new(5.0, 0.0, 0.0);
        let vb = WeightedPoint::new(5.0, 2.0, 0.0);
        let vm = WeightedPoint::new(5.0, 1.0, 1.0);
        assert_eq!(power_test_collinear(&va, &vb, &vm), Sign::Positive);
        assert_eq!(
            power_test_collinear(&va, &vb, &WeightedPoint::new(5.0, 1.0, -1.0)),
            Sign::Zero
        );
    }
}
