//! Typed errors of the library.
//!
//! Every error names where it comes from (a file and a key path, or a file and a line) so the
//! command line can print it as it is: `models/lng-51m.toml: key 'uplift[1].m_r' must be
//! positive, got -5.4e6`.

use std::path::PathBuf;

/// An error while reading or validating a model file.
#[derive(Debug, thiserror::Error)]
pub enum ModelError {
    /// The file could not be read at all.
    #[error("{path}: cannot read the model file: {reason}")]
    Io {
        /// The file that was asked for.
        path: PathBuf,
        /// The operating system's reason (in the message, so not also a `source`).
        reason: std::io::Error,
    },
    /// The file is not valid TOML.
    #[error("{path}: not a valid TOML file: {message}")]
    Syntax {
        /// The model file.
        path: PathBuf,
        /// The TOML parser's message (it names the line and column).
        message: String,
    },
    /// A key is present but its value is wrong, or a required key is missing, or a key is unknown.
    #[error("{path}: key '{key}' {problem}")]
    Key {
        /// The model file.
        path: PathBuf,
        /// The dotted key path, e.g. `uplift[1].m_r`.
        key: String,
        /// What is wrong with it, e.g. "must be positive, got -5.4e6".
        problem: String,
    },
}

impl ModelError {
    /// The key path this error is about, if it is about a key.
    pub fn key(&self) -> Option<&str> {
        match self {
            ModelError::Key { key, .. } => Some(key),
            _ => None,
        }
    }
}

/// An error while reading a ground-motion record file.
#[derive(Debug, thiserror::Error)]
pub enum RecordError {
    /// The file could not be read.
    #[error("{path}: cannot read the record file: {reason}")]
    Io {
        /// The file that was asked for.
        path: PathBuf,
        /// The operating system's reason (in the message, so not also a `source`).
        reason: std::io::Error,
    },
    /// A line of the file is malformed.
    #[error("{path}:{line}: {problem}")]
    Line {
        /// The record file.
        path: PathBuf,
        /// 1-based line number.
        line: usize,
        /// What is wrong with it.
        problem: String,
    },
    /// The file as a whole is inconsistent (e.g. fewer values than the header announces).
    #[error("{path}: {problem}")]
    File {
        /// The record file.
        path: PathBuf,
        /// What is wrong with it.
        problem: String,
    },
}

/// An invalid argument to a library computation (a period that is not positive, a damping
/// ratio outside `[0, 1)`, ...).
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("{name} {problem}")]
pub struct ArgError {
    /// The argument's name as the user knows it (`--period`, `T_b`).
    pub name: String,
    /// What is wrong with it.
    pub problem: String,
}

impl ArgError {
    /// Builds an argument error.
    pub fn new(name: impl Into<String>, problem: impl Into<String>) -> Self {
        ArgError {
            name: name.into(),
            problem: problem.into(),
        }
    }
}

/// Checks that `value` is finite and strictly positive.
pub fn require_positive(name: &str, value: f64) -> Result<(), ArgError> {
    if !value.is_finite() {
        Err(ArgError::new(
            name,
            format!("must be a finite number, got {value}"),
        ))
    } else if value <= 0.0 {
        Err(ArgError::new(
            name,
            format!("must be positive, got {value}"),
        ))
    } else {
        Ok(())
    }
}
