//! `powerpack skeleton --weights ... --nodes FILE` through the built binary: the weights
//! follow the documented edge order, the nodes file is what the CGAL harnesses print,
//! and bad weights fail with a typed message and no output file.

use std::path::Path;
use std::process::{Command, Output};

fn run(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_powerpack"))
        .args(args)
        .output()
        .unwrap()
}

fn nodes_of(path: &Path) -> Vec<(f64, f64, f64)> {
    let text = std::fs::read_to_string(path).unwrap();
    let mut lines = text.lines();
    let n: usize = lines
        .next()
        .unwrap()
        .strip_prefix("nodes ")
        .unwrap()
        .parse()
        .unwrap();
    let nodes: Vec<(f64, f64, f64)> = lines
        .map(|l| {
            let v: Vec<f64> = l.split_whitespace().map(|t| t.parse().unwrap()).collect();
            (v[0], v[1], v[2])
        })
        .collect();
    assert_eq!(nodes.len(), n);
    nodes
}

/// The rectangle [0,4]x[0,2] as JSON, counterclockwise or clockwise from (0,0).
fn rectangle(dir: &Path, clockwise: bool) -> String {
    let ring = if clockwise {
        "[[0,0],[0,2],[4,2],[4,0]]"
    } else {
        "[[0,0],[4,0],[4,2],[0,2]]"
    };
    let path = dir.join(format!("rect_{clockwise}.json"));
    std::fs::write(&path, format!(r#"{{"outer":{ring}}}"#)).unwrap();
    path.display().to_string()
}

fn assert_nodes(got: &[(f64, f64, f64)], want: &[(f64, f64, f64)]) {
    assert_eq!(got.len(), want.len(), "{got:?}");
    for (g, w) in got.iter().zip(want) {
        assert!(
            (g.0 - w.0).abs() < 1e-12 && (g.1 - w.1).abs() < 1e-12 && (g.2 - w.2).abs() < 1e-12,
            "{got:?}, want {want:?}"
        );
    }
}

#[test]
fn weights_move_the_nodes_in_the_documented_edge_order() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("out.nodes");
    let o = out.to_str().unwrap();
    // Unweighted (no --weights): the rectangle's two nodes at (1,1) and (3,1), t = 1.
    let r = run(&[
        "skeleton",
        "--polygon",
        &rectangle(dir.path(), false),
        "--nodes",
        o,
    ]);
    assert!(r.status.success(), "{}", String::from_utf8_lossy(&r.stderr));
    assert_nodes(&nodes_of(&out), &[(1.0, 1.0, 1.0), (3.0, 1.0, 1.0)]);
    // Edge 1 (from (4,0) to (4,2)) at speed 2: x = 4 - 2t meets y = t, y = 2 - t at
    // t = 1, x = 2. The weights follow the file's edges: in the clockwise file that edge
    // is edge 2 (from (4,2) to (4,0)), though the ring is stored reversed; the weights
    // may come from a file.
    let wfile = dir.path().join("w.txt");
    std::fs::write(&wfile, "1 1\n2, 1\n").unwrap();
    for (clockwise, weights) in [(false, "1,2,1,1"), (true, wfile.to_str().unwrap())] {
        let poly = rectangle(dir.path(), clockwise);
        let r = run(&[
            "skeleton",
            "--polygon",
            &poly,
            "--weights",
            weights,
            "--nodes",
            o,
        ]);
        assert!(r.status.success(), "{}", String::from_utf8_lossy(&r.stderr));
        assert_nodes(&nodes_of(&out), &[(1.0, 1.0, 1.0), (2.0, 1.0, 1.0)]);
    }
}

/// A hole written counterclockwise is stored reversed; its weights still follow the
/// file. The same polygon with the hole written clockwise (the same edges the other way
/// round, first vertex kept) and its weights in that file's order gives the same nodes.
#[test]
fn hole_weights_follow_the_file_whichever_way_it_turns() {
    let dir = tempfile::tempdir().unwrap();
    let outer = "[[0,0],[10,0],[10,10],[0,10]]";
    let cases = [
        ("ccw", "[[3,3],[6,3],[6,5],[3,5]]", "1,1,1,1,2,1,3,1"),
        ("cw", "[[3,3],[3,5],[6,5],[6,3]]", "1,1,1,1,1,3,1,2"),
    ];
    let mut got = Vec::new();
    for (name, hole, weights) in cases {
        let poly = dir.path().join(format!("{name}.json"));
        std::fs::write(&poly, format!(r#"{{"outer":{outer},"holes":[{hole}]}}"#)).unwrap();
        let out = dir.path().join(format!("{name}.nodes"));
        let r = run(&[
            "skeleton",
            "--polygon",
            poly.to_str().unwrap(),
            "--weights",
            weights,
            "--nodes",
            out.to_str().unwrap(),
        ]);
        assert!(r.status.success(), "{}", String::from_utf8_lossy(&r.stderr));
        got.push(nodes_of(&out));
    }
    assert!(!got[0].is_empty());
    assert_nodes(&got[0], &got[1]);
}

#[test]
fn bad_weights_fail_with_a_message_and_no_nodes_file() {
    let dir = tempfile::tempdir().unwrap();
    let poly = rectangle(dir.path(), false);
    let out = dir.path().join("bad.nodes");
    let cases = [
        ("1,2,1", "4 weights are needed (one per edge), 3 were given"),
        (
            "1,2,1,1,1",
            "4 weights are needed (one per edge), 5 were given",
        ),
        ("", "4 weights are needed (one per edge), 0 were given"),
        ("1,0,1,1", "edge 1: weight 0 must be finite and positive"),
        ("1,1,-2,1", "edge 2: weight -2 must be finite and positive"),
        (
            "1,1,1,nan",
            "edge 3: weight NaN must be finite and positive",
        ),
        (
            "inf,1,1,1",
            "edge 0: weight inf must be finite and positive",
        ),
        ("1,fast,1,1", "--weights: `fast` is not a number"),
    ];
    for (weights, needle) in cases {
        let r = run(&[
            "skeleton",
            "--polygon",
            &poly,
            "--weights",
            weights,
            "--nodes",
            out.to_str().unwrap(),
        ]);
        let err = String::from_utf8_lossy(&r.stderr);
        assert_eq!(r.status.code(), Some(2), "{weights}: {err}");
        assert!(err.contains(needle), "{weights}: `{err}` lacks `{needle}`");
        assert!(!err.contains("panicked"), "{weights}: {err}");
        assert!(!out.exists(), "{weights}: a nodes file was written");
    }
}

/// Trial 85553 of seed 4 of `stress_counts_integer_stars` (tests/skeleton.rs): the walls
/// of its steps enclose a region no edge sweeps. The CLI says so, exits 2 and writes
/// neither the nodes file nor the picture.
#[test]
fn walls_enclosing_a_region_fail_with_a_message_and_no_output() {
    let dir = tempfile::tempdir().unwrap();
    let ring = "[[4.5,0],[2.5,1.5],[2,2.5],[0.5,3],[-1,3.5],[-2,2.5],[-3,1.5],[-3.5,0],\
                [-3,-1.5],[-2,-2.5],[-1,-3.5],[0.5,-3],[2,-2.5],[2,-1]]";
    let poly = dir.path().join("star.json");
    std::fs::write(&poly, format!(r#"{{"outer":{ring}}}"#)).unwrap();
    let (nodes, svg) = (dir.path().join("out.nodes"), dir.path().join("out.svg"));
    let r = run(&[
        "skeleton",
        "--polygon",
        poly.to_str().unwrap(),
        "--weights",
        "1,1,3,2,3,1,1,2,3,3,3,1,1,2",
        "--nodes",
        nodes.to_str().unwrap(),
        "--svg",
        svg.to_str().unwrap(),
    ]);
    let err = String::from_utf8_lossy(&r.stderr);
    assert_eq!(r.status.code(), Some(2), "{err}");
    assert!(err.contains("enclose a region"), "{err}");
    assert!(!nodes.exists() && !svg.exists());
    // Equal weights build.
    let r = run(&["skeleton", "--polygon", poly.to_str().unwrap()]);
    assert!(r.status.success(), "{}", String::from_utf8_lossy(&r.stderr));
}

/// A weight so small that the offset times would overflow: exit 2, the edge and the
/// accepted range named, no output files.
#[test]
fn a_weight_beyond_the_float_times_fails_with_a_message_and_no_output() {
    let dir = tempfile::tempdir().unwrap();
    let poly = dir.path().join("square.json");
    std::fs::write(&poly, r#"{"outer":[[0,0],[4,0],[4,4],[0,4]]}"#).unwrap();
    let svg = dir.path().join("out.svg");
    let r = run(&[
        "skeleton",
        "--polygon",
        poly.to_str().unwrap(),
        "--weights",
        "1,1e-300,1,1",
        "--svg",
        svg.to_str().unwrap(),
    ]);
    let err = String::from_utf8_lossy(&r.stderr);
    assert_eq!(r.status.code(), Some(2), "{err}");
    assert!(err.contains("edge 1: weight 1e-300 is outside"), "{err}");
    assert!(!svg.exists());
}
