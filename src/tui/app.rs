//! The workbench state and its reaction to keys, ticks and job events.
//!
//! The app never blocks and never starts processes itself: launching,
//! resuming and cancelling jobs are [`Effect`]s that the runtime carries
//! out (spawning the `wingbeat` CLI, sending SIGTERM) and answers with a
//! [`JobEvent`]. That keeps every key path testable without a terminal.

use std::collections::HashMap;
use std::path::PathBuf;

use crossterm::event::{KeyCode, KeyEvent, KeyModifiers};

pub use super::effect::{Effect, JobEvent};
use super::keys::{self, Action, Context};
pub use super::overlay::{Confirm, MessageKind, Overlay};
use super::screens::jobs::JobsScreen;
use super::screens::presets::PresetsScreen;
use super::screens::results::wingbeat::ANIMATION_TICK;
use super::screens::results::ResultsScreen;
use super::screens::sessions::{self, SessionsScreen};
use super::store::{Clock, Store};
use super::table::{ListState, Move};
use super::theme::Theme;
use crate::session::Status;

/// A tab of the workbench.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Tab {
    /// Study presets and the launch form.
    Presets,
    /// Running and recent jobs.
    Jobs,
    /// Every session.
    Sessions,
    /// The results view of an opened session (index into [`App::results`]).
    Results(usize),
}

/// The workbench.
#[derive(Debug)]
pub struct App {
    pub(super) store: Store,
    /// Colours.
    pub theme: Theme,
    /// The tab shown.
    pub tab: Tab,
    /// Presets tab.
    pub presets: PresetsScreen,
    /// Jobs tab.
    pub jobs: JobsScreen,
    /// Sessions tab.
    pub sessions: SessionsScreen,
    /// Opened results views.
    pub results: Vec<ResultsScreen>,
    /// Dialog or help over the tabs.
    pub overlay: Option<Overlay>,
    /// Status-bar message.
    pub message: Option<(String, MessageKind)>,
    /// Set when the user quits.
    pub quit: bool,
    pub(super) back: Tab,
    pub(super) effects: Vec<Effect>,
    pub(super) in_flight: usize,
    pub(super) stash: Option<Overlay>,
    last_status: HashMap<String, Status>,
    animation_ticks: u32,
    /// The launch form offers "submit to SLURM" (set when `sbatch` is on the PATH).
    pub slurm: bool,
}

/// Animation ticks per disk poll while the wingbeat plays and jobs run
/// (8 × 125 ms: the usual once a second).
pub const TICKS_PER_POLL: u32 = 8;

impl App {
    /// A workbench over the sessions root `root`.
    pub fn new(root: impl Into<PathBuf>, clock: Clock, theme: Theme) -> App {
        let mut app = App {
            store: Store::new(root, clock),
            theme,
            tab: Tab::Sessions,
            presets: PresetsScreen::load(),
            jobs: JobsScreen::default(),
            sessions: SessionsScreen::default(),
            results: Vec::new(),
            overlay: None,
            message: None,
            quit: false,
            back: Tab::Sessions,
            effects: Vec::new(),
            in_flight: 0,
            stash: None,
            last_status: HashMap::new(),
            animation_ticks: 0,
            slurm: false,
        };
        app.refresh();
        if app.jobs.items.iter().any(|j| j.row.is_active()) {
            app.tab = Tab::Jobs;
        } else if app.sessions.items.is_empty() {
            app.tab = Tab::Presets;
        }
        app
    }

    /// The sessions root.
    pub fn root(&self) -> &std::path::Path {
        self.store.root()
    }

    /// Re-reads the sessions root; notes jobs that ended since last time.
    pub fn refresh(&mut self) {
        let now = self.store.now();
        match self.store.refresh() {
            Ok(listing) => {
                for r in &listing.rows {
                    let before = self.last_status.insert(r.id().to_string(), r.status());
                    if before.is_some_and(|b| b.is_active()) && !r.is_active() {
                        let kind = if r.status() == Status::Finished {
                            MessageKind::Ok
                        } else {
                            MessageKind::Error
                        };
                        self.say(format!("job {} {}", r.summary.name, r.status()), kind);
                    }
                }
                self.jobs.update(&listing.rows, now);
                self.sessions.update(&listing.rows, &listing.skipped);
            }
            Err(e) => self.say(format!("cannot list sessions: {e}"), MessageKind::Error),
        }
    }

    /// Puts a message in the status bar.
    pub fn say(&mut self, text: impl Into<String>, kind: MessageKind) {
        self.message = Some((text.into(), kind));
    }

