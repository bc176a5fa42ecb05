//! PSB metrics and optimal label matching: hand-computed cases on a 4-face strip, identities
//! (zero for identical segmentations, symmetry, LCE ≤ GCE), random labels, and invariants on a
//! real PSB mesh when `../shared/data` is present.

use imseg_eval::EvalError;
use imseg_eval::matching::{best_matching, best_matching_agreement, max_weight_assignment};
use imseg_eval::metrics::{
    CutAverage, MetricWeighting, Metrics, MetricsConfig, average_radius, evaluate,
    evaluate_each_with, evaluate_many, evaluate_with, mean_of,
};

/// Two squares side by side, x in {0, 1, x2}, y in {0, 1}, z = 0; four triangles:
/// f0 = (0,1,4), f1 = (0,4,3) in the left square, f2 = (1,2,5), f3 = (1,5,4) in the right one.
fn strip(x2: f64) -> (Vec<[f64; 3]>, Vec<[u32; 3]>) {
    let p = vec![
        [0.0, 0.0, 0.0],
        [1.0, 0.0, 0.0],
        [x2, 0.0, 0.0],
        [0.0, 1.0, 0.0],
        [1.0, 1.0, 0.0],
        [x2, 1.0, 0.0],
    ];
    (p, vec![[0, 1, 4], [0, 4, 3], [1, 2, 5], [1, 5, 4]])
}

fn close(a: f64, b: f64) {
    // Hand values are small rationals; the code sums a handful of terms.
    imseg_testkit::assert_close(a, b, 1e-12, 0.0, "metric");
}

fn all_zero(m: &Metrics) {
    // Every metric but the Cut Discrepancy (the last of the table's order).
    for &v in &imseg_eval::table::metric_values(m)[..6] {
        assert_eq!(v, 0.0, "{m:?}");
    }
}

#[test]
fn identical_segmentations_score_zero() {
    let (p, t) = strip(2.0);
    let m = evaluate(&p, &t, &[0, 0, 1, 1], &[0, 0, 1, 1]).unwrap();
    all_zero(&m);
    assert_eq!(m.cut_discrepancy, Some(0.0));
    // Only equality of labels matters, not their numbers.
    let m = evaluate(&p, &t, &[4, 4, 9, 9], &[1, 1, 0, 0]).unwrap();
    all_zero(&m);
    assert_eq!(m.cut_discrepancy, Some(0.0));
}

#[test]
fn one_segment_against_two_parts() {
    // pred: one segment; truth: left square | right square. Unit-area strip (x2 = 2).
    let (p, t) = strip(2.0);
    let m = evaluate(&p, &t, &[0; 4], &[0, 0, 1, 1]).unwrap();
    // 1 − RI: of the 6 face pairs, the 4 across the truth's cut disagree.
    close(m.rand_index_error, 4.0 / 6.0);
    // Rm = 0: each true part lies inside the single predicted segment; Rf = 1 − 1/2.
    close(m.hamming_rm, 0.0);
    close(m.hamming_rf, 0.5);
    close(m.hamming, 0.25);
    // The truth refines the prediction: no consistency error.
    close(m.gce, 0.0);
    close(m.lce, 0.0);
    // No predicted cut: Cut Discrepancy is undefined, as in segEval.
    assert_eq!(m.cut_discrepancy, None);
}

#[test]
fn benchmark_weighting_uses_area_for_hamming_only() {
    // Right square twice as wide: f0, f1 have area 1/2, f2, f3 area 1 (total 3).
    let (p, t) = strip(3.0);
    let m = evaluate(&p, &t, &[0; 4], &[0, 0, 1, 1]).unwrap();
    close(m.rand_index_error, 4.0 / 6.0); // face count
    close(m.hamming_rf, (3.0 - 2.0) / 3.0); // area: the best true part covers 2 of 3
    let mut cfg = MetricsConfig::default();
    cfg.weighting = MetricWeighting::Area;
    let a = evaluate_with(&p, &t, &[0; 4], &[0, 0, 1, 1], &cfg).unwrap();
    // Pairs of distinct faces weighted by area products: disagreeing pairs weigh
    // 4 · (1/2 · 1) = 2 out of (3² − Σ a²) / 2 = (9 − 2.5) / 2.
    close(a.rand_index_error, 2.0 / 3.25);
    close(a.hamming_rf, 1.0 / 3.0);
    cfg.weighting = MetricWeighting::FaceCount;
    let c = evaluate_with(&p, &t, &[0; 4], &[0, 0, 1, 1], &cfg).unwrap();
    close(c.hamming_rf, 0.5);
}

