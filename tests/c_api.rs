//! The C API from C: compiles `tests/c/cage_build.c` as C99 with warnings as errors against
//! `include/cagecast.h` and the crate's static library, runs it (it checks the bad-input
//! statuses itself), and requires the cage it writes to equal the one `cagecast cage` writes:
//! the same faces, and positions equal to 1e-15 relative. Also: a host's load-time version
//! check refuses a library of another major or an older minor version, and the shared
//! library carries the versioned SONAME.

use cagecast::io::obj::{read_obj, PolygonMesh};
use std::path::{Path, PathBuf};
use std::process::Command;

const END_JOINTS: &str = "hand_l,hand_r,foot_l,foot_r,head";
const DENSITY: &str = "8,4,2";

fn manifest_dir() -> &'static Path {
    Path::new(env!("CARGO_MANIFEST_DIR"))
}

/// The crate's static library that cargo built for this test run: beside the test executable
/// in `target/<profile>/deps/` (a `cargo build` also copies it up to `target/<profile>/`).
fn static_library() -> PathBuf {
    let exe = std::env::current_exe().expect("test executable path");
    let deps = exe.parent().expect("deps directory");
    let candidates = [
        deps.join("libcagecast.a"),
        deps.parent()
            .expect("profile directory")
            .join("libcagecast.a"),
    ];
    let found = candidates.iter().find(|path| path.is_file());
    found.cloned().unwrap_or_else(|| {
        panic!("libcagecast.a not found in {candidates:?}; the crate's staticlib type builds it")
    })
}

/// The crate's shared library that cargo built for this test run (beside the static one).
fn shared_library() -> PathBuf {
    static_library().with_file_name("libcagecast.so")
}

/// Compiles and links C sources into `output` with the C compiler the `cc` crate picks.
fn compile_c_program(sources: &[PathBuf], output: &Path) {
    compile_c_program_with(sources, &manifest_dir().join("include"), output)
}

/// As [`compile_c_program`], with `cagecast.h` taken from `include`.
fn compile_c_program_with(sources: &[PathBuf], include: &Path, output: &Path) {
    let target = env!("CAGECAST_BUILD_TARGET");
    let compiler = cc::Build::new()
        .target(target)
        .host(target)
        .opt_level(1)
        .debug(false)
        .cargo_metadata(false)
        .cargo_warnings(false)
        .warnings_into_errors(true)
        .try_get_compiler()
        .expect("a C compiler");
    let mut command = compiler.to_command();
    command
        .args(["-std=c99", "-Wall", "-Wextra", "-Werror", "-pedantic"])
        .arg("-I")
        .arg(include)
        .args(sources)
        .arg(static_library())
        .args(["-lpthread", "-ldl", "-lm"])
        .arg("-o")
        .arg(output);
    let result = command.output().expect("run the C compiler");
    assert!(
        result.status.success(),
        "C compilation failed: {command:?}\n{}{}",
        String::from_utf8_lossy(&result.stdout),
        String::from_utf8_lossy(&result.stderr)
    );
}

fn run(command: &mut Command) -> String {
    let result = command.output().expect("start the program");
    let stdout = String::from_utf8_lossy(&result.stdout).into_owned();
    assert!(
        result.status.success(),
        "{command:?} failed:\n{stdout}{}",
        String::from_utf8_lossy(&result.stderr)
    );
    stdout
}

/// Same faces, and every coordinate equal to 1e-15 relative.
fn assert_same_cage(c_cage: &PolygonMesh, cli_cage: &PolygonMesh) {
    assert_eq!(
        c_cage.face_counts, cli_cage.face_counts,
        "face sizes differ"
    );
    assert_eq!(c_cage.face_indices, cli_cage.face_indices, "faces differ");
    assert_eq!(
        c_cage.positions.len(),
        cli_cage.positions.len(),
        "vertex counts differ"
    );
    for (vertex, (a, b)) in c_cage.positions.iter().zip(&cli_cage.positions).enumerate() {
        for (x, y) in a.to_array().into_iter().zip(b.to_array()) {
            assert!(
                (x - y).abs() <= 1e-15 * x.abs().max(y.abs()),
                "vertex {vertex}: C {a} vs CLI {b}"
            );
        }
    }
}

