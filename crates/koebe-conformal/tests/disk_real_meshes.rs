//! Disk maps of the bundled and extended disk meshes: Tutte embeddings are bijective (no flipped
//! face), and BFF and SCP on the face scans are free of flips and at least as conformal as the
//! reference implementations.

use koebe_conformal::disk::{bff_map, scp_map, tutte_map, BffOptions, BffTarget, ScpOptions};
use koebe_conformal::distortion::planar_distortion;
use koebe_conformal::normalize::signed_area;
use koebe_conformal::{disk_map, DiskBoundary, DiskMethod, DiskOptions};
use koebe_mesh::io::read_mesh;
use koebe_mesh::TriMesh;
use std::path::Path;

fn load(path: &Path) -> TriMesh {
    read_mesh(path)
        .unwrap_or_else(|e| panic!("{}: {e}", path.display()))
        .mesh
}

/// The bundled disk meshes (genus 0, one boundary loop).
const BUNDLED_DISKS: [&str; 7] = [
    "meshes/gc_cat_head.obj",
    "meshes/gc_lego.ply",
    "meshes/bff_hemisphere.obj",
    "meshes/bff_spothead.obj.gz",
    "meshes/bff_maze.obj.gz",
    "face/cfwen_face.off",
    "face/bff_face.obj.gz",
];

fn assert_tutte_bijective(path: &Path) {
    let mesh = load(path);
    let map = tutte_map(&mesh).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    let d = planar_distortion(&mesh, &map.uv).unwrap();
    println!(
        "{}: tutte, {} faces, {} flipped, mean qc {:.4}",
        path.display(),
        d.report.faces,
        d.report.flipped_faces,
        d.report.qc_distortion.mean
    );
    assert_eq!(d.report.flipped_faces, 0, "{}", path.display());
    assert!(signed_area(&map.uv, mesh.triangles()) > 0.0);
}

#[test]
fn tutte_has_no_flipped_face_on_the_bundled_disks() {
    for name in BUNDLED_DISKS {
        assert_tutte_bijective(&koebe_testdata::bundled(name));
    }
}

#[test]
#[ignore = "extended: needs KOEBE_DATA"]
fn tutte_has_no_flipped_face_on_the_extended_disks() {
    let dir = koebe_testdata::extended_dir();
    let inventory = std::fs::read_to_string(dir.join("INVENTORY.tsv")).unwrap();
    let mut header = inventory.lines().next().unwrap().split('\t');
    let col = |name: &str, header: &mut std::str::Split<'_, char>| {
        header.position(|h| h == name).unwrap()
    };
    let loops = col("boundary_loops", &mut header.clone());
    let genus = col("genus", &mut header.clone());
    let face_type = col("face_type", &mut header);
    let mut count = 0;
    for line in inventory.lines().skip(1) {
        let cells: Vec<&str> = line.split('\t').collect();
        if cells[loops] == "1" && cells[genus] == "0" && cells[face_type] == "tri" {
            assert_tutte_bijective(&dir.join(cells[0]));
            count += 1;
        }
    }
    assert!(count >= 7, "only {count} disk meshes in the inventory");
}

/// Mean qc distortion of BFF (free boundary) and SCP on a face scan, asserting no flips.
fn face_scan_figures(mesh: &TriMesh, name: &str) -> (f64, f64) {
    let bff = bff_map(
        mesh,
        &BffTarget::MinimalAreaDistortion,
        &BffOptions::default(),
    )
    .unwrap();
    let scp = scp_map(mesh, &ScpOptions::default()).unwrap();
    assert!(scp.solve.converged, "{name}: {:?}", scp.solve);
    let lscm = disk_map(mesh, &DiskOptions::new(DiskMethod::Lscm)).unwrap();
    let mut means = Vec::new();
    for (method, map) in [("bff", &bff), ("scp", &scp), ("lscm", &lscm)] {
        let d = planar_distortion(mesh, &map.uv).unwrap();
        let r = &d.report;
        println!(
            "{name}: {method}: flipped {}, qc mean {:.5} p95 {:.5} max {:.4}, angle error mean \
             {:.4} deg, |log area ratio| mean {:.4}",
            r.flipped_faces,
            r.qc_distortion.mean,
            r.qc_distortion.p95,
            r.qc_distortion.max,
            r.angle_error_deg.mean,
            r.log_area_ratio.mean
        );
        assert_eq!(r.flipped_faces, 0, "{name}: {method}");
        assert!(signed_area(&map.uv, mesh.triangles()) > 0.0);
        means.push(r.qc_distortion.mean);
    }
    (means[0], means[1])
}

