//! Exact signs of the disc-containment quantities, with float filters.
//!
//! `crate::predicates` has no "distance from a point to a segment against a radius"
//! test, so this module adds one. Each quantity is a homogeneous polynomial in the
//! `f64` inputs; the exact path scales all inputs of one call by a common power of two
//! so they become integers and evaluates the polynomial in a heap integer (this is the
//! slow path, taken only when the filter cannot decide). The filters carry a running
//! absolute error bound through every operation (see `Ef`). The public tests return
//! a [`Sign`], like every predicate.

use crate::predicates::decompose;
use crate::predicates::{Point2, Sign};
use std::cmp::Ordering;

/// Unit roundoff of `f64`, 2^-53.
const U: f64 = f64::EPSILON / 2.0;
/// Covers one subnormal rounding (at most 2^-1075) per operation: 2^-1070.
const TINY: f64 = f64::MIN_POSITIVE / 4_503_599_627_370_496.0 * 16.0;
/// Below this a bound's quotient or root could be subnormal and lose its relative
/// accuracy: such bounds are declined.
const SMALLEST_BOUND: f64 = 1e-290;

/// A float value with a rigorous bound on its distance to the exact value.
///
/// Every operation adds the propagated error, the rounding of the result (`u |v|`),
/// and [`TINY`] for underflow; the bound itself is rounded, which [`Ef::sign`] covers by
/// inflating it by a relative `1e-10` (far more than the roundings of a few hundred
/// operations). Overflow makes the value or bound infinite or NaN, and the sign
/// declines.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Ef {
    pub(crate) v: f64,
    pub(crate) e: f64,
}

impl Ef {
    #[inline]
    pub(crate) fn exact(v: f64) -> Ef {
        Ef { v, e: 0.0 }
    }

    #[inline]
    pub(crate) fn add(self, o: Ef) -> Ef {
        let v = self.v + o.v;
        Ef {
            v,
            e: self.e + o.e + U * v.abs() + TINY,
        }
    }

    #[inline]
    pub(crate) fn sub(self, o: Ef) -> Ef {
        let v = self.v - o.v;
        Ef {
            v,
            e: self.e + o.e + U * v.abs() + TINY,
        }
    }

    #[inline]
    pub(crate) fn mul(self, o: Ef) -> Ef {
        let v = self.v * o.v;
        Ef {
            v,
            e: self.v.abs() * o.e + o.v.abs() * self.e + self.e * o.e + U * v.abs() + TINY,
        }
    }

    /// The certified sign, or `None`.
    #[inline]
    pub(crate) fn sign(self) -> Option<Ordering> {
        let e = self.e * (1.0 + 1e-10);
        if !(self.v.is_finite() && e.is_finite()) {
            None
        } else if self.v > e {
            Some(Ordering::Greater)
        } else if -self.v > e {
            Some(Ordering::Less)
        } else if self.v == 0.0 && e == 0.0 {
            Some(Ordering::Equal)
        } else {
            None
        }
    }

    /// A certified lower bound of the exact value.
    #[inline]
    pub(crate) fn lower(self) -> f64 {
        let lo = self.v - self.e * (1.0 + 1e-10);
        // The subtraction rounds; step one relative ulp further down.
        lo - lo.abs() * (2.0 * U) - TINY
    }

    /// A certified upper bound of the exact value.
    #[inline]
    pub(crate) fn upper(self) -> f64 {
        let hi = self.v + self.e * (1.0 + 1e-10);
        hi + hi.abs() * (2.0 * U) + TINY
    }
}

/// A signed integer, magnitude in little-endian 64-bit limbs (no trailing zero limbs).
#[derive(Clone, Debug, PartialEq, Eq, Hash)]
pub(crate) struct Int {
    neg: bool,
    mag: Vec<u64>,
}

impl Int {
    pub(crate) fn zero() -> Int {
        Int {
            neg: false,
            mag: Vec::new(),
        }
    }

    /// The exact integer `v * 2^shift`; the caller guarantees it is an integer.
    pub(crate) fn from_f64_scaled(v: f64, shift: i32) -> Int {
        if v == 0.0 {
            return Int::zero();
        }
        let (m, e) = decompose(v);
        let e = e + shift;
        debug_assert!(e >= 0, "scaled value is not an integer; this is a bug");
        let word = (e / 64) as usize;
        let bit = (e % 64) as u32;
        let mut mag = vec![0u64; word + 2];
        mag[word] = m << bit;
        if bit > 0 {
            mag[word + 1] = m >> (64 - bit);
        }
        let mut out = Int { neg: v < 0.0, mag };
        out.trim();
        out
    }

