//! Measured against predicted: one row per observation (the model's global
//! minimum at the observed speed, Pennycuick's 1996 law), the statistics of
//! the ratios over the continuously flapping birds, the minimum-power
//! speeds, and the checked statements (docs/validation.md).

use serde::Serialize;
use serde_json::{json, Value};

use super::{minimum_power_part, Observation, ValidationData};
use crate::model::{Bird, Variable};
use crate::study::flight::{Setting, VariableSet};
use crate::study::results::{PointResult, Solution, Table};

/// The flight style that is like for like with the model's steady level flight.
pub const LIKE_FOR_LIKE: &str = "continuous-flapping";

/// A median ratio within this band counts as "to within 20 %".
const WITHIN: (f64, f64) = (0.8, 1.25);

/// Mass exponent of the ratio below which it "does not trend with mass"
/// (a factor 10^0.05·1.5 ≈ 1.19 over the 30-fold mass range of the data).
const NO_TREND: f64 = 0.05;

/// Flight muscle efficiencies of starlings in a wind tunnel, 0.13–0.23
/// (Ward et al. 2001, J. Exp. Biol. 204:3311, abstract): the band an
/// apparent efficiency `P_mech,model / P_met` is held against.
const MUSCLE_EFFICIENCY: (f64, f64) = (0.13, 0.23);

/// Pennycuick's 1996 wingbeat frequency (Hz), J. Exp. Biol. 199:1613,
/// abstract: `f = m^3/8 g^1/2 b^−23/24 S^−1/3 ρ^−3/8`, SI units, no fitted
/// factor (docs/species.md §5); `S` in Pennycuick's convention.
pub fn pennycuick_1996_frequency_hz(
    mass_kg: f64,
    gravity_m_s2: f64,
    span_m: f64,
    area_m2: f64,
    air_density_kg_m3: f64,
) -> f64 {
    mass_kg.powf(3.0 / 8.0)
        * gravity_m_s2.sqrt()
        * span_m.powf(-23.0 / 24.0)
        * area_m2.powf(-1.0 / 3.0)
        * air_density_kg_m3.powf(-3.0 / 8.0)
}

/// One observation against the model and the law.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ValidationRow {
    /// The bird preset.
    pub bird: String,
    /// How it flew.
    pub flight: String,
    /// The observed birds' mass (kg).
    pub mass_kg: Option<f64>,
    /// Air speed (m/s).
    pub speed_ms: f64,
    /// Measured frequency (Hz) and its SD.
    pub measured_frequency_hz: Option<f64>,
    /// Its SD (Hz).
    pub measured_frequency_sd_hz: Option<f64>,
    /// The model's frequency at its global minimum (Hz).
    pub model_frequency_hz: Option<f64>,
    /// Model over measured.
    pub model_ratio: Option<f64>,
    /// Pennycuick 1996 from the observed birds' m, b, S (Hz).
    pub pennycuick_frequency_hz: Option<f64>,
    /// Law over measured.
    pub pennycuick_ratio: Option<f64>,
    /// Measured stroke amplitude, peak to peak (degrees).
    pub measured_amplitude_deg: Option<f64>,
    /// The model's peak-to-peak elevation `2Φ` (degrees).
    pub model_amplitude_deg: Option<f64>,
    /// Measured power (W).
    pub measured_power_w: Option<f64>,
    /// `mechanical` or `metabolic`.
    pub power_kind: Option<String>,
    /// The model's mechanical power, both wings (W).
    pub model_power_w: Option<f64>,
    /// Model power over measured power (for a metabolic power: an apparent efficiency).
    pub power_ratio: Option<f64>,
    /// The model's solution id.
    pub solution: Option<String>,
    /// The free variables the solution holds at a bound.
    pub at_bound: Vec<String>,
    /// The source of the observation.
    pub source: String,
}

