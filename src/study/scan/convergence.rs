//! Numerical convergence (thesis §4.2.10, Fig 21): `F̄x0`, `F̄z0` and power at
//! every `N_j × N_t` of a grid, as % changes from the thesis's baseline
//! (`N_j = 2`, `N_t = 100`, the resolution of its ref [37]) and from the
//! finest; "converged" is the thesis's criterion: a further doubling changes
//! each by less than 1 %.
//!
//! At the Table 4 kinematics (E = 0.37) `F̄z0` and power meet the criterion at
//! 32 × 400, but `F̄x0` (a small difference of thrust and drag, ~0.15 N)
//! changes by ~2.6 % from 32 to 64 elements: with `E < 1` the hand folds at
//! the wrist and the element containing the wrist is wholly arm or hand
//! (docs/model.md#retraction-and-hand-circumduction), a first-order error whose sign depends on where the wrist
//! falls in the element, so element doublings do not shrink monotonically.
//! With `E = 1` (no fold) all three converge smoothly (0.33 % for `F̄x0`).

use serde::{Deserialize, Serialize};
use serde_json::{json, Value};

use super::{columns, num, percent_change, statement, Context, ScanOutput};
use crate::model::{Evaluation, Resolution, Variant};
use crate::study::error::{SetError, StudyError};
use crate::study::parse::{
    check, check_increasing, check_list, check_positive, integer_in, integer_list, positive_up_to,
};
use crate::study::results::Table;

/// Parameters of the `convergence` scan.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct ConvergenceParameters {
    /// Numbers of blade elements `N_j`, increasing.
    pub elements: Vec<usize>,
    /// Numbers of time points `N_t`, increasing.
    pub timesteps: Vec<usize>,
    /// Baseline `N_j` of the "% change from baseline" columns.
    pub baseline_elements: usize,
    /// Baseline `N_t`.
    pub baseline_timesteps: usize,
    /// The resolution whose convergence is checked (the thesis's choice), `N_j`.
    pub chosen_elements: usize,
    /// … and `N_t`.
    pub chosen_timesteps: usize,
    /// Convergence criterion: a doubling changes each quantity by less than this (%).
    pub tolerance_percent: f64,
}

impl Default for ConvergenceParameters {
    /// Thesis §4.2.10 and Fig 21.
    fn default() -> Self {
        ConvergenceParameters {
            elements: vec![2, 4, 8, 16, 32, 64],
            timesteps: vec![50, 100, 200, 400, 800],
            baseline_elements: 2,
            baseline_timesteps: 100,
            chosen_elements: 32,
            chosen_timesteps: 400,
            tolerance_percent: 1.0,
        }
    }
}

const MIN_E: usize = Resolution::MIN_ELEMENTS;
const MAX_E: usize = Resolution::MAX_ELEMENTS;
const MIN_T: usize = Resolution::MIN_TIMESTEPS;
const MAX_T: usize = Resolution::MAX_TIMESTEPS;
/// Largest convergence tolerance (%).
const MAX_TOLERANCE_PERCENT: f64 = 100.0;

impl ConvergenceParameters {
    pub(super) fn keys(&self) -> Vec<(String, String)> {
        [
            (
                "elements",
                format!("N_j list, e.g. 2,4,8 (integers {MIN_E}–{MAX_E}, increasing)"),
            ),
            (
                "timesteps",
                format!("N_t list, e.g. 50,100,200 (integers {MIN_T}–{MAX_T}, increasing)"),
            ),
            (
                "baseline_elements",
                format!("baseline N_j, integer {MIN_E}–{MAX_E}"),
            ),
            (
                "baseline_timesteps",
                format!("baseline N_t, integer {MIN_T}–{MAX_T}"),
            ),
            (
                "chosen_elements",
                format!("N_j of the resolution checked, integer {MIN_E}–{MAX_E}"),
            ),
            (
                "chosen_timesteps",
                format!("N_t of the resolution checked, integer {MIN_T}–{MAX_T}"),
            ),
            (
                "tolerance_percent",
                format!("convergence criterion per doubling (%), 0–{MAX_TOLERANCE_PERCENT}"),
            ),
        ]
        .into_iter()
        .map(|(k, h)| (format!("parameters.{k}"), h))
        .collect()
    }

