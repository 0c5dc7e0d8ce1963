//! Stanford PLY: `ascii`, `binary_little_endian` and `binary_big_endian`.
//!
//! Vertex `x`, `y`, `z` of any scalar type, optional per-vertex `u`/`v` (or `s`/`t`,
//! `texture_u`/`texture_v`); faces from the list property `vertex_indices` (or `vertex_index`) of any
//! integer types, fan-triangulated. Every other element and property, lists included, is skipped.
//! Binary data is read straight from the byte buffer, one row at a time, without per-row allocation.

use super::{capped_capacity, fan, push_f64s, Location, ParseError, RawMesh, ReadLimits};
use crate::trimesh::TriMesh;
use std::io::Write;

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Scalar {
    I8,
    U8,
    I16,
    U16,
    I32,
    U32,
    F32,
    F64,
}

impl Scalar {
    fn parse(name: &str) -> Option<Self> {
        Some(match name {
            "char" | "int8" => Scalar::I8,
            "uchar" | "uint8" => Scalar::U8,
            "short" | "int16" => Scalar::I16,
            "ushort" | "uint16" => Scalar::U16,
            "int" | "int32" => Scalar::I32,
            "uint" | "uint32" => Scalar::U32,
            "float" | "float32" => Scalar::F32,
            "double" | "float64" => Scalar::F64,
            _ => return None,
        })
    }

    fn size(self) -> usize {
        match self {
            Scalar::I8 | Scalar::U8 => 1,
            Scalar::I16 | Scalar::U16 => 2,
            Scalar::I32 | Scalar::U32 | Scalar::F32 => 4,
            Scalar::F64 => 8,
        }
    }

    fn is_integer(self) -> bool {
        !matches!(self, Scalar::F32 | Scalar::F64)
    }

    /// The value of `b` (at least `size()` bytes, in byte order `O`) as f64.
    #[inline]
    fn read_f64<O: ByteOrder>(self, b: &[u8]) -> f64 {
        match self {
            Scalar::I8 => b[0] as i8 as f64,
            Scalar::U8 => b[0] as f64,
            Scalar::I16 => O::u16(bytes(b)) as i16 as f64,
            Scalar::U16 => O::u16(bytes(b)) as f64,
            Scalar::I32 => O::u32(bytes(b)) as i32 as f64,
            Scalar::U32 => O::u32(bytes(b)) as f64,
            Scalar::F32 => f32::from_bits(O::u32(bytes(b))) as f64,
            Scalar::F64 => f64::from_bits(O::u64(bytes(b))),
        }
    }

    /// The value of `b` (at least `size()` bytes, in byte order `O`) as an integer; floating-point
    /// values are truncated.
    #[inline]
    fn read_i64<O: ByteOrder>(self, b: &[u8]) -> i64 {
        match self {
            Scalar::I8 => b[0] as i8 as i64,
            Scalar::U8 => b[0] as i64,
            Scalar::I16 => O::u16(bytes(b)) as i16 as i64,
            Scalar::U16 => O::u16(bytes(b)) as i64,
            Scalar::I32 => O::u32(bytes(b)) as i32 as i64,
            Scalar::U32 => O::u32(bytes(b)) as i64,
            Scalar::F32 | Scalar::F64 => self.read_f64::<O>(b) as i64,
        }
    }
}

/// The first `N` bytes of `b`, which the caller has taken with at least that length.
#[inline]
fn bytes<const N: usize>(b: &[u8]) -> [u8; N] {
    let mut a = [0u8; N];
    a.copy_from_slice(&b[..N]);
    a
}

/// The byte order of binary PLY data: the one place where little- and big-endian files differ.
trait ByteOrder {
    fn u16(b: [u8; 2]) -> u16;
    fn u32(b: [u8; 4]) -> u32;
    fn u64(b: [u8; 8]) -> u64;
}

/// `binary_little_endian`.
struct LittleEndian;

/// `binary_big_endian`.
struct BigEndian;

