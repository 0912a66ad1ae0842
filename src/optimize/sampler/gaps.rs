//! Gaps: the power centres of the discs' own power diagram, and the new discs put there,
//! with targets from the bins furthest below their share.

use super::settle::*;
use crate::optimize::packing::Particle;
use crate::optimize::psd::{Basis, Psd};
use crate::polygon::{Containment, Domain};
use crate::power::RegularTriangulation;
use crate::predicates::{Point2, WeightedPoint};
use rand::Rng;

/// Largest-gap insertion: the power centres of the discs' power diagram (weights r^2)
/// are the centres of the locally largest empty circles. Each gap, largest first, gets a
/// disc at its full target, with the target drawn (within the room left by all discs,
/// including those just added, and the boundary, with the settle margin) from the bin
/// furthest below its share of the count; gaps where only bins that have their share
/// would fit stay empty, so the bin fractions stay on the distribution.
pub(super) fn fill_gaps(
    particles: &mut Vec<Particle>,
    domain: &Domain,
    psd: &Psd,
    rng: &mut impl Rng,
) {
    let mut balance = BinBalance::new(psd, particles);
    let margin = settle_margin(domain);
    let mut grid = DiscGrid::new(domain, gap_reach(particles, psd), particles);
    for (_, q) in largest_gaps(particles, domain, psd.min_radius()) {
        let room = grid.room(particles, domain, &q, margin);
        if room < psd.min_radius() {
            continue;
        }
        if let Some(t) = balance.pick(psd, room, room, rng) {
            grid.push(particles.len(), &q);
            particles.push(Particle::new(q.x, q.y, t, t));
        }
    }
}

/// The gaps of a packing with room for at least `min_room`, largest first: the power
/// centres of the discs' power diagram (weights r^2), the centres of the locally largest
/// empty circles, with the room each leaves to the three discs around it.
pub(super) fn largest_gaps(
    particles: &[Particle],
    domain: &Domain,
    min_room: f64,
) -> Vec<(f64, Point2)> {
    let mut sites: Vec<WeightedPoint> = particles
        .iter()
        .map(|p| WeightedPoint::new(p.x, p.y, p.r * p.r))
        .collect();
    // On a periodic cell, the discs' images across the seams too (site `k` beyond the
    // discs is an image of disc `of[k]`), far enough for every gap of the cell.
    let mut of: Vec<usize> = (0..particles.len()).collect();
    if let Some(period) = domain.period() {
        let reach = 4.0 * particles.iter().map(|p| p.r).fold(0.0, f64::max);
        for (i, q) in crate::optimize::periodic::seam_images(particles, &period, reach) {
            let r = particles[i].r;
            sites.push(WeightedPoint::new(q.x, q.y, r * r));
            of.push(i);
        }
    }
    let inside = |q: &Point2| match domain.period() {
        None => domain.contains(q) == Containment::Inside,
        Some(p) => p.holds(q),
    };
    let Ok(tri) = RegularTriangulation::new(&sites) else {
        return Vec::new();
    };
    let mut gaps: Vec<(f64, Point2)> = tri
        .triangles()
        .into_iter()
        .filter_map(|[a, b, c]| {
            let q = crate::power::power_center_approx(&sites[a], &sites[b], &sites[c]);
            if !q.x.is_finite() || !inside(&q) {
                return None;
            }
            let g = [a, b, c]
                .iter()
                .map(|&k| {
                    let (p, r) = (&sites[k], particles[of[k]].r);
                    ((p.x - q.x).powi(2) + (p.y - q.y).powi(2)).sqrt() - r
                })
                .fold(f64::MAX, f64::min);
            (g >= min_room).then_some((g, q))
        })
        .collect();
    gaps.sort_by(|a, b| b.0.total_cmp(&a.0));
    gaps
}

