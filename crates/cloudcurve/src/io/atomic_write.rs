//! [`write_atomic`]: temporary file in the target's directory, then a rename.

use std::fs::{self, File, OpenOptions};
use std::io::{self, BufWriter, Write};
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::{Mutex, MutexGuard, PoisonError};

use crate::Error;

/// Distinguishes temporary files of one process (several threads may write at once).
static COUNTER: AtomicUsize = AtomicUsize::new(0);

/// The temporary files of this process that exist and are neither renamed into place nor
/// removed yet. Its lock is held while one is created (and registered), while a set of
/// renames runs, and forever after [`stop_writes`].
static PENDING: Mutex<Vec<PathBuf>> = Mutex::new(Vec::new());

fn pending() -> MutexGuard<'static, Vec<PathBuf>> {
    PENDING.lock().unwrap_or_else(PoisonError::into_inner)
}

fn unregister(pending: &mut Vec<PathBuf>, path: &Path) {
    if let Some(i) = pending.iter().position(|p| p == path) {
        pending.swap_remove(i);
    }
}

/// Removes every temporary file that [`write_atomic`] and [`write_files_atomic`] of this
/// process have created and not yet renamed, and stops them for good: from then on, a
/// write that would create a temporary file or rename one waits forever.
///
/// For a handler of SIGINT/SIGTERM that is about to end the process, so that an
/// interrupted run leaves neither a temporary file nor part of its outputs behind. If the
/// renames of a [`write_files_atomic`] are under way, this waits until all of them are done
/// (they take microseconds), so the outputs are then all new. Returns once the files are
/// removed; the caller then ends the process.
pub fn stop_writes() {
    let mut pending = pending();
    for path in pending.drain(..) {
        let _ = fs::remove_file(&path);
    }
    // Keep the lock until the process ends.
    std::mem::forget(pending);
}

/// Removes the temporary file when dropped, unless it was renamed into place; this also
/// covers a panic inside the caller's closure.
struct TempGuard {
    path: PathBuf,
    armed: bool,
}

impl Drop for TempGuard {
    fn drop(&mut self) {
        if self.armed {
            let mut pending = pending();
            let _ = fs::remove_file(&self.path);
            unregister(&mut pending, &self.path);
        }
    }
}

/// Writes a file atomically: `write` fills a temporary file in the same directory, which is
/// then flushed, synced and renamed over `path`.
///
/// Readers of `path` see the old content or the new one, never a part. The temporary file is
/// `.NAME.PID.N.tmp` beside the target (same file system, so the rename is atomic), opened
/// with `create_new` so it never clobbers another file. Output goes through a
/// [`BufWriter`], so `write` can emit many small pieces. On Unix the directory is synced
/// after the rename, best effort. The new file gets default permissions, not those of the
/// file it replaces.
///
/// # Errors
/// [`Error::Write`] naming `path` when the directory does not exist or is not writable,
/// when `path` has no file name, when `write` returns an error, or when flushing, syncing or
/// renaming fails. In every error case (and when `write` panics) the temporary file is
/// removed and `path` is left as it was.
pub fn write_atomic(
    path: &Path,
    write: impl FnOnce(&mut dyn Write) -> io::Result<()>,
) -> Result<(), Error> {
    commit_all(vec![stage(path, write)?])
}

/// Writes several files so that a failure leaves none of them changed: every file is first
/// written completely to its temporary file (as in [`write_atomic`]), and only when all of
/// them are ready are they renamed into place, in order.
///
/// Use it for the outputs of one run, so that an unwritable last output does not leave the
/// first ones behind as a half-done result.
///
/// # Errors
/// As [`write_atomic`], naming the path that failed. When writing any temporary file fails
/// (a missing or unwritable directory, a target that is a directory, a full disk), all of
/// them are removed and no target is touched. A rename failing after others succeeded
/// (rare: every check has passed by then) leaves the earlier targets replaced.
///
/// # Interruption
/// A process that ends by a signal while writing leaves its temporary files behind unless
/// its handler calls [`stop_writes`] first (the `cloudcurve` command does, for SIGINT,
/// SIGTERM and SIGHUP). A target is never seen half-written either way.
pub fn write_files_atomic<P: AsRef<Path>, B: AsRef<[u8]>>(files: &[(P, B)]) -> Result<(), Error> {
    let staged = files
        .iter()
        .map(|(path, bytes)| stage(path.as_ref(), |w| w.write_all(bytes.as_ref())))
        .collect::<Result<Vec<_>, _>>()?;
    commit_all(staged)
}

