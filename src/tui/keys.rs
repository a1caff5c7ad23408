//! The key table: every key the workbench understands, where it works and
//! what it does. The status bar, the `?` help overlay and the dispatcher all
//! read this one table, so what the screen says is what the keys do.

use crossterm::event::{KeyCode, KeyEvent, KeyModifiers};

/// Where a binding applies. The app builds a stack of active contexts (most
/// specific first); the first matching binding in table order wins.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Context {
    /// Everywhere outside text entry and dialogs.
    Global,
    /// Any list or table (move, filter).
    List,
    /// The Presets tab.
    Presets,
    /// The Jobs tab.
    Jobs,
    /// The Sessions tab.
    Sessions,
    /// A session's results view (any sub-view).
    Results,
    /// The solutions table of a results view.
    Solutions,
    /// The time histories of a results view.
    Histories,
    /// The sweep charts of a results view.
    Sweep,
    /// The wake view of a results view.
    Wake,
    /// The wingbeat pictures of a results view.
    Wingbeat,
    /// The tables view of a results view.
    Tables,
    /// Typing a list filter.
    Filter,
    /// The launch form.
    Launch,
    /// The export dialog.
    Export,
    /// Renaming a session.
    Rename,
    /// A yes/no confirmation.
    Confirm,
    /// The help overlay.
    Help,
}

impl Context {
    /// Heading of this context in the help overlay.
    pub fn title(self) -> &'static str {
        match self {
            Context::Global => "Everywhere",
            Context::List => "Lists and tables",
            Context::Presets => "Presets",
            Context::Jobs => "Jobs",
            Context::Sessions => "Sessions",
            Context::Results => "Results view",
            Context::Solutions => "Results: solutions",
            Context::Histories => "Results: time histories",
            Context::Sweep => "Results: sweep charts",
            Context::Wake => "Results: wake",
            Context::Wingbeat => "Results: wingbeat pictures",
            Context::Tables => "Results: tables",
            Context::Filter => "Filtering a list",
            Context::Launch => "Launch form",
            Context::Export => "Export dialog",
            Context::Rename => "Rename",
            Context::Confirm => "Confirmation",
            Context::Help => "Help",
        }
    }
}

/// What a key does.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Action {
    /// Leave the workbench (jobs keep running).
    Quit,
    /// Open or close the help overlay.
    Help,
    /// Next tab.
    NextTab,
    /// Previous tab.
    PrevTab,
    /// Selection up.
    Up,
    /// Selection down.
    Down,
    /// One page up.
    PageUp,
    /// One page down.
    PageDown,
    /// First row.
    Top,
    /// Last row.
    Bottom,
    /// Open the selection / confirm.
    Open,
    /// Go back / close.
    Back,
    /// Start filtering the current list.
    Filter,
    /// Open the launch form for the selected preset.
    Run,
    /// Resume the selected interrupted or cancelled job.
    Resume,
    /// Cancel the selected running job.
    Cancel,
    /// Open the export dialog.
    Export,
    /// Rename the selected session.
    Rename,
    /// Delete the selected session.
    Delete,
    /// Sort by the next column.
    SortNext,
    /// Reverse the sort order.
    SortReverse,
    /// Show or hide rejected end points.
    ToggleRejected,
    /// Next results sub-view.
    NextView,
    /// Previous results sub-view.
    PrevView,
    /// Results sub-view by number (0-based).
    View(usize),
    /// Sparklines ↔ full line chart.
    ToggleChart,
    /// Cycle the envelope band (1, 3, 5 %).
    CycleBand,
    /// Cycle the view of a 3-D picture (side, top, front).
    CycleProjection,
    /// Next field plane of the wake.
    NextPlane,
    /// Next table of the tables view.
    NextTable,
    /// Previous sweep point.
    PrevPoint,
    /// Next sweep point.
    NextPoint,
    /// Play or pause the wingbeat animation.
    TogglePlay,
    /// Next phase of the wingbeat pictures.
    PhaseNext,
    /// Previous phase of the wingbeat pictures.
    PhasePrev,
    /// Body axes ↔ still-air axes (the bird advancing at V).
    ToggleAxes,
    /// Mark the shown solution for side-by-side comparison (again: unmark).
    MarkCompare,
    /// Close the current results tab.
    CloseTab,
    /// Answer yes.
    Yes,
    /// Answer no.
    No,
    /// Previous choice of a field (export dialog).
    ChoicePrev,
    /// Next choice of a field (export dialog).
    ChoiceNext,
    /// Clear the text of the current field.
    ClearField,
    /// Delete the character before the cursor.
    Backspace,
}

