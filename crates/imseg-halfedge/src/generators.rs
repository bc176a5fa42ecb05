//! Primitive meshes and 1-to-4 subdivision for tests and benchmarks.
//!
//! Every closed generator returns a clean soup, oriented counter-clockwise seen from outside
//! (normals by the right-hand rule point outwards); the grid faces `+z`. Output is
//! deterministic. Loop subdivision follows C. Loop, "Smooth subdivision surfaces based on
//! triangles", M.S. thesis, University of Utah, 1987, with the boundary rules of Hoppe et al.,
//! "Piecewise smooth surface reconstruction", SIGGRAPH 1994.

use crate::TriangleSoup;
use std::f64::consts::PI;

/// A regular icosahedron (level 0, 12 vertices, 20 faces) refined `level` times by 1-to-4
/// midpoint subdivision with every vertex projected to the unit sphere.
///
/// Counts: `V = 10·4^level + 2`, `F = 20·4^level`, `E = 30·4^level`. Level 7 has 163,842
/// vertices; each level quadruples memory and time.
#[must_use]
pub fn icosphere(level: u32) -> TriangleSoup {
    let t = (1.0 + 5f64.sqrt()) / 2.0;
    let raw = [
        [-1.0, t, 0.0],
        [1.0, t, 0.0],
        [-1.0, -t, 0.0],
        [1.0, -t, 0.0],
        [0.0, -1.0, t],
        [0.0, 1.0, t],
        [0.0, -1.0, -t],
        [0.0, 1.0, -t],
        [t, 0.0, -1.0],
        [t, 0.0, 1.0],
        [-t, 0.0, -1.0],
        [-t, 0.0, 1.0],
    ];
    let triangles = vec![
        [0, 11, 5],
        [0, 5, 1],
        [0, 1, 7],
        [0, 7, 10],
        [0, 10, 11],
        [1, 5, 9],
        [5, 11, 4],
        [11, 10, 2],
        [10, 7, 6],
        [7, 1, 8],
        [3, 9, 4],
        [3, 4, 2],
        [3, 2, 6],
        [3, 6, 8],
        [3, 8, 9],
        [4, 9, 5],
        [2, 4, 11],
        [6, 2, 10],
        [8, 6, 7],
        [9, 8, 1],
    ];
    let mut soup = TriangleSoup::new(raw.iter().map(normalized).collect(), triangles);
    for _ in 0..level {
        soup = subdivide(&soup, Subdivision::Midpoint);
        for p in &mut soup.positions {
            *p = normalized(p);
        }
    }
    soup
}

fn normalized(p: &[f64; 3]) -> [f64; 3] {
    let n = (p[0] * p[0] + p[1] * p[1] + p[2] * p[2]).sqrt();
    [p[0] / n, p[1] / n, p[2] / n]
}

/// A torus of revolution around the z axis: tube centre circle of radius `major_radius` in the
/// plane z = 0, tube radius `minor_radius`. Vertex `i · n_minor + j` sits at angle
/// `2πi / n_major` around z and `2πj / n_minor` around the tube (`j = 0` on the outer
/// equator), at `((R + r cos v) cos u, (R + r cos v) sin u, r sin v)`.
///
/// Counts: `V = n_major · n_minor`, `F = 2V`, `E = 3V`, genus 1. Area `4π²Rr` in the limit.
///
/// # Panics
/// If `n_major < 3` or `n_minor < 3` (the surface would not be a simplicial torus).
#[must_use]
pub fn torus(major_radius: f64, minor_radius: f64, n_major: usize, n_minor: usize) -> TriangleSoup {
    assert!(
        n_major >= 3 && n_minor >= 3,
        "torus needs n_major, n_minor >= 3"
    );
    let mut positions = Vec::with_capacity(n_major * n_minor);
    for i in 0..n_major {
        let u = 2.0 * PI * i as f64 / n_major as f64;
        for j in 0..n_minor {
            let v = 2.0 * PI * j as f64 / n_minor as f64;
            let rho = major_radius + minor_radius * v.cos();
            positions.push([rho * u.cos(), rho * u.sin(), minor_radius * v.sin()]);
        }
    }
    let id = |i: usize, j: usize| ((i % n_major) * n_minor + j % n_minor) as u32;
    let mut triangles = Vec::with_capacity(2 * n_major * n_minor);
    for i in 0..n_major {
        for j in 0..n_minor {
            // ∂p/∂u × ∂p/∂v points outwards, so (u, v)-counter-clockwise quads face out.
            let (a, b, c, d) = (id(i, j), id(i + 1, j), id(i + 1, j + 1), id(i, j + 1));
            triangles.push([a, b, c]);
            triangles.push([a, c, d]);
        }
    }
    TriangleSoup::new(positions, triangles)
}

