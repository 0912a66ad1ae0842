//! The sampler at DEM scale, timed as a user runs it: `powerpack sample --polygon B` as a
//! separate process, where B is the bunny scaled so that the default packing has about n
//! discs (default options and PSD). Reports wall time, CPU time, peak RSS, porosity,
//! RMSPE and bin RMSPE as a Markdown table (issue #20).
//!
//! `cargo build --release && cargo run --release --example dem_scale [-- 1000 10000 100000]`
//! (the sizes default to 1e3, 1e4 and 1e5; 1e6 takes tens of minutes). With
//! `DEM_SCALE_KEEP=DIR` the shapes and run folders (summary.json has each stage's time)
//! are kept in DIR.

use powerpack::polygon::Domain;
use std::path::{Path, PathBuf};
use std::process::Command;
use std::time::Instant;

/// Default discs in the unscaled bunny (`powerpack sample bunny`).
const BUNNY_DISCS: f64 = 466.0;

fn main() {
    let sizes: Vec<f64> = {
        let given: Vec<f64> = std::env::args()
            .skip(1)
            .map(|a| a.parse().expect("sizes are numbers of discs"))
            .collect();
        if given.is_empty() {
            vec![1e3, 1e4, 1e5]
        } else {
            given
        }
    };
    let exe = powerpack_binary();
    let work = tempfile::tempdir().expect("a temporary folder");
    let keep = std::env::var_os("DEM_SCALE_KEEP").map(PathBuf::from);
    let folder = keep.unwrap_or_else(|| work.path().to_path_buf());
    std::fs::create_dir_all(&folder).expect("the output folder");
    let bunny = Domain::embedded("bunny").expect("the embedded bunny");
    println!("| n asked | discs | wall s | CPU s | CPU / wall | peak MB | bytes / disc | porosity | RMSPE | bin RMSPE |");
    println!("|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|");
    for n in sizes {
        let k = (n / BUNNY_DISCS).sqrt();
        let shape = folder.join(format!("bunny_{n}.json"));
        write_shape(&bunny.scaled(k).expect("a scaled bunny"), &shape);
        let out = folder.join(format!("out_{n}"));
        let run = timed(
            Command::new(&exe)
                .arg("sample")
                .arg("--polygon")
                .arg(&shape)
                .arg("--out")
                .arg(&out)
                .arg("--quiet")
                .stdout(std::process::Stdio::null()),
        );
        let summary: serde_json::Value = serde_json::from_str(
            &std::fs::read_to_string(out.join("summary.json")).expect("summary.json"),
        )
        .expect("summary.json is JSON");
        let m = &summary["metrics"];
        let discs = m["count"].as_f64().unwrap_or(0.0);
        println!(
            "| {n:.0} | {discs:.0} | {:.1} | {:.1} | {:.2} | {:.0} | {:.0} | {:.4} | {:.4} | {:.4} |",
            run.wall,
            run.cpu,
            run.cpu / run.wall,
            run.peak_bytes / 1e6,
            run.peak_bytes / discs,
            m["porosity"].as_f64().unwrap_or(f64::NAN),
            m["rmspe"].as_f64().unwrap_or(f64::NAN),
            m["bin_rmspe"].as_f64().unwrap_or(f64::NAN),
        );
    }
}

/// The `powerpack` binary next to this example's folder (target/release/powerpack).
fn powerpack_binary() -> PathBuf {
    let me = std::env::current_exe().expect("this example's path");
    let exe = me
        .parent()
        .and_then(Path::parent)
        .map(|d| d.join("powerpack"))
        .expect("the target folder");
    if !exe.exists() {
        eprintln!(
            "{} is missing: run `cargo build --release` first",
            exe.display()
        );
        std::process::exit(2);
    }
    exe
}

fn write_shape(domain: &Domain, path: &Path) {
    let ring = |r: &[powerpack::predicates::Point2]| -> Vec<[f64; 2]> {
        r.iter().map(|p| [p.x, p.y]).collect()
    };
    let json = serde_json::json!({
        "name": "bunny",
        "outer": ring(domain.outer()),
        "holes": domain.holes().iter().map(|h| ring(h)).collect::<Vec<_>>(),
    });
    std::fs::write(path, json.to_string()).expect("the shape file");
}

struct Run {
    wall: f64,
    cpu: f64,
    peak_bytes: f64,
}

/// Runs `cmd` to its end; its wall time, its CPU time (user + system) and its peak
/// resident memory, from `wait4` on this very process.
// `wait4` below reaps the child, which clippy cannot see.
#[allow(clippy::zombie_processes)]
fn timed(cmd: &mut Command) -> Run {
    let t0 = Instant::now();
    let child = cmd.spawn().expect("powerpack starts");
    let mut status = 0;
    // SAFETY: a zeroed rusage is a valid out-parameter, and the pid is our child's.
    let mut usage: libc::rusage = unsafe { std::mem::zeroed() };
    let pid = unsafe { libc::wait4(child.id() as libc::pid_t, &mut status, 0, &mut usage) };
    let wall = t0.elapsed().as_secs_f64();
    assert!(pid > 0, "wait4 failed");
    assert!(
        libc::WIFEXITED(status) && libc::WEXITSTATUS(status) == 0,
        "powerpack sample failed (status {status})"
    );
    let secs = |t: libc::timeval| t.tv_sec as f64 + t.tv_usec as f64 * 1e-6;
    Run {
        wall,
        cpu: secs(usage.ru_utime) + secs(usage.ru_stime),
        // Linux reports ru_maxrss in KiB.
        peak_bytes: usage.ru_maxrss as f64 * 1024.0,
    }
}
