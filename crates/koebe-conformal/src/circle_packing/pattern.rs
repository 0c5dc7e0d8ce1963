//! The conformal structure of a circle pattern on a fixed triangulation: per-edge inversive
//! distances (tangency, Thurston intersection angles, or general inversive distances), and the
//! metric, curvature and Hessian that a choice of radii gives it.

use super::angle_sums::{angle_defects, close_triangle};
use super::face::{
    angle_derivatives, conformal_variable, corner_angles, edge_length, inversive_distance, radius,
    triangle_area,
};
use super::Background;
use crate::error::ConformalError;
use crate::topology_check::check_geometry;
use koebe_mesh::connectivity::HalfedgeMesh;
use koebe_mesh::geometry::face_edge_lengths;
use koebe_mesh::topology::Topology;
use koebe_mesh::TriMesh;
use rayon::prelude::*;
use std::f64::consts::{FRAC_PI_2, PI};

/// How to choose the initial radii when the inversive distances are computed from a mesh's edge
/// lengths ([`CirclePattern::from_mesh_lengths`]).
#[derive(Clone, Debug, Default, PartialEq)]
pub enum InitialRadii {
    /// `r_i = (1/3) min_j l_ij` over the edges at `i`: any two neighbouring circles are disjoint
    /// (`I_ij > 1`), the choice of Yang, Guo, Luo, Hu and Gu ("Generalized discrete Ricci flow",
    /// 2009) for inversive distance circle packings.
    #[default]
    ThirdOfShortestEdge,
    /// `r_i` = the smallest over the faces at `i` of the tangent length `(l_ij + l_ik - l_jk) / 2`
    /// (the radius at `i` of the three mutually tangent circles centred at a face's corners;
    /// Jin, Kim, Luo, Gu, "Discrete surface Ricci flow", 2008). Since the two tangent
    /// lengths of an edge in one face sum to its length, `r_i + r_j <= l_ij` and `I_ij >= 1`,
    /// with equality where both minima come from a face of the edge: the pattern is as close
    /// to a tangency packing as the mesh allows.
    SmallestTangentLength,
    /// The given radii, one per vertex (hyperbolic radii in the hyperbolic background).
    Given(Vec<f64>),
}

/// A triangulation with one inversive distance `I_ij > -1` per edge, in one background geometry:
/// the fixed conformal structure of a family of circle packing metrics
/// `l_ij^2 = r_i^2 + r_j^2 + 2 r_i r_j I_ij` (Euclidean) or
/// `cosh l_ij = cosh r_i cosh r_j + sinh r_i sinh r_j I_ij` (hyperbolic), parameterized by one
/// radius per vertex (Thurston 1980, chapter 13; Bowers and Stephenson 2004; Luo 2011).
///
/// Tangency packings have `I = 1`, Thurston's patterns with intersection angle `Phi` have
/// `I = cos Phi`, `Phi` in `[0, pi/2]` (Chow and Luo 2003), and disjoint circles have `I > 1`
/// (Bowers and Stephenson's inversive distance packings).
///
/// The conformal variables are `u_i = log r_i` (Euclidean) and `u_i = log tanh(r_i / 2)`
/// (hyperbolic). Per-edge arrays follow the edge numbering of
/// [`HalfedgeMesh::edge_vertices`] (see [`CirclePattern::edge_vertices`]).
#[derive(Clone, Debug)]
pub struct CirclePattern {
    pub(crate) background: Background,
    pub(crate) vertex_count: usize,
    pub(crate) triangles: Vec<[u32; 3]>,
    pub(crate) face_edges: Vec<[u32; 3]>,
    pub(crate) edge_vertices: Vec<[u32; 2]>,
    pub(crate) inversive: Vec<f64>,
    pub(crate) boundary: Vec<bool>,
    pub(crate) euler_characteristic: i64,
    pub(crate) topology: Topology,
}

/// Per-face quantities of one metric.
pub(crate) struct FaceState {
    pub(crate) lengths: Vec<[f64; 3]>,
    pub(crate) angles: Vec<[f64; 3]>,
}

