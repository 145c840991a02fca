//! The integration tests of the `cloudcurve` command, one binary (ripgrep's layout): every
//! module runs the built binary in scratch directories, as a user would. Run one module
//! with a filter, e.g. `cargo test --release -p cloudcurve-cli --test integration battery::`.

mod battery;
mod cli;
mod determinism;
mod graph;
mod help_defaults;
#[cfg(unix)]
mod interrupt;
mod util;
