//! GIfTI (XML) surfaces and per-vertex data arrays.
//!
//! A surface is the DataArray with Intent `NIFTI_INTENT_POINTSET` (#V by 3) and the one with
//! `NIFTI_INTENT_TRIANGLE` (#F by 3). Encodings `ASCII`, `Base64Binary` and `GZipBase64Binary`
//! (a zlib stream, base64-encoded); `Endian` `LittleEndian`/`BigEndian`; DataType
//! `NIFTI_TYPE_FLOAT32`, `FLOAT64`, `INT32`, `UINT8`; `ArrayIndexingOrder` `RowMajorOrder` or
//! `ColumnMajorOrder`. An overlay is the first array that is neither a point set nor a triangle list.

use super::GiftiEncoding;
use super::{capped_capacity, Location, ParseError, RawMesh, ReadLimits};
use crate::trimesh::TriMesh;
use base64::Engine;
use quick_xml::events::Event;
use std::io::{Read, Write};

const POINTSET: &str = "NIFTI_INTENT_POINTSET";
const TRIANGLE: &str = "NIFTI_INTENT_TRIANGLE";

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum DataType {
    F32,
    F64,
    I32,
    U8,
}

impl DataType {
    fn size(self) -> usize {
        match self {
            DataType::F32 | DataType::I32 => 4,
            DataType::F64 => 8,
            DataType::U8 => 1,
        }
    }
}

/// One decoded DataArray: its intent, dimensions and values in row-major order.
struct DataArray {
    intent: String,
    dims: Vec<usize>,
    values: Vec<f64>,
    /// Byte offset of the `<DataArray>` tag, for messages.
    offset: usize,
}

pub(crate) fn read_surface(content: &[u8], limits: &ReadLimits) -> Result<RawMesh, ParseError> {
    let arrays = read_arrays(content, limits)?;
    let points = arrays
        .iter()
        .find(|a| a.intent == POINTSET)
        .ok_or_else(|| {
            ParseError::file(format!(
                "no DataArray with Intent {POINTSET} (vertex coordinates)"
            ))
        })?;
    let triangles = arrays
        .iter()
        .find(|a| a.intent == TRIANGLE)
        .ok_or_else(|| {
            ParseError::file(format!("no DataArray with Intent {TRIANGLE} (triangles)"))
        })?;
    for (a, what) in [(points, "point set"), (triangles, "triangle list")] {
        if a.dims.len() != 2 || a.dims[1] != 3 {
            return Err(ParseError::byte(
                a.offset,
                format!("the {what} must have dimensions N x 3, found {:?}", a.dims),
            ));
        }
    }
    let positions: Vec<[f64; 3]> = points
        .values
        .chunks_exact(3)
        .map(|p| [p[0], p[1], p[2]])
        .collect();
    let n = positions.len();
    let mut tris = Vec::with_capacity(triangles.values.len() / 3);
    for (f, t) in triangles.values.chunks_exact(3).enumerate() {
        let mut tri = [0u32; 3];
        for (slot, &v) in tri.iter_mut().zip(t) {
            if !(v >= 0.0 && v < n as f64) {
                return Err(ParseError::byte(
                    triangles.offset,
                    format!(
                        "triangle {f} refers to vertex {v}, but the point set has {n} vertices"
                    ),
                ));
            }
            *slot = v as u32;
        }
        tris.push(tri);
    }
    Ok(RawMesh {
        positions,
        triangles: tris,
        face_lines: None,
        ..Default::default()
    })
}

pub(crate) fn read_overlay(content: &[u8], limits: &ReadLimits) -> Result<Vec<f64>, ParseError> {
    let arrays = read_arrays(content, limits)?;
    let a = arrays
        .into_iter()
        .find(|a| a.intent != POINTSET && a.intent != TRIANGLE)
        .ok_or_else(|| {
            ParseError::file("no per-vertex DataArray (only point sets and triangle lists)")
        })?;
    if a.dims.iter().skip(1).any(|&d| d != 1) {
        return Err(ParseError::byte(
            a.offset,
            format!(
                "a per-vertex array must have one value per vertex, found dimensions {:?}",
                a.dims
            ),
        ));
    }
    Ok(a.values)
}

