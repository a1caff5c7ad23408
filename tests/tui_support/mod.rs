//! Fixture sessions for the TUI tests: hand-written manifest, progress,
//! results and histories JSON under a temporary sessions root, a fixed
//! clock, and rendering to ratatui's `TestBackend` with the few varying
//! strings (temporary path, the test's own pid) redacted.
#![allow(dead_code)]

use std::path::{Path, PathBuf};
use std::time::SystemTime;

use ratatui::backend::TestBackend;
use ratatui::Terminal;
use serde_json::{json, Value};
use wingbeat::session::{names, parse_rfc3339, process_start_time, time::unix_ms};
use wingbeat::tui::{ui, App, Clock, Theme};

/// The fixed "now" of every fixture: 2026-03-01 12:00:00 UTC.
pub const NOW: &str = "2026-03-01T12:00:00Z";

/// Ids of the fixture sessions.
pub const FINISHED: &str = "20260301-100000-min-power-cruise-aaaa";
/// A finished speed sweep.
pub const SWEEP: &str = "20260301-110000-cruise-speed-sweep-bbbb";
/// A running job (its pid is the test process, so it is alive).
pub const RUNNING: &str = "20260301-113000-min-power-cruise-cccc";
/// A job whose worker died.
pub const INTERRUPTED: &str = "20260301-090000-min-power-cruise-dddd";

/// A finished wake study (real, small wake of the Table 4 wingbeat).
pub const WAKE: &str = "20260301-080000-wake-convergence-eeee";

/// A finished scan (real pronation scan of the hummingbird, coarse).
pub const SCAN: &str = "20260301-070000-pronation-scan-ffff";

/// A pid above any Linux `pid_max`: never alive.
pub const DEAD_PID: u32 = 9_999_999;

pub fn now() -> SystemTime {
    parse_rfc3339(NOW).unwrap()
}

/// A temporary home: `<tmp>/sessions` is the sessions root. The directory
/// name has a fixed length so truncated paths render the same everywhere.
pub struct Home {
    pub dir: tempfile::TempDir,
}

impl Home {
    pub fn empty() -> Home {
        let dir = tempfile::Builder::new()
            .prefix("wbtui")
            .tempdir_in("/tmp")
            .unwrap();
        std::fs::create_dir_all(dir.path().join("sessions")).unwrap();
        Home { dir }
    }

    /// Every fixture session.
    pub fn with_fixtures() -> Home {
        let h = Home::empty();
        h.finished();
        h.sweep();
        h.running();
        h.interrupted();
        h
    }

    /// Only the wake session.
    pub fn with_wake() -> Home {
        let h = Home::empty();
        h.wake();
        h
    }

    /// Only the scan session.
    pub fn with_scan() -> Home {
        let h = Home::empty();
        h.scan();
        h
    }

    pub fn root(&self) -> PathBuf {
        self.dir.path().join("sessions")
    }

    pub fn session_dir(&self, id: &str) -> PathBuf {
        self.root().join(id)
    }

    pub fn app(&self) -> App {
        App::new(self.root(), Clock::Fixed(now()), Theme::colored())
    }

    fn write(&self, id: &str, name: &str, value: &Value) {
        let dir = self.session_dir(id);
        std::fs::create_dir_all(&dir).unwrap();
        let text = serde_json::to_string_pretty(value).unwrap();
        std::fs::write(dir.join(format!("{name}.json")), text).unwrap();
    }

    #[allow(clippy::too_many_arguments)]
    fn manifest(
        &self,
        id: &str,
        name: &str,
        study: &str,
        status: &str,
        created: &str,
        started: Option<&str>,
        finished: Option<&str>,
        pid: Option<u32>,
        overrides: Value,
    ) {
        self.write(
            id,
            "manifest",
            &json!({
                "schema_version": 1, "id": id, "name": name, "study": study, "bird": "pigeon",
                "overrides": overrides, "program_version": "0.1.0", "status": status,
                "created": created, "updated": finished.or(started).unwrap_or(created),
                "started": started, "finished": finished, "pid": pid,
                "pid_start_time": pid.and_then(process_start_time),
                "host": pid.map(|_| "testhost"), "message": null, "shard": null, "partial": false
            }),
        );
    }

