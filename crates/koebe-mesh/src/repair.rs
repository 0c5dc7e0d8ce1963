//! Opt-in repair: returns a mended copy of a mesh, a report of what changed, and the maps from the
//! input's vertices and faces to the output's, so that landmarks and overlays can follow.
//!
//! Steps, in the order they run (each one optional, see [`RepairOptions`]): weld coincident
//! vertices, drop faces that repeat a vertex, drop degenerate faces, drop duplicate faces, keep
//! the largest component, orient every component consistently, remove unreferenced vertices.
//! Non-manifold edges and vertices are reported by [`crate::validate::validate`] but not mended.

use crate::error::MeshError;
use crate::geometry::{cross, dot};
use crate::topology::{check_face_count, find, has_repeated_vertex, join, orient_faces, EdgeMap};
use crate::trimesh::TriMesh;
use crate::validate::{duplicate_faces, is_degenerate};

/// How to weld vertices that share a position.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub enum Weld {
    /// Do not weld.
    #[default]
    Off,
    /// Weld vertices with bitwise equal coordinates (`-0.0` equals `0.0`).
    Exact,
    /// Weld vertices closer than this fraction of the bounding-box diagonal (chains of close
    /// vertices weld together).
    Relative(f64),
}

/// Which repair steps to run. `Default` runs every step that cannot lose surface: it drops faces
/// with repeated vertices, degenerate and duplicate faces, orients consistently and removes
/// unreferenced vertices, but neither welds (welding can join surfaces that only touch) nor keeps
/// only the largest component.
#[derive(Clone, Debug, PartialEq)]
pub struct RepairOptions {
    /// Weld coincident vertices (default [`Weld::Off`]).
    pub weld: Weld,
    /// Drop faces that name a vertex twice (default true).
    pub drop_repeated_vertex_faces: bool,
    /// Drop faces of zero area, see [`crate::validate::DEGENERATE_AREA_RATIO`] (default true).
    pub drop_degenerate_faces: bool,
    /// Drop faces whose vertex set repeats an earlier face's, keeping the earliest (default true).
    pub drop_duplicate_faces: bool,
    /// Keep only the component with the most faces (default false).
    pub keep_largest_component: bool,
    /// Orient every orientable component consistently (default true): a closed component so that
    /// it encloses positive volume (counter-clockwise seen from outside), an open one so that the
    /// fewest faces flip. Non-orientable components are left as they are and reported.
    pub orient: bool,
    /// Remove vertices that no face uses, renumbering the rest in their original order (default
    /// true).
    pub remove_unreferenced_vertices: bool,
}

impl Default for RepairOptions {
    fn default() -> Self {
        Self {
            weld: Weld::Off,
            drop_repeated_vertex_faces: true,
            drop_degenerate_faces: true,
            drop_duplicate_faces: true,
            keep_largest_component: false,
            orient: true,
            remove_unreferenced_vertices: true,
        }
    }
}

impl RepairOptions {
    /// No step at all; enable the ones wanted.
    pub fn none() -> Self {
        Self {
            weld: Weld::Off,
            drop_repeated_vertex_faces: false,
            drop_degenerate_faces: false,
            drop_duplicate_faces: false,
            keep_largest_component: false,
            orient: false,
            remove_unreferenced_vertices: false,
        }
    }

    /// Sets the welding mode.
    pub fn with_weld(mut self, weld: Weld) -> Self {
        self.weld = weld;
        self
    }

    /// Sets whether only the largest component is kept.
    pub fn with_keep_largest_component(mut self, keep: bool) -> Self {
        self.keep_largest_component = keep;
        self
    }
}

