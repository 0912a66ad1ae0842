//! The DEM stability check. The verdict logic runs everywhere on synthetic frames; the
//! LIGGGHTS runs only where `liggghts` is installed (otherwise they say so and pass).

use powerpack::dem::dump::{Atom, Frame};
use powerpack::dem::{self, DemOptions, Verdict};
use powerpack::io::export::{LiggghtsSetup, Walls};
use powerpack::io::particles::write_csv;
use powerpack::optimize::{Packing, Particle};
use std::process::Command;

fn skip() -> bool {
    if dem::liggghts_available() {
        return false;
    }
    println!("liggghts not installed, skipping");
    true
}

/// Two discs at rest, one of them lifted by `lift` (m) and moving at `v` (m/s) in the
/// second frame.
fn frames(lift: f64, v: f64) -> Vec<Frame> {
    let atom = |id, y, vy| Atom {
        id,
        x: 0.5 * id as f64,
        y,
        vx: 0.0,
        vy,
        omegaz: 0.0,
        mass: 1.0,
        radius: 0.1,
    };
    vec![
        Frame {
            step: 0,
            atoms: vec![atom(1, 0.1, 0.0), atom(2, 0.1, 0.0)],
        },
        Frame {
            step: 100,
            atoms: vec![atom(1, 0.1 + lift, v), atom(2, 0.1, 0.0)],
        },
    ]
}

fn walls() -> Walls {
    Walls {
        left: 0.0,
        right: 1.2,
        floor: 0.0,
        top: 0.2,
        max_r: 0.1,
    }
}

#[test]
fn verdict_follows_the_energy_balance() {
    let setup = LiggghtsSetup::default();
    // E_ref = M g r_mean = 2 * 9.81 * 0.1.
    let e_ref = 2.0 * dem::G * 0.1;
    // Falling: energy only goes down.
    let r = dem::analyse(&frames(-0.06, -1.0), &walls(), &setup).unwrap();
    assert_eq!(r.verdict, Verdict::Stable);
    assert_eq!(r.released, 0.0);
    assert!((r.e_ref - e_ref).abs() < 1e-12);
    assert_eq!(r.max_speed, 1.0);
    // A small rise: stored energy released.
    let r = dem::analyse(&frames(0.0, 0.5), &walls(), &setup).unwrap();
    assert_eq!(r.verdict, Verdict::StoredEnergy);
    assert!((r.released - 0.125).abs() < 1e-12);
    // A big rise: explosion.
    let r = dem::analyse(&frames(0.0, 3.0), &walls(), &setup).unwrap();
    assert_eq!(r.verdict, Verdict::Explodes);
    // A disc wholly above the box is thrown out, whatever the energy says.
    let r = dem::analyse(&frames(0.25, 0.0), &walls(), &setup).unwrap();
    assert_eq!((r.verdict, r.thrown_out), (Verdict::Explodes, 1));
    // A disc missing from a later frame was lost.
    let mut f = frames(0.0, 0.0);
    f[1].atoms.pop();
    let r = dem::analyse(&f, &walls(), &setup).unwrap();
    assert_eq!((r.lost, r.thrown_out), (1, 1));
    assert!(dem::analyse(&[], &walls(), &setup).is_err());
}

/// A grid of discs, radii 20 to 35, centres `pitch` apart: with a pitch of 74 they
/// have gaps; with less than 40 neighbours overlap.
fn rows(pitch: f64) -> Packing {
    let mut ps = Vec::new();
    for j in 0..8 {
        for i in 0..12 {
            let r = 20.0 + 5.0 * f64::from((i * 7 + j * 3) % 4);
            let (x, y) = (f64::from(i) * pitch + 40.0, f64::from(j) * pitch + 40.0);
            ps.push(Particle::new(x, y, r, r));
        }
    }
    Packing::new(ps)
}

