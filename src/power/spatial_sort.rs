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

/// Smallest round; smaller inputs are one Hilbert-sorted round.
const FIRST_ROUND: usize = 64;

/// Position of `(x, y)` (each in `0..2^16`) along the Hilbert curve of order 16.
fn hilbert_key(mut x: u32, mut y: u32) -> u64 {
    let mut d: u64 = 0;
    let mut s: u32 = 1 << 15;
    while s > 0 {
        let rx = u32::from(x & s > 0);
        let ry = u32::from(y & s > 0);
        d += u64::from(s) * u64::from(s) * u64::from((3 * rx) ^ ry);
        if ry == 0 {
            if rx == 1 {
                x = (1 << 16) - 1 - x;
                y = (1 << 16) - 1 - y;
            }
            std::mem::swap(&mut x, &mut y);
        }
        s >>= 1;
    }
    d
}

/// The insertion order for `ids` (indices into `points`), deterministic for a given input.
pub fn brio_order(points: &[WeightedPoint], ids: &[u32]) -> Vec<u32> {
    let mut order = ids.to_vec();
    let mut rng = rand_pcg::Pcg64::seed_from_u64(0x005e_ed0f_b210 ^ ids.len() as u64);
    order.shuffle(&mut rng);
    if order.is_empty() {
        return order;
    }
    let (mut lo_x, mut lo_y, mut hi_x, mut hi_y) = (f64::MAX, f64::MAX, f64::MIN, f64::MIN);
    for &i in &order {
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
    let key = |i: u32| {
        let p = &points[i as usize];
        hilbert_key(q(p.x, lo_x), q(p.y, lo_y))
    };
    // Rounds: [0, 64), [64, 128), [128, 256), ... each sorted along the curve.
    let mut start = 0;
    let mut end = FIRST_ROUND.min(order.len());
    while start < order.len() {
        order[start..end].sort_by_cached_key(|&i| key(i));
        start = end;
        end = (end * 2).min(order.len());
    }
    order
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
    fn order_is_a_permutation() {
        let pts: Vec<WeightedPoint> = (0..1000)
            .map(|i| WeightedPoint::new((i * 37 % 101) as f64, (i * 53 % 97) as f64, 0.0))
            .collect();
        let ids: Vec<u32> = (0..1000).collect();
        let mut o = brio_order(&pts, &ids);
        o.sort_unstable();
        assert_eq!(o, ids);
    }
}
