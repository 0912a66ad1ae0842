//! Budgets (issue #20): the disc estimate stated before any work, the refusal over
//! `--max-particles`, the status lines when standard error is not a terminal, the stage
//! times in summary.json, and the default bunny unchanged by all of it.

use powerpack::optimize::budget::{OverBudget, DEFAULT_MAX_PARTICLES};
use powerpack::optimize::Psd;
use powerpack::{Domain, SampleError, SampleOptions};
use std::process::Command;

#[test]
fn the_library_refuses_a_run_over_the_limit_before_it_starts() {
    let domain = Domain::embedded("bunny").unwrap();
    let tiny = Psd::parse("1:0.01-0.02").unwrap();
    let e = powerpack::sample(&domain, &tiny, &SampleOptions::default()).unwrap_err();
    let SampleError::OverBudget(OverBudget {
        estimate, limit, ..
    }) = e
    else {
        panic!("{e}")
    };
    assert_eq!(limit, DEFAULT_MAX_PARTICLES);
    // 0.88 of 5.4e6 over pi * 7/3 * 1e-4: about 6.5e9 discs.
    assert!(estimate > 6e9 && estimate < 7e9, "{estimate}");
    // The limit is an option: the paper PSD's ~510 discs are over a limit of 100.
    let paper = Psd::parse("paper").unwrap();
    let o = SampleOptions::default().with_max_particles(100);
    let e = powerpack::sample(&domain, &paper, &o).unwrap_err();
    assert!(matches!(e, SampleError::OverBudget(b) if b.limit == 100 && b.estimate > 400.0));
}

#[test]
fn cli_refuses_a_run_over_the_limit_with_the_estimate_and_the_flag() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("bunny");
    for method in ["ours", "front"] {
        let run = Command::new(env!("CARGO_BIN_EXE_powerpack"))
            .args([
                "sample",
                "bunny",
                "--psd",
                "1:0.01-0.02",
                "--method",
                method,
            ])
            .arg("--out")
            .arg(&out)
            .output()
            .unwrap();
        let stderr = String::from_utf8_lossy(&run.stderr);
        assert_eq!(run.status.code(), Some(2), "{stderr}");
        assert!(
            stderr.contains("about 6.504e9 discs asked for")
                && stderr.contains("over the limit of 20000000")
                && stderr.contains("--max-particles"),
            "{stderr}"
        );
        assert!(!out.exists());
    }
}

/// FNV-1a, 64 bits: a stable digest of a file's bytes.
fn fnv1a(bytes: &[u8]) -> u64 {
    bytes.iter().fold(0xcbf2_9ce4_8422_2325, |h, &b| {
        (h ^ u64::from(b)).wrapping_mul(0x100_0000_01b3)
    })
}

/// `powerpack sample bunny` with default options writes the particles.csv it wrote before
/// budgets existed (md5 f8461529551c26e834efd4d345414428), states its estimate on
/// standard error first, prints status lines when standard error is a pipe, and records
/// each stage's wall time.
#[test]
fn default_bunny_is_unchanged_and_reports_its_stages() {
    let dir = tempfile::tempdir().unwrap();
    let run = Command::new(env!("CARGO_BIN_EXE_powerpack"))
        .args(["sample", "bunny"])
        .current_dir(dir.path())
        .env("POWERPACK_STATUS_EVERY", "0.2")
        .output()
        .unwrap();
    let stderr = String::from_utf8_lossy(&run.stderr);
    assert!(run.status.success(), "{stderr}");
    let out = dir.path().join("powerpack-out/bunny");
    let csv = std::fs::read(out.join("particles.csv")).unwrap();
    assert_eq!((csv.len(), fnv1a(&csv)), (34390, 0xb38a_6839_a308_144d));
    let first = stderr.lines().next().unwrap_or("");
    assert_eq!(
        first,
        "powerpack sample: about 510 discs expected (at porosity 0.12)"
    );
    assert!(
        stderr
            .lines()
            .any(|l| l.starts_with("powerpack sample: ") && l.contains(" s: ")),
        "{stderr}"
    );
    let summary: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("summary.json")).unwrap()).unwrap();
    let stages = summary["stage_seconds"].as_array().unwrap();
    let names: Vec<&str> = stages
        .iter()
        .map(|s| s["stage"].as_str().unwrap())
        .collect();
    assert!(
        names.contains(&"advancing front") && names.contains(&"handing out targets by room"),
        "{names:?}"
    );
    let total: f64 = stages.iter().map(|s| s["seconds"].as_f64().unwrap()).sum();
    let seconds = summary["seconds"].as_f64().unwrap();
    assert!(
        total > 0.5 * seconds && total <= seconds + 0.1,
        "{total} {seconds}"
    );
    // --quiet: nothing on standard error.
    let quiet = Command::new(env!("CARGO_BIN_EXE_powerpack"))
        .args(["sample", "bunny", "--psd", "1:0.01-0.02", "--quiet"])
        .output()
        .unwrap();
    assert_eq!(quiet.status.code(), Some(2));
    let q = String::from_utf8_lossy(&quiet.stderr);
    assert!(!q.contains("expected"), "{q}");
}
