//! Sensitivity screening (thesis §4.2.10, Fig 22, Table 1): one-at-a-time
//! (OAT) changes of the nine Table 1 inputs and two-at-a-time changes of every
//! pair, at fixed kinematics; the net aerodynamic force `|F̄0|` (both wings)
//! and the bird's power as % of the baseline.
//!
//! Inputs are changed alone: nothing coupled is held (the thesis notes that
//! it does not model, e.g., the wing mass that goes with a longer wing); the
//! wing area `S*` stays fixed when `l*` changes, so the chord scales by `1/l*`.
//! The control-point chord fraction is listed but not modelled: our control
//! points sit on the quarter-chord line, which is the pronation axis
//! (docs/model.md#planform), and the model has no parameter to move them.

use serde::{Deserialize, Serialize};
use serde_json::{json, Value};

use super::{columns, num, percent_change, statement, Context, Input, ScanOutput};
use crate::model::Variant;
use crate::study::error::{FieldError, SetError, StudyError};
use crate::study::parse::{check, check_list, invalid, number_list};
use crate::study::results::Table;

/// Parameters of the `sensitivity-screening` scan.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct SensitivityParameters {
    /// The inputs screened.
    pub inputs: Vec<Input>,
    /// One-at-a-time increments (% of the baseline value).
    pub increments_percent: Vec<f64>,
    /// Two-at-a-time increments (%), applied to both inputs of every pair in
    /// every combination; empty skips the two-at-a-time screening.
    pub pair_increments_percent: Vec<f64>,
}

impl Default for SensitivityParameters {
    fn default() -> Self {
        SensitivityParameters {
            inputs: Input::ALL.to_vec(),
            increments_percent: vec![-10.0, -5.0, 5.0, 10.0],
            pair_increments_percent: vec![-10.0, 10.0],
        }
    }
}

const MAX_INCREMENT: f64 = 50.0;

impl SensitivityParameters {
    pub(super) fn keys(&self) -> Vec<(String, String)> {
        let names: Vec<_> = Input::ALL.iter().map(|i| i.name()).collect();
        vec![
            (
                "parameters.inputs".into(),
                format!("inputs screened, comma-separated: {}", names.join(", ")),
            ),
            (
                "parameters.increments_percent".into(),
                format!("one-at-a-time increments (%), e.g. -10,-5,5,10; each −{MAX_INCREMENT}–{MAX_INCREMENT}, not 0"),
            ),
            (
                "parameters.pair_increments_percent".into(),
                format!("two-at-a-time increments (%), e.g. -10,10; each −{MAX_INCREMENT}–{MAX_INCREMENT}, not 0; `none` skips"),
            ),
        ]
    }

    pub(super) fn set(&mut self, key: &str, name: &str, value: &str) -> Result<bool, SetError> {
        match name {
            "inputs" => {
                self.inputs = value
                    .trim_matches(|c| c == '[' || c == ']')
                    .split(',')
                    .map(|s| s.trim().trim_matches('"'))
                    .filter(|s| !s.is_empty())
                    .map(|s| {
                        s.parse()
                            .map_err(|e| SetError::field(key, value, FieldError::Name(e)))
                    })
                    .collect::<Result<_, _>>()?
            }
            "increments_percent" => {
                self.increments_percent = increments(key, value)?;
            }
            "pair_increments_percent" => {
                self.pair_increments_percent = if value == "none" {
                    Vec::new()
                } else {
                    increments(key, value)?
                }
            }
            _ => return Ok(false),
        }
        Ok(true)
    }

    pub(super) fn validate(&self) -> Result<(), SetError> {
        let missing = |problem: String| FieldError::Missing {
            field: "parameters.inputs".into(),
            problem,
        };
        if self.inputs.is_empty() {
            return Err(missing("the list is empty".into()).into());
        }
        for (i, a) in self.inputs.iter().enumerate() {
            if self.inputs[..i].contains(a) {
                return Err(missing(format!("`{a}` is listed twice")).into());
            }
        }
        check_list(
            "parameters.increments_percent",
            &self.increments_percent,
            -MAX_INCREMENT,
            MAX_INCREMENT,
        )?;
        for (key, list) in [
            ("parameters.increments_percent", &self.increments_percent),
            (
                "parameters.pair_increments_percent",
                &self.pair_increments_percent,
            ),
        ] {
            for &x in list.iter() {
                check(key, x, -MAX_INCREMENT, MAX_INCREMENT)?;
                if x == 0.0 {
                    return Err(FieldError::Missing {
                        field: key.into(),
                        problem: "0 is the baseline, not an increment".into(),
                    }
                    .into());
                }
            }
        }
        Ok(())
    }
}

