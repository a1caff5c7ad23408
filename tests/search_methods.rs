//! The defaults and the fast search methods, opt-in (the active-set QP and
//! early stopping, with finite differences: [`FAST`]), find the same minima
//! as the methods before them, the defaults but for the warm starts and
//! the blade-element kernel ([`PREVIOUS`]: `search.derivatives=finite-difference`,
//! `search.qp=clarabel`, `search.early_stop=false`, `search.refinement=central`,
//! `search.warm_starts=final`, `search.fd_warm_start=false`,
//! `search.kernel=reference`)
//! on the chapter-5 studies at reduced settings,
//! and their results are bit-identical for any number of threads
//! (docs/performance.md). The fast methods are not the defaults because at defaults
//! they lose species-validation families (docs/performance-evidence.md, "Reduced
//! settings").

use std::sync::atomic::AtomicBool;
use wingbeat::model::Variable;
use wingbeat::preset;
use wingbeat::study::results::{PointResult, Solution, StudyResults};
use wingbeat::study::run::{run_study, NoCheckpoints, RunControl};
use wingbeat::study::spec::StudySpec;

/// Reduced settings: 2 mesh points per variable, a coarse final resolution.
const SMALL: &[&str] = &[
    "mesh.points_per_variable=2",
    "resolution.elements=16",
    "resolution.timesteps=100",
];

/// The methods before the fast search.
const PREVIOUS: &[&str] = &[
    "search.derivatives=finite-difference",
    "search.qp=clarabel",
    "search.early_stop=false",
    "search.refinement=central",
    "search.warm_starts=final",
    "search.fd_warm_start=false",
    "search.kernel=reference",
];

/// The fast search: the active-set QP and early stopping (opt-in).
const FAST: &[&str] = &["search.qp=active-set", "search.early_stop=true"];

/// One study of each chapter-5 kind, one part each (parts dropped), a few points.
const STUDIES: &[(&str, &[&str])] = &[
    ("min-power-cruise", &["mesh.points_per_variable=3"]),
    ("cruise-speed-sweep", &["speeds=4,12,20"]),
    (
        "acceleration",
        &["speeds=12", "axes.acceleration_ms2=-2.4525,2.4525"],
    ),
    ("climb", &["speeds=12", "axes.descent_deg=-15,15"]),
];

/// Relative tolerance on the power of the global minimum and of each
/// family's best. Both methods stop the final refinement at the same
/// projected KKT residual (`KKT_TOLERANCE` = 1e-2 in scaled cost per scaled
/// variable, docs/model.md "SQP method"), and the minima lie in flat valleys: at these reduced settings the two end points
/// sit up to 3e-4 apart (scaled) and their powers up to 2e-5 apart, in
/// either direction (each method is sometimes the lower). 5e-5 is 2.5× that
/// spread and still 10× below the separation of the closest distinct
/// families here (5e-4, min-power-cruise's second and third). The issue's
/// 1e-5 is checked by hand at defaults (docs/performance.md).
const POWER_RTOL: f64 = 5e-5;

/// Tolerance on the global minimum's kinematics, in variables scaled by
/// their thesis Table 2 bounds (the rule).
const KINEMATICS_TOL: f64 = 1e-3;

fn run(study: &str, sets: &[&str], method: &[&str], threads: usize) -> StudyResults {
    let all: Vec<String> = SMALL
        .iter()
        .chain(sets)
        .chain(method)
        .map(|s| s.to_string())
        .collect();
    let spec =
        preset::study::build_without_parts(study, &all).unwrap_or_else(|e| panic!("{study}: {e}"));
    run_spec(&spec, threads)
}

/// Runs `spec` on `threads` workers.
fn run_spec(spec: &StudySpec, threads: usize) -> StudyResults {
    let pool = rayon::ThreadPoolBuilder::new().num_threads(threads);
    let never = AtomicBool::new(false);
    pool.build()
        .unwrap()
        .install(|| {
            let control = RunControl {
                progress: &|_| {},
                cancel: &never,
                checkpoints: &NoCheckpoints,
            };
            run_study(spec, &preset::bird::resolve, &control)
        })
        .unwrap_or_else(|e| panic!("{}: {e}", spec.name))
}

fn relative(a: f64, b: f64) -> f64 {
    (a - b).abs() / b.abs()
}

/// The largest difference in the kinematics of `a` and `b`, each variable
/// scaled by its Table 2 bounds.
fn kinematics_distance(a: &Solution, b: &Solution) -> f64 {
    let values = |s: &Solution| {
        [
            (Variable::SpeedMs, s.speed_ms),
            (Variable::FrequencyHz, s.frequency_hz),
            (Variable::ElevationDeg, s.elevation_deg),
            (Variable::PronationDeg, s.pronation_deg),
            (Variable::StrokePlaneDeg, s.stroke_plane_deg),
            (Variable::Extension, s.extension),
            (Variable::DownstrokeRatio, s.downstroke_ratio),
        ]
    };
    values(a)
        .iter()
        .zip(values(b))
        .map(|((v, x), (_, y))| {
            let (lo, hi) = v.default_bounds();
            (x - y).abs() / (hi - lo)
        })
        .fold(0.0, f64::max)
}

