//! Synthetic deformations with a known correspondence, for checking registrations against the
//! truth: the deformed copy keeps the mesh's vertices and faces, so vertex `i` of the copy is the
//! true image of vertex `i` of the original.

use crate::error::QcError;
use koebe_mesh::TriMesh;

/// The face with its lower part pulled down (a jaw opening, ramping in smoothly from 15% of the
/// height above the mouth line, at 30% of the height, to its full 6% of the height 40% further
/// down) and the sides of the mouth lifted (a smile of up to 3% of the height), the mouth region
/// pushed back by 2% of the height: a smooth displacement of the face looking along `z`, `y`
/// up, the sizes relative to its bounding box.
///
/// Fails with [`QcError::Mesh`] only if the moved positions are refused (never for a mesh of
/// finite positions).
pub fn jaw_opening_and_smile(mesh: &TriMesh) -> Result<TriMesh, QcError> {
    let (mut lo, mut hi) = ([f64::INFINITY; 3], [f64::NEG_INFINITY; 3]);
    for p in mesh.positions() {
        for k in 0..3 {
            lo[k] = lo[k].min(p[k]);
            hi[k] = hi[k].max(p[k]);
        }
    }
    let (h, w, cx) = (hi[1] - lo[1], hi[0] - lo[0], 0.5 * (lo[0] + hi[0]));
    let mouth = lo[1] + 0.3 * h;
    let moved = mesh
        .positions()
        .iter()
        .map(|p| {
            let below = ((mouth + 0.15 * h - p[1]) / (0.4 * h)).clamp(0.0, 1.0);
            let jaw = -0.06 * h * below * below * (3.0 - 2.0 * below);
            let s = (p[0] - cx) / (0.3 * w);
            let near_mouth = (-((p[1] - mouth) / (0.12 * h)).powi(2)).exp();
            let smile = 0.03 * h * s * s * (-s * s).exp() * near_mouth;
            [p[0], p[1] + jaw + smile, p[2] - 0.02 * h * near_mouth]
        })
        .collect();
    Ok(mesh.with_positions(moved)?)
}
