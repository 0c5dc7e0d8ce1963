//! Pictures checked pixel by pixel against what the geometry says they must show.

mod common;

use koebe_viz::{
    render_circles, render_layout, render_layout_heat_map, render_poincare_disk, render_sphere,
    render_surface, Circle, CirclesOptions, ColorScale, Coloring, Colormap, LayoutOptions,
    Lighting, Picture, PoincareOptions, Rgb, SphereOptions, SurfaceOptions, Texture, View,
    VizError,
};

fn rgb(p: Option<[u8; 4]>) -> Rgb {
    let p = p.expect("pixel inside the picture");
    assert_eq!(p[3], 255, "pictures are opaque");
    Rgb::new(p[0], p[1], p[2])
}

fn pixel_at(pic: &Picture, view: usize, p: [f64; 3]) -> Rgb {
    let q = pic.frames()[view].to_pixel(p);
    rgb(pic.pixel(q[0].floor() as u32, q[1].floor() as u32))
}

fn flat_light() -> Lighting {
    Lighting {
        ambient: 1.0,
        diffuse: 0.0,
        specular: 0.0,
        smooth: false,
        ..Lighting::default()
    }
}

fn small_layout() -> LayoutOptions {
    LayoutOptions {
        width: 320,
        height: 320,
        ..LayoutOptions::default()
    }
}

#[test]
fn same_input_gives_same_bytes_whatever_the_thread_count() {
    let torus = common::torus(96, 48, 1.0, 0.4);
    let coloring = common::checkerboard(&torus, 12);
    let options = SurfaceOptions {
        width: 300,
        height: 260,
        view: View::from_angles(20.0, 35.0),
        edges: Some(Default::default()),
        ..SurfaceOptions::default()
    };
    let render = || {
        render_surface(&torus.positions, &torus.triangles, &coloring, &options)
            .and_then(|p| p.to_png_bytes())
            .expect("renders")
    };
    let first = render();
    assert_eq!(first, render());
    let one_thread = rayon::ThreadPoolBuilder::new()
        .num_threads(1)
        .build()
        .expect("pool");
    assert_eq!(first, one_thread.install(render));
    let three_threads = rayon::ThreadPoolBuilder::new()
        .num_threads(3)
        .build()
        .expect("pool");
    assert_eq!(first, three_threads.install(render));
    assert_eq!(&first[..8], b"\x89PNG\r\n\x1a\n");
}

#[test]
fn checkerboard_of_identity_uv_has_the_right_square_colours() {
    let grid = common::square_grid(8);
    let texture = Texture::checkerboard(4);
    let pic = render_layout(
        &grid.coords,
        &grid.triangles,
        &Coloring::Texture {
            uv: &grid.coords,
            texture,
        },
        &small_layout(),
    )
    .expect("renders");
    // Squares of side 1/4 from the origin; (i + j) even is light.
    for j in 0..4 {
        for i in 0..4 {
            for (du, dv) in [(0.5, 0.5), (0.2, 0.8), (0.85, 0.15)] {
                let p = [(f64::from(i) + du) / 4.0, (f64::from(j) + dv) / 4.0, 0.0];
                let expected = if (i + j) % 2 == 0 {
                    texture.light
                } else {
                    texture.dark
                };
                assert_eq!(pixel_at(&pic, 0, p), expected, "square ({i}, {j}) at {p:?}");
            }
        }
    }
    // Aspect kept: the unit square is drawn square.
    let f = pic.frames()[0];
    let (a, b) = (f.to_pixel_2d([0.0, 0.0]), f.to_pixel_2d([1.0, 1.0]));
    assert!(((b[0] - a[0]) - (a[1] - b[1])).abs() < 1e-9);
    assert!(b[0] - a[0] > 250.0, "fills the picture: {}", b[0] - a[0]);
}

