//! `wingbeat bench`: measured speed on this machine (a benchmark, not a test).

use clap::{Args, ValueEnum};
use serde_json::json;
use std::time::{Duration, Instant};

use super::error::{CliError, CliResult};
use super::output::print_json;
use crate::model::{Bird, EvalOptions, FlightCondition, Kinematics, Resolution, WingModel};
use crate::study::error::SetError;
use crate::study::method::SearchMethod;
use crate::study::wake_study::WakeControl;

mod studies;

/// What to benchmark.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum BenchTarget {
    /// One 32 × 400 inverse dynamic evaluation on one thread.
    Eval,
    /// The `min-power-cruise` study at its defaults, on all threads.
    Optimise,
    /// The wake of `wake-min-power-cruise` at its defaults (wake and field
    /// planes only, for the thesis's Table 4 minimum-power wingbeat).
    Wake,
    /// Parallel efficiency of a sweep: `cruise-speed-sweep` at 5 speeds
    /// (k = 3) on all threads against the same 5 points run one by one on
    /// one thread each.
    Sweep,
    /// Every optimisation study at reduced settings (2 mesh points per
    /// variable): wall time and model evaluations of each.
    Studies,
}

/// Arguments of `wingbeat bench`.
#[derive(Debug, Args)]
pub struct BenchArgs {
    /// Which benchmark (default: eval).
    #[arg(value_enum, default_value = "eval")]
    pub target: BenchTarget,
    /// Print one JSON document.
    #[arg(long)]
    pub json: bool,
    /// Seconds to spend measuring (eval only), 0.1–600.
    #[arg(long, default_value_t = 3.0)]
    pub seconds: f64,
    /// Optimise and studies: also run with the search methods before the
    /// fast search (finite differences, Clarabel, no early stopping) and
    /// print the speed-up, side by side in one run.
    #[arg(long)]
    pub compare: bool,
    /// Studies: only this study (repeatable; default every optimisation study).
    #[arg(long, value_name = "STUDY")]
    pub only: Vec<String>,
    /// Optimise and studies: a search method for the measured run, e.g.
    /// `--set search.qp=active-set --set search.early_stop=true` (repeatable;
    /// `--compare` still runs the previous methods).
    #[arg(long = "set", value_name = "search.KEY=VALUE")]
    pub set: Vec<String>,
}

/// Run `wingbeat bench`.
pub fn run(args: &BenchArgs) -> CliResult {
    if !(args.seconds.is_finite() && (0.1..=600.0).contains(&args.seconds)) {
        return Err(CliError::BadInput(format!(
            "--seconds {} is out of range (allowed: 0.1 ≤ --seconds ≤ 600)",
            args.seconds
        )));
    }
    let takes_methods = matches!(args.target, BenchTarget::Optimise | BenchTarget::Studies);
    if !args.set.is_empty() && !takes_methods {
        return Err(CliError::BadInput(format!(
            "--set {}: only `bench optimise` and `bench studies` take search methods",
            args.set[0]
        )));
    }
    let search = search_methods(&args.set)?;
    match args.target {
        BenchTarget::Eval => bench_eval(args),
        BenchTarget::Optimise => bench_optimise(args, search),
        BenchTarget::Wake => bench_wake(args),
        BenchTarget::Sweep => bench_sweep(args),
        BenchTarget::Studies => studies::bench_studies(args, search),
    }
}

fn bench_eval(args: &BenchArgs) -> CliResult {
    let model = WingModel::new(&Bird::pigeon(), Resolution::default())
        .map_err(|e| CliError::Failure(e.to_string()))?;
    let kin = Kinematics::TABLE_4;
    let cond = FlightCondition::level(12.1);
    let options = EvalOptions::default();
    let once = || {
        model
            .evaluate(&kin, &cond, &options)
            .expect("valid benchmark inputs")
    };
    let sample = once();
    // Batches of evaluations; report the median batch (robust to other load).
    let budget = Duration::from_secs_f64(args.seconds);
    let start = Instant::now();
    let mut batch_means = Vec::new();
    let batch = 20;
    while start.elapsed() < budget || batch_means.len() < 5 {
        let t = Instant::now();
        for _ in 0..batch {
            std::hint::black_box(once());
        }
        batch_means.push(t.elapsed().as_secs_f64() * 1e6 / batch as f64);
    }
    batch_means.sort_by(f64::total_cmp);
    let median = batch_means[batch_means.len() / 2];
    let best = batch_means[0];
    let evaluations = batch_means.len() * batch;
    if args.json {
        print_json(&json!({
            "benchmark": "eval",
            "eval_us": median,
            "eval_us_best": best,
            "evaluations": evaluations,
            "elements": 32,
            "timesteps": 400,
            "momentum_passes": sample.momentum_passes,
            "threads": 1,
            "workload": "pigeon, thesis Table 4 kinematics, V = 12.1 m/s, full model",
        }))
    } else {
        outln!(
            "eval: {median:.1} µs per 32 × 400 evaluation (median of {} batches, best {best:.1} µs; {} momentum passes each; one thread)",
            batch_means.len(),
            sample.momentum_passes
        )?;
        Ok(())
    }
}

