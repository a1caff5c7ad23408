//! Keys of the overlays (help, confirmations, launch form, export dialog,
//! rename) and of the `/` list filter.

use super::app::{App, Confirm, Effect, MessageKind, Overlay, Tab};
use super::keys::{Action, Context};
use super::table::Move;
use crate::session::Session;

impl App {
    /// Keys while an overlay is open. Returns true (redraw) if handled.
    pub(super) fn modal_key(
        &mut self,
        ctx: Context,
        action: Option<Action>,
        typed: Option<char>,
    ) -> bool {
        if action == Some(Action::Help)
            && matches!(ctx, Context::Launch | Context::Export | Context::Rename)
        {
            // The dialog stays open under the help and comes back after it.
            self.stash = self.overlay.take();
            self.overlay = Some(Overlay::Help {
                scroll: 0,
                under: vec![ctx],
            });
            return true;
        }
        let Some(overlay) = self.overlay.take() else {
            return false;
        };
        let (keep, handled) = match overlay {
            Overlay::Help { scroll, under } => match action {
                Some(Action::Help | Action::Back | Action::Quit) => (None, true),
                Some(Action::Up) => (
                    Some(Overlay::Help {
                        scroll: scroll.saturating_sub(1),
                        under,
                    }),
                    true,
                ),
                Some(Action::Down) => (
                    Some(Overlay::Help {
                        scroll: scroll + 1,
                        under,
                    }),
                    true,
                ),
                _ => (Some(Overlay::Help { scroll, under }), false),
            },
            Overlay::Confirm(c) => match action {
                Some(Action::Yes) => {
                    self.confirmed(c);
                    (None, true)
                }
                Some(Action::No) => {
                    self.say("nothing changed", MessageKind::Info);
                    (None, true)
                }
                _ => (Some(Overlay::Confirm(c)), false),
            },
            Overlay::Launch(mut f) => {
                let close = match (action, typed) {
                    (Some(Action::Back), _) => true,
                    (Some(Action::Up), _) => {
                        f.step(-1);
                        false
                    }
                    (Some(Action::Down), _) => {
                        f.step(1);
                        false
                    }
                    (Some(Action::Backspace), _) => {
                        f.backspace();
                        false
                    }
                    (Some(Action::ClearField), _) => {
                        f.clear();
                        false
                    }
                    (Some(Action::Open), _) => {
                        if f.launching {
                        } else if f.is_valid() {
                            f.launching = true;
                            f.launch_error = None;
                            self.effects.push(match f.slurm_shards() {
                                Some(shards) => Effect::SubmitSlurm {
                                    study: f.study.clone(),
                                    sets: f.sets(),
                                    shards,
                                },
                                None => Effect::Launch {
                                    study: f.study.clone(),
                                    sets: f.sets(),
                                },
                            });
                            self.in_flight += 1;
                        } else {
                            self.say(
                                "nothing launched: fix the fields marked ✗ first",
                                MessageKind::Error,
                            );
                        }
                        false
                    }
                    (_, Some(c)) => {
                        f.type_char(c);
                        false
                    }
                    _ => false,
                };
                (
                    if close {
                        None
                    } else {
                        Some(Overlay::Launch(f))
                    },
                    true,
                )
            }
            Overlay::Export(mut d) => {
                let close = match (action, typed) {
                    (Some(Action::Back), _) => true,
                    (Some(Action::Up), _) => {
                        d.step(-1);
                        false
                    }
                    (Some(Action::Down), _) => {
                        d.step(1);
                        false
                    }
                    (Some(Action::ChoicePrev), _) => {
                        d.cycle(-1);
                        false
                    }
                    (Some(Action::ChoiceNext), _) => {
                        d.cycle(1);
                        false
                    }
                    (Some(Action::Backspace), _) => {
                        d.backspace();
                        false
                    }
                    (Some(Action::ClearField), _) => {
                        d.clear();
                        false
                    }
                    (Some(Action::Open), _) => match d.write() {
                        Ok(path) => {
                            self.say(format!("wrote {}", path.display()), MessageKind::Ok);
                            true
                        }
                        Err(e) => {
                            d.error = Some(e);
                            false
                        }
                    },
                    (_, Some(c)) => {
                        d.type_char(c);
                        false
                    }
                    _ => false,
                };
                (
                    if close {
                        None
                    } else {
                        Some(Overlay::Export(d))
                    },
                    true,
                )
            }
            Overlay::Rename {
                dir,
                mut input,
                mut error,
            } => {
                let close = match (action, typed) {
                    (Some(Action::Back), _) => true,
                    (Some(Action::Backspace), _) => {
                        input.pop();
                        false
                    }
                    (Some(Action::ClearField), _) => {
                        input.clear();
                        false
                    }
                    (Some(Action::Open), _) => {
                        match Session::open_path(&dir).and_then(|s| s.rename(&input)) {
                            Ok(m) => {
                                self.say(format!("renamed to “{}”", m.name), MessageKind::Ok);
                                self.refresh();
                                true
                            }
                            Err(e) => {
                                error = Some(e.to_string());
                                false
                            }
                        }
                    }
                    (_, Some(c)) => {
                        input.push(c);
                        false
                    }
                    _ => false,
                };
                (
                    (!close).then_some(Overlay::Rename { dir, input, error }),
                    true,
                )
            }
        };
        self.overlay = keep;
        if self.overlay.is_none() {
            self.overlay = self.stash.take();
        }
        handled
    }

