//! The library's one error type. Every variant carries the context a user needs to fix the
//! problem: a path, a parameter name, or the step and cell where a run went wrong.

use std::fmt;
use std::path::PathBuf;

/// Everything that can go wrong in cellsort, with context.
#[derive(Debug)]
pub enum Error {
    /// Reading or writing a file failed.
    Io { path: PathBuf, source: std::io::Error },
    /// A config file could not be parsed (syntax, unknown key, wrong type).
    Config { path: PathBuf, message: String },
    /// A parameter has a value the model cannot run with.
    InvalidParameter { name: &'static str, message: String },
    /// The run became unphysical (NaN, inverted or collapsed cell) and was stopped.
    Unstable {
        step: u64,
        time: f64,
        cell: Option<usize>,
        what: String,
    },
    /// Refusing to overwrite finished results.
    WouldOverwrite { path: PathBuf },
    /// A file that should hold cellsort data does not.
    BadData { path: PathBuf, message: String },
    /// This build may not do what was asked (its results differ from its model
    /// version's).
    Refused { message: String },
    /// The run reached its wall-clock deadline and stopped with a checkpoint (not a
    /// failure: running it again continues).
    Stopped { step: u64, time: f64 },
}

pub type Result<T, E = Error> = std::result::Result<T, E>;

impl Error {
    pub(crate) fn io(path: impl Into<PathBuf>, source: std::io::Error) -> Self {
        Error::Io {
            path: path.into(),
            source,
        }
    }

    pub(crate) fn invalid(name: &'static str, message: impl Into<String>) -> Self {
        Error::InvalidParameter {
            name,
            message: message.into(),
        }
    }
}

impl fmt::Display for Error {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Error::Io { path, source } => write!(f, "{}: {source}", path.display()),
            Error::Config { path, message } => {
                write!(f, "config {}: {message}", path.display())
            }
            Error::InvalidParameter { name, message } => {
                write!(f, "parameter `{name}`: {message}")
            }
            Error::Unstable { step, time, cell, what } => {
                write!(f, "run stopped at step {step} (t = {time}): {what}")?;
                if let Some(cell) = cell {
                    write!(f, " (cell {cell})")?;
                }
                Ok(())
            }
            Error::WouldOverwrite { path } => write!(
                f,
                "{} already holds finished results; choose another --out or remove it first",
                path.display()
            ),
            Error::BadData { path, message } => write!(f, "{}: {message}", path.display()),
            Error::Refused { message } => write!(f, "{message}"),
            Error::Stopped { step, time } => write!(
                f,
                "stopped at step {step} (t = {time}) before the time limit, with a checkpoint; run the same command again to continue"
            ),
        }
    }
}

impl std::error::Error for Error {
    fn source(&self) -> Option<&(dyn std::error::Error + 'static)> {
        match self {
            Error::Io { source, .. } => Some(source),
            _ => None,
        }
    }
}
