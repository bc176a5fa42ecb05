//! Integration tests of cleaning, halfedge connectivity, geometry and generators against exact
//! counts (V, E, F, χ, genus), analytic areas and named errors.

use imseg_halfedge::generators::{
    Subdivision, cube, grid, icosphere, mobius_strip, subdivide, tetrahedron, torus,
};
use imseg_halfedge::geometry::{
    corner_angles, corner_cotangents, face_areas, face_normals, surface_area,
};
use imseg_halfedge::{
    CleanConfig, EdgeId, FaceId, HalfedgeId, HalfedgeMesh, MeshError, NonManifoldPolicy,
    TriangleSoup, VertexId, clean,
};
use std::f64::consts::PI;

/// Cleans with defaults, builds and validates; panics with the error otherwise.
fn build(soup: &TriangleSoup) -> (TriangleSoup, HalfedgeMesh) {
    let cleaned = clean(soup, &CleanConfig::default()).expect("clean");
    let mesh = HalfedgeMesh::from_triangles(cleaned.mesh.n_vertices(), cleaned.mesh.triangles())
        .expect("build");
    mesh.validate().expect("validate");
    (cleaned.mesh.into_soup(), mesh)
}

fn counts(m: &HalfedgeMesh) -> (usize, usize, usize) {
    (m.n_vertices(), m.n_edges(), m.n_faces())
}

/// Every face normal points away from `centre(face centroid)`.
fn assert_outward(soup: &TriangleSoup, centre: impl Fn([f64; 3]) -> [f64; 3]) {
    let normals = face_normals(&soup.positions, &soup.triangles);
    for (f, (t, n)) in soup.triangles.iter().zip(&normals).enumerate() {
        let c: [f64; 3] = std::array::from_fn(|k| {
            t.iter()
                .map(|&v| soup.positions[v as usize][k])
                .sum::<f64>()
                / 3.0
        });
        let o = centre(c);
        let d: f64 = (0..3).map(|k| n[k] * (c[k] - o[k])).sum();
        assert!(d > 0.0, "face f{f} points inwards");
    }
}

#[test]
fn tetrahedron_is_a_clean_sphere() {
    let soup = tetrahedron();
    let cleaned = clean(&soup, &CleanConfig::default()).unwrap();
    assert!(cleaned.report.is_clean(), "{:?}", cleaned.report);
    assert_eq!(cleaned.mesh.to_soup(), soup);
    let (_, m) = build(&soup);
    assert_eq!(counts(&m), (4, 6, 4));
    assert!(m.is_closed());
    assert_eq!(m.euler_characteristic(), vec![2]);
    assert_eq!(m.genus(), vec![Some(0)]);
    assert!(m.boundary_loops().is_empty());
    for v in 0..4 {
        assert_eq!(m.valence(VertexId(v)), 3);
        assert_eq!(m.vertex_faces(VertexId(v)).count(), 3);
    }
    assert_outward(&soup, |_| [0.0; 3]);
    // Regular tetrahedron with edge 2√2: every angle is 60°, every cotangent 1/√3.
    for a in corner_angles(&soup.positions, &soup.triangles)
        .iter()
        .flatten()
    {
        assert!((a - PI / 3.0).abs() < 1e-14);
    }
    for c in corner_cotangents(&soup.positions, &soup.triangles)
        .iter()
        .flatten()
    {
        assert!((c - 1.0 / 3f64.sqrt()).abs() < 1e-14);
    }
}

#[test]
fn cube_counts_area_and_orientation() {
    let soup = cube();
    let (_, m) = build(&soup);
    assert_eq!(counts(&m), (8, 18, 12));
    assert_eq!(m.genus(), vec![Some(0)]);
    assert!((surface_area(&soup.positions, &soup.triangles) - 6.0).abs() < 1e-14);
    assert_outward(&soup, |_| [0.5; 3]);
    // Halfedge structure agrees with the face list.
    for f in 0..12 {
        let h = m.face_halfedge(FaceId(f));
        let t = m.face_vertices(FaceId(f));
        assert_eq!([m.tail(h), m.tail(m.next(h)), m.tail(m.prev(h))], t);
        assert_eq!(m.face(h), Some(FaceId(f)));
        assert_eq!(m.next(m.next(m.next(h))), h);
    }
    for e in 0..m.n_edges() {
        let [a, b] = m.edge_vertices(EdgeId(e as u32));
        assert!(a < b);
        assert_eq!(m.tip(EdgeId(e as u32).halfedge()), b);
    }
}

