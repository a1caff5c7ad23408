//! Shell completion that knows wingbeat's names: studies after `run` and
//! `slurm`, session ids after `show`, `export`, `plot`, `cancel`, `rm`,
//! `rerun`, `merge` and `run --from`, birds after `--bird`, and the study's
//! own `--set` keys (`wingbeat run min-power-cruise --set mesh.<TAB>`).
//!
//! It is clap_complete's dynamic completion (`unstable-dynamic`): the
//! script `wingbeat completions SHELL` prints only registers a function
//! that calls back `COMPLETE=SHELL wingbeat -- WORDS…`, and this process
//! answers from [`super::Cli`] with the completers below attached to its
//! arguments. The study of `--set` is read from the words before the cursor
//! ([`study_on_the_line`]): clap_complete gives a completer only the word
//! being completed (clap issue 5784), so the line is parsed again here with
//! the same command definition. The key list is [`super::keys::rows`], the
//! one `--list-keys` prints.

use clap::CommandFactory;
use clap_complete::engine::{CompletionCandidate, PathCompleter, ValueCompleter};
use clap_complete::env::Shells;
use std::ffi::{OsStr, OsString};

use super::error::{CliError, CliResult};
use crate::preset;
use crate::session;
use crate::study::wake_study::WakeSource;
use crate::study::AnyStudy;

/// The environment variable that asks this process for completions.
pub const COMPLETE_VAR: &str = "COMPLETE";

/// The program's name in the registration scripts.
const BIN: &str = "wingbeat";

/// If the shell is asking for completions (`COMPLETE=SHELL`), answer and exit.
pub fn answer_if_asked() {
    clap_complete::CompleteEnv::with_factory(super::Cli::command)
        .var(COMPLETE_VAR)
        .bin(BIN)
        .complete();
}

/// The registration script of `shell`: what `wingbeat completions SHELL`
/// prints, the same as `COMPLETE=SHELL wingbeat` does.
pub fn registration(shell: clap_complete::Shell) -> CliResult<String> {
    let name = shell.to_string();
    const SHELLS: Shells<'static> = Shells::builtins();
    let completer = SHELLS
        .completer(&name)
        .ok_or_else(|| CliError::BadInput(format!("no completion support for shell `{name}`")))?;
    let mut bytes = Vec::new();
    completer
        .write_registration(COMPLETE_VAR, BIN, BIN, &program(), &mut bytes)
        .map_err(|e| {
            CliError::Failure(format!("cannot write the {name} completion script: {e}"))
        })?;
    Ok(String::from_utf8_lossy(&bytes).into_owned())
}

/// How the scripts call this program back: as it was called, made
/// absolute when it was called by a relative path (as clap_complete's
/// `CompleteEnv` does), so a script sourced elsewhere still finds it.
fn program() -> String {
    let called = std::env::args_os()
        .next()
        .map(std::path::PathBuf::from)
        .unwrap_or_else(|| BIN.into());
    let program = match std::env::current_dir() {
        Ok(dir) if called.components().count() > 1 => dir.join(called),
        _ => called,
    };
    program.to_string_lossy().into_owned()
}

/// Whether the word being completed is a path rather than a name.
fn looks_like_a_path(current: &str) -> bool {
    current.contains('/') || current.starts_with('.') || current.starts_with('~')
}

/// `names` (with their help) that start with `current`.
fn matching(
    current: &str,
    names: impl IntoIterator<Item = (String, String)>,
) -> Vec<CompletionCandidate> {
    names
        .into_iter()
        .filter(|(name, _)| name.starts_with(current))
        .map(|(name, help)| CompletionCandidate::new(name).help(Some(help.into())))
        .collect()
}

/// A study: every built-in study (with its kind and description), or a
/// study TOML file.
pub fn studies(current: &OsStr) -> Vec<CompletionCandidate> {
    let word = current.to_string_lossy();
    if looks_like_a_path(&word) {
        return PathCompleter::any().complete(current);
    }
    let studies = preset::any::list()
        .into_iter()
        .map(|(kind, name, description, _)| (name, format!("{}: {description}", kind.name())));
    matching(&word, studies)
}

