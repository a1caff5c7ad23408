//! The export dialog (`e`): what (the exports and figures this session
//! gives: [`crate::export::request::exports_of`] and
//! [`crate::export::plot::figures_of`] — for an optimisation its solutions,
//! kinematics, forces, postures, paths and figures, for a wake study its
//! wake, wake series, field planes and wake figure), format (those the
//! export is written in: CSV, JSON, VTK, VTP, VTU, VTS; SVG or PNG for a
//! figure) and path (default `exports/` in the session directory). The
//! bytes come from [`crate::export::render`] and
//! [`crate::export::plot::render`], the code paths of `wingbeat export` and
//! `wingbeat plot`, and are written with the output writer of `wingbeat
//! export` ([`session::output::write_path`]: a link is followed, a FIFO or
//! device written through, a regular file replaced atomically — the dialog
//! shows the path it will write, so writing it is the user's confirmation),
//! every file of the export as `wingbeat export` writes it (a collection's
//! pieces, its `.pvd`/`.vtm` index, the sidecar `FILE.meta.json`).
//! Kinematics and forces are the time histories the run stored in the
//! session (`histories-ID.json`); nothing here evaluates the model, and a
//! session without stored histories says so (`wingbeat export` replays
//! them).
//!
//! This file holds what the dialog offers and its state; drawing it is
//! `tui/screens/export/draw.rs`.

use std::path::{Path, PathBuf};

use crate::export::figure::Plot;
use crate::export::figure_png::DEFAULT_DPI;
use crate::export::history::HistoryTable;
use crate::export::plot::{FigureFormat, PlotRequest};
use crate::export::request::{default_name, exports_of};
use crate::export::{self, plot, Format, PictureOptions, What};
use crate::session::{self, names, Session};
use crate::study::results::StudyResults;
use crate::tui::keys::Action;
use crate::tui::overlay::{MessageKind, Reply};

mod draw;

/// What the dialog writes: an export, or a figure (as `wingbeat plot`).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Item {
    /// `wingbeat export --what WHAT`.
    Export(What),
    /// `wingbeat plot --what PLOT`.
    Figure(Plot),
}

impl Item {
    /// The name shown: the export's (`wake`), or `plot:` and the figure's
    /// (`plot:wake`, as `wingbeat plot --what wake`).
    pub fn label(self) -> String {
        match self {
            Item::Export(w) => w.name().to_string(),
            Item::Figure(p) => format!("plot:{}", p.name()),
        }
    }

    /// Whether its `--solution` is a wake case number.
    fn of_wake(self) -> bool {
        match self {
            Item::Export(w) => w.of_wake(),
            Item::Figure(p) => p == Plot::Wake,
        }
    }

    /// The formats it is written in, the default first.
    fn formats(self) -> Vec<FileFormat> {
        match self {
            Item::Export(w) => w.formats().iter().map(|&f| FileFormat::Export(f)).collect(),
            Item::Figure(_) => FigureFormat::ALL.map(FileFormat::Figure).to_vec(),
        }
    }
}

/// The format of an export or of a figure.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum FileFormat {
    /// An export's (`wingbeat export --format`).
    Export(Format),
    /// A figure's (`wingbeat plot --format`).
    Figure(FigureFormat),
}

impl FileFormat {
    /// The name shown: the format's name in capitals (`CSV`, `VTP`, `PNG`).
    pub fn label(self) -> String {
        match self {
            FileFormat::Export(f) => f.name(),
            FileFormat::Figure(f) => f.extension(),
        }
        .to_ascii_uppercase()
    }
}

/// Every export of a session's solutions, its wake, and every figure: what
/// the dialog offers when the session's results cannot be read (writing
/// then says why).
const ALL: [Item; 14] = [
    Item::Export(What::Solutions),
    Item::Export(What::Kinematics),
    Item::Export(What::Forces),
    Item::Export(What::Postures),
    Item::Export(What::Paths),
    Item::Export(What::Wake),
    Item::Export(What::WakeSeries),
    Item::Export(What::Field),
    Item::Figure(Plot::PowerCurve),
    Item::Figure(Plot::SpeedKinematics),
    Item::Figure(Plot::Envelopes),
    Item::Figure(Plot::Histories),
    Item::Figure(Plot::Wingbeat),
    Item::Figure(Plot::Wake),
];

