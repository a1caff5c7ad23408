//! Independent readers of the exported files (python3 `vtk` — ParaView's
//! readers — `pyvista`, `meshio`, `pandas`, `matplotlib`). On a developer
//! machine without them a test notes it and passes; with
//! `WINGBEAT_REQUIRE_READERS=1` (set by `.ci/run`, which installs them all)
//! a missing reader fails the test instead.
#![allow(dead_code)]

use std::path::Path;
use std::process::Command;

/// True when `python3 -c "import MODULE"` works. Without it: a note, or a
/// panic when `WINGBEAT_REQUIRE_READERS` is set.
pub fn python_reader(module: &str) -> bool {
    let found = Command::new("python3")
        .args(["-c", &format!("import {module}")])
        .output()
        .map(|o| o.status.success())
        .unwrap_or(false);
    if !found {
        let required = std::env::var_os("WINGBEAT_REQUIRE_READERS").is_some_and(|v| !v.is_empty());
        assert!(
            !required,
            "python3 has no `{module}` but WINGBEAT_REQUIRE_READERS is set (pip install {module})"
        );
        eprintln!(
            "note: python3 without {module}; skipping this reader check (pip install {module})"
        );
    }
    found
}

/// Runs `python3 -c script files…`, asserts it succeeded (naming `what` and
/// showing its stderr), and returns its stdout lines.
pub fn run_python(what: &str, script: &str, files: &[&Path]) -> Vec<String> {
    let out = Command::new("python3")
        .arg("-c")
        .arg(script)
        .args(files)
        .output()
        .unwrap();
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert!(
        out.status.success(),
        "{what} failed: {}\n{stdout}",
        String::from_utf8_lossy(&out.stderr)
    );
    stdout.lines().map(str::to_string).collect()
}

/// Validates each `SCHEMA DOCUMENT` pair of file arguments with
/// `jsonschema`: prints `ok DOCUMENT` or `bad DOCUMENT` with the errors,
/// and exits 1 when any document is invalid.
pub const VALIDATE_SCHEMAS: &str = r#"
import json, sys
from jsonschema import validators
args = sys.argv[1:]
bad = 0
for schema_path, doc_path in zip(args[0::2], args[1::2]):
    schema = json.load(open(schema_path))
    cls = validators.validator_for(schema)
    cls.check_schema(schema)
    errors = list(cls(schema).iter_errors(json.load(open(doc_path))))
    for e in errors[:5]:
        print("error", doc_path, "/".join(map(str, e.absolute_path)), e.message[:300])
    bad += len(errors)
    print("ok" if not errors else "bad", doc_path)
sys.exit(1 if bad else 0)
"#;

/// For each of `files`, as PyVista reads it: `N_POINTS MAX`, the largest
/// value of the point array `array` rounded to `digits` decimals.
pub fn pyvista_points_and_max(array: &str, digits: u32, files: &[&Path]) -> Vec<String> {
    let script = format!(
        r#"
import sys, pyvista as pv
for f in sys.argv[1:]:
    m = pv.read(f)
    print(m.n_points, round(float(m.point_data["{array}"].max()), {digits}))
"#
    );
    run_python("pyvista", &script, files)
}