/// Statistics of predicted/measured frequency ratios.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct RatioStats {
    /// Number of ratios.
    pub n: usize,
    /// Median ratio.
    pub median: f64,
    /// Smallest and largest ratio.
    pub range: [f64; 2],
    /// Geometric standard deviation `exp(sd(ln r))`.
    pub geometric_sd: f64,
    /// `b` of `ratio ∝ m^b` (least squares on logs), with at least three masses.
    pub mass_exponent: Option<f64>,
}

/// The whole comparison: the rows, the statistics, the minimum-power
/// speeds, the checked statements and what is missing.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Assessment {
    /// One row per observation.
    pub rows: Vec<ValidationRow>,
    /// The model's ratios over the continuously flapping birds.
    pub model: Option<RatioStats>,
    /// Pennycuick's ratios over the same birds.
    pub pennycuick: Option<RatioStats>,
    /// Per other flight style: the model's and the law's ratios.
    pub other_flight: Vec<Value>,
    /// Per minimum-power bird: the model's V_mp and the reference speeds.
    pub minimum_power: Vec<Value>,
    /// `{claim, result, holds}`, as every study states them.
    pub statements: Vec<Value>,
    /// What the data do not hold and so could not be compared.
    pub missing: Vec<String>,
    /// Where the data were read.
    pub data: Value,
}

fn median(sorted: &[f64]) -> f64 {
    let n = sorted.len();
    if n % 2 == 1 {
        sorted[n / 2]
    } else {
        0.5 * (sorted[n / 2 - 1] + sorted[n / 2])
    }
}

/// Least-squares slope of `y` on `x`.
fn slope(xy: &[(f64, f64)]) -> Option<f64> {
    let n = xy.len() as f64;
    let (mx, my) = xy
        .iter()
        .fold((0.0, 0.0), |(a, b), (x, y)| (a + x / n, b + y / n));
    let sxx: f64 = xy.iter().map(|(x, _)| (x - mx).powi(2)).sum();
    let sxy: f64 = xy.iter().map(|(x, y)| (x - mx) * (y - my)).sum();
    (xy.len() >= 3 && sxx > 0.0).then(|| sxy / sxx)
}

/// The statistics of `(ratio, mass)` pairs, if any.
pub fn ratio_stats(pairs: &[(f64, Option<f64>)]) -> Option<RatioStats> {
    if pairs.is_empty() {
        return None;
    }
    let mut r: Vec<f64> = pairs.iter().map(|p| p.0).collect();
    r.sort_by(f64::total_cmp);
    let logs: Vec<f64> = r.iter().map(|x| x.ln()).collect();
    let n = logs.len() as f64;
    let mean = logs.iter().sum::<f64>() / n;
    let var = logs.iter().map(|l| (l - mean).powi(2)).sum::<f64>() / (n - 1.0).max(1.0);
    let by_mass: Vec<(f64, f64)> = pairs
        .iter()
        .filter_map(|(ratio, m)| Some(((*m)?.ln(), ratio.ln())))
        .collect();
    Some(RatioStats {
        n: r.len(),
        median: median(&r),
        range: [r[0], r[r.len() - 1]],
        geometric_sd: var.sqrt().exp(),
        mass_exponent: slope(&by_mass),
    })
}

/// The free variables a solution holds at (within 0.1 % of) a bound.
fn at_bound(variables: &VariableSet, s: &Solution) -> Vec<String> {
    Variable::ALL
        .iter()
        .filter(|v| **v != Variable::SpeedMs)
        .filter_map(|v| {
            let Setting::Free { lower, upper } = variables.get(*v) else {
                return None;
            };
            let x = crate::study::run::variable_values(s)[v.index()];
            let tol = 1e-3 * (upper - lower);
            ((x - lower).abs() <= tol || (upper - x).abs() <= tol).then(|| v.key().to_string())
        })
        .collect()
}