/// What the dialog offers for a session with `results`: the exports it
/// gives, in the order of [`ALL`] (the study's tables are several files:
/// `wingbeat export --what tables`), then its figures.
pub fn items_of(results: &StudyResults) -> Vec<Item> {
    let exports = exports_of(results);
    let figures = plot::figures_of(results);
    ALL.into_iter()
        .filter(|item| match item {
            Item::Export(w) => exports.contains(w),
            Item::Figure(p) => figures.contains(p),
        })
        .collect()
}

/// Fields of the dialog.
pub const FIELDS: usize = 4;

/// State of the export dialog.
#[derive(Debug, Clone, PartialEq)]
pub struct ExportDialog {
    /// The session directory.
    pub session_dir: PathBuf,
    /// Session id (for the title).
    pub session_id: String,
    /// What the dialog offers ([`items_of`]).
    pub items: Vec<Item>,
    /// Index into `items`.
    pub what: usize,
    /// Index into the selected item's formats.
    pub format: usize,
    /// Solution id (a case number for wake exports; empty: the default).
    pub solution: String,
    /// Output path.
    pub path: String,
    /// The user typed the path (it no longer follows the other fields).
    pub path_edited: bool,
    /// Selected field: 0 what, 1 format, 2 solution, 3 path.
    pub field: usize,
    /// Why the last attempt failed.
    pub error: Option<String>,
}

impl ExportDialog {
    /// A dialog for the session at `dir`, with `solution` preselected for
    /// kinematics and forces.
    pub fn new(dir: &Path, id: &str, solution: Option<&str>) -> ExportDialog {
        let results = read_results(dir);
        let items = match &results {
            Some(r) if !items_of(r).is_empty() => items_of(r),
            _ => ALL.to_vec(),
        };
        let default = results
            .as_ref()
            .and_then(crate::study::replay::default_solution);
        let mut d = ExportDialog {
            session_dir: dir.to_path_buf(),
            session_id: id.to_string(),
            items,
            what: 0,
            format: 0,
            solution: solution.map(str::to_string).or(default).unwrap_or_default(),
            path: String::new(),
            path_edited: false,
            field: 0,
            error: None,
        };
        d.update_path();
        d
    }

    /// What is written.
    pub fn item(&self) -> Item {
        self.items[self.what]
    }

    /// Whether the item takes a solution id or a wake case (every one but
    /// the solutions table and the figures of a whole sweep).
    fn needs_solution(&self) -> bool {
        match self.item() {
            Item::Export(w) => w != What::Solutions,
            Item::Figure(p) => p.of_solution() || p == Plot::Wake,
        }
    }

    /// The file format.
    pub fn format(&self) -> FileFormat {
        self.item().formats()[self.format_index()]
    }

    /// The index of the format among the item's.
    fn format_index(&self) -> usize {
        self.format.min(self.item().formats().len() - 1)
    }

    /// The solution (or wake case) typed, `None` for the default.
    fn solution(&self) -> Option<&str> {
        match self.solution.trim() {
            id if self.needs_solution() && !id.is_empty() => Some(id),
            _ => None,
        }
    }

    /// The default file name, as `wingbeat export` and `wingbeat plot` name it.
    pub fn default_path(&self) -> PathBuf {
        let item = self.item();
        let default_id = if item.of_wake() { "0" } else { "" };
        let id = self.solution().unwrap_or(default_id);
        let file = match item {
            Item::Export(w) => {
                let format = w.formats()[self.format_index()];
                format!("{}.{}", default_name(w, id), format.file_extension(w))
            }
            Item::Figure(p) => {
                let format = FigureFormat::ALL[self.format_index()];
                let id = (p.of_solution() || p == Plot::Wake).then_some(id);
                format!("{}.{}", plot::default_name(p, id), format.extension())
            }
        };
        self.session_dir.join(names::EXPORTS_DIR).join(file)
    }

    fn update_path(&mut self) {
        if !self.path_edited {
            self.path = self.default_path().display().to_string();
        }
    }

    /// Changes the choice of the selected field (what or format).
    pub fn cycle(&mut self, delta: isize) {
        let wrap = |i: usize, n: usize| (i as isize + delta).rem_euclid(n as isize) as usize;
        match self.field {
            0 => {
                // Keep the format when the next item is written in it too.
                let format = self.format();
                self.what = wrap(self.what, self.items.len());
                let formats = self.item().formats();
                self.format = formats.iter().position(|&f| f == format).unwrap_or(0);
            }
            1 => self.format = wrap(self.format, self.item().formats().len()),
            _ => {}
        }
        self.error = None;
        self.update_path();
    }

