//! Vertices no face uses, carried through a job with their ids.
//!
//! Atlas surfaces keep vertices that no face uses (flat patches cut from a sphere, scans with
//! holes cut out) because per-vertex overlays index them by vertex id. The maps need every
//! vertex in a face, so a job maps the mesh without them and writes every per-vertex output with
//! the input's numbering: an unused vertex gets no map coordinates, written as NaN in mesh files
//! (OBJ `vt` and the positions of a map onto the sphere, PLY, GIfTI, OFF) and overlays and as
//! empty fields in CSV maps; a planar map written as the surface keeps the input positions of
//! every vertex. The report counts them (`unreferenced_vertices`).

use koebe_mesh::TriMesh;
use serde_json::Value;

/// How to put the input's numbering back on outputs of its compacted mesh.
#[derive(Clone, Debug)]
pub struct Expansion {
    /// Vertices of the input.
    vertex_count: usize,
    /// Per vertex of the compacted mesh, its id in the input.
    input_vertex: Vec<u32>,
    /// The input itself.
    input: TriMesh,
}

impl Expansion {
    /// The mesh without unused vertices and the expansion back, or `None` when every vertex is
    /// used.
    pub fn of(mesh: &TriMesh) -> Option<(TriMesh, Expansion)> {
        let mut used = vec![false; mesh.vertex_count()];
        for &v in mesh.triangles().iter().flatten() {
            used[v as usize] = true;
        }
        if used.iter().all(|&u| u) {
            return None;
        }
        let (compact, new_of_old) = koebe_mesh::repair::remove_unreferenced_vertices(mesh);
        if compact.vertex_count() == mesh.vertex_count() {
            return None;
        }
        let mut input_vertex = vec![0u32; compact.vertex_count()];
        for (old, new) in new_of_old.iter().enumerate() {
            if let Some(new) = new {
                input_vertex[*new as usize] = old as u32;
            }
        }
        let expansion = Expansion {
            vertex_count: mesh.vertex_count(),
            input_vertex,
            input: mesh.clone(),
        };
        Some((compact, expansion))
    }

    /// Vertices of the input.
    pub fn vertex_count(&self) -> usize {
        self.vertex_count
    }

    /// Vertices of the input that no face uses.
    pub fn unused(&self) -> usize {
        self.vertex_count - self.input_vertex.len()
    }

    /// Per vertex of the compacted mesh, its id in the input.
    pub fn input_vertex(&self) -> &[u32] {
        &self.input_vertex
    }

    /// A vertex id of a mesh the map made from the compacted one (a cut or split mesh, whose
    /// first vertices are the compacted ones, numbered alike): an input id, or for a vertex the
    /// map added, its place after the input's vertices.
    pub fn input_id(&self, v: u32) -> u32 {
        match self.input_vertex.get(v as usize) {
            Some(&input) => input,
            None => (v as usize - self.input_vertex.len() + self.vertex_count) as u32,
        }
    }

    /// Puts the input's vertex count in `report` (`vertices`) beside the unused ones
    /// (`unreferenced_vertices`), and returns the warning that says so.
    pub fn annotate(&self, report: &mut Value) -> String {
        if let Some(fields) = report.as_object_mut() {
            fields.insert("vertices".into(), self.vertex_count.into());
            fields.insert("unreferenced_vertices".into(), self.unused().into());
        }
        format!(
            "{} vertices are used by no face: mapped without them, written without coordinates \
             under their ids",
            self.unused()
        )
    }

    /// Whether `rows` are per vertex of the compacted mesh (and so are expanded); outputs on
    /// other vertex sets (a mesh cut open along seams) keep their own numbering.
    pub fn applies_to(&self, rows: usize) -> bool {
        rows == self.input_vertex.len()
    }

    /// `rows` (one per compacted vertex) in the input's numbering, `fill` for unused vertices.
    pub fn rows<T: Copy>(&self, rows: &[T], fill: T) -> Vec<T> {
        let mut out = vec![fill; self.vertex_count];
        for (row, &v) in rows.iter().zip(&self.input_vertex) {
            out[v as usize] = *row;
        }
        out
    }

    /// The input mesh, every vertex at its input position: what a planar map is written on.
    pub fn input(&self) -> &TriMesh {
        &self.input
    }

    /// `mesh` (on the compacted vertices, with new positions: a map onto the sphere) with the
    /// input's numbering, the unused vertices at NaN.
    pub fn mesh(&self, mesh: &TriMesh) -> TriMesh {
        let positions = self.rows(mesh.positions(), [f64::NAN; 3]);
        let triangles = mesh
            .triangles()
            .iter()
            .map(|t| t.map(|v| self.input_vertex[v as usize]))
            .collect();
        // The ids are in range by construction.
        TriMesh::new(positions, triangles).unwrap_or_else(|_| mesh.clone())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn unused_vertices_come_back_as_nan_with_their_ids() {
        let positions = vec![
            [9.0, 9.0, 9.0],
            [0.0, 0.0, 0.0],
            [1.0, 0.0, 0.0],
            [7.0, 7.0, 7.0],
            [0.0, 1.0, 0.0],
        ];
        let mesh = TriMesh::new(positions.clone(), vec![[1, 2, 4]]).unwrap();
        let (compact, e) = Expansion::of(&mesh).unwrap();
        assert_eq!(compact.vertex_count(), 3);
        assert_eq!(e.unused(), 2);
        assert!(e.applies_to(3) && !e.applies_to(5));
        assert_eq!(e.input(), &mesh);
        let moved: Vec<[f64; 3]> = compact
            .positions()
            .iter()
            .map(|p| [p[1], p[0], 1.0])
            .collect();
        let mapped = e.mesh(&TriMesh::new(moved.clone(), compact.triangles().to_vec()).unwrap());
        assert_eq!(mapped.triangles(), mesh.triangles());
        for (k, v) in [1, 2, 4].into_iter().enumerate() {
            assert_eq!(mapped.positions()[v], moved[k]);
        }
        assert!(mapped.positions()[0][0].is_nan() && mapped.positions()[3][2].is_nan());
        assert_eq!(
            e.rows(&[1.0, 2.0, 3.0], -1.0),
            vec![-1.0, 1.0, 2.0, -1.0, 3.0]
        );
        let full = TriMesh::new(positions, vec![[0, 1, 2], [3, 4, 1]]).unwrap();
        assert!(Expansion::of(&full).is_none());
    }
}