    pub(super) fn set(&mut self, key: &str, name: &str, value: &str) -> Result<bool, SetError> {
        match name {
            "elements" => self.elements = integer_list(key, value, MIN_E, MAX_E)?,
            "timesteps" => self.timesteps = integer_list(key, value, MIN_T, MAX_T)?,
            "baseline_elements" => self.baseline_elements = integer_in(key, value, MIN_E, MAX_E)?,
            "baseline_timesteps" => self.baseline_timesteps = integer_in(key, value, MIN_T, MAX_T)?,
            "chosen_elements" => self.chosen_elements = integer_in(key, value, MIN_E, MAX_E)?,
            "chosen_timesteps" => self.chosen_timesteps = integer_in(key, value, MIN_T, MAX_T)?,
            "tolerance_percent" => {
                self.tolerance_percent = positive_up_to(key, value, MAX_TOLERANCE_PERCENT)?
            }
            _ => return Ok(false),
        }
        Ok(true)
    }

    pub(super) fn validate(&self) -> Result<(), SetError> {
        for (key, list, lo, hi) in [
            ("parameters.elements", &self.elements, MIN_E, MAX_E),
            ("parameters.timesteps", &self.timesteps, MIN_T, MAX_T),
        ] {
            let as_f64: Vec<f64> = list.iter().map(|&n| n as f64).collect();
            check_list(key, &as_f64, lo as f64, hi as f64)?;
            check_increasing(key, list)?;
        }
        for (key, n, lo, hi) in [
            ("baseline_elements", self.baseline_elements, MIN_E, MAX_E),
            ("chosen_elements", self.chosen_elements, MIN_E, MAX_E),
            ("baseline_timesteps", self.baseline_timesteps, MIN_T, MAX_T),
            ("chosen_timesteps", self.chosen_timesteps, MIN_T, MAX_T),
        ] {
            check(&format!("parameters.{key}"), n as f64, lo as f64, hi as f64)?;
        }
        check_positive(
            "parameters.tolerance_percent",
            self.tolerance_percent,
            MAX_TOLERANCE_PERCENT,
        )?;
        Ok(())
    }

    /// Every resolution evaluated: the grid, the baseline and the chosen
    /// resolution's doublings (when not already in the grid).
    fn resolutions(&self) -> Vec<(usize, usize)> {
        let mut out: Vec<(usize, usize)> = Vec::new();
        let mut add = |r: (usize, usize)| {
            if !out.contains(&r) {
                out.push(r);
            }
        };
        for &e in &self.elements {
            for &t in &self.timesteps {
                add((e, t));
            }
        }
        add((self.baseline_elements, self.baseline_timesteps));
        let (ce, ct) = (self.chosen_elements, self.chosen_timesteps);
        add((ce, ct));
        if 2 * ce <= MAX_E {
            add((2 * ce, ct));
        }
        if 2 * ct <= MAX_T {
            add((ce, 2 * ct));
        }
        out
    }
}

/// The three quantities of Fig 21: `F̄x0`, `F̄z0` (both wings, N) and bird power (W).
type Q = [f64; 3];

fn quantities(e: &Evaluation) -> Q {
    [e.fx_n, e.fz_n, e.power_w]
}

fn changes(q: &Q, reference: &Q) -> [Option<f64>; 3] {
    [0, 1, 2].map(|i| percent_change(q[i], reference[i]))
}

fn max_abs(c: &[Option<f64>; 3]) -> Option<f64> {
    c.iter().try_fold(0.0f64, |m, x| x.map(|v| m.max(v.abs())))
}

