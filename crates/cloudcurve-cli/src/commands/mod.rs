//! One module per subcommand.

pub mod generate;
pub mod pipe;
pub mod reconstruct;

use anyhow::Result;
use std::path::Path;

/// Writes `bytes` to `path` atomically (temporary file in the same directory, then rename).
/// The library's error already names the path.
pub fn write_file(path: &Path, bytes: &[u8]) -> Result<()> {
    Ok(cloudcurve::io::write_atomic(path, |w| w.write_all(bytes))?)
}

/// A library error about the points of `source_name`, prefixed with the file name so the
/// message says which input it is about; parameter errors name the parameter instead and
/// are left as they are.
pub fn about_input(err: cloudcurve::Error, source_name: &str) -> anyhow::Error {
    match err {
        cloudcurve::Error::InvalidParameter { .. } => err.into(),
        err => anyhow::Error::new(err).context(source_name.to_owned()),
    }
}
