//! How the multi-start search reaches its minima (docs/performance.md): the
//! derivatives of the flight problem and of its refinement, the QP
//! solver of the SQP subproblems, whether a start stops early once it
//! has entered the basin of a minimum its chunk already found, and whether
//! finite-difference neighbours start their momentum iteration from their
//! base point's. Every choice keeps the thesis's mesh as the set of starts.
//! The defaults are the methods before issue 16 except the screened warm
//! starts and the fast blade-element kernel (`search.kernel`), the two
//! faster methods that find the same families everywhere they were checked
//! at defaults; the faster methods are opt-in
//! (`--set search.qp=active-set`, `search.early_stop=true`,
//! `search.derivatives=exact`, `search.fd_warm_start=true`, ...; the
//! fastest three at once with `search.method=fast`, a [`MethodSet`]), and
//! [`SearchMethod::previous`] stays reachable for side-by-side checks.

use serde::{Deserialize, Serialize};

use super::error::SetError;
use super::parse::{by_name, invalid};
use crate::model::named::parse_by_name;
use crate::model::Kernel;
use crate::optimise::QpMethod;

/// How the SQP gets the gradient of the cost and of the balance.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(rename_all = "kebab-case")]
pub enum Derivatives {
    /// Exact, from the model's dual-number gradient
    /// ([`crate::model::WingModel::evaluate_with_gradient`]), in the search.
    Exact,
    /// Forward finite differences in the search, the method before the
    /// exact gradient. (The refinement's derivatives are [`Refinement`]'s
    /// either way.)
    FiniteDifference,
}

impl Derivatives {
    /// Every method, for help texts.
    pub const ALL: [Derivatives; 2] = [Derivatives::Exact, Derivatives::FiniteDifference];

    /// `--set search.derivatives` name.
    pub fn name(&self) -> &'static str {
        match self {
            Derivatives::Exact => "exact",
            Derivatives::FiniteDifference => "finite-difference",
        }
    }
}

parse_by_name!(Derivatives, "derivatives", name);

/// How the final refinement (and the warm starts) reach a minimum at the
/// final resolution (`study::refine`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(rename_all = "kebab-case")]
pub enum Refinement {
    /// SQP with exact gradients until it stops, then SQP with central
    /// differences from its end point, which judges stationarity (on a
    /// kink the exact gradient is one side's). Not the default.
    ExactThenCentral,
    /// SQP with central differences throughout (the default).
    Central,
}

impl Refinement {
    /// Every method, for help texts.
    pub const ALL: [Refinement; 2] = [Refinement::ExactThenCentral, Refinement::Central];

    /// Central differences throughout, the refinement before issue 16.
    pub fn previous() -> Self {
        Refinement::Central
    }

    /// `--set search.refinement` name.
    pub fn name(&self) -> &'static str {
        match self {
            Refinement::ExactThenCentral => "exact-then-central",
            Refinement::Central => "central",
        }
    }
}

parse_by_name!(Refinement, "refinement", name);

/// How the warm starts (a neighbouring point's minima as starts,
/// `study::warm`) are run.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(rename_all = "kebab-case")]
pub enum WarmStarts {
    /// First at the search resolution as the refinement runs; only
    /// those that do not end `QpFailed` there run again at the final
    /// resolution, from the same start (the default).
    Screened,
    /// Every warm start refined at the final resolution, the method before
    /// issue 16's acceleration work.
    Final,
    /// As [`WarmStarts::Screened`], and a warm start whose screen converged
    /// onto a search-resolution minimum the point's own refinement started
    /// from (within the dedupe tolerance) does not run again at the final
    /// resolution, since it would refine a minimum the point has. Opt-in:
    /// such runs can end lower in the minimum's flat valley, so the
    /// reported minima move (docs/performance-evidence.md, "Warm starts
    /// that only find a minimum the point has").
    NewMinima,
}

impl WarmStarts {
    /// Every method, for help texts.
    pub const ALL: [WarmStarts; 3] = [
        WarmStarts::Screened,
        WarmStarts::Final,
        WarmStarts::NewMinima,
    ];

    /// Every warm start at the final resolution, the method before.
    pub fn previous() -> Self {
        WarmStarts::Final
    }

