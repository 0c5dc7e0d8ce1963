//! Topology, connectivity and validation of the bundled meshes, checked against the test data
//! inventory; the extended suite checks every mesh of the inventory.

#[path = "topology_shapes.rs"]
mod shapes;

use koebe_mesh::geometry::gauss_bonnet_check;
use koebe_mesh::io::read_mesh;
use koebe_mesh::topology::Topology;
use koebe_mesh::validate::validate;
use std::path::Path;

/// One inventory row: counts as the inventory gives them (polygons, not triangles, for a polygon
/// mesh).
#[derive(Debug)]
struct Expected {
    file: String,
    vertices: usize,
    faces: usize,
    edges: usize,
    boundary_loops: usize,
    euler_characteristic: i64,
    genus: i64,
    manifold: bool,
    components: usize,
}

/// The inventory rows of the bundled meshes (file names without the `.gz` the bundled copies add).
const BUNDLED: &str = "\
face/bff_face.obj\t17157\t34144\t51300\t1\t1\t0\tyes\t1
face/cfwen_face.off\t1180\t2000\t3179\t1\t1\t0\tyes\t1
face/face_area_generic_neutral_mesh.obj\t9409\t18460\t27871\t4\t-2\t0\tyes\t1
face/head_neck_annulus_generic_neutral_mesh.obj\t2043\t3828\t5871\t2\t0\t0\tyes\t1
meshes/bff_hemisphere.obj\t2051\t4000\t6050\t1\t1\t0\tyes\t1
meshes/bff_maze.obj\t6120\t9174\t15293\t1\t1\t0\tyes\t1
meshes/bff_punctured-torus.obj\t4599\t9184\t13784\t1\t-1\t1\tyes\t1
meshes/bff_spothead.obj\t4537\t9024\t13560\t1\t1\t0\tyes\t1
meshes/c3d_spot.obj\t2930\t5856\t8784\t0\t2\t0\tyes\t1
meshes/cfwen_eight.hole.off\t765\t1530\t2298\t1\t-3\t2\tyes\t1
meshes/cfwen_eight.off\t766\t1536\t2304\t0\t-2\t2\tyes\t1
meshes/cfwen_knot.obj\t1440\t2880\t4320\t0\t0\t1\tyes\t1
meshes/cpsc589_blub_triangulated.obj\t7106\t14208\t21312\t0\t2\t0\tyes\t1
meshes/gc_bob_small.ply\t250\t500\t750\t0\t0\t1\tyes\t1
meshes/gc_cat_head.obj\t131\t248\t378\t1\t1\t0\tyes\t1
meshes/gc_lego.ply\t1649\t3072\t4720\t1\t1\t0\tyes\t1
meshes/nvdiffrec_bob_tri.obj\t5344\t10688\t16032\t0\t0\t1\tyes\t1
meshes/odedstein_torus.obj\t2304\t4608\t6912\t0\t0\t1\tyes\t1
meshes/potpourri3d_bunny_small.ply\t1241\t2478\t3717\t0\t2\t0\tyes\t1
";

fn parse_rows(text: &str) -> Vec<Expected> {
    text.lines()
        .filter(|l| !l.trim().is_empty())
        .map(|l| {
            let c: Vec<&str> = l.split('\t').collect();
            Expected {
                file: c[0].to_string(),
                vertices: c[1].parse().unwrap(),
                faces: c[2].parse().unwrap(),
                edges: c[3].parse().unwrap(),
                boundary_loops: c[4].parse().unwrap(),
                euler_characteristic: c[5].parse().unwrap(),
                genus: c[6].parse().unwrap(),
                manifold: c[7] == "yes",
                components: c[8].parse().unwrap(),
            }
        })
        .collect()
}

/// Reads `path` and checks its topology, connectivity and Gauss-Bonnet against `want`; returns
/// the Gauss-Bonnet residual.
fn check(path: &Path, want: &Expected) -> f64 {
    let loaded = read_mesh(path).unwrap_or_else(|e| panic!("{}: {e}", want.file));
    let mesh = &loaded.mesh;
    let t = Topology::new(mesh).unwrap();
    let name = &want.file;
    // A fan-triangulated polygon of k corners adds k - 3 faces and k - 3 edges: for the quads of
    // a quad mesh, one of each.
    let extra = loaded.polygons_triangulated;
    assert_eq!(t.vertices, want.vertices, "{name}: vertices");
    assert_eq!(t.faces, want.faces + extra, "{name}: faces");
    assert_eq!(t.edges, want.edges + extra, "{name}: edges");
    assert_eq!(t.boundary_loops.len(), want.boundary_loops, "{name}: loops");
    assert_eq!(
        t.euler_characteristic, want.euler_characteristic,
        "{name}: chi"
    );
    assert_eq!(t.genus, Some(want.genus), "{name}: genus");
    assert_eq!(t.manifold, want.manifold, "{name}: manifold");
    assert_eq!(t.components, want.components, "{name}: components");
    assert!(
        t.orientable && t.consistently_oriented,
        "{name}: orientation"
    );
    let problems = validate(mesh, loaded.face_lines.as_deref());
    assert!(problems.is_empty(), "{name}: {problems:?}");
    shapes::check_halfedges(mesh);
    let gb = gauss_bonnet_check(mesh, &t);
    assert!(gb.abs() < 1e-9, "{name}: Gauss-Bonnet residual {gb:e}");
    gb
}

#[test]
fn bundled_meshes_match_the_inventory() {
    let rows = parse_rows(BUNDLED);
    let files = koebe_testdata::bundled_meshes();
    let mut checked = 0;
    let mut worst = 0.0f64;
    for want in &rows {
        let plain = koebe_testdata::bundled_dir().join(&want.file);
        let path = if plain.exists() {
            plain
        } else {
            koebe_testdata::bundled(&format!("{}.gz", want.file))
        };
        worst = worst.max(check(&path, want).abs());
        checked += 1;
    }
    // Every bundled mesh file has its row.
    assert_eq!(checked, files.len(), "{files:?}");
    println!("largest Gauss-Bonnet residual over {checked} meshes: {worst:e}");
}

#[test]
#[ignore = "extended: needs KOEBE_DATA"]
fn every_inventory_mesh_matches() {
    let dir = koebe_testdata::extended_dir();
    let text = std::fs::read_to_string(dir.join("INVENTORY.tsv")).unwrap();
    let mut lines = text.lines();
    let header: Vec<&str> = lines.next().unwrap().split('\t').collect();
    let col = |name: &str| header.iter().position(|h| *h == name).unwrap();
    let order = [
        "file",
        "vertices",
        "faces",
        "edges",
        "boundary_loops",
        "euler_characteristic",
        "genus",
        "manifold",
        "components",
    ]
    .map(col);
    let rows: String = lines
        .filter(|l| !l.trim().is_empty())
        .map(|l| {
            let c: Vec<&str> = l.split('\t').collect();
            order.map(|i| c[i]).join("\t") + "\n"
        })
        .collect();
    let rows = parse_rows(&rows);
    assert!(rows.len() >= 30);
    for want in &rows {
        check(&koebe_testdata::extended(&want.file), want);
    }
}