fn increments(key: &str, value: &str) -> Result<Vec<f64>, SetError> {
    let list = number_list(key, value, -MAX_INCREMENT, MAX_INCREMENT)?;
    if list.contains(&0.0) {
        return Err(invalid(
            key,
            value,
            format!("0 is the baseline, not an increment (allowed: −{MAX_INCREMENT} ≤ each ≤ {MAX_INCREMENT}, not 0)"),
        ));
    }
    Ok(list)
}

/// `|F̄0|` (both wings, N), bird power (W) and whether the momentum iteration converged.
type Out = (f64, f64, bool);

/// A case: the inputs changed and by how much (%); the baseline is empty.
type Case = Vec<(Input, f64)>;

/// An input's influence: its largest |% change| of `|F̄0|` and of power.
type Influence = (Input, f64, f64);

/// A pair's influence: its largest |% change| of `|F̄0|` and of power.
type PairInfluence = ((Input, Input), f64, f64);

/// Screening (thesis §4.2.10, Fig 22): evaluate the baseline, every input
/// changed alone and every pair changed together; tabulate the % changes,
/// rank the inputs and check the thesis's statements.
pub(super) fn run(ctx: &Context, p: &SensitivityParameters) -> Result<ScanOutput, StudyError> {
    let modelled: Vec<Input> = p
        .inputs
        .iter()
        .copied()
        .filter(Input::is_modelled)
        .collect();
    let (cases, pairs) = cases(&modelled, p);
    let screened = Screened {
        outs: evaluate(ctx, &cases)?,
        cases,
    };
    let (oat_table, influence) = one_at_a_time(ctx, p, &screened);
    let (pair_table, pair_influence) = two_at_a_time(p, &screened, &pairs);
    let summary = summarise(p, &modelled, &screened, &influence, &pair_influence);
    Ok(ScanOutput {
        tables: vec![oat_table, pair_table],
        summary,
    })
}

/// The baseline, every one-at-a-time change and every pair combination,
/// and the pairs of modelled inputs.
fn cases(modelled: &[Input], p: &SensitivityParameters) -> (Vec<Case>, Vec<(Input, Input)>) {
    let mut cases: Vec<Case> = vec![Vec::new()];
    for &input in modelled {
        for &inc in &p.increments_percent {
            cases.push(vec![(input, inc)]);
        }
    }
    let mut pairs = Vec::new();
    for (i, &a) in modelled.iter().enumerate() {
        for &b in &modelled[i + 1..] {
            pairs.push((a, b));
            for &ia in &p.pair_increments_percent {
                for &ib in &p.pair_increments_percent {
                    cases.push(vec![(a, ia), (b, ib)]);
                }
            }
        }
    }
    (cases, pairs)
}

/// The model at the spec's kinematics for the bird of every case, in parallel.
fn evaluate(ctx: &Context, cases: &[Case]) -> Result<Vec<Out>, StudyError> {
    let spec = ctx.spec;
    ctx.map(cases, cases.len(), |case| {
        let mut bird = ctx.bird.clone();
        for &(input, inc) in case {
            bird = input.apply(&bird, inc).expect("modelled input");
        }
        bird.validate().map_err(|source| {
            let what: Vec<String> = case.iter().map(|(i, x)| format!("{i} {x:+}%")).collect();
            StudyError::Model {
                context: format!(
                    "sensitivity: {} puts the bird out of range: ",
                    what.join(", ")
                ),
                source,
            }
        })?;
        let e = ctx.evaluate(
            &bird,
            spec.resolution,
            &spec.kinematics,
            Variant::Full,
            false,
        )?;
        Ok((e.fx_n.hypot(e.fz_n), e.power_w, e.converged))
    })
}

/// Every case with its outcome; the first case is the baseline.
struct Screened {
    cases: Vec<Case>,
    outs: Vec<Out>,
}

impl Screened {
    /// The baseline `|F̄0|` and power.
    fn baseline(&self) -> (f64, f64) {
        (self.outs[0].0, self.outs[0].1)
    }

    /// The outcome of `case`.
    fn lookup(&self, case: &[(Input, f64)]) -> Out {
        self.outs[self
            .cases
            .iter()
            .position(|c| c == case)
            .expect("case evaluated")]
    }
}

