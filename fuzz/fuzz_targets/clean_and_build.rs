//! Fuzz target: see [`imseg_fuzz::clean_and_build`] for what is checked.
#![no_main]

libfuzzer_sys::fuzz_target!(|data: &[u8]| imseg_fuzz::clean_and_build(data));