/// A flat `width × height` rectangle in the plane z = 0 with corner `(0, 0)`, split into
/// `nx × ny` cells of two triangles each, facing `+z`.
///
/// Vertex `j · (nx + 1) + i` sits at `(i · width / nx, j · height / ny, 0)`; there are
/// `(nx + 1)(ny + 1)` vertices and `2 nx ny` faces, one boundary loop, χ = 1. Interior vertices
/// are then moved by independent uniform offsets in `[−jitter, jitter]` times the cell size
/// along x and y (a SplitMix64 stream seeded with `seed`); the boundary stays the rectangle.
/// `jitter < 0.25` keeps every triangle facing `+z`.
///
/// # Panics
/// If `nx` or `ny` is zero.
#[must_use]
pub fn grid(nx: usize, ny: usize, width: f64, height: f64, jitter: f64, seed: u64) -> TriangleSoup {
    assert!(
        nx > 0 && ny > 0,
        "grid needs at least one cell in each direction"
    );
    let (dx, dy) = (width / nx as f64, height / ny as f64);
    let mut rng = SplitMix64(seed);
    let mut positions = Vec::with_capacity((nx + 1) * (ny + 1));
    for j in 0..=ny {
        for i in 0..=nx {
            let mut p = [i as f64 * dx, j as f64 * dy, 0.0];
            if jitter != 0.0 && i > 0 && i < nx && j > 0 && j < ny {
                p[0] += (2.0 * rng.next_f64() - 1.0) * jitter * dx;
                p[1] += (2.0 * rng.next_f64() - 1.0) * jitter * dy;
            }
            positions.push(p);
        }
    }
    let id = |i: usize, j: usize| (j * (nx + 1) + i) as u32;
    let mut triangles = Vec::with_capacity(2 * nx * ny);
    for j in 0..ny {
        for i in 0..nx {
            triangles.push([id(i, j), id(i + 1, j), id(i + 1, j + 1)]);
            triangles.push([id(i, j), id(i + 1, j + 1), id(i, j + 1)]);
        }
    }
    TriangleSoup::new(positions, triangles)
}

/// SplitMix64 (Steele, Lea and Flood, "Fast splittable pseudorandom number generators",
/// OOPSLA 2014): tiny, seedable, and the same on every platform.
#[derive(Clone, Debug)]
struct SplitMix64(u64);

impl SplitMix64 {
    fn next_u64(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }

    /// Uniform in `[0, 1)` with 53 random bits.
    fn next_f64(&mut self) -> f64 {
        (self.next_u64() >> 11) as f64 * (1.0 / (1u64 << 53) as f64)
    }
}

/// A regular tetrahedron inscribed in the cube `[−1, 1]³` (4 vertices, 6 edges, 4 faces).
#[must_use]
pub fn tetrahedron() -> TriangleSoup {
    TriangleSoup::new(
        vec![
            [1.0, 1.0, 1.0],
            [1.0, -1.0, -1.0],
            [-1.0, 1.0, -1.0],
            [-1.0, -1.0, 1.0],
        ],
        vec![[0, 1, 2], [0, 3, 1], [0, 2, 3], [1, 3, 2]],
    )
}

/// The regular octahedron with vertices `±e_i` (6 vertices, 12 edges, 8 faces), outward
/// oriented.
#[must_use]
pub fn octahedron() -> TriangleSoup {
    TriangleSoup::new(
        vec![
            [1.0, 0.0, 0.0],
            [-1.0, 0.0, 0.0],
            [0.0, 1.0, 0.0],
            [0.0, -1.0, 0.0],
            [0.0, 0.0, 1.0],
            [0.0, 0.0, -1.0],
        ],
        vec![
            [0, 2, 4],
            [2, 1, 4],
            [1, 3, 4],
            [3, 0, 4],
            [2, 0, 5],
            [1, 2, 5],
            [3, 1, 5],
            [0, 3, 5],
        ],
    )
}

