//! The surface value every map takes: a mesh read, paired and classified once.
//!
//! A [`Surface`] holds the triangle mesh, its halfedge connectivity and its topology, so a map
//! never pairs sides or counts loops again, and one topology gate ([`Surface::require`]) words
//! every mismatch the same way, naming what the surface is and which command fits it:
//! "disk map needs genus 0 with one boundary loop; this mesh has genus 0, 0 boundary loops,
//! 1 component: it is a closed genus-0 surface, try `koebe sphere`" (DESIGN section 2).
//!
//! Maps accept anything that is [`AsSurface`]: a [`Surface`] (nothing is recomputed) or a plain
//! [`TriMesh`] (paired on the spot), so a caller that maps one mesh several times builds the
//! surface once.

use crate::connectivity::HalfedgeMesh;
use crate::error::MeshError;
use crate::topology::{require, Topology, TopologyRequirement};
use crate::trimesh::TriMesh;
use std::borrow::Cow;
use std::fmt;

/// A manifold, consistently oriented triangle mesh with its halfedges and topology, built once.
///
/// Unreferenced vertices are kept (per-vertex overlays index by vertex id); the topology counts
/// them as isolated.
#[derive(Clone, Debug)]
pub struct Surface<'a> {
    mesh: Cow<'a, TriMesh>,
    halfedges: HalfedgeMesh,
    topology: Topology,
}

impl<'a> Surface<'a> {
    /// Pairs the sides of `mesh` and computes its topology, borrowing the mesh.
    ///
    /// # Errors
    /// The [`MeshError`] of [`HalfedgeMesh::new`] naming the non-manifold edge or vertex, the
    /// repeated vertex or the pair of inconsistently oriented faces.
    pub fn new(mesh: &'a TriMesh) -> Result<Self, MeshError> {
        Self::build(Cow::Borrowed(mesh))
    }

    /// [`Surface::new`], taking ownership of the mesh.
    pub fn from_mesh(mesh: TriMesh) -> Result<Surface<'static>, MeshError> {
        Surface::build(Cow::Owned(mesh))
    }

    fn build(mesh: Cow<'a, TriMesh>) -> Result<Self, MeshError> {
        let halfedges = HalfedgeMesh::new(&mesh)?;
        let topology = Topology::from_halfedges(&halfedges);
        Ok(Self {
            mesh,
            halfedges,
            topology,
        })
    }

    /// The mesh.
    pub fn mesh(&self) -> &TriMesh {
        &self.mesh
    }

    /// The halfedge connectivity.
    pub fn halfedges(&self) -> &HalfedgeMesh {
        &self.halfedges
    }

    /// The topology: boundary loops (surface on their left), components, Euler characteristic,
    /// genus.
    pub fn topology(&self) -> &Topology {
        &self.topology
    }

    /// What kind of surface this is, for messages and for choosing a map.
    pub fn kind(&self) -> SurfaceKind {
        SurfaceKind::of(&self.topology)
    }

    /// The topology gate: checks that the surface is connected with the genus and boundary loops
    /// `need` asks for; `map` names the map for the message ("disk map").
    ///
    /// # Errors
    /// [`TopologyMismatch`], whose message says what was needed, what the mesh has, what kind of
    /// surface it is and which command fits it.
    pub fn require(
        &self,
        need: &TopologyRequirement,
        map: &'static str,
    ) -> Result<(), TopologyMismatch> {
        check_requirement(&self.topology, need, map)
    }
}

/// Checks `topology` against `need` for the map named `map`, as [`Surface::require`] does.
///
/// # Errors
/// [`TopologyMismatch`] naming the requirement, what was found and the command that fits.
pub fn check_requirement(
    topology: &Topology,
    need: &TopologyRequirement,
    map: &'static str,
) -> Result<(), TopologyMismatch> {
    match require(topology, need, map) {
        Ok(()) => Ok(()),
        Err(_) => Err(TopologyMismatch {
            map,
            need: need.clone(),
            found: topology.describe(),
            kind: SurfaceKind::of(topology),
        }),
    }
}

/// Input that a map can take: a [`Surface`] as it is, or a [`TriMesh`] paired on the spot.
pub trait AsSurface {
    /// The surface, borrowed when it already is one.
    ///
    /// # Errors
    /// As [`Surface::new`].
    fn as_surface(&self) -> Result<Cow<'_, Surface<'_>>, MeshError>;

    /// The triangle mesh, for messages about an input that is not a surface.
    fn mesh(&self) -> &TriMesh;
}

impl AsSurface for TriMesh {
    fn as_surface(&self) -> Result<Cow<'_, Surface<'_>>, MeshError> {
        Surface::new(self).map(Cow::Owned)
    }

    fn mesh(&self) -> &TriMesh {
        self
    }
}

