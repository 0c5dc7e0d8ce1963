//! Reading speed on a 1M-face grid, binary PLY and OBJ. Not a timing test: it prints what it
//! measures and checks the result. Run with
//! `cargo test --release -p koebe-mesh --test io_speed -- --ignored --nocapture`.

use koebe_mesh::io::{encode_mesh, read_mesh_from_bytes, MeshFormat, WriteOptions};
use koebe_mesh::TriMesh;
use std::time::Instant;

/// A wavy n x n vertex grid, 2 (n - 1)^2 triangles.
fn grid(n: u32) -> TriMesh {
    let mut positions = Vec::with_capacity((n * n) as usize);
    for j in 0..n {
        for i in 0..n {
            let (x, y) = (i as f64 / n as f64, j as f64 / n as f64);
            positions.push([x, y, (7.0 * x).sin() * (5.0 * y).cos() * 0.1]);
        }
    }
    let mut triangles = Vec::with_capacity(2 * ((n - 1) * (n - 1)) as usize);
    for j in 0..n - 1 {
        for i in 0..n - 1 {
            let a = j * n + i;
            triangles.push([a, a + 1, a + n + 1]);
            triangles.push([a, a + n + 1, a + n]);
        }
    }
    TriMesh::new(positions, triangles).unwrap()
}

#[test]
#[ignore = "speed measurement: run in release"]
fn read_one_million_faces() {
    let mesh = grid(709);
    assert!(mesh.face_count() > 1_000_000);
    for (format, label) in [
        (MeshFormat::Ply, "binary PLY"),
        (MeshFormat::Obj, "OBJ"),
        (MeshFormat::Off, "OFF"),
    ] {
        let bytes = encode_mesh(&mesh, format, &WriteOptions::default()).unwrap();
        let mut best = f64::INFINITY;
        for _ in 0..3 {
            let t = Instant::now();
            let loaded = read_mesh_from_bytes(&bytes, format).unwrap();
            best = best.min(t.elapsed().as_secs_f64());
            assert_eq!(loaded.mesh, mesh, "{label}");
        }
        println!(
            "{label}: {} faces, {} vertices, {:.1} MB: best of 3 {:.1} ms",
            mesh.face_count(),
            mesh.vertex_count(),
            bytes.len() as f64 / 1e6,
            best * 1e3
        );
    }
}
