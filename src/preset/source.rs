//! Where a preset's text comes from: a built-in name or a TOML file. Shared
//! by the bird, study, scan and wake presets.

use std::path::Path;

use super::error::PresetError;

/// Built-in presets of one kind: `(name, TOML text)`.
pub type BuiltIn = [(&'static str, &'static str)];

/// Resolve `spec` to a built-in preset (labelled `built-in LABEL `spec``) or a
/// TOML file (labelled by its path) and parse it with `parse(text, origin)`.
/// Neither: [`PresetError::Unknown`] listing the built-in names, plus `hint`.
pub fn load<T>(
    kind: &'static str,
    label: &str,
    spec: &str,
    built_in: &BuiltIn,
    hint: &str,
    parse: impl Fn(&str, &str) -> Result<T, PresetError>,
) -> Result<T, PresetError> {
    if let Some((_, text)) = built_in.iter().find(|(name, _)| *name == spec) {
        return parse(text, &format!("built-in {label} `{spec}`"));
    }
    let path = Path::new(spec);
    if path.is_file() {
        let text = std::fs::read_to_string(path).map_err(|source| PresetError::Read {
            path: path.to_path_buf(),
            source,
        })?;
        return parse(&text, &path.display().to_string());
    }
    let names: Vec<&str> = built_in.iter().map(|(n, _)| *n).collect();
    Err(unknown(kind, spec, &names, hint))
}

/// [`PresetError::Unknown`] for `name` among the built-in `names` of
/// `kind` (`bird`, `study`), with the closest names.
pub fn unknown(kind: &'static str, name: &str, names: &[&str], hint: &str) -> PresetError {
    PresetError::Unknown {
        kind,
        plural: plural(kind),
        name: name.to_string(),
        closest: closest(name, names),
        available: names.iter().map(|n| n.to_string()).collect(),
        hint: hint.to_string(),
    }
}

fn plural(kind: &str) -> &'static str {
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
