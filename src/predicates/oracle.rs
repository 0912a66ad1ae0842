//! An independent exact evaluation on GMP rationals (cargo feature `gmp`).
//!
//! Slow and allocating; it shares no code with the filters or the integer fallback, so
//! tests use it as the reference for every predicate.

use super::{Point2, Point3, Sign, WeightedPoint};
use rug::Rational;

fn q(v: f64) -> Rational {
    Rational::from_f64(v).expect("oracle inputs are finite")
}

fn sign(v: &Rational) -> Sign {
    Sign::of_i32(v.cmp0() as i32)
}

fn det2(a: &Rational, b: &Rational, c: &Rational, d: &Rational) -> Rational {
    Rational::from(a * d) - Rational::from(b * c)
}

fn det3(m: [[Rational; 3]; 3]) -> Rational {
    let c0 = det2(&m[1][1], &m[1][2], &m[2][1], &m[2][2]);
    let c1 = det2(&m[1][0], &m[1][2], &m[2][0], &m[2][2]);
    let c2 = det2(&m[1][0], &m[1][1], &m[2][0], &m[2][1]);
    Rational::from(&m[0][0] * &c0) - Rational::from(&m[0][1] * &c1) + Rational::from(&m[0][2] * &c2)
}

/// Exact [`super::orient2d`].
pub fn orient2d(a: &Point2, b: &Point2, c: &Point2) -> Sign {
    let m = [
        [q(a.x), q(a.y), Rational::from(1)],
        [q(b.x), q(b.y), Rational::from(1)],
        [q(c.x), q(c.y), Rational::from(1)],
    ];
    sign(&det3(m))
}

/// Exact [`super::orient3d`]: the 4x4 determinant with a column of ones, negated to
/// follow Shewchuk's "positive when d is below" convention.
pub fn orient3d(a: &Point3, b: &Point3, c: &Point3, d: &Point3) -> Sign {
    let row = |p: &Point3| [q(p.x) - q(d.x), q(p.y) - q(d.y), q(p.z) - q(d.z)];
    sign(&det3([row(a), row(b), row(c)]))
}

/// Exact [`super::incircle`].
pub fn incircle(a: &Point2, b: &Point2, c: &Point2, d: &Point2) -> Sign {
    let w = |p: &Point2| WeightedPoint::new(p.x, p.y, 0.0);
    power_test(&w(a), &w(b), &w(c), &w(d))
}

/// Exact [`super::insphere`], through the lifted 5x5 determinant with a column of ones
/// expanded along the lifted column.
pub fn insphere(a: &Point3, b: &Point3, c: &Point3, d: &Point3, e: &Point3) -> Sign {
    let pts = [a, b, c, d, e];
    let lift = |p: &Point3| {
        let (x, y, z) = (q(p.x), q(p.y), q(p.z));
        Rational::from(&x * &x) + Rational::from(&y * &y) + Rational::from(&z * &z)
    };
    // Orientation of four points as the 3x3 determinant of differences to the last.
    let o3 = |p: [&Point3; 4]| {
        let row = |r: &Point3| [q(r.x) - q(p[3].x), q(r.y) - q(p[3].y), q(r.z) - q(p[3].z)];
        det3([row(p[0]), row(p[1]), row(p[2])])
    };
    // det [x y z lift 1] = sum_i (-1)^(i+4) lift_i * det [x y z 1]_(without i), where
    // det [x y z 1] of four rows equals -o3 (Shewchuk's orient3d is the negation).
    let mut total = Rational::new();
    for skip in 0..5 {
        let rest: Vec<&Point3> = (0..5).filter(|&i| i != skip).map(|i| pts[i]).collect();
        let minor = -o3([rest[0], rest[1], rest[2], rest[3]]);
        let term = Rational::from(&lift(pts[skip]) * &minor);
        if (skip + 4) % 2 == 0 {
            total += term;
        } else {
            total -= term;
        }
    }
    // det[x y z lift 1] is positive when e is outside the sphere of a, b, c, d with
    // det[x y z 1](a..d) > 0, i.e. orient3d(a, b, c, d) < 0. Shewchuk's insphere is
    // positive inside for orient3d(a, b, c, d) > 0: the same sign as this determinant.
    sign(&total)
}

