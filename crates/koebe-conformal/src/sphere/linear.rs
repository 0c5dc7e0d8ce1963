//! The linear spherical conformal map: two punctured cotan Laplace solves and stereographic lifts.
//!
//! First solve (Choi, Lam, Lui 2015, section 3): remove the most regular face `T1 = (a, b, c)`; the
//! rest is a disk whose boundary is the three edges of `T1`. Pin `a, c, b` counter-clockwise to an
//! equilateral triangle in the plane and solve `L_ff z_f = -L_fp z_p` (cotan Laplacian of the input,
//! `f` free, `p` pinned) for a complex `z`. Inverse stereographic projection sends the outside of the
//! triangle (the puncture) to the north pole.
//!
//! The pinned triangle is only an approximation of the true image of the puncture, so the first map
//! is least accurate near the north pole. Second solve: take the face `T2` whose image is nearest the
//! south pole (far from `T1`, where the first map is accurate), pass to the chart of the opposite
//! pole `w = 1 / z`, pin the vertices of `T2` at their `w` from the first solve and solve the Laplace
//! problem again. `T1` now sits in the middle of the chart, where the solution is accurate. This is
//! the south-pole step of Choi, Lam and Lui with the Linear Beltrami Solver replaced by the cotan
//! Laplacian of the input: for piecewise linear maps the Beltrami system with the coefficient of
//! "chart -> input surface" is the cotan Laplacian of the input, so the two coincide.
//!
//! Cost: one cotan Laplacian, two sparse Cholesky factorizations (of `#V - 3` unknowns each), two
//! complex solves.

use super::check_sphere_topology;
use crate::error::ConformalError;
use koebe_linalg::{mul_vec_complex, Cholesky, Complex64, SparseMatrix, SymbolicCholesky};
use koebe_mesh::geometry::corner_angles;
use koebe_mesh::TriMesh;
use serde::{Deserialize, Serialize};

/// Result of [`linear_sphere_map`].
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct LinearSphereMap {
    /// Image of every vertex on the unit sphere, #V.
    pub positions: Vec<[f64; 3]>,
    /// The faces pinned by the first and the second solve.
    pub punctures: [usize; 2],
}

/// Linear conformal map of a closed genus-0 mesh onto the unit sphere by two punctured Laplace
/// solves (module docs; Choi, Lam, Lui, "FLASH", SIAM J. Imaging Sci. 8(1), 2015, with the south-pole
/// correction done by a second cotan solve). Not normalized: compose with
/// [`super::center_by_area`] to fix the Mobius freedom.
///
/// `mesh`: closed genus-0 surface, #V >= 4. Returns #V unit vectors and the two punctured faces.
///
/// Fails like [`check_sphere_topology`], with [`ConformalError::Linalg`] if a Laplacian block cannot
/// be factored, and with [`ConformalError::NonFiniteResult`] if a solve produces a non-finite value
/// (which a valid mesh does not).
pub fn linear_sphere_map(mesh: &TriMesh) -> Result<LinearSphereMap, ConformalError> {
    check_sphere_topology(mesh)?;
    let n = mesh.vertex_count();
    let triangles = mesh.triangles();
    let laplacian = koebe_discrete::cotan_laplacian(mesh);

    // First solve: the most regular face (largest smallest angle; first index on ties) is pinned.
    let angles = corner_angles(mesh);
    let mut first = 0;
    for (f, a) in angles.iter().enumerate() {
        if min3(*a) > min3(angles[first]) {
            first = f;
        }
    }
    let [a, b, c] = triangles[first];
    // The disk's boundary with the surface on its left runs a -> c -> b.
    let corner = |k: f64| Complex64::from_polar(1.0, k * std::f64::consts::TAU / 3.0);
    let pins = [
        (a as usize, corner(0.0)),
        (c as usize, corner(1.0)),
        (b as usize, corner(2.0)),
    ];
    let mut symbolic = None;
    let z = pinned_harmonic(&laplacian, n, &pins, "linear sphere map", &mut symbolic)?;

    // Second solve: the face nearest z = 0 that does not touch T1.
    let mut second = None;
    let mut best = f64::INFINITY;
    for (f, t) in triangles.iter().enumerate() {
        if t.iter().any(|v| triangles[first].contains(v)) {
            continue;
        }
        let r = t.iter().map(|&v| z[v as usize].norm()).fold(0.0, f64::max);
        if r < best {
            best = r;
            second = Some(f);
        }
    }
    let second = second.ok_or(ConformalError::InvalidArgument(
        "linear sphere map needs a face that does not touch the first puncture".into(),
    ))?;
    // The chart of the opposite pole is w = 1 / (z - z_c), z_c the centroid of T2 in z, so that
    // the pole of w lies inside T2 and the pinned values surround it (with z_c outside T2 the
    // pinned triangle would come out with the wrong orientation).
    let z_c = triangles[second]
        .iter()
        .map(|&v| z[v as usize])
        .sum::<Complex64>()
        / 3.0;
    let pins2: Vec<(usize, Complex64)> = triangles[second]
        .iter()
        .map(|&v| (v as usize, (z[v as usize] - z_c).inv()))
        .collect();
    let w = pinned_harmonic(&laplacian, n, &pins2, "linear sphere map", &mut symbolic)?;
    let positions: Vec<[f64; 3]> = w.iter().map(|&w| sphere_from_south_chart(w)).collect();

    // Both charts are orientation preserving, so a face of the output that faces inward is a genuine
    // fold of the linear map (negative cotan weights), which the refinements never add to.
    Ok(LinearSphereMap {
        positions,
        punctures: [first, second],
    })
}

