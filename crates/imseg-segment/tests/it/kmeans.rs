//! k-means: the Lloyd fixed point, determinism across thread counts, weights, and input
//! errors. (The recovery of planted clusters is scored by imseg-eval's label matching, so it
//! lives with the cross-crate tests, `tests/tests/it/kmeans.rs`.)

use imseg_segment::SegmentError;
use imseg_segment::kmeans::{KMeansConfig, kmeans, kmeans_weighted};
use imseg_testkit::blobs;

/// Recomputes the means of the final partition and the inertia, and checks that every point is
/// at its nearest centroid: the defining fixed point of Lloyd's iteration.
#[test]
fn converged_result_is_a_lloyd_fixed_point() {
    let centres = [[0.0, 0.0, 0.0], [3.0, 0.0, 0.0], [0.0, 3.0, 1.0]];
    // Overlapping blobs, so the iteration has real work to do.
    let (pts, _) = blobs(&centres, 400, 2.0, 11);
    let (d, k) = (3, 5);
    let c = kmeans(&pts, d, k, &KMeansConfig::default()).unwrap();
    assert!(c.converged, "did not converge in {} passes", c.iterations);
    let n = pts.len() / d;
    let mut sums = vec![0.0; k * d];
    let mut count = vec![0usize; k];
    for i in 0..n {
        let l = c.labels[i] as usize;
        count[l] += 1;
        for j in 0..d {
            sums[l * d + j] += pts[i * d + j];
        }
    }
    for l in 0..k {
        assert!(count[l] > 0, "cluster {l} is empty");
        for j in 0..d {
            let mean = sums[l * d + j] / count[l] as f64;
            // Same sums in another order: equal to a few ulps of the coordinate scale.
            assert!(
                (mean - c.centroids[l * d + j]).abs() < 1e-12,
                "centroid {l}"
            );
        }
    }
    let mut inertia = 0.0;
    for i in 0..n {
        let p = &pts[i * d..(i + 1) * d];
        let dist = |l: usize| -> f64 {
            (0..d)
                .map(|j| (p[j] - c.centroids[l * d + j]).powi(2))
                .sum()
        };
        let own = dist(c.labels[i] as usize);
        for l in 0..k {
            assert!(own <= dist(l), "point {i} is closer to centroid {l}");
        }
        inertia += own;
    }
    assert!((inertia - c.inertia).abs() <= 1e-9 * inertia);
}

#[test]
fn bit_identical_on_any_thread_count() {
    // 20k points: ten fixed chunks, so the parallel reduction really is exercised.
    let centres = [
        [0.0, 0.0, 0.0],
        [2.0, 0.0, 0.0],
        [0.0, 2.0, 0.0],
        [1.0, 1.0, 2.0],
    ];
    let (pts, _) = blobs(&centres, 5000, 1.5, 3);
    let run = |threads: usize| {
        rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .unwrap()
            .install(|| kmeans(&pts, 3, 6, &KMeansConfig::default()).unwrap())
    };
    let one = run(1);
    for threads in [2, 3, 8] {
        let other = run(threads);
        assert_eq!(one.labels, other.labels, "{threads} threads");
        let bits = |v: &[f64]| v.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
        assert_eq!(bits(&one.centroids), bits(&other.centroids));
        assert_eq!(one.inertia.to_bits(), other.inertia.to_bits());
        assert_eq!(one.iterations, other.iterations);
    }
}

#[test]
fn pruning_never_changes_the_result() {
    // Overlapping blobs need many passes, so the bounds skip most distance computations; the
    // result must be bit-identical to plain Lloyd, with and without weights.
    let centres = [
        [0.0, 0.0, 0.0],
        [2.0, 0.0, 0.0],
        [0.0, 2.0, 0.0],
        [1.0, 1.0, 2.0],
    ];
    let (pts, _) = blobs(&centres, 3000, 1.5, 17);
    let weights: Vec<f64> = (0..pts.len() / 3).map(|i| 1.0 + (i % 7) as f64).collect();
    let mut plain = KMeansConfig::default();
    plain.prune = false;
    let bits = |v: &[f64]| v.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
    for w in [None, Some(&weights[..])] {
        for k in [1, 3, 7] {
            let run = |cfg: &KMeansConfig| match w {
                None => kmeans(&pts, 3, k, cfg).unwrap(),
                Some(w) => kmeans_weighted(&pts, 3, k, w, cfg).unwrap(),
            };
            let fast = run(&KMeansConfig::default());
            let slow = run(&plain);
            assert!(slow.iterations > 3 || k == 1, "k = {k}: too easy a case");
            assert_eq!(fast.labels, slow.labels, "k = {k}");
            assert_eq!(bits(&fast.centroids), bits(&slow.centroids));
            assert_eq!(fast.inertia.to_bits(), slow.inertia.to_bits());
            assert_eq!(
                (fast.iterations, fast.converged),
                (slow.iterations, slow.converged)
            );
            assert_eq!(
                slow.distance_evaluations,
                slow.iterations * k * pts.len() / 3
            );
            // Pass by pass: n·k each without pruning; with it, the first pass (no bounds yet)
            // costs n·k and the counts add up to the total.
            assert_eq!(
                slow.pass_evaluations,
                vec![k * pts.len() / 3; slow.iterations]
            );
            assert_eq!(fast.pass_evaluations.len(), fast.iterations);
            assert_eq!(fast.pass_evaluations[0], k * pts.len() / 3);
            assert_eq!(
                fast.pass_evaluations.iter().sum::<usize>(),
                fast.distance_evaluations
            );
            if k > 1 {
                assert!(
                    2 * fast.distance_evaluations < slow.distance_evaluations,
                    "k = {k}: pruning saved too little ({} of {})",
                    fast.distance_evaluations,
                    slow.distance_evaluations
                );
            }
        }
    }
}

