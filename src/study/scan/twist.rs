//! Twist for a constant angle of attack (thesis Appendix, eqs 79–81, Fig 65).
//!
//! For a non-retracting wing in axial flight, neglecting the induced
//! velocity, an element at span `r` meets the air at
//! `α = atan(V_f / V∞) − θ` with `V_f = Φ ω r sin ωt` the flapping speed
//! (downwards on the downstroke; eq 79 with φ = Φ cos ωt, docs/model.md#kinematics-and-phases). The
//! twist that holds `α = α′` throughout is (eq 81)
//!
//! ```text
//! θ(r, t) = atan(Φ ω r sin(ωt) / V∞) − α′ = atan((r/l*) sin(ωt) / AR) − α′
//! ```
//!
//! with the advance ratio defined on the tip's flapping-speed amplitude,
//! `AR = V∞ / (Φ ω l*)` (the docs/model.md#metrics `V∞ / V_ref` for this wing). As AR
//! grows the argument shrinks and θ tends to the sinusoid `(r/l*) sin(ωt)/AR −
//! α′`; the deviation from the best-fit sinusoid measures how far it is.

use serde::{Deserialize, Serialize};
use serde_json::{json, Value};
use std::f64::consts::TAU;

use super::{columns, num, short, statement, Context, ScanOutput};
use crate::study::error::{SetError, StudyError};
use crate::study::parse::{check, check_increasing, check_list, integer_in, number_list, span};
use crate::study::results::Table;

/// Parameters of the `twist` scan.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct TwistParameters {
    /// Advance ratios `AR = V∞ / (Φ ω l*)`, increasing.
    pub advance_ratios: Vec<f64>,
    /// Constant angles of attack `α′` (degrees).
    pub angles_of_attack_deg: Vec<f64>,
    /// Spanwise stations `r / l*`.
    pub stations: Vec<f64>,
    /// Samples per wingbeat.
    pub samples: usize,
}

impl Default for TwistParameters {
    /// Thesis Fig 65: AR 0.5, 1, 2 (typical cruise is 0.5–1), α′ = 0° and
    /// 12°, the tip, ⅔ l* and ⅓ l*.
    fn default() -> Self {
        TwistParameters {
            advance_ratios: vec![0.5, 1.0, 2.0],
            angles_of_attack_deg: vec![0.0, 12.0],
            stations: vec![1.0, 2.0 / 3.0, 1.0 / 3.0],
            samples: 400,
        }
    }
}

/// Time points per beat of the analytic twist.
const MIN_SAMPLES: usize = 8;
const MAX_SAMPLES: usize = 100_000;
/// Advance ratios `AR = V∞/(Φ ω l*)` accepted.
const ADVANCE_RATIOS: (f64, f64) = (0.01, 100.0);
/// Constant angles of attack α′ accepted (degrees).
const ANGLES_OF_ATTACK_DEG: (f64, f64) = (-90.0, 90.0);
/// Spanwise stations `r/l*`.
const STATIONS: (f64, f64) = (0.0, 1.0);

impl TwistParameters {
    pub(super) fn keys(&self) -> Vec<(String, String)> {
        [
            (
                "advance_ratios",
                format!(
                    "AR = V∞/(Φ ω l*) list, increasing, e.g. 0.5,1,2; each {}",
                    span(ADVANCE_RATIOS.0, ADVANCE_RATIOS.1)
                ),
            ),
            (
                "angles_of_attack_deg",
                format!(
                    "constant angles of attack α′ (degrees), e.g. 0,12; each {}",
                    span(ANGLES_OF_ATTACK_DEG.0, ANGLES_OF_ATTACK_DEG.1)
                ),
            ),
            (
                "stations",
                format!(
                    "spanwise stations r/l*, e.g. 1,0.667,0.333; each {}",
                    span(STATIONS.0, STATIONS.1)
                ),
            ),
            (
                "samples",
                format!("time points per beat, integer {MIN_SAMPLES}–{MAX_SAMPLES}"),
            ),
        ]
        .into_iter()
        .map(|(k, h)| (format!("parameters.{k}"), h))
        .collect()
    }

    pub(super) fn set(&mut self, key: &str, name: &str, value: &str) -> Result<bool, SetError> {
        let list = |(lo, hi)| number_list(key, value, lo, hi);
        match name {
            "advance_ratios" => self.advance_ratios = list(ADVANCE_RATIOS)?,
            "angles_of_attack_deg" => self.angles_of_attack_deg = list(ANGLES_OF_ATTACK_DEG)?,
            "stations" => self.stations = list(STATIONS)?,
            "samples" => self.samples = integer_in(key, value, MIN_SAMPLES, MAX_SAMPLES)?,
            _ => return Ok(false),
        }
        Ok(true)
    }

