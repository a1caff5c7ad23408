//! Every chapter-5 optimisation study at reduced settings, asserting the
//! qualitative result it exists to show (thesis chapter 6).

use std::sync::atomic::AtomicBool;
use wingbeat::preset;
use wingbeat::study::results::{PointResult, Solution, StudyResults};
use wingbeat::study::run::{run_study, NoCheckpoints, RunControl};

/// Small settings every test shares: 2 mesh points per variable, a coarse
/// final resolution (the qualitative results do not depend on it).
const SMALL: &[&str] = &[
    "mesh.points_per_variable=2",
    "resolution.elements=16",
    "resolution.timesteps=100",
];

fn run(study: &str, sets: &[&str]) -> StudyResults {
    let all: Vec<String> = SMALL.iter().chain(sets).map(|s| s.to_string()).collect();
    let (spec, _) =
        preset::study::build(study, None, &all).unwrap_or_else(|e| panic!("{study}: {e}"));
    run_spec(&spec)
}

/// One condition of a study with parts: its parts dropped, then `sets`
/// (`preset::study::build_without_parts`).
fn run_one_part(study: &str, sets: &[&str]) -> StudyResults {
    let all: Vec<String> = SMALL.iter().chain(sets).map(|s| s.to_string()).collect();
    let spec =
        preset::study::build_without_parts(study, &all).unwrap_or_else(|e| panic!("{study}: {e}"));
    run_spec(&spec)
}

fn run_spec(spec: &wingbeat::study::spec::StudySpec) -> StudyResults {
    let resolve = preset::bird::resolve;
    let cancel = AtomicBool::new(false);
    let quiet = |_| {};
    let control = RunControl {
        cancel: &cancel,
        progress: &quiet,
        checkpoints: &NoCheckpoints,
    };
    run_study(spec, &resolve, &control).unwrap()
}

fn global(p: &PointResult) -> &Solution {
    p.global
        .as_ref()
        .unwrap_or_else(|| panic!("no solution at point {} {:?}", p.index, p.condition))
}

/// The global minimum at `speed` in the group whose part or axes mention `label`.
fn at<'a>(r: &'a StudyResults, label: &str, speed: f64) -> &'a Solution {
    let p = r
        .points
        .iter()
        .find(|p| {
            let tag = format!("{} {:?}", p.condition.part, p.condition.axes);
            tag.contains(label)
                && p.condition
                    .speed_ms
                    .is_none_or(|v| (v - speed).abs() < 1e-9)
        })
        .unwrap_or_else(|| panic!("no point `{label}` at {speed} m/s"));
    global(p)
}

#[test]
fn retraction_saves_power_at_speed_and_costs_power_in_hover() {
    // §5.2.8, Fig 41: in hover the extended wing is cheaper than the retracted
    // one; in forward flight E = 1 costs more and E = 0 is optimal at speed.
    let r = run("extension-constrained", &["speeds=0,12,20"]);
    assert!(at(&r, "E = 1", 0.0).power_w < 0.95 * at(&r, "E = 0", 0.0).power_w);
    assert!(at(&r, "E = 1", 12.0).power_w > 1.05 * at(&r, "E free", 12.0).power_w);
    assert!(at(&r, "E = 1", 20.0).power_w > 1.2 * at(&r, "E = 0", 20.0).power_w);
    assert!(
        at(&r, "E free", 20.0).extension < 0.1,
        "fully retracted upstroke at 20 m/s"
    );
    assert!(r.summary["headline"]["per_speed"].as_array().unwrap().len() == 3);
}

#[test]
fn raising_cl45_lowers_flapping_velocity_and_power() {
    // §5.2.7, Figs 38–39.
    let r = run(
        "lift-coefficient",
        &["speeds=4,12,20", "axes.aero.cl45=1.6,2.4"],
    );
    let h = &r.summary["headline"];
    assert_eq!(h["flapping_velocity_decreases_with_cl45"], true, "{h}");
    assert_eq!(h["power_decreases_with_cl45"], true, "{h}");
    for v in [4.0, 12.0, 20.0] {
        assert!(at(&r, "2.4", v).power_w < at(&r, "1.6", v).power_w);
    }
}

