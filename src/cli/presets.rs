//! `wingbeat presets [--kind optimise|scan|wake|bird] [--json]`: every
//! built-in study — optimisation studies, scans and wake studies, with
//! their thesis section — and every built-in bird with its mass, span and
//! source and the one-wing values the model uses, each with the rule that
//! gave it (docs/species.md §3; docs/formats.md#presets-json). The studies
//! come from [`preset::any::list`], the birds from [`preset::bird::summaries`].

use clap::ValueEnum;

use super::error::CliResult;
use super::output::{fixed, print_document};
use crate::preset;
use crate::preset::bird::BirdSummary;
use crate::study::StudyKind;

/// What `--kind` selects.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum PresetKind {
    /// Optimisation studies (multi-start SQP).
    Optimise,
    /// Scans: the model at fixed kinematics.
    Scan,
    /// Wake studies.
    Wake,
    /// Birds.
    Bird,
}

impl PresetKind {
    fn study_kind(self) -> Option<StudyKind> {
        match self {
            PresetKind::Optimise => Some(StudyKind::Optimise),
            PresetKind::Scan => Some(StudyKind::Scan),
            PresetKind::Wake => Some(StudyKind::Wake),
            PresetKind::Bird => None,
        }
    }
}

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
    /// `study` or `bird`.
    pub kind: String,
    /// A study's kind: `optimise`, `scan` or `wake`.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub study_kind: Option<&'static str>,
    /// A study's thesis section (and figures or tables).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub thesis: Option<String>,
    /// One-line description (a study's ends with its thesis section in brackets).
    pub description: String,
    /// A bird's numbers and source.
    #[serde(flatten, skip_serializing_if = "Option::is_none")]
    pub bird: Option<BirdFacts>,
}

/// A bird row's own keys.
#[derive(Debug, Clone, serde::Serialize, schemars::JsonSchema)]
pub struct BirdFacts {
    /// The bird file's kind: `explicit`, `allometric`, `measured`.
    pub bird_kind: String,
    /// Body mass (kg).
    pub mass_kg: f64,
    /// Span tip to tip (m).
    pub span_m: f64,
    /// Where its numbers come from.
    pub source: String,
    /// Its measurements and derived one-wing values, each with its rule.
    pub bird: BirdSummary,
}

fn study_row(kind: StudyKind, name: String, description: String, thesis: String) -> PresetRow {
    PresetRow {
        name,
        kind: "study".into(),
        study_kind: Some(kind.name()),
        description: format!("{description} [{thesis}]"),
        thesis: Some(thesis),
        bird: None,
    }
}

fn bird_row(b: BirdSummary) -> PresetRow {
    PresetRow {
        name: b.name.clone(),
        kind: "bird".into(),
        study_kind: None,
        thesis: None,
        description: b.description.clone(),
        bird: Some(BirdFacts {
            bird_kind: b.form.name().into(),
            mass_kg: b.mass_kg,
            span_m: b.span_m(),
            source: b.description.clone(),
            bird: b,
        }),
    }
}

/// Every built-in preset of `kind` (all without): studies, then birds.
pub fn rows(kind: Option<PresetKind>) -> Vec<PresetRow> {
    let mut rows: Vec<PresetRow> = preset::any::list()
        .into_iter()
        .filter(|(k, ..)| kind.is_none_or(|w| w.study_kind() == Some(*k)))
        .map(|(k, n, d, t)| study_row(k, n, d, t))
        .collect();
    if wanted_birds(kind) {
        rows.extend(preset::bird::summaries().into_iter().map(bird_row));
    }
    rows
}

/// The heading of each section of the text listing.
const SECTIONS: [(&str, &str); 4] = [
    ("optimise", "optimisation studies (wingbeat run NAME)"),
    ("scan", "scans at fixed kinematics (wingbeat run NAME)"),
    ("wake", "wake studies (wingbeat run NAME)"),
    ("bird", "birds (--bird NAME, or --set bird=NAME)"),
];

fn section_of(r: &PresetRow) -> &str {
    r.study_kind.unwrap_or("bird")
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
    let widest = |f: &dyn Fn(&PresetRow) -> usize| rows.iter().map(f).max().unwrap_or(0);
    let width = widest(&|r| r.name.chars().count());
    let thesis = widest(&|r| r.thesis.as_deref().map_or(0, |t| t.chars().count()));
    for (section, heading) in SECTIONS {
        let members: Vec<&PresetRow> = rows.iter().filter(|r| section_of(r) == section).collect();
        if members.is_empty() {
            continue;
        }
        outln!("{heading}")?;
        if section == "bird" {
            let birds: Vec<&BirdSummary> = members
                .iter()
                .filter_map(|r| r.bird.as_ref().map(|b| &b.bird))
                .collect();
            for line in bird_table(&birds).lines() {
                outln!("{line}")?;
            }
            continue;
        }
        for r in members {
            outln!(
                "  {:<width$}  {:<thesis$}  {}",
                r.name,
                r.thesis.as_deref().unwrap_or(""),
                r.description
                    .rsplit_once(" [")
                    .map_or(r.description.as_str(), |(d, _)| d)
            )?;
        }
        outln!()?;
    }
    Ok(())
}

fn wanted_birds(kind: Option<PresetKind>) -> bool {
    kind.is_none_or(|k| k == PresetKind::Bird)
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