/// Convergence (thesis §4.2.10, Fig 21): evaluate every resolution of the
/// grid, tabulate the changes from the baseline and the finest and along
/// every doubling, find the converged resolutions and check the chosen one.
pub(super) fn run(ctx: &Context, p: &ConvergenceParameters) -> Result<ScanOutput, StudyError> {
    let grid = Grid::evaluate(ctx, p)?;
    let chosen = Chosen::check(p, &grid);
    let summary = json!({
        "tolerance_percent": p.tolerance_percent,
        "baseline": quantities_json(p.baseline_elements, p.baseline_timesteps, &grid.baseline),
        "finest": quantities_json(grid.finest_res.0, grid.finest_res.1, &grid.finest),
        "converged": converged(p, &grid),
        "converged_elements_at_timesteps": grid.finest_res.1,
        "converged_timesteps_at_elements": grid.finest_res.0,
        "chosen": chosen.json(p),
        "thesis": "32 elements × 400 time points (§4.2.10)",
        "momentum_unconverged": grid.evals.iter().filter(|(_, c)| !c).count(),
        "statements": statements(p, &grid, &chosen),
        "note": format!(
            "converged.Q.elements is the smallest listed N_j whose doubling, and every later doubling in the list, changes Q (all: each of F̄x0, F̄z0, power) by < {} % at N_t = {}; null when none does; converged.Q.timesteps likewise at N_j = {}. \
             F̄x0 is a small difference of thrust and drag, so its relative changes are the largest; with E < 1 the hand folds at the wrist and the element containing the wrist is wholly arm or hand (docs/model.md#retraction-and-hand-circumduction), a first-order error whose sign depends on where the wrist falls in the element, so element doublings need not shrink monotonically",
            p.tolerance_percent, grid.finest_res.1, grid.finest_res.0
        ),
    });
    Ok(ScanOutput {
        tables: vec![grid_table(p, &grid), doubling_table(p, &grid)],
        summary,
    })
}

/// `{elements, timesteps, fx0_n, fz0_n, power_w}`.
fn quantities_json(elements: usize, timesteps: usize, q: &Q) -> Value {
    json!({ "elements": elements, "timesteps": timesteps,
            "fx0_n": num(q[0]), "fz0_n": num(q[1]), "power_w": num(q[2]) })
}

/// The model evaluated at every resolution of [`ConvergenceParameters::resolutions`].
struct Grid {
    resolutions: Vec<(usize, usize)>,
    /// Quantities and momentum convergence, in `resolutions` order.
    evals: Vec<(Q, bool)>,
    /// At the baseline resolution.
    baseline: Q,
    /// The finest resolution of the grid, and the quantities there.
    finest_res: (usize, usize),
    finest: Q,
}

impl Grid {
    fn evaluate(ctx: &Context, p: &ConvergenceParameters) -> Result<Grid, StudyError> {
        let resolutions = p.resolutions();
        let spec = ctx.spec;
        let evals = ctx.map(&resolutions, resolutions.len(), |&(elements, timesteps)| {
            let e = ctx.evaluate(
                ctx.bird,
                Resolution {
                    elements,
                    timesteps,
                },
                &spec.kinematics,
                Variant::Full,
                false,
            )?;
            Ok((quantities(&e), e.converged))
        })?;
        let finest_res = (*p.elements.last().unwrap(), *p.timesteps.last().unwrap());
        let mut grid = Grid {
            resolutions,
            evals,
            baseline: [f64::NAN; 3],
            finest_res,
            finest: [f64::NAN; 3],
        };
        grid.baseline = grid.at(p.baseline_elements, p.baseline_timesteps);
        grid.finest = grid.at(finest_res.0, finest_res.1);
        Ok(grid)
    }

    /// The quantities at `e × t` (evaluated).
    fn at(&self, e: usize, t: usize) -> Q {
        let i = self
            .resolutions
            .iter()
            .position(|&r| r == (e, t))
            .expect("every resolution used is evaluated");
        self.evals[i].0
    }

    /// The % changes from `e × t` to its doubling `to`, if `to` was evaluated.
    fn change(&self, from: (usize, usize), to: (usize, usize)) -> Option<[Option<f64>; 3]> {
        self.resolutions
            .contains(&to)
            .then(|| changes(&self.at(to.0, to.1), &self.at(from.0, from.1)))
    }
}

