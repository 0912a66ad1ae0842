//! Naive float predicates: the textbook determinants in plain `f64`, no filter, no exact
//! fallback. They are fast and return wrong signs near degeneracy. For benchmarks and the
//! stability comparison only; nothing in the engine calls them.

use super::{Point2, Sign, WeightedPoint};

/// Float [`super::orient2d`].
pub fn orient2d(a: &Point2, b: &Point2, c: &Point2) -> Sign {
    Sign::of((a.x - c.x) * (b.y - c.y) - (a.y - c.y) * (b.x - c.x))
}

/// Float [`super::incircle`].
pub fn incircle(a: &Point2, b: &Point2, c: &Point2, d: &Point2) -> Sign {
    let w = |p: &Point2| WeightedPoint::new(p.x, p.y, 0.0);
    power_test(&w(a), &w(b), &w(c), &w(d))
}

/// Float [`super::power_test`].
pub fn power_test(
    a: &WeightedPoint,
    b: &WeightedPoint,
    c: &WeightedPoint,
    d: &WeightedPoint,
) -> Sign {
    Sign::of(super::filter::power_det(a, b, c, d))
}

/// Float [`super::power_test_collinear`].
pub fn power_test_collinear(a: &WeightedPoint, b: &WeightedPoint, c: &WeightedPoint) -> Sign {
    let use_y = a.x == b.x;
    let t = |p: &WeightedPoint| if use_y { p.y } else { p.x };
    let z = |p: &WeightedPoint| p.x * p.x + p.y * p.y - p.w;
    let (ta, tb, tc) = (t(a), t(b), t(c));
    let orient = (tb - ta) * (z(c) - z(a)) - (z(b) - z(a)) * (tc - ta);
    -Sign::of(orient).times(Sign::of(tb - ta))
}
