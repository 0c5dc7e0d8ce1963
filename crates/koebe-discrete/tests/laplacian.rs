mod common;

use common::*;
use koebe_discrete::*;
use koebe_linalg::{
    add_scaled, diagonal_of, mul_vec, quadratic_form, symmetry_error, SparseMatrix,
};
use koebe_mesh::geometry::face_edge_lengths;
use koebe_mesh::TriMesh;

/// Symmetric, zero row sums, positive semidefinite on random vectors.
fn check_laplacian_properties(l: &SparseMatrix, what: &str) {
    let n = l.nrows();
    assert_eq!(l.ncols(), n);
    assert_eq!(symmetry_error(l), 0.0, "{what}: not symmetric");
    let scale = max_abs(&diagonal_of(l));
    let row_sums = mul_vec(l, &vec![1.0; n]);
    assert!(
        max_abs(&row_sums) <= 1e-13 * scale,
        "{what}: row sums up to {:e}",
        max_abs(&row_sums)
    );
    let mut rng = Rng(99);
    for _ in 0..20 {
        let x = rng.vec(n);
        let q = quadratic_form(l, &x);
        assert!(q >= -1e-12 * scale * dot(&x, &x), "{what}: x^T L x = {q:e}");
    }
}

/// Largest entrywise difference, relative to the largest entry.
fn relative_difference(a: &SparseMatrix, b: &SparseMatrix) -> f64 {
    let d = add_scaled(a, -1.0, b).unwrap();
    let big = a.val().iter().fold(0.0f64, |m, v| m.max(v.abs()));
    d.val().iter().fold(0.0f64, |m, v| m.max(v.abs())) / big
}

#[test]
fn cotan_laplacian_of_a_jittered_grid() {
    let (mesh, boundary) = jittered_grid(24, 0.25, 5);
    let l = cotan_laplacian(&mesh);
    check_laplacian_properties(&l, "jittered grid");
    // Linear functions are harmonic at interior vertices of a planar mesh.
    let mut is_boundary = vec![false; mesh.vertex_count()];
    boundary
        .iter()
        .for_each(|&v| is_boundary[v as usize] = true);
    let u: Vec<f64> = mesh
        .positions()
        .iter()
        .map(|p| 0.7 * p[0] - 1.3 * p[1] + 0.2)
        .collect();
    let lu = mul_vec(&l, &u);
    let scale = max_abs(&diagonal_of(&l)) * max_abs(&u);
    let worst = (0..mesh.vertex_count())
        .filter(|&i| !is_boundary[i])
        .map(|i| lu[i].abs())
        .fold(0.0, f64::max);
    assert!(
        worst <= 1e-13 * scale,
        "(L u)_i = {worst:e} at an interior vertex"
    );
    // ... and not at the boundary (the test can fail).
    assert!(boundary.iter().any(|&v| lu[v as usize].abs() > 1e-3));
    // Interior grid vertex of an unjittered grid: the five-point stencil (weights 1, diagonal cots 0).
    let (flat, _) = jittered_grid(4, 0.0, 0);
    let lf = cotan_laplacian(&flat);
    let centre = 2 * 5 + 2; // vertex (2, 2)
    let row: Vec<(usize, f64)> = koebe_linalg::triplets(&lf)
        .filter(|&(r, c, v)| r == centre && c != centre && v != 0.0)
        .map(|(_, c, v)| (c, v))
        .collect();
    assert_eq!(row.len(), 4, "{row:?}");
    assert!(row.iter().all(|&(_, v)| (v + 1.0).abs() < 1e-15));
}

#[test]
fn length_only_laplacian_equals_position_laplacian() {
    let (grid, _) = jittered_grid(20, 0.3, 8);
    let torus = torus(30, 17, 2.0, 0.7);
    for (mesh, what) in [(&grid, "grid"), (&torus, "torus")] {
        let l = cotan_laplacian(mesh);
        let intrinsic = cotan_laplacian_from_lengths(
            mesh.vertex_count(),
            mesh.triangles(),
            &face_edge_lengths(mesh),
        );
        let d = relative_difference(&l, &intrinsic);
        assert!(d < 1e-12, "{what}: relative difference {d:e}");
        assert_eq!(l.symbolic().row_idx(), intrinsic.symbolic().row_idx());
        check_laplacian_properties(&l, what);
    }
}

