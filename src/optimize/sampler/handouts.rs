//! Handing the target radii out again: by the room each disc has, and by rank of the radii
//! obtained. The caps that keep a growing disc in its bin.

use super::settle::*;
use crate::optimize::packing::Particle;
use crate::optimize::psd::Psd;
use crate::polygon::Domain;

/// Hands the targets out again by rank of the radii obtained (the same multiset): the
/// pairing that keeps the per-particle size error smallest.
pub(super) fn reassign_by_rank(particles: &mut [Particle]) {
    let mut order: Vec<usize> = (0..particles.len()).collect();
    order.sort_by(|&a, &b| particles[a].r.total_cmp(&particles[b].r).then(a.cmp(&b)));
    let mut sorted: Vec<f64> = particles.iter().map(|p| p.target_r).collect();
    sorted.sort_by(f64::total_cmp);
    for (rank, &i) in order.iter().enumerate() {
        particles[i].target_r = sorted[rank];
    }
}

/// Hands the targets out again by rank of the room each disc has where it stands (the
/// largest radius it could take without moving, given the others' radii and the
/// boundary), then shrinks each disc to fit that room: large targets move to where
/// there is space, and the growth pass that follows inflates them from there.
pub(super) fn swap_targets_by_room(particles: &mut [Particle], domain: &Domain) {
    let n = particles.len();
    let margin = settle_margin(domain);
    let reach = 2.0
        * particles
            .iter()
            .map(|p| p.r.max(p.target_r))
            .fold(0.0, f64::max);
    let grid = DiscGrid::new(domain, reach, particles);
    let room: Vec<f64> = {
        use rayon::prelude::*;
        (0..n)
            .into_par_iter()
            .with_min_len(1024)
            .map(|i| grid.room_except(particles, domain, i, margin))
            .collect()
    };
    let mut order: Vec<usize> = (0..n).collect();
    order.sort_by(|&a, &b| room[a].total_cmp(&room[b]).then(a.cmp(&b)));
    let mut sorted: Vec<f64> = particles.iter().map(|p| p.target_r).collect();
    sorted.sort_by(f64::total_cmp);
    for (rank, &i) in order.iter().enumerate() {
        let p = &mut particles[i];
        p.target_r = sorted[rank];
        p.r = p.r.min(p.target_r).min(room[i].max(0.0));
    }
}

/// How large each disc may grow: `1 + oversize` times its target, but never past the top
/// of its target's bin, so growing never moves a disc into another bin.
pub(super) fn caps(particles: &[Particle], psd: &Psd, oversize: f64) -> Vec<f64> {
    let bins = psd.bins();
    particles
        .iter()
        .map(|p| {
            let t = p.target_r;
            let top = psd.bin_index(t).map_or(t, |b| bins[b].1);
            // The top edge itself counts in the next bin up, except for the last bin.
            let top = if top < psd.max_radius() && top > 0.0 {
                f64::from_bits(top.to_bits() - 1)
            } else {
                top
            };
            ((1.0 + oversize) * t).min(top).max(t)
        })
        .collect()
}