#[test]
fn bff_and_scp_on_bff_face_match_the_reference_distortion() {
    // BFF's reference code and libigl's LSCM both give an area-weighted mean sigma_max/sigma_min
    // of 1.027 on this mesh (reported to three digits, so below 1.0275).
    let mesh = load(&koebe_testdata::bundled("face/bff_face.obj.gz"));
    let (bff, scp) = face_scan_figures(&mesh, "bff_face");
    assert!(bff < 1.0275, "bff mean qc {bff}");
    assert!(scp < 1.0275, "scp mean qc {scp}");
}

#[test]
fn bff_and_scp_on_cfwen_face_have_no_flips() {
    let mesh = load(&koebe_testdata::bundled("face/cfwen_face.off"));
    let (bff, scp) = face_scan_figures(&mesh, "cfwen_face");
    // Both minimize conformal distortion; neither may be far from conformal on a smooth scan.
    assert!(bff < 1.1 && scp < 1.1, "{bff} {scp}");
}

/// BFF onto a rectangle (`koebe disk --method bff --boundary rectangle`: right angles at the
/// four boundary vertices a quarter of the boundary length apart, the edges dividing a side
/// split, with the fold repair): no
/// flipped face, and every boundary vertex on a side of the rectangle the corners span, in
/// order. On the cfwen face the conformal factor is small on long boundary edges, where the
/// closure of the lengths in the paper's mass norm made a length negative: the curve doubled
/// back on itself, and faces stayed folded after the repair. The closure falls back to the
/// norm weighted by the scaled lengths there, which keeps every length positive on a
/// rectangle. The maze is left out: its conformal factor spans so many orders of magnitude
/// that its layout collapses in double precision, whatever the closure.
#[test]
fn bff_onto_a_rectangle_flips_no_face_on_the_bundled_disks() {
    use koebe_conformal::quadrilateral::equal_arc_corners;
    use koebe_conformal::sides::split_polygon_sides;
    use std::f64::consts::FRAC_PI_2;
    for name in BUNDLED_DISKS {
        if name == "meshes/bff_maze.obj.gz" {
            continue;
        }
        let mesh = load(&koebe_testdata::bundled(name));
        let corners = equal_arc_corners(&mesh).unwrap();
        let angles = corners.iter().map(|&v| (v as usize, FRAC_PI_2)).collect();
        let boundary = DiskBoundary::Angles(angles);
        // As the job does: the edges that cut an ear off a side are split first (the split
        // keeps the input's vertices first).
        let mesh = split_polygon_sides(&mesh, &boundary)
            .unwrap()
            .unwrap_or(mesh);
        let mut options = DiskOptions::new(DiskMethod::Bff);
        options.boundary = Some(boundary);
        let map = disk_map(&mesh, &options).unwrap_or_else(|e| panic!("{name}: {e}"));
        let r = planar_distortion(&mesh, &map.uv).unwrap().report;
        println!(
            "{name}: bff rectangle, {} flipped before the repair, {} after, {} degenerate, qc mean {:.4} max {:.3e}, bijective {}",
            map.fold_repair.bad_faces_before,
            r.flipped_faces,
            r.degenerate_faces,
            r.qc_distortion.mean,
            r.qc_distortion.max,
            r.bijective
        );
        // The sides in loop order, each from its corner to the next: every boundary vertex of
        // a side lies on the segment's line and advances along it.
        let lp = &map.boundary_loop;
        let m = lp.len();
        let start = lp.iter().position(|&v| v == corners[0]).unwrap();
        let uv = |k: usize| map.uv[lp[(start + k) % m] as usize];
        let c: Vec<[f64; 2]> = corners.iter().map(|&v| map.uv[v as usize]).collect();
        let mut side = 0;
        let mut previous = uv(0);
        for k in 1..=m {
            let p = uv(k);
            let (a, b) = (c[side], c[(side + 1) % 4]);
            let d = [b[0] - a[0], b[1] - a[1]];
            let length = d[0].hypot(d[1]);
            let off = (d[0] * (p[1] - a[1]) - d[1] * (p[0] - a[0])) / length;
            assert!(
                off.abs() < 1e-9 * length,
                "{name}: boundary vertex {k} is {off:e} off side {side}"
            );
            let step = d[0] * (p[0] - previous[0]) + d[1] * (p[1] - previous[1]);
            assert!(
                step > 0.0,
                "{name}: the boundary turns back on side {side} at vertex {k}"
            );
            previous = p;
            if k < m && side < 3 && lp[(start + k) % m] == corners[side + 1] {
                side += 1;
            }
        }
        assert_eq!(side, 3, "{name}");
        assert_eq!((r.flipped_faces, r.degenerate_faces), (0, 0), "{name}");
        assert!(r.bijective, "{name}");
    }
}