/// A numerical stress test: the unit square as `n × n` cells, each split into four triangles
/// around an extra vertex placed `eps` (relative to the cell size) above the midpoint of the
/// cell's bottom edge, so every cell has one sliver whose angle at the extra vertex is nearly
/// 180°. `(n + 1)² + n²` vertices, `4n²` triangles, flat in `z = 0`.
#[must_use]
pub fn sliver_grid(n: usize, eps: f64) -> TriangleSoup {
    let h = 1.0 / n as f64;
    let mut positions = Vec::with_capacity((n + 1) * (n + 1) + n * n);
    for j in 0..=n {
        for i in 0..=n {
            positions.push([i as f64 * h, j as f64 * h, 0.0]);
        }
    }
    let id = |i: usize, j: usize| (j * (n + 1) + i) as u32;
    let mut triangles = Vec::with_capacity(4 * n * n);
    for j in 0..n {
        for i in 0..n {
            let m = positions.len() as u32;
            positions.push([(i as f64 + 0.5) * h, (j as f64 + eps) * h, 0.0]);
            let (a, b, c, d) = (id(i, j), id(i + 1, j), id(i + 1, j + 1), id(i, j + 1));
            triangles.extend([[a, b, m], [b, c, m], [c, d, m], [d, a, m]]);
        }
    }
    TriangleSoup::new(positions, triangles)
}

/// The unit cube `[0, 1]³`: 8 vertices (vertex `i + 2j + 4k` at `(i, j, k)`), 18 edges,
/// 12 triangles (two per side).
#[must_use]
pub fn cube() -> TriangleSoup {
    let positions = (0..8)
        .map(|v| [(v & 1) as f64, ((v >> 1) & 1) as f64, ((v >> 2) & 1) as f64])
        .collect();
    let triangles = vec![
        [0, 2, 3],
        [0, 3, 1],
        [4, 5, 7],
        [4, 7, 6],
        [0, 1, 5],
        [0, 5, 4],
        [2, 6, 7],
        [2, 7, 3],
        [0, 4, 6],
        [0, 6, 2],
        [1, 3, 7],
        [1, 7, 5],
    ];
    TriangleSoup::new(positions, triangles)
}

/// A Möbius strip of `n` quads (`2n` vertices, `2n` triangles) around the unit circle with
/// half-width 0.3. Each triangle agrees with its neighbours except across the seam, where the
/// half twist makes a consistent orientation impossible: [`crate::clean()`] reports
/// [`crate::MeshError::NonOrientable`].
///
/// # Panics
/// If `n < 3`.
#[must_use]
pub fn mobius_strip(n: usize) -> TriangleSoup {
    assert!(n >= 3, "a Möbius strip needs at least 3 quads");
    let mut positions = Vec::with_capacity(2 * n);
    for i in 0..n {
        let u = 2.0 * PI * i as f64 / n as f64;
        for s in [0.3, -0.3] {
            let r = 1.0 + s * (u / 2.0).cos();
            positions.push([r * u.cos(), r * u.sin(), s * (u / 2.0).sin()]);
        }
    }
    let mut triangles = Vec::with_capacity(2 * n);
    for i in 0..n {
        let (top, bottom) = (2 * i as u32, 2 * i as u32 + 1);
        // After a full turn the half twist swaps the two sides of the strip.
        let (top_next, bottom_next) = if i + 1 < n {
            (2 * (i as u32 + 1), 2 * (i as u32 + 1) + 1)
        } else {
            (1, 0)
        };
        triangles.push([top, bottom, bottom_next]);
        triangles.push([top, bottom_next, top_next]);
    }
    TriangleSoup::new(positions, triangles)
}

/// The rule [`subdivide`] uses to place vertices.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Subdivision {
    /// New vertices at edge midpoints; old vertices stay. The surface does not change.
    Midpoint,
    /// Loop's approximating scheme: new interior edge vertices at `3/8 (a + b) + 1/8 (c + d)`,
    /// old interior vertices at `(1 − nβ) v + β Σ neighbours` with
    /// `β = (5/8 − (3/8 + cos(2π/n)/4)²) / n`. On boundary edges the new vertex is the
    /// midpoint, and a boundary vertex with two boundary neighbours moves to
    /// `3/4 v + 1/8 (b₀ + b₁)`; vertices on non-manifold edges or with more than two boundary
    /// neighbours stay put (creases).
    Loop,
}

