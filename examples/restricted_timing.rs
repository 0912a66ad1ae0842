//! Restricted power diagram against the triangulation alone, for 1e3, 1e4 and 1e5 random
//! weighted sites in the bunny scaled up to keep the site density fixed. The diagram is
//! timed on one thread and on rayon's pool (`RAYON_NUM_THREADS`, else one per core); the
//! triangulation is sequential either way. Each figure is the fastest of
//! `RESTRICTED_TIMING_REPS` runs (default 5); a noisy machine wants more.
//! `RESTRICTED_TIMING_SIZES` (comma-separated) picks other site counts.
//! `cargo run --release --example restricted_timing`

#[path = "../benches/support/timing_sites.rs"]
mod timing_sites;

use powerpack::polygon::Domain;
use powerpack::power::RegularTriangulation;
use std::time::Instant;

fn main() {
    let bunny = Domain::embedded("bunny").unwrap();
    let one = rayon::ThreadPoolBuilder::new()
        .num_threads(1)
        .build()
        .unwrap();
    let threads = rayon::current_num_threads();
    let reps: usize = std::env::var("RESTRICTED_TIMING_REPS")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(5);
    println!(
        "| sites | triangulation ms | restricted ms, 1 thread | ratio | restricted ms, {threads} threads | ratio | clipped cells | stitched |"
    );
    println!("|---:|---:|---:|---:|---:|---:|---:|---:|");
    // RESTRICTED_TIMING_SIZES=1000,10000 picks the sizes (default 1e3, 1e4, 1e5).
    let sizes: Vec<usize> = std::env::var("RESTRICTED_TIMING_SIZES")
        .ok()
        .map(|s| s.split(',').filter_map(|x| x.trim().parse().ok()).collect())
        .unwrap_or_else(|| vec![1_000, 10_000, 100_000]);
    for n in sizes {
        let k = (n as f64 / 1000.0).sqrt();
        let domain = bunny.scaled(k).unwrap();
        let sites = timing_sites::weighted_sites_in(&domain, n);
        // The fastest of several runs of each, since the machine is shared.
        let (mut tri, mut res1, mut res) = (f64::INFINITY, f64::INFINITY, f64::INFINITY);
        let mut d = None;
        for _ in 0..reps.max(1) {
            let t0 = Instant::now();
            let t = RegularTriangulation::new(&sites).unwrap();
            tri = tri.min(t0.elapsed().as_secs_f64());
            // Free the last run's cells before the clock starts.
            drop(d.take());
            let t1 = Instant::now();
            let cells = one.install(|| t.restricted_to(&domain));
            res1 = res1.min(t1.elapsed().as_secs_f64());
            drop(cells);
            let t2 = Instant::now();
            let cells = t.restricted_to(&domain);
            res = res.min(t2.elapsed().as_secs_f64());
            d = Some(cells);
        }
        let d = d.expect("one run or more");
        println!(
            "| {n} | {:.3} | {:.3} | {:.2} | {:.3} | {:.2} | {} | {} |",
            tri * 1e3,
            res1 * 1e3,
            res1 / tri,
            res * 1e3,
            res / tri,
            d.clipped_cells,
            d.stitched_cells
        );
    }
}