#[test]
fn open_grid_has_one_boundary_loop() {
    let (nx, ny) = (5, 3);
    let soup = grid(nx, ny, 2.0, 1.5, 0.2, 42);
    let (_, m) = build(&soup);
    let e = 3 * nx * ny + nx + ny;
    assert_eq!(counts(&m), ((nx + 1) * (ny + 1), e, 2 * nx * ny));
    assert_eq!(m.euler_characteristic(), vec![1]);
    assert_eq!(m.genus(), vec![Some(0)]);
    let loops = m.boundary_loops();
    assert_eq!(loops.len(), 1);
    assert_eq!(loops[0].len(), 2 * (nx + ny));
    for w in loops[0].windows(2) {
        assert_eq!(m.next(w[0]), w[1]);
    }
    // Jitter leaves the boundary on the rectangle, so the area is exact.
    assert!((surface_area(&soup.positions, &soup.triangles) - 3.0).abs() < 1e-12);
    for n in face_normals(&soup.positions, &soup.triangles) {
        assert_eq!(n, [0.0, 0.0, 1.0]);
    }
    let n_boundary = (0..m.n_vertices())
        .filter(|&v| m.is_boundary_vertex(VertexId::new(v)))
        .count();
    assert_eq!(n_boundary, 2 * (nx + ny));
    // A boundary vertex hands out its boundary halfedge first.
    let h = m.vertex_halfedge(VertexId(0)).unwrap();
    assert!(m.is_boundary_halfedge(h));
    assert_eq!(m.outgoing_halfedges(VertexId(0)).next(), Some(h));
    // Same seed, same grid; another seed moves interior vertices only.
    assert_eq!(grid(nx, ny, 2.0, 1.5, 0.2, 42), soup);
    let other = grid(nx, ny, 2.0, 1.5, 0.2, 43);
    assert_ne!(other, soup);
    assert_eq!(other.positions[0..=nx], soup.positions[0..=nx]);
}

#[test]
fn torus_has_genus_one() {
    let (big_r, r) = (2.0, 0.5);
    let soup = torus(big_r, r, 48, 24);
    let (_, m) = build(&soup);
    assert_eq!(counts(&m), (48 * 24, 3 * 48 * 24, 2 * 48 * 24));
    assert!(m.is_closed());
    assert_eq!(m.euler_characteristic(), vec![0]);
    assert_eq!(m.genus(), vec![Some(1)]);
    // The inscribed polyhedron's area approaches 4π²Rr from below (≈1% at this resolution).
    let area = surface_area(&soup.positions, &soup.triangles);
    let exact = 4.0 * PI * PI * big_r * r;
    assert!(area < exact && area > 0.98 * exact, "{area} vs {exact}");
    assert_outward(&soup, |c| {
        let rho = (c[0] * c[0] + c[1] * c[1]).sqrt();
        [big_r * c[0] / rho, big_r * c[1] / rho, 0.0]
    });
}

#[test]
fn icosphere_counts_and_shape() {
    for level in 0..=4 {
        let soup = icosphere(level);
        let k = 4usize.pow(level);
        let (_, m) = build(&soup);
        assert_eq!(counts(&m), (10 * k + 2, 30 * k, 20 * k), "level {level}");
        assert_eq!(m.genus(), vec![Some(0)]);
        for p in &soup.positions {
            assert!(((p[0] * p[0] + p[1] * p[1] + p[2] * p[2]).sqrt() - 1.0).abs() < 1e-15);
        }
        assert_outward(&soup, |_| [0.0; 3]);
        let valence_sum: usize = (0..m.n_vertices())
            .map(|v| m.valence(VertexId::new(v)))
            .sum();
        assert_eq!(valence_sum, 2 * m.n_edges());
        // The 12 icosahedron vertices keep valence 5, all others have 6.
        for v in 0..m.n_vertices() {
            let expected = if v < 12 { 5 } else { 6 };
            assert_eq!(m.valence(VertexId::new(v)), expected);
        }
    }
    let area = surface_area(&icosphere(4).positions, &icosphere(4).triangles);
    assert!(area < 4.0 * PI && area > 0.99 * 4.0 * PI, "{area}");
}