impl CirclePattern {
    /// The tangency pattern (`I_ij = 1` on every edge, neighbouring circles touch) on `mesh`.
    ///
    /// Fails as [`CirclePattern::inversive_distance`].
    pub fn tangency(mesh: &TriMesh, background: Background) -> Result<Self, ConformalError> {
        let halfedges = connectivity(mesh)?;
        let ones = vec![1.0; halfedges.edge_count()];
        Self::build(mesh, &halfedges, background, ones)
    }

    /// Thurston's pattern with intersection angle `angles[e]` (radians, in `[0, pi/2]`) on edge
    /// `e`, `I_e = cos Phi_e` (Thurston 1980, chapter 13; Chow and Luo 2003).
    ///
    /// Fails with [`ConformalError::CountMismatch`] if `angles` is not #E long and with
    /// [`ConformalError::InvalidArgument`] naming the first edge whose angle is outside
    /// `[0, pi/2]`; otherwise as [`CirclePattern::inversive_distance`].
    pub fn thurston(
        mesh: &TriMesh,
        background: Background,
        angles: &[f64],
    ) -> Result<Self, ConformalError> {
        let halfedges =
            connectivity_per_edge(mesh, "intersection angles (one per edge)", angles.len())?;
        if let Some(e) = angles.iter().position(|&a| !(0.0..=FRAC_PI_2).contains(&a)) {
            return Err(ConformalError::InvalidArgument(format!(
                "edge {e}: intersection angle {} is outside [0, pi/2]",
                angles[e]
            )));
        }
        Self::build(
            mesh,
            &halfedges,
            background,
            angles.iter().map(|a| a.cos()).collect(),
        )
    }

    /// The pattern with inversive distance `inversive[e]` (`> -1`) on edge `e` (Bowers and
    /// Stephenson 2004; Luo 2011; Guo 2011).
    ///
    /// `mesh` must be a connected, consistently oriented manifold triangle mesh (with or without
    /// boundary) without unreferenced vertices; only its connectivity is used. Fails with the
    /// [`koebe_mesh::MeshError`] naming the non-manifold element, with
    /// [`ConformalError::Topology`] for several components, with
    /// [`ConformalError::CountMismatch`] if `inversive` is not #E long and with
    /// [`ConformalError::InvalidArgument`] naming the first edge with `I <= -1` or a non-finite
    /// value.
    pub fn inversive_distance(
        mesh: &TriMesh,
        background: Background,
        inversive: &[f64],
    ) -> Result<Self, ConformalError> {
        let halfedges =
            connectivity_per_edge(mesh, "inversive distances (one per edge)", inversive.len())?;
        Self::build(mesh, &halfedges, background, inversive.to_vec())
    }

    /// The inversive distance pattern that reproduces `mesh`'s own edge lengths with the radii
    /// `initial`, and the conformal variables `u` of those radii (Bowers and Stephenson 2004;
    /// Yang, Guo, Luo, Hu, Gu 2009): `I_ij = (l_ij^2 - r_i^2 - r_j^2) / (2 r_i r_j)` (Euclidean)
    /// or the hyperbolic cosine law solved for `I_ij`, the mesh lengths read as hyperbolic lengths.
    ///
    /// Fails with [`ConformalError::NonFiniteVertex`] or [`ConformalError::DegenerateFace`] for
    /// bad coordinates, with [`ConformalError::InvalidVertex`] naming a vertex whose given radius
    /// is not positive and finite, with [`ConformalError::InvalidArgument`] naming an edge whose
    /// inversive distance comes out `<= -1` (one circle inside the other: radii too unequal for
    /// the edge), and otherwise as [`CirclePattern::inversive_distance`].
    pub fn from_mesh_lengths(
        mesh: &TriMesh,
        background: Background,
        initial: &InitialRadii,
    ) -> Result<(Self, Vec<f64>), ConformalError> {
        check_geometry(mesh)?;
        let halfedges = connectivity(mesh)?;
        let face_lengths = face_edge_lengths(mesh);
        let edge_lengths = per_edge(&halfedges, &face_lengths);
        let radii = initial_radii(mesh, &halfedges, &face_lengths, &edge_lengths, initial)?;
        let inversive: Vec<f64> = halfedges
            .edge_vertices()
            .iter()
            .zip(&edge_lengths)
            .map(|(&[i, j], &l)| {
                inversive_distance(background, radii[i as usize], radii[j as usize], l)
            })
            .collect();
        let pattern = Self::build(mesh, &halfedges, background, inversive)?;
        let u = radii
            .iter()
            .map(|&r| conformal_variable(background, r))
            .collect();
        Ok((pattern, u))
    }

