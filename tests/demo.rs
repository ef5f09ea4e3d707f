//! `cagecast demo` on a reduced set (one character, a coarse cage, one value per density
//! parameter; the cages are repaired as in the full run): every picture is written at its
//! size, the page shows every picture, the tables fit 120 columns, the heat map's colour range
//! is the fit table's maximum, piped progress lines say where in the run they are, and a
//! second run draws the same bytes. Heavy (it retargets the 62k-vertex muscle pack): skipped
//! in debug builds; `cargo test --release --test demo` (tests/run_all.sh) runs it.

use std::path::{Path, PathBuf};
use std::process::Command;

fn scratch(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("cagecast-demo-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    dir
}

/// Runs the reduced demo into `output`; returns its stdout and stderr. With `quiet`, stderr
/// must stay empty.
fn run_demo(output: &Path, sweep_steps: &str, quiet: bool) -> (String, String) {
    let mut command = Command::new(env!("CARGO_BIN_EXE_cagecast"));
    command.args([
        "demo",
        "--characters",
        "fat",
        "--density",
        "4,2,1",
        "--sweep-steps",
        sweep_steps,
        "-o",
    ]);
    command.arg(output);
    if quiet {
        command.arg("--quiet");
    }
    let out = command.output().unwrap();
    let stdout = String::from_utf8_lossy(&out.stdout).into_owned();
    let stderr = String::from_utf8_lossy(&out.stderr).into_owned();
    assert!(out.status.success(), "demo failed: {stderr}\n{stdout}");
    assert!(
        !quiet || stderr.is_empty(),
        "--quiet still wrote progress: {stderr}"
    );
    (stdout, stderr)
}

/// The cells of the row of `character` in the table titled `title` in the demo's text.
fn table_row<'a>(stdout: &'a str, title: &str, character: &str) -> Vec<&'a str> {
    let table = &stdout[stdout
        .find(title)
        .unwrap_or_else(|| panic!("no '{title}' table"))..];
    let row = table
        .lines()
        .find(|line| line.split_whitespace().next() == Some(character))
        .unwrap_or_else(|| panic!("no row for {character} in '{title}'"));
    row.split_whitespace().collect()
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
    let (stdout, _) = run_demo(&first, "1", true);
    for line in stdout.lines() {
        assert!(
            line.chars().count() <= 120,
            "{} columns: {line}",
            line.chars().count()
        );
    }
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
        ("fat_muscles.png", (1382, 872)),
        ("repair_pelvis.png", (1076, 572)),
        ("repair_shoulder.png", (1076, 572)),
        ("template_cage.png", (896, 872)),
        ("template_muscles.png", (1382, 872)),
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

    // The heat map's colour range is the fit table's maximum, in the table's own digits.
    let fit = table_row(&stdout, "Fit of the mapped template skin", "fat");
    let max_percent = fit[3];
    assert!(
        stdout.contains(&format!(
            "one colour range for every character, 0 to {max_percent}% of the diagonal"
        )),
        "{stdout}"
    );
    assert!(
        page.contains(&format!(
            "Colour range 0 to {max_percent}% of the diagonal for every character"
        )),
        "the fat_fit.png caption does not give the table's max {max_percent}%"
    );

    // The whole skin's fit sits beside the region's, from the same samples and more: its max
    // is at least the region's.
    assert!(
        stdout.contains("whole mean %  whole max %"),
        "no whole-skin columns beside the region's: {stdout}"
    );
    let figures: Vec<f64> = fit[2..6].iter().map(|c| c.parse().unwrap()).collect();
    let (mean, max, whole_mean, whole_max) = (figures[0], figures[1], figures[2], figures[3]);
    assert!(
        whole_max >= max && whole_mean > 0.0 && whole_mean < whole_max,
        "whole skin mean {whole_mean}% max {whole_max}% beside the region's {mean}% / {max}%"
    );

    // The muscle picture marks the muscle vertices the table counts as outside the skin.
    let inside: f64 = fit[10].parse().unwrap();
    let caption = page
        .split("<figcaption>")
        .find(|c| c.starts_with("The template's muscles retargeted into fat"))
        .expect("the fat muscles picture's caption");
    let share = caption
        .split_once("outside the skin: ")
        .and_then(|(_, rest)| rest.split_once(" v ("))
        .and_then(|(_, rest)| rest.split_once("%)"))
        .map(|(share, _)| share.parse::<f64>().unwrap())
        .unwrap_or_else(|| panic!("no count of outside vertices: {caption}"));
    assert!(
        (share - (100.0 - inside)).abs() <= 0.011,
        "the picture marks {share}% outside, the table says {inside}% inside"
    );

    // A second run (no sweep, progress piped) draws the same pictures to the same bytes and
    // says on each progress line which of the run's stages it is about.
    let second = scratch("second");
    let (_, progress) = run_demo(&second, "0", false);
    let stages = ["load", "template", "fat", "pictures"];
    for line in progress.lines() {
        let (position, rest) = line
            .strip_prefix('[')
            .and_then(|l| l.split_once("] "))
            .unwrap_or_else(|| panic!("no [k/N] position: {line}"));
        let (k, total) = position.split_once('/').unwrap();
        let k: usize = k.parse().unwrap();
        assert_eq!(total, stages.len().to_string(), "{line}");
        assert!(
            rest.starts_with(stages[k - 1]),
            "stage {k} is {}: {line}",
            stages[k - 1]
        );
    }
    assert!(
        progress.contains("[3/4] fat: repair done in "),
        "{progress}"
    );
    assert!(
        progress.contains("[4/4] pictures finished in ")
            && progress.contains("(4 of 4 stages done, "),
        "{progress}"
    );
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