    /// A paste start came without its end ([`super::input::Input::UnfinishedPaste`]).
    pub fn on_unfinished_paste(&mut self) {
        let secs = super::input::PASTE_TIMEOUT.as_secs_f64();
        self.say(
            format!("ignored an unfinished paste (no end within {secs} s); keys after it count"),
            MessageKind::Info,
        );
    }

    /// Takes the effects queued since the last call.
    pub fn take_effects(&mut self) -> Vec<Effect> {
        std::mem::take(&mut self.effects)
    }

    /// Whether the runtime should poll the disk (about once a second):
    /// a job runs, a launch is under way, or an open view shows a live job.
    pub fn needs_ticks(&self) -> bool {
        self.in_flight > 0
            || self.jobs.items.iter().any(|j| j.row.is_active())
            || self.results.iter().any(|r| r.is_active())
    }

    /// Whether the shown results view plays the wingbeat animation (only
    /// with no dialog over it).
    pub fn animating(&self) -> bool {
        match (self.tab, &self.overlay) {
            (Tab::Results(i), None) => self.results.get(i).is_some_and(|r| r.is_playing()),
            _ => false,
        }
    }

    /// How often the runtime should tick: animation frames while the
    /// wingbeat plays, disk polls (about once a second) while jobs run,
    /// else never.
    pub fn tick_interval(&self) -> Option<std::time::Duration> {
        if self.animating() {
            Some(ANIMATION_TICK)
        } else if self.needs_ticks() {
            Some(super::event::TICK)
        } else {
            None
        }
    }

    /// A tick: the next animation frame while playing (polling the disk on
    /// every [`TICKS_PER_POLL`]-th), else the periodic refresh while jobs
    /// run. Returns true if a redraw is due.
    pub fn on_tick(&mut self) -> bool {
        let animated = self.animating();
        if animated {
            if let Tab::Results(i) = self.tab {
                self.results[i].wingbeat.advance();
            }
            self.animation_ticks = self.animation_ticks.wrapping_add(1);
            if self.animation_ticks % TICKS_PER_POLL != 0 {
                return true;
            }
        }
        if !self.needs_ticks() {
            return animated;
        }
        self.refresh();
        let now = self.store.now();
        for r in &mut self.results {
            r.reload(now);
        }
        true
    }

    /// The sessions root changed on disk (a job from another terminal).
    pub fn on_root_changed(&mut self) -> bool {
        self.refresh();
        true
    }

    /// The key-table contexts now active, most specific first.
    pub fn contexts(&self) -> Vec<Context> {
        match &self.overlay {
            Some(Overlay::Help { .. }) => return vec![Context::Help],
            Some(Overlay::Confirm(_)) => return vec![Context::Confirm],
            Some(Overlay::Launch(_)) => return vec![Context::Launch],
            Some(Overlay::Export(_)) => return vec![Context::Export],
            Some(Overlay::Rename { .. }) => return vec![Context::Rename],
            None => {}
        }
        if self.filtering() {
            return vec![Context::Filter];
        }
        match self.tab {
            Tab::Presets => vec![Context::Presets, Context::List, Context::Global],
            Tab::Jobs => vec![Context::Jobs, Context::List, Context::Global],
            Tab::Sessions => vec![Context::Sessions, Context::List, Context::Global],
            Tab::Results(i) => self
                .results
                .get(i)
                .map_or(vec![Context::Global], ResultsScreen::contexts),
        }
    }

    fn filtering(&self) -> bool {
        match self.tab {
            Tab::Presets => self.presets.list.filtering,
            Tab::Jobs => self.jobs.list.filtering,
            Tab::Sessions => self.sessions.list.filtering,
            Tab::Results(i) => self.results.get(i).is_some_and(|r| r.filtering()),
        }
    }

    /// All tabs in order.
    pub fn tabs(&self) -> Vec<Tab> {
        let mut t = vec![Tab::Presets, Tab::Jobs, Tab::Sessions];
        t.extend((0..self.results.len()).map(Tab::Results));
        t
    }

    /// Handles a key press. Returns true if the screen may have changed.
    pub fn handle_key(&mut self, ev: KeyEvent) -> bool {
        if ev.kind == crossterm::event::KeyEventKind::Release {
            return false;
        }
        let ctx = self.contexts();
        let action = keys::lookup(&ctx, &ev);
        let typed = match ev.code {
            KeyCode::Char(c)
                if !ev
                    .modifiers
                    .intersects(KeyModifiers::CONTROL | KeyModifiers::ALT) =>
            {
                Some(c)
            }
            _ => None,
        };
        if action == Some(Action::Quit) {
            self.quit = true;
            return true;
        }
        match ctx[0] {
            Context::Help
            | Context::Confirm
            | Context::Launch
            | Context::Export
            | Context::Rename => self.modal_key(ctx[0], action, typed),
            Context::Filter => self.filter_key(action, typed),
            _ => match action {
                Some(a) => {
                    self.apply(a);
                    true
                }
                None => false,
            },
        }
    }

