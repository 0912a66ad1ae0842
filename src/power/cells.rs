//! Power cells: the region of the plane where a site has the smallest power distance.
//!
//! Cells come from the triangulation's combinatorics (exact); their vertices are float
//! constructions (power centres of triangles) and are named `_approx`.

use super::triangulation::{RegularTriangulation, SiteStatus};
use crate::predicates::{Point2, WeightedPoint};

/// The closed half-plane `normal · p <= offset` (float coefficients).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct HalfPlane {
    pub normal: Point2,
    pub offset: f64,
}

impl HalfPlane {
    /// Points whose power distance to `a` is at most their power distance to `b`:
    /// `2 (b - a) · p <= |b|^2 - |a|^2 - (w_b - w_a)`, written relative to `a` for accuracy.
    pub fn power_bisector_approx(a: &WeightedPoint, b: &WeightedPoint) -> HalfPlane {
        let (dx, dy) = (b.x - a.x, b.y - a.y);
        let normal = Point2::new(2.0 * dx, 2.0 * dy);
        // 2 d · (p - a) <= |d|^2 - (wb - wa)
        let offset = dx * dx + dy * dy - (b.w - a.w) + normal.x * a.x + normal.y * a.y;
        HalfPlane { normal, offset }
    }

    /// `normal · p - offset`: negative inside, positive outside (float).
    pub fn excess_approx(&self, p: &Point2) -> f64 {
        self.normal.x * p.x + self.normal.y * p.y - self.offset
    }
}

/// The power cell of one site.
#[derive(Clone, Debug, PartialEq)]
pub struct PowerCell {
    pub site: usize,
    /// Vertices, counterclockwise (constructions). Empty below dimension 2.
    pub vertices_approx: Vec<Point2>,
    /// For unbounded cells: the direction of the ray that comes in from infinity to the
    /// first vertex (pointing away from it) and of the ray that leaves the last vertex.
    pub rays_approx: Option<[Point2; 2]>,
    /// The neighbouring sites, one per boundary piece in counterclockwise order: the
    /// incoming ray (if unbounded), each edge between consecutive vertices, the outgoing
    /// ray (if unbounded). Below dimension 2: the chain neighbours.
    pub neighbours: Vec<usize>,
    /// The cell as an intersection of half-planes, one per neighbour.
    pub halfplanes: Vec<HalfPlane>,
}

impl PowerCell {
    pub fn is_bounded(&self) -> bool {
        self.rays_approx.is_none() && !self.vertices_approx.is_empty()
    }
}

/// The power centre of a triangle: the point with equal power distance to its three
/// weighted vertices (float construction, computed relative to `a`).
pub fn power_center_approx(a: &WeightedPoint, b: &WeightedPoint, c: &WeightedPoint) -> Point2 {
    let (bx, by) = (b.x - a.x, b.y - a.y);
    let (cx, cy) = (c.x - a.x, c.y - a.y);
    let rb = bx * bx + by * by - (b.w - a.w);
    let rc = cx * cx + cy * cy - (c.w - a.w);
    let det = 2.0 * (bx * cy - by * cx);
    Point2::new(
        a.x + (rb * cy - rc * by) / det,
        a.y + (bx * rc - cx * rb) / det,
    )
}

impl RegularTriangulation {
    /// The power cell of site `i`, or `None` if it is hidden (its cell is empty).
    pub fn power_cell(&self, i: usize) -> Option<PowerCell> {
        if self.status(i) != SiteStatus::Vertex {
            return None;
        }
        let site = |j: usize| self.site_point(j);
        let me = &site(i);
        let halfplanes = |n: &[usize]| {
            n.iter()
                .map(|&j| HalfPlane::power_bisector_approx(me, &site(j)))
                .collect::<Vec<_>>()
        };
        if self.dimension() < 2 {
            let neighbours = self.vertex_neighbours(i);
            return Some(PowerCell {
                site: i,
                vertices_approx: Vec::new(),
                rays_approx: None,
                halfplanes: halfplanes(&neighbours),
                neighbours,
            });
        }
        // Faces around i, counterclockwise, as (next, after) pairs: face (i, next, after).
        let ring = self.star_of_site(i);
        let k = ring.len();
        let infinite = ring.iter().position(|&(a, b)| a.is_none() || b.is_none());
        let mut vertices = Vec::with_capacity(k);
        let mut neighbours = Vec::with_capacity(k + 1);
        match infinite {
            None => {
                for &(a, b) in &ring {
                    let (a, b) = (a.unwrap(), b.unwrap());
                    vertices.push(power_center_approx(me, &site(a), &site(b)));
                    neighbours.push(b);
                }
                Some(PowerCell {
                    site: i,
                    halfplanes: halfplanes(&neighbours),
                    vertices_approx: vertices,
                    rays_approx: None,
                    neighbours,
                })
            }
            Some(_) => {
                // The two infinite faces are consecutive: (i, u, INF) then (i, INF, w).
                let first_inf = (0..k)
                    .find(|&j| ring[j].1.is_none())
                    .expect("a hull vertex has a face (i, u, INF)");
                let u = ring[first_inf].0.expect("one infinite vertex per face");
                let w = ring[(first_inf + 1) % k]
                    .1
                    .expect("one infinite vertex per face");
                let pi = me.position();
                // Hull edge i -> w: its ray leaves outward, to the right of i -> w.
                let (pw, pu) = (site(w).position(), site(u).position());
                let in_dir = Point2::new(pw.y - pi.y, -(pw.x - pi.x));
                // Hull edge u -> i: outward is to the right of u -> i.
                let out_dir = Point2::new(pi.y - pu.y, -(pi.x - pu.x));
                neighbours.push(w);
                for step in 2..k {
                    let (a, b) = ring[(first_inf + step) % k];
                    let (a, b) = (a.unwrap(), b.unwrap());
                    vertices.push(power_center_approx(me, &site(a), &site(b)));
                    neighbours.push(b);
                }
                Some(PowerCell {
                    site: i,
                    halfplanes: halfplanes(&neighbours),
                    vertices_approx: vertices,
                    rays_approx: Some([in_dir, out_dir]),
                    neighbours,
                })
            }
        }
    }

    /// The power cells of all sites (`None` for hidden sites and duplicates).
    pub fn power_cells(&self) -> Vec<Option<PowerCell>> {
        (0..self.num_sites()).map(|i| self.power_cell(i)).collect()
    }
}
