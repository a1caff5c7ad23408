//! `wingbeat plot` as a user runs it: every figure of a real speed sweep
//! (run here by `wingbeat run`, small settings) and of a stored wake is a
//! well-formed SVG (parsed by Python's XML parser) of a paper column's width,
//! with the axis labels, units, legend entries and series the figure
//! promises; bad requests exit 2 naming what is wrong.

mod cli_support;
mod readers;
mod tui_support;

use std::path::{Path, PathBuf};

use cli_support::{json, stdout_ok, wingbeat, SMALL_SWEEP};
use tui_support::{Home, FINISHED, WAKE};

/// A home with [`SMALL_SWEEP`] run by `wingbeat run`; the session's id.
fn sweep_home() -> (Home, String) {
    let h = Home::empty();
    let mut args = SMALL_SWEEP.to_vec();
    args.push("--json");
    let doc = json(&wingbeat(h.dir.path(), &args));
    let id = doc["session"].as_str().unwrap().to_string();
    (h, id)
}

/// `wingbeat plot SESSION --what WHAT [ARGS]` to its default path; the
/// path printed and the SVG's text.
fn plot(h: &Home, session: &str, what: &str, extra: &[&str]) -> (PathBuf, String) {
    let mut args = vec!["plot", session, "--what", what];
    args.extend(extra);
    let path = PathBuf::from(stdout_ok(&wingbeat(h.dir.path(), &args)));
    let svg = std::fs::read_to_string(&path).unwrap();
    (path, svg)
}

/// Every `<text>` element's content, trimmed.
fn texts(svg: &str) -> Vec<String> {
    svg.split("<text")
        .skip(1)
        .filter_map(|t| {
            let body = t.split_once('>')?.1;
            Some(body.split_once("</text>")?.0.trim().to_string())
        })
        .collect()
}

fn count(texts: &[String], want: &str) -> usize {
    texts.iter().filter(|t| t.as_str() == want).count()
}

/// The width, height and element count of each SVG, by Python's XML parser.
fn parse_svgs(files: &[&Path]) -> Vec<String> {
    assert!(readers::python_reader("xml.etree.ElementTree"));
    let script = r#"
import sys, xml.etree.ElementTree as ET
for f in sys.argv[1:]:
    root = ET.parse(f).getroot()
    assert root.tag == "{http://www.w3.org/2000/svg}svg", root.tag
    print(root.get("width"), root.get("height"), len(list(root.iter())))
"#;
    readers::run_python("xml", script, files)
}

