//! Incremental convex hull on a triangulated sphere, generic over a visibility oracle.
//!
//! The hull is a closed triangle mesh stored in flat arrays: three vertex ids and three
//! neighbour ids per face (neighbour `i` lies across the edge opposite vertex `i`),
//! faces counterclockwise seen from outside. Inserting a point removes the faces it sees
//! (a connected disk, found by a breadth-first search from one visible face) and cones
//! the disk's boundary to the new point. Only the oracle looks at coordinates, and it
//! never answers "coplanar": its tests are exact and symbolically perturbed.
//!
//! - [`Hull`]: the mesh and the insertion step;
//! - [`Oracle`]: the visibility test the mesh asks;
//! - [`lifted`]: the oracle of weighted 2D points lifted to `(x, y, x^2 + y^2 - w)`, with
//!   an infinite vertex straight up, whose lower hull is the regular triangulation.

pub mod lifted;

/// Index of a face in the mesh arrays.
pub type FaceId = u32;
/// Index of a vertex, in the oracle's numbering.
pub type VertexId = u32;

/// A face id that names no face.
pub const NO_FACE: FaceId = u32::MAX;

/// The geometric question the hull asks: is `face` (counterclockwise seen from outside)
/// visible from `p`, i.e. does `p` lie strictly on its outer side after perturbation?
pub trait Oracle {
    fn visible(&self, face: [VertexId; 3], p: VertexId) -> bool;
}

/// What one insertion did.
#[derive(Debug, Default, Clone)]
pub struct Insertion {
    /// Vertices that were on the hull and are now strictly inside it.
    pub swallowed: Vec<VertexId>,
    /// One of the faces created around the new vertex.
    pub new_face: FaceId,
}

/// A triangulated sphere under incremental insertion.
#[derive(Clone, Debug, Default)]
pub struct Hull {
    /// Vertex ids of each face, counterclockwise seen from outside.
    pub(crate) faces: Vec<[VertexId; 3]>,
    /// Neighbour across the edge opposite each vertex.
    pub(crate) adjacent: Vec<[FaceId; 3]>,
    pub(crate) alive: Vec<bool>,
    free: Vec<FaceId>,
    /// One incident live face per vertex (`NO_FACE` if none).
    pub(crate) vertex_face: Vec<FaceId>,
    // Scratch state reused by every insertion, so inserting allocates nothing once warm.
    face_mark: Vec<u32>,
    vertex_mark: Vec<u32>,
    epoch: u32,
    stack: Vec<FaceId>,
    cavity: Vec<FaceId>,
    horizon: Vec<(VertexId, VertexId, FaceId)>,
    starts_at: Vec<FaceId>,
    ends_at: Vec<FaceId>,
}

impl Hull {
    /// A hull over vertex ids `0..vertex_count` with no faces yet.
    pub fn with_vertices(vertex_count: usize) -> Hull {
        Hull {
            vertex_face: vec![NO_FACE; vertex_count],
            vertex_mark: vec![0; vertex_count],
            starts_at: vec![NO_FACE; vertex_count],
            ends_at: vec![NO_FACE; vertex_count],
            ..Hull::default()
        }
    }

    /// Makes room for vertex ids up to `vertex_count - 1`.
    pub fn reserve_vertices(&mut self, vertex_count: usize) {
        if vertex_count > self.vertex_face.len() {
            self.vertex_face.resize(vertex_count, NO_FACE);
            self.vertex_mark.resize(vertex_count, 0);
            self.starts_at.resize(vertex_count, NO_FACE);
            self.ends_at.resize(vertex_count, NO_FACE);
        }
    }

    /// Starts the mesh as the two-sided "tetrahedron" of four vertices: `(a, b, c)` and
    /// the three faces joining its edges to `d`. The caller guarantees `a, b, c` is
    /// counterclockwise seen from the side away from `d`.
    pub fn init_tetrahedron(&mut self, [a, b, c, d]: [VertexId; 4]) {
        self.faces.clear();
        self.adjacent.clear();
        self.alive.clear();
        self.free.clear();
        self.face_mark.clear();
        self.vertex_face.iter_mut().for_each(|f| *f = NO_FACE);
        // f0 = abc, f1 = bad, f2 = cbd, f3 = acd.
        self.faces
            .extend([[a, b, c], [b, a, d], [c, b, d], [a, c, d]]);
        self.adjacent
            .extend([[2, 3, 1], [3, 2, 0], [1, 3, 0], [2, 1, 0]]);
        self.alive.extend([true; 4]);
        self.face_mark.extend([0; 4]);
        self.vertex_face[a as usize] = 0;
        self.vertex_face[b as usize] = 0;
        self.vertex_face[c as usize] = 0;
        self.vertex_face[d as usize] = 1;
    }

    /// Number of face slots (live or free).
    pub fn face_slots(&self) -> usize {
        self.faces.len()
    }

