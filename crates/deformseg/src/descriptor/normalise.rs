//! Gaussian normalisation of strains, the paper's eq. (1).

use rayon::prelude::*;

/// Values summed per parallel task. Fixed, so that sums (and every result after them) are
/// the same whatever the number of threads.
const CHUNK: usize = 1 << 16;

/// Chunks summed side by side, at most, by one task.
const LANES: usize = 4;

/// Σ f(v) over `values`, in fixed chunks of [`CHUNK`] values each summed left to right,
/// then the chunk sums in order. How the chunks are shared among tasks changes no value.
fn chunked_sum(values: &[f32], f: impl Fn(f64) -> f64 + Sync) -> f64 {
    // The whole chunks side by side, shared evenly among the threads; the short last one
    // alone.
    let whole = values.len() / CHUNK * CHUNK;
    let chunks: Vec<&[f32]> = values[..whole].chunks(CHUNK).collect();
    let per_task = chunks
        .len()
        .div_ceil(rayon::current_num_threads())
        .clamp(1, LANES);
    let sums: Vec<Vec<f64>> = chunks
        .par_chunks(per_task)
        .map(|group| match *group {
            [a, b, c, d] => sums_in_lockstep([a, b, c, d], &f).to_vec(),
            [a, b, c] => sums_in_lockstep([a, b, c], &f).to_vec(),
            [a, b] => sums_in_lockstep([a, b], &f).to_vec(),
            _ => group.iter().map(|chunk| sum_of(chunk, 0, &f)).collect(),
        })
        .collect();
    let last = (whole < values.len()).then(|| sum_of(&values[whole..], 0, &f));
    sums.iter().flatten().chain(&last).sum()
}

/// Σ f(v) of `chunk[from..]` added to −0.0 left to right, as `Iterator::sum` adds.
fn sum_of(chunk: &[f32], from: usize, f: &impl Fn(f64) -> f64) -> f64 {
    chunk[from..].iter().map(|&v| f(f64::from(v))).sum()
}

/// [`sum_of`] each chunk, the chunks stepped through side by side. One chunk's additions
/// wait on each other (four cycles each); the chunks' do not, so the processor overlaps
/// them, where one chunk at a time left δ bound by the latency of one addition per value.
/// Each sum is still its own chunk's, left to right: the same bits.
fn sums_in_lockstep<const L: usize>(chunks: [&[f32]; L], f: &impl Fn(f64) -> f64) -> [f64; L] {
    let common = chunks.iter().map(|chunk| chunk.len()).min().unwrap_or(0);
    let mut sums = [-0.0f64; L];
    for i in 0..common {
        for (sum, chunk) in sums.iter_mut().zip(&chunks) {
            *sum += f(f64::from(chunk[i]));
        }
    }
    for (sum, chunk) in sums.iter_mut().zip(&chunks) {
        *sum += sum_of(chunk, common, f);
    }
    sums
}

/// The population standard deviation δ of `values` (divisor N, not N − 1), by two passes in
/// `f64` so that large sequences of small strains do not lose precision. 0 for no values.
pub fn population_std(values: &[f32]) -> f64 {
    if values.is_empty() {
        return 0.0;
    }
    let count = values.len() as f64;
    let mean = chunked_sum(values, |v| v) / count;
    let variance = chunked_sum(values, |v| (v - mean) * (v - mean)) / count;
    variance.sqrt()
}

/// One kind's values inside frame vectors of several kinds: `run` of every row of `width`
/// values (M rows), read in place; laid end to end, they are that kind's M × run values.
#[derive(Debug, Clone)]
pub struct Run {
    /// Values per row (every kind's).
    pub width: usize,
    /// Where this kind's values lie in each row.
    pub run: std::ops::Range<usize>,
}

impl Run {
    /// The kind's values laid end to end, from the `skip`-th on: row by row, no division
    /// per value.
    fn values_from<'a>(&self, values: &'a [f32], skip: usize) -> impl Iterator<Item = f32> + 'a {
        let length = self.run.len().max(1);
        let run = self.run.clone();
        values
            .chunks(self.width.max(1))
            .skip(skip / length)
            .flat_map(move |row| row[run.clone()].iter().copied())
            .skip(skip % length)
    }

    /// How many values the kind has in `values`.
    fn count(&self, values: &[f32]) -> usize {
        values.len() / self.width.max(1) * self.run.len()
    }
}