/// What [`repair`] changed.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct RepairReport {
    /// Vertices merged into a coincident one.
    pub welded_vertices: usize,
    /// Faces dropped because they repeat a vertex.
    pub dropped_repeated_vertex_faces: usize,
    /// Faces dropped because they have zero area.
    pub dropped_degenerate_faces: usize,
    /// Faces dropped because they duplicate an earlier face.
    pub dropped_duplicate_faces: usize,
    /// Components dropped by keeping the largest.
    pub dropped_components: usize,
    /// Faces those components had.
    pub dropped_component_faces: usize,
    /// Faces reversed to orient their component.
    pub flipped_faces: usize,
    /// Components that cannot be oriented (left unchanged).
    pub non_orientable_components: usize,
    /// Vertices removed because no face used them (after the steps above).
    pub removed_unreferenced_vertices: usize,
    /// One human-readable line per change, e.g. "removed 3 unreferenced vertices".
    pub lines: Vec<String>,
}

impl RepairReport {
    /// Whether the repaired mesh differs from the input.
    pub fn changed(&self) -> bool {
        self.welded_vertices
            + self.dropped_repeated_vertex_faces
            + self.dropped_degenerate_faces
            + self.dropped_duplicate_faces
            + self.dropped_component_faces
            + self.flipped_faces
            + self.removed_unreferenced_vertices
            > 0
    }
}

/// The result of [`repair`].
#[derive(Clone, Debug, PartialEq)]
pub struct Repaired {
    /// The repaired mesh.
    pub mesh: TriMesh,
    /// For each input vertex, #V_in: its index in the output, or `None` if it was removed.
    /// Welded vertices map to the same output vertex.
    pub vertex_map: Vec<Option<u32>>,
    /// For each input face, #F_in: its index in the output, or `None` if it was dropped.
    pub face_map: Vec<Option<u32>>,
    /// What changed.
    pub report: RepairReport,
}

