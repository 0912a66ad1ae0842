//! Target porosity ([`super::sampler::SampleOptions::target_porosity`]): the densest
//! packing the sampler makes, thinned uniformly to a higher porosity.
//!
//! Why thinning and not an early stop: the compression's end state is the most uniform
//! packing the sampler makes, and stopping it early leaves discs below their targets (a
//! size error) and loosens the packing where it was compressed last. Taking whole discs
//! out keeps every other disc where it was and as large as it was: the packing stays
//! valid with no new construction, and each remaining radius keeps its target.
//!
//! Which discs go: in each bin of the PSD the discs are ordered along a Hilbert curve
//! over the domain and given the golden-ratio sequence `frac(offset + k * 0.618...)` as
//! priorities; discs leave lowest priority first, whatever their bin. Every bin then
//! loses the same share of its count (the size fractions, by count and by mass, stay
//! on the PSD), and every stretch of the curve, so every window of the domain a few discs
//! wide, loses about that share too. The last discs taken are those whose area brings
//! the porosity closest to the target, so it lands within half the smallest disc's area.
//!
//! A disc taken out leaves a hole its size; [`spread_out`] then shares the holes out
//! among the neighbours. On the bunny at 0.2 (seed 1) the porosity of the 500-wide
//! windows inside it spreads by 0.029 (0.006 for the densest packing); in 350-wide
//! windows, which a hole left by a large disc can half empty, by 0.086 (0.115 before the
//! spreading, 0.020 for the densest).

use super::packing::Particle;
use super::psd::Psd;
use crate::polygon::Domain;
use crate::power::RegularTriangulation;
use crate::predicates::{InputError, WeightedPoint};
use crate::skeleton::Circle;

/// How far from the target the final porosity may be (absolute): a target below the
/// densest porosity reached by more than this is refused, and a thinning that cannot get
/// this close (too few discs for the domain) is refused too.
pub const POROSITY_TOLERANCE: f64 = 0.001;

/// The golden ratio's fractional part: its multiples mod 1 are the most evenly spread
/// one-dimensional sequence, in every run of consecutive terms.
const GOLDEN: f64 = 0.618_033_988_749_894_9;

/// What [`thin_to_porosity`] did.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize)]
pub struct Thinning {
    /// The porosity of the packing before thinning (the densest reached).
    pub densest: f64,
    /// The porosity after.
    pub porosity: f64,
    /// Discs taken out.
    pub removed: usize,
}

/// Why a target porosity cannot be met.
#[derive(Clone, Copy, Debug, PartialEq, thiserror::Error)]
pub enum ThinningError {
    #[error(
        "target porosity {target} is below what the method reaches here: its densest \
         packing has porosity {densest:.4}"
    )]
    BelowReach { target: f64, densest: f64 },
    #[error(
        "target porosity {target}: the discs are too large for the domain to land within \
         {tolerance} of it (closest {closest:.4})"
    )]
    TooCoarse {
        target: f64,
        closest: f64,
        tolerance: f64,
    },
}

