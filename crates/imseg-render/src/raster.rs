//! Triangle rasterization in exact fixed-point arithmetic.
//!
//! References:
//! - J. Pineda, "A parallel algorithm for polygon rasterization", SIGGRAPH 1988 (edge
//!   functions evaluated per sample).
//! - The top-left fill rule of Direct3D 10 / OpenGL rasterization: a sample exactly on an edge
//!   belongs to the triangle only when the edge is a top or a left edge, so triangles that
//!   share an edge never both cover (or both miss) a sample on it.
//!
//! Vertices arrive in sample space as fixed-point coordinates (1/256 sample), so every
//! edge-function value is an exact integer and coverage does not depend on the order in which
//! triangles or samples are visited. Work is split into horizontal bands of rows; the triangles
//! of each band are found by binning in fixed chunks of triangle indices, so the binning never
//! depends on the number of threads.

use std::ops::RangeInclusive;

use rayon::prelude::*;

/// Fixed-point fraction bits of projected sample coordinates: 1/256 sample is far below what
/// is visible and keeps every edge-function product exact in i64 and every edge-function
/// value exact in f64 (coordinates are clamped to ±2^24).
const SUBPIXEL_BITS: u32 = 8;
pub(crate) const SUBPIXEL: i64 = 1 << SUBPIXEL_BITS;
/// Sample centres lie at half-integer sample coordinates.
pub(crate) const HALF: i64 = SUBPIXEL / 2;
/// Rows of samples per band: the unit of parallel work within a view.
pub(crate) const BAND_ROWS: usize = 64;
/// Triangles (or edges) per binning chunk; fixed so that binning never depends on threads.
pub(crate) const BIN_CHUNK: usize = 1 << 14;
/// Projected x of a vertex that has no position (non-finite input).
pub(crate) const INVALID: i32 = i32::MIN;

/// A vertex in sample space: fixed-point x, y (y down) and depth (smaller is nearer).
#[derive(Clone, Copy)]
pub(crate) struct Projected {
    pub x: i32,
    pub y: i32,
    pub z: f32,
}

/// For items `0..n`, the indices whose sample-row range touches each band:
/// `bins[chunk][band]` lists, in increasing order, the items of that chunk in that band.
pub(crate) fn bin_by_rows(
    n: usize,
    n_bands: usize,
    rows_of: impl Fn(usize) -> Option<RangeInclusive<usize>> + Sync,
) -> Vec<Vec<Vec<u32>>> {
    (0..n.div_ceil(BIN_CHUNK))
        .into_par_iter()
        .map(|c| {
            let mut lists = vec![Vec::new(); n_bands];
            for i in c * BIN_CHUNK..n.min((c + 1) * BIN_CHUNK) {
                if let Some(rows) = rows_of(i) {
                    for list in &mut lists[rows.start() / BAND_ROWS..=rows.end() / BAND_ROWS] {
                        list.push(i as u32);
                    }
                }
            }
            lists
        })
        .collect()
}

/// The projected corners of triangle `t`; None when one has no position.
pub(crate) fn triangle_vertices(t: [u32; 3], proj: &[Projected]) -> Option<[Projected; 3]> {
    let get = |k: usize| proj.get(t[k] as usize).filter(|p| p.x != INVALID).copied();
    Some([get(0)?, get(1)?, get(2)?])
}

/// Smallest sample index whose centre is at or after fixed-point coordinate `v`.
fn first_sample(v: i64) -> i64 {
    (v - HALF + SUBPIXEL - 1).div_euclid(SUBPIXEL)
}

/// Largest sample index whose centre is at or before fixed-point coordinate `v`.
fn last_sample(v: i64) -> i64 {
    (v - HALF).div_euclid(SUBPIXEL)
}

