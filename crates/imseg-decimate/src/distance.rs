//! Point-to-surface distances, for measuring how far a decimation moved the surface.

use rayon::prelude::*;

use crate::prolongation::TriangleGrid;

/// For each of `points`, the Euclidean distance to the closest point of the triangle mesh
/// (`positions`, `triangles`), found exactly with a uniform grid over the triangles.
/// Returns one distance per point, in the units of the positions.
///
/// Sampling both directions at the vertices gives the usual sampled error measures: for a
/// fine mesh `F` and a coarse mesh `C`, `max(max d(F_v → C), max d(C_v → F))` is a
/// vertex-sampled symmetric Hausdorff distance.
///
/// # Panics
/// If `triangles` is empty or indexes past `positions` (a caller bug).
#[must_use]
pub fn point_to_surface_distances(
    points: &[[f64; 3]],
    positions: &[[f64; 3]],
    triangles: &[[u32; 3]],
) -> Vec<f64> {
    assert!(
        !triangles.is_empty(),
        "point_to_surface_distances: the surface has no triangles"
    );
    assert!(
        triangles
            .iter()
            .all(|t| t.iter().all(|&v| (v as usize) < positions.len())),
        "point_to_surface_distances: a triangle indexes past the positions"
    );
    let grid = TriangleGrid::new(positions, triangles);
    points
        .par_iter()
        .map(|&p| grid.closest(p, positions, triangles).dist2.sqrt())
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn distances_to_a_unit_square() {
        let pos = [
            [0.0, 0.0, 0.0],
            [1.0, 0.0, 0.0],
            [1.0, 1.0, 0.0],
            [0.0, 1.0, 0.0],
        ];
        let tris = [[0, 1, 2], [0, 2, 3]];
        let d = point_to_surface_distances(
            &[[0.5, 0.5, 2.0], [2.0, 0.5, 0.0], [-3.0, -4.0, 0.0]],
            &pos,
            &tris,
        );
        assert!((d[0] - 2.0).abs() < 1e-15);
        assert!((d[1] - 1.0).abs() < 1e-15);
        assert!((d[2] - 5.0).abs() < 1e-15);
    }
}