/// 1-to-4 subdivision of every triangle: face `(a, b, c)` becomes `(a, m_ab, m_ca)`,
/// `(m_ab, b, m_bc)`, `(m_ca, m_bc, c)`, `(m_ab, m_bc, m_ca)` in that order, so orientation is
/// kept and face `4f + k` lies inside input face `f`.
///
/// The output has `V + E` vertices (the first `V` are the input vertices, then one per
/// undirected edge in order of the sorted endpoint pair) and `4F` faces. Works on any soup
/// (open, non-manifold, several components). The subdivision of a valid
/// [`crate::HalfedgeMesh`] is valid, with the same χ and genus, unless two faces share all
/// three vertices (a two-face "pillow", which [`crate::clean()`] removes as a duplicate): their
/// corner triangles would coincide.
///
/// # Panics
/// If a triangle index is out of range (clean the soup first).
#[must_use]
pub fn subdivide(soup: &TriangleSoup, scheme: Subdivision) -> TriangleSoup {
    let nv = soup.positions.len();
    let p = &soup.positions;
    for t in &soup.triangles {
        assert!(
            t.iter().all(|&v| (v as usize) < nv),
            "subdivide: triangle index out of range"
        );
    }
    // (lo, hi, side = 3f + i), sorted, so the sides of one edge are adjacent.
    let sides = crate::mesh::sorted_sides(&soup.triangles, nv);
    let opposite = |side: u32| soup.triangles[(side / 3) as usize][((side % 3 + 2) % 3) as usize];
    let mut side_edge = vec![0u32; sides.len()];
    let mut positions = p.clone();
    // Per old vertex: neighbour count and sum, boundary neighbour count and sum, crease flag.
    let mut n_nb = vec![0usize; nv];
    let mut sum_nb = vec![[0.0f64; 3]; nv];
    let mut n_bd = vec![0usize; nv];
    let mut sum_bd = vec![[0.0f64; 3]; nv];
    let mut crease = vec![false; nv];
    let mut s = 0;
    while s < sides.len() {
        let mut e = s + 1;
        while e < sides.len() && sides[e].0 == sides[s].0 && sides[e].1 == sides[s].1 {
            e += 1;
        }
        let (a, b) = (sides[s].0 as usize, sides[s].1 as usize);
        let edge_vertex = positions.len() as u32;
        for side in &sides[s..e] {
            side_edge[side.2 as usize] = edge_vertex;
        }
        let mid = std::array::from_fn(|k| 0.5 * (p[a][k] + p[b][k]));
        let new = match (scheme, e - s) {
            (Subdivision::Loop, 2) => {
                let (c, d) = (
                    opposite(sides[s].2) as usize,
                    opposite(sides[s + 1].2) as usize,
                );
                std::array::from_fn(|k| 0.375 * (p[a][k] + p[b][k]) + 0.125 * (p[c][k] + p[d][k]))
            }
            _ => mid,
        };
        positions.push(new);
        for (v, w) in [(a, b), (b, a)] {
            n_nb[v] += 1;
            for k in 0..3 {
                sum_nb[v][k] += p[w][k];
            }
            match e - s {
                1 => {
                    n_bd[v] += 1;
                    for k in 0..3 {
                        sum_bd[v][k] += p[w][k];
                    }
                }
                2 => {}
                _ => crease[v] = true,
            }
        }
        s = e;
    }

    if scheme == Subdivision::Loop {
        for v in 0..nv {
            if n_nb[v] == 0 || crease[v] {
                continue;
            }
            positions[v] = match n_bd[v] {
                0 => {
                    let n = n_nb[v] as f64;
                    let c = 0.375 + 0.25 * (2.0 * PI / n).cos();
                    let beta = (0.625 - c * c) / n;
                    std::array::from_fn(|k| (1.0 - n * beta) * p[v][k] + beta * sum_nb[v][k])
                }
                2 => std::array::from_fn(|k| 0.75 * p[v][k] + 0.125 * sum_bd[v][k]),
                _ => p[v],
            };
        }
    }

    let mut triangles = Vec::with_capacity(4 * soup.triangles.len());
    for (f, t) in soup.triangles.iter().enumerate() {
        let m_ab = side_edge[3 * f];
        let m_bc = side_edge[3 * f + 1];
        let m_ca = side_edge[3 * f + 2];
        triangles.push([t[0], m_ab, m_ca]);
        triangles.push([m_ab, t[1], m_bc]);
        triangles.push([m_ca, m_bc, t[2]]);
        triangles.push([m_ab, m_bc, m_ca]);
    }
    TriangleSoup::new(positions, triangles)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn splitmix_is_reproducible_and_in_range() {
        let mut a = SplitMix64(7);
        let mut b = SplitMix64(7);
        for _ in 0..100 {
            let x = a.next_f64();
            assert_eq!(x, b.next_f64());
            assert!((0.0..1.0).contains(&x));
        }
        // First output of SplitMix64 seeded with 0 (reference value of the published algorithm).
        assert_eq!(SplitMix64(0).next_u64(), 0xE220_A839_7B1D_CDAF);
    }

    #[test]
    fn subdivided_faces_keep_orientation() {
        let s = subdivide(&tetrahedron(), Subdivision::Midpoint);
        assert_eq!(s.positions.len(), 4 + 6);
        assert_eq!(s.triangles.len(), 16);
        assert_eq!(s.triangles[0], [0, 4, 5]);
    }
}