impl ByteOrder for LittleEndian {
    #[inline]
    fn u16(b: [u8; 2]) -> u16 {
        u16::from_le_bytes(b)
    }
    #[inline]
    fn u32(b: [u8; 4]) -> u32 {
        u32::from_le_bytes(b)
    }
    #[inline]
    fn u64(b: [u8; 8]) -> u64 {
        u64::from_le_bytes(b)
    }
}

impl ByteOrder for BigEndian {
    #[inline]
    fn u16(b: [u8; 2]) -> u16 {
        u16::from_be_bytes(b)
    }
    #[inline]
    fn u32(b: [u8; 4]) -> u32 {
        u32::from_be_bytes(b)
    }
    #[inline]
    fn u64(b: [u8; 8]) -> u64 {
        u64::from_be_bytes(b)
    }
}

#[derive(Clone, Debug)]
enum Kind {
    Scalar(Scalar),
    List { count: Scalar, item: Scalar },
}

#[derive(Clone, Debug)]
struct Property {
    name: String,
    kind: Kind,
}

#[derive(Clone, Debug)]
struct Element {
    name: String,
    count: usize,
    properties: Vec<Property>,
    header_line: usize,
}

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Encoding {
    Ascii,
    Little,
    Big,
}

struct Header {
    encoding: Encoding,
    elements: Vec<Element>,
    /// Byte offset where the data starts.
    data_start: usize,
    /// 1-based line number of the first data line (ASCII).
    data_line: usize,
}

/// What the vertex rows hold: property slots of x, y, z and optionally u, v.
struct VertexLayout {
    xyz: [usize; 3],
    uv: Option<[usize; 2]>,
}

pub(crate) fn read(content: &[u8], limits: &ReadLimits) -> Result<RawMesh, ParseError> {
    let header = read_header(content)?;
    for e in &header.elements {
        let at = Location::Line(e.header_line);
        match e.name.as_str() {
            "vertex" => limits.check_vertices(e.count, at)?,
            "face" => limits.check_faces(e.count, at)?,
            _ => {}
        }
    }
    let vertex_count = header
        .elements
        .iter()
        .find(|e| e.name == "vertex")
        .map(|e| e.count)
        .unwrap_or(0);
    let mut state = State {
        vertex_count,
        positions: Vec::new(),
        uv: None,
        triangles: Vec::new(),
        face_lines: (header.encoding == Encoding::Ascii).then(Vec::new),
        polygons_triangulated: 0,
        source_faces: 0,
    };
    match header.encoding {
        Encoding::Ascii => read_ascii(content, &header, &mut state)?,
        Encoding::Little => read_binary::<LittleEndian>(content, &header, &mut state)?,
        Encoding::Big => read_binary::<BigEndian>(content, &header, &mut state)?,
    }
    Ok(RawMesh {
        positions: state.positions,
        triangles: state.triangles,
        polygons_triangulated: state.polygons_triangulated,
        source_faces: Some(state.source_faces),
        welded_vertices: 0,
        face_lines: state.face_lines,
        uv: state.uv,
    })
}

struct State {
    vertex_count: usize,
    positions: Vec<[f64; 3]>,
    uv: Option<Vec<[f64; 2]>>,
    triangles: Vec<[u32; 3]>,
    face_lines: Option<Vec<u32>>,
    polygons_triangulated: usize,
    /// Faces read so far (polygons of any size).
    source_faces: usize,
}

