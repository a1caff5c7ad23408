//! Exact derivatives of an evaluation with respect to the kinematic
//! variables and the speed: [`WingModel::evaluate_with_gradient`].
//!
//! Forward mode with dual numbers (`model/dual.rs`) of nine tangents: the seven variables
//! `x = (f, Φ, Θ, γ, E, T_d, V)` and the induced velocity `v = (v_x1, v_z1)`.
//!
//! 1. The beat (eqs 69–71 with the `T_d` transform, the rotations of eqs
//!    11–13 and 45, the paths and their central differences, eqs 37–45) is
//!    sampled again in dual numbers, per time point (`Pose`); the group
//!    velocities `u4 = V(t) + M(t) v + λ P(t)` then carry their derivatives.
//! 2. One blade-element pass at the converged `v` sums every element's local
//!    Jacobian (`model/element_loads.rs`) weighted by `λ⁰, λ¹, λ²`; the
//!    derivatives of the group sums `ΣF_4`, `ΣλF_4` follow per time point,
//!    `d(ΣF) = E⁰ dV + E¹ dP` (neighbouring time points for added mass), plus
//!    the loads' own dependence on the element area `e Δr` and on `1/2Δt`.
//! 3. Mean force (eq 49), torque (eq 48), power (eqs 22–26) and the balance
//!    (eqs 5–6) in dual numbers.
//! 4. The momentum fixed point: the converged `v*` solves
//!    `H(v, x) = 2ρ A_d |V1 + v| v − 2F̄1(v, x) = 0` (eqs 56, 60), so by the
//!    implicit-function theorem `dv*/dx = −(∂H/∂v)⁻¹ ∂H/∂x` — the derivative
//!    of the fixed point itself, not of the iteration's passes — and every
//!    output `y(v*, x)` has `dy/dx = ∂y/∂x + ∂y/∂v dv*/dx`.
//!
//! # Kinks
//!
//! The power has `|·|` in it (eqs 22–25): `|φ̇ (I φ̈ − T_a)|` and
//! `|(m_w ÿ2 − F_y2) ẏ2|`. Where a factor crosses zero between time points
//! the derivative is the ordinary one. Where a factor *is* zero at a time
//! point (`φ̇ = 0` at the turning points of a symmetric beat, to rounding;
//! the disk area `A_d = 2 max(Φ, 1°) l*²` at `Φ = 1°`) the derivative of
//! `|·|` or `max` there is the mean of its one-sided derivatives, which is
//! what central differences converge to. On the boundary of a variable's
//! range, where the factor vanishes identically (`Φ = 0`: `φ̇ ≡ 0`; `E = 1`:
//! `ẏ2 ≡ 0`), there is only one side: the derivative is the one-sided one
//! from inside the range (what a one-sided difference sees). At `f = 0` the
//! model holds the wing at `τ = 0` (a different branch from any `f > 0`, so
//! the value jumps there): the gradient is the held wing's, `∂/∂f = 0`.
//!
//! Inside the ranges the power is only piecewise smooth: wherever a factor
//! of a `|·|` passes through zero at a time point as the variables change,
//! it has a kink, and the gradient is the ordinary derivative on the side
//! the point is on (a one-sided derivative of the whole). For example in
//! `T_d`, the elevation's central difference `φ̇` (eq 39) at time point `m`
//! vanishes where the bottom of the stroke lies midway between time points
//! `m − 1` and `m + 1`, at `T_d = (m − 1)/(N_t − 2)`; central differences
//! whose stencil straddles such a kink mix the two sides
//! (`tests/gradient.rs`). Minima of the power often lie on kinks, which is
//! why the optimiser's refinement takes central differences (`study::run`).
//!
//! A zero factor "to rounding" is one below `4ε` times the magnitudes its
//! central difference subtracts (for the muscle torque and force, plus `4ε`
//! of the aerodynamic term): in the inertia-only variant `I φ̈` and `m_w ÿ2`
//! vanish at the turning points of a symmetric beat too.
//!
//! This file holds the outline and what the steps share; the steps are
//! `model/gradient/poses.rs` (step 1), `model/gradient/sums.rs` (step 2),
//! `model/gradient/assemble.rs` (steps 3–4) and `model/gradient/power.rs`
//! (the power of step 3, with the kinks).

