//! Random numbers for `gen`: one ChaCha8 stream of a seed, mapped to floats
//! and integers here rather than by the `rand` crate, so that a seed writes
//! the same files whatever `rand`'s next release changes in its
//! distributions. Only the generator itself comes from outside:
//! `rand_chacha`, whose output for a seed is kept stable across releases
//! (the golden file below would show otherwise).
//!
//! The mappings are the ones `rand` 0.8 used when the first files were
//! generated (`tests/fixtures/gen/golden.txt` pins their output):
//!
//! * [`RandomStream::unit`]: `[0, 1)` as `(u >> 11) · 2⁻⁵³`;
//! * [`RandomStream::in_range`] and [`RandomStream::in_closed_range`]: a
//!   number in `[1, 2)` from the top 52 bits of `u` as the mantissa, minus
//!   one, times a scale, plus the low end;
//! * [`RandomStream::count`]: Lemire's widening multiply with rejection.

use std::ops::{Range, RangeInclusive};

use rand_chacha::rand_core::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

/// The bits of `1.0`: a 52-bit mantissa ORed into them gives `[1, 2)`.
const ONE_BITS: u64 = 0x3FF0_0000_0000_0000;

/// The largest number [`RandomStream::mantissa_unit`] returns, `1 − 2⁻⁵²`.
const LARGEST_MANTISSA_UNIT: f64 = 1.0 - f64::EPSILON;

/// Stream `stream` of the ChaCha8 generator seeded with `seed`.
#[derive(Debug, Clone)]
pub struct RandomStream(ChaCha8Rng);

impl RandomStream {
    pub fn new(seed: u64, stream: u64) -> Self {
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        rng.set_stream(stream);
        RandomStream(rng)
    }

    /// Uniform in `[0, 1)`, with 53 random bits.
    pub fn unit(&mut self) -> f64 {
        (self.0.next_u64() >> 11) as f64 * (1.0 / (1u64 << 53) as f64)
    }

    /// Uniform in `[low, high)`, for finite `low < high`. A draw that
    /// rounding puts on `high` is drawn again.
    pub fn in_range(&mut self, range: Range<f64>) -> f64 {
        let (low, high) = (range.start, range.end);
        let scale = high - low;
        loop {
            let value = self.mantissa_unit() * scale + low;
            if value < high {
                return value;
            }
        }
    }

    /// Uniform in `[low, high]`, for finite `low ≤ high`: the scale is
    /// lowered by one ulp at a time until the largest draw stays within
    /// `high`, so no draw is ever rejected.
    pub fn in_closed_range(&mut self, range: RangeInclusive<f64>) -> f64 {
        let (low, high) = range.into_inner();
        let mut scale = (high - low) / LARGEST_MANTISSA_UNIT;
        while scale * LARGEST_MANTISSA_UNIT + low > high {
            scale = f64::from_bits(scale.to_bits() - 1);
        }
        self.mantissa_unit() * scale + low
    }

    /// Uniform in `[low, high]` for `low ≤ high`: the high half of
    /// `u · span` (span = high − low + 1), drawn again when the low half
    /// falls in the biased zone.
    pub fn count(&mut self, range: RangeInclusive<usize>) -> usize {
        let (low, high) = range.into_inner();
        let span = (high as u64).wrapping_sub(low as u64).wrapping_add(1);
        if span == 0 {
            // The whole of u64: every draw is fair.
            return self.0.next_u64() as usize;
        }
        let zone = (span << span.leading_zeros()).wrapping_sub(1);
        loop {
            let product = u128::from(self.0.next_u64()) * u128::from(span);
            let (high_half, low_half) = ((product >> 64) as u64, product as u64);
            if low_half <= zone {
                return low + high_half as usize;
            }
        }
    }

    /// Uniform in `[0, 1 − 2⁻⁵²]` in steps of `2⁻⁵²`.
    fn mantissa_unit(&mut self) -> f64 {
        f64::from_bits(ONE_BITS | (self.0.next_u64() >> 12)) - 1.0
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn draws_stay_in_their_ranges() {
        let mut stream = RandomStream::new(3, 1);
        for _ in 0..10_000 {
            let unit = stream.unit();
            assert!((0.0..1.0).contains(&unit));
            let half_open = stream.in_range(-2.0..5.0);
            assert!((-2.0..5.0).contains(&half_open));
            let closed = stream.in_closed_range(0.5..=2.5);
            assert!((0.5..=2.5).contains(&closed));
            assert!((3..=9).contains(&stream.count(3..=9)));
        }
    }

    #[test]
    fn a_closed_range_of_one_point_gives_that_point() {
        let mut stream = RandomStream::new(0, 0);
        assert_eq!(stream.in_closed_range(1.5..=1.5), 1.5);
        assert_eq!(stream.count(7..=7), 7);
    }

    #[test]
    fn the_largest_mantissa_unit_is_what_the_top_bits_give() {
        assert_eq!(
            f64::from_bits(ONE_BITS | (u64::MAX >> 12)) - 1.0,
            LARGEST_MANTISSA_UNIT
        );
    }
}
