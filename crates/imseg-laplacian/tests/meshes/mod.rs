//! Small deterministic test meshes, written out here so the tests do not depend on another
//! crate's generators. Shared by the integration tests and the benchmark (`#[path]`).
#![allow(dead_code)]

use std::collections::BTreeMap;

/// `(positions, triangles)`, libigl's `(V, F)`.
pub type Mesh = (Vec<[f64; 3]>, Vec<[u32; 3]>);

/// Regular tetrahedron inscribed in the cube `[-1, 1]³`, outward orientation; edge `2√2`.
pub fn tetrahedron() -> Mesh {
    (
        vec![
            [1.0, 1.0, 1.0],
            [1.0, -1.0, -1.0],
            [-1.0, 1.0, -1.0],
            [-1.0, -1.0, 1.0],
        ],
        vec![[0, 1, 2], [0, 3, 1], [0, 2, 3], [1, 3, 2]],
    )
}

/// Regular octahedron with vertices `±e_i`.
pub fn octahedron() -> Mesh {
    let p = vec![
        [1.0, 0.0, 0.0],
        [-1.0, 0.0, 0.0],
        [0.0, 1.0, 0.0],
        [0.0, -1.0, 0.0],
        [0.0, 0.0, 1.0],
        [0.0, 0.0, -1.0],
    ];
    let t = vec![
        [0, 2, 4],
        [2, 1, 4],
        [1, 3, 4],
        [3, 0, 4],
        [2, 0, 5],
        [1, 2, 5],
        [3, 1, 5],
        [0, 3, 5],
    ];
    (p, t)
}

/// Unit icosphere: an icosahedron subdivided 1-to-4 `level` times, projected to the sphere.
/// `#V = 10·4^level + 2`, `#F = 20·4^level`.
pub fn icosphere(level: u32) -> Mesh {
    let g = (1.0 + 5f64.sqrt()) / 2.0;
    let mut p: Vec<[f64; 3]> = vec![
        [-1.0, g, 0.0],
        [1.0, g, 0.0],
        [-1.0, -g, 0.0],
        [1.0, -g, 0.0],
        [0.0, -1.0, g],
        [0.0, 1.0, g],
        [0.0, -1.0, -g],
        [0.0, 1.0, -g],
        [g, 0.0, -1.0],
        [g, 0.0, 1.0],
        [-g, 0.0, -1.0],
        [-g, 0.0, 1.0],
    ];
    let mut t: Vec<[u32; 3]> = vec![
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
    for _ in 0..level {
        let mut mid: BTreeMap<(u32, u32), u32> = BTreeMap::new();
        let mut next = Vec::with_capacity(t.len() * 4);
        for f in &t {
            let mut m = [0u32; 3];
            for k in 0..3 {
                let (a, b) = (f[k], f[(k + 1) % 3]);
                let key = (a.min(b), a.max(b));
                m[k] = *mid.entry(key).or_insert_with(|| {
                    let (pa, pb) = (p[a as usize], p[b as usize]);
                    p.push([
                        0.5 * (pa[0] + pb[0]),
                        0.5 * (pa[1] + pb[1]),
                        0.5 * (pa[2] + pb[2]),
                    ]);
                    (p.len() - 1) as u32
                });
            }
            next.push([f[0], m[0], m[2]]);
            next.push([f[1], m[1], m[0]]);
            next.push([f[2], m[2], m[1]]);
            next.push([m[0], m[1], m[2]]);
        }
        t = next;
    }
    for q in &mut p {
        let r = (q[0] * q[0] + q[1] * q[1] + q[2] * q[2]).sqrt();
        *q = [q[0] / r, q[1] / r, q[2] / r];
    }
    (p, t)
}

/// Flat `nx` by `ny` grid of squares on `[0, w] × [0, h]` (z = 0), each split along the
/// diagonal from its lower-left corner. With `jitter > 0` the interior vertices move by up to
/// `jitter` cell sizes in x and y (deterministic pseudo-random), which makes obtuse triangles
/// and negative weights. `#V = (nx+1)(ny+1)`, `#F = 2 nx ny`.
pub fn grid(nx: usize, ny: usize, w: f64, h: f64, jitter: f64, seed: u64) -> Mesh {
    let mut rng = SplitMix(seed);
    let (dx, dy) = (w / nx as f64, h / ny as f64);
    let mut p = Vec::with_capacity((nx + 1) * (ny + 1));
    for j in 0..=ny {
        for i in 0..=nx {
            let mut q = [i as f64 * dx, j as f64 * dy, 0.0];
            if i > 0 && i < nx && j > 0 && j < ny {
                q[0] += jitter * dx * (2.0 * rng.unit() - 1.0);
                q[1] += jitter * dy * (2.0 * rng.unit() - 1.0);
            }
            p.push(q);
        }
    }
    let id = |i: usize, j: usize| (j * (nx + 1) + i) as u32;
    let mut t = Vec::with_capacity(2 * nx * ny);
    for j in 0..ny {
        for i in 0..nx {
            t.push([id(i, j), id(i + 1, j), id(i + 1, j + 1)]);
            t.push([id(i, j), id(i + 1, j + 1), id(i, j + 1)]);
        }
    }
    (p, t)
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
