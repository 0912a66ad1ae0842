//! Periodic cells: the exact check of image pairs, the sampler on a torus, bad cells.

use powerpack::optimize::{Packing, PackingError, Particle};
use powerpack::polygon::{Domain, DomainError};

fn cell() -> Domain {
    Domain::periodic(100.0, 60.0).unwrap()
}

fn disc(x: f64, y: f64, r: f64) -> Particle {
    Particle::new(x, y, r, r)
}

#[test]
fn discs_apart_across_the_seams_pass() {
    // Near every side and corner, apart from every image of the others.
    let p = Packing::new(vec![
        disc(1.0, 30.0, 1.0),
        disc(97.0, 30.0, 1.0), // 4 apart across x = 0: ok
        disc(50.0, 0.5, 0.5),
        disc(50.0, 58.0, 1.0), // 2.5 apart across y = 0, radii 1.5: ok
        disc(0.0, 0.0, 0.2),
        disc(99.5, 59.5, 0.2), // 0.5 * sqrt 2 apart across the corner: ok
    ]);
    p.validate(&cell()).unwrap();
}

#[test]
fn an_overlap_only_across_the_seam_is_caught_exactly() {
    // 2 apart across x = 0 (x = 0 and x = 98 in a cell of width 100), radii 1 + 1: they
    // touch, which is fine; one ulp more of radius and they overlap. Without the seam the
    // two are 98 apart.
    let touching = Packing::new(vec![disc(0.0, 30.0, 1.0), disc(98.0, 30.0, 1.0)]);
    touching.validate(&cell()).unwrap();
    let mut broken = touching.clone();
    broken.particles[1].r = f64::from_bits(1f64.to_bits() + 1);
    assert_eq!(
        broken.validate(&cell()),
        Err(PackingError::OverlapAcrossSeam {
            first: 0,
            second: 1,
            image_x: -1,
            image_y: 0,
        })
    );
    // The same discs in a rectangle with walls overlap nothing (the wall test fails
    // instead): the seam is what the periodic check adds.
    let walls = Domain::from_wkt("POLYGON ((0 0, 100 0, 100 60, 0 60, 0 0))").unwrap();
    assert!(!broken
        .violations(&walls)
        .iter()
        .any(|e| matches!(e, PackingError::Overlap { .. })));
}

#[test]
fn corner_images_and_own_images_are_caught() {
    // Across the corner: (0.5, 0.5) and (99.5, 59.5) are sqrt 2 apart.
    let corner = Packing::new(vec![disc(0.5, 0.5, 0.8), disc(99.5, 59.5, 0.8)]);
    assert_eq!(
        corner.validate(&cell()),
        Err(PackingError::OverlapAcrossSeam {
            first: 0,
            second: 1,
            image_x: -1,
            image_y: -1,
        })
    );
    // A disc taller than the cell overlaps its own image.
    let own = Packing::new(vec![disc(50.0, 30.0, 30.5)]);
    assert_eq!(
        own.validate(&cell()),
        Err(PackingError::OverlapAcrossSeam {
            first: 0,
            second: 0,
            image_x: 0,
            image_y: 1,
        })
    );
    // Exactly half the height: touches its image, fine.
    Packing::new(vec![disc(50.0, 30.0, 30.0)])
        .validate(&cell())
        .unwrap();
}

#[test]
fn a_centre_on_the_far_side_is_not_in_the_cell() {
    // The cell is half open: x = 100 is the image of x = 0, stored as 0.
    let p = Packing::new(vec![disc(100.0, 30.0, 1.0)]);
    assert!(matches!(
        p.validate(&cell()),
        Err(PackingError::CentreNotInside { index: 0, .. })
    ));
}

#[test]
fn many_random_discs_agree_with_a_brute_force_image_check() {
    use rand::{Rng, SeedableRng};
    let mut rng = rand_pcg::Pcg64::seed_from_u64(11);
    let d = cell();
    for _ in 0..20 {
        let ps: Vec<Particle> = (0..60)
            .map(|_| {
                disc(
                    rng.gen_range(0.0..100.0),
                    rng.gen_range(0.0..60.0),
                    rng.gen_range(0.5..4.0),
                )
            })
            .collect();
        let mut want = Vec::new();
        for i in 0..ps.len() {
            for j in i + 1..ps.len() {
                for a in -1i8..=1 {
                    for b in -1i8..=1 {
                        let (p, q) = (&ps[i], &ps[j]);
                        let dx = p.x - q.x - f64::from(a) * 100.0;
                        let dy = p.y - q.y - f64::from(b) * 60.0;
                        // Far from touching in floats: the brute force is safe there.
                        if dx.hypot(dy) < p.r + q.r - 1e-9 {
                            want.push((i, j));
                        }
                    }
                }
            }
        }
        let got: Vec<(usize, usize)> = Packing::new(ps)
            .violations(&d)
            .into_iter()
            .map(|e| match e {
                PackingError::Overlap { first, second }
                | PackingError::OverlapAcrossSeam { first, second, .. } => (first, second),
                e => panic!("{e}"),
            })
            .collect();
        assert_eq!(got, want);
    }
}

