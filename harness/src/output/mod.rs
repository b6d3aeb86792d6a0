//! Output files: every file is written to a temporary name in its directory
//! and renamed into place, so an interrupted run never leaves a
//! half-written file under a final name.
//!
//! The formats: [`vtk`] (ParaView), [`plot`] (SVG), and the [`progress`]
//! display. The reports are rendered in [`crate::report`].

pub mod claim;
pub mod plot;
pub mod progress;
pub mod snapshot;
pub mod vtk;

use crate::error::HarnessError;
use std::fs;
use std::io::{self, Write};
use std::path::{Path, PathBuf};

/// The temporary name of `path`: `.NAME.tmp` beside it.
pub fn temp_name(path: &Path) -> PathBuf {
    let name = path
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_default();
    path.with_file_name(format!(".{name}.tmp"))
}

/// Writes `bytes` to `path` through a temporary file and a rename.
pub fn write_atomic(path: &Path, bytes: &[u8]) -> io::Result<()> {
    let tmp = temp_name(path);
    let res = (|| {
        let mut f = fs::File::create(&tmp)?;
        f.write_all(bytes)?;
        f.flush()?;
        drop(f);
        fs::rename(&tmp, path)
    })();
    if res.is_err() {
        let _ = fs::remove_file(&tmp);
    }
    res
}

/// Reads `path` if it is a regular file of at most `limit` bytes (a FIFO
/// or a device would block or never end; `/dev/zero` would fill memory).
pub fn read_regular(path: &Path, limit: u64) -> io::Result<Vec<u8>> {
    use std::io::Read as _;
    let meta = fs::metadata(path)?;
    if !meta.is_file() {
        return Err(io::Error::new(
            io::ErrorKind::InvalidInput,
            "not a regular file (a FIFO, a device or a folder)",
        ));
    }
    if meta.len() > limit {
        return Err(io::Error::new(
            io::ErrorKind::InvalidInput,
            format!(
                "{} bytes, more than the {limit} a file of this kind may hold",
                meta.len()
            ),
        ));
    }
    let mut v = Vec::new();
    fs::File::open(path)?.take(limit + 1).read_to_end(&mut v)?;
    if v.len() as u64 > limit {
        return Err(io::Error::new(
            io::ErrorKind::InvalidInput,
            "grew past its size limit while read",
        ));
    }
    Ok(v)
}

/// [`read_regular`] as UTF-8 text.
pub fn read_regular_text(path: &Path, limit: u64) -> io::Result<String> {
    String::from_utf8(read_regular(path, limit)?)
        .map_err(|e| io::Error::new(io::ErrorKind::InvalidData, e.to_string()))
}

/// Largest case file read (bytes): the shipped ones are a few KiB.
pub const CASE_FILE_LIMIT: u64 = 1 << 20;
/// Largest file `view` and `collect` read (bytes): a VTK snapshot of the
/// largest capacity is about 10 MB.
pub const DATA_FILE_LIMIT: u64 = 1 << 30;

/// The first line of every CSV of a result: `# harness run PID-NANOS`, the
/// run that wrote it ([`crate::run_id`]; a `#` line is a comment to
/// numpy, pandas with `comment='#'`, gnuplot and ParaView), so that a
/// folder's files can be checked to come from one run.
pub fn csv_run_line() -> String {
    format!("# harness run {}\n", crate::run_id())
}

/// [`write_atomic`] with the error as a run-time [`HarnessError`].
pub fn write_file(path: &Path, bytes: &[u8]) -> Result<(), HarnessError> {
    write_atomic(path, bytes)
        .map_err(|e| HarnessError::runtime(format!("{}: cannot write: {e}", path.display())))
}

/// Creates `dir` (and its parents) for a run of `purpose` that writes
/// straight into it (a group's root, `validate`, `converge`): refused
/// unless it is new, empty or the harness's own of that purpose
/// ([`claim::may_write`]); checks that a file can be written in it, marks
/// it and takes its lock. Errors are bad input.
pub fn prepare_dir(dir: &Path, what: &str, purpose: claim::Purpose) -> Result<(), HarnessError> {
    claim::may_write(dir, purpose)
        .map_err(|why| HarnessError::input(format!("{what} {}: {why}", dir.display())))?;
    make_and_probe(dir, what, dir)?;
    claim::lock(dir)?;
    claim::mark(dir, purpose)
}

/// [`prepare_dir`] for `dir`, with errors naming `named` (the result
/// folder whose parent `dir` is).
fn make_and_probe(dir: &Path, what: &str, named: &Path) -> Result<(), HarnessError> {
    fs::create_dir_all(dir).map_err(|e| {
        HarnessError::input(format!(
            "{what} {}: cannot create the directory: {e}",
            named.display()
        ))
    })?;
    let probe = dir.join(".harness-write-probe.tmp");
    fs::write(&probe, b"probe").map_err(|e| {
        HarnessError::input(format!(
            "{what} {}: cannot write into the directory: {e}",
            named.display()
        ))
    })?;
    let _ = fs::remove_file(&probe);
    Ok(())
}

