//! Where a command's output goes, so that nothing is lost: every file the command line
//! writes goes through here.
//!
//! An [`Output`] is checked before the work starts ([`Output::check`]): a path that is,
//! after resolving links, one of the command's inputs is refused, and so is a read-only
//! file or a directory. A regular file is written under a temporary name beside its
//! target and renamed over it only when complete ([`AtomicFile`]); through a symlink that
//! is the link's target (the link stays). Standard output (`-`), FIFOs and devices are
//! written directly, as the data comes. When the work fails, [`Sink::keep_partial`] puts
//! what was written beside the target under a name that says so (`run.csv` →
//! `run.partial.csv`) and leaves an existing target as it was.
//!
//! Temporary files are named `.NAME.kanesim-PID-N.tmp`. They are removed on error, when
//! dropped, and on SIGINT/SIGTERM/SIGHUP (a handler installed with the first one); after a
//! SIGKILL, the next write of the same name removes those whose process is gone.

use std::ffi::OsString;
use std::fs::{self, File, OpenOptions};
use std::io::{self, BufWriter, Write};
use std::os::unix::fs::{FileTypeExt, MetadataExt};
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicU64, Ordering};

use super::error::{OutputError, Refusal};

/// Installs the handler that removes temporary files on SIGINT/SIGTERM/SIGHUP (see
/// [`super::cleanup`]); the command line calls it before any work.
pub fn install_cleanup_handler() {
    super::cleanup::install_handler();
}

fn register(temp: &Path) {
    super::cleanup::register_file(temp);
}

fn unregister(temp: &Path) {
    super::cleanup::unregister_file(temp);
}

/// The prefix of the temporary files for target file name `name`: `.NAME.kanesim-`.
fn temp_prefix(name: &std::ffi::OsStr) -> OsString {
    let mut prefix = OsString::from(".");
    prefix.push(name);
    prefix.push(".kanesim-");
    prefix
}

/// Removes the temporary files of `name` in `dir` left by processes that no longer run
/// (killed before they could clean up). Only where `/proc` tells which processes run.
fn remove_stale_temps(dir: &Path, name: &std::ffi::OsStr) {
    if !Path::new("/proc/self").exists() {
        return;
    }
    let prefix = temp_prefix(name);
    let prefix = prefix.to_string_lossy();
    let Ok(entries) = fs::read_dir(dir) else {
        return;
    };
    for entry in entries.flatten() {
        let file = entry.file_name();
        let file = file.to_string_lossy();
        let Some(rest) = file.strip_prefix(&*prefix) else {
            continue;
        };
        let pid = rest.split('-').next().and_then(|p| p.parse::<u32>().ok());
        if let Some(pid) = pid
            && rest.ends_with(".tmp")
            && !Path::new(&format!("/proc/{pid}")).exists()
        {
            // Best effort: another run may have removed it first.
            let _ = fs::remove_file(entry.path());
        }
    }
}

/// A file being written under a temporary name in its final directory; [`commit`]
/// flushes it to disk and renames it into place, and dropping it uncommitted removes it.
///
/// [`commit`]: AtomicFile::commit
pub struct AtomicFile {
    target: PathBuf,
    temp: PathBuf,
    out: Option<BufWriter<File>>,
}

impl AtomicFile {
    /// Creates the temporary file next to `path`, creating missing parent directories.
    pub fn create(path: impl AsRef<Path>) -> io::Result<Self> {
        static COUNTER: AtomicU64 = AtomicU64::new(0);
        install_cleanup_handler();
        let target = resolve(path.as_ref())?;
        let name = target.file_name().ok_or_else(|| {
            io::Error::new(
                io::ErrorKind::InvalidInput,
                format!("`{}` does not name a file", target.display()),
            )
        })?;
        let dir = parent_dir(&target);
        fs::create_dir_all(&dir)?;
        remove_stale_temps(&dir, name);
        let unique = COUNTER.fetch_add(1, Ordering::Relaxed);
        let mut temp_name = temp_prefix(name);
        temp_name.push(format!("{}-{unique}.tmp", std::process::id()));
        let temp = dir.join(temp_name);
        let file = OpenOptions::new()
            .write(true)
            .create_new(true)
            .open(&temp)?;
        register(&temp);
        Ok(Self {
            target,
            temp,
            out: Some(BufWriter::new(file)),
        })
    }

