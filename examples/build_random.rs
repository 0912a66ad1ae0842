//! Builds the regular triangulation of N random weighted points in memory and prints the
//! build time and the heap bytes per point. `cargo run --release --example build_random -- N [grid]`.

use powerpack::power::RegularTriangulation;
use powerpack::predicates::WeightedPoint;
use rand::{Rng, SeedableRng};
use std::alloc::{GlobalAlloc, Layout, System};
use std::sync::atomic::{AtomicUsize, Ordering};
use std::time::Instant;

/// Counts live and peak heap bytes, to report the triangulation's own memory.
struct Counting;
static LIVE: AtomicUsize = AtomicUsize::new(0);
static PEAK: AtomicUsize = AtomicUsize::new(0);

unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, l: Layout) -> *mut u8 {
        let now = LIVE.fetch_add(l.size(), Ordering::Relaxed) + l.size();
        PEAK.fetch_max(now, Ordering::Relaxed);
        System.alloc(l)
    }
    unsafe fn dealloc(&self, p: *mut u8, l: Layout) {
        LIVE.fetch_sub(l.size(), Ordering::Relaxed);
        System.dealloc(p, l)
    }
}

#[global_allocator]
static GLOBAL: Counting = Counting;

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
    let before = LIVE.load(Ordering::Relaxed);
    PEAK.store(before, Ordering::Relaxed);
    let t0 = Instant::now();
    let t = RegularTriangulation::new(&pts).unwrap();
    let s = t0.elapsed().as_secs_f64();
    let peak = PEAK.load(Ordering::Relaxed) - before;
    let kept = LIVE.load(Ordering::Relaxed) - before;
    println!(
        "n {} build_seconds {s:.3} peak_bytes_per_point {:.1} kept_bytes_per_point {:.1} hidden {}",
        pts.len(),
        peak as f64 / pts.len() as f64,
        kept as f64 / pts.len() as f64,
        t.hidden().len()
    );
}
