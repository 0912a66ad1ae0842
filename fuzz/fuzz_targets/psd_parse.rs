#![no_main]
//! Fuzz target `psd_parse`: the body is `powerpack::stress::fuzz::psd`, shared with
//! `tests/fuzz_regressions.rs`.
use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| powerpack::stress::fuzz::psd(data));
