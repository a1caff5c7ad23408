//! Any runnable preset — an optimisation study, a scan or a wake study —
//! built from its name, an optional bird and `KEY=VALUE` overrides, the way
//! `wingbeat run` and the workbench's launch form both do.

use super::study::BuildError;
use crate::session::Override;
use crate::study::scan::ScanSpec;
use crate::study::spec::StudySpec;
use crate::study::wake_study::WakeStudySpec;

/// What kind of study a preset is.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum PresetKind {
    /// Multi-start SQP at sweep points.
    Optimise,
    /// The model at fixed kinematics, no optimisation.
    Scan,
    /// A free wake (after an optimisation, or of given kinematics).
    Wake,
}

impl PresetKind {
    /// Name on screen and in `wingbeat presets`.
    pub fn name(self) -> &'static str {
        match self {
            PresetKind::Optimise => "optimise",
            PresetKind::Scan => "scan",
            PresetKind::Wake => "wake",
        }
    }

    /// The kind of the preset `name` (a built-in name or a TOML file).
    pub fn of(name: &str) -> PresetKind {
        if super::scan::is_scan(name) {
            PresetKind::Scan
        } else if super::wake::is_wake(name) {
            PresetKind::Wake
        } else {
            PresetKind::Optimise
        }
    }
}

/// A study of any kind, ready to run.
#[derive(Debug, Clone, PartialEq)]
pub enum AnyStudy {
    /// An optimisation study (multi-start SQP at sweep points).
    Optimise(StudySpec),
    /// A wake study.
    Wake(WakeStudySpec),
    /// A scan of the model at fixed kinematics.
    Scan(ScanSpec),
}

impl AnyStudy {
    /// The study's name.
    pub fn name(&self) -> &str {
        match self {
            AnyStudy::Optimise(s) => &s.name,
            AnyStudy::Wake(s) => &s.name,
            AnyStudy::Scan(s) => &s.name,
        }
    }

    /// The study's bird.
    pub fn bird(&self) -> &str {
        match self {
            AnyStudy::Optimise(s) => &s.bird,
            AnyStudy::Wake(s) => &s.bird,
            AnyStudy::Scan(s) => &s.bird,
        }
    }

    /// Its kind.
    pub fn kind(&self) -> PresetKind {
        match self {
            AnyStudy::Optimise(_) => PresetKind::Optimise,
            AnyStudy::Wake(_) => PresetKind::Wake,
            AnyStudy::Scan(_) => PresetKind::Scan,
        }
    }
}

/// `--bird` (as a `bird` override) followed by every `--set KEY=VALUE`, in
/// order. A set without `=` is refused with the valid keys listed.
pub fn parse_overrides(
    bird: Option<&str>,
    sets: &[String],
    valid_keys: impl Fn() -> Vec<String>,
) -> Result<Vec<Override>, BuildError> {
    let mut overrides = Vec::new();
    if let Some(b) = bird {
        overrides.push(Override {
            key: "bird".into(),
            value: b.into(),
        });
    }
    for s in sets {
        let (key, value) = s.split_once('=').ok_or_else(|| {
            BuildError::Set(format!(
                "--set {s}: expected KEY=VALUE; valid keys: {}",
                valid_keys().join(", ")
            ))
        })?;
        overrides.push(Override {
            key: key.trim().into(),
            value: value.trim().into(),
        });
    }
    Ok(overrides)
}

/// Build the preset `name` of any kind with `bird` and `sets` applied in
/// order; the result is validated as `wingbeat run` would.
pub fn build(
    name: &str,
    bird: Option<&str>,
    sets: &[String],
) -> Result<(AnyStudy, Vec<Override>), BuildError> {
    Ok(match PresetKind::of(name) {
        PresetKind::Scan => {
            let (s, o) = super::scan::build(name, bird, sets)?;
            (AnyStudy::Scan(s), o)
        }
        PresetKind::Wake => {
            let (s, o) = super::wake::build(name, bird, sets)?;
            (AnyStudy::Wake(s), o)
        }
        PresetKind::Optimise => {
            let (s, o) = super::study::build(name, bird, sets)?;
            (AnyStudy::Optimise(s), o)
        }
    })
}

/// Kind, name, description and thesis section of every built-in preset
/// (optimisation studies, then scans, then wake studies).
pub fn list() -> Vec<(PresetKind, String, String, String)> {
    let tag = |kind: PresetKind, l: Vec<(String, String, String)>| {
        l.into_iter()
            .map(move |(n, d, t)| (kind, n, d, t))
            .collect::<Vec<_>>()
    };
    let mut all = tag(PresetKind::Optimise, super::study::list());
    all.extend(tag(PresetKind::Scan, super::scan::list()));
    all.extend(tag(PresetKind::Wake, super::wake::list()));
    all
}
