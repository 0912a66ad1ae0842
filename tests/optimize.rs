//! Public-API tests of the optimize layer's building blocks (PSD, packing validation,
//! metrics) and of the particle and plot formats.

use powerpack::io::particles::{parse_csv, write_csv, ParticlesError};
use powerpack::io::plots::{history_csv, history_svg, packing_svg, psd_svg, HistoryRow};
use powerpack::optimize::psd::Location;
use powerpack::optimize::{
    measure, BoundaryIndex, Packing, PackingError, Particle, Psd, PsdError, PRESETS,
};
use powerpack::polygon::{Containment, Domain};
use powerpack::predicates::{disc_separation, Point2, Sign};
use powerpack::skeleton::disc_inside_polygon;
use rand::{Rng, SeedableRng};
use rand_pcg::Pcg64;

fn next_up(v: f64) -> f64 {
    assert!(v > 0.0);
    f64::from_bits(v.to_bits() + 1)
}

fn square(side: f64) -> Domain {
    let p = Point2::new;
    Domain::new(
        vec![p(0.0, 0.0), p(side, 0.0), p(side, side), p(0.0, side)],
        vec![],
    )
    .unwrap()
}

fn rng(seed: u64) -> Pcg64 {
    Pcg64::seed_from_u64(seed)
}

// ---------------------------------------------------------------- PSD: parsing

#[test]
fn every_preset_parses_and_prints_canonically() {
    assert_eq!(
        PRESETS.iter().map(|(n, _)| *n).collect::<Vec<_>>(),
        ["paper", "small-rich", "mono40", "uniform", "trimodal"]
    );
    for (name, spec) in PRESETS {
        let by_name = Psd::parse(name).unwrap();
        let by_spec = Psd::parse(spec).unwrap();
        assert_eq!(by_name, by_spec, "{name}");
        assert_eq!(by_name.to_string(), *spec, "{name}");
        assert_eq!(Psd::parse(&by_name.to_string()).unwrap(), by_name);
        let total: f64 = by_name.bins().iter().map(|b| b.2).sum();
        assert!((total - 1.0).abs() < 1e-12);
    }
    let paper = Psd::parse("paper").unwrap();
    assert_eq!(
        paper.bins(),
        vec![(20.0, 30.0, 0.5), (30.0, 80.0, 0.4), (80.0, 150.0, 0.1)]
    );
    assert_eq!(
        Psd::parse("small-rich").unwrap().bins(),
        vec![(20.0, 30.0, 0.7), (30.0, 80.0, 0.2), (80.0, 150.0, 0.1)]
    );
    let mono = Psd::parse("mono40").unwrap();
    assert_eq!((mono.min_radius(), mono.max_radius()), (40.0, 40.0));
    assert_eq!(mono.quantile(0.0), 40.0);
    assert_eq!(mono.quantile(0.7), 40.0);
    assert_eq!((mono.cdf_left(40.0), mono.cdf(40.0)), (0.0, 1.0));
    let mut g = rng(1);
    assert!((0..100).all(|_| mono.sample(&mut g) == 40.0));
    assert_eq!(
        Psd::parse("uniform").unwrap().bins(),
        vec![(20.0, 150.0, 1.0)]
    );
    let tri = Psd::parse("trimodal").unwrap();
    assert_eq!(tri.bins().len(), 3);
    assert_eq!((tri.min_radius(), tri.max_radius()), (20.0, 135.0));
}

#[test]
fn specs_tolerate_spaces_order_and_exponents() {
    let a = Psd::parse(" 0.1 : 80 - 150 , 0.5:20-30,0.4:3e1-8e1 ").unwrap();
    assert_eq!(a, Psd::parse("paper").unwrap());
    // Within 1e-9 of 1 is accepted.
    assert!(Psd::parse("0.5:20-30,0.5000000005:30-40").is_ok());
    let bins = Psd::from_bins(&[(30.0, 80.0, 0.4), (20.0, 30.0, 0.5), (80.0, 150.0, 0.1)]);
    assert_eq!(bins.unwrap(), Psd::parse("paper").unwrap());
    assert!(matches!(
        Psd::from_bins(&[(20.0, 30.0, 1.0), (25.0, 26.0, 0.0), (10.0, 5.0, 0.0)]),
        Err(PsdError::InvertedInterval { interval: 3, .. })
    ));
    let parsed: Psd = "uniform".parse().unwrap();
    assert_eq!(parsed.bins(), vec![(20.0, 150.0, 1.0)]);
    // A zero probability is dropped.
    let z = Psd::parse("0:1-2,1:20-30").unwrap();
    assert_eq!(z.to_string(), "1:20-30");
}

fn err(spec: &str) -> PsdError {
    Psd::parse(spec).expect_err(spec)
}

