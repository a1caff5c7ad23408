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
