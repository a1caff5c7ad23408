//! State tests of the workbench's key handling on fixture sessions: every
//! key path without a terminal (effects are inspected instead of spawning
//! processes).

mod tui_support;

use crossterm::event::KeyCode;
use tui_support::*;
use wingbeat::session::Session;
use wingbeat::tui::app::{Confirm, MessageKind, Overlay};
use wingbeat::tui::keys::{self, Context, KEYS};
use wingbeat::tui::{Effect, JobEvent, Tab};

#[test]
fn tab_and_shift_tab_cycle_through_every_tab() {
    let home = Home::with_fixtures();
    let mut app = home.app();
    app.open_results(home.session_dir(FINISHED), FINISHED);
    app.tab = Tab::Presets;
    let mut seen = vec![app.tab];
    for _ in 0..4 {
        press(&mut app, KeyCode::Tab);
        seen.push(app.tab);
    }
    assert_eq!(
        seen,
        [
            Tab::Presets,
            Tab::Jobs,
            Tab::Sessions,
            Tab::Results(0),
            Tab::Presets
        ]
    );
    press(&mut app, KeyCode::BackTab);
    assert_eq!(app.tab, Tab::Results(0));
    // Esc goes back from a results view to where it was opened from.
    press(&mut app, KeyCode::Esc);
    assert_ne!(app.tab, Tab::Results(0));
}

#[test]
fn filter_narrows_and_enter_keeps_the_first_match() {
    let home = Home::with_fixtures();
    let mut app = home.app();
    app.tab = Tab::Presets;
    press(&mut app, KeyCode::Down);
    assert_eq!(app.presets.selected().unwrap().name, "cruise-speed-sweep");
    type_str(&mut app, "/min-po");
    assert_eq!(app.contexts(), [Context::Filter]);
    // min-power-cruise and the wake study built on it.
    assert_eq!(app.presets.list.visible().len(), 2);
    // While filtering, letters are text: `q` does not quit.
    type_str(&mut app, "w");
    assert!(!app.quit);
    press(&mut app, KeyCode::Backspace);
    press(&mut app, KeyCode::Enter);
    assert_eq!(app.presets.selected().unwrap().name, "min-power-cruise");
    assert_eq!(app.presets.list.filter, "min-po");
    assert!(!app.presets.list.filtering);
    // Esc (outside filter typing) clears the filter.
    press(&mut app, KeyCode::Esc);
    assert!(app.presets.list.filter.is_empty());
    assert_eq!(
        app.presets.list.visible().len(),
        wingbeat::preset::any::list().len(),
        "every preset of every kind is listed"
    );
}

#[test]
fn launch_form_validates_inline_and_launches_through_the_cli() {
    let home = Home::empty();
    let mut app = home.app();
    assert_eq!(app.tab, Tab::Presets);
    press(&mut app, KeyCode::Char('r'));
    assert!(matches!(app.overlay, Some(Overlay::Launch(_))));
    // q is text in the form.
    press(&mut app, KeyCode::Down);
    press(&mut app, KeyCode::Down);
    ctrl(&mut app, 'u');
    type_str(&mut app, "q");
    assert!(!app.quit);
    let Some(Overlay::Launch(f)) = &app.overlay else {
        panic!()
    };
    assert!(f.fields[2]
        .error
        .as_deref()
        .unwrap()
        .contains("mesh.points_per_variable"));
    press(&mut app, KeyCode::Enter);
    assert!(
        app.take_effects().is_empty(),
        "a refused field launches nothing"
    );
    assert!(matches!(app.message, Some((_, MessageKind::Error))));
    press(&mut app, KeyCode::Backspace);
    type_str(&mut app, "2");
    press(&mut app, KeyCode::Down);
    ctrl(&mut app, 'u');
    type_str(&mut app, "8");
    press(&mut app, KeyCode::Enter);
    assert_eq!(
        app.take_effects(),
        [Effect::Launch {
            study: "min-power-cruise".into(),
            sets: vec![
                "mesh.points_per_variable=2".into(),
                "resolution.elements=8".into()
            ],
        }]
    );
    assert!(app.needs_ticks(), "a launch in flight polls");
    // The CLI answers: the form closes and the Jobs tab shows the job.
    app.on_job_event(JobEvent::Started {
        session: FINISHED.into(),
        pid: Some(1),
        resumed: false,
    });
    assert!(app.overlay.is_none());
    assert_eq!(app.tab, Tab::Jobs);
    app.tab = Tab::Presets;
    press(&mut app, KeyCode::Char('r'));
    assert!(matches!(app.overlay, Some(Overlay::Launch(_))));
    ctrl(&mut app, 'c');
    assert!(app.quit, "Ctrl-C quits even from inside the form");
}

