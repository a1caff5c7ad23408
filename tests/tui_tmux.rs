//! End-to-end tests of the workbench in a real terminal: tmux runs a shell,
//! the test types into it (`send-keys`) and reads the screen
//! (`capture-pane`), polling with timeouts rather than sleeping. Each test
//! uses its own tmux server (`-L`) and a temporary `$WINGBEAT_HOME`.
//! Skipped, with a message, when tmux is not installed — unless
//! `WINGBEAT_REQUIRE_TMUX=1` (set by `.ci/run`, which installs tmux), when
//! a missing tmux fails the tests instead.

use std::path::{Path, PathBuf};
use std::process::Command;
use std::time::{Duration, Instant};

const BIN: &str = env!("CARGO_BIN_EXE_wingbeat");
const PROMPT: &str = "wbtest$ ";

struct Tmux {
    socket: String,
}

fn tmux_available() -> bool {
    let ok = Command::new("tmux")
        .arg("-V")
        .output()
        .is_ok_and(|o| o.status.success());
    if !ok {
        if std::env::var("WINGBEAT_REQUIRE_TMUX").as_deref() == Ok("1") {
            panic!("WINGBEAT_REQUIRE_TMUX=1 but tmux is not installed (.ci/run installs it)");
        }
        eprintln!("SKIPPED: tmux is not installed (.ci/run installs it)");
    }
    ok
}

impl Tmux {
    /// A tmux server with one 100 × 30 window running `sh` with
    /// `WINGBEAT_HOME=home`.
    fn start(name: &str, home: &Path) -> Tmux {
        let t = Tmux {
            socket: format!("wingbeat-{name}-{}", std::process::id()),
        };
        let shell = format!(
            "env WINGBEAT_HOME='{}' PS1='{PROMPT}' TERM=screen sh",
            home.display()
        );
        let st = Command::new("tmux")
            .args(["-L", &t.socket, "-f", "/dev/null", "new-session", "-d"])
            .args(["-s", "main", "-x", "100", "-y", "30", &shell])
            .status()
            .unwrap();
        assert!(st.success(), "tmux new-session failed");
        t.wait_for("the shell prompt", Duration::from_secs(20), |s| {
            s.contains(PROMPT.trim_end())
        });
        t
    }

    fn tmux(&self, args: &[&str]) -> String {
        let out = Command::new("tmux")
            .args(["-L", &self.socket])
            .args(args)
            .output()
            .unwrap();
        String::from_utf8_lossy(&out.stdout).into_owned()
    }

    /// Named keys (`Enter`, `Down`, `C-u`, …).
    fn keys(&self, keys: &[&str]) {
        let mut args = vec!["send-keys", "-t", "main"];
        args.extend(keys);
        self.tmux(&args);
    }

    /// Literal text.
    fn text(&self, text: &str) {
        self.tmux(&["send-keys", "-t", "main", "-l", text]);
    }

    fn screen(&self) -> String {
        self.tmux(&["capture-pane", "-p", "-t", "main"])
    }

    fn alternate_screen(&self) -> bool {
        self.tmux(&["display-message", "-p", "-t", "main", "#{alternate_on}"])
            .trim()
            == "1"
    }

    /// Polls the screen until `ok` holds; panics with the screen after `timeout`.
    fn wait_for(&self, what: &str, timeout: Duration, ok: impl Fn(&str) -> bool) -> String {
        let end = Instant::now() + timeout;
        loop {
            let s = self.screen();
            if ok(&s) {
                return s;
            }
            if Instant::now() > end {
                panic!("timed out waiting for {what}; screen:\n{s}");
            }
            std::thread::sleep(Duration::from_millis(100));
        }
    }

    fn kill(&self) {
        let _ = Command::new("tmux")
            .args(["-L", &self.socket, "kill-server"])
            .stderr(std::process::Stdio::null())
            .status();
    }
}

impl Drop for Tmux {
    fn drop(&mut self) {
        self.kill();
    }
}