#[test]
fn hand_computed_partial_overlap() {
    // pred = [0, 1, 1, 1], truth = [0, 0, 1, 1] on the unit strip (all faces area 1/2).
    let (p, t) = strip(2.0);
    let m = evaluate(&p, &t, &[0, 1, 1, 1], &[0, 0, 1, 1]).unwrap();
    // Pairs: (0,1), (1,2), (1,3) disagree, 3 of 6.
    close(m.rand_index_error, 0.5);
    // Contingency cells (pred, truth): (0,0) = 1, (1,0) = 1, (1,1) = 2 faces.
    // Rm = 1 − (max col 0 = 1, max col 1 = 2) / 4; Rf = 1 − (1 + 2) / 4.
    close(m.hamming_rm, 0.25);
    close(m.hamming_rf, 0.25);
    // E12 per cell: 0, 2/3, 1/3 → Σ = 1·0 + 1·2/3 + 2·1/3 = 4/3; E21: 1/2, 1/2, 0 → Σ = 1.
    close(m.gce, 1.0 / 4.0);
    // Σ min = 1·0 + 1·1/2 + 2·0 = 1/2.
    close(m.lce, 1.0 / 8.0);
    // Cuts: pred {0, 1, 4} (edges 0-4 and 1-4), truth {1, 4} (edge 1-4). Directed distances:
    // vertex 0 is 1 from vertex 1, every other cut vertex is on the other cut.
    // avgRadius: face centroids (2/3,1/3), (1/3,2/3), (5/3,1/3), (4/3,2/3) around (1, 1/2):
    // distances √5/6, √17/6, √17/6, √5/6.
    let avg = (5f64.sqrt() + 17f64.sqrt()) / 12.0;
    close(average_radius(&p, &t).unwrap(), avg);
    close(m.cut_discrepancy.unwrap(), (1.0 / 5.0) / avg); // pooled: (1 + 0·4) / 5
    let mut cfg = MetricsConfig::default();
    cfg.cut_average = CutAverage::MeanOfDirections;
    let d = evaluate_with(&p, &t, &[0, 1, 1, 1], &[0, 0, 1, 1], &cfg).unwrap();
    close(d.cut_discrepancy.unwrap(), 0.5 * (1.0 / 3.0 + 0.0) / avg);
}

/// An `n × n` grid of unit squares (2 n² triangles) in the z = 0 plane.
fn grid(n: u32) -> (Vec<[f64; 3]>, Vec<[u32; 3]>) {
    let v = |x: u32, y: u32| y * (n + 1) + x;
    let mut p = Vec::new();
    for y in 0..=n {
        for x in 0..=n {
            p.push([x as f64, y as f64, 0.0]);
        }
    }
    let mut t = Vec::new();
    for y in 0..n {
        for x in 0..n {
            t.push([v(x, y), v(x + 1, y), v(x + 1, y + 1)]);
            t.push([v(x, y), v(x + 1, y + 1), v(x, y + 1)]);
        }
    }
    (p, t)
}

/// Quadrant labels on the grid, with the vertical cut at column `cx`.
fn quadrants(n: u32, cx: u32) -> Vec<u32> {
    let mut l = Vec::new();
    for y in 0..n {
        for x in 0..n {
            let q = u32::from(x >= cx) + 2 * u32::from(y >= n / 2);
            l.push(q);
            l.push(q);
        }
    }
    l
}

