//! Exports: each format parses back to the packing it came from, and bad input is a
//! typed error (exit status 2 from the CLI) that writes nothing.

use powerpack::io::export::{export, Format};
use powerpack::io::particles::{parse_csv, write_csv};
use powerpack::optimize::{Packing, Particle};
use std::process::Command;

fn packing() -> Packing {
    // A small irregular row: varied radii, none overlapping.
    let mut x = 0.0;
    let ps = (0..7)
        .map(|i| {
            let r = 20.0 + 7.5 * f64::from(i % 3);
            x += 2.0 * r + 1.5;
            Particle::new(x, 100.0 + 10.0 * f64::from(i), r, r * 1.1)
        })
        .collect();
    Packing::new(ps)
}

fn file(files: &[(String, String)], name: &str) -> String {
    files
        .iter()
        .find(|(n, _)| n == name)
        .map(|(_, t)| t.clone())
        .unwrap_or_else(|| {
            panic!(
                "no {name} in {:?}",
                files.iter().map(|f| &f.0).collect::<Vec<_>>()
            )
        })
}

/// A small XML well-formedness check: tags nest and close, attributes are quoted.
fn check_xml(text: &str) -> Result<(), String> {
    let mut stack: Vec<String> = Vec::new();
    let mut rest = text;
    while let Some(open) = rest.find('<') {
        let close = rest[open..].find('>').ok_or("unclosed `<`")? + open;
        let tag = &rest[open + 1..close];
        rest = &rest[close + 1..];
        if tag.starts_with('?') || tag.starts_with("!--") {
            continue;
        }
        if let Some(name) = tag.strip_prefix('/') {
            match stack.pop() {
                Some(top) if top == name.trim() => {}
                other => return Err(format!("`</{name}>` closes {other:?}")),
            }
            continue;
        }
        let self_closing = tag.ends_with('/');
        let body = tag.trim_end_matches('/');
        let name = body.split_whitespace().next().ok_or("empty tag")?;
        if body.matches('"').count() % 2 != 0 {
            return Err(format!("unbalanced quotes in <{tag}>"));
        }
        if !self_closing {
            stack.push(name.to_string());
        }
    }
    if stack.is_empty() {
        Ok(())
    } else {
        Err(format!("unclosed {stack:?}"))
    }
}

/// The numbers of the `<DataArray ... Name="name" ...>` element (or the first one
/// under `<Points>` when `name` is "points").
fn data_array(text: &str, name: &str) -> Vec<f64> {
    let start = if name == "points" {
        text.find("<Points>").expect("Points")
            + text[text.find("<Points>").expect("Points")..]
                .find("<DataArray")
                .expect("DataArray")
    } else {
        text.find(&format!("Name=\"{name}\"")).expect("array")
    };
    let body_start = text[start..].find('>').expect(">") + start + 1;
    let body_end = text[body_start..].find("</DataArray>").expect("end") + body_start;
    text[body_start..body_end]
        .split_whitespace()
        .map(|v| v.parse().expect("a number"))
        .collect()
}

#[test]
fn vtk_is_well_formed_with_radius_point_data() {
    let p = packing();
    let files = export(&p, Format::Vtk, 1.0).unwrap();
    let text = file(&files, "particles.vtp");
    check_xml(&text).unwrap();
    let n = p.len();
    assert!(text.contains(&format!("NumberOfPoints=\"{n}\"")));
    assert!(text.contains("type=\"PolyData\""));
    assert_eq!(data_array(&text, "radius"), p.radii());
    let targets: Vec<f64> = p.particles.iter().map(|q| q.target_r).collect();
    assert_eq!(data_array(&text, "target_radius"), targets);
    let xyz = data_array(&text, "points");
    assert_eq!(xyz.len(), 3 * n);
    for (k, q) in p.particles.iter().enumerate() {
        assert_eq!(
            [xyz[3 * k], xyz[3 * k + 1], xyz[3 * k + 2]],
            [q.x, q.y, 0.0]
        );
    }
    assert_eq!(data_array(&text, "connectivity").len(), n);
    assert!(check_xml("<a><b></a></b>").is_err(), "the checker checks");
}