/// Repairs a copy of `mesh` with the steps chosen in `options` (the input is not changed).
///
/// Fails only with [`MeshError::TooManyFaces`].
pub fn repair(mesh: &TriMesh, options: &RepairOptions) -> Result<Repaired, MeshError> {
    check_face_count(mesh.face_count())?;
    let positions = mesh.positions();
    let mut report = RepairReport::default();
    // Working state: triangles in input vertex numbering, and the input face of each.
    let mut triangles: Vec<[u32; 3]> = mesh.triangles().to_vec();
    let mut origin: Vec<u32> = (0..triangles.len() as u32).collect();

    let representative = match options.weld {
        Weld::Off => None,
        Weld::Exact => Some(weld_exact(positions)),
        Weld::Relative(fraction) => Some(weld_within(positions, fraction)),
    };
    if let Some(rep) = &representative {
        report.welded_vertices = rep
            .iter()
            .enumerate()
            .filter(|&(v, &r)| r as usize != v)
            .count();
        if report.welded_vertices > 0 {
            for t in &mut triangles {
                *t = t.map(|v| rep[v as usize]);
            }
            report.lines.push(format!(
                "welded {} onto coincident vertices",
                count(report.welded_vertices, "vertex", "vertices")
            ));
        }
    }

    if options.drop_repeated_vertex_faces {
        report.dropped_repeated_vertex_faces =
            retain_faces(&mut triangles, &mut origin, |t| !has_repeated_vertex(t));
        note(
            &mut report.lines,
            report.dropped_repeated_vertex_faces,
            ("face", "faces"),
            |c| format!("dropped {c} that repeat a vertex"),
        );
    }

    if options.drop_degenerate_faces {
        report.dropped_degenerate_faces = retain_faces(&mut triangles, &mut origin, |t| {
            has_repeated_vertex(t) || !is_degenerate(mesh, t)
        });
        note(
            &mut report.lines,
            report.dropped_degenerate_faces,
            ("degenerate face", "degenerate faces"),
            |c| format!("dropped {c}"),
        );
    }

    if options.drop_duplicate_faces {
        let edge_map = EdgeMap::from_triangles(mesh.vertex_count(), &triangles)?;
        let mut keep = vec![true; triangles.len()];
        for (dup, _) in duplicate_faces(&triangles, &edge_map) {
            keep[dup as usize] = false;
        }
        report.dropped_duplicate_faces = retain_by_flag(&mut triangles, &mut origin, &keep);
        note(
            &mut report.lines,
            report.dropped_duplicate_faces,
            ("duplicate face", "duplicate faces"),
            |c| format!("dropped {c}"),
        );
    }

    if options.keep_largest_component && !triangles.is_empty() {
        let (label, sizes) = vertex_connected_components(mesh.vertex_count(), &triangles);
        // Largest by face count; ties go to the component of the lowest face (lowest label).
        let best = (0..sizes.len())
            .max_by(|&a, &b| sizes[a].cmp(&sizes[b]).then(b.cmp(&a)))
            .unwrap_or(0) as u32;
        let keep: Vec<bool> = label.iter().map(|&c| c == best).collect();
        report.dropped_components = sizes.len() - 1;
        report.dropped_component_faces = retain_by_flag(&mut triangles, &mut origin, &keep);
        if report.dropped_components > 0 {
            report.lines.push(format!(
                "kept the largest of {} components, dropping {}",
                sizes.len(),
                count(report.dropped_component_faces, "face", "faces")
            ));
        }
    }

    if options.orient {
        let (flipped, bad) = orient_consistently(positions, mesh.vertex_count(), &mut triangles)?;
        report.flipped_faces = flipped;
        report.non_orientable_components = bad;
        note(&mut report.lines, flipped, ("face", "faces"), |c| {
            format!("flipped {c} to orient every component consistently")
        });
        if bad > 0 {
            report.lines.push(format!(
                "{} not orientable and left as {}",
                count(bad, "component is", "components are"),
                if bad == 1 { "it was" } else { "they were" }
            ));
        }
    }

    // Output vertices: the used ones (or all, without that step), in input order.
    let mut used = vec![!options.remove_unreferenced_vertices; positions.len()];
    for &v in triangles.iter().flatten() {
        used[v as usize] = true;
    }
    if let Some(rep) = &representative {
        for (v, &r) in rep.iter().enumerate() {
            if r as usize != v && !options.remove_unreferenced_vertices {
                used[v] = true; // a welded-away vertex stays, unreferenced, when asked to keep them
            }
        }
    }
    let mut new_index = vec![None; positions.len()];
    let mut new_positions = Vec::new();
    for (v, &u) in used.iter().enumerate() {
        if u {
            new_index[v] = Some(new_positions.len() as u32);
            new_positions.push(positions[v]);
        }
    }
    if options.remove_unreferenced_vertices {
        report.removed_unreferenced_vertices =
            positions.len() - new_positions.len() - report.welded_vertices;
        note(
            &mut report.lines,
            report.removed_unreferenced_vertices,
            ("unreferenced vertex", "unreferenced vertices"),
            |c| format!("removed {c}"),
        );
    }
    let vertex_map: Vec<Option<u32>> = (0..positions.len())
        .map(|v| {
            let r = representative.as_ref().map_or(v, |rep| rep[v] as usize);
            new_index[r]
        })
        .collect();
    let new_triangles: Vec<[u32; 3]> = triangles
        .iter()
        .map(|t| t.map(|v| new_index[v as usize].unwrap_or(0)))
        .collect();
    let mut face_map = vec![None; mesh.face_count()];
    for (f, &o) in origin.iter().enumerate() {
        face_map[o as usize] = Some(f as u32);
    }
    let mesh = TriMesh::new(new_positions, new_triangles)?;
    Ok(Repaired {
        mesh,
        vertex_map,
        face_map,
        report,
    })
}

/// Removes the vertices no face uses, keeping the others in order. Returns the new mesh and, for
/// each input vertex, its new index (`None` if removed).
pub fn remove_unreferenced_vertices(mesh: &TriMesh) -> (TriMesh, Vec<Option<u32>>) {
    let mut used = vec![false; mesh.vertex_count()];
    for &v in mesh.triangles().iter().flatten() {
        used[v as usize] = true;
    }
    let mut map = vec![None; mesh.vertex_count()];
    let mut positions = Vec::new();
    for (v, &u) in used.iter().enumerate() {
        if u {
            map[v] = Some(positions.len() as u32);
            positions.push(mesh.positions()[v]);
        }
    }
    let triangles = mesh
        .triangles()
        .iter()
        .map(|t| t.map(|v| map[v as usize].unwrap_or(0)))
        .collect();
    // Every index is in range by construction, so this cannot fail.
    let out = TriMesh::new(positions, triangles).unwrap_or_default();
    (out, map)
}