#[test]
fn mobius_strip_is_non_orientable() {
    let soup = mobius_strip(8);
    match clean(&soup, &CleanConfig::default()) {
        Err(MeshError::NonOrientable { component, face }) => {
            assert_eq!(component, 0);
            assert!(face.idx() < soup.n_faces());
        }
        other => panic!("expected NonOrientable, got {other:?}"),
    }
    // Without orientation repair, building names the two faces on the seam.
    let mut config = CleanConfig::default();
    config.orient = false;
    let cleaned = clean(&soup, &config).unwrap();
    assert!(cleaned.report.is_clean());
    let err = HalfedgeMesh::from_triangles(cleaned.mesh.n_vertices(), cleaned.mesh.triangles())
        .unwrap_err();
    assert!(
        matches!(err, MeshError::InconsistentOrientation { .. }),
        "{err}"
    );
}

#[test]
fn bow_tie_vertex_splits_or_is_rejected() {
    // Two triangles touching only at v0.
    let soup = TriangleSoup::new(
        vec![
            [0.0, 0.0, 0.0],
            [1.0, 0.0, 0.0],
            [1.0, 1.0, 0.0],
            [-1.0, 0.0, 0.0],
            [-1.0, -1.0, 0.0],
        ],
        vec![[0, 1, 2], [0, 3, 4]],
    );
    assert_eq!(
        HalfedgeMesh::from_triangles(5, &soup.triangles),
        Err(MeshError::NonManifoldVertex {
            vertex: VertexId(0),
            n_fans: 2
        })
    );
    let mut reject = CleanConfig::default();
    reject.non_manifold = NonManifoldPolicy::Reject;
    let err = clean(&soup, &reject).unwrap_err();
    assert_eq!(
        err,
        MeshError::NonManifoldVertex {
            vertex: VertexId(0),
            n_fans: 2
        }
    );
    assert!(err.to_string().contains("v0"));

    let cleaned = clean(&soup, &CleanConfig::default()).unwrap();
    let r = &cleaned.report;
    assert_eq!(r.non_manifold_vertices_split, 1);
    assert_eq!(r.non_manifold_edges_split, 0);
    assert_eq!(r.vertices_added, 1);
    assert_eq!(r.vertex_origin, vec![0, 1, 2, 3, 4, 0]);
    assert_eq!(r.input_vertex[0], Some(0));
    assert_eq!(cleaned.mesh.triangles(), vec![[0, 1, 2], [5, 3, 4]]);
    assert_eq!(cleaned.mesh.positions()[5], soup.positions[0]);
    let m = HalfedgeMesh::from_triangles(6, cleaned.mesh.triangles()).unwrap();
    m.validate().unwrap();
    assert_eq!(m.components().n, 2);
}

#[test]
fn two_tetrahedra_sharing_a_vertex() {
    let t = tetrahedron();
    let mut positions = t.positions.clone();
    positions.extend(t.positions[1..].iter().map(|p| [p[0] + 4.0, p[1], p[2]]));
    // The second tetrahedron reuses v0 and gets v4, v5, v6 for its other corners.
    let map = [0u32, 4, 5, 6];
    let mut triangles = t.triangles.clone();
    triangles.extend(t.triangles.iter().map(|f| f.map(|v| map[v as usize])));
    let soup = TriangleSoup::new(positions, triangles);
    let (clean_soup, m) = build(&soup);
    assert_eq!(clean_soup.n_vertices(), 8);
    assert_eq!(m.components().n, 2);
    assert_eq!(m.euler_characteristic(), vec![2, 2]);
    assert_eq!(m.genus(), vec![Some(0), Some(0)]);
}

#[test]
fn three_faces_on_one_edge() {
    // f0 is degenerate, so the faces on edge (v0, v1) are input faces 1, 2, 3.
    let positions = vec![
        [0.0, 0.0, 0.0],
        [1.0, 0.0, 0.0],
        [0.5, 1.0, 0.0],
        [0.5, -1.0, 0.0],
        [0.5, 0.0, 1.0],
    ];
    let triangles = vec![[2, 2, 3], [0, 1, 2], [0, 1, 4], [1, 0, 3]];
    let soup = TriangleSoup::new(positions, triangles);

    let mut reject = CleanConfig::default();
    reject.non_manifold = NonManifoldPolicy::Reject;
    let err = clean(&soup, &reject).unwrap_err();
    assert_eq!(
        err,
        MeshError::NonManifoldEdge {
            a: VertexId(0),
            b: VertexId(1),
            faces: vec![FaceId(1), FaceId(2), FaceId(3)]
        }
    );
    assert_eq!(
        err.to_string(),
        "non-manifold edge (v0, v1) shared by faces f1, f2, f3"
    );

    let cleaned = clean(&soup, &CleanConfig::default()).unwrap();
    let r = &cleaned.report;
    assert_eq!(r.repeated_index_faces, 1);
    assert_eq!(r.non_manifold_edges_split, 1);
    assert_eq!(r.non_manifold_vertices_split, 0);
    assert_eq!(r.face_origin, vec![1, 2, 3]);
    // Input f1 (0→1) stays glued to f3 (1→0), the first face running the other way; f2 gets
    // its own copies of v0 and v1.
    let t = &cleaned.mesh.triangles();
    assert_eq!(t[0], [0, 1, 2]);
    assert_eq!(t[2], [1, 0, 3]);
    assert_eq!(r.vertices_added, 2);
    assert_eq!(r.vertex_origin[5..], [0, 1]);
    assert_eq!(t[1], [5, 6, 4]);
    let m = HalfedgeMesh::from_triangles(cleaned.mesh.n_vertices(), t).unwrap();
    m.validate().unwrap();
    assert_eq!(m.components().n, 2);
    assert_eq!(r.faces_flipped, 0);
}

