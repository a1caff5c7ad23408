//! The terminal workbench (`wingbeat` or `wingbeat tui`).
//!
//! Researchers SSH into a compute server, pick a study preset, launch an
//! optimisation as a detached background job, disconnect, come back and
//! browse the solution families, envelopes and time histories — from the
//! keyboard, at 80 × 24, over a slow link.
//!
//! Layout of the module (one job per file):
//!
//! | file | what |
//! |---|---|
//! | [`keys`] | the key table: dispatch, status bar and `?` help all read it |
//! | [`app`] / `app_modal` | state and key dispatch; effects instead of side effects |
//! | [`overlay`] / [`effect`] | the dialogs over the tabs and their keys; effects and the runtime's answers |
//! | [`store`] | reading sessions, results and stored histories (no physics) |
//! | [`wake_data`] | reading a session's stored wakes and field planes |
//! | [`canvas`] | projections and equal-scale bounds for Braille pictures |
//! | [`table`] | list component: selection, scrolling, `/` filter, sort |
//! | [`screens`] | Presets, launch form, Jobs, Sessions, results views, export |
//! | [`ui`] | frame layout, tab bar, status bar, overlays, "terminal too small" |
//! | [`event`] | input thread, job-poll ticks, sessions-root watch |
//! | [`input`] | the terminal input reader: keys decoded, an unfinished paste timed out |
//! | [`runtime`] | the event loop, starting `wingbeat` processes ([`crate::job::launch`]) |
//! | [`terminal`] / [`signals`] | terminal restore on exit, panic, SIGTERM, SIGHUP |
//! | [`theme`] / [`fmt`] | 16-colour styles (`NO_COLOR`), text formatting |
//!
//! The workbench never computes physics: it reads session directories and
//! starts `wingbeat run … --detach --json` processes; exports go through
//! [`crate::export::render`], the code path of `wingbeat export`, with the
//! time histories the run stored in the session. It imports nothing from
//! [`crate::cli`].
//! While idle it blocks on its event channel; while a job runs it polls the
//! disk about once a second.
//!
//! Floor 8 of `docs/architecture.md` (with `cli`, which it does not use).

pub mod app;
mod app_actions;
mod app_modal;
pub mod canvas;
pub mod effect;
pub mod event;
pub mod fmt;
pub mod gauge;
pub mod input;
pub mod keys;
pub mod overlay;
pub mod runtime;
pub mod screens;
pub mod signals;
pub mod store;
pub mod table;
pub mod terminal;
pub mod theme;
pub mod ui;
pub mod wake_data;

pub use app::{App, Effect, JobEvent, Tab};
pub use store::Clock;
pub use theme::Theme;

use std::io::IsTerminal;

/// Opens the workbench on the sessions root ([`crate::session::sessions_root`]).
/// Returns the process exit code, or a message for stderr.
pub fn main() -> Result<i32, String> {
    if !std::io::stdout().is_terminal() || !std::io::stdin().is_terminal() {
        return Err(
            "the workbench needs a terminal; for scripts use the subcommands (`wingbeat --help`)"
                .into(),
        );
    }
    let root = crate::session::sessions_root().map_err(|e| e.to_string())?;
    runtime::run(root).map_err(|e| format!("terminal error: {e}"))
}
