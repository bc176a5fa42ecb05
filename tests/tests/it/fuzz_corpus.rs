//! Replays every file of `fuzz/corpus/<target>/` through the fuzz targets' own entry functions
//! (`fuzz/src/lib.rs`, included here), on stable Rust and without cargo-fuzz: a short CI run of
//! what the fuzzing campaign checked (no panic, valid soups, exact round trips, `clean()`
//! output that builds and validates, complete index maps). A failing file is named.

use crate::fuzz_entries;

use std::panic::{AssertUnwindSafe, catch_unwind};
use std::path::{Path, PathBuf};

const TARGETS: [&str; 5] = [
    "read_obj",
    "read_off",
    "read_ply",
    "read_seg",
    "clean_and_build",
];

fn corpus_dir(target: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../fuzz/corpus")
        .join(target)
}

/// Runs every corpus file of `target`; returns the number of files and the failures.
fn replay(target: &str) -> (usize, Vec<String>) {
    let entry = fuzz_entries::entry(target).expect("a known target");
    let dir = corpus_dir(target);
    let mut files: Vec<PathBuf> = std::fs::read_dir(&dir)
        .unwrap_or_else(|e| panic!("cannot list {}: {e}", dir.display()))
        .map(|e| e.expect("readable folder entry").path())
        .filter(|p| p.is_file())
        .collect();
    files.sort();
    let mut failures = Vec::new();
    for file in &files {
        let data = std::fs::read(file).expect("readable corpus file");
        if let Err(panic) = catch_unwind(AssertUnwindSafe(|| entry(&data))) {
            let message = panic
                .downcast_ref::<String>()
                .cloned()
                .or_else(|| panic.downcast_ref::<&str>().map(|s| (*s).to_string()))
                .unwrap_or_default();
            failures.push(format!("{}: {message}", file.display()));
        }
    }
    (files.len(), failures)
}

#[test]
fn every_target_has_a_small_seed_corpus() {
    for target in TARGETS {
        let dir = corpus_dir(target);
        let sizes: Vec<u64> = std::fs::read_dir(&dir)
            .unwrap_or_else(|e| panic!("cannot list {}: {e}", dir.display()))
            .map(|e| e.expect("entry").metadata().expect("metadata").len())
            .collect();
        assert!(
            (3..=50).contains(&sizes.len()),
            "{target}: {} files",
            sizes.len()
        );
        let total: u64 = sizes.iter().sum();
        assert!(total <= 16 * 1024, "{target}: corpus of {total} bytes");
    }
    assert!(fuzz_entries::entry("no_such_target").is_none());
}

#[test]
fn replay_read_obj() {
    let (n, failures) = replay("read_obj");
    assert!(n > 0 && failures.is_empty(), "{failures:#?}");
}

#[test]
fn replay_read_off() {
    let (n, failures) = replay("read_off");
    assert!(n > 0 && failures.is_empty(), "{failures:#?}");
}

#[test]
fn replay_read_ply() {
    let (n, failures) = replay("read_ply");
    assert!(n > 0 && failures.is_empty(), "{failures:#?}");
}

#[test]
fn replay_read_seg() {
    let (n, failures) = replay("read_seg");
    assert!(n > 0 && failures.is_empty(), "{failures:#?}");
}

#[test]
fn replay_clean_and_build() {
    let (n, failures) = replay("clean_and_build");
    assert!(n > 0 && failures.is_empty(), "{failures:#?}");
}

/// The soup decoder itself: the seeds mean what their names say.
#[test]
fn decoded_seeds_are_the_meshes_they_claim() {
    let data = std::fs::read(corpus_dir("clean_and_build").join("tet")).unwrap();
    let (soup, config) = fuzz_entries::decode_soup(&data);
    assert_eq!(soup.positions.len(), 4);
    assert_eq!(soup.triangles.len(), 4);
    assert!(config.orient && config.drop_degenerate);
    let cleaned = imseg_halfedge::clean(&soup, &config).unwrap();
    assert!(cleaned.report.is_clean());
    let moebius = std::fs::read(corpus_dir("clean_and_build").join("moebius")).unwrap();
    let (soup, config) = fuzz_entries::decode_soup(&moebius);
    assert!(matches!(
        imseg_halfedge::clean(&soup, &config),
        Err(imseg_halfedge::MeshError::NonOrientable { .. })
    ));
}
