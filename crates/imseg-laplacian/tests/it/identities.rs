//! Identity and reference tests for the operators: each asserts a property that holds exactly
//! (up to the stated rounding) for the true discrete operator.

use crate::meshes;

use imseg_halfedge::{FaceId, HalfedgeMesh, ManifoldMesh, VertexId};
use imseg_laplacian::{
    LaplacianConfig, LaplacianError, MassKind, combinatorial_laplacian, cotan_laplacian,
    cotan_laplacian_with, mass_matrix, mass_matrix_csr, mass_matrix_with, max_asymmetry,
    max_row_sum, mesh_operators, operators, paper_operator, shifted_stiffness,
};
use meshes::{
    Mesh, SplitMix, grid, icosphere, n_edges, octahedron, perturb, surface_area, tetrahedron, torus,
};
use sprs::CsMat;

// The reason for each tolerance is given at the call site.
use imseg_testkit::assert_close;

fn entry(l: &CsMat<f64>, i: usize, j: usize) -> f64 {
    *l.get(i, j).unwrap_or_else(|| panic!("no entry ({i}, {j})"))
}

fn quad_form(l: &CsMat<f64>, x: &[f64]) -> f64 {
    let mut s = 0.0;
    for (i, row) in l.outer_iterator().enumerate() {
        for (j, &v) in row.iter() {
            s += x[i] * v * x[j];
        }
    }
    s
}

fn max_abs_diag(l: &CsMat<f64>) -> f64 {
    (0..l.rows())
        .map(|i| entry(l, i, i).abs())
        .fold(0.0, f64::max)
}

/// The meshes most identities run on: closed, open, regular and irregular.
fn corpus() -> Vec<(&'static str, Mesh)> {
    let mut bumpy = icosphere(3);
    perturb(&mut bumpy, 0.02, 7);
    vec![
        ("tetrahedron", tetrahedron()),
        ("octahedron", octahedron()),
        ("icosphere2", icosphere(2)),
        ("bumpy icosphere3", bumpy),
        ("torus", torus(1.0, 0.3, 16, 9)),
        ("grid", grid(7, 5, 2.0, 1.0, 0.0, 0)),
        ("jittered grid", grid(12, 9, 3.0, 2.0, 0.24, 11)),
    ]
}

#[test]
fn stiffness_is_exactly_symmetric() {
    for (name, (p, t)) in corpus() {
        let l = cotan_laplacian(&p, &t).unwrap();
        assert!(l.is_csr(), "{name}");
        assert_eq!(max_asymmetry(&l), 0.0, "{name}: asymmetric");
        for row in l.outer_iterator() {
            assert!(
                row.indices().windows(2).all(|w| w[0] < w[1]),
                "{name}: unsorted row"
            );
        }
    }
}

#[test]
fn constants_are_in_the_kernel() {
    for (name, (p, t)) in corpus() {
        let l = cotan_laplacian(&p, &t).unwrap();
        // One rounding per addend of a row sum: a few ulps of the largest entry.
        assert!(
            max_row_sum(&l) <= 1e-12 * max_abs_diag(&l),
            "{name}: ||L 1|| = {:e}",
            max_row_sum(&l)
        );
    }
}

#[test]
fn nnz_is_vertices_plus_twice_edges() {
    for (name, (p, t)) in corpus() {
        let l = cotan_laplacian(&p, &t).unwrap();
        let e = n_edges(&t);
        assert_eq!(l.nnz(), p.len() + 2 * e, "{name}");
        let mesh = HalfedgeMesh::from_triangles(p.len(), &t).unwrap();
        assert_eq!(mesh.n_edges(), e, "{name}");
        if mesh.is_closed() {
            // Closed triangle meshes: 2E = 3F.
            assert_eq!(2 * e, 3 * t.len(), "{name}");
        }
    }
    // The 2x2 grid's diagonals have opposite right angles: weight exactly 0, still stored.
    let (p, t) = grid(1, 1, 1.0, 1.0, 0.0, 0);
    let l = cotan_laplacian(&p, &t).unwrap();
    assert_eq!(l.nnz(), 4 + 2 * 5);
    assert_eq!(entry(&l, 0, 3), 0.0);
}