/// A key, as the table spells it.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Key {
    /// A printable character (without Ctrl/Alt).
    Ch(char),
    /// Ctrl + a letter.
    Ctrl(char),
    /// Arrow up.
    Up,
    /// Arrow down.
    Down,
    /// Arrow left.
    Left,
    /// Arrow right.
    Right,
    /// Enter.
    Enter,
    /// Escape.
    Esc,
    /// Tab.
    Tab,
    /// Shift-Tab.
    BackTab,
    /// Backspace.
    Backspace,
    /// Page up.
    PageUp,
    /// Page down.
    PageDown,
    /// Home.
    Home,
    /// End.
    End,
    /// Function key F1.
    F1,
}

impl Key {
    /// True if the terminal event is this key.
    pub fn matches(self, ev: &KeyEvent) -> bool {
        let ctrl = ev.modifiers.contains(KeyModifiers::CONTROL);
        let alt = ev.modifiers.contains(KeyModifiers::ALT);
        match (self, ev.code) {
            (Key::Ch(c), KeyCode::Char(k)) => !ctrl && !alt && k == c,
            (Key::Ctrl(c), KeyCode::Char(k)) => ctrl && k.eq_ignore_ascii_case(&c),
            (Key::Up, KeyCode::Up)
            | (Key::Down, KeyCode::Down)
            | (Key::Left, KeyCode::Left)
            | (Key::Right, KeyCode::Right)
            | (Key::Enter, KeyCode::Enter)
            | (Key::Esc, KeyCode::Esc)
            | (Key::BackTab, KeyCode::BackTab)
            | (Key::Backspace, KeyCode::Backspace)
            | (Key::PageUp, KeyCode::PageUp)
            | (Key::PageDown, KeyCode::PageDown)
            | (Key::Home, KeyCode::Home)
            | (Key::End, KeyCode::End)
            | (Key::F1, KeyCode::F(1)) => true,
            (Key::Tab, KeyCode::Tab) => !ev.modifiers.contains(KeyModifiers::SHIFT),
            _ => false,
        }
    }
}

/// One row of the key table.
#[derive(Debug, Clone, Copy)]
pub struct Binding {
    /// The keys that trigger it.
    pub keys: &'static [Key],
    /// How the keys are written on screen.
    pub label: &'static str,
    /// Short word for the status bar.
    pub short: &'static str,
    /// One line for the help overlay.
    pub help: &'static str,
    /// What it does.
    pub action: Action,
    /// Where it applies.
    pub contexts: &'static [Context],
    /// Shown in the status bar (every binding is in the help overlay).
    pub in_bar: bool,
}

macro_rules! b {
    ($keys:expr, $label:expr, $short:expr, $help:expr, $action:expr, $ctx:expr, $bar:expr) => {
        Binding {
            keys: $keys,
            label: $label,
            short: $short,
            help: $help,
            action: $action,
            contexts: $ctx,
            in_bar: $bar,
        }
    };
}

use Context as C;

