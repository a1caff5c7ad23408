//! The study's tables (`StudyResults::tables`: power curves, envelopes,
//! scan results, wake RMS geometry, …) as CSV, one file per table with the
//! column names (units in them) as header, or all as one JSON document;
//! and the text form both front ends show: the cells, the aligned and
//! wrapped table `wingbeat run`/`show` print, the summary's checked
//! statements (the workbench's tables view draws the same cells and
//! statements).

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

/// One checked statement of a study's summary (`summary.result.statements`
/// of a scan, `summary.headline.statements` of a study): what the thesis
/// claims, whether this run bears it out, and what the run shows.
#[derive(Debug, Clone, PartialEq)]
pub struct Statement {
    /// The claim.
    pub claim: String,
    /// Whether it holds in this run.
    pub holds: bool,
    /// What the run shows.
    pub result: String,
}

impl Statement {
    /// `✓` or `✗`.
    pub fn mark(&self) -> &'static str {
        if self.holds {
            "✓"
        } else {
            "✗"
        }
    }
}

/// The checked statements of the summary, in order (none when it has none).
pub fn statements(r: &StudyResults) -> Vec<Statement> {
    let list = r
        .summary
        .pointer("/result/statements")
        .or_else(|| r.summary.pointer("/headline/statements"))
        .and_then(|v| v.as_array());
    list.map(|l| {
        l.iter()
            .map(|s| {
                let text = |k: &str| s.get(k).and_then(|v| v.as_str()).unwrap_or("").to_string();
                Statement {
                    claim: text("claim"),
                    holds: s.get("holds").and_then(|v| v.as_bool()).unwrap_or(false),
                    result: text("result"),
                }
            })
            .collect()
    })
    .unwrap_or_default()
}

/// A compact number: whole numbers as they are, otherwise up to 4
/// significant figures, exponent form outside 1e-3 … 1e5.
pub fn compact_number(x: f64) -> String {
    let a = x.abs();
    if a == 0.0 {
        "0".into()
    } else if (x - x.round()).abs() < 1e-9 && a < 1e5 {
        format!("{x:.0}")
    } else if !(1e-3..1e5).contains(&a) {
        format!("{x:.1e}")
    } else if a >= 100.0 {
        format!("{x:.0}")
    } else if a >= 10.0 {
        format!("{x:.1}")
    } else if a >= 1.0 {
        format!("{x:.2}")
    } else {
        format!("{x:.3}")
    }
}

/// A cell as text: numbers [compact](compact_number), strings as they
/// are, null as `–`.
pub fn cell_text(v: &serde_json::Value) -> String {
    match v {
        serde_json::Value::Null => "–".into(),
        // A rounding residue such as -1e-17 reads as 0, not `-0`.
        serde_json::Value::Number(n) => match n.as_f64() {
            Some(x) if x.abs() < 1e-12 => "0".into(),
            Some(x) => compact_number(x),
            None => n.to_string(),
        },
        serde_json::Value::String(s) => s.clone(),
        other => other.to_string(),
    }
}

/// Columns between two in [`table_text`].
const GAP: usize = 2;

/// `t` as aligned text at most `width` characters wide where the columns
/// allow: the name, description and row count, then the columns (their
/// names carry the units, docs/formats.md#tables) with numbers right- and
/// text left-aligned. Columns that do not fit are wrapped into further
/// blocks below, each repeating the first column so every row is still
/// named.
pub fn table_text(t: &Table, width: usize) -> String {
    let cells: Vec<Vec<String>> = t
        .rows
        .iter()
        .map(|row| row.iter().map(cell_text).collect())
        .collect();
    let chars = |s: &str| s.chars().count();
    let widths: Vec<usize> = (0..t.columns.len())
        .map(|c| {
            cells
                .iter()
                .filter_map(|row| row.get(c).map(|x| chars(x)))
                .chain([chars(&t.columns[c])])
                .max()
                .unwrap_or(0)
        })
        .collect();
    let numeric: Vec<bool> = (0..t.columns.len())
        .map(|c| {
            t.rows
                .iter()
                .all(|row| !row.get(c).is_some_and(|v| v.is_string()))
        })
        .collect();
    let blocks = column_blocks(&widths, width);
    let mut out = format!("{} — {} ({} rows)\n", t.name, t.description, t.rows.len());
    for (b, block) in blocks.iter().enumerate() {
        if blocks.len() > 1 {
            let (first, last) = (block[block.len().min(2) - 1], block[block.len() - 1]);
            out.push_str(&format!(
                "{}[columns {}–{} of {}]\n",
                if b == 0 { "" } else { "\n" },
                first + 1,
                last + 1,
                t.columns.len()
            ));
        }
        let line = |texts: &dyn Fn(usize) -> String| {
            let parts: Vec<String> = block
                .iter()
                .map(|&c| {
                    let (text, w) = (texts(c), widths[c]);
                    if numeric[c] {
                        format!("{text:>w$}")
                    } else {
                        format!("{text:<w$}")
                    }
                })
                .collect();
            parts.join(&" ".repeat(GAP)).trim_end().to_string() + "\n"
        };
        out.push_str(&line(&|c| t.columns[c].clone()));
        out.push_str(&line(&|c| "-".repeat(widths[c])));
        for row in &cells {
            out.push_str(&line(&|c| row.get(c).cloned().unwrap_or_default()));
        }
    }
    out
}

