//! A target porosity (`--porosity`, `SampleOptions::with_target_porosity`) and a disc
//! budget (`--count`): where they land, how uniform the packing stays, the size fidelity,
//! and the typed error for a porosity the method cannot reach.

use powerpack::optimize::thinning::{
    spread_out, thin_to_porosity, ThinningError, POROSITY_TOLERANCE, SPREAD_ROUNDS,
};
use powerpack::optimize::{window_porosity_estimate, Packing, Psd};
use powerpack::{Domain, SampleError, SampleOptions};
use std::process::Command;

/// Window side for the uniformity figures on the bunny: about 27 mean discs and 3.3
/// largest diameters a window; 7 windows lie wholly inside it.
const WINDOW: f64 = 500.0;
const SAMPLES: usize = 200_000;

fn porosity(packing: &Packing, domain: &Domain) -> f64 {
    1.0 - packing.disc_area() / domain.area()
}

#[test]
fn bunny_at_porosity_0_2_is_on_target_uniform_and_faithful() {
    let domain = Domain::embedded("bunny").unwrap();
    let psd = Psd::parse("paper").unwrap();
    let options = SampleOptions::default().with_target_porosity(Some(0.2));
    let r = powerpack::sample(&domain, &psd, &options).unwrap();
    r.packing.validate(&domain).unwrap();
    let m = &r.metrics;
    assert!((m.porosity - 0.2).abs() <= 0.005, "porosity {}", m.porosity);
    assert!((m.porosity - 0.2).abs() <= POROSITY_TOLERANCE);
    let t = r.thinning.expect("a thinning was asked for");
    assert!(t.densest < 0.13 && t.removed > 10, "{t:?}");
    // The floors of the default run (tests/sample.rs) hold after thinning.
    assert!(m.rmspe < 0.08, "size RMSPE {}", m.rmspe);
    assert!(m.bin_rmspe < 0.05, "bin RMSPE {}", m.bin_rmspe);
    assert_eq!(m.overlaps, 0);

    let even = window_porosity_estimate(&r.packing, &domain, WINDOW, SAMPLES);
    println!("porosity 0.2: {even:?}");
    assert!(even.windows >= 6, "{even:?}");
    assert!(even.spread < 0.04, "{even:?}");

    // Further to 0.3, once as the sampler does (thinned, then spread out) and once by
    // taking every other disc from the middle of the bounding box outwards: the same
    // porosity, and the windows tell the two apart.
    let mut uniform = r.packing.particles.clone();
    thin_to_porosity(&mut uniform, &domain, &psd, 0.3, 1).unwrap();
    spread_out(&mut uniform, &domain, SPREAD_ROUNDS).unwrap();
    let uniform = Packing::new(uniform);
    let (lo, hi) = domain.bbox();
    let (cx, cy) = (0.5 * (lo.x + hi.x), 0.5 * (lo.y + hi.y));
    let from_middle = |p: &powerpack::optimize::Particle| (p.x - cx).hypot(p.y - cy);
    let mut middle_out = r.packing.particles.clone();
    middle_out.sort_by(|a, b| from_middle(a).total_cmp(&from_middle(b)));
    let mut k = 0;
    let mut middle_out = Packing::new(middle_out);
    while porosity(&middle_out, &domain) < porosity(&uniform, &domain) {
        middle_out.particles.remove(k);
        k += 1;
    }
    let one_side = middle_out;
    let even = window_porosity_estimate(&uniform, &domain, WINDOW, SAMPLES);
    let uneven = window_porosity_estimate(&one_side, &domain, WINDOW, SAMPLES);
    println!("0.3 uniform: {even:?}\n0.3 middle out: {uneven:?}");
    assert!(even.spread < 0.07, "{even:?}");
    assert!(uneven.spread > 2.0 * even.spread, "{uneven:?} {even:?}");
}

#[test]
fn a_porosity_below_reach_is_a_typed_error_with_the_densest_figure() {
    let domain = Domain::embedded("teapot").unwrap();
    let psd = Psd::parse("paper").unwrap();
    let mut options = SampleOptions::default().with_target_porosity(Some(0.05));
    options.attempts = 1;
    let e = powerpack::sample(&domain, &psd, &options).unwrap_err();
    let SampleError::Porosity(ThinningError::BelowReach { target, densest }) = e else {
        panic!("{e}")
    };
    assert_eq!(target, 0.05);
    assert!(densest > 0.1 && densest < 0.2, "{densest}");
    assert!(e.to_string().contains(&format!("{densest:.4}")), "{e}");
    for bad in [0.0, 1.0, -0.1, f64::NAN] {
        let o = SampleOptions::default().with_target_porosity(Some(bad));
        assert!(matches!(
            powerpack::sample(&domain, &psd, &o),
            Err(SampleError::Option(_))
        ));
    }
}

#[test]
fn cli_porosity_below_reach_fails_after_the_run_and_writes_nothing() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("teapot");
    let run = Command::new(env!("CARGO_BIN_EXE_powerpack"))
        .args(["sample", "teapot", "--attempts", "1", "--porosity", "0.05"])
        .args(["--quiet", "--out"])
        .arg(&out)
        .output()
        .unwrap();
    let stderr = String::from_utf8_lossy(&run.stderr);
    assert_eq!(run.status.code(), Some(2), "{stderr}");
    assert!(
        stderr.contains("target porosity 0.05 is below what the method reaches")
            && stderr.contains("densest packing has porosity 0.1"),
        "{stderr}"
    );
    assert!(!out.exists(), "no output on an error");
    // A baseline has no densification to stop.
    let run = Command::new(env!("CARGO_BIN_EXE_powerpack"))
        .args(["sample", "teapot", "--method", "front", "--porosity", "0.3"])
        .args(["--quiet", "--out"])
        .arg(&out)
        .output()
        .unwrap();
    assert_eq!(run.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&run.stderr).contains("--porosity and --count apply"));
    assert!(!out.exists());
}

/// `--count N`: the PSD's radii scaled so that about N discs fit; within 10 % (the
/// embedded shapes at their default sizes land between -9 % and +7 % of the estimate).
#[test]
fn cli_count_lands_within_ten_percent_with_the_psd_scaled() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("bunny");
    let run = Command::new(env!("CARGO_BIN_EXE_powerpack"))
        .args(["sample", "bunny", "--count", "300", "--porosity", "0.25"])
        .args(["--out"])
        .arg(&out)
        .output()
        .unwrap();
    let stderr = String::from_utf8_lossy(&run.stderr);
    assert!(run.status.success(), "{stderr}");
    assert!(stderr.contains("about 300 discs expected"), "{stderr}");
    let summary: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("summary.json")).unwrap()).unwrap();
    let n = summary["metrics"]["count"].as_f64().unwrap();
    assert!((n / 300.0 - 1.0).abs() <= 0.10, "{n} discs");
    let p = summary["metrics"]["porosity"].as_f64().unwrap();
    assert!((p - 0.25).abs() <= POROSITY_TOLERANCE, "{p}");
    // Larger radii than the preset's 20-150, by one factor.
    let s = summary["psd_scale"].as_f64().unwrap();
    assert!(s > 1.1, "{s}");
    let psd = Psd::parse(summary["psd"].as_str().unwrap()).unwrap();
    assert!((psd.min_radius() - 20.0 * s).abs() < 1e-9 * s);
    assert!((psd.max_radius() - 150.0 * s).abs() < 1e-9 * s);
    assert_eq!(summary["psd_given"], "0.5:20-30,0.4:30-80,0.1:80-150");
}
