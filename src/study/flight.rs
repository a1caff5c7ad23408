//! The flight optimisation problem of thesis §4.3: choose the wingbeat (and
//! optionally the speed and downstroke ratio) that satisfies the bird balance
//! (eqs 5–6) at least cost.
//!
//! ```text
//! minimise   cost(x)                       (mean power, P/V or P/V_z)
//! subject to F̄x0(x) − (D0 + m a − m g sin β) = 0
//!            F̄z0(x) − m g cos β            = 0
//!            lb ≤ x ≤ ub                   (thesis Table 2, or the study's bounds)
//! ```
//!
//! The SQP works on every free variable scaled to [0, 1]; the constraints are
//! divided by the weight `m g`, so the feasibility tolerance 1e-5 is the
//! thesis's 1e-5 × m g (Table 3). The objective is divided by a fixed
//! reference (`m g · 1 m/s` for power) so that it is of order ten.

use serde::{Deserialize, Serialize};

use super::error::FieldError;
use super::method::Derivatives;
use super::parse::closed_range;
use crate::model::momentum::MomentumStart;
use crate::model::named::parse_by_name;
use crate::model::{
    EvalOptions, Evaluation, FlightCondition, Kinematics, Variable, Variant, WingModel,
};
use crate::optimise::{EvalFailure, Evaluation as SqpEvaluation, Gradients, Problem, WarmStart};

/// Momentum-iteration tolerance used inside the optimiser (m/s): tight enough
/// that the iteration adds no noise to finite-difference gradients.
pub const OPTIMISER_MOMENTUM_TOLERANCE_MS: f64 = 1e-12;

/// Whether a variable is optimised (within bounds) or held fixed.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(rename_all = "snake_case")]
pub enum Setting {
    /// Optimised within `[lower, upper]`.
    Free {
        /// Lower bound.
        lower: f64,
        /// Upper bound.
        upper: f64,
    },
    /// Held at this value.
    Fixed(f64),
}

/// The setting of every variable of one optimisation.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
pub struct VariableSet {
    settings: [Setting; 7],
}

impl Default for VariableSet {
    /// Thesis Table 3: speed and the five wing variables free in the Table 2
    /// bounds, `T_d = 0.5` fixed.
    fn default() -> Self {
        let mut settings = Variable::ALL.map(|v| {
            let (lower, upper) = v.default_bounds();
            Setting::Free { lower, upper }
        });
        settings[Variable::DownstrokeRatio.index()] = Setting::Fixed(0.5);
        VariableSet { settings }
    }
}

impl VariableSet {
    /// The setting of `v`.
    pub fn get(&self, v: Variable) -> Setting {
        self.settings[v.index()]
    }

    /// Change the setting of `v`.
    pub fn set(&mut self, v: Variable, setting: Setting) {
        self.settings[v.index()] = setting;
    }

    /// Free `v` within new bounds.
    pub fn free(&mut self, v: Variable, lower: f64, upper: f64) {
        self.set(v, Setting::Free { lower, upper });
    }

    /// Fix `v` at `value`.
    pub fn fix(&mut self, v: Variable, value: f64) {
        self.set(v, Setting::Fixed(value));
    }

    /// The free variables, in [`Variable::ALL`] order.
    pub fn free_variables(&self) -> Vec<Variable> {
        Variable::ALL
            .iter()
            .copied()
            .filter(|v| matches!(self.get(*v), Setting::Free { .. }))
            .collect()
    }

    /// Check every bound and fixed value lies in the model's range and every
    /// lower bound is below its upper bound.
    pub fn validate(&self) -> Result<(), FieldError> {
        for v in Variable::ALL {
            let (lo, hi) = v.model_range();
            let inside = |x: f64| x.is_finite() && x >= lo && x <= hi;
            match self.get(v) {
                Setting::Fixed(x) if !inside(x) => {
                    return Err(FieldError::OutOfRange {
                        field: format!("fixed.{}", v.key()),
                        value: x.to_string(),
                        allowed: closed_range(v.key(), lo, hi),
                    })
                }
                Setting::Free { lower, upper }
                    if !(inside(lower) && inside(upper) && lower < upper) =>
                {
                    return Err(FieldError::NotARange {
                        field: format!("bounds.{}", v.key()),
                        value: format!("{lower}:{upper}"),
                        allowed: format!("{lo} ≤ lower < upper ≤ {hi}"),
                    })
                }
                _ => {}
            }
        }
        Ok(())
    }