fn row(variables: &VariableSet, o: &Observation, points: &[PointResult]) -> ValidationRow {
    let air = Bird::pigeon();
    let global = points
        .iter()
        .find(|p| p.condition.part == o.bird && p.condition.speed_ms == Some(o.speed_ms))
        .and_then(|p| p.global.as_ref());
    let law = match (o.mass_kg, o.wingspan_m, o.wing_area_m2) {
        (Some(m), Some(b), Some(s)) => Some(pennycuick_1996_frequency_hz(
            m,
            air.gravity_m_s2,
            b,
            s,
            air.air_density_kg_m3,
        )),
        _ => None,
    };
    let f_model = global.map(|g| g.frequency_hz).filter(|f| f.is_finite());
    let ratio = |x: Option<f64>, y: Option<f64>| x.zip(y).map(|(x, y)| x / y);
    let p_model = global.map(|g| g.power_w).filter(|p| p.is_finite());
    ValidationRow {
        bird: o.bird.clone(),
        flight: o.flight.clone(),
        mass_kg: o.mass_kg,
        speed_ms: o.speed_ms,
        measured_frequency_hz: o.frequency_hz,
        measured_frequency_sd_hz: o.frequency_sd_hz,
        model_frequency_hz: f_model,
        model_ratio: ratio(f_model, o.frequency_hz),
        pennycuick_frequency_hz: law,
        pennycuick_ratio: ratio(law, o.frequency_hz),
        measured_amplitude_deg: o.amplitude_deg,
        model_amplitude_deg: global.map(|g| 2.0 * g.elevation_deg),
        measured_power_w: o.power_w,
        power_kind: o.power_kind.clone(),
        model_power_w: p_model,
        power_ratio: ratio(p_model, o.power_w),
        solution: global.map(|g| g.id.clone()),
        at_bound: global.map(|g| at_bound(variables, g)).unwrap_or_default(),
        source: o.source.clone(),
    }
}

/// Compare the study's points with its data (see the module doc);
/// `variables` are the study's (a solution at one of their bounds is flagged).
pub fn assess(
    variables: &VariableSet,
    data: &ValidationData,
    points: &[PointResult],
) -> Assessment {
    let rows: Vec<ValidationRow> = data
        .observations
        .iter()
        .map(|o| row(variables, o, points))
        .collect();
    let pairs = |flight: &dyn Fn(&str) -> bool, pick: fn(&ValidationRow) -> Option<f64>| {
        rows.iter()
            .filter(|r| flight(&r.flight))
            .filter_map(|r| Some((pick(r)?, r.mass_kg)))
            .collect::<Vec<_>>()
    };
    let like = |f: &str| f == LIKE_FOR_LIKE;
    let model = ratio_stats(&pairs(&like, |r| r.model_ratio));
    let pennycuick = ratio_stats(&pairs(&like, |r| r.pennycuick_ratio));
    let mut styles: Vec<&str> = rows
        .iter()
        .map(|r| r.flight.as_str())
        .filter(|f| !like(f))
        .collect();
    styles.dedup();
    styles.sort();
    styles.dedup();
    let other_flight = styles
        .iter()
        .map(|style| {
            let is = |f: &str| f == *style;
            json!({
                "flight": style,
                "model": ratio_stats(&pairs(&is, |r| r.model_ratio)),
                "pennycuick": ratio_stats(&pairs(&is, |r| r.pennycuick_ratio)),
            })
        })
        .collect();
    let minimum_power = minimum_power(data, points);
    let mut statements = frequency_statements(model.as_ref(), pennycuick.as_ref());
    statements.extend(speed_statements(&minimum_power));
    statements.extend(power_statements(&rows));
    Assessment {
        missing: missing(data, &rows),
        data: json!({
            "measurements": data.measurements_file,
            "pigeon": data.pigeon_file,
            "reference_speeds": data.reference_file,
        }),
        rows,
        model,
        pennycuick,
        other_flight,
        minimum_power,
        statements,
    }
}

fn statement(claim: String, result: String, holds: bool) -> Value {
    json!({ "claim": claim, "result": result, "holds": holds })
}

fn stats_text(s: &RatioStats) -> String {
    format!(
        "median {:.2} over {} birds (range {:.2}–{:.2}, geometric SD {:.2})",
        s.median, s.n, s.range[0], s.range[1], s.geometric_sd
    )
}

