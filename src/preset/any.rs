//! Any runnable preset — an optimisation study, a scan or a wake study —
//! built from its name, an optional bird and `KEY=VALUE` overrides into a
//! [`AnyStudy`], the way `wingbeat run` and the workbench's launch form both do.

use super::error::BuildError;
use crate::session::Override;
use crate::study::error::SetError;
use crate::study::{AnyStudy, StudyKind};

/// The kind of the preset `name` (a built-in name or a TOML file).
pub fn kind_of(name: &str) -> StudyKind {
    if super::scan::is_scan(name) {
        StudyKind::Scan
    } else if super::wake::is_wake(name) {
        StudyKind::Wake
    } else {
        StudyKind::Optimise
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
        let (key, value) = s.split_once('=').ok_or_else(|| SetError::NotKeyValue {
            set: s.clone(),
            valid: valid_keys().join(", "),
        })?;
        overrides.push(Override {
            key: key.trim().into(),
            value: value.trim().into(),
        });
    }
    for o in overrides.iter_mut().filter(|o| o.key == "bird") {
        o.value = absolute_if_file(&o.value);
    }
    Ok(overrides)
}

/// The names of every built-in study: optimisation studies, scans, wake studies.
pub fn names() -> Vec<&'static str> {
    [
        super::study::BUILT_IN,
        super::scan::BUILT_IN,
        super::wake::BUILT_IN,
    ]
    .into_iter()
    .flatten()
    .map(|(name, _)| *name)
    .collect()
}

/// A bird given as a file, by its absolute path (so the settings, the
/// manifest and a resume from another directory name the same file);
/// a built-in name, `mass:KG` or anything else as given.
fn absolute_if_file(bird: &str) -> String {
    let path = std::path::Path::new(bird);
    let built_in = super::bird::BUILT_IN.iter().any(|(name, _)| *name == bird);
    match std::fs::canonicalize(path) {
        Ok(absolute) if path.is_file() && !built_in && !bird.starts_with("mass:") => {
            absolute.display().to_string()
        }
        _ => bird.to_string(),
    }
}

/// Build the preset `name` of any kind with `bird` and `sets` applied in
/// order; the result is validated as `wingbeat run` would. A name that is
/// no built-in study of any kind and no file is refused with every
/// built-in study and the closest names.
pub fn build(
    name: &str,
    bird: Option<&str>,
    sets: &[String],
) -> Result<(AnyStudy, Vec<Override>), BuildError> {
    let all = names();
    if !all.contains(&name) && !std::path::Path::new(name).is_file() {
        return Err(super::source::unknown("study", name, &all, "").into());
    }
    Ok(match kind_of(name) {
        StudyKind::Scan => {
            let (s, o) = super::scan::build(name, bird, sets)?;
            (AnyStudy::Scan(s), o)
        }
        StudyKind::Wake => {
            let (s, o) = super::wake::build(name, bird, sets)?;
            (AnyStudy::Wake(s), o)
        }
        StudyKind::Optimise => {
            let (s, o) = super::study::build(name, bird, sets)?;
            (AnyStudy::Optimise(s), o)
        }
    })
}

/// Kind, name, description and thesis section of every built-in preset
/// (optimisation studies, then scans, then wake studies).
pub fn list() -> Vec<(StudyKind, String, String, String)> {
    let tag = |kind: StudyKind, l: Vec<(String, String, String)>| {
        l.into_iter()
            .map(move |(n, d, t)| (kind, n, d, t))
            .collect::<Vec<_>>()
    };
    let mut all = tag(StudyKind::Optimise, super::study::list());
    all.extend(tag(StudyKind::Scan, super::scan::list()));
    all.extend(tag(StudyKind::Wake, super::wake::list()));
    all
}
