//! A general sequential quadratic programming (SQP) solver for small dense
//! problems
//!
//! ```text
//! minimise f(x)  subject to  c(x) = 0 (m equalities),  lb ≤ x ≤ ub (n ≲ 8 variables),
//! ```
//!
//! following Nocedal & Wright, *Numerical Optimization* (2nd ed.), ch. 18:
//! a line-search SQP method with
//!
//! * QP subproblems solved by a dense dual active-set method (Clarabel
//!   if it fails, or on request), with an ℓ1-elastic fallback (Clarabel) when the linearised constraints are
//!   inconsistent with the bounds;
//! * a damped (Powell) BFGS approximation of the Hessian of the Lagrangian
//!   ([`bfgs`]);
//! * an ℓ1 exact-penalty merit function with Armijo backtracking and a
//!   second-order correction;
//! * central finite differences by default, with one-sided stencils near
//!   the bounds so the model is never evaluated outside [lb, ub];
//! * a projected KKT residual and an absolute feasibility test for
//!   stopping, and a step-size stall test.
//!
//! A floor of its own (see `docs/architecture.md`): it knows nothing of birds
//! or flight (the flight problem is `study::flight`) and imports nothing
//! from the other modules.
//!
//! Model failures (`Err` or NaN from [`Problem::evaluate`]) never panic:
//! trial points where the model fails are rejected and the step shortened.
//! Runs are deterministic (no randomness, no parallelism inside a solve).
//! [`mesh_points`] builds the starting points of a multi-start study.
//!
//! The mathematics of each stage is documented on its module: [`sqp`]
//! (the outer iteration and stopping rules), [`qp`] (the subproblem and
//! Clarabel's sign conventions), [`fallback`] (elastic mode, resets, trust
//! boxes), [`bfgs`], [`line_search`] (merit function, backtracking,
//! second-order correction) and [`gradient`] (finite differences); the
//! solver's entry points are re-exported here.
//!
//! ```
//! use wingbeat::optimise::{minimise, Evaluation, EvalFailure, Problem, SqpSettings};
//!
//! /// minimise (x − 2)² + (y − 1)² on x + y = 1, 0 ≤ x, y ≤ 1
//! struct Demo;
//! impl Problem for Demo {
//!     fn dimension(&self) -> usize { 2 }
//!     fn equality_count(&self) -> usize { 1 }
//!     fn bounds(&self) -> (Vec<f64>, Vec<f64>) { (vec![0.0; 2], vec![1.0; 2]) }
//!     fn evaluate(&self, x: &[f64]) -> Result<Evaluation, EvalFailure> {
//!         Ok(Evaluation {
//!             objective: (x[0] - 2.0).powi(2) + (x[1] - 1.0).powi(2),
//!             constraints: vec![x[0] + x[1] - 1.0],
//!             warm_start: None,
//!         })
//!     }
//! }
//!
//! let settings = SqpSettings::builder().tol_feasibility(1e-9).build().unwrap();
//! let result = minimise(&Demo, &[0.5, 0.5], &settings);
//! assert!(result.converged());
//! assert!((result.x[0] - 1.0).abs() < 1e-6 && result.x[1].abs() < 1e-6);
//! ```

pub mod bfgs;
pub mod fallback;
pub mod gradient;
mod kkt;
pub mod line_search;
mod mesh;
mod problem;
pub mod qp;
mod result;
mod settings;
pub mod sqp;
#[cfg(test)]
mod tests;

pub use bfgs::{BfgsUpdate, DampedBfgs};
pub use mesh::mesh_points;
pub use problem::{EvalFailure, Evaluation, Gradients, Problem, WarmStart};
pub use qp::QpMethod;
pub use result::{SqpDiagnostics, SqpResult, StopReason};
pub use settings::{Polish, SettingsError, SqpSettings, SqpSettingsBuilder};
pub use sqp::{minimise, minimise_watched, minimise_with_cancel, minimise_with_stop, Watch};
