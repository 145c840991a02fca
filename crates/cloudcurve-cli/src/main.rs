//! The `cloudcurve` command.
fn main() {}