/// Renames every staged file into place, in order, under the lock of [`PENDING`] (so that
/// [`stop_writes`] sees either none or all of them renamed); then syncs the directories.
/// On a failed rename the rest are not renamed, and their temporaries are removed.
fn commit_all(staged: Vec<Staged>) -> Result<(), Error> {
    let mut result = Ok(());
    let mut left = Vec::new();
    let mut dirs: Vec<PathBuf> = Vec::new();
    {
        let mut pending = pending();
        let mut files = staged.into_iter();
        for mut file in files.by_ref() {
            if let Err(e) = fs::rename(&file.guard.path, &file.target) {
                result = Err(write_error(&file.target, e));
                left.push(file);
                break;
            }
            file.guard.armed = false;
            unregister(&mut pending, &file.guard.path);
            if !dirs.contains(&file.dir) {
                dirs.push(file.dir.clone());
            }
        }
        left.extend(files);
    }
    // Dropped outside the lock: each removes its temporary file.
    drop(left);
    #[cfg(unix)]
    for dir in &dirs {
        if let Ok(d) = File::open(dir) {
            let _ = d.sync_all();
        }
    }
    result
}

/// A complete, synced temporary file waiting to be renamed over its target.
struct Staged {
    guard: TempGuard,
    target: PathBuf,
    dir: PathBuf,
}

fn write_error(path: &Path, error: io::Error) -> Error {
    Error::Write {
        path: path.display().to_string(),
        error,
    }
}

/// Writes the temporary file of `path` and syncs it.
fn stage(
    path: &Path,
    write: impl FnOnce(&mut dyn Write) -> io::Result<()>,
) -> Result<Staged, Error> {
    let fail = |error: io::Error| write_error(path, error);
    let Some(name) = path.file_name() else {
        return Err(fail(io::Error::new(
            io::ErrorKind::InvalidInput,
            "the path has no file name",
        )));
    };
    let dir = match path.parent() {
        Some(d) if !d.as_os_str().is_empty() => d,
        _ => Path::new("."),
    };
    // Found now rather than by the rename, so that no other output of the set is renamed.
    if fs::metadata(path).is_ok_and(|m| m.is_dir()) {
        return Err(fail(io::Error::new(
            io::ErrorKind::IsADirectory,
            "it is a directory",
        )));
    }
    let (file, guard) = create_temp(dir, &name.to_string_lossy())
        .map_err(|e| explain_dir_error(dir, e))
        .map_err(fail)?;
    let mut out = BufWriter::new(file);
    write(&mut out).map_err(fail)?;
    let file = out.into_inner().map_err(|e| fail(e.into_error()))?;
    file.sync_all().map_err(fail)?;
    drop(file);
    Ok(Staged {
        guard,
        target: path.to_path_buf(),
        dir: dir.to_path_buf(),
    })
}

/// Says what is wrong with the output directory `dir` when a file cannot be created in it
/// because it is missing or is not a directory; other errors pass through.
fn explain_dir_error(dir: &Path, e: io::Error) -> io::Error {
    let what = match e.kind() {
        io::ErrorKind::NotFound => "does not exist",
        io::ErrorKind::NotADirectory => "is not a directory",
        _ => return e,
    };
    io::Error::new(
        e.kind(),
        format!("the output directory {} {what}", dir.display()),
    )
}