fn read_header(content: &[u8]) -> Result<Header, ParseError> {
    if content.is_empty() {
        return Err(ParseError::file(
            "the file is empty: expected the PLY header",
        ));
    }
    let first = content.split(|&b| b == b'\n').next().unwrap_or(&[]);
    if first.trim_ascii() != b"ply" {
        return Err(ParseError::line(
            1,
            format!(
                "expected the magic line `ply`, found {:?}",
                truncate(&String::from_utf8_lossy(first))
            ),
        ));
    }
    let mut pos = 0;
    let mut line_no = 0;
    let mut encoding = None;
    let mut elements: Vec<Element> = Vec::new();
    loop {
        let rest = content.get(pos..).unwrap_or(&[]);
        let Some(nl) = rest.iter().position(|&b| b == b'\n') else {
            return Err(ParseError::line(
                line_no + 1,
                "the header ends without an `end_header` line",
            ));
        };
        line_no += 1;
        let raw = &rest[..nl];
        pos += nl + 1;
        let text = std::str::from_utf8(raw)
            .map_err(|_| ParseError::line(line_no, "the header line is not text"))?
            .trim();
        let mut words = text.split_ascii_whitespace();
        let keyword = words.next().unwrap_or("");
        if line_no == 1 {
            continue;
        }
        match keyword {
            "format" => {
                let kind = words.next().unwrap_or("");
                encoding = Some(match kind {
                    "ascii" => Encoding::Ascii,
                    "binary_little_endian" => Encoding::Little,
                    "binary_big_endian" => Encoding::Big,
                    _ => {
                        return Err(ParseError::line(
                            line_no,
                            format!(
                                "expected the format ascii, binary_little_endian or \
                                 binary_big_endian, found {kind:?}"
                            ),
                        ))
                    }
                });
            }
            "element" => {
                let name = words.next().unwrap_or("").to_string();
                let count_text = words.next().unwrap_or("");
                let count = count_text.parse::<usize>().map_err(|_| {
                    ParseError::line(
                        line_no,
                        format!("element {name:?}: expected a count, found {count_text:?}"),
                    )
                })?;
                elements.push(Element {
                    name,
                    count,
                    properties: Vec::new(),
                    header_line: line_no,
                });
            }
            "property" => {
                let element = elements
                    .last_mut()
                    .ok_or_else(|| ParseError::line(line_no, "a property before any element"))?;
                let t = words.next().unwrap_or("");
                let bad_type =
                    |t: &str| ParseError::line(line_no, format!("unknown property type {t:?}"));
                let kind = if t == "list" {
                    let c = words.next().unwrap_or("");
                    let i = words.next().unwrap_or("");
                    let count = Scalar::parse(c).ok_or_else(|| bad_type(c))?;
                    let item = Scalar::parse(i).ok_or_else(|| bad_type(i))?;
                    if !count.is_integer() {
                        return Err(ParseError::line(
                            line_no,
                            format!("a list count must have an integer type, found {c:?}"),
                        ));
                    }
                    Kind::List { count, item }
                } else {
                    Kind::Scalar(Scalar::parse(t).ok_or_else(|| bad_type(t))?)
                };
                let name = words.next().unwrap_or("").to_string();
                element.properties.push(Property { name, kind });
            }
            "end_header" => break,
            "comment" | "obj_info" | "" => {}
            other => {
                return Err(ParseError::line(
                    line_no,
                    format!("unexpected header keyword {:?}", truncate(other)),
                ))
            }
        }
    }
    let encoding = encoding.ok_or_else(|| ParseError::file("the header has no `format` line"))?;
    Ok(Header {
        encoding,
        elements,
        data_start: pos,
        data_line: line_no + 1,
    })
}

fn truncate(s: &str) -> String {
    s.chars().take(40).collect()
}

fn vertex_layout(element: &Element) -> Result<VertexLayout, ParseError> {
    let find = |name: &str| element.properties.iter().position(|p| p.name == name);
    let mut xyz = [0; 3];
    for (slot, name) in xyz.iter_mut().zip(["x", "y", "z"]) {
        let i = find(name).ok_or_else(|| {
            ParseError::line(
                element.header_line,
                format!("the vertex element has no property {name:?}"),
            )
        })?;
        if !matches!(element.properties[i].kind, Kind::Scalar(_)) {
            return Err(ParseError::line(
                element.header_line,
                format!("vertex property {name:?} is a list, expected a number"),
            ));
        }
        *slot = i;
    }
    let uv = [("u", "v"), ("s", "t"), ("texture_u", "texture_v")]
        .iter()
        .find_map(|(a, b)| Some([find(a)?, find(b)?]))
        .filter(|[a, b]| {
            matches!(element.properties[*a].kind, Kind::Scalar(_))
                && matches!(element.properties[*b].kind, Kind::Scalar(_))
        });
    Ok(VertexLayout { xyz, uv })
}