#[test]
fn bundled_meshes() {
    for name in [
        "meshes/gc_cat_head.obj",
        "meshes/bff_hemisphere.obj",
        "meshes/odedstein_torus.obj",
        "meshes/gc_bob_small.ply",
    ] {
        let mesh = koebe_mesh::io::read_mesh(&koebe_testdata::bundled(name))
            .unwrap()
            .mesh;
        let l = try_cotan_laplacian(&mesh).unwrap();
        check_laplacian_properties(&l, name);
        let intrinsic = try_cotan_laplacian_from_lengths(
            mesh.vertex_count(),
            mesh.triangles(),
            &face_edge_lengths(&mesh),
        )
        .unwrap();
        let d = relative_difference(&l, &intrinsic);
        assert!(d < 1e-12, "{name}: relative difference {d:e}");
        // Total mass is the total area.
        let area: f64 = koebe_mesh::geometry::face_areas(&mesh).iter().sum();
        let lumped: f64 = lumped_mass(&mesh).iter().sum();
        assert!(
            (lumped - area).abs() <= 1e-12 * area,
            "{name}: lumped mass {lumped} vs area {area}"
        );
    }
}

#[test]
fn result_does_not_depend_on_thread_count() {
    let (mesh, _) = jittered_grid(40, 0.3, 3);
    let run = |threads| {
        rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .unwrap()
            .install(|| cotan_laplacian(&mesh))
    };
    let (a, b) = (run(1), run(4));
    assert_eq!(a.symbolic().col_ptr(), b.symbolic().col_ptr());
    assert_eq!(a.symbolic().row_idx(), b.symbolic().row_idx());
    assert_eq!(a.val(), b.val());
}

#[test]
fn degenerate_faces() {
    // Face 1 has collinear corners.
    let mesh = TriMesh::from_planar(
        &[[0.0, 0.0], [1.0, 0.0], [0.0, 1.0], [2.0, 0.0]],
        vec![[0, 1, 2], [0, 3, 1]],
    )
    .unwrap();
    assert_eq!(
        try_cotan_laplacian(&mesh).unwrap_err(),
        DiscreteError::DegenerateFace { face: 1, area: 0.0 }
    );
    let l = cotan_laplacian(&mesh);
    assert!(l.val().iter().all(|v| v.is_finite()));
    // Face 1 contributes explicit zeros: the pattern includes edge (0, 3).
    assert!(koebe_linalg::triplets(&l).any(|(r, c, v)| r == 3 && c == 0 && v == 0.0));
    let lengths = face_edge_lengths(&mesh);
    assert!(matches!(
        try_cotan_laplacian_from_lengths(4, mesh.triangles(), &lengths),
        Err(DiscreteError::DegenerateFace { face: 1, .. })
    ));
    let mut bad = lengths.clone();
    bad[0][2] = f64::NAN;
    assert_eq!(
        try_cotan_laplacian_from_lengths(4, mesh.triangles(), &bad).unwrap_err(),
        DiscreteError::NonFiniteFace { face: 0 }
    );
    assert_eq!(
        try_cotan_laplacian_from_lengths(3, mesh.triangles(), &lengths).unwrap_err(),
        DiscreteError::VertexOutOfRange {
            face: 1,
            vertex: 3,
            vertex_count: 3
        }
    );
    assert!(matches!(
        try_cotan_laplacian_from_lengths(4, mesh.triangles(), &lengths[..1]),
        Err(DiscreteError::CountMismatch { .. })
    ));
    // The infallible length version skips what it cannot use.
    let skipped = cotan_laplacian_from_lengths(3, mesh.triangles(), &lengths);
    assert_eq!(skipped.nrows(), 3);
    // Triangle inequality violated.
    assert!(matches!(
        face_cotangents_from_lengths([3.0, 1.0, 1.0]),
        Err(FaceDefect::Degenerate(_))
    ));
}