/// The key table, in priority order.
#[rustfmt::skip]
pub static KEYS: &[Binding] = &[
    // Dialogs and text entry come first: they take the keys they name.
    b!(&[Key::Ctrl('c')], "^C", "quit", "quit from anywhere, even a form (jobs keep running)", Action::Quit, &[C::Filter, C::Launch, C::Export, C::Rename, C::Confirm, C::Help], false),
    // Only an explicit `y`: a stray Enter must not delete a session.
    b!(&[Key::Ch('y')], "y", "yes", "confirm", Action::Yes, &[C::Confirm], true),
    b!(&[Key::Ch('n'), Key::Esc], "n/Esc", "no", "keep things as they are", Action::No, &[C::Confirm], true),
    b!(&[Key::Enter], "Enter", "keep", "keep the filter, first match selected", Action::Open, &[C::Filter], true),
    b!(&[Key::Esc], "Esc", "clear", "clear the filter", Action::Back, &[C::Filter], true),
    b!(&[Key::Up, Key::Down], "↑↓", "move", "move through the matches", Action::Up, &[C::Filter], true),
    b!(&[Key::Backspace], "Bksp", "erase", "erase a character", Action::Backspace, &[C::Filter, C::Launch, C::Export, C::Rename], false),
    b!(&[Key::Ctrl('u')], "^U", "clear", "clear the field", Action::ClearField, &[C::Launch, C::Export, C::Rename], true),
    b!(&[Key::Up, Key::BackTab], "↑↓", "field", "previous field (also Shift-Tab)", Action::Up, &[C::Launch, C::Export], true),
    b!(&[Key::Down, Key::Tab], "↓/Tab", "next field", "next field", Action::Down, &[C::Launch, C::Export], false),
    b!(&[Key::Left], "←→", "choose", "previous / next choice (what, format)", Action::ChoicePrev, &[C::Export], true),
    b!(&[Key::Right], "→", "next choice", "next choice (what, format)", Action::ChoiceNext, &[C::Export], false),
    b!(&[Key::Enter], "Enter", "launch", "launch the job (only when every field is valid)", Action::Open, &[C::Launch], true),
    b!(&[Key::Enter], "Enter", "write", "write the export file", Action::Open, &[C::Export], true),
    b!(&[Key::Enter], "Enter", "rename", "save the new name", Action::Open, &[C::Rename], true),
    b!(&[Key::Esc], "Esc", "cancel", "close without doing anything", Action::Back, &[C::Launch, C::Export, C::Rename], true),
    b!(&[Key::F1], "F1", "help", "help (in forms)", Action::Help, &[C::Launch, C::Export, C::Rename], true),
    b!(&[Key::Ch('?'), Key::Esc, Key::Ch('q'), Key::F1], "?/Esc", "close", "close the help", Action::Help, &[C::Help], true),
    b!(&[Key::Up, Key::Ch('k')], "↑↓/jk", "move", "move the selection", Action::Up, &[C::Help], false),
    b!(&[Key::Down, Key::Ch('j')], "j", "down", "scroll down", Action::Down, &[C::Help], false),
    // Lists.
    b!(&[Key::Up, Key::Ch('k')], "↑↓/jk", "move", "move the selection up / down (signal, chart, wake case, solution, table row)", Action::Up, &[C::List, C::Histories, C::Sweep, C::Wake, C::Wingbeat, C::Tables], true),
    b!(&[Key::Down, Key::Ch('j')], "j/↓", "down", "move the selection down", Action::Down, &[C::List, C::Histories, C::Sweep, C::Wake, C::Wingbeat, C::Tables], false),
    b!(&[Key::PageUp], "PgUp", "page up", "one page up", Action::PageUp, &[C::List, C::Tables], false),
    b!(&[Key::PageDown], "PgDn", "page down", "one page down", Action::PageDown, &[C::List, C::Tables], false),
    b!(&[Key::Home, Key::Ch('g')], "g/Home", "top", "first row", Action::Top, &[C::List], false),
    b!(&[Key::End, Key::Ch('G')], "G/End", "bottom", "last row", Action::Bottom, &[C::List], false),
    b!(&[Key::Ch('/')], "/", "filter", "filter the list (type to narrow it)", Action::Filter, &[C::List], true),
    // Tabs.
    b!(&[Key::Ch('r'), Key::Enter], "r/Enter", "run…", "open the launch form for the preset", Action::Run, &[C::Presets], true),
    b!(&[Key::Enter], "Enter", "open", "open the job's results", Action::Open, &[C::Jobs], true),
    b!(&[Key::Enter], "Enter", "open", "open the session's results", Action::Open, &[C::Sessions], true),
    b!(&[Key::Ch('n')], "n", "rename", "rename the session", Action::Rename, &[C::Sessions], true),
    b!(&[Key::Ch('d')], "d", "delete", "delete the session (asks first)", Action::Delete, &[C::Sessions], true),
    b!(&[Key::Ch('x')], "x", "cancel", "cancel the selected job (asks first)", Action::Cancel, &[C::Jobs, C::Sessions], true),
    b!(&[Key::Ch('r')], "r", "resume", "resume an interrupted, cancelled or failed job", Action::Resume, &[C::Jobs, C::Sessions], true),
    b!(&[Key::Ch('s')], "s", "sort", "sort by the next column", Action::SortNext, &[C::Sessions, C::Solutions], true),
    b!(&[Key::Ch('S')], "S", "reverse", "reverse the sort order", Action::SortReverse, &[C::Sessions, C::Solutions], false),
    // Results.
    b!(&[Key::Right, Key::Ch('l')], "←→/hl", "view", "next / previous results view", Action::NextView, &[C::Results], true),
    b!(&[Key::Left, Key::Ch('h')], "h/←", "prev view", "previous results view", Action::PrevView, &[C::Results], false),
    b!(&[Key::Ch('1')], "1", "solutions", "solutions", Action::View(0), &[C::Results], false),
    b!(&[Key::Ch('2')], "2", "families", "families", Action::View(1), &[C::Results], false),
    b!(&[Key::Ch('3')], "3", "envelopes", "envelopes", Action::View(2), &[C::Results], false),
    b!(&[Key::Ch('4')], "4", "histories", "time histories of the selected solution", Action::View(3), &[C::Results], false),
    b!(&[Key::Ch('5')], "5", "sweep", "sweep charts", Action::View(4), &[C::Results], false),
    b!(&[Key::Ch('6')], "6", "wake", "wake markers and vorticity heat map", Action::View(5), &[C::Results], false),
    b!(&[Key::Ch('7')], "7", "wingbeat", "wingbeat pictures of the selected solution", Action::View(6), &[C::Results], false),
    b!(&[Key::Ch(' ')], "Space", "play", "play / pause the wingbeat animation", Action::TogglePlay, &[C::Wingbeat], true),
    b!(&[Key::Ch('.')], ", .", "phase", "previous / next phase (1/32 beat; pauses)", Action::PhaseNext, &[C::Wingbeat], true),
    b!(&[Key::Ch(',')], ",", "prev phase", "previous phase", Action::PhasePrev, &[C::Wingbeat], false),
    b!(&[Key::Ch('v')], "v", "views", "side + top + front / side / top / front", Action::CycleProjection, &[C::Wingbeat], true),
    b!(&[Key::Ch('f')], "f", "axes", "body axes ↔ still-air axes (the bird advancing at V)", Action::ToggleAxes, &[C::Wingbeat], true),
    b!(&[Key::Ch('m')], "m", "compare", "mark the shown solution; select another to compare side by side", Action::MarkCompare, &[C::Wingbeat], true),
    b!(&[Key::Ch('8')], "8", "tables", "the study's tables and checked statements", Action::View(7), &[C::Results], false),
    b!(&[Key::Enter], "Enter", "histories", "time histories of the selected solution", Action::Open, &[C::Solutions], true),
    b!(&[Key::Ch('a')], "a", "rejected", "show / hide rejected end points", Action::ToggleRejected, &[C::Solutions], false),
    b!(&[Key::Ch('c')], "c", "chart", "sparklines ↔ full line chart of the selected signal", Action::ToggleChart, &[C::Histories], true),
    b!(&[Key::Ch('b')], "b", "band", "envelope band 1 / 3 / 5 %", Action::CycleBand, &[C::Sweep], true),
    b!(&[Key::Ch('v')], "v", "view", "markers from the side / top / front", Action::CycleProjection, &[C::Wake], true),
    b!(&[Key::Ch('f')], "f", "plane", "next field plane of the heat map", Action::NextPlane, &[C::Wake], true),
    b!(&[Key::Ch('t')], "t", "table", "next table", Action::NextTable, &[C::Tables], true),
    b!(&[Key::Ch('['), Key::Ch('p')], "[ ]", "point", "previous / next sweep point", Action::PrevPoint, &[C::Results], true),
    b!(&[Key::Ch(']'), Key::Ch('N')], "]", "next point", "next sweep point", Action::NextPoint, &[C::Results], false),
    b!(&[Key::Ch('w')], "w", "close tab", "close this results tab", Action::CloseTab, &[C::Results], false),
    b!(&[Key::Ch('e')], "e", "export", "export solutions, histories, tables, wake, field, wingbeat", Action::Export, &[C::Results, C::Sessions, C::Jobs], true),
    // Everywhere.
    b!(&[Key::Tab], "Tab", "tab", "next tab (Shift-Tab: previous)", Action::NextTab, &[C::Global], true),
    b!(&[Key::BackTab], "S-Tab", "prev tab", "previous tab", Action::PrevTab, &[C::Global], false),
    b!(&[Key::Esc], "Esc", "back", "back / close", Action::Back, &[C::Global], false),
    b!(&[Key::Ch('?'), Key::F1], "?", "help", "all keys", Action::Help, &[C::Global], true),
    b!(&[Key::Ch('q'), Key::Ctrl('c')], "q", "quit", "quit (jobs keep running)", Action::Quit, &[C::Global], true),
];