    #[allow(clippy::too_many_arguments)]
    fn progress(
        &self,
        id: &str,
        done: u64,
        total: u64,
        best: Option<f64>,
        stage: &str,
        at: &str,
        pid: u32,
    ) {
        let t = parse_rfc3339(at).unwrap();
        self.write(
            id,
            "progress",
            &json!({
                "units_done": done, "units_total": total, "best_objective": best,
                "stage": stage, "updated": at, "heartbeat_unix_ms": unix_ms(t), "pid": pid
            }),
        );
    }

    /// A finished single-point study: 3 minima in 2 families, 2 rejected.
    pub fn finished(&self) {
        let id = FINISHED;
        self.manifest(
            id,
            "cruise baseline",
            "min-power-cruise",
            "finished",
            "2026-03-01T10:00:00Z",
            Some("2026-03-01T10:00:05Z"),
            Some("2026-03-01T10:20:00Z"),
            Some(DEAD_PID),
            json!([]),
        );
        self.progress(
            id,
            4096,
            4096,
            Some(41.2),
            "done",
            "2026-03-01T10:20:00Z",
            DEAD_PID,
        );
        let sols = vec![
            solution("0.1", 1, 41.39, 12.1, 9.15, 55.0, 17.2, -15.5, 0.37, 3),
            solution("0.2", 1, 41.80, 12.3, 9.40, 54.2, 16.8, -16.0, 0.38, 2),
            solution("0.3", 2, 43.10, 10.2, 7.90, 70.0, 40.1, -60.0, 0.95, 1),
        ];
        let rejected = vec![
            rejected("0.r1", 44.0, false, false),
            rejected("0.r2", 47.5, true, false),
        ];
        let point = json!({
            "index": 0,
            "condition": { "speed_ms": null, "acceleration_ms2": 0.0, "descent_deg": 0.0 },
            "solutions": sols, "rejected": rejected,
            "families": [
                { "id": 1, "best": "0.1", "members": ["0.1", "0.2"], "power_w": 41.39, "cost": 41.39 },
                { "id": 2, "best": "0.3", "members": ["0.3"], "power_w": 43.10, "cost": 43.10 }
            ],
            "envelopes": [
                envelope(1.0, 41.80, &["0.1", "0.2"], 12.1, 12.3),
                envelope(3.0, 42.63, &["0.1", "0.2"], 12.1, 12.3),
                envelope(5.0, 43.46, &["0.1", "0.2", "0.3"], 10.2, 12.3)
            ],
            "global": sols[0].clone(),
            "starts": { "total": 4096, "converged": 3900, "refined": 5 }
        });
        let summary = json!({ "kind": "single-point", "global": sols[0].clone(), "solutions": 3, "families": 2 });
        self.write(
            id,
            names::RESULTS,
            &results("min-power-cruise", id, vec![point], summary),
        );
        for s in ["0.1", "0.2", "0.3"] {
            self.write(id, &names::histories(s), &histories(64));
        }
    }

