//! One module per subcommand.

pub mod generate;
pub mod pipe;
pub mod reconstruct;

use anyhow::Result;
use std::path::PathBuf;

/// Writes every output of a run atomically and all-or-nothing: when one cannot be written,
/// none is ([`cloudcurve::io::write_files_atomic`]); the
/// library's error names the path.
pub fn write_files(outputs: &[(PathBuf, Vec<u8>)]) -> Result<()> {
    Ok(cloudcurve::io::write_files_atomic(outputs)?)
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