/// The frequency statements over the continuously flapping birds.
fn frequency_statements(model: Option<&RatioStats>, law: Option<&RatioStats>) -> Vec<Value> {
    let Some(m) = model else {
        return Vec::new();
    };
    let within = |r: f64| (WITHIN.0..=WITHIN.1).contains(&r);
    let mut out = vec![
        statement(
            "§5.2.6, §5.3.2: the thesis model's power-optimal wingbeats use frequencies above those measured (continuously flapping birds at their measured speed)".into(),
            format!("f_model/f_measured: {}", stats_text(m)),
            m.median > 1.0,
        ),
        statement(
            "the thesis model predicts the measured frequency to within 20 % (median f_model/f_measured in 0.8–1.25)".into(),
            format!("median {:.2}", m.median),
            within(m.median),
        ),
    ];
    if let Some(p) = law {
        out.push(statement(
            "Pennycuick's 1996 law predicts the measured frequency to within 20 % (median f_law/f_measured in 0.8–1.25)".into(),
            format!("f_law/f_measured: {}", stats_text(p)),
            within(p.median),
        ));
        out.push(statement(
            "the thesis model's ratios scatter no more than the law's (geometric SD)".into(),
            format!(
                "geometric SD {:.3} (model) against {:.3} (law)",
                m.geometric_sd, p.geometric_sd
            ),
            m.geometric_sd <= p.geometric_sd,
        ));
    }
    if let Some(b) = m.mass_exponent {
        let law_b = law.and_then(|p| p.mass_exponent);
        out.push(statement(
            format!("the thesis model's error does not trend with body mass (f_model/f_measured ∝ m^b with |b| ≤ {NO_TREND})"),
            format!(
                "b = {b:.3} (the law's: {})",
                law_b.map_or("—".into(), |x| format!("{x:.3}"))
            ),
            b.abs() <= NO_TREND,
        ));
    }
    out
}

/// Per minimum-power bird: the global minimum with speed free, the reference speeds.
fn minimum_power(data: &ValidationData, points: &[PointResult]) -> Vec<Value> {
    data.minimum_power_birds
        .iter()
        .map(|bird| {
            let part = minimum_power_part(bird);
            let global = points
                .iter()
                .find(|p| p.condition.part == part)
                .and_then(|p| p.global.as_ref());
            let references: Vec<_> = data.references.iter().filter(|r| &r.bird == bird).collect();
            json!({
                "bird": bird,
                "model_v_mp_ms": global.map(|g| g.speed_ms),
                "model_power_w": global.map(|g| g.power_w),
                "model_frequency_hz": global.map(|g| g.frequency_hz),
                "solution": global.map(|g| g.id.clone()),
                "references": references,
            })
        })
        .collect()
}

/// The model's V_mp against every speed-like reference of the bird.
fn speed_statements(minimum_power: &[Value]) -> Vec<Value> {
    let mut out = Vec::new();
    for m in minimum_power {
        let Some(v) = m["model_v_mp_ms"].as_f64() else {
            continue;
        };
        let bird = m["bird"].as_str().unwrap_or_default();
        for r in m["references"].as_array().into_iter().flatten() {
            let quantity = r["quantity"].as_str().unwrap_or_default();
            if !quantity.ends_with("_speed") {
                continue;
            }
            let (lo, hi) = (
                r["speed_low_ms"].as_f64().unwrap_or(f64::NAN),
                r["speed_high_ms"].as_f64().unwrap_or(f64::NAN),
            );
            out.push(statement(
                format!(
                    "{bird}: the model's minimum-power speed lies within {lo}–{hi} m/s, the {} ({}; {})",
                    quantity.replace('_', " "),
                    r["how"].as_str().unwrap_or_default(),
                    r["source"].as_str().unwrap_or_default()
                ),
                format!("model V_mp = {v:.2} m/s"),
                (lo..=hi).contains(&v),
            ));
        }
    }
    out
}