#[test]
fn the_launch_form_picks_the_fast_search_in_one_field() {
    let home = Home::empty();
    let mut app = home.app();
    press(&mut app, KeyCode::Char('r'));
    let Some(Overlay::Launch(f)) = &app.overlay else {
        panic!("r opens the launch form")
    };
    let row = f.fields.iter().position(|f| f.label == "search").unwrap();
    assert_eq!(f.fields[row].value, "default", "the preset's methods");
    for _ in 0..row {
        press(&mut app, KeyCode::Down);
    }
    ctrl(&mut app, 'u');
    type_str(&mut app, "quick");
    let Some(Overlay::Launch(f)) = &app.overlay else {
        panic!()
    };
    let error = f.fields[row].error.as_deref().unwrap();
    assert!(
        error.contains("search.method") && error.contains("fast"),
        "{error}"
    );
    ctrl(&mut app, 'u');
    type_str(&mut app, "fast");
    press(&mut app, KeyCode::Enter);
    assert_eq!(
        app.take_effects(),
        [Effect::Launch {
            study: "min-power-cruise".into(),
            sets: vec!["search.method=fast".into()],
        }]
    );
}

#[test]
fn cancel_asks_first_and_sends_sigterm_through_an_effect() {
    let home = Home::with_fixtures();
    let mut app = home.app();
    assert_eq!(app.tab, Tab::Jobs);
    assert_eq!(app.jobs.selected().unwrap().row.id(), RUNNING);
    press(&mut app, KeyCode::Char('x'));
    assert!(matches!(
        app.overlay,
        Some(Overlay::Confirm(Confirm::Cancel { .. }))
    ));
    press(&mut app, KeyCode::Char('n'));
    assert!(app.overlay.is_none() && app.take_effects().is_empty());
    press(&mut app, KeyCode::Char('x'));
    press(&mut app, KeyCode::Char('y'));
    assert_eq!(
        app.take_effects(),
        [Effect::Cancel {
            session: RUNNING.into(),
            pid: std::process::id()
        }]
    );
    // A finished job cannot be cancelled: a message, no question.
    press(&mut app, KeyCode::Char('G'));
    press(&mut app, KeyCode::Char('x'));
    assert!(app.overlay.is_none());
    assert!(app.message.as_ref().unwrap().0.contains("not running"));
}

#[test]
fn interrupted_job_resumes_through_the_cli() {
    let home = Home::with_fixtures();
    let mut app = home.app();
    let pos = app
        .jobs
        .list
        .visible()
        .iter()
        .position(|&i| app.jobs.items[i].row.id() == INTERRUPTED)
        .unwrap();
    for _ in 0..pos {
        press(&mut app, KeyCode::Char('j'));
    }
    assert_eq!(
        app.jobs.selected().unwrap().row.status().as_str(),
        "interrupted"
    );
    press(&mut app, KeyCode::Char('r'));
    assert_eq!(
        app.take_effects(),
        [Effect::Resume {
            study: "min-power-cruise".into(),
            session: INTERRUPTED.into()
        }]
    );
    // A running job is not resumed.
    press(&mut app, KeyCode::Char('g'));
    press(&mut app, KeyCode::Char('r'));
    assert!(app.take_effects().is_empty());
}

