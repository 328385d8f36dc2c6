//! Checked conversions of C arguments: every pointer is checked before use. Outputs are taken
//! first and cleared as they are taken (NULL handles, zero values and lengths), then written
//! last: a failing call leaves every output it was given cleared, never a stale handle a host
//! might free twice.

use super::error::{Failure, FfiResult};
use super::status::appg_status;
use libc::c_char;
use std::ffi::CStr;
use std::mem::MaybeUninit;

fn null(name: &str) -> Failure {
    Failure::new(appg_status::NullArgument, format!("`{name}` is NULL"))
}

fn misaligned(name: &str) -> Failure {
    Failure::new(
        appg_status::InvalidArgument,
        format!("`{name}` is not aligned for its type"),
    )
}

/// A handle or input struct the caller passed by pointer.
///
/// # Safety
/// `p` is NULL or points to a live `T` that outlives the call.
pub(crate) unsafe fn input<'a, T>(p: *const T, name: &str) -> FfiResult<&'a T> {
    if !p.is_aligned() {
        return Err(misaligned(name));
    }
    p.as_ref().ok_or_else(|| null(name))
}

/// An input array of `n` elements; NULL is accepted when `n` is 0.
///
/// # Safety
/// `p` is NULL or points to `n` initialised `T`s that outlive the call.
pub(crate) unsafe fn slice<'a, T>(p: *const T, n: usize, name: &str) -> FfiResult<&'a [T]> {
    if n == 0 {
        return Ok(&[]);
    }
    if p.is_null() {
        return Err(Failure::new(
            appg_status::NullArgument,
            format!("`{name}` is NULL but its length is {n}"),
        ));
    }
    if !p.is_aligned() {
        return Err(misaligned(name));
    }
    if n.checked_mul(size_of::<T>())
        .is_none_or(|bytes| bytes > isize::MAX as usize)
    {
        return Err(Failure::new(
            appg_status::InvalidArgument,
            format!("`{name}` length {n} is larger than any array can be"),
        ));
    }
    Ok(std::slice::from_raw_parts(p, n))
}

/// A NUL-terminated UTF-8 string argument.
///
/// # Safety
/// `p` is NULL or points to a NUL-terminated string that outlives the call.
pub(crate) unsafe fn string<'a>(p: *const c_char, name: &str) -> FfiResult<&'a str> {
    if p.is_null() {
        return Err(null(name));
    }
    CStr::from_ptr(p).to_str().map_err(|e| {
        Failure::new(
            appg_status::InvalidArgument,
            format!("`{name}` is not valid UTF-8 (byte {})", e.valid_up_to()),
        )
    })
}

/// What an output holds after a failed call.
pub(crate) trait Cleared {
    const CLEARED: Self;
}

impl<T> Cleared for *mut T {
    const CLEARED: Self = std::ptr::null_mut();
}

macro_rules! cleared_zero {
    ($($t:ty),*) => { $(impl Cleared for $t { const CLEARED: Self = 0 as $t; })* };
}
cleared_zero!(usize, u32, i64, f64);

/// An output slot for one value: cleared now (so it is cleared should the call fail), written
/// with the result once the call has succeeded.
///
/// # Safety
/// `p` is NULL or valid for writing one `T`.
pub(crate) unsafe fn output<'a, T: Cleared>(p: *mut T, name: &str) -> FfiResult<&'a mut MaybeUninit<T>> {
    if !p.is_aligned() {
        return Err(misaligned(name));
    }
    let slot = p.cast::<MaybeUninit<T>>().as_mut().ok_or_else(|| null(name))?;
    slot.write(T::CLEARED);
    Ok(slot)
}

/// Stores a new handle in an output slot.
pub(crate) fn put_handle<T>(out: &mut MaybeUninit<*mut T>, value: T) {
    out.write(Box::into_raw(Box::new(value)));
}

/// A caller buffer `(buf, capacity, len)`: `*len` receives the needed element count, `buf` the
/// elements when `capacity` is enough; `*len` is 0 after any other failure.
pub(crate) struct Buffer<'a, T> {
    buf: *mut T,
    capacity: usize,
    len: &'a mut MaybeUninit<usize>,
    name: &'static str,
}