    /// Physical values of all seven variables from the scaled free values.
    pub fn physical(&self, scaled: &[f64]) -> [f64; 7] {
        let mut it = scaled.iter();
        Variable::ALL.map(|v| match self.get(v) {
            Setting::Fixed(x) => x,
            Setting::Free { lower, upper } => {
                let s = *it.next().expect("one scaled value per free variable");
                lower + s * (upper - lower)
            }
        })
    }

    /// Scaled values of the free variables for the physical `values`.
    pub fn scaled(&self, values: &[f64; 7]) -> Vec<f64> {
        Variable::ALL
            .iter()
            .filter_map(|v| match self.get(*v) {
                Setting::Free { lower, upper } => {
                    Some(((values[v.index()] - lower) / (upper - lower)).clamp(0.0, 1.0))
                }
                Setting::Fixed(_) => None,
            })
            .collect()
    }
}

/// What the optimiser minimises (thesis §4.3.1, §5.3, §5.5).
#[derive(
    Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default, schemars::JsonSchema,
)]
#[serde(rename_all = "kebab-case")]
pub enum Cost {
    /// Mean mechanical power of the bird `P` (W).
    #[default]
    Power,
    /// Cost of transport `P / V` (J/m).
    CostOfTransport,
    /// Cost of vertical transport `P / V_z`, `V_z = −V sin β` (J/m climbed).
    CostOfVerticalTransport,
}

impl Cost {
    /// Every cost, for help texts.
    pub const ALL: [Cost; 3] = [
        Cost::Power,
        Cost::CostOfTransport,
        Cost::CostOfVerticalTransport,
    ];

    /// Preset / `--set` name.
    pub fn name(&self) -> &'static str {
        match self {
            Cost::Power => "power",
            Cost::CostOfTransport => "cost-of-transport",
            Cost::CostOfVerticalTransport => "cost-of-vertical-transport",
        }
    }

    /// The cost of an evaluation at speed `speed_ms` and descent angle `descent_deg`.
    pub fn value(&self, power_w: f64, speed_ms: f64, descent_deg: f64) -> f64 {
        match self {
            Cost::Power => power_w,
            Cost::CostOfTransport => power_w / speed_ms,
            Cost::CostOfVerticalTransport => power_w / (-speed_ms * descent_deg.to_radians().sin()),
        }
    }
}

parse_by_name!(Cost, "cost", name);

/// One flight optimisation: a model, the variables, the condition and the cost.
#[derive(Clone)]
pub struct FlightProblem<'a> {
    model: &'a WingModel,
    variables: &'a VariableSet,
    acceleration_ms2: f64,
    descent_deg: f64,
    cost: Cost,
    variant: Variant,
    free: Vec<Variable>,
    weight_n: f64,
    derivatives: Derivatives,
    fd_warm_start: bool,
}

/// The physical point and model evaluation behind a scaled point.
#[derive(Debug, Clone)]
pub struct FlightPoint {
    /// All seven variables in [`Variable::ALL`] order.
    pub values: [f64; 7],
    /// The model's evaluation there.
    pub evaluation: Evaluation,
    /// The cost there.
    pub cost: f64,
}

