//! The CLI's error type: every variant prints as one line naming the file, key and value.

use std::path::PathBuf;

/// Everything that can stop a `deltac` command.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum CliError {
    /// The run file could not be read.
    #[error("{file}: cannot read: {source}")]
    Read {
        /// The run file.
        file: PathBuf,
        /// The I/O error.
        source: std::io::Error,
    },
    /// The TOML does not parse, has an unknown key or a value of the wrong type.
    #[error("{file}:{line}: {key}{message}")]
    Syntax {
        /// The run file.
        file: PathBuf,
        /// 1-based line of the offending text.
        line: usize,
        /// "key `initial.beta`: " when the key is known, else empty.
        key: String,
        /// The parser's one-line message.
        message: String,
    },
    /// A value is outside its allowed range or does not fit the other keys.
    #[error("{file}: {key} = {value}: {allowed}")]
    Invalid {
        /// The run file.
        file: PathBuf,
        /// Dotted key, e.g. `initial.beta`.
        key: String,
        /// The offending value as written.
        value: String,
        /// What is allowed.
        allowed: String,
    },
    /// A physics crate refused a point.
    #[error("{file}: point {index}: {what}: {message}")]
    Physics {
        /// The run file.
        file: PathBuf,
        /// The point's index in the run.
        index: usize,
        /// Which step failed and with which field, e.g. `initial profile (initial.beta = 9)`.
        what: String,
        /// The lower crate's message.
        message: String,
    },
    /// Several points failed: the first (in sweep order) and how many more.
    #[error("{first} (and {more} more failing point(s))")]
    Several {
        /// The first failure.
        first: Box<CliError>,
        /// How many others failed.
        more: usize,
    },
    /// Writing or reading an output file failed.
    #[error("{path}: {message}")]
    Output {
        /// The file or directory.
        path: PathBuf,
        /// What went wrong.
        message: String,
    },
    /// A command-line argument is malformed.
    #[error("{flag} {value}: {allowed}")]
    Argument {
        /// The flag.
        flag: &'static str,
        /// The value given.
        value: String,
        /// What is allowed.
        allowed: String,
    },
}

impl CliError {
    /// An [`CliError::Output`] from any displayable error.
    pub fn output(path: impl Into<PathBuf>, e: impl std::fmt::Display) -> Self {
        CliError::Output {
            path: path.into(),
            message: e.to_string().replace('\n', " "),
        }
    }

    /// An OS error at `path` while `doing` something (`"creating the run directory"`): the
    /// message names both.
    pub fn io(path: impl Into<PathBuf>, doing: &str, e: &std::io::Error) -> Self {
        CliError::output(path, format!("{doing}: {e}"))
    }
}