#[derive(Default)]
struct Attributes {
    intent: String,
    data_type: Option<DataType>,
    row_major: bool,
    dims: Vec<usize>,
    encoding: String,
    big_endian: bool,
    external: bool,
}

fn read_arrays(content: &[u8], limits: &ReadLimits) -> Result<Vec<DataArray>, ParseError> {
    if content.iter().all(|b| b.is_ascii_whitespace()) {
        return Err(ParseError::file("the file is empty: expected GIfTI XML"));
    }
    let mut reader = quick_xml::Reader::from_reader(content);
    let mut buf = Vec::new();
    let mut arrays = Vec::new();
    let mut current: Option<(Attributes, usize)> = None;
    let mut in_data = false;
    let mut data: Vec<u8> = Vec::new();
    let mut saw_root = false;
    loop {
        let offset = reader.buffer_position() as usize;
        let event = reader.read_event_into(&mut buf).map_err(|e| {
            ParseError::byte(
                reader.error_position() as usize,
                format!("malformed XML: {e}"),
            )
        })?;
        match event {
            Event::Start(e) | Event::Empty(e) if e.name().as_ref() == "GIFTI" => saw_root = true,
            Event::Start(e) if e.name().as_ref() == "DataArray" => {
                let attrs = parse_attributes(&e, offset)?;
                current = Some((attrs, offset));
            }
            Event::Empty(e) if e.name().as_ref() == "DataArray" => {
                return Err(ParseError::byte(offset, "a DataArray without data"));
            }
            Event::Start(e) if e.name().as_ref() == "Data" => {
                if current.is_none() {
                    return Err(ParseError::byte(offset, "<Data> outside a DataArray"));
                }
                in_data = true;
                data.clear();
            }
            Event::Empty(e) if e.name().as_ref() == "Data" => {
                if let Some((attrs, start)) = current.take() {
                    arrays.push(decode_array(attrs, &[], start, limits)?);
                }
            }
            Event::Text(t) if in_data => data.extend_from_slice(t.as_bytes()),
            Event::CData(t) if in_data => data.extend_from_slice(t.as_bytes()),
            Event::End(e) if e.name().as_ref() == "Data" => {
                in_data = false;
                if let Some((attrs, start)) = current.take() {
                    arrays.push(decode_array(attrs, &data, start, limits)?);
                }
            }
            Event::Eof => break,
            _ => {}
        }
        buf.clear();
    }
    if !saw_root {
        return Err(ParseError::file(
            "expected a <GIFTI> element: this is not a GIfTI file",
        ));
    }
    Ok(arrays)
}