#[test]
fn at_the_minimum_power_speed_kinematics_barely_depend_on_the_elevation_bound() {
    // §5.2.1, Table 6: the bound binds in hover, hardly at V_mp.
    let r = run(
        "elevation-bound",
        &["speeds=0,12", "axes.bounds.elevation_deg=0:65,0:85"],
    );
    let (h65, h85) = (at(&r, "0:65", 0.0), at(&r, "0:85", 0.0));
    assert!(
        (h65.elevation_deg - 65.0).abs() < 0.5 && h85.elevation_deg > 75.0,
        "hover Φ at the bound"
    );
    let (c65, c85) = (at(&r, "0:65", 12.0), at(&r, "0:85", 12.0));
    assert!(
        (c65.elevation_deg - c85.elevation_deg).abs() < 3.0,
        "{} vs {}",
        c65.elevation_deg,
        c85.elevation_deg
    );
    assert!((c65.power_w - c85.power_w).abs() < 0.01 * c65.power_w);
}

#[test]
fn a_free_downstroke_ratio_saves_little_power() {
    // §5.2.7: T_d free reduces power by only ~2 % around V_mp.
    let r = run("downstroke-ratio", &["speeds=12"]);
    let fixed = at(&r, "T_d = 0.5", 12.0);
    let free = at(&r, "T_d free", 12.0);
    assert!(free.power_w <= fixed.power_w * (1.0 + 1e-6));
    assert!(free.power_w > 0.9 * fixed.power_w, "saving under 10 %");
    assert!((0.3..=0.7).contains(&free.downstroke_ratio));
}

#[test]
fn heavier_birds_beat_more_slowly_at_a_similar_advance_ratio() {
    // §5.3.2, Table 8 and Fig 44.
    let r = run("scale", &["axes.bird=mass:0.1,mass:1", "axes.cost=power"]);
    let (light, heavy) = (at(&r, "mass:0.1", 0.0), at(&r, "mass:1", 0.0));
    assert!(
        heavy.frequency_hz < 0.9 * light.frequency_hz,
        "{} vs {}",
        heavy.frequency_hz,
        light.frequency_hz
    );
    let (a, b) = (light.advance_ratio.unwrap(), heavy.advance_ratio.unwrap());
    assert!(a.max(b) / a.min(b) < 1.5, "advance ratios {a} and {b}");
    assert!(heavy.speed_ms > light.speed_ms);
}

#[test]
fn power_loading_is_reported_per_bird_and_wing_loading() {
    // §5.3.3, Figs 46–47.
    let r = run("scale-speed", &["speeds=8,14", "axes.bird=mass:0.1,mass:1"]);
    let birds = r.summary["headline"]["per_bird"].as_array().unwrap();
    assert_eq!(birds.len(), 2);
    for b in birds {
        assert!(b["max_power_loading_n_per_w"].as_f64().unwrap() > 0.0);
        assert!(b["wing_loading_n_m2"].as_f64().unwrap() > 0.0);
    }
    let wl = |i: usize| birds[i]["wing_loading_n_m2"].as_f64().unwrap();
    assert!(wl(1) > wl(0), "wing loading grows with mass");
}

#[test]
fn acceleration_tilts_the_stroke_plane_at_4_ms_and_retracts_the_upstroke_at_12_ms() {
    // §5.4.1, Fig 49: at 4 m/s the stroke-plane angle increases with
    // acceleration. (At 12 m/s, Fig 48, the global minimum changes family
    // between 0 and +0.25 g, to a retracted upstroke with Φ on its bound and
    // γ below level flight's; within that family γ rises: docs/studies.md.)
    let r = run_one_part(
        "acceleration",
        &["speeds=4", "axes.acceleration_ms2=-2.4525,0,2.4525"],
    );
    assert_eq!(r.points.len(), 3);
    let gamma: Vec<f64> = r
        .points
        .iter()
        .map(|p| global(p).stroke_plane_deg)
        .collect();
    assert!(gamma[0] < gamma[1] && gamma[1] < gamma[2], "γ = {gamma:?}");
    let power: Vec<f64> = r.points.iter().map(|p| global(p).power_w).collect();
    assert!(power[2] > power[1], "accelerating costs power");
    // §5.4.1: at 12 m/s acceleration goes with more upstroke retraction
    // (a smaller extension E).
    let fast = run_one_part(
        "acceleration",
        &["speeds=12", "axes.acceleration_ms2=-2.4525,0,2.4525"],
    );
    let extension: Vec<f64> = fast.points.iter().map(|p| global(p).extension).collect();
    assert!(
        extension[0] > extension[1] && extension[1] > extension[2],
        "E = {extension:?}"
    );
}