/// For each vertex, the lowest-numbered vertex with bitwise the same position (itself if none).
/// Vertices with a non-finite coordinate are never welded.
pub fn weld_exact(positions: &[[f64; 3]]) -> Vec<u32> {
    // Adding 0.0 turns -0.0 into 0.0.
    let key = |v: u32| positions[v as usize].map(|x| x + 0.0);
    let mut order: Vec<u32> = (0..positions.len() as u32)
        .filter(|&v| positions[v as usize].iter().all(|x| x.is_finite()))
        .collect();
    order.sort_by(|&a, &b| {
        let (ka, kb) = (key(a), key(b));
        ka[0]
            .total_cmp(&kb[0])
            .then(ka[1].total_cmp(&kb[1]))
            .then(ka[2].total_cmp(&kb[2]))
            .then(a.cmp(&b))
    });
    let mut rep: Vec<u32> = (0..positions.len() as u32).collect();
    let mut first = 0;
    for i in 1..=order.len() {
        if i == order.len() || key(order[i]) != key(order[first]) {
            for &v in &order[first..i] {
                rep[v as usize] = order[first];
            }
            first = i;
        }
    }
    rep
}

/// For each vertex, the lowest-numbered vertex of its cluster, where clusters join vertices closer
/// than `fraction` times the bounding-box diagonal (transitively). A fraction of 0 (or a
/// zero-size box) welds exactly equal positions. Grid buckets of the tolerance size, sorted, with
/// no hashing.
pub fn weld_within(positions: &[[f64; 3]], fraction: f64) -> Vec<u32> {
    let finite: Vec<u32> = (0..positions.len() as u32)
        .filter(|&v| positions[v as usize].iter().all(|x| x.is_finite()))
        .collect();
    let mut lo = [f64::INFINITY; 3];
    let mut hi = [f64::NEG_INFINITY; 3];
    for &v in &finite {
        for k in 0..3 {
            lo[k] = lo[k].min(positions[v as usize][k]);
            hi[k] = hi[k].max(positions[v as usize][k]);
        }
    }
    let diagonal = crate::geometry::norm(crate::geometry::sub(hi, lo));
    let tol = fraction.abs() * diagonal;
    if !(tol > 0.0 && tol.is_finite()) {
        return weld_exact(positions);
    }
    let cell =
        |p: [f64; 3]| -> [i64; 3] { [0, 1, 2].map(|k| ((p[k] - lo[k]) / tol).floor() as i64) };
    let mut keyed: Vec<([i64; 3], u32)> = finite
        .iter()
        .map(|&v| (cell(positions[v as usize]), v))
        .collect();
    keyed.sort_unstable();
    let mut parent: Vec<u32> = (0..positions.len() as u32).collect();
    for &(c, v) in &keyed {
        let p = positions[v as usize];
        for dx in -1..=1 {
            for dy in -1..=1 {
                // Cells (x + dx, y + dy, z - 1 ..= z + 1) are contiguous in the sorted order.
                let from = [c[0] + dx, c[1] + dy, c[2] - 1];
                let to = [c[0] + dx, c[1] + dy, c[2] + 1];
                let s = keyed.partition_point(|e| e.0 < from);
                let t = keyed.partition_point(|e| e.0 <= to);
                for &(_, w) in &keyed[s..t] {
                    if w <= v {
                        continue;
                    }
                    let q = positions[w as usize];
                    let d = crate::geometry::sub(p, q);
                    if dot(d, d) <= tol * tol {
                        join(&mut parent, v, w);
                    }
                }
            }
        }
    }
    (0..positions.len() as u32)
        .map(|v| find(&mut parent, v))
        .collect()
}