    /// Flushes and syncs the data, then renames the file to its final name. On failure the
    /// temporary file is removed and the target is left as it was.
    pub fn commit(self) -> io::Result<()> {
        let target = self.target.clone();
        self.finish_as(&target)
    }

    /// Like [`commit`](AtomicFile::commit), but renames the file to `path` instead of
    /// its target (the partial results of a failed run).
    pub fn finish_as(mut self, path: &Path) -> io::Result<()> {
        let Some(out) = self.out.take() else {
            return Err(io::Error::other("file already committed"));
        };
        let result = out
            .into_inner()
            .map_err(|e| e.into_error())
            .and_then(|file| file.sync_all())
            .and_then(|()| fs::rename(&self.temp, path));
        if result.is_err() {
            // The write already failed; a failure to clean up adds nothing reportable.
            let _ = fs::remove_file(&self.temp);
        }
        unregister(&self.temp);
        result
    }

    fn writer(&mut self) -> io::Result<&mut BufWriter<File>> {
        self.out
            .as_mut()
            .ok_or_else(|| io::Error::other("file already committed"))
    }
}

impl Write for AtomicFile {
    fn write(&mut self, buf: &[u8]) -> io::Result<usize> {
        self.writer()?.write(buf)
    }

    fn flush(&mut self) -> io::Result<()> {
        self.writer()?.flush()
    }
}

impl Drop for AtomicFile {
    fn drop(&mut self) {
        if self.out.take().is_some() {
            // Not committed: leave nothing behind. A failure to remove is not reportable here.
            let _ = fs::remove_file(&self.temp);
            unregister(&self.temp);
        }
    }
}

/// Writes `bytes` to `path` atomically: a reader sees either the old file or the whole
/// new one, never a part. Through a symlink its target is written; a FIFO or a device is
/// written directly (never replaced by a regular file).
pub fn write_atomic(path: impl AsRef<Path>, bytes: &[u8]) -> io::Result<()> {
    let target = resolve(path.as_ref())?;
    if fs::metadata(&target).is_ok_and(|m| is_special(&m.file_type())) {
        let mut f = OpenOptions::new().write(true).open(&target)?;
        return f.write_all(bytes).and_then(|()| f.flush());
    }
    let mut f = AtomicFile::create(&target)?;
    f.write_all(bytes)?;
    f.commit()
}

/// A FIFO or a device: written in place, never replaced.
fn is_special(ty: &fs::FileType) -> bool {
    ty.is_fifo() || ty.is_char_device() || ty.is_block_device()
}

/// The directory a file is in (`.` for a bare name).
fn parent_dir(path: &Path) -> PathBuf {
    match path.parent() {
        Some(d) if !d.as_os_str().is_empty() => d.to_path_buf(),
        _ => PathBuf::from("."),
    }
}

/// Where the results of a failed run go: beside `target`, with `.partial` before the
/// extension (`run.csv` → `run.partial.csv`, `out` → `out.partial`).
pub fn partial_path(target: &Path) -> PathBuf {
    let stem = target.file_stem().unwrap_or_default();
    let mut name = stem.to_os_string();
    name.push(".partial");
    if let Some(ext) = target.extension() {
        name.push(".");
        name.push(ext);
    }
    target.with_file_name(name)
}

/// How an [`Output`] is written.
#[derive(Debug, Clone, PartialEq, Eq)]
enum Kind {
    /// Standard output, as the data comes.
    Stdout,
    /// A FIFO or a device, opened and written directly.
    Direct(PathBuf),
    /// A regular file (it may not exist yet), written atomically; the links resolved.
    File(PathBuf),
}

/// A command's output destination, checked before the work starts.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Output {
    /// The option that named it (`--out`), for messages.
    option: String,
    /// The path as the user gave it (`-` for standard output).
    shown: PathBuf,
    kind: Kind,
}

