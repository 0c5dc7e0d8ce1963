//! The bijectivity certificate of the distortion reports: a Tutte map (bijective by Floater's
//! theorem) and a sphere map onto the unit sphere are certified; a map with folded faces, a map
//! with a face collapsed to a segment, a map whose boundary overlaps itself without any face
//! flipping, a star wound twice around its vertex, and a double cover of the sphere are not.

use koebe_conformal::disk::tutte_map;
use koebe_conformal::distortion::{planar_distortion, spatial_distortion, Outward};
use koebe_mesh::io::read_mesh;
use koebe_mesh::topology::Topology;
use koebe_mesh::TriMesh;
use std::f64::consts::PI;

fn cat_head() -> TriMesh {
    read_mesh(&koebe_testdata::bundled("meshes/gc_cat_head.obj"))
        .unwrap()
        .mesh
}

/// A grid of `n` by `n` squares on the unit square.
fn square_grid(n: usize) -> TriMesh {
    let (p, t) = koebe_testdata::unit_square_grid(n);
    TriMesh::from_planar(&p, t).unwrap()
}

#[test]
fn a_tutte_map_is_certified_and_a_folded_one_is_not() {
    for mesh in [cat_head(), square_grid(12)] {
        let map = tutte_map(&mesh).unwrap();
        let r = planar_distortion(&mesh, &map.uv).unwrap().report;
        assert_eq!((r.flipped_faces, r.degenerate_faces), (0, 0));
        assert_eq!((r.boundary_intersections, r.wound_vertices), (0, 0));
        assert!(r.bijective);

        // Fold: mirror one interior vertex through the centroid of its neighbours, far enough
        // to reverse its star.
        let topology = Topology::new(&mesh).unwrap();
        let boundary = topology.is_boundary_vertex();
        let v = (0..mesh.vertex_count()).find(|&v| !boundary[v]).unwrap();
        let neighbours: Vec<usize> = mesh
            .triangles()
            .iter()
            .filter(|t| t.contains(&(v as u32)))
            .flat_map(|t| t.map(|w| w as usize))
            .filter(|&w| w != v)
            .collect();
        let c = neighbours.iter().fold([0.0, 0.0], |c, &w| {
            [c[0] + map.uv[w][0], c[1] + map.uv[w][1]]
        });
        let c = [
            c[0] / neighbours.len() as f64,
            c[1] / neighbours.len() as f64,
        ];
        let far = neighbours
            .iter()
            .map(|&w| (map.uv[w][0] - c[0]).hypot(map.uv[w][1] - c[1]))
            .fold(0.0, f64::max);
        let mut folded = map.uv.clone();
        folded[v] = [c[0] + 3.0 * far, c[1]];
        let r = planar_distortion(&mesh, &folded).unwrap().report;
        assert!(r.flipped_faces > 0);
        assert!(!r.bijective);

        // Collapse one face onto a segment: its third corner onto the midpoint of the others.
        let mut collapsed = map.uv.clone();
        let t = mesh.triangles()[mesh.triangles().len() / 2].map(|v| v as usize);
        if !boundary[t[2]] {
            let (a, b) = (map.uv[t[0]], map.uv[t[1]]);
            collapsed[t[2]] = [0.5 * (a[0] + b[0]), 0.5 * (a[1] + b[1])];
            let r = planar_distortion(&mesh, &collapsed).unwrap().report;
            assert!(r.degenerate_faces > 0, "{r:?}");
            assert!(!r.bijective);
        }
    }
}

#[test]
fn a_boundary_that_overlaps_itself_is_not_bijective() {
    // The square grid wound 1.3 times around the origin: (x, y) -> (2 - y) e^{2 pi i 1.3 x}.
    // Every face keeps its orientation (the map is a local diffeomorphism), no interior star
    // winds twice, but the image overlaps itself, so its boundary crosses itself.
    let mesh = square_grid(40);
    let wind = |turns: f64| -> Vec<[f64; 2]> {
        mesh.positions()
            .iter()
            .map(|p| {
                let (r, t) = (2.0 - p[1], 2.0 * PI * turns * p[0]);
                [r * t.cos(), r * t.sin()]
            })
            .collect()
    };
    let r = planar_distortion(&mesh, &wind(0.8)).unwrap().report;
    assert_eq!((r.flipped_faces, r.boundary_intersections), (0, 0));
    assert!(r.bijective);
    let r = planar_distortion(&mesh, &wind(1.3)).unwrap().report;
    assert_eq!(
        (r.flipped_faces, r.degenerate_faces, r.wound_vertices),
        (0, 0, 0)
    );
    assert!(r.boundary_intersections > 0);
    assert!(!r.bijective);
}

#[test]
fn a_star_wound_twice_is_not_bijective() {
    // A fan of 12 triangles around vertex 0, its rim mapped twice around the origin (z -> z^2
    // on the rim): every triangle keeps its orientation, the star winds twice.
    let n = 12;
    let rim = |k: usize, turns: f64| {
        let t = 2.0 * PI * turns * k as f64 / n as f64;
        [t.cos(), t.sin()]
    };
    let mut points = vec![[0.0, 0.0]];
    let mut image = vec![[0.0, 0.0]];
    for k in 0..n {
        points.push(rim(k, 1.0));
        image.push(rim(k, 2.0));
    }
    let triangles: Vec<[u32; 3]> = (0..n as u32)
        .map(|k| [0, 1 + k, 1 + (k + 1) % n as u32])
        .collect();
    let mesh = TriMesh::from_planar(&points, triangles).unwrap();
    let r = planar_distortion(&mesh, &image).unwrap().report;
    assert_eq!((r.flipped_faces, r.degenerate_faces), (0, 0));
    assert_eq!(r.wound_vertices, 1);
    assert!(r.boundary_intersections > 0);
    assert!(!r.bijective);
}

#[test]
fn sphere_maps_are_certified_when_they_cover_once() {
    let (p, t) = koebe_testdata::bumpy_icosphere(3);
    let mesh = TriMesh::new(p, t).unwrap();
    // Radial projection of the bumpy sphere onto the unit sphere: bijective.
    let onto: Vec<[f64; 3]> = mesh
        .positions()
        .iter()
        .map(|q| {
            let l = (q[0] * q[0] + q[1] * q[1] + q[2] * q[2]).sqrt();
            [q[0] / l, q[1] / l, q[2] / l]
        })
        .collect();
    let r = spatial_distortion(&mesh, &onto, Outward::FromCenter([0.0; 3]))
        .unwrap()
        .report;
    assert_eq!((r.flipped_faces, r.degenerate_faces), (0, 0));
    assert!(r.bijective);
    // Doubling the longitude, (theta, phi) -> (theta, 2 phi), covers the sphere twice with
    // outward faces away from the seam; the faces across the seam flip, and the solid angles no
    // longer sum to 4 pi.
    let twice: Vec<[f64; 3]> = onto
        .iter()
        .map(|q| {
            let phi = 2.0 * q[1].atan2(q[0]);
            let s = q[0].hypot(q[1]);
            [s * phi.cos(), s * phi.sin(), q[2]]
        })
        .collect();
    let r = spatial_distortion(&mesh, &twice, Outward::FromCenter([0.0; 3]))
        .unwrap()
        .report;
    assert!(!r.bijective);
    // A map compared with the source normals is never certified.
    let r = spatial_distortion(&mesh, &onto, Outward::SourceNormal)
        .unwrap()
        .report;
    assert!(!r.bijective);
}
