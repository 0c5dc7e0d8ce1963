//! Every reader fed arbitrary bytes and seeded mutations of valid files (OBJ, OFF, PLY ASCII and
//! binary, STL ASCII and binary, GIfTI in its three encodings, FreeSurfer surfaces and curv
//! overlays, GIfTI and text overlays, each also gzip-compressed): an error or a valid mesh, never a
//! panic, and never more memory than the reading limits allow; headers that declare 10^12 vertices
//! and small `.gz` files that inflate to many megabytes stop with an error naming the limit.
//!
//! The mutations come from a fixed-seed generator, so every run reads the same inputs.

use koebe_mesh::io::{
    encode_freesurfer_curv, encode_freesurfer_surface, encode_mesh, read_mesh_from_bytes,
    read_mesh_from_bytes_with_limits, read_mesh_with_limits, read_overlay_from_bytes_with_limits,
    GiftiEncoding, IoError, MeshFormat, OverlayFormat, ReadLimits, WriteOptions,
};
use koebe_mesh::TriMesh;
use std::alloc::{GlobalAlloc, Layout, System};
use std::cell::Cell;
use std::io::Write;

/// The system allocator, counting the bytes each thread holds and the most it held since
/// [`reset_peak`], so a test can bound the memory of one read.
struct Counting;

thread_local! {
    static LIVE: Cell<usize> = const { Cell::new(0) };
    static PEAK: Cell<usize> = const { Cell::new(0) };
}

unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        let p = unsafe { System.alloc(layout) };
        if !p.is_null() {
            grow(layout.size());
        }
        p
    }
    unsafe fn dealloc(&self, p: *mut u8, layout: Layout) {
        unsafe { System.dealloc(p, layout) };
        shrink(layout.size());
    }
    unsafe fn realloc(&self, p: *mut u8, layout: Layout, size: usize) -> *mut u8 {
        let q = unsafe { System.realloc(p, layout, size) };
        if !q.is_null() {
            shrink(layout.size());
            grow(size);
        }
        q
    }
}

#[global_allocator]
static ALLOCATOR: Counting = Counting;

fn grow(n: usize) {
    let _ = LIVE.try_with(|live| {
        let now = live.get().saturating_add(n);
        live.set(now);
        let _ = PEAK.try_with(|peak| peak.set(peak.get().max(now)));
    });
}

fn shrink(n: usize) {
    let _ = LIVE.try_with(|live| live.set(live.get().saturating_sub(n)));
}

/// Starts a new peak measurement on this thread.
fn reset_peak() {
    let live = LIVE.with(|l| l.get());
    PEAK.with(|p| p.set(live));
}

/// The most this thread held beyond what it held at [`reset_peak`].
fn peak_since(base: usize) -> usize {
    PEAK.with(|p| p.get()).saturating_sub(base)
}

/// SplitMix64: a small seeded generator, the same sequence on every run.
struct Rng(u64);

impl Rng {
    fn next(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9e37_79b9_7f4a_7c15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
        z ^ (z >> 31)
    }
    fn below(&mut self, n: usize) -> usize {
        (self.next() % n.max(1) as u64) as usize
    }
}

/// What a reader is given: a mesh format or an overlay format.
#[derive(Clone, Copy, Debug)]
enum Reader {
    Mesh(MeshFormat),
    Overlay(OverlayFormat),
}

/// Small limits for the fuzzing: any accepted input stays far below them, and a read may hold at
/// most a few times `max_bytes`.
fn small_limits() -> ReadLimits {
    ReadLimits {
        max_bytes: 1 << 20,
        max_vertices: 1 << 14,
        max_faces: 1 << 15,
    }
}

