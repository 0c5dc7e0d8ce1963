//! Circular and parallel slit maps: two loops give the annulus map; with more loops the other
//! loops go to concentric arcs (constant |z|, zero conjugate period) and vertical slits.

use koebe_conformal::annulus::{annulus_map, AnnulusOptions};
use koebe_conformal::slit::{circular_slit_map, parallel_slit_map, SlitOptions};
use koebe_conformal::{planar_distortion, slit_distortion};
use koebe_mesh::TriMesh;
use std::f64::consts::PI;

const HOLES3: [([f64; 2], f64); 3] = [
    ([0.4, 0.15], 0.18),
    ([-0.35, 0.3], 0.15),
    ([-0.05, -0.45], 0.2),
];

fn planar(spacing: f64) -> TriMesh {
    let (p, t) = koebe_testdata::planar_disk_with_holes(spacing, &HOLES3);
    TriMesh::from_planar(&p, t).unwrap()
}

#[test]
fn two_loops_give_the_annulus_map() {
    let (p, t) = koebe_testdata::planar_annulus(48, &[0.3, 0.4, 0.55, 0.75, 1.0]);
    let mesh = TriMesh::from_planar(&p, t).unwrap();
    let annulus = annulus_map(&mesh, &AnnulusOptions::default()).unwrap();
    let slit = circular_slit_map(&mesh, &SlitOptions::default()).unwrap();
    println!(
        "inner radius {} vs {}",
        slit.inner_radius, annulus.inner_radius
    );
    assert!((slit.inner_radius - annulus.inner_radius).abs() < 1e-12);
    assert!(slit.slits.is_empty());
    assert_eq!(slit.flipped_faces, 0);
    // Equal up to a rotation.
    let (a0, b0) = (annulus.uv[0], slit.uv[0]);
    let rot = (b0[1].atan2(b0[0])) - (a0[1].atan2(a0[0]));
    for (a, b) in annulus.uv.iter().zip(&slit.uv) {
        let r = [
            a[0] * rot.cos() - a[1] * rot.sin(),
            a[0] * rot.sin() + a[1] * rot.cos(),
        ];
        assert!((r[0] - b[0]).hypot(r[1] - b[1]) < 1e-10);
    }
    let parallel = parallel_slit_map(&mesh, &SlitOptions::default()).unwrap();
    assert!((parallel.width - annulus.inner_radius.ln().abs()).abs() < 1e-12);
    assert!((parallel.height - 2.0 * PI).abs() < 1e-9);
    assert_eq!(parallel.flipped_faces, 0);
}

#[test]
fn circular_slits_on_a_disk_with_three_holes() {
    let mesh = planar(0.05);
    let map = circular_slit_map(&mesh, &SlitOptions::default()).unwrap();
    let loops = koebe_mesh::topology::Topology::new(&mesh)
        .unwrap()
        .boundary_loops;
    println!(
        "outer {} inner {} r = {:.6}, periods {:?}, residual {:e}",
        map.outer_loop,
        map.inner_loop,
        map.inner_radius,
        map.conjugate_periods,
        map.harmonic_residual
    );
    for s in &map.slits {
        println!(
            "slit on loop {}: radius {:.6}, angles [{:.6}, {:.6}]",
            s.boundary_loop, s.radius, s.angle_start, s.angle_end
        );
    }
    assert_eq!(map.outer_loop, 0);
    assert_eq!(map.slits.len(), 2);
    // The map's derivative vanishes at the two ends of every slit, where the loop turns back;
    // a face there may fold (at most one per tip), and the repair untangles it.
    let tips = slit_tips(&map.uv, &loops, map.slits.iter().map(|s| s.boundary_loop));
    let folded = folded_faces(mesh.triangles(), &map.uv);
    println!("fold repair {:?}, slit tips {tips:?}", map.fold_repair);
    assert!(folded.is_empty(), "{folded:?}");
    assert_eq!(map.flipped_faces, 0);
    assert!(map.fold_repair.bad_faces_before <= tips.len());
    assert_eq!(map.fold_repair.bad_faces_after, 0);
    for (l, lp) in loops.iter().enumerate() {
        let radii: Vec<f64> = lp
            .iter()
            .map(|&v| map.uv[v as usize][0].hypot(map.uv[v as usize][1]))
            .collect();
        let (lo, hi) = radii
            .iter()
            .fold((f64::MAX, f64::MIN), |(a, b), &r| (a.min(r), b.max(r)));
        assert!((hi - lo) / hi < 1e-10, "loop {l}: |z| in [{lo}, {hi}]");
        let expected = if l == map.outer_loop {
            2.0 * PI
        } else if l == map.inner_loop {
            -2.0 * PI
        } else {
            0.0
        };
        assert!(
            (map.conjugate_periods[l] - expected).abs() < 1e-9,
            "loop {l}"
        );
    }
    for s in &map.slits {
        assert!(s.radius > map.inner_radius && s.radius < 1.0);
        let extent = s.angle_end - s.angle_start;
        assert!(extent > 0.0 && extent < 2.0 * PI);
    }
    // The slit circles are distinct and every vertex lies in the closed unit disk.
    assert!((map.slits[0].radius - map.slits[1].radius).abs() > 1e-3);
    assert!(map.uv.iter().all(|p| p[0].hypot(p[1]) < 1.0 + 1e-12));
}

