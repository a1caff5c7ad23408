//! `wingbeat presets [--kind optimise|scan|wake|bird] [--json]`: every
//! built-in study — optimisation studies, scans and wake studies, with
//! their thesis section — and every built-in bird with its mass, span and
//! source (docs/formats.md#presets-json). The studies come from
//! [`preset::any::list`], the birds from [`preset::bird::summaries`].

use clap::ValueEnum;

use super::error::CliResult;
use super::output::print_document;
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
        name: b.name,
        kind: "bird".into(),
        study_kind: None,
        thesis: None,
        description: b.source.clone(),
        bird: Some(BirdFacts {
            bird_kind: b.kind,
            mass_kg: b.mass_kg,
            span_m: b.span_m,
            source: b.source,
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
        for r in members {
            match &r.bird {
                Some(b) => outln!(
                    "  {:<width$}  {:<10}  {:>8.4} kg  {:>6.3} m  {}",
                    r.name,
                    b.bird_kind,
                    b.mass_kg,
                    b.span_m,
                    b.source
                )?,
                None => outln!(
                    "  {:<width$}  {:<thesis$}  {}",
                    r.name,
                    r.thesis.as_deref().unwrap_or(""),
                    r.description
                        .rsplit_once(" [")
                        .map_or(r.description.as_str(), |(d, _)| d)
                )?,
            }
        }
        outln!()?;
    }
    if wanted_birds(kind) {
        outln!("Birds also: --bird mass:KG (allometric, van den Berg & Rayner 1995) or --bird FILE.toml.")?;
    }
    Ok(())
}

fn wanted_birds(kind: Option<PresetKind>) -> bool {
    kind.is_none_or(|k| k == PresetKind::Bird)
}
