#![no_main]
//! Fuzz target `restricted`: the body is `powerpack::stress::fuzz::restricted`, shared with
//! `tests/fuzz_regressions.rs`.
use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| powerpack::stress::fuzz::restricted(data));
