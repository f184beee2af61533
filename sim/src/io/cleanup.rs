//! What an interrupted command leaves behind: nothing. Temporary files (an output being
//! written), temporary folders (an FMU's cargo project) and a child process (the FMU's
//! `cargo build`) are registered here while they exist; on SIGINT, SIGTERM or SIGHUP the
//! handler stops the child, removes the files and folders, and exits with status 130 (128
//! + SIGINT, as shells report an interrupt) whatever the signal and whatever was running.
//!
//! The command line installs the handler before any work ([`install_handler`]); every
//! registration installs it too, for library users.

use std::fs;
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicBool, AtomicU32, Ordering};
use std::sync::{Mutex, Once};

/// The temporary files and folders that exist now.
static LIVE: Mutex<Vec<Live>> = Mutex::new(Vec::new());

/// The child process to stop first (0: none).
static CHILD: AtomicU32 = AtomicU32::new(0);

/// Set by the handler as it starts, so that the main thread, seeing the failure the
/// stopped child causes, waits for the handler's exit instead of exiting with its own
/// status.
static INTERRUPTED_NOW: AtomicBool = AtomicBool::new(false);

/// Exit status after SIGINT/SIGTERM/SIGHUP.
pub const INTERRUPTED: i32 = 130;

/// A registered path and what it is.
#[derive(Clone, Debug, PartialEq, Eq)]
enum Live {
    File(PathBuf),
    Folder(PathBuf),
}

/// Installs (once per process) the handler described in the module's notes. Another
/// handler installed first (a host program's) keeps its own behaviour.
pub fn install_handler() {
    static ONCE: Once = Once::new();
    ONCE.call_once(|| {
        let _ = ctrlc::set_handler(|| {
            INTERRUPTED_NOW.store(true, Ordering::SeqCst);
            stop_child();
            let live = LIVE.lock().unwrap_or_else(|e| e.into_inner());
            for entry in live.iter() {
                // Exiting anyway: what cannot be removed is left for the next run.
                let _ = match entry {
                    Live::File(p) => fs::remove_file(p),
                    Live::Folder(p) => fs::remove_dir_all(p),
                };
            }
            crate::note!("kanesim: interrupted; temporary files removed");
            std::process::exit(INTERRUPTED);
        });
    });
}

/// Called by the command line before it exits: while an interrupt is being handled,
/// waits for the handler to finish (it exits the process with [`INTERRUPTED`]).
pub fn wait_if_interrupted() {
    while INTERRUPTED_NOW.load(Ordering::SeqCst) {
        std::thread::sleep(std::time::Duration::from_millis(50));
    }
}

/// Stops the registered child process, if any, and waits (up to a second) for it to go.
fn stop_child() {
    let pid = CHILD.swap(0, Ordering::SeqCst);
    let Some(pid) = i32::try_from(pid)
        .ok()
        .and_then(rustix::process::Pid::from_raw)
    else {
        return;
    };
    // The child leads a process group of its own (see `register_child`): stop all of it.
    if rustix::process::kill_process_group(pid, rustix::process::Signal::TERM).is_err()
        && rustix::process::kill_process(pid, rustix::process::Signal::TERM).is_err()
    {
        return;
    }
    for _ in 0..100 {
        if !Path::new(&format!("/proc/{}", pid.as_raw_nonzero())).exists() {
            return;
        }
        std::thread::sleep(std::time::Duration::from_millis(10));
    }
}

fn add(entry: Live) {
    install_handler();
    LIVE.lock().unwrap_or_else(|e| e.into_inner()).push(entry);
}

fn remove(entry: &Live) {
    LIVE.lock()
        .unwrap_or_else(|e| e.into_inner())
        .retain(|p| p != entry);
}

/// Registers a temporary file, removed if the process is interrupted.
pub fn register_file(path: &Path) {
    add(Live::File(path.to_path_buf()));
}

/// The file is gone or kept: no longer removed on an interrupt.
pub fn unregister_file(path: &Path) {
    remove(&Live::File(path.to_path_buf()));
}

/// Registers a temporary folder, removed with its contents if the process is interrupted.
pub fn register_folder(path: &Path) {
    add(Live::Folder(path.to_path_buf()));
}

/// Removes a registered folder with its contents and unregisters it, under the same lock
/// the handler takes: an interrupt arriving meanwhile waits for the removal, or finds the
/// folder still registered and removes it itself, never half of each.
pub fn remove_folder(path: &Path) -> std::io::Result<()> {
    let mut live = LIVE.lock().unwrap_or_else(|e| e.into_inner());
    let removed = match fs::remove_dir_all(path) {
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => Ok(()),
        other => other,
    };
    live.retain(|p| *p != Live::Folder(path.to_path_buf()));
    removed
}

/// Registers the child process `pid`, stopped (SIGTERM to its process group, when it
/// leads one, else to it) before the cleanup if the process is interrupted; one at a time.
pub fn register_child(pid: u32) {
    install_handler();
    CHILD.store(pid, Ordering::SeqCst);
}

/// The child has ended: no longer stopped on an interrupt.
pub fn unregister_child() {
    CHILD.store(0, Ordering::SeqCst);
}
