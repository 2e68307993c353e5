//! Helpers of the tests that run the binary.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

pub fn bin() -> Command {
    Command::new(env!("CARGO_BIN_EXE_ptt-sph"))
}

/// An empty path under the target folder's scratch space (removed if it was there).
pub fn scratch(name: &str) -> PathBuf {
    let dir = Path::new(env!("CARGO_TARGET_TMPDIR")).join(name);
    let _ = std::fs::remove_dir_all(&dir);
    dir
}

pub fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

/// The virtual environment `scripts/test.sh` makes, whose tools the tests use before PATH's.
const VENV_BIN: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/target/venv/bin");

/// The tool `name` from scripts/test.sh's virtual environment or PATH; a test without it fails,
/// saying how to install it.
#[allow(dead_code)]
pub fn tool(name: &str) -> PathBuf {
    let own = Path::new(VENV_BIN).join(name);
    if own.is_file() {
        return own;
    }
    let found = Command::new("sh").args(["-c", &format!("command -v {name}")]).output();
    match found {
        Ok(o) if o.status.success() => PathBuf::from(String::from_utf8_lossy(&o.stdout).trim()),
        _ => panic!(
            "{name} is not installed: run the tests with scripts/test.sh, which installs it \
             (as root: the Debian packages; always: the Python packages into target/venv)"
        ),
    }
}

/// PATH with the folder of the `ptt-sph` under test first, for tools that call it (Snakemake).
#[allow(dead_code)]
pub fn path_with_binary() -> String {
    let bin = Path::new(env!("CARGO_BIN_EXE_ptt-sph")).parent().unwrap().display().to_string();
    format!("{bin}:{VENV_BIN}:{}", std::env::var("PATH").unwrap_or_default())
}