/// A bird: every built-in bird (with its mass), or a bird TOML file.
pub fn birds(current: &OsStr) -> Vec<CompletionCandidate> {
    let word = current.to_string_lossy();
    if looks_like_a_path(&word) {
        return PathCompleter::file().complete(current);
    }
    let birds = preset::bird::summaries().into_iter().map(|b| {
        let help = format!("{} kg, {}", b.mass_kg, b.description);
        (b.name, help)
    });
    matching(&word, birds)
}

/// A session: the id of every saved session (with its study and status),
/// or a session directory.
pub fn sessions(current: &OsStr) -> Vec<CompletionCandidate> {
    let word = current.to_string_lossy();
    if looks_like_a_path(&word) {
        return PathCompleter::dir().complete(current);
    }
    let Ok(root) = session::sessions_root_to_read() else {
        return Vec::new();
    };
    let Ok(listing) = session::list_sessions(&root) else {
        return Vec::new();
    };
    let ids = listing.sessions.into_iter().map(|s| {
        let help = format!("{} · {} · {}", s.study, s.status, s.created);
        (s.id, help)
    });
    matching(&word, ids)
}

/// A `--set KEY=VALUE`: the keys of the study on the line, as `KEY=`,
/// with what each takes and the study's value (`--list-keys`' rows).
pub fn set_keys(current: &OsStr) -> Vec<CompletionCandidate> {
    let word = current.to_string_lossy();
    let Some((study, bird)) = study_on_the_line() else {
        return Vec::new();
    };
    let Ok((any, _)) = preset::any::build(&study, bird.as_deref(), &[]) else {
        return Vec::new();
    };
    let Ok(rows) = super::keys::rows(&any) else {
        return Vec::new();
    };
    let mut keys = Vec::new();
    for r in rows {
        if r.key == "source.KEY" {
            keys.extend(source_keys(&any));
            continue;
        }
        let help = match r.value {
            Some(value) => format!("{} [{value}]", r.takes),
            None => r.takes,
        };
        keys.push((format!("{}=", r.key), help));
    }
    matching(&word, keys)
}

/// A wake study's `source.KEY`: the keys of its optimisation source study,
/// each as `source.KEY=` (none for a glide or an explicit wingbeat).
fn source_keys(any: &AnyStudy) -> Vec<(String, String)> {
    let AnyStudy::Wake(wake) = any else {
        return Vec::new();
    };
    let WakeSource::Optimise { study, sets } = &wake.source else {
        return Vec::new();
    };
    let Ok((source, _)) = preset::any::build(study, Some(&wake.bird), sets) else {
        return Vec::new();
    };
    super::keys::rows(&source)
        .unwrap_or_default()
        .into_iter()
        .map(|r| {
            (
                format!("source.{}=", r.key),
                format!("{study}: {}", r.takes),
            )
        })
        .collect()
}

/// The study (and `--bird`) of the `run` or `slurm` command being
/// completed, parsed by [`super::Cli`] from the words before the cursor.
fn study_on_the_line() -> Option<(String, Option<String>)> {
    let words = words_before_cursor();
    let matches = super::Cli::command()
        .ignore_errors(true)
        .try_get_matches_from(words)
        .ok()?;
    let (_, sub) = matches
        .subcommand()
        .filter(|(name, _)| matches!(*name, "run" | "slurm"))?;
    let study = sub.try_get_one::<String>("study").ok()??.clone();
    let bird = sub.try_get_one::<String>("bird").ok()?.cloned();
    Some((study, bird))
}

/// The words the shell passed (`wingbeat -- WORDS…`) before the one under
/// the cursor: bash, zsh and elvish give its index, fish and PowerShell
/// pass the line up to the cursor.
fn words_before_cursor() -> Vec<OsString> {
    let args: Vec<OsString> = std::env::args_os().collect();
    let words = match args.iter().position(|a| a == "--") {
        Some(i) => &args[i + 1..],
        None => return Vec::new(),
    };
    let cursor = std::env::var("_CLAP_COMPLETE_INDEX")
        .ok()
        .and_then(|i| i.parse::<usize>().ok())
        .unwrap_or(words.len().saturating_sub(1));
    words[..cursor.min(words.len())].to_vec()
}
