//! `wingbeat eval`: one inverse dynamic evaluation (docs/formats.md#eval-json).

use clap::Args;
use clap_complete::ArgValueCompleter;
use schemars::JsonSchema;
use serde::Serialize;
use std::path::{Path, PathBuf};

use super::error::{CliError, CliResult};
use super::output::{check_user_output, compact, fixed, print_document, write_user_output};
use crate::export::history::{self, Layout};
use crate::model::geometry::{PathFrame, WingGeometry};
use crate::model::named::UnknownName;
use crate::model::{
    Bird, EvalOptions, Evaluation, FlightCondition, Kinematics, RangeError, Resolution, Variant,
    WingModel,
};
use crate::preset;
use crate::preset::bird::BirdRecord;
use crate::preset::provenance::{Inputs, Numerics, Provenance, RunInfo};
use crate::session::now_rfc3339;

/// Arguments of `wingbeat eval`.
#[derive(Debug, Args)]
pub struct EvalArgs {
    /// Bird: a built-in preset name, a TOML file, or `mass:KG` for an allometric bird.
    #[arg(long, default_value = "pigeon", add = ArgValueCompleter::new(super::complete::birds))]
    pub bird: String,
    /// Flight speed V∞ (m/s), 0–100.
    #[arg(long, allow_negative_numbers = true)]
    pub speed: f64,
    /// Wingbeat frequency f (Hz), 0–500; 0 holds the wing still at the top of the stroke.
    #[arg(long, allow_negative_numbers = true)]
    pub frequency: f64,
    /// Elevation amplitude Φ (degrees), 0–90.
    #[arg(long, allow_negative_numbers = true)]
    pub elevation: f64,
    /// Pronation amplitude Θ (degrees), −90–90.
    #[arg(long, allow_negative_numbers = true)]
    pub pronation: f64,
    /// Stroke-plane angle γ (degrees), −180–90; −90 is a horizontal stroke plane.
    #[arg(long = "stroke-plane", allow_negative_numbers = true)]
    pub stroke_plane: f64,
    /// Extension amplitude E (wing length at mid-upstroke / full length), 0–1.
    #[arg(long, allow_negative_numbers = true)]
    pub extension: f64,
    /// Downstroke ratio T_d, 0.05–0.95 (0.5 = sinusoidal; thesis range 0.3–0.7).
    #[arg(
        long = "downstroke-ratio",
        default_value_t = 0.5,
        allow_negative_numbers = true
    )]
    pub downstroke_ratio: f64,
    /// Acceleration along the flight path a (m/s²), −100–100.
    #[arg(long, default_value_t = 0.0, allow_negative_numbers = true)]
    pub acceleration: f64,
    /// Descent angle β (degrees), −90–90; negative climbs.
    #[arg(long, default_value_t = 0.0, allow_negative_numbers = true)]
    pub descent: f64,
    /// Number of blade elements N_j, 1–1024.
    #[arg(long, default_value_t = 32)]
    pub elements: usize,
    /// Time points per wingbeat N_t, 4–100000.
    #[arg(long, default_value_t = 400)]
    pub timesteps: usize,
    /// Model variant: full, aero-only, inertia-only, no-added-mass, no-induced.
    #[arg(long, default_value = "full")]
    pub model: String,
    /// Print one JSON document instead of the table.
    #[arg(long)]
    pub json: bool,
    /// Write the time histories (per time point, and α, c_l per element) to this CSV file (`-`: standard output).
    #[arg(long, value_name = "FILE.csv", value_hint = clap::ValueHint::FilePath)]
    pub history: Option<PathBuf>,
    /// Layout of `--history`: `wide` (one row per time point, α and c_l of
    /// element JJ at span R in columns `alpha_deg_eJJ_rR.RRRRm`) or `long`
    /// (one row per time point and element: `element`, `span_m`, `alpha_deg`, `cl`).
    #[arg(long, value_enum, default_value = "wide", requires = "history")]
    pub layout: Layout,
    /// Write the wingtip and wrist paths over one beat (body axes, N_t instants) to this CSV file (`-`: standard output).
    #[arg(long, value_name = "FILE.csv", value_hint = clap::ValueHint::FilePath)]
    pub paths: Option<PathBuf>,
    /// Overwrite an existing regular file given to --history or --paths.
    #[arg(long)]
    pub force: bool,
}