#[test]
fn polar_grid_alternates_between_rings_and_rays() {
    let disk = common::disk(12);
    let texture = Texture::polar_grid(4, 8);
    let pic = render_layout(
        &disk.coords,
        &disk.triangles,
        &Coloring::Texture {
            uv: &disk.coords,
            texture,
        },
        &small_layout(),
    )
    .expect("renders");
    let at = |r: f64, deg: f64| {
        let a = deg.to_radians();
        pixel_at(&pic, 0, [r * a.cos(), r * a.sin(), 0.0])
    };
    assert_eq!(at(0.12, 22.5), texture.light);
    assert_eq!(at(0.37, 22.5), texture.dark);
    assert_eq!(at(0.12, 67.5), texture.dark);
    assert_eq!(at(0.62, 67.5), texture.dark);
    assert_eq!(at(0.87, 202.5), texture.dark);
}

#[test]
fn flipped_face_gets_the_flip_colour() {
    let coords = [[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 1.0]];
    // The first triangle is counter-clockwise, the second clockwise (flipped).
    let triangles = [[0, 1, 3], [1, 3, 2]];
    let options = small_layout();
    let solid = Rgb::hex(0x3366aa);
    let pic =
        render_layout(&coords, &triangles, &Coloring::Solid(solid), &options).expect("renders");
    assert_eq!(pixel_at(&pic, 0, [0.3, 0.3, 0.0]), solid);
    assert_eq!(pixel_at(&pic, 0, [0.7, 0.7, 0.0]), options.flip_color);
    let plain = LayoutOptions {
        highlight_flips: false,
        ..options
    };
    let pic = render_layout(&coords, &triangles, &Coloring::Solid(solid), &plain).expect("renders");
    assert_eq!(pixel_at(&pic, 0, [0.7, 0.7, 0.0]), solid);
}

#[test]
fn near_triangle_hides_far_one_whatever_the_order() {
    // Viewer on +z (the default view). Triangle 0 at z = 1 (near), triangle 1 at z = 0 (far), overlapping
    // around (0.25, 0.25); both counter-clockwise seen from +z.
    let positions = [
        [0.0, 0.0, 1.0],
        [1.0, 0.0, 1.0],
        [0.0, 1.0, 1.0],
        [-0.5, -0.5, 0.0],
        [0.5, -0.5, 0.0],
        [-0.5, 0.5, 0.0],
    ];
    let scale = ColorScale::new(Colormap::Viridis, 0.0, 1.0, "");
    let options = SurfaceOptions {
        width: 200,
        height: 200,
        lighting: flat_light(),
        scale: scale.clone(),
        colorbar: false,
        ..SurfaceOptions::default()
    };
    let near = scale.color(0.0);
    let far = scale.color(1.0);
    for (triangles, values) in [
        ([[0u32, 1, 2], [3, 4, 5]], [0.0, 1.0]),
        ([[3, 4, 5], [0, 1, 2]], [1.0, 0.0]),
    ] {
        let pic = render_surface(
            &positions,
            &triangles,
            &Coloring::FaceScalar(&values),
            &options,
        )
        .expect("renders");
        assert_eq!(pixel_at(&pic, 0, [0.1, 0.1, 1.0]), near, "overlap");
        assert_eq!(pixel_at(&pic, 0, [-0.3, -0.3, 0.0]), far, "far only");
        assert_eq!(pixel_at(&pic, 0, [0.6, 0.3, 1.0]), near, "near only");
    }
}

#[test]
fn back_faces_are_darker() {
    let positions = [[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0]];
    let lighting = Lighting {
        ambient: 1.0,
        diffuse: 0.0,
        specular: 0.0,
        back_face: 0.5,
        smooth: false,
        ..Lighting::default()
    };
    let options = SurfaceOptions {
        width: 120,
        height: 120,
        lighting,
        ..SurfaceOptions::default()
    };
    let c = Rgb::hex(0xc08040);
    let front =
        render_surface(&positions, &[[0, 1, 2]], &Coloring::Solid(c), &options).expect("renders");
    let back =
        render_surface(&positions, &[[0, 2, 1]], &Coloring::Solid(c), &options).expect("renders");
    let p = [0.25, 0.25, 0.0];
    assert_eq!(pixel_at(&front, 0, p), c);
    assert_eq!(pixel_at(&back, 0, p), Rgb::hex(0x604020));
}

