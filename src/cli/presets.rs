//! `wingbeat presets`: the bird and study presets.

use serde_json::json;

use super::error::CliResult;
use super::output::print_json;
use crate::preset;

/// One row of the preset listing.
#[derive(Debug, Clone, serde::Serialize)]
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
        return print_json(&json!({ "presets": rows }));
    }
    let width = rows.iter().map(|r| r.name.len()).max().unwrap_or(4).max(4);
    outln!("{:<width$}  {:<6}  description", "name", "kind")?;
    for r in &rows {
        outln!("{:<width$}  {:<6}  {}", r.name, r.kind, r.description)?;
    }
    outln!("\nBirds also: --bird mass:KG (allometric, van den Berg & Rayner 1995) or --bird FILE.toml.")?;
    Ok(())
}
