//! The inputs of the restricted-diagram timings, shared by `benches/restricted.rs` and
//! `examples/restricted_timing.rs` so both time the same sites.

use powerpack::polygon::{Containment, Domain};
use powerpack::predicates::{Point2, WeightedPoint};
use rand::{Rng, SeedableRng};

/// `n` random sites inside `domain` (seeded by `n`), with radii up to 0.4 of the mean
/// spacing as weights.
pub fn weighted_sites_in(domain: &Domain, n: usize) -> Vec<WeightedPoint> {
    let (lo, hi) = domain.bbox();
    let mut rng = rand_pcg::Pcg64::seed_from_u64(n as u64);
    let spacing = (domain.area() / n as f64).sqrt();
    let mut sites = Vec::with_capacity(n);
    while sites.len() < n {
        let q = Point2::new(rng.gen_range(lo.x..hi.x), rng.gen_range(lo.y..hi.y));
        if domain.contains(&q) == Containment::Inside {
            let r = rng.gen_range(0.0..0.4 * spacing);
            sites.push(WeightedPoint::new(q.x, q.y, r * r));
        }
    }
    sites
}