/// Reads `bytes` with `reader` within `limits`: an error or a valid result, never a panic, and the
/// peak memory of the read. Panics (failing the test) naming the input if the reader panicked.
fn read(reader: Reader, bytes: &[u8], limits: &ReadLimits) -> (Result<(), IoError>, usize) {
    reset_peak();
    let base = LIVE.with(|l| l.get());
    let outcome = std::panic::catch_unwind(|| match reader {
        Reader::Mesh(format) => read_mesh_from_bytes_with_limits(bytes, format, limits).map(|m| {
            let n = m.mesh.vertex_count() as u32;
            assert!(m.mesh.triangles().iter().flatten().all(|&v| v < n));
            assert!(m.mesh.vertex_count() <= limits.max_vertices);
            assert!(m.mesh.face_count() <= limits.max_faces);
        }),
        Reader::Overlay(format) => read_overlay_from_bytes_with_limits(bytes, format, limits)
            .map(|v| assert!(v.len() <= limits.max_vertices)),
    });
    let peak = peak_since(base);
    match outcome {
        Ok(result) => (result, peak),
        Err(_) => panic!(
            "{reader:?} panicked on {} bytes: {:?}",
            bytes.len(),
            String::from_utf8_lossy(&bytes[..bytes.len().min(400)])
        ),
    }
}

/// A bumpy 5 by 4 grid, 20 vertices and 24 triangles, coordinates with many digits.
fn sample_mesh() -> TriMesh {
    let (nx, ny) = (5u32, 4u32);
    let positions = (0..nx * ny)
        .map(|k| {
            let (i, j) = (f64::from(k % nx), f64::from(k / nx));
            [i / 3.0, j / 7.0, (i * j).sin() / 11.0]
        })
        .collect();
    let id = |i: u32, j: u32| j * nx + i;
    let triangles = (0..ny - 1)
        .flat_map(|j| {
            (0..nx - 1).flat_map(move |i| {
                [
                    [id(i, j), id(i + 1, j), id(i + 1, j + 1)],
                    [id(i, j), id(i + 1, j + 1), id(i, j + 1)],
                ]
            })
        })
        .collect();
    TriMesh::new(positions, triangles).unwrap()
}

/// STL of `mesh`, ASCII or binary (STL has no writer in the crate).
fn stl(mesh: &TriMesh, binary: bool) -> Vec<u8> {
    let corners = |t: &[u32; 3]| t.map(|v| mesh.position(v as usize));
    let mut out = Vec::new();
    if binary {
        out.extend_from_slice(&[0u8; 80]);
        out.extend_from_slice(&(mesh.face_count() as u32).to_le_bytes());
        for t in mesh.triangles() {
            out.extend_from_slice(&[0u8; 12]);
            for p in corners(t) {
                for x in p {
                    out.extend_from_slice(&(x as f32).to_le_bytes());
                }
            }
            out.extend_from_slice(&[0u8; 2]);
        }
    } else {
        out.extend_from_slice(b"solid sample\n");
        for t in mesh.triangles() {
            out.extend_from_slice(b"facet normal 0 0 1\nouter loop\n");
            for p in corners(t) {
                writeln!(out, "vertex {} {} {}", p[0], p[1], p[2]).unwrap();
            }
            out.extend_from_slice(b"endloop\nendfacet\n");
        }
        out.extend_from_slice(b"endsolid sample\n");
    }
    out
}

fn gzip(bytes: &[u8]) -> Vec<u8> {
    let mut enc = flate2::write::GzEncoder::new(Vec::new(), flate2::Compression::fast());
    enc.write_all(bytes).unwrap();
    enc.finish().unwrap()
}

