//! `wingbeat presets`: the bird and study presets; for every bird its
//! measurements and the one-wing values the model uses, each with the rule
//! that gave it (docs/species.md §3).

use super::error::CliResult;
use super::output::{fixed, print_document};
use crate::preset;
use crate::preset::bird::BirdSummary;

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
    /// A bird's measurements and derived values.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub bird: Option<BirdSummary>,
}

/// Which presets `wingbeat presets --kind` lists.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum PresetKind {
    /// Bird presets.
    Bird,
    /// Study presets (optimisations, scans, wake studies).
    Study,
}

/// Every built-in preset (of one kind, if given).
pub fn rows(kind: Option<PresetKind>) -> Vec<PresetRow> {
    let studies = preset::study::list()
        .into_iter()
        .map(|(name, description, thesis)| PresetRow {
            name,
            kind: "study".into(),
            description: format!("{description} [{thesis}]"),
            bird: None,
        });
    let birds = preset::bird::list().into_iter().map(|b| PresetRow {
        name: b.name.clone(),
        kind: "bird".into(),
        description: b.description.clone(),
        bird: Some(b),
    });
    match kind {
        Some(PresetKind::Bird) => birds.collect(),
        Some(PresetKind::Study) => studies.collect(),
        None => studies.chain(birds).collect(),
    }
}

/// Run `wingbeat presets`.
pub fn run(kind: Option<PresetKind>, json_output: bool) -> CliResult {
    let rows = rows(kind);
    if json_output {
        return print_document(&PresetsDocument {
            schema_version: PRESETS_SCHEMA_VERSION,
            presets: rows,
        });
    }
    let (birds, studies): (Vec<&PresetRow>, Vec<&PresetRow>) =
        rows.iter().partition(|r| r.bird.is_some());
    if !studies.is_empty() {
        let width = studies.iter().map(|r| r.name.len()).max().unwrap_or(4);
        println!("{:<width$}  {:<6}  description", "name", "kind");
        for r in &studies {
            println!("{:<width$}  {:<6}  {}", r.name, r.kind, r.description);
        }
    }
    if !birds.is_empty() {
        if !studies.is_empty() {
            println!();
        }
        let summaries: Vec<&BirdSummary> = birds.iter().filter_map(|r| r.bird.as_ref()).collect();
        print!("{}", bird_table(&summaries));
    }
    Ok(())
}

/// A value with its rule's letter (`0.335 r`).
fn ruled(d: &crate::model::species::Derived, scale: f64, decimals: usize) -> String {
    format!("{} {}", fixed(d.value * scale, decimals), d.rule.letter())
}

fn optional(x: Option<f64>, decimals: usize) -> String {
    x.map_or_else(|| "—".to_string(), |v| fixed(v, decimals))
}

/// The birds as a table: measurements, the derived one-wing values with
/// the letter of the rule that gave each, the legend and any warnings.
pub fn bird_table(birds: &[&BirdSummary]) -> String {
    let width = birds.iter().map(|b| b.name.len()).max().unwrap_or(4).max(4);
    let mut out = format!(
        "{:<width$}  {:<10} {:>8} {:>6} {:>8} {:>5}  {:>8} {:>10} {:>9} {:>9} {:>9}  description\n",
        "bird",
        "form",
        "m (kg)",
        "b (m)",
        "S (m²)",
        "AR",
        "l* (m)",
        "S* (m²)",
        "m_w (g)",
        "R_g* (mm)",
        "S_b (cm²)"
    );
    for b in birds {
        out.push_str(&format!(
            "{:<width$}  {:<10} {:>8} {:>6} {:>8} {:>5}  {:>8} {:>10} {:>9} {:>9} {:>9}  {}{}\n",
            b.name,
            b.form.name(),
            fixed(b.mass_kg, 4),
            optional(b.wingspan_m, 3),
            optional(b.total_area_m2.map(|s| s.value), 4),
            optional(b.aspect_ratio, 1),
            ruled(&b.wing_length_m, 1.0, 3),
            ruled(&b.wing_area_m2, 1.0, 5),
            ruled(&b.wing_mass_kg, 1e3, 2),
            ruled(&b.radius_of_gyration_m, 1e3, 1),
            ruled(&b.body_frontal_area_m2, 1e4, 2),
            if b.warnings.is_empty() { "" } else { "(!) " },
            b.description
        ));
    }
    out.push_str(
        "\nrules: m measured · r from span and area: l* = (b − w_b)/2, S* = k c_r l* with c_r = S/(2 k l* + w_b), \
         w_b = 2√(S_b/π) (docs/species.md §3.3–3.5) · a allometric: van den Berg & Rayner 1995 Table 3 \
         (l*, S*, m_w, R_g*), Pennycuick et al. 1988 (S_b) · f given in the file\n",
    );
    for b in birds {
        for w in &b.warnings {
            out.push_str(&format!("(!) {}: {w}\n", b.name));
        }
    }
    out.push_str(&format!(
        "\nBirds also: --bird FILE.toml, or --bird {}.\n",
        preset::bird::COMMAND_LINE_HELP
    ));
    out
}

/// What `wingbeat show` says of a bird: its measurements and every derived
/// one-wing value with the rule that gave it.
pub fn bird_lines(b: &BirdSummary) -> Vec<String> {
    let mut head = format!(
        "bird     {} ({}): m {} kg",
        b.name,
        b.form.name(),
        b.mass_kg
    );
    if let Some(span) = b.wingspan_m {
        head.push_str(&format!(", b {span} m"));
    }
    if let Some(ar) = b.aspect_ratio {
        head.push_str(&format!(", AR {ar:.2}"));
    }
    let mut lines = vec![head];
    for (symbol, value, unit, rule) in b.derived() {
        lines.push(format!(
            "         {symbol:<4} {:>10} {unit:<2}  {}",
            format!("{value:.5}"),
            rule.text()
        ));
    }
    lines.extend(b.warnings.iter().map(|w| format!("         (!) {w}")));
    lines
}