impl Output {
    /// Standard output.
    pub fn stdout() -> Self {
        Output {
            option: "--out".into(),
            shown: PathBuf::from("-"),
            kind: Kind::Stdout,
        }
    }

    /// Checks `path` (given with `option`; `None` or `-` is standard output) as the
    /// destination of a command that reads `inputs`: refused when it is one of them (after
    /// resolving links; hard links too), a directory, a read-only file, or under a path
    /// component that is not a directory. The error names the option and the path.
    pub fn check(option: &str, path: Option<&Path>, inputs: &[&Path]) -> Result<Self, OutputError> {
        let Some(path) = path.filter(|p| p.as_os_str() != "-") else {
            if super::stdio::stdout_closed() {
                return Err(OutputError::StdoutClosed {
                    option: option.into(),
                });
            }
            return Ok(Output {
                option: option.into(),
                ..Output::stdout()
            });
        };
        let fail = |reason: Refusal| OutputError::Refused {
            option: option.into(),
            path: path.to_path_buf(),
            reason,
        };
        if path.file_name().is_none() {
            return Err(fail(Refusal::NoFileName));
        }
        let resolved = resolve(path).map_err(|e| fail(Refusal::Io(e)))?;
        if let Some(input) = inputs.iter().find(|i| same_file(&resolved, i)) {
            return Err(fail(Refusal::IsInput(input.to_path_buf())));
        }
        let kind = match fs::metadata(&resolved) {
            Ok(meta) => {
                let ty = meta.file_type();
                if ty.is_dir() {
                    return Err(fail(Refusal::IsDirectory));
                } else if is_special(&ty) {
                    Kind::Direct(resolved)
                } else if meta.permissions().readonly() {
                    return Err(fail(Refusal::ReadOnly));
                } else {
                    Kind::File(resolved)
                }
            }
            Err(e) if e.kind() == io::ErrorKind::NotFound => {
                check_ancestors(&resolved).map_err(fail)?;
                Kind::File(resolved)
            }
            Err(e) => return Err(fail(Refusal::Io(e))),
        };
        Ok(Output {
            option: option.into(),
            shown: path.to_path_buf(),
            kind,
        })
    }

    /// The path as given (`-` for standard output).
    pub fn shown(&self) -> &Path {
        &self.shown
    }

    /// True for standard output.
    pub fn is_stdout(&self) -> bool {
        self.kind == Kind::Stdout
    }

    /// Opens the destination for writing.
    pub fn open(&self) -> Result<Sink, OutputError> {
        let inner = match &self.kind {
            Kind::Stdout if super::stdio::stdout_closed() => {
                return Err(self.write_error(io::Error::new(
                    io::ErrorKind::BrokenPipe,
                    "standard output is closed (the command was started with `>&-`)",
                )));
            }
            Kind::Stdout => SinkKind::Stdout(BufWriter::new(io::stdout())),
            Kind::Direct(p) => SinkKind::Direct(BufWriter::new(
                OpenOptions::new()
                    .write(true)
                    .open(p)
                    .map_err(|e| self.write_error(e))?,
            )),
            Kind::File(p) => {
                SinkKind::Atomic(AtomicFile::create(p).map_err(|e| self.write_error(e))?)
            }
        };
        Ok(Sink {
            output: self.clone(),
            inner,
        })
    }

    /// Writes the whole of `bytes` (a command whose output is complete).
    pub fn write_all(&self, bytes: &[u8]) -> Result<(), OutputError> {
        let mut sink = self.open()?;
        sink.write_all(bytes).map_err(|e| self.write_error(e))?;
        sink.commit()
    }

    /// The error for a failed write, naming the destination.
    pub fn write_error(&self, source: io::Error) -> OutputError {
        match self.kind {
            Kind::Stdout => OutputError::Stdout { source },
            _ => OutputError::Write {
                path: self.shown.clone(),
                source,
            },
        }
    }
}

