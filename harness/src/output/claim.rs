//! Which folders the harness may write, replace or remove: only folders
//! that are new, empty, or that it wrote itself for the same purpose.
//!
//! Every folder the harness makes for a result carries a marker file,
//! [`MARKER`], naming what wrote it ([`Purpose`]); a folder that exists and
//! is neither empty nor marked for the same purpose is refused before
//! anything runs (bad input, exit 2). A result's name is held for the
//! whole run by a lock file beside it, `NAME.lock`, created exclusively and
//! holding the process id (a lock whose process is gone is stale and taken
//! over), so that two runs never write one result. Paths that cannot be
//! renamed into place (`.`, `..`, `/`, the working folder or one above it,
//! a mount point) are refused. Nothing here removes a path the harness did
//! not make: replacing a result moves the old one to a name no one else
//! uses (`.NAME.replaced-PID-N`), then removes that.

use crate::error::HarnessError;
use std::fs;
use std::path::{Path, PathBuf};
use std::sync::Mutex;

/// The marker file of a folder the harness wrote.
pub const MARKER: &str = ".harness-result";

/// What a folder was written for; a folder is replaced or written into
/// only by a run of the same purpose.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Purpose {
    /// One case's result (`plate`, `block`, `wedge`, `run`, `dambreak`,
    /// `hydrostatic`, and each case folder of a sweep).
    Case,
    /// A group of case folders with their table (`sweep`, `block all`).
    Group,
    /// `collect`'s table.
    Collect,
    /// `validate`'s report.
    Validate,
    /// `converge`'s table.
    Converge,
}

impl Purpose {
    fn as_str(self) -> &'static str {
        match self {
            Purpose::Case => "case",
            Purpose::Group => "group",
            Purpose::Collect => "collect",
            Purpose::Validate => "validate",
            Purpose::Converge => "converge",
        }
    }
}

/// The marker's text for `purpose`.
fn marker_text(purpose: Purpose) -> String {
    format!(
        "harness {}\nThis folder was written by the harness; it replaces it whole on a rerun.\n",
        purpose.as_str()
    )
}

/// The purpose recorded in `dir`'s marker, if it has one.
fn marked(dir: &Path) -> Option<String> {
    let t = fs::read_to_string(dir.join(MARKER)).ok()?;
    let first = t.lines().next()?;
    first.strip_prefix("harness ").map(str::to_string)
}

/// Writes `dir`'s marker.
pub fn mark(dir: &Path, purpose: Purpose) -> Result<(), HarnessError> {
    super::write_file(&dir.join(MARKER), marker_text(purpose).as_bytes())
}

/// Whether `dir` may be written for `purpose`: it does not exist, is an
/// empty folder, or carries the marker of the same purpose.
pub fn may_write(dir: &Path, purpose: Purpose) -> Result<(), String> {
    let meta = match fs::symlink_metadata(dir) {
        Err(_) => return Ok(()),
        Ok(m) => m,
    };
    if meta.file_type().is_symlink() {
        return Err("is a symbolic link; the harness writes only folders of its own".into());
    }
    if !meta.is_dir() {
        return Err("cannot create the directory: a file of that name exists".into());
    }
    let empty = fs::read_dir(dir)
        .map_err(|e| format!("cannot read the folder: {e}"))?
        .next()
        .is_none();
    if empty {
        return Ok(());
    }
    match marked(dir) {
        Some(p) if p == purpose.as_str() => Ok(()),
        Some(p) => Err(format!(
            "holds a harness result of another kind ({p}, not {}); choose another --out",
            purpose.as_str()
        )),
        None => Err(format!(
            "exists and was not written by the harness (no {MARKER} in it); the harness writes only into a new or empty folder or one it wrote itself: choose another --out or remove it"
        )),
    }
}

/// The path as the process sees it, made absolute without resolving links
/// of its last component.
fn absolute(p: &Path) -> PathBuf {
    if p.is_absolute() {
        p.to_path_buf()
    } else {
        std::env::current_dir()
            .map(|c| c.join(p))
            .unwrap_or_else(|_| p.to_path_buf())
    }
}

