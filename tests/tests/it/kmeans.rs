//! k-means recovers planted clusters exactly, scored by imseg-eval's optimal label matching
//! (imseg-segment does not depend on imseg-eval, not even for its tests: dependencies point one
//! way, so this check lives here).

use imseg_eval::matching::best_matching_agreement;
use imseg_segment::kmeans::{KMeansConfig, kmeans};
use imseg_testkit::blobs;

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
