//! Deterministic test meshes: the halfedge crate's generators plus an octahedron, and helpers
//! (area, edge count, perturbation) computed independently of the crate under test. Shared by
//! the integration tests and the benchmark (`#[path]`).
#![allow(dead_code)]

use imseg_halfedge::{TriangleSoup, generators};

/// `(positions, triangles)`, libigl's `(V, F)`.
pub type Mesh = (Vec<[f64; 3]>, Vec<[u32; 3]>);

/// Regular tetrahedron inscribed in the cube `[-1, 1]³` (halfedge generator).
pub fn tetrahedron() -> Mesh {
    soup(generators::tetrahedron())
}

/// Unit icosphere, `#V = 10·4^level + 2` (halfedge generator).
pub fn icosphere(level: u32) -> Mesh {
    soup(generators::icosphere(level))
}

/// Flat `nx` by `ny` grid on `[0, w] × [0, h]`, cells split along the diagonal from their
/// lower-left corner, interior vertices jittered by up to `jitter` cells (halfedge generator;
/// `jitter < 0.25` keeps every triangle facing +z).
pub fn grid(nx: usize, ny: usize, w: f64, h: f64, jitter: f64, seed: u64) -> Mesh {
    soup(generators::grid(nx, ny, w, h, jitter, seed))
}

/// Torus with radii `big`, `small` and `n_major × n_minor` quads (halfedge generator).
pub fn torus(big: f64, small: f64, n_major: usize, n_minor: usize) -> Mesh {
    soup(generators::torus(big, small, n_major, n_minor))
}

/// Regular octahedron with vertices `±e_i`.
pub fn octahedron() -> Mesh {
    soup(generators::octahedron())
}

fn soup(s: TriangleSoup) -> Mesh {
    (s.positions, s.triangles)
}

/// Moves every vertex by up to `amount` in each coordinate (deterministic pseudo-random).
pub fn perturb(mesh: &mut Mesh, amount: f64, seed: u64) {
    let mut rng = SplitMix(seed);
    for q in &mut mesh.0 {
        for c in q.iter_mut() {
            *c += amount * (2.0 * rng.unit() - 1.0);
        }
    }
}

/// Total area by cross products, independent of the crate under test.
pub fn surface_area(mesh: &Mesh) -> f64 {
    mesh.1
        .iter()
        .map(|t| {
            let [a, b, c] = t.map(|v| mesh.0[v as usize]);
            let u = [b[0] - a[0], b[1] - a[1], b[2] - a[2]];
            let v = [c[0] - a[0], c[1] - a[1], c[2] - a[2]];
            let x = [
                u[1] * v[2] - u[2] * v[1],
                u[2] * v[0] - u[0] * v[2],
                u[0] * v[1] - u[1] * v[0],
            ];
            0.5 * (x[0] * x[0] + x[1] * x[1] + x[2] * x[2]).sqrt()
        })
        .sum()
}

/// Number of undirected edges of a triangle list.
pub fn n_edges(triangles: &[[u32; 3]]) -> usize {
    let mut e: Vec<(u32, u32)> = triangles
        .iter()
        .flat_map(|t| (0..3).map(move |k| (t[k].min(t[(k + 1) % 3]), t[k].max(t[(k + 1) % 3]))))
        .collect();
    e.sort_unstable();
    e.dedup();
    e.len()
}

/// SplitMix64, a tiny seeded generator so the meshes need no dependency.
pub struct SplitMix(pub u64);

impl SplitMix {
    pub fn next_u64(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }

    /// Uniform in `[0, 1)`.
    pub fn unit(&mut self) -> f64 {
        (self.next_u64() >> 11) as f64 / (1u64 << 53) as f64
    }
}
