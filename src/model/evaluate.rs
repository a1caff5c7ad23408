//! The inverse dynamic wing model: one wingbeat in, mean loads and power out
//! (thesis §4.2.3–4.2.8; conventions of docs/model.md).
//!
//! Per evaluation:
//! 1. sample the joint trajectories (eqs 69–71 with the `T_d` phase transform);
//! 2. place the control points on the retracting wing (eq 37) and rotate them to
//!    freestream axes, `p0 = R_γᵀ R_φᵀ R_θᵀ p3` (eq 38);
//! 3. element velocities by periodic central differences (eq 39) plus the
//!    freestream, `u0 = V∞ x̂0 + ṗ0` (eq 42), and in blade axes
//!    `u4 = R_σ R_θ R_φ (R_γ u0 + v_i)` (eqs 43–44);
//! 4. blade-element loads with added mass (eqs 27–35), summed to the mean force
//!    in stroke-plane axes, and the momentum-theory induced velocity (eqs 56, 60),
//!    iterated to `|Δv_i| < 1e-9 m/s`;
//! 5. aerodynamic torque (eq 48), inertial and retraction power (eqs 22–26).
//!
//! Everything that does not depend on `v_i` is computed once per evaluation
//! (`model/beat.rs`: steps 1–3, with the element velocities as two
//! per-group fields linear in the lever); a blade-element pass then costs
//! about 60 flops per element and time point with the default kernel
//! (`model/element_loads.rs`, [`Kernel::Fast`]), or one square root, two
//! divisions and about ninety flops with the previous one ([`kernel`],
//! [`Kernel::Reference`]). Scratch memory lives in a [`Workspace`]. The
//! exact gradient is `model/gradient.rs`.
//!
//! This file holds the model and the evaluation's outline; its parts are
//! the momentum iteration of step 4 (`model/evaluate/iteration.rs`), the
//! reference blade-element pass and what every pass shares
//! (`model/evaluate/blade_pass.rs`), and the loads of the converged state
//! (`model/evaluate/loads.rs`).

use nalgebra::Matrix3;

use super::beat::{self, Mat};
use super::bird::Bird;
use super::dynamics::HistoryContext;
use super::error::RangeError;
use super::fast_pass::Kernel;
use super::kernel;
use super::kinematics::{FlightCondition, Kinematics};
use super::momentum::{disk_area_m2, MomentumMethod, MomentumStart};
use super::planform::Elements;
use super::result::Evaluation;
use super::section::SectionModel;
use super::variant::{Resolution, Variant};
use super::workspace::{with_thread_workspace, Workspace};

mod blade_pass;
mod iteration;
mod loads;

pub(super) use blade_pass::PassBody;
#[cfg(test)] // fast_pass's tests run both kernels' passes
pub(super) use blade_pass::ReferencePass;
use iteration::{trivially_converged, MomentumProblem};
pub(super) use loads::ElementRecord;

/// Tolerance of the blade-element ↔ momentum iteration, `|Δv_i|` (m/s).
pub const MOMENTUM_TOLERANCE_MS: f64 = 1e-9;
/// Most blade-element passes the momentum iteration may use.
pub const MAX_MOMENTUM_PASSES: usize = 60;

/// Options of one evaluation.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct EvalOptions {
    /// Which physics to include.
    pub variant: Variant,
    /// Also return time histories (slightly slower).
    pub histories: bool,
    /// Tolerance of the momentum iteration `|Δv_i|` (m/s); default
    /// [`MOMENTUM_TOLERANCE_MS`]. The optimiser asks for 1e-12 so that its
    /// finite-difference gradients see no iteration noise.
    pub momentum_tolerance_ms: f64,
}

impl Default for EvalOptions {
    fn default() -> Self {
        EvalOptions {
            variant: Variant::Full,
            histories: false,
            momentum_tolerance_ms: MOMENTUM_TOLERANCE_MS,
        }
    }
}

/// A bird's wing laid out at a given resolution, ready to evaluate wingbeats.
///
/// Construction validates the bird and the resolution; evaluation is pure and
/// thread-safe (`&self`), so one model serves every start of an optimisation.
#[derive(Debug, Clone)]
pub struct WingModel {
    pub(super) bird: Bird,
    pub(super) elements: Elements,
    pub(super) resolution: Resolution,
    pub(super) section: SectionModel,
    pub(super) kernel: Kernel,
    pub(super) momentum: MomentumMethod,
}

pub(super) fn to_array(m: &Matrix3<f64>) -> Mat {
    [
        [m[(0, 0)], m[(0, 1)], m[(0, 2)]],
        [m[(1, 0)], m[(1, 1)], m[(1, 2)]],
        [m[(2, 0)], m[(2, 1)], m[(2, 2)]],
    ]
}

impl WingModel {
    /// Lay out `bird`'s wing at `resolution`.
    pub fn new(bird: &Bird, resolution: Resolution) -> Result<WingModel, RangeError> {
        resolution.validate()?;
        bird.validate()?;
        Ok(WingModel {
            bird: bird.clone(),
            elements: Elements::new(bird, resolution.elements),
            resolution,
            section: SectionModel::new(&bird.section),
            kernel: Kernel::default(),
            momentum: MomentumMethod::default(),
        })
    }

    /// This model with blade-element kernel `kernel` (the default is
    /// [`Kernel::Fast`]; [`Kernel::Reference`] is the previous kernel, kept
    /// for side-by-side measurements).
    pub fn with_kernel(mut self, kernel: Kernel) -> WingModel {
        self.kernel = kernel;
        self
    }

    /// The kernel this model evaluates with.
    pub fn kernel(&self) -> Kernel {
        self.kernel
    }

