//! The sampler end to end: valid packings by the exact check, determinism, typed errors,
//! and the CLI's files.

use powerpack::baselines::{self, Baseline, BaselineOptions};
use powerpack::optimize::psd::Psd;
use powerpack::optimize::sampler::{sample, Method, SampleError, SampleOptions, Start};
use powerpack::polygon::Domain;
use std::process::Command;

fn quick() -> SampleOptions {
    SampleOptions::default()
        .with_start(Start::Diagram)
        .with_iterations(15)
}

#[test]
fn packings_are_valid_and_deterministic() {
    let starts = [quick(), SampleOptions::default()];
    for (shape, quick) in ["bunny", "teapot"].into_iter().zip(starts) {
        let quick = || quick.clone();
        let domain = Domain::embedded(shape).unwrap();
        let psd = Psd::parse("paper").unwrap();
        let a = sample(&domain, &psd, &quick(), |_| {}).unwrap();
        a.packing.validate(&domain).unwrap();
        assert_eq!(a.metrics.overlaps, 0);
        assert!(
            a.packing.particles.len() > 100,
            "{shape}: {}",
            a.packing.particles.len()
        );
        assert!(
            a.metrics.porosity < 0.5,
            "{shape}: porosity {}",
            a.metrics.porosity
        );
        let b = sample(&domain, &psd, &quick(), |_| {}).unwrap();
        assert_eq!(a.packing, b.packing, "{shape}: same seed, same packing");
        let c = sample(&domain, &psd, &quick().with_seed(2), |_| {}).unwrap();
        assert_ne!(
            a.packing, c.packing,
            "{shape}: another seed, another packing"
        );
    }
}

/// `paper` as the authors' code runs: 250 sites, the first append doubles them, and the
/// run freezes (every append removed at once). Stopping 20 iterations into the freeze
/// gives the packing that running on gives.
#[test]
fn paper_method_appends_freezes_and_stops() {
    let domain = Domain::embedded("teapot").unwrap();
    let psd = Psd::parse("paper").unwrap();
    let opts = SampleOptions::default()
        .with_method(Method::Paper)
        .with_iterations(3000);
    let r = sample(&domain, &psd, &opts, |_| {}).unwrap();
    r.packing.validate(&domain).unwrap();
    let report = r.paper.expect("a paper report");
    let frozen = report.frozen_at.expect("the teapot run freezes");
    assert_eq!(
        r.iterations,
        frozen + 19,
        "stopped 20 iterations into the freeze"
    );
    assert!(r.iterations < 3000);
    let appends: Vec<_> = r.history.iter().filter(|h| h.appended > 0).collect();
    assert_eq!(
        appends[0].appended, 250,
        "the first append doubles the 250 sites"
    );
    // Every iteration of the freeze appends, and the porosity stays put.
    let tail = &r.history[frozen - 1..];
    assert!(tail.iter().all(|h| h.appended > 0));
    assert!(tail.iter().all(|h| h.porosity == tail[0].porosity));
    assert!(
        r.packing.particles.len() > 300,
        "{}",
        r.packing.particles.len()
    );
    assert!(r.metrics.porosity < 0.25, "{}", r.metrics.porosity);

    let on = sample(
        &domain,
        &psd,
        &opts
            .clone()
            .with_iterations(r.iterations + 100)
            .with_stop_when_frozen(false),
        |_| {},
    )
    .unwrap();
    assert_eq!(on.iterations, r.iterations + 100);
    assert_eq!(on.paper.unwrap().frozen_at, Some(frozen));
    assert_eq!(on.packing, r.packing);
}

#[test]
fn unsupported_requests_are_typed_errors() {
    let domain = Domain::embedded("cow").unwrap();
    let psd = Psd::parse("paper").unwrap();
    assert!(matches!(
        sample(&domain, &psd, &quick().with_fill(1.5), |_| {}),
        Err(SampleError::Option(_))
    ));
    assert!(Psd::parse("0.5:20-30,0.4:30-80").is_err());
}

/// `powerpack sample ARGS --quiet --out OUT`, which must succeed.
fn sample_ok(args: &[&str], out: &std::path::Path) -> std::process::Output {
    let ok = Command::new(env!("CARGO_BIN_EXE_powerpack"))
        .arg("sample")
        .args(args)
        .args(["--quiet", "--out"])
        .arg(out)
        .output()
        .unwrap();
    assert!(
        ok.status.success(),
        "{}",
        String::from_utf8_lossy(&ok.stderr)
    );
    ok
}

/// A run folder's `summary.json`.
fn read_summary(dir: &std::path::Path) -> serde_json::Value {
    serde_json::from_str(&std::fs::read_to_string(dir.join("summary.json")).unwrap()).unwrap()
}

#[test]
fn cli_writes_every_file_or_none() {
    let bin = env!("CARGO_BIN_EXE_powerpack");
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("bunny");
    let ok = sample_ok(&["bunny", "--iterations", "5"], &out);
    // --iterations means nothing to the default front start: the user is told so.
    assert!(String::from_utf8_lossy(&ok.stderr).contains("--iterations applies to --start diagram"));
    for f in [
        "particles.csv",
        "summary.json",
        "packing.svg",
        "history.csv",
        "porosity.svg",
        "psd.svg",
    ] {
        assert!(out.join(f).is_file(), "{f} missing");
    }
    let summary = read_summary(&out);
    assert_eq!(summary["metrics"]["overlaps"], 0);
    // A bad distribution: exit status 2, a message naming the problem, no files.
    let bad = dir.path().join("bad");
    let err = Command::new(bin)
        .args([
            "sample",
            "bunny",
            "--psd",
            "0.5:20-30,0.6:30-80",
            "--quiet",
            "--out",
        ])
        .arg(&bad)
        .output()
        .unwrap();
    assert_eq!(err.status.code(), Some(2));
    assert!(
        String::from_utf8_lossy(&err.stderr).contains("sum"),
        "{}",
        String::from_utf8_lossy(&err.stderr)
    );
    assert!(!bad.exists());
}

