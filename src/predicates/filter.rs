//! Float filters: a fast float evaluation with a proven error bound. Each returns the
//! sign when the bound certifies it and `None` when the exact fallback must decide.

use super::{Point2, Sign, WeightedPoint};

/// Unit roundoff of `f64`, 2^-53.
const U: f64 = f64::EPSILON / 2.0;

/// Relative error bound of the power determinant, derived in [`power_test`]:
/// `gamma_12 / (1 - gamma_12)` plus room for rounding and underflow, rounded up to 13 u.
const POWER_ERR_COEF: f64 = 13.0 * U;

/// 2^1000. Magnitudes are compared after multiplying by it rather than adding a tiny
/// slack, because arithmetic on subnormal floats is very slow on common hardware.
const TWO_1000: f64 = 1.0715086071862673e301;

/// The filter of [`super::orient2d`], or `None` when it cannot certify the sign.
#[inline]
pub fn orient2d(a: &Point2, b: &Point2, c: &Point2) -> Option<Sign> {
    let l = (a.x - c.x) * (b.y - c.y);
    let r = (a.y - c.y) * (b.x - c.x);
    let det = l - r;
    // Shewchuk's first-stage bound for orient2d is (3 + 16u) u (|l| + |r|). Each product
    // may also underflow once, adding at most 2^-1075; requiring |l| + |r| >= 2^-1000
    // makes that below 2^-74 (|l| + |r|), covered by rounding the coefficient up to 4u.
    let sum = l.abs() + r.abs();
    let bound = 4.0 * U * sum;
    if !bound.is_finite() || sum * TWO_1000 < 1.0 {
        None
    } else if det > bound {
        Some(Sign::Positive)
    } else if -det > bound {
        Some(Sign::Negative)
    } else {
        None
    }
}

/// Error analysis (u = 2^-53, gamma_k = k u / (1 - k u), theta_k any value with
/// |theta_k| <= gamma_k). Every computed difference carries a factor (1 + theta_1).
/// A lift `dx^2 + dy^2 - dw` is a sum of terms each carrying at most (1 + theta_5);
/// a 2x2 minor `p q - r s` carries (1 + theta_4) per term. Their product, rounded, carries
/// (1 + theta_10), and the two additions of the three products bring it to (1 + theta_12).
/// So |computed - exact| <= gamma_12 * P, where P is the same sum of products taken with
/// absolute values. The computed permanent P* has no cancellation, so P <= P* / (1 -
/// gamma_12), and the bound below covers gamma_12 / (1 - gamma_12) * P* with its own
/// rounding.
///
/// Underflow: in the subnormal range a rounding adds an absolute error of at most 2^-1075
/// instead of a relative one (additions there are exact). Such an error in a minor is
/// multiplied by its lift, one in a lift by its minor, so the total is below
/// 2^-1072 * S with S = sum of lifts + sum of minors + 1. The filter requires
/// P* >= 2^-1000 S, which makes that at most 2^-19 u P*, covered by rounding the
/// coefficient up from 12 u to 13 u. Overflow: if any intermediate overflowed, the
/// permanent is infinite or NaN, and the filter declines.
/// The filter of [`super::power_test`], or `None` when it cannot certify the sign.
#[inline]
pub fn power_test(
    a: &WeightedPoint,
    b: &WeightedPoint,
    c: &WeightedPoint,
    d: &WeightedPoint,
) -> Option<Sign> {
    let adx = a.x - d.x;
    let ady = a.y - d.y;
    let bdx = b.x - d.x;
    let bdy = b.y - d.y;
    let cdx = c.x - d.x;
    let cdy = c.y - d.y;
    let awd = a.w - d.w;
    let bwd = b.w - d.w;
    let cwd = c.w - d.w;

    let asq = adx * adx + ady * ady;
    let bsq = bdx * bdx + bdy * bdy;
    let csq = cdx * cdx + cdy * cdy;

    let bdxcdy = bdx * cdy;
    let cdxbdy = cdx * bdy;
    let cdxady = cdx * ady;
    let adxcdy = adx * cdy;
    let adxbdy = adx * bdy;
    let bdxady = bdx * ady;

    let det = (asq - awd) * (bdxcdy - cdxbdy)
        + (bsq - bwd) * (cdxady - adxcdy)
        + (csq - cwd) * (adxbdy - bdxady);
    let permanent = (asq + awd.abs()) * (bdxcdy.abs() + cdxbdy.abs())
        + (bsq + bwd.abs()) * (cdxady.abs() + adxcdy.abs())
        + (csq + cwd.abs()) * (adxbdy.abs() + bdxady.abs());
    let lifts = (asq + awd.abs()) + (bsq + bwd.abs()) + (csq + cwd.abs());
    let minors = (bdxcdy.abs() + cdxbdy.abs())
        + (cdxady.abs() + adxcdy.abs())
        + (adxbdy.abs() + bdxady.abs());
    let bound = POWER_ERR_COEF * permanent;
    if !bound.is_finite() || permanent * TWO_1000 < lifts + minors + 1.0 {
        None
    } else if det > bound {
        Some(Sign::Positive)
    } else if -det > bound {
        Some(Sign::Negative)
    } else {
        None
    }
}

