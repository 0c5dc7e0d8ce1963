//! Hand-made malformed files: every one gives an error that names the problem and where it is.

use koebe_mesh::io::{
    encode_freesurfer_curv, encode_freesurfer_surface, encode_mesh, read_mesh,
    read_mesh_from_bytes, read_overlay, read_overlay_from_bytes, IoError, MeshFormat,
    OverlayFormat, WriteOptions,
};
use koebe_mesh::TriMesh;

/// Reads `bytes` as `format`, expecting an error whose message contains every one of `needles`.
fn expect_error(bytes: &[u8], format: MeshFormat, needles: &[&str]) -> IoError {
    let err = match read_mesh_from_bytes(bytes, format) {
        Ok(m) => panic!(
            "{format} input was accepted: {} vertices",
            m.mesh.vertex_count()
        ),
        Err(e) => e,
    };
    let message = err.to_string();
    for n in needles {
        assert!(
            message.contains(n),
            "{format}: message {message:?} lacks {n:?}"
        );
    }
    err
}

fn expect_overlay_error(bytes: &[u8], format: OverlayFormat, needles: &[&str]) {
    let message = read_overlay_from_bytes(bytes, format)
        .unwrap_err()
        .to_string();
    for n in needles {
        assert!(
            message.contains(n),
            "{format:?}: message {message:?} lacks {n:?}"
        );
    }
}

fn square() -> TriMesh {
    TriMesh::new(
        vec![
            [0.0, 0.0, 0.0],
            [1.0, 0.0, 0.0],
            [1.0, 1.0, 0.0],
            [0.0, 1.0, 0.0],
        ],
        vec![[0, 1, 2], [0, 2, 3]],
    )
    .unwrap()
}

#[test]
fn empty_files_are_errors_in_every_format() {
    for format in [
        MeshFormat::Obj,
        MeshFormat::Off,
        MeshFormat::Ply,
        MeshFormat::Stl,
        MeshFormat::Gifti,
        MeshFormat::FreeSurfer,
    ] {
        expect_error(b"", format, &["empty"]);
        expect_error(b"  \n\n", format, &["empty"]);
    }
    expect_overlay_error(b"", OverlayFormat::Text, &["no values"]);
    expect_overlay_error(b"", OverlayFormat::FreeSurferCurv, &["empty"]);
    expect_overlay_error(b"", OverlayFormat::Gifti, &["empty"]);
}

#[test]
fn obj_errors_name_the_line() {
    expect_error(
        b"v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\nf 1 2 4\n",
        MeshFormat::Obj,
        &["line 5", "vertex 4", "3 vertices"],
    );
    expect_error(
        b"v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 x\n",
        MeshFormat::Obj,
        &["line 4", "\"x\""],
    );
    expect_error(
        b"v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2\n",
        MeshFormat::Obj,
        &["line 4", "3 corners"],
    );
    expect_error(
        b"v 0 0 0\nv 1 0 0\nv 0 1 0\nf 0 1 2\n",
        MeshFormat::Obj,
        &["line 4", "index 0"],
    );
    expect_error(
        b"v 0 0 0\nv 1 0 0\nf -1 -2 -3\n",
        MeshFormat::Obj,
        &["line 3", "relative"],
    );
    expect_error(
        b"v 0 0 0\nv 1 0 0\n# c\nv 0 1.5.2 0\nf 1 2 3\n",
        MeshFormat::Obj,
        &["line 4", "vertex position"],
    );
    expect_error(
        b"v 0 0 0\nv 1 0\nv 0 1 0\nf 1 2 3\n",
        MeshFormat::Obj,
        &["line 2"],
    );
    expect_error(
        b"v 0 0 0\nv 1 0 0\nv 0 1 0\nvt 0 0\nf 1/2 2/1 3/1\n",
        MeshFormat::Obj,
        &["line 5", "texture coordinate 2"],
    );
    expect_error(
        b"\xff\xfe\x00garbage\x80\n",
        MeshFormat::Obj,
        &["line 1", "UTF-8"],
    );
    expect_error(
        b"hello world\nthis is not a mesh\n",
        MeshFormat::Obj,
        &["no faces"],
    );
    // NaN is a validation finding, not a parse error.
    let nan =
        read_mesh_from_bytes(b"v nan 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n", MeshFormat::Obj).unwrap();
    assert!(nan.mesh.position(0)[0].is_nan());
}

