//! `wingbeat completions SHELL` and `wingbeat man [--out DIR]`: shell
//! completions (clap_complete's dynamic completion, [`super::complete`])
//! and manual pages (clap_mangen), both made from the one definition of the
//! command line ([`super::Cli`]), so they cannot drift from it.

use clap::{Args, CommandFactory};
use clap_complete::Shell;
use std::path::PathBuf;

use super::error::{CliError, CliResult};
use super::output::{check_user_output, print_text, report_written, write_user_output};

/// Arguments of `wingbeat man`.
#[derive(Debug, Args)]
pub struct ManArgs {
    /// Directory for one page per command (`wingbeat.1`, `wingbeat-run.1`, …;
    /// created if missing); without it, the `wingbeat(1)` page goes to standard output.
    #[arg(long, value_name = "DIR")]
    pub out: Option<PathBuf>,
    /// Overwrite pages already in DIR.
    #[arg(long)]
    pub force: bool,
}

/// Run `wingbeat completions SHELL`: the script that registers the
/// completions (`super::complete`) on standard output.
pub fn completions(shell: Shell) -> CliResult {
    print_text(&super::complete::registration(shell)?)
}

/// Every page: `wingbeat` and each visible subcommand, with its file name.
fn pages() -> CliResult<Vec<(String, Vec<u8>)>> {
    let mut cmd = super::Cli::command().disable_help_subcommand(true);
    cmd.build();
    let commands = std::iter::once(cmd.clone())
        .chain(cmd.get_subcommands().filter(|s| !s.is_hide_set()).cloned());
    commands
        .map(|c| {
            let man = clap_mangen::Man::new(c);
            let mut bytes = Vec::new();
            man.render(&mut bytes)
                .map_err(|e| CliError::Failure(format!("cannot render a manual page: {e}")))?;
            Ok((man.get_filename(), bytes))
        })
        .collect()
}

/// Run `wingbeat man`.
pub fn man(args: &ManArgs) -> CliResult {
    let pages = pages()?;
    let Some(dir) = &args.out else {
        let (_, top) = &pages[0];
        return print_text(&String::from_utf8_lossy(top));
    };
    std::fs::create_dir_all(dir)
        .map_err(|e| CliError::Failure(format!("cannot create {}: {e}", dir.display())))?;
    for (name, _) in &pages {
        check_user_output(&dir.join(name), args.force)?;
    }
    for (name, bytes) in &pages {
        let path = dir.join(name);
        write_user_output(&path, bytes, args.force)?;
        report_written(&path)?;
    }
    Ok(())
}