fn face_list(element: &Element) -> Result<usize, ParseError> {
    element
        .properties
        .iter()
        .position(|p| {
            (p.name == "vertex_indices" || p.name == "vertex_index")
                && matches!(p.kind, Kind::List { .. })
        })
        .ok_or_else(|| {
            ParseError::line(
                element.header_line,
                "the face element has no list property `vertex_indices` or `vertex_index`",
            )
        })
}

/// Reads the data of a binary file in byte order `O` into `state`.
fn read_binary<O: ByteOrder>(
    content: &[u8],
    header: &Header,
    state: &mut State,
) -> Result<(), ParseError> {
    let mut pos = header.data_start;
    let mut poly: Vec<u32> = Vec::new();
    for element in &header.elements {
        let fixed: Option<usize> = element
            .properties
            .iter()
            .map(|p| match p.kind {
                Kind::Scalar(s) => Some(s.size()),
                Kind::List { .. } => None,
            })
            .sum();
        let is_vertex = element.name == "vertex";
        let is_face = element.name == "face";
        if let Some(stride) = fixed {
            let needed = stride.checked_mul(element.count);
            let available = content.len().saturating_sub(pos);
            if needed.is_none_or(|n| n > available) {
                return Err(ParseError::byte(
                    pos,
                    format!(
                        "element {:?}: expected {} rows of {stride} bytes, but only {available} \
                         bytes remain",
                        element.name, element.count
                    ),
                ));
            }
        }
        if is_vertex {
            let layout = vertex_layout(element)?;
            let cap = capped_capacity(element.count, fixed.unwrap_or(1).max(1), content.len());
            state.positions.reserve(cap);
            let mut uv = layout.uv.map(|_| Vec::with_capacity(cap));
            let mut values = vec![0.0f64; element.properties.len()];
            for i in 0..element.count {
                for (k, p) in element.properties.iter().enumerate() {
                    match p.kind {
                        Kind::Scalar(s) => {
                            let b = take(content, &mut pos, s.size(), element, i)?;
                            values[k] = s.read_f64::<O>(b);
                        }
                        Kind::List { count, item } => {
                            skip_list::<O>(content, &mut pos, count, item, element, i)?;
                        }
                    }
                }
                let [x, y, z] = layout.xyz;
                state.positions.push([values[x], values[y], values[z]]);
                if let (Some(uv), Some([u, v])) = (uv.as_mut(), layout.uv) {
                    uv.push([values[u], values[v]]);
                }
            }
            state.uv = uv;
        } else if is_face {
            let list = face_list(element)?;
            let cap = capped_capacity(element.count, 4, content.len());
            state.triangles.reserve(cap);
            for i in 0..element.count {
                for (k, p) in element.properties.iter().enumerate() {
                    match p.kind {
                        Kind::Scalar(s) => {
                            take(content, &mut pos, s.size(), element, i)?;
                        }
                        Kind::List { count, item } if k == list => {
                            let row_start = pos;
                            let b = take(content, &mut pos, count.size(), element, i)?;
                            let n = count.read_i64::<O>(b);
                            if !item.is_integer() {
                                return Err(ParseError::byte(
                                    row_start,
                                    "face vertex indices must have an integer type",
                                ));
                            }
                            if n < 3 {
                                return Err(ParseError::byte(
                                    row_start,
                                    format!("face {i}: a face needs at least 3 corners, found {n}"),
                                ));
                            }
                            let len = (n as usize).saturating_mul(item.size());
                            let items = take(content, &mut pos, len, element, i)?;
                            poly.clear();
                            for c in items.chunks_exact(item.size()) {
                                let v = item.read_i64::<O>(c);
                                if v < 0 || v as usize >= state.vertex_count {
                                    return Err(ParseError::byte(
                                        row_start,
                                        format!(
                                            "face {i} refers to vertex {v}, but the file has {} \
                                             vertices",
                                            state.vertex_count
                                        ),
                                    ));
                                }
                                poly.push(v as u32);
                            }
                            fan(&poly, &mut state.triangles);
                            state.source_faces += 1;
                            if n > 3 {
                                state.polygons_triangulated += 1;
                            }
                        }
                        Kind::List { count, item } => {
                            skip_list::<O>(content, &mut pos, count, item, element, i)?;
                        }
                    }
                }
            }
        } else if let Some(stride) = fixed {
            pos += stride * element.count;
        } else {
            for i in 0..element.count {
                for p in &element.properties {
                    match p.kind {
                        Kind::Scalar(s) => {
                            take(content, &mut pos, s.size(), element, i)?;
                        }
                        Kind::List { count, item } => {
                            skip_list::<O>(content, &mut pos, count, item, element, i)?;
                        }
                    }
                }
            }
        }
    }
    Ok(())
}

