#![no_main]
//! Fuzz target `triangulation_grid`: the body is `powerpack::stress::fuzz::triangulation`, shared with
//! `tests/fuzz_regressions.rs`.
use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| powerpack::stress::fuzz::triangulation(data));
