//! Typed errors of studies: what was wrong with the settings ([`SetError`],
//! [`FieldError`]), with a bird ([`BirdError`]), and why a run stopped
//! ([`StudyError`]). Every error carries the field, the value and the allowed
//! range where one applies, and says whose fault it is ([`ErrorKind`]) so the
//! run layer maps errors to exit codes in one place (see
//! `docs/architecture.md`).

use crate::model::named::UnknownName;
use crate::model::RangeError;
use crate::wake::WakeError;

/// Whose fault an error is: what the run layer turns into an exit code.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ErrorKind {
    /// The user's input is wrong (a setting, a name, a bird): exit code 2.
    BadInput,
    /// The run was cancelled (a signal or the workbench).
    Cancelled,
    /// The model, the numerics or storage failed: exit code 1.
    Failure,
}

/// A field of a study (a preset value, or the value a `--set` left) that is
/// outside what it allows.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum FieldError {
    /// A value outside its range.
    #[error("{field} = {value} is out of range (allowed: {allowed})")]
    OutOfRange {
        /// Dotted field name (`kinematics.frequency_hz`).
        field: String,
        /// The value.
        value: String,
        /// The allowed range (`0 ≤ kinematics.frequency_hz ≤ 500`).
        allowed: String,
    },
    /// A `LOWER:UPPER` pair that is no range inside its limits.
    #[error("{field} = {value} is not a valid range (allowed: {allowed})")]
    NotARange {
        /// Dotted field name (`bounds.elevation_deg`).
        field: String,
        /// The pair as `LOWER:UPPER`.
        value: String,
        /// The allowed ranges (`0 ≤ lower < upper ≤ 90`).
        allowed: String,
    },
    /// A value of the wrong form, in words.
    #[error("{field} = {value}: {problem}")]
    Invalid {
        /// Dotted field name.
        field: String,
        /// The value.
        value: String,
        /// What is wrong with it.
        problem: String,
    },
    /// A field without a usable value (an empty list, a name missing), in words.
    #[error("{field}: {problem}")]
    Missing {
        /// Dotted field name.
        field: String,
        /// What is missing.
        problem: String,
    },
    /// A name none of its set's (`unknown wake setting …`).
    #[error(transparent)]
    Name(#[from] UnknownName),
    /// A wake setting outside its range.
    #[error(transparent)]
    Wake(#[from] WakeError),
}

impl FieldError {
    /// A model range error, its field named `prefix` + the model's name.
    pub fn from_range(prefix: &str, e: RangeError) -> FieldError {
        FieldError::OutOfRange {
            field: format!("{prefix}{}", e.field),
            value: e.value.to_string(),
            allowed: e.allowed,
        }
    }
}

/// A setting that does not apply: a `--set KEY=VALUE` (or the same key in a
/// preset) refused, or a spec that is inconsistent once every setting is
/// applied. Always bad input.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum SetError {
    /// A `--set` without `=`.
    #[error("--set {set}: expected KEY=VALUE; valid keys: {valid}")]
    NotKeyValue {
        /// The argument as given.
        set: String,
        /// The keys this study takes, comma-separated.
        valid: String,
    },
    /// No such key for this study.
    #[error("--set: unknown key `{key}`{scope}; valid keys: {valid}")]
    UnknownKey {
        /// The key as given.
        key: String,
        /// Which study refuses it (` for the twist scan`), may be empty.
        scope: String,
        /// The keys this study takes, comma-separated.
        valid: String,
    },
    /// A key this study knows but that does not apply to it, with why.
    #[error("--set {key}: {reason}")]
    NotHere {
        /// The key.
        key: String,
        /// Why it does not apply (and what does instead).
        reason: String,
    },
    /// The value, or one item of a list value, is not a number of the kind the key takes.
    #[error("--set {key}={value}: `{item}` is not {expected}")]
    NotANumber {
        /// The key.
        key: String,
        /// The value as given.
        value: String,
        /// The part that is not a number (the value itself, or one item).
        item: String,
        /// What the key takes (`a finite number`, `an integer (allowed: …)`).
        expected: String,
    },
    /// The value, or one item of a list value, is outside the key's range.
    #[error("--set {key}={value}{} is out of range (allowed: {allowed})", item_of(.value, .item))]
    OutOfRange {
        /// The key.
        key: String,
        /// The value as given.
        value: String,
        /// The number out of range (the value itself, or one item).
        item: String,
        /// The allowed range (`1 ≤ mesh.points_per_variable ≤ 10`).
        allowed: String,
    },
    /// The value has the wrong form or does not fit, in words.
    #[error("--set {key}={value}: {problem}")]
    Invalid {
        /// The key.
        key: String,
        /// The value as given.
        value: String,
        /// What is wrong (`a range is START:STOP:STEP, e.g. 0:24:4`).
        problem: String,
    },
    /// A name none of the key's set's (`--set cost=…`).
    #[error("--set {key}: {source}")]
    Name {
        /// The key.
        key: String,
        /// The name refused, with the allowed ones.
        source: UnknownName,
    },
    /// A value its field refused.
    #[error("--set {key}={value}: {source}")]
    Field {
        /// The key.
        key: String,
        /// The value as given.
        value: String,
        /// What the field allows.
        source: Box<FieldError>,
    },
    /// A field of the whole spec, checked after every setting.
    #[error(transparent)]
    Spec(Box<FieldError>),
    /// The whole spec is inconsistent, in words (`speeds = free needs bounds.speed_ms …`).
    #[error("{0}")]
    Inconsistent(String),
    /// Two settings that cannot both hold: the later would be ignored.
    #[error("--set {first} contradicts {second}: {why}")]
    Contradiction {
        /// The first setting, `KEY=VALUE`.
        first: String,
        /// The other: `--set KEY=VALUE`, or the study's own setting.
        second: String,
        /// Why they cannot both hold, and what to do instead.
        why: String,
    },
    /// A setting of one part of a study.
    #[error("part `{part}`: {source}")]
    Part {
        /// The part's name.
        part: String,
        /// What is wrong in it.
        source: Box<SetError>,
    },
    /// A `source.KEY` setting of a wake study's optimisation source,
    /// which names the key without its `source.` prefix.
    #[error("the optimisation source `{study}` (its keys are given as source.KEY): {source}")]
    Source {
        /// The optimisation study the wake starts from.
        study: String,
        /// What is wrong in its settings.
        source: Box<SetError>,
    },
}

