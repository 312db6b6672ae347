//! One module per subcommand: its clap arguments and its `run`.

pub mod bench;
pub mod check;
pub mod gen;
pub mod ground;
pub mod plan;
pub mod sim;
pub mod validate;