#[test]
fn bad_cells_are_typed_errors() {
    for (w, h) in [
        (0.0, 10.0),
        (10.0, -1.0),
        (f64::NAN, 10.0),
        (10.0, f64::INFINITY),
    ] {
        assert!(
            matches!(Domain::periodic(w, h), Err(DomainError::Period(_))),
            "{w} x {h}"
        );
    }
}

#[test]
fn the_advancing_front_packs_across_the_seams() {
    use powerpack::optimize::front::{run, FrontOptions};
    let d = Domain::periodic(900.0, 700.0).unwrap();
    let psd = powerpack::Psd::parse("paper").unwrap();
    let front = run(&d, &psd, &FrontOptions::default(), 3).unwrap();
    let p = Packing::new(front.discs);
    p.validate(&d).unwrap();
    // Discs straddle both seams: the cell is packed as a torus, not as a box.
    let (w, h) = (900.0, 700.0);
    let straddle_x = p.particles.iter().filter(|q| q.x < q.r || q.x > w - q.r);
    let straddle_y = p.particles.iter().filter(|q| q.y < q.r || q.y > h - q.r);
    assert!(straddle_x.count() >= 5 && straddle_y.count() >= 5);
    let porosity = 1.0 - p.disc_area() / (w * h);
    assert!(porosity < 0.25, "{porosity}");
}

#[test]
fn exports_write_the_periodic_cell() {
    use powerpack::io::export::{export_periodic, ExportError, Format};
    let d = cell();
    let p = Packing::new(vec![disc(1.0, 30.0, 1.0), disc(97.0, 30.0, 1.0)]);
    let files = export_periodic(&p, Format::Liggghts, 0.01, d.period()).unwrap();
    let data = &files[0].1;
    assert!(
        data.contains("0.0 1.0 xlo xhi") && data.contains("0.0 0.6 ylo yhi"),
        "{data}"
    );
    let script = &files[1].1;
    assert!(script.contains("boundary p p p"), "{script}");
    assert!(
        !script.contains("gravity") && !script.contains("wall/gran"),
        "{script}"
    );
    // Without the cell: walls, gravity, a box around the discs.
    let walls = &powerpack::io::export::export(&p, Format::Liggghts, 0.01).unwrap()[1].1;
    assert!(walls.contains("boundary f f p") && walls.contains("fix gravity"));
    let yade = export_periodic(&p, Format::Yade, 0.01, d.period()).unwrap();
    assert!(yade[0].1.contains("O.periodic = True"));
    assert_eq!(yade[1].0, "particles.yade.py");
    assert!(yade[1]
        .1
        .contains("O.cell.hSize = Matrix3(1.0, 0, 0, 0, 0.6, 0, 0, 0, 0.08)"));
    // A centre outside the cell cannot be exported as periodic.
    let outside = Packing::new(vec![disc(100.0, 30.0, 1.0)]);
    assert!(matches!(
        export_periodic(&outside, Format::Liggghts, 1.0, d.period()),
        Err(ExportError::OutsideCell { index: 0, .. })
    ));
}

/// Runs the binary and asserts a clean failure (exit status 2, `needle` in the message).
fn cli_fails(args: &[&str], needle: &str) {
    let out = std::process::Command::new(env!("CARGO_BIN_EXE_powerpack"))
        .args(args)
        .output()
        .unwrap();
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{args:?}: {err}");
    assert!(err.contains(needle), "{args:?}: `{err}` lacks `{needle}`");
    assert!(!err.contains("panicked"), "{args:?}: {err}");
}

#[test]
fn bad_periodic_cells_on_the_command_line_are_clear_errors() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().to_str().unwrap();
    for (spec, needle) in [
        ("0,100", "the width must be a finite number > 0"),
        ("100,-5", "the height must be a finite number > 0"),
        ("nan,100", "the width must be a finite number > 0"),
        ("100", "is not two numbers W,H"),
        ("100,abc", "is not two numbers W,H"),
    ] {
        cli_fails(
            &["sample", "--periodic", spec, "--quiet", "--out", out],
            needle,
        );
    }
    cli_fails(
        &[
            "sample",
            "bunny",
            "--periodic",
            "100,100",
            "--quiet",
            "--out",
            out,
        ],
        "one of them",
    );
    assert!(std::fs::read_dir(dir.path()).unwrap().next().is_none());
}

