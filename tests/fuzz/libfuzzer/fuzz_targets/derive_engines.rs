//! libFuzzer entry point of the `derive_engines` target ([`kanesim_fuzz::derive_engines`]).
#![no_main]

libfuzzer_sys::fuzz_target!(|data: &[u8]| kanesim_fuzz::derive_engines(data));
