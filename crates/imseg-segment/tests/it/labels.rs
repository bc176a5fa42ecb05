//! Face labels, island merging, compact relabelling and mesh components on small meshes whose
//! answers are known by construction.

use imseg_segment::SegmentError;
use imseg_segment::labels::{
    IslandConfig, face_components, face_labels, merge_islands, relabel_compact,
    split_labels_by_component,
};

/// An `nx × ny` grid of unit squares, each split into two triangles; returns the triangles.
/// Square (x, y) owns faces `2 (y nx + x)` and `2 (y nx + x) + 1`.
fn grid(nx: u32, ny: u32) -> Vec<[u32; 3]> {
    let v = |x: u32, y: u32| y * (nx + 1) + x;
    let mut t = Vec::new();
    for y in 0..ny {
        for x in 0..nx {
            t.push([v(x, y), v(x + 1, y), v(x + 1, y + 1)]);
            t.push([v(x, y), v(x + 1, y + 1), v(x, y + 1)]);
        }
    }
    t
}

fn square_faces(nx: u32, x: u32, y: u32) -> [usize; 2] {
    let s = (2 * (y * nx + x)) as usize;
    [s, s + 1]
}

/// Labels of a grid: left half 0, right half 1.
fn halves(nx: u32, ny: u32) -> Vec<u32> {
    let mut l = vec![0; (2 * nx * ny) as usize];
    for y in 0..ny {
        for x in nx / 2..nx {
            for f in square_faces(nx, x, y) {
                l[f] = 1;
            }
        }
    }
    l
}

fn tetrahedron(offset: u32) -> Vec<[u32; 3]> {
    let o = offset;
    vec![
        [o, o + 2, o + 1],
        [o, o + 1, o + 3],
        [o + 1, o + 2, o + 3],
        [o, o + 3, o + 2],
    ]
}

#[test]
fn face_label_is_the_vertex_majority() {
    let t = [[0, 1, 2], [0, 2, 3]];
    let emb = [0.0; 4];
    let cen = [0.0, 1.0, 2.0];
    let l = face_labels(&t, &[1, 1, 2, 2], &emb, 1, &cen).unwrap();
    assert_eq!(l, vec![1, 2]);
}

#[test]
fn three_way_ties_go_to_the_nearest_centroid() {
    // 1-D embedding: vertices at 0, 3, 9 with labels 0, 1, 2; face mean 4. Centroids 0, 3, 9:
    // the nearest to 4 is label 1.
    let t = [[0, 1, 2]];
    let emb = [0.0, 3.0, 9.0];
    let l = face_labels(&t, &[0, 1, 2], &emb, 1, &[0.0, 3.0, 9.0]).unwrap();
    assert_eq!(l, vec![1]);
    // Equidistant centroids (2 and 6 around the mean 4): the smaller label wins.
    let l = face_labels(&t, &[2, 0, 1], &emb, 1, &[2.0, 6.0, 100.0]).unwrap();
    assert_eq!(l, vec![0]);
}

#[test]
fn face_label_input_errors() {
    let t = [[0, 1, 5]];
    assert!(matches!(
        face_labels(&t, &[0, 0, 0], &[0.0; 3], 1, &[0.0]).unwrap_err(),
        SegmentError::VertexOutOfRange {
            face: 0,
            vertex: 5,
            ..
        }
    ));
    assert!(matches!(
        face_labels(&[[0, 1, 2]], &[0, 3, 0], &[0.0; 3], 1, &[0.0]).unwrap_err(),
        SegmentError::LabelOutOfRange {
            vertex: 1,
            label: 3,
            n_labels: 1
        }
    ));
    assert!(matches!(
        face_labels(&[[0, 1, 2]], &[0, 0, 0], &[0.0; 4], 2, &[0.0, 0.0]).unwrap_err(),
        SegmentError::LengthMismatch { .. }
    ));
}

#[test]
fn relabel_in_order_of_first_appearance() {
    assert_eq!(
        relabel_compact(&[7, 7, 3, 9, 3, 7]),
        (vec![0, 0, 1, 2, 1, 0], 3)
    );
    assert_eq!(relabel_compact(&[]), (vec![], 0));
}

#[test]
fn components_join_through_shared_vertices() {
    let mut t = tetrahedron(0);
    t.extend(tetrahedron(4));
    assert_eq!(face_components(&t), (vec![0, 0, 0, 0, 1, 1, 1, 1], 2));
    // Two triangles touching at one vertex are one component.
    assert_eq!(face_components(&[[0, 1, 2], [2, 3, 4]]), (vec![0, 0], 1));
}

#[test]
fn labels_never_span_two_components() {
    let mut t = tetrahedron(0);
    t.extend(tetrahedron(4));
    let s = split_labels_by_component(&t, &[5, 5, 6, 6, 5, 5, 5, 5]).unwrap();
    assert_eq!(s.labels, vec![0, 0, 1, 1, 2, 2, 2, 2]);
    assert_eq!((s.n_labels, s.n_components, s.labels_split), (3, 2, 1));
}

