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
//! - [`points3`]: the convex hull of 3D points, with Simulation of Simplicity;
//! - [`lifted`]: the oracle of weighted 2D points lifted to `(x, y, x^2 + y^2 - w)`, with
//!   an infinite vertex straight up, whose lower hull is the regular triangulation.

pub mod lifted;
pub mod naive_lifted;
pub mod points3;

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

/// One face: its vertices and its neighbours, 24 bytes, so visiting a face touches one
/// cache line. A free slot has `v[0] == DEAD`. During an insertion the top bits of `n[0]`
/// and `n[1]` mark faces found visible and not visible; they are clear between insertions.
#[derive(Clone, Copy, Debug)]
pub(crate) struct FaceRecord {
    pub(crate) v: [VertexId; 3],
    pub(crate) n: [FaceId; 3],
}

/// `v[0]` of a free face slot.
const DEAD: VertexId = u32::MAX;
/// Search marks (top bit of `n[0]`: visible, of `n[1]`: not visible), so face ids stay
/// below 2^31.
const MARK: u32 = 1 << 31;
/// Vertex-face sentinels used only inside one insertion.
const ON_HORIZON: FaceId = NO_FACE - 1;
const SWALLOWED: FaceId = NO_FACE - 2;

/// A triangulated sphere under incremental insertion.
#[derive(Clone, Debug, Default)]
pub struct Hull {
    /// Faces, vertices consistently oriented (counterclockwise seen from outside).
    pub(crate) faces: Vec<FaceRecord>,
    free: Vec<FaceId>,
    /// One incident live face per vertex (`NO_FACE` if none).
    pub(crate) vertex_face: Vec<FaceId>,
    // Scratch state reused by every insertion, so inserting allocates nothing once warm.
    stack: Vec<FaceId>,
    cavity: Vec<FaceId>,
    created: Vec<FaceId>,
    /// Boundary edges `a -> b` (as in the removed face), the face beyond, and the slot of
    /// that face's neighbour list that points back into the cavity.
    horizon: Vec<(VertexId, VertexId, FaceId, u32)>,
}

impl Hull {
    /// A hull over vertex ids `0..vertex_count` with no faces yet.
    pub fn with_vertices(vertex_count: usize) -> Hull {
        Hull {
            vertex_face: vec![NO_FACE; vertex_count],
            ..Hull::default()
        }
    }

    /// Makes room for vertex ids up to `vertex_count - 1`.
    pub fn reserve_vertices(&mut self, vertex_count: usize) {
        if vertex_count > self.vertex_face.len() {
            self.vertex_face.resize(vertex_count, NO_FACE);
        }
    }

    /// Reserves room for about `faces` faces (exactly, so a known final size never
    /// doubles the array).
    pub fn reserve_faces(&mut self, faces: usize) {
        self.faces
            .reserve_exact(faces.saturating_sub(self.faces.len()));
    }

    /// Frees the per-insertion scratch buffers.
    pub fn shrink_scratch(&mut self) {
        for v in [
            &mut self.stack,
            &mut self.cavity,
            &mut self.created,
            &mut self.free,
        ] {
            v.clear();
            v.shrink_to_fit();
        }
        self.horizon = Vec::new();
    }

    /// Starts the mesh as the two-sided "tetrahedron" of four vertices: `(a, b, c)` and
    /// the three faces joining its edges to `d`. The caller guarantees `a, b, c` is
    /// counterclockwise seen from the side away from `d`.
    pub fn init_tetrahedron(&mut self, [a, b, c, d]: [VertexId; 4]) {
        self.faces.clear();
        self.free.clear();
        self.vertex_face.iter_mut().for_each(|f| *f = NO_FACE);
        // f0 = abc, f1 = bad, f2 = cbd, f3 = acd.
        let rec = |v, n| FaceRecord { v, n };
        self.faces.extend([
            rec([a, b, c], [2, 3, 1]),
            rec([b, a, d], [3, 2, 0]),
            rec([c, b, d], [1, 3, 0]),
            rec([a, c, d], [2, 1, 0]),
        ]);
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
        (0..self.faces.len() as FaceId).filter(move |&f| self.faces[f as usize].v[0] != DEAD)
    }

