//! `wingbeat export` of a real wake study (run here by `wingbeat run`, small
//! settings): the wake, the wake series and the field planes in every format,
//! each file read back as written — VTK's own readers (ParaView's), PyVista,
//! meshio and pandas (required under `.ci/run`; see `tests/readers`).

mod cli_support;
mod readers;
mod tui_support;

use std::path::{Path, PathBuf};
use std::process::Output;

use cli_support::stdout_ok;
use cli_support::wingbeat;
use tui_support::{Home, WINGBEATS};

/// Control points, releases per beat, beats: 2 × 4 × 5 × 2 = 80 markers.
const K: usize = 4;
const RELEASES: usize = 10;
const BEATS: usize = 2;

/// A home with the wake of the Table 4 wingbeat (solution 1.1 of the
/// pictures fixture) simulated by `wingbeat run`; returns it and the wake
/// session's directory.
fn wake_home() -> (Home, PathBuf) {
    let h = Home::empty();
    h.wingbeats();
    let from = format!("from={WINGBEATS}");
    let k = format!("wake.control_points={K}");
    let r = format!("wake.releases_per_beat={RELEASES}");
    let b = format!("wake.beats={BEATS}");
    let sets = [
        from.as_str(),
        "solution=1.1",
        &k,
        &r,
        "wake.steps_per_beat=40",
        &b,
        "wake.elements=8",
    ];
    let mut args = vec!["run", "wake-min-power-cruise", "--json"];
    for s in &sets {
        args.extend(["--set", s]);
    }
    let out = wingbeat(h.dir.path(), &args);
    let doc: serde_json::Value = serde_json::from_str(&stdout_ok(&out)).unwrap();
    let id = doc["session"].as_str().unwrap().to_string();
    let dir = h.session_dir(&id);
    (h, dir)
}

/// `wingbeat export SESSION --what WHAT --format FORMAT` to its default
/// path; returns the path it printed.
fn export(h: &Home, session: &Path, what: &str, format: &str) -> PathBuf {
    let s = session.to_str().unwrap();
    let out = wingbeat(
        h.dir.path(),
        &["export", s, "--what", what, "--format", format],
    );
    PathBuf::from(stdout_ok(&out))
}

/// `wingbeat export SESSION --what WHAT --format FORMAT --out OUT`.
fn export_to(h: &Home, session: &Path, what: &str, format: &str, out: &Path) -> Output {
    let s = session.to_str().unwrap();
    let o = out.to_str().unwrap();
    let args = ["export", s, "--what", what, "--format", format, "--out", o];
    wingbeat(h.dir.path(), &args)
}

const MARKERS: usize = 2 * K * RELEASES * BEATS;

