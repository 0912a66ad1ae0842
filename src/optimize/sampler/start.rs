//! The two starts of `ours` ([`super::Start`]): the advancing front and the
//! capacity-constrained power diagram; each gives discs apart and inside, with targets.

use super::handouts::*;
use super::*;
use crate::optimize::metrics::HistoryRow;
use crate::optimize::packing::Particle;
use crate::optimize::psd::Psd;
use crate::optimize::shared::{cell_mic, interior_point};
use crate::polygon::Domain;
use crate::power::RegularTriangulation;
use crate::predicates::{Point2, WeightedPoint};
use crate::skeleton::Circle;
use rand::Rng;
use std::ops::ControlFlow;

/// The start of the jamming stage: discs apart and inside the domain, with targets.
pub(super) struct Stage {
    pub(super) particles: Vec<Particle>,
    pub(super) history: Vec<HistoryRow>,
    pub(super) iterations: usize,
    pub(super) relocated: usize,
    pub(super) dropped: usize,
}

/// [`Start::Front`]: the advancing front's discs, with stratified targets handed out by
/// rank of their radii and each radius cut to its target.
pub(super) fn front_stage(
    domain: &Domain,
    psd: &Psd,
    options: &SampleOptions,
    seed: u64,
    rng: &mut impl Rng,
    progress: &mut dyn FnMut(Progress) -> ControlFlow<()>,
) -> Result<Stage, SampleError> {
    use crate::optimize::front::{self, FrontError, FrontOptions};
    report(progress, Progress::Stage("advancing front"))?;
    // A larger pool than the baseline's: a denser front, whose size error the targets
    // and the compression then take out.
    let fo = FrontOptions {
        pool: options.front_pool,
        ..Default::default()
    };
    let raw = front::run(domain, psd, &fo, seed).map_err(|e| match e {
        FrontError::NothingFits => SampleError::NothingFits,
        e => SampleError::Option(e.to_string()),
    })?;
    let mut particles = raw.discs;
    let targets = stratified_targets(psd, particles.len(), rng);
    for (p, t) in particles.iter_mut().zip(targets) {
        p.target_r = t;
    }
    reassign_by_rank(&mut particles);
    for p in &mut particles {
        p.r = p.r.min(p.target_r);
    }
    Ok(Stage {
        particles,
        history: raw.history,
        iterations: 0,
        relocated: 0,
        dropped: 0,
    })
}

