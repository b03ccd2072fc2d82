//! Large vectors of `f64` zeroed and filled block by block in parallel.
//!
//! `vec![0.0; n]` followed by a parallel fill zeroes all n values first, on one thread.
//! A fresh mapping from the kernel is zero already, but when the allocator hands back memory
//! it had mapped before (a loop of runs, as in a benchmark or a long-lived Python process),
//! that is a `memset` of the whole vector before any work starts: 10 % of perf's samples of
//! Face2's D_f (17 MB). Here each parallel task zeroes only its own block, just before
//! writing it, on every thread at once and while the block is in cache. Written by hand
//! because it is one use of `Vec::spare_capacity_mut`, not a job for a crate.

use std::mem::MaybeUninit;

use rayon::prelude::*;

use super::huge_pages::advise_huge_pages_uninit;

/// `length` values, blocks of `block` values (the last may be shorter) each zeroed and then
/// handed to `fill(index, values)` by one parallel task; `fill` writes what it needs.
/// A large vector is backed by huge pages where the system allows it
/// ([`super::huge_pages`]), before anything touches it.
///
/// ```
/// use deformseg::dissimilarity::parallel_fill::filled_in_parallel;
/// let values = filled_in_parallel(5, 2, |block, values| values[0] = block as f64 + 1.0);
/// assert_eq!(values, [1.0, 0.0, 2.0, 0.0, 3.0]);
/// ```
pub fn filled_in_parallel(
    length: usize,
    block: usize,
    fill: impl Fn(usize, &mut [f64]) + Sync,
) -> Vec<f64> {
    let mut values: Vec<f64> = Vec::with_capacity(length);
    let spare = &mut values.spare_capacity_mut()[..length];
    advise_huge_pages_uninit(spare);
    spare
        .par_chunks_mut(block.max(1))
        .enumerate()
        .for_each(|(index, uninit)| fill(index, zeroed(uninit)));
    // SAFETY: the blocks cover the first `length` elements of the spare capacity, and every
    // block was initialised by `zeroed` in its task above.
    unsafe { values.set_len(length) };
    values
}

/// `uninit` written with zeros, as the initialised values it now holds.
fn zeroed(uninit: &mut [MaybeUninit<f64>]) -> &mut [f64] {
    uninit.fill(MaybeUninit::new(0.0));
    // SAFETY: every element was just initialised, and `MaybeUninit<f64>` has the size,
    // alignment and layout of `f64`.
    unsafe { &mut *(uninit as *mut [MaybeUninit<f64>] as *mut [f64]) }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_value_is_zero_where_fill_writes_nothing() {
        // Larger than the huge-page threshold, in uneven blocks.
        let length = (5 << 20) / 8 + 3;
        let values = filled_in_parallel(length, 4099, |index, values| {
            if index % 2 == 1 {
                values[values.len() - 1] = index as f64;
            }
        });
        assert_eq!(values.len(), length);
        let written: Vec<usize> = (0..length).filter(|&i| values[i] != 0.0).collect();
        let expected: Vec<usize> = (0..length.div_ceil(4099))
            .filter(|index| index % 2 == 1)
            .map(|index| ((index + 1) * 4099).min(length) - 1)
            .collect();
        assert_eq!(written, expected);
    }

    #[test]
    fn an_empty_vector_runs_no_task() {
        let values = filled_in_parallel(0, 8, |_, _| panic!("no block to fill"));
        assert!(values.is_empty());
    }
}