#[test]
fn wake_files_open_in_vtk_pyvista_and_meshio() {
    let (h, s) = wake_home();
    let vtp = export(&h, &s, "wake", "vtp");
    let vtu = export(&h, &s, "wake", "vtu");
    let legacy = export(&h, &s, "wake", "vtk");
    assert!(vtp.ends_with("exports/wake-0.vtp"), "{}", vtp.display());
    if readers::python_reader("vtk") {
        let script = r#"
import sys, vtk
for f, reader in zip(sys.argv[1:], [vtk.vtkXMLPolyDataReader(), vtk.vtkXMLUnstructuredGridReader(), vtk.vtkPolyDataReader()]):
    reader.SetFileName(f)
    if hasattr(reader, "ReadAllScalarsOn"):
        reader.ReadAllScalarsOn(); reader.ReadAllVectorsOn()
    reader.Update()
    d = reader.GetOutput()
    pd = d.GetPointData()
    names = sorted(pd.GetArrayName(i) for i in range(pd.GetNumberOfArrays()))
    print(d.GetClassName(), d.GetNumberOfPoints(), d.GetNumberOfCells(), ",".join(names), repr(pd.GetArray("release_time_s").GetRange()[1]))
"#;
        let lines = readers::run_python("vtk", script, &[&vtp, &vtu, &legacy]);
        // Vertices, K polylines per wing, (K − 1) × (rows − 1) quads per wing.
        let rows = RELEASES * BEATS;
        let (lines_n, quads) = (2 * K, 2 * (K - 1) * (rows - 1));
        let poly: Vec<&str> = lines[0].split(' ').collect();
        assert_eq!(poly[0], "vtkPolyData");
        assert_eq!(poly[1], MARKERS.to_string());
        assert_eq!(poly[2], (MARKERS + lines_n + quads).to_string());
        assert_eq!(
            poly[3],
            "circulation_m2_s,filament,release_index,release_time_s,strength_m3_s,strength_magnitude_m3_s,wing"
        );
        let grid: Vec<&str> = lines[1].split(' ').collect();
        assert_eq!(grid[0], "vtkUnstructuredGrid");
        // Polylines as their two-point pieces.
        assert_eq!(grid[2], (MARKERS + 2 * K * (rows - 1) + quads).to_string());
        assert_eq!(grid[4], poly[4], "the same last release time");
        assert!(lines[2].starts_with(&format!("vtkPolyData {MARKERS} ")));
        // The last release is at (rows − 1) T/f_w of the 1/9.15 s beat.
        let t: f64 = poly[4].parse().unwrap();
        assert!((t - (rows - 1) as f64 / (RELEASES as f64 * 9.15)).abs() < 1e-12);
    }
    if readers::python_reader("meshio") {
        let script = r#"
import sys, meshio
m = meshio.read(sys.argv[1])
kinds = {c.type: len(c.data) for c in m.cells}
print(len(m.points), kinds.get("vertex", 0), kinds.get("line", 0), kinds.get("quad", 0), ",".join(sorted(m.point_data)))
"#;
        let lines = readers::run_python("meshio", script, &[&vtu]);
        let rows = RELEASES * BEATS;
        assert_eq!(
            lines[0],
            format!(
                "{MARKERS} {MARKERS} {} {} circulation_m2_s,filament,release_index,release_time_s,strength_m3_s,strength_magnitude_m3_s,wing",
                2 * K * (rows - 1),
                2 * (K - 1) * (rows - 1)
            )
        );
    }
    if readers::python_reader("pyvista") {
        let lines = readers::pyvista_points_and_max("circulation_m2_s", 12, &[&vtp, &vtu, &legacy]);
        assert!(lines.iter().all(|l| l == &lines[0]), "{lines:?}");
        assert!(lines[0].starts_with(&format!("{MARKERS} ")));
    }
}

