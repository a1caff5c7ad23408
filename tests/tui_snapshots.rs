//! Snapshot tests of every workbench screen at 80 × 24 and 120 × 40, on
//! fixture sessions with a fixed clock (ratatui `TestBackend` + insta;
//! snapshots in `tests/snapshots/`).

mod tui_support;

use crossterm::event::KeyCode;
use tui_support::*;
use wingbeat::tui::{App, Clock, JobEvent, Tab, Theme};

const SIZES: [(u16, u16); 2] = [(80, 24), (120, 40)];

fn snap(name: &str, home: &Home, app: &App) {
    for (w, h) in SIZES {
        let text = render(app, w, h, home);
        insta::assert_snapshot!(format!("{name}_{w}x{h}"), text);
    }
}

fn at_tab(home: &Home, tab: Tab) -> App {
    let mut app = home.app();
    app.tab = tab;
    app
}

fn open(home: &Home, id: &str) -> App {
    let mut app = home.app();
    app.open_results(home.session_dir(id), id);
    app
}

#[test]
fn empty_states() {
    let home = Home::empty();
    let app = home.app();
    assert_eq!(app.tab, Tab::Presets, "no sessions: start on Presets");
    snap("empty_presets", &home, &app);
    snap("empty_jobs", &home, &at_tab(&home, Tab::Jobs));
    snap("empty_sessions", &home, &at_tab(&home, Tab::Sessions));
}

#[test]
fn presets_and_filter() {
    let home = Home::with_fixtures();
    let mut app = at_tab(&home, Tab::Presets);
    snap("presets", &home, &app);
    type_str(&mut app, "/sweep");
    snap("presets_filtering", &home, &app);
}

#[test]
fn scan_and_wake_presets_and_their_launch_forms() {
    let home = Home::empty();
    let mut app = at_tab(&home, Tab::Presets);
    type_str(&mut app, "/pronation");
    press(&mut app, KeyCode::Enter);
    snap("presets_scan", &home, &app);
    type_str(&mut app, "r");
    snap("launch_form_scan", &home, &app);
    press(&mut app, KeyCode::Esc);
    press(&mut app, KeyCode::Esc);
    type_str(&mut app, "/wake-min");
    press(&mut app, KeyCode::Enter);
    snap("presets_wake", &home, &app);
    type_str(&mut app, "r");
    // wake.beats = 0 is refused in its field.
    for _ in 0..4 {
        press(&mut app, KeyCode::Down);
    }
    type_str(&mut app, "0");
    snap("launch_form_wake_error", &home, &app);
}

#[test]
fn launch_form_and_its_errors() {
    let home = Home::empty();
    let mut app = home.app();
    press(&mut app, KeyCode::Char('r'));
    snap("launch_form", &home, &app);
    // A bad mesh value and an impossible bird: the fields say why.
    ctrl(&mut app, 'u');
    type_str(&mut app, "mass:900");
    press(&mut app, KeyCode::Down);
    press(&mut app, KeyCode::Down);
    ctrl(&mut app, 'u');
    type_str(&mut app, "0");
    snap("launch_form_errors", &home, &app);
    // Enter launches nothing while fields are refused.
    press(&mut app, KeyCode::Enter);
    assert!(app.take_effects().is_empty());
    snap("launch_form_refused", &home, &app);
}

#[test]
fn launch_form_bird_choice() {
    let home = Home::empty();
    let mut app = home.app();
    press(&mut app, KeyCode::Char('r'));
    // → on the bird field picks the next built-in bird (pigeon,
    // hummingbird, allometric-1kg, then the species lightest first); ←
    // goes back and wraps to the heaviest of the species library.
    press(&mut app, KeyCode::Right);
    press(&mut app, KeyCode::Right);
    press(&mut app, KeyCode::Right);
    let text = render(&app, 120, 40, &home);
    assert!(text.contains("rufous-hummingbird"), "{text}");
    press(&mut app, KeyCode::Left);
    press(&mut app, KeyCode::Left);
    press(&mut app, KeyCode::Left);
    press(&mut app, KeyCode::Left);
    snap("launch_form_bird_picked", &home, &app);
    let text = render(&app, 120, 40, &home);
    assert!(
        text.contains("whooper-swan") && !text.contains('✗'),
        "{text}"
    );
    // Measurements typed into the field are a bird too.
    ctrl(&mut app, 'u');
    type_str(&mut app, "mass:0.3,span:0.62,area:0.06");
    snap("launch_form_bird_measured", &home, &app);
    let text = render(&app, 120, 40, &home);
    assert!(!text.contains('✗'), "{text}");
    // A span shorter than the body is refused with the reason.
    ctrl(&mut app, 'u');
    type_str(&mut app, "mass:0.3,span:0.05,area:0.06");
    let text = render(&app, 120, 40, &home);
    assert!(text.contains('✗'), "{text}");
}