#[test]
fn cotangents_of_known_triangles() {
    // Right isosceles: angles pi/2, pi/4, pi/4.
    let c = face_cotangents_from_lengths([2f64.sqrt(), 1.0, 1.0]).unwrap();
    assert!(c[0].abs() < 1e-15 && (c[1] - 1.0).abs() < 1e-15 && (c[2] - 1.0).abs() < 1e-15);
    // Equilateral: cot(pi/3) = 1/sqrt(3).
    let c = face_cotangents_from_positions([
        [0.0, 0.0, 0.0],
        [1.0, 0.0, 0.0],
        [0.5, 3f64.sqrt() / 2.0, 0.0],
    ])
    .unwrap();
    assert!(c.iter().all(|v| (v - 1.0 / 3f64.sqrt()).abs() < 1e-15));
    // Needle triangle: lengths 1, 1, 1e-9 (apex angle ~1e-9, cot ~ 1e9; base angles cot ~ 5e-10).
    let eps = 1e-9;
    let c = face_cotangents_from_lengths([eps, 1.0, 1.0]).unwrap();
    // cot(theta) with sin(theta / 2) = eps / 2: cos / sin = (1 - eps^2 / 2) / (eps sqrt(1 - eps^2 / 4)).
    let exact_apex = (1.0 - eps * eps / 2.0) / (eps * (1.0 - eps * eps / 4.0).sqrt());
    assert!(
        (c[0] - exact_apex).abs() / exact_apex < 1e-12,
        "{} vs {exact_apex}",
        c[0]
    );
    // Base angles: cot = tan(theta / 2) = (eps / 2) / sqrt(1 - eps^2 / 4), a relative 1e-12 at 5e-10.
    let exact_base = eps / 2.0 / (1.0 - eps * eps / 4.0).sqrt();
    assert!(
        (c[1] - exact_base).abs() <= 1e-12 * exact_base,
        "{} vs {exact_base}",
        c[1]
    );
    assert!(
        (c[2] - exact_base).abs() <= 1e-12 * exact_base,
        "{} vs {exact_base}",
        c[2]
    );
}

#[test]
fn uniform_laplacian_counts_neighbours() {
    let (mesh, boundary) = jittered_grid(6, 0.2, 1);
    let l = uniform_laplacian(&mesh);
    check_laplacian_properties(&l, "uniform");
    let d = diagonal_of(&l);
    // Corner (0, 0) lies on one diagonal-split cell with the (a, b, c), (a, c, d) split: 3 neighbours.
    assert_eq!(d[0], 3.0);
    // Interior vertices of this triangulation have 4 or 8 neighbours (alternating diagonals).
    let mut is_boundary = vec![false; mesh.vertex_count()];
    boundary
        .iter()
        .for_each(|&v| is_boundary[v as usize] = true);
    assert!((0..mesh.vertex_count())
        .filter(|&i| !is_boundary[i])
        .all(|i| d[i] == 4.0 || d[i] == 8.0));
    assert!(l.val().iter().all(|&v| v == -1.0 || v >= 2.0));
    let t = torus(8, 6, 2.0, 1.0);
    assert!(diagonal_of(&uniform_laplacian(&t))
        .iter()
        .all(|&v| v == 6.0));
    assert_eq!(
        uniform_laplacian_from_triangles(2, &[[0, 1, 2]]).unwrap_err(),
        DiscreteError::VertexOutOfRange {
            face: 0,
            vertex: 2,
            vertex_count: 2
        }
    );
}

