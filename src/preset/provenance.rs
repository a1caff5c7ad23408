//! The provenance record of a run (docs/formats.md#provenance): which
//! program ([`ProgramInfo`]: version, the git commit it was built from,
//! target, profile, the blade-element kernel that ran), which inputs
//! ([`Inputs`]: the study as asked for and where it came from, every
//! override, every bird with every parameter, the fully resolved study,
//! the numerics) and which run ([`RunInfo`]: session, threads, host,
//! times). One record, written into the results document, the manifest,
//! `show --json`, `eval --json` and every export.
//!
//! The inputs are enough to run the study again: a resume, a detached
//! worker and `wingbeat rerun` fly the recorded birds and run the recorded
//! study ([`Inputs::study`], [`Inputs::bird`]), never the files again.
//!
//! It sits in `preset` because the inputs are presets resolved (the bird
//! records are [`super::bird::BirdRecord`]); the floors below keep the
//! record as JSON (`StudyResults::provenance`, `Manifest::provenance`),
//! read back here ([`Provenance::of_results`], [`Provenance::of_manifest`]).

use schemars::JsonSchema;
use serde::{Deserialize, Serialize};

use super::bird::{self, BirdRecord};
use super::error::{BuildError, PresetError};
use super::source::{self, PresetSource};
use crate::model::kernel::InstructionSet;
use crate::model::{Bird, FlightCondition, Kernel, Kinematics, Resolution, Variant};
use crate::session::{Manifest, Override};
use crate::study::error::BirdError;
use crate::study::multistart::{SearchSettings, STALLED_KKT_TOLERANCE};
use crate::study::results::StudyResults;
use crate::study::scan::ScanSpec;
use crate::study::spec::StudySpec;
use crate::study::wake_study::{WakeSource, WakeStudySpec};
use crate::study::{AnyStudy, StudyKind};

/// Version of the provenance record; bump on incompatible changes.
pub const PROVENANCE_SCHEMA_VERSION: u32 = 1;

/// What the commit is said to be when the build recorded none.
pub const UNKNOWN_COMMIT: &str = "unknown (not built from a git checkout)";

/// The provenance record.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
pub struct Provenance {
    /// [`PROVENANCE_SCHEMA_VERSION`].
    pub schema_version: u32,
    /// The program that ran.
    pub program: ProgramInfo,
    /// What it ran: enough to run it again.
    pub inputs: Inputs,
    /// Where and when.
    pub run: RunInfo,
}

/// The program: version, what it was built from, the kernel it runs.
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize, JsonSchema)]
pub struct ProgramInfo {
    /// `wingbeat`.
    pub name: String,
    /// The version in `Cargo.toml`.
    pub version: String,
    /// The git commit it was built from, or
    /// `unknown (not built from a git checkout)`.
    pub commit: String,
    /// `true` when tracked files differed from that commit at build time
    /// (the commit alone does not identify the program), `false`, or
    /// `null` when unknown.
    pub dirty: Option<bool>,
    /// Target triple (`x86_64-unknown-linux-gnu`).
    pub target: String,
    /// Cargo profile (`release`, `debug`).
    pub profile: String,
    /// `rustc --version` of the compiler.
    pub rustc: String,
    /// The blade-element kernel that runs.
    pub kernel: KernelInfo,
}

/// The blade-element kernel: which one, and which build of its vectorised
/// loops this machine runs (both builds give the same bits,
/// `model/kernel.rs`).
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize, JsonSchema)]
pub struct KernelInfo {
    /// `fast` (the default of every model) or `reference`.
    pub blade_element: String,
    /// `avx2+fma` or `portable`.
    pub instruction_set: String,
}

impl ProgramInfo {
    /// This program, as built (`build.rs`) and on this machine.
    pub fn current() -> ProgramInfo {
        ProgramInfo {
            name: env!("CARGO_PKG_NAME").into(),
            version: env!("CARGO_PKG_VERSION").into(),
            commit: match env!("WINGBEAT_GIT_COMMIT") {
                "" => UNKNOWN_COMMIT.into(),
                commit => commit.into(),
            },
            dirty: match env!("WINGBEAT_GIT_DIRTY") {
                "true" => Some(true),
                "false" => Some(false),
                _ => None,
            },
            target: env!("WINGBEAT_BUILD_TARGET").into(),
            profile: env!("WINGBEAT_BUILD_PROFILE").into(),
            rustc: env!("WINGBEAT_RUSTC").into(),
            kernel: KernelInfo {
                // What `WingModel::new` builds every model of a study with.
                blade_element: Kernel::default().name().into(),
                instruction_set: InstructionSet::detected().name().into(),
            },
        }
    }