use super::dual::Dual;
use super::error::RangeError;
use super::evaluate::{EvalOptions, WingModel};
use super::kinematics::{FlightCondition, Kinematics};
use super::result::Evaluation;
use super::workspace::{with_thread_workspace, Workspace};

mod assemble;
mod poses;
mod power;
mod sums;

/// Tangents: the seven variables, then `v_x1`, `v_z1`.
const N: usize = 9;
type D = Dual<N>;

// Indices in a gradient row (the order of [`Gradient`]).
const ELEVATION: usize = 1;
/// A difference below this times the magnitudes it subtracts is zero to
/// rounding (module doc).
const ROUNDING: f64 = 4.0 * f64::EPSILON;
const EXTENSION: usize = 4;

/// Derivatives of an evaluation with respect to, in this order,
/// `f` (Hz), `Φ`, `Θ`, `γ` (degrees), `E`, `T_d` and `V` (m/s): the fields of
/// [`Kinematics`] in declaration order, then [`FlightCondition::speed_ms`];
/// per unit of each.
#[derive(Debug, Clone, PartialEq)]
pub struct Gradient {
    /// Of the bird's mean power [`Evaluation::power_w`] (W per unit).
    pub power_w: [f64; 7],
    /// Of the axial balance residual [`Evaluation::fx_residual_n`] (N per unit).
    pub fx_residual_n: [f64; 7],
    /// Of the normal balance residual [`Evaluation::fz_residual_n`] (N per unit).
    pub fz_residual_n: [f64; 7],
}

/// Per time point, in dual numbers: what steps 2–3 need of the beat.
struct Pose {
    /// Extension `e`, `cos σ`, `sin σ`, `cos θ`, elevation `φ`.
    e: D,
    cos_sigma: D,
    sin_sigma: D,
    cos_theta: D,
    phi: D,
    /// Stroke-plane → blade axes, arm and hand (`R_θ R_φ`, `R_σ R_θ R_φ`).
    to_blade: [[[D; 3]; 3]; 2],
    /// Elevation → blade axes (`R_θ`, `R_σ R_θ`).
    elevation_to_blade: [[[D; 3]; 3]; 2],
    /// Group velocity at zero lever without `v_i`, and per unit lever.
    offset: [[D; 3]; 2],
    per_lever: [[D; 3]; 2],
}

impl WingModel {
    /// [`evaluate`](Self::evaluate) and the exact gradient of power and of
    /// the two balance residuals (module doc). Always computed with
    /// [`Kernel::Fast`](super::Kernel::Fast)'s loads; `options.histories` is
    /// ignored.
    pub fn evaluate_with_gradient(
        &self,
        kinematics: &Kinematics,
        condition: &FlightCondition,
        options: &EvalOptions,
    ) -> Result<(Evaluation, Gradient), RangeError> {
        with_thread_workspace(|ws| self.gradient_with(kinematics, condition, options, ws))
    }

    fn gradient_with(
        &self,
        kin: &Kinematics,
        cond: &FlightCondition,
        options: &EvalOptions,
        ws: &mut Workspace,
    ) -> Result<(Evaluation, Gradient), RangeError> {
        let options = EvalOptions {
            histories: false,
            ..*options
        };
        let eval = self.evaluate_with(kin, cond, &options, ws)?;
        let variant = options.variant;
        let v = eval.induced_velocity_ms;
        if variant.has_aerodynamics() {
            self.derivative_pass(ws, v, variant);
        }
        let poses = self.poses(kin, cond);
        let sums = self.dual_sums(ws, &poses, v, kin.frequency_hz, variant);
        Ok((eval, self.assemble(kin, cond, &poses, &sums, v, &options)))
    }
}

/// `[f(0), f(1), f(2)]`: built in place (`std::array::from_fn` copies each
/// dual number through a guard, which cost a sixth of a gradient in memmove).
fn three<T>(mut f: impl FnMut(usize) -> T) -> [T; 3] {
    [f(0), f(1), f(2)]
}