#[test]
fn climbing_at_a_shallow_angle_flies_like_acceleration_and_costs_power() {
    // §5.5.2: climbing at a shallow angle is equivalent to accelerating
    // (eq 7: 15° needs g sin 15° = 0.259 g along the path, with cos 15° =
    // 0.966 of the weight), so the kinematics of a 15° climb resemble those
    // of +0.25 g (Figs 51, 54), with a greater elevation amplitude than
    // level flight; climbing costs power and descending saves it.
    let r = run_one_part(
        "climb",
        &[
            "speeds=12",
            "axes.descent_deg=-15,0,15",
            "bounds.stroke_plane_deg=-90:0",
        ],
    );
    assert_eq!(r.points.len(), 3);
    let g: Vec<&Solution> = r.points.iter().map(global).collect();
    assert!(g[0].power_w > g[1].power_w && g[1].power_w > g[2].power_w);
    assert!(
        g[0].elevation_deg > g[1].elevation_deg,
        "climb raises Φ: {} vs {}",
        g[0].elevation_deg,
        g[1].elevation_deg
    );
    let accelerating = run_one_part(
        "acceleration",
        &["speeds=12", "axes.acceleration_ms2=2.4525"],
    );
    let a = global(&accelerating.points[0]);
    let climb = g[0];
    // Bounds: 0.259 g against 0.25 g and 3.4 % less lift differ by a few
    // per cent in force, so a few per cent in f and power and a few degrees.
    assert!(
        (climb.frequency_hz - a.frequency_hz).abs() < 0.05 * a.frequency_hz
            && (climb.elevation_deg - a.elevation_deg).abs() < 5.0
            && (climb.stroke_plane_deg - a.stroke_plane_deg).abs() < 5.0
            && (climb.power_w - a.power_w).abs() < 0.05 * a.power_w,
        "climb 15° {climb:?} against +0.25 g {a:?}"
    );
    let h = &r.summary["headline"];
    assert!(
        h["min_cost_of_vertical_transport"]["climb_angle_deg"]
            .as_f64()
            .unwrap()
            > 0.0
    );
}

#[test]
fn longer_wings_and_higher_cl45_lower_the_optimised_power() {
    // §4.3.5, Fig 25.
    let r = run("optimised-sensitivity", &[]);
    let by = |label: &str| at(&r, label, 0.0).power_w;
    assert!(by("0.384") < by("0.32") && by("0.32") < by("0.256"));
    assert!(by("1.92") < by("1.6") && by("1.6") < by("1.28"));
}

#[test]
fn envelopes_nest_and_hold_the_global_minimum() {
    // §5.2.2, Fig 34.
    let r = run("envelopes", &["speeds=12"]);
    let p = &r.points[0];
    let g = global(p);
    assert_eq!(p.envelopes.len(), 3);
    for e in &p.envelopes {
        let [lo, hi] = e.ranges["frequency_hz"];
        assert!(lo <= g.frequency_hz && g.frequency_hz <= hi);
    }
    assert!(p.envelopes[0].members.len() <= p.envelopes[1].members.len());
    assert!(p.envelopes[1].members.len() <= p.envelopes[2].members.len());
    assert!(r
        .tables
        .iter()
        .any(|t| t.name == "envelopes" && !t.rows.is_empty()));
}
