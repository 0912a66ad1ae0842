//! The lifting oracle with naive float predicates: the same questions as
//! [`super::lifted::LiftedOracle`], answered by the textbook determinants in plain `f64`
//! ([`crate::predicates::naive`]) with no filter, no exact fallback and no symbolic
//! perturbation (a zero sign means "not visible").
//!
//! Only the stress suite's stability comparison uses it: it shows what the same hull code
//! does when its predicates are allowed to be wrong. Nothing in the engine calls it.

use super::lifted::INFINITE;
use super::{Oracle, VertexId};
use crate::predicates::{naive, Sign, WeightedPoint};

/// Walk steps after which a naive-predicate walk is declared looping: it panics with
/// [`NAIVE_WALK_CAP_MESSAGE`]. Exact walks have no cap (they always terminate).
pub const NAIVE_WALK_CAP: u64 = 1 << 20;
/// The panic message of a naive walk that hit [`NAIVE_WALK_CAP`].
pub const NAIVE_WALK_CAP_MESSAGE: &str = "naive walk exceeded its step cap";

/// Visibility of lifted faces from lifted points, in plain floating point.
pub struct NaiveLiftedOracle<'a> {
    /// Points by vertex id (entry 0, the infinite vertex, is unused).
    pub points: &'a [WeightedPoint],
}

impl NaiveLiftedOracle<'_> {
    fn point(&self, v: VertexId) -> &WeightedPoint {
        &self.points[v as usize]
    }

    /// `p` beyond the hull edge `u -> v` (the infinite face is to its left), or on its
    /// line and below the lifted chord.
    fn beyond_edge(&self, u: VertexId, v: VertexId, p: VertexId) -> bool {
        let (pu, pv, pp) = (self.point(u), self.point(v), self.point(p));
        match naive::orient2d(&pu.position(), &pv.position(), &pp.position()) {
            Sign::Positive => true,
            Sign::Negative => false,
            Sign::Zero => naive::power_test_collinear(pu, pv, pp).is_positive(),
        }
    }
}

impl Oracle for NaiveLiftedOracle<'_> {
    fn visible(&self, f: [VertexId; 3], p: VertexId) -> bool {
        if f[0] == INFINITE {
            self.beyond_edge(f[1], f[2], p)
        } else if f[1] == INFINITE {
            self.beyond_edge(f[2], f[0], p)
        } else if f[2] == INFINITE {
            self.beyond_edge(f[0], f[1], p)
        } else {
            let [a, b, c] = f.map(|v| self.point(v));
            naive::power_test(a, b, c, self.point(p)).is_positive()
        }
    }
}