#[inline]
fn take<'a>(
    content: &'a [u8],
    pos: &mut usize,
    n: usize,
    element: &Element,
    row: usize,
) -> Result<&'a [u8], ParseError> {
    let end = pos.checked_add(n).filter(|&e| e <= content.len());
    match end {
        Some(end) => {
            let s = &content[*pos..end];
            *pos = end;
            Ok(s)
        }
        None => Err(ParseError::byte(
            *pos,
            format!(
                "{} {row} of {}: expected {n} more bytes, but the file ends",
                element.name, element.count
            ),
        )),
    }
}

fn skip_list<O: ByteOrder>(
    content: &[u8],
    pos: &mut usize,
    count: Scalar,
    item: Scalar,
    element: &Element,
    row: usize,
) -> Result<(), ParseError> {
    let start = *pos;
    let b = take(content, pos, count.size(), element, row)?;
    let n = count.read_i64::<O>(b);
    if n < 0 {
        return Err(ParseError::byte(
            start,
            format!("{} {row}: negative list length {n}", element.name),
        ));
    }
    take(
        content,
        pos,
        (n as usize).saturating_mul(item.size()),
        element,
        row,
    )?;
    Ok(())
}

fn read_ascii(content: &[u8], header: &Header, state: &mut State) -> Result<(), ParseError> {
    let data = content.get(header.data_start..).unwrap_or(&[]);
    let mut lines = data
        .split(|&b| b == b'\n')
        .enumerate()
        .map(|(i, l)| (header.data_line + i, l))
        .filter(|(_, l)| !l.iter().all(|b| b.is_ascii_whitespace()));
    let mut poly: Vec<u32> = Vec::new();
    let mut values: Vec<f64> = Vec::new();
    for element in &header.elements {
        let is_vertex = element.name == "vertex";
        let is_face = element.name == "face";
        let layout = if is_vertex {
            Some(vertex_layout(element)?)
        } else {
            None
        };
        let list = if is_face {
            Some(face_list(element)?)
        } else {
            None
        };
        let cap = capped_capacity(element.count, 2, data.len());
        if is_vertex {
            state.positions.reserve(cap);
            if layout.as_ref().is_some_and(|l| l.uv.is_some()) {
                state.uv = Some(Vec::with_capacity(cap));
            }
        }
        for i in 0..element.count {
            let Some((line, raw)) = lines.next() else {
                return Err(ParseError::file(format!(
                    "the header promises {} {} rows, but the data ends after {i}",
                    element.count, element.name
                )));
            };
            let text = std::str::from_utf8(raw)
                .map_err(|_| ParseError::line(line, "the line is not text"))?;
            let mut words = text.split_ascii_whitespace();
            let mut next_number = |what: &str| -> Result<f64, ParseError> {
                let w = words.next().ok_or_else(|| {
                    ParseError::line(
                        line,
                        format!("{} {i}: expected {what}, the line ends", element.name),
                    )
                })?;
                w.parse::<f64>().map_err(|_| {
                    ParseError::line(
                        line,
                        format!(
                            "{} {i}: expected {what}, found {:?}",
                            element.name,
                            truncate(w)
                        ),
                    )
                })
            };
            values.clear();
            for (k, p) in element.properties.iter().enumerate() {
                match p.kind {
                    Kind::Scalar(_) => values.push(next_number(&format!("property {:?}", p.name))?),
                    Kind::List { .. } => {
                        let n = next_number("a list length")?;
                        if !(0.0..=u32::MAX as f64).contains(&n) || n.fract() != 0.0 {
                            return Err(ParseError::line(
                                line,
                                format!("{} {i}: {n} is not a list length", element.name),
                            ));
                        }
                        let n = n as usize;
                        if Some(k) == list {
                            if n < 3 {
                                return Err(ParseError::line(
                                    line,
                                    format!("face {i}: a face needs at least 3 corners, found {n}"),
                                ));
                            }
                            poly.clear();
                            for _ in 0..n {
                                let v = next_number("a vertex index")?;
                                if v.fract() != 0.0 || v < 0.0 || v >= state.vertex_count as f64 {
                                    return Err(ParseError::line(
                                        line,
                                        format!(
                                            "face {i} refers to vertex {v}, but the file has {} \
                                             vertices",
                                            state.vertex_count
                                        ),
                                    ));
                                }
                                poly.push(v as u32);
                            }
                            let added = fan(&poly, &mut state.triangles);
                            state.source_faces += 1;
                            if let Some(fl) = state.face_lines.as_mut() {
                                fl.extend(std::iter::repeat_n(line as u32, added));
                            }
                            if n > 3 {
                                state.polygons_triangulated += 1;
                            }
                        } else {
                            for _ in 0..n {
                                next_number("a list item")?;
                            }
                        }
                        values.push(0.0);
                    }
                }
            }
            if let Some(layout) = &layout {
                let [x, y, z] = layout.xyz;
                state.positions.push([values[x], values[y], values[z]]);
                if let (Some(uv), Some([u, v])) = (state.uv.as_mut(), layout.uv) {
                    uv.push([values[u], values[v]]);
                }
            }
        }
    }
    Ok(())
}

