//! Turning a sweep point's refined end points into its reported result:
//! solutions (distinct feasible minima, lowest cost first), rejected end
//! points, families and envelopes.

use super::families::{cluster, envelopes, Family, FAMILY_TOLERANCE};
use super::flight::FlightProblem;
use super::multistart::{max_distance, RunOutcome};
use super::results::{Condition, EnvelopeReport, FamilyReport, PointResult, Solution, StartCounts};
use super::run::{PointPlan, FEASIBILITY};
use crate::model::Variable;

/// Describe a scaled end point by evaluating it at `model`'s resolution.
fn describe(problem: &FlightProblem, outcome: &RunOutcome, stage: &str, weight_n: f64) -> Solution {
    let mut s = Solution {
        id: String::new(),
        family: 0,
        power_w: f64::NAN,
        power_per_wing_w: f64::NAN,
        cost: f64::NAN,
        speed_ms: f64::NAN,
        frequency_hz: f64::NAN,
        elevation_deg: f64::NAN,
        pronation_deg: f64::NAN,
        stroke_plane_deg: f64::NAN,
        extension: f64::NAN,
        downstroke_ratio: f64::NAN,
        advance_ratio: None,
        power_loading_n_per_w: None,
        fx_residual_n: f64::NAN,
        fz_residual_n: f64::NAN,
        converged: outcome.converged,
        feasible: false,
        stage: stage.to_string(),
        iterations: outcome.iterations,
        evaluations: outcome.evaluations,
        stop: outcome.stop.clone(),
        starts: 0,
    };
    if let Ok(p) = problem.point(&outcome.x, false) {
        let v = |var: Variable| p.values[var.index()];
        let e = &p.evaluation;
        s.power_w = e.power_w;
        s.power_per_wing_w = e.power_per_wing_w;
        s.cost = p.cost;
        s.speed_ms = v(Variable::SpeedMs);
        s.frequency_hz = v(Variable::FrequencyHz);
        s.elevation_deg = v(Variable::ElevationDeg);
        s.pronation_deg = v(Variable::PronationDeg);
        s.stroke_plane_deg = v(Variable::StrokePlaneDeg);
        s.extension = v(Variable::Extension);
        s.downstroke_ratio = v(Variable::DownstrokeRatio);
        s.advance_ratio = e.advance_ratio.is_finite().then_some(e.advance_ratio);
        s.power_loading_n_per_w = e
            .power_loading_n_per_w
            .is_finite()
            .then_some(e.power_loading_n_per_w);
        s.fx_residual_n = e.fx_residual_n();
        s.fz_residual_n = e.fz_residual_n();
        let tolerance = FEASIBILITY * weight_n * (1.0 + 1e-9);
        s.feasible = s.fx_residual_n.abs() <= tolerance && s.fz_residual_n.abs() <= tolerance;
    } else {
        let values = problem.variables().physical(&outcome.x);
        s.speed_ms = values[0];
        s.frequency_hz = values[1];
        s.elevation_deg = values[2];
        s.pronation_deg = values[3];
        s.stroke_plane_deg = values[4];
        s.extension = values[5];
        s.downstroke_ratio = values[6];
    }
    s
}

/// One sweep point's result from its search and refined outcomes: the
/// distinct feasible minima (lowest cost first, with the mesh starts that
/// led to each), the rejected end points, the families and the envelopes.
pub(super) fn assemble_point(
    plan: &PointPlan,
    search: &[RunOutcome],
    refined: &[RunOutcome],
    dedupe_tolerance: f64,
) -> PointResult {
    let weight = plan.final_model.bird().weight_n();
    let (mut good, mut rejected) = distinct_minima(plan, refined, dedupe_tolerance);
    // Attribute each converged mesh start to the nearest reported minimum.
    for o in search.iter().filter(|o| o.converged) {
        if let Some((s, _)) = good
            .iter_mut()
            .min_by(|a, b| max_distance(&a.1, &o.x).total_cmp(&max_distance(&b.1, &o.x)))
        {
            s.starts += 1;
        }
    }
    let search_problem = plan.problem(&plan.search_model);
    for o in search.iter().filter(|o| !o.converged) {
        rejected.push(describe(&search_problem, o, "search", weight));
    }
    let scaled: Vec<Vec<f64>> = good.iter().map(|(_, x)| x.clone()).collect();
    let costs: Vec<f64> = good.iter().map(|(s, _)| s.cost).collect();
    let (families, family_of) = cluster(&scaled, &costs, FAMILY_TOLERANCE);
    let mut solutions: Vec<Solution> = good.into_iter().map(|(s, _)| s).collect();
    for (rank, s) in solutions.iter_mut().enumerate() {
        s.id = format!("{}.{}", plan.point.index, rank + 1);
        s.family = family_of[rank];
    }
    for (k, s) in rejected.iter_mut().enumerate() {
        s.id = format!("{}.r{}", plan.point.index, k + 1);
    }
    PointResult {
        index: plan.point.index,
        condition: condition(plan),
        global: solutions.first().cloned(),
        starts: StartCounts {
            total: search.len(),
            converged: search.iter().filter(|o| o.converged).count(),
            refined: refined.len(),
            evaluations: search.iter().map(|o| o.evaluations).sum(),
            gradients: search.iter().map(|o| o.gradients).sum(),
        },
        families: family_reports(&families, &solutions),
        envelopes: envelope_reports(&solutions, &costs),
        solutions,
        rejected,
    }
}