#[test]
fn vertex_scalar_is_interpolated_per_pixel() {
    let coords = [[0.0, 0.0], [1.0, 0.0], [0.0, 1.0]];
    let values = [0.0, 1.0, 0.5];
    let options = LayoutOptions {
        scale: ColorScale::new(Colormap::Gray, 0.0, 1.0, "VALUE"),
        supersample: 1,
        ..small_layout()
    };
    let pic = render_layout(
        &coords,
        &[[0, 1, 2]],
        &Coloring::VertexScalar(&values),
        &options,
    )
    .expect("renders");
    for (p, expected) in [([0.25, 0.25], 0.375), ([0.6, 0.2], 0.7), ([0.1, 0.7], 0.45)] {
        let q = pic.frames()[0].to_pixel_2d(p);
        let c = rgb(pic.pixel(q[0] as u32, q[1] as u32));
        // Value at the pixel centre, within half a pixel of p: the gradient is at most 1 per unit.
        let tolerance = 255.0 * (1.0 / pic.frames()[0].scale) + 1.0;
        assert!(
            (f64::from(c.r) - 255.0 * expected).abs() <= tolerance,
            "at {p:?}: {c:?}, expected {}",
            255.0 * expected
        );
    }
}

#[test]
fn colour_bar_runs_from_the_top_of_the_map_to_the_bottom() {
    let grid = common::square_grid(4);
    let values = vec![1.5; grid.triangles.len()];
    let options = LayoutOptions {
        width: 640,
        height: 480,
        ..LayoutOptions::default()
    };
    let pic =
        render_layout_heat_map(&grid.coords, &grid.triangles, &values, &options).expect("renders");
    let map = options.scale.colormap;
    let (high, low) = (map.eval(1.0), map.eval(0.0));
    // The first pixel of the high end, scanning the right third row by row.
    let start = (0..pic.height())
        .flat_map(|y| (pic.width() * 2 / 3..pic.width()).map(move |x| (x, y)))
        .find(|&(x, y)| rgb(pic.pixel(x, y)) == high)
        .expect("colour bar top");
    let (x, y0) = start;
    let mut y = y0;
    while rgb(pic.pixel(x, y + 1)) != Rgb::hex(0x1a1a1a) {
        y += 1;
        assert!(y < pic.height(), "colour bar has a frame below it");
    }
    assert!(y - y0 > pic.height() / 2, "bar spans {} rows", y - y0);
    assert_eq!(rgb(pic.pixel(x, y)), low, "bottom row is the low end");
    let mid = rgb(pic.pixel(x, (y0 + y) / 2));
    let want = map.eval(0.5);
    let close = |a: u8, b: u8| (i32::from(a) - i32::from(b)).abs() <= 6;
    assert!(
        close(mid.r, want.r) && close(mid.g, want.g) && close(mid.b, want.b),
        "middle {mid:?} vs {want:?}"
    );
    // The mesh itself, all 1.5, is the middle of the map.
    assert_eq!(pixel_at(&pic, 0, [0.5, 0.5, 0.0]), options.scale.color(1.5));
}

#[test]
fn sphere_views_show_opposite_hemispheres() {
    let (positions, triangles) = common::icosphere(3);
    let values: Vec<f64> = triangles
        .iter()
        .map(|t| {
            let z: f64 = t.iter().map(|&v| positions[v as usize][2]).sum();
            if z > 0.0 {
                0.0
            } else {
                1.0
            }
        })
        .collect();
    let scale = ColorScale::new(Colormap::Viridis, 0.0, 1.0, "SIDE");
    let options = SphereOptions {
        surface: SurfaceOptions {
            width: 400,
            height: 200,
            lighting: flat_light(),
            scale: scale.clone(),
            ..SphereOptions::default().surface
        },
        ..SphereOptions::default()
    };
    let pic = render_sphere(
        &positions,
        &triangles,
        &Coloring::FaceScalar(&values),
        &options,
    )
    .expect("renders");
    assert_eq!(pic.frames().len(), 2);
    assert_eq!(pixel_at(&pic, 0, [0.0, 0.0, 0.0]), scale.color(0.0));
    assert_eq!(pixel_at(&pic, 1, [0.0, 0.0, 0.0]), scale.color(1.0));
    // The views do not overlap.
    let (a, b) = (
        pic.frames()[0].to_pixel([1.0, 0.0, 0.0]),
        pic.frames()[1].to_pixel([-1.0, 0.0, 0.0]),
    );
    assert!(a[0] < b[0], "{a:?} left of {b:?}");
}