/// Cell size of a [`DiscGrid`] for discs up to the distribution's largest (or the largest
/// disc present, if that is larger).
pub(super) fn gap_reach(particles: &[Particle], psd: &Psd) -> f64 {
    2.0 * psd
        .max_radius()
        .max(particles.iter().map(|p| p.r).fold(0.0, f64::max))
}

/// The count of targets per bin, to pick new discs' targets where the count lags most.
pub(super) struct BinBalance {
    bins: Vec<(f64, f64, f64)>,
    probs: Vec<f64>,
    counts: Vec<usize>,
}

impl BinBalance {
    pub(super) fn new(psd: &Psd, particles: &[Particle]) -> BinBalance {
        let bins = psd.bins();
        let mut counts = vec![0; bins.len()];
        for p in particles {
            if let Some(b) = psd.bin_index(p.target_r) {
                counts[b] += 1;
            }
        }
        BinBalance {
            bins,
            probs: psd.bin_probabilities(),
            counts,
        }
    }

    /// A target for one more disc: from the bin furthest below its share of the count
    /// among the bins starting at or below `start_below`, drawn within that bin up to
    /// `at_most`. `None` when every such bin already has its share.
    pub(super) fn pick(
        &mut self,
        psd: &Psd,
        start_below: f64,
        at_most: f64,
        rng: &mut impl Rng,
    ) -> Option<f64> {
        let total = self.counts.iter().sum::<usize>() as f64 + 1.0;
        let deficit = |b: usize| self.probs[b] * total - self.counts[b] as f64;
        let bin = (0..self.bins.len())
            .filter(|&b| self.bins[b].0 <= start_below && self.bins[b].0 <= at_most)
            .max_by(|&a, &b| deficit(a).total_cmp(&deficit(b)).then(b.cmp(&a)))?;
        if deficit(bin) <= 0.0 {
            return None;
        }
        let (lo, hi, _) = self.bins[bin];
        let below: f64 = self.probs[..bin].iter().sum();
        // The part of the bin's count up to `at_most`: linear in radius by count; by
        // mass the count density within a bin goes as 1 / r^2, and the CDF says.
        let part = if hi <= lo {
            1.0
        } else if psd.basis() == Basis::Count {
            ((at_most - lo) / (hi - lo)).clamp(0.0, 1.0)
        } else {
            ((psd.cdf(at_most) - below) / self.probs[bin]).clamp(0.0, 1.0)
        };
        let t = psd
            .quantile(below + rng.gen::<f64>() * part * self.probs[bin])
            .min(at_most);
        self.counts[bin] += 1;
        Some(t)
    }
}

/// Puts new discs into the gaps of a packing, each at the radius its room allows, for the
/// compression that follows to inflate by pushing its neighbours aside. The gaps are the
/// power centres of the discs' power diagram (weights r^2), the centres of the locally
/// largest empty circles; those with room for half the smallest radius count, largest
/// first. Each gets a target from the bin furthest below its share of the count among
/// the bins that start below twice its room, so the bin fractions stay on the
/// distribution. Returns how many were added.
pub(super) fn insert_in_gaps(
    particles: &mut Vec<Particle>,
    domain: &Domain,
    psd: &Psd,
    rng: &mut impl Rng,
) -> usize {
    let min_room = 0.5 * psd.min_radius();
    let gaps = largest_gaps(particles, domain, min_room);
    let margin = settle_margin(domain);
    let mut balance = BinBalance::new(psd, particles);
    let mut grid = DiscGrid::new(domain, gap_reach(particles, psd), particles);
    let mut added = 0;
    for (_, q) in gaps {
        let room = grid.room(particles, domain, &q, margin);
        if room < min_room {
            continue;
        }
        let Some(t) = balance.pick(psd, 2.0 * room, f64::INFINITY, rng) else {
            continue;
        };
        grid.push(particles.len(), &q);
        particles.push(Particle {
            x: q.x,
            y: q.y,
            r: room.min(t),
            target_r: t,
        });
        added += 1;
    }
    added
}