fn sessions(home: &Path) -> Vec<PathBuf> {
    let mut v: Vec<PathBuf> = std::fs::read_dir(home.join("sessions"))
        .map(|d| d.filter_map(|e| e.ok().map(|e| e.path())).collect())
        .unwrap_or_default();
    v.retain(|p| p.join("manifest.json").exists());
    v
}

fn manifest(dir: &Path) -> serde_json::Value {
    serde_json::from_slice(&std::fs::read(dir.join("manifest.json")).unwrap()).unwrap()
}

/// Opens the workbench, filters to the preset and fills the launch form.
fn launch(t: &Tmux, mesh: &str, resolution: Option<(&str, &str)>) {
    t.text(&format!("{BIN}; echo \"exit=$?\""));
    t.keys(&["Enter"]);
    t.wait_for("the workbench", Duration::from_secs(20), |s| {
        s.contains("wingbeat │") && s.contains("Presets")
    });
    assert!(
        t.alternate_screen(),
        "the workbench runs on the alternate screen"
    );
    t.keys(&["/"]);
    t.text("min-power");
    t.wait_for("the filter", Duration::from_secs(10), |s| {
        s.contains("/min-power")
    });
    t.keys(&["Enter"]);
    t.keys(&["r"]);
    t.wait_for("the launch form", Duration::from_secs(10), |s| {
        s.contains("Launch min-power-cruise")
    });
    t.keys(&["Down", "Down", "C-u"]);
    t.text(mesh);
    let overrides = if let Some((elements, timesteps)) = resolution {
        t.keys(&["Down", "C-u"]);
        t.text(elements);
        t.keys(&["Down", "C-u"]);
        t.text(timesteps);
        // Down past search N_j, search N_t, cost, model, accel. and
        // descent to the "search" field: the fast search methods.
        t.keys(&["Down"; 7]);
        t.keys(&["C-u"]);
        t.text("fast");
        "4 overrides"
    } else {
        "1 override"
    };
    t.wait_for("a valid form", Duration::from_secs(10), |s| {
        s.contains(overrides) && s.contains("Enter launches")
    });
    t.keys(&["Enter"]);
    t.wait_for("the job in the Jobs tab", Duration::from_secs(30), |s| {
        s.contains("started job") && s.contains("Jobs ·")
    });
}

#[test]
fn launch_watch_open_export_and_quit() {
    if !tmux_available() {
        return;
    }
    let home = tempfile::tempdir().unwrap();
    let t = Tmux::start("flow", home.path());
    launch(&t, "2", Some(("8", "64"))); // and search = fast
    let s = t.wait_for("the job to finish", Duration::from_secs(300), |s| {
        s.contains("finished") && s.contains("100%")
    });
    assert!(s.contains("64/64"), "{s}");
    // Open it, export its solutions as CSV, quit.
    t.keys(&["Enter"]);
    t.wait_for("the results view", Duration::from_secs(20), |s| {
        s.contains("local minima") && s.contains("1 Solutions")
    });
    t.keys(&["e"]);
    t.wait_for("the export dialog", Duration::from_secs(10), |s| {
        s.contains("Export ·")
    });
    t.keys(&["Enter"]);
    t.wait_for("the export message", Duration::from_secs(20), |s| {
        s.contains("wrote ") && s.contains("solutions.csv")
    });
    t.keys(&["q"]);
    t.wait_for("the shell again", Duration::from_secs(20), |s| {
        s.contains("exit=0")
    });
    assert!(!t.alternate_screen(), "the alternate screen was left");
    let after = t.screen();
    assert!(
        after.trim_end().ends_with(PROMPT.trim_end()),
        "prompt is back:\n{after}"
    );

    let dirs = sessions(home.path());
    assert_eq!(dirs.len(), 1, "{dirs:?}");
    assert_eq!(manifest(&dirs[0])["status"], "finished");
    let results: serde_json::Value =
        serde_json::from_slice(&std::fs::read(dirs[0].join("results.json")).unwrap()).unwrap();
    let search = &results["settings"]["search"];
    assert_eq!(
        (&search["derivatives"], &search["qp"], &search["early_stop"]),
        (&"exact".into(), &"active-set".into(), &true.into()),
        "the form's search = fast reached the run: {search}"
    );
    let csv = std::fs::read_to_string(dirs[0].join("exports/solutions.csv")).unwrap();
    let mut lines = csv.lines();
    let header = lines.next().unwrap();
    assert!(
        header.contains("id") && header.contains("power"),
        "{header}"
    );
    assert!(lines.count() >= 1, "{csv}");
}

