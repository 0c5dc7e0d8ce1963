//! Small text files of per-vertex data that maps take beside the mesh: cone singularities
//! (`VERTEX CURVATURE`), target curvatures (one value a line), sphere landmarks
//! (`VERTEX X Y Z`) and rows of numbers keyed by a vertex (boundary polygons and angles); and the
//! CSV table of a planar map. In every file `#` starts a comment and blank lines are skipped;
//! errors name the file and the 1-based line.

use std::f64::consts::PI;
use std::path::{Path, PathBuf};
use thiserror::Error;

/// Why a vertex data file could not be read.
#[derive(Debug, Error)]
pub enum VertexFileError {
    /// The file could not be read.
    #[error("cannot read {}: {source}", path.display())]
    Os {
        /// The file.
        path: PathBuf,
        /// The operating system's error.
        source: std::io::Error,
    },
    /// A line (or, at line 0, the file as a whole) does not hold what the file should.
    #[error("{}{}: {reason}", path.display(), line_suffix(*line))]
    Content {
        /// The file.
        path: PathBuf,
        /// 1-based line, 0 for the file as a whole.
        line: usize,
        /// What was found and what was expected.
        reason: String,
    },
}

fn line_suffix(line: usize) -> String {
    if line == 0 {
        String::new()
    } else {
        format!(":{line}")
    }
}

fn content(path: &Path, line: usize, reason: String) -> VertexFileError {
    VertexFileError::Content {
        path: path.to_path_buf(),
        line,
        reason,
    }
}

/// The meaningful lines of a text file (comments after `#` and blank lines dropped, whitespace
/// trimmed), with their 1-based numbers.
pub fn data_lines(path: &Path) -> Result<Vec<(usize, String)>, VertexFileError> {
    let text = std::fs::read_to_string(path).map_err(|source| VertexFileError::Os {
        path: path.to_path_buf(),
        source,
    })?;
    Ok(text
        .lines()
        .enumerate()
        .filter_map(|(n, line)| {
            let line = line.split('#').next().unwrap_or("").trim();
            (!line.is_empty()).then(|| (n + 1, line.to_string()))
        })
        .collect())
}

/// Parses an angle: radians (`1.5708`), or a multiple of pi (`0.5pi`, `1/2pi`, `pi`, `-pi`);
/// `None` for anything else or a value that is not finite.
pub fn parse_angle(text: &str) -> Option<f64> {
    let Some(multiple) = text.strip_suffix("pi") else {
        return text.parse::<f64>().ok().filter(|x| x.is_finite());
    };
    let factor = match multiple {
        "" | "+" => 1.0,
        "-" => -1.0,
        m => match m.split_once('/') {
            Some((a, b)) => {
                let (a, b): (f64, f64) = (a.parse().ok()?, b.parse().ok()?);
                if b == 0.0 {
                    return None;
                }
                a / b
            }
            None => m.parse().ok()?,
        },
    };
    Some(factor * PI).filter(|x| x.is_finite())
}

/// Reads a cone file: lines `VERTEX CURVATURE` (0-based vertex below `vertex_count`, each at most
/// once; curvature `2 pi - cone angle` as read by [`parse_angle`]), at least one.
pub fn read_cone_file(
    path: &Path,
    vertex_count: usize,
) -> Result<Vec<(usize, f64)>, VertexFileError> {
    let mut cones: Vec<(usize, f64)> = Vec::new();
    let mut first_line = std::collections::HashMap::new();
    for (n, line) in data_lines(path)? {
        let fields: Vec<&str> = line.split_whitespace().collect();
        let [vertex, value] = fields[..] else {
            return Err(content(
                path,
                n,
                format!("expected `VERTEX CURVATURE`, found {} fields", fields.len()),
            ));
        };
        let vertex: usize = vertex
            .parse()
            .map_err(|_| content(path, n, format!("'{vertex}' is not a vertex index")))?;
        if vertex >= vertex_count {
            return Err(content(
                path,
                n,
                format!("vertex {vertex} is out of range (the mesh has {vertex_count} vertices)"),
            ));
        }
        let Some(curvature) = parse_angle(value) else {
            return Err(content(
                path,
                n,
                format!(
                    "'{value}' is not a curvature (radians, or a multiple of pi such as 0.5pi)"
                ),
            ));
        };
        if let Some(first) = first_line.insert(vertex, n) {
            return Err(content(
                path,
                n,
                format!("vertex {vertex} already has a cone (line {first})"),
            ));
        }
        cones.push((vertex, curvature));
    }
    if cones.is_empty() {
        return Err(content(
            path,
            0,
            "no cones (lines `VERTEX CURVATURE`)".to_string(),
        ));
    }
    Ok(cones)
}