/// Valid files of every reader, each also gzip-compressed: (reader, name, bytes).
fn seeds() -> Vec<(Reader, String, Vec<u8>)> {
    let mesh = sample_mesh();
    let options = |ply_ascii, gifti_encoding| WriteOptions {
        uv: None,
        ply_ascii,
        gifti_encoding,
    };
    let mut files = vec![
        (MeshFormat::Obj, "obj", options(false, GiftiEncoding::Ascii)),
        (MeshFormat::Off, "off", options(false, GiftiEncoding::Ascii)),
        (
            MeshFormat::Ply,
            "ply ascii",
            options(true, GiftiEncoding::Ascii),
        ),
        (
            MeshFormat::Ply,
            "ply binary",
            options(false, GiftiEncoding::Ascii),
        ),
        (
            MeshFormat::Gifti,
            "gifti ascii",
            options(false, GiftiEncoding::Ascii),
        ),
        (
            MeshFormat::Gifti,
            "gifti base64",
            options(false, GiftiEncoding::Base64),
        ),
        (
            MeshFormat::Gifti,
            "gifti gzip",
            options(false, GiftiEncoding::GzipBase64),
        ),
    ]
    .into_iter()
    .map(|(format, name, o)| {
        let bytes = encode_mesh(&mesh, format, &o).unwrap();
        (Reader::Mesh(format), name.to_string(), bytes)
    })
    .collect::<Vec<_>>();
    let values: Vec<f64> = (0..mesh.vertex_count()).map(|i| (i as f64).cos()).collect();
    let text: String = values.iter().map(|v| format!("{v}\n")).collect();
    let gifti_overlay = std::fs::read(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../fuzz/seeds/read_overlay/gifti"
    ))
    .unwrap();
    files.extend([
        (
            Reader::Mesh(MeshFormat::Stl),
            "stl ascii".into(),
            stl(&mesh, false),
        ),
        (
            Reader::Mesh(MeshFormat::Stl),
            "stl binary".into(),
            stl(&mesh, true),
        ),
        (
            Reader::Mesh(MeshFormat::FreeSurfer),
            "freesurfer surface".into(),
            encode_freesurfer_surface(&mesh),
        ),
        (
            Reader::Overlay(OverlayFormat::FreeSurferCurv),
            "curv".into(),
            encode_freesurfer_curv(&values, mesh.face_count()),
        ),
        (
            Reader::Overlay(OverlayFormat::Text),
            "text overlay".into(),
            text.into_bytes(),
        ),
        (
            Reader::Overlay(OverlayFormat::Gifti),
            "gifti overlay".into(),
            gifti_overlay,
        ),
    ]);
    let compressed: Vec<_> = files
        .iter()
        .map(|(r, name, bytes)| (*r, format!("{name}.gz"), gzip(bytes)))
        .collect();
    files.extend(compressed);
    files
}

/// Tokens that readers look for, spliced into mutated files.
const TOKENS: &[&[u8]] = &[
    b"-1",
    b"0",
    b"4294967295",
    b"1000000000000",
    b"99999999999999999999",
    b"nan",
    b"-inf",
    b"1e308",
    b"\n",
    b" ",
    b"/",
    b"f ",
    b"v ",
    b"element vertex ",
    b"property list uchar int vertex_indices\n",
    b"end_header\n",
    b"Dim0=\"1000000000000\"",
    b"Encoding=\"GZipBase64Binary\"",
    b"<Data>",
    b"</Data>",
    b"facet normal",
    b"\xff\xff\xfe",
    b"\x1f\x8b",
    b"\xff\xff\xff\x7f",
];

