#![no_main]
//! Fuzz target `points_parse`: the body is `powerpack::stress::fuzz::points`, shared with
//! `tests/fuzz_regressions.rs`.
use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| powerpack::stress::fuzz::points(data));
