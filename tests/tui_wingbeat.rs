//! The Wingbeat view (`7`) of a results tab: snapshots at 80 × 24 and
//! 120 × 40 of a hover, a cruise with a retracted upstroke and a glide, a
//! side-by-side comparison, and the play / pause / phase keys as state
//! (TestBackend only, no terminal).

mod tui_support;

use crossterm::event::KeyCode;
use tui_support::*;
use wingbeat::tui::screens::results::wingbeat::{WingLayout, ANIMATION_TICK, FRAMES};
use wingbeat::tui::App;

const SIZES: [(u16, u16); 2] = [(80, 24), (120, 40)];

fn snap(name: &str, home: &Home, app: &App) {
    for (w, h) in SIZES {
        let text = render(app, w, h, home);
        insta::assert_snapshot!(format!("{name}_{w}x{h}"), text);
    }
}

/// The wingbeat session opened on the Wingbeat view of solution `row`
/// (0 hover, 1 cruise, 2 glide).
fn wingbeat_of(row: usize) -> (Home, App) {
    let home = Home::empty();
    home.wingbeats();
    let mut app = home.app();
    app.open_results(home.session_dir(WINGBEATS), WINGBEATS);
    type_str(&mut app, &"j".repeat(row));
    type_str(&mut app, "7");
    (home, app)
}

fn screen(app: &App) -> &wingbeat::tui::screens::results::ResultsScreen {
    &app.results[0]
}

#[test]
fn hover_cruise_and_glide() {
    for (row, name) in [
        (0, "wingbeat_hover"),
        (1, "wingbeat_cruise"),
        (2, "wingbeat_glide"),
    ] {
        let (home, app) = wingbeat_of(row);
        let shown = screen(&app)
            .wingbeat
            .shown
            .as_ref()
            .expect("pictures computed");
        assert!(shown.1.is_ok(), "{name}: {:?}", shown.1.as_ref().err());
        snap(name, &home, &app);
    }
}

#[test]
fn cruise_in_still_air_axes_and_one_projection() {
    let (home, mut app) = wingbeat_of(1);
    type_str(&mut app, "f");
    assert!(screen(&app).wingbeat.still_air);
    snap("wingbeat_cruise_still_air", &home, &app);
    type_str(&mut app, "fv");
    assert_eq!(screen(&app).wingbeat.layout, WingLayout::Side);
    snap("wingbeat_cruise_side", &home, &app);
}

#[test]
fn two_solutions_side_by_side() {
    let (home, mut app) = wingbeat_of(0);
    type_str(&mut app, "m");
    assert_eq!(screen(&app).wingbeat.compare.as_deref(), Some("0.1"));
    type_str(&mut app, "j");
    let w = &screen(&app).wingbeat;
    assert_eq!(w.shown.as_ref().unwrap().0, "1.1");
    assert_eq!(w.compared.as_ref().unwrap().0, "0.1");
    snap("wingbeat_compare_hover_cruise", &home, &app);
    // `m` on the marked solution unmarks it.
    type_str(&mut app, "km");
    assert!(screen(&app).wingbeat.compare.is_none());
}