/// Every resolution with its % changes from the baseline and the finest.
fn grid_table(p: &ConvergenceParameters, grid: &Grid) -> Table {
    let mut rows = Vec::new();
    for (i, &(e, t)) in grid.resolutions.iter().enumerate() {
        let (q, converged) = grid.evals[i];
        let b = changes(&q, &grid.baseline);
        let f = changes(&q, &grid.finest);
        let mut row = vec![json!(e), json!(t), num(q[0]), num(q[1]), num(q[2])];
        row.extend(b.iter().map(|&x| num(x)));
        row.extend(f.iter().map(|&x| num(x)));
        row.push(json!(converged));
        rows.push(row);
    }
    Table {
        name: "convergence".into(),
        description: format!(
            "F̄x0, F̄z0 (both wings) and bird power against N_j and N_t at fixed kinematics, \
             as % change from the baseline {}×{} and from the finest {}×{} (thesis Fig 21)",
            p.baseline_elements, p.baseline_timesteps, grid.finest_res.0, grid.finest_res.1
        ),
        columns: columns("elements timesteps fx0_n fz0_n power_w fx0_change_from_baseline_percent fz0_change_from_baseline_percent power_change_from_baseline_percent fx0_change_from_finest_percent fz0_change_from_finest_percent power_change_from_finest_percent momentum_converged"),
        rows,
    }
}

/// The % changes along every doubling of `N_j` (at each `N_t`), then of `N_t`.
fn doubling_table(p: &ConvergenceParameters, grid: &Grid) -> Table {
    let mut rows = Vec::new();
    let mut record = |axis: &str, from: (usize, usize), to: (usize, usize)| {
        let c = changes(&grid.at(to.0, to.1), &grid.at(from.0, from.1));
        let mut row = vec![
            json!(axis),
            json!(from.0),
            json!(from.1),
            json!(to.0),
            json!(to.1),
        ];
        row.extend(c.iter().map(|&x| num(x)));
        row.push(num(max_abs(&c)));
        rows.push(row);
    };
    for &t in &p.timesteps {
        for &e in &p.elements {
            if p.elements.contains(&(2 * e)) {
                record("elements", (e, t), (2 * e, t));
            }
        }
    }
    for &e in &p.elements {
        for &t in &p.timesteps {
            if p.timesteps.contains(&(2 * t)) {
                record("timesteps", (e, t), (e, 2 * t));
            }
        }
    }
    Table {
        name: "doublings".into(),
        description: "% change of F̄x0, F̄z0 and power when N_j or N_t doubles".into(),
        columns: columns("doubled from_elements from_timesteps to_elements to_timesteps fx0_change_percent fz0_change_percent power_change_percent max_abs_change_percent"),
        rows,
    }
}

/// Smallest `N` of `list` such that it and every later doubling in the list
/// change quantity `which` (or all three, `None`) by less than `tol` %.
fn converged_along(
    list: &[usize],
    q_at: &dyn Fn(usize) -> Q,
    which: Option<usize>,
    tol: f64,
) -> Option<usize> {
    let doublings: Vec<(usize, f64)> = list
        .iter()
        .filter(|&&n| list.contains(&(2 * n)))
        .map(|&n| {
            let c = changes(&q_at(2 * n), &q_at(n));
            let m = match which {
                Some(i) => c[i].map(f64::abs),
                None => max_abs(&c),
            };
            (n, m.unwrap_or(f64::INFINITY))
        })
        .collect();
    (0..doublings.len())
        .find(|&i| doublings[i..].iter().all(|&(_, c)| c < tol))
        .map(|i| doublings[i].0)
}

/// The converged `N_j` (at the finest `N_t`) and `N_t` (at the finest `N_j`)
/// of each quantity and of all three.
fn converged(p: &ConvergenceParameters, grid: &Grid) -> Value {
    let (fe, ft) = grid.finest_res;
    let tol = p.tolerance_percent;
    let along = |which: Option<usize>| {
        json!({
            "elements": converged_along(&p.elements, &|e| grid.at(e, ft), which, tol),
            "timesteps": converged_along(&p.timesteps, &|t| grid.at(fe, t), which, tol),
        })
    };
    json!({
        "fx0": along(Some(0)),
        "fz0": along(Some(1)),
        "power": along(Some(2)),
        "all": along(None),
    })
}