    /// A finished wake study: the free wake of the Table 4 wingbeat (the
    /// `wake-convergence` preset's kinematics) simulated by the library at
    /// a small resolution, stored as the worker stores it.
    pub fn wake(&self) {
        let id = WAKE;
        self.manifest(
            id,
            "wake of cruise",
            "wake-convergence",
            "finished",
            "2026-03-01T08:00:00Z",
            Some("2026-03-01T08:00:01Z"),
            Some("2026-03-01T08:00:03Z"),
            Some(DEAD_PID),
            json!([]),
        );
        let mut spec = wingbeat::preset::wake::load("wake-convergence").unwrap();
        spec.convergence.clear();
        for (k, v) in [
            ("wake.control_points", "4"),
            ("wake.releases_per_beat", "10"),
            ("wake.steps_per_beat", "40"),
            ("wake.beats", "2"),
        ] {
            spec.set(k, v).unwrap();
        }
        let bird = wingbeat::preset::bird::load(&spec.bird).unwrap();
        let control = wingbeat::study::wake_study::WakeControl {
            progress: &|_, _| {},
            cancel: &std::sync::atomic::AtomicBool::new(false),
        };
        let cases = spec.direct_cases(&bird, control).unwrap();
        for (i, c) in cases.iter().enumerate() {
            let (wake, field) = (names::wake_case(i), names::field_case(i));
            self.write(id, &wake, &serde_json::to_value(&c.wake).unwrap());
            self.write(id, &field, &serde_json::to_value(&c.fields).unwrap());
            let series = names::wake_series(i);
            self.write(id, &series, &serde_json::to_value(&c.series).unwrap());
        }
        let (tables, summary) = wingbeat::study::wake_study::wake_tables(&cases);
        let mut doc = results("min-power-cruise", id, vec![], summary);
        doc["study"] = json!("wake-convergence");
        doc["tables"] = serde_json::to_value(tables).unwrap();
        doc["wake"] = serde_json::to_value(&spec).unwrap();
        self.write(id, names::RESULTS, &doc);
    }

    /// A finished pronation scan, run by the library at 10° steps and
    /// stored as the worker stores it.
    pub fn scan(&self) {
        let id = SCAN;
        self.manifest(
            id,
            "hover pronation",
            "pronation-scan",
            "finished",
            "2026-03-01T07:00:00Z",
            Some("2026-03-01T07:00:01Z"),
            Some("2026-03-01T07:00:01Z"),
            Some(DEAD_PID),
            json!([{ "key": "parameters.step_deg", "value": "10" }]),
        );
        let (spec, _) = wingbeat::preset::scan::build(
            "pronation-scan",
            None,
            &["parameters.step_deg=10".to_string()],
        )
        .unwrap();
        let bird = wingbeat::preset::bird::load(&spec.bird).unwrap();
        let cancel = std::sync::atomic::AtomicBool::new(false);
        let out = wingbeat::study::scan::run_scan(&spec, &bird, &cancel, &|_, _| {}).unwrap();
        let mut doc = results("min-power-cruise", id, vec![], json!({}));
        doc["study"] = json!("pronation-scan");
        doc["bird"] = json!("hummingbird");
        doc["tables"] = serde_json::to_value(out.tables).unwrap();
        doc["summary"] = json!({ "kind": "scan", "scan": spec, "result": out.summary });
        self.write(id, names::RESULTS, &doc);
    }