#[test]
fn each_spec_error_says_why() {
    let e = err("0.5:20-30,0.4:30-80");
    assert!(matches!(e, PsdError::ProbabilitySum { sum } if (sum - 0.9).abs() < 1e-15));
    assert!(e.to_string().contains("sum to 0.9"), "{e}");
    assert!(e.to_string().contains("must sum to 1"), "{e}");

    let e = err("0.5:30-20,0.5:30-40");
    assert!(matches!(
        e,
        PsdError::InvertedInterval { interval: 1, lo, hi } if lo == 30.0 && hi == 20.0
    ));
    assert_eq!(
        e.to_string(),
        "interval 1 (30-20) is inverted: its lower end is above its upper end"
    );

    let e = err("0.5:20-30,,0.5:30-40");
    assert!(
        matches!(
            e,
            PsdError::Syntax {
                line: 1,
                column: 11,
                ..
            }
        ),
        "{e:?}"
    );
    assert!(
        e.to_string().contains("expected an interval `p:lo-hi`"),
        "{e}"
    );

    let e = err("0.5:20-30,0.5:abc");
    assert!(matches!(e, PsdError::Syntax { column: 11, .. }), "{e:?}");
    assert!(e.to_string().contains("`abc`"), "{e}");
    let e = err("0.5:20-30,0.5 30-40");
    assert!(matches!(e, PsdError::Syntax { column: 11, .. }), "{e:?}");
    let e = err("0.5:20-30,x:30-40");
    assert!(e.to_string().contains("a probability"), "{e}");

    let e = err("1:-5-10");
    assert!(matches!(
        e,
        PsdError::BadRadius { location: Location::Interval(1), value } if value == -5.0
    ));
    assert_eq!(
        e.to_string(),
        "interval 1: radius -5 is not a positive finite number"
    );
    assert!(matches!(err("1:20-inf"), PsdError::BadRadius { value, .. } if value.is_infinite()));
    assert!(matches!(err("1:NaN-30"), PsdError::BadRadius { value, .. } if value.is_nan()));
    assert!(matches!(err("1:0-30"), PsdError::BadRadius { .. }));

    let e = err("1.5:20-30,-0.5:30-40");
    assert!(matches!(e, PsdError::BadProbability { interval: 1, .. }));
    assert!(e.to_string().contains("probability 1.5"), "{e}");

    let e = err("0.5:30-50,0.5:20-40");
    assert!(
        matches!(
            e,
            PsdError::Overlap {
                first: 1,
                second: 2,
                ..
            }
        ),
        "{e:?}"
    );
    assert!(
        e.to_string()
            .contains("intervals 1 (30-50) and 2 (20-40) overlap"),
        "{e}"
    );
    assert!(matches!(
        err("0.5:40-40,0.5:40-40"),
        PsdError::Overlap { .. }
    ));
    assert!(matches!(
        err("0.5:20-40,0.5:30-30"),
        PsdError::Overlap { .. }
    ));
    // Touching is fine, a point mass at a shared end too.
    assert!(Psd::parse("0.4:20-30,0.2:30-30,0.4:30-40").is_ok());

    let e = err("bogus");
    assert!(matches!(&e, PsdError::UnknownPreset { name, .. } if name == "bogus"));
    assert!(
        e.to_string()
            .contains("known presets: paper, small-rich, mono40, uniform, trimodal"),
        "{e}"
    );
    assert!(matches!(err("   "), PsdError::Empty { .. }));
}

#[test]
fn cdf_csv_is_a_piecewise_linear_cdf() {
    let text = "radius,F\n# the paper's PSD as a CDF\n20,0\n30,0.5\n\n80,0.9\n150,1\n";
    let psd = Psd::from_cdf_csv(text).unwrap();
    let paper = Psd::parse("paper").unwrap();
    for (a, b) in psd.bins().iter().zip(paper.bins()) {
        assert_eq!((a.0, a.1), (b.0, b.1));
        assert!((a.2 - b.2).abs() < 1e-15);
    }
    for r in [10.0, 20.0, 25.0, 30.0, 55.5, 80.0, 100.0, 150.0, 200.0] {
        assert!((psd.cdf(r) - paper.cdf(r)).abs() < 1e-15, "{r}");
    }
    // Flat stretches are gaps, repeated radii are jumps.
    let gap = Psd::from_cdf_csv("10 0\n20 0.5\n30 0.5\n40 0.5\n40 0.75\n50 1").unwrap();
    assert_eq!(
        gap.bins(),
        vec![(10.0, 20.0, 0.5), (40.0, 40.0, 0.25), (40.0, 50.0, 0.25)]
    );
    assert_eq!(gap.cdf(25.0), 0.5);
    assert_eq!(gap.quantile(0.6), 40.0);
}

