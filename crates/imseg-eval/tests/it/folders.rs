//! Discovery and sharding without the binary: the PSB and flat layouts, natural order, names
//! that collide, and shards that partition the list exactly.

use std::collections::BTreeSet;

use imseg_eval::{EvalError, OTHER, Shard, discover};

use crate::common::{flat, psb};

#[test]
fn a_psb_folder_lists_its_models_in_natural_order_with_truths_and_categories() {
    let tmp = tempfile::tempdir().unwrap();
    psb(tmp.path(), &[21, 2, 100, 1]);
    let models = discover(tmp.path()).unwrap();
    let names: Vec<&str> = models.iter().map(|m| m.name.as_str()).collect();
    assert_eq!(names, ["1", "2", "21", "100"]);
    let categories: Vec<&str> = models.iter().map(|m| m.category).collect();
    assert_eq!(categories, ["human", "human", "cup", "ant"]);
    for m in &models {
        assert_eq!(m.truths.len(), 2, "{m:?}");
        assert!(m.truths[0].ends_with(format!("{}_0.seg", m.name)), "{m:?}");
        assert!(m.path.ends_with(format!("off/{}.off", m.name)), "{m:?}");
    }
}

#[test]
fn a_flat_folder_is_all_other_and_may_lack_truth() {
    let tmp = tempfile::tempdir().unwrap();
    flat(tmp.path(), &["b10", "b9", "7"]);
    let models = discover(tmp.path()).unwrap();
    let names: Vec<&str> = models.iter().map(|m| m.name.as_str()).collect();
    assert_eq!(names, ["7", "b9", "b10"]);
    assert!(
        models
            .iter()
            .all(|m| m.category == OTHER && m.truths.is_empty())
    );
}

#[test]
fn folders_that_cannot_make_a_batch_are_named() {
    let tmp = tempfile::tempdir().unwrap();
    let missing = tmp.path().join("nowhere");
    let e = discover(&missing).unwrap_err();
    assert!(matches!(e, EvalError::NotAFolder { .. }), "{e}");
    assert_eq!(
        e.to_string(),
        format!("{} is not a folder", missing.display())
    );

    let empty = tmp.path().join("empty");
    std::fs::create_dir(&empty).unwrap();
    let e = discover(&empty).unwrap_err();
    assert!(matches!(e, EvalError::NoMeshes { .. }), "{e}");
    assert!(e.is_input_error());

    let twice = tmp.path().join("twice");
    flat(&twice, &["a"]);
    std::fs::copy(twice.join("a.off"), twice.join("a.off.gz")).unwrap();
    let e = discover(&twice).unwrap_err();
    assert!(
        matches!(&e, EvalError::SameName { name, .. } if name == "a"),
        "{e}"
    );
    assert!(e.to_string().contains("would both write a.seg"), "{e}");
}

#[test]
fn shards_partition_the_list_exactly() {
    let tmp = tempfile::tempdir().unwrap();
    let ids: Vec<u32> = (1..=11).collect();
    psb(tmp.path(), &ids);
    let all = discover(tmp.path()).unwrap();
    for n in 1..=5 {
        let mut seen = Vec::new();
        for i in 0..n {
            let shard = Shard::new(i, n).unwrap();
            let part = shard.select(&all);
            // Round robin over the list: sizes differ by at most one, each in list order.
            assert!(part.len().abs_diff(all.len() / n) <= 1, "{shard}");
            for (j, m) in part.iter().enumerate() {
                assert_eq!(m, &all[i + j * n], "{shard}");
            }
            seen.extend(part.into_iter().map(|m| m.name));
        }
        assert_eq!(seen.len(), all.len(), "{n} shards cover every model once");
        let distinct: BTreeSet<&String> = seen.iter().collect();
        assert_eq!(distinct.len(), all.len(), "{n} shards are disjoint");
    }
    assert_eq!(Shard::ALL.select(&all), all);
}

#[test]
fn a_shard_is_i_of_n() {
    assert_eq!("2/3".parse::<Shard>().unwrap(), Shard::new(2, 3).unwrap());
    assert_eq!(" 0 / 1 ".parse::<Shard>().unwrap(), Shard::ALL);
    let e = "3/3".parse::<Shard>().unwrap_err();
    assert_eq!(
        e.to_string(),
        "--shard takes i/n with 0 <= i < n (0-based shard index), not `3/3`"
    );
    assert!(Shard::new(1, 0).is_none());
}