#[test]
fn sessions_sort_rename_and_delete() {
    let home = Home::with_fixtures();
    let mut app = home.app();
    app.tab = Tab::Sessions;
    let order = |app: &wingbeat::tui::App| -> Vec<String> {
        app.sessions
            .list
            .visible()
            .iter()
            .map(|&i| app.sessions.items[i].id().to_string())
            .collect()
    };
    assert_eq!(
        order(&app),
        [RUNNING, SWEEP, FINISHED, INTERRUPTED],
        "newest first"
    );
    press(&mut app, KeyCode::Char('S'));
    assert_eq!(order(&app), [INTERRUPTED, FINISHED, SWEEP, RUNNING]);
    // Sort by name (column 0, after wrapping through the others).
    for _ in 0..4 {
        press(&mut app, KeyCode::Char('s'));
    }
    assert_eq!(app.sessions.list.sort.unwrap().0, 0);

    // Rename the finished session.
    type_str(&mut app, "/baseline\n");
    assert_eq!(app.sessions.selected().unwrap().id(), FINISHED);
    press(&mut app, KeyCode::Char('n'));
    ctrl(&mut app, 'u');
    type_str(&mut app, "pigeon reference\n");
    let s = Session::open(&home.root(), FINISHED).unwrap();
    assert_eq!(s.manifest().unwrap().name, "pigeon reference");
    assert!(app.overlay.is_none());

    // Delete asks first; the running session is refused outright.
    press(&mut app, KeyCode::Esc);
    assert_eq!(app.sessions.selected().unwrap().id(), FINISHED);
    press(&mut app, KeyCode::Char('d'));
    press(&mut app, KeyCode::Char('n'));
    assert!(home.session_dir(FINISHED).exists());
    press(&mut app, KeyCode::Char('d'));
    press(&mut app, KeyCode::Char('y'));
    assert!(!home.session_dir(FINISHED).exists());
    assert_eq!(app.sessions.items.len(), 3);
    press(&mut app, KeyCode::Char('g'));
    let running = app.sessions.selected().unwrap().id().to_string();
    if running == RUNNING {
        press(&mut app, KeyCode::Char('d'));
        assert!(
            app.overlay.is_none(),
            "a live job is not offered for deletion"
        );
        assert!(home.session_dir(RUNNING).exists());
    }
}

#[test]
fn results_view_keys() {
    let home = Home::with_fixtures();
    let mut app = home.app();
    app.tab = Tab::Sessions;
    type_str(&mut app, "/baseline\n");
    press(&mut app, KeyCode::Enter);
    assert_eq!(app.tab, Tab::Results(0));
    let view = |app: &wingbeat::tui::App| app.results[0].view;
    type_str(&mut app, "l");
    assert_eq!(view(&app), 1);
    type_str(&mut app, "h");
    assert_eq!(view(&app), 0);
    type_str(&mut app, "j");
    press(&mut app, KeyCode::Enter);
    assert_eq!(view(&app), 3, "Enter on a solution shows its histories");
    let (id, h) = app.results[0].histories.clone().unwrap();
    assert_eq!(id, "0.2");
    assert_eq!(h.unwrap().column("cfz").unwrap().len(), 64);
    type_str(&mut app, "c");
    assert!(app.results[0].chart);
    type_str(&mut app, "jj");
    assert_eq!(app.results[0].signal, 2);
    type_str(&mut app, "6");
    assert_eq!(view(&app), 5);
    // Opening the same session again switches to its tab.
    press(&mut app, KeyCode::Esc);
    press(&mut app, KeyCode::Enter);
    assert_eq!(app.results.len(), 1);
    type_str(&mut app, "w");
    assert!(app.results.is_empty());
}

