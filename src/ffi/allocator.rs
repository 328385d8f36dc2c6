//! The C allocator's settings for a process that appg owns, the `appg` command; a library never
//! changes them for its host (Rhino's allocator is Rhino's).
//!
//! glibc returns freed blocks of 128 kB and more to the kernel at once, and a stage's next
//! buffer then faults in fresh pages, 4 kB at a time: a short run pays for its memory again and
//! again. Keeping freed memory (blocks below 32 MB from the heap, 64 MB kept at its top before it
//! shrinks, the heap grown 16 MB at a time) halves that. Measured on the two-branch prototype
//! (5.4k vertices, `appg run --json`, 25 runs alternating with and without these settings, given
//! through glibc's `MALLOC_*_` variables, 2-core VM): CT median
//! 19.7 -> 18.4 ms, the heat precompute's 11.5 -> 9.6 ms; page faults of the whole run (exports
//! and pictures too) 12.7k -> 6.6k (`perf stat -r 20 -e page-faults`). Blocks of 32 MB and more
//! still go back at once: the 1.17M-vertex tube's run keeps its time (CT 5.2 s, 7.4 s wall) and
//! peaks 50 MB higher (2.31-2.34 -> 2.38-2.39 GB, `/usr/bin/time -f %M`, two runs each).

/// Blocks at least this large are mapped and unmapped on their own (the ceiling of glibc's own
/// adjustment of the threshold on 64-bit).
const MMAP_THRESHOLD: i32 = 32 << 20;
/// Free memory at the heap's top beyond this goes back to the kernel.
const TRIM_THRESHOLD: i32 = 64 << 20;
/// How much more than asked the heap grows by.
const TOP_PAD: i32 = 16 << 20;

/// Keeps freed memory for reuse, for the rest of the process (see the module's doc); true where
/// the C library took the settings (glibc), false elsewhere. Call it once, first thing, and only in
/// a process appg owns.
pub fn keep_freed_memory() -> bool {
    #[cfg(all(target_os = "linux", target_env = "gnu"))]
    {
        [
            (libc::M_MMAP_THRESHOLD, MMAP_THRESHOLD),
            (libc::M_TRIM_THRESHOLD, TRIM_THRESHOLD),
            (libc::M_TOP_PAD, TOP_PAD),
        ]
        .into_iter()
        // SAFETY: mallopt only sets allocator parameters; any value is checked by glibc, which
        // returns 0 for one it refuses.
        .all(|(param, value)| unsafe { libc::mallopt(param, value) } == 1)
    }
    #[cfg(not(all(target_os = "linux", target_env = "gnu")))]
    {
        false
    }
}

#[cfg(test)]
mod tests {
    #[cfg(all(target_os = "linux", target_env = "gnu"))]
    #[test]
    fn glibc_takes_every_setting() {
        // glibc answers each setting: a value it refused, or a parameter it does not know, fails.
        assert!(super::keep_freed_memory());
    }
}