#[test]
fn random_labels_score_badly_and_metrics_are_symmetric() {
    let n = 20;
    let (p, t) = grid(n);
    let truth = quadrants(n, n / 2);
    let shifted = quadrants(n, n / 2 + 1);
    let mut s = 0x1234_5678_9abc_def1u64;
    let random: Vec<u32> = (0..t.len())
        .map(|_| {
            s ^= s << 13;
            s ^= s >> 7;
            s ^= s << 17;
            (s % 4) as u32
        })
        .collect();
    let near = evaluate(&p, &t, &shifted, &truth).unwrap();
    let rand = evaluate(&p, &t, &random, &truth).unwrap();
    // Independent uniform labels agree on "same segment" with probability 1/16 + 9/16.
    assert!((rand.rand_index_error - 0.375).abs() < 0.02, "{rand:?}");
    assert!(
        rand.hamming > 0.6 && rand.gce > 0.6 && rand.lce > 0.6,
        "{rand:?}"
    );
    for (a, b) in [
        (near.rand_index_error, rand.rand_index_error),
        (near.hamming, rand.hamming),
        (near.gce, rand.gce),
        (near.lce, rand.lce),
        (near.cut_discrepancy.unwrap(), rand.cut_discrepancy.unwrap()),
    ] {
        assert!(
            a < b / 3.0,
            "a one-column shift ({a}) must be far better than noise ({b})"
        );
    }
    for m in [&near, &rand] {
        assert!(m.lce <= m.gce);
    }
    // Swapping the roles swaps Rm and Rf and leaves everything else unchanged.
    let back = evaluate(&p, &t, &truth, &random).unwrap();
    close(back.rand_index_error, rand.rand_index_error);
    close(back.hamming_rm, rand.hamming_rf);
    close(back.hamming_rf, rand.hamming_rm);
    close(back.gce, rand.gce);
    close(back.lce, rand.lce);
    close(back.cut_discrepancy.unwrap(), rand.cut_discrepancy.unwrap());
}

#[test]
fn many_truths_are_averaged() {
    let (p, t) = strip(2.0);
    let pred = [0, 1, 1, 1];
    let truths = vec![vec![0, 0, 1, 1], vec![0; 4]];
    let a = evaluate(&p, &t, &pred, &truths[0]).unwrap();
    let b = evaluate(&p, &t, &pred, &truths[1]).unwrap();
    let m = evaluate_many(&p, &t, &pred, &truths).unwrap();
    close(
        m.rand_index_error,
        0.5 * (a.rand_index_error + b.rand_index_error),
    );
    close(m.hamming_rm, 0.5 * (a.hamming_rm + b.hamming_rm));
    close(m.gce, 0.5 * (a.gce + b.gce));
    // The one-segment truth has no cut: CD averages over the truth where it is defined.
    assert_eq!(b.cut_discrepancy, None);
    assert_eq!(m.cut_discrepancy, a.cut_discrepancy);
    assert!(matches!(
        evaluate_many(&p, &t, &pred, &[]).unwrap_err(),
        EvalError::Empty {
            what: "ground truths"
        }
    ));
    // One preparation for all truths gives each truth's metrics exactly, and their mean.
    let each = evaluate_each_with(&p, &t, &pred, &truths, &MetricsConfig::default()).unwrap();
    assert_eq!(each, [a, b]);
    assert_eq!(mean_of(&each), m);
}

#[test]
fn metric_input_errors() {
    let (p, t) = strip(2.0);
    assert!(matches!(
        evaluate(&p, &t, &[0; 3], &[0; 4]).unwrap_err(),
        EvalError::LengthMismatch {
            expected: 4,
            actual: 3,
            ..
        }
    ));
    assert!(matches!(
        evaluate(&p, &[[0, 1, 9]], &[0], &[0]).unwrap_err(),
        EvalError::VertexOutOfRange {
            face: 0,
            vertex: 9,
            ..
        }
    ));
    let flat = vec![[0.0; 3]; 3];
    assert!(matches!(
        evaluate(&flat, &[[0, 1, 2]], &[0], &[0]).unwrap_err(),
        EvalError::ZeroArea
    ));
}

// ----------------------------------------------------------------------------- matching

#[test]
fn permuted_labels_agree_fully() {
    let a = [0, 0, 1, 2, 2, 2, 3];
    let b = [7, 7, 5, 1, 1, 1, 0];
    let m = best_matching(&a, &b, None).unwrap();
    assert_eq!(m.agreement, 1.0);
    assert_eq!(m.pairs, vec![(0, 7), (1, 5), (2, 1), (3, 0)]);
    assert_eq!(m.map(2), Some(1));
    assert_eq!(m.map(9), None);
}