#[test]
fn export_writes_through_the_export_renderer() {
    let home = Home::with_fixtures();
    let mut app = home.app();
    app.open_results(home.session_dir(FINISHED), FINISHED);
    press(&mut app, KeyCode::Char('e'));
    press(&mut app, KeyCode::Enter);
    let path = home.session_dir(FINISHED).join("exports/solutions.csv");
    let text = std::fs::read_to_string(&path).unwrap();
    assert!(text.lines().count() >= 6, "{text}");
    assert!(text.contains("0.1") && text.contains("0.r2"), "{text}");
    let (msg, kind) = app.message.clone().unwrap();
    assert_eq!(kind, MessageKind::Ok);
    assert!(
        msg.starts_with("wrote ") && msg.ends_with("solutions.csv"),
        "{msg}"
    );
    // JSON, to a relative path inside the session directory.
    press(&mut app, KeyCode::Char('e'));
    press(&mut app, KeyCode::Down);
    press(&mut app, KeyCode::Right);
    press(&mut app, KeyCode::Down);
    press(&mut app, KeyCode::Down);
    ctrl(&mut app, 'u');
    for _ in 0..200 {
        press(&mut app, KeyCode::Backspace);
    }
    type_str(&mut app, "mine.json\n");
    let v: serde_json::Value = serde_json::from_slice(
        &std::fs::read(home.session_dir(FINISHED).join("mine.json")).unwrap(),
    )
    .unwrap();
    assert_eq!(v["points"][0]["solutions"].as_array().unwrap().len(), 3);
    // A running session has nothing to export yet.
    app.tab = Tab::Jobs;
    press(&mut app, KeyCode::Char('g'));
    press(&mut app, KeyCode::Char('e'));
    assert!(app.overlay.is_none());
}

/// `wingbeat ARGS --out OUT` in `home`, which must succeed.
fn cli_export(home: &Home, args: &[&str], out: &std::path::Path) {
    let cli = std::process::Command::new(env!("CARGO_BIN_EXE_wingbeat"))
        .args(args)
        .arg("--out")
        .arg(out)
        .env("WINGBEAT_HOME", home.dir.path())
        .output()
        .unwrap();
    assert!(
        cli.status.success(),
        "{}",
        String::from_utf8_lossy(&cli.stderr)
    );
}

/// The dialog's kinematics and forces are the histories the run stored in
/// the session, not a re-evaluation of the model in the workbench: the
/// fixture's stored histories are made-up sinusoids, and the file holds
/// exactly them — the bytes `wingbeat export` writes for the same session.
/// A solution without stored histories is refused, not recomputed.
#[test]
fn export_of_forces_is_the_stored_histories() {
    let home = Home::with_fixtures();
    let mut app = home.app();
    app.open_results(home.session_dir(FINISHED), FINISHED);
    press(&mut app, KeyCode::Char('e'));
    for _ in 0..2 {
        press(&mut app, KeyCode::Right); // solutions → kinematics → forces
    }
    press(&mut app, KeyCode::Enter);
    let (msg, kind) = app.message.clone().unwrap();
    assert_eq!(kind, MessageKind::Ok, "{msg}");
    let path = home.session_dir(FINISHED).join("exports/forces-0.1.csv");
    let tui = std::fs::read_to_string(&path).unwrap();
    let header = tui.lines().next().unwrap();
    assert!(header.starts_with("time_s,phase,cfx,") && header.ends_with("muscle_torque_nm"));
    // Row 0 is phase 0 of the fixture: power 20 + 15 sin 0 = 20 W exactly.
    let power = header
        .split(',')
        .position(|c| c == "power_per_wing_w")
        .unwrap();
    let row0: Vec<&str> = tui.lines().nth(1).unwrap().split(',').collect();
    assert_eq!(row0[power], "2.000000000e1");
    assert_eq!(
        tui.lines().count(),
        65,
        "64 stored time points and a header"
    );
    cli_export(
        &home,
        &["export", FINISHED, "--what", "forces", "--solution", "0.1"],
        &home.dir.path().join("cli.csv"),
    );
    assert_eq!(
        std::fs::read_to_string(home.dir.path().join("cli.csv")).unwrap(),
        tui
    );

    std::fs::remove_file(home.session_dir(FINISHED).join("histories-0.2.json")).unwrap();
    press(&mut app, KeyCode::Char('e'));
    press(&mut app, KeyCode::Right);
    press(&mut app, KeyCode::Down);
    press(&mut app, KeyCode::Down);
    ctrl(&mut app, 'u');
    type_str(&mut app, "0.2\n");
    let Some(Overlay::Export(d)) = &app.overlay else {
        panic!("the dialog closed: {:?}", app.message);
    };
    let e = d.error.clone().unwrap();
    assert!(
        e.contains("no stored time histories for solution 0.2"),
        "{e}"
    );
    assert!(!home
        .session_dir(FINISHED)
        .join("exports/kinematics-0.2.csv")
        .exists());
}