fn min3(a: [f64; 3]) -> f64 {
    a[0].min(a[1]).min(a[2])
}

/// Solves the Laplace problem `L z = 0` at every vertex but the pinned ones, which take the given
/// complex values. The pinned rows and columns are replaced by those of the identity in place (their
/// entries kept as explicit zeros), so every pinning of one mesh has the same sparsity pattern and the
/// second solve of the linear map reuses the first one's symbolic factorization (`symbolic`).
fn pinned_harmonic(
    laplacian: &SparseMatrix,
    n: usize,
    pins: &[(usize, Complex64)],
    method: &'static str,
    symbolic: &mut Option<SymbolicCholesky>,
) -> Result<Vec<Complex64>, ConformalError> {
    let mut pinned = vec![false; n];
    let mut values = vec![Complex64::new(0.0, 0.0); n];
    for &(v, z) in pins {
        pinned[v] = true;
        values[v] = z;
    }
    // Right-hand side -L_fp z_p at free vertices: the Laplacian applied to the pinned values
    // alone; the pinned rows of the identity return the pinned values themselves.
    let coupling = mul_vec_complex(laplacian, &values);
    let rhs: Vec<Complex64> = (0..n)
        .map(|v| if pinned[v] { values[v] } else { -coupling[v] })
        .collect();
    let structure = laplacian.symbolic();
    let mut system = laplacian.clone();
    let entries = system.val_mut();
    for j in 0..n {
        let range = structure.col_range(j);
        for (k, &i) in range.clone().zip(structure.row_idx()[range].iter()) {
            if pinned[i] || pinned[j] {
                entries[k] = if i == j { 1.0 } else { 0.0 };
            }
        }
    }
    let factor = match symbolic {
        Some(sym) => Cholesky::with_symbolic(sym, &system)?,
        None => {
            let factor = Cholesky::new(&system)?;
            *symbolic = Some(factor.symbolic().clone());
            factor
        }
    };
    let values = factor.solve_complex(&rhs);
    if let Some(v) = values
        .iter()
        .position(|z| !(z.re.is_finite() && z.im.is_finite()))
    {
        return Err(ConformalError::NonFiniteResult { method, vertex: v });
    }
    Ok(values)
}

/// The point of the unit sphere with coordinate `z` in the chart of the north pole, oriented so that
/// a counter-clockwise planar triangle lands counter-clockwise seen from outside (used by the tests
/// to check the orientation of the south chart against it):
/// `(2 Re z, -2 Im z, |z|^2 - 1) / (|z|^2 + 1)` (inverse stereographic projection of `conj z`).
#[cfg(test)]
fn sphere_from_north_chart(z: Complex64) -> [f64; 3] {
    let r2 = z.norm_sqr();
    let s = 1.0 / (r2 + 1.0);
    [2.0 * z.re * s, -2.0 * z.im * s, (r2 - 1.0) * s]
}

/// The same point in the chart of the south pole, `w = 1 / z`: `(2 Re w, 2 Im w, 1 - |w|^2) /
/// (|w|^2 + 1)`; finite at `w = 0` (the north pole).
pub(crate) fn sphere_from_south_chart(w: Complex64) -> [f64; 3] {
    let r2 = w.norm_sqr();
    let s = 1.0 / (r2 + 1.0);
    [2.0 * w.re * s, 2.0 * w.im * s, (1.0 - r2) * s]
}

#[cfg(test)]
mod tests {
    use super::super::orientation;
    use super::*;

    #[test]
    fn charts_agree_and_preserve_orientation() {
        let z = Complex64::new(0.3, -1.7);
        let p = sphere_from_north_chart(z);
        let q = sphere_from_south_chart(z.inv());
        for k in 0..3 {
            assert!((p[k] - q[k]).abs() < 1e-15);
        }
        // A small counter-clockwise planar triangle around z faces outward on the sphere.
        let h = 1e-3;
        let t = [z, z + h, z + Complex64::new(0.0, h)].map(sphere_from_north_chart);
        assert!(orientation(&t, &[0, 1, 2]) > 0.0);
        let w = z.inv();
        let t = [w, w + h, w + Complex64::new(0.0, h)].map(sphere_from_south_chart);
        assert!(orientation(&t, &[0, 1, 2]) > 0.0);
    }
}