#[test]
fn parallel_slits_on_a_disk_with_three_holes() {
    let mesh = planar(0.05);
    let circular = circular_slit_map(&mesh, &SlitOptions::default()).unwrap();
    let map = parallel_slit_map(&mesh, &SlitOptions::default()).unwrap();
    let loops = koebe_mesh::topology::Topology::new(&mesh)
        .unwrap()
        .boundary_loops;
    println!("width {:.6} height {:.12}", map.width, map.height);
    let tips = slit_tips(
        &circular.uv,
        &loops,
        map.slits.iter().map(|s| s.boundary_loop),
    );
    let folded = folded_faces(map.cut.mesh.triangles(), &map.uv);
    println!("fold repair {:?}", map.fold_repair);
    assert!(folded.is_empty(), "{folded:?}");
    assert_eq!(map.flipped_faces, 0);
    assert!(map.fold_repair.bad_faces_before <= tips.len());
    assert_eq!(map.fold_repair.bad_faces_after, 0);
    for s in &map.slits {
        println!(
            "slit on loop {}: x = {:.6}, y in [{:.6}, {:.6}]",
            s.boundary_loop, s.abscissa, s.bottom, s.top
        );
    }
    assert_eq!(map.flipped_faces, folded.len());
    assert!((map.width + circular.inner_radius.ln()).abs() < 1e-12);
    assert!((map.height - 2.0 * PI).abs() < 1e-9);
    // x constant on every loop; the slits are vertical segments inside the rectangle.
    for (k, s) in map.slits.iter().enumerate() {
        let lp = &loops[s.boundary_loop];
        for (c, &v) in map.cut.original_vertex.iter().enumerate() {
            if lp.contains(&v) {
                assert!((map.uv[c][0] - s.abscissa).abs() < 1e-12);
            }
        }
        assert!(s.abscissa > -map.width && s.abscissa < 0.0);
        assert!(s.top > s.bottom);
        assert!((s.abscissa - circular.slits[k].radius.ln()).abs() < 1e-12);
        // Its height is the circular slit's angular extent.
        let extent = circular.slits[k].angle_end - circular.slits[k].angle_start;
        assert!(((s.top - s.bottom) - extent).abs() < 1e-9);
    }
    // Exponentiating gives back the circular slit map up to a rotation at every vertex that
    // neither fold repair moved (the moved ones sit near the slit tips).
    let z: Vec<(f64, f64)> = map
        .uv
        .iter()
        .map(|w| (w[0].exp() * w[1].cos(), w[0].exp() * w[1].sin()))
        .collect();
    let c0 = circular.uv[0];
    let rot = c0[1].atan2(c0[0]) - z[0].1.atan2(z[0].0);
    let moved_circular = &circular.fold_repair.moved_vertex_ids;
    let moved_parallel = &map.fold_repair.moved_vertex_ids;
    assert!(!moved_circular.contains(&0) && !moved_parallel.contains(&0));
    let mut compared = 0;
    for (c, &v) in map.cut.original_vertex.iter().enumerate() {
        if moved_circular.contains(&v) || moved_parallel.contains(&(c as u32)) {
            continue;
        }
        let (x, y) = z[c];
        let r = (x * rot.cos() - y * rot.sin(), x * rot.sin() + y * rot.cos());
        let q = circular.uv[v as usize];
        assert!(
            (r.0 - q[0]).hypot(r.1 - q[1]) < 1e-9,
            "vertex {v} (cut copy {c}) differs and was not moved"
        );
        compared += 1;
    }
    // The repairs are local: nearly every vertex is compared.
    assert!(
        compared * 10 > map.cut.original_vertex.len() * 9,
        "{compared} compared"
    );
}

#[test]
fn slit_radii_converge_under_refinement() {
    let radii = |spacing: f64| -> Vec<f64> {
        let map = circular_slit_map(&planar(spacing), &SlitOptions::default()).unwrap();
        let mut r = vec![map.inner_radius];
        r.extend(map.slits.iter().map(|s| s.radius));
        r
    };
    let (a, b, c) = (radii(0.1), radii(0.05), radii(0.025));
    let d1 = a
        .iter()
        .zip(&b)
        .map(|(x, y)| (x - y).abs())
        .fold(0.0, f64::max);
    let d2 = b
        .iter()
        .zip(&c)
        .map(|(x, y)| (x - y).abs())
        .fold(0.0, f64::max);
    println!("radii {a:?} {b:?} {c:?}; differences {d1:e} {d2:e}");
    assert!(d2 < 0.5 * d1);
}