#[test]
fn off_errors_name_the_line() {
    expect_error(
        b"OFF\n3 1 0\n0 0 0\n1 0 0\n",
        MeshFormat::Off,
        &["3 vertices", "ends after 2"],
    );
    expect_error(
        b"OFF\n3 2 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n",
        MeshFormat::Off,
        &["2 faces", "ends after 1"],
    );
    expect_error(
        b"OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 3\n",
        MeshFormat::Off,
        &["line 6", "vertex 3"],
    );
    expect_error(
        b"OFF\n3 1 0\n0 0 0\n1 zero 0\n0 1 0\n3 0 1 2\n",
        MeshFormat::Off,
        &["line 4", "\"zero\""],
    );
    expect_error(
        b"OFF\n3 1 0\n0 0 0\n1 0\n0 1 0\n3 0 1 2\n",
        MeshFormat::Off,
        &["line 4", "3 coordinates"],
    );
    expect_error(
        b"OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n4 0 1 2\n",
        MeshFormat::Off,
        &["line 6", "4 vertex indices"],
    );
    expect_error(
        b"OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n2 0 1\n",
        MeshFormat::Off,
        &["line 6", "3 corners"],
    );
    expect_error(
        b"OFF\nthree 1 0\n",
        MeshFormat::Off,
        &["line 2", "vertex count"],
    );
    expect_error(b"PLY\n3 1 0\n", MeshFormat::Off, &["line 1", "OFF"]);
    expect_error(b"\x00\x01\x02\x03\xff", MeshFormat::Off, &["line 1"]);
    // A lying count does not allocate: the file ends first; beyond the reading limit the count
    // alone is refused.
    expect_error(
        b"OFF\n40000000 1 0\n0 0 0\n",
        MeshFormat::Off,
        &["ends after 1"],
    );
    expect_error(
        b"OFF\n4000000000000 1 0\n0 0 0\n",
        MeshFormat::Off,
        &[
            "line 2",
            "4000000000000 vertices",
            "ReadLimits::max_vertices",
        ],
    );
}

#[test]
fn ply_errors_name_the_line_or_byte() {
    let good = encode_mesh(&square(), MeshFormat::Ply, &WriteOptions::default()).unwrap();
    assert!(read_mesh_from_bytes(&good, MeshFormat::Ply).is_ok());
    // Truncated binary data: the error names the byte offset where it ran out.
    let cut = &good[..good.len() - 5];
    let header_len = good.windows(11).position(|w| w == b"end_header\n").unwrap() + 11;
    let err = expect_error(cut, MeshFormat::Ply, &["byte", "face 1"]);
    assert!(matches!(err, IoError::Parse { .. }));
    // Out-of-range index in binary data.
    let mut bad = good.clone();
    let n = bad.len();
    bad[n - 4..].copy_from_slice(&9i32.to_le_bytes());
    expect_error(&bad, MeshFormat::Ply, &["byte", "vertex 9", "4 vertices"]);
    // A header that promises more vertices than the data holds, and one beyond the reading limit.
    let header = String::from_utf8_lossy(&good[..header_len]);
    for (count, needles) in [
        ("40000000", ["byte", "vertex"]),
        ("4000000000", ["line 4", "ReadLimits::max_vertices"]),
    ] {
        let text = header.replace("element vertex 4", &format!("element vertex {count}"));
        let mut lying = text.into_bytes();
        lying.extend_from_slice(&good[header_len..]);
        expect_error(&lying, MeshFormat::Ply, &needles);
    }

    let ascii = encode_mesh(
        &square(),
        MeshFormat::Ply,
        &WriteOptions {
            ply_ascii: true,
            ..Default::default()
        },
    )
    .unwrap();
    let ascii = String::from_utf8(ascii).unwrap();
    expect_error(
        ascii.replace("3 0 2 3", "3 0 2 4").as_bytes(),
        MeshFormat::Ply,
        &["line 16", "vertex 4"],
    );
    expect_error(
        ascii.replacen("1 0 0", "1 O 0", 1).as_bytes(),
        MeshFormat::Ply,
        &["line 12", "\"O\""],
    );
    expect_error(
        ascii.replace("3 0 2 3\n", "").as_bytes(),
        MeshFormat::Ply,
        &["2 face rows", "ends after 1"],
    );
    expect_error(
        b"ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\n",
        MeshFormat::Ply,
        &["end_header"],
    );
    expect_error(
        b"ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nend_header\n0\n",
        MeshFormat::Ply,
        &["\"y\""],
    );
    expect_error(
        b"ply\nformat ascii 1.0\nelement vertex 1\nproperty quad x\nend_header\n",
        MeshFormat::Ply,
        &["line 4", "\"quad\""],
    );
    expect_error(
        b"ply\nformat binary_middle_endian 1.0\nend_header\n",
        MeshFormat::Ply,
        &["line 2"],
    );
    expect_error(
        b"\x89PNG\r\n\x1a\n\x00\x00",
        MeshFormat::Ply,
        &["line 1", "ply"],
    );
    expect_error(b"ply\nformat ascii 1.0\nelement face 1\nproperty list uchar int vertex_indices\nend_header\n3 0 1 2\n", MeshFormat::Ply, &["vertex 0", "0 vertices"]);
}