    /// `--set search.warm_starts` name.
    pub fn name(&self) -> &'static str {
        match self {
            WarmStarts::Screened => "screened",
            WarmStarts::Final => "final",
            WarmStarts::NewMinima => "new-minima",
        }
    }
}

parse_by_name!(WarmStarts, "warm-start method", name);

/// A named set of every search method (`--set search.method=NAME`), so
/// one key picks a whole search: in the TUI's launch form and on the
/// command line alike.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum MethodSet {
    /// [`SearchMethod::default`]: the methods that find the same families
    /// everywhere they were checked.
    Default,
    /// [`SearchMethod::fast`]: exact derivatives, the active-set QP and
    /// early stopping, the fastest search measured (docs/performance.md,
    /// "One key for the fast search").
    Fast,
    /// [`SearchMethod::previous`]: the methods before issue 16.
    Previous,
}

impl MethodSet {
    /// Every set, for help texts.
    pub const ALL: [MethodSet; 3] = [MethodSet::Default, MethodSet::Fast, MethodSet::Previous];

    /// `--set search.method` name.
    pub fn name(&self) -> &'static str {
        match self {
            MethodSet::Default => "default",
            MethodSet::Fast => "fast",
            MethodSet::Previous => "previous",
        }
    }

    /// The methods of this set.
    pub fn methods(&self) -> SearchMethod {
        match self {
            MethodSet::Default => SearchMethod::default(),
            MethodSet::Fast => SearchMethod::fast(),
            MethodSet::Previous => SearchMethod::previous(),
        }
    }
}

parse_by_name!(MethodSet, "search method set", name);

/// The `--set` key that sets every search method at once.
pub const METHOD_SET_KEY: &str = "search.method";

/// The `--set` key of each method, written once here for
/// [`SearchMethod::keys`], [`SearchMethod::values`] and
/// [`SearchMethod::set`].
mod method_key {
    pub const DERIVATIVES: &str = "search.derivatives";
    pub const QP: &str = "search.qp";
    pub const EARLY_STOP: &str = "search.early_stop";
    pub const REFINEMENT: &str = "search.refinement";
    pub const POLISH: &str = "search.polish";
    pub const WARM_STARTS: &str = "search.warm_starts";
    pub const FD_WARM_START: &str = "search.fd_warm_start";
    pub const KERNEL: &str = "search.kernel";
}

/// The methods of one study's search (`--set search.*`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, schemars::JsonSchema)]
pub struct SearchMethod {
    /// Gradients of the flight problem.
    pub derivatives: Derivatives,
    /// Solver of the plain QP subproblems.
    pub qp: QpMethod,
    /// Stop a start once it is in the basin of a minimum found earlier in its chunk.
    pub early_stop: bool,
    /// How the final refinement converges; a stored spec without it ran
    /// [`Refinement::Central`].
    #[serde(default = "Refinement::previous")]
    pub refinement: Refinement,
    /// Polish a converged refinement (and warm start) towards tighter
    /// tolerances (`study::refine`, [`crate::optimise::Polish`]); a stored
    /// spec without it ran without.
    #[serde(default)]
    pub polish: bool,
    /// How the warm starts run; a stored spec without it ran
    /// [`WarmStarts::Final`].
    #[serde(default = "WarmStarts::previous")]
    pub warm_starts: WarmStarts,
    /// Start the momentum iteration of each finite-difference perturbed
    /// point from where its base point's ended
    /// ([`crate::model::momentum::solve_near`]) instead of from the
    /// balance guess. Opt-in (docs/performance-evidence.md, "Finite-difference
    /// neighbours"): at reduced settings it
    /// loses downstroke-ratio solutions the previous method finds; a stored
    /// spec without it started every evaluation from the balance guess.
    #[serde(default)]
    pub fd_warm_start: bool,
    /// The blade-element kernel of every evaluation (with exact
    /// derivatives the search's gradient evaluations, value and tangents,
    /// are the fast kernel's either way); a stored spec without
    /// it ran [`Kernel::Fast`], which every session with a `search` entry
    /// has.
    #[serde(default)]
    pub kernel: Kernel,
}