    /// Carries out an action on the tabs (no overlay open).
    pub fn apply(&mut self, action: Action) {
        match action {
            Action::Quit => self.quit = true,
            Action::Help => {
                self.overlay = Some(Overlay::Help {
                    scroll: 0,
                    under: self.contexts(),
                })
            }
            Action::NextTab | Action::PrevTab => {
                let tabs = self.tabs();
                let i = tabs.iter().position(|t| *t == self.tab).unwrap_or(0);
                let n = tabs.len();
                let j = if action == Action::NextTab {
                    (i + 1) % n
                } else {
                    (i + n - 1) % n
                };
                self.switch(tabs[j]);
            }
            Action::Back => self.back(),
            Action::Filter => {
                if let Some(l) = self.current_list() {
                    l.filtering = true;
                }
            }
            Action::Run => self.open_launch(),
            Action::Open => self.open(),
            Action::Cancel => self.ask_cancel(),
            Action::Resume => self.resume(),
            Action::Export => self.open_export(),
            Action::Rename => {
                if let Some(r) = self.sessions.selected() {
                    self.overlay = Some(Overlay::Rename {
                        dir: r.summary.path.clone(),
                        input: r.summary.name.clone(),
                        error: None,
                    });
                }
            }
            Action::Delete => self.ask_delete(),
            Action::SortNext | Action::SortReverse if self.tab == Tab::Sessions => {
                if action == Action::SortNext {
                    self.sessions.list.sort_next(sessions::column_count());
                } else {
                    self.sessions.list.sort_reverse();
                }
                self.sessions.rebuild();
            }
            Action::CloseTab => self.close_results(),
            a => {
                if let Tab::Results(i) = self.tab {
                    if let Some(r) = self.results.get_mut(i) {
                        r.apply(a);
                    }
                } else if let Some(m) = Move::of(a) {
                    self.step(m);
                }
            }
        }
    }

    pub(super) fn switch(&mut self, tab: Tab) {
        if matches!(tab, Tab::Jobs | Tab::Sessions)
            && !matches!(self.tab, Tab::Jobs | Tab::Sessions)
        {
            self.refresh();
        }
        if !matches!(tab, Tab::Results(_)) {
            self.back = tab;
        }
        self.tab = tab;
    }

    fn back(&mut self) {
        if let Tab::Results(_) = self.tab {
            let back = self.back;
            self.switch(back);
        } else if let Some(l) = self.current_list() {
            if !l.filter.is_empty() {
                l.filter.clear();
                self.rebuild_current();
            }
        }
    }

    pub(super) fn current_list(&mut self) -> Option<&mut ListState> {
        match self.tab {
            Tab::Presets => Some(&mut self.presets.list),
            Tab::Jobs => Some(&mut self.jobs.list),
            Tab::Sessions => Some(&mut self.sessions.list),
            Tab::Results(i) => self
                .results
                .get_mut(i)
                .filter(|r| r.view == 0)
                .map(|r| &mut r.list),
        }
    }

    pub(super) fn rebuild_current(&mut self) {
        match self.tab {
            Tab::Presets => self.presets.rebuild(),
            Tab::Jobs => self.jobs.rebuild(),
            Tab::Sessions => self.sessions.rebuild(),
            Tab::Results(i) => {
                if let Some(r) = self.results.get_mut(i) {
                    r.filter_input(|_| {});
                }
            }
        }
    }

    pub(super) fn step(&mut self, m: Move) {
        use super::screens::{jobs, presets};
        match self.tab {
            Tab::Presets => self.presets.list.step(&self.presets.items, m, presets::key),
            Tab::Jobs => self.jobs.list.step(&self.jobs.items, m, jobs::key),
            Tab::Sessions => self
                .sessions
                .list
                .step(&self.sessions.items, m, sessions::key),
            Tab::Results(i) => {
                if let Some(r) = self.results.get_mut(i) {
                    r.apply(match m {
                        Move::Up => Action::Up,
                        Move::Down => Action::Down,
                        Move::PageUp => Action::PageUp,
                        Move::PageDown => Action::PageDown,
                        Move::Top => Action::Top,
                        Move::Bottom => Action::Bottom,
                    });
                }
            }
        }
    }
}