#[test]
fn each_cdf_error_says_why() {
    let e = Psd::from_cdf_csv("10,0\n20,0.6\n30,0.5\n40,1\n").unwrap_err();
    assert!(
        matches!(
            e,
            PsdError::CdfNotMonotone {
                line: 3,
                what: "F",
                ..
            }
        ),
        "{e:?}"
    );
    assert_eq!(
        e.to_string(),
        "line 3: F decreases from 0.6 to 0.5; a CDF must be non-decreasing"
    );
    let e = Psd::from_cdf_csv("10,0\n30,0.5\n20,1\n").unwrap_err();
    assert!(matches!(
        e,
        PsdError::CdfNotMonotone {
            line: 3,
            what: "the radius",
            ..
        }
    ));
    let e = Psd::from_cdf_csv("10,0\n20,0.9\n").unwrap_err();
    assert!(matches!(e, PsdError::CdfEnd { line: 2, value } if value == 0.9));
    assert!(e.to_string().contains("must end at F = 1"), "{e}");
    let e = Psd::from_cdf_csv("10,0.1\n20,1\n").unwrap_err();
    assert!(matches!(e, PsdError::CdfStart { line: 1, .. }));
    let e = Psd::from_cdf_csv("r,F\n-1,0\n20,1\n").unwrap_err();
    assert!(matches!(
        e,
        PsdError::BadRadius {
            location: Location::Line(2),
            ..
        }
    ));
    assert!(e.to_string().starts_with("line 2: radius -1"), "{e}");
    let e = Psd::from_cdf_csv("10,0\n20,x\n").unwrap_err();
    assert!(
        matches!(
            e,
            PsdError::Syntax {
                line: 2,
                column: 4,
                ..
            }
        ),
        "{e:?}"
    );
    let e = Psd::from_cdf_csv("10,0,3\n").unwrap_err();
    assert!(matches!(e, PsdError::Syntax { line: 1, .. }));
    assert!(matches!(
        Psd::from_cdf_csv("10,0\n").unwrap_err(),
        PsdError::Empty { .. }
    ));
    assert!(matches!(
        Psd::from_cdf_csv("").unwrap_err(),
        PsdError::Empty { .. }
    ));
}

#[test]
fn from_file_picks_the_format() {
    let dir = tempfile::tempdir().unwrap();
    let csv = dir.path().join("psd.csv");
    std::fs::write(&csv, "radius,F\n20,0\n30,1\n").unwrap();
    assert_eq!(
        Psd::from_file(&csv).unwrap().bins(),
        vec![(20.0, 30.0, 1.0)]
    );
    let spec = dir.path().join("psd.txt");
    std::fs::write(&spec, "# paper\n0.5:20-30,\n0.4:30-80\n0.1:80-150\n").unwrap();
    assert_eq!(Psd::from_file(&spec).unwrap(), Psd::parse("paper").unwrap());
    let preset = dir.path().join("preset.psd");
    std::fs::write(&preset, "mono40\n").unwrap();
    assert_eq!(
        Psd::from_file(&preset).unwrap(),
        Psd::parse("mono40").unwrap()
    );
    let e = Psd::from_file(dir.path().join("missing.csv")).unwrap_err();
    assert!(matches!(e, PsdError::Io { .. }));
    assert!(e.to_string().contains("missing.csv"), "{e}");
}

// ---------------------------------------------------------------- PSD: sampling

#[test]
fn sampled_bin_fractions_follow_the_spec() {
    for (name, _) in PRESETS {
        let psd = Psd::parse(name).unwrap();
        let draws: Vec<f64> = {
            let mut g = rng(2024);
            (0..100_000).map(|_| psd.sample(&mut g)).collect()
        };
        let again: Vec<f64> = {
            let mut g = rng(2024);
            (0..100_000).map(|_| psd.sample(&mut g)).collect()
        };
        assert_eq!(draws, again, "{name}: deterministic for a seed");
        assert!(draws
            .iter()
            .all(|&r| r >= psd.min_radius() && r <= psd.max_radius()));
        let fractions = psd.bin_fractions(&draws);
        for (f, p) in fractions.iter().zip(psd.bin_probabilities()) {
            assert!(
                (f - p).abs() < 0.01,
                "{name}: fraction {f} vs probability {p}"
            );
        }
        assert!((fractions.iter().sum::<f64>() - 1.0).abs() < 1e-12);
    }
    let psd = Psd::parse("paper").unwrap();
    let a: Vec<f64> = (0..10).map(|_| psd.sample(&mut rng(1))).collect();
    let b: Vec<f64> = (0..10).map(|_| psd.sample(&mut rng(2))).collect();
    assert_ne!(a, b);
}