impl Default for SearchMethod {
    /// Finite differences, Clarabel, every start run to its end, central
    /// differences in the refinement, screened warm starts
    /// (docs/performance.md). Issue 16's rule is that a faster method which
    /// finds fewer families anywhere is not the default; every opt-in
    /// method below breaks it somewhere at defaults:
    ///
    /// * the active-set QP (`search.qp=active-set`) and early stopping
    ///   (`search.early_stop=true`) each lose one of species-validation's
    ///   53 families (51 with both: the common gull's third, whose five
    ///   starts end `StepTooSmall` on the far side of a kink under the
    ///   active set, and the common wood pigeon's third, a start that
    ///   joins the basin of a neighbour whose refinement slides away;
    ///   docs/performance-evidence.md "Reduced settings"), although they find the same
    ///   answers on min-power-cruise, cruise-speed-sweep and climb;
    /// * exact derivatives in the search give a climb global minimum
    ///   1.2e-5 higher, 1.8e-3 (scaled) away, at 8 m/s and 15° descent,
    ///   and miss acceleration's marginal 62.7 W family at 4 m/s, −0.5 g
    ///   (73 of 74 families) and species-validation's common gull third;
    /// * the refinement by exact gradients then central differences loses
    ///   the solution of extension-constrained's "E = 1" point at 20 m/s
    ///   (`tests/studies.rs`) and a family of acceleration at 4 m/s, −0.5 g
    ///   ("The refinement");
    /// * the fast kernel (the default since issue 16's first stage) is
    ///   not opt-in although against the reference kernel it moves climb's
    ///   global minimum at 12 m/s and 15° descent by 2.2e-5 and
    ///   acceleration's at 4 m/s and −0.5 g by 2.5e-4: the loads agree to
    ///   1e-14 and both reference minima have the lift short within the
    ///   balance tolerance; polished, the kernels agree to 5e-14 at the
    ///   climb point, and at the acceleration point neither finds that
    ///   (marginal) family (docs/performance-evidence.md, "Against the code the
    ///   issue measured");
    /// * polishing moves today's powers up by up to 2.6e-5 (today's
    ///   refinements end with the lift short within the balance tolerance)
    ///   and misses marginal families (acceleration's 62.7 W family at
    ///   4 m/s, −0.5 g; 8 of optimised-sensitivity's 40); with the previous
    ///   methods it keeps climb's 56 families, with exact derivatives 55
    ///   ("Polishing", "Both polished").
    fn default() -> Self {
        SearchMethod {
            derivatives: Derivatives::FiniteDifference,
            qp: QpMethod::Clarabel,
            early_stop: false,
            refinement: Refinement::Central,
            polish: false,
            warm_starts: WarmStarts::Screened,
            fd_warm_start: false,
            kernel: Kernel::Fast,
        }
    }
}

impl SearchMethod {
    /// The methods before issue 16 (finite differences, Clarabel, every
    /// start run to its end, every warm start at the final resolution, the
    /// reference kernel): what a stored study without a `search` entry ran.
    pub fn previous() -> Self {
        SearchMethod {
            derivatives: Derivatives::FiniteDifference,
            qp: QpMethod::Clarabel,
            early_stop: false,
            refinement: Refinement::previous(),
            polish: false,
            warm_starts: WarmStarts::previous(),
            fd_warm_start: false,
            kernel: Kernel::Reference,
        }
    }

    /// The fastest search measured, opt-in: exact derivatives in the
    /// search, the active-set QP and early stopping, the rest as
    /// [`SearchMethod::default`]. At defaults it is 1.6–2.7× faster on
    /// whole studies (3.2× on min-power-cruise; not faster on acceleration,
    /// whose refinement and warm starts it does not change) and finds the
    /// same families on most, but other marginal families at a few points
    /// of several studies (docs/performance-evidence.md, "The fastest
    /// opt-in search at defaults on the other studies" and "The fast search
    /// on acceleration").
    pub fn fast() -> Self {
        SearchMethod {
            derivatives: Derivatives::Exact,
            qp: QpMethod::ActiveSet,
            early_stop: true,
            ..SearchMethod::default()
        }
    }

    /// The named set these methods are, if they are one.
    pub fn set_name(&self) -> Option<MethodSet> {
        MethodSet::ALL.into_iter().find(|m| m.methods() == *self)
    }

