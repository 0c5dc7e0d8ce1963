//! One module per subcommand.

pub mod convert;
pub mod disk;
pub mod info;
pub mod pictures;
pub mod repair;
