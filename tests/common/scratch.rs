//! Scratch folders of the command-line tests.

use std::path::PathBuf;

/// An empty folder `cagecast-NAME-PID` in the system's temporary folder (emptied first if a
/// run before left it), so tests running side by side and earlier runs do not meet.
pub fn scratch_folder(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("cagecast-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}
