//! The inverse dynamic wing model of thesis §4.2 (pure: no I/O, no printing).
//!
//! Build a [`WingModel`] for a [`Bird`] at a [`Resolution`], then
//! [`WingModel::evaluate`] any [`Kinematics`] in any [`FlightCondition`].
//!
//! Floor 1 of the crate (see `docs/architecture.md`): it imports nothing
//! from the other modules. It owns the bird, the wingbeat and the flight
//! condition with their valid ranges, the table of the kinematic variables
//! ([`VARIABLES`]: key, symbol, unit, thesis Table 2 bounds, model range),
//! the wing's geometry and the evaluation; and the one way closed sets of
//! names are parsed ([`named`]).

mod beat;
pub mod bird;
mod dual;
mod dynamics;
mod element_loads;
pub mod error;
pub mod evaluate;
mod fast_pass;
pub mod finite_difference;
pub mod geometry;
pub mod gradient;
mod induced_jacobian;
pub mod kernel;
pub mod kinematics;
pub mod momentum;
pub mod named;
pub mod planform;
pub mod result;
pub mod rotation;
pub mod section;
pub mod species;
mod trig;
pub mod variables;
pub mod variant;
mod workspace;

pub use bird::{Bird, Planform, SectionCoefficients};
pub use error::RangeError;
pub use evaluate::{EvalOptions, WingModel};
pub use fast_pass::Kernel;
pub use gradient::Gradient;
pub use kinematics::{FlightCondition, Kinematics};
pub use result::{Evaluation, Histories};
pub use variables::{Variable, VariableFacts, VARIABLES};
pub use variant::{Resolution, Variant};
pub use workspace::Workspace;