fn parse_attributes(
    e: &quick_xml::events::BytesStart<'_>,
    offset: usize,
) -> Result<Attributes, ParseError> {
    let mut a = Attributes {
        row_major: true,
        ..Default::default()
    };
    let mut dimensionality: Option<usize> = None;
    let mut dims: Vec<(usize, usize)> = Vec::new();
    for attr in e.attributes() {
        let attr =
            attr.map_err(|err| ParseError::byte(offset, format!("malformed attribute: {err}")))?;
        let key = attr.key.as_ref().to_string();
        let value = attr
            .normalized_value(quick_xml::XmlVersion::Implicit1_0)
            .map_err(|err| ParseError::byte(offset, format!("attribute {key}: {err}")))?
            .trim()
            .to_string();
        match key.as_str() {
            "Intent" => a.intent = value,
            "DataType" => {
                a.data_type = Some(match value.as_str() {
                    "NIFTI_TYPE_FLOAT32" => DataType::F32,
                    "NIFTI_TYPE_FLOAT64" => DataType::F64,
                    "NIFTI_TYPE_INT32" => DataType::I32,
                    "NIFTI_TYPE_UINT8" => DataType::U8,
                    _ => {
                        return Err(ParseError::byte(
                            offset,
                            format!(
                        "DataType {value:?}: expected NIFTI_TYPE_FLOAT32, FLOAT64, INT32 or UINT8"
                    ),
                        ))
                    }
                })
            }
            "ArrayIndexingOrder" => {
                a.row_major = match value.as_str() {
                    "RowMajorOrder" => true,
                    "ColumnMajorOrder" => false,
                    _ => {
                        return Err(ParseError::byte(
                            offset,
                            format!(
                        "ArrayIndexingOrder {value:?}: expected RowMajorOrder or ColumnMajorOrder"
                    ),
                        ))
                    }
                }
            }
            "Dimensionality" => {
                dimensionality = Some(value.parse().map_err(|_| {
                    ParseError::byte(offset, format!("Dimensionality {value:?} is not a count"))
                })?)
            }
            "Encoding" => a.encoding = value,
            "Endian" => {
                a.big_endian = match value.as_str() {
                    "LittleEndian" => false,
                    "BigEndian" => true,
                    _ => {
                        return Err(ParseError::byte(
                            offset,
                            format!("Endian {value:?}: expected LittleEndian or BigEndian"),
                        ))
                    }
                }
            }
            "ExternalFileName" => a.external = !value.is_empty(),
            k if k.starts_with("Dim") => {
                if let Ok(i) = k[3..].parse::<usize>() {
                    let d = value.parse().map_err(|_| {
                        ParseError::byte(offset, format!("{k} {value:?} is not a count"))
                    })?;
                    dims.push((i, d));
                }
            }
            _ => {}
        }
    }
    dims.sort_unstable();
    let n = dimensionality.unwrap_or(dims.len());
    if n == 0 || n > 6 {
        return Err(ParseError::byte(
            offset,
            format!("Dimensionality {n}: expected 1 to 6"),
        ));
    }
    for i in 0..n {
        match dims.iter().find(|(k, _)| *k == i) {
            Some(&(_, d)) => a.dims.push(d),
            None => {
                return Err(ParseError::byte(
                    offset,
                    format!("the DataArray has no Dim{i}"),
                ))
            }
        }
    }
    if a.data_type.is_none() {
        return Err(ParseError::byte(offset, "the DataArray has no DataType"));
    }
    if a.external {
        return Err(ParseError::byte(
            offset,
            "the DataArray keeps its data in an external file, which is not supported",
        ));
    }
    Ok(a)
}

fn decode_array(
    attrs: Attributes,
    data: &[u8],
    offset: usize,
    limits: &ReadLimits,
) -> Result<DataArray, ParseError> {
    let data_type = attrs.data_type.unwrap_or(DataType::F32);
    let count = attrs
        .dims
        .iter()
        .try_fold(1usize, |acc, &d| acc.checked_mul(d))
        .ok_or_else(|| ParseError::byte(offset, format!("dimensions {:?} overflow", attrs.dims)))?;
    // A row of three values per vertex or face, or one value per vertex of an overlay.
    let most = limits.max_vertices.max(limits.max_faces).saturating_mul(3);
    if count > most {
        return Err(ParseError::byte(
            offset,
            format!(
                "dimensions {:?} hold {count} values, more than the {most} that the reading limits \
                 allow (raise ReadLimits::max_vertices or max_faces to read them)",
                attrs.dims
            ),
        ));
    }
    let at = Location::Byte(offset);
    limits.check_bytes(
        count.saturating_mul(data_type.size()) as u64,
        "the data array",
        at,
    )?;
    let values = match attrs.encoding.as_str() {
        "ASCII" => {
            let text = std::str::from_utf8(data)
                .map_err(|_| ParseError::byte(offset, "ASCII data is not text"))?;
            let mut values = Vec::with_capacity(capped_capacity(count, 2, data.len()));
            for w in text.split_ascii_whitespace() {
                let v: f64 = w.parse().map_err(|_| {
                    ParseError::byte(
                        offset,
                        format!(
                            "value {} of the ASCII data: {:?} is not a number",
                            values.len(),
                            w
                        ),
                    )
                })?;
                values.push(v);
            }
            values
        }
        "Base64Binary" | "GZipBase64Binary" => {
            let compact: Vec<u8> = data
                .iter()
                .copied()
                .filter(|b| !b.is_ascii_whitespace())
                .collect();
            let raw = base64::engine::general_purpose::STANDARD
                .decode(&compact)
                .map_err(|e| {
                    ParseError::byte(offset, format!("the data is not valid base64: {e}"))
                })?;
            let bytes = if attrs.encoding == "GZipBase64Binary" {
                let wanted = count.saturating_mul(data_type.size());
                // Deflate expands at most about 1032 times; inflate no more than the dimensions need.
                let mut out =
                    Vec::with_capacity(capped_capacity(wanted, 1, raw.len().saturating_mul(1032)));
                let limit = wanted as u64 + 1;
                // Accept a zlib stream (what the standard names) and, leniently, gzip.
                let result = if raw.starts_with(&[0x1f, 0x8b]) {
                    flate2::read::GzDecoder::new(&raw[..])
                        .take(limit)
                        .read_to_end(&mut out)
                } else {
                    flate2::read::ZlibDecoder::new(&raw[..])
                        .take(limit)
                        .read_to_end(&mut out)
                };
                result.map_err(|e| {
                    ParseError::byte(offset, format!("cannot inflate the data: {e}"))
                })?;
                out
            } else {
                raw
            };
            let expected = count.checked_mul(data_type.size());
            if expected != Some(bytes.len()) {
                return Err(ParseError::byte(
                    offset,
                    format!(
                        "dimensions {:?} of {} bytes need {} bytes, but the data holds {}",
                        attrs.dims,
                        data_type.size(),
                        expected.map_or("too many".to_string(), |e| e.to_string()),
                        bytes.len()
                    ),
                ));
            }
            decode_binary(&bytes, data_type, attrs.big_endian)
        }
        other => {
            return Err(ParseError::byte(
                offset,
                format!("Encoding {other:?}: expected ASCII, Base64Binary or GZipBase64Binary"),
            ))
        }
    };
    if values.len() != count {
        return Err(ParseError::byte(
            offset,
            format!(
                "dimensions {:?} need {count} values, found {}",
                attrs.dims,
                values.len()
            ),
        ));
    }
    let values = if attrs.row_major || attrs.dims.len() < 2 {
        values
    } else {
        column_to_row_major(&values, &attrs.dims)
    };
    Ok(DataArray {
        intent: attrs.intent,
        dims: attrs.dims,
        values,
        offset,
    })
}

