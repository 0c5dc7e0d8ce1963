//! Times a shaded, checkerboarded render of a torus with about a million faces at 1024 x 1024:
//!
//! `cargo run -p koebe-viz --release --example speed [-- <supersample> <runs>]`
//!
//! Without arguments it times 1x1, 2x2 and 3x3 supersampling, best of three runs each.

#[path = "../tests/common/mod.rs"]
mod common;

use std::time::Instant;

use koebe_viz::{render_surface, SurfaceOptions, View};

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let torus = common::torus(1000, 500, 1.0, 0.4);
    println!(
        "{} vertices, {} faces, {} threads",
        torus.positions.len(),
        torus.triangles.len(),
        rayon::current_num_threads()
    );
    let coloring = common::checkerboard(&torus, 24);
    let args: Vec<u32> = std::env::args()
        .skip(1)
        .filter_map(|a| a.parse().ok())
        .collect();
    let (levels, runs) = match args.as_slice() {
        [s, r, ..] => (vec![*s], *r),
        [s] => (vec![*s], 3),
        [] => (vec![1, 2, 3], 3),
    };
    for supersample in levels {
        let options = SurfaceOptions {
            view: View::from_angles(25.0, 40.0),
            supersample,
            ..SurfaceOptions::default()
        };
        let mut best = f64::INFINITY;
        for _ in 0..runs {
            let t = Instant::now();
            let pic = render_surface(&torus.positions, &torus.triangles, &coloring, &options)?;
            best = best.min(t.elapsed().as_secs_f64());
            std::hint::black_box(pic);
        }
        println!("1024 x 1024, {supersample}x{supersample} samples: {best:.3} s (best of {runs})");
    }
    Ok(())
}