    /// Iterator over live face ids.
    pub fn live_faces(&self) -> impl Iterator<Item = FaceId> + '_ {
        (0..self.faces.len() as FaceId).filter(move |&f| self.alive[f as usize])
    }

    #[inline]
    pub fn face(&self, f: FaceId) -> [VertexId; 3] {
        self.faces[f as usize]
    }

    #[inline]
    pub fn neighbours(&self, f: FaceId) -> [FaceId; 3] {
        self.adjacent[f as usize]
    }

    #[inline]
    pub fn is_alive(&self, f: FaceId) -> bool {
        self.alive[f as usize]
    }

    #[inline]
    pub fn vertex_face(&self, v: VertexId) -> FaceId {
        self.vertex_face[v as usize]
    }

    fn next_epoch(&mut self) -> u32 {
        self.epoch = self.epoch.wrapping_add(2);
        if self.epoch < 2 {
            // Wrapped: clear the marks once every 2^31 insertions.
            self.face_mark.iter_mut().for_each(|m| *m = 0);
            self.vertex_mark.iter_mut().for_each(|m| *m = 0);
            self.epoch = 2;
        }
        self.epoch
    }

    fn new_face(&mut self, v: [VertexId; 3]) -> FaceId {
        if let Some(f) = self.free.pop() {
            self.faces[f as usize] = v;
            self.alive[f as usize] = true;
            f
        } else {
            self.faces.push(v);
            self.adjacent.push([NO_FACE; 3]);
            self.alive.push(true);
            self.face_mark.push(0);
            (self.faces.len() - 1) as FaceId
        }
    }

    /// Inserts vertex `p`, which must see `seed`. Removes every face visible from `p`
    /// (the connected region around `seed`) and cones its boundary to `p`.
    pub fn insert<O: Oracle>(&mut self, oracle: &O, p: VertexId, seed: FaceId) -> Insertion {
        let inside = self.next_epoch();
        let outside = inside + 1;
        self.stack.clear();
        self.cavity.clear();
        self.horizon.clear();
        self.face_mark[seed as usize] = inside;
        self.stack.push(seed);
        while let Some(f) = self.stack.pop() {
            self.cavity.push(f);
            for g in self.adjacent[f as usize] {
                let m = self.face_mark[g as usize];
                if m == inside || m == outside {
                    continue;
                }
                if oracle.visible(self.faces[g as usize], p) {
                    self.face_mark[g as usize] = inside;
                    self.stack.push(g);
                } else {
                    self.face_mark[g as usize] = outside;
                }
            }
        }
        // Boundary edges, oriented as in the removed face, with the face beyond them.
        for &f in &self.cavity {
            let v = self.faces[f as usize];
            let adj = self.adjacent[f as usize];
            for i in 0..3 {
                if self.face_mark[adj[i] as usize] != inside {
                    self.horizon.push((v[(i + 1) % 3], v[(i + 2) % 3], adj[i]));
                }
            }
        }
        // Vertices of removed faces that are not on the boundary end up inside.
        let mut out = Insertion::default();
        for &(a, _, _) in &self.horizon {
            self.vertex_mark[a as usize] = inside;
        }
        for &f in &self.cavity {
            for v in self.faces[f as usize] {
                if self.vertex_mark[v as usize] != inside {
                    self.vertex_mark[v as usize] = inside;
                    self.vertex_face[v as usize] = NO_FACE;
                    out.swallowed.push(v);
                }
            }
        }
        for i in 0..self.cavity.len() {
            let f = self.cavity[i];
            self.alive[f as usize] = false;
            self.free.push(f);
        }
        // Cone the boundary to p; each boundary vertex starts and ends exactly one edge.
        for i in 0..self.horizon.len() {
            let (a, b, outer) = self.horizon[i];
            let f = self.new_face([a, b, p]);
            self.starts_at[a as usize] = f;
            self.ends_at[b as usize] = f;
            self.adjacent[f as usize][2] = outer;
            let ov = self.faces[outer as usize];
            let k = (0..3)
                .find(|&k| ov[(k + 1) % 3] == b && ov[(k + 2) % 3] == a)
                .expect("boundary edge has a twin (bug)");
            self.adjacent[outer as usize][k] = f;
            self.vertex_face[a as usize] = f;
            self.vertex_face[b as usize] = f;
            out.new_face = f;
        }
        for i in 0..self.horizon.len() {
            let (a, b, _) = self.horizon[i];
            let f = self.starts_at[a as usize];
            // Opposite a: edge b -> p, shared with the face starting at b.
            self.adjacent[f as usize][0] = self.starts_at[b as usize];
            // Opposite b: edge p -> a, shared with the face ending at a.
            self.adjacent[f as usize][1] = self.ends_at[a as usize];
        }
        self.vertex_face[p as usize] = out.new_face;
        out
    }

    /// Checks the combinatorics: twin links, one face per vertex slot, Euler's formula for
    /// a sphere. Returns a description of the first problem found.
    pub fn check_topology(&self) -> Result<(), String> {
        let mut live = 0usize;
        for f in self.live_faces() {
            live += 1;
            let v = self.faces[f as usize];
            if v[0] == v[1] || v[1] == v[2] || v[0] == v[2] {
                return Err(format!("face {f} repeats a vertex: {v:?}"));
            }
            for i in 0..3 {
                let g = self.adjacent[f as usize][i];
                if g as usize >= self.faces.len() || !self.alive[g as usize] {
                    return Err(format!("face {f} has a dead neighbour {g}"));
                }
                let (a, b) = (v[(i + 1) % 3], v[(i + 2) % 3]);
                let w = self.faces[g as usize];
                let k = (0..3).find(|&k| w[(k + 1) % 3] == b && w[(k + 2) % 3] == a);
                match k {
                    Some(k) if self.adjacent[g as usize][k] == f => {}
                    _ => return Err(format!("edge {a}-{b} of face {f} has no twin in {g}")),
                }
            }
        }
        let mut vertices = 0usize;
        for (v, &f) in self.vertex_face.iter().enumerate() {
            if f == NO_FACE {
                continue;
            }
            vertices += 1;
            if !self.alive[f as usize] || !self.faces[f as usize].contains(&(v as VertexId)) {
                return Err(format!(
                    "vertex {v} points at face {f}, which does not hold it"
                ));
            }
        }
        // Sphere: V - E + F = 2 with E = 3F / 2.
        if live % 2 != 0 || vertices as i64 - (3 * live / 2) as i64 + live as i64 != 2 {
            return Err(format!(
                "Euler's formula fails: {vertices} vertices, {live} faces"
            ));
        }
        Ok(())
    }
}
