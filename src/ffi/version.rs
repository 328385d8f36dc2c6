//! Library and ABI versions.

use super::error::guard_value;
use libc::c_char;

/// The ABI generation of this header. It grows whenever a function signature, a status number or
/// a `#[repr(C)]` struct changes (structs only gain fields at the end); a host compares it with
/// `appg_abi_version()` at load time and refuses a library of another generation.
pub const APPG_ABI_VERSION: u32 = 3;

const VERSION: &str = concat!(env!("CARGO_PKG_VERSION"), "\0");

/// The library version, e.g. `"0.1.0"`.
///
/// Ownership: the string is static; never free it. Thread-safe.
#[no_mangle]
pub extern "C" fn appg_version() -> *const c_char {
    guard_value(c"".as_ptr(), || VERSION.as_ptr().cast())
}

/// The ABI generation the library was built with (see `APPG_ABI_VERSION`). Thread-safe.
#[no_mangle]
pub extern "C" fn appg_abi_version() -> u32 {
    guard_value(0, || APPG_ABI_VERSION)
}