/// `path` with its links resolved; a path that does not exist yet resolves through its
/// directory (and a dangling link through its target).
fn resolve(path: &Path) -> io::Result<PathBuf> {
    match fs::canonicalize(path) {
        Ok(p) => Ok(p),
        Err(e) if e.kind() == io::ErrorKind::NotFound => {
            let link = fs::symlink_metadata(path)
                .ok()
                .filter(|m| m.file_type().is_symlink())
                .map(|_| fs::read_link(path))
                .transpose()?;
            match link {
                // A dangling link: write its target.
                Some(target) => Ok(parent_dir(path).join(target)),
                None => Ok(path.to_path_buf()),
            }
        }
        Err(e) => Err(e),
    }
}

/// The nearest existing ancestor of a path that does not exist must be a directory.
fn check_ancestors(path: &Path) -> Result<(), Refusal> {
    for dir in path.ancestors().skip(1) {
        if dir.as_os_str().is_empty() {
            return Ok(());
        }
        if let Ok(meta) = fs::metadata(dir) {
            return if meta.is_dir() {
                Ok(())
            } else {
                Err(Refusal::NotADirectory(dir.to_path_buf()))
            };
        }
    }
    Ok(())
}

/// True when `a` and `b` are the same file (same device and inode), or the same path
/// once resolved.
fn same_file(a: &Path, b: &Path) -> bool {
    match (fs::metadata(a), fs::metadata(b)) {
        (Ok(x), Ok(y)) => x.dev() == y.dev() && x.ino() == y.ino(),
        _ => fs::canonicalize(b).is_ok_and(|b| b == a),
    }
}

enum SinkKind {
    Stdout(BufWriter<io::Stdout>),
    Direct(BufWriter<File>),
    Atomic(AtomicFile),
}

/// An open [`Output`]: write to it, then [`commit`](Sink::commit) (the work succeeded)
/// or [`keep_partial`](Sink::keep_partial) (it failed). Dropped without either, a
/// regular file's target is left as it was.
pub struct Sink {
    output: Output,
    inner: SinkKind,
}

impl Sink {
    /// Finishes the output: flushes it; a regular file replaces its target.
    pub fn commit(self) -> Result<(), OutputError> {
        let output = self.output;
        match self.inner {
            SinkKind::Stdout(mut w) => w.flush(),
            SinkKind::Direct(mut w) => w.flush(),
            SinkKind::Atomic(f) => f.commit(),
        }
        .map_err(|e| output.write_error(e))
    }

    /// After a failure: a regular file's target is left untouched and what was written
    /// goes beside it ([`partial_path`]), whose path is returned; on standard output, a
    /// FIFO or a device it was written already (`None`).
    pub fn keep_partial(self) -> Result<Option<PathBuf>, OutputError> {
        let output = self.output;
        match self.inner {
            SinkKind::Stdout(mut w) => w.flush().map(|()| None),
            SinkKind::Direct(mut w) => w.flush().map(|()| None),
            SinkKind::Atomic(f) => {
                // Beside the file written: a link's target, else the path as given.
                let via_link =
                    fs::symlink_metadata(&output.shown).is_ok_and(|m| m.file_type().is_symlink());
                let partial = partial_path(if via_link { &f.target } else { &output.shown });
                f.finish_as(&partial).map(|()| Some(partial))
            }
        }
        .map_err(|e| output.write_error(e))
    }

    /// The error for a failed write, naming the destination.
    pub fn write_error(&self, e: io::Error) -> OutputError {
        self.output.write_error(e)
    }
}

impl Write for Sink {
    fn write(&mut self, buf: &[u8]) -> io::Result<usize> {
        match &mut self.inner {
            SinkKind::Stdout(w) => w.write(buf),
            SinkKind::Direct(w) => w.write(buf),
            SinkKind::Atomic(f) => f.write(buf),
        }
    }

    fn flush(&mut self) -> io::Result<()> {
        match &mut self.inner {
            SinkKind::Stdout(w) => w.flush(),
            SinkKind::Direct(w) => w.flush(),
            SinkKind::Atomic(f) => f.flush(),
        }
    }
}

#[cfg(test)]
mod tests;
