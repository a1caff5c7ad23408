//! Every file wingbeat exports opens, as written, in the reader the field
//! uses: every `wingbeat export --what W --format F` combination the
//! program offers (`What::formats`, so a new one is covered here by
//! itself) of a real speed sweep and of a stored wake, `wingbeat eval
//! --history` (wide and long) and `--paths`, and `wingbeat plot`'s SVG
//! figures, with every piece of a collection and every sidecar. CSV through
//! pandas, JSON through Python's `json`, legacy VTK through VTK's
//! `vtkDataSetReader`, `.vtp`/`.vtu`/`.vts`/`.vtm` through VTK's XML
//! readers (ParaView's), `.vtu` also through meshio, `.pvd` and `.vtm`
//! through PyVista, SVG through Python's XML parser. (PNG figures are
//! decoded in `tests/cli_plot.rs`.)

mod cli_support;
mod readers;
mod tui_support;

use std::collections::BTreeSet;
use std::path::{Path, PathBuf};

use clap::ValueEnum;
use cli_support::{export, stdout_ok, wingbeat};
use tui_support::{Home, WAKE};
use wingbeat::export::What;

/// Opens each file with its reader; prints `PATH N` (rows, keys, points,
/// blocks or frames: every reader must find more than none).
const OPEN_ALL: &str = r#"
import sys, json
import xml.etree.ElementTree as ET
import pandas as pd, meshio, pyvista as pv, vtk

def vtk_points(reader, f):
    reader.SetFileName(f)
    reader.Update()
    return reader.GetOutput().GetNumberOfPoints()

for f in sys.argv[1:]:
    if f.endswith(".csv"):
        df = pd.read_csv(f)
        assert not [c for c in df.columns if str(c).startswith("Unnamed")], (f, list(df.columns))
        n = len(df)
    elif f.endswith(".json"):
        n = len(json.load(open(f)))
    elif f.endswith(".vtk"):
        n = vtk_points(vtk.vtkDataSetReader(), f)
    elif f.endswith(".vtp"):
        n = vtk_points(vtk.vtkXMLPolyDataReader(), f)
    elif f.endswith(".vtu"):
        n = vtk_points(vtk.vtkXMLUnstructuredGridReader(), f)
        assert len(meshio.read(f).points) == n, f
    elif f.endswith(".vts"):
        n = vtk_points(vtk.vtkXMLStructuredGridReader(), f)
    elif f.endswith(".vtm"):
        r = vtk.vtkXMLMultiBlockDataReader()
        r.SetFileName(f)
        r.Update()
        n = r.GetOutput().GetNumberOfBlocks()
        assert len(pv.read(f)) == n, f
    elif f.endswith(".pvd"):
        r = pv.get_reader(f)
        n = len(r.time_values)
        r.set_active_time_value(r.time_values[-1])
        assert r.read()[0].n_points > 0, f
    elif f.endswith(".svg"):
        root = ET.parse(f).getroot()
        assert root.tag == "{http://www.w3.org/2000/svg}svg", f
        n = len(list(root.iter()))
    else:
        raise SystemExit("no reader for " + f)
    print(f, n)
"#;

/// Every file under `dir`, recursively.
fn files_under(dir: &Path) -> Vec<PathBuf> {
    let mut out = Vec::new();
    for entry in std::fs::read_dir(dir).unwrap() {
        let path = entry.unwrap().path();
        if path.is_dir() {
            out.extend(files_under(&path));
        } else {
            out.push(path);
        }
    }
    out
}

/// Every `export --what W --format F` of `session` (the wake exports only
/// for a wake study, the others only for the sweep) into `out`.
fn export_every_combination(home: &Path, session: &str, wake: bool, out: &Path) -> usize {
    let mut count = 0;
    for what in What::value_variants() {
        if what.of_wake() != wake || (wake && *what == What::Tables) {
            continue;
        }
        for format in what.formats() {
            let name = what.name();
            let file = match (what, format.name()) {
                (What::Tables, "csv") => out.join("tables-csv"),
                (_, f) => out.join(format!("{name}-{f}.{}", format.file_extension(*what))),
            };
            export(home, session, name, format.name(), &file, &[]);
            count += 1;
        }
    }
    count
}

#[test]
fn every_export_eval_output_and_figure_opens_in_the_fields_readers() {
    for module in ["pandas", "meshio", "pyvista", "vtk"] {
        if !readers::python_reader(module) {
            return;
        }
    }
    let h = Home::empty();
    let dir = h.dir.path();
    let sweep = cli_support::small_sweep_session(dir);
    let out = dir.join("out");
    std::fs::create_dir_all(&out).unwrap();
    let mut combinations = export_every_combination(dir, &sweep, false, &out);
    h.wake();
    combinations += export_every_combination(dir, WAKE, true, &out);
    let offered: usize = What::value_variants()
        .iter()
        .map(|w| w.formats().len())
        .sum();
    assert_eq!(combinations, offered, "every combination exported");

    let eval = |extra: &[&str]| {
        let mut args = cli_support::TABLE4_EVAL.to_vec();
        args.extend(extra);
        stdout_ok(&wingbeat(dir, &args));
    };
    let path = |name: &str| out.join(name).to_str().unwrap().to_string();
    eval(&["--history", &path("eval-history.csv")]);
    eval(&[
        "--history",
        &path("eval-history-long.csv"),
        "--layout",
        "long",
    ]);
    eval(&["--paths", &path("eval-paths.csv")]);
    for what in ["power-curve", "speed-kinematics", "envelopes"] {
        let svg = path(&format!("plot-{what}.svg"));
        stdout_ok(&wingbeat(
            dir,
            &["plot", &sweep, "--what", what, "--out", &svg],
        ));
    }
    for what in ["histories", "wingbeat"] {
        let svg = path(&format!("plot-{what}.svg"));
        let args = [
            "plot",
            &sweep,
            "--what",
            what,
            "--solution",
            "1.1",
            "--out",
            &svg,
        ];
        stdout_ok(&wingbeat(dir, &args));
    }
    stdout_ok(&wingbeat(
        dir,
        &[
            "plot",
            WAKE,
            "--what",
            "wake",
            "--out",
            &path("plot-wake.svg"),
        ],
    ));

    let files = files_under(&out);
    let refs: Vec<&Path> = files.iter().map(PathBuf::as_path).collect();
    let lines = readers::run_python("the field's readers", OPEN_ALL, &refs);
    assert_eq!(lines.len(), files.len(), "{lines:?}");
    for line in &lines {
        let (file, n) = line.rsplit_once(' ').unwrap();
        assert!(n.parse::<usize>().unwrap() > 0, "{file} opened empty");
    }
    let kinds: BTreeSet<String> = files
        .iter()
        .map(|f| {
            let name = f.file_name().unwrap().to_string_lossy();
            if name.ends_with(".meta.json") {
                "meta.json".to_string()
            } else {
                f.extension().unwrap().to_string_lossy().into_owned()
            }
        })
        .collect();
    let want = [
        "csv",
        "json",
        "meta.json",
        "pvd",
        "svg",
        "vtk",
        "vtm",
        "vtp",
        "vts",
        "vtu",
    ];
    assert_eq!(
        kinds,
        want.iter().map(|s| s.to_string()).collect(),
        "{files:?}"
    );
}