#[test]
fn help_and_status_bar_come_from_the_key_table() {
    let home = Home::with_fixtures();
    let mut app = home.app();
    for ctx in [
        Context::Jobs,
        Context::Sessions,
        Context::Presets,
        Context::Results,
    ] {
        for b in keys::bar(&[ctx, Context::List, Context::Global]) {
            assert!(KEYS.iter().any(|k| std::ptr::eq(k, b)));
        }
    }
    press(&mut app, KeyCode::Char('?'));
    assert!(matches!(app.overlay, Some(Overlay::Help { .. })));
    let text = render(&app, 120, 200, &home);
    for b in KEYS.iter().filter(|b| b.contexts.contains(&Context::Jobs)) {
        assert!(text.contains(b.help), "help lacks {:?}", b.help);
    }
    press(&mut app, KeyCode::Esc);
    assert!(app.overlay.is_none());
    // The status bar of the Jobs tab shows its keys.
    let bar = render(&app, 120, 40, &home);
    let last = bar.lines().last().unwrap();
    for k in ["Enter open", "x cancel", "r resume", "? help", "q quit"] {
        assert!(last.contains(k), "{last}");
    }
    press(&mut app, KeyCode::Char('q'));
    assert!(app.quit);
}

#[test]
fn ticks_poll_only_while_something_runs() {
    let home = Home::with_fixtures();
    let mut app = home.app();
    assert!(app.needs_ticks());
    // The worker reports progress; a tick shows it.
    let progress = home.session_dir(RUNNING).join("progress.json");
    let text = std::fs::read_to_string(&progress)
        .unwrap()
        .replace("1024", "2048");
    std::fs::write(&progress, text).unwrap();
    assert!(app.on_tick());
    let done = app.jobs.items[0]
        .row
        .summary
        .progress
        .as_ref()
        .unwrap()
        .units_done;
    assert_eq!(done, 2048);
    // Without a running job nothing polls.
    let idle = Home::empty();
    idle.finished();
    let mut app = idle.app();
    assert!(!app.needs_ticks());
    assert!(!app.on_tick());
}

#[test]
fn no_color_theme_uses_no_colours() {
    use ratatui::style::Color;
    let home = Home::with_fixtures();
    let mut app = home.app();
    app.theme = wingbeat::tui::Theme::plain();
    app.open_results(home.session_dir(SWEEP), SWEEP);
    type_str(&mut app, "5");
    for tab in [Tab::Jobs, Tab::Sessions, Tab::Presets, Tab::Results(0)] {
        app.tab = tab;
        let mut t = ratatui::Terminal::new(ratatui::backend::TestBackend::new(80, 24)).unwrap();
        t.draw(|f| wingbeat::tui::ui::draw(&app, f)).unwrap();
        for cell in t.backend().buffer().content() {
            assert!(
                matches!(cell.fg, Color::Reset) && matches!(cell.bg, Color::Reset),
                "{tab:?}: coloured cell {cell:?}"
            );
        }
    }
}

#[test]
fn every_screen_renders_at_every_size_without_panicking() {
    let home = Home::with_fixtures();
    let mut app = home.app();
    app.open_results(home.session_dir(SWEEP), SWEEP);
    app.open_results(home.session_dir(RUNNING), RUNNING);
    type SetScreen = Box<dyn Fn(&mut wingbeat::tui::App)>;
    let mut screens: Vec<SetScreen> = vec![
        Box::new(|a| a.tab = Tab::Presets),
        Box::new(|a| a.tab = Tab::Jobs),
        Box::new(|a| a.tab = Tab::Sessions),
        Box::new(|a| a.tab = Tab::Results(1)),
    ];
    for v in 0..6 {
        screens.push(Box::new(move |a| {
            a.tab = Tab::Results(0);
            a.results[0].set_view(v);
        }));
    }
    for set in &screens {
        set(&mut app);
        for w in [1, 20, 59, 60, 64, 72, 80, 100, 200] {
            for h in [1, 5, 15, 16, 20, 24, 60] {
                let _ = render(&app, w, h, &home);
            }
        }
    }
    app.tab = Tab::Presets;
    press(&mut app, KeyCode::Char('r'));
    for (w, h) in [(60, 16), (61, 17), (80, 24)] {
        let _ = render(&app, w, h, &home);
    }
}

