//! Synthetic deformations with a known correspondence, for checking registrations against the
//! truth: the deformed copy keeps the mesh's vertices and faces, so vertex `i` of the copy is the
//! true image of vertex `i` of the original.

use crate::error::QcError;
use crate::image_registration::{GreyImage, ImageLandmark};
use koebe_mesh::geometry::bounding_box;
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
    let (lo, hi) = bounding_box(mesh.positions());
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

/// An image pair with a known map: the moving image `pattern` (a function on the unit square)
/// sampled on `size` by `size` pixels, the fixed image `pattern` sampled at `warp` of each pixel
/// (`warp` maps the fixed image's pixel coordinates into the moving image's), and one landmark at
/// each point of `fractions` (fractions of the side), matched to its image under `warp`.
///
/// Fails with the image's error only for `size` 0.
pub fn warped_image_pair(
    size: usize,
    pattern: impl Fn(f64, f64) -> f64,
    warp: impl Fn([f64; 2]) -> [f64; 2],
    fractions: &[[f64; 2]],
) -> Result<(GreyImage, GreyImage, Vec<ImageLandmark>), QcError> {
    let side = size.saturating_sub(1) as f64;
    let moving = GreyImage::from_fn(size, size, |x, y| pattern(x / side, y / side))?;
    let fixed = GreyImage::from_fn(size, size, |x, y| {
        let q = warp([x, y]);
        pattern(q[0] / side, q[1] / side)
    })?;
    let landmarks = fractions
        .iter()
        .map(|r| {
            let p = [r[0] * side, r[1] * side];
            ImageLandmark {
                fixed: p,
                moving: warp(p),
            }
        })
        .collect();
    Ok((moving, fixed, landmarks))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A shift of one pixel to the right: the fixed image is the moving one read one pixel to the
    /// right, and each landmark of the moving image sits one pixel right of its fixed partner.
    #[test]
    fn warped_image_pair_reads_the_moving_image_through_the_warp() {
        let pattern = |s: f64, t: f64| s + 10.0 * t;
        let (moving, fixed, landmarks) =
            warped_image_pair(11, pattern, |p| [p[0] + 1.0, p[1]], &[[0.5, 0.2]]).unwrap();
        for y in 0..11 {
            for x in 0..10 {
                let (m, f) = (moving.get(x + 1, y).unwrap(), fixed.get(x, y).unwrap());
                assert!((m - f).abs() < 1e-12, "pixel ({x}, {y}): {f} against {m}");
            }
        }
        assert_eq!(landmarks.len(), 1);
        assert_eq!(landmarks[0].fixed, [5.0, 2.0]);
        assert_eq!(landmarks[0].moving, [6.0, 2.0]);
    }
}
