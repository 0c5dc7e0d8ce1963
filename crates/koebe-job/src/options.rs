//! The options of each map command: the command-line flags by their long names (`-` written `_`),
//! with the command line's defaults. With the `clap` feature the same types are the flags of the
//! `koebe` program, so a job and a command line cannot disagree on a name or a default.

use serde::{Deserialize, Serialize};
use std::path::PathBuf;

/// Declares a value enum: serde names in lowercase (as clap spells single words), a default.
macro_rules! value_enum {
    ($(#[$meta:meta])* $name:ident { $($(#[$vmeta:meta])* $variant:ident => $text:literal),+ $(,)? } default $default:ident) => {
        $(#[$meta])*
        #[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
        #[cfg_attr(feature = "clap", derive(clap::ValueEnum))]
        #[serde(rename_all = "kebab-case")]
        pub enum $name {
            $($(#[$vmeta])* $variant),+
        }

        impl $name {
            /// The name as on the command line and in reports.
            pub fn name(self) -> &'static str {
                match self {
                    $(Self::$variant => $text),+
                }
            }
        }

        impl Default for $name {
            fn default() -> Self {
                Self::$default
            }
        }

        impl std::fmt::Display for $name {
            fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
                f.write_str(self.name())
            }
        }
    };
}

value_enum! {
    /// The disk map method.
    Method {
        /// Harmonic map with uniform weights, boundary on the unit circle (Tutte; bijective).
        Tutte => "tutte",
        /// Harmonic map with cotan weights, boundary on the unit circle.
        Harmonic => "harmonic",
        /// Least squares conformal map with two pinned boundary vertices.
        Lscm => "lscm",
        /// Spectral conformal parameterization (free boundary).
        Scp => "scp",
        /// Boundary first flattening (free boundary, disk, polygon or prescribed angles).
        Bff => "bff",
        /// Area-preserving (or, with `--curvature`, curvature-sensitive) map onto the unit disk:
        /// BFF onto the disk, then semi-discrete optimal transport (Gu, Luo, Sun, Yau 2016).
        AreaPreserving => "area-preserving",
    } default Bff
}

/// `disk`: conformal map of a topological disk to the plane.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "clap", derive(clap::Args))]
#[serde(default, deny_unknown_fields)]
pub struct Disk {
    /// The method.
    #[cfg_attr(feature = "clap", arg(long, value_enum, default_value_t))]
    pub method: Method,
    /// The boundary: `free`, `disk`, `polygon:FILE` (lines `vertex x y`: the boundary vertex mapped to
    /// each polygon corner, counter-clockwise) or `angles:FILE` (lines `vertex degrees`: exterior
    /// angles at boundary vertices, summing to 360) or `rectangle` (right angles at the four
    /// boundary vertices a quarter of the boundary length apart). Default: the method's own (disk
    /// for tutte and harmonic, free otherwise).
    #[cfg_attr(feature = "clap", arg(long))]
    pub boundary: Option<String>,
    /// `area-preserving` only: the weight of the absolute Gaussian curvature measure against the
    /// area measure (both normalized), for a curvature-sensitive map; default 0 (area-preserving).
    #[cfg_attr(feature = "clap", arg(long))]
    pub curvature: Option<f64>,
}

value_enum! {
    /// The refinement of a sphere map after its linear map.
    Refine {
        /// The linear map only.
        None => "none",
        /// Harmonic energy descent on the sphere (minimizes the conformal energy).
        Conformal => "conformal",
        /// Angle-based refinement (minimizes the corner angle errors of the chordal triangles).
        Angles => "angles",
    } default Conformal
}

value_enum! {
    /// The Mobius normalization of a sphere map.
    Center {
        /// Mobius-normalize so that the area-weighted centroid is at the origin.
        Area => "area",
        /// No normalization.
        None => "none",
    } default Area
}

/// `sphere`: conformal map of a closed genus-0 surface onto the unit sphere.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "clap", derive(clap::Args))]
#[serde(default, deny_unknown_fields)]
pub struct Sphere {
    /// Refinement after the linear map.
    #[cfg_attr(feature = "clap", arg(long, value_enum, default_value_t))]
    pub refine: Refine,
    /// Mobius normalization.
    #[cfg_attr(feature = "clap", arg(long, value_enum, default_value_t))]
    pub center: Center,
    /// Landmarks: lines `vertex x y z` (target points on the sphere); three or more.
    #[cfg_attr(feature = "clap", arg(long))]
    pub landmarks: Option<PathBuf>,
    /// Per-vertex overlay (FreeSurfer curv, GIfTI shape or text) to show on the sphere in a second
    /// picture, written beside `--png` as `<name>.overlay.png`.
    #[cfg_attr(feature = "clap", arg(long, requires = "png"))]
    pub overlay: Option<PathBuf>,
}

/// `annulus`: conformal map of a topological annulus onto `{r < |z| < 1}`.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "clap", derive(clap::Args))]
#[serde(default, deny_unknown_fields)]
pub struct Annulus {
    /// Which boundary loop goes to the unit circle: 0 or 1, as `koebe info` numbers them
    /// (default: the longer loop).
    #[cfg_attr(feature = "clap", arg(long))]
    pub outer_loop: Option<usize>,
}

/// `rectangle`: conformal map of a disk with four corners, or of a tube cut along a seam, onto a
/// rectangle.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "clap", derive(clap::Args))]
#[serde(default, deny_unknown_fields)]
pub struct Rectangle {
    /// The boundary vertices `a,b,c,d` that become the rectangle's corners, in the order of the
    /// boundary loop (surface on the left): side (a, b) goes to the bottom. `auto` picks four
    /// boundary vertices a quarter of the boundary length apart.
    #[cfg_attr(
        feature = "clap",
        arg(long, required_unless_present = "tube", conflicts_with = "tube")
    )]
    pub corners: Option<String>,
    /// Cut the tube open along the shortest edge path between its two loops and map it onto a
    /// rectangle: the loops become the left and right sides, the two sides of the seam the bottom
    /// and top. The output is the tube re-cut along a straight line of the map (faces split there),
    /// so its image is exactly the rectangle.
    #[cfg_attr(feature = "clap", arg(long))]
    pub tube: bool,
}

