//! The library's one error type. Every message is one line; the CLI prints it as
//! `error: <message>` and exits with code 2.
//!
//! The library names the settings of a render ([`Setting`]: `threads`, `spp`, …), never a
//! front end's spelling of them: an [`Error::Setting`] says which setting is wrong, and its
//! reason is a [`Text`] whose references to settings a front end spells its own way (the
//! CLI as its flags, `--spp`, `-i`).

use crate::names::{name_table, Named};
use std::borrow::Cow;
use std::fmt;
use thiserror::Error;

/// A setting of a render or of the runs around it, as the library names it.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Setting {
    /// Worker threads.
    Threads,
    /// Samples per pixel.
    Spp,
    /// A time budget in seconds.
    Time,
    /// The seed of the random number streams.
    Seed,
    /// The sampler kind.
    Sampler,
    /// The integrator spec.
    Integrator,
    /// The AOVs asked for.
    Aov,
    /// The one sample computed again by [`crate::debug::debug_sample`].
    DebugSample,
    /// Adaptive sampling and its pilot.
    Adaptive,
}

name_table!(Setting {
    Threads => "threads",
    Spp => "spp",
    Time => "time",
    Seed => "seed",
    Sampler => "sampler",
    Integrator => "integrator",
    Aov => "aov",
    DebugSample => "debug_sample",
    Adaptive => "adaptive",
});

/// Text that may name settings: plain pieces and references to a setting with a value
/// (`spp N (a square)`, `integrator direct:strategy=mis`), which [`Text::render`] spells as a
/// front end wants. Its `Display` spells a setting by its name.
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct Text(Vec<Piece>);

#[derive(Clone, Debug, PartialEq, Eq)]
enum Piece {
    Plain(String),
    Setting(Setting, String),
}

impl Text {
    /// Plain text.
    pub fn new(s: impl Into<String>) -> Self {
        Text(vec![Piece::Plain(s.into())])
    }

    /// `self`, then a reference to `setting` with `value` (empty for the setting alone).
    pub fn setting(mut self, setting: Setting, value: impl fmt::Display) -> Self {
        self.0.push(Piece::Setting(setting, value.to_string()));
        self
    }

    /// `self`, then plain text.
    pub fn then(mut self, s: impl Into<String>) -> Self {
        self.0.push(Piece::Plain(s.into()));
        self
    }

    /// The text with each setting spelled by `spell` and followed by its value.
    pub fn render(&self, spell: &dyn Fn(Setting) -> String) -> String {
        let mut out = String::new();
        for p in &self.0 {
            match p {
                Piece::Plain(s) => out += s,
                Piece::Setting(s, v) if v.is_empty() => out += &spell(*s),
                Piece::Setting(s, v) => out += &format!("{} {v}", spell(*s)),
            }
        }
        out
    }
}

impl From<String> for Text {
    fn from(s: String) -> Self {
        Text::new(s)
    }
}

impl From<&str> for Text {
    fn from(s: &str) -> Self {
        Text::new(s)
    }
}

impl fmt::Display for Text {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.render(&|s| s.name().to_string()))
    }
}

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
    /// A setting with a value that cannot be used: `setting: reason`.
    #[error("{}: {}", .setting.name(), one_line(&.reason.to_string()))]
    Setting { setting: Setting, reason: Text },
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
    /// `setting` cannot be used, because of `reason`.
    pub fn setting(setting: Setting, reason: impl Into<Text>) -> Self {
        Error::Setting { setting, reason: reason.into() }
    }

    /// The message with each setting spelled by `spell` (the CLI passes its flags).
    pub fn render(&self, spell: &dyn Fn(Setting) -> String) -> String {
        match self {
            Error::Setting { setting, reason } => format!("{}: {}", spell(*setting), one_line(&reason.render(spell))),
            other => other.to_string(),
        }
    }

    pub fn scene(file: &str, line: usize, field: impl Into<String>, reason: impl Into<String>) -> Self {
        Error::Scene { file: file.to_string(), line, field: field.into(), reason: reason.into() }
    }
}

pub type Result<T, E = Error> = std::result::Result<T, E>;
