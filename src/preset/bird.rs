//! Bird presets: built-in TOML files under `presets/birds/`, user TOML files,
//! and allometric birds `mass:KG` (thesis §5.3).
//!
//! A bird file has `kind = "explicit"` with `[body]`, `[wing]`, `[aero]` and
//! `[environment]` tables, or `kind = "allometric"` with `mass_kg`. Unknown
//! keys, missing keys, non-finite and out-of-range values are errors that name
//! the file and the key.

use serde::Deserialize;

mod record;

pub use record::{
    BirdOverride, BirdParameters, BirdRecord, BirdSource, BodyParameters, EnvironmentParameters,
    WingParameters,
};

use super::error::PresetError;
use crate::model::{Bird, SectionCoefficients};
use crate::study::error::BirdError;

/// Built-in bird presets: (name, TOML text).
pub const BUILT_IN: &[(&str, &str)] = &[
    ("pigeon", include_str!("../../presets/birds/pigeon.toml")),
    (
        "hummingbird",
        include_str!("../../presets/birds/hummingbird.toml"),
    ),
    (
        "allometric-1kg",
        include_str!("../../presets/birds/allometric-1kg.toml"),
    ),
];

/// Smallest and largest body mass (kg) accepted for an allometric bird.
pub const ALLOMETRIC_MASS_RANGE: (f64, f64) = (0.001, 50.0);

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct Header {
    name: String,
    description: String,
    kind: String,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct ExplicitFile {
    name: String,
    description: String,
    #[allow(dead_code)]
    kind: String,
    body: BodyParameters,
    wing: WingParameters,
    aero: SectionCoefficients,
    environment: EnvironmentParameters,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct AllometricFile {
    name: String,
    #[allow(dead_code)]
    description: String,
    #[allow(dead_code)]
    kind: String,
    mass_kg: f64,
}

/// What `wingbeat presets` (and the workbench) list of a bird preset.
#[derive(Debug, Clone, PartialEq, serde::Serialize, schemars::JsonSchema)]
pub struct BirdSummary {
    /// Preset name (what `--bird` takes).
    pub name: String,
    /// The file's `kind`: `explicit`, `allometric` (and, once registered, `measured`).
    pub kind: String,
    /// Body mass m (kg).
    pub mass_kg: f64,
    /// Wing span, tip to tip (m): 2 l* for a bird given by its one-wing
    /// parameters (the model's wings meet at the shoulder; no body width).
    pub span_m: f64,
    /// Where its numbers come from: the file's one-line description, which
    /// names the species and the source.
    pub source: String,
}

/// Every built-in bird as listed: its name, kind, mass, span and source.
/// The one list of bird rows (`wingbeat presets`, `presets --json`).
pub fn summaries() -> Vec<BirdSummary> {
    BUILT_IN
        .iter()
        .filter_map(|(name, text)| {
            let header = parse_header(text, name).ok()?;
            let bird = parse(text, name).ok()?;
            Some(BirdSummary {
                name: header.name,
                kind: header.kind,
                mass_kg: bird.body_mass_kg,
                span_m: 2.0 * bird.wing_length_m,
                source: header.description,
            })
        })
        .collect()
}

/// Resolve a `--bird` argument: `mass:KG`, a built-in name, or a TOML path.
pub fn load(spec: &str) -> Result<Bird, PresetError> {
    resolve_spec(spec).map(|(bird, _, _)| bird)
}

/// The record of the bird `spec` (`mass:KG`, a built-in name or a TOML
/// path) as a study with the bird overrides `overrides` flies it: its
/// source (a file by absolute path and the SHA-256 of the bytes parsed)
/// and every parameter (docs/formats.md#provenance-bird).
pub fn record(spec: &str, overrides: &[(String, f64)]) -> Result<BirdRecord, PresetError> {
    let (bird, form, source) = resolve_spec(spec)?;
    Ok(BirdRecord::new(spec, &form, source, &bird, overrides))
}

/// The bird `spec`, its kind (`explicit`, `allometric`) and where it came from.
fn resolve_spec(spec: &str) -> Result<(Bird, String, BirdSource), PresetError> {
    if let Some(mass) = spec.strip_prefix("mass:") {
        let origin = format!("--bird {spec}");
        let m: f64 = mass.trim().parse().map_err(|_| PresetError::Range {
            origin: origin.clone(),
            key: "mass".into(),
            value: mass.into(),
            allowed: allometric_range_text(),
        })?;
        let bird = allometric(m, &origin)?;
        return Ok((
            bird,
            "allometric".into(),
            BirdSource::Allometric { mass_kg: m },
        ));
    }
    let (bird, text) = super::source::load(
        "bird",
        "bird",
        spec,
        BUILT_IN,
        ", or mass:KG for an allometric bird",
        parse,
    )?;
    let form = parse_header(&text.text, spec)?.kind;
    let source = BirdSource::Preset(text.source());
    Ok((bird, form, source))
}

/// [`load`] as a [`BirdResolver`](crate::study::run::BirdResolver): what
/// the run layer injects into `study` to turn bird names into parameters.
pub fn resolve(spec: &str) -> Result<Bird, BirdError> {
    Ok(load(spec)?)
}

fn allometric_range_text() -> String {
    format!(
        "{} ≤ mass_kg ≤ {} (a number of kilograms, e.g. mass:0.4)",
        ALLOMETRIC_MASS_RANGE.0, ALLOMETRIC_MASS_RANGE.1
    )
}

fn allometric(mass_kg: f64, origin: &str) -> Result<Bird, PresetError> {
    let (lo, hi) = ALLOMETRIC_MASS_RANGE;
    if !(mass_kg.is_finite() && (lo..=hi).contains(&mass_kg)) {
        return Err(PresetError::Range {
            origin: origin.to_string(),
            key: "mass_kg".into(),
            value: mass_kg.to_string(),
            allowed: allometric_range_text(),
        });
    }
    Ok(Bird::allometric(mass_kg))
}

fn parse_header(text: &str, origin: &str) -> Result<Header, PresetError> {
    // Only the three header keys: read them leniently, the full parse is strict.
    let value: toml::Table = super::source::from_toml(text, origin)?;
    let get = |key: &str| {
        value
            .get(key)
            .and_then(|v| v.as_str())
            .map(str::to_string)
            .ok_or_else(|| PresetError::parse(origin, format!("missing string key `{key}`")))
    };
    Ok(Header {
        name: get("name")?,
        description: get("description")?,
        kind: get("kind")?,
    })
}

/// Parse a bird TOML text; `origin` names it in error messages.
pub fn parse(text: &str, origin: &str) -> Result<Bird, PresetError> {
    let header = parse_header(text, origin)?;
    let bird = match header.kind.as_str() {
        "explicit" => {
            let f: ExplicitFile = super::source::from_toml(text, origin)?;
            let _ = f.description;
            BirdParameters {
                body: f.body,
                wing: f.wing,
                aero: f.aero,
                environment: f.environment,
            }
            .bird(&f.name)
        }
        "allometric" => {
            let f: AllometricFile = super::source::from_toml(text, origin)?;
            let mut bird = allometric(f.mass_kg, origin)?;
            bird.name = f.name;
            bird
        }
        other => {
            return Err(PresetError::parse(
                origin,
                format!(
                    "kind = \"{other}\" is not a bird kind (allowed: \"explicit\", \"allometric\")"
                ),
            ))
        }
    };
    bird.validate()
        .map_err(|e| PresetError::from_range(origin, e))?;
    Ok(bird)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn built_in_birds_parse() {
        for (name, _) in BUILT_IN {
            let bird = load(name).unwrap_or_else(|e| panic!("{name}: {e}"));
            assert_eq!(&bird.name, name);
        }
        assert_eq!(summaries().len(), BUILT_IN.len());
    }

    #[test]
    fn the_pigeon_summary_is_thesis_table_1() {
        let all = summaries();
        let pigeon = all.iter().find(|b| b.name == "pigeon").unwrap();
        assert_eq!(pigeon.mass_kg, 0.40);
        assert!((pigeon.span_m - 0.64).abs() < 1e-12);
        assert!(pigeon.source.contains("Table 1"), "{}", pigeon.source);
    }

    #[test]
    fn pigeon_preset_is_the_design_pigeon() {
        let file = load("pigeon").unwrap();
        let code = Bird::pigeon();
        assert_eq!(file, code);
    }

    #[test]
    fn allometric_forms_agree() {
        let a = load("mass:1").unwrap();
        let b = load("allometric-1kg").unwrap();
        assert_eq!(a.wing_length_m, b.wing_length_m);
        assert!((a.wing_length_m - 0.528).abs() < 1e-12);
    }
}