    fn build(
        mesh: &TriMesh,
        halfedges: &HalfedgeMesh,
        background: Background,
        inversive: Vec<f64>,
    ) -> Result<Self, ConformalError> {
        if let Some(e) = inversive.iter().position(|&i| !(i > -1.0 && i.is_finite())) {
            return Err(ConformalError::InvalidArgument(format!(
                "edge {e}: inversive distance {} must be finite and greater than -1",
                inversive[e]
            )));
        }
        let topology = Topology::from_halfedges(halfedges);
        if topology.components != 1 || topology.isolated_vertices > 0 {
            return Err(ConformalError::wrong_topology(
                "circle packing",
                "a connected manifold triangle mesh without unreferenced vertices",
                &topology,
            ));
        }
        Ok(Self {
            background,
            vertex_count: mesh.vertex_count(),
            triangles: mesh.triangles().to_vec(),
            face_edges: halfedges.face_edges().to_vec(),
            edge_vertices: halfedges.edge_vertices().to_vec(),
            inversive,
            boundary: halfedges.boundary_vertex_flags(),
            euler_characteristic: topology.euler_characteristic,
            topology,
        })
    }

    /// Checks that `u` holds one conformal variable per vertex.
    fn check_variables(&self, u: &[f64]) -> Result<(), ConformalError> {
        check_count(
            "conformal variables (one per vertex)",
            self.vertex_count,
            u.len(),
        )
    }

    /// The background geometry.
    pub fn background(&self) -> Background {
        self.background
    }

    /// Number of vertices, #V.
    pub fn vertex_count(&self) -> usize {
        self.vertex_count
    }

    /// The triangles, #F by 3, as in the mesh the pattern was built from.
    pub fn triangles(&self) -> &[[u32; 3]] {
        &self.triangles
    }

    /// The endpoints of every edge, #E by 2; per-edge arrays follow this order.
    pub fn edge_vertices(&self) -> &[[u32; 2]] {
        &self.edge_vertices
    }

    /// Per face, the edge opposite each corner, #F by 3.
    pub fn face_edges(&self) -> &[[u32; 3]] {
        &self.face_edges
    }

    /// The inversive distance of every edge, #E.
    pub fn inversive_distances(&self) -> &[f64] {
        &self.inversive
    }

    /// Whether each vertex lies on the boundary, #V.
    pub fn boundary_vertices(&self) -> &[bool] {
        &self.boundary
    }

    /// Euler characteristic `V - E + F` of the surface.
    pub fn euler_characteristic(&self) -> i64 {
        self.euler_characteristic
    }

    /// The topology of the surface (genus, boundary loops).
    pub fn topology(&self) -> &Topology {
        &self.topology
    }

    /// The radii of the conformal variables `u` (#V): `e^u` or `2 atanh(e^u)`.
    pub fn radii(&self, u: &[f64]) -> Vec<f64> {
        u.iter().map(|&x| radius(self.background, x)).collect()
    }

    /// The conformal variables of the radii `r` (#V): `log r` or `log tanh(r / 2)`.
    pub fn conformal_variables(&self, radii: &[f64]) -> Vec<f64> {
        radii
            .iter()
            .map(|&r| conformal_variable(self.background, r))
            .collect()
    }

    /// The edge lengths (#E, in the order of [`CirclePattern::edge_vertices`]) of the metric with
    /// conformal variables `u` (#V), by the cosine law of the background (equation in
    /// [`CirclePattern`]). Fails with [`ConformalError::CountMismatch`] if `u` is not #V long.
    pub fn edge_lengths(&self, u: &[f64]) -> Result<Vec<f64>, ConformalError> {
        self.check_variables(u)?;
        let r = self.radii(u);
        Ok(self.lengths_of_radii(&r))
    }

    pub(crate) fn lengths_of_radii(&self, r: &[f64]) -> Vec<f64> {
        self.edge_vertices
            .par_iter()
            .zip(&self.inversive)
            .map(|(&[i, j], &inv)| edge_length(self.background, r[i as usize], r[j as usize], inv))
            .collect()
    }