impl EvalArgs {
    /// The outputs to standard output (`-`) among --history and --paths.
    fn to_stdout(&self) -> usize {
        [&self.history, &self.paths]
            .into_iter()
            .filter(|p| p.as_deref().is_some_and(|p| p.as_os_str() == "-"))
            .count()
    }

    /// Standard output carries one document: at most one of --history -
    /// and --paths -, and then not --json (the table goes to stderr).
    fn check_outputs(&self) -> CliResult {
        match self.to_stdout() {
            0 => {}
            1 if !self.json => {}
            1 => return Err(CliError::BadInput(
                "--json and an output to standard output (`-`) cannot share it; give one a file"
                    .into(),
            )),
            _ => {
                return Err(CliError::BadInput(
                    "--history - and --paths - cannot both go to standard output; give one a file"
                        .into(),
                ))
            }
        }
        for path in [&self.history, &self.paths].into_iter().flatten() {
            check_user_output(path, self.force)?;
        }
        Ok(())
    }

    /// The wingbeat, the flight condition and the resolution given, each
    /// checked (the resolution first, then the wingbeat, then the condition).
    fn wingbeat(&self) -> CliResult<(Kinematics, FlightCondition, Resolution)> {
        let kinematics = Kinematics {
            frequency_hz: self.frequency,
            elevation_deg: self.elevation,
            pronation_deg: self.pronation,
            stroke_plane_deg: self.stroke_plane,
            extension: self.extension,
            downstroke_ratio: self.downstroke_ratio,
        };
        let condition = FlightCondition {
            speed_ms: self.speed,
            acceleration_ms2: self.acceleration,
            descent_deg: self.descent,
        };
        let resolution = Resolution {
            elements: self.elements,
            timesteps: self.timesteps,
        };
        resolution.validate().map_err(bad_flag)?;
        kinematics.validate().map_err(bad_flag)?;
        condition.validate().map_err(bad_flag)?;
        Ok((kinematics, condition, resolution))
    }
}

/// The command-line flag for a model input name, for error messages.
pub fn flag_for(field: &str) -> &str {
    match field {
        "speed_ms" => "--speed",
        "frequency_hz" => "--frequency",
        "elevation_deg" => "--elevation",
        "pronation_deg" => "--pronation",
        "stroke_plane_deg" => "--stroke-plane",
        "extension" => "--extension",
        "downstroke_ratio" => "--downstroke-ratio",
        "acceleration_ms2" => "--acceleration",
        "descent_deg" => "--descent",
        "elements" => "--elements",
        "timesteps" => "--timesteps",
        other => other,
    }
}

fn bad_flag(err: RangeError) -> CliError {
    let flag = flag_for(&err.field);
    let allowed = err.allowed.replace(&err.field, flag);
    CliError::BadInput(format!(
        "{flag} {} is out of range (allowed: {allowed})",
        err.value
    ))
}

/// Run `wingbeat eval`.
pub fn run(args: &EvalArgs) -> CliResult {
    args.check_outputs()?;
    let started = now_rfc3339();
    let bird_record = preset::bird::record(&args.bird, &[])?;
    let bird = bird_record.bird();
    let variant: Variant = args
        .model
        .parse()
        .map_err(|e: UnknownName| CliError::BadInput(format!("--model: {e}")))?;
    let (kinematics, condition, resolution) = args.wingbeat()?;
    let model = WingModel::new(&bird, resolution)
        .map_err(|e| CliError::BadInput(format!("bird `{}`: {e}", args.bird)))?;
    let options = EvalOptions {
        variant,
        histories: args.history.is_some(),
        ..EvalOptions::default()
    };
    let eval = model
        .evaluate(&kinematics, &condition, &options)
        .map_err(bad_flag)?;
    if let Some(path) = &args.history {
        write_histories(args, path, &eval)?;
    }
    if let Some(path) = &args.paths {
        write_paths(args, path, &bird, &kinematics, resolution)?;
    }
    if args.json {
        let record = eval_record(
            bird_record,
            kinematics,
            condition,
            resolution,
            &options,
            started,
        );
        print_document(&EvalDocument {
            schema_version: EVAL_SCHEMA_VERSION,
            bird: bird.name.clone(),
            model: variant.name().to_string(),
            condition,
            kinematics,
            resolution,
            fx_residual_n: eval.fx_residual_n(),
            fz_residual_n: eval.fz_residual_n(),
            evaluation: eval,
            provenance: record,
        })
    } else if args.to_stdout() > 0 {
        // Standard output carries the CSV: the table goes to stderr.
        super::output::note(table(args, &bird.name, variant, &eval).trim_end());
        Ok(())
    } else {
        super::output::print_text(&table(args, &bird.name, variant, &eval))
    }
}