/// Refuses a result path that cannot be renamed into place: no final
/// name (`.`, `..`, `/`, `dir/..`), the working folder or a folder above
/// it, or a mount point.
pub fn renameable(dir: &Path) -> Result<(), String> {
    use std::path::Component;
    match dir.components().next_back() {
        Some(Component::Normal(_)) => {}
        _ => {
            return Err(
                "has no folder name of its own (`.`, `..`, `/`); name a folder, e.g. --out out/run"
                    .into(),
            )
        }
    }
    let abs = absolute(dir);
    if let (Ok(d), Ok(cwd)) = (abs.canonicalize(), std::env::current_dir()) {
        if cwd.starts_with(&d) {
            return Err("is the working folder or holds it; name a folder inside it".into());
        }
        if let (Some(parent), Ok(md)) = (d.parent(), fs::metadata(&d)) {
            use std::os::unix::fs::MetadataExt;
            if let Ok(mp) = fs::metadata(parent) {
                if mp.dev() != md.dev() {
                    return Err("is a mount point, which cannot be replaced by a rename".into());
                }
            }
        }
    }
    Ok(())
}

/// The locks this process holds, released by [`release_all`] (the process's
/// exit path) or when their result is complete.
static HELD: Mutex<Vec<PathBuf>> = Mutex::new(Vec::new());

/// The name of the result folder `dir` (`run` when it has none): what the
/// names beside it (its lock, its staging folder, its old result set
/// aside) are made of.
pub fn folder_name(dir: &Path) -> String {
    dir.file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_else(|| "run".into())
}

/// The lock file of the result folder `dir`.
pub fn lock_path(dir: &Path) -> PathBuf {
    dir.with_file_name(format!("{}.lock", folder_name(dir)))
}

/// Whether process `pid` is running (Linux: its `/proc` entry).
fn alive(pid: u32) -> bool {
    Path::new("/proc").join(pid.to_string()).exists()
}

/// Takes the lock of `dir` for this process (see the module docs): bad
/// input when another running harness holds it.
pub fn lock(dir: &Path) -> Result<(), HarnessError> {
    let path = lock_path(dir);
    let me = std::process::id();
    {
        let held = HELD.lock().unwrap_or_else(|e| e.into_inner());
        if held.contains(&path) {
            return Ok(());
        }
    }
    for _ in 0..2 {
        match fs::OpenOptions::new()
            .write(true)
            .create_new(true)
            .open(&path)
        {
            Ok(mut f) => {
                use std::io::Write as _;
                let _ = writeln!(f, "{me}");
                HELD.lock().unwrap_or_else(|e| e.into_inner()).push(path);
                return Ok(());
            }
            Err(e) if e.kind() == std::io::ErrorKind::AlreadyExists => {
                let pid = fs::read_to_string(&path)
                    .ok()
                    .and_then(|t| t.trim().parse::<u32>().ok());
                match pid {
                    Some(p) if p != me && alive(p) => {
                        return Err(HarnessError::input(format!(
                            "output directory {}: another harness run (process {p}) is writing it (lock {}); wait for it or choose another --out",
                            dir.display(),
                            path.display()
                        )));
                    }
                    // Stale (its process is gone) or unreadable: take it over.
                    _ => {
                        let _ = fs::remove_file(&path);
                    }
                }
            }
            Err(e) => {
                return Err(HarnessError::input(format!(
                    "output directory {}: cannot create the lock {}: {e}",
                    dir.display(),
                    path.display()
                )))
            }
        }
    }
    Err(HarnessError::input(format!(
        "output directory {}: cannot take the lock {}",
        dir.display(),
        path.display()
    )))
}

/// Releases every lock this process holds.
pub fn release_all() {
    let mut held = HELD.lock().unwrap_or_else(|e| e.into_inner());
    for p in held.drain(..) {
        let _ = fs::remove_file(p);
    }
}

/// Claims the result folder `dir` for `purpose` before a run: the name
/// renameable, the folder and its staging folder writable by this run
/// ([`may_write`]), and the lock taken. Errors are bad input naming `dir`.
pub fn claim(dir: &Path, purpose: Purpose) -> Result<(), HarnessError> {
    let bad =
        |why: String| HarnessError::input(format!("output directory {}: {why}", dir.display()));
    renameable(dir).map_err(bad)?;
    may_write(dir, purpose).map_err(bad)?;
    let stage = super::staging_dir(dir);
    may_write(&stage, purpose).map_err(|why| {
        HarnessError::input(format!(
            "output directory {}: its staging folder {} {why}",
            dir.display(),
            stage.display()
        ))
    })?;
    lock(dir)
}

/// A name beside `dir` that nothing uses, for moving the old result aside.
pub fn aside(dir: &Path) -> PathBuf {
    let name = folder_name(dir);
    let pid = std::process::id();
    let mut k = 0u32;
    loop {
        let p = dir.with_file_name(format!(".{name}.replaced-{pid}-{k}"));
        if fs::symlink_metadata(&p).is_err() {
            return p;
        }
        k += 1;
    }
}
