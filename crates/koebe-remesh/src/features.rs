//! Feature edges: input edges where the surface bends sharply (creases of machined parts, the
//! rims of a scan's cut-outs), kept by the remeshing as constraint edges in the parameter domain
//! and so as polylines of the output in 3D.
//!
//! An interior edge is a feature when the angle between the normals of its two faces (the
//! exterior dihedral angle, 0 on a flat surface) exceeds the threshold. Feature lines are sampled
//! at the target spacing like seams (module `seams`), each sample on an input feature edge, and
//! consecutive samples joined by constraint edges; the conformal map is linear on each input
//! face, so an input edge is a straight segment in the domain, and where a crease is straight
//! between samples the output follows it exactly. The nodes of the feature graph (where three or
//! more feature edges meet, or a line ends) are kept, and where the boundary turns by more than
//! the threshold ([`boundary_corners`]) the corner is kept as a boundary vertex.

use koebe_mesh::geometry::{dot, face_normals, norm, sub};
use koebe_mesh::TriMesh;
use std::collections::HashMap;

/// The interior edges of `mesh` whose two faces' normals differ by more than `threshold_deg`
/// degrees, each as its two vertices (smaller index first), sorted.
pub fn feature_edges(mesh: &TriMesh, threshold_deg: f64) -> Vec<[u32; 2]> {
    let normals = face_normals(mesh);
    let mut sides: HashMap<[u32; 2], Vec<usize>> = HashMap::new();
    for (f, t) in mesh.triangles().iter().enumerate() {
        for c in 0..3 {
            let (a, b) = (t[c], t[(c + 1) % 3]);
            sides.entry([a.min(b), a.max(b)]).or_default().push(f);
        }
    }
    let cos_limit = threshold_deg.to_radians().cos();
    let mut out: Vec<[u32; 2]> = sides
        .into_iter()
        .filter_map(|(e, faces)| {
            let [f, g] = faces[..] else {
                return None;
            };
            let (m, n) = (normals[f], normals[g]);
            let lengths = norm(m) * norm(n);
            (lengths > 0.0 && dot(m, n) < cos_limit * lengths).then_some(e)
        })
        .collect();
    out.sort_unstable();
    out
}

/// The boundary vertices of `mesh` where its boundary turns by more than `threshold_deg` degrees
/// (the angle between the incoming and the outgoing boundary edge; 0 on a straight boundary):
/// corners that a resampled boundary keeps.
pub fn boundary_corners(
    positions: &[[f64; 3]],
    boundary_loops: &[Vec<u32>],
    threshold_deg: f64,
) -> Vec<u32> {
    let cos_limit = threshold_deg.to_radians().cos();
    let mut out = Vec::new();
    for lp in boundary_loops {
        let m = lp.len();
        for k in 0..m {
            let [a, b, c] =
                [lp[(k + m - 1) % m], lp[k], lp[(k + 1) % m]].map(|v| positions[v as usize]);
            let (u, w) = (sub(b, a), sub(c, b));
            let lengths = norm(u) * norm(w);
            if lengths > 0.0 && dot(u, w) < cos_limit * lengths {
                out.push(lp[k]);
            }
        }
    }
    out.sort_unstable();
    out
}
