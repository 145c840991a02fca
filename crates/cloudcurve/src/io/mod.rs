//! (in progress)

/// An input file could not be read.
#[derive(Debug, thiserror::Error)]
#[error("{source_name}: {message}")]
pub struct ReadError {
    /// The file name (or `<stdin>`).
    pub source_name: String,
    /// What went wrong.
    pub message: String,
}