#[test]
fn c_program_builds_the_same_cage_as_the_cli() {
    let work = Path::new(env!("CARGO_TARGET_TMPDIR")).join("c_api");
    std::fs::create_dir_all(&work).expect("scratch directory");
    let program = work.join("cage_build");
    let c_dir = manifest_dir().join("tests/c");
    compile_c_program(
        &[c_dir.join("cage_build.c"), c_dir.join("sample_io.c")],
        &program,
    );

    let data = manifest_dir().join("data/makehuman");
    let (skin, skeleton) = (
        data.join("template.obj"),
        data.join("template.skeleton.json"),
    );
    let c_output = work.join("cage_from_c.obj");
    let report = run(Command::new(&program)
        .arg(&skin)
        .arg(&skeleton)
        .arg(&c_output));
    assert!(report.contains("all checks passed"), "{report}");

    let cli_output = work.join("cage_from_cli.obj");
    run(Command::new(env!("CARGO_BIN_EXE_cagecast"))
        .arg("cage")
        .arg("--skin")
        .arg(&skin)
        .arg("--skeleton")
        .arg(&skeleton)
        .args(["--end-joints", END_JOINTS, "--density", DENSITY, "-o"])
        .arg(&cli_output));

    let c_cage = read_obj(&c_output).expect("the C program's cage");
    let cli_cage = read_obj(&cli_output).expect("the CLI's cage");
    assert!(!c_cage.positions.is_empty());
    assert_same_cage(&c_cage, &cli_cage);
}

/// A copy of the header in `dir` whose version macros claim `major.minor` (the patch stays the
/// header's).
fn header_claiming(dir: &Path, major: u32, minor: u32) -> PathBuf {
    let header = std::fs::read_to_string(manifest_dir().join("include/cagecast.h")).unwrap();
    let claimed = header
        .replace(
            &format!(
                "#define CAGECAST_VERSION_MAJOR {}",
                env!("CARGO_PKG_VERSION_MAJOR")
            ),
            &format!("#define CAGECAST_VERSION_MAJOR {major}"),
        )
        .replace(
            &format!(
                "#define CAGECAST_VERSION_MINOR {}",
                env!("CARGO_PKG_VERSION_MINOR")
            ),
            &format!("#define CAGECAST_VERSION_MINOR {minor}"),
        );
    assert_ne!(claimed, header, "the version macros were found");
    std::fs::create_dir_all(dir).unwrap();
    std::fs::write(dir.join("cagecast.h"), claimed).unwrap();
    dir.to_path_buf()
}

#[test]
fn a_host_built_against_another_version_refuses_to_load() {
    let work = Path::new(env!("CARGO_TARGET_TMPDIR")).join("version_host");
    let source = [manifest_dir().join("tests/c/version_host.c")];
    let program = work.join("same");
    std::fs::create_dir_all(&work).unwrap();
    compile_c_program(&source, &program);
    let loaded = run(&mut Command::new(&program));
    assert!(loaded.contains(env!("CARGO_PKG_VERSION")), "{loaded}");

    let major: u32 = env!("CARGO_PKG_VERSION_MAJOR").parse().unwrap();
    let minor: u32 = env!("CARGO_PKG_VERSION_MINOR").parse().unwrap();
    for (name, (claimed_major, claimed_minor)) in [
        ("newer_minor", (major, minor + 1)),
        ("next_major", (major + 1, 0)),
    ] {
        let include = header_claiming(&work.join(name), claimed_major, claimed_minor);
        let program = work.join(format!("host_{name}"));
        compile_c_program_with(&source, &include, &program);
        let result = Command::new(&program).output().expect("run the host");
        let stderr = String::from_utf8_lossy(&result.stderr);
        assert_eq!(result.status.code(), Some(3), "{name}: {stderr}");
        let expected = format!(
            "the host was compiled against cagecast {claimed_major}.{claimed_minor}.{} but the loaded library is {}",
            env!("CARGO_PKG_VERSION_PATCH"),
            env!("CARGO_PKG_VERSION")
        );
        assert!(stderr.contains(&expected), "{name}: {stderr}");
    }
}

#[test]
fn the_shared_library_has_a_versioned_soname() {
    let output = Command::new("readelf")
        .arg("-d")
        .arg(shared_library())
        .output()
        .expect("readelf (binutils)");
    let dynamic = String::from_utf8_lossy(&output.stdout);
    let expected = format!("[libcagecast.so.{}]", env!("CARGO_PKG_VERSION_MAJOR"));
    assert!(
        dynamic
            .lines()
            .any(|l| l.contains("(SONAME)") && l.contains(&expected)),
        "{dynamic}"
    );
}