#[test]
fn the_wake_series_plays_in_pyvista_and_every_piece_opens_in_vtk_and_meshio() {
    let (h, s) = wake_home();
    let pvd = export(&h, &s, "wake-series", "vtp");
    let pvd_u = PathBuf::from(stdout_ok(&export_to(
        &h,
        &s,
        "wake-series",
        "vtu",
        &h.dir.path().join("series-u.pvd"),
    )));
    // The collection's info: one sidecar beside its index.
    let meta: serde_json::Value = serde_json::from_slice(
        &std::fs::read(h.dir.path().join("series-u.pvd.meta.json")).unwrap(),
    )
    .unwrap();
    assert_eq!(meta["schema_version"], 1);
    assert_eq!(meta["file"], "series-u.pvd");
    assert_eq!(meta["info"]["what"], "wake-series");
    assert_eq!(meta["info"]["solution"], "0");
    assert!(
        pvd.ends_with("exports/wake-series-0.pvd"),
        "{}",
        pvd.display()
    );
    let frames = RELEASES * BEATS + 1;
    let pieces = std::fs::read_dir(pvd.with_extension("")).unwrap().count();
    assert_eq!(pieces, frames, "one piece per release and the end");
    if readers::python_reader("vtk") {
        // VTK has no .pvd reader outside ParaView: parse it, read each piece.
        let script = r#"
import sys, os, vtk, xml.etree.ElementTree as ET
for pvd, cls in [(sys.argv[1], vtk.vtkXMLPolyDataReader), (sys.argv[2], vtk.vtkXMLUnstructuredGridReader)]:
    base = os.path.dirname(pvd)
    out = []
    for ds in ET.parse(pvd).getroot().iter("DataSet"):
        r = cls(); r.SetFileName(os.path.join(base, ds.get("file"))); r.Update()
        d = r.GetOutput()
        t = d.GetFieldData().GetArray("TimeValue").GetValue(0)
        assert abs(t - float(ds.get("timestep"))) < 1e-15, (t, ds.get("timestep"))
        rel = d.GetPointData().GetArray("release_time_s")
        circ = d.GetPointData().GetArray("circulation_m2_s")
        assert rel is not None and circ is not None
        out.append(str(d.GetNumberOfPoints()))
    print(" ".join(out))
"#;
        let lines = readers::run_python("vtk", script, &[&pvd, &pvd_u]);
        let want: Vec<String> = (0..frames)
            .map(|i| (2 * K * (i + 1).min(RELEASES * BEATS)).to_string())
            .collect();
        assert_eq!(
            lines[0],
            want.join(" "),
            "the wake grows by one row a release"
        );
        assert_eq!(lines[1], lines[0]);
    }
    if readers::python_reader("pyvista") {
        let script = r#"
import sys, pyvista as pv
r = pv.get_reader(sys.argv[1])
print(len(r.time_values), repr(r.time_values[-1]))
r.set_active_time_point(5)
m = r.read()[0]
print(m.n_points, sorted(m.point_data.keys())[:2])
"#;
        let lines = readers::run_python("pyvista", script, &[&pvd]);
        let end = BEATS as f64 / 9.15;
        let (n, t_end) = lines[0].split_once(' ').unwrap();
        assert_eq!(n, frames.to_string());
        assert!(
            (t_end.parse::<f64>().unwrap() - end).abs() < 1e-12,
            "{}",
            lines[0]
        );
        assert_eq!(
            lines[1],
            format!("{} ['circulation_m2_s', 'filament']", 2 * K * 6)
        );
    }
    if readers::python_reader("meshio") {
        let piece = pvd_u.with_extension("").join("frame-0003.vtu");
        let script = r#"
import sys, meshio
m = meshio.read(sys.argv[1])
print(len(m.points), sorted(m.point_data)[0])
"#;
        let lines = readers::run_python("meshio", script, &[&piece]);
        assert_eq!(lines[0], format!("{} circulation_m2_s", 2 * K * 4));
    }
}

#[test]
fn every_field_plane_opens_in_vtk_pyvista_and_meshio() {
    let (h, s) = wake_home();
    let vtm = export(&h, &s, "field", "vts");
    let vtu = export(&h, &s, "field", "vtu");
    let legacy = export(&h, &s, "field", "vtk");
    assert!(vtm.ends_with("exports/field-0.vtm"), "{}", vtm.display());
    // Two planes (x = −0.5, −1 m) at two phases (¼, ¾): four 41 × 41 grids.
    let (grids, nodes) = (4, 41 * 41);
    if readers::python_reader("vtk") {
        let script = r#"
import sys, vtk
r = vtk.vtkXMLMultiBlockDataReader(); r.SetFileName(sys.argv[1]); r.Update()
mb = r.GetOutput()
for i in range(mb.GetNumberOfBlocks()):
    b = mb.GetBlock(i)
    fd = b.GetFieldData()
    name = mb.GetMetaData(i).Get(vtk.vtkCompositeDataSet.NAME())
    print(b.GetClassName(), b.GetNumberOfPoints(), b.GetExtent(), fd.GetArray("plane").GetValue(0), fd.GetArray("phase").GetValue(0), name)
u = vtk.vtkXMLUnstructuredGridReader(); u.SetFileName(sys.argv[2]); u.Update()
g = u.GetOutput()
print(g.GetNumberOfPoints(), g.GetNumberOfCells(), g.GetPointData().GetArray("grid").GetRange())
l = vtk.vtkUnstructuredGridReader(); l.SetFileName(sys.argv[3]); l.ReadAllScalarsOn(); l.ReadAllVectorsOn(); l.Update()
print(l.GetOutput().GetNumberOfPoints(), l.GetOutput().GetPointData().GetArray("vorticity_x_per_s").GetRange() == g.GetPointData().GetArray("vorticity_x_per_s").GetRange())
"#;
        let lines = readers::run_python("vtk", script, &[&vtm, &vtu, &legacy]);
        assert_eq!(
            lines[..grids],
            [
                "vtkStructuredGrid 1681 (0, 0, 0, 40, 0, 40) 0.0 0.25 plane 0 (x = -0.5 m), phase 0.25",
                "vtkStructuredGrid 1681 (0, 0, 0, 40, 0, 40) 1.0 0.25 plane 1 (x = -1 m), phase 0.25",
                "vtkStructuredGrid 1681 (0, 0, 0, 40, 0, 40) 0.0 0.75 plane 0 (x = -0.5 m), phase 0.75",
                "vtkStructuredGrid 1681 (0, 0, 0, 40, 0, 40) 1.0 0.75 plane 1 (x = -1 m), phase 0.75",
            ]
        );
        assert_eq!(
            lines[grids],
            format!("{} {} (0.0, 3.0)", grids * nodes, grids * 40 * 40)
        );
        assert_eq!(lines[grids + 1], format!("{} True", grids * nodes));
    }
    if readers::python_reader("meshio") {
        let script = r#"
import sys, meshio
for f in sys.argv[1:]:
    m = meshio.read(f)
    print(len(m.points), sum(len(c.data) for c in m.cells if c.type == "quad"), ",".join(sorted(m.point_data)))
"#;
        let lines = readers::run_python("meshio", script, &[&vtu, &legacy]);
        let want = format!(
            "{} {} grid,induced_velocity_ms,phase,plane,time_s,vorticity_x_per_s",
            grids * nodes,
            grids * 40 * 40
        );
        assert_eq!(lines, [want.clone(), want]);
    }
    if readers::python_reader("pyvista") {
        let script = r#"
import sys, pyvista as pv
mb = pv.read(sys.argv[1])
print(mb.n_blocks, [b.n_points for b in mb])
"#;
        let lines = readers::run_python("pyvista", script, &[&vtm]);
        assert_eq!(lines[0], "4 [1681, 1681, 1681, 1681]");
    }
}

