//! Arbitrary flat arrays into `Mesh::from_flat`: Ok or Err, never a panic.
#![no_main]
libfuzzer_sys::fuzz_target!(|data: &[u8]| appg_fuzz::mesh_from_flat(data));