#[test]
fn book_with_three_closed_pages() {
    // Three tetrahedra glued along the common edge (v0, v1): every page is closed, so edge
    // cutting plus re-fanning must give three separate spheres.
    let positions = vec![
        [0.0, 0.0, 0.0],
        [0.0, 0.0, 1.0],
        [1.0, 0.0, 0.5],
        [-0.5, 0.9, 0.5],
        [-0.5, -0.9, 0.5],
    ];
    let tet = |c: u32| {
        // Tetrahedron (0, 1, c, apex) with apex off to the side, in outward order.
        vec![[0, 1, c], [1, 0, c + 10], [0, c, c + 10], [1, c + 10, c]]
    };
    let mut positions = positions;
    for c in 2..5 {
        let p: [f64; 3] = positions[c];
        positions.push([p[0] * 1.5, p[1] * 1.5, 0.5]);
    }
    // Apices: v5, v6, v7 for pages with c = 2, 3, 4 (rename c + 10 -> c + 3).
    let mut triangles = Vec::new();
    for c in 2..5u32 {
        for t in tet(c) {
            triangles.push(t.map(|v| if v >= 10 { v - 10 + 3 } else { v }));
        }
    }
    let soup = TriangleSoup::new(positions, triangles);
    let cleaned = clean(&soup, &CleanConfig::default()).unwrap();
    assert_eq!(cleaned.report.non_manifold_edges_split, 1);
    let m =
        HalfedgeMesh::from_triangles(cleaned.mesh.n_vertices(), cleaned.mesh.triangles()).unwrap();
    m.validate().unwrap();
    let c = m.components();
    assert!(c.n >= 2, "pages must come apart");
    assert!(m.genus().iter().all(Option::is_some));
}

#[test]
fn repairs_are_counted_and_maps_are_right() {
    // A 2 × 1 grid (v0..v5) plus: v6 unreferenced, v7 an exact copy of v4, and bad faces.
    let mut soup = grid(2, 1, 2.0, 1.0, 0.0, 0);
    assert_eq!(soup.triangles.len(), 4);
    soup.positions.push([9.0, 9.0, 9.0]); // v6
    soup.positions.push(soup.positions[4]); // v7 == v4
    // Grid faces: f0 [0, 1, 4], f1 [0, 4, 3], f2 [1, 2, 5], f3 [1, 5, 4].
    let extra = [
        [2, 1, 0], // f4: zero area (v0, v1, v2 are collinear)
        [1, 1, 5], // f5: repeated index
        [4, 1, 0], // f6: same vertex set as f0, other orientation
        [2, 7, 5], // f7: glued to f2 along (v2, v5); uses the copy v7 of v4
    ];
    soup.triangles.extend(extra);
    let cleaned = clean(&soup, &CleanConfig::default()).unwrap();
    let r = &cleaned.report;
    assert_eq!(r.zero_area_faces, 1);
    assert_eq!(r.repeated_index_faces, 1);
    assert_eq!(r.degenerate_faces, 2);
    assert_eq!(r.duplicate_faces, 1);
    assert_eq!(r.welded_vertices, 0);
    assert_eq!(r.unreferenced_vertices, 1);
    assert_eq!(r.face_origin, vec![0, 1, 2, 3, 7]);
    assert_eq!(r.input_vertex[6], None);
    assert_eq!(r.input_vertex[7], Some(6));
    assert_eq!(r.vertex_origin, vec![0, 1, 2, 3, 4, 5, 7]);
    for (k, &o) in r.vertex_origin.iter().enumerate() {
        assert_eq!(cleaned.mesh.positions()[k], soup.positions[o as usize]);
    }
    assert_eq!(r.n_repairs(), 4);
    assert!(!r.is_clean());

    let mut weld = CleanConfig::default();
    weld.weld_exact = true;
    let welded = clean(&soup, &weld).unwrap();
    let r = &welded.report;
    assert_eq!(r.welded_vertices, 1);
    assert_eq!(r.input_vertex[7], r.input_vertex[4]);
    assert_eq!(r.unreferenced_vertices, 1);
    let kept = r.n_input_vertices - r.welded_vertices - r.unreferenced_vertices;
    assert_eq!(welded.mesh.n_vertices(), kept + r.vertices_added);
    assert_eq!(r.vertex_origin, vec![0, 1, 2, 3, 4, 5]);
    assert_eq!(welded.mesh.triangles()[4], [2, 4, 5]);
    // Welding closes the fan around v5 (f2, f7, f3), which stays manifold.
    let m =
        HalfedgeMesh::from_triangles(welded.mesh.n_vertices(), welded.mesh.triangles()).unwrap();
    m.validate().unwrap();
}

