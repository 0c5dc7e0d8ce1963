//! Disk maps of the bundled and extended disk meshes: Tutte embeddings are bijective (no flipped
//! face), and BFF and SCP on the face scans are free of flips and at least as conformal as the
//! reference implementations.

use koebe_conformal::disk::{bff_map, scp_map, tutte_map, BffOptions, BffTarget, ScpOptions};
use koebe_conformal::distortion::planar_distortion;
use koebe_conformal::normalize::signed_area;
use koebe_conformal::{disk_map, DiskMethod, DiskOptions};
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
