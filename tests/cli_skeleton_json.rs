//! `powerpack skeleton --json FILE` through the built binary: the skeleton in the
//! polygon file's numbering. A clockwise outer ring and a counterclockwise hole (both
//! reversed by the domain) with a different weight on every edge make a wrong mapping
//! of vertices, edges or weights visible: every arc endpoint must lie on the offset
//! lines of the file edges named on its sides, at the file's weights.

use serde_json::Value;
use std::path::Path;
use std::process::{Command, Output};

/// `powerpack skeleton --polygon POLY ARGS... --json OUT`.
fn skeleton_json(poly: &Path, args: &[&str], out: &Path) -> Output {
    Command::new(env!("CARGO_BIN_EXE_powerpack"))
        .args(["skeleton", "--polygon", poly.to_str().unwrap()])
        .args(args)
        .args(["--json", out.to_str().unwrap()])
        .output()
        .unwrap()
}

/// The file's rings: outer clockwise, the hole counterclockwise.
const OUTER: [(f64, f64); 6] = [
    (0.0, 0.0),
    (0.0, 6.0),
    (5.0, 7.0),
    (9.0, 6.0),
    (10.0, 1.0),
    (4.0, -1.0),
];
const HOLE: [(f64, f64); 3] = [(3.0, 2.0), (5.0, 2.0), (4.0, 4.0)];
const WEIGHTS: [f64; 9] = [1.0, 1.5, 0.75, 2.0, 1.25, 1.0, 0.5, 1.75, 1.0];

fn json_array(ring: &[(f64, f64)]) -> String {
    let pts: Vec<String> = ring.iter().map(|(x, y)| format!("[{x},{y}]")).collect();
    format!("[{}]", pts.join(","))
}

/// Vertex `k` and the next of its ring, in the file's numbering.
fn file_edge(k: usize) -> ((f64, f64), (f64, f64)) {
    if k < OUTER.len() {
        (OUTER[k], OUTER[(k + 1) % OUTER.len()])
    } else {
        let j = k - OUTER.len();
        (HOLE[j], HOLE[(j + 1) % HOLE.len()])
    }
}

fn file_vertex(k: usize) -> (f64, f64) {
    file_edge(k).0
}