#[test]
fn flipped_faces_are_repaired_by_majority() {
    let mut soup = cube();
    for f in [0, 3, 7, 8, 11] {
        soup.triangles[f].swap(0, 1);
    }
    let cleaned = clean(&soup, &CleanConfig::default()).unwrap();
    assert_eq!(cleaned.report.faces_flipped, 5);
    assert_outward(&cleaned.mesh.to_soup(), |_| [0.5; 3]);
    let (_, m) = build(&soup);
    assert_eq!(m.genus(), vec![Some(0)]);
    assert_eq!(
        HalfedgeMesh::from_triangles(8, &soup.triangles).unwrap_err(),
        MeshError::InconsistentOrientation {
            f0: FaceId(0),
            f1: FaceId(9)
        },
        "edge (v0, v2) is the first in sorted order"
    );
}

#[test]
fn bad_input_gives_named_errors() {
    let mut soup = tetrahedron();
    soup.triangles[2][1] = 9001;
    assert_eq!(
        clean(&soup, &CleanConfig::default()).unwrap_err(),
        MeshError::IndexOutOfRange {
            face: FaceId(2),
            index: 9001,
            n_vertices: 4
        }
    );
    let mut soup = tetrahedron();
    soup.positions[3][1] = f64::NAN;
    assert_eq!(
        clean(&soup, &CleanConfig::default()).unwrap_err(),
        MeshError::NonFiniteCoordinate {
            vertex: VertexId(3)
        }
    );
    // A non-finite vertex that no face uses is just dropped.
    let mut soup = tetrahedron();
    soup.positions.push([f64::INFINITY, 0.0, 0.0]);
    let cleaned = clean(&soup, &CleanConfig::default()).unwrap();
    assert_eq!(cleaned.report.unreferenced_vertices, 1);
    assert_eq!(cleaned.mesh.n_vertices(), 4);

    let empty = TriangleSoup::new(vec![[0.0; 3]; 3], vec![[0, 1, 2]]);
    assert_eq!(
        clean(&empty, &CleanConfig::default()),
        Err(MeshError::Empty)
    );
    assert_eq!(
        clean(&TriangleSoup::default(), &CleanConfig::default()),
        Err(MeshError::Empty)
    );
    // Keeping zero-area faces is possible when asked.
    let mut keep = CleanConfig::default();
    keep.drop_degenerate = false;
    let kept = clean(&empty, &keep).unwrap();
    assert_eq!(kept.mesh.n_faces(), 1);
}

#[test]
fn open_cylinder_has_two_boundary_loops() {
    // Rolling a grid into a tube: glue column nx to column 0.
    let (nx, ny) = (8, 3);
    let g = grid(nx, ny, 1.0, 1.0, 0.0, 0);
    let id = |v: u32| {
        let (i, j) = (v as usize % (nx + 1), v as usize / (nx + 1));
        ((i % nx) + j * nx) as u32
    };
    let positions = (0..nx * (ny + 1))
        .map(|v| {
            let (i, j) = (v % nx, v / nx);
            let a = 2.0 * PI * i as f64 / nx as f64;
            [a.cos(), a.sin(), j as f64]
        })
        .collect();
    let triangles = g.triangles.iter().map(|t| t.map(id)).collect();
    let (_, m) = build(&TriangleSoup::new(positions, triangles));
    assert_eq!(m.euler_characteristic(), vec![0]);
    assert_eq!(m.boundary_loops().len(), 2);
    assert!(m.boundary_loops().iter().all(|l| l.len() == nx));
    assert_eq!(m.genus(), vec![Some(0)]);
}