#[test]
fn play_pause_and_phase_steps() {
    let (_home, mut app) = wingbeat_of(1);
    // Paused and idle: no ticks at all (the fixture has no running job).
    assert!(!app.animating());
    assert_eq!(app.tick_interval(), None);
    assert!(!app.on_tick(), "an idle tick redraws nothing");
    assert_eq!(screen(&app).wingbeat.frame, 0);
    // Space plays: ticks at the animation rate, each one a frame.
    press(&mut app, KeyCode::Char(' '));
    assert!(app.animating());
    assert_eq!(app.tick_interval(), Some(ANIMATION_TICK));
    for k in 1..=3 {
        assert!(app.on_tick());
        assert_eq!(screen(&app).wingbeat.frame, k);
    }
    // The phase wraps after one beat.
    for _ in 3..FRAMES {
        app.on_tick();
    }
    assert_eq!(screen(&app).wingbeat.frame, 0);
    // Another view stops the ticks (the animation only runs in its view).
    type_str(&mut app, "1");
    assert_eq!(app.tick_interval(), None);
    type_str(&mut app, "7");
    assert!(app.animating(), "still playing when coming back");
    // A phase step pauses; `,` steps back across phase 0.
    type_str(&mut app, ".");
    assert!(!app.animating());
    assert_eq!(screen(&app).wingbeat.frame, 1);
    type_str(&mut app, ",,");
    assert_eq!(screen(&app).wingbeat.frame, FRAMES - 1);
    assert_eq!(app.tick_interval(), None);
    // A dialog over the view stops the animation too.
    press(&mut app, KeyCode::Char(' '));
    press(&mut app, KeyCode::Char('?'));
    assert!(!app.animating());
}

#[test]
fn no_color_draws_the_pictures_without_colours() {
    let (_home, mut app) = wingbeat_of(1);
    app.theme = wingbeat::tui::Theme::plain();
    let mut t = ratatui::Terminal::new(ratatui::backend::TestBackend::new(80, 24)).unwrap();
    t.draw(|f| wingbeat::tui::ui::draw(&app, f)).unwrap();
    let buffer = t.backend().buffer();
    let mut braille = 0;
    for cell in buffer.content() {
        assert_eq!(cell.fg, ratatui::style::Color::Reset, "{:?}", cell.symbol());
        assert_eq!(cell.bg, ratatui::style::Color::Reset);
        braille += usize::from(
            cell.symbol()
                .chars()
                .any(|c| ('\u{2801}'..='\u{28ff}').contains(&c)),
        );
    }
    assert!(
        braille > 100,
        "the pictures are drawn ({braille} Braille cells)"
    );
}

#[test]
fn export_dialog_writes_postures_as_vtk() {
    let (home, mut app) = wingbeat_of(1);
    press(&mut app, KeyCode::Char('e'));
    for _ in 0..3 {
        press(&mut app, KeyCode::Right); // solutions → kinematics → forces → postures
    }
    press(&mut app, KeyCode::Down);
    press(&mut app, KeyCode::Right);
    press(&mut app, KeyCode::Right); // CSV → JSON → VTK
    press(&mut app, KeyCode::Enter);
    let file = home.session_dir(WINGBEATS).join("exports/postures-1.1.vtk");
    let text = std::fs::read_to_string(&file).unwrap_or_else(|e| panic!("{e}: {:?}", app.message));
    assert!(text
        .starts_with("# vtk DataFile Version 3.0\nwingbeat postures of 1.1 (body axes, metres)\n"));
    assert!(text.contains("DATASET POLYDATA\n") && text.contains("\nLINES 8 "));
}

#[test]
fn export_dialog_draws_the_wingbeat_figure_as_svg() {
    let (home, mut app) = wingbeat_of(1);
    press(&mut app, KeyCode::Char('e'));
    for _ in 0..9 {
        press(&mut app, KeyCode::Right); // solutions → … → paths → power-curve → … → wingbeat
    }
    press(&mut app, KeyCode::Enter);
    let file = home
        .session_dir(WINGBEATS)
        .join("exports/plot-wingbeat-1.1.svg");
    let text = std::fs::read_to_string(&file).unwrap_or_else(|e| panic!("{e}: {:?}", app.message));
    assert!(text.contains("<svg") && text.trim_end().ends_with("</svg>"));
    for label in [
        "side view",
        "top view",
        "front view",
        "tip path",
        "wrist path",
    ] {
        assert!(text.contains(label), "{label}");
    }
    let meta = file.with_file_name("plot-wingbeat-1.1.svg.meta.json");
    assert!(std::fs::read_to_string(meta)
        .unwrap()
        .contains("\"what\": \"plot wingbeat\""));
}