/// The chosen resolution and the changes when either of its numbers doubles.
struct Chosen {
    at: Q,
    to_elements: Option<[Option<f64>; 3]>,
    to_timesteps: Option<[Option<f64>; 3]>,
    /// The largest |% change| of the two doublings (`None` if neither ran).
    max: Option<f64>,
}

impl Chosen {
    fn check(p: &ConvergenceParameters, grid: &Grid) -> Chosen {
        let c = (p.chosen_elements, p.chosen_timesteps);
        let to_elements = grid.change(c, (2 * c.0, c.1));
        let to_timesteps = grid.change(c, (c.0, 2 * c.1));
        let max = [to_elements, to_timesteps]
            .iter()
            .flatten()
            .map(|c| max_abs(c).unwrap_or(f64::INFINITY))
            .fold(None, |m: Option<f64>, x| Some(m.map_or(x, |m| m.max(x))));
        Chosen {
            at: grid.at(c.0, c.1),
            to_elements,
            to_timesteps,
            max,
        }
    }

    /// Within the tolerance (`None` if neither doubling ran).
    fn ok(&self, p: &ConvergenceParameters) -> Option<bool> {
        self.max.map(|m| m < p.tolerance_percent)
    }

    fn json(&self, p: &ConvergenceParameters) -> Value {
        let change_json = |c: &Option<[Option<f64>; 3]>| match c {
            Some(c) => {
                json!({ "fx0_percent": num(c[0]), "fz0_percent": num(c[1]), "power_percent": num(c[2]) })
            }
            None => Value::Null,
        };
        json!({
            "elements": p.chosen_elements, "timesteps": p.chosen_timesteps,
            "fx0_n": num(self.at[0]), "fz0_n": num(self.at[1]), "power_w": num(self.at[2]),
            "change_doubling_elements": change_json(&self.to_elements),
            "change_doubling_timesteps": change_json(&self.to_timesteps),
            "max_abs_change_percent": num(self.max),
            "within_tolerance": self.ok(p),
        })
    }
}

/// The statements of §4.2.10 checked against the grid.
fn statements(p: &ConvergenceParameters, grid: &Grid, chosen: &Chosen) -> Vec<Value> {
    let (ce, ct) = (p.chosen_elements, p.chosen_timesteps);
    let tol = p.tolerance_percent;
    let mut statements = vec![statement(
        "§4.2.10: numerical convergence is a further doubling of N_j or N_t changing the solution by < 1 %; 32 elements and 400 time points meet it",
        format!(
            "{ce}×{ct} → {}×{ct}: {}; {ce}×{ct} → {ce}×{}: {} (largest {} %, tolerance {tol} %)",
            2 * ce,
            fmt_changes(&chosen.to_elements),
            2 * ct,
            fmt_changes(&chosen.to_timesteps),
            chosen.max.map_or("n/a".into(), |m| format!("{m:.3}")),
        ),
        chosen.ok(p),
    )];
    // The thesis's remark on the first doubling of elements (Fig 21).
    let first = (p.baseline_elements, p.baseline_timesteps);
    let second = (2 * first.0, first.1);
    if let Some(c) = grid.change(first, second) {
        statements.push(statement(
            "§4.2.10: from 2 to 4 elements axial force drops by around 40 %; normal force and power by around 5 %",
            format!("{}×{} → {}×{}: {}", first.0, first.1, second.0, second.1, fmt_changes(&Some(c))),
            // Only the signs are checked: all three drop.
            Some(c.iter().all(|x| x.is_some_and(|v| v < 0.0))),
        ));
    }
    statements
}

fn fmt_changes(c: &Option<[Option<f64>; 3]>) -> String {
    match c {
        None => "not evaluated".into(),
        Some(c) => {
            let f = |x: Option<f64>| x.map_or("n/a".into(), |v| format!("{v:+.3} %"));
            format!("F̄x0 {}, F̄z0 {}, power {}", f(c[0]), f(c[1]), f(c[2]))
        }
    }
}
