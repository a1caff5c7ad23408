//! `wingbeat export --what postures|paths` and `wingbeat eval --paths` as a
//! script uses them: CSV columns, JSON, legacy VTK and VTK XML read back by
//! VTK's own readers (ParaView's), PyVista and meshio (required under
//! `.ci/run`), and bad input.

mod cli_support;
mod tui_support;

mod readers;

use std::path::Path;
use std::process::Output;

use cli_support::wingbeat;
use tui_support::{Home, WINGBEATS};

fn home() -> Home {
    let h = Home::empty();
    h.wingbeats();
    h
}

fn export(h: &Home, extra: &[&str]) -> (Output, String) {
    let out_path = h.dir.path().join("out.file");
    // Each export of a test replaces the last one's file: --force.
    let mut args = vec![
        "export",
        WINGBEATS,
        "--out",
        out_path.to_str().unwrap(),
        "--force",
    ];
    args.extend_from_slice(extra);
    let out = wingbeat(h.dir.path(), &args);
    let text = std::fs::read_to_string(&out_path).unwrap_or_default();
    (out, text)
}

fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

fn rows(csv: &str) -> Vec<Vec<String>> {
    csv.lines()
        .map(|l| l.split(',').map(str::to_string).collect())
        .collect()
}

/// Stations of the outline: 33 element boundaries and the wrist.
const STATIONS: usize = 34;

#[test]
fn postures_csv_has_one_row_per_instant_and_station() {
    let h = home();
    let (out, csv) = export(&h, &["--what", "postures", "--solution", "1.1"]);
    assert!(out.status.success(), "{}", stderr(&out));
    let r = rows(&csv);
    assert_eq!(
        r[0].join(","),
        "posture,phase,time_s,stroke,elevation_deg,pronation_deg,extension,span_m,chord_m,\
         le_x_m,le_y_m,le_z_m,qc_x_m,qc_y_m,qc_z_m,te_x_m,te_y_m,te_z_m"
    );
    assert_eq!(r.len(), 1 + 8 * STATIONS);
    // Posture 0 at phase 0 (top of the downstroke); posture 4 at phase ½ upstroke.
    assert_eq!((r[1][0].as_str(), r[1][3].as_str()), ("0", "downstroke"));
    assert_eq!(r[1 + 4 * STATIONS][3], "upstroke");
    let num = |s: &str| s.parse::<f64>().unwrap();
    // The root station's quarter chord is the shoulder (the origin in body axes).
    for qc in &r[1][12..15] {
        assert_eq!(num(qc), 0.0);
    }
    // The wrist row is at w = (1 − h) l* = 0.0832 m.
    assert!(r[1..STATIONS + 1]
        .iter()
        .any(|row| (num(&row[7]) - 0.0832).abs() < 1e-12));
}

#[test]
fn paths_csv_and_json_of_a_hover_in_both_frames() {
    let h = home();
    let (out, csv) = export(
        &h,
        &["--what", "paths", "--solution", "0.1", "--instants", "40"],
    );
    assert!(out.status.success(), "{}", stderr(&out));
    let r = rows(&csv);
    assert_eq!(r[0][..4].join(","), "sample,phase,time_s,stroke");
    assert_eq!(r[0][13], "tip_radius_m");
    assert_eq!(r.len(), 41);
    for row in &r[1..] {
        // Hover with E = 1: the tip stays at l* from the shoulder.
        assert!((row[13].parse::<f64>().unwrap() - 0.32).abs() < 1e-9);
    }
    let (out, json) = export(
        &h,
        &[
            "--what",
            "paths",
            "--solution",
            "1.1",
            "--format",
            "json",
            "--frame",
            "still-air",
        ],
    );
    assert!(out.status.success(), "{}", stderr(&out));
    let v: serde_json::Value = serde_json::from_str(&json).unwrap();
    assert_eq!(v["info"]["frame"]["kind"], "flight-path");
    assert_eq!(v["info"]["frame"]["speed_ms"], 12.1);
    let samples = v["samples"].as_array().unwrap();
    assert_eq!(samples.len(), 100);
    // In still air the shoulder advances at V: x0 = V t.
    let last = &samples[99];
    let (t, x) = (
        last["time_s"].as_f64().unwrap(),
        last["shoulder"][0].as_f64().unwrap(),
    );
    assert!((x - 12.1 * t).abs() < 1e-12);
    let (out, json) = export(&h, &["--what", "postures", "--format", "json"]);
    assert!(out.status.success(), "{}", stderr(&out));
    let v: serde_json::Value = serde_json::from_str(&json).unwrap();
    assert_eq!(
        v["info"]["source"], "0.1",
        "default: the best of the first point"
    );
    assert_eq!(v["postures"].as_array().unwrap().len(), 8);
    assert_eq!(
        v["postures"][0]["pose"]["stations"]
            .as_array()
            .unwrap()
            .len(),
        STATIONS
    );
}

