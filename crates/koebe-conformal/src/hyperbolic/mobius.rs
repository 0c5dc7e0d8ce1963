//! Orientation-preserving isometries of the Poincare disk: [`DiskMobius`], from the shared
//! complex-number and Mobius module of `koebe-discrete`.

pub use koebe_discrete::mobius::DiskMobius;
