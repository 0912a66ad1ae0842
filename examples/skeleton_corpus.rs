//! What the `skeleton` fuzz target's inputs build: every file of a corpus directory
//! decoded as the target does (`powerpack::stress::fuzz::skeleton_input`), built, and
//! tallied by outcome, with the builds that made a float decision and the largest
//! polygons that built.
//! `cargo run --release --example skeleton_corpus -- fuzz/corpus/skeleton`

use powerpack::skeleton::{SkeletonError, StraightSkeleton};
use powerpack::stress::fuzz::skeleton_input;
use std::collections::BTreeMap;

fn main() {
    let dir = std::env::args()
        .nth(1)
        .unwrap_or_else(|| "fuzz/corpus/skeleton".into());
    let entries = std::fs::read_dir(&dir).unwrap_or_else(|e| panic!("{dir}: {e}"));
    let mut tally: BTreeMap<String, usize> = BTreeMap::new();
    let (mut built, mut float_builds, mut weighted, mut with_holes, mut most) = (0, 0, 0, 0, 0);
    for entry in entries {
        let data = std::fs::read(entry.expect("a directory entry").path()).expect("readable");
        let (outer, holes, weights) = skeleton_input(&data);
        let outcome = match StraightSkeleton::with_weights(&outer, &holes, &weights) {
            Ok(sk) => {
                let ok = sk.validate().is_ok() && sk.validate_exact().is_ok();
                built += 1;
                float_builds += usize::from(!sk.float_fallbacks().none());
                weighted += usize::from(weights.iter().any(|&w| w != weights[0]));
                with_holes += usize::from(!holes.is_empty());
                most = most.max(weights.len());
                if ok { "built, valid" } else { "built, INVALID" }.to_string()
            }
            Err(e) => error_kind(&e).to_string(),
        };
        *tally.entry(outcome).or_default() += 1;
    }
    let total: usize = tally.values().sum();
    println!("{total} inputs in {dir}");
    for (outcome, n) in &tally {
        println!("  {outcome}: {n}");
    }
    println!(
        "built {built}: {weighted} with unequal weights, {with_holes} with holes, up to {most} \
         edges; {float_builds} made a float decision"
    );
}

/// The error's variant name.
fn error_kind(e: &SkeletonError) -> &'static str {
    match e {
        SkeletonError::TooFewVertices { .. } => "TooFewVertices",
        SkeletonError::RepeatedVertex { .. } => "RepeatedVertex",
        SkeletonError::Input { .. } => "Input",
        SkeletonError::ZeroArea { .. } => "ZeroArea",
        SkeletonError::NotSimple(_) => "NotSimple",
        SkeletonError::BadWeight { .. } => "BadWeight",
        SkeletonError::WeightOutOfRange { .. } => "WeightOutOfRange",
        SkeletonError::WeightCount { .. } => "WeightCount",
        SkeletonError::NoProgress { .. } => "NoProgress",
        SkeletonError::EnclosedByWalls { .. } => "EnclosedByWalls",
        SkeletonError::Invalid(_) => "Invalid",
    }
}
