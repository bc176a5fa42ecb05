//! Segment boundaries as dark lines: the mesh edges between differently labelled faces, drawn
//! with a width in samples and depth-tested against the finished z-buffer.

use std::ops::RangeInclusive;

use crate::raster::{INVALID, Projected, SUBPIXEL, sample_range};
use crate::render::LINE_BIT;

/// Depth tolerance of boundary lines, in samples of depth: a visible line lies on the surface
/// but the z-buffer holds depths at sample centres up to 0.7 samples away, so on steep faces
/// the two differ; surfaces closer than this in front of a hidden line let it show through.
const LINE_DEPTH_BIAS: f32 = 2.0;

/// Edges (a < b) shared by two faces with different labels, sorted by (a, b). An edge with
/// more than two faces counts when any two of them differ.
///
/// The edge sides are grouped by their smaller vertex with a counting sort (linear, and
/// several times faster than sorting all 3 #F sides), then each vertex's few sides are sorted.
pub(crate) fn boundary_edges(triangles: &[[u32; 3]], labels: &[u32]) -> Vec<[u32; 2]> {
    let sides = || {
        triangles.iter().zip(labels).flat_map(|(t, &l)| {
            (0..3).filter_map(move |k| {
                let (a, b) = (t[k], t[(k + 1) % 3]);
                (a != b).then_some((a.min(b), a.max(b), l))
            })
        })
    };
    let n_vertices = triangles
        .iter()
        .flatten()
        .max()
        .map_or(0, |&v| v as usize + 1);
    let mut start = vec![0usize; n_vertices + 1];
    for (a, _, _) in sides() {
        start[a as usize + 1] += 1;
    }
    for v in 0..n_vertices {
        start[v + 1] += start[v];
    }
    let mut fill = start.clone();
    let mut other = vec![(0u32, 0u32); start[n_vertices]];
    for (a, b, l) in sides() {
        other[fill[a as usize]] = (b, l);
        fill[a as usize] += 1;
    }
    let mut out = Vec::new();
    for a in 0..n_vertices {
        let around = &mut other[start[a]..start[a + 1]];
        around.sort_unstable();
        for group in around.chunk_by(|x, y| x.0 == y.0) {
            if group[0].1 != group[group.len() - 1].1 {
                out.push([a as u32, group[0].0]);
            }
        }
    }
    out
}

/// Endpoints of an edge in sample units: [x, y, depth] each.
pub(crate) fn line_endpoints(e: [u32; 2], proj: &[Projected]) -> Option<[[f64; 3]; 2]> {
    let get = |v: u32| {
        let p = proj.get(v as usize).filter(|p| p.x != INVALID)?;
        let s = SUBPIXEL as f64;
        Some([p.x as f64 / s, p.y as f64 / s, p.z as f64])
    };
    Some([get(e[0])?, get(e[1])?])
}