/// Where `fast` and `previous` disagree beyond the tolerances (empty if
/// they agree); prints the differences either way.
fn disagreements(study: &str, fast: &PointResult, previous: &PointResult) -> Vec<String> {
    let at = format!("{study} point {} {:?}", fast.index, fast.condition.axes);
    let (Some(f), Some(p)) = (&fast.global, &previous.global) else {
        return vec![format!("{at}: a global minimum is missing")];
    };
    let powers = |r: &PointResult| r.families.iter().map(|f| f.power_w).collect::<Vec<_>>();
    let (pf, pp) = (powers(fast), powers(previous));
    let global = (f.power_w - p.power_w) / p.power_w;
    let d = kinematics_distance(f, p);
    eprintln!("{at}: global ΔP/P = {global:.2e}, Δx = {d:.2e}; families {pf:?} vs {pp:?}");
    let mut wrong = Vec::new();
    if global.abs() > POWER_RTOL {
        wrong.push(format!(
            "{at}: global power {} W vs {} W",
            f.power_w, p.power_w
        ));
    }
    if d > KINEMATICS_TOL {
        wrong.push(format!("{at}: global kinematics differ by {d}"));
    }
    let same_family_powers = pf.len() == pp.len()
        && pf
            .iter()
            .zip(&pp)
            .all(|(a, b)| relative(*a, *b) <= POWER_RTOL);
    if !same_family_powers {
        wrong.push(format!("{at}: families {pf:?} W vs {pp:?} W"));
    }
    wrong
}

#[test]
fn the_default_and_the_fast_search_find_the_same_families_and_minima_as_the_previous_methods() {
    let mut wrong = Vec::new();
    for (study, sets) in STUDIES {
        let previous = run(study, sets, PREVIOUS, 2);
        for method in [&[][..], FAST] {
            let new = run(study, sets, method, 2);
            assert_eq!(new.points.len(), previous.points.len());
            for (n, p) in new.points.iter().zip(&previous.points) {
                wrong.extend(
                    disagreements(study, n, p)
                        .into_iter()
                        .map(|w| format!("{method:?}: {w}")),
                );
            }
        }
    }
    assert!(wrong.is_empty(), "{}", wrong.join("\n"));
}

#[test]
fn the_default_and_the_fast_search_are_bit_identical_for_one_and_two_threads() {
    for (study, sets) in &STUDIES[..2] {
        for method in [&[][..], FAST] {
            let one = run(study, sets, method, 1);
            let two = run(study, sets, method, 2);
            assert_eq!(
                serde_json::to_value(&one.points).unwrap(),
                serde_json::to_value(&two.points).unwrap(),
                "{study} {method:?}"
            );
        }
    }
}

/// The refinement by exact gradients finished with central differences
/// (`search.refinement=exact-then-central`, not the default) finds the same
/// families and minima as central differences throughout (the default),
/// both after the exact search, on these studies and settings; it does
/// not everywhere (extension-constrained, acceleration at −0.5 g:
/// docs/performance-evidence.md "The refinement").
#[test]
fn exact_then_central_refinement_finds_the_same_minima_as_central_differences() {
    let mut wrong = Vec::new();
    for (study, sets) in STUDIES {
        let method = |refinement| ["search.derivatives=exact", refinement];
        let new = run(
            study,
            sets,
            &method("search.refinement=exact-then-central"),
            2,
        );
        let old = run(study, sets, &method("search.refinement=central"), 2);
        assert_eq!(new.points.len(), old.points.len());
        for (n, o) in new.points.iter().zip(&old.points) {
            wrong.extend(disagreements(study, n, o));
        }
    }
    assert!(wrong.is_empty(), "{}", wrong.join("\n"));
}

/// The screened warm starts (`search.warm_starts=screened`, the default)
/// run at the final resolution the previous method's warm starts
/// (`final`) less those that end `QpFailed` at the search resolution, each
/// from the same start, so where those fail at the final resolution too
/// the solutions and families are the same, bit for bit; only the rejected
/// end points differ. Acceleration at ±0.5 g, where minima of other
/// accelerations end `QpFailed` (docs/performance-evidence.md "The warm starts").
#[test]
fn screened_warm_starts_find_the_same_solutions_as_final_resolution_warm_starts() {
    let sets = &["speeds=4,12", "axes.acceleration_ms2=-4.905,0,4.905"];
    let screened = run("acceleration", sets, &["search.warm_starts=screened"], 2);
    let final_only = run("acceleration", sets, &["search.warm_starts=final"], 2);
    assert_eq!(screened.points.len(), 6);
    let rejected = |r: &StudyResults| r.points.iter().map(|p| p.rejected.len()).sum::<usize>();
    assert!(
        rejected(&screened) < rejected(&final_only),
        "no warm start was screened out: the test no longer tests it"
    );
    for (s, f) in screened.points.iter().zip(&final_only.points) {
        let same = |r: &PointResult| {
            serde_json::to_value((&r.solutions, &r.families, &r.envelopes, &r.global)).unwrap()
        };
        assert_eq!(same(s), same(f), "point {} {:?}", s.index, s.condition.axes);
    }
}

