//! Leaving AVX-512 code cleanly: `vzeroupper` after every faer GEMM.
//!
//! faer's GEMM kernels use the 512-bit registers and can return with their upper halves
//! still marked in use. The rest of the program (and libm's `exp`) is compiled for
//! baseline x86-64 and runs SSE instructions, and on Intel cores each SSE instruction that
//! follows such a dirty state pays a transition penalty. Measured on this project's Intel
//! Xeon (AVX-512) machine, Face2-size (1,472 × 269): eq. (1)'s `exp` on a worker thread that
//! had just run a GEMM took 40–80 ms instead of 2 ms. `vzeroupper` marks the upper halves
//! clean; it costs a cycle and changes no value. Written by hand because no crate offers it
//! and faer exposes no hook after its kernels.

/// Marks the upper halves of the vector registers clean on this thread, where the CPU has
/// AVX; does nothing elsewhere. Call it after a faer GEMM returns.
// Never inlined: across a call every vector register is caller-saved (System V and Windows
// x64 keep no bits above 128 of any register), so no caller can hold a value there.
#[inline(never)]
pub fn clear_upper_state() {
    #[cfg(target_arch = "x86_64")]
    if std::arch::is_x86_feature_detected!("avx") {
        // SAFETY: `vzeroupper` exists on every CPU with AVX (checked above). It zeroes only
        // bits 128 and up of the vector registers; this function is compiled for baseline
        // x86-64 (SSE, 128-bit) and never inlined, so no value of its own or of a caller
        // lives in those bits.
        unsafe { std::arch::asm!("vzeroupper", options(nomem, nostack, preserves_flags)) }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn clearing_keeps_values_alive_in_registers() {
        let values: Vec<f64> = (0..64).map(f64::from).collect();
        let before: f64 = values.iter().sum();
        clear_upper_state();
        let after: f64 = values.iter().sum();
        assert_eq!(before, after);
    }
}