#[test]
fn bad_instants_and_solutions_exit_2_naming_the_input() {
    let h = home();
    for (extra, needle) in [
        (
            vec!["--what", "postures", "--instants", "0"],
            "--instants 0",
        ),
        (
            vec!["--what", "paths", "--instants", "1"],
            "allowed: 2–100000",
        ),
        (
            vec!["--what", "postures", "--solution", "7.1"],
            "no solution `7.1`",
        ),
    ] {
        let (out, _) = export(&h, &extra);
        assert_eq!(out.status.code(), Some(2), "{extra:?}: {}", stderr(&out));
        assert!(stderr(&out).contains(needle), "{extra:?}: {}", stderr(&out));
    }
}

#[test]
fn eval_writes_tip_and_wrist_paths() {
    let h = home();
    let file = h.dir.path().join("paths.csv");
    let mut args = cli_support::TABLE4_EVAL.to_vec();
    args.extend(["--timesteps", "64", "--paths", file.to_str().unwrap()]);
    let out = wingbeat(h.dir.path(), &args);
    assert!(out.status.success(), "{}", stderr(&out));
    let r = rows(&std::fs::read_to_string(&file).unwrap());
    assert_eq!(r.len(), 65);
    assert_eq!(r[0][4..7].join(","), "tip_x_m,tip_y_m,tip_z_m");
    // Mid-downstroke (sample 16): fully extended, tip at l*.
    assert!((r[17][13].parse::<f64>().unwrap() - 0.32).abs() < 1e-12);
}

/// The CLI's POLYDATA files through VTK's legacy reader (ParaView's), when
/// python3 has `vtk`; otherwise a note.
#[test]
fn vtk_exports_read_back_with_vtks_reader() {
    if !readers::python_reader("vtk") {
        return;
    }
    let h = home();
    let dir = h.dir.path();
    let postures = dir.join("postures.vtk");
    let paths = dir.join("paths.vtk");
    for (what, file) in [("postures", &postures), ("paths", &paths)] {
        export_picture(dir, what, "vtk", file);
    }
    let script = r#"
import sys, vtk
for f in sys.argv[1:]:
    r = vtk.vtkPolyDataReader()
    r.SetFileName(f)
    r.ReadAllScalarsOn()  # as ParaView does; by default only the first SCALARS is read
    r.Update()
    d = r.GetOutput()
    pd = d.GetPointData()
    names = sorted(pd.GetArrayName(i) for i in range(pd.GetNumberOfArrays()))
    cd = d.GetCellData()
    cnames = sorted(cd.GetArrayName(i) for i in range(cd.GetNumberOfArrays()))
    ph = pd.GetArray("phase").GetRange()
    print(d.GetNumberOfPoints(), d.GetNumberOfLines(), ",".join(names), ",".join(cnames), ph[0], ph[1])
"#;
    let lines = readers::run_python("vtk", script, &[&postures, &paths]);
    // 8 closed outlines of 2 × 34 + 1 points.
    assert_eq!(
        lines[0],
        format!(
            "{} 8 phase downstroke,phase,posture 0.0 0.875",
            8 * (2 * STATIONS + 1)
        )
    );
    // Tip and wrist, 100 samples each, closed over the beat.
    assert_eq!(lines[1], "202 2 downstroke,phase point 0.0 0.99");
}

