//! libFuzzer entry point of the `csv_text` target ([`kanesim_fuzz::csv_text`]).
#![no_main]

libfuzzer_sys::fuzz_target!(|data: &[u8]| kanesim_fuzz::csv_text(data));
