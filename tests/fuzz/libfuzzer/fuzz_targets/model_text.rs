//! libFuzzer entry point of the `model_text` target ([`kanesim_fuzz::model_text`]).
#![no_main]

libfuzzer_sys::fuzz_target!(|data: &[u8]| kanesim_fuzz::model_text(data));