/// The one-at-a-time table and each modelled input's influence.
fn one_at_a_time(
    ctx: &Context,
    p: &SensitivityParameters,
    screened: &Screened,
) -> (Table, Vec<Influence>) {
    let (f0, p0) = screened.baseline();
    let mut rows = Vec::new();
    let mut influence: Vec<Influence> = Vec::new();
    for &input in &p.inputs {
        let base = input.value(ctx.bird);
        if !input.is_modelled() {
            rows.push(vec![
                json!(input.name()),
                json!(input.symbol()),
                Value::Null,
                Value::Null,
                Value::Null,
                Value::Null,
                Value::Null,
                Value::Null,
                Value::Null,
                Value::Null,
                json!("not modelled: control points are on the quarter-chord line (the pronation axis, docs/model.md#planform); the model has no chord-fraction parameter"),
            ]);
            continue;
        }
        let (mut fmax, mut pmax) = (0.0f64, 0.0f64);
        for &inc in &p.increments_percent {
            let (f, pw, conv) = screened.lookup(&[(input, inc)]);
            let df = percent_change(f, f0);
            let dp = percent_change(pw, p0);
            fmax = fmax.max(df.map_or(0.0, f64::abs));
            pmax = pmax.max(dp.map_or(0.0, f64::abs));
            rows.push(vec![
                json!(input.name()),
                json!(input.symbol()),
                num(base),
                json!(inc),
                num(base.map(|b| b * (1.0 + inc / 100.0))),
                num(f),
                num(df),
                num(pw),
                num(dp),
                json!(conv),
                Value::Null,
            ]);
        }
        influence.push((input, fmax, pmax));
    }
    let table = Table {
        name: "one-at-a-time".into(),
        description: "Net aerodynamic force |F̄0| (both wings) and bird power for each input changed alone, as % change from the baseline (thesis Fig 22)".into(),
        columns: columns("input symbol baseline_value increment_percent value force_n force_change_percent power_w power_change_percent momentum_converged note"),
        rows,
    };
    (table, influence)
}

/// The two-at-a-time table (beside the sum of the two one-at-a-time
/// changes, when those increments were run) and each pair's influence.
fn two_at_a_time(
    p: &SensitivityParameters,
    screened: &Screened,
    pairs: &[(Input, Input)],
) -> (Table, Vec<PairInfluence>) {
    let (f0, p0) = screened.baseline();
    let mut rows = Vec::new();
    let mut pair_influence: Vec<PairInfluence> = Vec::new();
    for &(a, b) in pairs {
        let (mut fmax, mut pmax) = (0.0f64, 0.0f64);
        for &ia in &p.pair_increments_percent {
            for &ib in &p.pair_increments_percent {
                let (f, pw, conv) = screened.lookup(&[(a, ia), (b, ib)]);
                let df = percent_change(f, f0).unwrap_or(0.0);
                let dp = percent_change(pw, p0).unwrap_or(0.0);
                let single = |i: Input, x: f64| screened.lookup(&[(i, x)]);
                // Sum of the OAT changes, when those increments were run.
                let additive =
                    p.increments_percent.contains(&ia) && p.increments_percent.contains(&ib);
                let (fs, ps) = if additive {
                    let (fa, pa, _) = single(a, ia);
                    let (fb, pb, _) = single(b, ib);
                    (
                        Some(100.0 * (fa + fb - 2.0 * f0) / f0),
                        Some(100.0 * (pa + pb - 2.0 * p0) / p0),
                    )
                } else {
                    (None, None)
                };
                fmax = fmax.max(df.abs());
                pmax = pmax.max(dp.abs());
                rows.push(vec![
                    json!(a.name()),
                    json!(b.name()),
                    json!(ia),
                    json!(ib),
                    num(f),
                    num(df),
                    num(fs),
                    num(pw),
                    num(dp),
                    num(ps),
                    json!(conv),
                ]);
            }
        }
        pair_influence.push(((a, b), fmax, pmax));
    }
    let table = Table {
        name: "two-at-a-time".into(),
        description: "|F̄0| and power with two inputs changed together, % change from the baseline, beside the sum of the two one-at-a-time changes".into(),
        columns: columns("input_a input_b increment_a_percent increment_b_percent force_n force_change_percent force_change_sum_of_oat_percent power_w power_change_percent power_change_sum_of_oat_percent momentum_converged"),
        rows,
    };
    (table, pair_influence)
}

/// Inputs by influence, largest first (stable: ties keep Table 1 order).
fn ranked(influence: &[Influence], key: impl Fn(&Influence) -> f64) -> Vec<(Input, f64)> {
    let mut v: Vec<(Input, f64)> = influence.iter().map(|x| (x.0, key(x))).collect();
    v.sort_by(|a, b| b.1.total_cmp(&a.1));
    v
}

/// The two most influential inputs, in Table 1 order.
fn top2(v: &[(Input, f64)]) -> Vec<Input> {
    let mut t: Vec<Input> = v.iter().take(2).map(|x| x.0).collect();
    t.sort_by_key(|i| Input::ALL.iter().position(|a| a == i));
    t
}

