//! Coordinates as text: the shortest decimal that reads back as the same `f64`, in
//! scientific form where the plain one would spell out leading zeros.
//!
//! Rust's `{}` writes 1.18e-17 as `0.000000000000000011815600943954363` (36 bytes), which
//! every reader must scan digit by digit; `{:e}` writes `1.1815600943954363e-17` (22 bytes),
//! which OBJ and OFF readers (ours, tobj, Blender's, MeshLab's: all strtod-like) accept.
//! Near-zero coordinates are common (a mesh symmetric about a plane, rounding of a sine):
//! 7.5 % of the numbers in the benchmarks' Face2-size folder.

use std::fmt;

/// Magnitudes below this (and above 0) are written in scientific form: from 1e-4 down, the
/// plain form spends at least four zeros where the exponent costs four bytes.
const SMALLEST_PLAIN: f64 = 1e-4;

/// Magnitudes at or above this are written in scientific form (the plain form would spell
/// out every digit of the integer part).
const LARGEST_PLAIN: f64 = 1e16;

/// `f64` written as the shortest round-trip decimal, scientific when that is shorter.
///
/// ```
/// use deformseg::io::decimal::Decimal;
/// assert_eq!(Decimal(0.25).to_string(), "0.25");
/// assert_eq!(Decimal(-3.0).to_string(), "-3");
/// assert_eq!(Decimal(1.1815600943954363e-17).to_string(), "1.1815600943954363e-17");
/// assert_eq!(Decimal(0.0).to_string(), "0");
/// ```
#[derive(Debug, Clone, Copy)]
pub struct Decimal(pub f64);

impl fmt::Display for Decimal {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let magnitude = self.0.abs();
        if magnitude != 0.0 && !(SMALLEST_PLAIN..LARGEST_PLAIN).contains(&magnitude) {
            write!(f, "{:e}", self.0)
        } else {
            write!(f, "{}", self.0)
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::{Rng, SeedableRng};
    use rand_chacha::ChaCha8Rng;

    #[test]
    fn every_written_value_reads_back_bit_for_bit() {
        let mut rng = ChaCha8Rng::seed_from_u64(9);
        for _ in 0..100_000 {
            let value = f64::from_bits(rng.random::<u64>());
            if !value.is_finite() {
                continue;
            }
            let text = Decimal(value).to_string();
            assert_eq!(
                text.parse::<f64>().unwrap().to_bits(),
                value.to_bits(),
                "{text}"
            );
            assert_eq!(
                fast_float2::parse::<f64, _>(&text).unwrap().to_bits(),
                value.to_bits()
            );
        }
        for value in [-0.0, 1e-4, 9.999e-5, 1e16, 123456.789, 5e-324, f64::MAX] {
            let text = Decimal(value).to_string();
            assert_eq!(
                text.parse::<f64>().unwrap().to_bits(),
                value.to_bits(),
                "{text}"
            );
        }
    }

    #[test]
    fn near_zero_values_are_shorter_in_scientific_form() {
        assert_eq!(
            Decimal(-3.544680283186309e-17).to_string(),
            "-3.544680283186309e-17"
        );
        assert_eq!(Decimal(0.00012).to_string(), "0.00012");
        assert_eq!(Decimal(0.00009).to_string(), "9e-5");
        assert_eq!(Decimal(1e16).to_string(), "1e16");
    }
}
