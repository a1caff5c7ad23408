//! `wingbeat rerun`: a run repeated from its provenance record, and whether
//! its numbers agree (docs/formats.md#rerun). The run layer does the work
//! ([`crate::job::rerun`]); this prints the report.

use clap::Args;
use clap_complete::ArgValueCompleter;
use schemars::JsonSchema;
use serde::Serialize;
use std::path::PathBuf;

use super::error::{CliError, CliResult};
use super::output::print_document;
use super::progress::StderrObserver;
use crate::job::rerun::{Agreement, Rerun, RerunRequest};
use crate::preset::provenance::ProgramInfo;
use crate::study::results::StudyResults;

/// Version of the `rerun --json` document.
pub const RERUN_SCHEMA_VERSION: u32 = 1;

/// Arguments of `wingbeat rerun`.
#[derive(Debug, Args, Clone)]
pub struct RerunArgs {
    /// Where the record is: a session (path or id), a results.json, a JSON
    /// export, or an export file (CSV, VTK) or its .meta.json sidecar.
    #[arg(add = ArgValueCompleter::new(super::complete::sessions))]
    pub source: String,
    /// Directory of the new session (default: a new session in the sessions directory).
    #[arg(long)]
    pub session: Option<String>,
    /// Worker threads (default: all cores), 1–1024; results do not depend on it.
    #[arg(long)]
    pub threads: Option<usize>,
    /// Print the report and the new results as one JSON document on stdout.
    #[arg(long)]
    pub json: bool,
}

/// The document of `wingbeat rerun --json` (docs/formats.md#rerun).
#[derive(Debug, Serialize, JsonSchema)]
pub struct RerunDocument {
    /// [`RERUN_SCHEMA_VERSION`].
    pub schema_version: u32,
    /// The new session's id.
    pub session: String,
    /// Its directory.
    pub path: PathBuf,
    /// The session whose record was run again.
    pub rerun_of: String,
    /// The program that ran this time.
    pub program: ProgramInfo,
    /// The program the record names.
    pub recorded_program: ProgramInfo,
    /// Why the recorded program may not be this one; `null` when it is.
    pub program_differs: Option<String>,
    /// Inputs changed on disk since the run (the rerun used the record).
    pub warnings: Vec<String>,
    /// How the numbers compare with the recorded run's.
    pub agreement: Agreement,
    /// The rerun's results document (its `provenance.run.rerun_of` is set).
    pub results: StudyResults,
}

/// Run `wingbeat rerun`.
pub fn run(args: &RerunArgs) -> CliResult {
    let request = RerunRequest {
        source: args.source.clone(),
        session: args.session.clone(),
        threads: args.threads,
    };
    let done = crate::job::rerun::rerun(&request, &StderrObserver::default())?;
    if args.json {
        print_document(&RerunDocument {
            schema_version: RERUN_SCHEMA_VERSION,
            session: done.session.id().to_string(),
            path: done.session.path().to_path_buf(),
            rerun_of: done.rerun_of.clone(),
            program: ProgramInfo::current(),
            recorded_program: done.record.program.clone(),
            program_differs: done.program_differs.clone(),
            warnings: done.warnings.clone(),
            agreement: done.agreement.clone(),
            results: done.results.clone(),
        })?;
    } else {
        for line in report(&done) {
            println!("{line}");
        }
    }
    for warning in &done.warnings {
        eprintln!("wingbeat: warning: {warning}");
    }
    match (&done.agreement, &done.program_differs) {
        (Agreement::Different { .. }, None) => Err(CliError::Failure(format!(
            "the rerun in session {} does not reproduce {} although the program is the same",
            done.session.id(),
            done.rerun_of
        ))),
        _ => Ok(()),
    }
}

/// The report in words: the new session, the program, the agreement.
fn report(done: &Rerun) -> Vec<String> {
    let mut lines = vec![
        format!("session  {}", done.session.id()),
        format!("path     {}", done.session.path().display()),
        format!("rerun of {}", done.rerun_of),
    ];
    lines.push(match &done.program_differs {
        None => format!(
            "program  the same as recorded (commit {})",
            done.record.program.commit_text()
        ),
        Some(why) => format!("program  not known to be the recorded one: {why}"),
    });
    lines.push(match &done.agreement {
        Agreement::Identical { numbers } => {
            format!("results  identical to the recorded run ({numbers} numbers, bit for bit)")
        }
        Agreement::Different {
            numbers,
            differing,
            max_relative_difference,
            first,
        } => format!(
            "results  differ from the recorded run: {differing} of {numbers} values, largest \
             relative difference {max_relative_difference:.3e}, first at {first}"
        ),
        Agreement::NotCompared { reason } => format!("results  not compared: {reason}"),
    });
    lines
}
