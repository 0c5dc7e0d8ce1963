//! `View::facing`: flat meshes and tubes are seen face on, not edge-on, whichever axis they lie
//! along.

use koebe_viz::{render_surface, Coloring, Lighting, Rgb, SurfaceOptions, View};

/// A unit square (two triangles) in the plane where coordinate `normal` is `height`.
fn square(normal: usize, height: f64) -> Vec<[f64; 3]> {
    let (a, b) = ((normal + 1) % 3, (normal + 2) % 3);
    [[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 1.0]]
        .iter()
        .map(|&[s, t]| {
            let mut p = [0.0; 3];
            p[normal] = height;
            p[a] = s;
            p[b] = t;
            p
        })
        .collect()
}

const SQUARE: [[u32; 3]; 2] = [[0, 1, 2], [0, 2, 3]];

fn unit(v: [f64; 3]) -> [f64; 3] {
    let n = (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]).sqrt();
    [v[0] / n, v[1] / n, v[2] / n]
}

/// An open tube of radius 1 and length 3 along coordinate `axis`, 16 segments around.
fn tube(axis: usize) -> (Vec<[f64; 3]>, Vec<[u32; 3]>) {
    let (a, b) = ((axis + 1) % 3, (axis + 2) % 3);
    let mut positions = Vec::new();
    for level in [0.0, 3.0] {
        for k in 0..16 {
            let angle = std::f64::consts::TAU * f64::from(k) / 16.0;
            let mut p = [0.0; 3];
            p[axis] = level;
            p[a] = angle.cos();
            p[b] = angle.sin();
            positions.push(p);
        }
    }
    let triangles = (0..16u32)
        .flat_map(|k| {
            let next = (k + 1) % 16;
            [[k, next, 16 + next], [k, 16 + next, 16 + k]]
        })
        .collect();
    (positions, triangles)
}

#[test]
fn flat_meshes_are_seen_along_their_normal() {
    for (normal, direction) in [
        (0, [-1.0, 0.0, 0.0]),
        (1, [0.0, -1.0, 0.0]),
        (2, [0.0, 0.0, -1.0]),
    ] {
        let view = View::facing(&square(normal, 0.5), &SQUARE);
        let d = unit(view.direction);
        for k in 0..3 {
            assert!((d[k] - direction[k]).abs() < 1e-12, "{normal}: {d:?}");
        }
    }
}

#[test]
fn a_tube_is_seen_from_its_side() {
    // Along z the front view looks down the tube, whose wall is then a circle of width zero.
    let (positions, triangles) = tube(2);
    let d = unit(View::facing(&positions, &triangles).direction);
    assert!(
        d[2].abs() < 1e-12 && (d[0].abs() - 1.0).abs() < 1e-12,
        "{d:?}"
    );
    // Along x or y the front view shows it whole.
    for axis in [0, 1] {
        let (positions, triangles) = tube(axis);
        assert_eq!(View::facing(&positions, &triangles), View::default());
    }
}

#[test]
fn solid_meshes_keep_the_front_view() {
    let tetrahedron = [
        [0.0, 0.0, 0.0],
        [1.0, 0.0, 0.0],
        [0.0, 1.0, 0.0],
        [0.0, 0.0, 1.0],
    ];
    let faces = [[0, 2, 1], [0, 1, 3], [0, 3, 2], [1, 2, 3]];
    assert_eq!(View::facing(&tetrahedron, &faces), View::default());
    // Nothing to look at: no faces, faces out of range, non-finite corners.
    assert_eq!(View::facing(&tetrahedron, &[]), View::default());
    assert_eq!(View::facing(&tetrahedron, &[[0, 1, 9]]), View::default());
    let mut broken = square(1, 0.0);
    broken[2][0] = f64::NAN;
    assert_eq!(View::facing(&broken, &SQUARE[1..]), View::default());
}

#[test]
fn a_square_in_the_xz_plane_fills_its_picture() {
    let positions = square(1, 0.0);
    let colour = Rgb::hex(0xc08040);
    let options = SurfaceOptions {
        width: 120,
        height: 120,
        margin: 10,
        view: View::facing(&positions, &SQUARE),
        lighting: Lighting {
            ambient: 1.0,
            diffuse: 0.0,
            specular: 0.0,
            smooth: false,
            ..Lighting::default()
        },
        ..SurfaceOptions::default()
    };
    let picture =
        render_surface(&positions, &SQUARE, &Coloring::Solid(colour), &options).expect("renders");
    let frame = &picture.frames()[0];
    // Points well inside the square, seen face on, show its colour (back face or front).
    for p in [
        [0.5, 0.0, 0.5],
        [0.2, 0.0, 0.2],
        [0.8, 0.0, 0.3],
        [0.3, 0.0, 0.8],
    ] {
        let q = frame.to_pixel(p);
        let pixel = picture
            .pixel(q[0].floor() as u32, q[1].floor() as u32)
            .expect("inside the picture");
        let seen = Rgb::new(pixel[0], pixel[1], pixel[2]);
        assert!(
            seen == colour || seen == Rgb::hex(0x604020),
            "{p:?} shows {seen:?}"
        );
    }
    // The square fills the picture inside its margins (100 by 100 pixels), not a line of it.
    let covered = (0..120)
        .flat_map(|y| (0..120).map(move |x| (x, y)))
        .filter(|&(x, y)| picture.pixel(x, y).unwrap()[..3] != [255, 255, 255])
        .count();
    assert!(
        (9_000..=10_404).contains(&covered),
        "{covered} pixels covered"
    );
}