    /// Types into the selected text field (solution or path); on the
    /// choice fields, space and letters cycle.
    pub fn type_char(&mut self, c: char) {
        match self.field {
            2 => {
                self.solution.push(c);
                self.update_path();
            }
            3 => {
                self.path.push(c);
                self.path_edited = true;
            }
            _ if c == ' ' => self.cycle(1),
            _ => {}
        }
        self.error = None;
    }

    /// Erases in the selected text field.
    pub fn backspace(&mut self) {
        match self.field {
            2 => {
                self.solution.pop();
                self.update_path();
            }
            3 => {
                self.path.pop();
                self.path_edited = true;
            }
            _ => {}
        }
    }

    /// Clears the selected text field (the path goes back to its default).
    pub fn clear(&mut self) {
        match self.field {
            2 => {
                self.solution.clear();
                self.update_path();
            }
            3 => {
                self.path_edited = false;
                self.update_path();
            }
            _ => {}
        }
    }

    /// Selects the previous or next field.
    pub fn step(&mut self, delta: isize) {
        self.field = (self.field as isize + delta).rem_euclid(FIELDS as isize) as usize;
    }

    /// Handles a key: `←→` choose, `↑↓` field, typing, `Enter` writes.
    pub fn on_key(&mut self, action: Option<Action>, typed: Option<char>) -> Reply {
        match (action, typed) {
            (Some(Action::Back), _) => return Reply::Close,
            (Some(Action::Up), _) => self.step(-1),
            (Some(Action::Down), _) => self.step(1),
            (Some(Action::ChoicePrev), _) => self.cycle(-1),
            (Some(Action::ChoiceNext), _) => self.cycle(1),
            (Some(Action::Backspace), _) => self.backspace(),
            (Some(Action::ClearField), _) => self.clear(),
            (Some(Action::Open), _) => match self.write() {
                Ok(path) => {
                    return Reply::Done(format!("wrote {}", path.display()), MessageKind::Ok)
                }
                Err(e) => self.error = Some(e),
            },
            (_, Some(c)) => self.type_char(c),
            _ => {}
        }
        Reply::Stay
    }

    /// Writes the file; returns its path.
    pub fn write(&self) -> Result<PathBuf, String> {
        let s = Session::open_path(&self.session_dir).map_err(|e| e.to_string())?;
        let results: StudyResults = s
            .read_result_opt(names::RESULTS)
            .map_err(|e| e.to_string())?
            .ok_or_else(|| {
                format!(
                    "session {} has no results yet: export once the job has finished",
                    s.id()
                )
            })?;
        let solution = self.solution();
        let histories = |id: &str| HistoryTable::load(&s, id);
        let source = export::Source {
            session: &s,
            results: &results,
            histories: &histories,
        };
        let rendered = match self.item() {
            Item::Export(what) => export::render(
                &source,
                &export::Request {
                    what,
                    format: what.formats()[self.format_index()],
                    solution,
                    pictures: PictureOptions::default(),
                },
            ),
            Item::Figure(plot) => plot::render(
                &source,
                &PlotRequest {
                    plot,
                    solution,
                    format: FigureFormat::ALL[self.format_index()],
                    dpi: DEFAULT_DPI,
                },
            ),
        }
        .map_err(|e| e.to_string())?;
        let path = PathBuf::from(self.path.trim());
        if path.as_os_str().is_empty() {
            return Err("the path is empty (Ctrl-U restores the default)".into());
        }
        let path = if path.is_relative() {
            self.session_dir.join(path)
        } else {
            path
        };
        for (file, bytes) in rendered.files(&path).map_err(|e| e.to_string())? {
            if let Some(dir) = file.parent() {
                std::fs::create_dir_all(dir)
                    .map_err(|e| format!("cannot create {}: {e}", dir.display()))?;
            }
            session::output::write_path(&file, &bytes, true).map_err(|e| e.to_string())?;
        }
        Ok(path)
    }
}

/// The session's results, if they can be read.
fn read_results(dir: &Path) -> Option<StudyResults> {
    Session::open_path(dir)
        .ok()?
        .read_result(names::RESULTS)
        .ok()
}
