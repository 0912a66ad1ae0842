//! The baselines (Poisson disk, SPH, advancing front): exact validity, what each one
//! promises (maximal, overlapping before the fix, dense), determinism, typed errors, the
//! table's runner and the CLI's files.

use powerpack::baselines::table::{self, TableMethod};
use powerpack::baselines::{run, Baseline, BaselineError, BaselineOptions, BaselineResult};
use powerpack::io::particles::{parse_csv, write_csv};
use powerpack::optimize::psd::Psd;
use powerpack::optimize::BoundaryIndex;
use powerpack::polygon::Domain;
use powerpack::predicates::{disc_separation, Point2, Sign};
use rand::{Rng, SeedableRng};
use std::process::Command;

const SHAPES: [&str; 2] = ["teapot", "horse"];

fn paper_psd() -> Psd {
    Psd::parse("paper").unwrap()
}

fn run_default(b: Baseline, shape: &str) -> (Domain, BaselineResult) {
    let domain = Domain::embedded(shape).unwrap();
    let r = run(
        b,
        &domain,
        &paper_psd(),
        &BaselineOptions::default().with_seed(1),
    )
    .unwrap();
    (domain, r)
}

#[test]
fn every_baseline_passes_the_exact_check() {
    for b in Baseline::ALL {
        for shape in SHAPES {
            let (domain, r) = run_default(b, shape);
            r.packing.validate(&domain).unwrap();
            assert_eq!(r.metrics.overlaps, 0, "{b:?} {shape}");
            assert_eq!(r.metrics.outside, 0, "{b:?} {shape}");
            // Acceptance is exact, so no ulp-level shrink should be needed.
            assert_eq!(r.shrunk, 0, "{b:?} {shape}");
            assert!(r.packing.len() > 50, "{b:?} {shape}: {}", r.packing.len());
            assert!(
                r.metrics.porosity < 0.6,
                "{b:?} {shape}: {}",
                r.metrics.porosity
            );
        }
    }
}

#[test]
fn poisson_is_maximal_within_its_budget() {
    let psd = paper_psd();
    for shape in SHAPES {
        let (domain, r) = run_default(Baseline::Poisson, shape);
        assert_eq!(r.overlaps_before_fix, 0);
        assert_eq!(
            r.unfixed, r.packing,
            "random sequential addition needs no fix"
        );
        // A fresh sweep, with another random stream, finds (almost) no room: the run
        // stopped after 5000 rejections in a row, so a candidate fits with probability
        // about 1/5000.
        let boundary = BoundaryIndex::new(&domain);
        let (lo, hi) = domain.bbox();
        let mut rng = rand_pcg::Pcg64::seed_from_u64(999);
        let mut fits = 0;
        for _ in 0..2000 {
            let c = Point2::new(rng.gen_range(lo.x..hi.x), rng.gen_range(lo.y..hi.y));
            let rad = psd.sample(&mut rng);
            let clear = r
                .packing
                .particles
                .iter()
                .all(|p| disc_separation(&c, rad, &p.centre(), p.r) != Sign::Negative);
            if clear && boundary.disc_inside(&c, rad) {
                fits += 1;
            }
        }
        assert!(fits <= 3, "{shape}: {fits} of 2000 fresh candidates fit");
        // Discs sit at their drawn radii.
        assert_eq!(r.metrics.rmspe, 0.0);
    }
}

#[test]
fn sph_overlaps_before_the_fix_and_not_after() {
    for shape in SHAPES {
        let (domain, r) = run_default(Baseline::Sph, shape);
        assert!(r.overlaps_before_fix > 0, "{shape}");
        assert!(r.max_relative_overlap_before_fix > 0.0, "{shape}");
        assert!(r.fix_rounds > 0, "{shape}");
        assert_eq!(r.metrics.overlaps, 0, "{shape}");
        r.packing.validate(&domain).unwrap();
        assert!(r.unfixed.validate(&domain).is_err(), "{shape}");
        // The fix only shrinks: same centres, radii never larger than drawn.
        assert_eq!(r.unfixed.len(), r.packing.len() + r.dropped);
        assert!(r.metrics.rmspe > 0.0);
        assert!(r
            .packing
            .particles
            .iter()
            .all(|p| p.r <= p.target_r && p.target_r >= 20.0));
    }
}

