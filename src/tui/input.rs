//! The workbench's own terminal input reader: bytes from the terminal,
//! decoded into keys, with a deadline on an unfinished bracketed paste.
//!
//! **Why not crossterm's reader.** crossterm 0.29 is built with its
//! `bracketed-paste` feature (ratatui's crossterm backend switches it on,
//! with no way to switch it off), and its reader then keeps every byte that
//! follows a paste start `ESC [ 2 0 0 ~` until a paste end `ESC [ 2 0 1 ~`
//! arrives. A stray start — typed, echoed from a log, sent by a confused
//! terminal — froze every key, `q` included (issue 18, item 9). crossterm's
//! parser is private, so no setting or wrapper fixes that.
//!
//! **What is a crate's and what is ours.** Keys are decoded by termina's
//! streaming [`termina::Parser`] (helix-editor's port of crossterm's Unix
//! parser, so every key decodes as before: arrows, Enter, Escape, Tab and
//! Shift-Tab, function keys, Ctrl and Alt, UTF-8). What [`Decoder`] adds is
//! only what no parser crate does: it frames the paste markers itself with a
//! deadline ([`PASTE_TIMEOUT`]), so the parser never sees a paste start, and
//! it tells the parser "no more bytes are coming" once the input has been
//! quiet for [`ESCAPE_WAIT`], which turns a lone `ESC` into the Escape key.
//! The decoder is pure (bytes and instants in, [`Input`]s out) and tested
//! without a terminal; [`read_terminal`] is the small loop around `poll(2)`
//! and `read(2)` that feeds it.
//!
//! **What happens to an unfinished paste.** After [`PASTE_TIMEOUT`] without
//! the end, the start marker is dropped, the bytes after it are decoded as
//! ordinary keys and [`Input::UnfinishedPaste`] is reported first (the
//! workbench says so in the status bar). The workbench never asks the
//! terminal to bracket pastes, so the marker is not a paste: it is six bytes
//! nobody meant as keys (delivering them would press Escape, `[`, `2`, `0`,
//! `0`, `~` — closing a dialog, switching a tab). The keys that follow are
//! what the user pressed and expects to act — the `q` that did nothing
//! before must quit. A complete paste (start, text, end) is ignored, as it
//! was with crossterm: the workbench has no use for pasted text, and pasted
//! text must never act as keys.
//!
//! Resizes are not input: they arrive as `SIGWINCH` (`tui::signals`).

use std::collections::VecDeque;
use std::io;
use std::os::fd::RawFd;
use std::time::{Duration, Instant};

use crossterm::event::{KeyCode, KeyEvent, KeyEventKind, KeyEventState, KeyModifiers};
use termina::event::{KeyCode as TKeyCode, KeyEventKind as TKind, Modifiers};

/// How long a paste start waits for its end before it is dropped.
pub const PASTE_TIMEOUT: Duration = Duration::from_secs(1);
/// How long the input must be quiet before an incomplete escape sequence
/// (a lone `ESC`) is taken as complete.
pub const ESCAPE_WAIT: Duration = Duration::from_millis(50);

const PASTE_START: &[u8] = b"\x1b[200~";
const PASTE_END: &[u8] = b"\x1b[201~";

/// What the decoder reports.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum Input {
    /// A key, as crossterm describes it (the type the workbench's key table reads).
    Key(KeyEvent),
    /// A paste start came without its end within [`PASTE_TIMEOUT`]; it was
    /// dropped and the bytes after it are decoded as keys (they follow).
    UnfinishedPaste,
}

/// Terminal bytes in, [`Input`]s out; see the module doc.
#[derive(Debug, Default)]
pub struct Decoder {
    parser: termina::Parser,
    /// Bytes not yet given to the parser: a paste's content, or a tail that
    /// may be the beginning of a paste start.
    held: Vec<u8>,
    /// When the unfinished paste whose content is `held` started.
    paste_since: Option<Instant>,
    /// When to tell the parser that no more bytes are coming.
    flush_at: Option<Instant>,
    out: VecDeque<Input>,
}

impl Decoder {
    /// Bytes read from the terminal at `now`.
    pub fn feed(&mut self, bytes: &[u8], now: Instant) {
        self.held.extend_from_slice(bytes);
        self.frame(now);
        self.flush_at = Some(now + ESCAPE_WAIT);
    }

