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

/// How the domain's (and so the skeleton's) vertex and edge numbers map to the file's:
/// [`Domain::new`] may reverse a ring, keeping its first vertex.
struct FileOrder {
    /// `(start, len, reversed)` of each ring.
    rings: Vec<(usize, usize, bool)>,
}

impl FileOrder {
    fn new(domain: &Domain) -> Self {
        let mut start = 0;
        let rings = domain
            .rings()
            .enumerate()
            .map(|(r, ring)| {
                let span = (start, ring.len(), domain.ring_reversed(r));
                start += ring.len();
                span
            })
            .collect();
        FileOrder { rings }
    }

    fn total(&self) -> usize {
        self.rings.iter().map(|r| r.1).sum()
    }

    /// The ring start, the offset in the ring, whether it was reversed and its length,
    /// for global index `g`.
    fn locate(&self, g: usize) -> (usize, usize, bool, usize) {
        let &(start, m, rev) = self
            .rings
            .iter()
            .find(|(s, m, _)| (*s..s + m).contains(&g))
            .expect("a global index of the domain");
        (start, g - start, rev, m)
    }

    fn vertex(&self, g: usize) -> usize {
        let (start, k, rev, m) = self.locate(g);
        start + if rev { (m - k) % m } else { k }
    }

    fn edge(&self, g: usize) -> usize {
        let (start, k, rev, m) = self.locate(g);
        start + if rev { (m - 1 - k) % m } else { k }
    }
}

/// The skeleton `sk` of `domain` as JSON text (see the module documentation), with the
/// weights as the file gave them (edge order of the file).
pub fn to_json(domain: &Domain, sk: &StraightSkeleton, weights: &[f64]) -> String {
    let order = FileOrder::new(domain);
    let n = order.total();
    let side = |e: usize| {
        if e < n {
            Side::Edge(order.edge(e))
        } else {
            match sk.wall_vertex(e) {
                Some(v) => Side::WallAtVertex(order.vertex(v)),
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
                input_vertex: p.input_vertex.map(|v| order.vertex(v)),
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
                edge: order.edge(f.edge),
                nodes: f.nodes.clone(),
            })
            .collect(),
    };
    let mut text = serde_json::to_string(&doc).expect("plain data serialises");
    text.push('\n');
    text
}