#[test]
fn stl_errors_name_the_line_or_byte() {
    let mut bin = vec![0u8; 80];
    bin.extend_from_slice(&3u32.to_le_bytes());
    bin.extend_from_slice(&[0u8; 50]);
    expect_error(&bin, MeshFormat::Stl, &["byte 84", "3 triangles"]);
    expect_error(&bin[..40], MeshFormat::Stl, &["byte", "header"]);
    let facet = "facet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0 0\nvertex 0 1 0\nendloop\nendfacet\n";
    let ok = format!("solid x\n{facet}endsolid x\n");
    assert!(read_mesh_from_bytes(ok.as_bytes(), MeshFormat::Stl).is_ok());
    expect_error(
        ok.replace("vertex 1 0 0", "vertex 1 O 0").as_bytes(),
        MeshFormat::Stl,
        &["line 5", "\"O\""],
    );
    expect_error(
        ok.replace("vertex 0 1 0\n", "").as_bytes(),
        MeshFormat::Stl,
        &["line 2", "2 vertices"],
    );
    expect_error(
        ok.replace("endloop\nendfacet\nendsolid x\n", "").as_bytes(),
        MeshFormat::Stl,
        &["line 2", "endfacet"],
    );
    expect_error(
        ok.replace("outer loop", "outer lop\nbanana").as_bytes(),
        MeshFormat::Stl,
        &["line 4", "banana"],
    );
}

#[test]
fn gifti_errors_name_the_problem() {
    let good = encode_mesh(&square(), MeshFormat::Gifti, &WriteOptions::default()).unwrap();
    assert!(read_mesh_from_bytes(&good, MeshFormat::Gifti).is_ok());
    let text = String::from_utf8(good).unwrap();
    expect_error(
        &text.as_bytes()[..text.len() / 2],
        MeshFormat::Gifti,
        &["GIfTI"],
    );
    expect_error(
        text.replace("Dim0=\"4\"", "Dim0=\"40\"").as_bytes(),
        MeshFormat::Gifti,
        &["byte", "[40, 3]", "480 bytes"],
    );
    expect_error(
        text.replace("NIFTI_TYPE_INT32", "NIFTI_TYPE_INT64")
            .as_bytes(),
        MeshFormat::Gifti,
        &["NIFTI_TYPE_INT64"],
    );
    expect_error(
        text.replace("NIFTI_INTENT_TRIANGLE", "NIFTI_INTENT_NONE")
            .as_bytes(),
        MeshFormat::Gifti,
        &["NIFTI_INTENT_TRIANGLE"],
    );
    expect_error(
        text.replace("Encoding=\"GZipBase64Binary\"", "Encoding=\"Base64Binary\"")
            .as_bytes(),
        MeshFormat::Gifti,
        &["bytes"],
    );
    expect_error(
        text.replacen("<Data>", "<Data>!!", 1).as_bytes(),
        MeshFormat::Gifti,
        &["base64"],
    );
    expect_error(
        b"<?xml version=\"1.0\"?><html></html>",
        MeshFormat::Gifti,
        &["<GIFTI>"],
    );
    expect_error(b"\x00\x9f\x92\x96 garbage", MeshFormat::Gifti, &["GIfTI"]);

    let ascii = encode_mesh(
        &square(),
        MeshFormat::Gifti,
        &WriteOptions {
            gifti_encoding: koebe_mesh::io::GiftiEncoding::Ascii,
            ..Default::default()
        },
    )
    .unwrap();
    let ascii = String::from_utf8(ascii).unwrap();
    expect_error(
        ascii.replace("0 2 3", "0 2 7").as_bytes(),
        MeshFormat::Gifti,
        &["triangle 1", "vertex 7", "4 vertices"],
    );
    expect_error(
        ascii.replace("0 2 3", "0 2 x").as_bytes(),
        MeshFormat::Gifti,
        &["\"x\""],
    );
    expect_error(
        ascii.replace("0 2 3", "0 2").as_bytes(),
        MeshFormat::Gifti,
        &["need 6 values", "found 5"],
    );
    expect_overlay_error(ascii.as_bytes(), OverlayFormat::Gifti, &["no per-vertex"]);
}

