//! The C ABI: every stage of the pipeline as `extern "C"` functions over opaque handles.
//!
//! Conventions (after rustls-ffi; the README's "C API conventions" is the user-facing version):
//! - Fallible functions return an [`status::appg_status`] (`int32_t`, 0 = OK) and take a last
//!   `appg_error **err` that may be NULL; when it is not, `*err` is set to NULL on success and to
//!   a new error object (freed by `appg_error_free`) on failure.
//! - Outputs go through pointers the caller provides and are written only on success.
//! - Arrays the library returns are copied into caller buffers: `(T *buf, size_t capacity,
//!   size_t *len)`; `*len` always receives the needed element count, and a `capacity` below it
//!   returns `APPG_STATUS_BUFFER_TOO_SMALL` without touching `buf` (so `buf = NULL, capacity = 0`
//!   is a size query). Nothing the library allocates outlives a call except handles and errors.
//! - Handles are created by `_new`/`_build` functions and released by their `_free` (NULL is a
//!   no-op). A `const` handle is never mutated, so it may be shared between threads.
//! - Every exported body runs inside `catch_unwind` (see [`error::guard`]): a panic becomes
//!   `APPG_STATUS_PANIC`, never an abort of the host.

// Names are the C names: `appg_mesh`, not `AppgMesh`.
#![allow(non_camel_case_types)]

pub mod allocator;
mod args;
mod curve_adjust;
mod ends;
mod error;
mod export;
mod graph;
mod heat;
mod lattice;
mod layers;
mod mesh;
mod mirror;
mod monitor;
mod order;
mod origin;
mod path;
mod pipeline;
mod prototype;
mod robot;
mod status;
mod structure;
mod version;