/// Exact [`super::power_test`], through the 4x4 lifted determinant with a column of ones.
pub fn power_test(
    a: &WeightedPoint,
    b: &WeightedPoint,
    c: &WeightedPoint,
    d: &WeightedPoint,
) -> Sign {
    let z = |p: &WeightedPoint| {
        let (x, y) = (q(p.x), q(p.y));
        Rational::from(&x * &x) + Rational::from(&y * &y) - q(p.w)
    };
    let o = |p: &WeightedPoint, r: &WeightedPoint, s: &WeightedPoint| {
        det3([
            [q(p.x), q(p.y), Rational::from(1)],
            [q(r.x), q(r.y), Rational::from(1)],
            [q(s.x), q(s.y), Rational::from(1)],
        ])
    };
    // D = za O(bcd) - zb O(acd) + zc O(abd) - zd O(abc)
    let v = Rational::from(&z(a) * &o(b, c, d)) - Rational::from(&z(b) * &o(a, c, d))
        + Rational::from(&z(c) * &o(a, b, d))
        - Rational::from(&z(d) * &o(a, b, c));
    sign(&v)
}

/// Exact [`super::power_test_collinear`], from the lifted chord written out.
pub fn power_test_collinear(a: &WeightedPoint, b: &WeightedPoint, c: &WeightedPoint) -> Sign {
    let use_y = a.x == b.x;
    let t = |p: &WeightedPoint| q(if use_y { p.y } else { p.x });
    let z = |p: &WeightedPoint| {
        let (x, y) = (q(p.x), q(p.y));
        Rational::from(&x * &x) + Rational::from(&y * &y) - q(p.w)
    };
    let (ta, tb, tc) = (t(a), t(b), t(c));
    let (za, zb, zc) = (z(a), z(b), z(c));
    // Chord height at tc: za + (zb - za) (tc - ta) / (tb - ta); c conflicts when below.
    let chord = za.clone() + Rational::from(&(zb - &za) * &(tc - &ta)) / (tb - ta);
    sign(&(chord - zc))
}

fn pow(qx: &Rational, qy: &Rational, p: &WeightedPoint) -> Rational {
    let dx: Rational = qx - q(p.x);
    let dy: Rational = qy - q(p.y);
    Rational::from(&dx * &dx) + Rational::from(&dy * &dy) - q(p.w)
}

/// Exact [`super::power_compare`].
pub fn power_compare(x: &Point2, a: &WeightedPoint, b: &WeightedPoint) -> Sign {
    let (qx, qy) = (q(x.x), q(x.y));
    sign(&(pow(&qx, &qy, a) - pow(&qx, &qy, b)))
}

/// Where the segment `q0 q1` crosses the power bisector of `a` and `b`, as rationals.
fn crossing(
    q0: &Point2,
    q1: &Point2,
    a: &WeightedPoint,
    b: &WeightedPoint,
) -> (Rational, Rational) {
    let (x0, y0, x1, y1) = (q(q0.x), q(q0.y), q(q1.x), q(q1.y));
    let f0 = pow(&x0, &y0, a) - pow(&x0, &y0, b);
    let f1 = pow(&x1, &y1, a) - pow(&x1, &y1, b);
    let denom = Rational::from(&f0 - &f1);
    let t = f0 / denom;
    let x: Rational = &t * Rational::from(&x1 - &x0) + &x0;
    let y: Rational = &t * Rational::from(&y1 - &y0) + &y0;
    (x, y)
}

/// Exact [`super::power_compare_at_crossing`], by constructing the crossing point as a
/// rational.
pub fn power_compare_at_crossing(
    q0: &Point2,
    q1: &Point2,
    a: &WeightedPoint,
    b: &WeightedPoint,
    c: &WeightedPoint,
) -> Sign {
    let (x, y) = crossing(q0, q1, a, b);
    sign(&(pow(&x, &y, a) - pow(&x, &y, c)))
}

/// Exact [`super::orient_at_crossing`], by constructing the crossing point as a
/// rational.
pub fn orient_at_crossing(
    p0: &Point2,
    p1: &Point2,
    q0: &Point2,
    q1: &Point2,
    a: &WeightedPoint,
    b: &WeightedPoint,
) -> Sign {
    let (x, y) = crossing(q0, q1, a, b);
    let (ux, uy): (Rational, Rational) = (q(p1.x) - q(p0.x), q(p1.y) - q(p0.y));
    let (vx, vy): (Rational, Rational) = (x - q(p0.x), y - q(p0.y));
    sign(&(ux * vy - uy * vx))
}

/// Exact [`super::disc_separation`].
pub fn disc_separation(a: &Point2, ra: f64, b: &Point2, rb: f64) -> Sign {
    let dx = q(a.x) - q(b.x);
    let dy = q(a.y) - q(b.y);
    let r = q(ra) + q(rb);
    sign(&(Rational::from(&dx * &dx) + Rational::from(&dy * &dy) - Rational::from(&r * &r)))
}
