//! Errors of the routing toolkit, naming the node, edge, ring or line at fault.

use koebe_conformal::ConformalError;
use koebe_mesh::MeshError;
use thiserror::Error;

/// What went wrong in building, embedding or routing a network.
#[derive(Clone, Debug, Error, PartialEq)]
pub enum RouteError {
    /// A field file that cannot be read: `source` names the file, `line` the line (1-based; 0
    /// when the whole file is at fault).
    #[error("{source_name}, line {line}: {reason}")]
    Parse {
        /// The file or text being read.
        source_name: String,
        /// The line at fault (1-based), 0 for the whole text.
        line: usize,
        /// What is wrong there.
        reason: String,
    },
    /// A field polygon that is not a valid polygon with holes (a ring that crosses itself, a
    /// hole outside the field or crossing it, too few points).
    #[error("field {ring}: {reason}")]
    InvalidField {
        /// The ring at fault: "outer boundary" or "hole K" (1-based, in file order).
        ring: String,
        /// What is wrong with it.
        reason: String,
    },
    /// An edge of a network file that names a node the file does not define.
    #[error("{source_name}, line {line}: edge names node '{node}', which is not among the {nodes} nodes defined")]
    MissingNode {
        /// The file.
        source_name: String,
        /// The line of the edge (1-based).
        line: usize,
        /// The node name as written.
        node: String,
        /// How many nodes the file defines.
        nodes: usize,
    },
    /// The radio graph is not connected: packets between its components cannot be delivered.
    #[error("the network is disconnected: {components} components; node {isolated} (in a component of {size} nodes) cannot reach node {reference} (in the largest, of {largest} nodes)")]
    Disconnected {
        /// Number of connected components.
        components: usize,
        /// A node outside the largest component.
        isolated: usize,
        /// The size of that node's component.
        size: usize,
        /// A node of the largest component.
        reference: usize,
        /// The size of the largest component.
        largest: usize,
    },
    /// Two nodes at the same position (the triangulation and the routing need distinct
    /// positions).
    #[error("nodes {first} and {second} share the position ({x}, {y})")]
    DuplicatePosition {
        /// The first node.
        first: usize,
        /// The second node.
        second: usize,
        /// The shared x coordinate.
        x: f64,
        /// The shared y coordinate.
        y: f64,
    },
    /// The triangulated network is not a disk with holes, or one of its boundary cycles cannot
    /// be closed into a simple loop.
    #[error("the network's triangulation: {0}")]
    Surface(String),
    /// A deployment, radio model or routing option outside its range.
    #[error("invalid argument: {0}")]
    InvalidArgument(String),
    /// A node index out of range.
    #[error("node {node} does not exist: the network has {nodes} nodes")]
    NodeOutOfRange {
        /// The index given.
        node: usize,
        /// The number of nodes.
        nodes: usize,
    },
    /// A failure of the conformal map or flow used for the virtual coordinates.
    #[error("virtual coordinates: {0}")]
    Conformal(#[from] ConformalError),
    /// A failure of the mesh checks.
    #[error("mesh: {0}")]
    Mesh(#[from] MeshError),
}