fn decode_binary(bytes: &[u8], t: DataType, big: bool) -> Vec<f64> {
    macro_rules! conv {
        ($ty:ty, $n:expr) => {
            bytes
                .chunks_exact($n)
                .map(|c| {
                    let mut a = [0u8; $n];
                    a.copy_from_slice(c);
                    (if big {
                        <$ty>::from_be_bytes(a)
                    } else {
                        <$ty>::from_le_bytes(a)
                    }) as f64
                })
                .collect()
        };
    }
    match t {
        DataType::F32 => conv!(f32, 4),
        DataType::F64 => conv!(f64, 8),
        DataType::I32 => conv!(i32, 4),
        DataType::U8 => bytes.iter().map(|&b| b as f64).collect(),
    }
}

/// Reorders values stored with the first index fastest into the last-index-fastest order.
fn column_to_row_major(values: &[f64], dims: &[usize]) -> Vec<f64> {
    let n = dims.len();
    let mut out = vec![0.0; values.len()];
    let mut index = vec![0usize; n];
    for &v in values {
        // `index` walks column-major (first index fastest); place at its row-major position.
        let mut row = 0;
        for (i, &d) in dims.iter().enumerate() {
            row = row * d + index[i];
        }
        out[row] = v;
        for (i, &d) in dims.iter().enumerate() {
            index[i] += 1;
            if index[i] < d {
                break;
            }
            index[i] = 0;
        }
    }
    out
}

pub(crate) fn write_surface(mesh: &TriMesh, encoding: GiftiEncoding) -> Vec<u8> {
    let coords: Vec<f32> = mesh
        .positions()
        .iter()
        .flatten()
        .map(|&c| c as f32)
        .collect();
    let tris: Vec<i32> = mesh
        .triangles()
        .iter()
        .flatten()
        .map(|&v| v as i32)
        .collect();
    let mut out = header(2);
    push_array(
        &mut out,
        POINTSET,
        "NIFTI_TYPE_FLOAT32",
        &[mesh.vertex_count(), 3],
        encoding,
        &coords
            .iter()
            .map(|c| c.to_le_bytes())
            .collect::<Vec<_>>()
            .concat(),
        &coords.iter().map(|c| c.to_string()).collect::<Vec<_>>(),
        Some("NIFTI_XFORM_UNKNOWN"),
    );
    push_array(
        &mut out,
        TRIANGLE,
        "NIFTI_TYPE_INT32",
        &[mesh.face_count(), 3],
        encoding,
        &tris
            .iter()
            .map(|c| c.to_le_bytes())
            .collect::<Vec<_>>()
            .concat(),
        &tris.iter().map(|c| c.to_string()).collect::<Vec<_>>(),
        None,
    );
    out.extend_from_slice(b"</GIFTI>\n");
    out
}