    /// A finished speed sweep of four points (0, 4, 8, 12 m/s).
    pub fn sweep(&self) {
        let id = SWEEP;
        self.manifest(
            id,
            "sweep k=2",
            "cruise-speed-sweep",
            "finished",
            "2026-03-01T11:00:00Z",
            Some("2026-03-01T11:00:02Z"),
            Some("2026-03-01T11:12:00Z"),
            Some(DEAD_PID),
            json!([{ "key": "speeds", "value": "0:12:4" }, { "key": "mesh.points_per_variable", "value": "2" }]),
        );
        self.progress(
            id,
            128,
            128,
            Some(18.0),
            "done",
            "2026-03-01T11:12:00Z",
            DEAD_PID,
        );
        let powers = [34.0, 24.0, 19.5, 21.0];
        let mut points = Vec::new();
        let mut curve = Vec::new();
        for (i, p) in powers.iter().enumerate() {
            let v = 4.0 * i as f64;
            let best = solution(
                &format!("{i}.1"),
                1,
                *p,
                v,
                12.0 - 0.3 * v,
                70.0 - 2.0 * v,
                40.0 - 2.0 * v,
                -80.0 + 5.0 * v,
                0.9 - 0.04 * v,
                4,
            );
            let second = solution(
                &format!("{i}.2"),
                2,
                p * 1.04,
                v,
                11.0 - 0.3 * v,
                65.0 - 2.0 * v,
                35.0 - 2.0 * v,
                -75.0 + 5.0 * v,
                0.85 - 0.04 * v,
                2,
            );
            points.push(json!({
                "index": i,
                "condition": { "speed_ms": v, "acceleration_ms2": 0.0, "descent_deg": 0.0 },
                "solutions": [best.clone(), second], "rejected": [],
                "families": [
                    { "id": 1, "best": format!("{i}.1"), "members": [format!("{i}.1")], "power_w": p, "cost": p },
                    { "id": 2, "best": format!("{i}.2"), "members": [format!("{i}.2")], "power_w": p * 1.04, "cost": p * 1.04 }
                ],
                "envelopes": [
                    envelope(1.0, p * 1.01, &[&format!("{i}.1")], v, v),
                    envelope(3.0, p * 1.03, &[&format!("{i}.1")], v, v),
                    envelope(5.0, p * 1.05, &[&format!("{i}.1"), &format!("{i}.2")], v, v)
                ],
                "global": best,
                "starts": { "total": 32, "converged": 30, "refined": 2 }
            }));
            curve.push(json!({
                "speed_ms": v, "power_w": p, "power_per_wing_w": p / 2.0,
                "cost_of_transport_j_per_m": if v > 0.0 { Some(p / v) } else { None },
                "solution": format!("{i}.1"), "solutions": 2, "families": 2
            }));
        }
        let summary = json!({
            "kind": "speed-sweep", "power_curve": curve, "v_mp_ms": 8.6, "min_power_w": 19.3,
            "v_mc_ms": 11.2, "min_cost_of_transport_j_per_m": 1.75
        });
        self.write(
            id,
            names::RESULTS,
            &results("cruise-speed-sweep", id, points, summary),
        );
    }

    /// A job running right now (the test process plays the worker).
    pub fn running(&self) {
        let id = RUNNING;
        let pid = std::process::id();
        self.manifest(
            id,
            RUNNING,
            "min-power-cruise",
            "running",
            "2026-03-01T11:30:00Z",
            Some("2026-03-01T11:30:00Z"),
            None,
            Some(pid),
            json!([]),
        );
        self.progress(
            id,
            1024,
            4096,
            Some(20.5),
            "search",
            "2026-03-01T11:59:58Z",
            pid,
        );
        let ck = self.session_dir(id).join(names::CHECKPOINTS_DIR);
        std::fs::create_dir_all(&ck).unwrap();
        for i in 0..16 {
            std::fs::write(ck.join(format!("p000-c{i:04}.json")), "{\"outcomes\": []}").unwrap();
        }
    }

    /// [`running`](Self::running)'s job in its refine stage: every start
    /// done, 12 of 45 points refined.
    pub fn refining(&self) {
        self.running();
        let at = "2026-03-01T11:59:58Z";
        self.write(
            RUNNING,
            "progress",
            &json!({
                "units_done": 4096, "units_total": 4096, "best_objective": 20.5,
                "stage": "refine", "updated": at,
                "heartbeat_unix_ms": unix_ms(parse_rfc3339(at).unwrap()),
                "pid": std::process::id(),
                "stage_progress": {
                    "done": 12, "total": 90,
                    "detail": "12/45 points refined, 0/45 warm-started"
                }
            }),
        );
    }

    /// A job whose worker is gone: recorded running, shown interrupted.
    pub fn interrupted(&self) {
        let id = INTERRUPTED;
        self.manifest(
            id,
            "overnight run",
            "min-power-cruise",
            "running",
            "2026-03-01T09:00:00Z",
            Some("2026-03-01T09:00:10Z"),
            None,
            Some(DEAD_PID),
            json!([{ "key": "bird", "value": "mass:0.5" }]),
        );
        self.progress(
            id,
            300,
            4096,
            Some(25.25),
            "search",
            "2026-03-01T09:40:10Z",
            DEAD_PID,
        );
    }
}