/// `: ITEM` after `KEY=VALUE` when a list item, not the whole value, is out of range.
fn item_of(value: &str, item: &str) -> String {
    if value.trim() == item {
        String::new()
    } else {
        format!(": {item}")
    }
}

impl From<FieldError> for SetError {
    fn from(e: FieldError) -> SetError {
        SetError::Spec(Box::new(e))
    }
}

impl SetError {
    /// A value `--set KEY=VALUE` that its field refused.
    pub fn field(key: &str, value: &str, source: FieldError) -> SetError {
        SetError::Field {
            key: key.into(),
            value: value.into(),
            source: Box::new(source),
        }
    }

    /// The `--set` key this error is about, when it is about one.
    pub fn key(&self) -> Option<&str> {
        match self {
            SetError::UnknownKey { key, .. }
            | SetError::NotHere { key, .. }
            | SetError::NotANumber { key, .. }
            | SetError::OutOfRange { key, .. }
            | SetError::Invalid { key, .. }
            | SetError::Name { key, .. }
            | SetError::Field { key, .. } => Some(key),
            SetError::NotKeyValue { .. }
            | SetError::Spec(_)
            | SetError::Inconsistent(_)
            | SetError::Contradiction { .. }
            | SetError::Part { .. }
            | SetError::Source { .. } => None,
        }
    }

    /// Always [`ErrorKind::BadInput`].
    pub fn kind(&self) -> ErrorKind {
        ErrorKind::BadInput
    }
}

/// A bird that could not be used: its name resolved to nothing (the
/// resolver's error), or its parameters are outside the model's range.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum BirdError {
    /// The resolver could not turn the name into a bird.
    #[error("{message}")]
    Unresolved {
        /// The bird as named (`pigeon`, a file, `mass:0.4`).
        name: String,
        /// Why, in the resolver's words.
        message: String,
        /// True when the name itself is wrong (no such preset, a bad file),
        /// false when resolving failed (a file could not be read).
        bad_input: bool,
    },
    /// Its parameters (after a study's bird overrides) are outside the model's range.
    #[error("bird `{name}`: {source}")]
    OutOfRange {
        /// The bird as named.
        name: String,
        /// The parameter at fault.
        source: RangeError,
    },
}

impl BirdError {
    /// Whose fault it is.
    pub fn kind(&self) -> ErrorKind {
        match self {
            BirdError::Unresolved {
                bad_input: false, ..
            } => ErrorKind::Failure,
            _ => ErrorKind::BadInput,
        }
    }
}

