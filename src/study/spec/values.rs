//! The value a study's `--set` key has in the study as it stands, written
//! as `--set` takes it: what `wingbeat run STUDY --list-keys` and the
//! workbench's launch form show as the preset's value.

use serde_json::Value;

use super::{bird_parameter, Speeds, StudySpec};
use crate::model::{Bird, Variable};
use crate::study::flight::Setting;
use crate::study::method::METHOD_SET_KEY;

fn number(x: f64) -> String {
    format!("{x}")
}

/// A setting read from a spec's JSON form, written as `--set` takes it:
/// a number as it is, a list comma-separated (`none` when empty), a flag
/// `1`/`0`, a name as it is; `None` for an unset (`null`) setting.
pub fn set_text(value: &Value) -> Option<String> {
    Some(match value {
        Value::Null => return None,
        Value::Bool(b) => u8::from(*b).to_string(),
        Value::Number(n) => match n.as_u64() {
            Some(k) => k.to_string(),
            None => number(n.as_f64()?),
        },
        Value::String(s) => s.clone(),
        Value::Array(items) if items.is_empty() => "none".into(),
        Value::Array(items) => items
            .iter()
            .map(set_text)
            .collect::<Option<Vec<_>>>()?
            .join(","),
        Value::Object(_) => return None,
    })
}

/// Speeds as `--set speeds=` takes them: `free`, `START:STOP:STEP` when
/// evenly spaced, else `V1,V2,…`.
fn speeds_text(s: &Speeds) -> String {
    let list = |l: &[f64]| l.iter().map(|x| number(*x)).collect::<Vec<_>>().join(",");
    match s {
        Speeds::Free => "free".into(),
        Speeds::List(l) if l.len() >= 3 => {
            let step = l[1] - l[0];
            let uniform = step > 0.0
                && l.windows(2)
                    .all(|w| ((w[1] - w[0]) - step).abs() < 1e-9 * step.max(1.0));
            if uniform {
                format!(
                    "{}:{}:{}",
                    number(l[0]),
                    number(l[l.len() - 1]),
                    number(step)
                )
            } else {
                list(l)
            }
        }
        Speeds::List(l) => list(l),
    }
}

/// The value of `key` in `spec` (`bird` the study's bird, which gives the
/// bird keys' values), or `None` for a key without one (`axes.KEY`, and
/// `bounds.VAR` of a fixed variable or `fixed.VAR` of a free one).
pub fn preset_value(spec: &StudySpec, bird: Option<&Bird>, key: &str) -> Option<String> {
    let variable = |prefix: &str| {
        let name = key.strip_prefix(prefix)?;
        Variable::ALL.into_iter().find(|v| v.key() == name)
    };
    if let Some(v) = variable("bounds.") {
        return match spec.variables.get(v) {
            Setting::Free { lower, upper } => Some(format!("{}:{}", number(lower), number(upper))),
            Setting::Fixed(_) => None,
        };
    }
    if let Some(v) = variable("fixed.") {
        return match spec.variables.get(v) {
            Setting::Fixed(x) => Some(number(x)),
            Setting::Free { .. } => None,
        };
    }
    Some(match key {
        "bird" => spec.bird.clone(),
        "speeds" => speeds_text(&spec.speeds),
        "mesh.points_per_variable" => spec.points_per_variable.to_string(),
        "resolution.elements" => spec.resolution.elements.to_string(),
        "resolution.timesteps" => spec.resolution.timesteps.to_string(),
        "resolution.search_elements" => spec.search_resolution.elements.to_string(),
        "resolution.search_timesteps" => spec.search_resolution.timesteps.to_string(),
        "cost" => spec.cost.name().into(),
        "model" => spec.model.name().into(),
        "acceleration_ms2" => number(spec.acceleration_ms2),
        "descent_deg" => number(spec.descent_deg),
        METHOD_SET_KEY => spec
            .search
            .set_name()
            .map_or("custom", |set| set.name())
            .into(),
        _ => return bird.and_then(|b| bird_parameter(b, key)).map(number),
    })
}