    /// Refuses a `search.method` given after another `search.*` key
    /// (`(key, value)` in order), which it would silently undo: the set
    /// first, then the keys that change one method of it.
    pub fn check_order(sets: &[(&str, &str)]) -> Result<(), SetError> {
        let Some(set_at) = sets.iter().rposition(|(k, _)| *k == METHOD_SET_KEY) else {
            return Ok(());
        };
        match sets[..set_at]
            .iter()
            .find(|(k, _)| k.starts_with("search.") && *k != METHOD_SET_KEY)
        {
            Some((key, value)) => Err(SetError::Contradiction {
                first: format!("{key}={value}"),
                second: format!("--set {METHOD_SET_KEY}={} after it", sets[set_at].1),
                why: format!(
                    "{METHOD_SET_KEY} sets every search method, so it would undo the earlier \
                     key; give {METHOD_SET_KEY} first, then the keys that change one method"
                ),
            }),
            None => Ok(()),
        }
    }

    /// The `--set` keys, with their value syntax.
    pub fn keys() -> [(&'static str, String); 9] {
        let names = |all: &[&str]| all.join(" | ");
        [
            (
                METHOD_SET_KEY,
                format!(
                    "{} (fast: exact gradients, active set, early stop; 1.6–3.2× faster on most studies, may find other marginal families)",
                    names(&MethodSet::ALL.map(|m| m.name()))
                ),
            ),
            (
                method_key::DERIVATIVES,
                names(&Derivatives::ALL.map(|d| d.name())),
            ),
            (method_key::QP, names(&QpMethod::ALL.map(|q| q.name()))),
            (method_key::EARLY_STOP, "true | false".into()),
            (
                method_key::REFINEMENT,
                names(&Refinement::ALL.map(|r| r.name())),
            ),
            (method_key::POLISH, "true | false".into()),
            (
                method_key::WARM_STARTS,
                names(&WarmStarts::ALL.map(|w| w.name())),
            ),
            (method_key::FD_WARM_START, "true | false".into()),
            (method_key::KERNEL, names(&Kernel::ALL.map(|k| k.name()))),
        ]
    }

    /// Every method as its `--set` key and value (each key but
    /// `search.method`, in [`SearchMethod::keys`]' order).
    pub fn values(&self) -> [(&'static str, String); 8] {
        [
            (method_key::DERIVATIVES, self.derivatives.name().into()),
            (method_key::QP, self.qp.name().into()),
            (method_key::EARLY_STOP, self.early_stop.to_string()),
            (method_key::REFINEMENT, self.refinement.name().into()),
            (method_key::POLISH, self.polish.to_string()),
            (method_key::WARM_STARTS, self.warm_starts.name().into()),
            (method_key::FD_WARM_START, self.fd_warm_start.to_string()),
            (method_key::KERNEL, self.kernel.name().into()),
        ]
    }

    /// These methods in words, for `wingbeat show`: the named set they are
    /// (`default`, `fast`, `previous`) or `default with` the keys that
    /// differ, and for a set other than the defaults the keys where it
    /// differs from them (`fast: search.derivatives=exact …`).
    pub fn describe(&self) -> String {
        let defaults = SearchMethod::default().values();
        let differing: Vec<String> = self
            .values()
            .into_iter()
            .zip(defaults)
            .filter(|(mine, default)| mine != default)
            .map(|((key, value), _)| format!("{key}={value}"))
            .collect();
        match (self.set_name(), differing.is_empty()) {
            (_, true) => MethodSet::Default.name().into(),
            (Some(set), false) => format!("{}: {}", set.name(), differing.join(" ")),
            (None, false) => format!("default with {}", differing.join(" ")),
        }
    }

    /// Apply `search.NAME=VALUE`; `Ok(false)` if `key` is not a search key.
    pub fn set(&mut self, key: &str, value: &str) -> Result<bool, SetError> {
        match key {
            METHOD_SET_KEY => *self = by_name::<MethodSet>(key, value)?.methods(),
            method_key::DERIVATIVES => self.derivatives = by_name(key, value)?,
            method_key::QP => {
                self.qp = QpMethod::ALL
                    .into_iter()
                    .find(|q| q.name() == value)
                    .ok_or_else(|| invalid(key, value, "give active-set or clarabel"))?
            }
            method_key::EARLY_STOP => self.early_stop = parse_bool(key, value)?,
            method_key::POLISH => self.polish = parse_bool(key, value)?,
            method_key::FD_WARM_START => self.fd_warm_start = parse_bool(key, value)?,
            method_key::REFINEMENT => self.refinement = by_name(key, value)?,
            method_key::WARM_STARTS => self.warm_starts = by_name(key, value)?,
            method_key::KERNEL => self.kernel = by_name(key, value)?,
            _ => return Ok(false),
        }
        Ok(true)
    }
}

/// A `true | false` value of `key`.
fn parse_bool(key: &str, value: &str) -> Result<bool, SetError> {
    value
        .parse()
        .map_err(|_| invalid(key, value, "give true or false"))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Applies `sets` in order to the defaults.
    fn with(sets: &[(&str, &str)]) -> SearchMethod {
        let mut method = SearchMethod::default();
        for (key, value) in sets {
            assert!(method.set(key, value).unwrap(), "{key} is a search key");
        }
        method
    }

    #[test]
    fn search_method_fast_is_its_three_keys() {
        assert_eq!(
            with(&[(METHOD_SET_KEY, "fast")]),
            with(&[
                ("search.derivatives", "exact"),
                ("search.qp", "active-set"),
                ("search.early_stop", "true"),
            ])
        );
    }

    #[test]
    fn every_method_set_is_named_back_and_a_changed_one_is_none() {
        for set in MethodSet::ALL {
            assert_eq!(with(&[(METHOD_SET_KEY, set.name())]).set_name(), Some(set));
        }
        let changed = with(&[(METHOD_SET_KEY, "fast"), ("search.polish", "true")]);
        assert!(changed.polish && changed.qp == QpMethod::ActiveSet);
        assert_eq!(changed.set_name(), None);
    }

    #[test]
    fn a_method_set_after_a_key_it_would_undo_is_refused() {
        let sets = [("search.polish", "true"), (METHOD_SET_KEY, "fast")];
        let e = SearchMethod::check_order(&sets).unwrap_err().to_string();
        assert!(
            e.contains("search.polish=true") && e.contains("search.method=fast"),
            "{e}"
        );
        let first = [(METHOD_SET_KEY, "fast"), ("search.polish", "true")];
        assert!(SearchMethod::check_order(&first).is_ok());
        let other = [("mesh.points_per_variable", "2"), (METHOD_SET_KEY, "fast")];
        assert!(SearchMethod::check_order(&other).is_ok());
    }

    #[test]
    fn values_are_the_keys_and_set_back_to_the_same_methods() {
        let keys = SearchMethod::keys();
        for set in MethodSet::ALL {
            let methods = set.methods();
            let values = methods.values();
            let names: Vec<&str> = values.iter().map(|(k, _)| *k).collect();
            let listed: Vec<&str> = keys.iter().skip(1).map(|(k, _)| *k).collect();
            assert_eq!(names, listed);
            let mut other = if set == MethodSet::Previous {
                SearchMethod::fast()
            } else {
                SearchMethod::previous()
            };
            for (key, value) in &values {
                assert!(other.set(key, value).unwrap());
            }
            assert_eq!(other, methods, "{}", set.name());
        }
    }

    #[test]
    fn describe_names_the_set_and_what_differs_from_the_defaults() {
        assert_eq!(SearchMethod::default().describe(), "default");
        assert_eq!(
            SearchMethod::fast().describe(),
            "fast: search.derivatives=exact search.qp=active-set search.early_stop=true"
        );
        assert_eq!(
            with(&[("search.polish", "true")]).describe(),
            "default with search.polish=true"
        );
    }

    #[test]
    fn an_unknown_method_set_names_the_key_and_the_allowed_sets() {
        let e = SearchMethod::default()
            .set(METHOD_SET_KEY, "quick")
            .unwrap_err()
            .to_string();
        for part in ["search.method", "quick", "default", "fast", "previous"] {
            assert!(e.contains(part), "{e}");
        }
    }
}