#[test]
fn mass_sums_to_surface_area_for_both_kinds() {
    for (name, mesh) in corpus() {
        let area = surface_area(&mesh);
        for kind in [MassKind::Voronoi, MassKind::Barycentric] {
            let m = mass_matrix(&mesh.0, &mesh.1, kind).unwrap();
            assert_eq!(m.len(), mesh.0.len());
            assert!(m.iter().all(|&x| x > 0.0), "{name} {kind:?}");
            // Summing #F positive terms: relative error a few ulps per term.
            assert_close(m.iter().sum(), area, 0.0, 1e-12, name);
        }
    }
}

#[test]
fn uniform_scale_leaves_l_and_scales_m_by_s_squared() {
    let mut mesh = icosphere(2);
    perturb(&mut mesh, 0.05, 3);
    let s = 3.7;
    let scaled: Vec<[f64; 3]> = mesh.0.iter().map(|q| q.map(|c| c * s)).collect();
    let l = cotan_laplacian(&mesh.0, &mesh.1).unwrap();
    let ls = cotan_laplacian(&scaled, &mesh.1).unwrap();
    assert_eq!(l.indices(), ls.indices());
    let scale = max_abs_diag(&l);
    for (a, b) in l.data().iter().zip(ls.data()) {
        // Cotangents are ratios of products of scaled lengths: a few ulps each.
        assert_close(*b, *a, 1e-13 * scale, 0.0, "L under scale");
    }
    for kind in [MassKind::Voronoi, MassKind::Barycentric] {
        let m = mass_matrix(&mesh.0, &mesh.1, kind).unwrap();
        let ms = mass_matrix(&scaled, &mesh.1, kind).unwrap();
        for (a, b) in m.iter().zip(&ms) {
            assert_close(*b, a * s * s, 0.0, 1e-13, "M under scale");
        }
    }
}

#[test]
fn equilateral_triangle_by_hand() {
    // Side 2, area √3, every angle 60° with cot = 1/√3.
    let r3 = 3f64.sqrt();
    let p = [[0.0, 0.0, 0.0], [2.0, 0.0, 0.0], [1.0, r3, 0.0]];
    let t = [[0, 1, 2]];
    let l = cotan_laplacian(&p, &t).unwrap();
    for i in 0..3 {
        for j in 0..3 {
            // Boundary edges: a single cotangent, halved.
            let want = if i == j { 1.0 / r3 } else { -0.5 / r3 };
            assert_close(entry(&l, i, j), want, 1e-15, 0.0, "equilateral L");
        }
    }
    for kind in [MassKind::Voronoi, MassKind::Barycentric] {
        let m = mass_matrix(&p, &t, kind).unwrap();
        for x in m {
            // The Voronoi region of an equilateral corner is a third of the triangle.
            assert_close(x, r3 / 3.0, 1e-15, 0.0, "equilateral M");
        }
    }
}