/// One random mutation of `bytes`.
fn mutate(rng: &mut Rng, bytes: &[u8]) -> Vec<u8> {
    let mut out = bytes.to_vec();
    let steps = 1 + rng.below(4);
    for _ in 0..steps {
        let n = out.len();
        let at = rng.below(n + 1);
        match rng.below(8) {
            // Flip a bit.
            0 if n > 0 => out[at.min(n - 1)] ^= 1 << rng.below(8),
            // Set a byte to a random value.
            1 if n > 0 => out[at.min(n - 1)] = rng.next() as u8,
            // Delete a range.
            2 => {
                let len = rng.below(16).min(n - at);
                out.drain(at..at + len);
            }
            // Insert a token.
            3 => {
                let token = TOKENS[rng.below(TOKENS.len())];
                out.splice(at..at, token.iter().copied());
            }
            // Overwrite a digit run with a token (counts and indices live there).
            4 => {
                if let Some(start) = (at..n).find(|&i| out[i].is_ascii_digit()) {
                    let end = (start..n).find(|&i| !out[i].is_ascii_digit()).unwrap_or(n);
                    let token = TOKENS[rng.below(6)];
                    out.splice(start..end, token.iter().copied());
                }
            }
            // Truncate.
            5 => out.truncate(at),
            // Duplicate a chunk.
            6 => {
                let len = rng.below(64).min(n - at);
                let chunk: Vec<u8> = out[at..at + len].to_vec();
                let to = rng.below(out.len() + 1);
                out.splice(to..to, chunk);
            }
            // Overwrite four bytes with a large little- or big-endian integer.
            _ if n >= 4 => {
                let at = at.min(n - 4);
                let value = [u32::MAX, 0x7fff_ffff, 1 << 30, 0][rng.below(4)];
                let bytes = if rng.below(2) == 0 {
                    value.to_le_bytes()
                } else {
                    value.to_be_bytes()
                };
                out[at..at + 4].copy_from_slice(&bytes);
            }
            _ => {}
        }
    }
    out
}

/// The most a read within [`small_limits`] may hold: the content itself, a few copies of it while
/// it is parsed, and the mesh.
const READ_MEMORY_BOUND: usize = 24 << 20;

#[test]
fn mutations_of_valid_files_give_a_mesh_or_an_error() {
    let limits = small_limits();
    let mut rng = Rng(0x6b6f_6562_6531_3138);
    let (mut accepted, mut refused, mut most) = (0usize, 0usize, 0usize);
    for (reader, name, seed) in seeds() {
        // The seed itself reads.
        let (result, _) = read(reader, &seed, &limits);
        assert!(result.is_ok(), "{name}: {result:?}");
        for _ in 0..1000 {
            let input = mutate(&mut rng, &seed);
            let (result, peak) = read(reader, &input, &limits);
            assert!(
                peak < READ_MEMORY_BOUND,
                "{name}: a read of {} bytes held {peak} bytes",
                input.len()
            );
            most = most.max(peak);
            match result {
                Ok(()) => accepted += 1,
                Err(e) => {
                    // Every refusal says where or why in one line.
                    let message = e.to_string();
                    assert!(!message.is_empty() && !message.contains('\n'), "{message}");
                    refused += 1;
                }
            }
        }
    }
    println!("accepted {accepted}, refused {refused}, most memory {most} bytes");
    // The mutations reach both outcomes.
    assert!(accepted > 1000 && refused > 1000, "{accepted} {refused}");
}

#[test]
fn arbitrary_bytes_give_a_mesh_or_an_error() {
    let limits = small_limits();
    let mut rng = Rng(18);
    let readers = [
        Reader::Mesh(MeshFormat::Obj),
        Reader::Mesh(MeshFormat::Off),
        Reader::Mesh(MeshFormat::Ply),
        Reader::Mesh(MeshFormat::Stl),
        Reader::Mesh(MeshFormat::Gifti),
        Reader::Mesh(MeshFormat::FreeSurfer),
        Reader::Overlay(OverlayFormat::FreeSurferCurv),
        Reader::Overlay(OverlayFormat::Gifti),
        Reader::Overlay(OverlayFormat::Text),
    ];
    // Each reader's own start, so that the bytes get past the first check.
    let starts: [&[u8]; 9] = [
        b"v ",
        b"OFF\n",
        b"ply\nformat binary_little_endian 1.0\nelement vertex 3\n",
        b"solid ",
        b"<GIFTI><DataArray Intent=\"NIFTI_INTENT_POINTSET\" Dimensionality=\"2\" Dim0=\"3\" Dim1=\"3\" Encoding=\"GZipBase64Binary\"><Data>",
        b"\xff\xff\xfe\n\n",
        b"\xff\xff\xff",
        b"<GIFTI><DataArray Intent=\"NIFTI_INTENT_SHAPE\"",
        b"1\n",
    ];
    for (reader, start) in readers.iter().zip(starts) {
        for k in 0..300 {
            let len = rng.below(512);
            let mut input: Vec<u8> = if k % 2 == 0 {
                start.to_vec()
            } else {
                Vec::new()
            };
            // Half printable text, half any byte.
            input.extend((0..len).map(|_| {
                let b = rng.next() as u8;
                if k % 4 < 2 {
                    b" 0123456789.-e\nvf/"[b as usize % 18]
                } else {
                    b
                }
            }));
            let (_, peak) = read(*reader, &input, &limits);
            assert!(peak < READ_MEMORY_BOUND, "{reader:?}: held {peak} bytes");
        }
    }
}