    /// The commit, with ` (modified)` for a dirty tree.
    pub fn commit_text(&self) -> String {
        match self.dirty {
            Some(true) => format!("{} (modified)", self.commit),
            _ => self.commit.clone(),
        }
    }

    /// `wingbeat --version`: the version, then commit, target and profile,
    /// the kernel.
    pub fn long_version(&self) -> String {
        format!(
            "{}\ncommit {}\ntarget {} ({})\nkernel {} blade elements, {}\n{}",
            self.version,
            self.commit_text(),
            self.target,
            self.profile,
            self.kernel.blade_element,
            self.kernel.instruction_set,
            self.rustc
        )
    }

    /// Why `other` may not be the same program (version, commit, a dirty
    /// or unknown build), or `None` when it is. The kernel's instruction
    /// set does not count: both builds give the same bits.
    pub fn differs_from(&self, other: &ProgramInfo) -> Option<String> {
        if self.version != other.version {
            return Some(format!("version {} ≠ {}", other.version, self.version));
        }
        if self.commit != other.commit {
            return Some(format!("commit {} ≠ {}", other.commit, self.commit));
        }
        if self.commit == UNKNOWN_COMMIT {
            return Some("the commit of neither build is known".into());
        }
        if self.dirty != Some(false) || other.dirty != Some(false) {
            return Some(format!(
                "built from a modified tree at commit {}: the commit does not identify the program",
                self.commit
            ));
        }
        if self.target != other.target || self.profile != other.profile {
            return Some(format!(
                "target {} ({}) ≠ {} ({})",
                other.target, other.profile, self.target, self.profile
            ));
        }
        None
    }
}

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
                        Some(Box::new(super::study::build(study, None, sets)?.0))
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
        StudyKind::Optimise => super::study::BUILT_IN,
        StudyKind::Scan => super::scan::BUILT_IN,
        StudyKind::Wake => super::wake::BUILT_IN,
    };
    Ok(source::find("study", asked, built_in, "")?.source())
}

/// Where and when a run ran.
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize, JsonSchema)]
pub struct RunInfo {
    /// The session (its id), or `null` for `eval`.
    pub session: Option<String>,
    /// Worker threads.
    pub threads: usize,
    /// Host name of the machine.
    pub host: Option<String>,
    /// When it started (RFC 3339 UTC), `null` before.
    pub started: Option<String>,
    /// When it ended, `null` before.
    pub finished: Option<String>,
    /// `wingbeat rerun`: the session whose record this run repeats.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub rerun_of: Option<String>,
    /// `wingbeat merge`: the shard sessions merged (paths).
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub merged_from: Vec<String>,
}

impl Provenance {
    /// The record of `inputs` run by this program in `run`.
    pub fn new(inputs: Inputs, run: RunInfo) -> Provenance {
        Provenance {
            schema_version: PROVENANCE_SCHEMA_VERSION,
            program: ProgramInfo::current(),
            inputs,
            run,
        }
    }

    /// The record as the JSON the lower floors keep.
    pub fn to_value(&self) -> serde_json::Value {
        serde_json::to_value(self).unwrap_or(serde_json::Value::Null)
    }

    /// Reads a record kept as JSON (`None` if absent or unreadable).
    pub fn from_value(value: Option<&serde_json::Value>) -> Option<Provenance> {
        value.and_then(|v| Provenance::deserialize(v).ok())
    }

    /// The record in a results document (sessions written before 0.2 have none).
    pub fn of_results(results: &StudyResults) -> Option<Provenance> {
        Provenance::from_value(results.provenance.as_ref())
    }

    /// The record in a manifest.
    pub fn of_manifest(manifest: &Manifest) -> Option<Provenance> {
        Provenance::from_value(manifest.provenance.as_ref())
    }
}

/// The bird resolver of a stored results document: its recorded birds, or
/// for a document without a record the presets by name (what exports and
/// the stored time histories replay solutions with).
pub fn bird_resolver(results: &StudyResults) -> impl Fn(&str) -> Result<Bird, BirdError> + Sync {
    let inputs = Provenance::of_results(results).map(|p| p.inputs);
    move |spec: &str| match &inputs {
        Some(inputs) => inputs.bird(spec),
        None => bird::resolve(spec),
    }
}
