//! Birds from measurements: `kind = "measured"` files (and the older
//! `kind = "allometric"` files of mass alone) and the command line's
//! `mass:KG[,span:M][,area:M2 | ,ar:AR][,wing_mass:KG]` (docs/species.md §1).
//! The values are derived by [`crate::model::species::derive`].

use serde::Deserialize;

use super::{Form, LoadedBird};
use crate::model::species::{derive, FieldNames, Measurements};
use crate::preset::error::PresetError;

/// The keys of a bird given on the command line.
pub const COMMAND_LINE: FieldNames = FieldNames {
    mass: "mass",
    span: "span",
    area: "area",
    aspect_ratio: "ar",
    wing_mass: "wing_mass",
};

/// How a bird is given on the command line, for messages and help.
pub const COMMAND_LINE_HELP: &str = "mass:KG for an allometric bird, or measurements mass:KG,span:M,area:M2 (or ar:AR instead of area; wing_mass:KG for one wing), e.g. mass:0.4,span:0.67,area:0.065";

/// The command-line keys with the unit each takes.
const KEYS: &[(&str, &str)] = &[
    ("mass", "kilograms"),
    ("span", "metres"),
    ("area", "square metres"),
    ("ar", "a number"),
    ("wing_mass", "kilograms"),
];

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

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct MeasuredFile {
    name: String,
    #[allow(dead_code)]
    description: String,
    #[allow(dead_code)]
    kind: String,
    measured: Measurements,
}

/// True when `spec` is a bird given as measurements: its first
/// `KEY:VALUE` has one of the command line's keys.
pub fn looks_measured(spec: &str) -> bool {
    spec.split(',')
        .next()
        .and_then(|kv| kv.split_once(':'))
        .is_some_and(|(key, _)| KEYS.iter().any(|(k, _)| *k == key.trim()))
}

/// A `kind = "allometric"` or `kind = "measured"` file (its `kind` is
/// checked by the caller).
pub(super) fn from_file(
    text: &str,
    origin: &str,
    description: String,
) -> Result<LoadedBird, PresetError> {
    let table: toml::Table = crate::preset::source::from_toml(text, origin)?;
    let (name, measurements) = if table.get("kind").and_then(|k| k.as_str()) == Some("allometric") {
        let f: AllometricFile = crate::preset::source::from_toml(text, origin)?;
        (f.name, Measurements::mass_only(f.mass_kg))
    } else {
        let f: MeasuredFile = crate::preset::source::from_toml(text, origin)?;
        (f.name, f.measured)
    };
    loaded(&name, measurements, &FieldNames::FILE, origin, description)
}

fn loaded(
    name: &str,
    measurements: Measurements,
    names: &FieldNames,
    origin: &str,
    description: String,
) -> Result<LoadedBird, PresetError> {
    let derivation =
        derive(&measurements, names).map_err(|e| PresetError::from_range(origin, e))?;
    let only_mass = measurements == Measurements::mass_only(measurements.mass_kg);
    Ok(LoadedBird {
        bird: derivation.bird(name),
        description,
        form: if only_mass {
            Form::Allometric
        } else {
            Form::Measured
        },
        derivation: Some(derivation),
    })
}

/// The number of a `KEY:VALUE` of the command line.
fn number(origin: &str, key: &str, value: &str) -> Result<f64, PresetError> {
    let unit = KEYS.iter().find(|(k, _)| *k == key).map_or("", |(_, u)| *u);
    value.trim().parse().map_err(|_| PresetError::Range {
        origin: origin.into(),
        key: key.into(),
        value: value.into(),
        allowed: format!("a number of {unit} (e.g. {key}:0.4)"),
    })
}

/// The measurements of a command-line bird, each key at most once, mass required.
fn parse_command_line(spec: &str, origin: &str) -> Result<Measurements, PresetError> {
    let mut slots: [Option<f64>; 5] = [None; 5];
    for part in spec.split(',').map(str::trim).filter(|p| !p.is_empty()) {
        let (key, value) = part.split_once(':').ok_or_else(|| {
            PresetError::parse(
                origin,
                format!("`{part}` is not KEY:VALUE ({COMMAND_LINE_HELP})"),
            )
        })?;
        let key = key.trim();
        let i = KEYS.iter().position(|(k, _)| *k == key).ok_or_else(|| {
            let keys: Vec<&str> = KEYS.iter().map(|(k, _)| *k).collect();
            PresetError::parse(
                origin,
                format!("unknown key `{key}` (keys: {})", keys.join(", ")),
            )
        })?;
        if slots[i].is_some() {
            return Err(PresetError::parse(
                origin,
                format!("`{key}` is given twice"),
            ));
        }
        slots[i] = Some(number(origin, key, value)?);
    }
    let [mass, span, area, aspect_ratio, wing_mass] = slots;
    let mass_kg =
        mass.ok_or_else(|| PresetError::parse(origin, "the body mass mass:KG is required"))?;
    Ok(Measurements {
        mass_kg,
        wingspan_m: span,
        wing_area_m2: area,
        aspect_ratio,
        wing_mass_kg: wing_mass,
    })
}

/// The bird's name: `mass:KG` alone as [`crate::model::Bird::allometric`]
/// names it, else every key given, in a fixed order.
fn canonical_name(m: &Measurements) -> String {
    let pairs = [
        ("mass", Some(m.mass_kg)),
        ("span", m.wingspan_m),
        ("area", m.wing_area_m2),
        ("ar", m.aspect_ratio),
        ("wing_mass", m.wing_mass_kg),
    ];
    pairs
        .iter()
        .filter_map(|(k, v)| v.map(|v| format!("{k}:{v}")))
        .collect::<Vec<_>>()
        .join(",")
}

/// A bird given on the command line as measurements (see [`looks_measured`]).
pub(super) fn from_command_line(spec: &str) -> Result<LoadedBird, PresetError> {
    let origin = format!("--bird {spec}");
    let m = parse_command_line(spec, &origin)?;
    let name = canonical_name(&m);
    let description = format!("bird from measurements {name} (docs/species.md §3)");
    let bird = loaded(&name, m, &COMMAND_LINE, &origin, description)?;
    bird.bird
        .validate()
        .map_err(|e| PresetError::from_range(&origin, e))?;
    Ok(bird)
}
