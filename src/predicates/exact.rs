//! The exact fallback: every predicate as an integer determinant.
//!
//! All inputs of one call are scaled by a common power of two ([`common_shift`]) so they
//! become integers; the determinant is then evaluated exactly in [`BigInt`]. Scaling by
//! `2^s` (coordinates) and `2^(2s)` (weights) multiplies each determinant by a positive
//! power of two, so the sign is unchanged.

use super::bigint::{common_shift, decompose, BigInt};
use super::{Point2, Point3, Sign, WeightedPoint};

fn int(v: f64, shift: i32) -> BigInt {
    BigInt::from_f64_scaled(v, shift)
}

/// `v * 2^shift` as an `i64` when it is an integer of magnitude below `2^bits`.
#[inline]
fn small(v: f64, shift: i32, bits: i32) -> Option<i64> {
    if v == 0.0 {
        return Some(0);
    }
    let (m, e) = decompose(v);
    let e = e + shift;
    // m is odd and below 2^53, so the value has 64 - lz(m) + e bits.
    let width = 64 - m.leading_zeros() as i32 + e;
    if e < 0 || width > bits {
        return None;
    }
    let mag = (m << e) as i64;
    Some(if v < 0.0 { -mag } else { mag })
}

/// The power determinant in `i128` when every scaled coordinate is below 2^28 and every
/// scaled weight below 2^56: differences stay below 2^29, lifts below 2^60, minors below
/// 2^59, products below 2^119 and the sum of three below 2^121. This covers integer and
/// coarse dyadic grids, where ties (and so exact evaluations) are most frequent.
fn power_test_small(p: [&WeightedPoint; 4], s: i32) -> Option<Sign> {
    let mut q = [[0i64; 3]; 4];
    for (row, pt) in q.iter_mut().zip(p) {
        *row = [
            small(pt.x, s, 28)?,
            small(pt.y, s, 28)?,
            small(pt.w, 2 * s, 56)?,
        ];
    }
    let d = q[3];
    let row = |r: [i64; 3]| {
        let (x, y) = ((r[0] - d[0]) as i128, (r[1] - d[1]) as i128);
        [x, y, x * x + y * y - (r[2] - d[2]) as i128]
    };
    let (a, b, c) = (row(q[0]), row(q[1]), row(q[2]));
    let det = a[2] * (b[0] * c[1] - c[0] * b[1])
        + b[2] * (c[0] * a[1] - a[0] * c[1])
        + c[2] * (a[0] * b[1] - b[0] * a[1]);
    Some(Sign::of_i32(det.signum() as i32))
}

/// Whether [`orient2d`] would take its `i128` path (all scaled coordinates below 2^60).
pub(crate) fn orient2d_is_small(a: &Point2, b: &Point2, c: &Point2) -> bool {
    let s = common_shift(&[a.x, a.y, b.x, b.y, c.x, c.y], &[]);
    [a.x, a.y, b.x, b.y, c.x, c.y]
        .iter()
        .all(|&v| small(v, s, 60).is_some())
}

/// `orient2d` in `i128` when every scaled coordinate is below 2^60.
fn orient2d_small(p: [&Point2; 3], s: i32) -> Option<Sign> {
    let mut q = [[0i128; 2]; 3];
    for (row, pt) in q.iter_mut().zip(p) {
        *row = [small(pt.x, s, 60)? as i128, small(pt.y, s, 60)? as i128];
    }
    let det = (q[0][0] - q[2][0]) * (q[1][1] - q[2][1]) - (q[0][1] - q[2][1]) * (q[1][0] - q[2][0]);
    Some(Sign::of_i32(det.signum() as i32))
}

/// `a*d - b*c`.
fn det2(a: &BigInt, b: &BigInt, c: &BigInt, d: &BigInt) -> BigInt {
    a.mul(d).sub(&b.mul(c))
}

/// Determinant of a 3x3 matrix given by rows.
fn det3(m: &[[BigInt; 3]; 3]) -> BigInt {
    let c0 = det2(&m[1][1], &m[1][2], &m[2][1], &m[2][2]);
    let c1 = det2(&m[1][0], &m[1][2], &m[2][0], &m[2][2]);
    let c2 = det2(&m[1][0], &m[1][1], &m[2][0], &m[2][1]);
    m[0][0]
        .mul(&c0)
        .sub(&m[0][1].mul(&c1))
        .add(&m[0][2].mul(&c2))
}