impl AsSurface for Surface<'_> {
    fn as_surface(&self) -> Result<Cow<'_, Surface<'_>>, MeshError> {
        // A `Surface<'a>` is a `Surface<'b>` for any shorter `'b` (covariance); borrow it as one.
        Ok(Cow::Borrowed(self))
    }

    fn mesh(&self) -> &TriMesh {
        &self.mesh
    }
}

/// The surface kinds Koebe's maps are organized by (DESIGN section 4), from the topology.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum SurfaceKind {
    /// Genus 0, one boundary loop.
    Disk,
    /// Genus 0, closed.
    Sphere,
    /// Genus 0, two boundary loops.
    Annulus,
    /// Genus 0 with three or more boundary loops.
    PlanarDomain {
        /// Number of boundary loops.
        boundary_loops: usize,
    },
    /// Genus 1, closed.
    Torus,
    /// Closed, genus 2 or more.
    HigherGenus {
        /// The genus.
        genus: i64,
    },
    /// Genus 1 or more with boundary.
    BorderedHigherGenus {
        /// The genus.
        genus: i64,
        /// Number of boundary loops.
        boundary_loops: usize,
    },
    /// More than one connected component.
    SeveralComponents {
        /// Number of components.
        components: usize,
    },
    /// Not a manifold, or not orientable, or with a genus that cannot be named.
    Irregular,
}

impl SurfaceKind {
    /// The kind of a surface with this topology.
    pub fn of(topology: &Topology) -> Self {
        if topology.components > 1 {
            return Self::SeveralComponents {
                components: topology.components,
            };
        }
        let loops = topology.boundary_loops.len();
        match (topology.manifold && topology.orientable, topology.genus) {
            (true, Some(0)) => match loops {
                0 => Self::Sphere,
                1 => Self::Disk,
                2 => Self::Annulus,
                n => Self::PlanarDomain { boundary_loops: n },
            },
            (true, Some(1)) if loops == 0 => Self::Torus,
            (true, Some(g)) if g >= 1 && loops == 0 => Self::HigherGenus { genus: g },
            (true, Some(g)) if g >= 1 => Self::BorderedHigherGenus {
                genus: g,
                boundary_loops: loops,
            },
            _ => Self::Irregular,
        }
    }

    /// "a topological disk", "a closed genus-0 surface", "a genus-0 surface with 4 boundary
    /// loops", ...
    pub fn describe(&self) -> String {
        match *self {
            Self::Disk => "a topological disk".into(),
            Self::Sphere => "a closed genus-0 surface".into(),
            Self::Annulus => "a topological annulus".into(),
            Self::PlanarDomain { boundary_loops } => {
                format!("a genus-0 surface with {boundary_loops} boundary loops")
            }
            Self::Torus => "a closed genus-1 surface".into(),
            Self::HigherGenus { genus } => format!("a closed genus-{genus} surface"),
            Self::BorderedHigherGenus {
                genus,
                boundary_loops,
            } => format!(
                "a genus-{genus} surface with {boundary_loops} boundary loop{}",
                if boundary_loops == 1 { "" } else { "s" }
            ),
            Self::SeveralComponents { components } => {
                format!("a mesh of {components} separate pieces")
            }
            Self::Irregular => "not a connected orientable manifold".into(),
        }
    }

    /// The commands that take a surface of this kind, best fit first (empty when no map takes it
    /// as it is).
    pub fn commands(&self) -> &'static [&'static str] {
        match self {
            Self::Disk => &["koebe disk", "koebe rectangle"],
            Self::Sphere => &["koebe sphere", "koebe flatten"],
            Self::Annulus => &["koebe annulus", "koebe rectangle --tube"],
            Self::PlanarDomain { .. } => &["koebe circle-domain", "koebe slit"],
            Self::Torus => &["koebe torus", "koebe flatten"],
            Self::HigherGenus { .. } => &["koebe hyperbolic"],
            Self::BorderedHigherGenus { .. } => &[],
            Self::SeveralComponents { .. } | Self::Irregular => &["koebe repair"],
        }
    }

    /// "it is a closed genus-0 surface, try `koebe sphere`": what the surface is and what to run.
    pub fn hint(&self) -> String {
        let what = self.describe();
        match (self, self.commands()) {
            (Self::SeveralComponents { .. }, _) => {
                format!("it is {what}: `koebe repair` keeps the largest")
            }
            (Self::Irregular, _) => format!("it is {what}: try `koebe repair`"),
            (_, []) => format!("it is {what}, which no map of Koebe takes as it is"),
            (_, [one]) => format!("it is {what}, try `{one}`"),
            (_, [first, rest @ ..]) => format!(
                "it is {what}, try `{first}` (or {})",
                rest.iter()
                    .map(|c| format!("`{c}`"))
                    .collect::<Vec<_>>()
                    .join(", ")
            ),
        }
    }
}