#[test]
fn a_stray_island_joins_its_surrounding_segment() {
    let (nx, ny) = (8, 6);
    let t = grid(nx, ny);
    let clean = halves(nx, ny);
    let mut l = clean.clone();
    // A square of label 0 deep inside the label-1 half.
    for f in square_faces(nx, 6, 3) {
        l[f] = 0;
    }
    let r = merge_islands(&t, &mut l, &IslandConfig::default()).unwrap();
    assert_eq!(l, clean);
    assert_eq!((r.faces_moved, r.islands_merged), (2, 1));
    assert!(r.stable);
}

#[test]
fn island_goes_to_the_label_it_shares_most_boundary_with() {
    // Three columns of labels 0 | 1 | 2 (x < 3, 3 <= x < 6, x >= 6), then islands of label 2
    // placed on the 0/1 border.
    let (nx, ny) = (9, 5);
    let t = grid(nx, ny);
    let mut l = vec![0u32; t.len()];
    for y in 0..ny {
        for x in 0..nx {
            for f in square_faces(nx, x, y) {
                l[f] = (x / 3).min(2);
            }
        }
    }
    let before = l.clone();
    // The lower-right triangle of square (2, 2): its right edge borders square (3, 2) (label 1),
    // its diagonal the other half of (2, 2) and its bottom edge square (2, 1) (both label 0).
    // Label 0 shares 2 edges, label 1 one: it goes back to 0.
    let f = square_faces(nx, 2, 2)[0];
    l[f] = 2;
    merge_islands(&t, &mut l, &IslandConfig::default()).unwrap();
    assert_eq!(l, before);
    // Both triangles of square (3, 2) (inside column 1 at its left border) as label 2: shared
    // edges with label 0: 1 (left side), with label 1: 3 (bottom, top, right), so it goes to 1.
    let mut l2 = before.clone();
    for f in square_faces(nx, 3, 2) {
        l2[f] = 2;
    }
    merge_islands(&t, &mut l2, &IslandConfig::default()).unwrap();
    assert_eq!(l2, before);
}

#[test]
fn boundary_ties_go_to_the_smaller_label() {
    // The island (label 9) is the triangle [0,1,2], sharing edge 1-2 with [1,3,2] (label 4) and
    // edge 0-2 with [0,2,4] (label 2): one edge each, a tie. Label 9 has a larger island
    // elsewhere (the two triangles [5,6,7], [6,8,7]), so the single triangle must merge.
    let t = [[0, 1, 2], [1, 3, 2], [0, 2, 4], [5, 6, 7], [6, 8, 7]];
    let mut l = vec![9, 4, 2, 9, 9];
    let r = merge_islands(&t, &mut l, &IslandConfig::default()).unwrap();
    assert_eq!(l, vec![2, 4, 2, 9, 9]);
    assert_eq!(r.islands_merged, 1);
}

#[test]
fn whole_components_keep_their_label() {
    // Two tetrahedra, both entirely label 0: the smaller-indexed one is the "largest" island
    // (tie on size goes to the lower face index); the other is an island with no neighbour and
    // must not change, since merging would cross components.
    let mut t = tetrahedron(0);
    t.extend(tetrahedron(4));
    let mut l = vec![0; 8];
    let r = merge_islands(&t, &mut l, &IslandConfig::default()).unwrap();
    assert_eq!(l, vec![0; 8]);
    assert_eq!((r.faces_moved, r.islands_merged), (0, 0));
    assert!(r.stable);
}

#[test]
fn a_single_small_segment_is_kept() {
    // An island that is the only island of its label is that label's largest: kept.
    let (nx, ny) = (6, 4);
    let t = grid(nx, ny);
    let mut l = halves(nx, ny);
    for f in square_faces(nx, 4, 1) {
        l[f] = 7;
    }
    let before = l.clone();
    let r = merge_islands(&t, &mut l, &IslandConfig::default()).unwrap();
    assert_eq!(l, before);
    assert_eq!(r.islands_merged, 0);
}

#[test]
fn max_fraction_keeps_large_secondary_islands() {
    // Label 0 has two islands of 12 and 8 faces, separated by label 1.
    let (nx, ny) = (5, 4);
    let t = grid(nx, ny);
    let mut l = vec![1u32; t.len()];
    for y in 0..ny {
        for x in 0..nx {
            if x <= 1 && y <= 2 {
                for f in square_faces(nx, x, y) {
                    l[f] = 0; // 6 squares = 12 faces
                }
            }
            if x == 4 && y <= 3 {
                for f in square_faces(nx, x, y) {
                    l[f] = 0; // 4 squares = 8 faces
                }
            }
        }
    }
    let mut cfg = IslandConfig::default();
    cfg.max_fraction = 0.5; // 8 > 0.5 * 12: kept
    let mut a = l.clone();
    let r = merge_islands(&t, &mut a, &cfg).unwrap();
    assert_eq!((a, r.islands_merged), (l.clone(), 0));
    cfg.max_fraction = 1.0;
    let mut b = l.clone();
    let r = merge_islands(&t, &mut b, &cfg).unwrap();
    assert_eq!((r.faces_moved, r.islands_merged), (8, 1));
    assert_eq!(b.iter().filter(|&&x| x == 0).count(), 12);
}

#[test]
fn merge_input_errors() {
    let mut l = vec![0; 3];
    assert!(matches!(
        merge_islands(&grid(1, 1), &mut l, &IslandConfig::default()).unwrap_err(),
        SegmentError::LengthMismatch {
            expected: 2,
            actual: 3,
            ..
        }
    ));
}
