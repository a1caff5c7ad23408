//! The study's tables (`StudyResults::tables`: power curves, envelopes,
//! scan results, wake RMS geometry, …) as CSV, one file per table with the
//! column names (units in them) as header, or all as one JSON document.

use super::document::{ExportInfo, TablesDocument, EXPORT_SCHEMA_VERSION};
use super::{pretty, ExportError};
use crate::study::results::{StudyResults, Table};

/// The tables of `results`, or only the one named `only`.
pub fn select<'a>(
    results: &'a StudyResults,
    only: Option<&str>,
) -> Result<Vec<&'a Table>, ExportError> {
    let tables: Vec<&Table> = results
        .tables
        .iter()
        .filter(|t| only.is_none_or(|n| n == t.name))
        .collect();
    if tables.is_empty() {
        return Err(ExportError::NoSuchTable {
            known: results.tables.iter().map(|t| t.name.clone()).collect(),
        });
    }
    Ok(tables)
}

/// One table as CSV bytes: strings as they are, null as an empty cell.
pub fn table_csv(t: &Table) -> Result<Vec<u8>, ExportError> {
    let mut w = csv::Writer::from_writer(Vec::new());
    w.write_record(&t.columns)?;
    for row in &t.rows {
        w.write_record(row.iter().map(|v| match v {
            serde_json::Value::Null => String::new(),
            serde_json::Value::String(s) => s.clone(),
            other => other.to_string(),
        }))?;
    }
    w.into_inner().map_err(|e| ExportError::Csv(e.to_string()))
}

/// Tables as one JSON document `{"tables": [...]}`.
pub fn tables_json(tables: &[&Table], info: &ExportInfo) -> Result<Vec<u8>, ExportError> {
    pretty(&serde_json::to_value(TablesDocument {
        schema_version: EXPORT_SCHEMA_VERSION,
        info: info.clone(),
        tables: tables.iter().map(|t| (*t).clone()).collect(),
    })?)
}