    /// This model with the momentum iteration `momentum` (the default is
    /// [`MomentumMethod::Broyden`]; [`MomentumMethod::Newton`] starts from
    /// the exact `∂F̄1/∂v` of the first pass, fewer passes but not yet
    /// cheaper, docs/performance-evidence.md, "The momentum iteration").
    /// Both converge to the same fixed point
    /// within the tolerance. With [`Kernel::Reference`] the iteration is
    /// always Broyden's from `−I` (only the fast kernel computes `∂F̄1/∂v`).
    pub fn with_momentum(mut self, momentum: MomentumMethod) -> WingModel {
        self.momentum = momentum;
        self
    }

    /// The momentum iteration this model evaluates with.
    pub fn momentum(&self) -> MomentumMethod {
        self.momentum
    }

    /// The bird this model was built for.
    pub fn bird(&self) -> &Bird {
        &self.bird
    }

    /// The resolution of this model.
    pub fn resolution(&self) -> Resolution {
        self.resolution
    }

    /// The blade elements.
    pub fn elements(&self) -> &Elements {
        &self.elements
    }

    /// Evaluate one wingbeat. Errors only for inputs outside the model's range;
    /// a momentum iteration that does not converge is reported in the result
    /// (`converged == false`), never hidden.
    ///
    /// Uses a scratch [`Workspace`] kept per thread; see
    /// [`evaluate_with`](Self::evaluate_with) to pass one explicitly.
    pub fn evaluate(
        &self,
        kinematics: &Kinematics,
        condition: &FlightCondition,
        options: &EvalOptions,
    ) -> Result<Evaluation, RangeError> {
        self.evaluate_from(kinematics, condition, options, None)
            .map(|(evaluation, _)| evaluation)
    }

    /// [`evaluate`](Self::evaluate) with the momentum iteration started
    /// from `start`, where the iteration of a nearby evaluation ended
    /// ([`solve_near`](super::momentum::solve_near); `None`: from the
    /// balance guess, as `evaluate`), and where this one's ended, to start
    /// the next from. The optimiser's finite-difference gradients start each
    /// perturbed point from its base point's end: two or three passes
    /// instead of six to nine, the same fixed point within the tolerance.
    pub fn evaluate_from(
        &self,
        kinematics: &Kinematics,
        condition: &FlightCondition,
        options: &EvalOptions,
        start: Option<&MomentumStart>,
    ) -> Result<(Evaluation, MomentumStart), RangeError> {
        with_thread_workspace(|ws| {
            self.evaluate_from_with(kinematics, condition, options, start, ws)
        })
    }

    /// [`evaluate`](Self::evaluate) with the caller's scratch memory. The
    /// result does not depend on what `workspace` held before.
    pub fn evaluate_with(
        &self,
        kinematics: &Kinematics,
        condition: &FlightCondition,
        options: &EvalOptions,
        workspace: &mut Workspace,
    ) -> Result<Evaluation, RangeError> {
        self.evaluate_from_with(kinematics, condition, options, None, workspace)
            .map(|(evaluation, _)| evaluation)
    }

    /// [`evaluate_from`](Self::evaluate_from) with the caller's scratch
    /// memory, which the result does not depend on.
    pub fn evaluate_from_with(
        &self,
        kinematics: &Kinematics,
        condition: &FlightCondition,
        options: &EvalOptions,
        start: Option<&MomentumStart>,
        workspace: &mut Workspace,
    ) -> Result<(Evaluation, MomentumStart), RangeError> {
        kinematics.validate()?;
        condition.validate()?;
        let ws = workspace;
        let variant = options.variant;
        let bird = &self.bird;
        let n_t = self.resolution.timesteps;
        ws.beat.sample(
            kinematics,
            n_t,
            bird.max_circumduction_deg.to_radians(),
            self.elements.width_m,
        );
        beat::velocity_fields(
            &ws.beat,
            condition.speed_ms,
            self.elements.wrist_m,
            &mut ws.paths,
            &mut ws.groups,
        );
        ws.element_loads.resize(kernel::scratch_len(n_t), 0.0);
        // Every pass overwrites `force1` (and `finish_loads` zeroes it without
        // aerodynamics), so only its length is set here.
        for v in ws.loads.force1.iter_mut() {
            v.resize(n_t, 0.0);
        }

        let disk_area = disk_area_m2(kinematics.elevation_deg.to_radians(), bird.wing_length_m);
        let (end, convergence) = if !variant.has_aerodynamics() {
            (MomentumStart::at([0.0, 0.0]), trivially_converged())
        } else if !variant.has_induced_velocity() {
            match self.kernel {
                Kernel::Reference => self.blade_pass(ws, [0.0, 0.0], variant),
                Kernel::Fast => self.fast_pass(ws, [0.0, 0.0], variant),
            };
            (MomentumStart::at([0.0, 0.0]), trivially_converged())
        } else {
            let problem = MomentumProblem {
                kinematics,
                condition,
                variant,
                disk_area,
                tolerance: options.momentum_tolerance_ms,
            };
            self.solve_momentum(ws, &problem, start)
        };
        let induced = end.v;
        // The last pass was at `induced` (solve_fixed_point guarantees it), so
        // the group sums belong to the converged state.
        self.finish_loads(ws, variant.has_aerodynamics());

        let alpha_record = (options.histories).then(|| self.record_elements(ws, induced, variant));

        let mut eval = self.dynamics(kinematics, condition, ws, variant);
        eval.induced_velocity_ms = induced;
        eval.disk_area_m2 = disk_area;
        eval.set_convergence(convergence);
        if let Some(alpha) = alpha_record {
            let context = HistoryContext {
                kinematics,
                condition,
                eval: &eval,
                variant,
            };
            eval.histories = Some(self.histories(&context, ws, alpha));
        }
        Ok((eval, end))
    }
}
