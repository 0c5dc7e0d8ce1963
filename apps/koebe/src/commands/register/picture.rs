//! The picture of a registration: |mu| of the map between the domains on the source, the
//! target's checkerboard pulled back onto the source, and the target with that checkerboard,
//! landmarks marked on both.

use anyhow::{anyhow, Context, Result};
use koebe_job::RegisterInput;
use koebe_mesh::TriMesh;
use koebe_qc::DiskRegistration;
use koebe_viz::{
    render_surface, ColorScale, Coloring, Colormap, Picture, Rgb, SurfaceOptions, Texture,
};
use std::path::Path;
use tiny_skia::{Color, FillRule, Paint, PathBuilder, Pixmap, PixmapPaint, Stroke, Transform};

/// Side of each of the three panels, in pixels.
const PANEL: u32 = 768;

/// Squares of the checkerboard across the unit disk's diameter.
const SQUARES: u32 = 16;

/// Writes the three panels of the registration `reg` of `input` side by side as one PNG.
pub fn draw(path: &Path, input: &RegisterInput<'_>, reg: &DiskRegistration) -> Result<()> {
    let (source, target) = (input.surfaces.from, input.surfaces.onto);
    let modulus: Vec<f64> = reg.mu.iter().map(|m| m.norm()).collect();
    let top = modulus.iter().copied().fold(0.0, f64::max);
    let options = |title: &str, scale: ColorScale| SurfaceOptions {
        width: PANEL,
        height: PANEL,
        title: title.to_string(),
        scale,
        ..SurfaceOptions::default()
    };
    let mu_scale = ColorScale::new(Colormap::Viridis, 0.0, top.max(1e-3), "modulus of mu");
    let mu_panel = render_surface(
        source.positions(),
        source.triangles(),
        &Coloring::FaceScalar(&modulus),
        &options("modulus of mu on the source", mu_scale),
    )?;
    // The disk's square [-1, 1]^2 taken to the texture's unit square.
    let unit = |disk: &[[f64; 2]]| -> Vec<[f64; 2]> {
        disk.iter()
            .map(|p| [0.5 * (p[0] + 1.0), 0.5 * (p[1] + 1.0)])
            .collect()
    };
    let (on_source, on_target) = (unit(&reg.domain_map), unit(&reg.target_domain));
    let checker = |mesh: &TriMesh, uv: &[[f64; 2]], title: &str| {
        render_surface(
            mesh.positions(),
            mesh.triangles(),
            &Coloring::Texture {
                uv,
                texture: Texture::checkerboard(SQUARES),
            },
            &options(title, ColorScale::default()),
        )
    };
    let mut source_panel = checker(source, &on_source, "target checkerboard on the source")?;
    let mut target_panel = checker(target, &on_target, "target")?;
    let source_marks: Vec<[f64; 3]> = input
        .landmarks
        .iter()
        .map(|l| source.position(l.0 as usize))
        .collect();
    let target_marks: Vec<[f64; 3]> = input
        .landmarks
        .iter()
        .map(|l| target.position(l.1 as usize))
        .collect();
    mark(&mut source_panel, &source_marks)?;
    mark(&mut target_panel, &target_marks)?;

    let mut sheet = Pixmap::new(3 * PANEL, PANEL).ok_or_else(|| anyhow!("picture too large"))?;
    sheet.fill(Color::WHITE);
    for (k, panel) in [&mu_panel, &source_panel, &target_panel]
        .into_iter()
        .enumerate()
    {
        sheet.draw_pixmap(
            (k as u32 * PANEL) as i32,
            0,
            panel.pixmap().as_ref(),
            &PixmapPaint::default(),
            Transform::identity(),
            None,
        );
    }
    crate::output::create_parent(path)?;
    sheet
        .save_png(path)
        .with_context(|| format!("cannot write {}", path.display()))
}

/// Draws a dot with a dark rim at each of `points` (world positions) in the picture's view.
fn mark(picture: &mut Picture, points: &[[f64; 3]]) -> Result<()> {
    let frame = *picture
        .frames()
        .first()
        .ok_or_else(|| anyhow!("a surface picture has a frame"))?;
    let fill = Rgb::hex(0xe6007e);
    let mut paint = Paint {
        anti_alias: true,
        ..Paint::default()
    };
    let rim = Stroke {
        width: 1.5,
        ..Stroke::default()
    };
    for &p in points {
        let q = frame.to_pixel(p);
        let Some(dot) = PathBuilder::from_circle(q[0] as f32, q[1] as f32, 5.0) else {
            continue;
        };
        paint.set_color_rgba8(fill.r, fill.g, fill.b, 255);
        let pixmap = picture.pixmap_mut();
        pixmap.fill_path(&dot, &paint, FillRule::Winding, Transform::identity(), None);
        paint.set_color_rgba8(20, 20, 20, 255);
        pixmap.stroke_path(&dot, &paint, &rim, Transform::identity(), None);
    }
    Ok(())
}
