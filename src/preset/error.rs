//! Errors of preset loading and building: always name the source, the key
//! and what is allowed; [`PresetError::kind`] and [`BuildError::kind`] say
//! whose fault they are (see `docs/architecture.md`).

use std::path::PathBuf;

use crate::model::named::UnknownName;
use crate::study::error::{BirdError, ErrorKind, SetError};

/// Why a preset could not be loaded.
#[derive(Debug, thiserror::Error)]
pub enum PresetError {
    /// No built-in preset of that name and no such file.
    #[error(
        "unknown {kind} `{name}`: not a built-in preset and no such file{}; built-in {plural}: {}; \
         or give a path to a TOML file{hint} (`wingbeat presets` lists them)",
        did_you_mean(.closest), .available.join(", "), plural = super::source::plural(.kind)
    )]
    Unknown {
        /// `bird` or `study`.
        kind: &'static str,
        /// What the user asked for.
        name: String,
        /// The built-in names closest to it (edit distance), closest first.
        closest: Box<[String]>,
        /// Every built-in name.
        available: Box<[String]>,
        /// Extra hint, may be empty.
        hint: String,
    },
    /// The file could not be read.
    #[error("cannot read {path}: {source}")]
    Read {
        /// File path.
        path: PathBuf,
        /// Underlying error.
        source: std::io::Error,
    },
    /// TOML syntax error, unknown key, missing key or wrong type.
    #[error("{origin}: {message}")]
    Parse {
        /// File path or `built-in NAME`.
        origin: String,
        /// What is wrong, with the key.
        message: String,
    },
    /// A value outside its allowed range.
    #[error("{origin}: {key} = {value} is out of range (allowed: {allowed})")]
    Range {
        /// File path or `built-in NAME`.
        origin: String,
        /// Dotted key.
        key: String,
        /// The value as given.
        value: String,
        /// The allowed range.
        allowed: String,
    },
    /// A name none of its set's (`cost`, a variable in `[bounds]`, `scan`).
    #[error("{origin}: {field}: {source}")]
    Name {
        /// File path or `built-in NAME`.
        origin: String,
        /// Where in the file (`cost`, `[bounds]`).
        field: String,
        /// The name refused, with the allowed ones.
        source: UnknownName,
    },
    /// A value the study's own `--set` checks refuse.
    #[error("{origin}: {section}{source}")]
    Setting {
        /// File path or `built-in NAME`.
        origin: String,
        /// Where in the file (`[bird_parameters]: `), may be empty.
        section: String,
        /// What the study refuses, with the key, the value and the range.
        source: Box<SetError>,
    },
}

/// ` (did you mean `a` or `b`?)`, or nothing.
fn did_you_mean(closest: &[String]) -> String {
    let quoted: Vec<String> = closest.iter().map(|c| format!("`{c}`")).collect();
    match quoted.as_slice() {
        [] => String::new(),
        [one] => format!(" (did you mean {one}?)"),
        [rest @ .., last] => format!(" (did you mean {} or {last}?)", rest.join(", ")),
    }
}

impl PresetError {
    /// Whose fault it is: a file that could not be read is a failure, every
    /// other preset error is bad input.
    pub fn kind(&self) -> ErrorKind {
        match self {
            PresetError::Read { .. } => ErrorKind::Failure,
            _ => ErrorKind::BadInput,
        }
    }

    /// A syntax error, an unknown or missing key, a wrong type, in words.
    pub fn parse(origin: &str, message: impl Into<String>) -> PresetError {
        PresetError::Parse {
            origin: origin.into(),
            message: message.into(),
        }
    }

    /// A value of the file refused by the study's checks.
    pub fn setting(origin: &str, section: &str, source: SetError) -> PresetError {
        PresetError::Setting {
            origin: origin.into(),
            section: section.into(),
            source: Box::new(source),
        }
    }

    /// A name of the file none of its set's.
    pub fn name(origin: &str, field: &str, source: UnknownName) -> PresetError {
        PresetError::Name {
            origin: origin.into(),
            field: field.into(),
            source,
        }
    }

    /// A range error from the model, re-labelled with where the value came from.
    pub fn from_range(origin: &str, err: crate::model::RangeError) -> PresetError {
        PresetError::Range {
            origin: origin.to_string(),
            key: err.field,
            value: err.value.to_string(),
            allowed: err.allowed,
        }
    }
}

/// Why a study could not be built from a preset and overrides.
#[derive(Debug, thiserror::Error)]
pub enum BuildError {
    /// The preset itself (unknown name, bad file).
    #[error(transparent)]
    Preset(#[from] PresetError),
    /// A `--set` (or `--bird`) that does not apply, or an inconsistent result.
    #[error(transparent)]
    Set(#[from] SetError),
}

impl BuildError {
    /// Whose fault it is (see [`PresetError::kind`]; a refused `--set` is bad input).
    pub fn kind(&self) -> ErrorKind {
        match self {
            BuildError::Preset(e) => e.kind(),
            BuildError::Set(e) => e.kind(),
        }
    }
}

impl From<PresetError> for BirdError {
    /// A bird preset that could not be loaded, as a study sees it.
    fn from(e: PresetError) -> BirdError {
        let name = match &e {
            PresetError::Unknown { name, .. } => name.clone(),
            PresetError::Read { path, .. } => path.display().to_string(),
            PresetError::Parse { origin, .. }
            | PresetError::Range { origin, .. }
            | PresetError::Name { origin, .. }
            | PresetError::Setting { origin, .. } => origin.clone(),
        };
        BirdError::Unresolved {
            name,
            bad_input: e.kind() == ErrorKind::BadInput,
            message: e.to_string(),
        }
    }
}