/// Headers that declare 10^12 vertices (or the most their integer type holds) stop at once with
/// the default limits, naming the limit, and hold almost nothing.
#[test]
fn headers_that_declare_huge_counts_stop_at_the_limit() {
    let limits = ReadLimits::default();
    let mut freesurfer = b"\xff\xff\xfecreated\n\n".to_vec();
    freesurfer.extend_from_slice(&i32::MAX.to_be_bytes());
    freesurfer.extend_from_slice(&1i32.to_be_bytes());
    let mut curv = b"\xff\xff\xff".to_vec();
    curv.extend_from_slice(&i32::MAX.to_be_bytes());
    curv.extend_from_slice(&[0, 0, 0, 1, 0, 0, 0, 1]);
    let mut stl = vec![b' '; 80];
    stl.extend_from_slice(&u32::MAX.to_le_bytes());
    stl.extend_from_slice(&[0u8; 50]);
    let cases: Vec<(Reader, Vec<u8>, &str)> = vec![
        (
            Reader::Mesh(MeshFormat::Off),
            b"OFF\n1000000000000 1 0\n0 0 0\n".to_vec(),
            "max_vertices",
        ),
        (
            Reader::Mesh(MeshFormat::Off),
            b"OFF\n3 1000000000000 0\n0 0 0\n".to_vec(),
            "max_faces",
        ),
        (
            Reader::Mesh(MeshFormat::Ply),
            b"ply\nformat binary_little_endian 1.0\nelement vertex 1000000000000\nproperty float x\n\
              property float y\nproperty float z\nelement face 1\n\
              property list uchar int vertex_indices\nend_header\n"
                .to_vec(),
            "max_vertices",
        ),
        (Reader::Mesh(MeshFormat::FreeSurfer), freesurfer, "max_vertices"),
        (Reader::Mesh(MeshFormat::Stl), stl, "max_faces"),
        (
            Reader::Mesh(MeshFormat::Gifti),
            b"<GIFTI><DataArray Intent=\"NIFTI_INTENT_POINTSET\" DataType=\"NIFTI_TYPE_FLOAT32\" \
              Dimensionality=\"2\" Dim0=\"1000000000000\" Dim1=\"3\" Encoding=\"GZipBase64Binary\">\
              <Data>eJwDAAAAAAE=</Data></DataArray></GIFTI>"
                .to_vec(),
            "max_vertices",
        ),
        (Reader::Overlay(OverlayFormat::FreeSurferCurv), curv, "max_vertices"),
    ];
    for (reader, bytes, field) in cases {
        let (result, peak) = read(reader, &bytes, &limits);
        let message = result
            .expect_err("a huge count must be refused")
            .to_string();
        assert!(message.contains(field), "{reader:?}: {message}");
        assert!(peak < 1 << 20, "{reader:?}: held {peak} bytes");
    }
    // Below the limit, the same OFF header is refused for its missing data, as before.
    let raised = ReadLimits {
        max_vertices: usize::MAX,
        ..limits
    };
    let (result, peak) = read(
        Reader::Mesh(MeshFormat::Off),
        b"OFF\n1000000000000 1 0\n0 0 0\n",
        &raised,
    );
    let message = result.unwrap_err().to_string();
    assert!(
        message.contains("promises 1000000000000 vertices"),
        "{message}"
    );
    assert!(peak < 1 << 20, "held {peak} bytes");
}

