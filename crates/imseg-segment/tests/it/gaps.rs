//! Gap ranking on synthetic bands with known structure: planted gaps, linear growth, growing
//! spacing, several zero eigenvalues, the sphere's exact spectrum.

use imseg_segment::SegmentError;
use imseg_segment::gaps::{GapRule, count_zero_eigenvalues, rank_gaps};

const RULES: [GapRule; 4] = [
    GapRule::Absolute,
    GapRule::Relative,
    GapRule::Weyl { exponent: 0.75 },
    GapRule::LocalSpacing { half_width: 3 },
];

const LOCAL: GapRule = GapRule::LocalSpacing { half_width: 3 };

/// λ_0 = 0, λ_j = j (unit spacing), then everything from index `at` on shifted up by `jump`.
fn planted(len: usize, at: usize, jump: f64) -> Vec<f64> {
    (0..len)
        .map(|j| j as f64 + if j >= at { jump } else { 0.0 })
        .collect()
}

#[test]
fn every_rule_finds_a_planted_gap() {
    let band = planted(40, 6, 10.0);
    for rule in RULES {
        let c = rank_gaps(&band, rule, (2, 20)).unwrap();
        assert_eq!(c[0].k, 6, "{rule:?}");
        assert_eq!(c[0].gap, 11.0);
    }
}

#[test]
fn all_candidates_in_range_are_reported_best_first() {
    let band = planted(40, 6, 10.0);
    for rule in RULES {
        let c = rank_gaps(&band, rule, (2, 20)).unwrap();
        let mut ks: Vec<usize> = c.iter().map(|c| c.k).collect();
        ks.sort_unstable();
        assert_eq!(ks, (2..=20).collect::<Vec<_>>());
        assert!(c.windows(2).all(|w| w[0].score >= w[1].score));
    }
    // The range is clipped to the band: k <= B - 1.
    let c = rank_gaps(&band, GapRule::Absolute, (30, 100)).unwrap();
    assert_eq!(c.len(), 10);
    assert!(c.iter().all(|c| (30..=39).contains(&c.k)));
}

#[test]
fn linear_growth_has_no_preferred_gap() {
    // λ_k = k: every gap is 1. Absolute and LocalSpacing score all alike (ties go to the
    // smaller k); Relative shows its 1/k bias exactly, Weyl its k^(exponent − 1).
    let band: Vec<f64> = (0..40).map(|j| j as f64).collect();
    let abs = rank_gaps(&band, GapRule::Absolute, (2, 20)).unwrap();
    assert!(abs.iter().all(|c| c.score == 1.0));
    assert_eq!(abs[0].k, 2);
    let local = rank_gaps(&band, LOCAL, (2, 20)).unwrap();
    assert!(local.iter().all(|c| (c.score - 1.0).abs() < 1e-12));
    let rel = rank_gaps(&band, GapRule::Relative, (2, 20)).unwrap();
    for c in &rel {
        assert!((c.score - 1.0 / c.k as f64).abs() < 1e-15);
    }
    assert_eq!(
        rel.iter().map(|c| c.k).collect::<Vec<_>>(),
        (2..=20).collect::<Vec<_>>()
    );
    // Weyl with exponent 1 is the gap in units of the mean spacing below k: exactly 1 here;
    // with 0.75 it keeps a k^(-1/4) preference for fewer segments.
    let flat = rank_gaps(&band, GapRule::Weyl { exponent: 1.0 }, (2, 20)).unwrap();
    assert!(flat.iter().all(|c| (c.score - 1.0).abs() < 1e-12));
    let weyl = rank_gaps(&band, GapRule::default(), (2, 20)).unwrap();
    for c in &weyl {
        assert!((c.score - (c.k as f64).powf(-0.25)).abs() < 1e-12);
    }
}

