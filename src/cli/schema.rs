//! `wingbeat schema [NAME]`: the JSON Schema (draft 2020-12) of every JSON
//! document wingbeat writes (docs/formats.md#schemas), generated from the
//! Rust types that write them (schemars), so the schema and the documents
//! cannot drift apart. Without a name it lists the names.
//!
//! Two things the types alone do not say are added here: the lower floors
//! keep the provenance record as untyped JSON (its type is above them,
//! `preset::provenance`), so every `provenance` property gets the record's
//! schema; and JSON has no NaN, so a float that is not finite is written
//! `null` (docs/formats.md#conventions): every `f64` allows `null`.

use clap::Args;
use schemars::generate::SchemaSettings;
use schemars::JsonSchema;
use serde_json::Value;

use super::error::{CliError, CliResult};
use super::output::print_json;
use crate::export::document::{
    HistoriesDocument, PathsDocument, PosturesDocument, Sidecar, SolutionsDocument, TablesDocument,
    WakeDocument, WakeSeriesDocument,
};
use crate::preset::provenance::Provenance;
use crate::session::{Manifest, Progress};
use crate::study::results::StudyResults;

/// Arguments of `wingbeat schema`.
#[derive(Debug, Args, Clone)]
pub struct SchemaArgs {
    /// The document (omit to list the names).
    pub name: Option<String>,
}

/// A document: its name, what writes it, its schema.
type Document = (&'static str, &'static str, fn() -> Value);

/// Every document wingbeat writes, in the order docs/formats.md lists them.
const DOCUMENTS: &[Document] = &[
    (
        "results",
        "results.json of a session; `run --json`",
        schema_of::<StudyResults>,
    ),
    (
        "manifest",
        "manifest.json of a session",
        schema_of::<Manifest>,
    ),
    (
        "progress",
        "progress.json of a session",
        schema_of::<Progress>,
    ),
    (
        "provenance",
        "the provenance record in every document",
        schema_of::<Provenance>,
    ),
    (
        "eval",
        "`eval --json`",
        schema_of::<super::eval::EvalDocument>,
    ),
    (
        "show",
        "`show SESSION --json`",
        schema_of::<super::show::ShowDocument>,
    ),
    (
        "sessions",
        "`sessions --json`",
        schema_of::<super::show::SessionsDocument>,
    ),
    (
        "presets",
        "`presets --json`",
        schema_of::<super::presets::PresetsDocument>,
    ),
    (
        "rerun",
        "`rerun --json`",
        schema_of::<super::rerun::RerunDocument>,
    ),
    (
        "export-solutions",
        "`export --what solutions --format json`",
        schema_of::<SolutionsDocument>,
    ),
    (
        "export-histories",
        "`export --what kinematics|forces --format json`",
        schema_of::<HistoriesDocument>,
    ),
    (
        "export-tables",
        "`export --what tables --format json`",
        schema_of::<TablesDocument>,
    ),
    (
        "export-postures",
        "`export --what postures --format json`",
        schema_of::<PosturesDocument>,
    ),
    (
        "export-paths",
        "`export --what paths --format json`",
        schema_of::<PathsDocument>,
    ),
    (
        "export-wake",
        "`export --what wake --format json`",
        schema_of::<WakeDocument>,
    ),
    (
        "export-wake-series",
        "`export --what wake-series --format json`",
        schema_of::<WakeSeriesDocument>,
    ),
    (
        "export-sidecar",
        "FILE.meta.json beside a CSV, VTK or SVG export, a .pvd or .vtm index and the field JSON",
        schema_of::<Sidecar>,
    ),
];

/// The schema of the document `T` writes, every `provenance` property
/// typed as the record.
fn schema_of<T: JsonSchema>() -> Value {
    let mut generator = SchemaSettings::draft2020_12()
        .for_serialize()
        .into_generator();
    let record = generator.subschema_for::<Provenance>().to_value();
    let mut schema = generator.into_root_schema_for::<T>().to_value();
    type_provenance(&mut schema, &record);
    allow_null_floats(&mut schema);
    schema
}

/// Every `{"type": "number", "format": "double"}` (an `f64`) also allows
/// `null`, how a value that is not finite is written.
fn allow_null_floats(schema: &mut Value) {
    match schema {
        Value::Object(map) => {
            let double = map.get("format").and_then(Value::as_str) == Some("double");
            if double && map.get("type").and_then(Value::as_str) == Some("number") {
                map.insert("type".into(), serde_json::json!(["number", "null"]));
            }
            map.values_mut().for_each(allow_null_floats);
        }
        Value::Array(items) => items.iter_mut().for_each(allow_null_floats),
        _ => {}
    }
}

/// Every `provenance` property that allows any JSON becomes the record or
/// `null`.
fn type_provenance(schema: &mut Value, record: &Value) {
    match schema {
        Value::Object(map) => {
            if let Some(Value::Object(properties)) = map.get_mut("properties") {
                if let Some(p) = properties.get_mut("provenance") {
                    let untyped = p.as_bool() == Some(true)
                        || p.as_object()
                            .is_some_and(|o| !o.contains_key("$ref") && !o.contains_key("anyOf"));
                    if untyped {
                        *p = serde_json::json!({ "anyOf": [record, { "type": "null" }] });
                    }
                }
            }
            for value in map.values_mut() {
                type_provenance(value, record);
            }
        }
        Value::Array(items) => items.iter_mut().for_each(|v| type_provenance(v, record)),
        _ => {}
    }
}

/// The schema called `name`.
pub fn schema(name: &str) -> Option<Value> {
    DOCUMENTS
        .iter()
        .find(|(n, _, _)| *n == name)
        .map(|(_, _, schema)| schema())
}

/// Run `wingbeat schema`.
pub fn run(args: &SchemaArgs) -> CliResult {
    let Some(name) = &args.name else {
        for (name, what, _) in DOCUMENTS {
            println!("{name:<18} {what}");
        }
        return Ok(());
    };
    match schema(name) {
        Some(schema) => print_json(&schema),
        None => Err(CliError::BadInput(format!(
            "schema `{name}`: no such document (allowed: {})",
            DOCUMENTS
                .iter()
                .map(|(name, _, _)| *name)
                .collect::<Vec<_>>()
                .join(", ")
        ))),
    }
}