#[test]
fn wake_tables_parse_in_pandas_with_planes_phases_and_frames_told_apart() {
    let (h, s) = wake_home();
    let field = export(&h, &s, "field", "csv");
    let wake = export(&h, &s, "wake", "csv");
    let series = export(&h, &s, "wake-series", "csv");
    if !readers::python_reader("pandas") {
        return;
    }
    let script = r#"
import sys, pandas as pd
f = pd.read_csv(sys.argv[1])
assert all(str(t) in ("int64", "float64") for t in f.dtypes), f.dtypes
print(list(f.columns))
print(f.groupby(["plane", "phase"]).size().to_dict())
print(sorted((int(p), sorted(float(x) for x in xs)) for p, xs in f.groupby("plane")["x_m"].unique().items()))
w = pd.read_csv(sys.argv[2])
print(len(w), w["wing"].unique().tolist())
s = pd.read_csv(sys.argv[3])
print(s["frame"].nunique(), len(s[s["frame"] == s["frame"].max()]))
"#;
    let lines = readers::run_python("pandas", script, &[&field, &wake, &series]);
    assert_eq!(
        lines[0],
        "['plane', 'phase', 'time_s', 'x_m', 'y_m', 'z_m', 'velocity_x_ms', 'velocity_y_ms', 'velocity_z_ms', 'vorticity_x_per_s']"
    );
    assert_eq!(
        lines[1],
        "{(0, 0.25): 1681, (0, 0.75): 1681, (1, 0.25): 1681, (1, 0.75): 1681}"
    );
    assert_eq!(lines[2], "[(0, [-0.5]), (1, [-1.0])]");
    assert_eq!(lines[3], format!("{MARKERS} ['left', 'right']"));
    assert_eq!(
        lines[4],
        format!("{} {MARKERS}", RELEASES * BEATS + 1),
        "the last frame is the final wake"
    );
}