#[test]
fn freesurfer_errors_name_the_byte() {
    let good = encode_freesurfer_surface(&square());
    assert!(read_mesh_from_bytes(&good, MeshFormat::FreeSurfer).is_ok());
    expect_error(
        &good[..good.len() - 2],
        MeshFormat::FreeSurfer,
        &["byte", "4 vertices and 2 faces"],
    );
    let mut bad = good.clone();
    let n = bad.len();
    bad[n - 4..].copy_from_slice(&5i32.to_be_bytes());
    expect_error(
        &bad,
        MeshFormat::FreeSurfer,
        &["byte", "face 1", "vertex 5"],
    );
    let mut lying = good.clone();
    let counts = lying.windows(2).position(|w| w == b"\n\n").unwrap() + 2;
    lying[counts..counts + 4].copy_from_slice(&i32::MAX.to_be_bytes());
    expect_error(
        &lying,
        MeshFormat::FreeSurfer,
        &["byte", "2147483647 vertices"],
    );
    expect_error(
        b"\xff\xff\xfecreated by nobody",
        MeshFormat::FreeSurfer,
        &["byte 3", "newline"],
    );
    expect_error(b"garbage!", MeshFormat::FreeSurfer, &["byte 0", "magic"]);

    let curv = encode_freesurfer_curv(&[1.0, 2.0, 3.0], 2);
    assert_eq!(
        read_overlay_from_bytes(&curv, OverlayFormat::FreeSurferCurv).unwrap(),
        vec![1.0, 2.0, 3.0]
    );
    expect_overlay_error(
        &curv[..curv.len() - 1],
        OverlayFormat::FreeSurferCurv,
        &["3 values"],
    );
    expect_overlay_error(&curv[..10], OverlayFormat::FreeSurferCurv, &["byte 7"]);
}

#[test]
fn text_overlay_errors_name_the_line() {
    expect_overlay_error(
        b"1\n2\nthree\n",
        OverlayFormat::Text,
        &["line 3", "\"three\""],
    );
    expect_overlay_error(b"1\n2 3\n", OverlayFormat::Text, &["line 2", "one value"]);
    expect_overlay_error(b"1\n\xff\n", OverlayFormat::Text, &["line 2"]);
}

#[test]
fn files_are_named_and_unknown_names_refused() {
    let dir = std::env::temp_dir().join(format!("koebe-io-malformed-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join("broken.off");
    std::fs::write(&path, b"OFF\n3 1 0\n0 0 0\n").unwrap();
    let message = read_mesh(&path).unwrap_err().to_string();
    assert!(message.contains("broken.off"), "{message}");
    let unknown = dir.join("mesh.xyz");
    std::fs::write(&unknown, b"1 2 3").unwrap();
    assert!(matches!(
        read_mesh(&unknown),
        Err(IoError::UnknownFormat { .. })
    ));
    let missing = dir.join("missing.obj");
    assert!(matches!(read_mesh(&missing), Err(IoError::Os { .. })));
    assert!(read_overlay(&missing).is_err());
    // A corrupt gzip stream.
    let gz = dir.join("bad.obj.gz");
    std::fs::write(&gz, b"\x1f\x8b\x08\x00garbage").unwrap();
    let message = read_mesh(&gz).unwrap_err().to_string();
    assert!(message.contains("decompress"), "{message}");
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn failed_write_leaves_nothing_behind() {
    let dir = std::env::temp_dir().join(format!("koebe-io-write-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join("m.obj");
    let uv = [[0.0, 0.0]];
    let options = WriteOptions {
        uv: Some(&uv),
        ..Default::default()
    };
    assert!(matches!(
        koebe_mesh::io::write_mesh(&path, &square(), &options),
        Err(IoError::Unwritable { .. })
    ));
    assert!(!path.exists());
    let stl = dir.join("m.stl");
    assert!(koebe_mesh::io::write_mesh(&stl, &square(), &WriteOptions::default()).is_err());
    assert_eq!(std::fs::read_dir(&dir).unwrap().count(), 0);
    // A directory that does not exist: the error names the file.
    let nowhere = dir.join("no/such/dir/m.off");
    let message = koebe_mesh::io::write_mesh(&nowhere, &square(), &WriteOptions::default())
        .unwrap_err()
        .to_string();
    assert!(message.contains("m.off"), "{message}");
    std::fs::remove_dir_all(&dir).ok();
}