#[test]
fn launch_form_failure_from_the_cli() {
    let home = Home::empty();
    let mut app = home.app();
    press(&mut app, KeyCode::Char('r'));
    press(&mut app, KeyCode::Enter);
    assert_eq!(app.take_effects().len(), 1);
    snap("launch_form_launching", &home, &app);
    app.on_job_event(JobEvent::LaunchFailed {
        message: "cannot create /nowhere: permission denied".into(),
        resumed: false,
    });
    snap("launch_form_cli_error", &home, &app);
}

#[test]
fn jobs_tab() {
    let home = Home::with_fixtures();
    let mut app = home.app();
    assert_eq!(app.tab, Tab::Jobs, "a running job: start on Jobs");
    snap("jobs_running", &home, &app);
    press(&mut app, KeyCode::Char('x'));
    snap("jobs_cancel_confirm", &home, &app);
    press(&mut app, KeyCode::Char('n'));
    press(&mut app, KeyCode::Down);
    snap("jobs_interrupted_selected", &home, &app);
}

#[test]
fn jobs_tab_shows_the_refine_stage_by_its_points() {
    let home = Home::empty();
    home.refining();
    let app = at_tab(&home, Tab::Jobs);
    let text = render(&app, 120, 40, &home);
    // The gauge and the progress column count the stage's points (12 of
    // 90 steps: 13 %), not the finished starts (100 %); no ETA in a stage
    // whose steps differ tenfold in cost.
    assert!(
        text.contains("refine · 12/45 points refined, 0/45 warm-started · 13%"),
        "{text}"
    );
    assert!(text.contains(" 13%") && !text.contains("100%"), "{text}");
    assert!(
        text.contains("4096/4096"),
        "the starts column stays: {text}"
    );
}

#[test]
fn sessions_tab() {
    let home = Home::with_fixtures();
    let mut app = at_tab(&home, Tab::Sessions);
    snap("sessions", &home, &app);
    press(&mut app, KeyCode::Char('s'));
    press(&mut app, KeyCode::Char('S'));
    snap("sessions_sorted", &home, &app);
    type_str(&mut app, "/cruise b\n");
    snap("sessions_filtered", &home, &app);
    press(&mut app, KeyCode::Char('n'));
    snap("sessions_rename", &home, &app);
    press(&mut app, KeyCode::Esc);
    press(&mut app, KeyCode::Char('d'));
    snap("sessions_delete_confirm", &home, &app);
}

#[test]
fn results_views_of_a_finished_study() {
    let home = Home::with_fixtures();
    let mut app = open(&home, FINISHED);
    snap("results_solutions", &home, &app);
    press(&mut app, KeyCode::Char('a'));
    press(&mut app, KeyCode::Char('s'));
    press(&mut app, KeyCode::Char('s'));
    snap("results_solutions_rejected_by_power", &home, &app);
    type_str(&mut app, "2");
    snap("results_families", &home, &app);
    type_str(&mut app, "3");
    snap("results_envelopes", &home, &app);
    type_str(&mut app, "4");
    snap("results_histories", &home, &app);
    type_str(&mut app, "jjjc");
    snap("results_histories_chart", &home, &app);
    type_str(&mut app, "5");
    snap("results_sweep_single_point", &home, &app);
    type_str(&mut app, "6");
    snap("results_wake_empty", &home, &app);
}

#[test]
fn results_views_of_a_sweep() {
    let home = Home::with_fixtures();
    let mut app = open(&home, SWEEP);
    snap("sweep_solutions", &home, &app);
    type_str(&mut app, "5");
    snap("sweep_power_curve", &home, &app);
    type_str(&mut app, "jj");
    snap("sweep_elevation_band", &home, &app);
    type_str(&mut app, "3]]");
    snap("sweep_envelopes_point3", &home, &app);
}

#[test]
fn results_wake_views() {
    let home = Home::with_wake();
    let mut app = open(&home, WAKE);
    snap("wake_side", &home, &app);
    type_str(&mut app, "v");
    snap("wake_top", &home, &app);
    type_str(&mut app, "v");
    snap("wake_front", &home, &app);
    type_str(&mut app, "f");
    snap("wake_front_second_plane", &home, &app);
    type_str(&mut app, "1");
    snap("wake_session_solutions", &home, &app);
    let plain = {
        let mut a = App::new(home.root(), Clock::Fixed(now()), Theme::plain());
        a.open_results(home.session_dir(WAKE), WAKE);
        a
    };
    snap("wake_side_no_color", &home, &plain);
}

#[test]
fn results_tables_of_a_scan_and_of_a_study() {
    let home = Home::with_scan();
    let mut app = open(&home, SCAN);
    snap("tables_scan", &home, &app);
    type_str(&mut app, "jjj");
    snap("tables_scan_scrolled", &home, &app);
    let home = Home::with_fixtures();
    let mut app = open(&home, SWEEP);
    type_str(&mut app, "8");
    snap("tables_sweep", &home, &app);
}

#[test]
fn results_while_the_job_runs() {
    let home = Home::with_fixtures();
    let app = open(&home, RUNNING);
    snap("results_running", &home, &app);
    let app = open(&home, INTERRUPTED);
    snap("results_interrupted", &home, &app);
}