#[test]
fn obtuse_and_acute_triangles_by_hand() {
    // Obtuse at v2: cot = −3/4 there and 2 at v0, v1; area 2.
    let p = [[0.0, 0.0, 0.0], [4.0, 0.0, 0.0], [2.0, 1.0, 0.0]];
    let t = [[0, 1, 2]];
    let (l, report) = cotan_laplacian_with(&p, &t, &LaplacianConfig::default()).unwrap();
    assert_close(
        entry(&l, 0, 1),
        3.0 / 8.0,
        1e-15,
        0.0,
        "L01 (negative weight)",
    );
    assert_close(entry(&l, 0, 2), -1.0, 1e-15, 0.0, "L02");
    assert_close(entry(&l, 1, 2), -1.0, 1e-15, 0.0, "L12");
    assert_close(entry(&l, 2, 2), 2.0, 1e-15, 0.0, "L22");
    assert_close(entry(&l, 0, 0), 1.0 - 3.0 / 8.0, 1e-15, 0.0, "L00");
    assert_eq!(report.n_negative_weights, 1);
    let m = mass_matrix(&p, &t, MassKind::Voronoi).unwrap();
    // Mixed Voronoi: area/2 at the obtuse corner, area/4 at the others.
    assert_close(m[0], 0.5, 1e-15, 0.0, "M0");
    assert_close(m[1], 0.5, 1e-15, 0.0, "M1");
    assert_close(m[2], 1.0, 1e-15, 0.0, "M2");
    let b = mass_matrix(&p, &t, MassKind::Barycentric).unwrap();
    assert!(b.iter().all(|&x| (x - 2.0 / 3.0).abs() < 1e-15));

    // Acute: cot 1/2 at v0 and v1, 3/4 at v2; sides² 5, 5, 4; Voronoi
    // v0 = (4·3/4 + 5·1/2)/8 = 11/16, v1 the same, v2 = (5·1/2 + 5·1/2)/8 = 5/8.
    let p = [[0.0, 0.0, 0.0], [2.0, 0.0, 0.0], [1.0, 2.0, 0.0]];
    let m = mass_matrix(&p, &t, MassKind::Voronoi).unwrap();
    assert_close(m[0], 11.0 / 16.0, 1e-15, 0.0, "acute M0");
    assert_close(m[1], 11.0 / 16.0, 1e-15, 0.0, "acute M1");
    assert_close(m[2], 5.0 / 8.0, 1e-15, 0.0, "acute M2");

    // Right isosceles: the right corner gets area/2 by either rule.
    let p = [[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0]];
    let m = mass_matrix(&p, &t, MassKind::Voronoi).unwrap();
    assert_close(m[0], 0.25, 1e-15, 0.0, "right M0");
    assert_close(m[1], 0.125, 1e-15, 0.0, "right M1");
}

#[test]
fn boundary_edges_get_a_single_cotangent() {
    // Unit squares split along (i,j)-(i+1,j+1): on the bottom boundary the edge
    // (i,j)-(i+1,j) sees only the 45° corner at (i+1,j+1): weight cot 45°/2 = 1/2. The left
    // boundary edge (0,j)-(0,j+1) sees only the 45° corner at (1,j+1).
    let nx = 4;
    let (p, t) = grid(nx, 3, 4.0, 3.0, 0.0, 0);
    let l = cotan_laplacian(&p, &t).unwrap();
    for i in 0..nx {
        assert_close(entry(&l, i, i + 1), -0.5, 1e-15, 0.0, "bottom edge");
    }
    let id = |i: usize, j: usize| j * (nx + 1) + i;
    for j in 0..3 {
        assert_close(
            entry(&l, id(0, j), id(0, j + 1)),
            -0.5,
            1e-15,
            0.0,
            "left edge",
        );
    }
    // An interior horizontal edge sees two 45° corners.
    assert_close(
        entry(&l, id(1, 1), id(2, 1)),
        -1.0,
        1e-15,
        0.0,
        "interior edge",
    );
    // Corner (0,0) has the bottom and left boundary edges and the zero-weight diagonal.
    assert_close(entry(&l, 0, 0), 1.0, 1e-15, 0.0, "corner diagonal");
}

#[test]
fn quadratic_form_is_nonnegative_and_matches_edge_sum() {
    let mut rng = SplitMix(2024);
    for (name, (p, t)) in corpus() {
        let l = cotan_laplacian(&p, &t).unwrap();
        for _ in 0..20 {
            let x: Vec<f64> = (0..p.len()).map(|_| 2.0 * rng.unit() - 1.0).collect();
            let q = quad_form(&l, &x);
            // xᵀLx = Σ_edges w_ij (x_i − x_j)², with w_ij = −L_ij (possibly negative).
            let mut edge_sum = 0.0;
            let mut abs_sum = 0.0;
            for (i, row) in l.outer_iterator().enumerate() {
                for (j, &v) in row.iter().filter(|(j, _)| *j > i) {
                    edge_sum += -v * (x[i] - x[j]).powi(2);
                    abs_sum += v.abs() * (x[i] - x[j]).powi(2);
                }
            }
            assert_close(q, edge_sum, 1e-12 * abs_sum, 0.0, name);
            assert!(q >= -1e-12 * abs_sum, "{name}: xᵀLx = {q}");
        }
    }
}