#[test]
fn a_wake_session_opens_on_its_wake_and_v_f_jk_move_through_it() {
    use wingbeat::tui::canvas::Projection;
    let home = Home::with_wake();
    let mut app = home.app();
    app.open_results(home.session_dir(WAKE), WAKE);
    let r = &app.results[0];
    assert_eq!(r.view, wingbeat::tui::screens::results::WAKE);
    assert_eq!(r.wake_case_count(), 1, "one stored case (wake-0)");
    let cases = r.wake.as_ref().unwrap().as_ref().unwrap();
    let markers: usize = cases[0].filaments.iter().map(|f| f.points.len()).sum();
    assert_eq!(markers, cases[0].markers, "every marker is on a filament");
    assert_eq!(cases[0].fields.len(), 2, "one plane at two snapshot phases");
    type_str(&mut app, "v");
    assert_eq!(app.results[0].wake_projection, Projection::Top);
    type_str(&mut app, "vv");
    assert_eq!(app.results[0].wake_projection, Projection::Side);
    type_str(&mut app, "f");
    assert_eq!(app.results[0].wake_plane, 1);
    type_str(&mut app, "f");
    assert_eq!(app.results[0].wake_plane, 0, "planes wrap around");
    type_str(&mut app, "j");
    assert_eq!(app.results[0].wake_case, 0, "a single case stays selected");
    // An optimisation session has no wake: the view says so and reads nothing.
    let home = Home::with_fixtures();
    let mut app = home.app();
    app.open_results(home.session_dir(FINISHED), FINISHED);
    type_str(&mut app, "6");
    assert_eq!(app.results[0].wake_case_count(), 0);
    assert!(matches!(app.results[0].wake, Some(Ok(ref c)) if c.is_empty()));
}

#[test]
fn a_scan_opens_on_its_tables_and_j_t_scroll_and_switch() {
    let home = Home::with_scan();
    let mut app = home.app();
    app.open_results(home.session_dir(SCAN), SCAN);
    let r = &app.results[0];
    assert_eq!(r.view, wingbeat::tui::screens::results::TABLES);
    let rows = r.results().unwrap().tables[0].rows.len();
    assert_eq!(rows, 10, "0°, 10°, …, 90°");
    type_str(&mut app, "jj");
    assert_eq!(app.results[0].table_row, 2);
    type_str(&mut app, "G");
    press(&mut app, KeyCode::PageDown);
    assert_eq!(
        app.results[0].table_row,
        rows - 1,
        "never past the last row"
    );
    type_str(&mut app, "t");
    assert_eq!(app.results[0].table, 0, "one table: t wraps to it");
    assert_eq!(app.results[0].table_row, 0, "a new table starts at its top");
}

#[test]
fn a_stray_enter_deleted_a_session() {
    let home = Home::with_fixtures();
    let mut app = home.app();
    app.tab = Tab::Sessions;
    type_str(&mut app, "/baseline\n");
    assert_eq!(app.sessions.selected().unwrap().id(), FINISHED);
    press(&mut app, KeyCode::Char('d'));
    assert!(matches!(
        app.overlay,
        Some(Overlay::Confirm(Confirm::Delete { .. }))
    ));
    press(&mut app, KeyCode::Enter);
    assert!(
        home.session_dir(FINISHED).exists(),
        "Enter is no answer to the deletion question"
    );
    assert!(matches!(
        app.overlay,
        Some(Overlay::Confirm(Confirm::Delete { .. }))
    ));
    press(&mut app, KeyCode::Char('y'));
    assert!(!home.session_dir(FINISHED).exists());
}

#[test]
fn a_narrow_sessions_table_dropped_the_name_column() {
    let home = Home::with_fixtures();
    let mut app = home.app();
    app.tab = Tab::Sessions;
    let screen = render(&app, 60, 16, &home);
    assert!(screen.contains("name"), "{screen}");
    let name = app.sessions.items[app.sessions.list.visible()[2]].display_name();
    let shown: String = name.chars().take(10).collect();
    assert!(
        screen.contains(&shown),
        "rows must show their names:\n{screen}"
    );
}