    fn trim(&mut self) {
        while self.mag.last() == Some(&0) {
            self.mag.pop();
        }
        if self.mag.is_empty() {
            self.neg = false;
        }
    }

    pub(crate) fn signum(&self) -> Ordering {
        if self.mag.is_empty() {
            Ordering::Equal
        } else if self.neg {
            Ordering::Less
        } else {
            Ordering::Greater
        }
    }

    pub(crate) fn negated(mut self) -> Int {
        if !self.mag.is_empty() {
            self.neg = !self.neg;
        }
        self
    }

    pub(crate) fn is_zero(&self) -> bool {
        self.mag.is_empty()
    }

    /// The nearest-ish `f64` and a bound on its absolute error: the top two limbs
    /// converted (each rounding by at most a relative 2^-53, the sum once more) and the
    /// lower limbs dropped (below a relative 2^-64). Infinite for huge magnitudes, which
    /// callers treat as undecided.
    pub(crate) fn to_f64_bounded(&self) -> (f64, f64) {
        let k = self.mag.len();
        let v = match k {
            0 => return (0.0, 0.0),
            1 => self.mag[0] as f64,
            _ => {
                let hi = self.mag[k - 1] as f64 * 18_446_744_073_709_551_616.0;
                let lo = self.mag[k - 2] as f64;
                let v = hi + lo;
                if k > 2 {
                    v * 2f64.powi(64 * (k as i32 - 2))
                } else {
                    v
                }
            }
        };
        let v = if self.neg { -v } else { v };
        let e = if k == 1 && self.mag[0] < (1u64 << 53) {
            0.0
        } else {
            v.abs() * 1e-15
        };
        (v, e)
    }

    pub(crate) fn add(&self, o: &Int) -> Int {
        if self.neg == o.neg {
            let mut out = Int {
                neg: self.neg,
                mag: add_mag(&self.mag, &o.mag),
            };
            out.trim();
            return out;
        }
        let (big, small, neg) = match cmp_mag(&self.mag, &o.mag) {
            Ordering::Equal => return Int::zero(),
            Ordering::Greater => (&self.mag, &o.mag, self.neg),
            Ordering::Less => (&o.mag, &self.mag, o.neg),
        };
        let mut out = Int {
            neg,
            mag: sub_mag(big, small),
        };
        out.trim();
        out
    }

    pub(crate) fn sub(&self, o: &Int) -> Int {
        self.add(&o.clone().negated())
    }

    pub(crate) fn mul(&self, o: &Int) -> Int {
        if self.mag.is_empty() || o.mag.is_empty() {
            return Int::zero();
        }
        let mut mag = vec![0u64; self.mag.len() + o.mag.len()];
        for (i, &a) in self.mag.iter().enumerate() {
            let mut carry: u128 = 0;
            for (j, &b) in o.mag.iter().enumerate() {
                let t = a as u128 * b as u128 + mag[i + j] as u128 + carry;
                mag[i + j] = t as u64;
                carry = t >> 64;
            }
            mag[i + o.mag.len()] = carry as u64;
        }
        let mut out = Int {
            neg: self.neg != o.neg,
            mag,
        };
        out.trim();
        out
    }
}

fn add_mag(a: &[u64], b: &[u64]) -> Vec<u64> {
    let n = a.len().max(b.len());
    let mut out = Vec::with_capacity(n + 1);
    let mut carry = 0u64;
    for i in 0..n {
        let x = a.get(i).copied().unwrap_or(0);
        let y = b.get(i).copied().unwrap_or(0);
        let (s1, c1) = x.overflowing_add(y);
        let (s2, c2) = s1.overflowing_add(carry);
        out.push(s2);
        carry = c1 as u64 + c2 as u64;
    }
    out.push(carry);
    out
}

/// `a - b` for `a >= b`.
fn sub_mag(a: &[u64], b: &[u64]) -> Vec<u64> {
    let mut out = Vec::with_capacity(a.len());
    let mut borrow = 0u64;
    for (i, &x) in a.iter().enumerate() {
        let y = b.get(i).copied().unwrap_or(0);
        let (d1, b1) = x.overflowing_sub(y);
        let (d2, b2) = d1.overflowing_sub(borrow);
        out.push(d2);
        borrow = b1 as u64 + b2 as u64;
    }
    out
}

fn cmp_mag(a: &[u64], b: &[u64]) -> Ordering {
    a.len()
        .cmp(&b.len())
        .then_with(|| a.iter().rev().cmp(b.iter().rev()))
}

