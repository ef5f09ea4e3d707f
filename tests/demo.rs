//! `cagecast demo` on a reduced set (one character, a coarse cage, one value per density
//! parameter; the cages are repaired as in the full run): every picture is written at its size, the page shows every picture, a second
//! run draws the same bytes. Heavy (it retargets the 62k-vertex muscle pack): skipped in
//! debug builds; `cargo test --release --test demo` (tests/run_all.sh) runs it.

use std::path::{Path, PathBuf};
use std::process::Command;

fn scratch(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("cagecast-demo-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    dir
}

fn run_demo(output: &Path, sweep_steps: &str) -> String {
    let out = Command::new(env!("CARGO_BIN_EXE_cagecast"))
        .args([
            "demo",
            "--quiet",
            "--characters",
            "fat",
            "--density",
            "4,2,1",
            "--sweep-steps",
            sweep_steps,
            "-o",
        ])
        .arg(output)
        .output()
        .unwrap();
    let stdout = String::from_utf8_lossy(&out.stdout).into_owned();
    assert!(
        out.status.success(),
        "demo failed: {}\n{stdout}",
        String::from_utf8_lossy(&out.stderr)
    );
    assert!(
        out.stderr.is_empty(),
        "--quiet still wrote progress: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    stdout
}

/// Width and height from a PNG's IHDR chunk.
fn png_size(bytes: &[u8]) -> (u32, u32) {
    assert_eq!(&bytes[..8], b"\x89PNG\r\n\x1a\n", "not a PNG");
    assert_eq!(&bytes[12..16], b"IHDR");
    let word = |at: usize| u32::from_be_bytes(bytes[at..at + 4].try_into().unwrap());
    (word(16), word(20))
}

fn pictures_in(dir: &Path) -> Vec<String> {
    let mut files: Vec<String> = std::fs::read_dir(dir.join("pictures"))
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    files.sort();
    files
}

#[test]
#[cfg_attr(debug_assertions, ignore = "heavy: run with cargo test --release")]
fn demo_writes_every_picture_and_a_page_that_shows_them() {
    let first = scratch("first");
    let stdout = run_demo(&first, "1");
    for heading in [
        "Cages: construction and repair",
        "Fit of the mapped template skin",
        "Cage density sweep",
    ] {
        assert!(
            stdout.contains(heading),
            "the '{heading}' table is missing:\n{stdout}"
        );
    }
    assert!(
        stdout.contains(&format!("wrote {}", first.join("index.html").display())),
        "{stdout}"
    );
    for file in [
        "template_cage.obj",
        "target_cage.obj",
        "mapped_skin.obj",
        "template_muscles.obj",
    ] {
        assert!(first.join("fat").join(file).is_file(), "fat/{file} missing");
    }

    let expected = [
        ("density.png", (900, 560)),
        ("density_truth.png", (900, 560)),
        ("fat_cage.png", (896, 872)),
        ("fat_fit.png", (1316, 872)),
        ("fat_muscles.png", (896, 872)),
        ("repair_pelvis.png", (1076, 572)),
        ("repair_shoulder.png", (1076, 572)),
        ("template_cage.png", (896, 872)),
        ("template_muscles.png", (896, 872)),
    ];
    let names: Vec<&str> = expected.iter().map(|e| e.0).collect();
    assert_eq!(pictures_in(&first), names);
    for (file, size) in expected {
        let bytes = std::fs::read(first.join("pictures").join(file)).unwrap();
        assert_eq!(png_size(&bytes), size, "{file}");
    }

    let page = std::fs::read_to_string(first.join("index.html")).unwrap();
    for file in pictures_in(&first) {
        assert!(
            page.contains(&format!("src=\"pictures/{file}\"")),
            "index.html does not show {file}"
        );
    }
    let shown = page.matches("<img src=\"pictures/").count();
    assert_eq!(
        shown,
        expected.len(),
        "index.html shows a picture that was not written"
    );
    assert!(!page.contains("<script"));

    // A second run (no sweep) draws the same pictures to the same bytes.
    let second = scratch("second");
    run_demo(&second, "0");
    let again = pictures_in(&second);
    assert_eq!(
        again,
        names
            .iter()
            .filter(|n| !n.starts_with("density"))
            .map(|n| n.to_string())
            .collect::<Vec<_>>()
    );
    for file in again {
        let (a, b) = (
            std::fs::read(first.join("pictures").join(&file)).unwrap(),
            std::fs::read(second.join("pictures").join(&file)).unwrap(),
        );
        assert!(a == b, "{file} differs between two runs");
    }
    let page = std::fs::read_to_string(second.join("index.html")).unwrap();
    assert!(
        !page.contains("density.png") && !page.contains("Cage density sweep"),
        "no sweep, no sweep on the page"
    );
    let _ = std::fs::remove_dir_all(&first);
    let _ = std::fs::remove_dir_all(&second);
}

#[test]
fn unknown_characters_are_refused_before_any_work() {
    let dir = scratch("unknown");
    let out = Command::new(env!("CARGO_BIN_EXE_cagecast"))
        .args(["demo", "--quiet", "--characters", "fat,dragon", "-o"])
        .arg(&dir)
        .output()
        .unwrap();
    assert!(!out.status.success());
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(
        stderr.contains("'dragon' is not one of muscular, fat, chubby, slim_female"),
        "{stderr}"
    );
    assert!(!dir.exists(), "wrote output for a refused run");
}