    #[inline]
    pub fn face(&self, f: FaceId) -> [VertexId; 3] {
        self.faces[f as usize].v
    }

    #[inline]
    pub fn neighbours(&self, f: FaceId) -> [FaceId; 3] {
        self.faces[f as usize].n
    }

    #[inline]
    pub fn is_alive(&self, f: FaceId) -> bool {
        self.faces[f as usize].v[0] != DEAD
    }

    #[inline]
    pub fn vertex_face(&self, v: VertexId) -> FaceId {
        self.vertex_face[v as usize]
    }

    fn new_face(&mut self, v: [VertexId; 3]) -> FaceId {
        let rec = FaceRecord { v, n: [NO_FACE; 3] };
        if let Some(f) = self.free.pop() {
            self.faces[f as usize] = rec;
            f
        } else {
            assert!(self.faces.len() < MARK as usize, "too many faces");
            self.faces.push(rec);
            (self.faces.len() - 1) as FaceId
        }
    }

    /// Inserts vertex `p`, which must see `seed`. Removes every face visible from `p`
    /// (the connected region around `seed`) and cones its boundary to `p`.
    pub fn insert<O: Oracle>(&mut self, oracle: &O, p: VertexId, seed: FaceId) -> Insertion {
        self.stack.clear();
        self.cavity.clear();
        self.created.clear();
        self.horizon.clear();
        self.faces[seed as usize].n[0] |= MARK;
        self.stack.push(seed);
        while let Some(f) = self.stack.pop() {
            self.cavity.push(f);
            let rec = self.faces[f as usize];
            for i in 0..3 {
                let g = rec.n[i] & !MARK;
                let gr = self.faces[g as usize];
                if gr.n[0] & MARK != 0 {
                    continue;
                }
                if gr.n[1] & MARK == 0 && oracle.visible(gr.v, p) {
                    self.faces[g as usize].n[0] |= MARK;
                    self.stack.push(g);
                } else {
                    self.faces[g as usize].n[1] |= MARK;
                    let back = (0..3)
                        .find(|&j| gr.n[j] & !MARK == f)
                        .expect("boundary edge has a twin (bug)");
                    // Boundary edge, oriented as in the removed face, with the face beyond.
                    self.horizon
                        .push((rec.v[(i + 1) % 3], rec.v[(i + 2) % 3], g, back as u32));
                }
            }
        }
        for &(_, _, g, _) in &self.horizon {
            self.faces[g as usize].n[1] &= !MARK;
        }
        // Vertices of removed faces that are not on the boundary end up inside. The cavity
        // is a disk, so with k faces, h boundary edges and i inner vertices k = h + 2i - 2:
        // the usual cavity (k = h - 2) has none and needs no search.
        let mut out = Insertion::default();
        if self.cavity.len() + 2 != self.horizon.len() {
            for &f in &self.cavity {
                for v in self.faces[f as usize].v {
                    self.vertex_face[v as usize] = NO_FACE;
                }
            }
            for &(a, _, _, _) in &self.horizon {
                self.vertex_face[a as usize] = ON_HORIZON;
            }
            for &f in &self.cavity {
                for v in self.faces[f as usize].v {
                    if self.vertex_face[v as usize] == NO_FACE {
                        self.vertex_face[v as usize] = SWALLOWED;
                        out.swallowed.push(v);
                    }
                }
            }
            for &v in &out.swallowed {
                self.vertex_face[v as usize] = NO_FACE;
            }
            debug_assert_eq!(
                self.cavity.len() + 2,
                self.horizon.len() + 2 * out.swallowed.len()
            );
        }
        for i in 0..self.cavity.len() {
            let f = self.cavity[i];
            self.faces[f as usize].v[0] = DEAD;
            self.free.push(f);
        }
        // Cone the boundary to p; each boundary vertex starts and ends exactly one edge,
        // so afterwards `vertex_face[a]` is the new face on the edge starting at `a`.
        for i in 0..self.horizon.len() {
            let (a, b, outer, back) = self.horizon[i];
            let f = self.new_face([a, b, p]);
            self.created.push(f);
            self.faces[f as usize].n[2] = outer;
            self.faces[outer as usize].n[back as usize] = f;
            self.vertex_face[a as usize] = f;
            out.new_face = f;
        }
        // The face on edge a -> b meets the face on the edge starting at b across b -> p
        // (opposite a, slot 0); that face meets it back across p -> b (opposite its own
        // b, slot 1).
        for k in 0..self.horizon.len() {
            let b = self.horizon[k].1;
            let (f, g) = (self.created[k], self.vertex_face[b as usize]);
            self.faces[f as usize].n[0] = g;
            self.faces[g as usize].n[1] = f;
        }
        self.vertex_face[p as usize] = out.new_face;
        out
    }