#[test]
fn local_spacing_resists_growing_spacing() {
    // λ_k = k + 0.05 k² (spacing 1.05 … 4.85 grows with k) with a gap of 3 planted at k = 5.
    // The planted gap (4.45) is smaller than the top spacing, so the paper's absolute rule
    // picks the end of the band; the local and Weyl rules find the plant.
    let band: Vec<f64> = (0..40)
        .map(|j| {
            let j = j as f64;
            j + 0.05 * j * j + if j >= 5.0 { 3.0 } else { 0.0 }
        })
        .collect();
    let abs = rank_gaps(&band, GapRule::Absolute, (2, 39)).unwrap();
    assert_eq!(abs[0].k, 39);
    let local = rank_gaps(&band, LOCAL, (2, 39)).unwrap();
    assert_eq!(local[0].k, 5);
    assert!(
        local[0].score > 2.5 && local[1].score < 1.5,
        "{:?}",
        &local[..2]
    );
    assert_eq!(
        rank_gaps(&band, GapRule::default(), (2, 39)).unwrap()[0].k,
        5
    );
}

#[test]
fn several_zero_eigenvalues_bound_k_from_below() {
    // Three components: three zeros (with round-off), then a planted gap at k = 6.
    let mut band = vec![1e-15, -3e-16, 2e-15];
    band.extend((1..=37).map(|j| j as f64 + if j >= 4 { 10.0 } else { 0.0 }));
    assert_eq!(count_zero_eigenvalues(&band), 3);
    for rule in RULES {
        let c = rank_gaps(&band, rule, (1, 20)).unwrap();
        assert!(c.iter().all(|c| c.k >= 3), "{rule:?}");
        assert_eq!(c.len(), 18);
        if rule == GapRule::Relative {
            // (λ_c − 0) / λ_c = 1 is the largest possible relative gap: the relative rule
            // always ranks k = c first, which is why the peer starts it at k = 3.
            assert_eq!((c[0].k, c[0].score), (3, 1.0));
            assert_eq!(c[1].k, 6);
        } else {
            assert_eq!(c[0].k, 6, "{rule:?}");
        }
        // The k = c candidate measures the first non-zero eigenvalue against exact zero.
        let first = c.iter().find(|c| c.k == 3).unwrap();
        assert_eq!(first.gap, 1.0);
    }
}

#[test]
fn sphere_multiplets_are_found() {
    // The unit sphere: l(l+1) with multiplicity 2l+1, l = 0..5 (36 values). The gaps after each
    // complete multiplet are at k = 1, 4, 9, 16, 25; inside a multiplet the gap is 0.
    let mut band = Vec::new();
    for l in 0..6u32 {
        for _ in 0..2 * l + 1 {
            band.push((l * (l + 1)) as f64);
        }
    }
    for rule in RULES {
        let c = rank_gaps(&band, rule, (2, 35)).unwrap();
        let mut top: Vec<usize> = c[..4].iter().map(|c| c.k).collect();
        top.sort_unstable();
        assert_eq!(top, vec![4, 9, 16, 25], "{rule:?}");
        assert!(c[4..].iter().all(|c| c.score == 0.0));
    }
}

#[test]
fn scale_free_rules_ignore_the_mesh_size() {
    // Scaling the mesh by s scales eigenvalues by 1/s²; the ranking must not change.
    let band = planted(40, 9, 2.5);
    let scaled: Vec<f64> = band.iter().map(|x| x * 0.037).collect();
    for rule in RULES {
        let a: Vec<usize> = rank_gaps(&band, rule, (2, 20))
            .unwrap()
            .iter()
            .map(|c| c.k)
            .collect();
        let b: Vec<usize> = rank_gaps(&scaled, rule, (2, 20))
            .unwrap()
            .iter()
            .map(|c| c.k)
            .collect();
        assert_eq!(a[0], b[0], "{rule:?}");
    }
}

#[test]
fn bad_bands_are_rejected() {
    assert_eq!(
        rank_gaps(&[], GapRule::default(), (2, 20)).unwrap_err(),
        SegmentError::Empty { what: "band" }
    );
    assert_eq!(
        rank_gaps(&[0.0, f64::NAN], GapRule::default(), (1, 20)).unwrap_err(),
        SegmentError::NonFinite {
            what: "band",
            index: 1
        }
    );
    assert!(matches!(
        rank_gaps(&[0.0, 2.0, 1.0], GapRule::default(), (1, 20)).unwrap_err(),
        SegmentError::UnsortedBand { index: 2, .. }
    ));
    // An empty clipped range is not an error.
    assert!(
        rank_gaps(&[0.0, 1.0], GapRule::default(), (5, 20))
            .unwrap()
            .is_empty()
    );
}