/// [`chunked_sum`] of the kind's values laid end to end, in the same chunks and order.
fn chunked_sum_of_run(values: &[f32], run: &Run, f: impl Fn(f64) -> f64 + Sync) -> f64 {
    if run.run == (0..run.width) {
        // One kind: its values are the whole slice, laid end to end already.
        return chunked_sum(values, f);
    }
    let count = run.count(values);
    let partial: Vec<f64> = (0..count.div_ceil(CHUNK))
        .into_par_iter()
        .map(|chunk| {
            let start = chunk * CHUNK;
            run.values_from(values, start)
                .take(CHUNK.min(count - start))
                .map(|v| f(f64::from(v)))
                .sum()
        })
        .collect();
    partial.iter().sum()
}

/// [`population_std`] of one kind's values read in place ([`Run`]): bit for bit the δ of
/// those values copied out end to end, without the copy.
pub fn population_std_of_run(values: &[f32], run: &Run) -> f64 {
    let count = run.count(values);
    if count == 0 {
        return 0.0;
    }
    let mean = chunked_sum_of_run(values, run, |v| v) / count as f64;
    let variance = chunked_sum_of_run(values, run, |v| (v - mean) * (v - mean)) / count as f64;
    variance.sqrt()
}

/// [`gaussian_normalise`] of one kind's values in place ([`Run`]).
pub fn gaussian_normalise_run(values: &mut [f32], run: &Run, sigma: f64) {
    values
        .par_chunks_mut(run.width.max(1))
        .for_each(|row| gaussian_normalise_serial(&mut row[run.run.clone()], sigma));
}

/// Eq. (1) for one strain: s̄ = exp(−0.5 · s² / δ²), a value in [0, 1], 1 for an undeformed
/// triangle and towards 0 for a heavily strained (or abnormal) one; 1 when δ = 0 (nothing
/// deforms).
///
/// ```
/// use deformseg::descriptor::normalise::normalised;
/// assert_eq!(normalised(0.0, 1.0), 1.0);
/// assert!((normalised(1.0, 1.0) - (-0.5f64).exp()).abs() < 1e-15);
/// assert_eq!(normalised(3.0, 0.0), 1.0);
/// ```
#[inline]
pub fn normalised(strain: f64, sigma: f64) -> f64 {
    if sigma == 0.0 {
        return 1.0;
    }
    exponent(strain, sigma).exp()
}

/// The exponent of eq. (1), −0.5 · s² / δ², computed one way for both of its exponentials
/// ([`normalised`]'s libm and [`exp_nonpositive`]).
#[inline(always)]
fn exponent(strain: f64, sigma: f64) -> f64 {
    -0.5 * strain * strain / (sigma * sigma)
}

/// Eq. (1) in place on stored strains: each s becomes [`normalised`]`(s, δ)`, computed in
/// `f64` and rounded to `f32` for storage ([`stored_normalised`]).
pub fn gaussian_normalise(strains: &mut [f32], sigma: f64) {
    strains
        .par_chunks_mut(CHUNK)
        .for_each(|chunk| gaussian_normalise_serial(chunk, sigma));
}

/// Eq. (1) on `strains` in place, on this thread (δ > 0 by then, or every value is 1).
///
/// Compiled for baseline x86-64 and for AVX2, the second chosen at run time where the
/// processor has it (`multiversion`): [`exp_nonpositive`] has no branch and no call, so the
/// loop runs four values per instruction there. Either build gives the same bits (the same
/// IEEE operations in the same order, never fused).
#[multiversion::multiversion(targets("x86_64+avx2+fma"))]
fn gaussian_normalise_serial(strains: &mut [f32], sigma: f64) {
    if sigma == 0.0 {
        strains.fill(1.0);
        return;
    }
    for s in strains {
        *s = stored_exponential(*s, sigma);
    }
}

/// [`normalised`] of one stored strain (δ > 0), rounded to `f32`: the same [`exponent`], the
/// exponential by [`exp_nonpositive`].
#[inline(always)]
fn stored_exponential(strain: f32, sigma: f64) -> f32 {
    exp_nonpositive(exponent(f64::from(strain), sigma)) as f32
}