/// Marks (with [`LINE_BIT`]) the samples of band `rows` within `radius` of the segment `ends`
/// where the segment is visible. Visibility is judged at the closest point on the segment, not
/// at the marked sample, so a hidden edge never leaks past a silhouette onto the background.
pub(crate) fn mark_line(
    ends: [[f64; 3]; 2],
    radius: f64,
    band: &RangeInclusive<usize>,
    row0: usize,
    vw: usize,
    vh: usize,
    depth: &[f32],
    ids: &mut [u32],
) {
    let [a, b] = ends;
    let (dx, dy) = (b[0] - a[0], b[1] - a[1]);
    let len2 = dx * dx + dy * dy;
    let Some(rows) = sample_range(a[1].min(b[1]) - radius, a[1].max(b[1]) + radius, vh) else {
        return;
    };
    let Some(cols) = sample_range(a[0].min(b[0]) - radius, a[0].max(b[0]) + radius, vw) else {
        return;
    };
    let (r0, r1) = (*rows.start().max(band.start()), *rows.end().min(band.end()));
    for row in r0..=r1 {
        let py = row as f64 + 0.5;
        for col in cols.clone() {
            let px = col as f64 + 0.5;
            let t = if len2 > 0.0 {
                (((px - a[0]) * dx + (py - a[1]) * dy) / len2).clamp(0.0, 1.0)
            } else {
                0.0
            };
            let (qx, qy) = (a[0] + t * dx, a[1] + t * dy);
            if (px - qx).powi(2) + (py - qy).powi(2) > radius * radius {
                continue;
            }
            let qc = (qx.floor().max(0.0) as usize).min(vw - 1);
            let qr = (qy.floor().max(0.0) as usize).min(vh - 1);
            let z = (a[2] + t * (b[2] - a[2])) as f32;
            if z <= depth[qr * vw + qc] + LINE_DEPTH_BIAS {
                ids[(row - row0) * vw + col] |= LINE_BIT;
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::test_meshes::{dark_pixels, grid, options, project_px};
    use crate::{RenderOptions, render};

    #[test]
    fn boundary_edges_are_the_sorted_edges_between_labels() {
        // A square split along (0, 2), and a third face on that edge (non-manifold): the edge
        // is a boundary when any two of its faces differ.
        let tris = [[0, 1, 2], [0, 2, 3], [2, 0, 4]];
        assert_eq!(boundary_edges(&tris, &[5, 5, 5]), Vec::<[u32; 2]>::new());
        assert_eq!(boundary_edges(&tris, &[5, 5, 6]), vec![[0, 2]]);
        assert_eq!(boundary_edges(&tris, &[6, 5, 5]), vec![[0, 2]]);
        // Sorted by (a, b) whatever the face order.
        let strip = [[2, 3, 4], [1, 2, 4], [0, 1, 4]];
        assert_eq!(boundary_edges(&strip, &[0, 1, 2]), vec![[1, 4], [2, 4]]);
        // A repeated index contributes no side of zero length.
        assert_eq!(
            boundary_edges(&[[0, 0, 1], [0, 1, 2]], &[1, 2]),
            vec![[0, 1]]
        );
    }

    #[test]
    fn boundary_lines_only_between_different_labels() {
        let n = 8;
        let (pos, tris) = grid(n, [-1.0, 1.0], [-1.0, 1.0], 0.0, 0);
        let colors = vec![[255, 255, 255]; tris.len()];
        // Face 2(i + j n) and its pair lie in column i: label the right half 1.
        let split: Vec<u32> = (0..tris.len())
            .map(|f| ((f / 2) % n >= n / 2) as u32)
            .collect();
        let same = vec![3u32; tris.len()];
        let o = options(128, 128, 1, 2);
        let plain = render(&pos, &tris, &colors, None, &o).unwrap();
        assert!(dark_pixels(&plain).is_empty());
        assert_eq!(
            render(&pos, &tris, &colors, Some(&same), &o).unwrap(),
            plain
        );
        let off = RenderOptions {
            boundary_lines: false,
            ..o.clone()
        };
        assert_eq!(
            render(&pos, &tris, &colors, Some(&split), &off).unwrap(),
            plain
        );

        let lined = render(&pos, &tris, &colors, Some(&split), &o).unwrap();
        let dark = dark_pixels(&lined);
        let x_mid = project_px(&pos, [0.0, 0.0, 0.0], &o, 0)[0];
        let top = project_px(&pos, [0.0, 1.0, 0.0], &o, 0)[1];
        let bottom = project_px(&pos, [0.0, -1.0, 0.0], &o, 0)[1];
        // The line runs the whole height of the grid, one column or two wide.
        assert!(
            dark.len() as f64 > 0.9 * (bottom - top),
            "{} dark pixels",
            dark.len()
        );
        for i in dark {
            let (x, y) = ((i % 128) as f64 + 0.5, (i / 128) as f64 + 0.5);
            assert!(
                (x - x_mid).abs() < 2.0,
                "dark pixel at x {x}, boundary at {x_mid}"
            );
            assert!(y > top - 2.0 && y < bottom + 2.0, "dark pixel at y {y}");
        }
    }

    #[test]
    fn hidden_boundary_lines_are_not_drawn() {
        let (mut pos, mut tris) = grid(8, [-0.5, 0.5], [-0.5, 0.5], -0.5, 0);
        let behind = tris.len();
        let mut labels: Vec<u32> = (0..behind).map(|f| (f % 3) as u32).collect();
        let (front_pos, front) = grid(1, [-2.0, 2.0], [-2.0, 2.0], 0.5, pos.len() as u32);
        pos.extend(front_pos);
        tris.extend(front);
        labels.extend([7, 7]);
        let colors = vec![[255, 255, 255]; tris.len()];
        let o = options(128, 128, 1, 2);
        let img = render(&pos, &tris, &colors, Some(&labels), &o).unwrap();
        assert!(dark_pixels(&img).is_empty());
        // The same boundaries without the occluder are drawn.
        let img = render(
            &pos,
            &tris[..behind],
            &colors[..behind],
            Some(&labels[..behind]),
            &o,
        )
        .unwrap();
        assert!(!dark_pixels(&img).is_empty());
    }
}