/// `--thorough` turns the local relaxation off and lengthens the stall window, and still
/// writes a valid packing.
#[test]
fn cli_thorough_relaxes_every_disc_longer() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("teapot");
    sample_ok(&["teapot", "--thorough", "--attempts", "1"], &out);
    let summary = read_summary(&out);
    assert_eq!(summary["options"]["stall_window"], 100);
    assert_eq!(summary["options"]["local_below"], 0);
    assert_eq!(summary["metrics"]["overlaps"], 0);
    assert!(summary["metrics"]["porosity"].as_f64().unwrap() < 0.16);
}

/// The default run on the bunny: the quality the README reports, as a floor.
#[test]
fn default_bunny_is_dense_and_faithful() {
    let domain = Domain::embedded("bunny").unwrap();
    let psd = Psd::parse("paper").unwrap();
    let r = sample(&domain, &psd, &SampleOptions::default(), |_| {}).unwrap();
    r.packing.validate(&domain).unwrap();
    let m = &r.metrics;
    assert!(m.porosity < 0.125, "porosity {}", m.porosity);
    // The goal is 10 %; attempts are penalised beyond 8 %.
    assert!(m.rmspe < 0.08, "size RMSPE {}", m.rmspe);
    assert!(m.bin_rmspe < 0.05, "bin RMSPE {}", m.bin_rmspe);
}

/// The power-diagram start, with its default iterations, as a floor too.
#[test]
fn diagram_start_bunny_is_dense_and_faithful() {
    let domain = Domain::embedded("bunny").unwrap();
    let psd = Psd::parse("paper").unwrap();
    let o = SampleOptions::default().with_start(Start::Diagram);
    let r = sample(&domain, &psd, &o, |_| {}).unwrap();
    r.packing.validate(&domain).unwrap();
    let m = &r.metrics;
    assert!(m.porosity < 0.15, "porosity {}", m.porosity);
    assert!(m.rmspe < 0.05, "size RMSPE {}", m.rmspe);
    assert!(m.bin_rmspe < 0.05, "bin RMSPE {}", m.bin_rmspe);
}

/// The front start refines the advancing-front baseline: denser, and on the bins.
#[test]
fn front_start_beats_the_front_it_starts_from() {
    let domain = Domain::embedded("teapot").unwrap();
    let psd = Psd::parse("paper").unwrap();
    // One attempt with seed 1 starts from exactly the front that seed 1 gives.
    let mut o = SampleOptions::default().with_seed(1);
    o.attempts = 1;
    let ours = sample(&domain, &psd, &o, |_| {}).unwrap();
    let b = BaselineOptions::default().with_seed(1);
    let front = baselines::run(Baseline::Front, &domain, &psd, &b).unwrap();
    let (o, f) = (&ours.metrics, &front.metrics);
    assert!(
        o.porosity < f.porosity - 0.03,
        "ours {} front {}",
        o.porosity,
        f.porosity
    );
    assert!(o.bin_rmspe < 0.05, "bin RMSPE {}", o.bin_rmspe);
}

/// `sample` spreads its attempts over rayon's pool: calling it from inside the pool, on
/// every pool thread at once, must not deadlock.
#[test]
fn sampling_from_inside_the_thread_pool_finishes() {
    use rayon::prelude::*;
    let domain = Domain::embedded("dragon").unwrap();
    let psd = Psd::parse("paper").unwrap();
    // Every thread of the global pool (which `sample` itself uses) runs a sample.
    let _ = rayon::ThreadPoolBuilder::new()
        .num_threads(2)
        .build_global();
    let threads = rayon::current_num_threads() as u64;
    let porosities: Vec<f64> = (0..threads)
        .into_par_iter()
        .map(|s| {
            let mut o = quick().with_seed(s);
            o.attempts = 3;
            o.swaps = 1;
            sample(&domain, &psd, &o, |_| {}).unwrap().metrics.porosity
        })
        .collect();
    assert_eq!(porosities.len() as u64, threads);
}

/// The front door: `powerpack::sample` with an observer that sees every event and may
/// stop the run; one that lets it go gives the packing of a run without it.
#[test]
fn an_observer_sees_the_run_and_can_stop_it() {
    use std::ops::ControlFlow;
    use std::sync::atomic::{AtomicUsize, Ordering};
    use std::sync::Arc;
    let domain = powerpack::Domain::embedded("teapot").unwrap();
    let psd = powerpack::Psd::parse("paper").unwrap();
    for method in [Method::Ours, Method::Paper] {
        let base = powerpack::SampleOptions::default()
            .with_method(method)
            .with_iterations(60);
        let plain = powerpack::sample(&domain, &psd, &base).unwrap();
        let seen = Arc::new(AtomicUsize::new(0));
        let counter = seen.clone();
        let watched = base.clone().with_observer(move |_| {
            counter.fetch_add(1, Ordering::Relaxed);
            ControlFlow::Continue(())
        });
        let r = powerpack::sample(&domain, &psd, &watched).unwrap();
        assert_eq!(r.packing, plain.packing, "{method:?}");
        assert!(seen.load(Ordering::Relaxed) >= 3, "{method:?}");
        let stopped = base.clone().with_observer(|_| ControlFlow::Break(()));
        assert!(
            matches!(
                powerpack::sample(&domain, &psd, &stopped),
                Err(SampleError::Cancelled)
            ),
            "{method:?}"
        );
    }
}