#[test]
fn export_dialog_and_help() {
    let home = Home::with_fixtures();
    let mut app = open(&home, FINISHED);
    press(&mut app, KeyCode::Char('e'));
    snap("export_dialog", &home, &app);
    press(&mut app, KeyCode::Right);
    press(&mut app, KeyCode::Down);
    press(&mut app, KeyCode::Right);
    snap("export_dialog_kinematics_json", &home, &app);
    press(&mut app, KeyCode::Esc);
    let wake_home = Home::with_wake();
    let mut wake = open(&wake_home, WAKE);
    press(&mut wake, KeyCode::Char('e'));
    snap("export_dialog_wake", &wake_home, &wake);
    press(&mut wake, KeyCode::Esc);
    press(&mut app, KeyCode::Char('?'));
    snap("help_overlay", &home, &app);
}

#[test]
fn terminal_too_small() {
    let home = Home::with_fixtures();
    let app = home.app();
    for (w, h) in [(40, 10), (79, 12), (10, 3)] {
        let text = render(&app, w, h, &home);
        assert!(text.contains("too small"), "{w}×{h}:\n{text}");
    }
    insta::assert_snapshot!("too_small_50x12", render(&app, 50, 12, &home));
}

#[test]
fn launch_form_offers_slurm_when_sbatch_is_available() {
    let home = Home::empty();
    let mut app = home.app();
    app.slurm = true; // the runtime sets it when `sbatch` is on the PATH
    press(&mut app, KeyCode::Char('r'));
    press(&mut app, KeyCode::Up); // wraps to the last field: SLURM shards
    ctrl(&mut app, 'u');
    type_str(&mut app, "4");
    snap("launch_form_slurm", &home, &app);
    press(&mut app, KeyCode::Enter);
    let effects = app.take_effects();
    assert!(
        matches!(
            effects.as_slice(),
            [wingbeat::tui::Effect::SubmitSlurm { shards: 4, sets, .. }] if sets.is_empty()
        ),
        "{effects:?}"
    );
}

/// Two finished shards of one SLURM array and their merged session.
fn slurm_array_fixture(home: &Home) {
    let base = "20260301-114000-cruise-speed-sweep-eeee";
    let write = |id: &str, shard: serde_json::Value, units: serde_json::Value| {
        let dir = home.session_dir(id);
        std::fs::create_dir_all(&dir).unwrap();
        let manifest = serde_json::json!({
            "schema_version": 1, "id": id, "name": id, "study": "cruise-speed-sweep",
            "bird": "pigeon", "overrides": [], "program_version": "0.1.0",
            "status": "finished", "created": "2026-03-01T11:40:00Z",
            "updated": "2026-03-01T11:50:00Z", "started": "2026-03-01T11:40:05Z",
            "finished": "2026-03-01T11:50:00Z", "pid": DEAD_PID, "host": "node1",
            "message": null, "shard": shard, "partial": false, "units": units
        });
        std::fs::write(
            dir.join("manifest.json"),
            serde_json::to_string_pretty(&manifest).unwrap(),
        )
        .unwrap();
    };
    for i in 0..2 {
        write(
            &format!("{base}-shard{i}of2"),
            serde_json::json!({ "index": i, "count": 2 }),
            serde_json::json!([format!("p000-c000{i}")]),
        );
    }
    write(base, serde_json::Value::Null, serde_json::json!([]));
}

#[test]
fn jobs_tab_labels_the_shards_of_a_slurm_array() {
    let home = Home::empty();
    slurm_array_fixture(&home);
    let app = at_tab(&home, Tab::Jobs);
    snap("jobs_slurm_shards", &home, &app);
    let text = render(&app, 120, 40, &home);
    assert!(
        text.contains("shard 0/2") && text.contains("shard 1/2"),
        "{text}"
    );
    let sessions = render(&at_tab(&home, Tab::Sessions), 120, 40, &home);
    assert!(sessions.contains("cruise-speed-sweep-eeee"), "{sessions}");
    // Enter on a shard opens the array's merged session, not the shard.
    let mut app = at_tab(&home, Tab::Jobs);
    while app.jobs.selected().unwrap().row.summary.shard.is_none() {
        press(&mut app, KeyCode::Down);
    }
    press(&mut app, KeyCode::Enter);
    assert_eq!(app.results.len(), 1);
    assert_eq!(app.results[0].id, "20260301-114000-cruise-speed-sweep-eeee");
    // Without a merged session it says where the results will be.
    std::fs::remove_dir_all(home.session_dir("20260301-114000-cruise-speed-sweep-eeee")).unwrap();
    let mut app = at_tab(&home, Tab::Jobs);
    assert!(app.jobs.selected().unwrap().row.summary.shard.is_some());
    press(&mut app, KeyCode::Enter);
    assert!(app.results.is_empty(), "a shard has no results of its own");
    let text = render(&app, 120, 40, &home);
    assert!(text.contains("holds search units only"), "{text}");
}
