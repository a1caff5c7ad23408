//! Where a preset's text comes from: a built-in name or a TOML file. Shared
//! by the bird, study, scan and wake presets.

use std::path::{Path, PathBuf};

use schemars::JsonSchema;
use serde::{Deserialize, Serialize};

use super::error::PresetError;

/// Built-in presets of one kind: `(name, TOML text)`.
pub type BuiltIn = [(&'static str, &'static str)];

/// Where a preset's text was found.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum Found {
    /// The built-in preset of this name.
    BuiltIn(&'static str),
    /// A file, by its absolute path.
    File(PathBuf),
}

/// A preset's text, where it was found and the SHA-256 of its bytes (hex).
#[derive(Debug, Clone)]
pub struct Text {
    /// Where it was found.
    pub found: Found,
    /// The text.
    pub text: String,
    /// SHA-256 of the bytes read, lowercase hex.
    pub sha256: String,
}

/// Where a preset came from, as a run records it
/// (docs/formats.md#provenance).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(tag = "kind", rename_all = "kebab-case")]
pub enum PresetSource {
    /// A built-in preset (compiled into the program).
    BuiltIn {
        /// Preset name.
        name: String,
        /// SHA-256 of the preset's text (lowercase hex).
        sha256: String,
    },
    /// A preset file, read when the run was planned.
    File {
        /// Absolute path of the file.
        path: String,
        /// SHA-256 of the file's bytes as read (lowercase hex).
        sha256: String,
    },
}

impl Text {
    /// Where it came from, for the record.
    pub fn source(&self) -> PresetSource {
        let sha256 = self.sha256.clone();
        match &self.found {
            Found::BuiltIn(name) => PresetSource::BuiltIn {
                name: name.to_string(),
                sha256,
            },
            Found::File(path) => PresetSource::File {
                path: path.display().to_string(),
                sha256,
            },
        }
    }

    /// How error messages name it: `built-in LABEL `NAME`` or the path as given.
    fn origin(&self, label: &str, spec: &str) -> String {
        match &self.found {
            Found::BuiltIn(name) => format!("built-in {label} `{name}`"),
            Found::File(_) => spec.to_string(),
        }
    }
}

/// SHA-256 of `bytes`, lowercase hex.
pub fn sha256_hex(bytes: &[u8]) -> String {
    use sha2::Digest;
    sha2::Sha256::digest(bytes)
        .iter()
        .map(|b| format!("{b:02x}"))
        .collect()
}

/// The text of `spec`: a built-in preset or a TOML file (read once, so the
/// hash is that of the text parsed). Neither: [`PresetError::Unknown`]
/// listing the built-in names, plus `hint`.
pub fn find(
    kind: &'static str,
    spec: &str,
    built_in: &BuiltIn,
    hint: &str,
) -> Result<Text, PresetError> {
    if let Some((name, text)) = built_in.iter().find(|(name, _)| *name == spec) {
        return Ok(Text {
            found: Found::BuiltIn(name),
            text: text.to_string(),
            sha256: sha256_hex(text.as_bytes()),
        });
    }
    let path = Path::new(spec);
    if path.is_file() {
        let read_error = |source| PresetError::Read {
            path: path.to_path_buf(),
            source,
        };
        let bytes = std::fs::read(path).map_err(read_error)?;
        let sha256 = sha256_hex(&bytes);
        let text = String::from_utf8(bytes)
            .map_err(|e| read_error(std::io::Error::new(std::io::ErrorKind::InvalidData, e)))?;
        let absolute = std::fs::canonicalize(path).map_err(read_error)?;
        return Ok(Text {
            found: Found::File(absolute),
            text,
            sha256,
        });
    }
    let names: Vec<&str> = built_in.iter().map(|(n, _)| *n).collect();
    Err(unknown(kind, spec, &names, hint))
}

/// [`PresetError::Unknown`] for `name` among the built-in `names` of
/// `kind` (`bird`, `study`), with the closest names.
pub fn unknown(kind: &'static str, name: &str, names: &[&str], hint: &str) -> PresetError {
    PresetError::Unknown {
        kind,
        name: name.to_string(),
        closest: closest(name, names).into_boxed_slice(),
        available: names.iter().map(|n| n.to_string()).collect(),
        hint: hint.to_string(),
    }
}

/// The plural of a preset kind (`birds`, `studies`).
pub(crate) fn plural(kind: &str) -> &'static str {
    match kind {
        "bird" => "birds",
        "scan" => "scans",
        "wake study" => "wake studies",
        _ => "studies",
    }
}

/// Most names offered as "did you mean".
const MOST_CLOSEST: usize = 3;

/// The names within a small edit distance of `name` (Levenshtein, at most
/// a third of its length and at least 2), or that contain it or it
/// contains, closest first.
pub fn closest(name: &str, names: &[&str]) -> Vec<String> {
    let query = name.to_lowercase();
    let limit = (query.chars().count() / 3).max(2);
    let mut scored: Vec<(usize, &str)> = names
        .iter()
        .filter_map(|&n| {
            let d = strsim::levenshtein(&query, &n.to_lowercase());
            let within = d <= limit || (query.len() >= 3 && n.contains(query.as_str()));
            within.then_some((d, n))
        })
        .collect();
    scored.sort();
    scored
        .into_iter()
        .take(MOST_CLOSEST)
        .map(|(_, n)| n.to_string())
        .collect()
}

/// Resolve `spec` to a built-in preset (labelled `built-in LABEL `spec``) or a
/// TOML file (labelled by its path) and parse it with `parse(text, origin)`:
/// the value, and the text it parsed with where it was found. Neither:
/// [`PresetError::Unknown`] listing the built-in names, plus `hint`.
pub fn load<T>(
    kind: &'static str,
    label: &str,
    spec: &str,
    built_in: &BuiltIn,
    hint: &str,
    parse: impl Fn(&str, &str) -> Result<T, PresetError>,
) -> Result<(T, Text), PresetError> {
    let text = find(kind, spec, built_in, hint)?;
    let value = parse(&text.text, &text.origin(label, spec))?;
    Ok((value, text))
}

/// True for a built-in name, or a TOML file whose top-level `kind` is `kind`.
pub fn is_kind(name: &str, built_in: &BuiltIn, kind: &str) -> bool {
    built_in.iter().any(|(n, _)| *n == name)
        || (Path::new(name).is_file()
            && std::fs::read_to_string(name)
                .ok()
                .and_then(|t| t.parse::<toml::Table>().ok())
                .and_then(|t| t.get("kind").and_then(|k| k.as_str()).map(|k| k == kind))
                .unwrap_or(false))
}

/// Deserialize a preset's TOML `text` (strictly: unknown keys are errors);
/// `origin` names it in the message.
pub fn from_toml<T: serde::de::DeserializeOwned>(
    text: &str,
    origin: &str,
) -> Result<T, PresetError> {
    toml::from_str(text)
        .map_err(|e| PresetError::parse(origin, e.to_string().trim().replace('\n', " ")))
}
