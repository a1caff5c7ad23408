//! The events the loop waits for, and the threads that produce them: key
//! input (the workbench's own reader, [`super::input`]), ticks (disk polls about once a second while a job runs, animation
//! frames while the wingbeat plays; none otherwise) and a
//! cheap watch of the sessions root for jobs started from other terminals.

use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicU64, Ordering};
use std::sync::mpsc::Sender;
use std::sync::Arc;
use std::thread::{self, Thread};
use std::time::{Duration, SystemTime};

use crossterm::event::KeyEvent;

use super::app::JobEvent;
use super::input::{self, Input};

/// Disk poll interval while a job runs.
pub const TICK: Duration = Duration::from_secs(1);
/// Interval of the idle check of the sessions root's modification time.
pub const ROOT_WATCH: Duration = Duration::from_secs(5);

/// Something for the loop to react to.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum Event {
    /// A key press.
    Key(KeyEvent),
    /// The terminal was resized (`SIGWINCH`).
    Resize,
    /// A paste start came without its end and was dropped
    /// ([`Input::UnfinishedPaste`]).
    UnfinishedPaste,
    /// Time to poll running jobs.
    Tick,
    /// A session directory appeared or vanished.
    RootChanged,
    /// The answer to a launch, resume or cancel.
    Job(JobEvent),
    /// SIGTERM, SIGHUP or SIGINT.
    Signal(i32),
    /// The terminal went away (input closed).
    InputClosed,
}

/// Reads terminal input (standard input, a terminal in raw mode) on its
/// own thread, blocking between keys ([`input::read_terminal`]).
pub fn spawn_input(tx: Sender<Event>) {
    let _ = thread::Builder::new()
        .name("wingbeat-input".into())
        .spawn(move || {
            let delivered = input::read_terminal(libc::STDIN_FILENO, |got| {
                let ev = match got {
                    Input::Key(k) => Event::Key(k),
                    Input::UnfinishedPaste => Event::UnfinishedPaste,
                };
                tx.send(ev).is_ok()
            });
            if delivered.is_err() {
                let _ = tx.send(Event::InputClosed);
            }
        });
}

/// Switches the tick thread between "tick at an interval" (animation
/// frames, or polling running jobs each second) and "watch the sessions
/// root every few seconds".
#[derive(Debug, Clone)]
pub struct Ticker {
    interval_ms: Arc<AtomicU64>,
    thread: Option<Thread>,
}

impl Ticker {
    /// Ticks every `interval` (at least 1 ms), or none at all.
    pub fn set_interval(&self, interval: Option<Duration>) {
        let ms = interval.map_or(0, |d| (d.as_millis() as u64).max(1));
        if self.interval_ms.swap(ms, Ordering::SeqCst) != ms {
            if let Some(t) = &self.thread {
                t.unpark();
            }
        }
    }
}

fn modified(root: &Path) -> Option<SystemTime> {
    root.metadata().and_then(|m| m.modified()).ok()
}

/// Starts the tick thread for the sessions root `root`.
pub fn spawn_ticker(tx: Sender<Event>, root: PathBuf) -> Ticker {
    let interval_ms = Arc::new(AtomicU64::new(0));
    let flag = interval_ms.clone();
    let handle = thread::Builder::new()
        .name("wingbeat-ticks".into())
        .spawn(move || {
            let mut last = modified(&root);
            loop {
                let ms = flag.load(Ordering::SeqCst);
                if ms > 0 {
                    thread::park_timeout(Duration::from_millis(ms));
                    if flag.load(Ordering::SeqCst) > 0 && tx.send(Event::Tick).is_err() {
                        return;
                    }
                } else {
                    thread::park_timeout(ROOT_WATCH);
                    let now = modified(&root);
                    if now != last {
                        last = now;
                        if tx.send(Event::RootChanged).is_err() {
                            return;
                        }
                    }
                }
            }
        });
    Ticker {
        interval_ms,
        thread: handle.ok().map(|h| h.thread().clone()),
    }
}