/// `circle-domain`: conformal map of a genus-0 surface with several boundary loops onto a circle
/// domain.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "clap", derive(clap::Args))]
#[serde(default, deny_unknown_fields)]
pub struct CircleDomain {
    /// Which boundary loop goes to the unit circle, as `koebe info` numbers them (default: the
    /// longest loop).
    #[cfg_attr(feature = "clap", arg(long))]
    pub outer_loop: Option<usize>,
}

value_enum! {
    /// The slit domain.
    SlitKind {
        /// Onto the unit disk minus a concentric disk and arcs of circles centred at 0.
        Circular => "circular",
        /// The logarithm of the circular map, on the surface cut along a seam from the inner loop to
        /// the outer one: a rectangle of height 2 pi minus vertical segments.
        Parallel => "parallel",
    } default Circular
}

/// `slit`: conformal map of a genus-0 surface with several boundary loops onto a circular or
/// parallel slit domain.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "clap", derive(clap::Args))]
#[serde(deny_unknown_fields)]
pub struct Slit {
    /// Which slit domain.
    #[cfg_attr(feature = "clap", arg(long, value_enum))]
    pub kind: SlitKind,
    /// Which boundary loop goes to the unit circle (the right side of the rectangle), as
    /// `koebe info` numbers them (default: the longest loop).
    #[cfg_attr(feature = "clap", arg(long))]
    #[serde(default)]
    pub outer_loop: Option<usize>,
    /// Which boundary loop goes to the inner circle (the left side of the rectangle); default:
    /// the first loop other than the outer one.
    #[cfg_attr(feature = "clap", arg(long))]
    #[serde(default)]
    pub inner_loop: Option<usize>,
}

value_enum! {
    /// Which cut of a torus the map output holds.
    TorusDomain {
        /// The surface cut open along its tree-cotree cut graph: the original vertices first (one
        /// copy each), then the extra copies of cut vertices; the image is a fundamental domain of
        /// the lattice of arbitrary shape.
        Cut => "cut",
        /// The surface re-cut along the two lattice lines through vertex 0 (faces split there): the
        /// image is exactly the parallelogram spanned by 1 and tau.
        Parallelogram => "parallelogram",
    } default Cut
}

/// `torus`: conformal map of a closed genus-1 surface onto a flat torus `C / (Z + tau Z)`.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "clap", derive(clap::Args))]
#[serde(default, deny_unknown_fields)]
pub struct Torus {
    /// Which cut of the torus the output holds.
    #[cfg_attr(feature = "clap", arg(long, value_enum, default_value_t))]
    pub domain: TorusDomain,
}

/// `hyperbolic`: hyperbolic uniformization of a closed surface of genus at least 2 (no options).
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "clap", derive(clap::Args))]
#[serde(default, deny_unknown_fields)]
pub struct Hyperbolic {}