impl<'a, T: Copy> Buffer<'a, T> {
    /// # Safety
    /// `buf` is NULL or valid for writing `capacity` `T`s; `len` is NULL or valid for one write.
    pub unsafe fn new(buf: *mut T, capacity: usize, len: *mut usize, name: &'static str) -> FfiResult<Self> {
        let len = output(len, "len")?;
        if capacity > 0 && buf.is_null() {
            return Err(Failure::new(
                appg_status::NullArgument,
                format!("`{name}` is NULL but its capacity is {capacity}"),
            ));
        }
        if !buf.is_aligned() {
            return Err(misaligned(name));
        }
        Ok(Buffer {
            buf,
            capacity,
            len,
            name,
        })
    }

    /// Fails early (BUFFER_TOO_SMALL, `*len = n`) when the result is known to need `n` elements,
    /// before the work that computes it.
    pub fn require(&mut self, n: usize) -> FfiResult {
        too_small([self.reserve(n)])
    }

    /// Records the needed length; a description of the shortfall if the buffer is too small.
    fn reserve(&mut self, n: usize) -> Option<String> {
        self.len.write(n);
        (n > self.capacity).then(|| format!("`{}` needs {n} elements but holds {}", self.name, self.capacity))
    }

    fn copy(self, src: &[T]) {
        if !src.is_empty() {
            // SAFETY: `reserve` checked that the caller's `capacity >= src.len()`, and a positive
            // capacity implies a non-NULL buffer (checked in `new`).
            unsafe { std::ptr::copy_nonoverlapping(src.as_ptr(), self.buf, src.len()) };
        }
    }
}

fn too_small(shortfalls: impl IntoIterator<Item = Option<String>>) -> FfiResult {
    let msgs: Vec<String> = shortfalls.into_iter().flatten().collect();
    if msgs.is_empty() {
        Ok(())
    } else {
        Err(Failure::new(appg_status::BufferTooSmall, msgs.join("; ")))
    }
}

/// Copies `src` into `out`, or fails with BUFFER_TOO_SMALL having written the needed length.
pub(crate) fn fill<T: Copy>(mut out: Buffer<T>, src: &[T]) -> FfiResult {
    too_small([out.reserve(src.len())])?;
    out.copy(src);
    Ok(())
}

/// [`fill`] for a result made of two arrays (values + offsets): both or neither are written.
pub(crate) fn fill2<A: Copy, B: Copy>(mut a: Buffer<A>, sa: &[A], mut b: Buffer<B>, sb: &[B]) -> FfiResult {
    too_small([a.reserve(sa.len()), b.reserve(sb.len())])?;
    a.copy(sa);
    b.copy(sb);
    Ok(())
}

/// Flattens nested sequences into values + offsets: group `i` is `values[offsets[i]..offsets[i + 1]]`.
pub(crate) fn flatten<T: Copy, G: AsRef<[T]>>(groups: impl IntoIterator<Item = G>) -> FfiResult<(Vec<T>, Vec<u32>)> {
    let mut values = Vec::new();
    let mut offsets = vec![0u32];
    for g in groups {
        values.extend_from_slice(g.as_ref());
        offsets.push(index(values.len())?);
    }
    Ok((values, offsets))
}

/// A length or index as the ABI's `uint32_t`.
pub(crate) fn index(n: usize) -> FfiResult<u32> {
    u32::try_from(n).map_err(|_| {
        Failure::new(
            appg_status::InvalidArgument,
            format!("{n} elements do not fit the ABI's 32-bit indices"),
        )
    })
}

/// Copies `text` as a NUL-terminated C string (interior NULs dropped) into `out`.
pub(crate) fn fill_str(out: Buffer<c_char>, text: &str) -> FfiResult {
    let bytes: Vec<c_char> = text
        .bytes()
        .filter(|&b| b != 0)
        .chain([0])
        .map(|b| b as c_char)
        .collect();
    fill(out, &bytes)
}

/// Copies `value` as a JSON document (NUL-terminated) into `out`.
pub(crate) fn fill_json<T: serde::Serialize>(out: Buffer<c_char>, value: &T) -> FfiResult {
    let text = serde_json::to_string(value)
        .map_err(|e| Failure::new(appg_status::Panic, format!("internal error: cannot write JSON: {e}")))?;
    fill_str(out, &text)
}

/// Points as a flat `x, y, z` array.
pub(crate) fn xyz(points: &[nalgebra::Point3<f64>]) -> Vec<f64> {
    points.iter().flat_map(|p| [p.x, p.y, p.z]).collect()
}