/// Orients each orientable edge-connected component (see [`RepairOptions::orient`]); returns the
/// number of flipped faces and of non-orientable components.
fn orient_consistently(
    positions: &[[f64; 3]],
    vertex_count: usize,
    triangles: &mut [[u32; 3]],
) -> Result<(usize, usize), MeshError> {
    let edge_map = EdgeMap::from_triangles(vertex_count, triangles)?;
    let orientation = orient_faces(triangles, &edge_map);
    let n = orientation.component_count;
    let mut bad = vec![false; n];
    for &c in &orientation.non_orientable {
        bad[c as usize] = true;
    }
    // Per component: faces, flipped faces, whether closed, and six times the signed volume
    // after the flips.
    let mut faces = vec![0usize; n];
    let mut flips = vec![0usize; n];
    let mut closed = vec![true; n];
    let mut volume = vec![0.0f64; n];
    for (f, t) in triangles.iter().enumerate() {
        let c = orientation.component[f] as usize;
        let flip = orientation.flip[f];
        faces[c] += 1;
        flips[c] += usize::from(flip);
        for &e in &edge_map.face_edges()[f] {
            if edge_map.face_count_of(e as usize) == 1 {
                closed[c] = false;
            }
        }
        let [a, b, d] = t.map(|v| positions[v as usize]);
        let v6 = dot(a, cross(b, d));
        volume[c] += if flip { -v6 } else { v6 };
    }
    // Whether to reverse the component's whole flip pattern.
    let invert: Vec<bool> = (0..n)
        .map(|c| {
            if closed[c] && volume[c] != 0.0 && volume[c].is_finite() {
                volume[c] < 0.0
            } else {
                2 * flips[c] > faces[c]
            }
        })
        .collect();
    let mut flipped = 0;
    for (f, t) in triangles.iter_mut().enumerate() {
        let c = orientation.component[f] as usize;
        if !bad[c] && orientation.flip[f] != invert[c] {
            t.swap(1, 2);
            flipped += 1;
        }
    }
    Ok((flipped, orientation.non_orientable.len()))
}

/// Labels faces by vertex-connected component (numbered by lowest face) and counts their faces.
fn vertex_connected_components(
    vertex_count: usize,
    triangles: &[[u32; 3]],
) -> (Vec<u32>, Vec<usize>) {
    let mut parent: Vec<u32> = (0..vertex_count as u32).collect();
    for t in triangles {
        for k in 1..3 {
            join(&mut parent, t[0], t[k]);
        }
    }
    let mut label_of_root = vec![u32::MAX; vertex_count];
    let mut sizes = Vec::new();
    let labels = triangles
        .iter()
        .map(|t| {
            let r = find(&mut parent, t[0]) as usize;
            if label_of_root[r] == u32::MAX {
                label_of_root[r] = sizes.len() as u32;
                sizes.push(0);
            }
            let l = label_of_root[r];
            sizes[l as usize] += 1;
            l
        })
        .collect();
    (labels, sizes)
}

/// Keeps the faces for which `keep` holds; returns how many were dropped.
fn retain_faces(
    triangles: &mut Vec<[u32; 3]>,
    origin: &mut Vec<u32>,
    keep: impl Fn(&[u32; 3]) -> bool,
) -> usize {
    let flags: Vec<bool> = triangles.iter().map(keep).collect();
    retain_by_flag(triangles, origin, &flags)
}

/// Keeps the faces whose flag is set; returns how many were dropped.
fn retain_by_flag(triangles: &mut Vec<[u32; 3]>, origin: &mut Vec<u32>, keep: &[bool]) -> usize {
    let before = triangles.len();
    let mut i = 0;
    triangles.retain(|_| {
        i += 1;
        keep[i - 1]
    });
    let mut j = 0;
    origin.retain(|_| {
        j += 1;
        keep[j - 1]
    });
    before - triangles.len()
}

/// "1 face", "3 faces".
/// Adds `line(count)` to `lines` when `n > 0`, `count` being [`count`]`(n, one, many)`.
fn note(
    lines: &mut Vec<String>,
    n: usize,
    (one, many): (&str, &str),
    line: impl FnOnce(String) -> String,
) {
    if n > 0 {
        lines.push(line(count(n, one, many)));
    }
}

fn count(n: usize, one: &str, many: &str) -> String {
    if n == 1 {
        format!("1 {one}")
    } else {
        format!("{n} {many}")
    }
}
