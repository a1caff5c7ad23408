//! Bird presets: the built-in TOML files of `presets/birds/` (the thesis's
//! pigeon and hummingbird, an allometric bird and the species library of
//! `docs/species.md`), user TOML files, and birds given on the command line
//! as measurements (`mass:KG`, `mass:KG,span:M,area:M2`, …).
//!
//! A bird file has `kind = "explicit"` with `[body]`, `[wing]`, `[aero]` and
//! `[environment]` tables (the thesis's parameters themselves), `kind =
//! "allometric"` with `mass_kg`, or `kind = "measured"` with a `[measured]`
//! table of what biologists measure (docs/species.md §1), from which
//! [`crate::model::species::derive`] fills in the rest. Unknown keys, missing
//! keys, non-finite, out-of-range and inconsistent values are errors that
//! name the file (or the command line) and the key.

mod measured;
mod record;
mod summary;

use serde::Deserialize;

use super::error::PresetError;
use crate::model::species::{Derivation, MASS_RANGE_KG};
use crate::model::{Bird, SectionCoefficients};
use crate::study::error::BirdError;
pub use measured::{looks_measured, COMMAND_LINE, COMMAND_LINE_HELP};
pub use record::{
    BirdOverride, BirdParameters, BirdRecord, BirdSource, BodyParameters, EnvironmentParameters,
    WingParameters,
};
pub use summary::{summaries, summary, BirdSummary};

/// `(name, TOML text)` of bird files in `presets/birds/`, by file name.
macro_rules! bird_files {
    ($($name:literal),* $(,)?) => {
        &[$(($name, include_str!(concat!("../../../presets/birds/", $name, ".toml")))),*]
    };
}

/// Built-in bird presets: (name, TOML text). The thesis's birds first, then
/// the species library lightest to heaviest (docs/species.md §7). A file
/// added to `presets/birds/` is used by path at once; listing it here makes
/// it built-in (a test checks that every file of the directory is listed).
pub const BUILT_IN: &[(&str, &str)] = bird_files![
    "pigeon",
    "hummingbird",
    "allometric-1kg",
    "rufous-hummingbird",
    "goldcrest",
    "eurasian-siskin",
    "barn-swallow",
    "great-tit",
    "common-chaffinch",
    "thrush-nightingale",
    "common-swift",
    "eurasian-skylark",
    "dunlin",
    "song-thrush",
    "common-starling",
    "arctic-tern",
    "eurasian-sparrowhawk",
    "common-kestrel",
    "western-jackdaw",
    "eurasian-teal",
    "rock-pigeon",
    "black-headed-gull",
    "common-gull",
    "eurasian-oystercatcher",
    "common-wood-pigeon",
    "hooded-crow",
    "eurasian-curlew",
    "eurasian-wigeon",
    "peregrine-falcon",
    "red-kite",
    "herring-gull",
    "common-buzzard",
    "mallard",
    "common-raven",
    "grey-heron",
    "brent-goose",
    "red-throated-loon",
    "common-eider",
    "great-black-backed-gull",
    "black-throated-loon",
    "great-cormorant",
    "greylag-goose",
    "white-stork",
    "golden-eagle",
    "white-tailed-eagle",
    "common-crane",
    "great-white-pelican",
    "mute-swan",
    "wandering-albatross",
    "whooper-swan",
];

/// Smallest and largest body mass (kg) accepted for an allometric or measured bird.
pub const ALLOMETRIC_MASS_RANGE: (f64, f64) = MASS_RANGE_KG;

/// How a bird's parameters were obtained.
#[derive(
    Debug, Clone, Copy, PartialEq, Eq, serde::Serialize, serde::Deserialize, schemars::JsonSchema,
)]
#[serde(rename_all = "kebab-case")]
pub enum Form {
    /// The thesis's parameters, given in an explicit file.
    Explicit,
    /// Mass alone, the allometric rules (`kind = "allometric"` or `mass:KG`).
    Allometric,
    /// Measurements and the derivation rules (`kind = "measured"` or `mass:KG,span:M,…`).
    Measured,
}

impl Form {
    /// The name of the form (a bird file's `kind`).
    pub fn name(self) -> &'static str {
        match self {
            Form::Explicit => "explicit",
            Form::Allometric => "allometric",
            Form::Measured => "measured",
        }
    }
}