pub(crate) fn write(mesh: &TriMesh, uv: Option<&[[f64; 2]]>, ascii: bool) -> Vec<u8> {
    let mut out = Vec::with_capacity(mesh.vertex_count() * 32 + mesh.face_count() * 13 + 256);
    let format = if ascii {
        "ascii"
    } else {
        "binary_little_endian"
    };
    let _ = write!(
        out,
        "ply\nformat {format} 1.0\ncomment written by koebe\nelement vertex {}\n\
         property double x\nproperty double y\nproperty double z\n",
        mesh.vertex_count()
    );
    if uv.is_some() {
        // Full double precision: float32 texture coordinates collapse small parameter-domain
        // triangles of large maps into flipped or degenerate ones.
        out.extend_from_slice(b"property double u\nproperty double v\n");
    }
    let _ = write!(
        out,
        "element face {}\nproperty list uchar int vertex_indices\nend_header\n",
        mesh.face_count()
    );
    for (i, p) in mesh.positions().iter().enumerate() {
        let t = uv.and_then(|uv| uv.get(i));
        if ascii {
            push_f64s(&mut out, p);
            if let Some(t) = t {
                out.push(b' ');
                push_f64s(&mut out, t);
            }
            out.push(b'\n');
        } else {
            for c in p {
                out.extend_from_slice(&c.to_le_bytes());
            }
            if let Some(t) = t {
                out.extend_from_slice(&t[0].to_le_bytes());
                out.extend_from_slice(&t[1].to_le_bytes());
            }
        }
    }
    for t in mesh.triangles() {
        if ascii {
            let _ = writeln!(out, "3 {} {} {}", t[0], t[1], t[2]);
        } else {
            out.push(3);
            for v in t {
                out.extend_from_slice(&(*v as i32).to_le_bytes());
            }
        }
    }
    out
}