    /// When the decoder must be woken ([`Self::expire`]) if no byte arrives.
    pub fn deadline(&self) -> Option<Instant> {
        let paste_end = self.paste_since.map(|t| t + PASTE_TIMEOUT);
        match (paste_end, self.flush_at) {
            (Some(a), Some(b)) => Some(a.min(b)),
            (a, b) => a.or(b),
        }
    }

    /// No byte arrived until `now`: an unfinished paste past its timeout is
    /// dropped, and what waited for more bytes is decoded as it is.
    pub fn expire(&mut self, now: Instant) {
        if self
            .paste_since
            .is_some_and(|since| now >= since + PASTE_TIMEOUT)
        {
            self.paste_since = None;
            self.out.push_back(Input::UnfinishedPaste);
            self.frame(now);
            // The bytes held behind the marker have waited long enough.
            self.flush_at = Some(now);
        }
        if self.flush_at.is_some_and(|at| now >= at) {
            self.flush_at = None;
            let quiet = if self.paste_since.is_some() {
                0
            } else {
                self.held.len()
            };
            self.parse(quiet, false);
        }
    }

    /// The next decoded input, oldest first.
    pub fn pop(&mut self) -> Option<Input> {
        self.out.pop_front()
    }

    /// Finds the paste markers in `held`: bytes before a start go to the
    /// parser, a paste's content stays held until its end (then it is
    /// dropped), and a tail that may begin a start waits for more bytes.
    fn frame(&mut self, now: Instant) {
        loop {
            if self.paste_since.is_some() {
                let Some(end) = find(&self.held, PASTE_END) else {
                    return;
                };
                self.held.drain(..end + PASTE_END.len());
                self.paste_since = None;
            } else if let Some(start) = find(&self.held, PASTE_START) {
                self.parse(start, true);
                self.held.drain(..PASTE_START.len());
                self.paste_since = Some(now);
            } else {
                let keep = (1..PASTE_START.len())
                    .rev()
                    .find(|&n| self.held.ends_with(&PASTE_START[..n]))
                    .unwrap_or(0);
                self.parse(self.held.len() - keep, true);
                return;
            }
        }
    }

    /// Gives the first `n` held bytes to the parser and collects its keys.
    fn parse(&mut self, n: usize, maybe_more: bool) {
        let bytes: Vec<u8> = self.held.drain(..n).collect();
        self.parser.parse(&bytes, maybe_more);
        while let Some(event) = self.parser.pop() {
            if let termina::Event::Key(k) = event {
                if let Some(k) = crossterm_key(k) {
                    self.out.push_back(Input::Key(k));
                }
            }
        }
    }
}

fn find(haystack: &[u8], needle: &[u8]) -> Option<usize> {
    haystack.windows(needle.len()).position(|w| w == needle)
}

/// termina's key as crossterm's; keys the workbench cannot name (media and
/// lone modifier keys) are none.
fn crossterm_key(k: termina::event::KeyEvent) -> Option<KeyEvent> {
    let code = match k.code {
        TKeyCode::Char(c) => KeyCode::Char(c),
        TKeyCode::Enter => KeyCode::Enter,
        TKeyCode::Backspace => KeyCode::Backspace,
        TKeyCode::Tab => KeyCode::Tab,
        TKeyCode::BackTab => KeyCode::BackTab,
        TKeyCode::Escape => KeyCode::Esc,
        TKeyCode::Left => KeyCode::Left,
        TKeyCode::Right => KeyCode::Right,
        TKeyCode::Up => KeyCode::Up,
        TKeyCode::Down => KeyCode::Down,
        TKeyCode::Home => KeyCode::Home,
        TKeyCode::End => KeyCode::End,
        TKeyCode::PageUp => KeyCode::PageUp,
        TKeyCode::PageDown => KeyCode::PageDown,
        TKeyCode::Insert => KeyCode::Insert,
        TKeyCode::Delete => KeyCode::Delete,
        TKeyCode::KeypadBegin => KeyCode::KeypadBegin,
        TKeyCode::CapsLock => KeyCode::CapsLock,
        TKeyCode::ScrollLock => KeyCode::ScrollLock,
        TKeyCode::NumLock => KeyCode::NumLock,
        TKeyCode::PrintScreen => KeyCode::PrintScreen,
        TKeyCode::Pause => KeyCode::Pause,
        TKeyCode::Menu => KeyCode::Menu,
        TKeyCode::Null => KeyCode::Null,
        TKeyCode::Function(n) => KeyCode::F(n),
        TKeyCode::Modifier(_) | TKeyCode::Media(_) => return None,
    };
    let mut modifiers = KeyModifiers::NONE;
    for (from, to) in [
        (Modifiers::SHIFT, KeyModifiers::SHIFT),
        (Modifiers::CONTROL, KeyModifiers::CONTROL),
        (Modifiers::ALT, KeyModifiers::ALT),
        (Modifiers::SUPER, KeyModifiers::SUPER),
        (Modifiers::HYPER, KeyModifiers::HYPER),
        (Modifiers::META, KeyModifiers::META),
    ] {
        if k.modifiers.contains(from) {
            modifiers |= to;
        }
    }
    let kind = match k.kind {
        TKind::Press => KeyEventKind::Press,
        TKind::Repeat => KeyEventKind::Repeat,
        TKind::Release => KeyEventKind::Release,
    };
    Some(KeyEvent {
        code,
        modifiers,
        kind,
        state: KeyEventState::NONE,
    })
}

