//! PSDs by mass (sieve curves): the basis field and flag, diameters and percentages in
//! CDF files, the count law a mass-basis PSD implies, and a packing whose mass fractions
//! follow a sieve curve.

use powerpack::optimize::psd::{Basis, Psd, PsdError};
use powerpack::optimize::sampler::{sample, SampleOptions};
use powerpack::polygon::Domain;
use std::process::Command;

/// A sieve curve as a lab gives it: % passing by mass against diameter (radii 20-150,
/// 20 % of the mass in 20-30, 40 % in 30-80, 40 % in 80-150).
const SIEVE: &str = "# % passing by mass\nbasis = mass\ndiameter,passing%\n\
                     40,0\n60,20\n160,60\n300,100\n";

fn close(a: f64, b: f64, tol: f64) -> bool {
    (a - b).abs() <= tol
}

#[test]
fn a_sieve_curve_reads_diameters_percentages_and_the_basis() {
    let psd = Psd::from_cdf_csv(SIEVE).unwrap();
    assert_eq!(psd.basis(), Basis::Mass);
    let bins = psd.bins();
    assert_eq!(bins.len(), 3);
    let want = [(20.0, 30.0, 0.2), (30.0, 80.0, 0.4), (80.0, 150.0, 0.4)];
    for (b, w) in bins.iter().zip(want) {
        assert_eq!((b.0, b.1), (w.0, w.1));
        assert!(close(b.2, w.2, 1e-12), "{b:?}");
    }
    // The same curve by radius and fraction, the basis given separately.
    let by_radius = Psd::from_cdf_csv("radius,F\n20,0\n30,0.2\n80,0.6\n150,1\n")
        .unwrap()
        .with_basis(Basis::Mass);
    assert_eq!(by_radius.basis(), Basis::Mass);
    for (a, b) in by_radius.bins().iter().zip(&bins) {
        assert!(close(a.2, b.2, 1e-12) && a.0 == b.0 && a.1 == b.1);
    }
    // Without a basis field a CDF is by count, as before.
    assert_eq!(
        Psd::from_cdf_csv("radius,F\n20,0\n150,1\n")
            .unwrap()
            .basis(),
        Basis::Count
    );
}

#[test]
fn a_mass_basis_psd_implies_its_count_law() {
    let psd = Psd::parse("0.2:20-30,0.4:30-80,0.4:80-150")
        .unwrap()
        .with_basis(Basis::Mass);
    // By count each bin weighs its mass fraction over lo * hi.
    let w = [0.2 / 600.0, 0.4 / 2400.0, 0.4 / 12000.0];
    let sum: f64 = w.iter().sum();
    for (p, w) in psd.bin_probabilities().iter().zip(w) {
        assert!(close(*p, w / sum, 1e-12), "{p} vs {}", w / sum);
    }
    assert_eq!(
        psd.bin_probabilities_in(Basis::Mass),
        vec![0.2, 0.4, 0.4],
        "on its own basis the fractions as given"
    );
    // The mass CDF is linear within a bin; the count CDF is (1/lo - 1/r) / (1/lo - 1/hi).
    assert!(close(psd.cdf_in(55.0, Basis::Mass), 0.2 + 0.4 * 0.5, 1e-12));
    let c0 = psd.bin_probabilities()[0];
    let f = (1.0 / 20.0 - 1.0 / 25.0) / (1.0 / 20.0 - 1.0 / 30.0);
    assert!(close(psd.cdf(25.0), c0 * f, 1e-12));
    // The quantile inverts the count CDF.
    for k in 1..100 {
        let u = f64::from(k) / 100.0;
        assert!(close(psd.cdf(psd.quantile(u)), u, 1e-12), "u = {u}");
    }
    // Many draws by count carry the mass fractions, and E[pi r^2] is the mean disc area.
    let n = 200_000;
    let draws: Vec<f64> = (0..n)
        .map(|k| psd.quantile((f64::from(k) + 0.5) / f64::from(n)))
        .collect();
    let mass = psd.bin_fractions_in(&draws, Basis::Mass);
    for (m, want) in mass.iter().zip([0.2, 0.4, 0.4]) {
        assert!(close(*m, want, 1e-3), "mass fraction {m} vs {want}");
    }
    let mean_area = draws
        .iter()
        .map(|r| std::f64::consts::PI * r * r)
        .sum::<f64>()
        / f64::from(n);
    assert!(close(mean_area / psd.mean_disc_area(), 1.0, 1e-4));
    let mean_r = draws.iter().sum::<f64>() / f64::from(n);
    assert!(close(mean_r / psd.mean_radius(), 1.0, 1e-4));
    // A count-basis PSD read by mass: each bin weighs (lo^2 + lo hi + hi^2) / 3.
    let paper = Psd::parse("paper").unwrap();
    let w = [
        0.5 * (400.0 + 600.0 + 900.0) / 3.0,
        0.4 * (900.0 + 2400.0 + 6400.0) / 3.0,
        0.1 * (6400.0 + 12000.0 + 22500.0) / 3.0,
    ];
    let sum: f64 = w.iter().sum();
    for (p, w) in paper.bin_probabilities_in(Basis::Mass).iter().zip(w) {
        assert!(close(*p, w / sum, 1e-12));
    }
}

