//! The whole pipeline on fuzzed meshes and parameters: Ok or Err, never a panic.
#![no_main]
libfuzzer_sys::fuzz_target!(|data: &[u8]| appg_fuzz::pipeline(data));