#[test]
fn inward_faces_on_the_sphere_are_flagged() {
    let (positions, mut triangles) = common::icosphere(2);
    // Find a face near the front pole (+z) and turn it inside out.
    let f = (0..triangles.len())
        .max_by(|&a, &b| {
            let z =
                |f: usize| -> f64 { triangles[f].iter().map(|&v| positions[v as usize][2]).sum() };
            z(a).total_cmp(&z(b))
        })
        .expect("faces");
    triangles[f].swap(1, 2);
    let centroid = triangles[f].iter().fold([0.0; 3], |a, &v| {
        let p = positions[v as usize];
        [a[0] + p[0] / 3.0, a[1] + p[1] / 3.0, a[2] + p[2] / 3.0]
    });
    let options = SphereOptions {
        surface: SurfaceOptions {
            width: 400,
            height: 200,
            lighting: flat_light(),
            ..SphereOptions::default().surface
        },
        ..SphereOptions::default()
    };
    let pic = render_sphere(
        &positions,
        &triangles,
        &Coloring::Solid(Rgb::hex(0x808080)),
        &options,
    )
    .expect("renders");
    assert_eq!(pixel_at(&pic, 0, centroid), options.flip_color);
}

#[test]
fn circles_and_the_poincare_disk_are_stroked() {
    let circles = [Circle {
        centre: [0.0, 0.0],
        radius: 1.0,
    }];
    let options = CirclesOptions {
        base: small_layout(),
        stroke_width: 3.0,
        ..CirclesOptions::default()
    };
    let pic = render_circles(&circles, None, &options).expect("renders");
    assert_eq!(pixel_at(&pic, 0, [0.0, 0.0, 0.0]), Rgb::WHITE);
    let on = pixel_at(&pic, 0, [0.0, -1.0, 0.0]);
    assert!(on.r < 100, "stroke at the bottom of the circle: {on:?}");

    // A curve (a slit) is stroked too; a curve with a point that is not finite is refused.
    let options = CirclesOptions {
        base: small_layout(),
        stroke_width: 3.0,
        curves: vec![vec![[-0.5, 0.2], [0.5, 0.2]]],
        ..CirclesOptions::default()
    };
    let pic = render_circles(&circles, None, &options).expect("renders");
    let on = pixel_at(&pic, 0, [0.0, 0.2, 0.0]);
    assert!(on.r < 100, "stroke on the curve: {on:?}");
    assert_eq!(pixel_at(&pic, 0, [0.0, -0.2, 0.0]), Rgb::WHITE);
    let options = CirclesOptions {
        curves: vec![vec![[0.0, 0.0]], vec![[0.0, f64::NAN], [1.0, 0.0]]],
        ..options
    };
    match render_circles(&circles, None, &options) {
        Err(VizError::NonFinite { index: 1, .. }) => {}
        other => panic!("expected a non-finite curve error, got {other:?}"),
    }

    let square = vec![[-0.3, -0.3], [0.3, -0.3], [0.3, 0.3], [-0.3, 0.3]];
    let options = PoincareOptions {
        base: small_layout(),
        polygon_fills: vec![Rgb::hex(0xff0000)],
        fill_opacity: 1.0,
        ..PoincareOptions::default()
    };
    let pic = render_poincare_disk(&[square], None, &options).expect("renders");
    assert_eq!(pixel_at(&pic, 0, [0.0, 0.0, 0.0]), Rgb::hex(0xff0000));
    assert_eq!(pixel_at(&pic, 0, [0.6, 0.0, 0.0]), options.disk_fill);
    assert_eq!(pixel_at(&pic, 0, [0.99, 0.99, 0.0]), Rgb::WHITE);
}

