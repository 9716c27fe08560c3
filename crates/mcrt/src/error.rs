//! The library's one error type. Every message is one line; the CLI prints it as
//! `error: <message>` and exits with code 2.

use std::borrow::Cow;
use thiserror::Error;

#[derive(Debug, Error)]
pub enum Error {
    /// A problem in a scene file (or built-in scene), located by line and field.
    #[error("{}:{line}: {}: {}", one_line(.file), one_line(.field), one_line(.reason))]
    Scene { file: String, line: usize, field: String, reason: String },
    /// A file that cannot be read or written.
    #[error("{}: {}", one_line(.path), one_line(.reason))]
    Io { path: String, reason: String },
    /// A bad option or argument (already formatted as `where: field: reason`).
    #[error("{}", one_line(.0))]
    Invalid(String),
}

/// `s` with each control character (line breaks among them) written as an escape such as
/// `\n`: names, keys and values quoted from a file can hold any character, and a message
/// must stay on one line whatever it quotes.
fn one_line(s: &str) -> Cow<'_, str> {
    if !s.chars().any(char::is_control) {
        return Cow::Borrowed(s);
    }
    Cow::Owned(s.chars().map(|c| if c.is_control() { c.escape_debug().to_string() } else { c.to_string() }).collect())
}

impl Error {
    pub fn scene(file: &str, line: usize, field: impl Into<String>, reason: impl Into<String>) -> Self {
        Error::Scene { file: file.to_string(), line, field: field.into(), reason: reason.into() }
    }
}

pub type Result<T, E = Error> = std::result::Result<T, E>;