    /// The faces the last insertion removed (their slots may be reused by
    /// [`Hull::last_created`]).
    pub fn last_removed(&self) -> &[FaceId] {
        &self.cavity
    }

    /// The faces the last insertion created.
    pub fn last_created(&self) -> &[FaceId] {
        &self.created
    }

    /// Checks the combinatorics: twin links, one face per vertex slot, Euler's formula for
    /// a sphere. Returns a description of the first problem found (the first failing face,
    /// then the first failing vertex, in id order, on every core).
    pub fn check_topology(&self) -> Result<(), String> {
        use rayon::prelude::*;
        const CHUNK: usize = 1 << 14;
        let check_face = |f: FaceId| -> Option<String> {
            let v = self.faces[f as usize].v;
            if v[0] == v[1] || v[1] == v[2] || v[0] == v[2] {
                return Some(format!("face {f} repeats a vertex: {v:?}"));
            }
            for i in 0..3 {
                let g = self.faces[f as usize].n[i];
                if g as usize >= self.faces.len() || !self.is_alive(g) {
                    return Some(format!("face {f} has a dead neighbour {g}"));
                }
                let (a, b) = (v[(i + 1) % 3], v[(i + 2) % 3]);
                let w = self.faces[g as usize].v;
                let k = (0..3).find(|&k| w[(k + 1) % 3] == b && w[(k + 2) % 3] == a);
                match k {
                    Some(k) if self.faces[g as usize].n[k] == f => {}
                    _ => return Some(format!("edge {a}-{b} of face {f} has no twin in {g}")),
                }
            }
            None
        };
        let face_failure = (0..self.faces.len() as FaceId)
            .into_par_iter()
            .with_min_len(CHUNK)
            .filter(|&f| self.is_alive(f))
            .map(check_face)
            .find_first(Option::is_some)
            .flatten();
        if let Some(message) = face_failure {
            return Err(message);
        }
        let live = (0..self.faces.len() as FaceId)
            .into_par_iter()
            .with_min_len(CHUNK)
            .filter(|&f| self.is_alive(f))
            .count();
        self.check_vertex_records(live)
    }

    /// The part of [`Hull::check_topology`] after the faces' links, given the number of
    /// live faces: every vertex's face record is a live face holding it, and Euler's
    /// formula for a sphere.
    pub fn check_vertex_records(&self, live: usize) -> Result<(), String> {
        use rayon::prelude::*;
        const CHUNK: usize = 1 << 14;
        let bad_vertex = self
            .vertex_face
            .par_iter()
            .with_min_len(CHUNK)
            .enumerate()
            .find_first(|&(v, &f)| {
                f != NO_FACE
                    && (f as usize >= self.faces.len()
                        || !self.is_alive(f)
                        || !self.faces[f as usize].v.contains(&(v as VertexId)))
            });
        if let Some((v, f)) = bad_vertex {
            return Err(format!(
                "vertex {v} points at face {f}, which does not hold it"
            ));
        }
        let vertices = self
            .vertex_face
            .par_iter()
            .with_min_len(CHUNK)
            .filter(|&&f| f != NO_FACE)
            .count();
        self.check_euler(vertices, live)
    }

    /// Euler's formula for a sphere, given the number of vertices with a face record and
    /// of live faces: `V - E + F = 2` with `E = 3F / 2`.
    pub fn check_euler(&self, vertices: usize, live: usize) -> Result<(), String> {
        if live % 2 != 0 || vertices as i64 - (3 * live / 2) as i64 + live as i64 != 2 {
            return Err(format!(
                "Euler's formula fails: {vertices} vertices, {live} faces"
            ));
        }
        Ok(())
    }
}