/// `flatten`: a flat metric with few cone singularities, cut through the cones and laid out.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "clap", derive(clap::Args))]
#[serde(default, deny_unknown_fields)]
pub struct Flatten {
    /// The cones: `none` (a disk flattened with minimal area distortion, boundary free; a torus
    /// onto its flat torus), `auto:N` (N cones placed greedily where the flattening stretches
    /// most; on a sphere N >= 3 seeded far apart, on a torus in pairs of opposite curvature
    /// kept only where they lower the area distortion) or a FILE with one `VERTEX CURVATURE` line
    /// per cone (0-based interior vertex, curvature `2 pi - cone angle` in radians, or as a
    /// multiple of pi written `0.5pi`, `1/2pi`, `pi`, `-pi`; `#` starts a comment). The cones of a
    /// closed genus-0 surface sum to 4 pi.
    #[cfg_attr(feature = "clap", arg(long, default_value = "none"))]
    pub cones: String,
    /// Round the curvatures of `auto` cones to multiples of pi/2 (cones that suit quad meshes).
    #[cfg_attr(feature = "clap", arg(long))]
    pub quarter_turns: bool,
    /// How a surface is flattened with its cones (a disk, a closed genus-0 surface, a torus):
    /// `auto` (linear, by boundary first flattening), `bff` (the same) or `cetm` (the
    /// discretely conformal flat cone metric by CETM's Newton iterations, slower).
    #[cfg_attr(feature = "clap", arg(long, default_value = "auto"))]
    pub method: FlattenMethod,
}

impl Default for Flatten {
    fn default() -> Self {
        Self {
            cones: "none".to_string(),
            quarter_turns: false,
            method: FlattenMethod::Auto,
        }
    }
}

value_enum! {
    /// How `flatten` flattens a surface with cones (a disk, a closed genus-0 surface, a torus).
    FlattenMethod {
        /// Boundary first flattening (linear), as `bff`.
        Auto => "auto",
        /// Boundary first flattening with cones (Sawhney and Crane 2017): linear solves.
        Bff => "bff",
        /// CETM (Springborn, Schroder and Pinkall 2008): the discretely conformal flat cone metric.
        Cetm => "cetm",
    } default Auto
}

value_enum! {
    /// A curvature flow.
    Flow {
        /// Discrete Yamabe flow: vertex scaling (CETM) with intrinsic Delaunay Ptolemy flips.
        Yamabe => "yamabe",
        /// Circle packing Ricci flow on the input triangulation.
        Packing => "packing",
    } default Yamabe
}

value_enum! {
    /// The circle pattern of a circle packing flow.
    Scheme {
        /// Tangent circles (inversive distance 1), radii started at half the shortest edge at each
        /// vertex.
        Tangency => "tangency",
        /// Thurston's overlapping circles: radii the shortest edge at each vertex over sqrt 2, the
        /// intersection angle of each edge fitted to the mesh (in [0, pi/2]).
        Thurston => "thurston",
        /// Inversive distance circles fitted to the mesh's edge lengths exactly (radii a third of
        /// the shortest edge at each vertex).
        Inversive => "inversive",
    } default Tangency
}

/// `ricci`: curvature flow to a prescribed curvature, laid out.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "clap", derive(clap::Args))]
#[serde(deny_unknown_fields)]
pub struct Ricci {
    /// The target curvature: `flat` (a disk, boundary scale fixed: minimal area distortion; or a
    /// closed torus), `sphere` (a closed genus-0 surface onto the unit sphere), `hyperbolic` (a
    /// closed surface of genus >= 2, curvature -1) or a FILE with one target curvature per
    /// vertex, one value a line in vertex order (Gaussian curvature `2 pi - angle sum` inside,
    /// geodesic curvature `pi - angle sum` on the boundary; radians, or multiples of pi written
    /// `0.5pi`, `1/2pi`; `#` starts a comment). A FILE target must sum to 2 pi chi
    /// (Gauss-Bonnet).
    #[cfg_attr(feature = "clap", arg(long))]
    pub target: String,
    /// The flow.
    #[cfg_attr(feature = "clap", arg(long, value_enum, default_value_t))]
    #[serde(default)]
    pub flow: Flow,
    /// The circle pattern of `--flow packing`.
    #[cfg_attr(feature = "clap", arg(long, value_enum, default_value_t))]
    #[serde(default)]
    pub scheme: Scheme,
}