/// A map asked of a surface of the wrong topology (the typed failure of [`Surface::require`]).
#[derive(Clone, Debug, PartialEq)]
pub struct TopologyMismatch {
    /// The map that was asked for ("disk map").
    pub map: &'static str,
    /// What it needs.
    pub need: TopologyRequirement,
    /// What the mesh has, as [`Topology::describe`] says it.
    pub found: String,
    /// What kind of surface it is.
    pub kind: SurfaceKind,
}

impl fmt::Display for TopologyMismatch {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(
            f,
            "{} needs a connected orientable manifold of {}; this mesh has {}: {}",
            self.map,
            self.need.describe(),
            self.found,
            self.kind.hint()
        )
    }
}

impl std::error::Error for TopologyMismatch {}

#[cfg(test)]
mod tests {
    use super::*;

    /// The boundary of a tetrahedron (a closed genus-0 surface), and the same with one face
    /// removed (a disk).
    fn tetrahedron(open: bool) -> TriMesh {
        let positions = vec![
            [0.0, 0.0, 0.0],
            [1.0, 0.0, 0.0],
            [0.0, 1.0, 0.0],
            [0.0, 0.0, 1.0],
        ];
        let mut triangles = vec![[0, 2, 1], [0, 1, 3], [1, 2, 3], [0, 3, 2]];
        if open {
            triangles.pop();
        }
        TriMesh::new(positions, triangles).unwrap()
    }

    #[test]
    fn the_gate_names_the_kind_and_the_command_that_fits() {
        let closed = tetrahedron(false);
        let surface = Surface::new(&closed).unwrap();
        assert_eq!(surface.kind(), SurfaceKind::Sphere);
        assert!(surface
            .require(&TopologyRequirement::sphere(), "sphere map")
            .is_ok());
        let err = surface
            .require(&TopologyRequirement::disk(), "disk map")
            .unwrap_err();
        assert_eq!(
            err.to_string(),
            "disk map needs a connected orientable manifold of genus 0 with one boundary loop; \
             this mesh has genus 0, 0 boundary loops, 1 component: it is a closed genus-0 \
             surface, try `koebe sphere` (or `koebe flatten`)"
        );
        assert_eq!(err.kind, SurfaceKind::Sphere);
        let open = tetrahedron(true);
        let disk = Surface::from_mesh(open).unwrap();
        assert_eq!(disk.kind(), SurfaceKind::Disk);
        assert_eq!(disk.topology().boundary_loops.len(), 1);
        assert_eq!(disk.halfedges().face_count(), 3);
    }

    #[test]
    fn kinds_follow_genus_loops_and_components() {
        let closed = tetrahedron(false);
        let mut topology = Surface::new(&closed).unwrap().topology().clone();
        topology.genus = Some(3);
        assert_eq!(
            SurfaceKind::of(&topology),
            SurfaceKind::HigherGenus { genus: 3 }
        );
        assert_eq!(SurfaceKind::of(&topology).commands(), &["koebe hyperbolic"]);
        topology.components = 2;
        assert_eq!(
            SurfaceKind::of(&topology).hint(),
            "it is a mesh of 2 separate pieces: `koebe repair` keeps the largest"
        );
        topology.components = 1;
        topology.boundary_loops = vec![vec![0, 1, 2]];
        topology.genus = Some(1);
        assert_eq!(
            SurfaceKind::of(&topology).hint(),
            "it is a genus-1 surface with 1 boundary loop, which no map of Koebe takes as it is"
        );
    }

    #[test]
    fn a_non_manifold_mesh_is_refused_with_the_edge_named() {
        // Three faces on the edge (0, 1).
        let positions = vec![
            [0.0, 0.0, 0.0],
            [1.0, 0.0, 0.0],
            [0.0, 1.0, 0.0],
            [0.0, -1.0, 0.0],
            [0.0, 0.0, 1.0],
        ];
        let mesh = TriMesh::new(positions, vec![[0, 1, 2], [1, 0, 3], [0, 1, 4]]).unwrap();
        let err = Surface::new(&mesh).unwrap_err().to_string();
        assert!(err.contains("edge"), "{err}");
    }

    #[test]
    fn either_input_serves_a_map() {
        fn loops(input: &impl AsSurface) -> usize {
            assert_eq!(input.mesh().face_count(), 3);
            input.as_surface().unwrap().topology().boundary_loops.len()
        }
        let open = tetrahedron(true);
        let surface = Surface::new(&open).unwrap();
        assert_eq!(loops(&open), 1);
        assert_eq!(loops(&surface), 1);
        assert!(matches!(surface.as_surface().unwrap(), Cow::Borrowed(_)));
    }
}
