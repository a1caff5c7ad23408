//! The optimiser on the flight problem: every reported solution re-checked
//! through the model, and the thesis's qualitative §5.1 result.

use std::sync::atomic::AtomicBool;
use wingbeat::model::{EvalOptions, FlightCondition, Kinematics, WingModel};
use wingbeat::preset;
use wingbeat::study::run::{run_study, NoCheckpoints, RunControl};

fn small(study: &str, sets: &[(&str, &str)]) -> wingbeat::study::results::StudyResults {
    let mut spec = preset::study::load(study).unwrap();
    for (k, v) in sets {
        spec.set(k, v).unwrap();
    }
    spec.validate().unwrap();
    let resolve = preset::bird::resolve;
    let cancel = AtomicBool::new(false);
    let quiet = |_| {};
    let control = RunControl {
        cancel: &cancel,
        progress: &quiet,
        checkpoints: &NoCheckpoints,
    };
    run_study(&spec, &resolve, &control).unwrap()
}

#[test]
fn every_solution_satisfies_the_balance_when_re_evaluated() {
    let r = small("min-power-cruise", &[("mesh.points_per_variable", "2")]);
    let bird = preset::bird::load(&r.settings.bird).unwrap();
    let model = WingModel::new(&bird, r.settings.resolution).unwrap();
    let weight = bird.weight_n();
    let mut checked = 0;
    for p in &r.points {
        for s in &p.solutions {
            let k = Kinematics {
                frequency_hz: s.frequency_hz,
                elevation_deg: s.elevation_deg,
                pronation_deg: s.pronation_deg,
                stroke_plane_deg: s.stroke_plane_deg,
                extension: s.extension,
                downstroke_ratio: s.downstroke_ratio,
            };
            let e = model
                .evaluate(
                    &k,
                    &FlightCondition::level(s.speed_ms),
                    &EvalOptions::default(),
                )
                .unwrap();
            assert!(e.converged);
            assert!(
                e.fx_residual_n().abs() <= 1e-5 * weight * 1.01,
                "{}: fx {}",
                s.id,
                e.fx_residual_n()
            );
            assert!(
                e.fz_residual_n().abs() <= 1e-5 * weight * 1.01,
                "{}: fz {}",
                s.id,
                e.fz_residual_n()
            );
            assert!(
                (e.power_w - s.power_w).abs() < 1e-6 * s.power_w,
                "{}: power",
                s.id
            );
            checked += 1;
        }
    }
    assert!(checked >= 1);
}

#[test]
fn minimum_power_cruise_resembles_thesis_table4() {
    // Thesis §5.1 / Table 4: the global minimum cruises near 12 m/s with a
    // partially retracted upstroke (E ≈ 0.4), a stroke plane of about −15°
    // and an elevation amplitude of about 55°, at roughly 20 W per wing.
    let r = small("min-power-cruise", &[("mesh.points_per_variable", "2")]);
    let g = r.points[0].global.as_ref().expect("a global minimum");
    assert!((10.0..14.0).contains(&g.speed_ms), "V = {}", g.speed_ms);
    assert!((0.2..0.7).contains(&g.extension), "E = {}", g.extension);
    assert!(
        (-25.0..-8.0).contains(&g.stroke_plane_deg),
        "γ = {}",
        g.stroke_plane_deg
    );
    assert!(
        (40.0..65.0).contains(&g.elevation_deg),
        "Φ = {}",
        g.elevation_deg
    );
    assert!(
        (17.0..26.0).contains(&g.power_per_wing_w),
        "P = {}",
        g.power_per_wing_w
    );
}

/// The refine stage reports its own progress: first every point's
/// refinement, then every point's warm starts, each count rising by one to
/// the number of points, while the search's count stays complete.
#[test]
fn the_refine_stage_reports_points_refined_then_warm_started() {
    use std::sync::Mutex;
    use wingbeat::session::StageProgress;
    use wingbeat::study::run::{ProgressUpdate, RefineProgress};
    let mut spec = preset::study::load("cruise-speed-sweep").unwrap();
    for (k, v) in [
        ("mesh.points_per_variable", "2"),
        ("speeds", "8:12:4"),
        ("resolution.elements", "8"),
        ("resolution.timesteps", "64"),
    ] {
        spec.set(k, v).unwrap();
    }
    spec.validate().unwrap();
    let updates: Mutex<Vec<ProgressUpdate>> = Mutex::default();
    let record = |u: ProgressUpdate| updates.lock().unwrap().push(u);
    let cancel = AtomicBool::new(false);
    let control = RunControl {
        cancel: &cancel,
        progress: &record,
        checkpoints: &NoCheckpoints,
    };
    let r = run_study(&spec, &preset::bird::resolve, &control).unwrap();
    let points = r.points.len();
    assert_eq!(points, 2);
    let updates = updates.into_inner().unwrap();
    let starts = updates.last().unwrap().total;
    let refine: Vec<RefineProgress> = updates
        .iter()
        .filter(|u| u.stage == "refine")
        .map(|u| {
            assert_eq!((u.done, u.total), (starts, starts), "{u:?}");
            u.refine.expect("a refine update carries its progress")
        })
        .collect();
    let expected: Vec<RefineProgress> = (0..=2 * points)
        .map(|n| RefineProgress {
            refined: n.min(points),
            warm_started: n.saturating_sub(points),
            points,
        })
        .collect();
    assert_eq!(refine, expected);
    assert_eq!(StageProgress::from(*refine.last().unwrap()).fraction(), 1.0);
    assert!(updates
        .iter()
        .filter(|u| u.stage != "refine")
        .all(|u| u.refine.is_none()));
    assert_eq!(updates.last().unwrap().stage, "done");
}
