//! Every citation of the project's documents resolves: the code and the
//! documents cite `docs/NAME.md`, `docs/NAME.md#anchor` and
//! `docs/NAME.md, "Section"`, and each must name a file in `docs/`, an
//! anchor it defines (`<a id="…">` or a heading's GitHub slug) and a
//! section it has (a heading, or a bold paragraph lead, that starts with
//! the quoted words). A section renamed or a paragraph moved used to leave
//! citations pointing nowhere (`src/study/basin.rs` cited "Early
//! stopping", a section that never existed under that name).

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

use regex::Regex;

/// What one document offers to cite.
struct Document {
    /// Anchors: `<a id="…">` and every heading's slug.
    anchors: Vec<String>,
    /// Heading texts and bold runs (`**…**`).
    sections: Vec<String>,
}

/// GitHub's slug of a heading: lower case, punctuation dropped, spaces to hyphens.
fn slug(heading: &str) -> String {
    heading
        .trim()
        .to_lowercase()
        .chars()
        .filter(|c| c.is_alphanumeric() || matches!(c, '-' | '_' | ' '))
        .map(|c| if c == ' ' { '-' } else { c })
        .collect()
}

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

fn documents() -> BTreeMap<String, Document> {
    let anchor = Regex::new(r#"<a id="([^"]+)""#).unwrap();
    let bold = Regex::new(r"\*\*([^*]+)\*\*").unwrap();
    let mut docs = BTreeMap::new();
    for entry in std::fs::read_dir(root().join("docs")).unwrap() {
        let path = entry.unwrap().path();
        let (Some(stem), Some("md")) = (
            path.file_stem().and_then(|s| s.to_str()),
            path.extension().and_then(|s| s.to_str()),
        ) else {
            continue;
        };
        let text = std::fs::read_to_string(&path).unwrap();
        let headings: Vec<String> = text
            .lines()
            .filter(|l| l.starts_with('#'))
            .map(|l| l.trim_start_matches('#').trim().to_string())
            .collect();
        let mut anchors: Vec<String> = headings.iter().map(|h| slug(h)).collect();
        anchors.extend(anchor.captures_iter(&text).map(|c| c[1].to_string()));
        let mut sections = headings;
        sections.extend(bold.captures_iter(&text).map(|c| c[1].to_string()));
        docs.insert(stem.to_string(), Document { anchors, sections });
    }
    docs
}

/// The files that cite: sources, tests, benches, examples, the README, the
/// documents themselves and the CI scripts (not the changelog, whose
/// entries cite the documents as they were).
fn citing_files() -> Vec<PathBuf> {
    fn walk(dir: &Path, out: &mut Vec<PathBuf>) {
        let Ok(entries) = std::fs::read_dir(dir) else {
            return;
        };
        for entry in entries {
            let path = entry.unwrap().path();
            if path.is_dir() {
                walk(&path, out);
            } else if path.extension().is_some_and(|e| e == "rs" || e == "md")
                || path.parent().and_then(Path::file_name) == Some(".ci".as_ref())
            {
                out.push(path);
            }
        }
    }
    let mut files = vec![root().join("README.md")];
    for dir in ["src", "tests", "benches", "examples", "docs", ".ci"] {
        walk(&root().join(dir), &mut files);
    }
    files
}

/// The text with each line's comment markers dropped and the lines joined,
/// so that a citation broken across doc-comment lines reads as one.
fn joined(text: &str) -> String {
    text.lines()
        .map(|l| {
            let l = l.trim();
            ["//!", "///", "//"]
                .iter()
                .find_map(|p| l.strip_prefix(p))
                .unwrap_or(l)
                .trim()
        })
        .collect::<Vec<_>>()
        .join(" ")
}

#[test]
fn every_docs_citation_names_a_file_anchor_and_section_that_exist() {
    let docs = documents();
    let citation =
        Regex::new(r#"docs/([a-z_-]+)\.md(?:#([A-Za-z0-9_-]+))?(?:,? \(?"([^"]+)")?"#).unwrap();
    let mut broken = Vec::new();
    let mut checked = 0;
    for file in citing_files() {
        let text = joined(&std::fs::read_to_string(&file).unwrap());
        let name = file.strip_prefix(root()).unwrap().display().to_string();
        for c in citation.captures_iter(&text) {
            checked += 1;
            let Some(doc) = docs.get(&c[1]) else {
                broken.push(format!("{name}: docs/{}.md does not exist", &c[1]));
                continue;
            };
            if let Some(anchor) = c.get(2) {
                if !doc.anchors.iter().any(|a| a == anchor.as_str()) {
                    broken.push(format!(
                        "{name}: docs/{}.md has no #{}",
                        &c[1],
                        anchor.as_str()
                    ));
                }
            }
            if let Some(section) = c.get(3) {
                let words = section.as_str().trim();
                if !doc.sections.iter().any(|s| s.starts_with(words)) {
                    broken.push(format!(
                        "{name}: docs/{}.md has no section \"{words}\"",
                        &c[1]
                    ));
                }
            }
        }
    }
    assert!(
        checked > 100,
        "only {checked} citations found: is the pattern right?"
    );
    assert!(
        broken.is_empty(),
        "broken citations:\n{}",
        broken.join("\n")
    );
}

#[test]
fn every_below_and_above_in_a_document_names_one_of_its_sections() {
    let docs = documents();
    let within = Regex::new(r#"\b(?:below|above),? \(?"([^"]+)""#).unwrap();
    let mut broken = Vec::new();
    for (name, doc) in &docs {
        let path = root().join("docs").join(format!("{name}.md"));
        let text = joined(&std::fs::read_to_string(path).unwrap());
        for c in within.captures_iter(&text) {
            let words = c[1].trim();
            if !doc.sections.iter().any(|s| s.starts_with(words)) {
                broken.push(format!("docs/{name}.md: no section \"{words}\""));
            }
        }
    }
    assert!(
        broken.is_empty(),
        "broken citations:\n{}",
        broken.join("\n")
    );
}
