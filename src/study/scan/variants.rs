//! The five model variants at fixed (hover) kinematics (thesis §4.2.9,
//! Figs 18–20): time histories of the force, torque and power coefficients,
//! the means, the section lift coefficient at spanwise stations, and the
//! §4.2.9 statements checked with numbers.

use serde::{Deserialize, Serialize};
use serde_json::json;

use super::{columns, num, short, Context, ScanOutput};
use crate::model::{Evaluation, Histories, Variant};
use crate::study::error::{SetError, StudyError};
use crate::study::parse::{check_list, number_list};
use crate::study::results::Table;

/// Parameters of the `model-variants` scan.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct VariantsParameters {
    /// Spanwise stations `r / l*` for the section lift coefficient; each maps
    /// to the nearest element.
    pub stations: Vec<f64>,
}

impl Default for VariantsParameters {
    /// Thesis Fig 20: the tip, ½ l* and ¼ l*.
    fn default() -> Self {
        VariantsParameters {
            stations: vec![1.0, 0.5, 0.25],
        }
    }
}

impl VariantsParameters {
    pub(super) fn keys(&self) -> Vec<(String, String)> {
        vec![(
            "parameters.stations".into(),
            "spanwise stations r/l* for c_l, e.g. 1,0.5,0.25; each 0–1".into(),
        )]
    }

    pub(super) fn set(&mut self, key: &str, name: &str, value: &str) -> Result<bool, SetError> {
        match name {
            "stations" => self.stations = number_list(key, value, 0.0, 1.0)?,
            _ => return Ok(false),
        }
        Ok(true)
    }

    pub(super) fn validate(&self) -> Result<(), SetError> {
        Ok(check_list("parameters.stations", &self.stations, 0.0, 1.0)?)
    }
}

/// The element nearest to span fraction `x` of `n` equal elements (mid-span
/// control points at `(j + ½)/n`); a tie goes to the outboard element.
pub fn nearest_element(x: f64, n: usize) -> usize {
    let j = (x * n as f64 - 0.5).round();
    j.clamp(0.0, (n - 1) as f64) as usize
}

/// A station's statistics: `(r/l*, element, element r/l*, max |c_l|,
/// beat fraction with |c_l| ≥ 0.9 c_l45)`.
pub(super) type StationStats = (f64, usize, f64, f64, f64);

/// The model variants (thesis §4.2.9, Figs 18–20): every variant at the
/// spec's kinematics with histories, then its histories, means, torque
/// components, section lift at the stations, and the statements checked.
pub(super) fn run(ctx: &Context, p: &VariantsParameters) -> Result<ScanOutput, StudyError> {
    let spec = ctx.spec;
    let variants = Variant::ALL;
    let evals: Vec<Evaluation> = ctx.map(&variants, variants.len(), |&v| {
        ctx.evaluate(ctx.bird, spec.resolution, &spec.kinematics, v, true)
    })?;
    let hist = |v: Variant| -> &Histories {
        let i = variants.iter().position(|&x| x == v).unwrap();
        evals[i].histories.as_ref().expect("histories requested")
    };
    let (full, no_induced) = (hist(Variant::Full), hist(Variant::NoInduced));
    // Torque components of the full model: muscle = I φ̈ − T_a, so I φ̈ = muscle + T_a.
    let inertial: Vec<f64> = (0..spec.resolution.timesteps)
        .map(|n| full.muscle_torque_nm[n] + full.aero_torque_nm[n])
        .collect();
    let elements: Vec<usize> = p
        .stations
        .iter()
        .map(|&x| nearest_element(x, spec.resolution.elements))
        .collect();
    let station_stats = station_stats(ctx, p, full, &elements);
    let summary =
        super::variant_checks::summarise(ctx, p, &evals, &inertial, &station_stats, &elements);
    Ok(ScanOutput {
        tables: vec![
            means_table(ctx, &evals),
            history_table(ctx, &evals),
            torque_table(ctx, full, &inertial),
            lift_table(ctx, p, full, no_induced, &elements),
            station_table(&station_stats, ctx.bird.section.cl45),
        ],
        summary,
    })
}

/// Force, torque and power coefficients over the beat, one block per variant.
fn history_table(ctx: &Context, evals: &[Evaluation]) -> Table {
    let mut rows = Vec::new();
    for (v, e) in Variant::ALL.iter().zip(evals) {
        let h = e.histories.as_ref().unwrap();
        for n in 0..ctx.spec.resolution.timesteps {
            rows.push(vec![
                json!(v.name()),
                num(h.phase[n]),
                num(h.cfx[n]),
                num(h.cfy[n]),
                num(h.cfz[n]),
                num(h.ct[n]),
                num(h.cp[n]),
            ]);
        }
    }
    Table {
        name: "histories".into(),
        description: "Force (C_Fx, C_Fy, C_Fz), shoulder torque (C_T) and power (C_P) coefficients of one wing over the beat, per model variant (thesis Figs 18–19)".into(),
        columns: columns("variant phase c_fx c_fy c_fz c_t c_p"),
        rows,
    }
}

