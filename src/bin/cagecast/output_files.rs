//! Transactional output: a command's files are all written or none is.
//!
//! Before any work, [`check_outputs`] refuses output paths that name the same file twice or
//! name an input, and folders that are not folders. At the end, [`write_all`] writes every
//! file to a temporary name in its destination folder, and only when all of them are
//! written renames them into place (an existing file is kept aside until every rename has
//! succeeded and put back otherwise). On any failure the pre-existing files keep their
//! bytes and no new file, temporary or folder remains.

use std::ffi::OsString;
use std::path::{Path, PathBuf};

/// Refuses, before any work: two outputs that are one file, an output that is an input,
/// an output that is a folder, and an output folder that is a regular file or whose nearest
/// existing ancestor is not a folder.
pub fn check_outputs(outputs: &[PathBuf], inputs: &[PathBuf]) -> Result<(), String> {
    let mut seen: Vec<(PathBuf, &Path)> = Vec::new();
    for output in outputs {
        if output.is_dir() {
            return Err(format!(
                "{}: is a folder; an output file is expected",
                output.display()
            ));
        }
        check_folder(folder_of(output))?;
        let key = identity(output);
        if let Some((_, first)) = seen.iter().find(|(k, _)| *k == key) {
            return Err(format!(
                "outputs {} and {} are the same file",
                first.display(),
                output.display()
            ));
        }
        if let Some(input) = inputs.iter().find(|i| identity(i) == key) {
            return Err(format!(
                "output {} would overwrite the input {}",
                output.display(),
                input.display()
            ));
        }
        seen.push((key, output));
    }
    Ok(())
}

/// An output folder (for `-o OUTDIR`): a folder, or missing with a folder above it.
pub fn check_folder(folder: &Path) -> Result<(), String> {
    let mut existing = folder;
    loop {
        if existing.exists() {
            break;
        }
        match existing.parent() {
            Some(parent) if !parent.as_os_str().is_empty() => existing = parent,
            _ => return Ok(()),
        }
    }
    if existing.is_dir() {
        Ok(())
    } else {
        Err(format!(
            "{}: is not a folder, so no output can be written under it",
            existing.display()
        ))
    }
}

fn folder_of(path: &Path) -> &Path {
    match path.parent() {
        Some(p) if !p.as_os_str().is_empty() => p,
        _ => Path::new("."),
    }
}

/// The file a path names: its folder resolved (links, `..`) where it exists, plus its name.
fn identity(path: &Path) -> PathBuf {
    if let Ok(resolved) = path.canonicalize() {
        return resolved;
    }
    let folder = folder_of(path);
    let folder = folder
        .canonicalize()
        .unwrap_or_else(|_| std::path::absolute(folder).unwrap_or(folder.to_path_buf()));
    folder.join(path.file_name().unwrap_or_default())
}

fn sibling(path: &Path, suffix: &str) -> PathBuf {
    let mut name = OsString::from(".");
    name.push(path.file_name().unwrap_or_default());
    name.push(format!(".{}.{suffix}", std::process::id()));
    folder_of(path).join(name)
}

/// Writes every file, or none: see the module documentation.
pub fn write_all<T: AsRef<[u8]>>(files: &[(PathBuf, T)]) -> Result<(), String> {
    let created = create_folders(files)?;
    let result = stage(files).and_then(|staged| commit(files, &staged));
    if result.is_err() {
        created.iter().rev().for_each(|f| {
            let _ = std::fs::remove_dir(f);
        });
    }
    result
}

/// Creates missing destination folders; returns them, outermost first.
fn create_folders<T>(files: &[(PathBuf, T)]) -> Result<Vec<PathBuf>, String> {
    let mut created = Vec::new();
    for (path, _) in files {
        let mut missing = Vec::new();
        let mut folder = folder_of(path);
        while !folder.exists() {
            missing.push(folder.to_path_buf());
            folder = folder_of(folder);
        }
        for folder in missing.into_iter().rev() {
            if let Err(e) = std::fs::create_dir(&folder) {
                created.iter().rev().for_each(|f| {
                    let _ = std::fs::remove_dir(f);
                });
                return Err(format!("{}: {e}", folder.display()));
            }
            created.push(folder);
        }
    }
    Ok(created)
}