/// The columns of each block of [`table_text`]: as many as fit in `width`
/// after the first column, which every block repeats; at least one more
/// per block, however wide.
fn column_blocks(widths: &[usize], width: usize) -> Vec<Vec<usize>> {
    let Some((&first, rest)) = widths.split_first() else {
        return vec![Vec::new()];
    };
    let mut blocks = vec![vec![0]];
    let mut used = first;
    for (i, &w) in rest.iter().enumerate() {
        let c = i + 1;
        let block = blocks.last_mut().expect("a block");
        if block.len() > 1 && used + GAP + w > width {
            blocks.push(vec![0, c]);
            used = first + GAP + w;
        } else {
            block.push(c);
            used += GAP + w;
        }
    }
    blocks
}

#[cfg(test)]
mod tests {
    use super::*;
    use serde_json::json;

    fn table(columns: usize, rows: usize) -> Table {
        Table {
            name: "t".into(),
            description: "a test table".into(),
            columns: (0..columns).map(|c| format!("column_{c}_m")).collect(),
            rows: (0..rows)
                .map(|r| {
                    (0..columns)
                        .map(|c| {
                            if c == 0 {
                                json!(format!("row{r}"))
                            } else {
                                json!(r as f64 * 1.5 + c as f64)
                            }
                        })
                        .collect()
                })
                .collect(),
        }
    }

    #[test]
    fn cells_are_compact() {
        assert_eq!(cell_text(&json!(null)), "–");
        assert_eq!(cell_text(&json!(12)), "12");
        assert_eq!(cell_text(&json!(0.123456)), "0.123");
        assert_eq!(cell_text(&json!(12345.6)), "12346");
        assert_eq!(cell_text(&json!("full")), "full");
        assert_eq!(cell_text(&json!(true)), "true");
        assert_eq!(cell_text(&json!(-1e-17)), "0");
        assert_eq!(compact_number(12.345), "12.3");
    }

    #[test]
    fn a_narrow_table_is_one_aligned_block() {
        let text = table_text(&table(3, 2), 100);
        let lines: Vec<&str> = text.lines().collect();
        assert_eq!(lines[0], "t — a test table (2 rows)");
        assert_eq!(lines[1], "column_0_m  column_1_m  column_2_m");
        assert_eq!(lines[3], "row0                 1           2");
        assert_eq!(lines.len(), 5);
    }

    #[test]
    fn a_wide_table_wraps_to_the_width_repeating_the_first_column() {
        let t = table(12, 3);
        let text = table_text(&t, 60);
        for line in text.lines().skip(1) {
            assert!(line.chars().count() <= 60, "{line:?}");
        }
        let headers: Vec<&str> = text
            .lines()
            .filter(|l| l.starts_with("column_0_m"))
            .collect();
        assert!(headers.len() >= 3, "{text}");
        for c in 0..12 {
            assert!(text.contains(&format!("column_{c}_m")), "{c}: {text}");
        }
        assert!(text.contains("[columns 2–"), "{text}");
        // Every block names its rows.
        assert_eq!(text.matches("row2").count(), headers.len());
    }
}