/// Reads a per-vertex curvature file: one value a line in vertex order (as read by
/// [`parse_angle`]), exactly `vertex_count` of them.
pub fn read_curvature_file(path: &Path, vertex_count: usize) -> Result<Vec<f64>, VertexFileError> {
    let mut values = Vec::with_capacity(vertex_count);
    for (n, line) in data_lines(path)? {
        let Some(k) = parse_angle(&line) else {
            return Err(content(
                path,
                n,
                format!("'{line}' is not a curvature (one value a line: radians, or a multiple of pi such as 0.5pi)"),
            ));
        };
        values.push(k);
    }
    if values.len() != vertex_count {
        return Err(content(
            path,
            0,
            format!(
                "{} curvature values, but the mesh has {vertex_count} vertices (one value a line, in vertex order)",
                values.len()
            ),
        ));
    }
    Ok(values)
}

/// Reads rows of exactly `columns` whitespace-separated numbers whose first column is a vertex
/// index (a whole number at least 0): boundary polygons (`vertex x y`), angles (`vertex degrees`).
pub fn read_vertex_rows(path: &Path, columns: usize) -> Result<Vec<Vec<f64>>, VertexFileError> {
    let mut rows = Vec::new();
    for (n, line) in data_lines(path)? {
        let values: Vec<&str> = line.split_whitespace().collect();
        if values.len() != columns {
            return Err(content(
                path,
                n,
                format!("expected {columns} numbers, found {}", values.len()),
            ));
        }
        let mut row = Vec::with_capacity(columns);
        for (k, v) in values.iter().enumerate() {
            let x: f64 = v
                .parse()
                .map_err(|_| content(path, n, format!("'{v}' is not a number")))?;
            if k == 0 && (x < 0.0 || x.fract() != 0.0) {
                return Err(content(path, n, format!("'{v}' is not a vertex index")));
            }
            row.push(x);
        }
        rows.push(row);
    }
    Ok(rows)
}

/// Reads landmark lines `VERTEX X Y Z` (a vertex and its target point).
pub fn read_landmark_file(path: &Path) -> Result<Vec<(u32, [f64; 3])>, VertexFileError> {
    let mut out = Vec::new();
    for (n, line) in data_lines(path)? {
        let f: Vec<&str> = line.split_whitespace().collect();
        if f.len() != 4 {
            return Err(content(path, n, "expected `vertex x y z`".to_string()));
        }
        let number = |s: &str| {
            s.parse::<f64>()
                .map_err(|_| content(path, n, format!("'{s}' is not a number")))
        };
        let vertex: u32 = f[0]
            .parse()
            .map_err(|_| content(path, n, format!("'{}' is not a vertex index", f[0])))?;
        out.push((vertex, [number(f[1])?, number(f[2])?, number(f[3])?]));
    }
    Ok(out)
}

/// Encodes a planar map as CSV: a header `vertex,u,v`, then one line a vertex with its
/// coordinates to 17 significant digits (they read back to the same `f64`). A vertex without
/// coordinates (NaN: one no face uses) has empty `u` and `v` fields.
pub fn encode_uv_csv(uv: &[[f64; 2]]) -> Vec<u8> {
    let mut text = String::from("vertex,u,v\n");
    for (i, p) in uv.iter().enumerate() {
        if p[0].is_nan() || p[1].is_nan() {
            text.push_str(&format!("{i},,\n"));
        } else {
            text.push_str(&format!("{i},{:.17e},{:.17e}\n", p[0], p[1]));
        }
    }
    text.into_bytes()
}

