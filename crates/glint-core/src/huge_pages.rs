//! The load's large arrays (the triangles, their boxes, the BVH's nodes
//! and packets) backed by 2 MiB pages where Linux's transparent huge pages
//! are set to `madvise` (Debian's default): one page fault for each 2 MiB
//! the load first touches instead of one for each 4 KiB, and fewer TLB
//! misses where the BVH's reorder and collapse reach the triangles out of
//! order. At 1 M triangles the page faults were 16% of the load's
//! samples; `docs/performance.md` ("Scale") has the measurement.

/// Arrays smaller than this stay on small pages: the kernel backs only
/// the aligned 2 MiB ranges inside an array, so a small one gains little.
#[cfg(target_os = "linux")]
const WORTH_ADVISING: usize = 4 << 20;
#[cfg(target_os = "linux")]
const HUGE_PAGE: usize = 2 << 20;

/// An empty vector with room for `n` items, advised ([`advise`]) before
/// anything is written to it.
pub fn with_capacity<T>(n: usize) -> Vec<T> {
    let v = Vec::with_capacity(n);
    advise(&v);
    v
}

/// [`with_capacity`], or `None` where that much cannot be had (room
/// reserved from an estimate that a file's counts could inflate).
pub fn try_with_capacity<T>(n: usize) -> Option<Vec<T>> {
    let mut v = Vec::new();
    v.try_reserve_exact(n).ok()?;
    advise(&v);
    Some(v)
}

/// Asks the kernel to back `v`'s whole capacity with huge pages where it
/// next faults it in (`madvise(MADV_HUGEPAGE)`), so call it before the
/// vector's spare room is written. Advice only: where transparent huge
/// pages are off, or on other systems, nothing changes.
pub fn advise<T>(v: &Vec<T>) {
    #[cfg(target_os = "linux")]
    {
        let bytes = v.capacity() * size_of::<T>();
        if bytes < WORTH_ADVISING {
            return;
        }
        let start = v.as_ptr() as usize;
        let (lo, hi) = (
            start.next_multiple_of(HUGE_PAGE),
            (start + bytes) / HUGE_PAGE * HUGE_PAGE,
        );
        if hi > lo {
            // SAFETY: the range lies inside memory the vector owns, and
            // MADV_HUGEPAGE changes how the kernel backs it, never its
            // contents.
            unsafe {
                libc::madvise(lo as *mut libc::c_void, hi - lo, libc::MADV_HUGEPAGE);
            }
        }
    }
    #[cfg(not(target_os = "linux"))]
    let _ = v;
}