#[test]
fn liggghts_data_file_has_header_box_and_atoms() {
    let p = packing();
    let scale = 0.001;
    let files = export(&p, Format::Liggghts, scale).unwrap();
    let data = file(&files, "particles.data");
    let lines: Vec<&str> = data.lines().collect();
    assert!(lines.contains(&format!("{} atoms", p.len()).as_str()));
    assert!(lines.contains(&"1 atom types"));
    let bounds = |key: &str| -> (f64, f64) {
        let l = lines.iter().find(|l| l.ends_with(key)).expect(key);
        let v: Vec<f64> = l
            .split_whitespace()
            .take(2)
            .map(|v| v.parse().unwrap())
            .collect();
        (v[0], v[1])
    };
    let (xlo, xhi) = bounds("xlo xhi");
    let (ylo, yhi) = bounds("ylo yhi");
    let (zlo, zhi) = bounds("zlo zhi");
    assert!(zlo < 0.0 && zhi > 0.0, "2D: z straddles 0");
    let at = lines
        .iter()
        .position(|l| *l == "Atoms")
        .expect("Atoms section");
    let atoms: Vec<Vec<f64>> = lines[at + 1..]
        .iter()
        .filter(|l| !l.trim().is_empty())
        .map(|l| l.split_whitespace().map(|v| v.parse().unwrap()).collect())
        .collect();
    assert_eq!(atoms.len(), p.len());
    for (k, (a, q)) in atoms.iter().zip(&p.particles).enumerate() {
        // id type diameter density x y z
        assert_eq!(a.len(), 7);
        assert_eq!(a[0], (k + 1) as f64);
        assert_eq!(a[1], 1.0);
        assert!((a[2] - 2.0 * q.r * scale).abs() < 1e-15);
        assert_eq!(a[3], 2500.0);
        assert!((a[4] - q.x * scale).abs() < 1e-15 && (a[5] - q.y * scale).abs() < 1e-15);
        assert_eq!(a[6], 0.0);
        assert!(a[4] - a[2] / 2.0 > xlo && a[4] + a[2] / 2.0 < xhi);
        assert!(a[5] - a[2] / 2.0 > ylo && a[5] + a[2] / 2.0 < yhi);
    }
    let script = file(&files, "in.liggghts");
    for needed in [
        "dimension 2",
        "enforce2d",
        "model hertz",
        "read_data particles.data",
        "fix gravity all gravity 9.81",
        "yplane",
        "units si",
    ] {
        assert!(script.contains(needed), "script lacks `{needed}`");
    }
    assert_eq!(script.matches("xplane").count(), 2, "two side walls");
}

#[test]
fn yade_csv_and_json_round_trip() {
    let p = packing();
    let files = export(&p, Format::Yade, 2.0).unwrap();
    let rows: Vec<Vec<f64>> = file(&files, "particles.yade.txt")
        .lines()
        .filter(|l| !l.starts_with('#'))
        .map(|l| l.split_whitespace().map(|v| v.parse().unwrap()).collect())
        .collect();
    assert_eq!(rows.len(), p.len());
    for (r, q) in rows.iter().zip(&p.particles) {
        assert_eq!(r, &vec![2.0 * q.x, 2.0 * q.y, 0.0, 2.0 * q.r]);
    }
    let csv = file(&export(&p, Format::Csv, 1.0).unwrap(), "particles.csv");
    assert_eq!(csv, write_csv(&p));
    assert_eq!(parse_csv(&csv).unwrap(), p);
    let json = file(&export(&p, Format::Json, 1.0).unwrap(), "particles.json");
    let v: serde_json::Value = serde_json::from_str(&json).unwrap();
    assert_eq!(v["count"], p.len());
    assert_eq!(v["scale"], 1.0);
    let back: Vec<Particle> = v["particles"]
        .as_array()
        .unwrap()
        .iter()
        .map(|o| {
            let f = |k: &str| o[k].as_f64().unwrap();
            Particle::new(f("x"), f("y"), f("r"), f("target_r"))
        })
        .collect();
    assert_eq!(Packing::new(back), p);
}