pub(crate) fn write_overlay(values: &[f64], encoding: GiftiEncoding) -> Vec<u8> {
    let v: Vec<f32> = values.iter().map(|&x| x as f32).collect();
    let mut out = header(1);
    push_array(
        &mut out,
        "NIFTI_INTENT_SHAPE",
        "NIFTI_TYPE_FLOAT32",
        &[values.len()],
        encoding,
        &v.iter()
            .map(|c| c.to_le_bytes())
            .collect::<Vec<_>>()
            .concat(),
        &v.iter().map(|c| c.to_string()).collect::<Vec<_>>(),
        None,
    );
    out.extend_from_slice(b"</GIFTI>\n");
    out
}

fn header(arrays: usize) -> Vec<u8> {
    let mut out = Vec::new();
    let _ = write!(
        out,
        "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n\
         <!DOCTYPE GIFTI SYSTEM \"http://www.nitrc.org/frs/download.php/115/gifti.dtd\">\n\
         <GIFTI Version=\"1.0\" NumberOfDataArrays=\"{arrays}\">\n<MetaData/>\n<LabelTable/>\n"
    );
    out
}

#[allow(clippy::too_many_arguments)]
fn push_array(
    out: &mut Vec<u8>,
    intent: &str,
    data_type: &str,
    dims: &[usize],
    encoding: GiftiEncoding,
    little_endian_bytes: &[u8],
    ascii: &[String],
    coordinate_system: Option<&str>,
) {
    let encoding_name = match encoding {
        GiftiEncoding::Ascii => "ASCII",
        GiftiEncoding::Base64 => "Base64Binary",
        GiftiEncoding::GzipBase64 => "GZipBase64Binary",
    };
    let _ = write!(
        out,
        "<DataArray Intent=\"{intent}\" DataType=\"{data_type}\" ArrayIndexingOrder=\"RowMajorOrder\" \
         Dimensionality=\"{}\"",
        dims.len()
    );
    for (i, d) in dims.iter().enumerate() {
        let _ = write!(out, " Dim{i}=\"{d}\"");
    }
    let _ = writeln!(
        out,
        " Encoding=\"{encoding_name}\" Endian=\"LittleEndian\" ExternalFileName=\"\" ExternalFileOffset=\"\">"
    );
    out.extend_from_slice(b"<MetaData/>\n");
    if let Some(space) = coordinate_system {
        let _ = writeln!(
            out,
            "<CoordinateSystemTransformMatrix><DataSpace>{space}</DataSpace>\
             <TransformedSpace>{space}</TransformedSpace><MatrixData>\
             1 0 0 0 0 1 0 0 0 0 1 0 0 0 0 1</MatrixData></CoordinateSystemTransformMatrix>"
        );
    }
    out.extend_from_slice(b"<Data>");
    match encoding {
        GiftiEncoding::Ascii => {
            let per_line = dims.get(1).copied().unwrap_or(1).max(1);
            for (i, s) in ascii.iter().enumerate() {
                out.extend_from_slice(s.as_bytes());
                out.push(if (i + 1) % per_line == 0 { b'\n' } else { b' ' });
            }
        }
        GiftiEncoding::Base64 => {
            let text = base64::engine::general_purpose::STANDARD.encode(little_endian_bytes);
            out.extend_from_slice(text.as_bytes());
        }
        GiftiEncoding::GzipBase64 => {
            let mut z = flate2::write::ZlibEncoder::new(Vec::new(), flate2::Compression::default());
            // Writing into a Vec cannot fail.
            let _ = z.write_all(little_endian_bytes);
            let deflated = z.finish().unwrap_or_default();
            let text = base64::engine::general_purpose::STANDARD.encode(deflated);
            out.extend_from_slice(text.as_bytes());
        }
    }
    out.extend_from_slice(b"</Data>\n</DataArray>\n");
}
