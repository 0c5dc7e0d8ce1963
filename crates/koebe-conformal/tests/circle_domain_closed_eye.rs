//! A face with one eye nearly closed (its boundary loop nearly a slit) maps onto a circle
//! domain.

use koebe_conformal::circle_domain::{circle_domain_map, CircleDomainOptions};
use koebe_conformal::planar_distortion;
use koebe_mesh::topology::Topology;
use koebe_mesh::TriMesh;

fn sub(a: [f64; 3], b: [f64; 3]) -> [f64; 3] {
    [a[0] - b[0], a[1] - b[1], a[2] - b[2]]
}

fn dot(a: [f64; 3], b: [f64; 3]) -> f64 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}

fn unit(a: [f64; 3]) -> [f64; 3] {
    let l = dot(a, a).sqrt();
    a.map(|x| x / l)
}

/// The bundled ICT face with its shortest inner loop (an eye) squeezed across to `keep` of its
/// width: the neighbourhood of the loop is compressed along the eye's short axis, by a factor
/// that blends from `keep` at the loop to 1 at twice its radius (monotone, so the surface stays
/// embedded).
fn closed_eye_face(keep: f64) -> (TriMesh, usize) {
    let mesh = koebe_mesh::io::read_mesh(&koebe_testdata::bundled(
        "face/face_area_generic_neutral_mesh.obj.gz",
    ))
    .unwrap()
    .mesh;
    let topology = Topology::new(&mesh).unwrap();
    let lengths = topology.boundary_loop_lengths(mesh.positions()).unwrap();
    let outer = (0..lengths.len())
        .max_by(|&a, &b| lengths[a].total_cmp(&lengths[b]))
        .unwrap();
    let eye = (0..lengths.len())
        .filter(|&k| k != outer)
        .min_by(|&a, &b| lengths[a].total_cmp(&lengths[b]))
        .unwrap();
    let lp = &topology.boundary_loops[eye];
    let p = mesh.positions();
    let mut c = [0.0; 3];
    for &v in lp {
        for k in 0..3 {
            c[k] += p[v as usize][k] / lp.len() as f64;
        }
    }
    let far = |dir: Option<[f64; 3]>| {
        lp.iter()
            .map(|&v| {
                let mut d = sub(p[v as usize], c);
                if let Some(e) = dir {
                    let t = dot(d, e);
                    d = [0, 1, 2].map(|k| d[k] - t * e[k]);
                }
                d
            })
            .max_by(|a, b| dot(*a, *a).total_cmp(&dot(*b, *b)))
            .unwrap()
    };
    let long = unit(far(None));
    let across = unit(far(Some(long)));
    let radius = dot(far(None), far(None)).sqrt();
    let positions = p
        .iter()
        .map(|&q| {
            let r = dot(sub(q, c), sub(q, c)).sqrt() / radius;
            let s = ((2.0 - r).clamp(0.0, 1.0)).powi(2) * (3.0 - 2.0 * (2.0 - r).clamp(0.0, 1.0));
            let t = dot(sub(q, c), across);
            let squeeze = (1.0 - keep) * s;
            [0, 1, 2].map(|k| q[k] - squeeze * t * across[k])
        })
        .collect();
    (mesh.with_positions(positions).unwrap(), eye)
}

#[test]
fn a_closed_eye_maps_onto_a_circle_domain() {
    let (mesh, eye) = closed_eye_face(0.02);
    let map = circle_domain_map(&mesh, &CircleDomainOptions::default()).unwrap();
    println!(
        "eye {eye}: {} steps, circularity {:e}, flipped {}, repair {:?}",
        map.iterations, map.max_circularity_error, map.flipped_faces, map.fold_repair
    );
    assert!(map.converged);
    assert!(map.max_circularity_error < 1e-6);
    assert_eq!(map.circles.len(), 4);
    let d = planar_distortion(&mesh, &map.uv).unwrap().report;
    assert_eq!(d.flipped_faces, 0);
    assert!(d.bijective, "{d:?}");
}