/// Why a study (an optimisation, a scan, a wake or a replay) could not run or
/// finish.
#[derive(Debug, thiserror::Error)]
pub enum StudyError {
    /// The cancel flag was raised.
    #[error("cancelled")]
    Cancelled,
    /// The study's settings do not apply.
    #[error(transparent)]
    Settings(#[from] SetError),
    /// The bird could not be used.
    #[error(transparent)]
    Bird(#[from] BirdError),
    /// The model refused a model it was asked to build or an input the study
    /// derived (a resolution, a varied bird, a stored solution).
    #[error("{context}{source}")]
    Model {
        /// Where (`solution 0.1: `), may be empty.
        context: String,
        /// The input out of the model's range.
        source: RangeError,
    },
    /// The free-wake simulation failed.
    #[error(transparent)]
    Wake(#[from] WakeError),
    /// A checkpoint could not be written.
    #[error("cannot save checkpoint: {0}")]
    Checkpoint(Box<dyn std::error::Error + Send + Sync>),
    /// No stored solution of that id.
    #[error("no solution `{id}` in this session (solutions: {available})")]
    NoSolution {
        /// The id asked for.
        id: String,
        /// The first ids there are, comma-separated.
        available: String,
    },
}

impl StudyError {
    /// A model error without context.
    pub fn model(source: RangeError) -> StudyError {
        StudyError::Model {
            context: String::new(),
            source,
        }
    }

    /// Whose fault it is: the one place the run layer reads to choose an exit
    /// code (bad input 2, failure 1) or a session status (cancelled, failed).
    pub fn kind(&self) -> ErrorKind {
        match self {
            StudyError::Cancelled => ErrorKind::Cancelled,
            StudyError::Settings(_) | StudyError::NoSolution { .. } => ErrorKind::BadInput,
            StudyError::Bird(e) => e.kind(),
            StudyError::Wake(e) if e.is_bad_input() => ErrorKind::BadInput,
            StudyError::Model { .. } | StudyError::Wake(_) | StudyError::Checkpoint(_) => {
                ErrorKind::Failure
            }
        }
    }

    /// True when the user's input is at fault ([`ErrorKind::BadInput`]).
    pub fn is_bad_input(&self) -> bool {
        self.kind() == ErrorKind::BadInput
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn out_of_range_names_the_item_only_when_it_is_part_of_the_value() {
        let whole = SetError::OutOfRange {
            key: "k".into(),
            value: "99".into(),
            item: "99".into(),
            allowed: "1 ≤ k ≤ 10".into(),
        };
        assert_eq!(
            whole.to_string(),
            "--set k=99 is out of range (allowed: 1 ≤ k ≤ 10)"
        );
        let item = SetError::OutOfRange {
            key: "k".into(),
            value: "2,99".into(),
            item: "99".into(),
            allowed: "1 ≤ each of k ≤ 10".into(),
        };
        assert_eq!(
            item.to_string(),
            "--set k=2,99: 99 is out of range (allowed: 1 ≤ each of k ≤ 10)"
        );
        assert_eq!(item.key(), Some("k"));
        assert_eq!(item.kind(), ErrorKind::BadInput);
    }

    #[test]
    fn errors_stay_small_enough_to_return() {
        // clippy's `result_large_err` limit: an `Err` of 128 bytes or more
        // makes every `Result` carrying it that large.
        assert!(std::mem::size_of::<SetError>() < 128);
        assert!(std::mem::size_of::<StudyError>() < 128);
        assert!(std::mem::size_of::<BirdError>() < 128);
    }

    #[test]
    fn kinds_split_bad_input_from_failures() {
        let range = RangeError {
            field: "wing_length_m".into(),
            value: -1.0,
            allowed: "0 < wing_length_m ≤ 10".into(),
        };
        assert!(StudyError::from(BirdError::OutOfRange {
            name: "pigeon".into(),
            source: range.clone(),
        })
        .is_bad_input());
        assert_eq!(StudyError::model(range).kind(), ErrorKind::Failure);
        assert_eq!(StudyError::Cancelled.kind(), ErrorKind::Cancelled);
        let unreadable = BirdError::Unresolved {
            name: "b.toml".into(),
            message: "cannot read b.toml".into(),
            bad_input: false,
        };
        assert_eq!(StudyError::from(unreadable).kind(), ErrorKind::Failure);
    }
}
