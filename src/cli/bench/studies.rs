//! `wingbeat bench studies`: every built-in optimisation study at reduced
//! settings ([`REDUCED`]), each one's wall time and model evaluations, and
//! with `--compare` the same studies with the search methods before
//! issue 16 ([`SearchMethod::previous`]) side by side in one run
//! (docs/performance.md).

use serde::Serialize;
use std::time::Instant;

use super::super::error::{CliError, CliResult};
use super::super::output::print_json;
use super::BenchArgs;
use crate::study::method::SearchMethod;
use crate::study::results::StudyResults;
use crate::study::run::{run_study, NoCheckpoints, ProgressUpdate, RunControl};

/// The reduced settings: 2 mesh points per free variable (32 or 64 starts
/// per point instead of 1024 or 4096), every part and point of the study,
/// the default search (8 × 64) and final (32 × 400) resolutions.
pub const REDUCED: &[&str] = &["mesh.points_per_variable=2"];

/// One study's run.
#[derive(Debug, Serialize)]
struct Measured {
    wall_s: f64,
    points: usize,
    starts: usize,
    /// Model evaluations of the search, over every start.
    search_evaluations: usize,
    /// Exact gradients of the search.
    search_gradients: usize,
    evaluations_per_start: f64,
    /// Families summed over the points.
    families: usize,
    /// The lowest global cost over the points (the study's cost units).
    best_cost: Option<f64>,
}

/// One row of the benchmark.
#[derive(Debug, Serialize)]
struct Row {
    study: String,
    #[serde(flatten)]
    measured: Measured,
    /// The same study with the previous search methods (`--compare`).
    #[serde(skip_serializing_if = "Option::is_none")]
    previous: Option<Measured>,
    /// Previous wall time over this one.
    #[serde(skip_serializing_if = "Option::is_none")]
    speedup: Option<f64>,
}

fn measure(name: &str, search: SearchMethod) -> CliResult<Measured> {
    let sets: Vec<String> = REDUCED.iter().map(|s| s.to_string()).collect();
    let (mut spec, _) = crate::preset::study::build(name, None, &sets)
        .map_err(|e| CliError::Failure(e.to_string()))?;
    spec.search = search;
    let cancel = std::sync::atomic::AtomicBool::new(false);
    let quiet = |_: ProgressUpdate| {};
    let control = RunControl {
        cancel: &cancel,
        progress: &quiet,
        checkpoints: &NoCheckpoints,
    };
    let t = Instant::now();
    let results = run_study(&spec, &crate::preset::bird::resolve, &control)
        .map_err(|e| CliError::Failure(format!("{name}: {e}")))?;
    Ok(summarise(&results, t.elapsed().as_secs_f64()))
}

fn summarise(results: &StudyResults, wall_s: f64) -> Measured {
    let points = &results.points;
    let starts: usize = points.iter().map(|p| p.starts.total).sum();
    let search_evaluations: usize = points.iter().map(|p| p.starts.evaluations).sum();
    Measured {
        wall_s,
        points: points.len(),
        starts,
        search_evaluations,
        search_gradients: points.iter().map(|p| p.starts.gradients).sum(),
        evaluations_per_start: search_evaluations as f64 / starts.max(1) as f64,
        families: points.iter().map(|p| p.families.len()).sum(),
        best_cost: points
            .iter()
            .filter_map(|p| p.global.as_ref().map(|g| g.cost))
            .reduce(f64::min),
    }
}

/// Run `wingbeat bench studies`.
pub fn bench_studies(args: &BenchArgs, search: SearchMethod) -> CliResult {
    let known: Vec<String> = crate::preset::study::list()
        .into_iter()
        .map(|(name, _, _)| name)
        .collect();
    if let Some(unknown) = args.only.iter().find(|n| !known.contains(n)) {
        return Err(CliError::BadInput(format!(
            "--only {unknown}: not an optimisation study (allowed: {})",
            known.join(", ")
        )));
    }
    let names: Vec<&String> = known
        .iter()
        .filter(|n| args.only.is_empty() || args.only.contains(n))
        .collect();
    let threads = rayon::current_num_threads();
    if !args.json {
        println!(
            "bench studies at {}{} on {threads} threads",
            REDUCED.join(" "),
            super::methods_named(&args.set)
        );
    }
    let mut rows = Vec::new();
    for name in names {
        let measured = measure(name, search)?;
        let previous = if args.compare {
            Some(measure(name, SearchMethod::previous())?)
        } else {
            None
        };
        let row = Row {
            study: name.clone(),
            speedup: previous.as_ref().map(|p| p.wall_s / measured.wall_s),
            measured,
            previous,
        };
        if !args.json {
            print_row(&row);
        }
        rows.push(row);
    }
    if args.json {
        print_json(&serde_json::json!({
            "benchmark": "studies",
            "settings": REDUCED,
            "threads": threads,
            "search": search,
            "studies": rows,
        }))
    } else {
        let total: f64 = rows.iter().map(|r| r.measured.wall_s).sum();
        println!("total {total:.1} s");
        Ok(())
    }
}

fn print_row(row: &Row) {
    let m = &row.measured;
    print!(
        "{:<24} {:>7.1} s  {:>3} points  {:>6} starts  {:>6.1} evaluations/start  {:>3} families",
        row.study, m.wall_s, m.points, m.starts, m.evaluations_per_start, m.families
    );
    match (&row.previous, row.speedup) {
        (Some(p), Some(s)) => println!(
            "  | previous {:>7.1} s  {:>6.1} evaluations/start  {:>3} families  speed-up {s:.2}×",
            p.wall_s, p.evaluations_per_start, p.families
        ),
        _ => println!(),
    }
}
