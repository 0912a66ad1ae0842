//! How the restricted diagram's cost grows with the domain's vertex count: 1 000 random
//! sites in a disc whose boundary has 100 to 100 000 vertices, stitched (the default)
//! against clipping every touched cell ring by ring. Stitching is linear in the output;
//! clipping passes over the whole ring once per bisector of every touched cell. Each
//! figure is the fastest of 5 runs on one thread.
//! `cargo run --release --example restricted_fine_boundary`

use powerpack::polygon::Domain;
use powerpack::power::RegularTriangulation;
use powerpack::predicates::{Point2, WeightedPoint};
use rand::{Rng, SeedableRng};
use std::time::Instant;

fn fastest(reps: usize, mut f: impl FnMut()) -> f64 {
    (0..reps)
        .map(|_| {
            let t = Instant::now();
            f();
            t.elapsed().as_secs_f64()
        })
        .fold(f64::INFINITY, f64::min)
}

fn main() {
    let one = rayon::ThreadPoolBuilder::new()
        .num_threads(1)
        .build()
        .unwrap();
    let mut rng = rand_pcg::Pcg64::seed_from_u64(1);
    let sites: Vec<WeightedPoint> = (0..1000)
        .map(|_| {
            let (r, a) = (
                rng.gen::<f64>().sqrt(),
                rng.gen_range(0.0..std::f64::consts::TAU),
            );
            WeightedPoint::new(r * a.cos(), r * a.sin(), rng.gen_range(0.0..1e-4))
        })
        .collect();
    let t = RegularTriangulation::new(&sites).unwrap();
    println!("| domain vertices | stitched ms | clipped ring by ring ms | ratio | touched cells |");
    println!("|---:|---:|---:|---:|---:|");
    for n in [100usize, 1_000, 10_000, 100_000] {
        let ring: Vec<Point2> = (0..n)
            .map(|k| {
                let a = std::f64::consts::TAU * k as f64 / n as f64;
                Point2::new(a.cos(), a.sin())
            })
            .collect();
        let domain = Domain::new(ring, vec![]).unwrap();
        let d = t.restricted_to(&domain);
        let stitched = fastest(5, || drop(one.install(|| t.restricted_to(&domain))));
        let clipped = fastest(5, || {
            drop(one.install(|| t.restricted_to_by_clipping(&domain)))
        });
        println!(
            "| {n} | {:.3} | {:.3} | {:.1} | {} |",
            stitched * 1e3,
            clipped * 1e3,
            clipped / stitched,
            d.clipped_cells
        );
    }
}