/// `--history`: the time histories of `eval` as CSV in `args.layout`, to `path`.
fn write_histories(args: &EvalArgs, path: &Path, eval: &Evaluation) -> CliResult {
    let histories = eval
        .histories
        .as_ref()
        .ok_or_else(|| CliError::Failure("the model returned no time histories".into()))?;
    let csv = match args.layout {
        Layout::Wide => history::to_csv(histories, history::HistoryColumns::All),
        Layout::Long => history::to_csv_long(histories),
    }
    .map_err(|e| CliError::Failure(e.to_string()))?;
    write_user_output(path, &csv, args.force)?;
    wrote("time histories", path);
    Ok(())
}

/// `--paths`: the wingtip and wrist paths of `bird` flying `kinematics`
/// (body axes, `resolution.timesteps` instants) as CSV, to `path`.
fn write_paths(
    args: &EvalArgs,
    path: &Path,
    bird: &Bird,
    kinematics: &Kinematics,
    resolution: Resolution,
) -> CliResult {
    let geometry = WingGeometry::new(bird, resolution)
        .map_err(|e| CliError::BadInput(format!("bird `{}`: {e}", args.bird)))?;
    let samples = geometry.paths(kinematics, resolution.timesteps, PathFrame::Body);
    let csv = crate::export::wingbeat::paths_csv(&samples)
        .map_err(|e| CliError::Failure(e.to_string()))?;
    write_user_output(path, &csv, args.force)?;
    wrote("tip and wrist paths", path);
    Ok(())
}

/// Says on stderr which file got `what` (nothing for standard output).
fn wrote(what: &str, path: &Path) {
    if path.as_os_str() != "-" {
        note!("wrote {what} to {}", path.display());
    }
}

/// Version of the `eval --json` document; bump on incompatible changes.
pub const EVAL_SCHEMA_VERSION: u32 = 1;

/// The document of `wingbeat eval --json` (docs/formats.md#eval-json):
/// the inputs echoed, the results, and the provenance record.
#[derive(Debug, Clone, Serialize, JsonSchema)]
pub struct EvalDocument {
    /// [`EVAL_SCHEMA_VERSION`].
    pub schema_version: u32,
    /// Bird name.
    pub bird: String,
    /// Model variant.
    pub model: String,
    /// The flight condition (`speed_ms`, `acceleration_ms2`, `descent_deg`).
    #[serde(flatten)]
    pub condition: FlightCondition,
    /// The wingbeat (`frequency_hz`, …, `downstroke_ratio`).
    #[serde(flatten)]
    pub kinematics: Kinematics,
    /// `elements` and `timesteps`.
    #[serde(flatten)]
    pub resolution: Resolution,
    /// The results (a value that is not finite is `null`).
    #[serde(flatten)]
    pub evaluation: Evaluation,
    /// Axial residual, model minus required (N).
    pub fx_residual_n: f64,
    /// Normal residual, model minus required (N).
    pub fz_residual_n: f64,
    /// What produced it (docs/formats.md#provenance).
    pub provenance: Provenance,
}

