//! The bins of the distribution: discs below the smallest radius, and discs moved between
//! neighbouring bins when one lags its share.

use super::{gaps::*, settle::*};
use crate::optimize::metrics::bin_rmspe;
use crate::optimize::packing::Particle;
use crate::optimize::psd::Psd;
use crate::polygon::Domain;

/// Discs that ended below the distribution's smallest radius belong to no bin: each grows
/// to that radius when its room allows, and is dropped otherwise (empty ones too).
/// Returns how many were dropped.
pub(super) fn lift_or_drop_undersized(
    particles: &mut Vec<Particle>,
    domain: &Domain,
    psd: &Psd,
) -> usize {
    let least = psd.min_radius();
    let margin = settle_margin(domain);
    let grid = DiscGrid::new(domain, gap_reach(particles, psd), particles);
    for i in 0..particles.len() {
        if particles[i].r < least && grid.room_except(particles, domain, i, margin) >= least {
            particles[i].r = least;
        }
    }
    let before = particles.len();
    particles.retain(|p| p.r >= least && p.r > 0.0);
    before - particles.len()
}

/// Moves discs between neighbouring bins when one holds fewer radii than its share and
/// the other more: up, a disc whose room reaches the upper bin's lower edge grows to
/// exactly that edge, those needing the least growth first (growing into its own room
/// never creates an overlap), or, when the room falls short, the discs in its way shrink
/// within their bins to make it ([`DiscGrid::squeeze_for`]); down, a disc just above the
/// edge shrinks to just below it.
pub(super) fn repair_bins(particles: &mut [Particle], domain: &Domain, psd: &Psd) {
    let bins = psd.bins();
    let probs = psd.bin_probabilities();
    let n = particles.len() as f64;
    let mut counts = vec![0usize; bins.len()];
    for p in particles.iter() {
        if let Some(b) = psd.bin_index(p.r) {
            counts[b] += 1;
        }
    }
    let fractions =
        |counts: &[usize]| -> Vec<f64> { counts.iter().map(|&c| c as f64 / n).collect() };
    let margin = settle_margin(domain);
    let grid = DiscGrid::new(domain, gap_reach(particles, psd), particles);
    for b in 1..bins.len() {
        let edge = bins[b].0;
        let mut below: Vec<usize> = (0..particles.len())
            .filter(|&i| psd.bin_index(particles[i].r) == Some(b - 1) && particles[i].r < edge)
            .collect();
        below.sort_by(|&x, &y| particles[y].r.total_cmp(&particles[x].r).then(x.cmp(&y)));
        for i in below {
            let lagging = (counts[b] as f64) < probs[b] * n - 0.5;
            let surplus = counts[b - 1] as f64 > probs[b - 1] * n + 0.5;
            if !(lagging && surplus) {
                break;
            }
            // Squeezing costs disc area: only when the bins miss by more than the
            // attempts' allowance.
            if grid.room_except(particles, domain, i, margin) >= edge
                || (bin_rmspe(&fractions(&counts), &probs) > SQUEEZE_ABOVE
                    && grid.squeeze_for(particles, domain, psd, i, edge, margin))
            {
                particles[i].r = edge;
                counts[b - 1] -= 1;
                counts[b] += 1;
            }
        }
        // The other way: a lagging lower bin takes the discs of a crowded upper bin that
        // sit just above the edge, shrunk (by at most 10 %) to just below it.
        let mut above: Vec<usize> = (0..particles.len())
            .filter(|&i| {
                let r = particles[i].r;
                psd.bin_index(r) == Some(b) && r >= edge && 0.9 * r < edge
            })
            .collect();
        above.sort_by(|&x, &y| particles[x].r.total_cmp(&particles[y].r).then(x.cmp(&y)));
        let just_below = f64::from_bits(edge.to_bits() - 1);
        for i in above {
            let lagging = (counts[b - 1] as f64) < probs[b - 1] * n - 0.5;
            let surplus = counts[b] as f64 > probs[b] * n + 0.5;
            if !(lagging && surplus) || psd.bin_index(just_below) != Some(b - 1) {
                break;
            }
            particles[i].r = just_below;
            counts[b] -= 1;
            counts[b - 1] += 1;
        }
    }
}

/// The most a neighbour shrinks, as a fraction of its radius, to let a disc grow into a
/// lagging bin (the same bound as a disc shrunk into a lagging lower bin).
pub(super) const SQUEEZE: f64 = 0.1;

/// The bin RMSPE above which [`repair_bins`] squeezes neighbours: the allowance of the
/// attempts' score. Squeezing always cost disc area on the table's shapes, so it is kept
/// for packings that would otherwise miss the bin goal (5 %).
pub(super) const SQUEEZE_ABOVE: f64 = 0.04;