/// Integers for all `vals`, scaled by one common power of two.
fn ints<const N: usize>(vals: [f64; N]) -> [Int; N] {
    let shift = vals
        .iter()
        .filter(|v| **v != 0.0)
        .map(|v| -decompose(*v).1)
        .max()
        .unwrap_or(0);
    vals.map(|v| Int::from_f64_scaled(v, shift))
}

/// Arithmetic shared by the filter and the exact path, so each formula is written once.
trait Ring: Sized {
    fn plus(&self, o: &Self) -> Self;
    fn minus(&self, o: &Self) -> Self;
    fn times(&self, o: &Self) -> Self;
}

impl Ring for Ef {
    fn plus(&self, o: &Self) -> Self {
        self.add(*o)
    }
    fn minus(&self, o: &Self) -> Self {
        self.sub(*o)
    }
    fn times(&self, o: &Self) -> Self {
        self.mul(*o)
    }
}

impl Ring for Int {
    fn plus(&self, o: &Self) -> Self {
        self.add(o)
    }
    fn minus(&self, o: &Self) -> Self {
        self.sub(o)
    }
    fn times(&self, o: &Self) -> Self {
        self.mul(o)
    }
}

/// The pieces of a point-segment query: `d = q - p`, `w = c - p`, `cross = d x w`,
/// `len2 = |d|^2`.
struct Parts<T> {
    dx: T,
    dy: T,
    wx: T,
    wy: T,
}

impl<T: Ring> Parts<T> {
    fn new(px: T, py: T, qx: T, qy: T, cx: T, cy: T) -> Self {
        Parts {
            dx: qx.minus(&px),
            dy: qy.minus(&py),
            wx: cx.minus(&px),
            wy: cy.minus(&py),
        }
    }
    fn cross(&self) -> T {
        self.dx.times(&self.wy).minus(&self.dy.times(&self.wx))
    }
    fn dot(&self) -> T {
        self.dx.times(&self.wx).plus(&self.dy.times(&self.wy))
    }
    fn len2(&self) -> T {
        self.dx.times(&self.dx).plus(&self.dy.times(&self.dy))
    }
    fn w2(&self) -> T {
        self.wx.times(&self.wx).plus(&self.wy.times(&self.wy))
    }
}

/// Exact sign of `dist(c, line pq) - r` where the distance is signed, positive on the
/// left of `p -> q` (inside a counterclockwise ring). Requires `p != q`, `r >= 0`.
pub(crate) fn line_clearance_ord(p: &Point2, q: &Point2, c: &Point2, r: f64) -> Ordering {
    debug_assert!(r >= 0.0 && p != q);
    let ef = Parts::new(
        Ef::exact(p.x),
        Ef::exact(p.y),
        Ef::exact(q.x),
        Ef::exact(q.y),
        Ef::exact(c.x),
        Ef::exact(c.y),
    );
    let cross = ef.cross();
    if let Some(s) = cross.sign() {
        if s != Ordering::Greater || r == 0.0 {
            // cross <= 0: the signed distance is <= 0 <= r; equality needs both zero.
            return if s == Ordering::Equal && r == 0.0 {
                Ordering::Equal
            } else if r == 0.0 {
                s
            } else {
                Ordering::Less
            };
        }
        let rr = Ef::exact(r);
        let v = cross.mul(cross).sub(rr.mul(rr).mul(ef.len2()));
        if let Some(s) = v.sign() {
            return s;
        }
    }
    line_clearance_exact_ord(p, q, c, r)
}

/// [`line_clearance`] without the filter: the integer evaluation alone (tests use it as
/// the independent check).
pub(crate) fn line_clearance_exact_ord(p: &Point2, q: &Point2, c: &Point2, r: f64) -> Ordering {
    let [px, py, qx, qy, cx, cy, rr] = ints([p.x, p.y, q.x, q.y, c.x, c.y, r]);
    let parts = Parts::new(px, py, qx, qy, cx, cy);
    let cross = parts.cross();
    if r == 0.0 {
        return cross.signum();
    }
    if cross.signum() != Ordering::Greater {
        return Ordering::Less;
    }
    cross
        .mul(&cross)
        .sub(&rr.mul(&rr).mul(&parts.len2()))
        .signum()
}

/// Exact sign of `dist(c, segment [p, q]) - r` (unsigned Euclidean distance), `r >= 0`.
pub(crate) fn segment_clearance_ord(p: &Point2, q: &Point2, c: &Point2, r: f64) -> Ordering {
    if let Some(s) = segment_clearance_filtered(p, q, c, r) {
        return s;
    }
    segment_clearance_exact_ord(p, q, c, r)
}

