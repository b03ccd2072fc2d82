//! Asking the kernel for huge pages under a large fresh allocation, before its first touch.
//!
//! The dense D_f and D_s of Face2 (1,472 frames) are 17 MB each, allocated fresh in every
//! run: glibc maps them anew, and the first write to each 4 KiB page is a page fault. Under
//! Linux's transparent huge pages in `madvise` mode (this machine's, and a common default),
//! a region asked for with `madvise(MADV_HUGEPAGE)` is faulted in 2 MiB at a time instead:
//! 9 faults a matrix instead of 4,200, and far less time in the kernel's locks and
//! accounting (a quarter of perf's samples of Face2's end-to-end run before). The advice
//! changes no value, and is only a hint: where it is refused, or on other systems, nothing
//! happens. Written by hand (one `libc::madvise` call) because no allocator crate of the
//! job gives a zeroed `Vec` with the hint.

/// Below this many bytes the hint is not worth a system call (a huge page is 2 MiB).
const WORTH_ADVISING: usize = 4 << 20;

/// Hints that `values`' pages be huge ones, when the slice is large and on Linux. The values
/// may be uninitialised (the hint reads and writes none of them).
pub fn advise_huge_pages<T>(values: &mut [T]) {
    let bytes = std::mem::size_of_val(values);
    if bytes < WORTH_ADVISING {
        return;
    }
    #[cfg(target_os = "linux")]
    advise(values.as_mut_ptr().cast(), bytes);
}

/// `madvise(MADV_HUGEPAGE)` on the whole pages inside `[start, start + bytes)`.
#[cfg(target_os = "linux")]
fn advise(start: *mut u8, bytes: usize) {
    const PAGE: usize = 4096;
    let address = start as usize;
    let first = address.next_multiple_of(PAGE);
    let end = (address + bytes) / PAGE * PAGE;
    if end <= first {
        return;
    }
    // SAFETY: [first, end) lies inside the caller's live allocation (whole pages within
    // it). MADV_HUGEPAGE changes only how the kernel backs those pages, never their
    // contents or the mapping's permissions; a refusal is an error code, which is ignored.
    unsafe {
        libc::madvise(first as *mut libc::c_void, end - first, libc::MADV_HUGEPAGE);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn advised_values_keep_their_contents() {
        let mut values = vec![0.0f64; 1 << 20];
        values[12345] = 2.5;
        advise_huge_pages(&mut values);
        advise_huge_pages(&mut values[..10]);
        assert_eq!(values[12345], 2.5);
        assert_eq!(values.iter().filter(|&&v| v != 0.0).count(), 1);
    }
}