/// `min-power-cruise` at its defaults with `search`: its results and wall
/// time.
fn optimise_once(
    search: SearchMethod,
    label: &str,
) -> CliResult<(crate::study::results::StudyResults, f64)> {
    use crate::study::run::{run_study, NoCheckpoints, RunControl};
    use std::sync::atomic::AtomicBool;
    let mut spec = crate::preset::study::load("min-power-cruise")?;
    spec.search = search;
    let resolve = crate::preset::bird::resolve;
    let cancel = AtomicBool::new(false);
    let display = super::progress::ProgressDisplay::new(label);
    let report = |u: crate::study::run::ProgressUpdate| display.update(&u);
    let control = RunControl {
        cancel: &cancel,
        progress: &report,
        checkpoints: &NoCheckpoints,
    };
    let t = Instant::now();
    let results =
        run_study(&spec, &resolve, &control).map_err(|e| CliError::Failure(e.to_string()))?;
    let wall = t.elapsed().as_secs_f64();
    display.finish();
    Ok((results, wall))
}

fn bench_optimise(args: &BenchArgs, search: SearchMethod) -> CliResult {
    let (results, wall) = optimise_once(search, "bench optimise")?;
    let previous = if args.compare {
        Some(optimise_once(
            SearchMethod::previous(),
            "bench optimise (previous methods)",
        )?)
    } else {
        None
    };
    let p = &results.points[0];
    let threads = rayon::current_num_threads();
    let per_start = |r: &crate::study::results::StudyResults| {
        let s = &r.points[0].starts;
        s.evaluations as f64 / s.total.max(1) as f64
    };
    let previous_json = previous.as_ref().map(|(r, w)| {
        let q = &r.points[0];
        json!({
            "wall_s": w,
            "converged_starts": q.starts.converged,
            "families": q.families.len(),
            "global_power_w": q.global.as_ref().map(|g| g.power_w),
            "search_evaluations_per_start": per_start(r),
        })
    });
    if args.json {
        print_json(&json!({
            "benchmark": "optimise",
            "wall_s": wall,
            "threads": threads,
            "starts": p.starts.total,
            "converged_starts": p.starts.converged,
            "solutions": p.solutions.len(),
            "families": p.families.len(),
            "global_power_w": p.global.as_ref().map(|g| g.power_w),
            "search_evaluations_per_start": per_start(&results),
            "search_gradients": p.starts.gradients,
            "previous": previous_json,
            "speedup": previous.as_ref().map(|(_, w)| w / wall),
            "search": search,
            "workload": "min-power-cruise at defaults (4096 starts, search 8 × 64, solutions 32 × 400)",
        }))
    } else {
        outln!(
            "optimise: min-power-cruise{} in {wall:.1} s on {threads} threads ({} starts, {} converged, {:.1} evaluations per start; {} solutions in {} families)",
            methods_named(&args.set),
            p.starts.total,
            p.starts.converged,
            per_start(&results),
            p.solutions.len(),
            p.families.len()
        )?;
        if let Some((r, w)) = &previous {
            let q = &r.points[0];
            outln!(
                "previous methods: {w:.1} s ({} converged, {:.1} evaluations per start; {} families); speed-up {:.2}×",
                q.starts.converged,
                per_start(r),
                q.families.len(),
                w / wall
            )?;
        }
        Ok(())
    }
}

/// The defaults with each `--set search.KEY=VALUE` applied in order; any
/// other key is bad input naming the search keys.
fn search_methods(sets: &[String]) -> CliResult<SearchMethod> {
    let valid = || {
        SearchMethod::keys()
            .map(|(key, values)| format!("{key} ({values})"))
            .to_vec()
    };
    let mut method = SearchMethod::default();
    let overrides = crate::preset::any::parse_overrides(None, sets, valid)
        .map_err(|e| CliError::BadInput(e.to_string()))?;
    let pairs: Vec<(&str, &str)> = overrides
        .iter()
        .map(|o| (o.key.as_str(), o.value.as_str()))
        .collect();
    SearchMethod::check_order(&pairs).map_err(|e| CliError::BadInput(e.to_string()))?;
    for o in overrides {
        let known = method
            .set(&o.key, &o.value)
            .map_err(|e| CliError::BadInput(e.to_string()))?;
        if !known {
            return Err(CliError::BadInput(
                SetError::UnknownKey {
                    key: o.key,
                    scope: " for a benchmark".into(),
                    valid: valid().join(", "),
                }
                .to_string(),
            ));
        }
    }
    Ok(method)
}