#[test]
fn quantile_and_cdf_are_inverse() {
    for spec in [
        "paper",
        "trimodal",
        "uniform",
        "0.3:1-1,0.2:2-3,0.5:10-10",
        "0.25:1e-3-2e-3,0.75:0.5-7",
    ] {
        let psd = Psd::parse(spec).unwrap();
        for k in 0..=1000 {
            let u = k as f64 / 1000.0;
            let r = psd.quantile(u);
            // The generalised inverse: cdf(q(u)) >= u >= cdf_left(q(u)).
            assert!(psd.cdf(r) >= u - 1e-12, "{spec} u={u} r={r}");
            assert!(psd.cdf_left(r) <= u + 1e-12, "{spec} u={u} r={r}");
        }
        for (lo, hi, _) in psd.bins() {
            // (lo, hi]: at the start of a piece after a gap the generalised inverse
            // returns the gap's start instead.
            for k in 1..=100 {
                let r = lo + (hi - lo) * k as f64 / 100.0;
                let back = psd.quantile(psd.cdf(r));
                if lo < hi {
                    assert!((back - r).abs() <= 1e-9 * r, "{spec} r={r} back={back}");
                } else {
                    assert_eq!(back, r);
                }
            }
        }
        assert_eq!(psd.quantile(0.0), psd.min_radius());
        assert_eq!(psd.quantile(1.0), psd.max_radius());
        assert_eq!(psd.cdf(psd.max_radius()), 1.0);
        assert_eq!(psd.cdf(psd.min_radius() * 0.5), 0.0);
    }
    let paper = Psd::parse("paper").unwrap();
    assert_eq!(paper.quantile(0.25), 25.0);
    assert!((paper.quantile(0.7) - 55.0).abs() < 1e-12);
    assert!((paper.cdf(55.0) - 0.7).abs() < 1e-15);
    assert!(paper.quantile(f64::NAN).is_nan());
    assert_eq!(paper.quantile(-1.0), 20.0);
    assert_eq!(paper.quantile(2.0), 150.0);
}

#[test]
fn mean_disc_area_matches_monte_carlo() {
    let pi = std::f64::consts::PI;
    let mono = Psd::parse("mono40").unwrap();
    assert!((mono.mean_disc_area() - pi * 1600.0).abs() < 1e-9);
    let u = Psd::parse("1:0.5-1.5").unwrap();
    // E[r^2] for r uniform in [0.5, 1.5] is (0.25 + 0.75 + 2.25) / 3.
    assert!((u.mean_disc_area() - pi * 3.25 / 3.0).abs() < 1e-12);
    for (name, _) in PRESETS {
        let psd = Psd::parse(name).unwrap();
        let mut g = rng(99);
        let n = 400_000;
        let mc: f64 = (0..n)
            .map(|_| {
                let r = psd.sample(&mut g);
                pi * r * r
            })
            .sum::<f64>()
            / n as f64;
        let exact = psd.mean_disc_area();
        assert!(
            ((mc - exact) / exact).abs() < 0.01,
            "{name}: Monte Carlo {mc} vs {exact}"
        );
    }
}

// ---------------------------------------------------------------- packings

fn packing(discs: &[(f64, f64, f64)]) -> Packing {
    Packing::new(
        discs
            .iter()
            .map(|&(x, y, r)| Particle::new(x, y, r, r))
            .collect(),
    )
}

#[test]
fn touching_discs_are_valid_and_a_one_ulp_overlap_is_not() {
    let d = square(10.0);
    let touching = packing(&[(5.0, 5.0, 1.0), (7.0, 5.0, 1.0)]);
    assert_eq!(touching.validate(&d), Ok(()));
    // A 3-4-5 contact: centres (3, 3) and (6, 7) at distance exactly 5 = 2 + 3.
    let d20 = square(20.0);
    assert_eq!(
        disc_separation(&Point2::new(3.0, 3.0), 2.0, &Point2::new(6.0, 7.0), 3.0),
        Sign::Zero
    );
    let diag = packing(&[(3.0, 3.0, 2.0), (6.0, 7.0, 3.0)]);
    assert_eq!(diag.validate(&d20), Ok(()));

    let bad = packing(&[(5.0, 5.0, 1.0), (7.0, 5.0, next_up(1.0))]);
    let e = bad.validate(&d).unwrap_err();
    assert_eq!(
        e,
        PackingError::Overlap {
            first: 0,
            second: 1
        }
    );
    let msg = e.to_string();
    assert!(
        msg.contains("particles 0 and 1 overlap") && msg.contains("this is a bug"),
        "{msg}"
    );
    let bad = packing(&[(6.0, 7.0, next_up(3.0)), (9.0, 9.0, 0.5), (3.0, 3.0, 2.0)]);
    assert_eq!(
        bad.validate(&d20),
        Err(PackingError::Overlap {
            first: 0,
            second: 2
        })
    );
}