#[test]
fn one_rings_are_counter_clockwise() {
    let (_, m) = build(&icosphere(1));
    let soup = icosphere(1);
    for v in 0..m.n_vertices() {
        let v = VertexId::new(v);
        let outs: Vec<HalfedgeId> = m.outgoing_halfedges(v).collect();
        let faces: Vec<FaceId> = m.vertex_faces(v).collect();
        assert_eq!(outs.len(), faces.len());
        for (k, &h) in outs.iter().enumerate() {
            assert_eq!(m.tail(h), v);
            // Consecutive outgoing halfedges bound the face of the first one: CCW order.
            let next_out = outs[(k + 1) % outs.len()];
            assert_eq!(m.face(h), m.face(m.twin(next_out)));
            let f = m.face(h).unwrap();
            let t = soup.triangles[f.idx()];
            assert!(t.contains(&m.tip(h).0) && t.contains(&m.tip(next_out).0));
        }
    }
}

#[test]
fn subdivision_counts_and_loop_smoothing() {
    let base = icosphere(1);
    let (_, m) = build(&base);
    for scheme in [Subdivision::Midpoint, Subdivision::Loop] {
        let s = subdivide(&base, scheme);
        assert_eq!(s.n_vertices(), m.n_vertices() + m.n_edges());
        assert_eq!(s.n_faces(), 4 * m.n_faces());
        let (_, sm) = build(&s);
        assert_eq!(sm.genus(), vec![Some(0)]);
    }
    // Midpoint subdivision does not change the surface.
    let mid = subdivide(&base, Subdivision::Midpoint);
    let a0 = surface_area(&base.positions, &base.triangles);
    let a1 = surface_area(&mid.positions, &mid.triangles);
    assert!((a0 - a1).abs() < 1e-12 * a0);

    // Loop smooths: the largest angle between adjacent face normals of the cube shrinks.
    let mut soup = cube();
    let mut crease = max_dihedral(&soup);
    assert!((crease - PI / 2.0).abs() < 1e-12);
    for _ in 0..3 {
        soup = subdivide(&soup, Subdivision::Loop);
        let c = max_dihedral(&soup);
        assert!(c < 0.75 * crease, "{c} vs {crease}");
        crease = c;
    }

    // Loop is affine invariant, so a flat jittered grid stays flat and inside its rectangle.
    let g = subdivide(&grid(4, 3, 1.0, 1.0, 0.2, 5), Subdivision::Loop);
    for p in &g.positions {
        assert_eq!(p[2], 0.0);
        assert!((0.0..=1.0).contains(&p[0]) && (0.0..=1.0).contains(&p[1]));
    }
    let (_, gm) = build(&g);
    assert_eq!(gm.boundary_loops().len(), 1);
}

/// Largest angle between the normals of two faces sharing an edge.
fn max_dihedral(soup: &TriangleSoup) -> f64 {
    let (_, m) = build(soup);
    let n = face_normals(&soup.positions, &soup.triangles);
    let mut worst: f64 = 0.0;
    for e in 0..m.n_edges() {
        let h = EdgeId::new(e).halfedge();
        let (f, g) = (m.face(h).unwrap().idx(), m.face(h.twin()).unwrap().idx());
        let d: f64 = (0..3).map(|k| n[f][k] * n[g][k]).sum();
        worst = worst.max(d.clamp(-1.0, 1.0).acos());
    }
    worst
}

#[test]
fn areas_and_cotangents_agree() {
    // For each triangle, Σ cot = (|a|² + |b|² + |c|²) / (4A), an identity independent of
    // how the cotangents are computed.
    let soup = grid(3, 3, 1.0, 2.0, 0.2, 9);
    let areas = face_areas(&soup.positions, &soup.triangles);
    let cots = corner_cotangents(&soup.positions, &soup.triangles);
    let angles = corner_angles(&soup.positions, &soup.triangles);
    for (f, t) in soup.triangles.iter().enumerate() {
        let p = t.map(|v| soup.positions[v as usize]);
        let l2: f64 = (0..3)
            .map(|i| {
                (0..3)
                    .map(|k| (p[(i + 1) % 3][k] - p[i][k]).powi(2))
                    .sum::<f64>()
            })
            .sum();
        let sum: f64 = cots[f].iter().sum();
        assert!((sum - l2 / (4.0 * areas[f])).abs() < 1e-12 * sum.abs().max(1.0));
        assert!((angles[f].iter().sum::<f64>() - PI).abs() < 1e-12);
        for i in 0..3 {
            assert!((cots[f][i] - 1.0 / angles[f][i].tan()).abs() < 1e-9);
        }
    }
}