/// The columns and rows of the samples whose centres lie in the bounding box of `v`,
/// clipped to the view; None when there are none.
pub(crate) fn sample_box(
    v: &[Projected; 3],
    vw: usize,
    vh: usize,
) -> Option<(RangeInclusive<usize>, RangeInclusive<usize>)> {
    let (x, y) = (v.map(|p| p.x as i64), v.map(|p| p.y as i64));
    let c0 = first_sample(x[0].min(x[1]).min(x[2])).max(0);
    let c1 = last_sample(x[0].max(x[1]).max(x[2])).min(vw as i64 - 1);
    let r0 = first_sample(y[0].min(y[1]).min(y[2])).max(0);
    let r1 = last_sample(y[0].max(y[1]).max(y[2])).min(vh as i64 - 1);
    (c0 <= c1 && r0 <= r1).then_some((c0 as usize..=c1 as usize, r0 as usize..=r1 as usize))
}

/// Sample indices `i` in `0..n` whose centre `i + 0.5` lies in `[lo, hi]` (sample units).
pub(crate) fn sample_range(lo: f64, hi: f64, n: usize) -> Option<RangeInclusive<usize>> {
    let first = (lo - 0.5).ceil().max(0.0);
    let last = (hi - 0.5).floor().min(n as f64 - 1.0);
    (first <= last).then_some(first as usize..=last as usize)
}

/// One edge function `E(x, y) = a x + b y + c` (fixed-point coordinates), non-negative inside.
#[derive(Clone, Copy)]
struct EdgeFn {
    a: i64,
    b: i64,
    c: i64,
    /// 0 for top and left edges, -1 otherwise: `E + bias >= 0` is the top-left rule.
    bias: i64,
}

impl EdgeFn {
    /// The edge from `p` to `q`; inside is where `(q - p) × (s - p) >= 0` with y down.
    fn new(p: (i64, i64), q: (i64, i64)) -> Self {
        let (dx, dy) = (q.0 - p.0, q.1 - p.1);
        // In this winding (clockwise on the y-down screen) left edges run upwards and top
        // edges run horizontally in +x.
        let top_left = dy < 0 || (dy == 0 && dx > 0);
        Self {
            a: -dy,
            b: dx,
            c: dy * p.0 - dx * p.1,
            bias: if top_left { 0 } else { -1 },
        }
    }

    fn at(&self, x: i64, y: i64) -> i64 {
        self.a * x + self.b * y + self.c
    }
}

/// A triangle ready to rasterize: edge functions, depth plane, covered sample box.
pub(crate) struct TriangleSetup {
    /// Edge opposite vertex k, so its value is the (unnormalized) barycentric weight of k.
    edges: [EdgeFn; 3],
    z0: f64,
    /// Depth change per unit of the weights of vertices 1 and 2.
    k1: f64,
    k2: f64,
    cols: RangeInclusive<usize>,
    rows: RangeInclusive<usize>,
}

impl TriangleSetup {
    /// None for zero-area triangles and triangles that cover no sample centre of the view.
    pub(crate) fn new(v: [Projected; 3], vw: usize, vh: usize) -> Option<Self> {
        // Many triangles of a fine mesh fall between sample centres: reject them first.
        let (cols, rows) = sample_box(&v, vw, vh)?;
        let p = v.map(|p| (p.x as i64, p.y as i64));
        let area = (p[1].0 - p[0].0) * (p[2].1 - p[0].1) - (p[1].1 - p[0].1) * (p[2].0 - p[0].0);
        if area == 0 {
            return None;
        }
        // Two-sided: reorder clockwise-on-screen triangles so the interior is positive.
        let (v1, v2) = if area > 0 { (1, 2) } else { (2, 1) };
        let (q0, q1, q2) = (p[0], p[v1], p[v2]);
        let inv_area = 1.0 / area.abs() as f64;
        let (z0, z1, z2) = (v[0].z as f64, v[v1].z as f64, v[v2].z as f64);
        Some(Self {
            edges: [
                EdgeFn::new(q1, q2),
                EdgeFn::new(q2, q0),
                EdgeFn::new(q0, q1),
            ],
            z0,
            k1: (z1 - z0) * inv_area,
            k2: (z2 - z0) * inv_area,
            cols,
            rows,
        })
    }

