//! Solver settings and their builder.

use serde::{Deserialize, Serialize};

use super::qp::QpMethod;

/// Settings of [`minimise`](super::minimise). Build with
/// [`SqpSettings::builder`]; [`SqpSettings::default`] gives the defaults
/// listed on each field.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
pub struct SqpSettings {
    /// Maximum number of SQP iterations (accepted steps). Default 200.
    pub max_iterations: usize,
    /// Maximum number of calls to [`Problem::evaluate`](super::Problem::evaluate)
    /// (including finite differences), checked once per iteration, so it
    /// can be overshot by one iteration's evaluations (≤ 2n for the
    /// derivatives plus the line search). Default `usize::MAX` (no limit;
    /// the iteration limit still bounds the work, since each iteration
    /// makes a bounded number of evaluations).
    pub max_evaluations: usize,
    /// Absolute feasibility tolerance on ‖c(x)‖∞, in the units of the
    /// constraints. Default 1e-8.
    pub tol_feasibility: f64,
    /// Absolute tolerance on the projected KKT residual
    /// ‖x − Π_\[lb,ub\](x − (∇f + Jᵀλ))‖∞, in objective units per scaled
    /// variable. Default 1e-6. It must exceed the gradient error of the
    /// finite differences (see [`fd_step`](Self::fd_step)).
    pub tol_optimality: f64,
    /// The run stops (as [`StepTooSmall`](super::StopReason::StepTooSmall))
    /// once an accepted step ‖x_{k+1} − x_k‖∞ falls below this without
    /// convergence and without halving ‖c‖∞ (or the QP step is this short
    /// at a feasible point). Absolute, scaled units. Default 1e-10.
    pub tol_step: f64,
    /// Finite-difference step in scaled units (multiplied by max(1, |x_i|)).
    /// Default 1e-6.
    ///
    /// The error of a central difference is about δ/h + h²|f‴|/6, where δ is
    /// the absolute noise of f; it is smallest at h* = (3δ/|f‴|)^{1/3}. For
    /// a smooth model computed to near machine precision
    /// (δ ≈ ε|f|, ε = 2.2e-16) h* ≈ (3ε)^{1/3} ≈ 9e-6, and h = 1e-6 gives a
    /// relative gradient error ≈ 2e-10 (truncation 2e-13): comfortably
    /// below `tol_optimality`. The default sits below that h* on purpose:
    /// it is the optimal step for |f‴| ≈ 10³|f| (strongly curved scaled
    /// models); for gentler models it costs at most a factor ≈ 5 in
    /// accuracy, whereas a too-large step biases the gradient by h²|f‴|/6
    /// without bound as |f‴| grows. **If the model's objective noise is
    /// larger**, e.g. δ ≈ 1e-12|f| from inner iterative solves, the error
    /// at h = 1e-6 grows to ≈ 1e-6|f| and h* ≈ 1.4e-4 (error ≈ 1e-8|f|):
    /// raise `fd_step` towards 1e-4 or loosen `tol_optimality`
    /// accordingly.
    pub fd_step: f64,
    /// Largest QP step in any scaled variable, `‖d‖∞ ≤ max_step` (a fixed
    /// trust box). Default ∞ (no limit). A bound of a fraction of the box
    /// keeps the first quasi-Newton steps (B = I) from jumping to a vertex of
    /// the box where the model may be degenerate.
    pub max_step: f64,
    /// Maximum step reductions per line search. Default 30.
    pub max_backtracks: usize,
    /// Use first-order one-sided differences (n + 1 evaluations per
    /// gradient instead of 2n + 1; error `h f″/2`). Default false.
    pub forward_differences: bool,
    /// Stop as [`Stalled`](super::StopReason::Stalled) after this many
    /// consecutive accepted steps without significant progress (KKT
    /// residual or ‖c‖∞ halved relative to its best so far, or a merit
    /// decrease above 1e-8 relative). Default 10.
    pub stall_iterations: usize,
    /// How the QP subproblems are solved. Default [`QpMethod::Clarabel`];
    /// the flight problem picks [`QpMethod::ActiveSet`] (`search.qp`).
    #[serde(default)]
    pub qp_method: QpMethod,
    /// Keep iterating after convergence towards tighter tolerances, and
    /// report the last iterate that met `tol_optimality` and
    /// `tol_feasibility` (see [`Polish`]). Default `None`: stop at the first.
    #[serde(default)]
    pub polish: Option<Polish>,
}

/// Polishing a converged run ([`SqpSettings::polish`]).
///
/// Without it a run stops at the first iterate within `tol_optimality` and
/// `tol_feasibility`. With it the run goes on from there towards these
/// tighter tolerances, for at most `max_iterations` more iterations, and
/// stops `Converged` at the first iterate that meets them; if it stops
/// otherwise (a short step, a stall, a limit, a failed QP or model) it
/// reports the last iterate that met the run's own tolerances, also as
/// `Converged`. So whether a run converges is decided exactly as without
/// polishing (the iterates up to the first converged one are the same), and
/// only where in its valley a converged run ends changes.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
pub struct Polish {
    /// Projected KKT residual to polish to (≤ `tol_optimality`).
    pub tol_optimality: f64,
    /// ‖c‖∞ to polish to (≤ `tol_feasibility`).
    pub tol_feasibility: f64,
    /// Iterations polishing may take after the first converged iterate.
    pub max_iterations: usize,
}

