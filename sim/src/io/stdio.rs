//! The standard streams, used so that nothing is lost when one of them is closed or full.
//!
//! - Messages on stderr (which engine runs, progress notes, warnings) go through
//!   [`note`] (or the [`note!`](crate::note) macro): a failed write to stderr (`2>/dev/full`,
//!   a closed pipe) is ignored, never a panic, so the command's result is still written.
//! - A command started with stdout closed (`>&-`) finds it open on `/dev/null`: Rust's
//!   runtime reopens a closed standard descriptor there, read-write, before `main`, so the
//!   output would vanish with exit status 0. The binary asks the kernel whether stdout is
//!   open before that runtime starts ([`record_stdout_at_start`], from a constructor of
//!   its own), and writing the command's output to a stdout closed at the start is then
//!   an error ([`stdout_closed`]), not a silent loss. A stdout its caller opened on the
//!   null device, read-write or not (Python's `subprocess.DEVNULL`), is an open one.
//!   Where no constructor ran, [`guard`] falls back to recognising the runtime's
//!   descriptor: the null device open read-write.

use std::io::{self, Write};
use std::os::fd::AsFd;
use std::sync::atomic::{AtomicBool, Ordering};

/// Whether stdout was closed when the program started.
static STDOUT_CLOSED: AtomicBool = AtomicBool::new(false);

/// Whether [`record_stdout_at_start`] ran, and what it found.
static RECORDED: AtomicBool = AtomicBool::new(false);
static CLOSED_AT_START: AtomicBool = AtomicBool::new(false);

/// Records whether file descriptor 1 is open. Meant to run before Rust's runtime starts
/// (which reopens a closed one on `/dev/null`): the `kanesim` binary calls it from an
/// `.init_array` constructor. It makes one system call and touches two atomics.
pub extern "C" fn record_stdout_at_start() {
    // Only the descriptor is read from the handle (no buffer, no I/O): safe before the
    // runtime starts.
    let closed = rustix::io::fcntl_getfd(io::stdout().as_fd()).is_err();
    CLOSED_AT_START.store(closed, Ordering::Relaxed);
    RECORDED.store(true, Ordering::Relaxed);
}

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
    let closed = if RECORDED.load(Ordering::Relaxed) {
        CLOSED_AT_START.load(Ordering::Relaxed)
    } else {
        reopened_on_null(io::stdout().as_fd())
    };
    STDOUT_CLOSED.store(closed, Ordering::Relaxed);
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
