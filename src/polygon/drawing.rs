//! Drawings (SVG, DXF) as domains: closed rings in no given role, curves flattened.
//!
//! A drawing is a set of closed rings. The one that encloses the others is the outer
//! boundary and the rings inside it are holes. Roles come from exact tests on the
//! vertices as read (the same predicates as [`Domain::new`]); the vertices that
//! flattening adds are float constructions, computed once and then taken as given.
//!
//! Curves (Bézier segments, arcs, circles) become polylines whose vertices lie on the
//! curve and whose distance to it is at most [`CURVE_TOLERANCE`] times the drawing's
//! size (the diagonal of the bounding box of its points, control points included).

use super::domain::ring_area_approx;
use super::error::{ring_label, DomainError};
use super::exact::{ring_containment, Containment};
use super::format::ShapeFormat;
use super::validate::{bbox, check_rings_apart};
use super::Domain;
use crate::predicates::Point2;

/// Largest distance between a curve and its polyline, as a fraction of the drawing's
/// size (the diagonal of the bounding box of all its points and control points).
pub const CURVE_TOLERANCE: f64 = 1e-4;

/// A closed ring of a drawing and what the file calls it (for error messages).
pub(crate) struct DrawnRing {
    pub points: Vec<Point2>,
    pub name: String,
}

/// A ring being built: consecutive equal points merged, a closing duplicate dropped.
#[derive(Default)]
pub(crate) struct RingBuilder(pub(crate) Vec<Point2>);

impl RingBuilder {
    pub fn push(&mut self, p: Point2) {
        if self.0.last() != Some(&p) {
            self.0.push(p);
        }
    }

    pub fn last(&self) -> Option<Point2> {
        self.0.last().copied()
    }

    /// The ring without a closing duplicate, if it has at least 3 points (fewer
    /// enclose nothing).
    pub fn finish(mut self) -> Option<Vec<Point2>> {
        if self.0.len() > 1 && self.0.first() == self.0.last() {
            self.0.pop();
        }
        (self.0.len() >= 3).then_some(self.0)
    }

    /// Appends a quadratic Bézier from the last point. The uniform-parameter polyline
    /// with `n` pieces is within `|p0 - 2 p1 + p2| / (4 n²)` of the curve.
    pub fn quadratic(&mut self, p1: Point2, p2: Point2, tol: f64) {
        let Some(p0) = self.last() else { return };
        let m = norm(p0.x - 2.0 * p1.x + p2.x, p0.y - 2.0 * p1.y + p2.y);
        let n = pieces(0.25 * m, tol);
        for k in 1..n {
            let t = k as f64 / n as f64;
            let s = 1.0 - t;
            let (w0, w1, w2) = (s * s, 2.0 * s * t, t * t);
            self.push(Point2::new(
                w0 * p0.x + w1 * p1.x + w2 * p2.x,
                w0 * p0.y + w1 * p1.y + w2 * p2.y,
            ));
        }
        self.push(p2);
    }

    /// Appends a cubic Bézier from the last point. With `n` pieces the polyline is
    /// within `3/4 · max(|p0 - 2 p1 + p2|, |p1 - 2 p2 + p3|) / n²` of the curve.
    pub fn cubic(&mut self, p1: Point2, p2: Point2, p3: Point2, tol: f64) {
        let Some(p0) = self.last() else { return };
        let m = norm(p0.x - 2.0 * p1.x + p2.x, p0.y - 2.0 * p1.y + p2.y)
            .max(norm(p1.x - 2.0 * p2.x + p3.x, p1.y - 2.0 * p2.y + p3.y));
        let n = pieces(0.75 * m, tol);
        for k in 1..n {
            let t = k as f64 / n as f64;
            let s = 1.0 - t;
            let (w0, w1, w2, w3) = (s * s * s, 3.0 * s * s * t, 3.0 * s * t * t, t * t * t);
            self.push(Point2::new(
                w0 * p0.x + w1 * p1.x + w2 * p2.x + w3 * p3.x,
                w0 * p0.y + w1 * p1.y + w2 * p2.y + w3 * p3.y,
            ));
        }
        self.push(p3);
    }

    /// Appends the circular arc about `center` of radius `r` from angle `start` through
    /// `sweep` radians (positive counterclockwise), ending at `end`, which the caller
    /// gives exactly (it is a vertex of the file). Chords have sagitta at most `tol`.
    pub fn arc(&mut self, center: Point2, r: f64, start: f64, sweep: f64, end: Point2, tol: f64) {
        let n = arc_pieces(r, sweep, tol);
        for k in 1..n {
            let a = start + sweep * k as f64 / n as f64;
            self.push(Point2::new(center.x + r * a.cos(), center.y + r * a.sin()));
        }
        self.push(end);
    }
}

fn norm(x: f64, y: f64) -> f64 {
    x.hypot(y)
}

/// The pieces `n` with `bound / n² <= tol`: at least 1, and at most 10⁴ (reached only
/// for a curve much larger than the drawing's size, which cannot happen with control
/// points inside the box).
fn pieces(bound: f64, tol: f64) -> usize {
    let n = (bound / tol).sqrt().ceil();
    if n.is_finite() {
        (n as usize).clamp(1, 10_000)
    } else {
        1
    }
}