/// Measured powers: a mechanical power within 20 %, a metabolic power
/// giving an apparent efficiency in the starlings' band.
fn power_statements(rows: &[ValidationRow]) -> Vec<Value> {
    rows.iter()
        .filter_map(|r| {
            let ratio = r.power_ratio?;
            let (measured, model) = (r.measured_power_w?, r.model_power_w?);
            let metabolic = r.power_kind.as_deref() == Some("metabolic");
            let (claim, holds) = if metabolic {
                (
                    format!(
                        "{} at {} m/s: the model's mechanical power over the measured metabolic power, an apparent muscle efficiency, lies within {}–{} (Ward et al. 2001)",
                        r.bird, r.speed_ms, MUSCLE_EFFICIENCY.0, MUSCLE_EFFICIENCY.1
                    ),
                    (MUSCLE_EFFICIENCY.0..=MUSCLE_EFFICIENCY.1).contains(&ratio),
                )
            } else {
                (
                    format!("{} at {} m/s: the model's power is within 20 % of the measured mechanical power", r.bird, r.speed_ms),
                    (WITHIN.0..=WITHIN.1).contains(&ratio),
                )
            };
            Some(statement(
                claim,
                format!("model {model:.2} W, measured {measured:.2} W: ratio {ratio:.3}"),
                holds,
            ))
        })
        .collect()
}

/// What the data lack for the comparison the study was asked for.
fn missing(data: &ValidationData, rows: &[ValidationRow]) -> Vec<String> {
    let mut out = Vec::new();
    if !data
        .observations
        .iter()
        .any(|o| o.origin.starts_with(&data.pigeon_file))
    {
        out.push(format!(
            "the pigeon's wingbeat frequency and amplitude over speed: {} has no rows (docs/species.md §6: Tobalske & Dial 1996's table could not be read)",
            data.pigeon_file
        ));
    }
    if rows.iter().all(|r| r.measured_amplitude_deg.is_none()) {
        out.push("a measured stroke amplitude: no observation has one".into());
    }
    if !rows
        .iter()
        .any(|r| r.power_kind.as_deref() == Some("mechanical"))
    {
        out.push("a measured mechanical power: no observation has one".into());
    }
    for bird in &data.minimum_power_birds {
        let measured = data
            .references
            .iter()
            .any(|r| &r.bird == bird && r.how == "measured" && r.quantity == "minimum_power_speed");
        if !measured {
            out.push(format!(
                "a measured minimum-power speed of {bird}: only calculated or indirect reference speeds"
            ));
        }
    }
    out
}

impl Assessment {
    /// The table of the results document (`species-validation`).
    pub fn table(&self) -> Table {
        let columns = [
            "bird",
            "flight",
            "mass_kg",
            "speed_ms",
            "measured_frequency_hz",
            "measured_frequency_sd_hz",
            "model_frequency_hz",
            "model_ratio",
            "pennycuick_frequency_hz",
            "pennycuick_ratio",
            "measured_amplitude_deg",
            "model_amplitude_deg",
            "measured_power_w",
            "power_kind",
            "model_power_w",
            "power_ratio",
            "solution",
            "at_bound",
            "source",
        ];
        let rows = self
            .rows
            .iter()
            .map(|r| {
                let v = serde_json::to_value(r).unwrap_or(Value::Null);
                columns
                    .iter()
                    .map(|c| match &v[*c] {
                        Value::Array(a) => json!(a
                            .iter()
                            .filter_map(|x| x.as_str())
                            .collect::<Vec<_>>()
                            .join(" ")),
                        other => other.clone(),
                    })
                    .collect()
            })
            .collect();
        Table {
            name: "species-validation".into(),
            description: "per observation: measured against predicted wingbeat frequency (the model's power-optimal wingbeat at the measured speed, Pennycuick's 1996 law), amplitude (model 2Φ) and power".into(),
            columns: columns.iter().map(|c| c.to_string()).collect(),
            rows,
        }
    }

    /// The summary's headline.
    pub fn headline(&self) -> Value {
        let mut v = serde_json::to_value(self).unwrap_or(Value::Null);
        v["kind"] = json!("species-validation");
        v
    }
}