/// [`Start::Diagram`]: `iterations` of the capacity-constrained power diagram; its discs
/// are the cells' MICs, cut to their targets.
pub(super) fn diagram_stage(
    domain: &Domain,
    psd: &Psd,
    options: &SampleOptions,
    n: usize,
    rng: &mut impl Rng,
    progress: &mut dyn FnMut(Progress) -> ControlFlow<()>,
) -> Result<Stage, SampleError> {
    let area = domain.area();
    let mut targets = stratified_targets(psd, n, rng);
    let mut pos: Vec<Point2> = (0..n).map(|_| interior_point(domain, rng)).collect();
    let mut w: Vec<f64> = targets.iter().map(|t| t * t).collect();
    let share = area / targets.iter().map(|t| t * t).sum::<f64>();
    let mut history = Vec::new();
    let mut relocated = 0;
    let mut discs: Vec<Option<Circle>> = vec![None; n];
    let mut iterations = 0;
    for it in 0..options.iterations.max(1) {
        iterations = it + 1;
        let sites: Vec<WeightedPoint> = (0..n)
            .map(|i| WeightedPoint::new(pos[i].x, pos[i].y, w[i]))
            .collect();
        let tri = RegularTriangulation::new(&sites)?;
        let diagram = tri.restricted_to(domain);
        // The cells' inscribed circles are independent: spread them over the cores.
        let mics: Vec<Option<Circle>> = {
            use rayon::prelude::*;
            diagram
                .cells
                .par_iter()
                .with_min_len(64)
                .map(|c| c.as_ref().and_then(cell_mic))
                .collect()
        };
        let mut loss = 0.0;
        for i in 0..n {
            let Some(cell) = &diagram.cells[i] else {
                discs[i] = None;
                pos[i] = interior_point(domain, rng);
                w[i] = targets[i] * targets[i];
                relocated += 1;
                continue;
            };
            discs[i] = mics[i];
            let want = share * targets[i] * targets[i];
            let deficit = want - cell.area;
            loss += (deficit / want).powi(2);
            // d area / d w = sum over neighbours of shared length / (2 distance).
            let slope: f64 = cell
                .neighbours
                .iter()
                .map(|&(j, len)| {
                    let (a, b) = (&sites[i], &sites[j]);
                    let d = ((a.x - b.x).powi(2) + (a.y - b.y).powi(2)).sqrt();
                    if d > 0.0 {
                        len.max(0.0) / (2.0 * d)
                    } else {
                        0.0
                    }
                })
                .sum();
            if slope > 0.0 {
                // A diagonal Newton step ignores how neighbours move together: cap it at
                // a fraction of the site's own scale so the diagram stays stable.
                let cap = options.weight_cap * targets[i] * targets[i];
                w[i] += (options.weight_step * deficit / slope).clamp(-cap, cap);
            }
            if let Some(c) = &discs[i] {
                let k = options.centering;
                pos[i] = Point2::new(
                    pos[i].x + k * (c.center_approx.x - pos[i].x),
                    pos[i].y + k * (c.center_approx.y - pos[i].y),
                );
            }
        }
        if options.reassign_every > 0 && (it + 1) % options.reassign_every == 0 {
            reassign_by_room(&discs, &mut targets, &mut w);
        }
        // Remove the common drift of w - t^2, which no power diagram can see.
        let drift = (0..n).map(|i| w[i] - targets[i] * targets[i]).sum::<f64>() / n as f64;
        w.iter_mut().for_each(|x| *x -= drift);
        let covered: f64 = (0..n)
            .filter_map(|i| discs[i].as_ref().map(|c| c.radius.min(targets[i])))
            .map(|r| std::f64::consts::PI * r * r)
            .sum();
        let row = HistoryRow {
            iteration: it + 1,
            porosity: 1.0 - covered / area,
            loss: loss / n as f64,
            particles: discs.iter().flatten().count(),
            appended: 0,
        };
        report(progress, Progress::Iteration(&row))?;
        history.push(row);
        let k = options.patience;
        if history.len() > k {
            let past = history[history.len() - 1 - k].porosity;
            if past - history[history.len() - 1].porosity < options.convergence {
                break;
            }
        }
    }
    // The final hand-out matches the targets to the discs actually obtained.
    if options.reassign_every > 0 {
        reassign_by_room(&discs, &mut targets, &mut w);
    }
    let mut particles = Vec::with_capacity(n);
    let mut dropped = 0;
    for i in 0..n {
        match &discs[i] {
            Some(c) if c.radius > 0.0 => particles.push(Particle {
                x: c.center_approx.x,
                y: c.center_approx.y,
                r: c.radius.min(targets[i]),
                target_r: targets[i],
            }),
            _ => dropped += 1,
        }
    }
    Ok(Stage {
        particles,
        history,
        iterations,
        relocated,
        dropped,
    })
}

/// Hands the target radii out again by rank of the room each cell offers (its MIC): the
/// same multiset of radii, so the distribution is kept exactly, with the large ones where
/// large discs fit. Weights keep their offset from the target squared.
pub(super) fn reassign_by_room(discs: &[Option<Circle>], targets: &mut [f64], w: &mut [f64]) {
    let n = targets.len();
    let room = |i: usize| discs[i].as_ref().map_or(0.0, |c| c.radius);
    let mut by_room: Vec<usize> = (0..n).collect();
    by_room.sort_by(|&a, &b| room(a).total_cmp(&room(b)).then(a.cmp(&b)));
    let mut sorted = targets.to_vec();
    sorted.sort_by(f64::total_cmp);
    for (rank, &i) in by_room.iter().enumerate() {
        let t = sorted[rank];
        w[i] += t * t - targets[i] * targets[i];
        targets[i] = t;
    }
}

/// `n` target radii by inverse transform of stratified uniforms (one in each of `n` equal
/// slices of [0, 1), in random order): the bin fractions of the targets then match the
/// distribution to within one particle, where independent draws would miss a 10 % bin
/// by about 13 % of its size at 500 particles.
pub(super) fn stratified_targets(psd: &Psd, n: usize, rng: &mut impl Rng) -> Vec<f64> {
    let mut t: Vec<f64> = (0..n)
        .map(|k| psd.quantile((k as f64 + rng.gen::<f64>()) / n as f64))
        .collect();
    rand::seq::SliceRandom::shuffle(t.as_mut_slice(), rng);
    t
}