/// `wingbeat export WINGBEATS --what WHAT --solution 1.1 --format FORMAT
/// --out FILE`, which must succeed.
fn export_picture(home: &Path, what: &str, format: &str, file: &Path) {
    let f = file.to_str().unwrap();
    let args = [
        "export",
        WINGBEATS,
        "--what",
        what,
        "--solution",
        "1.1",
        "--format",
        format,
        "--out",
        f,
    ];
    let out = wingbeat(home, &args);
    assert!(out.status.success(), "{}", stderr(&out));
}

/// The same postures and paths as VTK XML: `.vtp` through VTK's XML reader
/// and PyVista, `.vtu` through meshio, as `wingbeat export` writes them.
#[test]
fn vtk_xml_exports_read_back_with_vtk_pyvista_and_meshio() {
    let h = home();
    let dir = h.dir.path();
    let mut files = Vec::new();
    for what in ["postures", "paths"] {
        for format in ["vtp", "vtu"] {
            let file = dir.join(format!("{what}.{format}"));
            export_picture(dir, what, format, &file);
            files.push(file);
        }
    }
    let [postures_vtp, postures_vtu, paths_vtp, paths_vtu] = [0, 1, 2, 3].map(|i| &files[i]);
    if readers::python_reader("vtk") {
        let script = r#"
import sys, vtk
for f in sys.argv[1:]:
    r = vtk.vtkXMLPolyDataReader() if f.endswith(".vtp") else vtk.vtkXMLUnstructuredGridReader()
    r.SetFileName(f)
    r.Update()
    d = r.GetOutput()
    pd, cd = d.GetPointData(), d.GetCellData()
    names = sorted(pd.GetArrayName(i) for i in range(pd.GetNumberOfArrays()))
    cnames = sorted(cd.GetArrayName(i) for i in range(cd.GetNumberOfArrays()))
    print(d.GetNumberOfPoints(), d.GetNumberOfCells(), ",".join(names), ",".join(cnames))
"#;
        let lines = readers::run_python(
            "vtk",
            script,
            &[postures_vtp, postures_vtu, paths_vtp, paths_vtu],
        );
        let outline = 2 * STATIONS + 1;
        assert_eq!(
            lines[0],
            format!("{} 8 phase downstroke,phase,posture", 8 * outline)
        );
        assert_eq!(
            lines[1],
            format!(
                "{} {} phase downstroke,phase,posture",
                8 * outline,
                8 * (outline - 1)
            )
        );
        assert_eq!(lines[2], "202 2 downstroke,phase point");
        assert_eq!(lines[3], "202 200 downstroke,phase point");
    }
    if readers::python_reader("pyvista") {
        let lines = readers::pyvista_points_and_max("phase", 6, &[postures_vtp, paths_vtp]);
        assert_eq!(
            lines,
            [
                format!("{} 0.875", 8 * (2 * STATIONS + 1)),
                "202 0.99".into()
            ]
        );
    }
    if readers::python_reader("meshio") {
        let script = r#"
import sys, meshio
for f in sys.argv[1:]:
    m = meshio.read(f)
    lines = sum(len(c.data) for c in m.cells if c.type == "line")
    print(len(m.points), lines, ",".join(sorted(m.point_data)), ",".join(sorted(m.cell_data)))
"#;
        let lines = readers::run_python("meshio", script, &[postures_vtu, paths_vtu]);
        assert_eq!(
            lines[0],
            format!("{} {} phase downstroke,phase,posture", 8 * 69, 8 * 68)
        );
        assert_eq!(lines[1], "202 200 downstroke,phase point");
    }
}
