//! Which gap rule picks a human-like number of segments? For every PSB dev mesh, computes the
//! band on the default 2000-vertex proxy and compares each rule's best candidate in [2, 20]
//! with the segment counts of the human segmentations (their range and median).
//!
//! Run: `cargo run --release -p imseg-segment --example gap_study -- [PSB_DIR] [--full]`
//! (default `../shared/data/psb_dev`; `--full` computes the bands at full resolution instead of
//! on the proxy the pipeline uses).

#![allow(clippy::print_stdout)]

use std::path::{Path, PathBuf};

use imseg_halfedge::{CleanConfig, clean, io};
use imseg_segment::gaps::{GapRule, rank_gaps};
use imseg_segment::{BandConfig, compute_band};

fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let full = args.iter().any(|a| a == "--full");
    let dir = args
        .iter()
        .find(|a| *a != "--full")
        .map_or_else(|| PathBuf::from("../shared/data/psb_dev"), PathBuf::from);
    let mut band_config = BandConfig::default();
    band_config.force_full = full;
    let Ok(entries) = std::fs::read_dir(dir.join("off")) else {
        eprintln!("no PSB folder at {}: nothing to study", dir.display());
        return;
    };
    let mut ids: Vec<u32> = entries
        .filter_map(|e| e.ok()?.path().file_stem()?.to_str()?.parse().ok())
        .collect();
    ids.sort_unstable();
    let rules: [(&str, GapRule, (usize, usize)); 5] = [
        ("absolute", GapRule::Absolute, (2, 20)),
        ("relative k>=3", GapRule::Relative, (3, 20)),
        ("weyl 0.75 (default)", GapRule::default(), (2, 20)),
        ("weyl 1.0", GapRule::Weyl { exponent: 1.0 }, (2, 20)),
        (
            "local w=3",
            GapRule::LocalSpacing { half_width: 3 },
            (2, 20),
        ),
    ];
    let mut in_range = vec![0usize; rules.len()];
    let mut abs_err = vec![0.0f64; rules.len()];
    println!(
        "id\thuman(min-median-max)\t{}",
        rules.map(|r| r.0).join("\t")
    );
    for id in &ids {
        let Some((lo, median, hi)) = human_counts(&dir, *id) else {
            continue;
        };
        let soup = io::read_path(&dir.join(format!("off/{id}.off"))).expect("PSB mesh reads");
        let cleaned = clean(&soup, &CleanConfig::default()).expect("PSB mesh is clean");
        let band = compute_band(&cleaned.mesh, &band_config).expect("band converges");
        let mut row = format!("{id}\t{lo}-{median}-{hi}");
        for (r, (_, rule, range)) in rules.iter().enumerate() {
            let k = rank_gaps(band.eigenvalues(), *rule, *range).expect("valid band")[0].k;
            if (lo..=hi).contains(&k) {
                in_range[r] += 1;
            }
            abs_err[r] += (k as f64 - median as f64).abs();
            row.push_str(&format!("\t{k}"));
        }
        println!("{row}");
    }
    println!("\nrule\tk within the human range\tmean |k - human median|");
    for (r, (name, _, _)) in rules.iter().enumerate() {
        println!(
            "{name}\t{}/{}\t{:.2}",
            in_range[r],
            ids.len(),
            abs_err[r] / ids.len() as f64
        );
    }
}

/// (min, median, max) segment counts over the human segmentations of model `id`.
fn human_counts(dir: &Path, id: u32) -> Option<(usize, usize, usize)> {
    let mut counts: Vec<usize> = std::fs::read_dir(dir.join(format!("seg/{id}")))
        .ok()?
        .filter_map(|e| {
            let labels = io::read_seg_path(&e.ok()?.path()).ok()?;
            let mut l = labels;
            l.sort_unstable();
            l.dedup();
            Some(l.len())
        })
        .collect();
    counts.sort_unstable();
    Some((*counts.first()?, counts[counts.len() / 2], *counts.last()?))
}