/// Checks everything a successful `clean` promises, then that the result builds and validates.
fn check_cleaned(soup: &TriangleSoup, config: &CleanConfig) -> Result<(), MeshError> {
    let cleaned = clean(soup, config)?;
    let (out, r) = (&cleaned.mesh.to_soup(), &cleaned.report);
    assert_eq!(r.vertex_origin.len(), out.n_vertices());
    assert_eq!(r.face_origin.len(), out.n_faces());
    assert_eq!(r.input_vertex.len(), soup.n_vertices());
    assert!(r.face_origin.windows(2).all(|w| w[0] < w[1]));
    for (k, &o) in r.vertex_origin.iter().enumerate() {
        assert_eq!(out.positions[k], soup.positions[o as usize]);
    }
    for (i, x) in r.input_vertex.iter().enumerate() {
        if let Some(k) = *x {
            assert_eq!(out.positions[k as usize], soup.positions[i]);
        }
    }
    let kept = r.n_input_vertices - r.welded_vertices - r.unreferenced_vertices;
    assert_eq!(out.n_vertices(), kept + r.vertices_added);
    assert_eq!(
        r.n_input_faces,
        out.n_faces() + r.degenerate_faces + r.duplicate_faces
    );
    // Every clean face is an input face with vertices mapped through vertex_origin (up to the
    // orientation flip and the weld).
    for (t, &f) in out.triangles.iter().zip(&r.face_origin) {
        let mut a = t.map(|v| soup.positions[r.vertex_origin[v as usize] as usize]);
        let mut b = soup.triangles[f as usize].map(|v| soup.positions[v as usize]);
        let key = |p: &[f64; 3]| p.map(f64::to_bits);
        a.sort_by_key(key);
        b.sort_by_key(key);
        assert_eq!(a, b);
    }
    match HalfedgeMesh::from_triangles(out.n_vertices(), &out.triangles) {
        Ok(m) => {
            m.validate().expect("a built mesh validates");
            assert!((0..m.n_vertices()).all(|v| m.vertex_halfedge(VertexId::new(v)).is_some()));
            assert!(m.genus().iter().all(Option::is_some));
            // 1-to-4 subdivision keeps the topology: V + E vertices, same χ and genus. (Two
            // faces on the same three vertices, kept without `drop_duplicates`, would subdivide
            // into duplicated corner triangles.)
            if !config.drop_duplicates {
                return Ok(());
            }
            let sub = subdivide(out, Subdivision::Loop);
            let sm = HalfedgeMesh::from_triangles(sub.n_vertices(), &sub.triangles)
                .expect("the subdivision of a valid mesh builds");
            sm.validate().expect("the subdivision validates");
            assert_eq!(sm.n_vertices(), m.n_vertices() + m.n_edges());
            assert_eq!(sm.euler_characteristic(), m.euler_characteristic());
            assert_eq!(sm.genus(), m.genus());
        }
        Err(e) => {
            // Only orientation can be left wrong, and only when not asked to fix it.
            assert!(!config.orient, "clean output failed to build: {e}");
            assert!(
                matches!(e, MeshError::InconsistentOrientation { .. }),
                "{e}"
            );
        }
    }
    Ok(())
}

mod random_soups {
    use super::*;
    use proptest::prelude::*;
    use proptest::test_runner::FileFailurePersistence;

    fn soup() -> impl Strategy<Value = TriangleSoup> {
        // Few vertices on a coarse lattice, so coincident points, collinear triples, repeated
        // and out-of-range indices, shared and non-manifold edges are all common.
        // Sizes up to 16 vertices and 48 faces also reach the re-fanning fallback of the
        // non-manifold split (a detached face still in the glued pair's fans at both ends).
        (1usize..17).prop_flat_map(|n| {
            (
                proptest::collection::vec(proptest::array::uniform3(0i32..3), n),
                proptest::collection::vec(proptest::array::uniform3(0u32..(n as u32 + 1)), 0..48),
            )
                .prop_map(|(p, t)| {
                    TriangleSoup::new(p.iter().map(|q| q.map(f64::from)).collect(), t)
                })
        })
    }

