//! Float filters: a fast float evaluation with a proven error bound. Each returns the
//! sign when the bound certifies it and `None` when the exact fallback must decide.

use super::{weighted_in_band, Sign, WeightedPoint};

/// Unit roundoff of `f64`, 2^-53.
const U: f64 = f64::EPSILON / 2.0;

/// Relative error bound of the power determinant, derived in [`power_test_in_band`]:
/// `gamma_12 / (1 - gamma_12)` plus room for rounding the bound itself.
const POWER_ERR_COEF: f64 = (12.0 + 512.0 * U) * U;

/// The filter of [`super::power_test`], or `None` when it cannot certify the sign or an
/// input lies outside the band where the filter's error analysis holds.
pub fn power_test(
    a: &WeightedPoint,
    b: &WeightedPoint,
    c: &WeightedPoint,
    d: &WeightedPoint,
) -> Option<Sign> {
    if weighted_in_band(a) && weighted_in_band(b) && weighted_in_band(c) && weighted_in_band(d) {
        power_test_in_band(a, b, c, d)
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
/// rounding. Inputs in the band make every intermediate a normal float or zero (the lowest
/// set bit of any nonzero intermediate is at least 2^-924), so no underflow breaks it, and
/// magnitudes stay below 2^600, so nothing overflows.
#[inline]
pub(crate) fn power_test_in_band(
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
    let bound = POWER_ERR_COEF * permanent;
    if det > bound {
        Some(Sign::Positive)
    } else if -det > bound {
        Some(Sign::Negative)
    } else {
        None
    }
}
