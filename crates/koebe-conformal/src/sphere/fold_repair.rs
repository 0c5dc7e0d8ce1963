//! Repair of the inward faces of a map onto the unit sphere, through the planar repair of
//! [`crate::fold_repair`] in a gnomonic chart.
//!
//! The gnomonic (central) projection from the sphere's centre onto the plane tangent at a unit
//! vector `n` sends `x` with `x . n > 0` to `x / (x . n)`, so it sends great circles to straight
//! lines. For three points on the plane `{y . n = 1}`, written `n + u t1 + v t2` with `t1 x t2 =
//! n`, the determinant `det[a, b, c]` equals twice the signed area of the planar triangle of their
//! `(u, v)`, and the projection scales each point by a positive factor: a face faces outward
//! (`det > 0`, the flip test of [`super::flipped_faces`]) exactly when its chart image is
//! counter-clockwise. So the faces of a cap around a fold are repaired as a planar map, the cap's
//! rim (every vertex of a face leaving the cap) held, and the moved vertices are carried back by
//! normalizing.

use crate::bijectivity::is_degenerate;
use crate::error::ConformalError;
use crate::fold_repair::{repair_with_fixed, FoldRepair};
use koebe_mesh::geometry::{cross, dot, norm, sub};
use koebe_mesh::TriMesh;

/// Cosine of the angular radius of the cap laid out around a bad face (about 70 degrees: well
/// inside the hemisphere where the chart is defined).
const CAP_COS: f64 = 0.34;

/// Faces of the sphere map `positions` that face inward or are degenerate: `det[a, b, c] <= 0`,
/// or an edge cross product within rounding of zero (as in
/// [`crate::bijectivity::sphere_certificate`]).
pub fn bad_sphere_faces(mesh: &TriMesh, positions: &[[f64; 3]]) -> Vec<usize> {
    (0..mesh.face_count())
        .filter(|&f| {
            let [a, b, c] = mesh.triangles()[f].map(|v| positions[v as usize]);
            let (e1, e2) = (sub(b, a), sub(c, a));
            dot(a, cross(b, c)) <= 0.0 || is_degenerate(norm(cross(e1, e2)), norm(e1), norm(e2))
        })
        .collect()
}

/// Repairs the inward and degenerate faces of the map `positions` (#V unit vectors) of the closed
/// mesh `mesh` onto the unit sphere in place (module documentation): each bad face in turn gets
/// the cap around it repaired in its gnomonic chart. Never leaves more bad faces than it was
/// given; the ids in the result are those of `mesh`.
///
/// Fails with [`ConformalError::CountMismatch`] if `positions` does not have one entry per vertex.
pub fn repair_sphere_folds(
    mesh: &TriMesh,
    positions: &mut [[f64; 3]],
) -> Result<FoldRepair, ConformalError> {
    if positions.len() != mesh.vertex_count() {
        return Err(ConformalError::CountMismatch {
            what: "sphere positions",
            expected: mesh.vertex_count(),
            found: positions.len(),
        });
    }
    let mut bad = bad_sphere_faces(mesh, positions);
    let mut report = FoldRepair {
        bad_faces_before: bad.len(),
        ..FoldRepair::default()
    };
    if bad.is_empty() {
        return Ok(report);
    }
    let original = positions.to_vec();
    let mut tried = vec![false; mesh.face_count()];
    while let Some(&f) = bad.iter().find(|&&f| !tried[f]) {
        tried[f] = true;
        let [a, b, c] = mesh.triangles()[f].map(|v| positions[v as usize]);
        let sum = [a[0] + b[0] + c[0], a[1] + b[1] + c[1], a[2] + b[2] + c[2]];
        let length = norm(sum);
        if !(length.is_finite() && length > 0.0) {
            continue;
        }
        let centre = sum.map(|x| x / length);
        let cap = repair_cap(mesh, positions, centre)?;
        report.rings = report.rings.max(cap.rings);
        report.whole_interior |= cap.whole_interior;
        bad = bad_sphere_faces(mesh, positions);
    }
    report.bad_faces_after = bad.len();
    if report.bad_faces_after > report.bad_faces_before {
        positions.copy_from_slice(&original);
        report.bad_faces_after = report.bad_faces_before;
    }
    report.moved_vertex_ids = (0..mesh.vertex_count() as u32)
        .filter(|&v| positions[v as usize] != original[v as usize])
        .collect();
    report.moved_vertices = report.moved_vertex_ids.len();
    Ok(report)
}

/// Repairs the faces of the cap `{x . centre > CAP_COS}` in the gnomonic chart at `centre`.
fn repair_cap(
    mesh: &TriMesh,
    positions: &mut [[f64; 3]],
    centre: [f64; 3],
) -> Result<FoldRepair, ConformalError> {
    let inside: Vec<bool> = positions
        .iter()
        .map(|&p| dot(p, centre) > CAP_COS)
        .collect();
    let mut local = vec![u32::MAX; positions.len()];
    let mut global = Vec::new();
    let mut triangles = Vec::new();
    let mut rim = vec![false; positions.len()];
    for t in mesh.triangles() {
        if t.iter().all(|&v| inside[v as usize]) {
            let mapped = t.map(|v| {
                if local[v as usize] == u32::MAX {
                    local[v as usize] = global.len() as u32;
                    global.push(v);
                }
                local[v as usize]
            });
            triangles.push(mapped);
        } else {
            for &v in t {
                rim[v as usize] = true;
            }
        }
    }
    if triangles.is_empty() {
        return Ok(FoldRepair::default());
    }
    // An orthonormal frame (t1, t2, centre) with t1 x t2 = centre.
    let helper = if centre[0].abs() < 0.9 {
        [1.0, 0.0, 0.0]
    } else {
        [0.0, 1.0, 0.0]
    };
    let t1 = {
        let c = cross(helper, centre);
        let l = norm(c);
        c.map(|x| x / l)
    };
    let t2 = cross(centre, t1);
    let mut uv: Vec<[f64; 2]> = global
        .iter()
        .map(|&v| {
            let p = positions[v as usize];
            let s = dot(p, centre);
            [dot(p, t1) / s, dot(p, t2) / s]
        })
        .collect();
    let fixed: Vec<bool> = global.iter().map(|&v| rim[v as usize]).collect();
    let chart = TriMesh::new(uv.iter().map(|p| [p[0], p[1], 0.0]).collect(), triangles)?;
    let repair = repair_with_fixed(&chart, &mut uv, &fixed)?;
    for &k in &repair.moved_vertex_ids {
        let [u, v] = uv[k as usize];
        let y = [
            centre[0] + u * t1[0] + v * t2[0],
            centre[1] + u * t1[1] + v * t2[1],
            centre[2] + u * t1[2] + v * t2[2],
        ];
        let l = norm(y);
        positions[global[k as usize] as usize] = y.map(|x| x / l);
    }
    Ok(repair)
}