/// Removes discs from `particles` (a valid packing of `domain`) until its porosity is
/// `target`, within [`POROSITY_TOLERANCE`], spreading the removals over the domain and
/// over the bins of `psd` (module docs). `seed` picks the sequence's offsets. A packing
/// already within the tolerance of `target` is left as it is.
///
/// # Errors
/// [`ThinningError::BelowReach`] when the packing is more porous than `target` beyond
/// the tolerance; [`ThinningError::TooCoarse`] when the closest porosity reachable by
/// whole discs misses by more than the tolerance.
pub fn thin_to_porosity(
    particles: &mut Vec<Particle>,
    domain: &Domain,
    psd: &Psd,
    target: f64,
    seed: u64,
) -> Result<Thinning, ThinningError> {
    let area = domain.area();
    let porosity = |solid: f64| 1.0 - solid / area;
    let mut solid: f64 = particles.iter().map(Particle::area).sum();
    let densest = porosity(solid);
    if densest > target + POROSITY_TOLERANCE {
        return Err(ThinningError::BelowReach { target, densest });
    }
    let keep_solid = (1.0 - target) * area;
    let mut removed = vec![false; particles.len()];
    let mut count = 0;
    for i in removal_order(particles, domain, psd, seed) {
        let excess = solid - keep_solid;
        // Taking disc i brings the porosity closer to the target only if its area is
        // below twice the excess; larger discs are skipped near the end.
        let a = particles[i].area();
        if a < 2.0 * excess {
            removed[i] = true;
            solid -= a;
            count += 1;
        }
    }
    let reached = porosity(solid);
    if (reached - target).abs() > POROSITY_TOLERANCE {
        return Err(ThinningError::TooCoarse {
            target,
            closest: reached,
            tolerance: POROSITY_TOLERANCE,
        });
    }
    let mut k = 0;
    particles.retain(|_| {
        k += 1;
        !removed[k - 1]
    });
    Ok(Thinning {
        densest,
        porosity: reached,
        removed: count,
    })
}

/// Rounds of [`spread_out`] after a thinning.
pub const SPREAD_ROUNDS: usize = 20;

/// Spreads a thinned packing so its free space is even: the hole a disc taken out
/// leaves (a large one, a hole its size) is shared out among its neighbours. Each round
/// builds the power diagram of the discs (weights r^2; each disc lies in its own cell)
/// restricted to the domain, and moves every disc to the centre of its cell's inscribed
/// circle where that circle is at least as large as the disc: a cell next to a hole
/// reaches into it, so its disc moves that way, and its neighbours follow in the next
/// rounds. Each disc stays inside its own cell, and the cells are disjoint and inside
/// the domain, so the discs stay apart and inside; radii and targets are unchanged. The
/// centres are float constructions: the sampler's settle pass and exact check follow.
///
/// # Errors
/// [`InputError`] from the triangulation (non-finite coordinates: a bug upstream).
pub fn spread_out(
    particles: &mut [Particle],
    domain: &Domain,
    rounds: usize,
) -> Result<(), InputError> {
    use rayon::prelude::*;
    for _ in 0..rounds {
        let sites: Vec<WeightedPoint> = particles
            .iter()
            .map(|p| WeightedPoint::new(p.x, p.y, p.r * p.r))
            .collect();
        let diagram = RegularTriangulation::new(&sites)?.restricted_to(domain);
        let mics: Vec<Option<Circle>> = diagram
            .cells
            .par_iter()
            .with_min_len(64)
            .map(|c| c.as_ref().and_then(super::shared::cell_mic))
            .collect();
        for (p, mic) in particles.iter_mut().zip(mics) {
            if let Some(c) = mic.filter(|c| c.radius >= p.r) {
                p.x = c.center_approx.x;
                p.y = c.center_approx.y;
            }
        }
    }
    Ok(())
}

