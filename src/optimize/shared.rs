//! What the sampler, the paper's method and the thinning share: random interior points and
//! the certified MIC of a restricted power cell.

use crate::polygon::{Containment, Domain};
use crate::power::RestrictedCell;
use crate::predicates::Point2;
use crate::skeleton::{convex_mic, polygon_mic_with, Circle, MicOptions};
use rand::Rng;

/// A random point strictly inside the domain (rejection sampling, exact containment).
pub(crate) fn interior_point(domain: &Domain, rng: &mut impl Rng) -> Point2 {
    interior_point_by(domain, |q| domain.contains(q), rng)
}

/// [`interior_point`] with another exact containment test of the same domain (a
/// [`super::BoundaryIndex`], say): the same draws, the same point.
pub(crate) fn interior_point_by(
    domain: &Domain,
    contains: impl Fn(&Point2) -> Containment,
    rng: &mut impl Rng,
) -> Point2 {
    let (lo, hi) = domain.bbox();
    loop {
        let q = Point2::new(rng.gen_range(lo.x..hi.x), rng.gen_range(lo.y..hi.y));
        if contains(&q) == Containment::Inside {
            return q;
        }
    }
}

/// The MIC of a restricted cell: the convex fast path for unclipped cells, the general one
/// (largest piece, with the hole pieces) otherwise.
pub(crate) fn cell_mic(cell: &RestrictedCell) -> Option<Circle> {
    if cell.boundary_length == 0.0 && cell.rings_approx.len() == 1 {
        return convex_mic(&cell.rings_approx[0]).ok();
    }
    let signed = |r: &Vec<Point2>| {
        (0..r.len())
            .map(|k| {
                let (a, b) = (r[k], r[(k + 1) % r.len()]);
                a.x * b.y - a.y * b.x
            })
            .sum::<f64>()
    };
    let outer = cell
        .rings_approx
        .iter()
        .filter(|r| signed(r) > 0.0)
        .max_by(|a, b| signed(a).total_cmp(&signed(b)))?;
    let holes: Vec<Vec<Point2>> = cell
        .rings_approx
        .iter()
        .filter(|r| signed(r) < 0.0)
        .cloned()
        .collect();
    // The disc is a certified lower bound either way; a gap of 1e-4 of the cell's size
    // costs nothing visible and saves most of the branch and bound.
    let options = MicOptions::default().with_rel_tolerance(CELL_MIC_TOLERANCE);
    polygon_mic_with(outer, &holes, &options)
        .or_else(|_| polygon_mic_with(outer, &[], &options))
        .ok()
}

/// The branch-and-bound gap of non-convex cells' inscribed circles, relative to the
/// cell's size.
pub(crate) const CELL_MIC_TOLERANCE: f64 = 1e-4;
