//! The inputs of a provenance record ([`Inputs`]): the study as asked for
//! and where it came from, every override, every bird it flies with every
//! parameter, the study as it ran ([`ResolvedStudy`]) and its
//! [`Numerics`] — enough to run it again.

use schemars::JsonSchema;
use serde::{Deserialize, Serialize};

use crate::model::{Bird, FlightCondition, Kinematics, Resolution, Variant};
use crate::preset::bird::{self, BirdRecord};
use crate::preset::error::{BuildError, PresetError};
use crate::preset::source::{self, PresetSource};
use crate::session::Override;
use crate::study::error::BirdError;
use crate::study::multistart::{SearchSettings, STALLED_KKT_TOLERANCE};
use crate::study::scan::ScanSpec;
use crate::study::spec::StudySpec;
use crate::study::wake_study::{WakeSource, WakeStudySpec};
use crate::study::{AnyStudy, StudyKind};

/// The study as it ran, every override applied.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(tag = "kind", rename_all = "kebab-case")]
pub enum ResolvedStudy {
    /// An optimisation study.
    Optimise {
        /// The study.
        spec: Box<StudySpec>,
    },
    /// A scan at fixed kinematics.
    Scan {
        /// The scan.
        spec: Box<ScanSpec>,
    },
    /// A wake study.
    Wake {
        /// The wake study.
        spec: Box<WakeStudySpec>,
        /// The optimisation it runs first (its `source`, resolved), if any.
        #[serde(default)]
        source: Option<Box<StudySpec>>,
    },
    /// One evaluation (`wingbeat eval`).
    Eval {
        /// The wingbeat.
        kinematics: Kinematics,
        /// The flight condition.
        condition: FlightCondition,
    },
}

/// The numerics a run used: model variant, resolutions, tolerances, mesh.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
pub struct Numerics {
    /// The model variant (an optimisation, an eval).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub model: Option<Variant>,
    /// Resolution of reported results (`N_j` elements × `N_t` time points).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub resolution: Option<Resolution>,
    /// Resolution of the multi-start search.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub search_resolution: Option<Resolution>,
    /// Mesh starts at each sweep point (`k^n` for `n` free variables).
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub starts_per_point: Vec<usize>,
    /// The search and refinement: mesh points per variable `k`, the SQP
    /// settings (tolerances, limits) of both stages, the tolerance under
    /// which two end points are one.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub search: Option<SearchSettings>,
    /// Stationarity accepted from a stalled line search at a feasible point.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub stalled_kkt_tolerance: Option<f64>,
    /// A reported solution is feasible when both residuals are within this
    /// many times `m g`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub feasibility_tolerance_mg: Option<f64>,
    /// Single-linkage distance of solution families (scaled variables).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub family_tolerance: Option<f64>,
    /// Tolerance of the momentum iteration (m/s).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub momentum_tolerance_ms: Option<f64>,
}

impl Numerics {
    fn none() -> Numerics {
        Numerics {
            model: None,
            resolution: None,
            search_resolution: None,
            starts_per_point: Vec::new(),
            search: None,
            stalled_kkt_tolerance: None,
            feasibility_tolerance_mg: None,
            family_tolerance: None,
            momentum_tolerance_ms: None,
        }
    }

    /// Those of an optimisation study.
    fn of_study(spec: &StudySpec) -> Numerics {
        let search: SearchSettings = crate::study::run::search_settings(spec);
        let k = search.points_per_variable;
        let starts = spec
            .points()
            .iter()
            .map(|p| k.pow(p.variables.free_variables().len() as u32))
            .collect();
        Numerics {
            model: Some(spec.model),
            resolution: Some(spec.resolution),
            search_resolution: Some(spec.search_resolution),
            starts_per_point: starts,
            search: Some(search),
            stalled_kkt_tolerance: Some(STALLED_KKT_TOLERANCE),
            feasibility_tolerance_mg: Some(crate::study::run::FEASIBILITY),
            family_tolerance: Some(crate::study::families::FAMILY_TOLERANCE),
            momentum_tolerance_ms: Some(crate::study::flight::OPTIMISER_MOMENTUM_TOLERANCE_MS),
        }
    }

    /// Those of one evaluation.
    pub fn of_eval(model: Variant, resolution: Resolution, momentum_tolerance_ms: f64) -> Self {
        Numerics {
            model: Some(model),
            resolution: Some(resolution),
            momentum_tolerance_ms: Some(momentum_tolerance_ms),
            ..Numerics::none()
        }
    }
}

/// What was run: the study as asked for, every override, every bird, the
/// resolved study and its numerics.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
pub struct Inputs {
    /// The study as asked for: a preset name or a file (`eval` for one
    /// evaluation).
    pub study: String,
    /// Where it came from (`null` for one evaluation).
    pub study_source: Option<PresetSource>,
    /// `--bird` and every `--set`, as `KEY=VALUE`, in the order given.
    pub sets: Vec<String>,
    /// The study's bird.
    pub bird: BirdRecord,
    /// Every other bird the study flies (a sweep axis or study part over
    /// `bird`, the optimisation a wake study runs first), in first use.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub other_birds: Vec<BirdRecord>,
    /// The study with every override applied.
    pub resolved: ResolvedStudy,
    /// Model variant, resolutions, tolerances, mesh.
    pub numerics: Numerics,
}