fn segment_clearance_filtered(p: &Point2, q: &Point2, c: &Point2, r: f64) -> Option<Ordering> {
    let e = Ef::exact;
    let rr = e(r).mul(e(r));
    let at_p = Parts::new(e(p.x), e(p.y), e(q.x), e(q.y), e(c.x), e(c.y));
    if at_p.dot().sign()? != Ordering::Greater {
        return at_p.w2().sub(rr).sign();
    }
    // Seen from q, with d pointing back to p: the projection is beyond q when positive.
    let at_q = Parts::new(e(q.x), e(q.y), e(p.x), e(p.y), e(c.x), e(c.y));
    if at_q.dot().sign()? != Ordering::Greater {
        return at_q.w2().sub(rr).sign();
    }
    let cross = at_p.cross();
    cross.mul(cross).sub(rr.mul(at_p.len2())).sign()
}

/// [`segment_clearance`] without the filter.
pub(crate) fn segment_clearance_exact_ord(p: &Point2, q: &Point2, c: &Point2, r: f64) -> Ordering {
    let [px, py, qx, qy, cx, cy, rr] = ints([p.x, p.y, q.x, q.y, c.x, c.y, r]);
    let r2 = rr.mul(&rr);
    let at_p = Parts::new(
        px.clone(),
        py.clone(),
        qx.clone(),
        qy.clone(),
        cx.clone(),
        cy.clone(),
    );
    if at_p.dot().signum() != Ordering::Greater {
        return at_p.w2().sub(&r2).signum();
    }
    let at_q = Parts::new(qx, qy, px, py, cx, cy);
    if at_q.dot().signum() != Ordering::Greater {
        return at_q.w2().sub(&r2).signum();
    }
    let cross = at_p.cross();
    cross.mul(&cross).sub(&r2.mul(&at_p.len2())).signum()
}

fn sign(o: Ordering) -> Sign {
    match o {
        Ordering::Less => Sign::Negative,
        Ordering::Equal => Sign::Zero,
        Ordering::Greater => Sign::Positive,
    }
}

/// Exact sign of `dist(c, line pq) - r`, the distance signed positive on the left of
/// `p -> q` (inside a counterclockwise ring). Requires `p != q` and `r >= 0`.
pub fn line_clearance(p: &Point2, q: &Point2, c: &Point2, r: f64) -> Sign {
    sign(line_clearance_ord(p, q, c, r))
}

/// [`line_clearance`] by the integer evaluation alone, no filter (the independent
/// check of tests).
pub fn line_clearance_exact(p: &Point2, q: &Point2, c: &Point2, r: f64) -> Sign {
    sign(line_clearance_exact_ord(p, q, c, r))
}

/// Exact sign of `dist(c, segment [p, q]) - r` (Euclidean distance), `r >= 0`.
pub fn segment_clearance(p: &Point2, q: &Point2, c: &Point2, r: f64) -> Sign {
    sign(segment_clearance_ord(p, q, c, r))
}

/// [`segment_clearance`] by the integer evaluation alone.
pub fn segment_clearance_exact(p: &Point2, q: &Point2, c: &Point2, r: f64) -> Sign {
    sign(segment_clearance_exact_ord(p, q, c, r))
}

/// A certified lower bound of the signed distance from `c` to the line `p -> q`
/// (positive on the left), or `None` when the filter cannot give a positive one.
#[inline]
pub(crate) fn line_distance_lower(p: &Point2, q: &Point2, c: &Point2) -> Option<f64> {
    let e = Ef::exact;
    let parts = Parts::new(e(p.x), e(p.y), e(q.x), e(q.y), e(c.x), e(c.y));
    let num = parts.cross().lower();
    let len2 = parts.len2().upper();
    if !(num > 0.0 && len2.is_finite() && len2 > SMALLEST_BOUND) {
        return None;
    }
    // sqrt and division each round by at most one ulp; step several ulps down.
    let len = len2.sqrt() * (1.0 + 4.0 * U);
    let lb = num / len * (1.0 - 4.0 * U);
    (lb > SMALLEST_BOUND).then_some(lb)
}

