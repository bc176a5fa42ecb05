//! Fuzz target: see [`imseg_fuzz::read_off`] for what is checked.
#![no_main]

libfuzzer_sys::fuzz_target!(|data: &[u8]| imseg_fuzz::read_off(data));