/// A `.gz` of 64 MiB of text that compresses to a few hundred kilobytes, and a GIfTI array that
/// declares 48 MB of float32 data: both stop at a limit of 8 MiB, holding little more, and read
/// once the limit is raised (the GIfTI then fails for its missing data, as it should).
#[test]
fn content_that_inflates_past_the_limit_stops_there() {
    let limits = ReadLimits {
        max_bytes: 8 << 20,
        ..ReadLimits::default()
    };
    let mut enc = flate2::write::GzEncoder::new(Vec::new(), flate2::Compression::fast());
    enc.write_all(b"OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n")
        .unwrap();
    let comment = vec![b'#'; 1 << 20];
    for _ in 0..64 {
        enc.write_all(&comment).unwrap();
    }
    let bomb = enc.finish().unwrap();
    assert!(bomb.len() < 1 << 20, "{}", bomb.len());
    let (result, peak) = read(Reader::Mesh(MeshFormat::Off), &bomb, &limits);
    let message = result.unwrap_err().to_string();
    assert!(
        message.contains("max_bytes") && message.contains("decompressed"),
        "{message}"
    );
    assert!(peak < 20 << 20, "held {peak} bytes");
    // The default limit (4 GiB) reads it: a triangle followed by a long comment.
    let loaded = read_mesh_from_bytes(&bomb, MeshFormat::Off).unwrap();
    assert_eq!(loaded.mesh.face_count(), 1);

    let gifti =
        b"<GIFTI><DataArray Intent=\"NIFTI_INTENT_POINTSET\" DataType=\"NIFTI_TYPE_FLOAT32\" \
        Dimensionality=\"2\" Dim0=\"4000000\" Dim1=\"3\" Encoding=\"GZipBase64Binary\">\
        <Data>eJwDAAAAAAE=</Data></DataArray></GIFTI>";
    let (result, peak) = read(Reader::Mesh(MeshFormat::Gifti), gifti, &limits);
    let message = result.unwrap_err().to_string();
    assert!(message.contains("max_bytes"), "{message}");
    assert!(peak < 1 << 20, "held {peak} bytes");
    let (result, _) = read(
        Reader::Mesh(MeshFormat::Gifti),
        gifti,
        &ReadLimits::default(),
    );
    let message = result.unwrap_err().to_string();
    assert!(message.contains("need 48000000 bytes"), "{message}");
}

/// A file on disk larger than the limit is refused before it is read, naming the limit.
#[test]
fn a_file_larger_than_the_limit_is_not_read() {
    let dir = std::path::Path::new(env!("CARGO_TARGET_TMPDIR")).join("io_fuzz_large");
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join("large.off");
    let mut text = b"OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n".to_vec();
    text.resize(3 << 20, b'\n');
    std::fs::write(&path, &text).unwrap();
    let limits = ReadLimits {
        max_bytes: 1 << 20,
        ..ReadLimits::default()
    };
    reset_peak();
    let base = LIVE.with(|l| l.get());
    let message = read_mesh_with_limits(&path, &limits)
        .unwrap_err()
        .to_string();
    assert!(
        peak_since(base) < 1 << 16,
        "held {} bytes",
        peak_since(base)
    );
    assert!(
        message.contains("large.off") && message.contains("max_bytes"),
        "{message}"
    );
    let raised = ReadLimits {
        max_bytes: 4 << 20,
        ..limits
    };
    assert_eq!(
        read_mesh_with_limits(&path, &raised)
            .unwrap()
            .mesh
            .face_count(),
        1
    );
}
