//! What every module of the integration tests needs: the `cloudcurve` binary, scratch
//! directories and the sample cloud.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};
use std::sync::atomic::{AtomicUsize, Ordering};

/// A scratch directory removed when dropped (ripgrep's `Dir`).
pub struct Dir(PathBuf);

/// Numbers the scratch directories of this process, so that two tests never share one.
static NEXT_DIR: AtomicUsize = AtomicUsize::new(0);

impl Dir {
    /// A new empty directory under the system's temporary directory, named after `name`.
    pub fn new(name: &str) -> Dir {
        let n = NEXT_DIR.fetch_add(1, Ordering::Relaxed);
        let p =
            std::env::temp_dir().join(format!("cloudcurve-cli-{name}-{}-{n}", std::process::id()));
        let _ = std::fs::remove_dir_all(&p);
        std::fs::create_dir_all(&p).unwrap();
        Dir(p)
    }

    /// The directory itself.
    pub fn root(&self) -> &Path {
        &self.0
    }

    /// The path of `f` in the directory.
    pub fn path(&self, f: &str) -> PathBuf {
        self.0.join(f)
    }

    /// Writes `bytes` to `f` in the directory; returns its path.
    pub fn write(&self, f: &str, bytes: impl AsRef<[u8]>) -> PathBuf {
        let p = self.path(f);
        std::fs::write(&p, bytes).unwrap();
        p
    }

    /// The bytes of `f`.
    pub fn read(&self, f: &str) -> Vec<u8> {
        std::fs::read(self.path(f)).unwrap()
    }

    /// The text of `f`.
    pub fn text(&self, f: &str) -> String {
        std::fs::read_to_string(self.path(f)).unwrap()
    }

    /// `f` parsed as JSON.
    pub fn json(&self, f: &str) -> serde_json::Value {
        serde_json::from_str(&self.text(f)).unwrap()
    }

    /// The names in the directory, sorted.
    pub fn entries(&self) -> Vec<String> {
        let mut names: Vec<String> = std::fs::read_dir(&self.0)
            .unwrap()
            .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
            .collect();
        names.sort();
        names
    }
}

impl Drop for Dir {
    fn drop(&mut self) {
        let _ = std::fs::remove_dir_all(&self.0);
    }
}

/// The `cloudcurve` binary built for these tests.
pub fn command() -> Command {
    Command::new(env!("CARGO_BIN_EXE_cloudcurve"))
}

/// Runs `cloudcurve args` in `cwd` and waits for it.
pub fn cloudcurve(args: &[&str], cwd: &Path) -> Output {
    command().args(args).current_dir(cwd).output().unwrap()
}

/// Standard error of a run, as text.
pub fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

/// The sample cloud of the repository, `data/spiral.xyz` (1000 2D points).
pub fn sample_cloud() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../../data/spiral.xyz")
}