    pub(super) fn validate(&self) -> Result<(), SetError> {
        let list = |key, xs: &[f64], (lo, hi)| check_list(key, xs, lo, hi);
        list(
            "parameters.advance_ratios",
            &self.advance_ratios,
            ADVANCE_RATIOS,
        )?;
        check_increasing("parameters.advance_ratios", &self.advance_ratios)?;
        list(
            "parameters.angles_of_attack_deg",
            &self.angles_of_attack_deg,
            ANGLES_OF_ATTACK_DEG,
        )?;
        list("parameters.stations", &self.stations, STATIONS)?;
        let (lo, hi) = (MIN_SAMPLES as f64, MAX_SAMPLES as f64);
        Ok(check("parameters.samples", self.samples as f64, lo, hi)?)
    }
}

/// Eq 81 in degrees at phase `p = t/T`.
pub fn twist_deg(station: f64, advance_ratio: f64, alpha_deg: f64, p: f64) -> f64 {
    (station * (TAU * p).sin() / advance_ratio)
        .atan()
        .to_degrees()
        - alpha_deg
}

/// Least-squares sinusoid `a0 + a1 sin τ + b1 cos τ` through uniform periodic
/// samples (the first Fourier coefficients) and the deviation from it:
/// `(a0, amplitude, rms deviation, rms deviation / rms(θ − a0))`.
pub fn sinusoid_fit(theta: &[f64]) -> (f64, f64, f64, f64) {
    let n = theta.len() as f64;
    let tau = |i: usize| TAU * i as f64 / n;
    let a0 = theta.iter().sum::<f64>() / n;
    let a1 = 2.0 / n
        * theta
            .iter()
            .enumerate()
            .map(|(i, t)| t * tau(i).sin())
            .sum::<f64>();
    let b1 = 2.0 / n
        * theta
            .iter()
            .enumerate()
            .map(|(i, t)| t * tau(i).cos())
            .sum::<f64>();
    let (mut res, mut var) = (0.0, 0.0);
    for (i, t) in theta.iter().enumerate() {
        let fit = a0 + a1 * tau(i).sin() + b1 * tau(i).cos();
        res += (t - fit).powi(2);
        var += (t - a0).powi(2);
    }
    let rms = (res / n).sqrt();
    let rel = if var > 0.0 { (res / var).sqrt() } else { 0.0 };
    (a0, a1.hypot(b1), rms, rel)
}

/// An `(advance ratio, α′ (degrees), r/l*)` combination.
type Combo = (f64, f64, f64);

/// A sinusoid fit `(offset, amplitude, RMS deviation, relative deviation)`.
type Fit = (f64, f64, f64, f64);

/// The twist of eq 81 (thesis Appendix, Fig 65): its history over the beat
/// for every advance ratio, α′ and station, the best-fit sinusoid of each,
/// and how the deviation from it falls with the advance ratio.
pub(super) fn run(ctx: &Context, p: &TwistParameters) -> Result<ScanOutput, StudyError> {
    let n = p.samples;
    let phases: Vec<f64> = (0..n).map(|i| i as f64 / n as f64).collect();
    let mut combos: Vec<Combo> = Vec::new();
    for &ar in &p.advance_ratios {
        for &alpha in &p.angles_of_attack_deg {
            for &r in &p.stations {
                combos.push((ar, alpha, r));
            }
        }
    }
    let histories: Vec<Vec<f64>> = ctx.map(&combos, combos.len(), |&(ar, alpha, r)| {
        Ok(phases
            .iter()
            .map(|&ph| twist_deg(r, ar, alpha, ph))
            .collect())
    })?;
    let fits: Vec<Fit> = histories.iter().map(|h| sinusoid_fit(h)).collect();
    let k = &ctx.spec.kinematics;
    let tip_amplitude =
        k.elevation_deg.to_radians() * TAU * k.frequency_hz * ctx.bird.wing_length_m; // Φ ω l*
    Ok(ScanOutput {
        tables: vec![
            history_table(k.frequency_hz, &phases, &combos, &histories),
            fit_table(tip_amplitude, &combos, &fits, &histories),
        ],
        summary: summarise(p, tip_amplitude, &combos, &fits),
    })
}