/// The numeric rows of a CSV table with a header line (skipped), each with its 1-based line and
/// its first `columns` comma-separated fields; a row may have more fields (they are ignored), not
/// fewer. Blank lines are skipped.
pub fn read_csv_rows(
    path: &Path,
    columns: usize,
) -> Result<Vec<(usize, Vec<f64>)>, VertexFileError> {
    let text = std::fs::read_to_string(path).map_err(|source| VertexFileError::Os {
        path: path.to_path_buf(),
        source,
    })?;
    let mut rows = Vec::new();
    for (k, raw) in text.lines().enumerate().skip(1) {
        let line = k + 1;
        if raw.trim().is_empty() {
            continue;
        }
        let fields: Vec<&str> = raw.split(',').map(str::trim).collect();
        if fields.len() < columns {
            return Err(content(
                path,
                line,
                format!(
                    "expected at least {columns} comma-separated fields, found {}",
                    fields.len()
                ),
            ));
        }
        let row = fields[..columns]
            .iter()
            .map(|f| {
                f.parse::<f64>()
                    .map_err(|_| content(path, line, format!("{f:?} is not a number")))
            })
            .collect::<Result<Vec<f64>, _>>()?;
        rows.push((line, row));
    }
    Ok(rows)
}

/// The pairs of a CSV table keyed by an index (`INDEX,A,B`, a header line first, more columns
/// ignored), as [`encode_uv_csv`] writes a planar map and `koebe beltrami` its coefficients: the
/// indices must be `0, 1, 2, ...` in order. `item` and `items` name what the index counts
/// ("vertex", "vertices") in the error for a row out of order.
pub fn read_indexed_pairs(
    path: &Path,
    item: &str,
    items: &str,
) -> Result<Vec<[f64; 2]>, VertexFileError> {
    let rows = read_csv_rows(path, 3)?;
    let mut pairs = Vec::with_capacity(rows.len());
    for (line, row) in rows {
        if row[0] != pairs.len() as f64 {
            return Err(content(
                path,
                line,
                format!(
                    "expected {item} {} ({items} in order), found {}",
                    pairs.len(),
                    row[0]
                ),
            ));
        }
        pairs.push([row[1], row[2]]);
    }
    Ok(pairs)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn file(name: &str, text: &str) -> PathBuf {
        let dir = std::env::temp_dir().join(format!("koebe-vertex-files-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let path = dir.join(name);
        std::fs::write(&path, text).unwrap();
        path
    }

    #[test]
    fn angles_in_radians_and_multiples_of_pi() {
        assert_eq!(parse_angle("pi"), Some(PI));
        assert_eq!(parse_angle("-pi"), Some(-PI));
        assert_eq!(parse_angle("0.5pi"), Some(0.5 * PI));
        assert_eq!(parse_angle("1/2pi"), Some(0.5 * PI));
        assert_eq!(parse_angle("1.25"), Some(1.25));
        assert_eq!(parse_angle("1/0pi"), None);
        assert_eq!(parse_angle("inf"), None);
        assert_eq!(parse_angle("half"), None);
    }

    #[test]
    fn cone_files_name_the_line_at_fault() {
        let ok = file("ok.txt", "# cones\n3 0.5pi\n\n7 -1.5  # comment\n");
        assert_eq!(
            read_cone_file(&ok, 10).unwrap(),
            vec![(3, 0.5 * PI), (7, -1.5)]
        );
        let twice = file("twice.txt", "3 pi\n3 pi\n");
        let err = read_cone_file(&twice, 10).unwrap_err().to_string();
        assert!(
            err.ends_with("twice.txt:2: vertex 3 already has a cone (line 1)"),
            "{err}"
        );
        let range = file("range.txt", "1 pi\n12 pi\n");
        let err = read_cone_file(&range, 10).unwrap_err().to_string();
        assert!(
            err.contains("range.txt:2:") && err.contains("out of range"),
            "{err}"
        );
        let empty = file("empty.txt", "# nothing\n");
        let err = read_cone_file(&empty, 10).unwrap_err().to_string();
        assert!(
            err.ends_with("empty.txt: no cones (lines `VERTEX CURVATURE`)"),
            "{err}"
        );
    }

    #[test]
    fn curvature_files_need_one_value_per_vertex() {
        let path = file("k.txt", "0\n0.5pi\n-0.5pi\n");
        assert_eq!(
            read_curvature_file(&path, 3).unwrap(),
            vec![0.0, 0.5 * PI, -0.5 * PI]
        );
        let err = read_curvature_file(&path, 4).unwrap_err().to_string();
        assert!(
            err.contains("3 curvature values, but the mesh has 4"),
            "{err}"
        );
    }

    #[test]
    fn rows_and_landmarks() {
        let rows = file("rows.txt", "0 1.5 2\n4 -1 0.25\n");
        assert_eq!(
            read_vertex_rows(&rows, 3).unwrap(),
            vec![vec![0.0, 1.5, 2.0], vec![4.0, -1.0, 0.25]]
        );
        let err = read_vertex_rows(&rows, 2).unwrap_err().to_string();
        assert!(
            err.contains("rows.txt:1: expected 2 numbers, found 3"),
            "{err}"
        );
        let bad = file("bad.txt", "1.5 2\n");
        let err = read_vertex_rows(&bad, 2).unwrap_err().to_string();
        assert!(err.contains("'1.5' is not a vertex index"), "{err}");
        let marks = file("marks.txt", "5 0 0 1\n");
        assert_eq!(
            read_landmark_file(&marks).unwrap(),
            vec![(5, [0.0, 0.0, 1.0])]
        );
        let missing = std::env::temp_dir().join("koebe-no-such-file.txt");
        let err = read_landmark_file(&missing).unwrap_err().to_string();
        assert!(
            err.starts_with("cannot read") && err.contains("koebe-no-such-file"),
            "{err}"
        );
    }

    #[test]
    fn indexed_pairs_read_back_the_written_map_and_refuse_rows_out_of_order() {
        let uv = [[0.1, -2.0 / 3.0], [1e-300, 12345.678], [f64::MAX, -0.0]];
        let path = file("map.csv", std::str::from_utf8(&encode_uv_csv(&uv)).unwrap());
        assert_eq!(read_indexed_pairs(&path, "vertex", "vertices").unwrap(), uv);
        let wide = file("wide.csv", "face,re,im,abs\n0,0.5,0.25,9\n\n1,-1,2,9\n");
        assert_eq!(
            read_indexed_pairs(&wide, "face", "faces").unwrap(),
            vec![[0.5, 0.25], [-1.0, 2.0]]
        );
        let refused = [
            (
                "swapped.csv",
                "vertex,u,v\n1,0,0\n0,1,1\n",
                "swapped.csv:2: expected vertex 0 (vertices in order), found 1",
            ),
            (
                "short.csv",
                "vertex,u,v\n0,1\n",
                "short.csv:2: expected at least 3 comma-separated fields, found 2",
            ),
            (
                "word.csv",
                "vertex,u,v\n0,1,x\n",
                "word.csv:2: \"x\" is not a number",
            ),
        ];
        for (name, text, message) in refused {
            let err = read_indexed_pairs(&file(name, text), "vertex", "vertices")
                .unwrap_err()
                .to_string();
            assert!(err.ends_with(message), "{err}");
        }
    }

    #[test]
    fn csv_reads_back_exactly() {
        let uv = [[0.1, -2.0 / 3.0], [1e-300, 12345.678]];
        let text = String::from_utf8(encode_uv_csv(&uv)).unwrap();
        let lines: Vec<&str> = text.lines().collect();
        assert_eq!(lines[0], "vertex,u,v");
        for (line, p) in lines[1..].iter().zip(&uv) {
            let f: Vec<f64> = line
                .split(',')
                .skip(1)
                .map(|x| x.parse().unwrap())
                .collect();
            assert_eq!(f, p.to_vec());
        }
    }
}
