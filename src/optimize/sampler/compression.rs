//! The jamming stage: compression, hand-out rounds, gap insertion, settle and gap
//! filling, in that order (the module docs of `sampler`).

use super::*;
use super::{gaps::*, handouts::*, settle::*};
use crate::optimize::packing::Particle;
use crate::optimize::psd::Psd;
use crate::polygon::Domain;
use rand::Rng;
use std::ops::ControlFlow;

/// Particles times rounds of [`SampleOptions::swaps`] when their count is automatic.
pub(super) const AUTO_SWAP_BUDGET: f64 = 40_000.0;

/// Compression, hand-out rounds, gap insertion, settle and gap filling (module docs).
pub(super) fn jamming_stage(
    domain: &Domain,
    psd: &Psd,
    options: &SampleOptions,
    particles: &mut Vec<Particle>,
    rng: &mut impl Rng,
    progress: &mut dyn FnMut(Progress) -> ControlFlow<()>,
) -> Result<(), SampleError> {
    if options.jam_steps > 0 {
        let jam = crate::optimize::jamming::JamOptions {
            total_steps: options.jam_steps,
            stall_window: options.stall_window,
            local_below: options.local_below,
            ..Default::default()
        };
        let start =
            particles.iter().map(|p| p.r / p.target_r).sum::<f64>() / particles.len().max(1) as f64;
        report(progress, Progress::Stage("compressing"))?;
        crate::optimize::jamming::compress_common(particles, domain, start, &jam);
        let c = caps(particles, psd, options.oversize);
        // Large packings are compressed tile by tile on every core (small ones whole);
        // this pass's tiles are shifted against those of the first hand-out round.
        crate::optimize::jamming::compress_tiled(particles, domain, &c, &jam, 1);
        report(progress, Progress::Stage("handing out targets by room"))?;
        // Each round can undo some of the last one's gains: keep the best state, and stop
        // after half the rounds without a gain.
        let covered = |ps: &[Particle]| ps.iter().map(|p| p.r * p.r).sum::<f64>();
        let (mut best, mut best_covered, mut idle) = (particles.clone(), covered(particles), 0);
        let rounds = match options.swaps {
            0 => (AUTO_SWAP_BUDGET / particles.len().max(1) as f64)
                .round()
                .clamp(20.0, 160.0) as usize,
            k => k,
        };
        for round in 0..rounds {
            report(
                progress,
                Progress::Steps {
                    done: round,
                    total: rounds,
                },
            )?;
            swap_targets_by_room(particles, domain);
            let c = caps(particles, psd, options.oversize);
            crate::optimize::jamming::compress_tiled(particles, domain, &c, &jam, round);
            let now = covered(particles);
            if now > best_covered {
                (best, best_covered, idle) = (particles.clone(), now, 0);
            } else {
                idle += 1;
                if idle >= (rounds / 2).max(2) {
                    break;
                }
            }
        }
        *particles = best;
        report(progress, Progress::Stage("inserting discs into gaps"))?;
        for _ in 0..options.insert_rounds {
            let before = particles.len();
            let added = insert_in_gaps(particles, domain, psd, rng);
            if added == 0 {
                break;
            }
            let c = caps(particles, psd, options.oversize);
            crate::optimize::jamming::compress_tiled(particles, domain, &c, &jam, 0);
            // Keep the newcomers that grew close to their targets; the others would
            // only carry size error.
            let mut k = 0;
            particles.retain(|p| {
                k += 1;
                k <= before || p.r >= INSERT_KEEP * p.target_r
            });
            if particles.len() == before {
                break;
            }
        }
    }
    settle(particles, domain, options.grow);
    report(progress, Progress::Stage("filling gaps, exact check"))?;
    if options.fill_gaps {
        // New discs open new gaps next to them: a second round finds those.
        for _ in 0..2 {
            fill_gaps(particles, domain, psd, rng);
        }
    }
    Ok(())
}

/// The fraction of its target an inserted disc must reach to be kept.
pub(super) const INSERT_KEEP: f64 = 0.9;