/// The refined outcomes, lowest cost first, split into distinct converged
/// feasible minima (with their scaled points) and the rest.
fn distinct_minima(
    plan: &PointPlan,
    refined: &[RunOutcome],
    dedupe_tolerance: f64,
) -> (Vec<(Solution, Vec<f64>)>, Vec<Solution>) {
    let weight = plan.final_model.bird().weight_n();
    let final_problem = plan.problem(&plan.final_model);
    let mut good: Vec<(Solution, Vec<f64>)> = Vec::new();
    let mut rejected: Vec<Solution> = Vec::new();
    let mut order: Vec<&RunOutcome> = refined.iter().collect();
    order.sort_by(|a, b| {
        a.objective
            .total_cmp(&b.objective)
            .then(a.start.cmp(&b.start))
    });
    for o in order {
        let s = describe(&final_problem, o, "final", weight);
        if !(s.converged && s.feasible) {
            rejected.push(s);
            continue;
        }
        if good
            .iter()
            .any(|(_, x)| max_distance(x, &o.x) <= dedupe_tolerance)
        {
            continue;
        }
        good.push((s, o.x.clone()));
    }
    (good, rejected)
}

/// The flight condition of a sweep point.
fn condition(plan: &PointPlan) -> Condition {
    let spec = &plan.point.spec;
    let bird = plan.final_model.bird();
    Condition {
        speed_ms: plan.point.speed,
        acceleration_ms2: spec.acceleration_ms2,
        descent_deg: spec.descent_deg,
        group: plan.point.group,
        axes: plan.point.axes.iter().cloned().collect(),
        cost: spec.cost.name().to_string(),
        part: plan.point.part.clone(),
        weight_n: bird.weight_n(),
        wing_loading_n_m2: bird.wing_loading_n_m2(),
    }
}

/// Each family by its solutions' ids.
fn family_reports(families: &[Family], solutions: &[Solution]) -> Vec<FamilyReport> {
    families
        .iter()
        .map(|f| FamilyReport {
            id: f.id,
            best: solutions[f.best].id.clone(),
            members: f.members.iter().map(|&m| solutions[m].id.clone()).collect(),
            power_w: solutions[f.best].power_w,
            cost: solutions[f.best].cost,
        })
        .collect()
}

/// The 1, 3 and 5 % envelopes, by solution ids and variable ranges.
fn envelope_reports(solutions: &[Solution], costs: &[f64]) -> Vec<EnvelopeReport> {
    let values: Vec<Vec<f64>> = solutions.iter().map(variable_values).collect();
    envelopes(&values, costs)
        .into_iter()
        .map(|e| EnvelopeReport {
            surplus_percent: e.surplus_percent,
            cost_limit: e.cost_limit,
            members: e.members.iter().map(|&m| solutions[m].id.clone()).collect(),
            ranges: Variable::ALL
                .iter()
                .zip(&e.ranges)
                .map(|(v, (lo, hi))| (v.key().to_string(), [*lo, *hi]))
                .collect(),
        })
        .collect()
}

/// The seven variable values of a solution, in [`Variable::ALL`] order.
pub fn variable_values(s: &Solution) -> Vec<f64> {
    vec![
        s.speed_ms,
        s.frequency_hz,
        s.elevation_deg,
        s.pronation_deg,
        s.stroke_plane_deg,
        s.extension,
        s.downstroke_ratio,
    ]
}