#[test]
fn job_survives_the_terminal_being_killed() {
    if !tmux_available() {
        return;
    }
    let home = tempfile::tempdir().unwrap();
    let t = Tmux::start("kill", home.path());
    // 3⁶ = 729 starts, refined at the default 32 × 400: long enough to kill mid-run.
    launch(&t, "3", None);
    t.wait_for("the job running", Duration::from_secs(60), |s| {
        s.contains("running")
    });
    let dirs = sessions(home.path());
    assert_eq!(dirs.len(), 1, "{dirs:?}");
    let before = manifest(&dirs[0]);
    assert!(
        before["status"] == "running" || before["status"] == "pending",
        "still running when the terminal dies: {before}"
    );
    // The terminal (and with it the workbench) goes away.
    t.kill();
    let end = Instant::now() + Duration::from_secs(600);
    loop {
        let m = manifest(&dirs[0]);
        match m["status"].as_str() {
            Some("finished") => break,
            Some("running" | "pending") if Instant::now() < end => {
                std::thread::sleep(Duration::from_millis(500));
            }
            other => panic!("the job did not finish: {other:?}: {m}"),
        }
    }
    assert!(dirs[0].join("results.json").exists());
}

/// The pid of the process running in the pane's shell (the workbench).
fn workbench_pid(t: &Tmux) -> u32 {
    let shell = t.tmux(&["display-message", "-p", "-t", "main", "#{pane_pid}"]);
    let end = Instant::now() + Duration::from_secs(10);
    loop {
        let out = Command::new("pgrep")
            .args(["-P", shell.trim()])
            .output()
            .unwrap();
        let text = String::from_utf8_lossy(&out.stdout);
        if let Some(pid) = text.split_whitespace().next().and_then(|p| p.parse().ok()) {
            return pid;
        }
        assert!(Instant::now() < end, "no workbench process under the shell");
        std::thread::sleep(Duration::from_millis(100));
    }
}

#[test]
fn sigterm_and_sighup_restore_the_terminal() {
    if !tmux_available() {
        return;
    }
    let home = tempfile::tempdir().unwrap();
    let t = Tmux::start("signals", home.path());
    for (sig, code) in [(libc::SIGTERM, 143), (libc::SIGHUP, 129)] {
        t.text(&format!("clear; {BIN}; echo \"exit=$?\""));
        t.keys(&["Enter"]);
        t.wait_for("the workbench", Duration::from_secs(20), |s| {
            s.contains("wingbeat │") && s.contains("Presets")
        });
        assert!(t.alternate_screen());
        let pid = workbench_pid(&t);
        // SAFETY: a signal to the workbench this test started.
        assert_eq!(unsafe { libc::kill(pid as libc::pid_t, sig) }, 0);
        let want = format!("exit={code}");
        t.wait_for("the shell after the signal", Duration::from_secs(20), |s| {
            s.contains(&want)
        });
        assert!(!t.alternate_screen(), "signal {sig}: alternate screen left");
    }
}

