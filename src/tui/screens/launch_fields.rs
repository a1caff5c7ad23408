//! The fields of the launch form, built from a preset of any kind: the
//! plain `--set` keys and one field per kinematic variable of an
//! optimisation study, the keys of a scan or a wake study; each field's
//! default, help and check; and what a valid form will run.

use crate::model::Variable;
use crate::preset;
use crate::study::method::METHOD_SET_KEY;
use crate::study::spec::{preset_value, set_keys, StudySpec};
use crate::study::wake_study::WakeSource;
use crate::study::AnyStudy;

/// What a field sets.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum FieldKind {
    /// A plain `--set KEY=VALUE` key.
    Key(String),
    /// A variable: `LO:HI` frees it (`bounds.VAR`), a number fixes it (`fixed.VAR`).
    Variable(Variable),
    /// Submit to SLURM as this many shards (`wingbeat slurm --shards N`); 0 runs here.
    SlurmShards,
}

/// One row of the form.
#[derive(Debug, Clone, PartialEq)]
pub struct Field {
    /// What it sets.
    pub kind: FieldKind,
    /// Label on screen.
    pub label: String,
    /// The preset's value.
    pub default: String,
    /// The value being edited.
    pub value: String,
    /// Why the value is refused, if it is.
    pub error: Option<String>,
    /// What the field takes.
    pub help: String,
    /// Empty means "the preset's value" (fields whose value the form does
    /// not know: scan parameters, wake settings).
    pub optional: bool,
}

impl Field {
    /// The `KEY=VALUE` override, if the value differs from the preset's.
    pub fn set(&self) -> Option<String> {
        let v = self.value.trim();
        if v == self.default.trim() {
            return None;
        }
        Some(match &self.kind {
            FieldKind::Key(k) => format!("{k}={v}"),
            FieldKind::Variable(var) if v.contains(':') => format!("bounds.{}={v}", var.key()),
            FieldKind::Variable(var) => format!("fixed.{}={v}", var.key()),
            FieldKind::SlurmShards => return None,
        })
    }
}

const PLAIN: &[(&str, &str)] = &[
    ("bird", "bird"),
    ("speeds", "speeds (m/s)"),
    ("mesh.points_per_variable", "mesh points k"),
    ("resolution.elements", "elements N_j"),
    ("resolution.timesteps", "time points N_t"),
    ("resolution.search_elements", "search N_j"),
    ("resolution.search_timesteps", "search N_t"),
    ("cost", "cost"),
    ("model", "model"),
    ("acceleration_ms2", "accel. (m/s²)"),
    ("descent_deg", "descent (°)"),
    (METHOD_SET_KEY, "search"),
];

/// The preset's value of a plain key (empty when it has none).
fn plain_default(spec: &StudySpec, key: &str) -> String {
    preset_value(spec, None, key).unwrap_or_default()
}

/// A variable's preset value: `LO:HI` when free, the value when fixed.
fn variable_default(spec: &StudySpec, v: Variable) -> String {
    preset_value(spec, None, &format!("bounds.{}", v.key()))
        .or_else(|| preset_value(spec, None, &format!("fixed.{}", v.key())))
        .unwrap_or_default()
}

/// The form's keys of a wake study: its own settings, and for an
/// optimisation source the two that size that optimisation.
fn wake_keys(source: &WakeSource) -> Vec<(String, String)> {
    let mut keys: Vec<(String, String)> = crate::study::wake_study::WAKE_SET_KEYS
        .iter()
        .filter(|(k, _)| !matches!(*k, "source.KEY" | "from" | "solution"))
        .map(|(k, h)| (k.to_string(), h.to_string()))
        .collect();
    if matches!(source, WakeSource::Optimise { .. }) {
        for (key, help) in [
            (
                "source.speeds",
                "speeds of the optimisation run first (m/s), e.g. 0:24:4",
            ),
            (
                "source.mesh.points_per_variable",
                "mesh points per free variable of that optimisation, integer ≥ 1",
            ),
        ] {
            keys.push((key.into(), help.into()));
        }
    }
    keys
}