/// The filter of [`super::power_compare`]: `pow_a(q) - pow_b(q)` with each term carrying
/// at most six roundings, so the error is below gamma_6 times the sum of magnitudes
/// (covered by 7 u); tiny magnitudes, where underflow could break that, decline.
#[inline]
pub fn power_compare(q: &Point2, a: &WeightedPoint, b: &WeightedPoint) -> Option<Sign> {
    let (f, bound) = power_difference_bounded(q, a, b)?;
    sign_beyond(f, bound)
}

/// The sign of `v` when `|v|` exceeds its error bound `e`.
#[inline]
fn sign_beyond(v: f64, e: f64) -> Option<Sign> {
    if v > e {
        Some(Sign::Positive)
    } else if -v > e {
        Some(Sign::Negative)
    } else {
        None
    }
}

/// A float with a running bound on its absolute error (the exact value lies within
/// `v ± e`). Each operation adds its own rounding, `u |result|`, and the propagated error;
/// the bounds are inflated by a factor `1 + 4u` to cover rounding them, and every product
/// adds 1e-300, far above the 2^-1075 a product that underflows can lose.
#[derive(Clone, Copy)]
struct Approx {
    v: f64,
    e: f64,
}

const GROW: f64 = 1.0 + 4.0 * U;

impl Approx {
    fn exact(v: f64) -> Approx {
        Approx { v, e: 0.0 }
    }
    fn add(self, o: Approx) -> Approx {
        let v = self.v + o.v;
        Approx {
            v,
            e: (self.e + o.e + U * v.abs()) * GROW,
        }
    }
    fn sub(self, o: Approx) -> Approx {
        let v = self.v - o.v;
        Approx {
            v,
            e: (self.e + o.e + U * v.abs()) * GROW,
        }
    }
    fn mul(self, o: Approx) -> Approx {
        let v = self.v * o.v;
        let e = self.v.abs() * o.e + o.v.abs() * self.e + self.e * o.e + U * v.abs();
        Approx {
            v,
            e: e * GROW + 1e-300,
        }
    }
    /// The sign when the interval excludes zero.
    fn sign(self) -> Option<Sign> {
        if !self.e.is_finite() {
            None
        } else if self.v > self.e {
            Some(Sign::Positive)
        } else if -self.v > self.e {
            Some(Sign::Negative)
        } else {
            None
        }
    }
}

fn power_difference(q: &Point2, a: &WeightedPoint, b: &WeightedPoint) -> Approx {
    let x = Approx::exact(q.x);
    let y = Approx::exact(q.y);
    let pow = |p: &WeightedPoint| {
        let dx = x.sub(Approx::exact(p.x));
        let dy = y.sub(Approx::exact(p.y));
        dx.mul(dx).add(dy.mul(dy)).sub(Approx::exact(p.w))
    };
    pow(a).sub(pow(b))
}

/// `pow_a(q) - pow_b(q)` in plain floats with a bound on its error (six roundings per
/// term, covered by 7 u times the magnitudes); `None` where underflow or overflow could
/// break the bound.
#[inline]
fn power_difference_bounded(
    q: &Point2,
    a: &WeightedPoint,
    b: &WeightedPoint,
) -> Option<(f64, f64)> {
    let (dax, day) = (q.x - a.x, q.y - a.y);
    let (dbx, dby) = (q.x - b.x, q.y - b.y);
    let (sa, sb) = (dax * dax + day * day, dbx * dbx + dby * dby);
    let dw = a.w - b.w;
    let magnitude = sa + sb + dw.abs();
    let bound = 7.0 * U * magnitude;
    (bound.is_finite() && magnitude >= 1e-290).then_some(((sa - sb) - dw, bound))
}

/// The filter of [`super::power_compare_at_crossing`]: first in plain floats with a
/// bound built from the four power differences' bounds (about a third of the cost of
/// running bounds, which the crossing tests of the restricted diagram showed), then by
/// running error bounds.
pub fn power_compare_at_crossing(
    q0: &Point2,
    q1: &Point2,
    a: &WeightedPoint,
    b: &WeightedPoint,
    c: &WeightedPoint,
) -> Option<Sign> {
    if let Some(s) = power_compare_at_crossing_plain(q0, q1, a, b, c) {
        return Some(s);
    }
    let (fab0, fab1) = (power_difference(q0, a, b), power_difference(q1, a, b));
    let (fac0, fac1) = (power_difference(q0, a, c), power_difference(q1, a, c));
    let denom = fab0.sub(fab1);
    let num = fac0.mul(denom).add(fab0.mul(fac1.sub(fac0)));
    Some(num.sign()?.times(denom.sign()?))
}