#[test]
fn liggghts_settles_a_valid_packing_and_explodes_an_overlapping_one() {
    if skip() {
        return;
    }
    let options = DemOptions {
        setup: LiggghtsSetup {
            steps: 6000,
            ..DemOptions::default().setup
        },
        ..DemOptions::default()
    };
    let ok = dem::run(&rows(74.0), &options).unwrap();
    assert_eq!(ok.verdict, Verdict::Stable, "{:#?}", ok.lines());
    assert_eq!(ok.thrown_out, 0);
    assert!(ok.final_delta < 0.0, "settling dissipates");
    assert!(
        (ok.early_ke_ratio - 1.0).abs() < 0.05,
        "{}",
        ok.early_ke_ratio
    );
    let bad = dem::run(&rows(36.0), &options).unwrap();
    assert_eq!(bad.verdict, Verdict::Explodes, "{:#?}", bad.lines());
    assert!(bad.released_rel > 1.0 && bad.early_ke_ratio > 10.0);
    assert!(bad.max_speed > ok.max_speed);
}

#[test]
fn dem_check_on_a_sampled_bunny_and_its_inflated_copy() {
    if skip() {
        return;
    }
    let bin = env!("CARGO_BIN_EXE_powerpack");
    let dir = tempfile::tempdir().unwrap();
    let run = |args: &[&str]| {
        let o = Command::new(bin).args(args).output().unwrap();
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
        String::from_utf8_lossy(&o.stdout).to_string()
    };
    let d = dir.path().to_str().unwrap();
    run(&["sample", "bunny", "--out", d, "--quiet"]);
    let text = run(&["dem-check", d, "--steps", "10000"]);
    assert!(text.contains("verdict          STABLE"), "{text}");
    let json: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.path().join("dem.json")).unwrap())
            .unwrap();
    assert_eq!(json["report"]["verdict"], "STABLE");
    assert!(dir.path().join("dem_energy.svg").is_file());
    let dem_json = dir.path().join("dem.json");
    let text = run(&[
        "dem-check",
        d,
        "--steps",
        "2000",
        "--inflate",
        "1.15",
        "--compare",
        dem_json.to_str().unwrap(),
    ]);
    assert!(text.contains("verdict          EXPLODES"), "{text}");
    let svg = std::fs::read_to_string(dir.path().join("dem_inflated_energy.svg")).unwrap();
    assert!(svg.contains("STABLE") && svg.contains("EXPLODES"));
}

#[test]
fn dem_check_errors_are_typed() {
    let bin = env!("CARGO_BIN_EXE_powerpack");
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(dir.path().join("particles.csv"), write_csv(&rows(74.0))).unwrap();
    let o = Command::new(bin)
        .arg("dem-check")
        .arg(dir.path())
        .args(["--liggghts", "/nonexistent/liggghts"])
        .output()
        .unwrap();
    assert_eq!(o.status.code(), Some(2));
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(err.contains("liggghts not installed"), "{err}");
    // No particles_unfixed.csv in this run folder.
    let o = Command::new(bin)
        .arg("dem-check")
        .arg(dir.path())
        .arg("--unfixed")
        .output()
        .unwrap();
    assert_eq!(o.status.code(), Some(2));
    assert!(!dir.path().join("dem.json").exists());
}

#[test]
fn periodic_mode_sees_an_overlap_across_the_seam_only() {
    if skip() {
        return;
    }
    use powerpack::polygon::Domain;
    let cell = Domain::periodic(600.0, 600.0).unwrap();
    // Two discs 60 apart across x = 0 (at x = 20 and x = 560), radii 30: touching. The
    // second one 10 % larger overlaps the first across the seam, and nowhere else.
    let pair = |r2: f64| {
        Packing::new(vec![
            Particle::new(20.0, 300.0, 30.0, 30.0),
            Particle::new(560.0, 300.0, r2, r2),
            Particle::new(300.0, 100.0, 40.0, 40.0),
        ])
    };
    let options = DemOptions {
        setup: LiggghtsSetup {
            steps: 2000,
            ..DemOptions::default().setup
        },
        period: cell.period(),
        ..DemOptions::default()
    };
    pair(29.0).validate(&cell).unwrap();
    let ok = dem::run(&pair(29.0), &options).unwrap();
    assert!(ok.periodic);
    assert_eq!(ok.verdict, Verdict::Stable, "{:#?}", ok.lines());
    assert_eq!(
        ok.released, 0.0,
        "nothing moves without gravity or contacts"
    );
    assert!(pair(33.0).validate(&cell).is_err());
    let bad = dem::run(&pair(33.0), &options).unwrap();
    assert_ne!(bad.verdict, Verdict::Stable, "{:#?}", bad.lines());
    assert!(bad.released > 0.0);
}