#[test]
fn a_disc_poking_out_by_one_ulp_is_caught() {
    let d = square(10.0);
    // Touching the side x = 0 and, with a 3-4-5 edge below, a slanted edge.
    assert_eq!(packing(&[(1.0, 5.0, 1.0)]).validate(&d), Ok(()));
    let e = packing(&[(2.0, 2.0, 0.5), (1.0, 5.0, next_up(1.0))])
        .validate(&d)
        .unwrap_err();
    assert_eq!(
        e,
        PackingError::Protrudes {
            index: 1,
            ring: 0,
            edge: 3
        }
    );
    assert!(e.to_string().contains("particle 1 crosses"), "{e}");
    assert!(e.to_string().contains("this is a bug"), "{e}");

    let p = Point2::new;
    let slanted = Domain::new(
        vec![
            p(0.0, 0.0),
            p(8.0, 6.0),
            p(8.0, 30.0),
            p(-20.0, 30.0),
            p(-20.0, 0.0),
        ],
        vec![],
    )
    .unwrap();
    // (1, 7) is at distance exactly 5 from the edge (0,0)-(8,6), foot (4, 3).
    assert_eq!(packing(&[(1.0, 7.0, 5.0)]).validate(&slanted), Ok(()));
    assert_eq!(
        packing(&[(1.0, 7.0, next_up(5.0))]).validate(&slanted),
        Err(PackingError::Protrudes {
            index: 0,
            ring: 0,
            edge: 0
        })
    );

    // A hole: ring 1. Centres on the boundary or outside are caught too.
    let holed =
        Domain::from_wkt("POLYGON ((0 0, 10 0, 10 10, 0 10), (4 4, 6 4, 6 6, 4 6))").unwrap();
    assert_eq!(packing(&[(5.0, 7.0, 1.0)]).validate(&holed), Ok(()));
    let e = packing(&[(5.0, 7.0, next_up(1.0))])
        .validate(&holed)
        .unwrap_err();
    assert!(
        matches!(
            e,
            PackingError::Protrudes {
                index: 0,
                ring: 1,
                ..
            }
        ),
        "{e:?}"
    );
    let e = packing(&[(5.0, 5.0, 0.5)]).validate(&holed).unwrap_err();
    assert!(matches!(
        e,
        PackingError::CentreNotInside {
            index: 0,
            containment: Containment::Outside,
            ..
        }
    ));
    let e = packing(&[(1.0, 1.0, 0.5), (0.0, 5.0, 0.5)])
        .validate(&holed)
        .unwrap_err();
    assert!(matches!(e, PackingError::CentreNotInside { index: 1, .. }));
    assert!(
        e.to_string().contains("on the boundary of the domain"),
        "{e}"
    );
}

#[test]
fn invalid_values_are_rejected() {
    let d = square(10.0);
    for (x, y, r, t) in [
        (f64::NAN, 1.0, 1.0, 1.0),
        (1.0, f64::INFINITY, 1.0, 1.0),
        (5.0, 5.0, 0.0, 1.0),
        (5.0, 5.0, -1.0, 1.0),
        (5.0, 5.0, 1.0, 0.0),
        (5.0, 5.0, 1e-200, 1.0),
    ] {
        let p = Packing::new(vec![
            Particle::new(2.0, 2.0, 1.0, 1.0),
            Particle::new(x, y, r, t),
        ]);
        let e = p.validate(&d).unwrap_err();
        assert!(
            matches!(e, PackingError::InvalidValue { index: 1, .. }),
            "{e:?}"
        );
        assert!(e.to_string().starts_with("particle 1:"), "{e}");
    }
}