/// θ(r, t) of every combination over the beat.
fn history_table(
    frequency_hz: f64,
    phases: &[f64],
    combos: &[Combo],
    histories: &[Vec<f64>],
) -> Table {
    let mut names = vec!["phase".to_string(), "time_s".to_string()];
    names.extend(
        combos.iter().map(|&(ar, a, r)| {
            format!("twist_deg_ar{}_alpha{}_r{}", short(ar), short(a), short(r))
        }),
    );
    Table {
        name: "twist-histories".into(),
        description: "Twist θ(r, t) of eq 81 holding a constant angle of attack α′, per advance ratio AR = V∞/(Φ ω l*), α′ and station r/l* (thesis Fig 65)".into(),
        columns: names,
        rows: (0..phases.len())
            .map(|i| {
                let mut row = vec![
                    num(phases[i]),
                    num(if frequency_hz > 0.0 { phases[i] / frequency_hz } else { 0.0 }),
                ];
                row.extend(histories.iter().map(|h| num(h[i])));
                row
            })
            .collect(),
    }
}

/// The best-fit sinusoid of every combination and the deviation from it.
fn fit_table(tip_amplitude: f64, combos: &[Combo], fits: &[Fit], histories: &[Vec<f64>]) -> Table {
    Table {
        name: "sinusoid-fit".into(),
        description: "Best-fit sinusoid a0 + a sin(ωt + ψ) to each twist history and the deviation from it; relative deviation = RMS(θ − fit) / RMS(θ − a0)".into(),
        columns: columns("advance_ratio alpha_deg station_r_over_l v_inf_ms peak_twist_deg offset_deg fit_amplitude_deg rms_deviation_deg relative_deviation"),
        rows: combos
            .iter()
            .zip(fits)
            .zip(histories)
            .map(|((&(ar, a, r), f), h)| {
                vec![
                    num(ar),
                    num(a),
                    num(r),
                    num(ar * tip_amplitude),
                    num(h.iter().fold(f64::NEG_INFINITY, |m, &x| m.max(x))),
                    num(f.0),
                    num(f.1),
                    num(f.2),
                    num(f.3),
                ]
            })
            .collect(),
    }
}

/// Per advance ratio the largest relative deviation over stations and α′,
/// and the Appendix's statement checked: it falls as the ratio grows.
fn summarise(p: &TwistParameters, tip_amplitude: f64, combos: &[Combo], fits: &[Fit]) -> Value {
    let per_ar: Vec<(f64, f64)> = p
        .advance_ratios
        .iter()
        .map(|&ar| {
            let worst = combos
                .iter()
                .zip(fits)
                .filter(|(c, _)| c.0 == ar)
                .fold(0.0f64, |m, (_, f)| m.max(f.3));
            (ar, worst)
        })
        .collect();
    let decreasing = per_ar.windows(2).all(|w| w[1].1 < w[0].1);
    let s = statement(
        "Appendix, Fig 65: as the advance ratio increases the twist angles tend towards varying sinusoidally with time",
        format!(
            "largest relative deviation from the best-fit sinusoid: {}",
            per_ar
                .iter()
                .map(|(ar, d)| format!("{d:.4} at AR = {}", short(*ar)))
                .collect::<Vec<_>>()
                .join(", ")
        ),
        (per_ar.len() >= 2).then_some(decreasing),
    );
    json!({
        "advance_ratio_definition": "AR = V∞ / (Φ ω l*): the flight speed over the amplitude of the tip's flapping speed (= V∞/V_ref of docs/model.md#metrics for this non-retracting wing)",
        "tip_flapping_speed_amplitude_ms": num(tip_amplitude),
        "deviation_by_advance_ratio": per_ar.iter().map(|(ar, d)| json!({
            "advance_ratio": num(*ar),
            "v_inf_ms": num(ar * tip_amplitude),
            "max_relative_deviation": num(*d),
        })).collect::<Vec<Value>>(),
        "deviation_decreases_with_advance_ratio": decreasing,
        "statements": [s],
        "note": "α′ only offsets θ, so the deviation (about the mean) is the same for every α′; the tip (largest r/l*) deviates most. Eq 81 neglects the induced velocity and wing retraction.",
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_sinusoid_fits_itself() {
        let th: Vec<f64> = (0..64)
            .map(|i| 3.0 + 2.0 * (TAU * i as f64 / 64.0 + 0.3).sin())
            .collect();
        let (a0, amp, rms, rel) = sinusoid_fit(&th);
        assert!((a0 - 3.0).abs() < 1e-12 && (amp - 2.0).abs() < 1e-12);
        assert!(rms < 1e-12 && rel < 1e-12);
    }

    #[test]
    fn twist_holds_the_angle_of_attack() {
        // eq 79 with eq 81: α = atan(V_f/V∞) − θ = α′.
        let (r, ar, alpha) = (0.8, 0.7, 12.0);
        for i in 0..10 {
            let ph = i as f64 / 10.0;
            let vf_over_v = r * (TAU * ph).sin() / ar;
            let a = vf_over_v.atan().to_degrees() - twist_deg(r, ar, alpha, ph);
            assert!((a - alpha).abs() < 1e-12);
        }
    }
}