#[test]
fn face_block_assembly_equals_triplet_assembly() {
    let t = torus(14, 9, 2.0, 0.7);
    let cot = face_cotangents(&t).unwrap();
    let mut b = koebe_linalg::TripletBuilder::new(t.vertex_count(), t.vertex_count());
    for (tri, c) in t.triangles().iter().zip(&cot) {
        for k in 0..3 {
            let (i, j) = (tri[(k + 1) % 3] as usize, tri[(k + 2) % 3] as usize);
            let w = 0.5 * c[k];
            b.extend([(i, j, -w), (j, i, -w), (i, i, w), (j, j, w)]);
        }
    }
    let reference = b.build().unwrap();
    let l = cotan_laplacian(&t);
    assert_eq!(l.symbolic().row_idx(), reference.symbolic().row_idx());
    let d = relative_difference(&l, &reference);
    assert!(d < 1e-15, "{d:e}");
    // A general block: entries land at (t[a], t[b]).
    let m = assemble_face_blocks(3, &[[2, 0, 1]], |_| {
        [[1.0, 2.0, 3.0], [4.0, 5.0, 6.0], [7.0, 8.0, 9.0]]
    })
    .unwrap();
    let dense = m.to_dense();
    assert_eq!(dense[(2, 0)], 2.0);
    assert_eq!(dense[(1, 2)], 7.0);
    assert_eq!(dense[(0, 0)], 5.0);
    assert!(matches!(
        assemble_face_blocks(2, &[[0, 1, 2]], |_| [[0.0; 3]; 3]),
        Err(DiscreteError::VertexOutOfRange {
            face: 0,
            vertex: 2,
            vertex_count: 2
        })
    ));
}

#[test]
fn dirichlet_solve_reproduces_linear_functions() {
    // The cotan Laplacian is exact on linear functions, so the harmonic extension of linear
    // boundary data is that linear function: a known answer for a mesh-sized Cholesky.
    let (mesh, boundary) = jittered_grid(48, 0.3, 12);
    let n = mesh.vertex_count();
    let l = cotan_laplacian(&mesh);
    let mut on_boundary = vec![false; n];
    boundary
        .iter()
        .for_each(|&v| on_boundary[v as usize] = true);
    let interior: Vec<usize> = (0..n).filter(|&v| !on_boundary[v]).collect();
    let bnd: Vec<usize> = boundary.iter().map(|&v| v as usize).collect();
    let exact: Vec<f64> = mesh
        .positions()
        .iter()
        .map(|p| 2.0 * p[0] - 0.5 * p[1] + 1.0)
        .collect();
    let lii = koebe_linalg::submatrix(&l, &interior, &interior);
    let lib = koebe_linalg::submatrix(&l, &interior, &bnd);
    let ub: Vec<f64> = bnd.iter().map(|&v| exact[v]).collect();
    let rhs: Vec<f64> = mul_vec(&lib, &ub).iter().map(|v| -v).collect();
    let mut chol = koebe_linalg::Cholesky::new(&lii).unwrap();
    let ui = chol.solve(&rhs);
    let err = interior
        .iter()
        .zip(&ui)
        .map(|(&v, u)| (u - exact[v]).abs())
        .fold(0.0, f64::max);
    assert!(err < 1e-12, "max error {err:e}");
    // A new metric on the same connectivity: refactor with the kept symbolic factorization.
    let moved = mesh
        .with_positions(
            mesh.positions()
                .iter()
                .map(|p| {
                    [
                        p[0] + 0.02 * (7.0 * p[1]).sin() * p[0] * (1.0 - p[0]),
                        p[1],
                        0.0,
                    ]
                })
                .collect(),
        )
        .unwrap();
    let l2 = cotan_laplacian(&moved);
    let lii2 = koebe_linalg::submatrix(&l2, &interior, &interior);
    chol.refactor(&lii2).unwrap();
    let exact2: Vec<f64> = moved
        .positions()
        .iter()
        .map(|p| 2.0 * p[0] - 0.5 * p[1] + 1.0)
        .collect();
    let ub2: Vec<f64> = bnd.iter().map(|&v| exact2[v]).collect();
    let rhs2: Vec<f64> = mul_vec(&koebe_linalg::submatrix(&l2, &interior, &bnd), &ub2)
        .iter()
        .map(|v| -v)
        .collect();
    let ui2 = chol.solve(&rhs2);
    let err2 = interior
        .iter()
        .zip(&ui2)
        .map(|(&v, u)| (u - exact2[v]).abs())
        .fold(0.0, f64::max);
    assert!(err2 < 1e-12, "after refactor: max error {err2:e}");
}