/// Regression: with `search.derivatives=exact`, every start of the
/// downstroke-ratio study's "T_d free" point at 12 m/s (reduced settings)
/// ended unconverged on the kink of the power at T_d = 0.5 (one-sided
/// projected KKT residuals 0.35–0.44 against the 1e-2 tolerance), so the
/// point had no solution; finite differences found it only because one
/// start stopped 5e-7 below the kink, where its forward stencil straddled it
/// (docs/performance.md). Unconverged exact-derivative end points now get
/// a central-difference second opinion.
/// `search.warm_starts=new-minima` skips the final-resolution runs of warm
/// starts whose screen joined a minimum the point's refinement started
/// from; the rest run as screened runs them, and the search and the
/// refinement are the same. So it runs fewer final-resolution warm starts,
/// and no point's global minimum is lower than screened's: a skipped run
/// can only have ended lower in its minimum's flat valley
/// (docs/performance-evidence.md, "The warm starts").
#[test]
fn new_minima_warm_starts_skip_some_and_never_lower_a_global_minimum() {
    let sets = &["speeds=4,12", "axes.acceleration_ms2=-4.905,0,4.905"];
    let screened = run("acceleration", sets, &["search.warm_starts=screened"], 2);
    let new_minima = run("acceleration", sets, &["search.warm_starts=new-minima"], 2);
    let final_runs = |r: &StudyResults| {
        r.points
            .iter()
            .flat_map(|p| p.solutions.iter().chain(&p.rejected))
            .filter(|s| s.stage == "final")
            .count()
    };
    assert!(
        final_runs(&new_minima) < final_runs(&screened),
        "no warm start was skipped: the test no longer tests it"
    );
    for (n, s) in new_minima.points.iter().zip(&screened.points) {
        let (Some(n_global), Some(s_global)) = (&n.global, &s.global) else {
            assert_eq!(n.global.is_some(), s.global.is_some(), "point {}", n.index);
            continue;
        };
        assert!(
            n_global.cost >= s_global.cost,
            "point {} {:?}: new-minima {} below screened {}",
            n.index,
            n.condition.axes,
            n_global.cost,
            s_global.cost
        );
    }
}

#[test]
fn exact_search_left_the_downstroke_ratio_kink_minimum_without_a_solution() {
    let sets = &["speeds=12", "bounds.downstroke_ratio=0.3:0.7"];
    let exact = run("downstroke-ratio", sets, &["search.derivatives=exact"], 2);
    let finite = run(
        "downstroke-ratio",
        sets,
        &["search.derivatives=finite-difference"],
        2,
    );
    assert_eq!(exact.points.len(), 1);
    let wrong = disagreements("downstroke-ratio", &exact.points[0], &finite.points[0]);
    assert!(wrong.is_empty(), "{}", wrong.join("\n"));
}

/// Regression: early stopping (`search.early_stop=true`) within 0.01 (scaled) of a found minimum
/// lost one of the four families of climb's "climb to 90°, speed free"
/// point at −60° (2 mesh points per variable, the final resolution at its
/// default): the starts bound for the fourth family (E = 0.86, γ = −2.3°)
/// pass within 0.01 of the third (E = 0.79, γ on its bound) on their way
/// and were counted as joining it. Within 0.003 they run on
/// (`study::basin::BASIN_RADIUS`, docs/performance.md).
#[test]
fn early_stop_counted_the_starts_of_a_climb_family_as_joining_its_neighbour() {
    let climb_to_90_at_minus_60 = |method: &[&str]| {
        let sets: Vec<String> = ["mesh.points_per_variable=2"]
            .iter()
            .chain(method)
            .map(|s| s.to_string())
            .collect();
        let (mut spec, _) = preset::study::build("climb", None, &sets).unwrap();
        spec.parts.retain(|p| p.name == "climb to 90°, speed free");
        spec.parts[0].sets.push("axes.descent_deg=-60".into());
        run_spec(&spec, 2)
    };
    let costs = |r: &StudyResults| {
        assert_eq!(r.points.len(), 1);
        r.points[0]
            .families
            .iter()
            .map(|f| f.cost)
            .collect::<Vec<_>>()
    };
    let every = costs(&climb_to_90_at_minus_60(&["search.early_stop=false"]));
    let early = costs(&climb_to_90_at_minus_60(&["search.early_stop=true"]));
    assert_eq!(every.len(), 4, "the test no longer tests it: {every:?}");
    assert_eq!(early.len(), 4, "{early:?} vs {every:?}");
}