    proptest! {
        #![proptest_config(ProptestConfig {
            cases: 512,
            failure_persistence: Some(Box::new(FileFailurePersistence::Direct(
                "tests/core.proptest-regressions",
            ))),
            ..ProptestConfig::default()
        })]

        #[test]
        fn clean_and_build_never_panic(
            soup in soup(),
            weld in any::<bool>(),
            reject in any::<bool>(),
            orient in any::<bool>(),
            dups in any::<bool>(),
        ) {
            let mut config = CleanConfig::default();
            config.weld_exact = weld;
            config.orient = orient;
            config.drop_duplicates = dups;
            if reject {
                config.non_manifold = NonManifoldPolicy::Reject;
            }
            let _ = check_cleaned(&soup, &config);
        }

        #[test]
        fn building_raw_soups_never_panics(soup in soup()) {
            if let Ok(m) = HalfedgeMesh::from_triangles(soup.n_vertices(), &soup.triangles) {
                m.validate().expect("a built mesh validates");
            }
        }
    }
}

#[test]
fn generated_meshes_pass_the_clean_checks() {
    for soup in [
        tetrahedron(),
        cube(),
        grid(3, 2, 1.0, 1.0, 0.1, 1),
        torus(1.0, 0.3, 6, 4),
    ] {
        check_cleaned(&soup, &CleanConfig::default()).unwrap();
    }
}

#[test]
fn inside_out_closed_components_are_reversed() {
    let mut soup = torus(2.0, 0.5, 12, 8);
    for t in &mut soup.triangles {
        t.swap(0, 1);
    }
    // Move it far from the origin: the signed volume must not depend on placement.
    for p in &mut soup.positions {
        p[0] += 1e4;
    }
    let cleaned = clean(&soup, &CleanConfig::default()).unwrap();
    assert_eq!(cleaned.report.components_reversed, 1);
    assert_eq!(cleaned.report.faces_flipped, soup.n_faces());
    assert_outward(&cleaned.mesh.to_soup(), |c| {
        let (x, y) = (c[0] - 1e4, c[1]);
        let rho = (x * x + y * y).sqrt();
        [1e4 + 2.0 * x / rho, 2.0 * y / rho, 0.0]
    });
    let mut keep = CleanConfig::default();
    keep.outward = false;
    let kept = clean(&soup, &keep).unwrap();
    assert!(kept.report.is_clean());
    // An open grid facing -z is left alone: it has no inside.
    let mut g = grid(2, 2, 1.0, 1.0, 0.0, 0);
    for t in &mut g.triangles {
        t.swap(1, 2);
    }
    assert!(
        clean(&g, &CleanConfig::default())
            .unwrap()
            .report
            .is_clean()
    );
}

#[test]
fn loop_reproduces_planar_regular_grids_and_symmetry() {
    // On a regular grid every Loop stencil is symmetric, so Loop equals midpoint subdivision
    // except at the four corners, which the boundary rule pulls inwards by 1/8 of an edge.
    let (nx, ny) = (4, 3);
    let g = grid(nx, ny, 4.0, 3.0, 0.0, 0);
    let lp = subdivide(&g, Subdivision::Loop);
    let mid = subdivide(&g, Subdivision::Midpoint);
    assert_eq!(lp.triangles, mid.triangles);
    let corners = [0, nx, ny * (nx + 1), (ny + 1) * (nx + 1) - 1];
    for (v, (a, b)) in lp.positions.iter().zip(&mid.positions).enumerate() {
        let d = (0..3).map(|k| (a[k] - b[k]).abs()).fold(0.0, f64::max);
        if corners.contains(&v) {
            assert!((d - 0.125).abs() < 1e-14, "corner v{v} moved by {d}");
        } else {
            assert!(d < 1e-14, "v{v} moved by {d}");
        }
    }
    // Loop keeps the icosahedron's symmetry: old vertices share one radius, new ones another.
    let s = subdivide(&icosphere(0), Subdivision::Loop);
    let r: Vec<f64> = s
        .positions
        .iter()
        .map(|p| (p[0] * p[0] + p[1] * p[1] + p[2] * p[2]).sqrt())
        .collect();
    assert!(r[..12].iter().all(|x| (x - r[0]).abs() < 1e-14));
    assert!(r[12..].iter().all(|x| (x - r[12]).abs() < 1e-14));
    assert!(r[0] < 1.0 && r[12] < 1.0, "Loop shrinks convex shapes");
}