mod torus_triangulation {
    use powerpack::polygon::Period;
    use powerpack::power::{PeriodicError, PeriodicTriangulation, PeriodicVertex};
    use powerpack::predicates::{orient2d, power_test, Sign, WeightedPoint};
    use std::collections::HashMap;

    /// Every directed edge once, with its twin the other way: a closed surface.
    fn check_twins(t: &PeriodicTriangulation) {
        let mut edges: HashMap<(usize, usize, (i8, i8)), usize> = HashMap::new();
        for tri in t.triangles() {
            for k in 0..3 {
                let (a, b) = (tri[k], tri[(k + 1) % 3]);
                let rel = (b.image.0 - a.image.0, b.image.1 - a.image.1);
                *edges.entry((a.site, b.site, rel)).or_default() += 1;
            }
        }
        for (&(a, b, (i, j)), &n) in &edges {
            assert_eq!(n, 1, "edge {a} -> {b} {:?} twice", (i, j));
            assert_eq!(
                edges.get(&(b, a, (-i, -j))),
                Some(&1),
                "no twin of {a} -> {b}"
            );
        }
    }

    fn placed(t: &PeriodicTriangulation, v: PeriodicVertex) -> WeightedPoint {
        let (p, s) = (t.sites()[v.site], t.period());
        WeightedPoint::new(
            p.x + f64::from(v.image.0) * s.width,
            p.y + f64::from(v.image.1) * s.height,
            p.w,
        )
    }

    /// Each triangle counterclockwise as placed, and no image of any site strictly
    /// inside its power circle (the exact, unperturbed test).
    fn check_regular(t: &PeriodicTriangulation) {
        let s = t.period();
        for tri in t.triangles() {
            let [a, b, c] = tri.map(|v| placed(t, v));
            assert_eq!(
                orient2d(&a.position(), &b.position(), &c.position()),
                Sign::Positive
            );
            for (k, p) in t.sites().iter().enumerate() {
                for i in -2..=2 {
                    for j in -2..=2 {
                        let q = WeightedPoint::new(
                            p.x + f64::from(i) * s.width,
                            p.y + f64::from(j) * s.height,
                            p.w,
                        );
                        assert_ne!(power_test(&a, &b, &c, &q), Sign::Positive, "site {k}");
                    }
                }
            }
        }
    }

    #[test]
    fn random_weighted_sites_make_a_torus() {
        use rand::{Rng, SeedableRng};
        let mut rng = rand_pcg::Pcg64::seed_from_u64(4);
        let period = Period::new(100.0, 60.0).unwrap();
        // Integer coordinates: every image is exact.
        let sites: Vec<WeightedPoint> = (0..80)
            .map(|_| {
                WeightedPoint::new(
                    f64::from(rng.gen_range(0..100)),
                    f64::from(rng.gen_range(0..60)),
                    rng.gen_range(0.0..20.0),
                )
            })
            .collect();
        let t = PeriodicTriangulation::new(&sites, period).unwrap();
        assert_eq!(t.triangles().len(), 2 * (80 - t.hidden().len()));
        check_twins(&t);
        check_regular(&t);
        // Some triangles cross the seams.
        assert!(t
            .triangles()
            .iter()
            .any(|tri| tri.iter().any(|v| v.image != (0, 0))));
    }

    #[test]
    fn a_cocircular_grid_is_resolved_the_same_way_in_every_copy() {
        let period = Period::new(100.0, 80.0).unwrap();
        let sites: Vec<WeightedPoint> = (0..5)
            .flat_map(|i| {
                (0..4)
                    .map(move |j| WeightedPoint::new(20.0 * f64::from(i), 20.0 * f64::from(j), 0.0))
            })
            .collect();
        let t = PeriodicTriangulation::new(&sites, period).unwrap();
        assert_eq!(t.triangles().len(), 40);
        assert!(t.hidden().is_empty());
        check_twins(&t);
        check_regular(&t);
        // Mean degree 6 on a torus (E = 3 V).
        let degrees: usize = (0..20).map(|k| t.neighbours(k).len()).sum();
        assert_eq!(degrees, 6 * 20);
    }

    #[test]
    fn bad_sites_are_refused() {
        let period = Period::new(100.0, 80.0).unwrap();
        let outside = [WeightedPoint::new(100.0, 1.0, 0.0)];
        assert!(matches!(
            PeriodicTriangulation::new(&outside, period),
            Err(PeriodicError::OutsideCell { index: 0, .. })
        ));
        // 0.1 + 2^60 rounds: the image would not be exact.
        let wide = Period::new(2f64.powi(60), 1.0).unwrap();
        let sites = [
            WeightedPoint::new(0.1, 0.5, 0.0),
            WeightedPoint::new(3.0, 0.25, 0.0),
        ];
        assert!(matches!(
            PeriodicTriangulation::new(&sites, wide),
            Err(PeriodicError::InexactImage {
                index: 0,
                axis: "x"
            })
        ));
    }
}

