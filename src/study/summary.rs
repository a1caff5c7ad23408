//! The headline result of a study (the JSON `summary`).
//!
//! * One point with a free speed: the global minimum and how many solutions
//!   and families the mesh found.
//! * A speed sweep: the power curve (global minimum per speed), the
//!   minimum-power speed `V_mp` and the minimum-cost-of-transport speed
//!   `V_mc`, each interpolated by a parabola through the discrete minimum and
//!   its two neighbours (thesis Fig 36).

use serde_json::{json, Value};

use super::results::PointResult;
use super::spec::StudySpec;

/// Vertex of the parabola through three points `(x_i, y_i)`, or the middle
/// point when they are collinear or the vertex leaves the bracket.
pub fn parabola_vertex(p: [(f64, f64); 3]) -> (f64, f64) {
    let [(x0, y0), (x1, y1), (x2, y2)] = p;
    let denom = (x0 - x1) * (x0 - x2) * (x1 - x2);
    if denom == 0.0 {
        return (x1, y1);
    }
    let a = (x2 * (y1 - y0) + x1 * (y0 - y2) + x0 * (y2 - y1)) / denom;
    let b = (x2 * x2 * (y0 - y1) + x1 * x1 * (y2 - y0) + x0 * x0 * (y1 - y2)) / denom;
    let c =
        (x1 * x2 * (x1 - x2) * y0 + x2 * x0 * (x2 - x0) * y1 + x0 * x1 * (x0 - x1) * y2) / denom;
    if a <= 0.0 {
        return (x1, y1);
    }
    let xv = -b / (2.0 * a);
    if xv < x0.min(x2) || xv > x0.max(x2) {
        return (x1, y1);
    }
    (xv, a * xv * xv + b * xv + c)
}

/// Interpolated minimum of `y(x)` over sorted samples: `(x_min, y_min)`.
pub fn interpolated_minimum(samples: &[(f64, f64)]) -> Option<(f64, f64)> {
    let (i, _) = samples
        .iter()
        .enumerate()
        .filter(|(_, (_, y))| y.is_finite())
        .min_by(|a, b| a.1 .1.total_cmp(&b.1 .1))?;
    if i == 0 || i + 1 == samples.len() {
        return Some(samples[i]);
    }
    let bracket = [samples[i - 1], samples[i], samples[i + 1]];
    if bracket.iter().any(|(_, y)| !y.is_finite()) {
        return Some(samples[i]);
    }
    Some(parabola_vertex(bracket))
}

/// Names of the headline summaries a study preset may ask for.
pub const SUMMARIES: &[&str] = &[
    "default",
    "elevation-bound",
    "envelopes",
    "lift-coefficient",
    "downstroke-ratio",
    "extension-constrained",
    "scale",
    "scale-speed",
    "acceleration",
    "climb",
    "optimised-sensitivity",
    "species-validation",
];

/// The points of one group (one part and axis combination), in speed order.
pub struct Group<'a> {
    /// Part name (may be empty).
    pub part: &'a str,
    /// Axis values.
    pub axes: &'a std::collections::BTreeMap<String, String>,
    /// Its points.
    pub points: Vec<&'a PointResult>,
}

/// Split points into their groups, in group order.
pub fn groups(points: &[PointResult]) -> Vec<Group<'_>> {
    let mut out: Vec<Group> = Vec::new();
    for p in points {
        match out.last_mut() {
            Some(g) if g.points[0].condition.group == p.condition.group => g.points.push(p),
            _ => out.push(Group {
                part: &p.condition.part,
                axes: &p.condition.axes,
                points: vec![p],
            }),
        }
    }
    out
}

/// The label of a group: part and axis values.
pub fn group_label(g: &Group) -> String {
    let mut parts: Vec<String> = Vec::new();
    if !g.part.is_empty() {
        parts.push(g.part.to_string());
    }
    parts.extend(g.axes.iter().map(|(k, v)| format!("{k}={v}")));
    parts.join(" ")
}

/// The power curve of a group of fixed-speed points and its two
/// characteristic speeds (thesis Fig 3, Fig 36).
#[derive(Debug, Clone, PartialEq)]
pub struct CharacteristicSpeeds {
    /// `(V, P)` of each point's global minimum (m/s, W).
    pub power: Vec<(f64, f64)>,
    /// `(V_mp, P_min)`: the interpolated minimum of the power.
    pub vmp: Option<(f64, f64)>,
    /// `(V_mc, (P/V)_min)`: the interpolated minimum of the cost of transport.
    pub vmc: Option<(f64, f64)>,
}

