//! The library's one error type. Every message is one line; the CLI prints it as
//! `error: <message>` and exits with code 2.

use thiserror::Error;

#[derive(Debug, Error)]
pub enum Error {
    /// A problem in a scene file (or built-in scene), located by line and field.
    #[error("{file}:{line}: {field}: {reason}")]
    Scene { file: String, line: usize, field: String, reason: String },
    /// A file that cannot be read or written.
    #[error("{path}: {reason}")]
    Io { path: String, reason: String },
    /// A bad option or argument (already formatted as `where: field: reason`).
    #[error("{0}")]
    Invalid(String),
}

impl Error {
    pub fn scene(file: &str, line: usize, field: impl Into<String>, reason: impl Into<String>) -> Self {
        Error::Scene { file: file.to_string(), line, field: field.into(), reason: reason.into() }
    }
}

pub type Result<T, E = Error> = std::result::Result<T, E>;
