//! Arbitrary bytes as a PLY file: the parser must return Ok or Err, never panic.
#![no_main]
libfuzzer_sys::fuzz_target!(|data: &[u8]| appg_fuzz::parse_ply(data));