#[test]
fn bad_input_names_the_element_at_fault() {
    let coords = [[0.0, 0.0], [1.0, 0.0], [0.0, 1.0]];
    let options = small_layout();
    let solid = Coloring::Solid(Rgb::WHITE);
    match render_layout(&coords, &[[0, 1, 2], [0, 2, 7]], &solid, &options) {
        Err(VizError::VertexIndex {
            face: 1, vertex: 7, ..
        }) => {}
        other => panic!("expected a vertex index error, got {other:?}"),
    }
    match render_layout_heat_map(&coords, &[[0, 1, 2]], &[1.0, 2.0], &options) {
        Err(VizError::Length {
            expected: 1,
            got: 2,
            ..
        }) => {}
        other => panic!("expected a length error, got {other:?}"),
    }
    let nan = [[0.0, 0.0], [f64::NAN, 0.0], [0.0, 1.0]];
    match render_layout(&nan, &[[0, 1, 2]], &solid, &options) {
        Err(VizError::NonFinite { index: 1, .. }) => {}
        other => panic!("expected a non-finite error, got {other:?}"),
    }
    let tiny = LayoutOptions {
        width: 0,
        ..small_layout()
    };
    assert!(matches!(
        render_layout(&coords, &[[0, 1, 2]], &solid, &tiny),
        Err(VizError::ImageSize { .. })
    ));
    let bad_range = LayoutOptions {
        scale: ColorScale::new(Colormap::Viridis, 2.0, 1.0, ""),
        ..small_layout()
    };
    assert!(matches!(
        render_layout_heat_map(&coords, &[[0, 1, 2]], &[1.0], &bad_range),
        Err(VizError::InvalidOption { .. })
    ));
    let positions = [[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0]];
    let view = SurfaceOptions {
        view: View {
            direction: [0.0, 1.0, 0.0],
            up: [0.0, 2.0, 0.0],
        },
        ..SurfaceOptions::default()
    };
    assert!(matches!(
        render_surface(&positions, &[[0, 1, 2]], &solid, &view),
        Err(VizError::DegenerateView { .. })
    ));
}

#[test]
fn png_file_round_trips() {
    let grid = common::square_grid(2);
    let pic = render_layout(
        &grid.coords,
        &grid.triangles,
        &Coloring::Solid(Rgb::hex(0x224488)),
        &small_layout(),
    )
    .expect("renders");
    let path = std::env::temp_dir().join(format!("koebe-viz-test-{}.png", std::process::id()));
    pic.save_png(&path).expect("writes");
    let bytes = std::fs::read(&path).expect("reads back");
    std::fs::remove_file(&path).ok();
    assert_eq!(bytes, pic.to_png_bytes().expect("encodes"));
    let decoded = tiny_skia::Pixmap::decode_png(&bytes).expect("decodes");
    assert_eq!((decoded.width(), decoded.height()), (320, 320));
    let missing = std::env::temp_dir()
        .join("koebe-viz-no-such-dir")
        .join("x.png");
    assert!(matches!(pic.save_png(missing), Err(VizError::Io { .. })));
}

#[test]
fn tiny_pictures_draw_without_failing() {
    let disk = common::disk(4);
    let values: Vec<f64> = (0..disk.triangles.len())
        .map(|f| 1.0 + f as f64 / 100.0)
        .collect();
    let (sphere, faces) = common::icosphere(1);
    for (w, h) in [(1, 1), (5, 5), (40, 30), (30, 400)] {
        let options = LayoutOptions {
            width: w,
            height: h,
            edges: Some(Default::default()),
            title: "TITLE".into(),
            ..LayoutOptions::default()
        };
        let pic = render_layout_heat_map(&disk.coords, &disk.triangles, &values, &options)
            .expect("renders");
        assert_eq!((pic.width(), pic.height()), (w, h));
        let options = SphereOptions {
            surface: SurfaceOptions {
                width: w,
                height: h,
                ..SphereOptions::default().surface
            },
            ..SphereOptions::default()
        };
        let values: Vec<f64> = sphere.iter().map(|p| p[0]).collect();
        render_sphere(&sphere, &faces, &Coloring::VertexScalar(&values), &options)
            .expect("renders");
    }
}

