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