#[test]
fn the_json_skeleton_uses_the_files_numbering_for_vertices_edges_and_weights() {
    let dir = tempfile::tempdir().unwrap();
    let poly = dir.path().join("poly.json");
    std::fs::write(
        &poly,
        format!(
            r#"{{"outer":{},"holes":[{}]}}"#,
            json_array(&OUTER),
            json_array(&HOLE)
        ),
    )
    .unwrap();
    let weights: Vec<String> = WEIGHTS.iter().map(f64::to_string).collect();
    let out = dir.path().join("sk.json");
    let r = skeleton_json(&poly, &["--weights", &weights.join(",")], &out);
    assert!(r.status.success(), "{}", String::from_utf8_lossy(&r.stderr));
    let doc: Value = serde_json::from_str(&std::fs::read_to_string(&out).unwrap()).unwrap();

    let n = OUTER.len() + HOLE.len();
    assert_eq!(doc["vertices"], n);
    let w: Vec<f64> = doc["weights"]
        .as_array()
        .unwrap()
        .iter()
        .map(|v| v.as_f64().unwrap())
        .collect();
    assert_eq!(w, WEIGHTS);

    let nodes = doc["nodes"].as_array().unwrap();
    let at = |i: usize| {
        let p = &nodes[i];
        let f = |k: &str| p[k].as_f64().unwrap();
        (f("x"), f("y"), f("time"))
    };
    // Input vertices are where the file has them, at time 0, each once.
    let mut seen = vec![false; n];
    for (i, p) in nodes.iter().enumerate() {
        if let Some(k) = p["input_vertex"].as_u64() {
            let k = k as usize;
            assert!(!seen[k], "vertex {k} twice");
            seen[k] = true;
            let (x, y, t) = at(i);
            assert_eq!(((x, y), t), (file_vertex(k), 0.0), "node {i}");
        }
    }
    assert!(seen.iter().all(|&s| s));

    // Every arc endpoint is on the offset line of each file edge on its sides: at
    // distance weight * time from the edge's line (inside the polygon).
    let arcs = doc["arcs"].as_array().unwrap();
    let mut edge_sides = 0;
    for a in arcs {
        for side in [&a["left"], &a["right"]] {
            let Some(k) = side["edge"].as_u64() else {
                continue;
            };
            let k = k as usize;
            edge_sides += 1;
            let ((px, py), (qx, qy)) = file_edge(k);
            for end in ["from", "to"] {
                let (x, y, t) = at(a[end].as_u64().unwrap() as usize);
                let d =
                    ((qx - px) * (y - py) - (qy - py) * (x - px)).abs() / (qx - px).hypot(qy - py);
                assert!(
                    (d - WEIGHTS[k] * t).abs() <= 1e-9 * (1.0 + d),
                    "arc {a}: node at distance {d} from edge {k}, weight {} time {t}",
                    WEIGHTS[k]
                );
            }
        }
    }
    assert_eq!(edge_sides, 2 * arcs.len(), "no walls in this polygon");

    // One face per edge, starting with the edge's two vertices.
    let faces = doc["faces"].as_array().unwrap();
    let mut edges: Vec<usize> = faces
        .iter()
        .map(|f| f["edge"].as_u64().unwrap() as usize)
        .collect();
    edges.sort_unstable();
    assert_eq!(edges, (0..n).collect::<Vec<_>>());
    for f in faces {
        let k = f["edge"].as_u64().unwrap() as usize;
        let cycle: Vec<usize> = f["nodes"]
            .as_array()
            .unwrap()
            .iter()
            .map(|v| v.as_u64().unwrap() as usize)
            .collect();
        let first_two: Vec<(f64, f64)> = cycle[..2].iter().map(|&i| (at(i).0, at(i).1)).collect();
        let (p, q) = file_edge(k);
        assert!(
            first_two == [p, q] || first_two == [q, p],
            "face of edge {k}: starts at {first_two:?}, the edge is {p:?} to {q:?}"
        );
    }
}

/// A skeleton that fails writes no JSON file.
#[test]
fn a_failed_skeleton_writes_no_json() {
    let dir = tempfile::tempdir().unwrap();
    let poly = dir.path().join("bowtie.json");
    std::fs::write(&poly, r#"{"outer":[[0,0],[2,2],[2,0],[0,2]]}"#).unwrap();
    let out = dir.path().join("sk.json");
    let r = skeleton_json(&poly, &[], &out);
    assert_eq!(r.status.code(), Some(2));
    assert!(!out.exists());
}

/// A step: collinear edges of different weights on the bottom of a clockwise rectangle
/// (file vertex 4 at (2, 0) between them). Its wall's arcs name file vertex 4 and run
/// along the perpendicular there, x = 2.
#[test]
fn the_json_skeleton_names_a_steps_wall_by_its_file_vertex() {
    let dir = tempfile::tempdir().unwrap();
    let poly = dir.path().join("rect.json");
    std::fs::write(&poly, r#"{"outer":[[0,0],[0,2],[4,2],[4,0],[2,0]]}"#).unwrap();
    let out = dir.path().join("sk.json");
    let r = skeleton_json(&poly, &["--weights", "1,1,1,2,1"], &out);
    assert!(r.status.success(), "{}", String::from_utf8_lossy(&r.stderr));
    let doc: Value = serde_json::from_str(&std::fs::read_to_string(&out).unwrap()).unwrap();
    let nodes = doc["nodes"].as_array().unwrap();
    let mut on_wall = 0;
    for a in doc["arcs"].as_array().unwrap() {
        for side in [&a["left"], &a["right"]] {
            if let Some(v) = side.get("wall_at_vertex") {
                assert_eq!(v, 4, "{a}");
                on_wall += 1;
                for end in ["from", "to"] {
                    let p = &nodes[a[end].as_u64().unwrap() as usize];
                    assert_eq!(p["x"].as_f64().unwrap(), 2.0, "{a}");
                }
            }
        }
    }
    // The step's wall has two sides, each traced separately (its face has zero width).
    assert!(on_wall >= 2, "{on_wall} arcs on the wall");
}
