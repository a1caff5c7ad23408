//! `wingbeat presets`: the bird and study presets.

use super::error::CliResult;
use super::output::print_document;
use crate::preset;

/// Version of the `presets --json` document.
pub const PRESETS_SCHEMA_VERSION: u32 = 1;

/// The document of `wingbeat presets --json` (docs/formats.md#presets-json).
#[derive(Debug, Clone, serde::Serialize, schemars::JsonSchema)]
pub struct PresetsDocument {
    /// [`PRESETS_SCHEMA_VERSION`].
    pub schema_version: u32,
    /// Every listed preset.
    pub presets: Vec<PresetRow>,
}

/// One row of the preset listing.
#[derive(Debug, Clone, serde::Serialize, schemars::JsonSchema)]
pub struct PresetRow {
    /// Preset name (what `--bird` or `wingbeat run` takes).
    pub name: String,
    /// `bird` or `study`.
    pub kind: String,
    /// One-line description.
    pub description: String,
}

/// Every built-in preset.
pub fn rows() -> Vec<PresetRow> {
    let studies = preset::study::list()
        .into_iter()
        .map(|(name, description, thesis)| PresetRow {
            name,
            kind: "study".into(),
            description: format!("{description} [{thesis}]"),
        });
    let birds = preset::bird::list().into_iter().map(|b| PresetRow {
        name: b.name,
        kind: "bird".into(),
        description: b.description,
    });
    studies.chain(birds).collect()
}

/// Run `wingbeat presets`.
pub fn run(json_output: bool) -> CliResult {
    let rows = rows();
    if json_output {
        return print_document(&PresetsDocument {
            schema_version: PRESETS_SCHEMA_VERSION,
            presets: rows,
        });
    }
    let width = rows.iter().map(|r| r.name.len()).max().unwrap_or(4).max(4);
    println!("{:<width$}  {:<6}  description", "name", "kind");
    for r in &rows {
        println!("{:<width$}  {:<6}  {}", r.name, r.kind, r.description);
    }
    println!("\nBirds also: --bird mass:KG (allometric, van den Berg & Rayner 1995) or --bird FILE.toml.");
    Ok(())
}
