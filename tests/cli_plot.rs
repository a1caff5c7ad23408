//! `wingbeat plot` as a user runs it: every figure of a real speed sweep
//! (run here by `wingbeat run`, small settings) and of a stored wake is a
//! well-formed SVG (parsed by Python's XML parser) of a paper column's width,
//! with the axis labels, units, legend entries and series the figure
//! promises, and a valid PNG (decoded by the `png` crate) of that size at
//! 300 dpi with its text and series drawn; bad requests and figures a
//! session cannot give exit 2 naming what is allowed.

mod cli_support;
mod readers;
mod tui_support;

use std::path::{Path, PathBuf};

use cli_support::{stdout_ok, wingbeat};
use tui_support::{Home, FINISHED, SCAN, WAKE};

/// A home with [`SMALL_SWEEP`] run by `wingbeat run`; the session's id.
fn sweep_home() -> (Home, String) {
    let h = Home::empty();
    let id = cli_support::small_sweep_session(h.dir.path());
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

/// A decoded PNG: its size, its resolution (pixels per metre) and its
/// 8-bit RGB pixels, row by row.
struct Png {
    width: usize,
    height: usize,
    per_metre: Option<u32>,
    rgb: Vec<u8>,
}

fn decode_png(bytes: &[u8]) -> Png {
    let mut reader = png::Decoder::new(std::io::Cursor::new(bytes))
        .read_info()
        .expect("a valid PNG header");
    let per_metre = reader.info().pixel_dims.and_then(|d| {
        assert_eq!(d.xppu, d.yppu, "square pixels");
        (d.unit == png::Unit::Meter).then_some(d.xppu)
    });
    let mut rgb = vec![0; reader.output_buffer_size().unwrap()];
    let frame = reader.next_frame(&mut rgb).expect("valid PNG data");
    assert_eq!(frame.color_type, png::ColorType::Rgb);
    assert_eq!(frame.bit_depth, png::BitDepth::Eight);
    rgb.truncate(frame.buffer_size());
    Png {
        width: frame.width as usize,
        height: frame.height as usize,
        per_metre,
        rgb,
    }
}

impl Png {
    /// Pixels of rows `rows` and columns `cols` for which `test` holds.
    fn count(
        &self,
        rows: std::ops::Range<usize>,
        cols: std::ops::Range<usize>,
        test: impl Fn([u8; 3]) -> bool,
    ) -> usize {
        rows.flat_map(|y| cols.clone().map(move |x| (y, x)))
            .filter(|&(y, x)| {
                let i = 3 * (y * self.width + x);
                test([self.rgb[i], self.rgb[i + 1], self.rgb[i + 2]])
            })
            .count()
    }

    /// Dark pixels (text, axes) in a region.
    fn dark(&self, rows: std::ops::Range<usize>, cols: std::ops::Range<usize>) -> usize {
        self.count(rows, cols, |[r, g, b]| r < 100 && g < 100 && b < 100)
    }
}

/// A coloured pixel: a series (lines, bands, markers are in colour; text,
/// axes and grid are black or grey on white).
fn coloured([r, g, b]: [u8; 3]) -> bool {
    r.max(g).max(b) - r.min(g).min(b) > 60
}

/// Every figure kind as PNG, drawn with the font bundled in the program
/// (no system font is asked for): a valid 8-bit RGB PNG at 300 dpi of the
/// SVG's size in inches (504 px at 144 px/in = 3.5 in = 1050 px), its
/// resolution in the pHYs chunk, with text in the title band and the axis
/// label bands, and the series drawn. Not pixel-exact.
#[test]
fn every_figure_as_png_has_its_size_text_and_series() {
    let (h, id) = sweep_home();
    let wake = Home::with_wake();
    let dir = h.dir.path();
    // (home, session, figure, --solution, SVG size in px)
    let figures = [
        (&h, id.as_str(), "power-curve", None, (504, 406)),
        (&h, &id, "speed-kinematics", None, (1008, 1162)),
        (&h, &id, "envelopes", None, (1008, 1162)),
        (&h, &id, "histories", Some("1.1"), (504, 1162)),
        (&h, &id, "wingbeat", Some("1.1"), (504, 1162)),
        (&wake, WAKE, "wake", None, (504, 784)),
    ];
    for (home, session, what, solution, svg_px) in figures {
        let out = dir.join(format!("{what}.png"));
        let mut args = vec![
            "plot",
            session,
            "--what",
            what,
            "--out",
            out.to_str().unwrap(),
        ];
        if let Some(s) = solution {
            args.extend(["--solution", s]);
        }
        let printed = stdout_ok(&wingbeat(home.dir.path(), &args));
        assert_eq!(printed, out.display().to_string());
        let png = decode_png(&std::fs::read(&out).unwrap());
        let px = |n: usize| (n as f64 * 300.0 / 144.0).round() as usize;
        assert_eq!(
            (png.width, png.height),
            (px(svg_px.0), px(svg_px.1)),
            "{what}"
        );
        assert_eq!(png.per_metre, Some(11811), "{what}: 300 dpi = 11811 px/m");
        let (w, hgt) = (png.width, png.height);
        // The title (the figure's 28 px band at the top) is text only.
        let title = png.dark(0..px(28), 0..w);
        assert!(title > 200, "{what}: title band has {title} dark pixels");
        // The x-axis label and numbers of the bottom panel (its lowest
        // 40 px, above the 8 px margin), the y-axis label and numbers (the
        // leftmost 58 px after the margin).
        let x_axis = png.dark(hgt - px(48)..hgt - px(8), px(66)..w - px(8));
        assert!(x_axis > 200, "{what}: x-axis band has {x_axis} dark pixels");
        let y_axis = png.dark(px(28)..hgt - px(48), px(8)..px(66));
        assert!(y_axis > 200, "{what}: y-axis band has {y_axis} dark pixels");
        let series = png.count(px(28)..hgt, 0..w, coloured);
        assert!(series > 500, "{what}: {series} pixels of its series");
        let meta: serde_json::Value = serde_json::from_slice(
            &std::fs::read(out.with_file_name(format!("{what}.png.meta.json"))).unwrap(),
        )
        .unwrap();
        assert_eq!(meta["info"]["what"], format!("plot {what}"));
        assert_eq!(meta["info"]["format"], "png");
    }

    // --dpi keeps the printed size; --format png picks the default path;
    // `--out -` takes a PNG too.
    let power_curve_png = |extra: &[&str]| {
        let mut args = vec![
            "plot",
            id.as_str(),
            "--what",
            "power-curve",
            "--format",
            "png",
        ];
        args.extend(extra);
        wingbeat(dir, &args)
    };
    let out = power_curve_png(&["--dpi", "150"]);
    let path = PathBuf::from(stdout_ok(&out));
    assert!(
        path.ends_with("exports/plot-power-curve.png"),
        "{}",
        path.display()
    );
    let png = decode_png(&std::fs::read(&path).unwrap());
    assert_eq!((png.width, png.height), (525, 423));
    assert_eq!(png.per_metre, Some(5906));
    let out = power_curve_png(&["--out", "-"]);
    assert!(out.status.success());
    assert_eq!(decode_png(&out.stdout).width, 1050);
}

#[test]
fn bad_figure_outputs_exit_2_naming_what_is_allowed() {
    let h = Home::with_fixtures();
    let dir = h.dir.path();
    let file = |name: &str| dir.join(name).to_str().unwrap().to_string();
    let (pdf, svg, png) = (file("curve.pdf"), file("curve.svg"), file("curve.png"));
    let contradicts = format!("--format png contradicts --out {svg} (a .svg file)");
    let cases: [(Vec<&str>, &str); 5] = [
        (vec!["--out", &pdf], "give a path ending in .svg or .png"),
        (vec!["--format", "png", "--out", &svg], &contradicts),
        (vec!["--dpi", "300"], "--dpi applies to PNG figures"),
        (
            vec!["--format", "png", "--dpi", "10"],
            "--dpi 10 is out of range (allowed: 72–1200",
        ),
        (
            vec!["--out", &png, "--dpi", "5000"],
            "--dpi 5000 is out of range",
        ),
    ];
    for (extra, want) in cases {
        let mut args = vec!["plot", FINISHED, "--what", "wingbeat"];
        args.extend(&extra);
        let out = wingbeat(dir, &args);
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{extra:?}: {err}");
        assert!(err.contains(want), "{extra:?}: {err}");
    }
    for file in ["curve.pdf", "curve.svg", "curve.png"] {
        assert!(!dir.join(file).exists(), "{file}");
        assert!(!h.session_dir(FINISHED).join("exports").join(file).exists());
    }
}

/// Each session kind gives the figures that make sense for it, and a
/// figure it cannot give exits 2 saying why and naming those it gives: a
/// single-point optimisation its solution's histories and wingbeat, a wake
/// study its wake, a scan none.
#[test]
fn a_figure_the_session_cannot_give_exits_2_naming_the_figures_it_gives() {
    let h = Home::with_fixtures();
    h.wake();
    h.scan();
    let cases = [
        (
            FINISHED,
            "power-curve",
            "wingbeat plot --what power-curve: study min-power-cruise has no fixed-speed points \
             (it needs a speed sweep); this session's figures: histories, wingbeat",
        ),
        (
            FINISHED,
            "wake",
            "wingbeat plot --what wake: study min-power-cruise is not a wake study; this \
             session's figures: histories, wingbeat",
        ),
        (
            WAKE,
            "wingbeat",
            "wingbeat plot --what wingbeat: study wake-convergence has no solution (it needs an \
             optimisation); this session's figures: wake",
        ),
        (
            WAKE,
            "envelopes",
            "study wake-convergence has no fixed-speed points (it needs a speed sweep); this \
             session's figures: wake",
        ),
        (
            SCAN,
            "histories",
            "study pronation-scan has no solution (it needs an optimisation); this session gives \
             no figure (`wingbeat export --what tables` writes its tables)",
        ),
    ];
    for (session, what, want) in cases {
        let out = wingbeat(h.dir.path(), &["plot", session, "--what", what]);
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{session} {what}: {err}");
        assert!(err.contains(want), "{session} {what}: {err}");
    }
    // And those it names it gives.
    for what in ["histories", "wingbeat"] {
        stdout_ok(&wingbeat(h.dir.path(), &["plot", FINISHED, "--what", what]));
    }
    stdout_ok(&wingbeat(h.dir.path(), &["plot", WAKE, "--what", "wake"]));
}
