//! SIGTERM, SIGHUP and SIGINT while the workbench runs: the handler only
//! records the signal and writes one byte to a pipe (both async-signal-safe);
//! a watcher thread turns that byte into an event, so the loop — blocked on
//! its channel — wakes, restores the terminal and exits. `SIGWINCH` (the
//! terminal was resized) goes the same way as [`Event::Resize`], without
//! being recorded: the loop redraws at the new size.

use std::io;
use std::sync::atomic::{AtomicI32, Ordering};
use std::sync::mpsc::Sender;

use super::event::Event;

static PIPE_WRITE: AtomicI32 = AtomicI32::new(-1);
static RECEIVED: AtomicI32 = AtomicI32::new(0);

/// The byte the handler writes for a signal that ends the workbench.
const STOP: u8 = 1;
/// The byte the handler writes for `SIGWINCH`.
const RESIZED: u8 = 2;

extern "C" fn on_signal(sig: libc::c_int) {
    let byte = if sig == libc::SIGWINCH {
        RESIZED
    } else {
        RECEIVED.store(sig, Ordering::SeqCst);
        STOP
    };
    let fd = PIPE_WRITE.load(Ordering::SeqCst);
    if fd >= 0 {
        // SAFETY: write(2) is async-signal-safe; the buffer lives on the stack.
        unsafe {
            libc::write(fd, (&byte as *const u8).cast(), 1);
        }
    }
}

/// The signal received, if any (checked by the loop after every event).
pub fn received() -> Option<i32> {
    match RECEIVED.load(Ordering::SeqCst) {
        0 => None,
        s => Some(s),
    }
}

/// Installs the handlers and starts the watcher thread that forwards a
/// signal to `tx` as [`Event::Signal`] (or [`Event::Resize`]).
pub fn install(tx: Sender<Event>) -> io::Result<()> {
    let mut fds = [0 as libc::c_int; 2];
    // SAFETY: `fds` has room for the two descriptors pipe2 writes.
    if unsafe { libc::pipe2(fds.as_mut_ptr(), libc::O_CLOEXEC) } != 0 {
        return Err(io::Error::last_os_error());
    }
    let [read_fd, write_fd] = fds;
    // A full pipe must never block the handler.
    // SAFETY: plain fcntl calls on a descriptor we own.
    unsafe {
        let flags = libc::fcntl(write_fd, libc::F_GETFL);
        libc::fcntl(write_fd, libc::F_SETFL, flags | libc::O_NONBLOCK);
    }
    PIPE_WRITE.store(write_fd, Ordering::SeqCst);
    let handler = on_signal as extern "C" fn(libc::c_int) as libc::sighandler_t;
    // SAFETY: the handler only touches atomics and calls write(2).
    unsafe {
        libc::signal(libc::SIGTERM, handler);
        libc::signal(libc::SIGHUP, handler);
        libc::signal(libc::SIGINT, handler);
        libc::signal(libc::SIGWINCH, handler);
    }
    std::thread::Builder::new()
        .name("wingbeat-signals".into())
        .spawn(move || loop {
            let mut byte = 0u8;
            // SAFETY: reading one byte into a stack buffer from our pipe.
            let n = unsafe { libc::read(read_fd, (&mut byte as *mut u8).cast(), 1) };
            if n == 1 {
                let ev = match byte {
                    RESIZED => Event::Resize,
                    _ => Event::Signal(RECEIVED.load(Ordering::SeqCst)),
                };
                if tx.send(ev).is_err() {
                    return;
                }
            } else if n == 0 || io::Error::last_os_error().kind() != io::ErrorKind::Interrupted {
                return;
            }
        })?;
    Ok(())
}
