//! Quasiconformal maps for Koebe (layer 3; DESIGN section 4, "Quasiconformal maps" and
//! "Registration").
//!
//! - [`beltrami`]: Beltrami coefficients `mu = f_zbar / f_z` of piecewise linear maps (between
//!   planar meshes, of a surface map through conformal parameterizations), the dilatation
//!   `K = (1 + |mu|) / (1 - |mu|)`, and the composition and inversion rules.
//! - [`lbs`]: the Linear Beltrami Solver (Lui, Lam, Yau, Gu), the map with a prescribed `mu`
//!   under point constraints (Dirichlet boundary, landmarks) or on a rectangle whose sides slide
//!   along their lines; [`BeltramiSolver`] keeps one symbolic factorization across iterations.
//! - [`teichmuller`]: Teichmuller (extremal) maps with landmarks by the QC iteration, with a
//!   progress callback and a report of `k`, the Teichmuller distance, folds per iteration and the
//!   spread of `|mu|`.
//! - [`register`]: landmark registration of two disk-like surfaces (inner holes closed by
//!   [`holes`]) through the unit disk, with a thin-plate spline baseline ([`tps`]).
//! - [`sphere`]: landmark point and curve registration of two closed genus-0 surfaces (cortices)
//!   through the unit sphere, in one stereographic chart with an identity cap.
//! - [`image_registration`]: landmark and intensity registration of two grey images on a
//!   triangulated image grid, coarse to fine, a demons step turned into a chopped, smoothed `mu`
//!   and solved with the landmarks fixed (QCIR).
//! - [`synthetic`]: deformations with a known correspondence (a face's jaw opening and smile),
//!   to measure registrations against the truth.

pub mod beltrami;
pub mod error;
pub mod features;
pub mod holes;
pub mod image_registration;
pub mod lbs;
pub mod register;
pub mod sphere;
mod spherical;
pub mod synthetic;
pub mod teichmuller;
pub mod tps;

pub use beltrami::{
    beltrami_coefficient, compose_beltrami, dilatation, inverse_beltrami, teichmuller_distance,
    wirtinger_derivatives, Wirtinger,
};
pub use error::QcError;
pub use features::{FeatureOptions, FeaturePair, FeatureReport};
pub use image_registration::{
    register_images, GreyImage, ImageLandmark, ImageRegistration, ImageRegistrationOptions,
    ImageRegistrationReport,
};
pub use koebe_linalg::Complex64;
pub use lbs::{linear_beltrami_solve, BeltramiSolver, MapConstraints};
pub use register::{
    register_disk, resample_overlay, DiskRegistration, Registration, RegistrationOptions,
    RegistrationPrior, RegistrationReport,
};
pub use sphere::{
    register_sphere, register_sphere_with_features, CurvePair, SphereRegistration,
    SphereRegistrationOptions, SphereRegistrationReport,
};
pub use teichmuller::{
    teichmuller_iterate, teichmuller_map, BeltramiMeasures, TeichmullerMap, TeichmullerOptions,
    TeichmullerProgress, TeichmullerReport,
};
pub use tps::ThinPlateSpline;