impl Default for SqpSettings {
    fn default() -> Self {
        Self {
            max_iterations: 200,
            max_evaluations: usize::MAX,
            tol_feasibility: 1e-8,
            tol_optimality: 1e-6,
            tol_step: 1e-10,
            fd_step: 1e-6,
            max_step: f64::INFINITY,
            max_backtracks: 30,
            forward_differences: false,
            stall_iterations: 10,
            qp_method: QpMethod::Clarabel,
            polish: None,
        }
    }
}

impl SqpSettings {
    /// A builder starting from the defaults.
    pub fn builder() -> SqpSettingsBuilder {
        SqpSettingsBuilder {
            settings: Self::default(),
        }
    }

    /// Check that every value is usable.
    pub fn validate(&self) -> Result<(), SettingsError> {
        let positive = |name: &'static str, v: f64| {
            if v.is_finite() && v > 0.0 {
                Ok(())
            } else {
                Err(SettingsError {
                    field: name,
                    value: v,
                })
            }
        };
        positive("tol_feasibility", self.tol_feasibility)?;
        positive("tol_optimality", self.tol_optimality)?;
        positive("tol_step", self.tol_step)?;
        positive("fd_step", self.fd_step)?;
        if self.stall_iterations == 0 {
            return Err(SettingsError {
                field: "stall_iterations",
                value: 0.0,
            });
        }
        if self.max_step.is_nan() || self.max_step <= 0.0 {
            return Err(SettingsError {
                field: "max_step",
                value: self.max_step,
            });
        }
        if let Some(p) = &self.polish {
            positive("polish.tol_optimality", p.tol_optimality)?;
            positive("polish.tol_feasibility", p.tol_feasibility)?;
            if p.tol_optimality > self.tol_optimality {
                return Err(SettingsError {
                    field: "polish.tol_optimality",
                    value: p.tol_optimality,
                });
            }
            if p.tol_feasibility > self.tol_feasibility {
                return Err(SettingsError {
                    field: "polish.tol_feasibility",
                    value: p.tol_feasibility,
                });
            }
        }
        if self.fd_step > 0.1 {
            return Err(SettingsError {
                field: "fd_step",
                value: self.fd_step,
            });
        }
        Ok(())
    }
}

/// A setting outside its admissible range (tolerances and the difference
/// step must be finite and positive, `fd_step` ≤ 0.1, `stall_iterations`
/// ≥ 1, polishing tolerances no looser than the run's).
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("invalid SQP setting {field} = {value}")]
pub struct SettingsError {
    /// Name of the offending field.
    pub field: &'static str,
    /// Its value.
    pub value: f64,
}

/// Builder for [`SqpSettings`] (Clarabel style).
#[derive(Debug, Clone)]
pub struct SqpSettingsBuilder {
    settings: SqpSettings,
}

macro_rules! setter {
    ($(#[$doc:meta])* $name:ident: $ty:ty) => {
        $(#[$doc])*
        pub fn $name(mut self, value: $ty) -> Self {
            self.settings.$name = value;
            self
        }
    };
}

impl SqpSettingsBuilder {
    setter!(
        /// See [`SqpSettings::max_iterations`].
        max_iterations: usize
    );
    setter!(
        /// See [`SqpSettings::max_evaluations`].
        max_evaluations: usize
    );
    setter!(
        /// See [`SqpSettings::tol_feasibility`].
        tol_feasibility: f64
    );
    setter!(
        /// See [`SqpSettings::tol_optimality`].
        tol_optimality: f64
    );
    setter!(
        /// See [`SqpSettings::tol_step`].
        tol_step: f64
    );
    setter!(
        /// See [`SqpSettings::fd_step`].
        fd_step: f64
    );
    setter!(
        /// See [`SqpSettings::forward_differences`].
        forward_differences: bool
    );
    setter!(
        /// See [`SqpSettings::max_step`].
        max_step: f64
    );
    setter!(
        /// See [`SqpSettings::max_backtracks`].
        max_backtracks: usize
    );
    setter!(
        /// See [`SqpSettings::stall_iterations`].
        stall_iterations: usize
    );
    setter!(
        /// See [`SqpSettings::qp_method`].
        qp_method: QpMethod
    );
    setter!(
        /// See [`SqpSettings::polish`].
        polish: Option<Polish>
    );

    /// Validate and return the settings.
    pub fn build(self) -> Result<SqpSettings, SettingsError> {
        self.settings.validate()?;
        Ok(self.settings)
    }
}