/// The vertices of each slit loop where the angle, followed along the loop, is extreme.
fn slit_tips(uv: &[[f64; 2]], loops: &[Vec<u32>], slits: impl Iterator<Item = usize>) -> Vec<u32> {
    let mut tips = Vec::new();
    for l in slits {
        let lp = &loops[l];
        let mut theta = 0.0;
        let (mut lo, mut hi) = ((f64::MAX, 0), (f64::MIN, 0));
        for (i, &v) in lp.iter().enumerate() {
            let p = uv[v as usize];
            if i == 0 {
                theta = p[1].atan2(p[0]);
            } else {
                let q = uv[lp[i - 1] as usize];
                let step = p[1].atan2(p[0]) - q[1].atan2(q[0]);
                theta += step - 2.0 * PI * (step / (2.0 * PI)).round();
            }
            if theta < lo.0 {
                lo = (theta, v);
            }
            if theta > hi.0 {
                hi = (theta, v);
            }
        }
        tips.push(lo.1);
        tips.push(hi.1);
    }
    tips
}

/// Faces with signed area `<= 0` in `uv`.
fn folded_faces(triangles: &[[u32; 3]], uv: &[[f64; 2]]) -> Vec<usize> {
    triangles
        .iter()
        .enumerate()
        .filter(|(_, t)| {
            let [a, b, c] = t.map(|v| uv[v as usize]);
            (b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0]) <= 0.0
        })
        .map(|(f, _)| f)
        .collect()
}

/// The bundled ICT face (eyes and mouth open: four boundary loops) folds 3 faces at its slit
/// tips in both slit maps; the repair leaves none.
#[test]
fn the_bundled_face_maps_onto_slit_domains_without_folds() {
    let mesh = koebe_mesh::io::read_mesh(&koebe_testdata::bundled(
        "face/face_area_generic_neutral_mesh.obj.gz",
    ))
    .unwrap()
    .mesh;
    let options = SlitOptions::default();
    let circular = circular_slit_map(&mesh, &options).unwrap();
    assert!(circular.fold_repair.bad_faces_before > 0);
    assert_eq!(circular.flipped_faces, 0);
    assert!(folded_faces(mesh.triangles(), &circular.uv).is_empty());
    let parallel = parallel_slit_map(&mesh, &options).unwrap();
    assert!(parallel.fold_repair.bad_faces_before > 0);
    assert_eq!(parallel.flipped_faces, 0);
    assert!(folded_faces(parallel.cut.mesh.triangles(), &parallel.uv).is_empty());
    // Certified bijective onto the slit domains: the slits overlap themselves by design, which
    // the planar certificate counts as boundary intersections and the slit one does not.
    let slits = circular.slit_loops(&mesh).unwrap();
    assert_eq!(slits.len(), 2);
    assert!(
        !planar_distortion(&mesh, &circular.uv)
            .unwrap()
            .report
            .bijective
    );
    assert!(
        slit_distortion(&mesh, &circular.uv, &slits)
            .unwrap()
            .report
            .bijective
    );
    let slits = parallel.slit_loops().unwrap();
    assert_eq!(slits.len(), 2);
    let d = slit_distortion(&parallel.cut.mesh, &parallel.uv, &slits)
        .unwrap()
        .report;
    assert!(d.bijective, "{d:?}");
}

/// An annulus with an ear on each loop. The parallel slit map puts both loops on straight
/// lines, where an ear's three vertices would be collinear; the map splits each ear's edge
/// first and is bijective.
#[test]
fn ears_on_the_loops_are_split_before_the_parallel_slit_map() {
    let n = 48;
    let (p, t) = koebe_testdata::planar_annulus_with_ears(
        n,
        &[0.3, 0.45, 0.65, 1.0],
        &[[0, 1], [3 * n as u32 + 5, 3 * n as u32 + 6]],
    );
    let mesh = TriMesh::from_planar(&p, t).unwrap();
    // The logarithm of the annulus map (the same map, not split) flattens both ears.
    let annulus = annulus_map(&mesh, &AnnulusOptions::default()).unwrap();
    let raw = planar_distortion(&annulus.cut.mesh, &annulus.log_polar)
        .unwrap()
        .report;
    println!(
        "log of the annulus map: {} degenerate",
        raw.degenerate_faces
    );
    assert!(raw.degenerate_faces >= 2);
    let map = parallel_slit_map(&mesh, &SlitOptions::default()).unwrap();
    let split = map.split.as_ref().expect("the ears' edges are split");
    assert_eq!(split.vertex_count(), mesh.vertex_count() + 2);
    assert_eq!(&split.positions()[..mesh.vertex_count()], mesh.positions());
    let d = slit_distortion(&map.cut.mesh, &map.uv, &map.slit_loops().unwrap())
        .unwrap()
        .report;
    assert_eq!((d.flipped_faces, d.degenerate_faces), (0, 0));
    assert!(d.bijective, "{d:?}");
}