#[test]
fn dirichlet_energy_of_linear_functions_is_area() {
    // For piecewise-linear f, ∫_T |∇f|² = ½ Σ_k cot θ_k (f_i − f_j)² (edge ij opposite k),
    // so ∫|∇f|² = Σ_edges (cot α + cot β)/2 (f_i − f_j)² = fᵀLf with our L (no ½). A linear
    // f = a·x + b·y on a flat mesh is reproduced exactly, so fᵀLf = (a² + b²)·area.
    let (p, t) = grid(10, 8, 3.0, 2.0, 0.24, 5);
    let l = cotan_laplacian(&p, &t).unwrap();
    let area = surface_area(&(p.clone(), t.clone()));
    let fx: Vec<f64> = p.iter().map(|q| q[0]).collect();
    assert_close(quad_form(&l, &fx), area, 0.0, 1e-12, "x");
    let f: Vec<f64> = p.iter().map(|q| 2.0 * q[0] - 0.5 * q[1] + 7.0).collect();
    assert_close(quad_form(&l, &f), 4.25 * area, 0.0, 1e-12, "2x - y/2 + 7");
}

#[test]
fn slivers_and_degenerate_triangles_stay_finite() {
    // A strip with a needle, a cap (vertex nearly on the opposite edge), an exactly collinear
    // triangle and a triangle with two coincident vertices.
    let p = vec![
        [0.0, 0.0, 0.0],
        [1.0, 0.0, 0.0],
        [0.5, 1e-14, 0.0],
        [2.0, 0.0, 0.0],
        [1.0, 1.0, 0.0],
        [1.0, 1.0, 0.0],
        [3.0, 1e-300, 0.0],
    ];
    let t = vec![
        [0, 1, 2],
        [1, 3, 6],
        [1, 4, 5],
        [0, 1, 4],
        [1, 3, 4],
        [0, 2, 4],
    ];
    for config in [LaplacianConfig::default(), {
        let mut c = LaplacianConfig::default();
        c.mollify_factor = 0.0;
        c
    }] {
        let (l, report) = cotan_laplacian_with(&p, &t, &config).unwrap();
        assert!(l.data().iter().all(|v| v.is_finite()), "{report:?}");
        let mut rng = SplitMix(5);
        let abs_sum: f64 = l.data().iter().map(|v| v.abs()).sum();
        for _ in 0..50 {
            let x: Vec<f64> = (0..p.len()).map(|_| 2.0 * rng.unit() - 1.0).collect();
            assert!(quad_form(&l, &x) >= -1e-12 * abs_sum, "not PSD: {report:?}");
        }
        assert_eq!(max_asymmetry(&l), 0.0);
        assert!(max_row_sum(&l) <= 1e-12 * max_abs_diag(&l));
        assert!(
            l.data()
                .iter()
                .all(|v| v.abs() <= 2.0 * 4.0 * config.cot_bound),
            "bounded weights"
        );
        let mass = mass_matrix_with(&p, &t, MassKind::Voronoi, &config);
        if config.mollify_factor > 0.0 {
            let (m, mr) = mass.unwrap();
            assert!(m.iter().all(|v| v.is_finite() && *v > 0.0));
            assert!(report.mollify_delta > 0.0, "{report:?}");
            assert_eq!(mr.mollify_delta, report.mollify_delta);
        } else {
            // v5 lies only in the triangle where it coincides with v4: zero area, zero mass.
            assert_eq!(
                mass.unwrap_err(),
                LaplacianError::ZeroMass {
                    vertex: VertexId::new(5)
                }
            );
            assert!(report.n_clamped > 0, "{report:?}");
            assert_eq!(report.mollify_delta, 0.0);
            assert!(report.n_zero_area_faces >= 1);
        }
    }
}