#[test]
fn hand_computed_matchings() {
    // Rows a0 = {5: 2}, a1 = {5: 1, 6: 1}, a2 = {6: 1}: best is a0→5 plus one of a1/a2 → 6.
    let a = [0, 0, 1, 1, 2];
    let b = [5, 5, 5, 6, 6];
    assert_eq!(best_matching_agreement(&a, &b, None).unwrap(), 3.0 / 5.0);
    // A heavy last element makes a2→6 the only optimum; a1 is left without overlap.
    let w = [1.0, 1.0, 1.0, 1.0, 5.0];
    let m = best_matching(&a, &b, Some(&w)).unwrap();
    assert_eq!(m.pairs, vec![(0, 5), (2, 6)]);
    assert_eq!((m.matched_weight, m.total_weight), (7.0, 9.0));
    assert_eq!(m.map(1), None);
    // Greedy (largest cell first) would take a1→5 here and lose: rows a0 = {5: 2, 6: 2},
    // a1 = {5: 3}; the optimum is a0→6, a1→5 = 5 of 7.
    let a = [0, 0, 0, 0, 1, 1, 1];
    let b = [5, 5, 6, 6, 5, 5, 5];
    assert_eq!(best_matching_agreement(&a, &b, None).unwrap(), 5.0 / 7.0);
    // Rectangular: one label against three.
    assert_eq!(
        best_matching_agreement(&[0, 0, 0, 0], &[1, 2, 2, 3], None).unwrap(),
        0.5
    );
}

#[test]
fn assignment_of_a_rectangular_matrix() {
    // 2 rows x 3 columns: the best is row 0 → col 2 (9), row 1 → col 1 (8), total 17; row 1
    // alone would prefer col 2 (9), which leaves row 0 at most 2 (total 11).
    let w = [1.0, 2.0, 9.0, 7.0, 8.0, 9.0];
    assert_eq!(max_weight_assignment(&w, 2, 3), vec![Some(2), Some(1)]);
    // 3 rows x 1 column: only the best row gets it.
    assert_eq!(
        max_weight_assignment(&[1.0, 4.0, 2.0], 3, 1),
        vec![None, Some(0), None]
    );
}

#[test]
fn matching_input_errors() {
    assert!(matches!(
        best_matching(&[0, 1], &[0], None).unwrap_err(),
        EvalError::LengthMismatch { .. }
    ));
    assert!(matches!(
        best_matching(&[0, 1], &[0, 1], Some(&[1.0, -1.0])).unwrap_err(),
        EvalError::InvalidWeight { index: 1, .. }
    ));
    assert!(matches!(
        best_matching(&[], &[], None).unwrap_err(),
        EvalError::Empty { what: "labels" }
    ));
}

// ----------------------------------------------------------------------------- real data

fn read_off(path: &std::path::Path) -> (Vec<[f64; 3]>, Vec<[u32; 3]>) {
    let text = std::fs::read_to_string(path).unwrap();
    let mut it = text.split_whitespace();
    assert_eq!(it.next(), Some("OFF"));
    let mut num = || it.next().unwrap();
    let (nv, nf): (usize, usize) = (num().parse().unwrap(), num().parse().unwrap());
    num(); // edge count
    let p = (0..nv)
        .map(|_| [0; 3].map(|_| num().parse::<f64>().unwrap()))
        .collect();
    let t = (0..nf)
        .map(|_| {
            assert_eq!(num(), "3");
            [0; 3].map(|_| num().parse::<u32>().unwrap())
        })
        .collect();
    (p, t)
}

fn read_seg(path: &std::path::Path) -> Vec<u32> {
    std::fs::read_to_string(path)
        .unwrap()
        .split_whitespace()
        .map(|x| x.parse().unwrap())
        .collect()
}

