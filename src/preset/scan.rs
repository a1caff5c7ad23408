//! Scan study presets: built-in TOML files under `presets/studies/` (or user
//! files) with `kind = "scan"`; the inverse dynamic model at fixed kinematics.
//!
//! ```toml
//! name = "pronation-scan"
//! description = "…"
//! thesis = "§4.3.3, Fig 24"
//! kind = "scan"
//! scan = "pronation-scan"   # convergence | sensitivity-screening | model-variants | twist | pronation-scan
//! bird = "hummingbird"
//!
//! [kinematics]              # all seven; the scan's description says which enter
//! speed_ms = 0.0
//! frequency_hz = 55.0
//! elevation_deg = 60.0
//! pronation_deg = 70.0
//! stroke_plane_deg = -90.0
//! extension = 1.0
//! downstroke_ratio = 0.5
//!
//! [resolution]              # not for `convergence` (its own grid) or `twist` (analytic)
//! elements = 32
//! timesteps = 400
//!
//! [parameters]              # kind-specific, see crate::study::scan
//! start_deg = 0.0
//! stop_deg = 90.0
//! step_deg = 1.0
//! ```
//!
//! Overrides are `KEY=VALUE` with the keys of [`ScanSpec::set_keys`]:
//! `bird`, `kinematics.NAME`, `resolution.NAME`, `parameters.NAME`.

use serde::Deserialize;

use super::error::BuildError;
use super::error::PresetError;
use crate::model::{FlightCondition, Kinematics, RangeError, Resolution};
use crate::study::scan::{ScanKind, ScanParameters, ScanSpec};