mod sampler_on_a_torus {
    use super::*;
    use powerpack::{Psd, SampleError, SampleOptions};

    #[test]
    fn the_sampler_packs_a_periodic_cell_without_walls() {
        let psd = Psd::parse("paper").unwrap();
        // One attempt, few hand-out rounds: a quick run, not the densest.
        let mut options = SampleOptions::default().with_seed(1);
        options.attempts = 1;
        options.swaps = 20;
        let (w, h) = (1500.0, 1200.0);
        let d = Domain::periodic(w, h).unwrap();
        let run = powerpack::sample(&d, &psd, &options).unwrap();
        // The exact check with images, and the discs across both seams.
        run.packing.validate(&d).unwrap();
        assert_eq!(run.metrics.overlaps, 0);
        let ps = &run.packing.particles;
        assert!(ps.iter().filter(|q| q.x < q.r || q.x > w - q.r).count() >= 5);
        assert!(ps.iter().filter(|q| q.y < q.r || q.y > h - q.r).count() >= 5);
        // The compression works across the seams: denser than the front it starts from.
        let front = powerpack::optimize::front::run(
            &d,
            &psd,
            &powerpack::optimize::front::FrontOptions {
                pool: 48,
                ..Default::default()
            },
            1,
        )
        .unwrap();
        let front_porosity = 1.0 - Packing::new(front.discs).disc_area() / (w * h);
        assert!(
            run.metrics.porosity + 0.01 < front_porosity,
            "{} vs front {front_porosity}",
            run.metrics.porosity
        );
    }

    #[test]
    fn a_psd_too_coarse_for_the_cell_is_a_typed_error() {
        let psd = Psd::parse("paper").unwrap(); // diameter 300
        let d = Domain::periodic(1000.0, 590.0).unwrap();
        match powerpack::sample(&d, &psd, &SampleOptions::default()) {
            Err(SampleError::CellTooSmall(e)) => assert_eq!((e.diameter, e.half), (300.0, 295.0)),
            other => panic!("{:?}", other.map(|r| r.packing.len())),
        }
    }

    #[test]
    fn the_command_line_refuses_what_a_torus_cannot_do() {
        let dir = tempfile::tempdir().unwrap();
        let out = dir.path().to_str().unwrap();
        let base = ["sample", "--quiet", "--out", out, "--periodic"];
        let run = |extra: &[&str], needle: &str| {
            let args: Vec<&str> = base.iter().chain(extra).copied().collect();
            cli_fails(&args, needle);
        };
        run(&["500,3000"], "does not fit half the periodic cell");
        run(
            &["3000,3000", "--method", "paper"],
            "not offered on a periodic cell",
        );
        run(
            &["3000,3000", "--start", "diagram"],
            "not offered on a periodic cell",
        );
        run(&["3000,3000", "--porosity", "0.2"], "--porosity");
        run(&["3000,3000", "--method", "poisson"], "a baseline method");
        assert!(std::fs::read_dir(dir.path()).unwrap().next().is_none());
    }
}

#[test]
fn the_compression_pushes_apart_across_the_seam() {
    use powerpack::optimize::jamming::{compress, JamOptions};
    let d = Domain::periodic(200.0, 200.0).unwrap();
    // 6 apart across x = 0 (x = 2 and x = 196, the midpoint at x = -1), radii 2, allowed
    // to grow to 8: they meet only across the seam and push each other apart
    // symmetrically about that midpoint, to x = 7 and x = -9 (191). Walls at the seam
    // would hold them at 8 and 192 instead.
    let mut ps = vec![
        Particle::new(2.0, 100.0, 2.0, 8.0),
        Particle::new(196.0, 100.0, 2.0, 8.0),
    ];
    compress(&mut ps, &d, &[8.0, 8.0], &JamOptions::default());
    assert!(ps.iter().all(|p| p.r > 7.9), "{ps:?}");
    assert!(
        (ps[0].x - 7.0).abs() < 0.2 && (ps[1].x - 191.0).abs() < 0.2,
        "{ps:?}"
    );
    assert!(ps.iter().all(|p| (p.y - 100.0).abs() < 1e-6), "{ps:?}");
    let gap = (ps[0].x - ps[1].x).rem_euclid(200.0);
    assert!(gap >= (ps[0].r + ps[1].r) * (1.0 - 0.002), "{ps:?}");
}