    /// Calls `visit(index in band buffer, depth)` for every covered sample in `band` rows.
    pub(crate) fn rasterize(
        &self,
        band: &RangeInclusive<usize>,
        row0: usize,
        vw: usize,
        mut visit: impl FnMut(usize, f32),
    ) {
        let r0 = *self.rows.start().max(band.start());
        let r1 = *self.rows.end().min(band.end());
        let (c0, c1) = (*self.cols.start(), *self.cols.end());
        let [e0, e1, e2] = self.edges;
        let x0 = c0 as i64 * SUBPIXEL + HALF;
        for row in r0..=r1 {
            let y = row as i64 * SUBPIXEL + HALF;
            // Exact integer stepping: identical to evaluating each sample on its own.
            let (mut w0, mut w1, mut w2) = (e0.at(x0, y), e1.at(x0, y), e2.at(x0, y));
            let base = (row - row0) * vw;
            for col in c0..=c1 {
                if ((w0 + e0.bias) | (w1 + e1.bias) | (w2 + e2.bias)) >= 0 {
                    let z = self.z0 + w1 as f64 * self.k1 + w2 as f64 * self.k2;
                    visit(base + col, z as f32);
                }
                w0 += e0.a * SUBPIXEL;
                w1 += e1.a * SUBPIXEL;
                w2 += e2.a * SUBPIXEL;
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn shared_edges_are_covered_exactly_once() {
        // A 6x6 lattice of cells 4 samples wide, every vertex on a sample centre so that many
        // samples lie exactly on edges; alternate diagonals and windings.
        let (cells, step) = (6i32, 4 * SUBPIXEL as i32);
        let (vw, vh) = (40usize, 40usize);
        let at = |i: i32, j: i32| Projected {
            x: 3 * SUBPIXEL as i32 + HALF as i32 + i * step,
            y: 2 * SUBPIXEL as i32 + HALF as i32 + j * step,
            z: 0.0,
        };
        let mut count = vec![0u32; vw * vh];
        for j in 0..cells {
            for i in 0..cells {
                let (a, b, c, d) = (at(i, j), at(i + 1, j), at(i + 1, j + 1), at(i, j + 1));
                let tris = if (i + j) % 2 == 0 {
                    [[a, b, c], [a, d, c]]
                } else {
                    [[a, b, d], [b, c, d]]
                };
                for t in tris {
                    let s = TriangleSetup::new(t, vw, vh).unwrap();
                    s.rasterize(&(0..=vh - 1), 0, vw, |k, _| count[k] += 1);
                }
            }
        }
        let side = (cells * 4) as usize;
        for r in 0..vh {
            for c in 0..vw {
                let inside = (3..3 + side).contains(&c) && (2..2 + side).contains(&r);
                assert_eq!(count[r * vw + c], inside as u32, "sample ({c}, {r})");
            }
        }
    }

    #[test]
    fn binning_lists_each_item_in_every_band_it_touches_in_order() {
        // Item i spans 56 rows from 10 i mod 200, so it touches one or two 64-row bands.
        let n = BIN_CHUNK + 5;
        let bins = bin_by_rows(n, 4, |i| {
            let r0 = (10 * i) % 200;
            Some(r0..=r0 + 55)
        });
        assert_eq!(bins.len(), 2);
        for band in 0..4 {
            let listed: Vec<u32> = bins.iter().flat_map(|c| &c[band]).copied().collect();
            assert!(listed.windows(2).all(|w| w[0] < w[1]), "band {band}");
            let expected: Vec<u32> = (0..n as u32)
                .filter(|&i| {
                    let r0 = (10 * i as usize) % 200;
                    r0 / BAND_ROWS <= band && band <= (r0 + 55) / BAND_ROWS
                })
                .collect();
            assert_eq!(listed, expected, "band {band}");
        }
    }
}
