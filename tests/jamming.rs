//! The compression that inflates discs towards their targets: it must end relaxed (no
//! overlap beyond its tolerance, nothing outside), respect each disc's cap, and reach
//! the targets when there is room for them.

use powerpack::optimize::jamming::{
    compress, compress_common, compress_tiled, JamOptions, TILED_FROM,
};
use powerpack::optimize::Particle;
use powerpack::polygon::Domain;
use powerpack::predicates::Point2;
use rand::{Rng, SeedableRng};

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

/// `n` discs at random points of the square, each at 1 % of its target (apart, almost
/// surely, and inside).
fn seeds(n: usize, side: f64, seed: u64) -> Vec<Particle> {
    let mut rng = rand_pcg::Pcg64::seed_from_u64(seed);
    (0..n)
        .map(|_| {
            let t = rng.gen_range(10.0..30.0);
            let (x, y) = (rng.gen_range(t..side - t), rng.gen_range(t..side - t));
            Particle::new(x, y, 0.01 * t, t)
        })
        .collect()
}

/// The largest overlap relative to the smaller radius, and the largest protrusion
/// relative to the radius, by brute force.
fn worst_overlap(ps: &[Particle], side: f64) -> f64 {
    let mut worst: f64 = 0.0;
    for (i, p) in ps.iter().enumerate() {
        for q in &ps[i + 1..] {
            let d = (p.x - q.x).hypot(p.y - q.y);
            worst = worst.max((p.r + q.r - d) / p.r.min(q.r));
        }
        let wall = p.x.min(p.y).min(side - p.x).min(side - p.y);
        worst = worst.max((p.r - wall) / p.r);
    }
    worst
}

#[test]
fn loose_discs_reach_their_targets() {
    let side = 1000.0;
    let mut ps = seeds(200, side, 1);
    // 200 discs of mean radius 20 cover about 27 % of the square: room for all.
    let caps: Vec<f64> = ps.iter().map(|p| p.target_r).collect();
    compress(&mut ps, &square(side), &caps, &JamOptions::default());
    let o = JamOptions::default();
    assert!(
        worst_overlap(&ps, side) <= o.tolerance,
        "{}",
        worst_overlap(&ps, side)
    );
    for p in &ps {
        assert!(p.r <= p.target_r * (1.0 + 1e-12));
        assert!(p.r >= 0.99 * p.target_r, "{} of {}", p.r, p.target_r);
    }
}

#[test]
fn crowded_discs_jam_relaxed_and_dense() {
    let side = 600.0;
    let mut ps = seeds(400, side, 2);
    // Targets cover about 150 % of the square: they must stop short, relaxed.
    let o = JamOptions::default();
    compress_common(&mut ps, &square(side), 0.01, &o);
    let common = ps[0].r / ps[0].target_r;
    assert!(ps.iter().all(|p| (p.r / p.target_r - common).abs() < 1e-12));
    assert!(worst_overlap(&ps, side) <= o.tolerance);
    let caps: Vec<f64> = ps.iter().map(|p| 1.05 * p.target_r).collect();
    compress(&mut ps, &square(side), &caps, &o);
    assert!(worst_overlap(&ps, side) <= o.tolerance);
    for (p, c) in ps.iter().zip(&caps) {
        assert!(p.r <= c * (1.0 + 1e-12));
    }
    let covered: f64 = ps.iter().map(|p| std::f64::consts::PI * p.r * p.r).sum();
    let fraction = covered / (side * side);
    // A jammed random packing of discs covers 0.80-0.86 of the plane; walls cost a little.
    assert!(fraction > 0.78, "covered {fraction}");
}

/// The sampler's kind of start: 400 discs jammed at a common scale in a 600 x 600 square,
/// with caps 5 % above their targets.
fn near_jammed() -> (f64, Vec<Particle>, Vec<f64>) {
    let side = 600.0;
    let mut ps = seeds(400, side, 3);
    compress_common(&mut ps, &square(side), 0.01, &JamOptions::default());
    let caps = ps.iter().map(|p| 1.05 * p.target_r).collect();
    (side, ps, caps)
}

#[test]
fn short_stall_window_still_jams_a_near_jammed_start() {
    // The sampler's setting: compress from a packing already jammed at a common scale.
    let (side, mut ps, caps) = near_jammed();
    let short = JamOptions {
        stall_window: 25,
        ..JamOptions::default()
    };
    compress(&mut ps, &square(side), &caps, &short);
    assert!(worst_overlap(&ps, side) <= short.tolerance);
    let covered: f64 = ps.iter().map(|p| std::f64::consts::PI * p.r * p.r).sum();
    let fraction = covered / (side * side);
    assert!(fraction > 0.78, "covered {fraction}");
}

#[test]
fn local_below_zero_relaxes_every_disc_at_every_level() {
    let (side, start, caps) = near_jammed();
    let mut local = start.clone();
    let report = compress(&mut local, &square(side), &caps, &JamOptions::default());
    assert!(report.local_levels > 0, "{report:?}");
    let global = JamOptions {
        local_below: 0,
        ..JamOptions::default()
    };
    let mut ps = start;
    let report = compress(&mut ps, &square(side), &caps, &global);
    assert_eq!(report.local_levels, 0, "{report:?}");
    assert!(report.levels > 0);
    assert!(worst_overlap(&ps, side) <= global.tolerance);
}

/// Tiles compressed on a pool of `threads`, rounds 0 and 1 (the second with shifted
/// tiles), from a packing jammed at a common scale.
fn tiled(start: &[Particle], side: f64, caps: &[f64], threads: usize) -> Vec<Particle> {
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .unwrap();
    let mut ps = start.to_vec();
    pool.install(|| {
        for round in 0..2 {
            compress_tiled(&mut ps, &square(side), caps, &JamOptions::default(), round);
        }
    });
    ps
}

#[test]
fn tiled_compression_is_relaxed_across_seams_and_the_same_on_any_pool() {
    // Enough discs for tiles: 400 discs a tile, so about 16 tiles, 4 a side.
    let n = TILED_FROM + 500;
    let side = 12.0 * (n as f64).sqrt() * 2.2;
    let mut start = seeds(n, side, 4);
    compress_common(&mut start, &square(side), 0.01, &JamOptions::default());
    let caps: Vec<f64> = start.iter().map(|p| 1.05 * p.target_r).collect();
    let one = tiled(&start, side, &caps, 1);
    let two = tiled(&start, side, &caps, 2);
    let bits = |ps: &[Particle]| -> Vec<[u64; 3]> {
        ps.iter()
            .map(|p| [p.x.to_bits(), p.y.to_bits(), p.r.to_bits()])
            .collect()
    };
    assert!(
        bits(&one) == bits(&two),
        "the pool's size changed the packing"
    );
    let o = JamOptions::default();
    let worst = worst_overlap(&one, side);
    assert!(worst <= o.tolerance, "worst overlap {worst}");
    for ((p, q), c) in one.iter().zip(&start).zip(&caps) {
        assert!(p.r <= c * (1.0 + 1e-12));
        assert!(
            p.r >= q.r * (1.0 - 1e-12),
            "a disc shrank: {} from {}",
            p.r,
            q.r
        );
    }
    let covered = |ps: &[Particle]| ps.iter().map(|p| p.r * p.r).sum::<f64>();
    assert!(covered(&one) > 1.01 * covered(&start), "no disc grew");
}