#[test]
fn every_figure_of_a_speed_sweep_is_an_svg_with_its_axes_and_series() {
    let (h, id) = sweep_home();
    let (curve, curve_svg) = plot(&h, &id, "power-curve", &[]);
    assert!(
        curve.ends_with("exports/plot-power-curve.svg"),
        "{}",
        curve.display()
    );
    let t = texts(&curve_svg);
    assert_eq!(count(&t, "flight speed V (m/s)"), 1, "{t:?}");
    assert_eq!(count(&t, "mechanical power P (W)"), 1);
    // One power line and the two marks, in the legend.
    assert_eq!(count(&t, "P"), 1, "{t:?}");
    assert_eq!(t.iter().filter(|s| s.starts_with("V_mp = ")).count(), 1);
    assert_eq!(t.iter().filter(|s| s.starts_with("V_mc = ")).count(), 1);
    // The sidecar says what the figure is and what produced it.
    let meta: serde_json::Value = serde_json::from_slice(
        &std::fs::read(curve.with_file_name("plot-power-curve.svg.meta.json")).unwrap(),
    )
    .unwrap();
    assert_eq!(meta["info"]["what"], "plot power-curve");
    assert_eq!(meta["info"]["session"], id.as_str());

    let (kin, kin_svg) = plot(&h, &id, "speed-kinematics", &[]);
    let t = texts(&kin_svg);
    assert_eq!(count(&t, "flight speed V (m/s)"), 6, "six panels against V");
    for label in ["f (Hz)", "Φ (°)", "Θ (°)", "γ (°)", "E", "T_d"] {
        assert_eq!(count(&t, label), 1, "{label}: {t:?}");
    }

    let (env, env_svg) = plot(&h, &id, "envelopes", &[]);
    let t = texts(&env_svg);
    for band in ["within 5 %", "within 3 %", "within 1 %", "global minimum"] {
        assert_eq!(count(&t, band), 6, "{band} in each of six panels");
    }

    let (hist, hist_svg) = plot(&h, &id, "histories", &["--solution", "1.1"]);
    assert!(hist.ends_with("exports/plot-histories-1.1.svg"));
    let t = texts(&hist_svg);
    assert_eq!(count(&t, "wingbeat phase t/T"), 3);
    for series in [
        "elevation φ",
        "pronation θ",
        "extension e",
        "e (0 retracted, 1 extended)",
        "P per wing",
    ] {
        assert_eq!(count(&t, series), 1, "{series}: {t:?}");
    }

    let (beat, beat_svg) = plot(&h, &id, "wingbeat", &["--solution", "1.1"]);
    let t = texts(&beat_svg);
    for view in ["side view", "top view", "front view"] {
        assert_eq!(count(&t, view), 1);
    }
    for series in ["8 postures", "tip path", "wrist path"] {
        assert_eq!(count(&t, series), 3, "{series} in each view");
    }
    // Eight outlines and two paths in each of three views.
    assert!(beat_svg.matches("<polyline").count() >= 3 * (8 + 2));

    let sizes = parse_svgs(&[&curve, &kin, &env, &hist, &beat]);
    let size = |s: &String| s.split(' ').take(2).collect::<Vec<_>>().join(" ");
    // A paper column (504 px = 3.5 in at 144 px/in) per grid column.
    assert_eq!(size(&sizes[0]), "504 406");
    assert_eq!(size(&sizes[1]), "1008 1162");
    assert_eq!(size(&sizes[3]), "504 1162");
}

#[test]
fn the_wake_figure_colours_every_marker_by_its_circulation() {
    let h = Home::with_wake();
    let (path, svg) = plot(&h, WAKE, "wake", &[]);
    assert!(
        path.ends_with("exports/plot-wake-0.svg"),
        "{}",
        path.display()
    );
    let wake: serde_json::Value =
        serde_json::from_slice(&std::fs::read(h.session_dir(WAKE).join("wake-0.json")).unwrap())
            .unwrap();
    let markers = wake["markers"].as_array().unwrap().len();
    assert!(markers > 0);
    // One dot per marker in each of the two views, and one in each legend.
    assert_eq!(svg.matches("<circle").count(), 2 * markers + 2);
    let t = texts(&svg);
    assert_eq!(count(&t, "x0 forward (m)"), 2);
    assert_eq!(count(&t, "z0 up (m)"), 1);
    assert_eq!(count(&t, "y0 spanwise (m)"), 1);
    assert_eq!(
        t.iter()
            .filter(|s| s.starts_with("markers, circulation Γ (m²/s): "))
            .count(),
        2
    );
    parse_svgs(&[&path]);
}

#[test]
fn a_figure_the_session_cannot_give_and_a_png_path_exit_2() {
    let h = Home::with_fixtures();
    let out = wingbeat(h.dir.path(), &["plot", FINISHED, "--what", "power-curve"]);
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{err}");
    assert!(
        err.contains(
            "wingbeat plot --what power-curve: study min-power-cruise has no fixed-speed points"
        ),
        "{err}"
    );
    let png = h.dir.path().join("curve.png");
    let out = wingbeat(
        h.dir.path(),
        &[
            "plot",
            FINISHED,
            "--what",
            "wingbeat",
            "--out",
            png.to_str().unwrap(),
        ],
    );
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{err}");
    assert!(err.contains("give a path ending in .svg"), "{err}");
    assert!(!png.exists());
    let out = wingbeat(h.dir.path(), &["plot", FINISHED, "--what", "wake"]);
    assert_eq!(out.status.code(), Some(2));
}
