//! Weighted straight skeletons and maximum inscribed circles (MIC) of cells.
//!
//! - [`convex_mic`]: Chebyshev centre of a convex ring (Seidel LP), exactly certified;
//! - [`polygon_mic`], [`polygon_mic_with`]: the true MIC of a polygon with holes
//!   (branch and bound + LP polish), exactly certified, with a proven gap;
//! - [`disc_inside_convex`], [`disc_inside_polygon`]: the exact containment checks;
//! - [`StraightSkeleton`]: the weighted straight skeleton (edge and split events,
//!   holes), its nodes, arcs and faces, `validate()`;
//! - [`exact`]: exact signs of point-to-line / point-to-segment distance against a radius.

pub mod exact;
mod faces;
mod lp;
mod mic;
mod radical;
pub mod straight;

pub use mic::{
    convex_mic, disc_inside_convex, disc_inside_polygon, point_in_polygon, polygon_mic,
    polygon_mic_with, Circle, MicError, MicOptions,
};
#[doc(hidden)]
pub use mic::{convex_mic_naive, polygon_mic_naive_with};
pub use straight::{
    FloatFallbacks, SkeletonArc, SkeletonError, SkeletonFace, SkeletonNode, StraightSkeleton,
    WEIGHT_RANGE,
};

/// The straight skeleton of `domain`, with one speed per edge when `weights` is given,
/// numbered as the input numbered its edges (outer ring first, then each hole, each in
/// input order, undoing the reorientation of [`crate::polygon::Domain::new`]); unit
/// speeds otherwise. Returns the skeleton and the weights in the input's order (what
/// `io::skeleton_json::to_json` takes). A weight list of the wrong length goes to
/// [`StraightSkeleton::with_weights`] as it is, which names the mismatch.
///
/// # Errors
/// [`SkeletonError`]: bad weights, an input that is not a polygon with holes, a build
/// that cannot finish.
pub fn of_domain(
    domain: &crate::polygon::Domain,
    weights: Option<&[f64]>,
) -> Result<(StraightSkeleton, Vec<f64>), SkeletonError> {
    match weights {
        Some(w) => {
            let (_, edge) = domain.input_numbers();
            let stored: Vec<f64> = if w.len() == edge.len() {
                edge.iter().map(|&e| w[e]).collect()
            } else {
                w.to_vec()
            };
            let s = StraightSkeleton::with_weights(domain.outer(), domain.holes(), &stored)?;
            Ok((s, w.to_vec()))
        }
        None => {
            let edges = domain.rings().map(<[_]>::len).sum::<usize>();
            let s = StraightSkeleton::new(domain.outer(), domain.holes())?;
            Ok((s, vec![1.0; edges]))
        }
    }
}