#[test]
fn fan_of_ten_thousand_triangles_stays_finite() {
    // Centre vertex 0 and a ring of n rim vertices: the centre angle is 2π/n, cot ≈ n/2π.
    let n = 10_000;
    let mut p = vec![[0.0, 0.0, 0.0]];
    for k in 0..n {
        let a = std::f64::consts::TAU * k as f64 / n as f64;
        p.push([a.cos(), a.sin(), 0.0]);
    }
    let t: Vec<[u32; 3]> = (0..n)
        .map(|k| [0, 1 + k as u32, 1 + ((k + 1) % n) as u32])
        .collect();
    let (l, report) = cotan_laplacian_with(&p, &t, &LaplacianConfig::default()).unwrap();
    assert_eq!(report.n_clamped, 0);
    assert!(l.data().iter().all(|v| v.is_finite()));
    assert_eq!(l.nnz(), (n + 1) + 2 * (2 * n));
    assert!(max_row_sum(&l) <= 1e-12 * max_abs_diag(&l));
    // Each spoke sees two base angles (π − 2π/n)/2, cot = tan(π/n); halved and summed.
    let spoke = -(std::f64::consts::PI / n as f64).tan();
    assert_close(entry(&l, 0, 1), spoke, 0.0, 1e-9, "spoke weight");
    let m = mass_matrix(&p, &t, MassKind::Voronoi).unwrap();
    let polygon = 0.5 * n as f64 * (std::f64::consts::TAU / n as f64).sin();
    assert_close(m.iter().sum(), polygon, 0.0, 1e-12, "fan area");
}

#[test]
fn paper_operator_is_symmetrized_m_inverse_l() {
    let mut mesh = icosphere(1);
    perturb(&mut mesh, 0.05, 9);
    let l = cotan_laplacian(&mesh.0, &mesh.1).unwrap();
    let m = mass_matrix(&mesh.0, &mesh.1, MassKind::Voronoi).unwrap();
    let a = paper_operator(&l, &m);
    assert_eq!(max_asymmetry(&a), 0.0);
    assert_eq!(a.indices(), l.indices());
    let n = l.rows();
    let dense_l = l.to_dense();
    for i in 0..n {
        for j in 0..n {
            let ml = dense_l[[i, j]] / m[i];
            let mlt = dense_l[[j, i]] / m[j];
            let want = 0.5 * (ml + mlt);
            let got = a.get(i, j).copied().unwrap_or(0.0);
            assert_close(got, want, 0.0, 1e-14, "paper operator");
        }
    }
}

#[test]
fn combinatorial_laplacian_is_degree_minus_adjacency() {
    for (name, (p, t)) in corpus() {
        let g = combinatorial_laplacian(p.len(), &t).unwrap();
        assert_eq!(max_asymmetry(&g), 0.0);
        assert_eq!(max_row_sum(&g), 0.0, "{name}");
        assert_eq!(g.nnz(), p.len() + 2 * n_edges(&t));
        assert!(g.data().iter().all(|&v| v == -1.0 || v >= 2.0));
    }
    let (p, t) = octahedron();
    let g = combinatorial_laplacian(p.len(), &t).unwrap();
    assert!((0..6).all(|i| entry(&g, i, i) == 4.0));
    assert_eq!(entry(&g, 0, 2), -1.0);
    assert!(g.get(0, 1).is_none(), "antipodal vertices are not adjacent");
}

/// A naive dense assembly from angles (atan2, not the crate's dot/cross path).
fn dense_reference(p: &[[f64; 3]], t: &[[u32; 3]]) -> Vec<Vec<f64>> {
    let n = p.len();
    let mut l = vec![vec![0.0; n]; n];
    for f in t {
        for k in 0..3 {
            let (a, b, c) = (
                f[k] as usize,
                f[(k + 1) % 3] as usize,
                f[(k + 2) % 3] as usize,
            );
            let u: Vec<f64> = (0..3).map(|d| p[b][d] - p[a][d]).collect();
            let v: Vec<f64> = (0..3).map(|d| p[c][d] - p[a][d]).collect();
            let d = u[0] * v[0] + u[1] * v[1] + u[2] * v[2];
            let x = [
                u[1] * v[2] - u[2] * v[1],
                u[2] * v[0] - u[0] * v[2],
                u[0] * v[1] - u[1] * v[0],
            ];
            let s = (x[0] * x[0] + x[1] * x[1] + x[2] * x[2]).sqrt();
            let w = 0.5 / s.atan2(d).tan();
            l[b][c] -= w;
            l[c][b] -= w;
            l[b][b] += w;
            l[c][c] += w;
        }
    }
    l
}

