//! Maximum inscribed circles: `convex_mic` on irregular convex 6-, 9- and 12-gons (the
//! clipped power cells of the sampler), `polygon_mic` on a non-convex cell, and the ratio
//! to CGAL's `Straight_skeleton_2` on the same 12-gon when the reference harness is built
//! (`reference/build_ss2.sh`). Fixed seeds. Run with `cargo bench --bench skeleton`.

use criterion::{black_box, criterion_group, criterion_main, Criterion, Throughput};
use powerpack::predicates::Point2;
use powerpack::skeleton::{convex_mic, polygon_mic, StraightSkeleton};
use rand::{Rng, SeedableRng};
use std::f64::consts::TAU;
use std::path::Path;
use std::time::Instant;

const SETS: usize = 512;

/// An irregular convex n-gon: sorted random angles on a random ellipse, vertices at the
/// scale of a power cell (tens of units) away from the origin.
fn irregular(rng: &mut impl Rng, n: usize) -> Vec<Point2> {
    loop {
        let mut t: Vec<f64> = (0..n).map(|_| rng.gen_range(0.0..TAU)).collect();
        t.sort_by(|a, b| a.partial_cmp(b).unwrap());
        // Keep every gap below pi so the ring is convex with n vertices.
        let gaps_ok = (0..n).all(|i| {
            let next = if i + 1 < n { t[i + 1] } else { t[0] + TAU };
            let g = next - t[i];
            g > 1e-3 && g < 3.0
        });
        if !gaps_ok {
            continue;
        }
        let (cx, cy) = (rng.gen_range(0.0..3000.0), rng.gen_range(0.0..3000.0));
        let (a, b) = (rng.gen_range(20.0..60.0), rng.gen_range(20.0..60.0));
        let ring: Vec<Point2> = t
            .iter()
            .map(|&t| Point2::new(cx + a * t.cos(), cy + b * t.sin()))
            .collect();
        if convex_mic(&ring).is_ok() {
            return ring;
        }
    }
}

fn convex(c: &mut Criterion) {
    let mut rng = rand_pcg::Pcg64::seed_from_u64(12);
    let mut group = c.benchmark_group("convex_mic");
    for n in [6, 9, 12] {
        let rings: Vec<Vec<Point2>> = (0..SETS).map(|_| irregular(&mut rng, n)).collect();
        group.throughput(Throughput::Elements(SETS as u64));
        group.bench_function(format!("{n}-gon"), |b| {
            b.iter(|| {
                for r in &rings {
                    black_box(convex_mic(black_box(r)).unwrap());
                }
            })
        });
    }
    group.finish();
}

fn non_convex(c: &mut Criterion) {
    // A 12-gon with every other vertex pulled in: six reflex vertices.
    let ring: Vec<Point2> = (0..12)
        .map(|i| {
            let a = i as f64 * TAU / 12.0 + 0.05 * (i as f64).sin();
            let r = if i % 2 == 0 { 50.0 } else { 32.0 + i as f64 };
            Point2::new(1000.0 + r * a.cos(), 2000.0 + r * a.sin())
        })
        .collect();
    c.bench_function("polygon_mic/star-12", |b| {
        b.iter(|| black_box(polygon_mic(black_box(&ring), &[]).unwrap()))
    });
}

/// One run, identical polygon: CGAL's skeleton time (from `ss2 --time`) against ours.
fn cgal_ratio(_: &mut Criterion) {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("reference");
    let bin = root.join("build/ss2");
    let poly = root.join("ss2/cases/convex_irregular_12.poly");
    if !bin.exists() || !poly.exists() {
        eprintln!("cgal ratio: skipped (run reference/build_ss2.sh)");
        return;
    }
    let text = std::fs::read_to_string(&poly).unwrap();
    let ring: Vec<Point2> = text
        .lines()
        .filter(|l| !l.trim().is_empty() && !l.starts_with('#'))
        .take_while(|l| !l.starts_with("hole"))
        .map(|l| {
            let v: Vec<f64> = l.split_whitespace().map(|t| t.parse().unwrap()).collect();
            Point2::new(v[0], v[1])
        })
        .collect();
    let reps = 20_000;
    let t0 = Instant::now();
    for _ in 0..reps {
        black_box(convex_mic(black_box(&ring)).unwrap());
    }
    let ours = t0.elapsed().as_secs_f64() / reps as f64;
    let t0 = Instant::now();
    for _ in 0..reps / 10 {
        black_box(StraightSkeleton::new(black_box(&ring), &[]).unwrap());
    }
    let ours_sk = t0.elapsed().as_secs_f64() / (reps / 10) as f64;
    let out = std::process::Command::new(&bin)
        .arg(&poly)
        .arg("--time")
        .arg("2000")
        .output()
        .expect("run ss2");
    let stderr = String::from_utf8_lossy(&out.stderr);
    let cgal: Option<f64> = stderr
        .lines()
        .find_map(|l| l.strip_prefix("cgal_seconds_per_skeleton "))
        .and_then(|v| v.trim().parse().ok());
    match cgal {
        Some(cgal) => eprintln!(
            "cgal ratio (irregular convex 12-gon): CGAL Straight_skeleton_2 {:.2} us, \
             convex_mic {:.3} us (ratio {:.0}x), our StraightSkeleton {:.2} us (ratio {:.1}x)",
            cgal * 1e6,
            ours * 1e6,
            cgal / ours,
            ours_sk * 1e6,
            cgal / ours_sk
        ),
        None => eprintln!("cgal ratio: ss2 gave no timing: {stderr}"),
    }
}

criterion_group!(benches, convex, non_convex, cgal_ratio);
criterion_main!(benches);