/// Fields that start empty ("the preset's value") for `(key, help)` pairs.
fn optional_fields(keys: &[(String, String)]) -> Vec<Field> {
    keys.iter()
        .map(|(key, help)| Field {
            kind: FieldKind::Key(key.clone()),
            label: key.clone(),
            value: String::new(),
            default: String::new(),
            error: None,
            help: format!("{key}: {help} (empty: the preset's value)"),
            optional: true,
        })
        .collect()
}

/// The fields of an optimisation study: the plain keys, then one per variable.
fn optimise_fields(spec: &StudySpec) -> Vec<Field> {
    let helps = set_keys();
    let help = |k: &str| {
        helps
            .iter()
            .find(|h| h.key == k)
            .map(|h| h.help.clone())
            .unwrap_or_default()
    };
    let mut fields: Vec<Field> = PLAIN
        .iter()
        .map(|(key, label)| {
            let default = plain_default(spec, key);
            Field {
                kind: FieldKind::Key(key.to_string()),
                label: (*label).into(),
                value: default.clone(),
                default,
                error: None,
                help: format!("{key}: {}", help(key)),
                optional: false,
            }
        })
        .collect();
    for v in Variable::ALL {
        let default = variable_default(spec, v);
        let (lo, hi) = v.model_range();
        let extra = if v == Variable::SpeedMs {
            " (used when speeds = free)"
        } else {
            ""
        };
        fields.push(Field {
            kind: FieldKind::Variable(v),
            label: v.label().into(),
            value: default.clone(),
            default,
            error: None,
            help: format!(
                "{}: LOWER:UPPER frees it (bounds.{k}), a number fixes it (fixed.{k}); within {lo}–{hi}{extra}",
                v.key(),
                k = v.key()
            ),
            optional: false,
        });
    }
    fields
}

/// The fields of the preset `spec`, filled with its values: for an
/// optimisation study the plain keys and one per variable, for a scan or a
/// wake study its own keys, empty ("the preset's value").
pub(super) fn fields_of(spec: &AnyStudy) -> Vec<Field> {
    match spec {
        AnyStudy::Optimise(s) => optimise_fields(s),
        AnyStudy::Scan(s) => optional_fields(&s.set_keys()),
        AnyStudy::Wake(s) => optional_fields(&wake_keys(&s.source)),
    }
}

/// What a valid form will run, in a few words.
pub(super) fn plan(spec: &AnyStudy) -> String {
    match spec {
        AnyStudy::Optimise(spec) => {
            let speeds = spec.point_speeds();
            let free = spec.point_variables(speeds[0]).free_variables().len() as u32;
            let starts = spec.points_per_variable.saturating_pow(free);
            let points = spec.points().len();
            format!(
                "{starts} starts × {points} point{}",
                if points == 1 { "" } else { "s" }
            )
        }
        AnyStudy::Scan(spec) => format!("{} at fixed kinematics", spec.kind),
        AnyStudy::Wake(spec) => match &spec.source {
            WakeSource::Optimise { study, .. } => format!("optimise {study}, then its free wake"),
            WakeSource::Glide { lift_coefficients } => {
                format!("{} glide wake(s)", lift_coefficients.len())
            }
            WakeSource::Kinematics { .. } => "free wake of the given wingbeat".into(),
        },
    }
}

/// The error of a shard count: 0, or 1 to `units` (the study's search units).
pub(super) fn check_shards(value: &str, units: usize) -> Option<String> {
    let most = crate::job::slurm::most_shards(units);
    match value.trim().parse::<usize>() {
        Ok(n) if n <= most => None,
        _ => Some(format!(
            "SLURM shards {:?}: 0 runs here, else 1 ≤ shards ≤ {most} (the study's search units)",
            value.trim()
        )),
    }
}

/// The error of one override applied alone to the preset, if any.
pub(super) fn check_one(study: &str, f: &Field, set: &str) -> Option<String> {
    if f.kind == FieldKind::Key("bird".into()) {
        if let Err(e) = preset::bird::load(f.value.trim()) {
            return Some(e.to_string());
        }
    }
    match preset::any::build(study, None, &[set.to_string()]) {
        Ok(_) => None,
        // Errors of the whole spec (e.g. speeds = free without speed bounds)
        // are reported once for the form, not blamed on this field.
        Err(preset::BuildError::Set(m)) if m.to_string().contains("--set") => Some(m.to_string()),
        Err(preset::BuildError::Set(_)) => None,
        Err(e) => Some(e.to_string()),
    }
}