/// Writes each file's bytes to a temporary sibling; on a failure removes them all.
fn stage<T: AsRef<[u8]>>(files: &[(PathBuf, T)]) -> Result<Vec<PathBuf>, String> {
    let mut staged = Vec::new();
    for (path, bytes) in files {
        let temporary = sibling(path, "tmp");
        let written = std::fs::File::create(&temporary).and_then(|mut file| {
            std::io::Write::write_all(&mut file, bytes.as_ref())?;
            file.sync_all()
        });
        staged.push(temporary);
        if let Err(e) = written {
            staged.iter().for_each(|t| {
                let _ = std::fs::remove_file(t);
            });
            return Err(format!("{}: {e}", path.display()));
        }
    }
    Ok(staged)
}

/// Renames the staged files into place, keeping replaced files aside until all renames
/// succeeded; on a failure puts everything back.
fn commit<T>(files: &[(PathBuf, T)], staged: &[PathBuf]) -> Result<(), String> {
    let mut done: Vec<(&Path, Option<PathBuf>)> = Vec::new();
    for ((path, _), temporary) in files.iter().zip(staged) {
        let kept = sibling(path, "old");
        let step = (|| {
            let had = path.exists();
            if had {
                std::fs::rename(path, &kept)?;
            }
            if let Err(e) = std::fs::rename(temporary, path) {
                if had {
                    let _ = std::fs::rename(&kept, path);
                }
                return Err(e);
            }
            Ok(had.then_some(kept))
        })();
        match step {
            Ok(kept) => done.push((path, kept)),
            Err(e) => {
                for (path, kept) in done.into_iter().rev() {
                    match kept {
                        Some(kept) => drop(std::fs::rename(kept, path)),
                        None => drop(std::fs::remove_file(path)),
                    }
                }
                staged.iter().for_each(|t| {
                    let _ = std::fs::remove_file(t);
                });
                return Err(format!("{}: {e}", path.display()));
            }
        }
    }
    for (_, kept) in done {
        if let Some(kept) = kept {
            let _ = std::fs::remove_file(kept);
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn scratch(name: &str) -> PathBuf {
        let folder =
            std::env::temp_dir().join(format!("cagecast-out-{name}-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&folder);
        std::fs::create_dir_all(&folder).unwrap();
        folder
    }

    fn listing(folder: &Path) -> Vec<String> {
        let mut names: Vec<String> = std::fs::read_dir(folder)
            .unwrap()
            .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
            .collect();
        names.sort();
        names
    }

    #[test]
    fn a_failed_write_keeps_existing_bytes_and_leaves_no_stray_file() {
        let folder = scratch("fail");
        let existing = folder.join("cage.obj");
        std::fs::write(&existing, b"old cage").unwrap();
        let files = vec![
            (existing.clone(), b"new cage".to_vec()),
            (
                folder.join("missing/deeper/../x/report.json"),
                b"{}".to_vec(),
            ),
        ];
        std::fs::write(folder.join("missing"), b"a file, not a folder").unwrap();
        assert!(write_all(&files).is_err());
        assert_eq!(std::fs::read(&existing).unwrap(), b"old cage");
        assert_eq!(listing(&folder), vec!["cage.obj", "missing"]);
        std::fs::remove_dir_all(&folder).unwrap();
    }

    #[test]
    fn all_files_are_written_and_missing_folders_created() {
        let folder = scratch("ok");
        std::fs::write(folder.join("a.obj"), b"old").unwrap();
        let files = vec![
            (folder.join("a.obj"), "new a"),
            (folder.join("out/b.obj"), "new b"),
        ];
        write_all(&files).unwrap();
        assert_eq!(std::fs::read(folder.join("a.obj")).unwrap(), b"new a");
        assert_eq!(std::fs::read(folder.join("out/b.obj")).unwrap(), b"new b");
        assert_eq!(listing(&folder), vec!["a.obj", "out"]);
        assert_eq!(listing(&folder.join("out")), vec!["b.obj"]);
        std::fs::remove_dir_all(&folder).unwrap();
    }

    #[test]
    fn colliding_outputs_inputs_and_file_folders_are_refused_up_front() {
        let folder = scratch("check");
        let skin = folder.join("skin.obj");
        std::fs::write(&skin, b"v").unwrap();
        let report = folder.join("sub/../cage.obj");
        std::fs::create_dir(folder.join("sub")).unwrap();
        let error = check_outputs(&[folder.join("cage.obj"), report], &[]).unwrap_err();
        assert!(error.contains("are the same file"), "{error}");
        let error =
            check_outputs(std::slice::from_ref(&skin), std::slice::from_ref(&skin)).unwrap_err();
        assert!(error.contains("would overwrite the input"), "{error}");
        let error = check_folder(&skin.join("out")).unwrap_err();
        assert!(error.contains("is not a folder"), "{error}");
        check_folder(&folder.join("new/deeper")).unwrap();
        std::fs::remove_dir_all(&folder).unwrap();
    }
}
