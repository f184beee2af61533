//! libFuzzer entry point of the `set_value` target ([`kanesim_fuzz::set_value`]).
#![no_main]

libfuzzer_sys::fuzz_target!(|data: &[u8]| kanesim_fuzz::set_value(data));