#[test]
fn a_wake_without_a_series_and_a_wrong_format_say_so() {
    let (h, s) = wake_home();
    std::fs::remove_file(s.join("wake-series-0.json")).unwrap();
    let out = wingbeat(
        h.dir.path(),
        &[
            "export",
            s.to_str().unwrap(),
            "--what",
            "wake-series",
            "--format",
            "vtp",
        ],
    );
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{err}");
    assert!(err.contains("stores no wake series for case 0"), "{err}");
    for (what, format, allowed) in [
        ("wake", "vts", "csv, json, vtk, vtp, vtu"),
        ("field", "vtp", "csv, json, vtk, vtu, vts"),
        ("solutions", "vtu", "csv, json"),
    ] {
        let out = wingbeat(
            h.dir.path(),
            &[
                "export",
                s.to_str().unwrap(),
                "--what",
                what,
                "--format",
                format,
            ],
        );
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{err}");
        assert!(
            err.contains(&format!(
                "--format {format} does not apply to --what {what} (allowed: {allowed})"
            )),
            "{err}"
        );
    }
    // A collection's path must name its index file.
    let out = export_to(&h, &s, "field", "vts", &h.dir.path().join("planes"));
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{err}");
    assert!(err.contains("give a path ending in .vtm"), "{err}");
}

/// The wake's JSON exports and a collection's sidecar validate against
/// `wingbeat schema` (`jsonschema`, required under `.ci/run`).
#[test]
fn wake_json_exports_and_a_collections_sidecar_match_their_schemas() {
    let (h, s) = wake_home();
    let dir = h.dir.path();
    let wake = export(&h, &s, "wake", "json");
    let series = export(&h, &s, "wake-series", "json");
    let pvd = export(&h, &s, "wake-series", "vtp");
    let sidecar = pvd.with_file_name("wake-series-0.pvd.meta.json");
    let mut files = Vec::new();
    for (name, doc) in [
        ("export-wake", &wake),
        ("export-wake-series", &series),
        ("export-sidecar", &sidecar),
    ] {
        let schema = dir.join(format!("{name}.schema.json"));
        std::fs::write(&schema, stdout_ok(&wingbeat(dir, &["schema", name]))).unwrap();
        files.push(schema);
        files.push(doc.clone());
    }
    let doc: serde_json::Value = serde_json::from_slice(&std::fs::read(&series).unwrap()).unwrap();
    assert_eq!(doc["schema_version"], 1);
    assert_eq!(doc["info"]["what"], "wake-series");
    assert_eq!(
        doc["frames"].as_array().unwrap().len(),
        RELEASES * BEATS + 1
    );
    if readers::python_reader("jsonschema") {
        let refs: Vec<&Path> = files.iter().map(PathBuf::as_path).collect();
        let lines = readers::run_python("jsonschema", readers::VALIDATE_SCHEMAS, &refs);
        assert_eq!(
            lines.iter().filter(|l| l.starts_with("ok ")).count(),
            3,
            "{lines:#?}"
        );
    }
}

/// `examples/plot_results.py` on the exports of a real sweep and this wake:
/// pandas, matplotlib and meshio (required under `.ci/run`) redraw the power
/// curve and one field plane.
#[test]
fn the_python_example_redraws_the_power_curve_and_a_wake_plane() {
    let (h, s) = wake_home();
    let dir = h.dir.path();
    let sweep = cli_support::small_sweep_session(dir);
    let tables = dir.join("sweep");
    let t = tables.to_str().unwrap();
    let a = [
        "export",
        &sweep,
        "--what",
        "tables",
        "--table",
        "global-minima",
        "--out",
        t,
    ];
    stdout_ok(&wingbeat(dir, &a));
    let vtu = export(&h, &s, "field", "vtu");
    let out = dir.join("figures");
    for module in ["pandas", "matplotlib", "meshio"] {
        if !readers::python_reader(module) {
            return;
        }
    }
    let example = Path::new(env!("CARGO_MANIFEST_DIR")).join("examples/plot_results.py");
    let run = std::process::Command::new("python3")
        .arg(&example)
        .args([tables.join("global-minima.csv"), vtu, out.clone()])
        .output()
        .unwrap();
    let printed = stdout_ok(&run);
    let lines: Vec<&str> = printed.lines().collect();
    assert!(
        lines[0].starts_with("power curve: 3 speeds, lowest P = "),
        "{printed}"
    );
    assert!(
        lines[1].starts_with("wake plane 0: x = -0.5 m, phase 0.25, 1681 nodes, max |ω_x| = "),
        "{printed}"
    );
    for png in ["power-curve.png", "wake-plane.png"] {
        let bytes = std::fs::read(out.join(png)).unwrap();
        assert_eq!(&bytes[..8], b"\x89PNG\r\n\x1a\n", "{png}");
    }
}