/// Determinant of a 4x4 matrix given by rows, by cofactors along the last column.
fn det4(m: &[[BigInt; 4]; 4]) -> BigInt {
    let mut total = BigInt::ZERO;
    for skip in 0..4 {
        let mut minor = [[BigInt::ZERO; 3]; 3];
        let mut r = 0;
        for (i, row) in m.iter().enumerate() {
            if i == skip {
                continue;
            }
            minor[r] = [row[0], row[1], row[2]];
            r += 1;
        }
        let term = m[skip][3].mul(&det3(&minor));
        // Cofactor sign (-1)^(skip + 3).
        total = if (skip + 3) % 2 == 0 {
            total.add(&term)
        } else {
            total.sub(&term)
        };
    }
    total
}

fn sign(v: &BigInt) -> Sign {
    Sign::of_i32(v.signum())
}

#[cold]
#[inline(never)]
pub(crate) fn orient2d(a: &Point2, b: &Point2, c: &Point2) -> Sign {
    let s = common_shift(&[a.x, a.y, b.x, b.y, c.x, c.y], &[]);
    if let Some(sign) = orient2d_small([a, b, c], s) {
        return sign;
    }
    let (cx, cy) = (int(c.x, s), int(c.y, s));
    let acx = int(a.x, s).sub(&cx);
    let acy = int(a.y, s).sub(&cy);
    let bcx = int(b.x, s).sub(&cx);
    let bcy = int(b.y, s).sub(&cy);
    sign(&det2(&acx, &acy, &bcx, &bcy))
}

#[cold]
#[inline(never)]
pub(crate) fn orient3d(a: &Point3, b: &Point3, c: &Point3, d: &Point3) -> Sign {
    let s = common_shift(
        &[a.x, a.y, a.z, b.x, b.y, b.z, c.x, c.y, c.z, d.x, d.y, d.z],
        &[],
    );
    let row = |p: &Point3| {
        [
            int(p.x, s).sub(&int(d.x, s)),
            int(p.y, s).sub(&int(d.y, s)),
            int(p.z, s).sub(&int(d.z, s)),
        ]
    };
    sign(&det3(&[row(a), row(b), row(c)]))
}

#[cold]
#[inline(never)]
pub(crate) fn insphere(a: &Point3, b: &Point3, c: &Point3, d: &Point3, e: &Point3) -> Sign {
    let s = common_shift(
        &[
            a.x, a.y, a.z, b.x, b.y, b.z, c.x, c.y, c.z, d.x, d.y, d.z, e.x, e.y, e.z,
        ],
        &[],
    );
    let row = |p: &Point3| {
        let x = int(p.x, s).sub(&int(e.x, s));
        let y = int(p.y, s).sub(&int(e.y, s));
        let z = int(p.z, s).sub(&int(e.z, s));
        let lift = x.mul(&x).add(&y.mul(&y)).add(&z.mul(&z));
        [x, y, z, lift]
    };
    // With rows (p - e, |p - e|^2) this determinant is positive when e is inside the
    // sphere of a, b, c, d oriented positively in Shewchuk's sense, as `robust` returns.
    sign(&det4(&[row(a), row(b), row(c), row(d)]))
}

/// The power determinant of [`super::power_test`], exactly.
#[cold]
#[inline(never)]
pub(crate) fn power_test(
    a: &WeightedPoint,
    b: &WeightedPoint,
    c: &WeightedPoint,
    d: &WeightedPoint,
) -> Sign {
    let s = common_shift(
        &[a.x, a.y, b.x, b.y, c.x, c.y, d.x, d.y],
        &[a.w, b.w, c.w, d.w],
    );
    if let Some(sign) = power_test_small([a, b, c, d], s) {
        return sign;
    }
    let (dx, dy, dw) = (int(d.x, s), int(d.y, s), int(d.w, 2 * s));
    let row = |p: &WeightedPoint| {
        let x = int(p.x, s).sub(&dx);
        let y = int(p.y, s).sub(&dy);
        let lift = x.mul(&x).add(&y.mul(&y)).sub(&int(p.w, 2 * s).sub(&dw));
        [x, y, lift]
    };
    sign(&det3(&[row(a), row(b), row(c)]))
}