    fn confirmed(&mut self, c: Confirm) {
        match c {
            Confirm::Cancel { session, pid, .. } => {
                self.effects.push(Effect::Cancel { session, pid });
            }
            Confirm::Delete { dir, name, .. } => {
                match Session::open_path(&dir).and_then(|s| s.delete()) {
                    Ok(()) => {
                        self.say(format!("deleted {name}"), MessageKind::Ok);
                        if let Some(i) = self.results.iter().position(|r| r.dir == dir) {
                            self.results.remove(i);
                            if matches!(self.tab, Tab::Results(_)) {
                                self.tab = Tab::Sessions;
                            }
                        }
                    }
                    Err(e) => self.say(format!("not deleted: {e}"), MessageKind::Error),
                }
                self.refresh();
            }
        }
    }

    /// Keys while a list filter is typed.
    pub(super) fn filter_key(&mut self, action: Option<Action>, typed: Option<char>) -> bool {
        match (action, typed) {
            (Some(Action::Open), _) => {
                if let Some(l) = self.current_list() {
                    l.filtering = false;
                }
            }
            (Some(Action::Back), _) => {
                if let Some(l) = self.current_list() {
                    l.filtering = false;
                    l.filter.clear();
                }
                self.rebuild_current();
            }
            (Some(Action::Up), _) => self.step(Move::Up),
            (Some(Action::Down), _) => self.step(Move::Down),
            (Some(Action::Backspace), _) => self.edit_filter(|f| {
                f.pop();
            }),
            (_, Some(c)) => self.edit_filter(|f| f.push(c)),
            _ => return false,
        }
        true
    }

    fn edit_filter(&mut self, edit: impl FnOnce(&mut String)) {
        use super::screens::{jobs, presets, sessions};
        match self.tab {
            Tab::Presets => {
                edit(&mut self.presets.list.filter);
                self.presets.rebuild();
                self.presets
                    .list
                    .select_first(&self.presets.items, presets::key);
            }
            Tab::Jobs => {
                edit(&mut self.jobs.list.filter);
                self.jobs.rebuild();
                self.jobs.list.select_first(&self.jobs.items, jobs::key);
            }
            Tab::Sessions => {
                edit(&mut self.sessions.list.filter);
                self.sessions.rebuild();
                self.sessions
                    .list
                    .select_first(&self.sessions.items, sessions::key);
            }
            Tab::Results(i) => {
                if let Some(r) = self.results.get_mut(i) {
                    r.filter_input(edit);
                }
            }
        }
    }
}
