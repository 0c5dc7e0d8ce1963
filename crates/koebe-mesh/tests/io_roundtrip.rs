//! Round trips of every reader/writer pair on the bundled meshes, and the real brain surfaces.

use koebe_mesh::io::{
    encode_freesurfer_curv, encode_freesurfer_surface, read_mesh, read_mesh_from_bytes,
    read_overlay, read_overlay_from_bytes, write_mesh, write_overlay, GiftiEncoding, MeshFormat,
    OverlayFormat, WriteOptions,
};
use koebe_mesh::TriMesh;
use std::path::PathBuf;

fn temp_dir(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("koebe-io-{name}-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

/// Largest coordinate difference relative to the coordinate's magnitude.
fn max_relative_difference(a: &TriMesh, b: &TriMesh) -> f64 {
    assert_eq!(a.vertex_count(), b.vertex_count());
    a.positions()
        .iter()
        .zip(b.positions())
        .flat_map(|(p, q)| (0..3).map(move |k| (p[k] - q[k]).abs() / p[k].abs().max(1e-30)))
        .fold(0.0, f64::max)
}

const MESHES: [&str; 6] = [
    "meshes/gc_cat_head.obj",
    "meshes/cfwen_eight.off",
    "meshes/gc_bob_small.ply",
    "meshes/potpourri3d_bunny_small.ply",
    "meshes/bff_hemisphere.obj",
    "meshes/bff_spothead.obj.gz",
];

#[test]
fn bundled_meshes_survive_every_writer() {
    let dir = temp_dir("roundtrip");
    for name in MESHES {
        let loaded = read_mesh(&koebe_testdata::bundled(name)).unwrap();
        let mesh = &loaded.mesh;
        assert!(mesh.face_count() > 100, "{name}");
        // uv: one value per vertex, to check that texture coordinates survive too.
        let uv: Vec<[f64; 2]> = mesh
            .positions()
            .iter()
            .map(|p| [p[0] * 0.5 + 0.25, p[1] * 0.25 - 0.125])
            .collect();
        for (file, exact, with_uv, ascii, encoding) in [
            ("m.obj", true, true, false, GiftiEncoding::GzipBase64),
            ("m.obj.gz", true, false, false, GiftiEncoding::GzipBase64),
            ("m.off", true, false, false, GiftiEncoding::GzipBase64),
            ("m.ply", true, true, false, GiftiEncoding::GzipBase64),
            ("m_ascii.ply", true, true, true, GiftiEncoding::GzipBase64),
            ("m.surf.gii", false, false, false, GiftiEncoding::GzipBase64),
            ("m_b64.surf.gii", false, false, false, GiftiEncoding::Base64),
            (
                "m_ascii.surf.gii",
                false,
                false,
                false,
                GiftiEncoding::Ascii,
            ),
            ("m.gii.gz", false, false, false, GiftiEncoding::GzipBase64),
        ] {
            let path = dir.join(file);
            let options = WriteOptions {
                uv: with_uv.then_some(&uv[..]),
                ply_ascii: ascii,
                gifti_encoding: encoding,
            };
            write_mesh(&path, mesh, &options).unwrap();
            let back = read_mesh(&path).unwrap();
            assert_eq!(back.mesh.triangles(), mesh.triangles(), "{name} via {file}");
            let err = max_relative_difference(mesh, &back.mesh);
            if exact {
                assert_eq!(back.mesh.positions(), mesh.positions(), "{name} via {file}");
            } else {
                // float32: half an ulp is 2^-24 relative (6e-8); the ASCII float32 text is exact too.
                assert!(err <= 6.0e-8, "{name} via {file}: relative error {err}");
            }
            if with_uv {
                // Full double precision in every format that carries uv.
                let back_uv = back.uv.expect("uv written");
                assert_eq!(back_uv, uv, "{name} via {file}");
            } else {
                assert!(back.uv.is_none(), "{name} via {file}");
            }
        }
    }
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn freesurfer_surface_and_curv_read_back() {
    let mesh = read_mesh(&koebe_testdata::bundled("meshes/gc_cat_head.obj"))
        .unwrap()
        .mesh;
    let dir = temp_dir("freesurfer");
    let path = dir.join("lh.pial");
    std::fs::write(&path, encode_freesurfer_surface(&mesh)).unwrap();
    let back = read_mesh(&path).unwrap();
    assert_eq!(back.format, MeshFormat::FreeSurfer);
    assert_eq!(back.mesh.triangles(), mesh.triangles());
    assert!(max_relative_difference(&mesh, &back.mesh) <= 6.0e-8);
    // Detected by magic bytes without the lh. prefix.
    let odd = dir.join("surface_without_extension");
    std::fs::write(&odd, encode_freesurfer_surface(&mesh)).unwrap();
    assert_eq!(read_mesh(&odd).unwrap().mesh, back.mesh);

    let values: Vec<f64> = (0..mesh.vertex_count())
        .map(|i| (i as f64 * 0.37).sin())
        .collect();
    let curv = dir.join("lh.sulc");
    std::fs::write(&curv, encode_freesurfer_curv(&values, mesh.face_count())).unwrap();
    let read = read_overlay(&curv).unwrap();
    assert_eq!(read.len(), values.len());
    for (a, b) in values.iter().zip(&read) {
        assert_eq!(*b, *a as f32 as f64);
    }
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn overlays_round_trip_in_text_and_gifti() {
    let values: Vec<f64> = (0..500).map(|i| (i as f64 * 0.1).cos() * 3.0).collect();
    let dir = temp_dir("overlay");
    for (file, exact) in [
        ("v.txt", true),
        ("v.txt.gz", true),
        ("lh.sulc.shape.gii", false),
        ("v.func.gii.gz", false),
    ] {
        let path = dir.join(file);
        write_overlay(&path, &values).unwrap();
        let back = read_overlay(&path).unwrap();
        assert_eq!(back.len(), values.len(), "{file}");
        for (a, b) in values.iter().zip(&back) {
            if exact {
                assert_eq!(a, b, "{file}");
            } else {
                assert_eq!(*b, *a as f32 as f64, "{file}");
            }
        }
    }
    // NaN is a value, not a parse error.
    let nan = read_overlay_from_bytes(b"1.5\nnan\n# comment\n\n-2\n", OverlayFormat::Text).unwrap();
    assert_eq!(nan.len(), 3);
    assert!(nan[1].is_nan());
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn obj_keeps_file_vertex_order_across_groups() {
    // Faces use vertices out of order, across two objects and a group; vertex 7 is used by no face.
    let text = b"# test\n\
        v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nv 2 0 0\nv 2 1 0\nv 3 0 0\nv 9 9 9\n\
        o first\nf 4 3 2 1\n\
        g second\nf 6 5 2\nf 5 7 -3\n\
        o third\nf 3 2 6\n";
    let loaded = read_mesh_from_bytes(text, MeshFormat::Obj).unwrap();
    let m = &loaded.mesh;
    assert_eq!(m.vertex_count(), 8);
    assert_eq!(m.position(0), [0.0, 0.0, 0.0]);
    assert_eq!(m.position(3), [0.0, 1.0, 0.0]);
    assert_eq!(m.position(6), [3.0, 0.0, 0.0]);
    assert_eq!(m.position(7), [9.0, 9.0, 9.0]);
    assert_eq!(
        m.triangles(),
        &[[3, 2, 1], [3, 1, 0], [5, 4, 1], [4, 6, 5], [2, 1, 5]]
    );
    assert_eq!(loaded.polygons_triangulated, 1);
    assert_eq!(
        loaded.face_lines.as_deref(),
        Some(&[11u32, 11, 13, 14, 16][..])
    );
}

#[test]
fn obj_uv_per_vertex_through_shared_vt_indices() {
    // vt listed in another order than v, but each vertex always takes the same vt.
    let text = b"v 0 0 0\nv 1 0 0\nv 0 1 0\nv 1 1 0\nvt 0.5 0.5\nvt 0 0\nvt 1 0\nvt 0 1\n\
        f 1/2 2/3 3/4\nf 2/3 4/1 3/4\n";
    let loaded = read_mesh_from_bytes(text, MeshFormat::Obj).unwrap();
    assert_eq!(
        loaded.uv.unwrap(),
        vec![[0.0, 0.0], [1.0, 0.0], [0.0, 1.0], [0.5, 0.5]]
    );
    // A vertex taking two different vt values (a seam) has no per-vertex uv.
    let seam = b"v 0 0 0\nv 1 0 0\nv 0 1 0\nvt 0 0\nvt 1 0\nvt 0 1\nvt 5 5\nf 1/1 2/2 3/3\nf 1/4 3/3 2/2\n";
    assert!(read_mesh_from_bytes(seam, MeshFormat::Obj)
        .unwrap()
        .uv
        .is_none());
}

#[test]
fn off_with_comments_colors_and_polygons() {
    let text = b"OFF # header\n# a comment\n5 2 0\n0 0 0 255 0 0\n1 0 0 0 255 0\n1 1 0\n0 1 0\n\n2 2 2\n4 0 1 2 3 0.5 0.5 0.5\n3 1 4 2\n";
    let loaded = read_mesh_from_bytes(text, MeshFormat::Off).unwrap();
    assert_eq!(loaded.mesh.vertex_count(), 5);
    assert_eq!(loaded.mesh.triangles(), &[[0, 1, 2], [0, 2, 3], [1, 4, 2]]);
    assert_eq!(loaded.polygons_triangulated, 1);
    assert_eq!(loaded.face_lines.as_deref(), Some(&[10u32, 10, 11][..]));
    assert_eq!(loaded.mesh.position(4), [2.0, 2.0, 2.0]);
}

fn ply_test_mesh(encoding: &str) -> Vec<u8> {
    // Vertex: uchar flag, int x, double y, float z, list of extras, short u, short v;
    // an element between vertices and faces; faces with an int count and ushort indices plus a
    // trailing list.
    let mut out = format!(
        "ply\nformat {encoding} 1.0\ncomment mixed types\nelement vertex 4\nproperty uchar flag\n\
         property int x\nproperty double y\nproperty float z\nproperty list uchar float extra\n\
         property short s\nproperty short t\nelement edge 1\nproperty int a\nproperty int b\n\
         element face 2\nproperty list int ushort vertex_index\nproperty list uchar int other\n\
         end_header\n"
    )
    .into_bytes();
    type Row = (u8, i32, f64, f32, &'static [f32], i16, i16);
    let verts: [Row; 4] = [
        (1, 0, 0.0, 0.0, &[], 0, 0),
        (2, 1, 0.0, 0.5, &[1.0, 2.0], 1, 0),
        (3, 1, 1.0, -0.5, &[3.0], 1, 1),
        (4, 0, 1.0, 0.25, &[], 0, 1),
    ];
    let faces: [(&[u16], &[i32]); 2] = [(&[0, 1, 2, 3], &[7]), (&[3, 2, 1], &[])];
    let big = encoding == "binary_big_endian";
    macro_rules! put {
        ($v:expr) => {
            if big {
                out.extend_from_slice(&$v.to_be_bytes())
            } else {
                out.extend_from_slice(&$v.to_le_bytes())
            }
        };
    }
    if encoding == "ascii" {
        let mut s = String::new();
        for (f, x, y, z, e, u, v) in verts {
            s += &format!("{f} {x} {y} {z} {}", e.len());
            for x in e {
                s += &format!(" {x}");
            }
            s += &format!(" {u} {v}\n");
        }
        s += "5 6\n";
        for (idx, other) in faces {
            s += &format!("{}", idx.len());
            for i in idx {
                s += &format!(" {i}");
            }
            s += &format!(" {}", other.len());
            for i in other {
                s += &format!(" {i}");
            }
            s += "\n";
        }
        out.extend_from_slice(s.as_bytes());
    } else {
        for (f, x, y, z, e, u, v) in verts {
            out.push(f);
            put!(x);
            put!(y);
            put!(z);
            out.push(e.len() as u8);
            for x in e {
                put!(*x);
            }
            put!(u);
            put!(v);
        }
        put!(5i32);
        put!(6i32);
        for (idx, other) in faces {
            put!(idx.len() as i32);
            for i in idx {
                put!(*i);
            }
            out.push(other.len() as u8);
            for i in other {
                put!(*i);
            }
        }
    }
    out
}

#[test]
fn ply_reads_any_scalar_types_and_skips_the_rest() {
    for encoding in ["ascii", "binary_little_endian", "binary_big_endian"] {
        let loaded = read_mesh_from_bytes(&ply_test_mesh(encoding), MeshFormat::Ply).unwrap();
        let m = &loaded.mesh;
        assert_eq!(
            m.positions(),
            &[
                [0.0, 0.0, 0.0],
                [1.0, 0.0, 0.5],
                [1.0, 1.0, -0.5],
                [0.0, 1.0, 0.25]
            ],
            "{encoding}"
        );
        assert_eq!(
            m.triangles(),
            &[[0, 1, 2], [0, 2, 3], [3, 2, 1]],
            "{encoding}"
        );
        assert_eq!(loaded.polygons_triangulated, 1);
        assert_eq!(
            loaded.uv.unwrap(),
            vec![[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 1.0]],
            "{encoding}"
        );
        if encoding == "ascii" {
            assert_eq!(loaded.face_lines.as_deref(), Some(&[24u32, 24, 25][..]));
        }
    }
}

#[test]
fn stl_ascii_and_binary_weld_coincident_corners() {
    let ascii = b"solid t\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0 0\nvertex 0 1 0\nendloop\nendfacet\n\
        facet normal 0 0 1\n outer loop\n  vertex 1 0 0\n  vertex 1 1 0\n  vertex -0 1 0\n endloop\nendfacet\nendsolid t\n";
    let a = read_mesh_from_bytes(ascii, MeshFormat::Stl).unwrap();
    assert_eq!(a.mesh.vertex_count(), 4);
    assert_eq!(a.mesh.triangles(), &[[0, 1, 2], [1, 3, 2]]);
    assert_eq!(a.welded_vertices, 2);
    assert_eq!(a.face_lines.as_deref(), Some(&[2u32, 9][..]));

    let mut bin = vec![0u8; 80];
    bin[..5].copy_from_slice(b"solid"); // binary files sometimes start like ASCII ones
    bin.extend_from_slice(&2u32.to_le_bytes());
    for tri in [
        [[0f32, 0., 0.], [1., 0., 0.], [0., 1., 0.]],
        [[1., 0., 0.], [1., 1., 0.], [0., 1., 0.]],
    ] {
        bin.extend_from_slice(&[0u8; 12]);
        for p in tri {
            for c in p {
                bin.extend_from_slice(&c.to_le_bytes());
            }
        }
        bin.extend_from_slice(&[0u8; 2]);
    }
    // Several solids in one ASCII file: corners shared across them are welded too.
    let two = String::from_utf8(ascii.to_vec()).unwrap().replacen(
        "endfacet\nfacet",
        "endfacet\nendsolid t\nsolid u\nfacet",
        1,
    );
    let c = read_mesh_from_bytes(two.as_bytes(), MeshFormat::Stl).unwrap();
    assert_eq!(c.mesh, a.mesh);

    let b = read_mesh_from_bytes(&bin, MeshFormat::Stl).unwrap();
    assert_eq!(b.mesh, a.mesh);
    assert!(b.face_lines.is_none());
}

#[test]
fn gifti_big_endian_column_major_float64() {
    use base64::Engine;
    // 3 vertices x 3 coordinates stored column-major (all x, then all y, then all z), big-endian f64.
    let coords = [[0.0f64, 0.0, 0.0], [1.0, 0.0, 0.5], [0.0, 1.0, 0.25]];
    let mut bytes = Vec::new();
    for k in 0..3 {
        for p in &coords {
            bytes.extend_from_slice(&p[k].to_be_bytes());
        }
    }
    let b64 = base64::engine::general_purpose::STANDARD.encode(&bytes);
    let xml = format!(
        "<?xml version=\"1.0\"?>\n<GIFTI Version=\"1.0\" NumberOfDataArrays=\"2\">\n\
         <DataArray Intent=\"NIFTI_INTENT_POINTSET\" DataType=\"NIFTI_TYPE_FLOAT64\" \
         ArrayIndexingOrder=\"ColumnMajorOrder\" Dimensionality=\"2\" Dim0=\"3\" Dim1=\"3\" \
         Encoding=\"Base64Binary\" Endian=\"BigEndian\" ExternalFileName=\"\" ExternalFileOffset=\"\">\n\
         <Data>\n{b64}\n</Data></DataArray>\n\
         <DataArray Intent=\"NIFTI_INTENT_TRIANGLE\" DataType=\"NIFTI_TYPE_INT32\" \
         ArrayIndexingOrder=\"RowMajorOrder\" Dimensionality=\"2\" Dim0=\"1\" Dim1=\"3\" \
         Encoding=\"ASCII\" Endian=\"LittleEndian\"><Data>0 1 2</Data></DataArray>\n</GIFTI>\n"
    );
    let loaded = read_mesh_from_bytes(xml.as_bytes(), MeshFormat::Gifti).unwrap();
    assert_eq!(loaded.mesh.positions(), &coords);
    assert_eq!(loaded.mesh.triangles(), &[[0, 1, 2]]);
}

#[test]
#[ignore = "extended: needs KOEBE_DATA"]
fn fsaverage5_gifti_matches_obj_and_text() {
    let gii = read_mesh(&koebe_testdata::extended(
        "brain/fsaverage5/pial_left.gii.gz",
    ))
    .unwrap();
    assert_eq!(gii.format, MeshFormat::Gifti);
    assert_eq!(gii.mesh.vertex_count(), 10242);
    assert_eq!(gii.mesh.face_count(), 20480);
    let obj = read_mesh(&koebe_testdata::extended(
        "brain/fsaverage5/fsaverage5_pial_left.obj",
    ))
    .unwrap();
    assert_eq!(obj.mesh.triangles(), gii.mesh.triangles());
    let mut worst = 0.0f64;
    for (p, q) in gii.mesh.positions().iter().zip(obj.mesh.positions()) {
        for k in 0..3 {
            worst = worst.max((p[k] - q[k]).abs() / q[k].abs().max(1.0));
        }
    }
    // The OBJ holds the float32 values in decimal: they agree to float32 precision.
    assert!(worst < 1e-6, "worst relative difference {worst}");

    let sphere = read_mesh(&koebe_testdata::extended(
        "brain/fsaverage5/sphere_left.gii.gz",
    ))
    .unwrap();
    assert_eq!(sphere.mesh.triangles(), gii.mesh.triangles());

    let sulc = read_overlay(&koebe_testdata::extended(
        "brain/fsaverage5/sulc_left.gii.gz",
    ))
    .unwrap();
    let text = read_overlay(&koebe_testdata::extended(
        "brain/fsaverage5/fsaverage5_sulc_left.txt",
    ))
    .unwrap();
    assert_eq!(sulc.len(), 10242);
    assert_eq!(text.len(), 10242);
    let worst = sulc
        .iter()
        .zip(&text)
        .map(|(a, b)| (a - b).abs())
        .fold(0.0, f64::max);
    assert!(worst < 1e-5, "sulc differs by {worst}");
    let curv = read_overlay(&koebe_testdata::extended(
        "brain/fsaverage5/curv_left.gii.gz",
    ))
    .unwrap();
    assert_eq!(curv.len(), 10242);
}

#[test]
fn obj_with_materials_normals_and_smoothing_groups() {
    let text = b"mtllib missing.mtl\nv 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nvn 0 0 1\nvt 0 0\n\
        usemtl skin\ns 1\nf 1/1/1 2/1/1 3/1/1\nusemtl other\ns off\nf 1//1 3//1 4//1\nl 1 2\n";
    let loaded = read_mesh_from_bytes(text, MeshFormat::Obj).unwrap();
    assert_eq!(loaded.mesh.triangles(), &[[0, 1, 2], [0, 2, 3]]);
    assert_eq!(loaded.mesh.vertex_count(), 4);
    // Corners without vt: no per-vertex uv.
    assert!(loaded.uv.is_none());
}