#[test]
fn shrink_to_valid_fixes_rounding_level_violations_only() {
    let d = square(10.0);
    let mut p = packing(&[
        (5.0, 5.0, 1.0),
        (7.0, 5.0, next_up(1.0)),
        (1.0, 8.0, next_up(1.0)),
    ]);
    let report = p.shrink_to_valid(&d);
    assert!(report.valid);
    assert_eq!(
        (report.particles_shrunk, report.max_ulps, report.unresolved),
        (3, 1, 0)
    );
    assert!(report.max_relative_shrink > 0.0 && report.max_relative_shrink < 1e-15);
    assert_eq!(p.validate(&d), Ok(()));
    assert_eq!(p.particles[1].r, 1.0);
    assert_eq!(p.particles[2].r, 1.0);
    assert!(p.particles[0].r < 1.0);

    // Nothing to do.
    let mut ok = packing(&[(5.0, 5.0, 1.0)]);
    let report = ok.shrink_to_valid(&d);
    assert!(report.valid);
    assert_eq!(report.particles_shrunk, 0);
    assert_eq!(report.max_relative_shrink, 0.0);

    // A real overlap is a bug: reported, radii restored.
    let mut real = packing(&[(5.0, 5.0, 1.0), (6.9, 5.0, 1.0)]);
    let before = real.clone();
    let report = real.shrink_to_valid(&d);
    assert!(!report.valid);
    assert_eq!((report.particles_shrunk, report.unresolved), (0, 1));
    assert_eq!(real, before);
    let e = real.try_shrink_to_valid(&d).unwrap_err();
    assert_eq!(
        e,
        PackingError::Overlap {
            first: 0,
            second: 1
        }
    );
    assert_eq!(real, before);
    // So is a centre outside.
    let mut out = packing(&[(-1.0, 5.0, 0.5)]);
    assert!(matches!(
        out.try_shrink_to_valid(&d),
        Err(PackingError::CentreNotInside { .. })
    ));
    assert!(!out.shrink_to_valid(&d).valid);
}

/// Random discs (no rejection), some overlapping, some poking out.
fn random_discs(domain: &Domain, n: usize, seed: u64) -> Packing {
    let (lo, hi) = domain.bbox();
    let mut g = rng(seed);
    Packing::new(
        (0..n)
            .map(|_| {
                let r = if g.gen_bool(0.1) {
                    g.gen_range(20.0..80.0)
                } else {
                    g.gen_range(2.0..12.0)
                };
                Particle::new(g.gen_range(lo.x..hi.x), g.gen_range(lo.y..hi.y), r, r)
            })
            .collect(),
    )
}

/// Random sequential addition: a valid packing by construction (exact tests).
fn rsa(domain: &Domain, psd: &Psd, attempts: usize, seed: u64) -> Packing {
    let index = BoundaryIndex::new(domain);
    let (lo, hi) = domain.bbox();
    let mut g = rng(seed);
    let mut ps: Vec<Particle> = Vec::new();
    for _ in 0..attempts {
        let r = psd.sample(&mut g);
        let c = Point2::new(g.gen_range(lo.x..hi.x), g.gen_range(lo.y..hi.y));
        if index.disc_inside(&c, r)
            && ps
                .iter()
                .all(|q| disc_separation(&c, r, &q.centre(), q.r) != Sign::Negative)
        {
            ps.push(Particle::new(c.x, c.y, r, r * 1.1));
        }
    }
    Packing::new(ps)
}

#[test]
fn cell_list_and_boundary_index_agree_with_brute_force() {
    for name in ["bunny", "teapot"] {
        let d = Domain::embedded(name).unwrap();
        let p = random_discs(&d, 3000, 7);
        let v = p.violations(&d);
        let overlaps: Vec<(usize, usize)> = v
            .iter()
            .filter_map(|e| match e {
                PackingError::Overlap { first, second } => Some((*first, *second)),
                _ => None,
            })
            .collect();
        let mut brute = Vec::new();
        for i in 0..p.len() {
            for j in i + 1..p.len() {
                let (a, b) = (&p.particles[i], &p.particles[j]);
                if disc_separation(&a.centre(), a.r, &b.centre(), b.r) == Sign::Negative {
                    brute.push((i, j));
                }
            }
        }
        assert!(!brute.is_empty());
        assert_eq!(overlaps, brute, "{name}");
        let outside: Vec<usize> = v
            .iter()
            .filter_map(|e| match e {
                PackingError::CentreNotInside { index, .. }
                | PackingError::Protrudes { index, .. } => Some(*index),
                _ => None,
            })
            .collect();
        let brute_out: Vec<usize> = (0..p.len())
            .filter(|&i| {
                let q = &p.particles[i];
                !disc_inside_polygon(d.outer(), d.holes(), &q.centre(), q.r)
                    || d.contains(&q.centre()) != Containment::Inside
            })
            .collect();
        assert!(!brute_out.is_empty());
        assert_eq!(outside, brute_out, "{name}");
    }
}

#[test]
fn random_sequential_addition_packings_validate() {
    let psd = Psd::parse("paper").unwrap();
    for name in ["bunny", "teapot"] {
        let d = Domain::embedded(name).unwrap();
        let p = rsa(&d, &psd, 4000, 3);
        assert!(p.len() > 100, "{name}: {}", p.len());
        assert_eq!(p.validate(&d), Ok(()), "{name}");
    }
}

// ---------------------------------------------------------------- metrics

