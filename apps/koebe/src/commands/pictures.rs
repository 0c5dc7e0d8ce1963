//! The pictures the map commands draw, with the same look everywhere.

use anyhow::{Context, Result};
use koebe_mesh::TriMesh;
use koebe_viz::{
    render_layout_heat_map, render_sphere, render_surface, ColorScale, Coloring, Colormap,
    LayoutOptions, SphereOptions, SurfaceOptions, Texture,
};
use std::path::Path;

/// The planar layout coloured by per-face quasiconformal distortion, with a colour bar.
pub fn layout_distortion(path: &Path, mesh: &TriMesh, uv: &[[f64; 2]], qc: &[f64]) -> Result<()> {
    let options = LayoutOptions {
        title: "quasiconformal distortion".to_string(),
        ..LayoutOptions::default()
    };
    let picture = render_layout_heat_map(uv, mesh.triangles(), qc, &options)?;
    crate::output::create_parent(path)?;
    picture
        .save_png(path)
        .with_context(|| format!("cannot write {}", path.display()))
}

/// The surface, shaded, with a checkerboard pulled back through the planar map `uv`.
pub fn surface_checkerboard(path: &Path, mesh: &TriMesh, uv: &[[f64; 2]]) -> Result<()> {
    let (lo, hi) = bounds(uv);
    let size = (hi[0] - lo[0]).max(hi[1] - lo[1]).max(f64::MIN_POSITIVE);
    // Normalize so that the checkerboard has the same number of squares across every map.
    let normalized: Vec<[f64; 2]> = uv
        .iter()
        .map(|p| [(p[0] - lo[0]) / size, (p[1] - lo[1]) / size])
        .collect();
    let coloring = Coloring::Texture {
        uv: &normalized,
        texture: Texture::checkerboard(24),
    };
    let picture = render_surface(
        mesh.positions(),
        mesh.triangles(),
        &coloring,
        &SurfaceOptions::default(),
    )?;
    crate::output::create_parent(path)?;
    picture
        .save_png(path)
        .with_context(|| format!("cannot write {}", path.display()))
}

fn bounds(uv: &[[f64; 2]]) -> ([f64; 2], [f64; 2]) {
    uv.iter().fold(
        ([f64::INFINITY; 2], [f64::NEG_INFINITY; 2]),
        |(lo, hi), p| {
            (
                [lo[0].min(p[0]), lo[1].min(p[1])],
                [hi[0].max(p[0]), hi[1].max(p[1])],
            )
        },
    )
}

/// The sphere from two opposite sides, faces coloured by quasiconformal distortion.
pub fn sphere_faces(path: &Path, mesh: &TriMesh, sphere: &[[f64; 3]], qc: &[f64]) -> Result<()> {
    let picture = render_sphere(
        sphere,
        mesh.triangles(),
        &Coloring::FaceScalar(qc),
        &SphereOptions::default(),
    )?;
    save(&picture, path)
}

/// The sphere from two opposite sides, coloured by a per-vertex overlay over its 2nd..98th
/// percentile range.
pub fn sphere_overlay(
    path: &Path,
    mesh: &TriMesh,
    sphere: &[[f64; 3]],
    values: &[f64],
) -> Result<()> {
    let mut finite: Vec<f64> = values.iter().copied().filter(|v| v.is_finite()).collect();
    finite.sort_by(f64::total_cmp);
    let pick = |q: f64| {
        finite
            .get(((finite.len().saturating_sub(1)) as f64 * q) as usize)
            .copied()
            .unwrap_or(0.0)
    };
    let (lo, mut hi) = (pick(0.02), pick(0.98));
    if hi.is_nan() || hi <= lo {
        // A constant overlay: any range around it shows it in one colour.
        hi = lo + 1.0;
    }
    let mut options = SphereOptions::default();
    options.surface.scale = ColorScale::new(Colormap::Diverging, lo, hi, "OVERLAY");
    let picture = render_sphere(
        sphere,
        mesh.triangles(),
        &Coloring::VertexScalar(values),
        &options,
    )?;
    save(&picture, path)
}

fn save(picture: &koebe_viz::Picture, path: &Path) -> Result<()> {
    crate::output::create_parent(path)?;
    picture
        .save_png(path)
        .with_context(|| format!("cannot write {}", path.display()))
}