/// The export dialog of a wake study offers what the session gives — its
/// wake, wake series, field planes and the wake figure, nothing of a
/// solution — each in the formats `wingbeat export` / `wingbeat plot`
/// write it in, and writes every file of the export (a collection's pieces,
/// its index, the sidecar) as the command line does, byte for byte.
#[test]
fn export_dialog_of_a_wake_study_offers_and_writes_the_wake() {
    let home = Home::with_wake();
    let mut app = home.app();
    app.open_results(home.session_dir(WAKE), WAKE);
    press(&mut app, KeyCode::Char('e'));
    let dialog = |app: &wingbeat::tui::App| match &app.overlay {
        Some(Overlay::Export(d)) => d.clone(),
        other => panic!("no export dialog: {other:?} {:?}", app.message),
    };
    let d = dialog(&app);
    let labels: Vec<String> = d.items.iter().map(|i| i.label()).collect();
    assert_eq!(labels, ["wake", "wake-series", "field", "plot:wake"]);
    let screen = render(&app, 120, 40, &home);
    for shown in [
        "wake  wake-series  field  plot:wake",
        "CSV  JSON  VTK  VTP  VTU",
        "case",
        "exports/wake-0.csv",
    ] {
        assert!(screen.contains(shown), "{shown}:\n{screen}");
    }
    let exports = home.session_dir(WAKE).join("exports");
    // (items to the right, formats to the right, file written, --what, --format)
    let cases = [
        (0, 4, "wake-0.vtu", "wake", "vtu"),
        (1, 2, "wake-series-0.pvd", "wake-series", "vtp"),
        (2, 4, "field-0.vtm", "field", "vts"),
    ];
    for (item, format, file, what, cli_format) in cases {
        press(&mut app, KeyCode::Char('e'));
        for _ in 0..item {
            press(&mut app, KeyCode::Right);
        }
        press(&mut app, KeyCode::Down);
        for _ in 0..format {
            press(&mut app, KeyCode::Right);
        }
        assert!(
            dialog(&app).path.ends_with(&format!("exports/{file}")),
            "{}",
            dialog(&app).path
        );
        press(&mut app, KeyCode::Enter);
        assert!(app.overlay.is_none(), "{what}: {:?}", dialog(&app).error);
        let (msg, kind) = app.message.clone().unwrap();
        assert_eq!(kind, MessageKind::Ok, "{msg}");
        assert!(msg.ends_with(file), "{msg}");
        let path = exports.join(file);
        let tui = std::fs::read(&path).unwrap();
        assert!(path.with_file_name(format!("{file}.meta.json")).exists());
        let cli_out = home.dir.path().join(file);
        cli_export(
            &home,
            &["export", WAKE, "--what", what, "--format", cli_format],
            &cli_out,
        );
        let text = |b: &[u8]| String::from_utf8_lossy(b).into_owned();
        assert_eq!(
            text(&std::fs::read(&cli_out).unwrap()),
            text(&tui),
            "{what}"
        );
    }
    // The series' pieces and the field's blocks are beside their index.
    let frames = std::fs::read_dir(exports.join("wake-series-0"))
        .unwrap()
        .count();
    assert!(frames > 1, "{frames} frames");
    assert!(exports.join("field-0").is_dir());

    // The wake figure as PNG (SVG first, PNG second).
    press(&mut app, KeyCode::Char('e'));
    for _ in 0..3 {
        press(&mut app, KeyCode::Right);
    }
    let screen = render(&app, 120, 40, &home);
    assert!(screen.contains("SVG  PNG"), "{screen}");
    press(&mut app, KeyCode::Down);
    press(&mut app, KeyCode::Right);
    press(&mut app, KeyCode::Enter);
    let (msg, kind) = app.message.clone().unwrap();
    assert_eq!(kind, MessageKind::Ok, "{msg}");
    let png = std::fs::read(exports.join("plot-wake-0.png")).unwrap();
    let reader = png::Decoder::new(std::io::Cursor::new(png.as_slice()))
        .read_info()
        .unwrap();
    // Two panels of a paper column at 300 dpi (504 × 784 px at 144 px/in).
    assert_eq!((reader.info().width, reader.info().height), (1050, 1633));
}
