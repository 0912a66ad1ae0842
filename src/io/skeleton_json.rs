//! The straight skeleton as JSON, numbered as the polygon file lists its rings.
//!
//! ```text
//! { "vertices": N, "weights": [w per edge],
//!   "nodes": [{"x", "y", "time", "input_vertex": k or null}],
//!   "arcs":  [{"from", "to", "left": SIDE, "right": SIDE}],
//!   "faces": [{"edge": k, "nodes": [node indices, counterclockwise]}] }
//! ```
//!
//! Vertex `k` and edge `k` (from vertex `k` to the next) count the outer ring first,
//! then each hole's, in the file's order and whichever way each ring turns, as
//! `--weights` does. A `SIDE` is `{"edge": k}` for an input edge, `{"wall_at_vertex": k}`
//! for the wall of a step at input vertex `k` (collinear edges of different weights),
//! or `{"wall": "event"}` for a wall through an event point (parallel edges of one
//! direction that became neighbours). Positions and times are float constructions.

use crate::polygon::Domain;
use crate::skeleton::StraightSkeleton;
use serde::Serialize;

#[derive(Serialize)]
struct Node {
    x: f64,
    y: f64,
    time: f64,
    input_vertex: Option<usize>,
}

#[derive(Serialize)]
#[serde(rename_all = "snake_case")]
enum Side {
    Edge(usize),
    WallAtVertex(usize),
    Wall(&'static str),
}

#[derive(Serialize)]
struct Arc {
    from: usize,
    to: usize,
    left: Side,
    right: Side,
}

#[derive(Serialize)]
struct Face {
    edge: usize,
    nodes: Vec<usize>,
}

#[derive(Serialize)]
struct Skeleton<'a> {
    vertices: usize,
    weights: &'a [f64],
    nodes: Vec<Node>,
    arcs: Vec<Arc>,
    faces: Vec<Face>,
}

/// The skeleton `sk` of `domain` as JSON text (see the module documentation), with the
/// weights as the file gave them (edge order of the file).
pub fn to_json(domain: &Domain, sk: &StraightSkeleton, weights: &[f64]) -> String {
    // The skeleton numbers vertices and edges as the domain does.
    let (vertex, edge) = domain.input_numbers();
    let n = vertex.len();
    let side = |e: usize| {
        if e < n {
            Side::Edge(edge[e])
        } else {
            match sk.wall_vertex(e) {
                Some(v) => Side::WallAtVertex(vertex[v]),
                None => Side::Wall("event"),
            }
        }
    };
    let doc = Skeleton {
        vertices: n,
        weights,
        nodes: sk
            .nodes
            .iter()
            .map(|p| Node {
                x: p.position_approx.x,
                y: p.position_approx.y,
                time: p.time,
                input_vertex: p.input_vertex.map(|v| vertex[v]),
            })
            .collect(),
        arcs: sk
            .arcs
            .iter()
            .map(|a| Arc {
                from: a.from,
                to: a.to,
                left: side(a.left_edge),
                right: side(a.right_edge),
            })
            .collect(),
        faces: sk
            .faces
            .iter()
            .map(|f| Face {
                edge: edge[f.edge],
                nodes: f.nodes.clone(),
            })
            .collect(),
    };
    let mut text = serde_json::to_string(&doc).expect("plain data serialises");
    text.push('\n');
    text
}
