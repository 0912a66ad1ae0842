//! Fixed-capacity signed integers for the exact fallback.
//!
//! Every finite `f64` is a dyadic rational `m * 2^e`. Scaling all inputs of one predicate
//! call by a common power of two turns them into integers, and a determinant of integers
//! is computed exactly with additions and multiplications alone. The capacity covers the
//! largest value any predicate can produce on the published input domain (see
//! [`super::domain`]); no heap allocation happens. Operations cost time proportional to
//! the actual length, so ordinary inputs use one to four limbs.

use std::cmp::Ordering;

/// Limbs of 64 bits. 96 limbs = 6144 bits. On the domain a scaled coordinate has at most
/// 500 + 600 + 52 = 1152 bits (a weight's lowest bit, down to 2^-1074, needs a smaller
/// shift than that), so `insphere`, the largest determinant (a 2304-bit lift times a
/// 3456-bit orientation, plus carries), stays below 5800 bits.
const CAP: usize = 96;

/// A signed integer `(-1)^neg * sum(limbs[i] * 2^(64 i))`, `len` limbs in use.
#[derive(Clone, Copy)]
pub(crate) struct BigInt {
    neg: bool,
    len: usize,
    limbs: [u64; CAP],
}

impl BigInt {
    pub(crate) const ZERO: BigInt = BigInt {
        neg: false,
        len: 0,
        limbs: [0; CAP],
    };

    /// The exact integer `v * 2^shift`. The caller guarantees it is an integer.
    pub(crate) fn from_f64_scaled(v: f64, shift: i32) -> BigInt {
        if v == 0.0 {
            return BigInt::ZERO;
        }
        let (mantissa, exp) = decompose(v);
        let e = exp + shift;
        debug_assert!(e >= 0, "scaled value is not an integer; this is a bug");
        let mut out = BigInt::ZERO;
        out.neg = v < 0.0;
        let word = (e / 64) as usize;
        let bit = (e % 64) as u32;
        out.limbs[word] = mantissa << bit;
        if bit > 0 {
            out.limbs[word + 1] = mantissa >> (64 - bit);
        }
        out.len = word + 2;
        out.trim();
        out
    }

    /// The value times `2^-shift`, rounded to a few ulps (for constructions only).
    pub(crate) fn approx_f64_scaled(&self, shift: i32) -> f64 {
        if self.len == 0 {
            return 0.0;
        }
        let top = self.len - 1;
        // The top two limbs carry far more than 53 bits: the rest cannot matter.
        let (m, e) = if top == 0 {
            (self.limbs[0] as f64, 0)
        } else {
            (
                self.limbs[top] as f64 * 18_446_744_073_709_551_616.0 + self.limbs[top - 1] as f64,
                64 * (top as i64 - 1),
            )
        };
        // m < 2^128: bring it near 1, then apply the whole exponent in two halves so
        // that no intermediate power of two leaves the f64 range.
        let k = m.log2().floor() as i64;
        let m = m * 2f64.powi(-k as i32);
        let t = (e + k - shift as i64).clamp(-1200, 1200) as i32;
        let v = m * 2f64.powi(t / 2) * 2f64.powi(t - t / 2);
        if self.neg {
            -v
        } else {
            v
        }
    }

    pub(crate) fn signum(&self) -> i32 {
        if self.len == 0 {
            0
        } else if self.neg {
            -1
        } else {
            1
        }
    }

    fn trim(&mut self) {
        while self.len > 0 && self.limbs[self.len - 1] == 0 {
            self.len -= 1;
        }
        if self.len == 0 {
            self.neg = false;
        }
    }

    pub(crate) fn neg(mut self) -> BigInt {
        if self.len > 0 {
            self.neg = !self.neg;
        }
        self
    }

    pub(crate) fn add(&self, other: &BigInt) -> BigInt {
        if self.neg == other.neg {
            let mut out = add_mag(self, other);
            out.neg = self.neg;
            out.trim();
            out
        } else {
            match cmp_mag(self, other) {
                Ordering::Equal => BigInt::ZERO,
                Ordering::Greater => {
                    let mut out = sub_mag(self, other);
                    out.neg = self.neg;
                    out.trim();
                    out
                }
                Ordering::Less => {
                    let mut out = sub_mag(other, self);
                    out.neg = other.neg;
                    out.trim();
                    out
                }
            }
        }
    }

    pub(crate) fn sub(&self, other: &BigInt) -> BigInt {
        self.add(&other.neg())
    }

    pub(crate) fn mul(&self, other: &BigInt) -> BigInt {
        if self.len == 0 || other.len == 0 {
            return BigInt::ZERO;
        }
        assert!(
            self.len + other.len <= CAP,
            "exact integer capacity exceeded; the input-domain check should prevent this (bug)"
        );
        let mut out = BigInt::ZERO;
        for i in 0..self.len {
            let mut carry: u128 = 0;
            let a = self.limbs[i] as u128;
            for j in 0..other.len {
                let t = a * other.limbs[j] as u128 + out.limbs[i + j] as u128 + carry;
                out.limbs[i + j] = t as u64;
                carry = t >> 64;
            }
            out.limbs[i + other.len] = carry as u64;
        }
        out.len = self.len + other.len;
        out.neg = self.neg != other.neg;
        out.trim();
        out
    }
}