/// 2⁵² + 2⁵¹: added to a value of magnitude below 2⁵¹, the sum's last bits are that value
/// rounded to an integer (the addition rounds to nearest, ties to even).
const ROUNDING_SHIFT: f64 = 6_755_399_441_055_744.0;

/// ln 2 in two parts, high: 15 significant bits, so k · it is exact for every |k| ≤ 1022.
const LN2_HIGH: f64 = 0.693_145_751_953_125;
/// ln 2 in two parts, low: ln 2 − [`LN2_HIGH`], rounded.
const LN2_LOW: f64 = 1.428_606_820_309_417_3e-6;

/// 1/n! for n = 13 down to 2, the Taylor coefficients of eʳ that Horner's rule starts from.
const INVERSE_FACTORIALS: [f64; 12] = [
    1.0 / 6_227_020_800.0,
    1.0 / 479_001_600.0,
    1.0 / 39_916_800.0,
    1.0 / 3_628_800.0,
    1.0 / 362_880.0,
    1.0 / 40_320.0,
    1.0 / 5_040.0,
    1.0 / 720.0,
    1.0 / 120.0,
    1.0 / 24.0,
    1.0 / 6.0,
    1.0 / 2.0,
];

/// eˣ for x ≤ 0, within an ulp or two of `f64` of libm's `exp`; e⁻⁷⁰⁸ (3·10⁻³⁰⁸, far below the
/// smallest `f32`) for every x below −708, −∞ included.
///
/// Written by hand because eq. (1) needs an exponential the compiler can vectorise under
/// run-time dispatch: libm's is a call per value (a third of eq. (1) on Face2-size), and
/// `wide`'s `f64x4::exp`, tried in session 18, picks its instructions when the crate is
/// compiled (SSE2 here, two values per instruction) and was no faster. The method is the
/// textbook one (as in Cephes and `wide`): x = k ln 2 + r with k = round(x / ln 2) and
/// |r| ≤ ln 2 / 2 (ln 2 in two parts, so r is exact), eʳ by its Taylor series to r¹³
/// (the remainder is below 10⁻¹⁷), and 2ᵏ written into the exponent bits.
///
/// It differs from libm's by an ulp or two of `f64`, so the `f32` stored from it differs only
/// where the exact value lies that close to the midpoint between two `f32`: none of the
/// sixteen million strains a test tries.
#[inline(always)]
fn exp_nonpositive(x: f64) -> f64 {
    let x = x.max(-708.0);
    let shifted = x * std::f64::consts::LOG2_E + ROUNDING_SHIFT;
    let k = shifted - ROUNDING_SHIFT;
    let r = (x - k * LN2_HIGH) - k * LN2_LOW;
    let mut series = INVERSE_FACTORIALS[0];
    for coefficient in &INVERSE_FACTORIALS[1..] {
        series = series * r + coefficient;
    }
    let series = (series * r + 1.0) * r + 1.0;
    // k is in the low bits of `shifted`: 2ᵏ has the biased exponent k + 1023.
    let k_bits = shifted.to_bits().wrapping_sub(ROUNDING_SHIFT.to_bits());
    let power = f64::from_bits(k_bits.wrapping_add(1023) << 52);
    series * power
}

