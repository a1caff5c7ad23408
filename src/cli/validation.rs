//! The text of a `species-validation` run (`wingbeat run`, `wingbeat
//! show`): measured against predicted frequency per observation, the ratio
//! statistics, the minimum-power speeds and the checked statements, read
//! from the summary's headline (docs/validation.md, docs/formats.md#summary).

use serde_json::Value;

use super::output::fixed;

fn number(v: &Value, decimals: usize) -> String {
    v.as_f64()
        .map_or_else(|| "—".into(), |x| fixed(x, decimals))
}

fn stats(label: &str, s: &Value) -> Option<String> {
    let median = s.get("median")?.as_f64()?;
    Some(format!(
        "  {label:<36} median {median:.2}, range {}–{}, geometric SD {}, ∝ m^{} ({} birds)\n",
        number(&s["range"][0], 2),
        number(&s["range"][1], 2),
        number(&s["geometric_sd"], 2),
        number(&s["mass_exponent"], 3),
        s["n"]
    ))
}

/// The block printed after the points, if `headline` is a validation's.
pub fn text(headline: &Value) -> Option<String> {
    if headline.get("kind")?.as_str()? != "species-validation" {
        return None;
    }
    let mut out = String::from("\nmeasured against predicted (docs/validation.md)\n");
    out.push_str(&format!(
        "  {:<24} {:<20} {:>6} {:>9} {:>8} {:>6} {:>8} {:>6} {:>9} {:>9}\n",
        "bird",
        "flight",
        "V",
        "f meas.",
        "f model",
        "ratio",
        "f law",
        "ratio",
        "P model",
        "P meas."
    ));
    for r in headline["rows"].as_array().into_iter().flatten() {
        out.push_str(&format!(
            "  {:<24} {:<20} {:>6} {:>9} {:>8} {:>6} {:>8} {:>6} {:>9} {:>9}\n",
            r["bird"].as_str().unwrap_or_default(),
            r["flight"].as_str().unwrap_or_default(),
            number(&r["speed_ms"], 1),
            number(&r["measured_frequency_hz"], 2),
            number(&r["model_frequency_hz"], 2),
            number(&r["model_ratio"], 2),
            number(&r["pennycuick_frequency_hz"], 2),
            number(&r["pennycuick_ratio"], 2),
            number(&r["model_power_w"], 2),
            number(&r["measured_power_w"], 2),
        ));
    }
    out.push_str("\ncontinuously flapping birds, predicted / measured frequency:\n");
    out.extend(stats("thesis model", &headline["model"]));
    out.extend(stats("Pennycuick 1996 law", &headline["pennycuick"]));
    for m in headline["minimum_power"].as_array().into_iter().flatten() {
        out.push_str(&format!(
            "  {} minimum-power speed (speed free): {} m/s at {} Hz, {} W\n",
            m["bird"].as_str().unwrap_or_default(),
            number(&m["model_v_mp_ms"], 2),
            number(&m["model_frequency_hz"], 2),
            number(&m["model_power_w"], 2)
        ));
    }
    out.push('\n');
    for s in headline["statements"].as_array().into_iter().flatten() {
        let holds = if s["holds"].as_bool() == Some(true) {
            "holds "
        } else {
            "fails "
        };
        out.push_str(&format!(
            "  {holds} {} — {}\n",
            s["claim"].as_str().unwrap_or_default(),
            s["result"].as_str().unwrap_or_default()
        ));
    }
    for m in headline["missing"].as_array().into_iter().flatten() {
        out.push_str(&format!("  missing: {}\n", m.as_str().unwrap_or_default()));
    }
    Some(out)
}