#[test]
fn matches_naive_dense_assembly() {
    let mut sphere = icosphere(2);
    perturb(&mut sphere, 0.04, 21);
    for (name, (p, t)) in [("sphere", sphere), ("grid", grid(6, 6, 1.0, 1.5, 0.24, 4))] {
        let l = cotan_laplacian(&p, &t).unwrap();
        let r = dense_reference(&p, &t);
        let scale = max_abs_diag(&l);
        for i in 0..p.len() {
            for j in 0..p.len() {
                let got = l.get(i, j).copied().unwrap_or(0.0);
                // tan(atan2) loses a few ulps relative to dot/|cross|.
                assert_close(got, r[i][j], 1e-12 * scale, 0.0, name);
            }
        }
    }
}

#[test]
fn parallel_and_serial_give_identical_bits() {
    let mut mesh = icosphere(5);
    perturb(&mut mesh, 1e-3, 1);
    let par = LaplacianConfig::default();
    let mut ser = LaplacianConfig::default();
    ser.parallel = false;
    assert!(mesh.1.len() >= imseg_laplacian::PARALLEL_MIN_FACES);
    let (a, _) = cotan_laplacian_with(&mesh.0, &mesh.1, &par).unwrap();
    let (b, _) = cotan_laplacian_with(&mesh.0, &mesh.1, &ser).unwrap();
    assert_eq!(a, b);
    let ma = mass_matrix_with(&mesh.0, &mesh.1, MassKind::Voronoi, &par).unwrap();
    let mb = mass_matrix_with(&mesh.0, &mesh.1, MassKind::Voronoi, &ser).unwrap();
    assert_eq!(ma, mb);
}

#[test]
fn bad_input_gives_named_errors() {
    let (mut p, t) = tetrahedron();
    p[2][1] = f64::NAN;
    assert_eq!(
        cotan_laplacian(&p, &t).unwrap_err(),
        LaplacianError::NonFinite {
            vertex: VertexId::new(2)
        }
    );
    let (p, mut t) = tetrahedron();
    t[3][1] = 9;
    let err = LaplacianError::IndexOutOfRange {
        face: FaceId::new(3),
        index: 9,
        n_vertices: 4,
    };
    assert_eq!(cotan_laplacian(&p, &t).unwrap_err(), err);
    assert_eq!(mass_matrix(&p, &t, MassKind::Voronoi).unwrap_err(), err);
    assert_eq!(combinatorial_laplacian(4, &t).unwrap_err(), err);
    assert_eq!(
        err.to_string(),
        "face f3 refers to vertex index 9, but there are only 4 vertices"
    );

    // An unreferenced vertex: L has a zero row (diagonal only), M is an error.
    let (mut p, t) = tetrahedron();
    p.push([5.0, 5.0, 5.0]);
    let l = cotan_laplacian(&p, &t).unwrap();
    assert_eq!(l.nnz(), 5 + 12);
    assert_eq!(entry(&l, 4, 4), 0.0);
    assert_eq!(
        mass_matrix_csr(&p, &t, MassKind::Barycentric).unwrap_err(),
        LaplacianError::ZeroMass {
            vertex: VertexId::new(4)
        }
    );
}

#[test]
fn operators_match_the_separate_constructions() {
    let mut mesh = icosphere(3);
    perturb(&mut mesh, 0.03, 17);
    let config = LaplacianConfig::default();
    let ops = operators(&mesh.0, &mesh.1, MassKind::Voronoi, &config).unwrap();
    let (l, report) = cotan_laplacian_with(&mesh.0, &mesh.1, &config).unwrap();
    let (m, _) = mass_matrix_with(&mesh.0, &mesh.1, MassKind::Voronoi, &config).unwrap();
    assert_eq!(ops.stiffness, l);
    assert_eq!(ops.mass, m);
    assert_eq!(ops.report, report);
    // The validated mesh's entry point skips the input check and gives the same operators
    // (a positions/mesh mismatch, which the halfedge entry point refused, cannot be built).
    let manifold = ManifoldMesh::new(mesh.0.clone(), mesh.1.clone()).unwrap();
    let on_mesh = mesh_operators(&manifold, MassKind::Voronoi, &config).unwrap();
    assert_eq!(on_mesh.stiffness, ops.stiffness);
    assert_eq!(on_mesh.mass, ops.mass);
    assert_eq!(on_mesh.report, ops.report);
    let (p, t) = tetrahedron();
    let ops = operators(&p, &t, MassKind::Barycentric, &config).unwrap();
    assert!((ops.mass.iter().sum::<f64>() - 8.0 * 3f64.sqrt()).abs() < 1e-12);
}