/// The power curve, V_mp and V_mc of a group's points.
pub fn characteristic_speeds(points: &[&PointResult]) -> CharacteristicSpeeds {
    let power: Vec<(f64, f64)> = points
        .iter()
        .filter_map(|p| Some((p.condition.speed_ms?, p.global.as_ref()?.power_w)))
        .collect();
    let cot: Vec<(f64, f64)> = power
        .iter()
        .filter(|(v, _)| *v > 0.0)
        .map(|(v, p)| (*v, p / v))
        .collect();
    CharacteristicSpeeds {
        vmp: interpolated_minimum(&power),
        vmc: interpolated_minimum(&cot),
        power,
    }
}

/// Power curve and V_mp, V_mc of a group of fixed-speed points.
fn speed_curve(points: &[&PointResult]) -> Value {
    let curve: Vec<Value> = points
        .iter()
        .map(|p| {
            let g = p.global.as_ref();
            json!({
                "speed_ms": p.condition.speed_ms,
                "power_w": g.map(|s| s.power_w),
                "power_per_wing_w": g.map(|s| s.power_per_wing_w),
                "cost_of_transport_j_per_m": g.and_then(|s| {
                    (s.speed_ms > 0.0).then(|| s.power_w / s.speed_ms)
                }),
                "solution": g.map(|s| s.id.clone()),
                "solutions": p.solutions.len(),
                "families": p.families.len(),
            })
        })
        .collect();
    let CharacteristicSpeeds { vmp, vmc, .. } = characteristic_speeds(points);
    json!({
        "kind": "speed-sweep",
        "power_curve": curve,
        "v_mp_ms": vmp.map(|m| m.0),
        "min_power_w": vmp.map(|m| m.1),
        "v_mc_ms": vmc.map(|m| m.0),
        "min_cost_of_transport_j_per_m": vmc.map(|m| m.1),
    })
}

/// Summary of one group: its global minimum (free speed) or its speed curve.
fn group_summary(points: &[&PointResult]) -> Value {
    if points.len() == 1 && points[0].condition.speed_ms.is_none() {
        let p = points[0];
        json!({
            "kind": "single-point",
            "global": p.global,
            "solutions": p.solutions.len(),
            "families": p.families.len(),
            "family_best": p.families.iter().map(|f| json!({
                "family": f.id, "solution": f.best, "power_w": f.power_w, "cost": f.cost,
            })).collect::<Vec<_>>(),
        })
    } else {
        speed_curve(points)
    }
}

/// The summary of a finished study: the default summary of every group, and
/// the study's headline when it names one.
pub fn summarise(spec: &StudySpec, points: &[PointResult]) -> Value {
    let gs = groups(points);
    let mut summary = if gs.len() == 1 {
        group_summary(&gs[0].points)
    } else {
        json!({
            "kind": "groups",
            "groups": gs.iter().map(|g| json!({
                "label": group_label(g),
                "part": g.part,
                "axes": g.axes,
                "summary": group_summary(&g.points),
            })).collect::<Vec<_>>(),
        })
    };
    if let Some(data) = &spec.validation {
        summary["headline"] = super::validation::assess(&spec.variables, data, points).headline();
    } else if spec.summary != "default" {
        summary["headline"] = super::headline::headline(&spec.summary, &gs);
    }
    summary
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn parabola_vertex_of_an_exact_parabola() {
        let f = |x: f64| 2.0 * (x - 11.3).powi(2) + 20.0;
        let (x, y) = parabola_vertex([(10.0, f(10.0)), (12.0, f(12.0)), (14.0, f(14.0))]);
        assert!((x - 11.3).abs() < 1e-12 && (y - 20.0).abs() < 1e-12);
    }

    #[test]
    fn minimum_at_the_end_is_not_extrapolated() {
        let m = interpolated_minimum(&[(0.0, 3.0), (1.0, 2.0), (2.0, 1.0)]).unwrap();
        assert_eq!(m, (2.0, 1.0));
    }
}