/// A bird as loaded: its parameters, its description and, for a bird from
/// measurements (or mass alone), the derivation that gave them.
#[derive(Debug, Clone, PartialEq)]
pub struct LoadedBird {
    /// The model's parameters.
    pub bird: Bird,
    /// One-line description.
    pub description: String,
    /// How the parameters were obtained.
    pub form: Form,
    /// The rules that gave each value (not for explicit files).
    pub derivation: Option<Derivation>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct ExplicitFile {
    name: String,
    #[allow(dead_code)]
    description: String,
    #[allow(dead_code)]
    kind: String,
    body: BodyParameters,
    wing: WingParameters,
    aero: SectionCoefficients,
    environment: EnvironmentParameters,
}

/// Resolve a `--bird` argument: measurements (`mass:KG`, `mass:KG,span:M,area:M2`,
/// …), a built-in name, or a TOML path.
pub fn load(spec: &str) -> Result<Bird, PresetError> {
    Ok(load_described(spec)?.bird)
}

/// [`load`], with the bird's description and derivation.
pub fn load_described(spec: &str) -> Result<LoadedBird, PresetError> {
    Ok(resolve_spec(spec)?.0)
}

/// The record of the bird `spec` (measurements such as `mass:KG`, a
/// built-in name or a TOML path) as a study with the bird overrides
/// `overrides` flies it: its source (a file by absolute path and the
/// SHA-256 of the bytes parsed; the measurements of the command line),
/// every parameter, and for a bird from measurements the rule that gave
/// each derived value (docs/formats.md#provenance-bird).
pub fn record(spec: &str, overrides: &[(String, f64)]) -> Result<BirdRecord, PresetError> {
    let (loaded, source) = resolve_spec(spec)?;
    Ok(
        BirdRecord::new(spec, loaded.form.name(), source, &loaded.bird, overrides)
            .with_derivation(loaded.derivation),
    )
}

/// The bird `spec` as loaded, and where it came from.
fn resolve_spec(spec: &str) -> Result<(LoadedBird, BirdSource), PresetError> {
    if looks_measured(spec) {
        let loaded = measured::from_command_line(spec)?;
        let measured = loaded
            .derivation
            .as_ref()
            .map(|d| d.measured)
            .expect("a bird from measurements has its derivation");
        let source = if loaded.form == Form::Allometric {
            BirdSource::Allometric {
                mass_kg: measured.mass_kg,
            }
        } else {
            BirdSource::Measured { measured }
        };
        return Ok((loaded, source));
    }
    let (loaded, text) = super::source::load(
        "bird",
        "bird",
        spec,
        BUILT_IN,
        &format!(", or {COMMAND_LINE_HELP}"),
        parse_described,
    )?;
    Ok((loaded, BirdSource::Preset(text.source())))
}

/// [`load`] as a [`BirdResolver`](crate::study::run::BirdResolver): what
/// the run layer injects into `study` to turn bird names into parameters.
pub fn resolve(spec: &str) -> Result<Bird, BirdError> {
    Ok(load(spec)?)
}

/// The string value of a top-level key, read leniently (the full parse is strict).
fn header(text: &str, origin: &str, key: &str) -> Result<String, PresetError> {
    let value: toml::Table = super::source::from_toml(text, origin)?;
    value
        .get(key)
        .and_then(|v| v.as_str())
        .map(str::to_string)
        .ok_or_else(|| PresetError::parse(origin, format!("missing string key `{key}`")))
}

/// Parse a bird TOML text; `origin` names it in error messages.
pub fn parse(text: &str, origin: &str) -> Result<Bird, PresetError> {
    Ok(parse_described(text, origin)?.bird)
}

/// [`parse`], with the bird's description and derivation.
pub fn parse_described(text: &str, origin: &str) -> Result<LoadedBird, PresetError> {
    let description = header(text, origin, "description")?;
    header(text, origin, "name")?;
    let loaded = match header(text, origin, "kind")?.as_str() {
        "explicit" => {
            let f: ExplicitFile = super::source::from_toml(text, origin)?;
            LoadedBird {
                bird: explicit_bird(f),
                description,
                form: Form::Explicit,
                derivation: None,
            }
        }
        "allometric" | "measured" => measured::from_file(text, origin, description)?,
        other => {
            return Err(PresetError::parse(
                origin,
                format!(
                    "kind = \"{other}\" is not a bird kind (allowed: \"explicit\", \"allometric\", \"measured\")"
                ),
            ))
        }
    };
    loaded
        .bird
        .validate()
        .map_err(|e| PresetError::from_range(origin, e))?;
    Ok(loaded)
}

fn explicit_bird(f: ExplicitFile) -> Bird {
    BirdParameters {
        body: f.body,
        wing: f.wing,
        aero: f.aero,
        environment: f.environment,
    }
    .bird(&f.name)
}

#[cfg(test)]
mod tests;