#[test]
fn bad_basis_input_is_a_typed_error_naming_it() {
    let e = Psd::from_cdf_csv("basis = volume\nradius,F\n20,0\n30,1\n").unwrap_err();
    assert!(
        matches!(&e, PsdError::UnknownBasis { found } if found == "volume"),
        "{e}"
    );
    let e = Psd::from_cdf_csv("basis = mass\nbasis: count\nradius,F\n20,0\n30,1\n").unwrap_err();
    assert!(matches!(e, PsdError::DuplicateBasis { line: 2, .. }), "{e}");
    let e = Psd::from_cdf_csv("size,passing\n20,0\n30,1\n").unwrap_err();
    assert!(
        matches!(&e, PsdError::UnknownColumn { line: 1, column: 1, found } if found == "size"),
        "{e}"
    );
    // Percent values in a column not named as percent: the end is 100, not 1.
    let e = Psd::from_cdf_csv("diameter,passing\n40,0\n300,100\n").unwrap_err();
    assert!(matches!(e, PsdError::CdfEnd { line: 3, .. }), "{e}");
    assert!(e.to_string().contains("passing%"), "{e}");
    // Presets keep their meaning.
    let e = Psd::from_arg("paper", Some(Basis::Mass)).unwrap_err();
    assert!(
        matches!(&e, PsdError::PresetBasis { name, .. } if name == "paper"),
        "{e}"
    );
    assert_eq!(
        Psd::from_arg("paper", Some(Basis::Count)).unwrap(),
        Psd::parse("paper").unwrap()
    );
    // A file's basis and the flag must agree.
    let dir = std::env::temp_dir().join(format!("powerpack-psd-basis-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let file = dir.join("sieve.csv");
    std::fs::write(&file, SIEVE).unwrap();
    let path = file.to_str().unwrap();
    let e = Psd::from_arg(path, Some(Basis::Count)).unwrap_err();
    assert!(
        matches!(
            e,
            PsdError::BasisConflict {
                file: Basis::Mass,
                asked: Basis::Count
            }
        ),
        "{e}"
    );
    assert_eq!(
        Psd::from_arg(path, Some(Basis::Mass)).unwrap().basis(),
        Basis::Mass
    );
    assert_eq!(Psd::from_arg(path, None).unwrap().basis(), Basis::Mass);
    // A spec file may carry the field too.
    let spec = dir.join("sieve.psd");
    std::fs::write(&spec, "basis: mass\n0.2:20-30,\n0.4:30-80,\n0.4:80-150\n").unwrap();
    let psd = Psd::from_file(&spec).unwrap();
    assert_eq!(psd.basis(), Basis::Mass);
    assert_eq!(psd.bin_probabilities_in(Basis::Mass), vec![0.2, 0.4, 0.4]);
    std::fs::remove_dir_all(&dir).unwrap();
}

/// The test: a mass-basis sieve curve gives mass fractions within 2 % per bin
/// on the bunny (default run).
#[test]
fn a_mass_basis_sieve_curve_packs_the_bunny_on_its_mass_fractions() {
    let domain = Domain::embedded("bunny").unwrap();
    let psd = Psd::from_cdf_csv(SIEVE).unwrap();
    let r = sample(&domain, &psd, &SampleOptions::default(), |_| {}).unwrap();
    r.packing.validate(&domain).unwrap();
    let m = &r.metrics;
    assert_eq!(m.psd_basis, Basis::Mass);
    let want = psd.bin_probabilities_in(Basis::Mass);
    let got = psd.bin_fractions_in(&r.packing.radii(), Basis::Mass);
    assert_eq!(got, m.bin_mass_fractions);
    for (k, (g, w)) in got.iter().zip(&want).enumerate() {
        assert!(
            (g - w).abs() <= 0.02 * w,
            "bin {k}: mass fraction {g}, the sieve curve says {w}"
        );
    }
    assert!(m.bin_max_error <= 0.02 * 0.2, "{}", m.bin_max_error);
    // By count the same packing is mostly small discs: not the mass fractions.
    assert!(m.bin_fractions[0] > 0.55, "{:?}", m.bin_fractions);
    assert!(m.porosity < 0.15, "porosity {}", m.porosity);
}

#[test]
fn the_cli_takes_psd_basis_and_plots_that_basis() {
    let dir = std::env::temp_dir().join(format!("powerpack-psd-cli-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    let out = dir.join("run");
    let run = Command::new(env!("CARGO_BIN_EXE_powerpack"))
        .args([
            "sample",
            "woody",
            "--psd",
            "0.3:20-30,0.7:30-60",
            "--psd-basis",
            "mass",
            "--quiet",
            "--out",
        ])
        .arg(&out)
        .output()
        .unwrap();
    assert!(
        run.status.success(),
        "{}",
        String::from_utf8_lossy(&run.stderr)
    );
    let stdout = String::from_utf8_lossy(&run.stdout);
    assert!(
        stdout.contains("(by mass)") && stdout.contains("by count"),
        "{stdout}"
    );
    let svg = std::fs::read_to_string(out.join("psd.svg")).unwrap();
    assert!(svg.contains("by mass"), "psd.svg is not on the mass basis");
    let summary: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("summary.json")).unwrap()).unwrap();
    assert_eq!(summary["psd_basis"], "mass");
    assert_eq!(summary["metrics"]["psd_basis"], "mass");
    // A preset asked by mass, and an unknown basis: exit 2 and no output folder.
    for args in [["paper", "mass"], ["0.5:20-30,0.5:30-40", "volume"]] {
        let bad = dir.join("bad");
        let run = Command::new(env!("CARGO_BIN_EXE_powerpack"))
            .args(["sample", "woody", "--psd", args[0], "--psd-basis", args[1]])
            .arg("--out")
            .arg(&bad)
            .output()
            .unwrap();
        assert_eq!(run.status.code(), Some(2), "{args:?}");
        let err = String::from_utf8_lossy(&run.stderr);
        assert!(err.contains(args[1]), "{err}");
        assert!(
            !bad.exists(),
            "{args:?}: an output folder for a refused run"
        );
    }
    let _ = std::fs::remove_dir_all(&dir);
}

/// Radii near the ends of f64's range: the count and mass weights (r^2, 1 / (lo hi))
/// overflow as plain products, but the fractions on either basis stay finite, positive
/// where the bins have mass, and sum to 1; quantiles stay in range and monotone.
#[test]
fn extreme_radii_keep_both_bases_finite() {
    for spec in [
        "0.5:1e-300-1e-299,0.5:1e299-1e300",
        "0.5:1e-30-2e-30,0.5:1e30-1e31",
    ] {
        for basis in [Basis::Count, Basis::Mass] {
            let psd = Psd::parse(spec).unwrap().with_basis(basis);
            for on in [Basis::Count, Basis::Mass] {
                let p = psd.bin_probabilities_in(on);
                assert!(
                    p.iter().all(|x| x.is_finite() && *x >= 0.0),
                    "{spec} {basis} on {on}: {p:?}"
                );
                assert!(close(p.iter().sum::<f64>(), 1.0, 1e-12), "{p:?}");
            }
            let mut last = 0.0;
            for k in 0..=16 {
                let r = psd.quantile(f64::from(k) / 16.0);
                assert!(
                    r >= psd.min_radius() && r <= psd.max_radius() && r >= last,
                    "{spec} {basis}: quantile {r}"
                );
                last = r;
            }
        }
    }
}