#[allow(clippy::too_many_arguments)]
pub fn solution(
    id: &str,
    family: usize,
    power: f64,
    v: f64,
    f: f64,
    phi: f64,
    theta: f64,
    gamma: f64,
    e: f64,
    starts: usize,
) -> Value {
    json!({
        "id": id, "family": family, "power_w": power, "power_per_wing_w": power / 2.0, "cost": power,
        "speed_ms": v, "frequency_hz": f, "elevation_deg": phi, "pronation_deg": theta,
        "stroke_plane_deg": gamma, "extension": e, "downstroke_ratio": 0.5, "advance_ratio": 0.65,
        "power_loading_n_per_w": 0.09, "fx_residual_n": 1.5e-6, "fz_residual_n": -2.0e-6,
        "converged": true, "feasible": true, "stage": "final", "iterations": 14, "evaluations": 230,
        "stop": "converged", "starts": starts
    })
}

fn rejected(id: &str, power: f64, converged: bool, feasible: bool) -> Value {
    let mut s = solution(id, 0, power, 9.0, 8.0, 60.0, 20.0, -30.0, 0.6, 1);
    s["converged"] = json!(converged);
    s["feasible"] = json!(feasible);
    s["stage"] = json!("search");
    s["stop"] = json!("iteration limit");
    s
}

fn envelope(surplus: f64, limit: f64, members: &[&str], v_lo: f64, v_hi: f64) -> Value {
    json!({
        "surplus_percent": surplus, "cost_limit": limit, "members": members,
        "ranges": {
            "speed_ms": [v_lo, v_hi], "frequency_hz": [9.15, 9.4 + surplus / 10.0],
            "elevation_deg": [54.2, 55.0 + surplus], "pronation_deg": [16.8, 17.2 + surplus],
            "stroke_plane_deg": [-16.0 - surplus, -15.5], "extension": [0.37, 0.38],
            "downstroke_ratio": [0.5, 0.5]
        }
    })
}

fn results(study: &str, id: &str, points: Vec<Value>, summary: Value) -> Value {
    let settings = serde_json::to_value(wingbeat::preset::study::load(study).unwrap()).unwrap();
    json!({
        "schema_version": 1, "study": study, "bird": "pigeon", "session": id,
        "settings": settings, "points": points, "summary": summary
    })
}

/// Smooth periodic columns of `n` samples, in the worker's format.
pub fn histories(n: usize) -> Value {
    let phase: Vec<f64> = (0..n).map(|i| i as f64 / n as f64).collect();
    let tau = |p: f64| 2.0 * std::f64::consts::PI * p;
    let col = |f: &dyn Fn(f64) -> f64| phase.iter().map(|p| f(tau(*p))).collect::<Vec<f64>>();
    json!({
        "reference_speed_ms": 18.6,
        "time_s": phase.iter().map(|p| p / 9.15).collect::<Vec<f64>>(),
        "phase": phase,
        "elevation_deg": col(&|t| 55.0 * t.cos()),
        "pronation_deg": col(&|t| 17.2 * t.sin()),
        "extension": col(&|t| 0.315 * t.sin() + 0.685),
        "cfx": col(&|t| 0.05 + 0.1 * t.sin()),
        "cfy": col(&|t| 0.3 * (2.0 * t).sin()),
        "cfz": col(&|t| 0.5 + 0.6 * t.sin()),
        "ct": col(&|t| -0.3 * t.cos()),
        "cp": col(&|t| 0.3 + 0.3 * t.sin()),
        "power_per_wing_w": col(&|t| 20.0 + 15.0 * t.sin()),
        "fx0_per_wing_n": col(&|t| 0.05 * t.sin()),
        "fy0_per_wing_n": col(&|t| 0.3 * t.sin()),
        "fz0_per_wing_n": col(&|t| 2.0 + 1.5 * t.sin()),
        "aero_torque_nm": col(&|t| -0.2 * t.cos()),
        "muscle_torque_nm": col(&|t| -0.25 * t.cos())
    })
}

/// The screen as text, with the temporary path and live pids redacted.
pub fn render(app: &App, w: u16, h: u16, home: &Home) -> String {
    let mut t = Terminal::new(TestBackend::new(w, h)).unwrap();
    t.draw(|f| ui::draw(app, f)).unwrap();
    redact(&t.backend().to_string(), home.dir.path())
}

