//! Renders a gallery of pictures of generated meshes into the directory given as the first argument:
//!
//! `cargo run -p koebe-viz --release --example gallery -- <output directory>`

#[path = "../tests/common/mod.rs"]
mod common;

use std::error::Error;
use std::f64::consts::{PI, TAU};

use koebe_viz::{
    render_circles, render_layout, render_layout_heat_map, render_poincare_disk, render_sphere,
    render_surface, Circle, CirclesOptions, ColorScale, Coloring, Colormap, EdgeStyle, Layout,
    LayoutOptions, PoincareOptions, Rgb, SphereOptions, SurfaceOptions, Texture, View,
};

fn main() -> Result<(), Box<dyn Error>> {
    let dir = common::output_dir("usage: gallery <output directory>")?;
    let save = |pic: koebe_viz::Picture, name: &str| -> Result<(), Box<dyn Error>> {
        let path = dir.join(name);
        pic.save_png(&path)?;
        println!("wrote {}", path.display());
        Ok(())
    };

    // A disk under a non-holomorphic map z + 0.25 conj(z)^2, with one vertex pushed to fold its star.
    let disk = common::disk(24);
    let warp = |p: [f64; 2]| {
        let (x, y) = (p[0], p[1]);
        // conj(z)^2 = (x^2 - y^2) - 2ixy
        [x + 0.25 * (x * x - y * y), y - 0.25 * 2.0 * x * y]
    };
    let mut image: Vec<[f64; 2]> = disk.coords.iter().map(|&p| warp(p)).collect();
    let fold = nearest(&disk.coords, [0.5, 0.2]);
    image[fold][0] += 0.09;
    let distortion: Vec<f64> = disk
        .triangles
        .iter()
        .map(|t| {
            common::qc_distortion(
                t.map(|v| disk.coords[v as usize]),
                t.map(|v| image[v as usize]),
            )
        })
        .collect();
    let options = LayoutOptions {
        edges: Some(EdgeStyle::default()),
        title: "z + 0.25 conj(z)^2".into(),
        ..LayoutOptions::default()
    };
    save(
        render_layout_heat_map(&image, &disk.triangles, &distortion, &options)?,
        "disk_distortion.png",
    )?;

    // The disk coloured by the checkerboard and the log-polar grid of a conformal image z + 0.3 z^2.
    let conformal: Vec<[f64; 2]> = disk
        .coords
        .iter()
        .map(|&[x, y]| [x + 0.3 * (x * x - y * y), y + 0.3 * 2.0 * x * y])
        .collect();
    let options = LayoutOptions {
        title: "CHECKERBOARD OF z + 0.3 z^2".into(),
        ..LayoutOptions::default()
    };
    let checker = Coloring::Texture {
        uv: &conformal,
        texture: Texture::checkerboard(14),
    };
    save(
        render_layout(&disk.coords, &disk.triangles, &checker, &options)?,
        "disk_checker.png",
    )?;
    let polar = Coloring::Texture {
        uv: &conformal,
        texture: Texture::log_polar_grid(8, 32),
    };
    let options = LayoutOptions {
        title: "LOG-POLAR GRID OF z + 0.3 z^2".into(),
        ..LayoutOptions::default()
    };
    save(
        render_layout(&disk.coords, &disk.triangles, &polar, &options)?,
        "disk_polar.png",
    )?;

    // A surface seen from `view`, titled `title`, coloured by `coloring`, saved as `name`.
    let surface =
        |mesh: &common::Surface, coloring: &Coloring<'_>, options: SurfaceOptions, name: &str| {
            save(
                render_surface(&mesh.positions, &mesh.triangles, coloring, &options)?,
                name,
            )
        };
    let seen = |azimuth: f64, elevation: f64, title: &str| SurfaceOptions {
        view: View::from_angles(azimuth, elevation),
        title: title.into(),
        ..SurfaceOptions::default()
    };

    // A torus in conformal coordinates: squares stay square.
    let torus = common::torus(192, 96, 1.0, 0.4);
    let options = seen(25.0, 40.0, "TORUS, CONFORMAL CHECKERBOARD");
    surface(
        &torus,
        &common::checkerboard(&torus, 24),
        options,
        "torus_checker.png",
    )?;

    // Mercator band of the sphere, open at the poles so the inside shows darker.
    let band = common::mercator_band(128, 64, 75.0);
    let options = seen(30.0, 35.0, "MERCATOR");
    surface(
        &band,
        &common::checkerboard(&band, 24),
        options,
        "mercator_checker.png",
    )?;

    // A bumpy sheet: height as a per-vertex scalar, with edges; and its (non-conformal) xy checkerboard.
    let sheet = common::bumpy(64);
    let height: Vec<f64> = sheet.positions.iter().map(|p| p[2]).collect();
    let options = SurfaceOptions {
        view: View {
            direction: [-0.6, 0.9, -0.7],
            up: [0.0, 0.0, 1.0],
        },
        edges: Some(EdgeStyle::default()),
        scale: ColorScale::new(Colormap::Viridis, -0.3, 0.3, "HEIGHT"),
        ..SurfaceOptions::default()
    };
    let by_height = Coloring::VertexScalar(&height);
    surface(&sheet, &by_height, options.clone(), "bumpy_height.png")?;
    surface(
        &sheet,
        &common::checkerboard(&sheet, 12),
        options,
        "bumpy_checker.png",
    )?;

    // Sphere: a per-vertex overlay on both sides, and a per-face scalar with a few flipped faces.
    let (sphere, faces) = common::icosphere(5);
    let overlay: Vec<f64> = sphere
        .iter()
        .map(|p| (3.0 * p[0]).sin() * (2.0 * p[1]).cos() + 0.5 * p[2])
        .collect();
    let options = SphereOptions {
        surface: SurfaceOptions {
            scale: ColorScale::new(Colormap::Diverging, -1.5, 1.5, "OVERLAY"),
            title: "SPHERE, PER-VERTEX OVERLAY".into(),
            ..SphereOptions::default().surface
        },
        ..SphereOptions::default()
    };
    save(
        render_sphere(&sphere, &faces, &Coloring::VertexScalar(&overlay), &options)?,
        "sphere_overlay.png",
    )?;
    let (coarse, mut cfaces) = common::icosphere(3);
    let per_face: Vec<f64> = cfaces
        .iter()
        .map(|t| {
            let c = t.iter().fold([0.0; 3], |a, &v| {
                let p = coarse[v as usize];
                [a[0] + p[0], a[1] + p[1], a[2] + p[2]]
            });
            1.0 + 0.5 * (1.0 + (2.0 * c[0]).sin() * c[1].cos())
        })
        .collect();
    for f in [10usize, 200, 900] {
        if let Some(t) = cfaces.get_mut(f) {
            t.swap(1, 2);
        }
    }
    let options = SphereOptions {
        surface: SurfaceOptions {
            edges: Some(EdgeStyle::default()),
            lighting: koebe_viz::Lighting {
                smooth: false,
                ..Default::default()
            },
            ..SphereOptions::default().surface
        },
        ..SphereOptions::default()
    };
    save(
        render_sphere(&coarse, &cfaces, &Coloring::FaceScalar(&per_face), &options)?,
        "sphere_distortion.png",
    )?;

    // Circles over a layout, and the Poincare disk with a regular octagon of angle pi/4.
    let circles = vec![
        Circle {
            centre: [0.0, 0.0],
            radius: 1.0,
        },
        Circle {
            centre: [0.35, 0.2],
            radius: 0.22,
        },
        Circle {
            centre: [-0.4, -0.25],
            radius: 0.15,
        },
        Circle {
            centre: [-0.1, 0.55],
            radius: 0.1,
        },
    ];
    let layout = Layout {
        coords: &disk.coords,
        triangles: &disk.triangles,
        coloring: Coloring::Texture {
            uv: &disk.coords,
            texture: Texture::polar_grid(10, 24),
        },
    };
    let options = CirclesOptions {
        stroke: Rgb::hex(0xc0392b),
        stroke_width: 3.0,
        mark_centres: true,
        ..CirclesOptions::default()
    };
    save(
        render_circles(&circles, Some(&layout), &options)?,
        "circles.png",
    )?;
    let octagon = regular_polygon(8, PI / 4.0);
    let mut polygons = vec![octagon.clone()];
    // Its neighbours in the {8, 8} tiling: translates by twice the inradius h, cosh h = cot(pi/8),
    // towards the side midpoints; the disk automorphism moving 0 by hyperbolic distance 2h has |a| = tanh h.
    let reach = (1.0 / (PI / 8.0).tan()).acosh().tanh();
    for k in 0..8 {
        let a = TAU * f64::from(k) / 8.0 + PI / 8.0;
        let shift = [reach * a.cos(), reach * a.sin()];
        polygons.push(octagon.iter().map(|&p| mobius(p, shift)).collect());
    }
    let options = PoincareOptions {
        polygon_fills: vec![Rgb::hex(0x9ecae1), Rgb::hex(0xfdd0a2)],
        ..PoincareOptions::default()
    };
    save(
        render_poincare_disk(&polygons, None, &options)?,
        "poincare.png",
    )?;
    Ok(())
}