/// The record of one evaluation: this program, the bird (`--bird`, every
/// parameter), the wingbeat, resolution and tolerance, this host and now.
fn eval_record(
    bird: BirdRecord,
    kinematics: Kinematics,
    condition: FlightCondition,
    resolution: Resolution,
    options: &EvalOptions,
    started: String,
) -> Provenance {
    let numerics = Numerics::of_eval(options.variant, resolution, options.momentum_tolerance_ms);
    Provenance::new(
        Inputs::eval(bird, kinematics, condition, numerics),
        RunInfo {
            session: None,
            threads: 1,
            host: crate::session::hostname(),
            started: Some(started),
            finished: Some(now_rfc3339()),
            rerun_of: None,
            merged_from: Vec::new(),
        },
    )
}

/// The text report of `wingbeat eval`: what was evaluated, the bird
/// balance, then the other results.
fn table(args: &EvalArgs, bird: &str, variant: Variant, e: &Evaluation) -> String {
    let mut lines = vec![
        format!(
            "wingbeat eval · {bird} · {variant} model · {} elements × {} time points",
            args.elements, args.timesteps
        ),
        format!(
            "  V = {} m/s  f = {} Hz  Φ = {}°  Θ = {}°  γ = {}°  E = {}  T_d = {}  a = {} m/s²  β = {}°",
            compact(args.speed),
            compact(args.frequency),
            compact(args.elevation),
            compact(args.pronation),
            compact(args.stroke_plane),
            compact(args.extension),
            compact(args.downstroke_ratio),
            compact(args.acceleration),
            compact(args.descent)
        ),
        String::new(),
    ];
    lines.extend(balance_lines(e));
    lines.push(String::new());
    for (label, value) in result_rows(e) {
        lines.push(format!("  {label:<34}{value:>12}"));
    }
    lines.iter().map(|l| format!("{l}\n")).collect()
}

/// The bird balance: model, required and residual axial and normal force.
fn balance_lines(e: &Evaluation) -> [String; 3] {
    let row = |label: &str, model: String, required: String, residual: String| {
        format!("  {label:<34}{model:>12}{required:>12}{residual:>12}")
    };
    let force = |label: &str, model: f64, required: f64, residual: f64| {
        row(
            label,
            fixed(model, 4),
            fixed(required, 4),
            if residual.abs() >= 1e9 {
                format!("{residual:+.4e}")
            } else {
                format!("{residual:+.4}")
            },
        )
    };
    [
        row(
            "bird balance (both wings)",
            "model".into(),
            "required".into(),
            "residual".into(),
        ),
        force(
            "axial force F̄x0 (N)",
            e.fx_n,
            e.fx_required_n,
            e.fx_residual_n(),
        ),
        force(
            "normal force F̄z0 (N)",
            e.fz_n,
            e.fz_required_n,
            e.fz_residual_n(),
        ),
    ]
}

/// Power, forces, speeds and the momentum iteration, label and value.
fn result_rows(e: &Evaluation) -> [(&'static str, String); 11] {
    [
        ("mechanical power, bird (W)", fixed(e.power_w, 3)),
        (
            "mechanical power, one wing (W)",
            fixed(e.power_per_wing_w, 3),
        ),
        (
            "  of which rotation (W)",
            fixed(e.rotation_power_per_wing_w, 3),
        ),
        (
            "  of which retraction (W)",
            fixed(e.retraction_power_per_wing_w, 3),
        ),
        ("lateral force, one wing F̄y0 (N)", fixed(e.fy_n, 4)),
        ("body drag D0 (N)", fixed(e.body_drag_n, 4)),
        ("tip speed V_ref (m/s)", fixed(e.tip_speed_ms, 3)),
        ("advance ratio V/V_ref", fixed(e.advance_ratio, 3)),
        (
            "induced velocity x1, z1 (m/s)",
            format!(
                "{}, {}",
                fixed(e.induced_velocity_ms[0], 4),
                fixed(e.induced_velocity_ms[1], 4)
            ),
        ),
        ("power loading (N/W)", fixed(e.power_loading_n_per_w, 4)),
        (
            "momentum iteration",
            format!(
                "{} after {} passes (|Δv| = {:.1e} m/s)",
                if e.converged {
                    "converged"
                } else {
                    "NOT CONVERGED"
                },
                e.momentum_passes,
                e.momentum_residual_ms
            ),
        ),
    ]
}
