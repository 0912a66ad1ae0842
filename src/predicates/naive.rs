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

/// Float [`super::power_compare`].
pub fn power_compare(q: &Point2, a: &WeightedPoint, b: &WeightedPoint) -> Sign {
    let pow = |p: &WeightedPoint| (q.x - p.x) * (q.x - p.x) + (q.y - p.y) * (q.y - p.y) - p.w;
    Sign::of(pow(a) - pow(b))
}

/// Float [`super::power_compare_at_crossing`]: the same formula as the exact one, on
/// rounded power differences.
pub fn power_compare_at_crossing(
    q0: &Point2,
    q1: &Point2,
    a: &WeightedPoint,
    b: &WeightedPoint,
    c: &WeightedPoint,
) -> Sign {
    let pow = |q: &Point2, p: &WeightedPoint| (q.x - p.x).powi(2) + (q.y - p.y).powi(2) - p.w;
    let (fab0, fab1) = (pow(q0, a) - pow(q0, b), pow(q1, a) - pow(q1, b));
    let (fac0, fac1) = (pow(q0, a) - pow(q0, c), pow(q1, a) - pow(q1, c));
    let denom = fab0 - fab1;
    Sign::of(fac0 * denom + fab0 * (fac1 - fac0)).times(Sign::of(denom))
}

/// Float [`super::orient_at_crossing`]: the same formula as the exact one, in floats.
pub fn orient_at_crossing(
    p0: &Point2,
    p1: &Point2,
    q0: &Point2,
    q1: &Point2,
    a: &WeightedPoint,
    b: &WeightedPoint,
) -> Sign {
    let pow = |q: &Point2, p: &WeightedPoint| (q.x - p.x).powi(2) + (q.y - p.y).powi(2) - p.w;
    let (f0, f1) = (pow(q0, a) - pow(q0, b), pow(q1, a) - pow(q1, b));
    let orient = |q: &Point2| (p1.x - p0.x) * (q.y - p0.y) - (p1.y - p0.y) * (q.x - p0.x);
    Sign::of(f0 * orient(q1) - f1 * orient(q0)).times(Sign::of(f0 - f1))
}

/// Float [`super::power_center_in_rings`]: the textbook power centre, rounded, then
/// crossing parity with float orientations.
pub fn power_center_in_rings(
    rings: &[&[Point2]],
    a: &WeightedPoint,
    b: &WeightedPoint,
    c: &WeightedPoint,
) -> bool {
    let (bx, by, cx, cy) = (b.x - a.x, b.y - a.y, c.x - a.x, c.y - a.y);
    let rb = bx * bx + by * by - (b.w - a.w);
    let rc = cx * cx + cy * cy - (c.w - a.w);
    let det = 2.0 * (bx * cy - by * cx);
    let p = Point2::new(
        a.x + (rb * cy - rc * by) / det,
        a.y + (bx * rc - cx * rb) / det,
    );
    let mut winding = 0;
    for ring in rings {
        for k in 0..ring.len() {
            let (q0, q1) = (&ring[k], &ring[(k + 1) % ring.len()]);
            if q0.y <= p.y && p.y < q1.y && orient2d(q0, q1, &p).is_positive() {
                winding += 1;
            } else if q1.y <= p.y && p.y < q0.y && orient2d(q0, q1, &p).is_negative() {
                winding -= 1;
            }
        }
    }
    winding != 0
}
