//! SIGINT and SIGTERM as a flag that a long command polls, so that it can stop cleanly
//! (a build removes its staging directory and leaves the output directory as it was)
//! instead of dying mid-write.

use std::sync::atomic::{AtomicBool, Ordering};

static INTERRUPTED: AtomicBool = AtomicBool::new(false);

extern "C" fn on_signal(signal: libc::c_int) {
    INTERRUPTED.store(true, Ordering::Relaxed);
    // A second signal ends the process the default way, should the command not stop.
    // SAFETY: `signal` is async-signal-safe, and SIG_DFL is a valid disposition.
    unsafe {
        libc::signal(signal, libc::SIG_DFL);
    }
}

/// The flag, set once SIGINT or SIGTERM arrives; the handlers are installed on the first
/// call.
pub fn flag() -> &'static AtomicBool {
    static INSTALLED: std::sync::Once = std::sync::Once::new();
    INSTALLED.call_once(|| {
        let handler = on_signal as extern "C" fn(libc::c_int) as libc::sighandler_t;
        for signal in [libc::SIGINT, libc::SIGTERM] {
            // SAFETY: the handler only stores to an atomic and calls `signal`, both
            // async-signal-safe.
            unsafe {
                libc::signal(signal, handler);
            }
        }
    });
    &INTERRUPTED
}