#[test]
fn advancing_front_is_denser_than_poisson() {
    for shape in SHAPES {
        let (_, poisson) = run_default(Baseline::Poisson, shape);
        let (_, front) = run_default(Baseline::Front, shape);
        assert!(
            front.metrics.porosity + 0.1 < poisson.metrics.porosity,
            "{shape}: front {} poisson {}",
            front.metrics.porosity,
            poisson.metrics.porosity
        );
        assert_eq!(front.metrics.rmspe, 0.0, "{shape}: drawn radii, unchanged");
        assert!(
            front.metrics.bin_rmspe < 0.3,
            "{shape}: {}",
            front.metrics.bin_rmspe
        );
    }
}

#[test]
fn same_seed_same_csv() {
    let domain = Domain::embedded("teapot").unwrap();
    let psd = paper_psd();
    for b in Baseline::ALL {
        let one = |seed| {
            let r = run(
                b,
                &domain,
                &psd,
                &BaselineOptions::default().with_seed(seed),
            )
            .unwrap();
            (write_csv(&r.packing), write_csv(&r.unfixed))
        };
        let a = one(1);
        assert_eq!(a, one(1), "{b:?}: same seed, same bytes");
        assert_ne!(a.0, one(2).0, "{b:?}: another seed, another packing");
        assert_eq!(parse_csv(&a.0).unwrap().len(), a.0.lines().count() - 1);
    }
}

#[test]
fn typed_errors() {
    let psd = paper_psd();
    let teapot = Domain::embedded("teapot").unwrap();
    let mut o = BaselineOptions::default();
    o.sph.fill = 0.95;
    assert!(matches!(
        run(Baseline::Sph, &teapot, &psd, &o),
        Err(BaselineError::Option(_))
    ));
    let mut o = BaselineOptions::default();
    o.poisson.attempts = 0;
    assert!(matches!(
        run(Baseline::Poisson, &teapot, &psd, &o),
        Err(BaselineError::Option(_))
    ));
    let mut o = BaselineOptions::default();
    o.front.pool = 0;
    assert!(matches!(
        run(Baseline::Front, &teapot, &psd, &o),
        Err(BaselineError::Option(_))
    ));
    // A 10 x 10 square holds no disc of radius >= 20.
    let tiny = Domain::new(
        vec![
            Point2::new(0.0, 0.0),
            Point2::new(10.0, 0.0),
            Point2::new(10.0, 10.0),
            Point2::new(0.0, 10.0),
        ],
        vec![],
    )
    .unwrap();
    let mut o = BaselineOptions::default();
    o.poisson.max_candidates = 10_000;
    for b in Baseline::ALL {
        assert!(
            matches!(run(b, &tiny, &psd, &o), Err(BaselineError::NothingFits)),
            "{b:?}"
        );
    }
}

#[test]
fn table_runner_and_markdown() {
    let domains = vec![Domain::embedded("teapot").unwrap()];
    let methods = ["poisson", "front"].map(|m| TableMethod::from_name(m).unwrap());
    let jobs = table::table_jobs(1, &methods);
    let psd = paper_psd();
    let records = table::run_jobs(&domains, &psd, 1, &jobs, true, |_, _, _| {}).unwrap();
    assert_eq!(records.len(), 2);
    assert!(records
        .iter()
        .all(|r| r.depth.is_some_and(|d| d.bulk < d.band)));
    assert_eq!(records[0].method.name(), "poisson");
    let md = table::table_markdown(&records, &psd, 1.0, "");
    // The paper's Table 1 figure for Poisson on the teapot sits beside ours.
    assert!(md.contains("| teapot | poisson |"), "{md}");
    assert!(md.contains("0.713"), "{md}");
    assert!(md.contains("0.697"), "the 11-shape average: {md}");
    let sheet = table::contact_sheet_svg(&records, &domains);
    assert_eq!(sheet.matches("<svg").count(), 3, "the sheet and two cells");
    assert_eq!(table::paper_table1("bunny"), Some((0.761, 0.704, 0.124)));
}