/// The filter of [`super::orient_at_crossing`], by running error bounds.
#[inline]
pub fn orient_at_crossing(
    p0: &Point2,
    p1: &Point2,
    q0: &Point2,
    q1: &Point2,
    a: &WeightedPoint,
    b: &WeightedPoint,
) -> Option<Sign> {
    let (f0, f1) = (power_difference(q0, a, b), power_difference(q1, a, b));
    let (ux, uy) = (
        Approx::exact(p1.x).sub(Approx::exact(p0.x)),
        Approx::exact(p1.y).sub(Approx::exact(p0.y)),
    );
    let orient = |q: &Point2| {
        let (vx, vy) = (
            Approx::exact(q.x).sub(Approx::exact(p0.x)),
            Approx::exact(q.y).sub(Approx::exact(p0.y)),
        );
        ux.mul(vy).sub(uy.mul(vx))
    };
    let (o0, o1) = (orient(q0), orient(q1));
    let num = f0.mul(o1).sub(f1.mul(o0));
    Some(num.sign()?.times(f0.sub(f1).sign()?))
}

/// The sign of `fab0 fac1 - fab1 fac0` times that of `fab0 - fab1` (the expression of
/// the running-bound filter, expanded), from float values `x` with error bounds `e`.
/// Each product `x y` is off from the exact one by at most `|x| e_y + (|y| + e_y) e_x`
/// before rounding, and by `u |xy|` more after; the difference adds `u` of the sum of
/// the products. The bounds are summed with a relative margin of 1e-3 (far above the
/// rounding of the sum itself) and 1e-300 absolute (any underflow in the products).
#[inline]
fn power_compare_at_crossing_plain(
    q0: &Point2,
    q1: &Point2,
    a: &WeightedPoint,
    b: &WeightedPoint,
    c: &WeightedPoint,
) -> Option<Sign> {
    let (b0, eb0) = power_difference_bounded(q0, a, b)?;
    let (b1, eb1) = power_difference_bounded(q1, a, b)?;
    let (c0, ec0) = power_difference_bounded(q0, a, c)?;
    let (c1, ec1) = power_difference_bounded(q1, a, c)?;
    let (p, q) = (b0 * c1, b1 * c0);
    let num = p - q;
    let products = p.abs() + q.abs();
    let num_bound = (b0.abs() * ec1
        + (c1.abs() + ec1) * eb0
        + b1.abs() * ec0
        + (c0.abs() + ec0) * eb1
        + 3.0 * U * products)
        * (1.0 + 1e-3)
        + 1e-300;
    let denom = b0 - b1;
    let denom_bound = (eb0 + eb1 + 2.0 * U * denom.abs()) * (1.0 + 1e-3) + 1e-300;
    if !num_bound.is_finite() || !denom_bound.is_finite() {
        return None;
    }
    Some(sign_beyond(num, num_bound)?.times(sign_beyond(denom, denom_bound)?))
}

/// The power determinant in plain floats (no bound), for static filters whose caller
/// knows a bound valid for all its inputs (see [`static_power_bound`]).
#[inline]
pub fn power_det(
    a: &WeightedPoint,
    b: &WeightedPoint,
    c: &WeightedPoint,
    d: &WeightedPoint,
) -> f64 {
    let adx = a.x - d.x;
    let ady = a.y - d.y;
    let bdx = b.x - d.x;
    let bdy = b.y - d.y;
    let cdx = c.x - d.x;
    let cdy = c.y - d.y;
    let alift = adx * adx + ady * ady - (a.w - d.w);
    let blift = bdx * bdx + bdy * bdy - (b.w - d.w);
    let clift = cdx * cdx + cdy * cdy - (c.w - d.w);
    alift * (bdx * cdy - cdx * bdy)
        + blift * (cdx * ady - adx * cdy)
        + clift * (adx * bdy - bdx * ady)
}

/// A static error bound for [`power_det`] valid for every quadruple of points whose
/// coordinates span at most `extent` and whose weights span at most `weight_span`: the
/// permanent of the derivation in [`power_test`] is at most `3 (2 e^2 + W) (2 e^2)`.
/// Returns `None` when that is not finite, or when it is too small against the sums of
/// lifts and minors for underflow to be negligible (the condition of [`power_test`],
/// applied to the largest possible values).
pub fn static_power_bound(extent: f64, weight_span: f64) -> Option<f64> {
    let sq = 2.0 * extent * extent;
    let permanent = 3.0 * (sq + weight_span) * sq;
    let sums = 3.0 * (sq + weight_span) + 3.0 * sq + 1.0;
    let bound = 2.0 * POWER_ERR_COEF * permanent;
    (bound.is_finite() && permanent * TWO_1000 >= sums).then_some(bound)
}