/// A certified lower bound of the distance from `c` to the segment `[p, q]`, or `None`.
pub(crate) fn segment_distance_lower(p: &Point2, q: &Point2, c: &Point2) -> Option<f64> {
    let e = Ef::exact;
    let at_p = Parts::new(e(p.x), e(p.y), e(q.x), e(q.y), e(c.x), e(c.y));
    let at_q = Parts::new(e(q.x), e(q.y), e(p.x), e(p.y), e(c.x), e(c.y));
    let from_point = |parts: &Parts<Ef>| {
        let w2 = parts.w2().lower();
        (w2 > SMALLEST_BOUND && w2.is_finite()).then(|| w2.sqrt() * (1.0 - 4.0 * U))
    };
    let dp = at_p.dot();
    let dq = at_q.dot();
    if dp.upper() <= 0.0 {
        return from_point(&at_p);
    }
    if dq.upper() <= 0.0 {
        return from_point(&at_q);
    }
    // Otherwise the line distance: exact when the projection is inside, and a lower
    // bound of the segment distance in every case.
    let cross = at_p.cross();
    let num = cross.v.abs() - cross.e * (1.0 + 1e-10);
    let num = num - num.abs() * 2.0 * U - TINY;
    let len2 = at_p.len2().upper();
    if !(num > 0.0 && len2.is_finite() && len2 > SMALLEST_BOUND) {
        return None;
    }
    let lb = num / (len2.sqrt() * (1.0 + 4.0 * U)) * (1.0 - 4.0 * U);
    (lb > SMALLEST_BOUND).then_some(lb)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn int_arithmetic_matches_i128() {
        let vals = [0.0, 1.0, -1.0, 3.0, -7.0, 12345.0, -((1u64 << 40) as f64)];
        let to = |x: &Int| {
            let mut m: i128 = 0;
            for (i, l) in x.mag.iter().enumerate() {
                m |= (*l as i128) << (64 * i);
            }
            if x.neg {
                -m
            } else {
                m
            }
        };
        for &a in &vals {
            for &b in &vals {
                let (x, y) = (Int::from_f64_scaled(a, 0), Int::from_f64_scaled(b, 0));
                assert_eq!(to(&x.add(&y)), a as i128 + b as i128);
                assert_eq!(to(&x.sub(&y)), a as i128 - b as i128);
                assert_eq!(to(&x.mul(&y)), a as i128 * b as i128);
            }
        }
    }

    #[test]
    fn clearance_signs() {
        let p = Point2::new(0.0, 0.0);
        let q = Point2::new(4.0, 0.0);
        let c = Point2::new(1.0, 1.0);
        assert_eq!(line_clearance(&p, &q, &c, 1.0), Sign::Zero);
        assert_eq!(line_clearance(&p, &q, &c, 0.5), Sign::Positive);
        assert_eq!(line_clearance(&p, &q, &c, 1.5), Sign::Negative);
        // Right of the line: negative signed distance.
        assert_eq!(line_clearance(&q, &p, &c, 0.5), Sign::Negative);
        assert_eq!(segment_clearance(&q, &p, &c, 1.0), Sign::Zero);
        // Beyond the end: distance to q is sqrt(2).
        let far = Point2::new(5.0, 1.0);
        assert_eq!(segment_clearance(&p, &q, &far, 1.4), Sign::Positive);
        assert_eq!(segment_clearance(&p, &q, &far, 1.5), Sign::Negative);
        assert_eq!(segment_clearance_exact(&p, &q, &far, 1.5), Sign::Negative);
        // 3-4-5: exactly on the circle.
        let c = Point2::new(7.0, 4.0);
        assert_eq!(segment_clearance(&p, &q, &c, 5.0), Sign::Zero);
    }

    #[test]
    fn filter_and_exact_agree_near_ties() {
        use rand::{Rng, SeedableRng};
        let mut rng = rand_pcg::Pcg64::seed_from_u64(3);
        for _ in 0..3000 {
            let p = Point2::new(rng.gen_range(-1.0..1.0), rng.gen_range(-1.0..1.0));
            let q = Point2::new(rng.gen_range(-1.0..1.0), rng.gen_range(-1.0..1.0));
            let c = Point2::new(rng.gen_range(-1.0..1.0), rng.gen_range(-1.0..1.0));
            // r at the float distance: a near-tie in both directions.
            let d = (q.x - p.x) * (c.y - p.y) - (q.y - p.y) * (c.x - p.x);
            let r = (d / ((q.x - p.x).hypot(q.y - p.y))).abs();
            for r in [r, r * (1.0 + 1e-15), r * (1.0 - 1e-15), r * 0.5] {
                assert_eq!(
                    line_clearance(&p, &q, &c, r),
                    line_clearance_exact(&p, &q, &c, r)
                );
                assert_eq!(
                    segment_clearance(&p, &q, &c, r),
                    segment_clearance_exact(&p, &q, &c, r)
                );
            }
            if let Some(lb) = line_distance_lower(&p, &q, &c) {
                assert_ne!(line_clearance_exact(&p, &q, &c, lb), Sign::Negative);
            }
            if let Some(lb) = segment_distance_lower(&p, &q, &c) {
                assert_ne!(segment_clearance_exact(&p, &q, &c, lb), Sign::Negative);
            }
        }
    }
}