/// A wake study run from the CLI, then browsed in a real terminal: the
/// session opens on its wake (markers and ω_x heat map), `v` turns the view,
/// `8` shows its tables, `q` leaves the terminal as it was.
#[test]
fn a_wake_session_is_browsed_in_a_real_terminal() {
    if !tmux_available() {
        return;
    }
    let home = tempfile::tempdir().unwrap();
    let run = Command::new(BIN)
        .args(["run", "wake-glide", "--set", "wake.beats=1", "--json"])
        .env("WINGBEAT_HOME", home.path())
        .output()
        .unwrap();
    assert!(
        run.status.success(),
        "{}",
        String::from_utf8_lossy(&run.stderr)
    );
    let t = Tmux::start("wake", home.path());
    t.text(&format!("{BIN}; echo \"exit=$?\""));
    t.keys(&["Enter"]);
    t.wait_for("the Sessions tab", Duration::from_secs(20), |s| {
        s.contains("wingbeat │") && s.contains("wake-glide")
    });
    t.keys(&["Enter"]);
    t.wait_for("the wake view", Duration::from_secs(20), |s| {
        s.contains("markers · side view") && s.contains("ω_x")
    });
    t.keys(&["v"]);
    t.wait_for("the top view", Duration::from_secs(10), |s| {
        s.contains("markers · top view")
    });
    t.keys(&["8"]);
    t.wait_for("the tables view", Duration::from_secs(10), |s| {
        s.contains("Tables") && s.contains("wake-rms")
    });
    t.keys(&["q"]);
    t.wait_for("the shell again", Duration::from_secs(20), |s| {
        s.contains("exit=0")
    });
    assert!(!t.alternate_screen(), "the alternate screen was left");
}

/// Issue 18, item 9: after a lone bracketed-paste start (`ESC [ 2 0 0 ~`)
/// the workbench ignored every key, `q` included, until a paste end came.
/// Now an unfinished paste times out (`tui::input::PASTE_TIMEOUT`, 1 s):
/// the stray marker is dropped with a note in the status bar and the keys
/// typed after it act as keys. Escape, F1, Tab, Shift-Tab and a resize
/// still work through the workbench's own input reader.
#[test]
fn a_lone_paste_start_froze_every_key() {
    if !tmux_available() {
        return;
    }
    let home = tempfile::tempdir().unwrap();
    let t = Tmux::start("paste", home.path());
    t.text(&format!("{BIN}; echo \"exit=$?\""));
    t.keys(&["Enter"]);
    t.wait_for("the workbench", Duration::from_secs(20), |s| {
        s.contains("wingbeat │") && s.contains("Presets")
    });
    let paste_start = [
        "send-keys",
        "-t",
        "main",
        "-H",
        "1b",
        "5b",
        "32",
        "30",
        "30",
        "7e",
    ];
    // A lone start, then F1: help opens once the paste has timed out.
    t.tmux(&paste_start);
    t.keys(&["F1"]);
    t.wait_for("help after the timeout", Duration::from_secs(10), |s| {
        s.contains("quit from anywhere")
    });
    t.keys(&["Escape"]);
    t.wait_for("the note and help closed", Duration::from_secs(10), |s| {
        s.contains("unfinished paste") && !s.contains("quit from anywhere")
    });
    // Tab and Shift-Tab still move between the tabs.
    t.keys(&["Tab"]);
    t.wait_for("the Jobs tab", Duration::from_secs(10), |s| {
        s.contains("no jobs")
    });
    t.keys(&["BTab"]);
    t.wait_for("the Presets tab again", Duration::from_secs(10), |s| {
        s.contains("min-power-cruise")
    });
    // A resize (SIGWINCH, no longer crossterm's) redraws at the new width:
    // the key hints, right-aligned at column 100 before, are back in view.
    t.tmux(&["resize-window", "-t", "main", "-x", "72", "-y", "24"]);
    t.wait_for("a redraw at 72 columns", Duration::from_secs(10), |s| {
        s.lines()
            .any(|l| l.contains("q quit") && l.chars().count() <= 72)
    });
    // The probe of the issue: a lone start, then `q`, quits.
    t.tmux(&paste_start);
    t.keys(&["q"]);
    t.wait_for("the shell after q", Duration::from_secs(10), |s| {
        s.contains("exit=0")
    });
    assert!(!t.alternate_screen(), "the alternate screen was left");
}
