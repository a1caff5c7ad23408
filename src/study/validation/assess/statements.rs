//! The checked statements of the comparison (`{claim, result, holds}`):
//! the frequency ratios, the minimum-power speeds against the reference
//! speeds, and the measured powers.

use serde_json::{json, Value};

use super::{RatioStats, ValidationRow};

/// A median ratio within this band counts as "to within 20 %".
const WITHIN: (f64, f64) = (0.8, 1.25);

/// Mass exponent of the ratio below which it "does not trend with mass"
/// (a factor 10^0.05·1.5 ≈ 1.19 over the 30-fold mass range of the data).
const NO_TREND: f64 = 0.05;

/// Flight muscle efficiencies of starlings in a wind tunnel, 0.13–0.23
/// (Ward et al. 2001, J. Exp. Biol. 204:3311, abstract): the band an
/// apparent efficiency `P_mech,model / P_met` is held against.
const MUSCLE_EFFICIENCY: (f64, f64) = (0.13, 0.23);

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
pub(super) fn frequency_statements(
    model: Option<&RatioStats>,
    law: Option<&RatioStats>,
) -> Vec<Value> {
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

/// The model's V_mp against every speed-like reference of the bird.
pub(super) fn speed_statements(minimum_power: &[Value]) -> Vec<Value> {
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
pub(super) fn power_statements(rows: &[ValidationRow]) -> Vec<Value> {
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
