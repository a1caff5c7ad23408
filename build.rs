//! Embeds what the program was built from, for its provenance record
//! (docs/formats.md#provenance) and `wingbeat --version`:
//!
//! * `WINGBEAT_GIT_COMMIT`: the commit checked out when this was built
//!   (`git rev-parse HEAD`); outside a git checkout, the commit recorded by
//!   `cargo package` in `.cargo_vcs_info.json` if there is one, else empty
//!   (the program then says `unknown (not built from a git checkout)`) —
//!   never a guess;
//! * `WINGBEAT_GIT_DIRTY`: `true` when tracked files differed from that
//!   commit (`git status --porcelain --untracked-files=no`), `false`, or
//!   `unknown`;
//! * `WINGBEAT_BUILD_TARGET`, `WINGBEAT_BUILD_PROFILE`: cargo's target
//!   triple and profile (`release`, `debug`);
//! * `WINGBEAT_RUSTC`: `rustc --version` of the compiler.
//!
//! The script reruns when the checked-out commit, the index or any source
//! file changes, so the dirty flag follows edits.

use std::path::Path;
use std::process::Command;

fn main() {
    let dir = std::env::var("CARGO_MANIFEST_DIR").unwrap_or_else(|_| ".".into());
    let dir = Path::new(&dir);
    let (commit, dirty) = describe(dir);
    println!("cargo:rustc-env=WINGBEAT_GIT_COMMIT={commit}");
    println!("cargo:rustc-env=WINGBEAT_GIT_DIRTY={dirty}");
    for (name, var) in [
        ("WINGBEAT_BUILD_TARGET", "TARGET"),
        ("WINGBEAT_BUILD_PROFILE", "PROFILE"),
    ] {
        let value = std::env::var(var).unwrap_or_else(|_| "unknown".into());
        println!("cargo:rustc-env={name}={value}");
    }
    let rustc = std::env::var("RUSTC").unwrap_or_else(|_| "rustc".into());
    let version =
        output(Command::new(rustc).arg("--version"), dir).unwrap_or_else(|| "unknown".into());
    println!("cargo:rustc-env=WINGBEAT_RUSTC={version}");
    for path in ["build.rs", "Cargo.toml", "Cargo.lock", "src", "presets"] {
        println!("cargo:rerun-if-changed={path}");
    }
    for git_path in ["HEAD", "index", "packed-refs"] {
        if let Some(p) = git(dir, &["rev-parse", "--git-path", git_path]) {
            println!("cargo:rerun-if-changed={}", dir.join(p).display());
        }
    }
    if let Some(head_ref) = git(dir, &["symbolic-ref", "-q", "HEAD"]) {
        if let Some(p) = git(dir, &["rev-parse", "--git-path", &head_ref]) {
            println!("cargo:rerun-if-changed={}", dir.join(p).display());
        }
    }
}

/// The commit `dir` is checked out at (empty when unknown) and whether its
/// tracked files differ from it (`true`, `false` or `unknown`).
pub fn describe(dir: &Path) -> (String, String) {
    // Only a checkout of this directory: a source tree unpacked inside some
    // other repository must not take that repository's commit.
    let top = git(dir, &["rev-parse", "--show-toplevel"]).map(|t| Path::new(&t).canonicalize());
    let own = matches!((top, dir.canonicalize()), (Some(Ok(t)), Ok(d)) if t == d);
    if let Some(commit) = own
        .then(|| git(dir, &["rev-parse", "--verify", "HEAD"]))
        .flatten()
    {
        let dirty = match git(dir, &["status", "--porcelain", "--untracked-files=no"]) {
            Some(s) if s.is_empty() => "false",
            Some(_) => "true",
            None => "unknown",
        };
        return (commit, dirty.into());
    }
    match packaged_commit(dir) {
        Some((commit, dirty)) => (commit, dirty),
        None => (String::new(), "unknown".into()),
    }
}

/// The commit `cargo package` recorded in `.cargo_vcs_info.json`:
/// `{"git": {"sha1": "…", "dirty": true}, …}`.
fn packaged_commit(dir: &Path) -> Option<(String, String)> {
    let text = std::fs::read_to_string(dir.join(".cargo_vcs_info.json")).ok()?;
    let after = |key: &str| text.split_once(&format!("\"{key}\"")).map(|(_, rest)| rest);
    let sha = after("sha1")?.split('"').nth(1)?.to_string();
    let valid = sha.len() >= 7 && sha.chars().all(|c| c.is_ascii_hexdigit());
    let dirty = match after("dirty") {
        Some(rest) if rest.trim_start_matches([':', ' ']).starts_with("true") => "true",
        _ => "false",
    };
    valid.then(|| (sha, dirty.to_string()))
}

/// `git ARGS` in `dir`, its trimmed output if it succeeded.
fn git(dir: &Path, args: &[&str]) -> Option<String> {
    output(Command::new("git").args(args), dir)
}

fn output(command: &mut Command, dir: &Path) -> Option<String> {
    let out = command.current_dir(dir).output().ok()?;
    out.status
        .success()
        .then(|| String::from_utf8_lossy(&out.stdout).trim().to_string())
}