/// The discs by priority (module docs): in each bin, along the Hilbert curve, the
/// golden-ratio sequence from a seeded offset; all bins merged by priority.
fn removal_order(particles: &[Particle], domain: &Domain, psd: &Psd, seed: u64) -> Vec<usize> {
    let (lo, hi) = domain.bbox();
    let span = (hi.x - lo.x).max(hi.y - lo.y).max(f64::MIN_POSITIVE);
    let q = |v: f64, lo: f64| (((v - lo) / span) * 65535.0).clamp(0.0, 65535.0) as u32;
    let bins = psd.bins().len();
    // Discs in no bin (none in a finished packing) form one more group.
    let group = |p: &Particle| psd.bin_index(p.r).unwrap_or(bins);
    let mut keyed: Vec<(usize, u64, usize)> = particles
        .iter()
        .enumerate()
        .map(|(i, p)| {
            let key = crate::power::spatial_sort::hilbert_key(q(p.x, lo.x), q(p.y, lo.y));
            (group(p), key, i)
        })
        .collect();
    keyed.sort_unstable();
    let mut rng = <rand_pcg::Pcg64 as rand::SeedableRng>::seed_from_u64(seed ^ 0x7417_7e55);
    let offsets: Vec<f64> = (0..=bins)
        .map(|_| rand::Rng::gen::<f64>(&mut rng))
        .collect();
    let mut prioritized: Vec<(f64, usize)> = Vec::with_capacity(keyed.len());
    let mut k = 0;
    for (n, &(g, _, i)) in keyed.iter().enumerate() {
        if n > 0 && keyed[n - 1].0 != g {
            k = 0;
        }
        prioritized.push(((offsets[g] + k as f64 * GOLDEN).fract(), i));
        k += 1;
    }
    prioritized.sort_by(|a, b| a.0.total_cmp(&b.0).then(a.1.cmp(&b.1)));
    prioritized.into_iter().map(|(_, i)| i).collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::predicates::Point2;

    fn square(side: f64) -> Domain {
        Domain::new(
            vec![
                Point2::new(0.0, 0.0),
                Point2::new(side, 0.0),
                Point2::new(side, side),
                Point2::new(0.0, side),
            ],
            vec![],
        )
        .unwrap()
    }

    /// A square lattice of discs of radius 10 and 25 in alternate rows, spacing 60.
    fn lattice(side: f64) -> Vec<Particle> {
        let mut ps = Vec::new();
        let cells = (side / 60.0) as usize;
        for row in 0..cells {
            for col in 0..cells {
                let r = if row % 2 == 0 { 10.0 } else { 25.0 };
                let (x, y) = (30.0 + 60.0 * col as f64, 30.0 + 60.0 * row as f64);
                ps.push(Particle::new(x, y, r, r));
            }
        }
        ps
    }

    #[test]
    fn thinning_lands_on_the_target_and_keeps_the_bin_shares() {
        let domain = square(1200.0);
        let psd = Psd::parse("0.5:10-20,0.5:20-30").unwrap();
        let mut ps = lattice(1200.0);
        let before = psd.bin_fractions(&ps.iter().map(|p| p.r).collect::<Vec<_>>());
        let dense = 1.0 - ps.iter().map(Particle::area).sum::<f64>() / domain.area();
        let target = dense + 0.2;
        let t = thin_to_porosity(&mut ps, &domain, &psd, target, 1).unwrap();
        assert!((t.porosity - target).abs() <= POROSITY_TOLERANCE, "{t:?}");
        let now = 1.0 - ps.iter().map(Particle::area).sum::<f64>() / domain.area();
        assert!((now - t.porosity).abs() < 1e-12);
        let after = psd.bin_fractions(&ps.iter().map(|p| p.r).collect::<Vec<_>>());
        for (a, b) in before.iter().zip(&after) {
            assert!((a - b).abs() < 0.02, "{before:?} {after:?}");
        }
    }

    #[test]
    fn a_target_below_the_densest_is_refused_with_the_figure() {
        let domain = square(1200.0);
        let psd = Psd::parse("0.5:10-20,0.5:20-30").unwrap();
        let mut ps = lattice(1200.0);
        let n = ps.len();
        let e = thin_to_porosity(&mut ps, &domain, &psd, 0.1, 1).unwrap_err();
        let ThinningError::BelowReach { densest, .. } = e else {
            panic!("{e}")
        };
        assert!(densest > 0.5, "{densest}");
        assert!(e.to_string().contains(&format!("{densest:.4}")), "{e}");
        assert_eq!(ps.len(), n, "nothing is removed on an error");
    }

    #[test]
    fn one_large_disc_cannot_land_within_the_tolerance() {
        let domain = square(100.0);
        let psd = Psd::parse("1:30-40").unwrap();
        let mut ps = vec![Particle::new(50.0, 50.0, 40.0, 40.0)];
        let e = thin_to_porosity(&mut ps, &domain, &psd, 0.7, 1).unwrap_err();
        assert!(matches!(e, ThinningError::TooCoarse { .. }), "{e}");
        assert_eq!(ps.len(), 1);
    }
}