impl<'a> FlightProblem<'a> {
    /// Build the problem; `variables` must have passed [`VariableSet::validate`].
    pub fn new(
        model: &'a WingModel,
        variables: &'a VariableSet,
        acceleration_ms2: f64,
        descent_deg: f64,
        cost: Cost,
        variant: Variant,
    ) -> FlightProblem<'a> {
        FlightProblem {
            model,
            variables,
            acceleration_ms2,
            descent_deg,
            cost,
            variant,
            free: variables.free_variables(),
            weight_n: model.bird().weight_n(),
            derivatives: Derivatives::FiniteDifference,
            fd_warm_start: false,
        }
    }

    /// This problem with the perturbed points of its finite-difference
    /// gradients started from where the base point's momentum iteration
    /// ended (`true`, opt-in: [`Problem::evaluate_near`],
    /// docs/performance-evidence.md, "Finite-difference neighbours") or from
    /// the balance guess like every other
    /// evaluation (`false`, the default).
    pub fn with_fd_warm_start(mut self, warm: bool) -> Self {
        self.fd_warm_start = warm;
        self
    }

    /// This problem with its gradients by `derivatives` (by default finite
    /// differences, taken by the SQP).
    pub fn with_derivatives(mut self, derivatives: Derivatives) -> Self {
        self.derivatives = derivatives;
        self
    }

    /// How this problem's gradients are taken.
    pub fn derivatives(&self) -> Derivatives {
        self.derivatives
    }

    /// The variable settings.
    pub fn variables(&self) -> &VariableSet {
        self.variables
    }

    /// The free variables, in the order of the scaled vector.
    pub fn free_variables(&self) -> &[Variable] {
        &self.free
    }

    /// Objective scale `m g`: the scaled power is a power-to-weight ratio in
    /// m/s, the scaled transport costs are dimensionless.
    fn objective_scale(&self) -> f64 {
        self.weight_n
    }

    /// The model's inputs at the physical `values`.
    fn inputs(&self, values: &[f64; 7]) -> (Kinematics, FlightCondition) {
        let kinematics = Kinematics {
            frequency_hz: values[Variable::FrequencyHz.index()],
            elevation_deg: values[Variable::ElevationDeg.index()],
            pronation_deg: values[Variable::PronationDeg.index()],
            stroke_plane_deg: values[Variable::StrokePlaneDeg.index()],
            extension: values[Variable::Extension.index()],
            downstroke_ratio: values[Variable::DownstrokeRatio.index()],
        };
        let condition = FlightCondition {
            speed_ms: values[Variable::SpeedMs.index()],
            acceleration_ms2: self.acceleration_ms2,
            descent_deg: self.descent_deg,
        };
        (kinematics, condition)
    }

    fn options(&self, histories: bool) -> EvalOptions {
        EvalOptions {
            variant: self.variant,
            histories,
            momentum_tolerance_ms: OPTIMISER_MOMENTUM_TOLERANCE_MS,
        }
    }

    /// Evaluate the model at a scaled point.
    pub fn point(&self, scaled: &[f64], histories: bool) -> Result<FlightPoint, EvalFailure> {
        self.point_from(scaled, histories, None)
            .map(|(point, _)| point)
    }

    /// [`point`](Self::point) with the momentum iteration started from
    /// `start` ([`WingModel::evaluate_from`]), and where it ended.
    fn point_from(
        &self,
        scaled: &[f64],
        histories: bool,
        start: Option<&MomentumStart>,
    ) -> Result<(FlightPoint, MomentumStart), EvalFailure> {
        let values = self.variables.physical(scaled);
        let (kinematics, condition) = self.inputs(&values);
        let (evaluation, end) = self
            .model
            .evaluate_from(&kinematics, &condition, &self.options(histories), start)
            .map_err(|e| EvalFailure::new(e.to_string()))?;
        self.check(&evaluation, condition.speed_ms)?;
        let cost = self
            .cost
            .value(evaluation.power_w, condition.speed_ms, self.descent_deg);
        let point = FlightPoint {
            values,
            evaluation,
            cost,
        };
        Ok((point, end))
    }

    /// The scaled problem's evaluation at `scaled`, the momentum iteration
    /// started from `start`; it carries where the iteration ended when
    /// finite-difference neighbours are to start from there.
    fn scaled_evaluation(
        &self,
        scaled: &[f64],
        start: Option<&MomentumStart>,
    ) -> Result<SqpEvaluation, EvalFailure> {
        let (p, end) = self.point_from(scaled, false, start)?;
        Ok(SqpEvaluation {
            objective: p.cost / self.objective_scale(),
            constraints: vec![
                p.evaluation.fx_residual_n() / self.weight_n,
                p.evaluation.fz_residual_n() / self.weight_n,
            ],
            warm_start: self.fd_warm_start.then(|| warm_start(&end)),
        })
    }

    /// The evaluation converged and its cost is finite.
    fn check(&self, evaluation: &Evaluation, speed_ms: f64) -> Result<(), EvalFailure> {
        if !evaluation.converged {
            return Err(EvalFailure::new(format!(
                "momentum iteration did not converge (|Δv| = {:e} m/s)",
                evaluation.momentum_residual_ms
            )));
        }
        let cost = self
            .cost
            .value(evaluation.power_w, speed_ms, self.descent_deg);
        if !cost.is_finite() {
            return Err(EvalFailure::new(format!(
                "{} is not finite at V = {} m/s",
                self.cost.name(),
                speed_ms
            )));
        }
        Ok(())
    }

    /// Exact gradients of the scaled problem at `scaled`: the model's
    /// gradient per physical unit ([`Gradient`]) times each free variable's
    /// range `ub − lb`, with the cost's chain rule (`d(P/V) = dP/V − P dV/V²`,
    /// and `P/V_z` likewise since `V_z ∝ V` at a fixed descent angle),
    /// divided by `m g` like the problem.
    fn exact_gradients(&self, scaled: &[f64]) -> Option<Gradients> {
        let values = self.variables.physical(scaled);
        let (kinematics, condition) = self.inputs(&values);
        let (evaluation, gradient) = self
            .model
            .evaluate_with_gradient(&kinematics, &condition, &self.options(false))
            .ok()?;
        self.check(&evaluation, condition.speed_ms).ok()?;
        let speed = condition.speed_ms;
        let cost = self.cost.value(evaluation.power_w, speed, self.descent_deg);
        let per_unit = |row: &[f64; 7], v: Variable| row[gradient_index(v)];
        // C = P / (V s) with s = 1 (P/V) or s = −sin β (P/V_z):
        // dC = dP / (V s) − C dV / V
        let cost_per_unit = |v: Variable| {
            let dp = per_unit(&gradient.power_w, v);
            let dv = if v == Variable::SpeedMs { 1.0 } else { 0.0 };
            match self.cost {
                Cost::Power => dp,
                Cost::CostOfTransport | Cost::CostOfVerticalTransport => {
                    let per_power = self.cost.value(1.0, speed, self.descent_deg);
                    dp * per_power - cost * dv / speed
                }
            }
        };
        let scale = |v: Variable| match self.variables.get(v) {
            Setting::Free { lower, upper } => (upper - lower) / self.weight_n,
            Setting::Fixed(_) => 0.0,
        };
        let column = |f: &dyn Fn(Variable) -> f64| -> Vec<f64> {
            self.free.iter().map(|&v| f(v) * scale(v)).collect()
        };
        Some(Gradients {
            objective: column(&cost_per_unit),
            jacobian: vec![
                column(&|v| per_unit(&gradient.fx_residual_n, v)),
                column(&|v| per_unit(&gradient.fz_residual_n, v)),
            ],
        })
    }
}

