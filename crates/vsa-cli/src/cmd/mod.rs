//! One module per subcommand: its arguments, its run function, its text output.

pub mod analyze;
pub mod atlas;
pub mod batch;
pub mod finger;
pub mod fk;
pub mod info;
pub mod optimize;
pub mod place;
pub mod stiffness;
pub mod view;
