#![no_main]
//! Fuzz target `mic`: the body is `powerpack::stress::fuzz::mic`, shared with
//! `tests/fuzz_regressions.rs`.
use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| powerpack::stress::fuzz::mic(data));
