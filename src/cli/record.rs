//! The provenance record in words: the short block of resolved inputs that
//! `wingbeat show SESSION` prints (docs/formats.md#provenance), and the
//! long `wingbeat --version`.

use crate::preset::bird::{BirdRecord, BirdSource};
use crate::preset::provenance::{Numerics, ProgramInfo, Provenance, ResolvedStudy};
use crate::preset::source::PresetSource;
use crate::study::method::SearchMethod;

/// `wingbeat --version`: version, commit, target, kernel (`-V` prints
/// the version alone).
pub fn long_version() -> &'static str {
    static TEXT: std::sync::OnceLock<String> = std::sync::OnceLock::new();
    TEXT.get_or_init(|| ProgramInfo::current().long_version())
}

/// The first 12 hex digits of a hash or commit.
fn short(hash: &str) -> &str {
    hash.get(..12).unwrap_or(hash)
}

fn preset_source(source: &PresetSource) -> String {
    match source {
        PresetSource::BuiltIn { name, sha256 } => {
            format!("built-in `{name}`, sha256 {}", short(sha256))
        }
        PresetSource::File { path, sha256 } => format!("file {path}, sha256 {}", short(sha256)),
    }
}

/// The bird in one line: name, source, key numbers, overrides.
fn bird_line(bird: &BirdRecord) -> String {
    let source = match &bird.source {
        BirdSource::Allometric { mass_kg } => format!("allometric, mass:{mass_kg}"),
        BirdSource::Measured { .. } => "from measurements, docs/species.md §3".to_string(),
        BirdSource::Preset(p) => preset_source(p),
    };
    let p = &bird.parameters;
    let mut line = format!(
        "{} ({source}): m = {} kg, l* = {} m, S* = {} m² and m_w = {} kg per wing, c_l45 = {}",
        bird.name, p.body.mass_kg, p.wing.length_m, p.wing.area_m2, p.wing.mass_kg, p.aero.cl45
    );
    if !bird.overrides.is_empty() {
        let set: Vec<String> = bird
            .overrides
            .iter()
            .map(|o| format!("{} = {} (was {})", o.key, o.value, o.source_value))
            .collect();
        line.push_str(&format!("; set {}", set.join(", ")));
    }
    line
}

/// The search methods of the optimisation the record ran (a wake study's
/// source's), if it ran one.
fn search_methods(resolved: &ResolvedStudy) -> Option<&SearchMethod> {
    match resolved {
        ResolvedStudy::Optimise { spec } => Some(&spec.search),
        ResolvedStudy::Wake {
            source: Some(spec), ..
        } => Some(&spec.search),
        _ => None,
    }
}

fn numerics_line(n: &Numerics) -> String {
    let mut parts = Vec::new();
    if let Some(m) = n.model {
        parts.push(format!("{m} model"));
    }
    if let Some(r) = n.resolution {
        parts.push(format!("{} × {}", r.elements, r.timesteps));
    }
    if let Some(r) = n.search_resolution {
        parts.push(format!("search {} × {}", r.elements, r.timesteps));
    }
    if let Some(s) = &n.search {
        let starts: usize = n.starts_per_point.iter().sum();
        parts.push(format!("k = {} ({starts} starts)", s.points_per_variable));
    }
    if let Some(t) = n.momentum_tolerance_ms {
        parts.push(format!("momentum to {t:e} m/s"));
    }
    parts.join(", ")
}

/// The resolved inputs of a session in a few lines: the study and where it
/// came from, the overrides, every bird with its key numbers and source,
/// the numerics, the program and where and when it ran.
pub fn inputs_block(record: &Provenance) -> Vec<String> {
    let inputs = &record.inputs;
    let study_source = inputs
        .study_source
        .as_ref()
        .map(preset_source)
        .unwrap_or_default();
    let mut lines = vec![format!("inputs   {} ({study_source})", inputs.study)];
    if !inputs.sets.is_empty() {
        lines.push(format!("  set    {}", inputs.sets.join(" ")));
    }
    lines.push(format!("  bird   {}", bird_line(&inputs.bird)));
    for other in &inputs.other_birds {
        lines.push(format!("  bird   {}", bird_line(other)));
    }
    let numerics = numerics_line(&inputs.numerics);
    if !numerics.is_empty() {
        lines.push(format!("  numerics {numerics}"));
    }
    if let Some(search) = search_methods(&inputs.resolved) {
        lines.push(format!("  search {}", search.describe()));
    }
    let p = &record.program;
    lines.push(format!(
        "program  {} {}, commit {}, {} {}, {} kernel ({})",
        p.name,
        p.version,
        p.commit_text(),
        p.target,
        p.profile,
        p.kernel.blade_element,
        p.kernel.instruction_set
    ));
    let r = &record.run;
    let mut run = format!(
        "run      {} threads on {}, {} → {}",
        r.threads,
        r.host.as_deref().unwrap_or("an unknown host"),
        r.started.as_deref().unwrap_or("not started"),
        r.finished.as_deref().unwrap_or("not finished")
    );
    if let Some(of) = &r.rerun_of {
        run.push_str(&format!(", a rerun of {of}"));
    }
    lines.push(run);
    lines
}
