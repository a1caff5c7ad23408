//! `wingbeat run STUDY --list-keys`: every `--set` key of the study, what
//! it takes (meaning, unit, range) and the study's value of it, the bird's
//! parameters (`body.*`, `wing.*`, `aero.*`) included. The keys and their
//! help come from the study layer (`study::spec::set_keys`, a scan's
//! `set_keys`, `study::wake_study::WAKE_SET_KEYS`), the values from the
//! resolved study itself ([`crate::study::spec::preset_value`],
//! `ScanSpec::set_value`, `WakeStudySpec::set_value`); the README's key table is checked
//! against this list (tests/cli_manage.rs).

use serde::Serialize;

use super::error::CliResult;
use super::output::print_document;
use crate::preset;
use crate::study::spec::{apply_bird_overrides, preset_value, set_keys};
use crate::study::AnyStudy;

/// One `--set` key of `--list-keys`.
#[derive(Debug, Clone, Serialize)]
pub struct KeyRow {
    /// The key, e.g. `bounds.elevation_deg`.
    pub key: String,
    /// What it takes: meaning, unit and range.
    pub takes: String,
    /// The study's value (with the given `--bird` and `--set` applied), if it has one.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub value: Option<String>,
}

/// The keys of `study` with its values.
pub fn rows(study: &AnyStudy) -> CliResult<Vec<KeyRow>> {
    let row = |key: String, takes: String, value: Option<String>| KeyRow { key, takes, value };
    Ok(match study {
        AnyStudy::Optimise(spec) => {
            let mut bird = preset::bird::load(&spec.bird)?;
            apply_bird_overrides(&mut bird, &spec.bird_overrides);
            set_keys()
                .into_iter()
                .map(|k| {
                    let value = preset_value(spec, Some(&bird), &k.key);
                    row(k.key, k.help, value)
                })
                .collect()
        }
        AnyStudy::Scan(spec) => spec
            .set_keys()
            .into_iter()
            .map(|(k, h)| {
                let value = spec.set_value(&k);
                row(k, h, value)
            })
            .collect(),
        AnyStudy::Wake(spec) => {
            let bird = preset::bird::load(&spec.bird)?;
            crate::study::wake_study::WAKE_SET_KEYS
                .iter()
                .map(|(k, h)| {
                    let value = spec.set_value(k, Some(&bird));
                    row(k.to_string(), h.to_string(), value)
                })
                .collect()
        }
    })
}

/// Run `wingbeat run STUDY --list-keys`.
pub fn list(study: &str, bird: Option<&str>, sets: &[String], json: bool) -> CliResult {
    let (any, _) = preset::any::build(study, bird, sets).map_err(crate::job::JobError::Build)?;
    let rows = rows(&any)?;
    if json {
        return print_document(&rows);
    }
    let width = rows
        .iter()
        .map(|r| r.key.chars().count())
        .max()
        .unwrap_or(0);
    let value_width = rows
        .iter()
        .map(|r| r.value.as_deref().map_or(1, |v| v.chars().count()))
        .max()
        .unwrap_or(0);
    outln!("--set keys of {} (key, value, what it takes):", any.name())?;
    for r in &rows {
        outln!(
            "  {:<width$}  {:<value_width$}  {}",
            r.key,
            r.value.as_deref().unwrap_or("—"),
            r.takes
        )?;
    }
    Ok(())
}