fn powerpack() -> Command {
    Command::new(env!("CARGO_BIN_EXE_powerpack"))
}

#[test]
fn cli_sample_baselines_write_the_run_folder() {
    let dir = tempfile::tempdir().unwrap();
    for m in ["poisson", "sph", "front"] {
        let out = dir.path().join(m);
        let st = powerpack()
            .args(["sample", "teapot", "--method", m, "--out"])
            .arg(&out)
            .output()
            .unwrap();
        assert!(
            st.status.success(),
            "{m}: {}",
            String::from_utf8_lossy(&st.stderr)
        );
        for f in [
            "particles.csv",
            "summary.json",
            "packing.svg",
            "history.csv",
            "psd.svg",
        ] {
            assert!(out.join(f).is_file(), "{m}: {f}");
        }
        let unfixed = out.join("particles_unfixed.csv");
        assert_eq!(unfixed.is_file(), m != "front", "{m}");
        let summary: serde_json::Value =
            serde_json::from_str(&std::fs::read_to_string(out.join("summary.json")).unwrap())
                .unwrap();
        let before = summary["overlaps_before_fix"].as_u64().unwrap();
        assert_eq!(before > 0, m == "sph", "{m}: {before}");
        assert!(summary["max_relative_overlap_before_fix"].is_number());
        let domain = Domain::embedded("teapot").unwrap();
        let p = parse_csv(&std::fs::read_to_string(out.join("particles.csv")).unwrap()).unwrap();
        p.validate(&domain).unwrap();
        if m == "poisson" {
            assert_eq!(
                std::fs::read(out.join("particles.csv")).unwrap(),
                std::fs::read(&unfixed).unwrap()
            );
        }
    }
}

#[test]
fn cli_errors_exit_2() {
    let dir = tempfile::tempdir().unwrap();
    let cases: [&[&str]; 5] = [
        &["table", "--shapes", "teapot", "--methods", "front,bogus"],
        &["sample", "teapot", "--method", "bogus"],
        &["table", "--shapes", "nosuchshape"],
        &["pareto", "--shapes", "teapot", "--budgets", "30,x"],
        &["table", "--shapes", ","],
    ];
    for args in cases {
        let st = powerpack()
            .args(args)
            .arg("--out")
            .arg(dir.path().join("x"))
            .output()
            .unwrap();
        assert_eq!(st.status.code(), Some(2), "{args:?}");
        let err = String::from_utf8_lossy(&st.stderr);
        assert!(err.starts_with("powerpack: error:"), "{args:?}: {err}");
    }
}

#[test]
fn table_runs_ours_jobs_side_by_side() {
    // The sampler waits on rayon's pool for its own attempts; the table's workers must
    // not occupy that pool (this used to deadlock with one `ours` job per worker).
    let square = Domain::new(
        vec![
            Point2::new(0.0, 0.0),
            Point2::new(600.0, 0.0),
            Point2::new(600.0, 600.0),
            Point2::new(0.0, 600.0),
        ],
        vec![],
    )
    .unwrap()
    .with_name("square");
    let domains = vec![square.clone(), square];
    let ours = TableMethod::from_name("ours").unwrap();
    let jobs: Vec<table::Job> = (0..4).map(|k| (k % 2, ours, Some(10))).collect();
    let records = table::run_jobs(&domains, &paper_psd(), 1, &jobs, false, |_, _, _| {}).unwrap();
    assert_eq!(records.len(), 4);
    assert!(records.iter().all(|r| r.depth.is_none()));
    for (r, d) in records.iter().zip(domains.iter().cycle()) {
        r.packing.validate(d).unwrap();
    }
}
