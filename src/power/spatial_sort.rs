//! Biased randomized insertion order (BRIO) with Hilbert-curve rounds.
//!
//! Points are shuffled, split into rounds of doubling size, and each round is sorted
//! along a Hilbert curve. Consecutive insertions are then close together, so walking from
//! the previous insertion is short, while the rounds keep the randomization that bounds
//! the expected amount of restructuring. The curve key is computed from float
//! coordinates quantized to a grid: it only orders the work and never decides topology.

use crate::predicates::WeightedPoint;
use rand::seq::SliceRandom;
use rand::SeedableRng;
use rayon::prelude::*;

/// Smallest round; smaller inputs are one Hilbert-sorted round.
const FIRST_ROUND: usize = 64;

/// Hilbert curve as a state machine: for each of the four orientations and each quadrant
/// `(x bit, y bit)`, the quadrant's rank along the curve and the orientation inside it.
/// Table-driven so the key has no data-dependent branches.
const HILBERT: [[(u8, u8); 4]; 4] = [
    // quadrant index = (x_bit << 1) | y_bit
    [(0, 3), (1, 0), (3, 1), (2, 0)],
    [(2, 1), (1, 1), (3, 0), (0, 2)],
    [(2, 2), (3, 3), (1, 2), (0, 1)],
    [(0, 0), (3, 2), (1, 3), (2, 3)],
];

/// [`HILBERT`] applied four levels at a time: entry `state * 256 + (x4 << 4 | y4)` holds
/// the 8-bit rank of those four levels and the orientation after them.
const HILBERT4: [(u8, u8); 1024] = {
    let mut t = [(0u8, 0u8); 1024];
    let mut e = 0;
    while e < 1024 {
        let (mut state, x4, y4) = (e / 256, (e / 16) % 16, e % 16);
        let mut d = 0;
        let mut bit = 4;
        while bit > 0 {
            bit -= 1;
            let q = (((x4 >> bit) & 1) << 1) | ((y4 >> bit) & 1);
            let (rank, next) = HILBERT[state][q];
            d = (d << 2) | rank as usize;
            state = next as usize;
        }
        t[e] = (d as u8, state as u8);
        e += 1;
    }
    t
};

/// Position of `(x, y)` (each in `0..2^16`) along the Hilbert curve of order 16, below
/// 2^32.
pub(crate) fn hilbert_key(x: u32, y: u32) -> u64 {
    let mut d: u64 = 0;
    let mut state = 0usize;
    for step in (0..4).rev() {
        let q = ((((x >> (4 * step)) & 15) << 4) | ((y >> (4 * step)) & 15)) as usize;
        let (rank, next) = HILBERT4[state * 256 + q];
        d = (d << 8) | u64::from(rank);
        state = next as usize;
    }
    d
}

/// The one-level reference of [`hilbert_key`], for its test.
#[cfg(test)]
fn hilbert_key_by_levels(x: u32, y: u32) -> u64 {
    let mut d: u64 = 0;
    let mut state = 0usize;
    for bit in (0..16).rev() {
        let q = ((((x >> bit) & 1) << 1) | ((y >> bit) & 1)) as usize;
        let (rank, next) = HILBERT[state][q];
        d = (d << 2) | u64::from(rank);
        state = next as usize;
    }
    d
}