#[test]
fn furthest_apart_seeds_with_k_equal_n() {
    // k = n: every point is its own cluster and the inertia is exactly 0.
    let pts = [0.0, 0.0, 5.0, 1.0, -3.0, 2.0, 4.0, 4.0];
    let c = kmeans(&pts, 2, 4, &KMeansConfig::default()).unwrap();
    let mut l = c.labels.clone();
    l.sort_unstable();
    assert_eq!(l, vec![0, 1, 2, 3]);
    assert_eq!(c.inertia, 0.0);
    assert!(c.converged);
    // The first seed (cluster 0) is the point furthest from the mean (1.5, 1.75): (-3, 2).
    assert_eq!(c.labels[2], 0);
}

#[test]
fn weights_move_the_centroid() {
    // One cluster: the centroid is the weighted mean; inertia uses the weights.
    let pts = [0.0, 4.0];
    let c = kmeans_weighted(&pts, 1, 1, &[3.0, 1.0], &KMeansConfig::default()).unwrap();
    assert_eq!(c.centroids, vec![1.0]);
    assert_eq!(c.inertia, 3.0 * 1.0 + 1.0 * 9.0);
}

#[test]
fn max_iter_is_reported() {
    let centres = [[0.0, 0.0, 0.0], [3.0, 0.0, 0.0], [0.0, 3.0, 1.0]];
    let (pts, _) = blobs(&centres, 300, 2.0, 5);
    let full = kmeans(&pts, 3, 5, &KMeansConfig::default()).unwrap();
    assert!(full.iterations > 2, "the case must need several passes");
    let mut cfg = KMeansConfig::default();
    cfg.max_iter = 1;
    let one = kmeans(&pts, 3, 5, &cfg).unwrap();
    assert_eq!(one.iterations, 1);
    assert!(!one.converged);
}

#[test]
fn input_errors_are_reported() {
    let cfg = KMeansConfig::default();
    let pts = [0.0, 1.0, 2.0, 3.0];
    assert_eq!(
        kmeans(&pts, 2, 0, &cfg).unwrap_err(),
        SegmentError::InvalidK { k: 0, n_points: 2 }
    );
    assert_eq!(
        kmeans(&pts, 2, 3, &cfg).unwrap_err(),
        SegmentError::InvalidK { k: 3, n_points: 2 }
    );
    assert_eq!(
        kmeans(&pts, 3, 1, &cfg).unwrap_err(),
        SegmentError::RaggedPoints { len: 4, d: 3 }
    );
    assert_eq!(
        kmeans(&pts, 0, 1, &cfg).unwrap_err(),
        SegmentError::ZeroDimension
    );
    assert_eq!(
        kmeans(&[0.0, f64::NAN], 1, 1, &cfg).unwrap_err(),
        SegmentError::NonFinite {
            what: "points",
            index: 1
        }
    );
    assert!(matches!(
        kmeans_weighted(&pts, 2, 1, &[1.0, 0.0], &cfg).unwrap_err(),
        SegmentError::InvalidWeight { index: 1, .. }
    ));
    assert!(matches!(
        kmeans_weighted(&pts, 2, 1, &[1.0], &cfg).unwrap_err(),
        SegmentError::LengthMismatch { .. }
    ));
    assert_eq!(
        kmeans(&[1.0, 1.0, 1.0, 2.0], 1, 3, &cfg).unwrap_err(),
        SegmentError::TooFewDistinctPoints { k: 3, distinct: 2 }
    );
}

#[test]
fn kmeans_from_converged_centres_stops_at_once_with_the_same_clusters() {
    // Three blobs on a line; k-means converges, then restarting from its centres changes
    // nothing.
    let points: Vec<f64> = (0..30)
        .map(|i| f64::from(i % 10) * 0.1 + f64::from(i / 10) * 5.0)
        .collect();
    let first = imseg_segment::kmeans::kmeans(&points, 1, 3, &KMeansConfig::default()).unwrap();
    assert!(first.converged);
    let again =
        imseg_segment::kmeans::kmeans_from(&points, 1, &first.centroids, &KMeansConfig::default())
            .unwrap();
    assert!(again.converged);
    // One pass assigns, the next finds nothing to change.
    assert_eq!(again.iterations, 2);
    assert_eq!(again.labels, first.labels);
    assert_eq!(again.centroids, first.centroids);
    // Bad seeds are refused, not trusted.
    assert!(
        imseg_segment::kmeans::kmeans_from(&points, 1, &[0.0, f64::NAN], &KMeansConfig::default())
            .is_err()
    );
    assert!(
        imseg_segment::kmeans::kmeans_from(&points, 2, &[0.0, 1.0, 2.0], &KMeansConfig::default())
            .is_err()
    );
}