/// `orient2d` of the lifted points `(t, x^2 + y^2 - w)` along a line, where `t` is `x`
/// (`use_y == false`) or `y`. Returns the sign of the orientation.
#[cold]
#[inline(never)]
pub(crate) fn lifted_line_orient(
    a: &WeightedPoint,
    b: &WeightedPoint,
    c: &WeightedPoint,
    use_y: bool,
) -> Sign {
    let s = common_shift(&[a.x, a.y, b.x, b.y, c.x, c.y], &[a.w, b.w, c.w]);
    let lift = |p: &WeightedPoint| {
        let x = int(p.x, s);
        let y = int(p.y, s);
        x.mul(&x).add(&y.mul(&y)).sub(&int(p.w, 2 * s))
    };
    let t = |p: &WeightedPoint| int(if use_y { p.y } else { p.x }, s);
    let (ta, tb, tc) = (t(a), t(b), t(c));
    let (za, zb, zc) = (lift(a), lift(b), lift(c));
    // (tb - ta)(zc - za) - (zb - za)(tc - ta)
    let v = det2(&tb.sub(&ta), &zb.sub(&za), &tc.sub(&ta), &zc.sub(&za));
    sign(&v)
}

/// Sign of the determinant of a 4x4 matrix of floats, exactly (all entries are scaled
/// by one power of two, which multiplies the determinant by a positive factor).
#[cold]
#[inline(never)]
pub(crate) fn det4_sign(m: &[[f64; 4]; 4]) -> Sign {
    let flat: Vec<f64> = m.iter().flatten().copied().collect();
    let s = common_shift(&flat, &[]);
    let rows = m.map(|r| r.map(|v| int(v, s)));
    sign(&det4(&rows))
}

/// `pow_a(q) - pow_b(q)` for scaled integer inputs `(x, y)`, `(x, y, w)`.
fn power_difference(q: &[BigInt; 2], a: &[BigInt; 3], b: &[BigInt; 3]) -> BigInt {
    let pow = |p: &[BigInt; 3]| {
        let dx = q[0].sub(&p[0]);
        let dy = q[1].sub(&p[1]);
        dx.mul(&dx).add(&dy.mul(&dy)).sub(&p[2])
    };
    pow(a).sub(&pow(b))
}

fn scaled_sites<const N: usize>(
    qs: &[&Point2],
    sites: [&WeightedPoint; N],
) -> (Vec<[BigInt; 2]>, [[BigInt; 3]; N]) {
    let mut coords = Vec::with_capacity(2 * (qs.len() + N));
    for q in qs {
        coords.extend([q.x, q.y]);
    }
    for p in sites {
        coords.extend([p.x, p.y]);
    }
    let weights: Vec<f64> = sites.iter().map(|p| p.w).collect();
    let s = common_shift(&coords, &weights);
    let q = qs.iter().map(|q| [int(q.x, s), int(q.y, s)]).collect();
    let p = sites.map(|p| [int(p.x, s), int(p.y, s), int(p.w, 2 * s)]);
    (q, p)
}

/// `pow_a(q) - pow_b(q)`, evaluated exactly and then rounded (a construction).
#[cfg(test)]
pub(crate) fn power_difference_rounded(q: &Point2, a: &WeightedPoint, b: &WeightedPoint) -> f64 {
    power_difference_rounded_scaled(q, a, b, 0)
}

/// `(pow_a(q) - pow_b(q)) * 2^scale`, evaluated exactly and then rounded once, so a tiny
/// or huge difference can be brought into the normal range without a second rounding.
#[cold]
#[inline(never)]
pub(crate) fn power_difference_rounded_scaled(
    q: &Point2,
    a: &WeightedPoint,
    b: &WeightedPoint,
    scale: i32,
) -> f64 {
    let s = common_shift(&[q.x, q.y, a.x, a.y, b.x, b.y], &[a.w, b.w]);
    let qi = [int(q.x, s), int(q.y, s)];
    let site = |p: &WeightedPoint| [int(p.x, s), int(p.y, s), int(p.w, 2 * s)];
    // Powers scale by 2^(2s).
    power_difference(&qi, &site(a), &site(b)).approx_f64_scaled(2 * s - scale)
}

/// Sign of `pow_a(q) - pow_b(q)`.
#[cold]
#[inline(never)]
pub(crate) fn power_compare(q: &Point2, a: &WeightedPoint, b: &WeightedPoint) -> Sign {
    let (q, [a, b]) = scaled_sites(&[q], [a, b]);
    sign(&power_difference(&q[0], &a, &b))
}