#[test]
#[ignore = "needs ../shared/data (run with --include-ignored)"]
fn psb_human_segmentations_obey_the_identities() {
    let data = std::path::Path::new(concat!(env!("CARGO_MANIFEST_DIR"), "/../../../shared/data"));
    let dir = data.join("psb_dev");
    if !dir.exists() {
        eprintln!("skipping: {} not found", dir.display());
        return;
    }
    let (p, t) = read_off(&dir.join("off/182.off"));
    let mut segs: Vec<_> = std::fs::read_dir(dir.join("seg/182"))
        .unwrap()
        .map(|e| e.unwrap().path())
        .collect();
    segs.sort();
    let truths: Vec<Vec<u32>> = segs.iter().map(|s| read_seg(s)).collect();
    assert!(truths.len() >= 2);
    let (a, b) = (&truths[0], &truths[1]);
    all_zero(&evaluate(&p, &t, a, a).unwrap());
    let ab = evaluate(&p, &t, a, b).unwrap();
    let ba = evaluate(&p, &t, b, a).unwrap();
    close(ab.rand_index_error, ba.rand_index_error);
    close(ab.hamming_rm, ba.hamming_rf);
    close(ab.gce, ba.gce);
    assert!(ab.lce <= ab.gce);
    // One segment against a truth: 1 − RI = 1 − Σ_j C(b_j, 2) / C(n, 2), counted directly.
    let n = t.len() as f64;
    let k = *a.iter().max().unwrap() as usize + 1;
    let mut sizes = vec![0f64; k];
    for &l in a {
        sizes[l as usize] += 1.0;
    }
    let same: f64 = sizes.iter().map(|s| s * (s - 1.0) / 2.0).sum();
    let one = evaluate(&p, &t, &vec![0; t.len()], a).unwrap();
    assert!((one.rand_index_error - (1.0 - same / (n * (n - 1.0) / 2.0))).abs() < 1e-12);
    assert_eq!((one.gce, one.lce, one.hamming_rm), (0.0, 0.0, 0.0));
    // People agree with each other far better than chance (the paper's human 1 − RI is 0.103
    // on average; a single segment scores `one`).
    let human = evaluate_many(&p, &t, a, &truths[1..]).unwrap();
    assert!(
        human.rand_index_error < 0.5 * one.rand_index_error,
        "{human:?} vs {one:?}"
    );
    eprintln!("psb 182: human vs the other humans {human:?}; one segment {one:?}");
}

#[test]
#[ignore = "needs ../shared/data (run with --include-ignored)"]
fn psb_dev_humans_against_each_other_match_the_benchmark_figures() {
    // Each human segmentation scored against the model's others, mean per model, then over
    // the 38 dev models: the benchmark's definitions give 1 − RI 0.092, GCE 0.069, LCE 0.045.
    let data = std::path::Path::new(concat!(env!("CARGO_MANIFEST_DIR"), "/../../../shared/data"));
    let dir = data.join("psb_dev");
    if !dir.exists() {
        eprintln!("skipping: {} not found", dir.display());
        return;
    }
    let mut models: Vec<_> = std::fs::read_dir(dir.join("off"))
        .unwrap()
        .map(|e| e.unwrap().path())
        .collect();
    models.sort();
    let per_model: Vec<[f64; 3]> = models
        .iter()
        .map(|off| {
            let (p, t) = read_off(off);
            let id = off.file_stem().unwrap().to_str().unwrap().to_string();
            let mut segs: Vec<_> = std::fs::read_dir(dir.join("seg").join(&id))
                .unwrap()
                .map(|e| e.unwrap().path())
                .collect();
            segs.sort();
            let truths: Vec<Vec<u32>> = segs.iter().map(|s| read_seg(s)).collect();
            let mut sum = [0.0; 3];
            for i in 0..truths.len() {
                let others: Vec<Vec<u32>> = (0..truths.len())
                    .filter(|&j| j != i)
                    .map(|j| truths[j].clone())
                    .collect();
                let m = evaluate_many(&p, &t, &truths[i], &others).unwrap();
                sum[0] += m.rand_index_error;
                sum[1] += m.gce;
                sum[2] += m.lce;
            }
            sum.map(|x| x / truths.len() as f64)
        })
        .collect();
    assert_eq!(per_model.len(), 38);
    let mean = |i: usize| per_model.iter().map(|m| m[i]).sum::<f64>() / per_model.len() as f64;
    let (ri, gce, lce) = (mean(0), mean(1), mean(2));
    eprintln!("humans on the dev models: 1 − RI {ri:.4}, GCE {gce:.4}, LCE {lce:.4}");
    assert!((ri - 0.092).abs() < 0.0015, "1 − RI {ri}");
    assert!((gce - 0.069).abs() < 0.0015, "GCE {gce}");
    assert!((lce - 0.045).abs() < 0.0015, "LCE {lce}");
}