fn add_mag(a: &BigInt, b: &BigInt) -> BigInt {
    let n = a.len.max(b.len);
    assert!(n < CAP, "exact integer capacity exceeded (bug)");
    let mut out = BigInt::ZERO;
    let mut carry = 0u64;
    for i in 0..n {
        let (s1, c1) = a.limbs[i].overflowing_add(b.limbs[i]);
        let (s2, c2) = s1.overflowing_add(carry);
        out.limbs[i] = s2;
        carry = (c1 as u64) + (c2 as u64);
    }
    out.limbs[n] = carry;
    out.len = n + 1;
    out
}

/// `|a| - |b|`, requires `|a| >= |b|`.
fn sub_mag(a: &BigInt, b: &BigInt) -> BigInt {
    let mut out = BigInt::ZERO;
    let mut borrow = 0u64;
    for i in 0..a.len {
        let (d1, b1) = a.limbs[i].overflowing_sub(b.limbs[i]);
        let (d2, b2) = d1.overflowing_sub(borrow);
        out.limbs[i] = d2;
        borrow = (b1 as u64) + (b2 as u64);
    }
    out.len = a.len;
    out
}

fn cmp_mag(a: &BigInt, b: &BigInt) -> Ordering {
    if a.len != b.len {
        return a.len.cmp(&b.len);
    }
    for i in (0..a.len).rev() {
        match a.limbs[i].cmp(&b.limbs[i]) {
            Ordering::Equal => continue,
            other => return other,
        }
    }
    Ordering::Equal
}

/// `|v| = mantissa * 2^exp` with an odd mantissa (v finite, nonzero).
pub(crate) fn decompose(v: f64) -> (u64, i32) {
    let bits = v.to_bits();
    let biased = ((bits >> 52) & 0x7ff) as i32;
    let frac = bits & ((1u64 << 52) - 1);
    let (m, e) = if biased == 0 {
        (frac, -1074)
    } else {
        (frac | (1u64 << 52), biased - 1075)
    };
    let tz = m.trailing_zeros();
    (m >> tz, e + tz as i32)
}

/// Exponent of the lowest set bit of `v` (`None` for zero).
pub(crate) fn low_bit(v: f64) -> Option<i32> {
    (v != 0.0).then(|| decompose(v).1)
}

/// The smallest shift `s` such that `v * 2^s` is an integer for every coordinate `v` and
/// `w * 2^(2 s)` for every weight `w`. Weights scale twice as fast because the power
/// predicates are homogeneous: coordinates have degree 1 and weights degree 2.
pub(crate) fn common_shift(coords: &[f64], weights: &[f64]) -> i32 {
    let mut shift = i32::MIN;
    for &v in coords {
        if let Some(lb) = low_bit(v) {
            shift = shift.max(-lb);
        }
    }
    for &w in weights {
        if let Some(lb) = low_bit(w) {
            // ceil(-lb / 2)
            shift = shift.max((-lb).div_euclid(2) + (-lb).rem_euclid(2));
        }
    }
    if shift == i32::MIN {
        0
    } else {
        shift
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn to_i128(b: &BigInt) -> i128 {
        assert!(b.len <= 2);
        let m = b.limbs[0] as i128 | ((b.limbs[1] as i128) << 64);
        if b.neg {
            -m
        } else {
            m
        }
    }

    #[test]
    fn small_arithmetic_matches_i128() {
        let vals = [0.0, 1.0, -1.0, 3.0, -7.0, 12345.0, -((1u64 << 40) as f64)];
        for &a in &vals {
            for &b in &vals {
                let x = BigInt::from_f64_scaled(a, 0);
                let y = BigInt::from_f64_scaled(b, 0);
                assert_eq!(to_i128(&x.add(&y)), a as i128 + b as i128);
                assert_eq!(to_i128(&x.sub(&y)), a as i128 - b as i128);
                assert_eq!(to_i128(&x.mul(&y)), a as i128 * b as i128);
            }
        }
    }

    #[test]
    fn scaling_makes_fractions_integers() {
        assert_eq!(common_shift(&[0.5, 0.25], &[]), 2);
        assert_eq!(common_shift(&[8.0], &[]), -3);
        assert_eq!(common_shift(&[1.0], &[0.125]), 2);
        let x = BigInt::from_f64_scaled(0.75, 2);
        assert_eq!(to_i128(&x), 3);
    }

    #[test]
    fn decompose_subnormal() {
        assert_eq!(decompose(f64::from_bits(1)), (1, -1074));
        assert_eq!(decompose(1.0), (1, 0));
        assert_eq!(decompose(6.0), (3, 1));
    }
}
