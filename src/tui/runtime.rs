//! The event loop on a real terminal, and the effects that start or signal
//! processes. Jobs are started only as `wingbeat` processes whose command
//! lines the run layer builds ([`crate::job::launch`]: `wingbeat run …
//! --detach --json`, whose worker lives in its own session and outlives the
//! workbench); cancelling sends SIGTERM to the worker recorded in the
//! manifest, after checking it is still that process
//! ([`crate::job::launch::cancel`]).

use std::io;
use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};
use std::sync::mpsc::{self, Receiver, Sender};

use super::app::{App, Effect, JobEvent};
use super::event::{self, Event, Ticker};
use super::store::Clock;
use super::terminal::{self, Term};
use super::theme::Theme;
use super::{signals, ui};
use crate::job::launch;

/// Runs the workbench over the sessions root `root` until the user quits
/// or a signal arrives. Returns the process exit code.
pub fn run(root: PathBuf) -> io::Result<i32> {
    let exe = std::env::current_exe()?;
    let (tx, rx) = mpsc::channel();
    signals::install(tx.clone())?;
    let mut app = App::new(root.clone(), Clock::System, Theme::from_env());
    app.slurm = on_path("sbatch");
    terminal::install_panic_hook();
    let mut term = terminal::setup()?;
    event::spawn_input(tx.clone());
    let ticker = event::spawn_ticker(tx.clone(), root);
    let result = event_loop(&mut app, &mut term, &rx, &tx, &ticker, &exe);
    terminal::restore();
    result
}

fn event_loop(
    app: &mut App,
    term: &mut Term,
    rx: &Receiver<Event>,
    tx: &Sender<Event>,
    ticker: &Ticker,
    exe: &Path,
) -> io::Result<i32> {
    term.draw(|f| ui::draw(app, f))?;
    loop {
        ticker.set_interval(app.tick_interval());
        // Block until something happens: no work at all while idle.
        let Ok(first) = rx.recv() else {
            return Ok(0);
        };
        let mut dirty = handle(app, first);
        // Coalesce whatever queued up meanwhile into one redraw.
        while let Ok(ev) = rx.try_recv() {
            dirty |= handle(app, ev);
        }
        if let Some(sig) = signals::received() {
            return Ok(128 + sig);
        }
        if app.quit {
            return Ok(0);
        }
        for effect in app.take_effects() {
            execute(effect, exe, app.root(), tx);
        }
        if dirty {
            term.draw(|f| ui::draw(app, f))?;
        }
    }
}

fn handle(app: &mut App, ev: Event) -> bool {
    match ev {
        Event::Key(k) => app.handle_key(k),
        Event::Resize => true,
        Event::UnfinishedPaste => {
            app.on_unfinished_paste();
            true
        }
        Event::Tick => app.on_tick(),
        Event::RootChanged => app.on_root_changed(),
        Event::Job(j) => app.on_job_event(j),
        Event::Signal(_) => false,
        Event::InputClosed => {
            app.quit = true;
            false
        }
    }
}

/// Carries out an effect; the answer arrives on `tx` as [`Event::Job`].
pub fn execute(effect: Effect, exe: &Path, root: &Path, tx: &Sender<Event>) {
    let cli = |args: Vec<String>| {
        let mut cmd = Command::new(exe);
        cmd.args(args);
        cmd
    };
    match effect {
        Effect::Launch { study, sets } => {
            spawn_cli(cli(launch::launch_args(&study, &sets)), false, tx.clone())
        }
        Effect::SubmitSlurm {
            study,
            sets,
            shards,
        } => spawn_cli(
            cli(launch::slurm_submit_args(&study, &sets, shards)),
            false,
            tx.clone(),
        ),
        Effect::Resume { study, session } => {
            spawn_cli(cli(launch::resume_args(&study, &session)), true, tx.clone())
        }
        Effect::Cancel { session, pid } => {
            let answer = match launch::cancel(root, &session, pid) {
                Ok(()) => JobEvent::CancelSent { session, pid },
                Err(e) => JobEvent::CancelFailed {
                    session,
                    message: e.to_string(),
                },
            };
            let _ = tx.send(Event::Job(answer));
        }
    }
}

/// True when an executable file `name` is in a directory of `$PATH`.
pub fn on_path(name: &str) -> bool {
    use std::os::unix::fs::PermissionsExt;
    std::env::var_os("PATH").is_some_and(|path| {
        std::env::split_paths(&path).any(|dir| {
            std::fs::metadata(dir.join(name))
                .is_ok_and(|m| m.is_file() && m.permissions().mode() & 0o111 != 0)
        })
    })
}

/// Runs the CLI on a helper thread and reports what it printed.
fn spawn_cli(mut cmd: Command, resumed: bool, tx: Sender<Event>) {
    cmd.stdin(Stdio::null())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped());
    std::thread::spawn(move || {
        let answer = match cmd.output() {
            Ok(out) if out.status.success() => started(&out.stdout, resumed),
            Ok(out) => JobEvent::LaunchFailed {
                message: launch::failure(&out.stderr),
                resumed,
            },
            Err(e) => JobEvent::LaunchFailed {
                message: format!("cannot start wingbeat: {e}"),
                resumed,
            },
        };
        let _ = tx.send(Event::Job(answer));
    });
}

fn started(stdout: &[u8], resumed: bool) -> JobEvent {
    match launch::started(stdout) {
        Ok((session, pid)) => JobEvent::Started {
            session,
            pid,
            resumed,
        },
        Err(e) => JobEvent::LaunchFailed {
            message: e.to_string(),
            resumed,
        },
    }
}