/// Reads the terminal `fd` (in raw mode) until it closes or `deliver`
/// returns false, feeding a [`Decoder`] and waking it at its deadlines.
/// Returns the error that ended the input, or `Ok` when `deliver` stopped it.
pub fn read_terminal(fd: RawFd, mut deliver: impl FnMut(Input) -> bool) -> io::Result<()> {
    let mut decoder = Decoder::default();
    let mut buf = [0u8; 1024];
    loop {
        match wait_readable(fd, decoder.deadline())? {
            true => {
                // SAFETY: reading into a stack buffer of the given length.
                let n = unsafe { libc::read(fd, buf.as_mut_ptr().cast(), buf.len()) };
                match n {
                    0 => return Err(io::ErrorKind::UnexpectedEof.into()),
                    n if n > 0 => decoder.feed(&buf[..n as usize], Instant::now()),
                    _ => match io::Error::last_os_error() {
                        e if e.kind() == io::ErrorKind::Interrupted => {}
                        e => return Err(e),
                    },
                }
            }
            false => decoder.expire(Instant::now()),
        }
        while let Some(input) = decoder.pop() {
            if !deliver(input) {
                return Ok(());
            }
        }
    }
}

/// Waits until `fd` has bytes (true) or `deadline` passed (false); a
/// signal interrupting the wait counts as neither, so the caller looks at
/// the clock again.
fn wait_readable(fd: RawFd, deadline: Option<Instant>) -> io::Result<bool> {
    loop {
        let timeout_ms = match deadline {
            None => -1,
            Some(d) => {
                let left = d.saturating_duration_since(Instant::now());
                // Round up, so the deadline has passed when poll returns.
                left.as_micros().div_ceil(1000).min(i32::MAX as u128) as i32
            }
        };
        let mut pfd = libc::pollfd {
            fd,
            events: libc::POLLIN,
            revents: 0,
        };
        // SAFETY: one pollfd on the stack, count 1.
        let n = unsafe { libc::poll(&mut pfd, 1, timeout_ms) };
        match n {
            0 => return Ok(false),
            n if n > 0 => return Ok(true),
            _ => {
                let e = io::Error::last_os_error();
                if e.kind() != io::ErrorKind::Interrupted {
                    return Err(e);
                }
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn key(code: KeyCode, modifiers: KeyModifiers) -> Input {
        Input::Key(KeyEvent::new(code, modifiers))
    }

    fn plain(code: KeyCode) -> Input {
        key(code, KeyModifiers::NONE)
    }

    fn drain(d: &mut Decoder) -> Vec<Input> {
        std::iter::from_fn(|| d.pop()).collect()
    }

    /// Feeds `bytes` at `t0`, then lets the input be quiet.
    fn decode(bytes: &[u8]) -> Vec<Input> {
        let mut d = Decoder::default();
        let t0 = Instant::now();
        d.feed(bytes, t0);
        d.expire(t0 + ESCAPE_WAIT);
        drain(&mut d)
    }

    #[test]
    fn a_lone_paste_start_froze_every_key() {
        let mut d = Decoder::default();
        let t0 = Instant::now();
        d.feed(b"\x1b[200~", t0);
        d.feed(b"q", t0 + Duration::from_millis(200));
        assert_eq!(
            d.deadline(),
            Some(t0 + Duration::from_millis(200) + ESCAPE_WAIT)
        );
        // Quiet, but the paste has time left: nothing yet, and the next
        // wake-up is the paste's deadline (measured from its start).
        d.expire(t0 + Duration::from_millis(900));
        assert_eq!(drain(&mut d), []);
        assert_eq!(d.deadline(), Some(t0 + PASTE_TIMEOUT));
        d.expire(t0 + PASTE_TIMEOUT);
        assert_eq!(
            drain(&mut d),
            [Input::UnfinishedPaste, plain(KeyCode::Char('q'))]
        );
        assert_eq!(d.deadline(), None, "nothing left to wait for");
        // The reader is back to normal.
        d.feed(b"j", t0 + Duration::from_secs(2));
        assert_eq!(drain(&mut d), [plain(KeyCode::Char('j'))]);
    }

    #[test]
    fn an_unfinished_paste_keeps_a_lone_escape_and_sequences_after_it() {
        let mut d = Decoder::default();
        let t0 = Instant::now();
        d.feed(b"\x1b[200~\x1b[A\x1b", t0);
        d.expire(t0 + PASTE_TIMEOUT);
        assert_eq!(
            drain(&mut d),
            [
                Input::UnfinishedPaste,
                plain(KeyCode::Up),
                plain(KeyCode::Esc)
            ]
        );
    }

    #[test]
    fn a_finished_paste_is_ignored_and_the_keys_around_it_are_not() {
        let mut d = Decoder::default();
        let t0 = Instant::now();
        // Split anywhere, even inside the markers.
        for part in [&b"a\x1b[2"[..], b"00~dy", b"q\x1b[20", b"1~b"] {
            d.feed(part, t0);
        }
        d.expire(t0 + PASTE_TIMEOUT);
        assert_eq!(
            drain(&mut d),
            [plain(KeyCode::Char('a')), plain(KeyCode::Char('b'))]
        );
    }

    #[test]
    fn a_lone_escape_is_escape_once_the_input_is_quiet() {
        let mut d = Decoder::default();
        let t0 = Instant::now();
        d.feed(b"\x1b", t0);
        assert_eq!(drain(&mut d), []);
        assert_eq!(d.deadline(), Some(t0 + ESCAPE_WAIT));
        d.expire(t0 + ESCAPE_WAIT);
        assert_eq!(drain(&mut d), [plain(KeyCode::Esc)]);
    }

    #[test]
    fn a_sequence_split_across_reads_is_one_key() {
        let mut d = Decoder::default();
        let t0 = Instant::now();
        d.feed(b"\x1b[", t0);
        d.feed(b"B", t0 + Duration::from_millis(10));
        assert_eq!(drain(&mut d), [plain(KeyCode::Down)]);
    }

    #[test]
    fn keys_sharing_the_paste_starts_prefix_still_decode() {
        // Insert is ESC [ 2 ~ and F9 is ESC [ 2 0 ~: both begin like a paste start.
        assert_eq!(decode(b"\x1b[2~"), [plain(KeyCode::Insert)]);
        assert_eq!(decode(b"\x1b[20~"), [plain(KeyCode::F(9))]);
        let mut d = Decoder::default();
        let t0 = Instant::now();
        for byte in b"\x1b[20~" {
            d.feed(&[*byte], t0);
        }
        assert_eq!(drain(&mut d), [plain(KeyCode::F(9))]);
    }

    #[test]
    fn every_key_the_workbench_binds_decodes_as_crossterm_did() {
        let cases: [(&[u8], Input); 16] = [
            (b"\r", plain(KeyCode::Enter)),
            (b"\t", plain(KeyCode::Tab)),
            (b"\x1b[Z", key(KeyCode::BackTab, KeyModifiers::SHIFT)),
            (b"\x7f", plain(KeyCode::Backspace)),
            (b"\x1b[A", plain(KeyCode::Up)),
            (b"\x1bOB", plain(KeyCode::Down)),
            (b"\x1b[D", plain(KeyCode::Left)),
            (b"\x1b[C", plain(KeyCode::Right)),
            (b"\x1b[5~", plain(KeyCode::PageUp)),
            (b"\x1b[6~", plain(KeyCode::PageDown)),
            (b"\x1b[H", plain(KeyCode::Home)),
            (b"\x1b[4~", plain(KeyCode::End)),
            (b"\x1bOP", plain(KeyCode::F(1))),
            (b"\x15", key(KeyCode::Char('u'), KeyModifiers::CONTROL)),
            (b"G", key(KeyCode::Char('G'), KeyModifiers::SHIFT)),
            ("ω".as_bytes(), plain(KeyCode::Char('ω'))),
        ];
        for (bytes, want) in cases {
            assert_eq!(decode(bytes), [want], "{bytes:?}");
        }
    }
}
