//! k-means recovers planted clusters exactly, scored by imseg-eval's optimal label matching
//! (imseg-segment does not depend on imseg-eval, not even for its tests: dependencies point one
//! way, so this check lives here).

use imseg_eval::matching::best_matching_agreement;
use imseg_segment::kmeans::{KMeansConfig, kmeans};

/// xorshift64*: a tiny seeded generator so tests need no extra dependency.
struct Rng(u64);
impl Rng {
    fn uniform(&mut self) -> f64 {
        self.0 ^= self.0 >> 12;
        self.0 ^= self.0 << 25;
        self.0 ^= self.0 >> 27;
        (self.0.wrapping_mul(0x2545_f491_4f6c_dd1d) >> 11) as f64 / (1u64 << 53) as f64
    }
}

/// `n_per` points around each centre, uniform in a cube of half-width `spread`.
fn blobs(centres: &[[f64; 3]], n_per: usize, spread: f64, seed: u64) -> (Vec<f64>, Vec<u32>) {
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

#[test]
fn recovers_well_separated_blobs() {
    let centres = [
        [0.0, 0.0, 0.0],
        [10.0, 0.0, 0.0],
        [0.0, 10.0, 0.0],
        [0.0, 0.0, 10.0],
    ];
    let (pts, truth) = blobs(&centres, 250, 1.0, 7);
    let c = kmeans(&pts, 3, 4, &KMeansConfig::default()).unwrap();
    assert!(c.converged);
    assert_eq!(
        best_matching_agreement(&c.labels, &truth, None).unwrap(),
        1.0
    );
}
