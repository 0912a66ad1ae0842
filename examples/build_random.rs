//! Builds the regular triangulation of N random weighted points in memory and prints the
//! build time and the heap bytes per point. `cargo run --release --example build_random -- N [grid]`.

use powerpack::power::RegularTriangulation;
use powerpack::predicates::WeightedPoint;
use rand::{Rng, SeedableRng};
use std::time::Instant;

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let n: usize = args
        .get(1)
        .and_then(|s| s.parse().ok())
        .unwrap_or(1_000_000);
    let grid = args.get(2).map(|s| s == "grid").unwrap_or(false);
    let mut rng = rand_pcg::Pcg64::seed_from_u64(5);
    let spacing = 1.0 / (n as f64).sqrt();
    let pts: Vec<WeightedPoint> = if grid {
        let k = (n as f64).sqrt() as usize;
        (0..k * k)
            .map(|i| WeightedPoint::new((i % k) as f64, (i / k) as f64, 0.0))
            .collect()
    } else {
        (0..n)
            .map(|_| {
                let r = rng.gen_range(0.0..0.5 * spacing);
                WeightedPoint::new(rng.gen(), rng.gen(), r * r)
            })
            .collect()
    };
    let t0 = Instant::now();
    let t = RegularTriangulation::new(&pts).unwrap();
    let s = t0.elapsed().as_secs_f64();
    println!(
        "n {} build_seconds {s:.3} hidden {} faces {}",
        pts.len(),
        t.hidden().len(),
        t.triangles().len()
    );
}