impl Inputs {
    /// The inputs of `study` (built from the preset `asked` with
    /// `overrides`): the preset's source, and every bird recorded now —
    /// files read and hashed once.
    pub fn resolve(
        asked: &str,
        overrides: &[Override],
        study: &AnyStudy,
    ) -> Result<Inputs, BuildError> {
        let (resolved, numerics) = match study {
            AnyStudy::Optimise(spec) => (
                ResolvedStudy::Optimise {
                    spec: Box::new(spec.clone()),
                },
                Numerics::of_study(spec),
            ),
            AnyStudy::Scan(spec) => {
                let numerics = Numerics {
                    resolution: spec.kind.uses_resolution().then_some(spec.resolution),
                    ..Numerics::none()
                };
                (
                    ResolvedStudy::Scan {
                        spec: Box::new(spec.clone()),
                    },
                    numerics,
                )
            }
            AnyStudy::Wake(spec) => {
                let source = match &spec.source {
                    WakeSource::Optimise { study, sets } if spec.from_session.is_none() => {
                        Some(Box::new(crate::preset::study::build(study, None, sets)?.0))
                    }
                    _ => None,
                };
                let numerics = source
                    .as_deref()
                    .map_or_else(Numerics::none, Numerics::of_study);
                let resolved = ResolvedStudy::Wake {
                    spec: Box::new(spec.clone()),
                    source,
                };
                (resolved, numerics)
            }
        };
        let mut birds = bird_uses(&resolved).into_iter();
        let (first, overrides_of_first) = birds.next().unwrap_or_default();
        let bird = bird::record(&first, &overrides_of_first)?;
        let mut other_birds: Vec<BirdRecord> = Vec::new();
        for (spec, bird_overrides) in birds {
            let known = |r: &BirdRecord| r.spec == spec;
            if !known(&bird) && !other_birds.iter().any(known) {
                other_birds.push(bird::record(&spec, &bird_overrides)?);
            }
        }
        Ok(Inputs {
            study: asked.to_string(),
            study_source: Some(study_source(asked, study.kind())?),
            sets: overrides
                .iter()
                .map(|o| format!("{}={}", o.key, o.value))
                .collect(),
            bird,
            other_birds,
            resolved,
            numerics,
        })
    }

    /// The inputs of one evaluation of `bird` (`wingbeat eval`).
    pub fn eval(
        bird: BirdRecord,
        kinematics: Kinematics,
        condition: FlightCondition,
        numerics: Numerics,
    ) -> Inputs {
        Inputs {
            study: "eval".into(),
            study_source: None,
            sets: Vec::new(),
            bird,
            other_birds: Vec::new(),
            resolved: ResolvedStudy::Eval {
                kinematics,
                condition,
            },
            numerics,
        }
    }

    /// The study to run again, as it ran (`None` for an evaluation).
    pub fn study(&self) -> Option<AnyStudy> {
        match &self.resolved {
            ResolvedStudy::Optimise { spec } => Some(AnyStudy::Optimise((**spec).clone())),
            ResolvedStudy::Scan { spec } => Some(AnyStudy::Scan((**spec).clone())),
            ResolvedStudy::Wake { spec, .. } => Some(AnyStudy::Wake((**spec).clone())),
            ResolvedStudy::Eval { .. } => None,
        }
    }

    /// The optimisation a wake study runs first, as resolved.
    pub fn wake_source(&self) -> Option<&StudySpec> {
        match &self.resolved {
            ResolvedStudy::Wake { source, .. } => source.as_deref(),
            _ => None,
        }
    }

    /// Every recorded bird.
    pub fn birds(&self) -> impl Iterator<Item = &BirdRecord> {
        std::iter::once(&self.bird).chain(&self.other_birds)
    }

    /// The recorded bird the study names `spec`, as flown: what a run from
    /// these inputs injects into the study (a
    /// [`BirdResolver`](crate::study::run::BirdResolver)).
    pub fn bird(&self, spec: &str) -> Result<Bird, BirdError> {
        self.birds()
            .find(|b| b.spec == spec)
            .map(BirdRecord::bird)
            .ok_or_else(|| BirdError::Unresolved {
                name: spec.to_string(),
                bad_input: false,
                message: format!(
                    "the run's record has no bird `{spec}` (it has: {})",
                    self.birds()
                        .map(|b| b.spec.as_str())
                        .collect::<Vec<_>>()
                        .join(", ")
                ),
            })
    }
}

/// Every bird `study` flies, with the study-level bird overrides it flies
/// each with, the study's own first.
fn bird_uses(study: &ResolvedStudy) -> Vec<(String, Vec<(String, f64)>)> {
    let of_study = |spec: &StudySpec| -> Vec<(String, Vec<(String, f64)>)> {
        let mut uses = vec![(spec.bird.clone(), spec.bird_overrides.clone())];
        uses.extend(
            spec.points()
                .into_iter()
                .map(|p| (p.spec.bird, spec.bird_overrides.clone())),
        );
        uses
    };
    match study {
        ResolvedStudy::Optimise { spec } => of_study(spec),
        ResolvedStudy::Scan { spec } => vec![(spec.bird.clone(), Vec::new())],
        ResolvedStudy::Wake { spec, source } => {
            let mut uses = vec![(spec.bird.clone(), Vec::new())];
            uses.extend(source.iter().flat_map(|s| of_study(s)));
            uses
        }
        ResolvedStudy::Eval { .. } => Vec::new(),
    }
}

/// Where the study preset `asked` of `kind` came from.
fn study_source(asked: &str, kind: StudyKind) -> Result<PresetSource, PresetError> {
    let built_in = match kind {
        StudyKind::Optimise => crate::preset::study::BUILT_IN,
        StudyKind::Scan => crate::preset::scan::BUILT_IN,
        StudyKind::Wake => crate::preset::wake::BUILT_IN,
    };
    Ok(source::find("study", asked, built_in, "")?.source())
}
