//! Helpers shared by the imseg crates' tests: one definition of "close" instead of a copy per
//! test file, and planted point clusters for the clustering tests. No dependencies, so every crate (the eigen-solver too, which knows no
//! mesh) can take it as a dev-dependency.
#![warn(missing_docs)]

/// Asserts `|a − b| ≤ abs + rel·|b|`, with a message naming the quantity and the difference.
///
/// # Panics
/// When the values are not close (or either is NaN).
#[track_caller]
pub fn assert_close(a: f64, b: f64, abs: f64, rel: f64, what: &str) {
    let diff = (a - b).abs();
    assert!(
        diff <= abs + rel * b.abs(),
        "{what}: {a} vs {b} (diff {diff:e}, allowed {:e})",
        abs + rel * b.abs()
    );
}

/// [`assert_close`] entry by entry, after checking the lengths; the message names the index.
///
/// # Panics
/// When the lengths differ or an entry is not close.
#[track_caller]
pub fn assert_all_close(a: &[f64], b: &[f64], abs: f64, rel: f64, what: &str) {
    assert_eq!(a.len(), b.len(), "{what}: lengths");
    for (i, (&x, &y)) in a.iter().zip(b).enumerate() {
        assert_close(x, y, abs, rel, &format!("{what}[{i}]"));
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn close_within_either_tolerance() {
        assert_close(1.0, 1.0 + 1e-13, 1e-12, 0.0, "absolute");
        assert_close(1e6, 1e6 + 1e-4, 0.0, 1e-9, "relative");
        assert_all_close(&[1.0, 2.0], &[1.0, 2.0 + 1e-15], 1e-12, 0.0, "slice");
    }

    #[test]
    #[should_panic(expected = "x: 1 vs 1.1")]
    fn far_values_fail_with_their_name() {
        assert_close(1.0, 1.1, 1e-3, 1e-3, "x");
    }

    #[test]
    #[should_panic(expected = "nan")]
    fn nan_is_never_close() {
        assert_close(f64::NAN, 1.0, 1.0, 1.0, "nan");
    }

    #[test]
    #[should_panic(expected = "v[1]")]
    fn the_failing_index_is_named() {
        assert_all_close(&[1.0, 2.0], &[1.0, 3.0], 1e-9, 0.0, "v");
    }
}

/// xorshift64*: a tiny seeded generator, so tests need no random-number dependency.
#[derive(Debug)]
pub struct Rng(pub u64);

impl Rng {
    /// A value uniform in `[0, 1)`.
    pub fn uniform(&mut self) -> f64 {
        self.0 ^= self.0 >> 12;
        self.0 ^= self.0 << 25;
        self.0 ^= self.0 >> 27;
        (self.0.wrapping_mul(0x2545_f491_4f6c_dd1d) >> 11) as f64 / (1u64 << 53) as f64
    }
}

/// `n_per` points around each centre, uniform in a cube of half-width `spread`, interleaved
/// (point `i` belongs to centre `i % centres.len()`), row-major `n × 3`, with the planted label
/// of each point.
#[must_use]
pub fn blobs(centres: &[[f64; 3]], n_per: usize, spread: f64, seed: u64) -> (Vec<f64>, Vec<u32>) {
    let mut rng = Rng(seed);
    let mut pts = Vec::new();
    let mut truth = Vec::new();
    for _ in 0..n_per {
        for (c, centre) in centres.iter().enumerate() {
            for x in centre {
                pts.push(x + spread * (2.0 * rng.uniform() - 1.0));
            }
            truth.push(c as u32);
        }
    }
    (pts, truth)
}
