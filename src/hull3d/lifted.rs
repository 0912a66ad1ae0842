//! The lifting oracle: weighted 2D points as the 3D points `(x, y, x^2 + y^2 - w)`, plus an
//! infinite vertex straight up. The hull of these is the regular triangulation on its
//! lower side; faces holding the infinite vertex stand on the convex-hull edges.
//!
//! Vertex id 0 is the infinite vertex. Vertex ids follow insertion order, so that points
//! used together sit together in memory; perturbation ranks follow the input index
//! `rank[v]` (see [`crate::predicates::perturbed`]).

use super::{Oracle, VertexId};
use crate::predicates::{filter, naive, orient2d, perturbed, power_test, Sign, WeightedPoint};

/// The infinite vertex.
pub const INFINITE: VertexId = 0;

/// Visibility of lifted faces from lifted points.
pub struct LiftedOracle<'a> {
    /// Points by vertex id (entry 0, the infinite vertex, is unused).
    pub points: &'a [WeightedPoint],
    /// Input index of each vertex id: its perturbation rank.
    pub rank: &'a [u32],
    /// Every point is on the grid where float determinants are exact
    /// ([`crate::predicates::on_exact_float_grid`]): skip the filters.
    pub float_exact: bool,
    /// A static error bound for the power determinant over all these points
    /// ([`filter::static_power_bound`]), if one exists.
    pub static_bound: Option<f64>,
}

impl<'a> LiftedOracle<'a> {
    /// `static_bound` must hold for every quadruple of `points` (see its field doc).
    pub fn new(
        points: &'a [WeightedPoint],
        rank: &'a [u32],
        float_exact: bool,
        static_bound: Option<f64>,
    ) -> Self {
        LiftedOracle {
            points,
            rank,
            float_exact,
            static_bound,
        }
    }

    #[inline]
    pub fn point(&self, v: VertexId) -> &WeightedPoint {
        &self.points[v as usize]
    }

    #[inline]
    fn rank(&self, v: VertexId) -> usize {
        self.rank[v as usize] as usize
    }

    /// The perturbed power test of `p` against the finite counterclockwise face `f`:
    /// `Positive` when `p` conflicts with it.
    #[inline]
    pub fn power(&self, f: [VertexId; 3], p: VertexId) -> Sign {
        let [a, b, c] = f.map(|v| self.point(v));
        let d = self.point(p);
        let s = if self.float_exact {
            naive::power_test(a, b, c, d)
        } else {
            if let Some(bound) = self.static_bound {
                let det = filter::power_det(a, b, c, d);
                if det > bound {
                    return Sign::Positive;
                } else if -det > bound {
                    return Sign::Negative;
                }
            }
            power_test_out_of_line(a, b, c, d)
        };
        if s.is_zero() {
            self.resolve(f, p)
        } else {
            s
        }
    }

    /// The symbolic perturbation of an exactly zero power test, out of line so the usual
    /// path stays small.
    #[inline(never)]
    fn resolve(&self, f: [VertexId; 3], p: VertexId) -> Sign {
        let [a, b, c] = f.map(|v| self.point(v));
        let (pts, ranks) = (
            [a, b, c, self.point(p)],
            [f[0], f[1], f[2], p].map(|v| self.rank(v)),
        );
        if self.float_exact {
            perturbed::resolve_power_with(pts, ranks, naive::orient2d)
        } else {
            perturbed::resolve_power(pts, ranks)
        }
    }

    /// Conflict of `p` with the infinite face whose finite edge is `u -> v` (the face lies
    /// to the left of `u -> v`, outside the convex hull): `p` strictly beyond the edge, or
    /// on its line and below the lifted chord of `u`, `v`.
    #[inline]
    pub fn beyond_edge(&self, u: VertexId, v: VertexId, p: VertexId) -> bool {
        let (pu, pv, pp) = (self.point(u), self.point(v), self.point(p));
        let (a, b, c) = (pu.position(), pv.position(), pp.position());
        let o = if self.float_exact {
            naive::orient2d(&a, &b, &c)
        } else {
            orient2d(&a, &b, &c)
        };
        match o {
            Sign::Positive => true,
            Sign::Negative => false,
            Sign::Zero => {
                // On the small grid the float lifted-line test is exact: skip the big
                // integers unless the perturbation must decide.
                let s = if self.float_exact {
                    naive::power_test_collinear(pu, pv, pp)
                } else {
                    Sign::Zero
                };
                if s.is_zero() {
                    perturbed::power_test_collinear(
                        [pu, pv, pp],
                        [self.rank(u), self.rank(v), self.rank(p)],
                    )
                    .is_positive()
                } else {
                    s.is_positive()
                }
            }
        }
    }
}

impl Oracle for LiftedOracle<'_> {
    #[inline]
    fn visible(&self, f: [VertexId; 3], p: VertexId) -> bool {
        if f[0] == INFINITE {
            self.beyond_edge(f[1], f[2], p)
        } else if f[1] == INFINITE {
            self.beyond_edge(f[2], f[0], p)
        } else if f[2] == INFINITE {
            self.beyond_edge(f[0], f[1], p)
        } else {
            self.power(f, p).is_positive()
        }
    }
}

/// The dynamic filter and exact test, when the static filter could not decide.
#[inline(never)]
fn power_test_out_of_line(
    a: &WeightedPoint,
    b: &WeightedPoint,
    c: &WeightedPoint,
    d: &WeightedPoint,
) -> Sign {
    power_test(a, b, c, d)
}

/// The static power-determinant bound for a point set (`points[1..]`; entry 0 is the
/// infinite vertex's placeholder), from its coordinate and weight spans.
pub fn static_bound_of(points: &[WeightedPoint]) -> Option<f64> {
    let (mut lo, mut hi) = ([f64::MAX; 3], [f64::MIN; 3]);
    for p in points.iter().skip(1) {
        for (k, v) in [p.x, p.y, p.w].into_iter().enumerate() {
            lo[k] = lo[k].min(v);
            hi[k] = hi[k].max(v);
        }
    }
    if points.len() < 2 {
        return None;
    }
    // Spans from halves cannot overflow; the factor rounds the doubled value up.
    let span = |k: usize| ((hi[k] * 0.5 - lo[k] * 0.5) * 2.0) * (1.0 + 4.0 * f64::EPSILON);
    filter::static_power_bound(span(0).max(span(1)), span(2))
}