/// ` with search.KEY=VALUE …` for a run with `--set` methods, else empty.
fn methods_named(sets: &[String]) -> String {
    if sets.is_empty() {
        String::new()
    } else {
        format!(" with {}", sets.join(" "))
    }
}

fn bench_wake(args: &BenchArgs) -> CliResult {
    let spec = crate::preset::wake::load("wake-min-power-cruise")?;
    let bird = Bird::pigeon();
    let kin = Kinematics::TABLE_4;
    let cond = FlightCondition::level(12.1);
    let t = Instant::now();
    let case = spec
        .case(
            "table4".into(),
            &bird,
            &kin,
            &cond,
            &spec.settings,
            WakeControl {
                progress: &|_, _| {},
                cancel: &std::sync::atomic::AtomicBool::new(false),
            },
        )
        .map_err(|e| CliError::Failure(format!("wake: {e}")))?;
    let wall = t.elapsed().as_secs_f64();
    let threads = rayon::current_num_threads();
    if args.json {
        print_json(&json!({
            "benchmark": "wake",
            "wall_s": wall,
            "threads": threads,
            "markers": case.wake.markers.len(),
            "field_planes": case.fields.len(),
            "workload": "wake-min-power-cruise settings (K = 8, 20 releases and 400 steps per beat, 3 beats, fields) for the thesis Table 4 wingbeat",
        }))
    } else {
        outln!(
            "wake: {wall:.2} s on {threads} threads ({} markers, {} field planes)",
            case.wake.markers.len(),
            case.fields.len()
        )?;
        Ok(())
    }
}

fn bench_sweep(args: &BenchArgs) -> CliResult {
    use crate::study::run::{run_study, NoCheckpoints, RunControl};
    use std::sync::atomic::AtomicBool;
    let speeds = ["4", "8", "12", "16", "20"];
    let resolve = crate::preset::bird::resolve;
    let cancel = AtomicBool::new(false);
    let quiet = |_: crate::study::run::ProgressUpdate| {};
    let control = RunControl {
        cancel: &cancel,
        progress: &quiet,
        checkpoints: &NoCheckpoints,
    };
    let run = |speeds: &str, threads: Option<usize>| -> CliResult<f64> {
        let sets = vec![
            format!("speeds={speeds}"),
            "mesh.points_per_variable=3".to_string(),
        ];
        let (spec, _) = crate::preset::study::build("cruise-speed-sweep", None, &sets)
            .map_err(|e| CliError::Failure(e.to_string()))?;
        let mut b = rayon::ThreadPoolBuilder::new();
        if let Some(t) = threads {
            b = b.num_threads(t);
        }
        let pool = b.build().map_err(|e| CliError::Failure(e.to_string()))?;
        let t = Instant::now();
        pool.install(|| run_study(&spec, &resolve, &control))
            .map_err(|e| CliError::Failure(e.to_string()))?;
        Ok(t.elapsed().as_secs_f64())
    };
    let singles: Vec<f64> = speeds
        .iter()
        .map(|v| run(v, Some(1)))
        .collect::<CliResult<_>>()?;
    let single_total: f64 = singles.iter().sum();
    let sweep = run(&speeds.join(","), None)?;
    let threads = rayon::current_num_threads();
    let speedup = single_total / sweep;
    if args.json {
        print_json(&json!({
            "benchmark": "sweep",
            "points": speeds.len(),
            "single_point_wall_s": singles,
            "single_points_total_s": single_total,
            "sweep_wall_s": sweep,
            "threads": threads,
            "speedup": speedup,
            "target_speedup": 1.8,
            "workload": "cruise-speed-sweep at 4, 8, 12, 16, 20 m/s with k = 3 (243 starts per point); singles on one thread each",
        }))
    } else {
        outln!(
            "sweep: {} points in {sweep:.1} s on {threads} threads; one by one on one thread {single_total:.1} s; speedup {speedup:.2} (target ≥ 1.8)",
            speeds.len()
        )?;
        Ok(())
    }
}