/// Sign of `pow_a(x) - pow_c(x)` at the point `x` where the segment `q0 q1` crosses the
/// power bisector of `a` and `b` (which it must cross: `pow_a - pow_b` differs in sign at
/// its ends, or vanishes at one end only).
#[cold]
#[inline(never)]
pub(crate) fn power_compare_at_crossing(
    q0: &Point2,
    q1: &Point2,
    a: &WeightedPoint,
    b: &WeightedPoint,
    c: &WeightedPoint,
) -> Sign {
    let (q, [a, b, c]) = scaled_sites(&[q0, q1], [a, b, c]);
    let (fab0, fab1) = (
        power_difference(&q[0], &a, &b),
        power_difference(&q[1], &a, &b),
    );
    let (fac0, fac1) = (
        power_difference(&q[0], &a, &c),
        power_difference(&q[1], &a, &c),
    );
    // x = q0 + t (q1 - q0) with t = fab0 / (fab0 - fab1); fac is affine along the segment:
    // fac(x) (fab0 - fab1) = fac0 (fab0 - fab1) + fab0 (fac1 - fac0).
    let denom = fab0.sub(&fab1);
    let num = fac0.mul(&denom).add(&fab0.mul(&fac1.sub(&fac0)));
    sign(&num).times(sign(&denom))
}

/// Sign of `orient2d(p0, p1, x)` at the point `x` where the segment `q0 q1` crosses the
/// power bisector of `a` and `b` (which it must cross, as in
/// [`power_compare_at_crossing`]).
#[cold]
#[inline(never)]
pub(crate) fn orient_at_crossing(
    p0: &Point2,
    p1: &Point2,
    q0: &Point2,
    q1: &Point2,
    a: &WeightedPoint,
    b: &WeightedPoint,
) -> Sign {
    let (q, [a, b]) = scaled_sites(&[p0, p1, q0, q1], [a, b]);
    let (f0, f1) = (
        power_difference(&q[2], &a, &b),
        power_difference(&q[3], &a, &b),
    );
    let (ux, uy) = (q[1][0].sub(&q[0][0]), q[1][1].sub(&q[0][1]));
    let orient = |r: &[BigInt; 2]| det2(&ux, &uy, &r[0].sub(&q[0][0]), &r[1].sub(&q[0][1]));
    let (o0, o1) = (orient(&q[2]), orient(&q[3]));
    // orient is affine along the segment, like fac in `power_compare_at_crossing`:
    // orient(x) (f0 - f1) = f0 o1 - f1 o0.
    let num = f0.mul(&o1).sub(&f1.mul(&o0));
    sign(&num).times(sign(&f0.sub(&f1)))
}

/// The power centre of `a, b, c` as `a + (ux, uy) / d` in scaled integers, plus the
/// shift used, for exact tests of where it lies.
struct ExactCenter {
    ax: BigInt,
    ay: BigInt,
    ux: BigInt,
    uy: BigInt,
    d: BigInt,
}

fn exact_center(a: &WeightedPoint, b: &WeightedPoint, c: &WeightedPoint, s: i32) -> ExactCenter {
    let (ax, ay, aw) = (int(a.x, s), int(a.y, s), int(a.w, 2 * s));
    let (bx, by) = (int(b.x, s).sub(&ax), int(b.y, s).sub(&ay));
    let (cx, cy) = (int(c.x, s).sub(&ax), int(c.y, s).sub(&ay));
    let rb = bx.mul(&bx).add(&by.mul(&by)).sub(&int(b.w, 2 * s).sub(&aw));
    let rc = cx.mul(&cx).add(&cy.mul(&cy)).sub(&int(c.w, 2 * s).sub(&aw));
    let two = BigInt::from_f64_scaled(2.0, 0);
    let d = two.mul(&det2(&bx, &by, &cx, &cy));
    ExactCenter {
        ux: det2(&rb, &by, &rc, &cy),
        uy: det2(&bx, &rb, &cx, &rc),
        ax,
        ay,
        d,
    }
}