/// Creates a new temporary file in `dir` for the target `name`.
fn create_temp(dir: &Path, name: &str) -> io::Result<(File, TempGuard)> {
    let pid = std::process::id();
    let mut last = None;
    // A stale file of a crashed run with our pid is skipped by trying the next number.
    for _ in 0..16 {
        let n = COUNTER.fetch_add(1, Ordering::Relaxed);
        let path = dir.join(format!(".{name}.{pid}.{n}.tmp"));
        // Created and registered under the lock, so that `stop_writes` removes every
        // temporary file that exists.
        let mut pending = pending();
        match OpenOptions::new().write(true).create_new(true).open(&path) {
            Ok(file) => {
                pending.push(path.clone());
                return Ok((file, TempGuard { path, armed: true }));
            }
            Err(e) if e.kind() == io::ErrorKind::AlreadyExists => last = Some(e),
            Err(e) => return Err(e),
        }
    }
    Err(last.unwrap_or_else(|| io::Error::other("no free temporary file name")))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn temp_dir(name: &str) -> PathBuf {
        let dir =
            std::env::temp_dir().join(format!("cloudcurve-atomic-{name}-{}", std::process::id()));
        let _ = fs::remove_dir_all(&dir);
        fs::create_dir_all(&dir).unwrap();
        dir
    }

    fn entries(dir: &Path) -> Vec<String> {
        let mut names: Vec<String> = fs::read_dir(dir)
            .unwrap()
            .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
            .collect();
        names.sort();
        names
    }

    #[test]
    fn several_files_are_all_written_or_none() {
        let dir = temp_dir("all");
        let (a, b) = (dir.join("a.txt"), dir.join("b.txt"));
        write_files_atomic(&[(&a, "1"), (&b, "2")]).unwrap();
        assert_eq!(entries(&dir), ["a.txt", "b.txt"]);
        fs::remove_file(&b).unwrap();
        let e = write_files_atomic(&[(a.clone(), "new"), (dir.join("no/c.txt"), "3")]).unwrap_err();
        assert!(e.to_string().contains("does not exist"), "{e}");
        assert_eq!(entries(&dir), ["a.txt"]);
        assert_eq!(fs::read_to_string(&a).unwrap(), "1");
        fs::remove_dir_all(&dir).unwrap();
    }

    #[test]
    fn writes_and_replaces_the_target() {
        let dir = temp_dir("ok");
        let path = dir.join("out.txt");
        write_atomic(&path, |w| w.write_all(b"first")).unwrap();
        assert_eq!(fs::read_to_string(&path).unwrap(), "first");
        write_atomic(&path, |w| {
            for i in 0..1000 {
                write!(w, "{i} ")?;
            }
            Ok(())
        })
        .unwrap();
        assert!(fs::read_to_string(&path).unwrap().ends_with("998 999 "));
        assert_eq!(entries(&dir), ["out.txt"]);
        fs::remove_dir_all(&dir).unwrap();
    }

    #[test]
    fn failure_mid_write_leaves_no_file_and_no_temp_file() {
        let dir = temp_dir("fail");
        let path = dir.join("out.json");
        let e = write_atomic(&path, |w| {
            w.write_all(b"half of it")?;
            Err(io::Error::other("disk on fire"))
        })
        .unwrap_err();
        assert_eq!(
            e.to_string(),
            format!("cannot write {}: disk on fire", path.display())
        );
        assert!(entries(&dir).is_empty());
        fs::remove_dir_all(&dir).unwrap();
    }

    #[test]
    fn failure_keeps_the_old_target() {
        let dir = temp_dir("keep");
        let path = dir.join("out.txt");
        fs::write(&path, "old").unwrap();
        let _ = write_atomic(&path, |w| {
            w.write_all(&[b'x'; 100_000])?;
            Err(io::Error::other("stop"))
        })
        .unwrap_err();
        assert_eq!(fs::read_to_string(&path).unwrap(), "old");
        assert_eq!(entries(&dir), ["out.txt"]);
        fs::remove_dir_all(&dir).unwrap();
    }

    #[test]
    fn panic_in_the_closure_removes_the_temp_file() {
        let dir = temp_dir("panic");
        let path = dir.join("out.txt");
        let result = std::panic::catch_unwind(|| {
            let _ = write_atomic(&path, |w| {
                w.write_all(b"x")?;
                panic!("writer bug")
            });
        });
        assert!(result.is_err());
        assert!(entries(&dir).is_empty());
        fs::remove_dir_all(&dir).unwrap();
    }

    #[test]
    fn missing_directory_names_the_path() {
        let dir = temp_dir("missing");
        let path = dir.join("no/such/dir/out.txt");
        let e = write_atomic(&path, |w| w.write_all(b"x")).unwrap_err();
        let Error::Write { path: named, .. } = &e else {
            panic!("{e:?}");
        };
        assert_eq!(named, &path.display().to_string());
        assert!(e
            .to_string()
            .starts_with(&format!("cannot write {}: ", path.display())));
        fs::remove_dir_all(&dir).unwrap();
    }

    #[test]
    fn directory_as_target_fails_and_cleans_up() {
        let dir = temp_dir("isdir");
        let target = dir.join("sub");
        fs::create_dir(&target).unwrap();
        fs::write(target.join("keep"), "k").unwrap();
        assert!(write_atomic(&target, |w| w.write_all(b"x")).is_err());
        assert_eq!(entries(&dir), ["sub"]);
        fs::remove_dir_all(&dir).unwrap();
    }

    #[test]
    fn a_directory_among_the_targets_fails_before_any_rename() {
        let dir = temp_dir("dirset");
        fs::create_dir(dir.join("fig.svg")).unwrap();
        let e = write_files_atomic(&[(dir.join("out.json"), "1"), (dir.join("fig.svg"), "2")])
            .unwrap_err();
        assert_eq!(
            e.to_string(),
            format!(
                "cannot write {}: it is a directory",
                dir.join("fig.svg").display()
            )
        );
        assert_eq!(entries(&dir), ["fig.svg"]);
        fs::remove_dir_all(&dir).unwrap();
    }

    #[test]
    fn path_without_file_name_is_an_error() {
        let e = write_atomic(Path::new("/"), |w| w.write_all(b"x")).unwrap_err();
        assert!(matches!(e, Error::Write { .. }), "{e:?}");
    }
}