    /// Per-face lengths (`[f][c]` opposite corner `c`) and corner angles of the metric `u`, or
    /// the first face whose lengths violate the triangle inequality (or a radius that is not
    /// finite).
    pub(crate) fn face_state(&self, r: &[f64]) -> Result<FaceState, usize> {
        let edge = self.lengths_of_radii(r);
        let lengths: Vec<[f64; 3]> = self
            .face_edges
            .par_iter()
            .map(|fe| fe.map(|e| edge[e as usize]))
            .collect();
        let euclidean = self.background == Background::Euclidean;
        let angles: Vec<Option<[f64; 3]>> = lengths
            .par_iter()
            .map(|&l| {
                let a = corner_angles(self.background, l)?;
                // A flat triangle's angles add up to pi: closed to the last bit, so that their
                // rounding does not pile up (see `angle_sums`).
                Some(if euclidean { close_triangle(a) } else { a })
            })
            .collect();
        if let Some(f) = angles.iter().position(Option::is_none) {
            return Err(f);
        }
        Ok(FaceState {
            lengths,
            angles: angles.into_iter().flatten().collect(),
        })
    }

    /// Discrete Gaussian curvature (#V) of the metric with conformal variables `u`: the angle
    /// defect `K_i = 2 pi - sum theta_i` at an interior vertex and `pi - sum theta_i` (geodesic
    /// curvature of the boundary) at a boundary vertex (Chow and Luo 2003).
    ///
    /// Fails with [`ConformalError::CountMismatch`] if `u` is not #V long and with
    /// [`ConformalError::DegenerateFace`] naming the first face whose lengths violate the
    /// triangle inequality.
    pub fn curvatures(&self, u: &[f64]) -> Result<Vec<f64>, ConformalError> {
        self.check_variables(u)?;
        let state = self
            .face_state(&self.radii(u))
            .map_err(|face| ConformalError::DegenerateFace { face })?;
        Ok(self.curvatures_of(&state))
    }

    /// Angle defects of `state`, summed with compensation (see `angle_sums`).
    pub(crate) fn curvatures_of(&self, state: &FaceState) -> Vec<f64> {
        let base: Vec<f64> = self
            .boundary
            .iter()
            .map(|&b| if b { PI } else { 2.0 * PI })
            .collect();
        angle_defects(&base, &self.triangles, &state.angles)
    }

    /// Total area of the metric `u`: Euclidean triangle areas, or hyperbolic ones
    /// (`pi - angle sum`). By Gauss-Bonnet a closed hyperbolic surface with `K = 0` has area
    /// `-2 pi chi = 4 pi (g - 1)`.
    ///
    /// Fails as [`CirclePattern::curvatures`].
    pub fn total_area(&self, u: &[f64]) -> Result<f64, ConformalError> {
        self.check_variables(u)?;
        let state = self
            .face_state(&self.radii(u))
            .map_err(|face| ConformalError::DegenerateFace { face })?;
        Ok(state
            .lengths
            .iter()
            .zip(&state.angles)
            .map(|(&l, &a)| triangle_area(self.background, l, a))
            .sum())
    }

    /// Per face, the 3 by 3 block of `dK / du` (`[f][a][b] = -d theta_a / d u_b`).
    pub(crate) fn face_jacobians(&self, r: &[f64], state: &FaceState) -> Vec<[[f64; 3]; 3]> {
        (0..self.triangles.len())
            .into_par_iter()
            .map(|f| {
                let t = self.triangles[f];
                let rr = t.map(|v| r[v as usize]);
                let inv = self.face_edges[f].map(|e| self.inversive[e as usize]);
                let d =
                    angle_derivatives(self.background, rr, inv, state.lengths[f], state.angles[f]);
                d.map(|row| row.map(|x| -x))
            })
            .collect()
    }

