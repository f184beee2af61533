//! The standard streams, used so that nothing is lost when one of them is closed or full.
//!
//! - Messages on stderr (which engine runs, progress notes, warnings) go through
//!   [`note`] (or the [`note!`](crate::note) macro): a failed write to stderr (`2>/dev/full`,
//!   a closed pipe) is ignored, never a panic, so the command's result is still written.
//! - A command started with stdout closed (`>&-`) finds it open on `/dev/null`: Rust's
//!   runtime reopens a closed standard descriptor there, read-write, before `main`, so the
//!   output would vanish with exit status 0. [`guard`] (called first thing by the command
//!   line) recognises that descriptor (the null device, open for reading and writing,
//!   which no shell redirection `>/dev/null` gives), and writing the command's output to
//!   it is then an error ([`stdout_closed`]), not a silent loss.

use std::io::{self, Write};
use std::os::fd::AsFd;
use std::sync::atomic::{AtomicBool, Ordering};

/// Whether stdout was closed when the program started.
static STDOUT_CLOSED: AtomicBool = AtomicBool::new(false);

/// True when `fd` is what Rust's runtime puts in place of a closed standard descriptor:
/// the null device, open read-write.
fn reopened_on_null(fd: std::os::fd::BorrowedFd<'_>) -> bool {
    use rustix::fs::{FileType, OFlags};
    let (Ok(flags), Ok(stat), Ok(null)) = (
        rustix::fs::fcntl_getfl(fd),
        rustix::fs::fstat(fd),
        rustix::fs::stat("/dev/null"),
    ) else {
        return false;
    };
    flags & OFlags::RWMODE == OFlags::RDWR
        && FileType::from_raw_mode(stat.st_mode) == FileType::CharacterDevice
        && stat.st_rdev == null.st_rdev
}

/// Records whether stdout was closed when the program started (see the module's notes).
pub fn guard() {
    STDOUT_CLOSED.store(reopened_on_null(io::stdout().as_fd()), Ordering::Relaxed);
}

/// True when the program was started with stdout closed (see [`guard`]).
pub fn stdout_closed() -> bool {
    STDOUT_CLOSED.load(Ordering::Relaxed)
}

/// Writes one line on stderr; a failed write is ignored (stderr carries only messages,
/// and losing one must not lose the command's result).
pub fn note(args: std::fmt::Arguments<'_>) {
    let mut err = io::stderr().lock();
    // Ignored on purpose: see above.
    let _ = err.write_fmt(args).and_then(|()| err.write_all(b"\n"));
}

/// `note!("...", args)`: a line on stderr that never panics (see [`note`]).
#[macro_export]
macro_rules! note {
    ($($arg:tt)*) => {
        $crate::io::stdio::note(format_args!($($arg)*))
    };
}
