//! Hover weight support against pronation amplitude (thesis §4.3.3, Fig 24):
//! every kinematic variable fixed but `Θ`, which is scanned; the mean vertical
//! force of both wings `F̄z0` against the weight `m g`, and the power at the
//! `Θ` where they cross (linear interpolation between scan points).

use serde::{Deserialize, Serialize};
use serde_json::{json, Value};

use super::{columns, evaluate_with, num, statement, Context, ScanOutput};
use crate::model::{Evaluation, Variable, Variant, WingModel, VARIABLES};
use crate::study::error::{SetError, StudyError};
use crate::study::parse::{check, number_in, span};
use crate::study::results::Table;

/// Parameters of the `pronation-scan` scan: `Θ` from `start_deg` to
/// `stop_deg` (inclusive, within rounding) in steps of `step_deg`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct PronationParameters {
    /// First `Θ` (degrees).
    pub start_deg: f64,
    /// Last `Θ` (degrees).
    pub stop_deg: f64,
    /// Step (degrees).
    pub step_deg: f64,
}

impl Default for PronationParameters {
    /// Thesis Fig 24 / Table 2: `0 ≤ Θ ≤ 90°`; 1° steps.
    fn default() -> Self {
        PronationParameters {
            start_deg: 0.0,
            stop_deg: 90.0,
            step_deg: 1.0,
        }
    }
}

/// Most scan points.
const MAX_POINTS: usize = 10_000;
/// Pronation amplitudes the scan may start and stop at (degrees; the model's range).
const PRONATION_DEG: (f64, f64) = VARIABLES[Variable::PronationDeg as usize].model_range;
/// Steps of the scan (degrees).
const STEP_DEG: (f64, f64) = (0.001, 180.0);

impl PronationParameters {
    pub(super) fn keys(&self) -> Vec<(String, String)> {
        vec![
            (
                "parameters.start_deg".into(),
                format!(
                    "first Θ (degrees), {}",
                    span(PRONATION_DEG.0, PRONATION_DEG.1)
                ),
            ),
            (
                "parameters.stop_deg".into(),
                format!(
                    "last Θ (degrees), {}, above start_deg",
                    span(PRONATION_DEG.0, PRONATION_DEG.1)
                ),
            ),
            (
                "parameters.step_deg".into(),
                format!(
                    "Θ step (degrees), {}; at most {MAX_POINTS} points",
                    span(STEP_DEG.0, STEP_DEG.1)
                ),
            ),
        ]
    }

    pub(super) fn set(&mut self, key: &str, name: &str, value: &str) -> Result<bool, SetError> {
        let (lo, hi) = match name {
            "start_deg" | "stop_deg" => PRONATION_DEG,
            "step_deg" => STEP_DEG,
            _ => return Ok(false),
        };
        let x = number_in(key, value, lo, hi)?;
        match name {
            "start_deg" => self.start_deg = x,
            "stop_deg" => self.stop_deg = x,
            _ => self.step_deg = x,
        }
        Ok(true)
    }

    pub(super) fn validate(&self) -> Result<(), SetError> {
        let (lo, hi) = PRONATION_DEG;
        check("parameters.start_deg", self.start_deg, lo, hi)?;
        check("parameters.stop_deg", self.stop_deg, lo, hi)?;
        let (lo, hi) = STEP_DEG;
        check("parameters.step_deg", self.step_deg, lo, hi)?;
        if self.stop_deg <= self.start_deg {
            return Err(SetError::Inconsistent(format!(
                "parameters.stop_deg = {} must be above parameters.start_deg = {}",
                self.stop_deg, self.start_deg
            )));
        }
        if self.points().len() > MAX_POINTS {
            return Err(SetError::Inconsistent(format!(
                "parameters.step_deg = {}: more than {MAX_POINTS} scan points",
                self.step_deg
            )));
        }
        Ok(())
    }

    /// The scanned `Θ` values (degrees).
    pub fn points(&self) -> Vec<f64> {
        let count = ((self.stop_deg - self.start_deg) / self.step_deg + 1e-9).floor() as usize + 1;
        (0..count.min(MAX_POINTS + 1))
            .map(|i| self.start_deg + i as f64 * self.step_deg)
            .collect()
    }
}

/// A `Θ` where `F̄z0 − m g` changes sign, interpolated linearly.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Crossing {
    /// `Θ` (degrees).
    pub pronation_deg: f64,
    /// Bird power there (W).
    pub power_w: f64,
    /// True when `F̄z0` rises through the weight with increasing `Θ`.
    pub rising: bool,
}

/// Crossings of `y` through zero along `x`, with `z` interpolated alongside.
pub fn crossings(x: &[f64], y: &[f64], z: &[f64]) -> Vec<Crossing> {
    let mut out = Vec::new();
    for i in 0..x.len() {
        if y[i] == 0.0 {
            let rising = (i + 1 < x.len() && y[i + 1] > 0.0) || (i > 0 && y[i - 1] < 0.0);
            out.push(Crossing {
                pronation_deg: x[i],
                power_w: z[i],
                rising,
            });
        } else if i + 1 < x.len() && y[i + 1] != 0.0 && (y[i] < 0.0) != (y[i + 1] < 0.0) {
            let t = y[i] / (y[i] - y[i + 1]);
            out.push(Crossing {
                pronation_deg: x[i] + t * (x[i + 1] - x[i]),
                power_w: z[i] + t * (z[i + 1] - z[i]),
                rising: y[i + 1] > y[i],
            });
        }
    }
    out
}

