//! Times `validate` (and `validate_full`) on one built triangulation, several times:
//! `cargo run --release --example validate_time -- POINTS [REPEAT]`.
use std::time::Instant;

/// User + system CPU seconds of this process, all threads (/proc/self/stat, Linux).
fn cpu() -> f64 {
    let s = std::fs::read_to_string("/proc/self/stat").unwrap_or_default();
    let after = s.rsplit(')').next().unwrap_or("");
    let f: Vec<f64> = after
        .split_whitespace()
        .map(|x| x.parse().unwrap_or(0.0))
        .collect();
    // Fields 14 and 15 of the file (utime, stime) are 12 and 13 after the name.
    (f.get(11).copied().unwrap_or(0.0) + f.get(12).copied().unwrap_or(0.0)) / 100.0
}

/// Peak resident memory so far in MiB (/proc/self/status, Linux).
fn peak_mib() -> f64 {
    let s = std::fs::read_to_string("/proc/self/status").unwrap_or_default();
    s.lines()
        .find_map(|l| l.strip_prefix("VmHWM:"))
        .and_then(|v| v.trim().trim_end_matches("kB").trim().parse::<f64>().ok())
        .map_or(0.0, |kb| kb / 1024.0)
}

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let text = std::fs::read_to_string(&args[1]).expect("read");
    let repeat: usize = args.get(2).map_or(5, |s| s.parse().expect("repeat"));
    let pts = powerpack::io::points::parse_parallel(text).expect("parse");
    println!("peak after parse {:.1} MiB", peak_mib());
    let (t0, c0) = (Instant::now(), cpu());
    let t = powerpack::power::RegularTriangulation::from_points(pts).expect("build");
    let (build, build_cpu) = (t0.elapsed().as_secs_f64(), cpu() - c0);
    println!("build wall {build:.4} cpu {build_cpu:.2}");
    println!("peak after build {:.1} MiB", peak_mib());
    for _ in 0..repeat {
        let (t1, c1) = (Instant::now(), cpu());
        t.validate().expect("valid");
        let (v, vc) = (t1.elapsed().as_secs_f64(), cpu() - c1);
        println!(
            "validate wall {v:.4} ({:.3} of the build) cpu {vc:.2} ({:.3} of the build)",
            v / build,
            vc / build_cpu
        );
    }
    println!("peak after validate {:.1} MiB", peak_mib());
    let (t1, c1) = (Instant::now(), cpu());
    t.validate_full().expect("valid");
    println!(
        "validate_full wall {:.4} cpu {:.2}",
        t1.elapsed().as_secs_f64(),
        cpu() - c1
    );
}