/// Pieces of an arc so that each chord's sagitta `r (1 - cos(φ/2))` is at most `tol`,
/// and no chord spans more than a quarter turn (so a circle smaller than the tolerance
/// still keeps its 4 points rather than vanishing).
pub(crate) fn arc_pieces(r: f64, sweep: f64, tol: f64) -> usize {
    let half = (1.0 - tol / r)
        .max(-1.0)
        .acos()
        .min(std::f64::consts::FRAC_PI_4);
    let n = (sweep.abs() / (2.0 * half)).ceil();
    if n.is_finite() {
        (n as usize).clamp(1, 10_000)
    } else {
        1
    }
}

/// The absolute flattening tolerance of a drawing whose points span `points`.
pub(crate) fn tolerance_for(points: impl Iterator<Item = Point2>) -> f64 {
    let (mut lo, mut hi) = (
        Point2::new(f64::MAX, f64::MAX),
        Point2::new(f64::MIN, f64::MIN),
    );
    for p in points.filter(|p| p.x.is_finite() && p.y.is_finite()) {
        lo = Point2::new(lo.x.min(p.x), lo.y.min(p.y));
        hi = Point2::new(hi.x.max(p.x), hi.y.max(p.y));
    }
    let diag = norm(hi.x - lo.x, hi.y - lo.y);
    if diag.is_finite() && diag > 0.0 {
        CURVE_TOLERANCE * diag
    } else {
        f64::MIN_POSITIVE
    }
}

/// The domain of a drawing's rings: the one with the largest area is the candidate
/// outer ring, the others follow in drawing order as holes. Every ring must lie inside
/// it; a ring outside all others is one more outer ring, which is an error.
pub(crate) fn domain_from_rings(
    format: ShapeFormat,
    rings: Vec<DrawnRing>,
) -> Result<Domain, DomainError> {
    if rings.is_empty() {
        return Err(DomainError::parse(
            format,
            None,
            "no closed shape with 3 distinct points found, so the drawing encloses no area",
        ));
    }
    let areas: Vec<f64> = rings
        .iter()
        .map(|r| ring_area_approx(&r.points).abs())
        .collect();
    let outer = (0..rings.len()).fold(0, |best, i| {
        if areas[i].total_cmp(&areas[best]).is_gt() {
            i
        } else {
            best
        }
    });
    let mut ordered = rings;
    let first = ordered.remove(outer);
    ordered.insert(0, first);
    let names: Vec<String> = ordered.iter().map(|r| r.name.clone()).collect();
    let in_drawing = |source: DomainError| DomainError::in_drawing(source, &names);

    let refs: Vec<&[Point2]> = ordered.iter().map(|r| &r.points[..]).collect();
    check_rings_apart(&refs).map_err(in_drawing)?;
    // Rings are simple and apart now, so one vertex tells whether a ring is inside
    // another. A ring inside none is an outer ring.
    let boxes: Vec<(Point2, Point2)> = refs.iter().map(|r| bbox(r)).collect();
    let inside_some = |k: usize| {
        let q = refs[k][0];
        (0..refs.len()).any(|j| {
            let (lo, hi) = boxes[j];
            j != k
                && q.x >= lo.x
                && q.x <= hi.x
                && q.y >= lo.y
                && q.y <= hi.y
                && ring_containment(refs[j], &q) == Containment::Inside
        })
    };
    let outers: Vec<String> = (0..refs.len())
        .filter(|&k| !inside_some(k))
        .map(|k| names[k].clone())
        .collect();
    if outers.len() > 1 {
        return Err(DomainError::SeveralOuterRings {
            format,
            count: outers.len(),
            rings: outers,
        });
    }
    let mut points = ordered.into_iter().map(|r| r.points);
    let outer = points.next().unwrap_or_default();
    // Islands in holes come out as `HoleInsideHole`.
    Domain::new(outer, points.collect()).map_err(in_drawing)
}

/// "outer ring" or "hole k" with the drawing's name of that ring.
pub(crate) fn describe(names: &[String], ring: usize) -> String {
    match names.get(ring) {
        Some(name) => format!("{} is {name}", ring_label(ring)),
        None => ring_label(ring),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn flattened_curves_stay_within_the_tolerance() {
        // A quarter circle as one cubic (kappa), flattened at 1e-3: every vertex lies on
        // the cubic and each chord midpoint is within tol of the curve point at the
        // mid-parameter, so the area lost is at most tol times the length.
        let k = 0.552_284_749_830_793_4;
        let mut ring = RingBuilder::default();
        ring.push(Point2::new(1.0, 0.0));
        ring.cubic(
            Point2::new(1.0, k),
            Point2::new(k, 1.0),
            Point2::new(0.0, 1.0),
            1e-3,
        );
        let pts = ring.0.clone();
        assert!(pts.len() > 5 && pts.len() < 40, "{}", pts.len());
        for w in pts.windows(2) {
            let mid = Point2::new((w[0].x + w[1].x) / 2.0, (w[0].y + w[1].y) / 2.0);
            // The cubic stays within 3e-4 of the unit circle.
            let r = mid.x.hypot(mid.y);
            assert!(r > 1.0 - 1e-3 - 3e-4 && r <= 1.0 + 3e-4, "{r}");
        }
        // Arcs: chords' sagitta within tol.
        let n = arc_pieces(10.0, std::f64::consts::TAU, 1e-2);
        let half = std::f64::consts::PI / n as f64;
        assert!(10.0 * (1.0 - half.cos()) <= 1e-2);
        let coarser = std::f64::consts::PI / (n - 1) as f64;
        assert!(10.0 * (1.0 - coarser.cos()) > 1e-2, "not the fewest pieces");
        // A circle below the tolerance keeps a square's worth of points.
        assert_eq!(arc_pieces(1e-3, std::f64::consts::TAU, 1.0), 4);
    }
}