/// Eq. (1) for one strain, as [`gaussian_normalise`] stores it: [`normalised`] rounded to
/// `f32`, except that the exponential is deformseg's own (`exp_nonpositive`, within an ulp or
/// two of `f64` of libm's), so the two differ only where the exact value lies that close to a
/// midpoint between two `f32` (none of sixteen million strains a test tries).
///
/// ```
/// use deformseg::descriptor::normalise::stored_normalised;
/// assert_eq!(stored_normalised(0.0, 1.0), 1.0);
/// assert_eq!(stored_normalised(1.0, 1.0), (-0.5f64).exp() as f32);
/// assert_eq!(stored_normalised(3.0, 0.0), 1.0);
/// ```
pub fn stored_normalised(strain: f32, sigma: f64) -> f32 {
    if sigma == 0.0 {
        return 1.0;
    }
    stored_exponential(strain, sigma)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The sums before chunks were summed side by side: each chunk alone, left to right.
    fn chunk_by_chunk(values: &[f32], f: impl Fn(f64) -> f64) -> f64 {
        let partial: Vec<f64> = values
            .chunks(CHUNK)
            .map(|chunk| chunk.iter().map(|&v| f(f64::from(v))).sum())
            .collect();
        partial.iter().sum()
    }

    #[test]
    fn chunks_summed_side_by_side_give_the_bits_of_one_at_a_time() {
        // From a part of one chunk to eleven chunks and a part, on 1, 2 and 3 threads.
        for chunks in [0.3, 1.0, 2.5, 3.0, 4.0, 5.2, 7.0, 11.7] {
            let length = (chunks * CHUNK as f64) as usize;
            let values: Vec<f32> = (0..length)
                .map(|i| ((i * 7919 % 10007) as f32 * 1e-4).sin().abs() * 1e3)
                .collect();
            let square = |v: f64| (v - 3.7) * (v - 3.7);
            for threads in 1..=3 {
                let pool = rayon::ThreadPoolBuilder::new()
                    .num_threads(threads)
                    .build()
                    .unwrap();
                let (plain, squares) =
                    pool.install(|| (chunked_sum(&values, |v| v), chunked_sum(&values, square)));
                assert_eq!(plain.to_bits(), chunk_by_chunk(&values, |v| v).to_bits());
                assert_eq!(squares.to_bits(), chunk_by_chunk(&values, square).to_bits());
            }
        }
    }

    #[test]
    fn population_std_uses_divisor_n() {
        assert_eq!(population_std(&[1.0, 3.0]), 1.0);
        assert_eq!(population_std(&[]), 0.0);
    }

    #[test]
    fn a_run_read_in_place_is_normalised_as_its_copy() {
        // Three kinds of 1, 3 and 2 values a row, over enough rows for several chunks.
        let (rows, width) = (40_000, 6);
        let values: Vec<f32> = (0..rows * width)
            .map(|i| ((i * 7919 % 1013) as f32 * 1e-3).sin())
            .collect();
        for range in [0..1, 1..4, 4..6] {
            let run = Run {
                width,
                run: range.clone(),
            };
            let copy: Vec<f32> = values
                .chunks(width)
                .flat_map(|row| row[range.clone()].iter().copied())
                .collect();
            let sigma = population_std(&copy);
            assert_eq!(
                population_std_of_run(&values, &run).to_bits(),
                sigma.to_bits()
            );
            let (mut in_place, mut copied) = (values.clone(), copy.clone());
            gaussian_normalise_run(&mut in_place, &run, sigma);
            gaussian_normalise(&mut copied, sigma);
            let read: Vec<f32> = in_place
                .chunks(width)
                .flat_map(|row| row[range.clone()].iter().copied())
                .collect();
            assert_eq!(read, copied);
        }
    }

    #[test]
    fn stored_values_are_libms_rounded_to_f32_but_for_rare_midpoints() {
        // Four million strains from 0 to 40 δ, at four δ: the stored value against libm's
        // exp rounded to f32. They could differ by one f32 ulp where the exact value lies
        // within an f64 ulp or two of a midpoint between two f32; none of these do.
        let strains: Vec<f32> = (0..4_000_000u32)
            .map(|i| (f64::from(i) * 1e-5) as f32)
            .collect();
        let mut differing = 0;
        for sigma in [1.0, 0.37, 2.5e-3, 1.7e4] {
            let scaled: Vec<f32> = strains
                .iter()
                .map(|&s| (f64::from(s) * sigma) as f32)
                .collect();
            let mut stored = scaled.clone();
            gaussian_normalise(&mut stored, sigma);
            for (&s, &value) in scaled.iter().zip(&stored) {
                let libm = normalised(f64::from(s), sigma) as f32;
                assert_eq!(value, stored_normalised(s, sigma));
                if value != libm {
                    differing += 1;
                    assert_eq!(
                        value.to_bits().abs_diff(libm.to_bits()),
                        1,
                        "s {s}, δ {sigma}"
                    );
                }
            }
        }
        assert_eq!(differing, 0, "of 16 million");
    }

    #[test]
    fn zero_sigma_gives_all_ones() {
        let mut strains = vec![0.0; 5];
        let sigma = population_std(&strains);
        gaussian_normalise(&mut strains, sigma);
        assert_eq!(strains, vec![1.0; 5]);
    }
}