#[test]
fn cli_exports_and_rejects_bad_input_without_writing() {
    let bin = env!("CARGO_BIN_EXE_powerpack");
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(dir.path().join("particles.csv"), write_csv(&packing())).unwrap();
    let out = dir.path().join("out");
    let ok = Command::new(bin)
        .args([
            "export", "--format", "liggghts", "--scale", "0.001", "--out",
        ])
        .arg(&out)
        .arg(dir.path())
        .output()
        .unwrap();
    assert!(
        ok.status.success(),
        "{}",
        String::from_utf8_lossy(&ok.stderr)
    );
    assert!(out.join("particles.data").is_file() && out.join("in.liggghts").is_file());
    // Default output folder: next to the particles file.
    let ok = Command::new(bin)
        .args(["export", "--format", "vtk", "--particles"])
        .arg(dir.path().join("particles.csv"))
        .output()
        .unwrap();
    assert!(ok.status.success());
    assert!(dir.path().join("export/particles.vtp").is_file());

    std::fs::write(dir.path().join("bad.csv"), "x,y,r\n1,2,-3\n").unwrap();
    let bad_out = dir.path().join("bad_out");
    for args in [
        vec!["--format", "vtk", "--particles", "bad.csv"],
        vec!["--format", "stl", "--particles", "particles.csv"],
        vec![
            "--format",
            "yade",
            "--scale=-1",
            "--particles",
            "particles.csv",
        ],
        vec!["--format", "csv", "--particles", "missing.csv"],
    ] {
        let r = Command::new(bin)
            .current_dir(dir.path())
            .arg("export")
            .args(&args)
            .arg("--out")
            .arg(&bad_out)
            .output()
            .unwrap();
        assert_eq!(r.status.code(), Some(2), "{args:?}");
        let err = String::from_utf8_lossy(&r.stderr);
        assert!(err.starts_with("powerpack: error:"), "{err}");
        assert!(!bad_out.exists(), "{args:?} wrote output");
    }
}

#[test]
fn sample_exports_after_its_normal_outputs() {
    let bin = env!("CARGO_BIN_EXE_powerpack");
    let dir = tempfile::tempdir().unwrap();
    let run = |extra: &[&str]| {
        Command::new(bin)
            .args(["sample", "cow", "--iterations", "3", "--quiet", "--out"])
            .arg(dir.path())
            .args(extra)
            .output()
            .unwrap()
    };
    let o = run(&["--export", "vtk,yade", "--export", "liggghts"]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let export = dir.path().join("export");
    for f in [
        "particles.vtp",
        "particles.yade.txt",
        "particles.data",
        "in.liggghts",
    ] {
        assert!(export.join(f).is_file(), "{f}");
    }
    // The export holds the packing of particles.csv.
    let p = parse_csv(&std::fs::read_to_string(dir.path().join("particles.csv")).unwrap()).unwrap();
    let vtp = std::fs::read_to_string(export.join("particles.vtp")).unwrap();
    assert_eq!(data_array(&vtp, "radius"), p.radii());
    // A bad format fails before the run, writing nothing.
    let other = tempfile::tempdir().unwrap();
    let o = Command::new(bin)
        .args(["sample", "cow", "--quiet", "--export", "stl", "--out"])
        .arg(other.path().join("run"))
        .output()
        .unwrap();
    assert_eq!(o.status.code(), Some(2));
    assert!(!other.path().join("run").exists());
}