#[test]
fn coordinate_energy_is_twice_the_area() {
    // The tangential gradients of x, y, z form the projection onto each triangle's plane, whose
    // trace is 2: Σ_d ∫|∇x_d|² = 2·area exactly, on any mesh, closed or not.
    for (name, mesh) in corpus() {
        let l = cotan_laplacian(&mesh.0, &mesh.1).unwrap();
        let energy: f64 = (0..3)
            .map(|d| quad_form(&l, &mesh.0.iter().map(|q| q[d]).collect::<Vec<_>>()))
            .sum();
        assert_close(energy, 2.0 * surface_area(&mesh), 0.0, 1e-11, name);
    }
}

#[test]
fn sphere_harmonic_rayleigh_quotient_converges_at_second_order() {
    // f = xy is an l = 2 spherical harmonic: ∫|∇f|² / ∫f² = l(l+1) = 6 on the unit sphere.
    // The discrete quotient converges at O(h²): about 4x closer per subdivision level.
    let error = |level| {
        let (p, t) = icosphere(level);
        let l = cotan_laplacian(&p, &t).unwrap();
        let m = mass_matrix(&p, &t, MassKind::Voronoi).unwrap();
        let f: Vec<f64> = p.iter().map(|q| q[0] * q[1]).collect();
        let den: f64 = f.iter().zip(&m).map(|(a, w)| a * a * w).sum();
        (quad_form(&l, &f) / den - 6.0).abs()
    };
    let (e3, e4) = (error(3), error(4));
    assert!(e4 < 0.02 * 6.0, "level 4 error {e4}");
    assert!(
        e3 / e4 > 3.0 && e3 / e4 < 5.0,
        "error ratio {} ({e3}, {e4})",
        e3 / e4
    );
}

#[test]
fn random_soups_never_produce_non_finite_values() {
    // A seeded fuzz loop over small soups with snapped coordinates (so coincident and collinear
    // vertices are common) and repeated indices: every construction either succeeds with finite,
    // symmetric, zero-row-sum output or reports a named error.
    let mut rng = SplitMix(99);
    for case in 0..500 {
        let nv = 3 + (rng.next_u64() % 8) as usize;
        let nf = 1 + (rng.next_u64() % 12) as usize;
        let p: Vec<[f64; 3]> = (0..nv)
            .map(|_| [0; 3].map(|_: i32| (rng.next_u64() % 3) as f64 * 0.5))
            .collect();
        let t: Vec<[u32; 3]> = (0..nf)
            .map(|_| [0; 3].map(|_: i32| (rng.next_u64() % nv as u64) as u32))
            .collect();
        let mut config = LaplacianConfig::default();
        config.mollify_factor = if case % 2 == 0 { 1e-5 } else { 0.0 };
        let (l, _) = cotan_laplacian_with(&p, &t, &config).unwrap();
        assert!(l.data().iter().all(|v| v.is_finite()), "case {case}");
        assert_eq!(max_asymmetry(&l), 0.0, "case {case}");
        let abs_sum: f64 = l.data().iter().map(|v| v.abs()).sum();
        for _ in 0..10 {
            let x: Vec<f64> = (0..nv).map(|_| 2.0 * rng.unit() - 1.0).collect();
            assert!(
                quad_form(&l, &x) >= -1e-12 * abs_sum,
                "case {case}: not PSD"
            );
        }
        assert!(
            max_row_sum(&l) <= 1e-12 * max_abs_diag(&l).max(1.0),
            "case {case}"
        );
        for kind in [MassKind::Voronoi, MassKind::Barycentric] {
            match mass_matrix_with(&p, &t, kind, &config) {
                Ok((m, _)) => assert!(m.iter().all(|v| v.is_finite() && *v > 0.0)),
                Err(LaplacianError::ZeroMass { .. }) => {}
                Err(e) => panic!("case {case}: unexpected {e}"),
            }
        }
        let g = combinatorial_laplacian(nv, &t).unwrap();
        assert_eq!(max_row_sum(&g), 0.0);
    }
}