/// The pronation scan (thesis §4.3.3, Fig 24): the model at every Θ of the
/// scan with every other variable fixed, the Θ at which F̄z0 crosses the
/// weight, and which of them is cheaper.
pub(super) fn run(ctx: &Context, p: &PronationParameters) -> Result<ScanOutput, StudyError> {
    let spec = ctx.spec;
    let model = WingModel::new(ctx.bird, spec.resolution).map_err(StudyError::model)?;
    let thetas = p.points();
    let evals: Vec<Evaluation> = ctx.map(&thetas, thetas.len(), |&theta| {
        let mut k = spec.kinematics;
        k.pronation_deg = theta;
        evaluate_with(&model, &k, &spec.condition, Variant::Full, false)
    })?;
    let weight = ctx.bird.weight_n();
    Ok(ScanOutput {
        tables: vec![table(&thetas, &evals, weight)],
        summary: summarise(&thetas, &evals, weight),
    })
}

/// F̄z0 and power against Θ.
fn table(thetas: &[f64], evals: &[Evaluation], weight: f64) -> Table {
    Table {
        name: "pronation-scan".into(),
        description: format!(
            "Mean vertical force of both wings F̄z0 and bird power against pronation amplitude Θ, every other variable fixed (thesis Fig 24); weight m g = {weight:.5} N"
        ),
        columns: columns("pronation_deg fz0_n fz0_over_weight fx0_n power_w power_per_wing_w momentum_converged"),
        rows: thetas
            .iter()
            .zip(evals)
            .map(|(&t, e)| {
                vec![
                    num(t),
                    num(e.fz_n),
                    num(e.fz_n / weight),
                    num(e.fx_n),
                    num(e.power_w),
                    num(e.power_per_wing_w),
                    json!(e.converged),
                ]
            })
            .collect(),
    }
}

/// The weight crossings, the peak F̄z0 and the statement of §4.3.3 checked.
fn summarise(thetas: &[f64], evals: &[Evaluation], weight: f64) -> Value {
    let fz: Vec<f64> = evals.iter().map(|e| e.fz_n).collect();
    let power: Vec<f64> = evals.iter().map(|e| e.power_w).collect();
    let excess: Vec<f64> = fz.iter().map(|f| f - weight).collect();
    let found = crossings(thetas, &excess, &power);
    let (i_max, fz_max) =
        fz.iter().enumerate().fold(
            (0, f64::NEG_INFINITY),
            |m, (i, &f)| if f > m.1 { (i, f) } else { m },
        );
    let cheaper = found
        .iter()
        .min_by(|a, b| a.power_w.total_cmp(&b.power_w))
        .copied();
    let larger = found
        .iter()
        .max_by(|a, b| a.pronation_deg.total_cmp(&b.pronation_deg))
        .copied();
    let two = found.len() == 2;
    let larger_cheaper = match (cheaper, larger) {
        (Some(c), Some(l)) if two => Some(c.pronation_deg == l.pronation_deg),
        _ => None,
    };
    let peak = format!("{:.3} m g at Θ = {}°", fz_max / weight, thetas[i_max]);
    let s = statement(
        "§4.3.3, Fig 24: two pronation amplitudes give a mean vertical force equal to the weight; the greater (Θ ≈ 70°) needs less power",
        if found.is_empty() {
            format!("no crossing: the largest F̄z0 is {fz_max:.5} N = {peak}")
        } else {
            format!(
                "{} crossing(s): {}; peak F̄z0 = {peak}",
                found.len(),
                found
                    .iter()
                    .map(|c| format!("Θ = {:.2}° (P = {:.4} W)", c.pronation_deg, c.power_w))
                    .collect::<Vec<_>>()
                    .join(", "),
            )
        },
        Some(two && larger_cheaper == Some(true)),
    );
    json!({
        "weight_n": num(weight),
        "crossings": found.iter().map(|c| json!({
            "pronation_deg": num(c.pronation_deg),
            "power_w": num(c.power_w),
            "fz0": if c.rising { "rising through m g" } else { "falling through m g" },
        })).collect::<Vec<_>>(),
        "crossing_count": found.len(),
        "cheaper_crossing_pronation_deg": num(cheaper.map(|c| c.pronation_deg)),
        "larger_crossing_is_cheaper": larger_cheaper,
        "peak_fz0_n": num(fz_max),
        "peak_fz0_over_weight": num(fz_max / weight),
        "peak_pronation_deg": num(thetas[i_max]),
        "thesis": "two crossings; the greater, Θ ≈ 70°, costs less power (§4.3.3)",
        "momentum_unconverged": evals.iter().filter(|e| !e.converged).count(),
        "statements": [s],
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn crossings_interpolate() {
        let x = [0.0, 10.0, 20.0, 30.0];
        let y = [-1.0, 1.0, 1.0, -3.0];
        let z = [5.0, 3.0, 2.0, 1.0];
        let c = crossings(&x, &y, &z);
        assert_eq!(c.len(), 2);
        assert!((c[0].pronation_deg - 5.0).abs() < 1e-12 && c[0].rising);
        assert!((c[0].power_w - 4.0).abs() < 1e-12);
        assert!((c[1].pronation_deg - 22.5).abs() < 1e-12 && !c[1].rising);
    }

    #[test]
    fn points_include_the_stop() {
        let p = PronationParameters::default();
        let pts = p.points();
        assert_eq!(pts.len(), 91);
        assert_eq!(pts[90], 90.0);
    }
}