/// Replaces the temporary directory (same length) and `pid NNNNNNN`.
pub fn redact(text: &str, tmp: &Path) -> String {
    let tmp = tmp.display().to_string();
    let placeholder: String = "/tmp/wbtui-root-"
        .chars()
        .chain(std::iter::repeat('-'))
        .take(tmp.chars().count())
        .collect();
    let mut s = text.replace(&tmp, &placeholder);
    let mut out = String::new();
    while let Some(i) = s.find("pid ") {
        out.push_str(&s[..i + 4]);
        let rest = &s[i + 4..];
        let n = rest
            .chars()
            .take(7)
            .take_while(|c| c.is_ascii_digit() || *c == ' ')
            .count();
        if rest.starts_with(|c: char| c.is_ascii_digit()) && n == 7 {
            out.push_str("<pid>  ");
            s = rest[7..].to_string();
        } else {
            s = rest.to_string();
        }
    }
    out.push_str(&s);
    out
}

/// Presses the keys of `keys` (characters; `\n` is Enter).
pub fn type_str(app: &mut App, keys: &str) {
    for c in keys.chars() {
        press(
            app,
            if c == '\n' {
                crossterm::event::KeyCode::Enter
            } else {
                crossterm::event::KeyCode::Char(c)
            },
        );
    }
}

pub fn press(app: &mut App, code: crossterm::event::KeyCode) {
    app.handle_key(crossterm::event::KeyEvent::new(
        code,
        crossterm::event::KeyModifiers::NONE,
    ));
}

pub fn ctrl(app: &mut App, c: char) {
    app.handle_key(crossterm::event::KeyEvent::new(
        crossterm::event::KeyCode::Char(c),
        crossterm::event::KeyModifiers::CONTROL,
    ));
}

/// A finished session for the wingbeat pictures: point 0 a hover (γ = −90°,
/// E = 1: a horizontal stroke with the wing extended), point 1 the thesis's
/// Table 4 cruise (retracted upstroke, E = 0.37), point 2 a non-flapping
/// glide (f = 0).
pub const WINGBEATS: &str = "20260301-080000-cruise-speed-sweep-eeee";

impl Home {
    /// Writes the [`WINGBEATS`] session.
    pub fn wingbeats(&self) {
        let id = WINGBEATS;
        self.manifest(
            id,
            "wingbeat cases",
            "cruise-speed-sweep",
            "finished",
            "2026-03-01T08:00:00Z",
            Some("2026-03-01T08:00:01Z"),
            Some("2026-03-01T08:10:00Z"),
            Some(DEAD_PID),
            json!([{ "key": "speeds", "value": "0,12.1,12" }]),
        );
        let cases = [
            solution("0.1", 1, 30.0, 0.0, 12.0, 60.0, 30.0, -90.0, 1.0, 4),
            solution("1.1", 1, 41.39, 12.1, 9.15, 55.0, 17.2, -15.5, 0.37, 3),
            solution("2.1", 1, 5.0, 12.0, 0.0, 5.0, 0.0, -5.0, 1.0, 1),
        ];
        let points: Vec<Value> = cases
            .iter()
            .enumerate()
            .map(|(i, s)| {
                json!({
                    "index": i,
                    "condition": { "speed_ms": s["speed_ms"], "acceleration_ms2": 0.0, "descent_deg": 0.0 },
                    "solutions": [s], "rejected": [],
                    "families": [{ "id": 1, "best": s["id"], "members": [s["id"]], "power_w": s["power_w"], "cost": s["power_w"] }],
                    "envelopes": [],
                    "global": s,
                    "starts": { "total": 4, "converged": 4, "refined": 1 }
                })
            })
            .collect();
        let summary = json!({ "kind": "speed-sweep", "power_curve": [], "v_mp_ms": null, "min_power_w": null, "v_mc_ms": null, "min_cost_of_transport_j_per_m": null });
        self.write(
            id,
            names::RESULTS,
            &results("cruise-speed-sweep", id, points, summary),
        );
    }
}