/// The action of `ev` under the active contexts (most specific first).
pub fn lookup(active: &[Context], ev: &KeyEvent) -> Option<Action> {
    // Up/Down share one help row; the key decides the direction.
    let direction = |a: Action| match (a, ev.code) {
        (Action::Up, KeyCode::Down) => Action::Down,
        _ => a,
    };
    for ctx in active {
        for binding in KEYS {
            if binding.contexts.contains(ctx) && binding.keys.iter().any(|k| k.matches(ev)) {
                return Some(direction(binding.action));
            }
        }
    }
    None
}

/// The bindings shown in the status bar for the active contexts, most
/// specific first, each action once.
pub fn bar(active: &[Context]) -> Vec<&'static Binding> {
    let mut out: Vec<&'static Binding> = Vec::new();
    for ctx in active {
        for binding in KEYS {
            if binding.in_bar
                && binding.contexts.contains(ctx)
                && !out
                    .iter()
                    .any(|b| b.action == binding.action || b.label == binding.label)
            {
                out.push(binding);
            }
        }
    }
    out
}

/// The help overlay: one section per context, the active ones first.
pub fn help_sections(active: &[Context]) -> Vec<(Context, Vec<&'static Binding>)> {
    let all = [
        C::Global,
        C::List,
        C::Presets,
        C::Launch,
        C::Jobs,
        C::Sessions,
        C::Results,
        C::Solutions,
        C::Histories,
        C::Sweep,
        C::Wake,
        C::Wingbeat,
        C::Tables,
        C::Export,
        C::Rename,
        C::Filter,
        C::Confirm,
    ];
    let mut order: Vec<Context> = active.iter().copied().filter(|c| *c != C::Help).collect();
    for c in all {
        if !order.contains(&c) {
            order.push(c);
        }
    }
    order
        .into_iter()
        .map(|ctx| {
            let rows = KEYS.iter().filter(|b| b.contexts.contains(&ctx)).collect();
            (ctx, rows)
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Regression: the wake, wingbeat and tables contexts were missing from
    /// the help overlay's list, so their keys were not explained.
    #[test]
    fn help_explains_every_context_that_has_keys() {
        let shown: Vec<Context> = help_sections(&[]).into_iter().map(|(c, _)| c).collect();
        for b in KEYS {
            for c in b.contexts {
                if *c != Context::Help {
                    assert!(shown.contains(c), "{c:?} ({}) is not in the help", b.label);
                }
            }
        }
    }

    fn key(code: KeyCode) -> KeyEvent {
        KeyEvent::new(code, KeyModifiers::NONE)
    }

    #[test]
    fn specific_context_wins_over_global() {
        let ctx = [C::Sessions, C::List, C::Global];
        assert_eq!(lookup(&ctx, &key(KeyCode::Enter)), Some(Action::Open));
        assert_eq!(lookup(&ctx, &key(KeyCode::Char('q'))), Some(Action::Quit));
        assert_eq!(lookup(&ctx, &key(KeyCode::Char('j'))), Some(Action::Down));
        assert_eq!(lookup(&ctx, &key(KeyCode::Down)), Some(Action::Down));
        assert_eq!(
            lookup(&[C::Presets, C::List, C::Global], &key(KeyCode::Enter)),
            Some(Action::Run)
        );
    }

    #[test]
    fn text_entry_does_not_quit() {
        assert_eq!(lookup(&[C::Launch], &key(KeyCode::Char('q'))), None);
        assert_eq!(lookup(&[C::Filter], &key(KeyCode::Char('j'))), None);
    }

    #[test]
    fn every_context_has_a_help_section_and_bar() {
        for (ctx, rows) in help_sections(&[C::Global]) {
            assert!(!rows.is_empty(), "{ctx:?}");
        }
        assert!(bar(&[C::Global]).iter().any(|b| b.action == Action::Quit));
    }
}