/// The insertion order for `ids` (indices into `points`), deterministic for a given input.
pub fn brio_order(points: &[WeightedPoint], ids: &[u32]) -> Vec<u32> {
    if ids.is_empty() {
        return Vec::new();
    }
    let (mut lo_x, mut lo_y, mut hi_x, mut hi_y) = (f64::MAX, f64::MAX, f64::MIN, f64::MIN);
    for &i in ids {
        let p = &points[i as usize];
        lo_x = lo_x.min(p.x);
        lo_y = lo_y.min(p.y);
        hi_x = hi_x.max(p.x);
        hi_y = hi_y.max(p.y);
    }
    // Halve before subtracting so extreme coordinates cannot overflow.
    let span =
        ((hi_x * 0.5 - lo_x * 0.5).max(hi_y * 0.5 - lo_y * 0.5) * 2.0).max(f64::MIN_POSITIVE);
    let q = |v: f64, lo: f64| {
        ((((v * 0.5 - lo * 0.5) * 2.0) / span) * 65535.0).clamp(0.0, 65535.0) as u32
    };
    // Keys in input order (sequential reads), packed with the id as `key << 32 | id`
    // (the key has 32 bits), then shuffled and sorted themselves: 8 bytes per point, and
    // sorting never chases indices into the point array.
    // On every core: each key depends on its point alone, and the keys (with their
    // ids) are distinct, so any sort gives the one order the sequential sort gives.
    let mut keyed: Vec<u64> = ids
        .par_iter()
        .map(|&i| {
            let p = &points[i as usize];
            (hilbert_key(q(p.x, lo_x), q(p.y, lo_y)) << 32) | u64::from(i)
        })
        .collect();
    let mut rng = rand_pcg::Pcg64::seed_from_u64(0x005e_ed0f_b210 ^ ids.len() as u64);
    keyed.shuffle(&mut rng);
    // Rounds: [0, 64), [64, 128), [128, 256), ... each sorted along the curve.
    let mut start = 0;
    let mut end = FIRST_ROUND.min(keyed.len());
    while start < keyed.len() {
        keyed[start..end].par_sort_unstable();
        start = end;
        end = (end * 2).min(keyed.len());
    }
    keyed.into_iter().map(|k| k as u32).collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn hilbert_keys_are_a_bijection_on_a_small_grid() {
        let mut keys: Vec<u64> = (0..64u32)
            .flat_map(|x| (0..64u32).map(move |y| hilbert_key(x << 10, y << 10)))
            .collect();
        keys.sort_unstable();
        keys.dedup();
        assert_eq!(keys.len(), 64 * 64);
    }

    #[test]
    fn consecutive_keys_are_adjacent_cells() {
        // On a 2^k grid (the top bits of the 16-bit coordinates), cells sorted by key must
        // form a path of unit steps: the defining property of the Hilbert curve.
        let k = 5;
        let side = 1u32 << k;
        let mut cells: Vec<(u64, u32, u32)> = (0..side)
            .flat_map(|x| (0..side).map(move |y| (hilbert_key(x << (16 - k), y << (16 - k)), x, y)))
            .collect();
        cells.sort_unstable();
        for w in cells.windows(2) {
            let (dx, dy) = (w[0].1.abs_diff(w[1].1), w[0].2.abs_diff(w[1].2));
            assert_eq!(dx + dy, 1, "{:?} -> {:?}", w[0], w[1]);
        }
    }

    #[test]
    fn table_key_matches_level_by_level() {
        let mut x = 0x1234_5678u32;
        for _ in 0..20000 {
            x ^= x << 13;
            x ^= x >> 17;
            x ^= x << 5;
            let (a, b) = (x & 0xffff, x >> 16);
            assert_eq!(hilbert_key(a, b), hilbert_key_by_levels(a, b));
        }
        assert_eq!(hilbert_key(65535, 0), hilbert_key_by_levels(65535, 0));
    }

    #[test]
    fn order_is_a_permutation() {
        let pts: Vec<WeightedPoint> = (0..1000)
            .map(|i| WeightedPoint::new((i * 37 % 101) as f64, (i * 53 % 97) as f64, 0.0))
            .collect();
        let ids: Vec<u32> = (0..1000).collect();
        let mut o = brio_order(&pts, &ids);
        o.sort_unstable();
        assert_eq!(o, ids);
    }

    /// The order of the keys made and sorted on every core is the sequential one (a
    /// copy of the code before), on inputs with many equal keys (a grid, duplicates).
    #[test]
    fn the_parallel_order_is_the_sequential_one() {
        fn sequential(points: &[WeightedPoint], ids: &[u32]) -> Vec<u32> {
            let (mut lo_x, mut lo_y, mut hi_x, mut hi_y) = (f64::MAX, f64::MAX, f64::MIN, f64::MIN);
            for &i in ids {
                let p = &points[i as usize];
                lo_x = lo_x.min(p.x);
                lo_y = lo_y.min(p.y);
                hi_x = hi_x.max(p.x);
                hi_y = hi_y.max(p.y);
            }
            let span = ((hi_x * 0.5 - lo_x * 0.5).max(hi_y * 0.5 - lo_y * 0.5) * 2.0)
                .max(f64::MIN_POSITIVE);
            let q = |v: f64, lo: f64| {
                ((((v * 0.5 - lo * 0.5) * 2.0) / span) * 65535.0).clamp(0.0, 65535.0) as u32
            };
            let mut keyed: Vec<u64> = ids
                .iter()
                .map(|&i| {
                    let p = &points[i as usize];
                    (hilbert_key(q(p.x, lo_x), q(p.y, lo_y)) << 32) | u64::from(i)
                })
                .collect();
            let mut rng = rand_pcg::Pcg64::seed_from_u64(0x005e_ed0f_b210 ^ ids.len() as u64);
            keyed.shuffle(&mut rng);
            let mut start = 0;
            let mut end = FIRST_ROUND.min(keyed.len());
            while start < keyed.len() {
                keyed[start..end].sort_unstable();
                start = end;
                end = (end * 2).min(keyed.len());
            }
            keyed.into_iter().map(|k| k as u32).collect()
        }
        let grid: Vec<WeightedPoint> = (0..300_000)
            .map(|i| WeightedPoint::new((i % 700) as f64, (i / 700) as f64, 0.0))
            .collect();
        let scattered: Vec<WeightedPoint> = (0..200_000u64)
            .map(|i| {
                let h = |k: u64| ((i * 2654435761 + k * 40503) % 1_000_003) as f64 * 1e-6;
                WeightedPoint::new(h(1), h(2) * 1e-3, 0.0)
            })
            .collect();
        for pts in [grid, scattered] {
            let ids: Vec<u32> = (0..pts.len() as u32).rev().step_by(3).collect();
            assert_eq!(brio_order(&pts, &ids), sequential(&pts, &ids));
        }
    }
}
