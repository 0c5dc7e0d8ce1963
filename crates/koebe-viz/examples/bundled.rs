//! Renders shaded pictures of a few bundled meshes into the directory given as the first argument:
//!
//! `cargo run -p koebe-viz --release --example bundled -- <output directory>`

#[path = "../tests/common/mod.rs"]
mod common;

use std::error::Error;

use koebe_viz::{
    render_surface, ColorScale, Coloring, Colormap, EdgeStyle, Rgb, SurfaceOptions, View,
};

fn main() -> Result<(), Box<dyn Error>> {
    let dir = common::output_dir("usage: bundled <output directory>")?;
    for (file, view, edges) in [
        (
            "meshes/potpourri3d_bunny_small.ply",
            View::from_angles(20.0, 15.0),
            true,
        ),
        (
            "meshes/c3d_spot.obj.gz",
            View::from_angles(-50.0, 15.0),
            false,
        ),
        ("meshes/cfwen_knot.obj", View::from_angles(0.0, 0.0), false),
        (
            "meshes/gc_cat_head.obj",
            View::from_angles(30.0, 10.0),
            true,
        ),
    ] {
        let path = koebe_testdata::bundled(file);
        let mesh = koebe_mesh::io::read_mesh(&path)?.mesh;
        let positions = mesh.positions();
        // Height along the picture's up direction, as a per-vertex overlay.
        let heights: Vec<f64> = positions
            .iter()
            .map(|p| p[0] * view.up[0] + p[1] * view.up[1] + p[2] * view.up[2])
            .collect();
        let (lo, hi) = heights
            .iter()
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &h| {
                (a.min(h), b.max(h))
            });
        let name = file
            .rsplit('/')
            .next()
            .unwrap_or(file)
            .split('.')
            .next()
            .unwrap_or(file);
        let options = SurfaceOptions {
            view,
            edges: edges.then(EdgeStyle::default),
            scale: ColorScale::new(Colormap::Viridis, lo, hi.max(lo + 1e-9), "HEIGHT"),
            title: name.to_string(),
            ..SurfaceOptions::default()
        };
        let solid = render_surface(
            positions,
            mesh.triangles(),
            &Coloring::Solid(Rgb::hex(0xd9c7a7)),
            &options,
        )?;
        let out = dir.join(format!("{name}_shaded.png"));
        solid.save_png(&out)?;
        println!("wrote {}", out.display());
        let height = render_surface(
            positions,
            mesh.triangles(),
            &Coloring::VertexScalar(&heights),
            &options,
        )?;
        let out = dir.join(format!("{name}_height.png"));
        height.save_png(&out)?;
        println!("wrote {}", out.display());
    }
    Ok(())
}