#[test]
fn shifted_stiffness_changes_only_the_diagonal() {
    let (p, t) = grid(5, 4, 1.0, 1.0, 0.2, 8);
    let l = cotan_laplacian(&p, &t).unwrap();
    let m = mass_matrix(&p, &t, MassKind::Voronoi).unwrap();
    let sigma = -0.75;
    let a = shifted_stiffness(&l, &m, sigma);
    assert_eq!(a.indices(), l.indices());
    assert_eq!(a.indptr(), l.indptr());
    for i in 0..p.len() {
        for j in 0..p.len() {
            let want =
                l.get(i, j).copied().unwrap_or(0.0) - if i == j { sigma * m[i] } else { 0.0 };
            assert_eq!(a.get(i, j).copied().unwrap_or(0.0), want);
        }
    }
    // σ < 0 makes A positive definite: xᵀAx = xᵀLx + |σ| xᵀMx > 0 for x = 1.
    let ones = vec![1.0; p.len()];
    assert!(quad_form(&a, &ones) > 0.0);
}

/// Identities that must hold on any clean mesh, checked on real scans.
fn check_real_mesh(name: &str, soup: &imseg_halfedge::TriangleSoup) {
    let cleaned = imseg_halfedge::clean(soup, &imseg_halfedge::CleanConfig::default())
        .unwrap_or_else(|e| panic!("{name}: clean failed: {e}"));
    let mesh = (
        cleaned.mesh.positions().to_vec(),
        cleaned.mesh.triangles().to_vec(),
    );
    let ops = operators(
        &mesh.0,
        &mesh.1,
        MassKind::Voronoi,
        &LaplacianConfig::default(),
    )
    .unwrap_or_else(|e| panic!("{name}: {e}"));
    let l = &ops.stiffness;
    assert_eq!(max_asymmetry(l), 0.0, "{name}");
    assert!(max_row_sum(l) <= 1e-12 * max_abs_diag(l), "{name}");
    assert_eq!(l.nnz(), mesh.0.len() + 2 * n_edges(&mesh.1), "{name}");
    let area = surface_area(&mesh);
    if ops.report.mollify_delta == 0.0 {
        assert_close(ops.mass.iter().sum(), area, 0.0, 1e-11, name);
        let energy: f64 = (0..3)
            .map(|d| quad_form(l, &mesh.0.iter().map(|q| q[d]).collect::<Vec<_>>()))
            .sum();
        assert_close(energy, 2.0 * area, 0.0, 1e-10, name);
    }
    eprintln!("{name}: {} vertices, {:?}", mesh.0.len(), ops.report);
}

#[test]
#[ignore = "needs ../shared/data (run with --include-ignored)"]
fn real_meshes_satisfy_the_identities() {
    let root = concat!(env!("CARGO_MANIFEST_DIR"), "/../..");
    let bundled = std::path::Path::new(root).join("data/cat.obj");
    let soup = imseg_halfedge::io::read_path(&bundled).unwrap();
    check_real_mesh("bundled cat", &soup);
    let shared = std::path::Path::new(root).join("../shared/data");
    for rel in [
        "keenan_crane/spot/spot_triangulated.obj",
        "keenan_crane/bob/bob_tri.obj",
        "odedstein_meshes/bunny/bunny_hr.obj.gz",
    ] {
        let path = shared.join(rel);
        if !path.exists() {
            eprintln!("skipping {}: not found", path.display());
            continue;
        }
        let soup = imseg_halfedge::io::read_path(&path).unwrap();
        check_real_mesh(rel, &soup);
    }
}