/// The folder a run writes into before its result is complete:
/// `NAME.partial` beside the result folder `NAME`. A run that fails or is
/// interrupted leaves the previous `NAME` untouched (and at most this
/// clearly named partial folder, which the next run replaces).
pub fn staging_dir(dir: &Path) -> PathBuf {
    dir.with_file_name(format!("{}.partial", claim::folder_name(dir)))
}

/// Starts a run's staging folder for `dir`: removes a stale one (only if
/// it is empty or the harness's own, [`claim::may_write`]), creates it
/// empty and marks it for `purpose` (the mark goes with it into place).
pub fn begin_staging(dir: &Path, purpose: claim::Purpose) -> Result<PathBuf, HarnessError> {
    let stage = staging_dir(dir);
    if fs::symlink_metadata(&stage).is_ok() {
        claim::may_write(&stage, purpose)
            .map_err(|why| HarnessError::input(format!("{}: {why}", stage.display())))?;
        fs::remove_dir_all(&stage).map_err(|e| {
            HarnessError::runtime(format!("{}: cannot remove: {e}", stage.display()))
        })?;
    }
    fs::create_dir_all(&stage)
        .map_err(|e| HarnessError::runtime(format!("{}: cannot create: {e}", stage.display())))?;
    claim::mark(&stage, purpose)?;
    Ok(stage)
}

/// Puts a complete run in place: the staging folder becomes `dir`; the
/// previous `dir`, if any (the harness's own: [`claim::claim`] checked it),
/// is moved aside to a name nothing else uses first and removed after, so
/// that `dir` is always either the old result or the new one, whole.
pub fn commit_staging(stage: &Path, dir: &Path) -> Result<(), HarnessError> {
    let old = claim::aside(dir);
    let had = fs::symlink_metadata(dir).is_ok();
    if had {
        fs::rename(dir, &old).map_err(|e| {
            HarnessError::runtime(format!("{}: cannot move aside: {e}", dir.display()))
        })?;
    }
    if let Err(e) = fs::rename(stage, dir) {
        if had {
            let _ = fs::rename(&old, dir);
        }
        return Err(HarnessError::runtime(format!(
            "{}: cannot move into place: {e}",
            stage.display()
        )));
    }
    if had {
        let _ = fs::remove_dir_all(&old);
    }
    Ok(())
}

/// Checks that a result folder `dir` can be made for `purpose`: creates
/// and probes its parent, refuses a file of that name, and claims the name
/// ([`claim::claim`]: renameable, new, empty or the harness's own, locked).
/// Errors are bad input naming `dir`. The folder itself is made when its run
/// completes ([`commit_staging`]).
pub fn prepare_parent(dir: &Path, purpose: claim::Purpose) -> Result<(), HarnessError> {
    claim::renameable(dir)
        .map_err(|why| HarnessError::input(format!("output directory {}: {why}", dir.display())))?;
    let parent = match dir.parent() {
        Some(p) if !p.as_os_str().is_empty() => p.to_path_buf(),
        _ => PathBuf::from("."),
    };
    make_and_probe(&parent, "output directory", dir)?;
    if dir.exists() && !dir.is_dir() {
        return Err(HarnessError::input(format!(
            "output directory {}: cannot create the directory: a file of that name exists",
            dir.display()
        )));
    }
    claim::claim(dir, purpose)
}

/// Runs `f` on a fresh staging folder for `dir` and, when it succeeds,
/// moves the folder into place; on an error the staging folder is removed
/// and `dir` is left as it was.
pub fn staged<T>(
    dir: &Path,
    purpose: claim::Purpose,
    f: impl FnOnce(&Path) -> Result<T, HarnessError>,
) -> Result<T, HarnessError> {
    let stage = begin_staging(dir, purpose)?;
    match f(&stage) {
        Ok(v) => {
            commit_staging(&stage, dir)?;
            Ok(v)
        }
        Err(e) => {
            abandon_staging(&stage);
            Err(e)
        }
    }
}

/// Removes a failed run's staging folder (best effort).
pub fn abandon_staging(stage: &Path) {
    let _ = fs::remove_dir_all(stage);
}

/// Formats an f32 in its shortest round-trip form (deterministic).
pub fn f(v: f32) -> String {
    format!("{v}")
}

/// A path relative to the current directory when it is below it.
pub fn display_path(p: &Path) -> String {
    if let Ok(cwd) = std::env::current_dir() {
        if let Ok(r) = p.strip_prefix(&cwd) {
            return r.display().to_string();
        }
    }
    p.display().to_string()
}
