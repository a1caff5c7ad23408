//! Wake study presets (`kind = "wake"`): `presets/studies/wake-*.toml`.
//!
//! ```toml
//! name = "wake-glide"
//! kind = "wake"
//! description = "…"
//! thesis = "§5.6.2, Fig 61"
//! bird = "pigeon"
//! source = { kind = "glide", lift_coefficients = [0.6, 1.6] }
//! planes_x_m = [-1.0]            # field planes, body axes (m)
//! plane_half_width_m = 0.5
//! plane_nodes = 41
//! [wake]                         # any WakeSettings field (defaults: docs/model.md#wake)
//! control_points = 8
//! ```

use serde::Deserialize;

use super::error::{BuildError, PresetError};
use crate::study::error::SetError;
use crate::study::wake_study::{set_wake, WakeSource, WakeStudySpec};
use crate::wake::WakeSettings;

/// Built-in wake studies: (name, TOML text).
pub const BUILT_IN: &[(&str, &str)] = &[
    (
        "wake-min-power-cruise",
        include_str!("../../presets/studies/wake-min-power-cruise.toml"),
    ),
    (
        "wake-speeds",
        include_str!("../../presets/studies/wake-speeds.toml"),
    ),
    (
        "wake-glide",
        include_str!("../../presets/studies/wake-glide.toml"),
    ),
    (
        "wake-stiff-wing",
        include_str!("../../presets/studies/wake-stiff-wing.toml"),
    ),
    (
        "wake-convergence",
        include_str!("../../presets/studies/wake-convergence.toml"),
    ),
];

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct WakeFile {
    name: String,
    description: String,
    thesis: String,
    kind: String,
    bird: String,
    source: WakeSource,
    planes_x_m: Vec<f64>,
    plane_half_width_m: f64,
    plane_nodes: usize,
    #[serde(default)]
    wake: toml::Table,
    #[serde(default)]
    convergence: std::collections::BTreeMap<String, Vec<f64>>,
}

/// True when `name` is a built-in wake study or a TOML file of `kind = "wake"`.
pub fn is_wake(name: &str) -> bool {
    super::source::is_kind(name, BUILT_IN, "wake")
}

/// Name, description and thesis section of every built-in wake study.
pub fn list() -> Vec<(String, String, String)> {
    BUILT_IN
        .iter()
        .filter_map(|(name, text)| {
            let s = parse(text, name).ok()?;
            Some((s.name, s.description, s.thesis))
        })
        .collect()
}

/// Load a wake study by name or path.
pub fn load(name: &str) -> Result<WakeStudySpec, PresetError> {
    super::source::load("wake study", "study", name, BUILT_IN, "", parse).map(|(value, _)| value)
}

/// Build the wake study `name` with an optional bird and `KEY=VALUE`
/// overrides applied in order ([`WakeStudySpec::set`]); an optimisation
/// source is checked by building it too. What `wingbeat run` and the launch
/// form do.
pub fn build(
    name: &str,
    bird: Option<&str>,
    sets: &[String],
) -> Result<(WakeStudySpec, Vec<crate::session::Override>), BuildError> {
    let mut spec = load(name)?;
    let overrides = super::any::parse_overrides(bird, sets, || {
        crate::study::wake_study::WAKE_SET_KEYS
            .iter()
            .map(|(k, _)| k.to_string())
            .collect()
    })?;
    for o in &overrides {
        spec.set(&o.key, &o.value)?;
    }
    if let WakeSource::Optimise { study, sets } = &spec.source {
        super::study::build(study, None, sets).map_err(|e| match e {
            BuildError::Set(source) => BuildError::Set(SetError::Source {
                study: study.clone(),
                source: Box::new(source),
            }),
            other => other,
        })?;
    }
    Ok((spec, overrides))
}

/// Parse a wake study TOML text.
pub fn parse(text: &str, origin: &str) -> Result<WakeStudySpec, PresetError> {
    let f: WakeFile = super::source::from_toml(text, origin)?;
    if f.kind != "wake" {
        return Err(PresetError::parse(
            origin,
            format!("kind = \"{}\" is not \"wake\"", f.kind),
        ));
    }
    let mut settings = WakeSettings::default();
    for (key, value) in &f.wake {
        let v = value
            .as_float()
            .or_else(|| value.as_integer().map(|i| i as f64))
            .or_else(|| value.as_bool().map(|b| if b { 1.0 } else { 0.0 }))
            .ok_or_else(|| {
                PresetError::parse(origin, format!("[wake] {key}: expected a number"))
            })?;
        set_wake(&mut settings, key, v)
            .map_err(|e| PresetError::setting(origin, "[wake] ", SetError::from(e)))?;
    }
    if !(2..=401).contains(&f.plane_nodes) {
        return Err(PresetError::Range {
            origin: origin.into(),
            key: "plane_nodes".into(),
            value: f.plane_nodes.to_string(),
            allowed: "2 ≤ plane_nodes ≤ 401".into(),
        });
    }
    Ok(WakeStudySpec {
        name: f.name,
        description: f.description,
        thesis: f.thesis,
        bird: f.bird,
        source: f.source,
        settings,
        planes_x_m: f.planes_x_m,
        plane_half_width_m: f.plane_half_width_m,
        plane_nodes: f.plane_nodes,
        convergence: f.convergence.into_iter().collect(),
        from_session: None,
        from_solution: None,
    })
}

#[cfg(test)]
mod tests {
    #[test]
    fn built_in_wake_studies_parse() {
        for (name, _) in super::BUILT_IN {
            super::load(name).unwrap_or_else(|e| panic!("{name}: {e}"));
        }
    }
}