/// Mean forces and power per variant.
fn means_table(ctx: &Context, evals: &[Evaluation]) -> Table {
    let weight = ctx.bird.weight_n();
    Table {
        name: "means".into(),
        description: "Mean forces (both wings) and power per model variant".into(),
        columns: columns("variant fx0_n fz0_n fz0_over_weight power_w power_per_wing_w induced_velocity_z1_ms momentum_converged"),
        rows: Variant::ALL
            .iter()
            .zip(evals)
            .map(|(v, e)| {
                vec![
                    json!(v.name()),
                    num(e.fx_n),
                    num(e.fz_n),
                    num(e.fz_n / weight),
                    num(e.power_w),
                    num(e.power_per_wing_w),
                    num(e.induced_velocity_ms[1]),
                    json!(e.converged),
                ]
            })
            .collect(),
    }
}

/// The full model's muscle, aerodynamic and inertial torques over the beat.
fn torque_table(ctx: &Context, full: &Histories, inertial: &[f64]) -> Table {
    Table {
        name: "torque-components".into(),
        description: "Full model, one wing: muscle torque I φ̈ − T_a, aerodynamic torque T_a and inertial torque I φ̈ (N m)".into(),
        columns: columns("phase muscle_torque_nm aero_torque_nm inertial_torque_nm"),
        rows: (0..ctx.spec.resolution.timesteps)
            .map(|n| {
                vec![
                    num(full.phase[n]),
                    num(full.muscle_torque_nm[n]),
                    num(full.aero_torque_nm[n]),
                    num(inertial[n]),
                ]
            })
            .collect(),
    }
}

/// Section lift coefficient at the stations' elements, full and no-induced models.
fn lift_table(
    ctx: &Context,
    p: &VariantsParameters,
    full: &Histories,
    no_induced: &Histories,
    elements: &[usize],
) -> Table {
    let mut cl_columns = vec!["phase".to_string()];
    for (x, _) in p.stations.iter().zip(elements) {
        cl_columns.push(format!("cl_full_r{}", short(*x)));
    }
    for (x, _) in p.stations.iter().zip(elements) {
        cl_columns.push(format!("cl_no_induced_r{}", short(*x)));
    }
    Table {
        name: "lift-coefficient".into(),
        description: format!(
            "Section lift coefficient c_l over the beat at the elements nearest r/l* = {} (full model and without induced velocity; thesis Fig 20)",
            p.stations.iter().map(|x| short(*x)).collect::<Vec<_>>().join(", ")
        ),
        columns: cl_columns,
        rows: (0..ctx.spec.resolution.timesteps)
            .map(|n| {
                let mut row = vec![num(full.phase[n])];
                row.extend(elements.iter().map(|&j| num(full.lift_coefficient_at(n, j))));
                row.extend(elements.iter().map(|&j| num(no_induced.lift_coefficient_at(n, j))));
                row
            })
            .collect(),
    }
}

/// Each station's largest |c_l| and how long it stays near c_l45 (full model).
fn station_stats(
    ctx: &Context,
    p: &VariantsParameters,
    full: &Histories,
    elements: &[usize],
) -> Vec<StationStats> {
    let (bird, n_t) = (ctx.bird, ctx.spec.resolution.timesteps);
    let cl45 = bird.section.cl45;
    p.stations
        .iter()
        .zip(elements)
        .map(|(&x, &j)| {
            let cl: Vec<f64> = (0..n_t).map(|n| full.lift_coefficient_at(n, j)).collect();
            let max = cl.iter().fold(0.0f64, |m, c| m.max(c.abs()));
            let high = cl.iter().filter(|c| c.abs() >= 0.9 * cl45).count() as f64 / n_t as f64;
            (x, j, full.element_span_m[j] / bird.wing_length_m, max, high)
        })
        .collect()
}

fn station_table(station_stats: &[StationStats], cl45: f64) -> Table {
    Table {
        name: "stations".into(),
        description: "Full model: the largest |c_l| over the beat and the fraction of the beat with |c_l| ≥ 0.9 c_l45, per station".into(),
        columns: columns("station_r_over_l element element_r_over_l max_abs_cl max_abs_cl_over_cl45 beat_fraction_cl_above_0.9_cl45"),
        rows: station_stats
            .iter()
            .map(|&(x, j, r, max, high)| {
                vec![num(x), json!(j), num(r), num(max), num(max / cl45), num(high)]
            })
            .collect(),
    }
}

#[cfg(test)]
mod tests {
    use super::nearest_element;

    #[test]
    fn stations_map_to_the_nearest_element() {
        assert_eq!(nearest_element(1.0, 32), 31);
        assert_eq!(nearest_element(0.5, 32), 16); // tie between 15 and 16: outboard
        assert_eq!(nearest_element(0.25, 32), 8);
        assert_eq!(nearest_element(0.0, 32), 0);
        assert_eq!(nearest_element(0.3, 10), 3); // r = 0.35 of l*
    }
}