/// Winding number of `ring` around the power centre of `a, b, c` (non-collinear), with
/// exact tests; the centre must not lie on the ring.
#[cold]
#[inline(never)]
pub(crate) fn winding_of_power_center(
    ring: &[Point2],
    a: &WeightedPoint,
    b: &WeightedPoint,
    c: &WeightedPoint,
) -> i32 {
    let mut coords: Vec<f64> = vec![a.x, a.y, b.x, b.y, c.x, c.y];
    coords.extend(ring.iter().flat_map(|q| [q.x, q.y]));
    let s = common_shift(&coords, &[a.w, b.w, c.w]);
    let e = exact_center(a, b, c, s);
    let ds = e.d.signum();
    // sign(C.y - q.y) = sign((ay - qy) d + uy) * sign(d)
    let above = |q: &Point2| {
        let v = e.ay.sub(&int(q.y, s)).mul(&e.d).add(&e.uy);
        v.signum() * ds
    };
    let orient = |q0: &Point2, q1: &Point2| {
        let (x0, y0) = (int(q0.x, s), int(q0.y, s));
        let (ex, ey) = (int(q1.x, s).sub(&x0), int(q1.y, s).sub(&y0));
        let cx = e.ax.sub(&x0).mul(&e.d).add(&e.ux);
        let cy = e.ay.sub(&y0).mul(&e.d).add(&e.uy);
        det2(&ex, &ey, &cx, &cy).signum() * ds
    };
    let mut winding = 0;
    for k in 0..ring.len() {
        let (q0, q1) = (&ring[k], &ring[(k + 1) % ring.len()]);
        // Upward edge with the centre strictly left: +1; downward with it right: -1.
        let (s0, s1) = (above(q0), above(q1));
        if s0 >= 0 && s1 < 0 {
            // q0.y <= C.y < q1.y
            if orient(q0, q1) > 0 {
                winding += 1;
            }
        } else if s1 >= 0 && s0 < 0 && orient(q0, q1) < 0 {
            winding -= 1;
        }
    }
    winding
}

/// Sign of `|a - b|^2 - (ra + rb)^2` for two discs, exactly.
#[cold]
#[inline(never)]
pub(crate) fn disc_separation(a: &Point2, ra: f64, b: &Point2, rb: f64) -> Sign {
    let s = common_shift(&[a.x, a.y, b.x, b.y, ra, rb], &[]);
    let dx = int(a.x, s).sub(&int(b.x, s));
    let dy = int(a.y, s).sub(&int(b.y, s));
    let r = int(ra, s).add(&int(rb, s));
    sign(&dx.mul(&dx).add(&dy.mul(&dy)).sub(&r.mul(&r)))
}

/// Sign of `|a - (b + shift)|^2 - (ra + rb)^2`, exactly: `b + shift` is never rounded.
#[cold]
#[inline(never)]
pub(crate) fn disc_separation_shifted(
    a: &Point2,
    ra: f64,
    b: &Point2,
    rb: f64,
    shift: &Point2,
) -> Sign {
    let s = common_shift(&[a.x, a.y, b.x, b.y, ra, rb, shift.x, shift.y], &[]);
    let dx = int(a.x, s).sub(&int(b.x, s)).sub(&int(shift.x, s));
    let dy = int(a.y, s).sub(&int(b.y, s)).sub(&int(shift.y, s));
    let r = int(ra, s).add(&int(rb, s));
    sign(&dx.mul(&dx).add(&dy.mul(&dy)).sub(&r.mul(&r)))
}

#[cfg(test)]
mod rounded_tests {
    use super::*;

    #[test]
    fn power_difference_rounded_matches_exact_values() {
        let q = Point2::new(0.5, -3.0);
        let (a, b) = (
            WeightedPoint::new(1.0, 2.0, 0.25),
            WeightedPoint::new(-4.0, 0.5, 3.0),
        );
        // (0.25 + 25 - 0.25) - (20.25 + 12.25 - 3) = 25 - 29.5
        assert_eq!(power_difference_rounded(&q, &a, &b), -4.5);
        assert_eq!(power_difference_rounded(&q, &b, &a), 4.5);
        assert_eq!(power_difference_rounded(&q, &a, &a), 0.0);
        // Far sites: 2 q.(b - a) + |a|^2 - |b|^2 with |a| = |b| = 3e149, exactly 2 * 1.5 * 6e149.
        let s = 3e149;
        let (a, b) = (
            WeightedPoint::new(-s, 0.0, 0.0),
            WeightedPoint::new(s, 0.0, 0.0),
        );
        let got = power_difference_rounded(&Point2::new(1.5, 7.0), &a, &b);
        let want = 2.0 * 1.5 * (2.0 * s);
        assert!(
            (got - want).abs() <= 4.0 * f64::EPSILON * want,
            "{got} vs {want}"
        );
        // Tiny values: scaled by 2^-500, the difference scales by 2^-1000.
        let t = 2f64.powi(-500);
        let q = Point2::new(0.5 * t, -3.0 * t);
        let (a, b) = (
            WeightedPoint::new(t, 2.0 * t, 0.25 * t * t),
            WeightedPoint::new(-4.0 * t, 0.5 * t, 3.0 * t * t),
        );
        assert_eq!(power_difference_rounded(&q, &a, &b), -4.5 * t * t);
    }
}