#[test]
fn checkerboard_pulled_back_onto_a_tilted_square_in_space() {
    // The unit square in the plane x + z = const tilted 60 degrees about the y axis, seen from the
    // front: its checkerboard squares appear as rectangles, each with the expected colour.
    let grid = common::square_grid(6);
    let (c, s) = (60f64.to_radians().cos(), 60f64.to_radians().sin());
    let positions: Vec<[f64; 3]> = grid
        .coords
        .iter()
        .map(|p| [p[0] * c, p[1], -p[0] * s])
        .collect();
    let texture = Texture::checkerboard(3);
    let options = SurfaceOptions {
        width: 300,
        height: 300,
        lighting: Lighting {
            back_face: 1.0,
            ..flat_light()
        },
        ..SurfaceOptions::default()
    };
    let pic = render_surface(
        &positions,
        &grid.triangles,
        &Coloring::Texture {
            uv: &grid.coords,
            texture,
        },
        &options,
    )
    .expect("renders");
    for j in 0..3 {
        for i in 0..3 {
            let (u, v) = ((f64::from(i) + 0.5) / 3.0, (f64::from(j) + 0.5) / 3.0);
            let expected = if (i + j) % 2 == 0 {
                texture.light
            } else {
                texture.dark
            };
            assert_eq!(
                pixel_at(&pic, 0, [u * c, v, -u * s]),
                expected,
                "square ({i}, {j})"
            );
        }
    }
    // Foreshortening: the square is drawn cos(60) = 1/2 as wide as tall.
    let f = pic.frames()[0];
    let (a, b) = (f.to_pixel([0.0, 0.0, 0.0]), f.to_pixel([c, 1.0, -s]));
    assert!(((b[0] - a[0]) / (a[1] - b[1]) - 0.5).abs() < 1e-9);
}

#[test]
fn every_picture_is_deterministic() {
    let disk = common::disk(10);
    let values: Vec<f64> = disk
        .coords
        .iter()
        .map(|p| 1.0 + p[0] * p[0] + 0.5 * p[1])
        .collect();
    let (sphere, faces) = common::icosphere(3);
    let overlay: Vec<f64> = sphere.iter().map(|p| p[0] * p[1]).collect();
    let layout = LayoutOptions {
        edges: Some(Default::default()),
        ..small_layout()
    };
    let sphere_options = SphereOptions {
        surface: SurfaceOptions {
            width: 300,
            height: 150,
            ..SphereOptions::default().surface
        },
        ..SphereOptions::default()
    };
    let render = || -> Vec<Vec<u8>> {
        let pictures = [
            render_layout(
                &disk.coords,
                &disk.triangles,
                &Coloring::VertexScalar(&values),
                &layout,
            ),
            render_sphere(
                &sphere,
                &faces,
                &Coloring::VertexScalar(&overlay),
                &sphere_options,
            ),
            render_circles(
                &[Circle {
                    centre: [0.2, 0.1],
                    radius: 0.3,
                }],
                Some(&koebe_viz::Layout {
                    coords: &disk.coords,
                    triangles: &disk.triangles,
                    coloring: Coloring::Solid(Rgb::hex(0xdddddd)),
                }),
                &CirclesOptions {
                    base: small_layout(),
                    ..CirclesOptions::default()
                },
            ),
        ];
        pictures
            .into_iter()
            .map(|p| p.and_then(|p| p.to_png_bytes()).expect("renders"))
            .collect()
    };
    let first = render();
    let single = rayon::ThreadPoolBuilder::new()
        .num_threads(1)
        .build()
        .expect("pool")
        .install(render);
    assert_eq!(first, single);
    assert_eq!(first, render());
}

#[test]
fn oversized_sampling_is_refused() {
    let grid = common::square_grid(1);
    let options = LayoutOptions {
        width: 2000,
        height: 2000,
        supersample: 8,
        ..LayoutOptions::default()
    };
    match render_layout(
        &grid.coords,
        &grid.triangles,
        &Coloring::Solid(Rgb::BLACK),
        &options,
    ) {
        Err(VizError::InvalidOption {
            name: "supersample",
            ..
        }) => {}
        other => panic!("expected a supersample error, got {other:?}"),
    }
}
