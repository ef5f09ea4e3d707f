//! Scratch folders and runs of the `cagecast` command line, for the command-line tests.

#![allow(dead_code)] // each test crate uses a part

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

/// An empty folder `cagecast-NAME-PID` in the system's temporary folder (emptied first if a
/// run before left it), so tests running side by side and earlier runs do not meet.
pub fn scratch_folder(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("cagecast-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

/// `cagecast cage --repair --density 8,8,4 --envelope ENVELOPE EXTRA...` on `skin` and
/// `skeleton`, writing the cage to `output` and the report to `report`.
pub fn repaired_cage(
    skin: &Path,
    skeleton: &Path,
    envelope: &str,
    extra: &[&str],
    output: &Path,
    report: &Path,
) -> Output {
    Command::new(env!("CARGO_BIN_EXE_cagecast"))
        .args(["cage", "--repair", "--density", "8,8,4"])
        .args(["--envelope", envelope])
        .args(extra)
        .arg("--skin")
        .arg(skin)
        .arg("--skeleton")
        .arg(skeleton)
        .arg("-o")
        .arg(output)
        .arg("--report")
        .arg(report)
        .output()
        .unwrap()
}
