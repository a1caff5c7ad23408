//! Scan studies: the inverse dynamic model evaluated at fixed kinematics, no
//! optimisation (thesis §4.2.9–4.2.10, §4.3.3 and the Appendix).
//!
//! A [`ScanSpec`] names the bird, the kinematics and flight condition, the
//! model resolution and the parameters of one [`ScanKind`]; [`run_scan`]
//! evaluates it and returns tables and a JSON summary. Running is pure (no
//! files, no printing); independent evaluations run in parallel with rayon
//! and are collected in input order, so results do not depend on the number
//! of threads.
//!
//! | kind | thesis | what it shows |
//! |---|---|---|
//! | `convergence` | §4.2.10, Fig 21 | mean loads and power against `N_j`, `N_t` |
//! | `sensitivity-screening` | §4.2.10, Fig 22, Table 1 | one- and two-at-a-time input changes |
//! | `model-variants` | §4.2.9, Figs 18–20 | full, aero-only, inertia-only, no-added-mass, no-induced |
//! | `twist` | Appendix, eqs 79–81, Fig 65 | twist holding a constant angle of attack |
//! | `pronation-scan` | §4.3.3, Fig 24 | hover weight support against `Θ` |

mod cells;
mod convergence;
mod inputs;
mod kind;
mod pronation;
mod sensitivity;
mod spec;
mod twist;
mod variant_checks;
mod variants;

pub use convergence::ConvergenceParameters;
pub use inputs::Input;
pub use kind::{ScanKind, ScanParameters};
pub use pronation::PronationParameters;
pub use sensitivity::SensitivityParameters;
pub use spec::ScanSpec;
pub use twist::TwistParameters;
pub use variants::VariantsParameters;

pub(crate) use cells::*;

use rayon::prelude::*;
use serde::{Deserialize, Serialize};
use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};

use super::error::{BirdError, StudyError};
use super::results::Table;
use crate::model::{
    Bird, EvalOptions, Evaluation, FlightCondition, Kinematics, Resolution, Variant, WingModel,
};

/// What a scan returns: tables and the headline result.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
pub struct ScanOutput {
    /// The scan's tables.
    pub tables: Vec<Table>,
    /// The headline result: numbers and the thesis statements checked.
    pub summary: serde_json::Value,
}

/// Run a scan for `bird` (resolved by the caller from `spec.bird`).
///
/// `progress(done, total)` is called after every evaluation, from any thread;
/// raising `cancel` stops the scan at the next evaluation with
/// [`StudyError::Cancelled`].
pub fn run_scan(
    spec: &ScanSpec,
    bird: &Bird,
    cancel: &AtomicBool,
    progress: &(dyn Fn(usize, usize) + Sync),
) -> Result<ScanOutput, StudyError> {
    spec.validate()?;
    bird.validate().map_err(|source| BirdError::OutOfRange {
        name: bird.name.clone(),
        source,
    })?;
    let context = Context {
        spec,
        bird,
        cancel,
        progress,
        done: AtomicUsize::new(0),
    };
    let mut output = match &spec.parameters {
        ScanParameters::Convergence(p) => convergence::run(&context, p),
        ScanParameters::SensitivityScreening(p) => sensitivity::run(&context, p),
        ScanParameters::ModelVariants(p) => variants::run(&context, p),
        ScanParameters::Twist(p) => twist::run(&context, p),
        ScanParameters::PronationScan(p) => pronation::run(&context, p),
    }?;
    if let serde_json::Value::Object(map) = &mut output.summary {
        map.insert("scan".into(), spec.kind.name().into());
        map.insert("bird".into(), bird.name.clone().into());
        map.insert("thesis".into(), spec.thesis.clone().into());
    }
    Ok(output)
}

/// What every scan needs while running.
pub(crate) struct Context<'a> {
    pub(crate) spec: &'a ScanSpec,
    pub(crate) bird: &'a Bird,
    cancel: &'a AtomicBool,
    progress: &'a (dyn Fn(usize, usize) + Sync),
    done: AtomicUsize,
}

impl Context<'_> {
    /// Map `f` over `items` in parallel, in order, counting each as one unit
    /// of `total` for the progress report and checking the cancel flag.
    pub(crate) fn map<T, R, F>(&self, items: &[T], total: usize, f: F) -> Result<Vec<R>, StudyError>
    where
        T: Sync,
        R: Send,
        F: Fn(&T) -> Result<R, StudyError> + Sync,
    {
        items
            .par_iter()
            .map(|item| {
                if self.cancel.load(Ordering::Relaxed) {
                    return Err(StudyError::Cancelled);
                }
                let r = f(item)?;
                let done = self.done.fetch_add(1, Ordering::Relaxed) + 1;
                (self.progress)(done, total);
                Ok(r)
            })
            .collect()
    }

    /// One evaluation of `bird` at `resolution` with the spec's condition.
    pub(crate) fn evaluate(
        &self,
        bird: &Bird,
        resolution: Resolution,
        kinematics: &Kinematics,
        variant: Variant,
        histories: bool,
    ) -> Result<Evaluation, StudyError> {
        let model = WingModel::new(bird, resolution).map_err(StudyError::model)?;
        evaluate_with(&model, kinematics, &self.spec.condition, variant, histories)
    }
}

/// One evaluation with a prepared model.
pub(crate) fn evaluate_with(
    model: &WingModel,
    kinematics: &Kinematics,
    condition: &FlightCondition,
    variant: Variant,
    histories: bool,
) -> Result<Evaluation, StudyError> {
    model
        .evaluate(
            kinematics,
            condition,
            &EvalOptions {
                variant,
                histories,
                ..EvalOptions::default()
            },
        )
        .map_err(StudyError::model)
}
