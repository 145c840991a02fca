//! One module per subcommand.

pub mod generate;
pub mod pipe;
pub mod reconstruct;

use anyhow::{Context, Result};
use std::path::Path;

/// Writes `bytes` to `path` atomically (temporary file in the same directory, then rename).
pub fn write_file(path: &Path, bytes: &[u8]) -> Result<()> {
    cloudcurve::io::write_atomic(path, |w| w.write_all(bytes))
        .with_context(|| format!("writing {}", path.display()))
}