/// The optimiser's opaque form of where a momentum iteration ended:
/// `[v_x1, v_z1, J_00, J_01, J_10, J_11]`.
fn warm_start(end: &MomentumStart) -> WarmStart {
    let [v, j] = [&end.v[..], &end.jacobian[..]];
    WarmStart([v, j].concat())
}

/// [`warm_start`] read back (`None` if it is not one).
fn momentum_start(near: &WarmStart) -> Option<MomentumStart> {
    match near.0[..] {
        [v0, v1, j0, j1, j2, j3] => Some(MomentumStart {
            v: [v0, v1],
            jacobian: [j0, j1, j2, j3],
        }),
        _ => None,
    }
}

/// Position of `v` in a [`Gradient`] row: `f, Φ, Θ, γ, E, T_d, V`.
fn gradient_index(v: Variable) -> usize {
    match v {
        Variable::SpeedMs => 6,
        other => other.index() - 1,
    }
}

impl Problem for FlightProblem<'_> {
    fn dimension(&self) -> usize {
        self.free.len()
    }

    fn equality_count(&self) -> usize {
        2
    }

    fn bounds(&self) -> (Vec<f64>, Vec<f64>) {
        (vec![0.0; self.free.len()], vec![1.0; self.free.len()])
    }

    fn evaluate(&self, x: &[f64]) -> Result<SqpEvaluation, EvalFailure> {
        self.scaled_evaluation(x, None)
    }

    /// The perturbed points of a finite-difference stencil: the momentum
    /// iteration from where the base point's ended ([`solve_near`]: two or
    /// three blade-element passes instead of six to nine, the same fixed
    /// point to [`OPTIMISER_MOMENTUM_TOLERANCE_MS`]).
    ///
    /// [`solve_near`]: crate::model::momentum::solve_near
    fn evaluate_near(&self, x: &[f64], near: &WarmStart) -> Result<SqpEvaluation, EvalFailure> {
        self.scaled_evaluation(x, momentum_start(near).as_ref())
    }

    /// Exact gradients with [`Derivatives::Exact`]; otherwise `None`, and the
    /// SQP takes finite differences.
    fn gradients(&self, x: &[f64]) -> Option<Gradients> {
        match self.derivatives {
            Derivatives::Exact => self.exact_gradients(x),
            Derivatives::FiniteDifference => None,
        }
    }
}
