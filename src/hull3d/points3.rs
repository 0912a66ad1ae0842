//! The convex hull of 3D points: the same incremental [`Hull`] with the oracle
//! "`orient3d` under Simulation of Simplicity", and conflict lists for point location.
//!
//! Degenerate inputs (coplanar or collinear subsets, duplicates) are resolved by the
//! perturbation: the result is the hull of an infinitesimally perturbed point set, so
//! coplanar facets come out triangulated and a point on a facet's plane may or may not
//! be a vertex. [`ConvexHull3::validate`] checks it against the unperturbed points.

use super::{FaceId, Hull, Oracle, VertexId, NO_FACE};
use crate::predicates::{domain, orient3d, perturbed, InputError, Point3, Sign};
use rand::seq::SliceRandom;
use rand::SeedableRng;

/// Visibility under the perturbed `orient3d`: a face counterclockwise seen from outside
/// is visible from `p` when `p` lies above it.
struct PointsOracle<'a> {
    points: &'a [Point3],
}

impl PointsOracle<'_> {
    fn orient(&self, f: [VertexId; 3], p: VertexId) -> Sign {
        let q = [f[0], f[1], f[2], p];
        perturbed::orient3d(q.map(|v| &self.points[v as usize]), q.map(|v| v as usize))
    }
}

impl Oracle for PointsOracle<'_> {
    fn visible(&self, f: [VertexId; 3], p: VertexId) -> bool {
        // Shewchuk's orient3d is positive when p lies below the counterclockwise face.
        self.orient(f, p) == Sign::Negative
    }
}

/// Errors of [`ConvexHull3::new`].
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum Hull3Error {
    #[error(transparent)]
    Input(#[from] InputError),
    #[error("a 3D hull needs at least 4 points, got {0}")]
    TooFewPoints(usize),
}

/// The convex hull of 3D points.
#[derive(Clone, Debug)]
pub struct ConvexHull3 {
    points: Vec<Point3>,
    hull: Hull,
}

const NONE: u32 = u32::MAX;

impl ConvexHull3 {
    /// Builds the hull of `points` (indices are positions in `points`).
    ///
    /// # Errors
    /// [`Hull3Error`] for points outside the input domain or fewer than 4 points.
    pub fn new(points: &[Point3]) -> Result<Self, Hull3Error> {
        for (i, p) in points.iter().enumerate() {
            domain::validate_point3(i, p)?;
        }
        let n = points.len();
        if n < 4 {
            return Err(Hull3Error::TooFewPoints(n));
        }
        let oracle = PointsOracle { points };
        let mut hull = Hull::with_vertices(n);
        let (a, b, c, d) = (0u32, 1u32, 2u32, 3u32);
        let (b, c) = if oracle.orient([a, b, c], d) == Sign::Positive {
            (b, c)
        } else {
            (c, b)
        };
        hull.init_tetrahedron([a, b, c, d]);
        // Conflict lists: each pending point remembers one visible face; each face heads a
        // linked list of the points that remember it.
        let mut head: Vec<u32> = vec![NONE; 4];
        let mut next: Vec<u32> = vec![NONE; n];
        let mut face_of: Vec<FaceId> = vec![NO_FACE; n];
        let mut order: Vec<u32> = (4..n as u32).collect();
        order.shuffle(&mut rand_pcg::Pcg64::seed_from_u64(n as u64));
        let assign = |p: u32,
                      candidates: &[FaceId],
                      hull: &Hull,
                      head: &mut Vec<u32>,
                      next: &mut Vec<u32>,
                      face_of: &mut Vec<FaceId>| {
            if let Some(&f) = candidates
                .iter()
                .find(|&&f| hull.is_alive(f) && oracle.visible(hull.face(f), p))
            {
                if head.len() <= f as usize {
                    head.resize(f as usize + 1, NONE);
                }
                next[p as usize] = head[f as usize];
                head[f as usize] = p;
                face_of[p as usize] = f;
            } else {
                face_of[p as usize] = NO_FACE;
            }
        };
        for &p in &order {
            assign(p, &[0, 1, 2, 3], &hull, &mut head, &mut next, &mut face_of);
        }
        for &p in &order {
            let seed = face_of[p as usize];
            if seed == NO_FACE {
                continue; // inside the current hull, so inside the final one
            }
            hull.insert(&oracle, p, seed);
            // Points that saw a removed face see a new face or nothing.
            let removed: Vec<FaceId> = hull.last_removed().to_vec();
            let created: Vec<FaceId> = hull.last_created().to_vec();
            let mut orphans = Vec::new();
            for &f in &removed {
                let mut q = head.get(f as usize).copied().unwrap_or(NONE);
                if (f as usize) < head.len() {
                    head[f as usize] = NONE;
                }
                while q != NONE {
                    orphans.push(q);
                    q = next[q as usize];
                }
            }
            for &f in &created {
                if (f as usize) < head.len() {
                    head[f as usize] = NONE;
                }
            }
            for q in orphans {
                if q != p {
                    assign(q, &created, &hull, &mut head, &mut next, &mut face_of);
                }
            }
            face_of[p as usize] = NO_FACE;
        }
        Ok(ConvexHull3 {
            points: points.to_vec(),
            hull,
        })
    }

    /// The faces, counterclockwise seen from outside.
    pub fn faces(&self) -> Vec<[usize; 3]> {
        self.hull
            .live_faces()
            .map(|f| self.hull.face(f).map(|v| v as usize))
            .collect()
    }

    /// Indices of the hull's vertices, ascending.
    pub fn vertices(&self) -> Vec<usize> {
        (0..self.points.len())
            .filter(|&v| self.hull.vertex_face(v as VertexId) != NO_FACE)
            .collect()
    }

    /// Checks the mesh topology and, with the unperturbed exact `orient3d`, that no input
    /// point lies strictly outside any face. Quadratic: for tests.
    pub fn validate(&self) -> Result<(), String> {
        self.hull.check_topology()?;
        for f in self.faces() {
            let [a, b, c] = f.map(|v| &self.points[v]);
            for (i, p) in self.points.iter().enumerate() {
                if orient3d(a, b, c, p) == Sign::Negative {
                    return Err(format!("point {i} lies outside face {f:?}"));
                }
            }
        }
        Ok(())
    }
}