/// Built-in scan presets: (name, TOML text).
pub const BUILT_IN: &[(&str, &str)] = &[
    (
        "convergence",
        include_str!("../../presets/studies/convergence.toml"),
    ),
    (
        "sensitivity-screening",
        include_str!("../../presets/studies/sensitivity-screening.toml"),
    ),
    (
        "model-variants",
        include_str!("../../presets/studies/model-variants.toml"),
    ),
    ("twist", include_str!("../../presets/studies/twist.toml")),
    (
        "pronation-scan",
        include_str!("../../presets/studies/pronation-scan.toml"),
    ),
];

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct ScanFile {
    name: String,
    description: String,
    thesis: String,
    kind: String,
    scan: String,
    bird: String,
    kinematics: KinematicsTable,
    resolution: Option<ResolutionTable>,
    parameters: toml::Table,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct KinematicsTable {
    speed_ms: f64,
    frequency_hz: f64,
    elevation_deg: f64,
    pronation_deg: f64,
    stroke_plane_deg: f64,
    extension: f64,
    downstroke_ratio: f64,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct ResolutionTable {
    elements: usize,
    timesteps: usize,
}

fn params<T: serde::de::DeserializeOwned>(
    table: toml::Table,
    origin: &str,
) -> Result<T, PresetError> {
    T::deserialize(table).map_err(|e| {
        PresetError::parse(
            origin,
            format!("[parameters]: {}", e.to_string().trim().replace('\n', " ")),
        )
    })
}

/// The `[resolution]` table: required by the scans that use one, refused by
/// the others (which default it).
fn resolution(
    kind: ScanKind,
    table: Option<&ResolutionTable>,
    origin: &str,
) -> Result<Resolution, PresetError> {
    Ok(match (table, kind.uses_resolution()) {
        (Some(r), true) => Resolution {
            elements: r.elements,
            timesteps: r.timesteps,
        },
        (None, true) => {
            return Err(PresetError::parse(
                origin,
                format!("the {kind} scan needs a [resolution] table (elements, timesteps)"),
            ))
        }
        (Some(_), false) => {
            return Err(PresetError::parse(
                origin,
                format!(
                    "the {kind} scan takes no [resolution] table ({})",
                    if kind == ScanKind::Convergence {
                        "its resolutions are parameters.elements and parameters.timesteps"
                    } else {
                        "it is analytic; parameters.samples sets the time points"
                    }
                ),
            ))
        }
        (None, false) => Resolution::default(),
    })
}

/// The `[parameters]` table as the parameters of `kind`.
fn parameters(
    kind: ScanKind,
    table: toml::Table,
    origin: &str,
) -> Result<ScanParameters, PresetError> {
    Ok(match kind {
        ScanKind::Convergence => ScanParameters::Convergence(params(table, origin)?),
        ScanKind::SensitivityScreening => {
            ScanParameters::SensitivityScreening(params(table, origin)?)
        }
        ScanKind::ModelVariants => ScanParameters::ModelVariants(params(table, origin)?),
        ScanKind::Twist => ScanParameters::Twist(params(table, origin)?),
        ScanKind::PronationScan => ScanParameters::PronationScan(params(table, origin)?),
    })
}

/// Parse a scan TOML text; `origin` names it in error messages.
pub fn parse(text: &str, origin: &str) -> Result<ScanSpec, PresetError> {
    let f: ScanFile = super::source::from_toml(text, origin)?;
    if f.kind != "scan" {
        return Err(PresetError::parse(
            origin,
            format!(
                "kind = \"{}\" is not a scan (allowed: \"scan\"; optimisation studies are read by preset::study)",
                f.kind
            ),
        ));
    }
    let kind: ScanKind = f
        .scan
        .parse()
        .map_err(|e| PresetError::name(origin, "scan", e))?;
    let resolution = resolution(kind, f.resolution.as_ref(), origin)?;
    let parameters = parameters(kind, f.parameters, origin)?;
    let k = &f.kinematics;
    let spec = ScanSpec {
        name: f.name,
        description: f.description,
        thesis: f.thesis,
        bird: f.bird,
        kind,
        kinematics: Kinematics {
            frequency_hz: k.frequency_hz,
            elevation_deg: k.elevation_deg,
            pronation_deg: k.pronation_deg,
            stroke_plane_deg: k.stroke_plane_deg,
            extension: k.extension,
            downstroke_ratio: k.downstroke_ratio,
        },
        condition: FlightCondition::level(k.speed_ms),
        resolution,
        parameters,
    };
    // Values that do not enter the scan must still be valid kinematics.
    let kinematics_range = |e: RangeError| PresetError::Range {
        origin: origin.into(),
        key: format!("kinematics.{}", e.field),
        value: e.value.to_string(),
        allowed: e.allowed,
    };
    spec.kinematics.validate().map_err(kinematics_range)?;
    spec.condition.validate().map_err(kinematics_range)?;
    spec.validate()
        .map_err(|e| PresetError::setting(origin, "", e))?;
    Ok(spec)
}

/// Name, description and thesis section of every built-in scan.
pub fn list() -> Vec<(String, String, String)> {
    BUILT_IN
        .iter()
        .filter_map(|(name, text)| {
            let spec = parse(text, name).ok()?;
            Some((spec.name, spec.description, spec.thesis))
        })
        .collect()
}

/// True for a built-in scan name, or a TOML file whose `kind = "scan"`.
pub fn is_scan(name: &str) -> bool {
    super::source::is_kind(name, BUILT_IN, "scan")
}

/// Load a scan by built-in name or TOML path.
pub fn load(name_or_path: &str) -> Result<ScanSpec, PresetError> {
    super::source::load("scan", "scan", name_or_path, BUILT_IN, "", parse).map(|(value, _)| value)
}

/// Build a scan from the preset `name`, an optional bird and `KEY=VALUE`
/// overrides applied in order (as [`super::study::build`] does for
/// optimisation studies). Returns the validated spec and the overrides as given.
pub fn build(
    name: &str,
    bird: Option<&str>,
    sets: &[String],
) -> Result<(ScanSpec, Vec<crate::session::Override>), BuildError> {
    let mut spec = load(name)?;
    let overrides = super::any::parse_overrides(bird, sets, || {
        spec.set_keys().into_iter().map(|(k, _)| k).collect()
    })?;
    for o in &overrides {
        spec.set(&o.key, &o.value)?;
    }
    spec.validate()?;
    Ok((spec, overrides))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn built_in_scans_parse() {
        for (name, _) in BUILT_IN {
            let spec = load(name).unwrap_or_else(|e| panic!("{name}: {e}"));
            assert_eq!(&spec.name, name);
            assert_eq!(spec.kind.name(), *name);
            assert!(is_scan(name));
        }
        assert_eq!(list().len(), BUILT_IN.len());
        assert!(!is_scan("min-power-cruise"));
    }
}
