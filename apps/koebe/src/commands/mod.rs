//! One module per subcommand.

pub mod convert;
pub mod demo;
pub mod disk;
pub mod info;
pub mod pictures;
pub mod repair;
pub mod sphere;
