//! Any bytes given to the Gifti reader give a mesh or an error, never a panic.
#![no_main]

use koebe_mesh::io::{read_mesh_from_bytes, MeshFormat};
use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    if let Ok(loaded) = read_mesh_from_bytes(data, MeshFormat::Gifti) {
        // Whatever is accepted is a valid mesh: every index in range.
        let n = loaded.mesh.vertex_count() as u32;
        assert!(loaded.mesh.triangles().iter().flatten().all(|&v| v < n));
    }
});