#[test]
fn metrics_on_a_hand_computed_example() {
    let d = square(10.0);
    let psd = Psd::parse("0.5:1-2,0.5:2-3").unwrap();
    let p = Packing::new(vec![
        Particle::new(2.0, 2.0, 1.0, 1.0),
        Particle::new(6.0, 6.0, 2.0, 2.5),
        Particle::new(2.0, 7.0, 1.5, 1.5),
        Particle::new(8.0, 2.0, 0.5, 1.0),
    ]);
    let m = measure(&p, &d, &psd);
    let pi = std::f64::consts::PI;
    let close = |a: f64, b: f64| (a - b).abs() < 1e-14;
    assert_eq!(m.count, 4);
    assert!(close(m.porosity, 1.0 - 7.5 * pi / 100.0), "{}", m.porosity);
    // Size errors 0, -0.2, 0, -0.5.
    assert!(close(m.rmspe, (0.29f64 / 4.0).sqrt()), "{}", m.rmspe);
    // Radii 1 and 1.5 in [1, 2), 2 in [2, 3], 0.5 in none.
    assert_eq!(m.bin_fractions, vec![0.5, 0.25]);
    assert!(close(m.bin_rmspe, 0.125f64.sqrt()), "{}", m.bin_rmspe);
    // Empirical CDF 0.5 at r = 1 where F(1) = 0.
    assert!(close(m.ks, 0.5), "{}", m.ks);
    assert_eq!(m.smallest_over_min, 0.25);
    assert_eq!((m.overlaps, m.outside, m.invalid), (0, 0, 0));
    assert_eq!(m.max_relative_overlap, 0.0);
    assert!(close(m.mean_radius, 1.25));

    let mut q = p.clone();
    // Centre distance 2.5 to the radius-2 disc: overlap 0.5, relative to r = 1.
    q.particles.push(Particle::new(8.5, 6.0, 1.0, 1.0));
    q.particles.push(Particle::new(9.5, 9.5, 1.0, 1.0));
    let m = measure(&q, &d, &psd);
    assert_eq!((m.count, m.overlaps, m.outside), (6, 1, 1));
    assert!(
        close(m.max_relative_overlap, 0.5),
        "{}",
        m.max_relative_overlap
    );
    let json = serde_json::to_string(&m).unwrap();
    assert!(
        json.contains("\"porosity\":") && json.contains("\"overlaps\":1"),
        "{json}"
    );

    let empty = measure(&Packing::default(), &d, &psd);
    assert_eq!(
        (empty.count, empty.porosity, empty.ks, empty.rmspe),
        (0, 1.0, 1.0, 0.0)
    );
    assert!(serde_json::to_string(&empty)
        .unwrap()
        .find("null")
        .is_none());
}

// ---------------------------------------------------------------- formats

#[test]
fn particles_csv_round_trips_bit_for_bit() {
    let mut g = rng(11);
    let mut ps = vec![
        Particle::new(0.1, 1.0 / 3.0, 1e-7, 2.5e-308),
        Particle::new(-123456789.123, 1e20, 5e-324, 1.0),
        Particle::new(-0.0, 0.0, f64::MAX, f64::MIN_POSITIVE),
    ];
    ps.extend((0..500).map(|_| {
        Particle::new(
            g.gen_range(-3000.0..3000.0),
            g.gen::<f64>() * 1e-3,
            g.gen_range(1.0..100.0),
            g.gen_range(1.0..100.0),
        )
    }));
    let p = Packing::new(ps);
    let text = write_csv(&p);
    assert!(text.starts_with("x,y,r,target_r\n"));
    assert_eq!(text.lines().count(), p.len() + 1);
    let back = parse_csv(&text).unwrap();
    assert_eq!(back.len(), p.len());
    for (a, b) in p.particles.iter().zip(&back.particles) {
        for (u, v) in [(a.x, b.x), (a.y, b.y), (a.r, b.r), (a.target_r, b.target_r)] {
            assert_eq!(u.to_bits(), v.to_bits());
        }
    }
    assert_eq!(write_csv(&back), text);
    let e = parse_csv("x,y,r,target_r\n1,2,3,4\n1,2,nan,4\n").unwrap_err();
    assert!(
        matches!(
            e,
            ParticlesError::NotFinite {
                line: 3,
                field: "r",
                ..
            }
        ),
        "{e:?}"
    );
    assert!(e.to_string().starts_with("line 3"), "{e}");
}

