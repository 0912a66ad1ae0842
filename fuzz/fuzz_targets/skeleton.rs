#![no_main]
//! Fuzz target `skeleton`: the body is `powerpack::stress::fuzz::skeleton`, shared with
//! `tests/fuzz_regressions.rs`.
use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| powerpack::stress::fuzz::skeleton(data));