    /// The Jacobian `dK / du` (#V by #V, symmetric) of the curvatures with respect to the
    /// conformal variables at `u`, the Hessian of the discrete Ricci energy: Euclidean
    /// `dK_i / du_j = -(h_ij,k / l_ij + h_ij,l / l_ij)` for an edge `ij` with the power-centre
    /// heights of its two triangles and zero row sums (a Laplacian with the power-diagram dual
    /// weights; Zhang, Guo, Zeng, Luo, Yau, Gu 2014), hyperbolic the analogous weights
    /// plus a positive diagonal (see the module documentation).
    ///
    /// Fails as [`CirclePattern::curvatures`].
    pub fn curvature_jacobian(
        &self,
        u: &[f64],
    ) -> Result<koebe_linalg::SparseMatrix, ConformalError> {
        self.check_variables(u)?;
        let r = self.radii(u);
        let state = self
            .face_state(&r)
            .map_err(|face| ConformalError::DegenerateFace { face })?;
        let blocks = self.face_jacobians(&r, &state);
        let mut builder = koebe_linalg::TripletBuilder::with_capacity(
            self.vertex_count,
            self.vertex_count,
            9 * blocks.len(),
        );
        for (t, b) in self.triangles.iter().zip(&blocks) {
            for a in 0..3 {
                for c in 0..3 {
                    builder.push(t[a] as usize, t[c] as usize, b[a][c]);
                }
            }
        }
        Ok(builder.build()?)
    }
}

/// Halfedge connectivity, with the mesh error converted.
fn connectivity(mesh: &TriMesh) -> Result<HalfedgeMesh, ConformalError> {
    Ok(HalfedgeMesh::new(mesh)?)
}

/// [`connectivity`], checking that `found` values (`what`) are one per edge.
fn connectivity_per_edge(
    mesh: &TriMesh,
    what: &'static str,
    found: usize,
) -> Result<HalfedgeMesh, ConformalError> {
    let halfedges = connectivity(mesh)?;
    check_count(what, halfedges.edge_count(), found)?;
    Ok(halfedges)
}

pub(crate) fn check_count(
    what: &'static str,
    expected: usize,
    found: usize,
) -> Result<(), ConformalError> {
    if expected == found {
        Ok(())
    } else {
        Err(ConformalError::CountMismatch {
            what,
            expected,
            found,
        })
    }
}

/// One value per edge from per-face-corner values (the first face side seen).
fn per_edge(halfedges: &HalfedgeMesh, face_lengths: &[[f64; 3]]) -> Vec<f64> {
    let mut out = vec![0.0; halfedges.edge_count()];
    for (fe, l) in halfedges.face_edges().iter().zip(face_lengths) {
        for c in 0..3 {
            out[fe[c] as usize] = l[c];
        }
    }
    out
}

fn initial_radii(
    mesh: &TriMesh,
    halfedges: &HalfedgeMesh,
    face_lengths: &[[f64; 3]],
    edge_lengths: &[f64],
    initial: &InitialRadii,
) -> Result<Vec<f64>, ConformalError> {
    let n = mesh.vertex_count();
    let radii = match initial {
        InitialRadii::ThirdOfShortestEdge => {
            let mut shortest = vec![f64::INFINITY; n];
            for (&[i, j], &l) in halfedges.edge_vertices().iter().zip(edge_lengths) {
                for v in [i as usize, j as usize] {
                    shortest[v] = shortest[v].min(l);
                }
            }
            shortest.iter().map(|&l| l / 3.0).collect()
        }
        InitialRadii::SmallestTangentLength => {
            let mut smallest = vec![f64::INFINITY; n];
            for (t, l) in mesh.triangles().iter().zip(face_lengths) {
                for c in 0..3 {
                    // Corner c touches the edges opposite c + 1 and c + 2.
                    let tangent = 0.5 * (l[(c + 1) % 3] + l[(c + 2) % 3] - l[c]);
                    let v = t[c] as usize;
                    smallest[v] = smallest[v].min(tangent);
                }
            }
            smallest
        }
        InitialRadii::Given(r) => {
            check_count("initial radii (one per vertex)", n, r.len())?;
            r.clone()
        }
    };
    if let Some(vertex) = radii
        .iter()
        .position(|&r: &f64| !(r > 0.0 && r.is_finite()))
    {
        return Err(ConformalError::InvalidVertex {
            vertex,
            role: "a circle centre",
            reason: format!(
                "its initial radius {} is not positive and finite",
                radii[vertex]
            ),
        });
    }
    Ok(radii)
}