/// Checks that tags are balanced (a light XML well-formedness test) and returns the
/// element names in order.
fn check_xml(svg: &str) -> Vec<String> {
    let mut stack: Vec<String> = Vec::new();
    let mut names = Vec::new();
    let mut rest = svg;
    while let Some(k) = rest.find('<') {
        rest = &rest[k..];
        let end = rest.find('>').expect("unterminated tag");
        let tag = &rest[1..end];
        assert_eq!(
            tag.matches('"').count() % 2,
            0,
            "unbalanced quotes in <{tag}>"
        );
        assert!(!tag.contains('<'), "nested < in <{tag}>");
        if let Some(name) = tag.strip_prefix('/') {
            assert_eq!(
                stack.pop().as_deref(),
                Some(name.trim()),
                "mismatched </{name}>"
            );
        } else if !tag.starts_with('?') && !tag.starts_with('!') {
            let name: String = tag
                .chars()
                .take_while(|c| c.is_ascii_alphanumeric())
                .collect();
            assert!(!name.is_empty(), "bad tag <{tag}>");
            names.push(name.clone());
            if !tag.ends_with('/') {
                stack.push(name);
            }
        }
        rest = &rest[end + 1..];
    }
    assert!(stack.is_empty(), "unclosed: {stack:?}");
    assert_eq!(names.first().map(String::as_str), Some("svg"));
    for bad in ["NaN", "inf"] {
        assert!(!svg.contains(bad), "{bad} in the SVG");
    }
    names
}

#[test]
fn svgs_are_balanced_and_draw_one_circle_per_particle() {
    let psd = Psd::parse("paper").unwrap();
    for name in ["bunny", "teapot"] {
        let d = Domain::embedded(name).unwrap();
        let p = rsa(&d, &psd, 1500, 5);
        let svg = packing_svg(&d, &p);
        let names = check_xml(&svg);
        assert_eq!(names.iter().filter(|n| *n == "circle").count(), p.len());
        // One subpath per ring.
        assert_eq!(svg.matches('Z').count(), 1 + d.holes().len());
        assert_eq!(packing_svg(&d, &p), svg, "deterministic");

        let s = psd_svg(&psd, &p);
        let names = check_xml(&s);
        assert_eq!(names.iter().filter(|n| *n == "polyline").count(), 4);
        assert!(s.contains("target CDF") && s.contains("KS ="));
    }
    let d = square(10.0);
    check_xml(&packing_svg(&d, &Packing::default()));
    check_xml(&packing_svg(&d, &packing(&[(5.0, 5.0, 1.0)])));
    check_xml(&psd_svg(
        &Psd::parse("mono40").unwrap(),
        &Packing::default(),
    ));

    let rows: Vec<HistoryRow> = (0..300)
        .map(|i| HistoryRow {
            iteration: i,
            porosity: 0.5 * (-(i as f64) / 100.0).exp() + 0.15,
            loss: if i == 7 {
                f64::NAN
            } else {
                1.0 / (1.0 + i as f64)
            },
            particles: 100 + 10 * (i / 50),
            appended: if i > 0 && i % 50 == 0 { 10 } else { 0 },
        })
        .collect();
    let h = history_svg(&rows);
    let names = check_xml(&h);
    assert_eq!(names.iter().filter(|n| *n == "polyline").count(), 3);
    // Five appends, marked in each of the three panels.
    assert_eq!(h.matches("class=\"append\"").count(), 15);
    assert!(h.contains("iteration 100: 10 sites appended"));
    for label in ["porosity", "loss (log scale)", "particles", "iteration"] {
        assert!(h.contains(&format!(">{label}</text>")), "{label}");
    }
    check_xml(&history_svg(&[]));
    check_xml(&history_svg(&rows[..1]));

    let csv = history_csv(&rows[..2]);
    assert_eq!(
        csv,
        format!(
            "iteration,porosity,loss,particles,appended\n0,0.65,1.0,100,0\n1,{:?},0.5,100,0\n",
            rows[1].porosity
        )
    );
}

/// One disc in the middle of a square: the band (within 20 of the edges) is empty and
/// the bulk is the inner 60 x 60 square holding the whole disc.
#[test]
fn porosity_by_depth_splits_band_and_bulk() {
    let p = |x: f64, y: f64| Point2::new(x, y);
    let square = Domain::new(
        vec![p(0.0, 0.0), p(100.0, 0.0), p(100.0, 100.0), p(0.0, 100.0)],
        vec![],
    )
    .unwrap();
    let disc = Particle {
        x: 50.0,
        y: 50.0,
        r: 10.0,
        target_r: 10.0,
    };
    let packing = Packing {
        particles: vec![disc],
    };
    let d = powerpack::optimize::porosity_by_depth_estimate(&packing, &square, 20.0, 200_000);
    // A grid estimate: the inner square's edge (length 240) shifts by up to a grid step
    // (0.22), 0.5 % of the area.
    assert!((d.band_fraction - 0.64).abs() < 5e-3, "{d:?}");
    assert_eq!(d.band, 1.0, "{d:?}");
    let bulk = 1.0 - std::f64::consts::PI * 100.0 / 3600.0;
    assert!((d.bulk - bulk).abs() < 2e-3, "{d:?}");
}