fn nearest(points: &[[f64; 2]], q: [f64; 2]) -> usize {
    let mut best = (0, f64::INFINITY);
    for (i, p) in points.iter().enumerate() {
        let d = (p[0] - q[0]).hypot(p[1] - q[1]);
        if d < best.1 {
            best = (i, d);
        }
    }
    best.0
}

/// The disk automorphism z -> (z + a) / (1 + conj(a) z).
fn mobius(z: [f64; 2], a: [f64; 2]) -> [f64; 2] {
    let num = [z[0] + a[0], z[1] + a[1]];
    // 1 + conj(a) z
    let den = [1.0 + a[0] * z[0] + a[1] * z[1], a[0] * z[1] - a[1] * z[0]];
    let d2 = den[0] * den[0] + den[1] * den[1];
    [
        (num[0] * den[0] + num[1] * den[1]) / d2,
        (num[1] * den[0] - num[0] * den[1]) / d2,
    ]
}

/// A regular hyperbolic n-gon with interior angle `alpha`, centred at 0, its geodesic sides sampled.
fn regular_polygon(n: u32, alpha: f64) -> Vec<[f64; 2]> {
    let (a, b) = (
        PI / f64::from(n) + alpha / 2.0,
        PI / f64::from(n) - alpha / 2.0,
    );
    let r = (a.cos() / b.cos()).sqrt();
    let vertex = |k: u32| {
        let t = TAU * f64::from(k) / f64::from(n);
        [r * t.cos(), r * t.sin()]
    };
    let mut out = Vec::new();
    for k in 0..n {
        let (p, q) = (vertex(k), vertex(k + 1));
        // The geodesic through p and q: the circle through p, q and the inverse of p in the unit circle.
        let pr2 = p[0] * p[0] + p[1] * p[1];
        let p_inv = [p[0] / pr2, p[1] / pr2];
        let c = circumcentre(p, q, p_inv);
        let rad = (p[0] - c[0]).hypot(p[1] - c[1]);
        let (a0, mut a1) = (
            (p[1] - c[1]).atan2(p[0] - c[0]),
            (q[1] - c[1]).atan2(q[0] - c[0]),
        );
        while a1 - a0 > PI {
            a1 -= TAU;
        }
        while a0 - a1 > PI {
            a1 += TAU;
        }
        for s in 0..32 {
            let t = a0 + (a1 - a0) * f64::from(s) / 32.0;
            out.push([c[0] + rad * t.cos(), c[1] + rad * t.sin()]);
        }
    }
    out
}

fn circumcentre(a: [f64; 2], b: [f64; 2], c: [f64; 2]) -> [f64; 2] {
    let d = 2.0 * (a[0] * (b[1] - c[1]) + b[0] * (c[1] - a[1]) + c[0] * (a[1] - b[1]));
    let (a2, b2, c2) = (
        a[0] * a[0] + a[1] * a[1],
        b[0] * b[0] + b[1] * b[1],
        c[0] * c[0] + c[1] * c[1],
    );
    [
        (a2 * (b[1] - c[1]) + b2 * (c[1] - a[1]) + c2 * (a[1] - b[1])) / d,
        (a2 * (c[0] - b[0]) + b2 * (a[0] - c[0]) + c2 * (b[0] - a[0])) / d,
    ]
}