/// The summary: baseline, rankings, the screened pair and the thesis's
/// statements checked.
fn summarise(
    p: &SensitivityParameters,
    modelled: &[Input],
    screened: &Screened,
    influence: &[Influence],
    pair_influence: &[PairInfluence],
) -> Value {
    let (f0, p0) = screened.baseline();
    let by_force = ranked(influence, |x| x.1);
    let by_power = ranked(influence, |x| x.2);
    let ranking_json = |v: &[(Input, f64)]| -> Value {
        v.iter()
            .map(|(i, x)| json!({ "input": i.name(), "symbol": i.symbol(), "max_abs_change_percent": num(*x) }))
            .collect()
    };
    let names = |v: &[Input]| v.iter().map(|i| i.name()).collect::<Vec<_>>();
    let force_free: Vec<&str> = influence
        .iter()
        .filter(|x| x.1 == 0.0)
        .map(|x| x.0.name())
        .collect();
    let mut pair_ranking = pair_influence.to_vec();
    pair_ranking.sort_by(|a, b| (b.1 + b.2).total_cmp(&(a.1 + a.2)));
    json!({
        "baseline": { "force_n": num(f0), "power_w": num(p0) },
        "force": "net aerodynamic force |F̄0| = √(F̄x0² + F̄z0²), both wings",
        "power": "bird power (both wings)",
        "ranking_force": ranking_json(&by_force),
        "ranking_power": ranking_json(&by_power),
        "screened_force": names(&top2(&by_force)),
        "screened_power": names(&top2(&by_power)),
        "thesis_screened": ["wing_length", "cl45"],
        "force_independent_of": force_free,
        "pair_ranking": pair_ranking.iter().take(5).map(|((a, b), f, pw)| json!({
            "pair": [a.name(), b.name()],
            "max_abs_force_change_percent": num(*f),
            "max_abs_power_change_percent": num(*pw),
        })).collect::<Vec<_>>(),
        "not_modelled": p.inputs.iter().filter(|i| !i.is_modelled()).map(|i| i.name()).collect::<Vec<_>>(),
        "momentum_unconverged": screened.outs.iter().filter(|o| !o.2).count(),
        "statements": statements(modelled, influence, pair_influence, &by_force, &by_power),
        "note": "inputs are changed alone, nothing coupled is held (S* fixed when l* changes); influence is the largest |% change| over the increments",
    })
}

/// The statements of §4.2.10 checked against the screening.
fn statements(
    modelled: &[Input],
    influence: &[Influence],
    pair_influence: &[PairInfluence],
    by_force: &[(Input, f64)],
    by_power: &[(Input, f64)],
) -> Vec<Value> {
    let thesis_pair = vec![Input::WingLength, Input::Cl45];
    let all_screened = modelled.contains(&Input::WingLength) && modelled.contains(&Input::Cl45);
    let mut statements = vec![statement(
        "§4.2.10: wing length and maximum lift coefficient have the greatest influence on both the aerodynamic force and the power (the screened sensitivity parameters)",
        format!(
            "two largest |Δ|F̄0|| : {}; two largest |ΔP|: {}",
            fmt_top(by_force),
            fmt_top(by_power)
        ),
        all_screened.then(|| top2(by_force) == thesis_pair && top2(by_power) == thesis_pair),
    )];
    if let Some(&(_, f, pw)) = influence.iter().find(|x| x.0 == Input::RadiusOfGyration) {
        statements.push(statement(
            "§4.2.10: the radius of gyration only influences the mechanical power, not the aerodynamic force",
            format!("R_g*: largest |Δ|F̄0|| = {f} %, largest |ΔP| = {pw:.3} %"),
            Some(f == 0.0 && pw > 0.0),
        ));
    }
    let top_pair_force = pair_influence
        .iter()
        .max_by(|a, b| a.1.total_cmp(&b.1))
        .map(|x| x.0);
    let top_pair_power = pair_influence
        .iter()
        .max_by(|a, b| a.2.total_cmp(&b.2))
        .map(|x| x.0);
    if let (Some(tf), Some(tp)) = (top_pair_force, top_pair_power) {
        let target = (Input::WingLength, Input::Cl45);
        let lc = pair_influence.iter().find(|x| x.0 == target);
        statements.push(statement(
            "§4.2.10: two-at-a-time, combined changes in wing length and maximum lift coefficient have the greatest influence on force and power",
            format!(
                "largest pair change in |F̄0|: {} + {}; in P: {} + {}{}",
                tf.0,
                tf.1,
                tp.0,
                tp.1,
                lc.map_or(String::new(), |x| format!(
                    "; wing_length + cl45: |Δ|F̄0|| ≤ {:.2} %, |ΔP| ≤ {:.2} %",
                    x.1, x.2
                ))
            ),
            all_screened.then(|| tf == target && tp == target),
        ));
    }
    statements
}

fn fmt_top(v: &[(Input, f64)]) -> String {
    v.iter()
        .take(2)
        .map(|(i, x)| format!("{} ({x:.2} %)", i.name()))
        .collect::<Vec<_>>()
        .join(", ")
}
