//! The README's "Use from C and C++" C program, compiled exactly as printed (C99, warnings as
//! errors) against `include/cagecast.h` and the crate's static library, and run.

use std::path::Path;
use std::process::Command;

/// The fenced block of `language` in the README section `heading`.
fn readme_block(heading: &str, language: &str) -> String {
    let readme = std::fs::read_to_string(Path::new(env!("CARGO_MANIFEST_DIR")).join("README.md"))
        .expect("README.md");
    let section = &readme[readme.find(heading).expect("the section")..];
    let fence = format!("```{language}\n");
    let start = section.find(&fence).expect("the code block") + fence.len();
    let length = section[start..].find("```\n").expect("the block's end");
    section[start..start + length].to_string()
}

#[test]
fn the_readme_c_example_compiles_and_runs_as_printed() {
    let program = readme_block("## Use from C and C++", "c");
    let cmake = readme_block("## Use from C and C++", "cmake");
    assert!(
        cmake.contains("find_package(cagecast 1.0 CONFIG REQUIRED)"),
        "{cmake}"
    );
    assert!(cmake.contains("cagecast::cagecast"), "{cmake}");
    let work = Path::new(env!("CARGO_TARGET_TMPDIR")).join("readme_example");
    std::fs::create_dir_all(&work).unwrap();
    let source = work.join("main.c");
    std::fs::write(&source, &program).unwrap();
    let exe = std::env::current_exe().unwrap();
    let deps = exe.parent().unwrap();
    let library = [
        deps.join("libcagecast.a"),
        deps.parent().unwrap().join("libcagecast.a"),
    ]
    .into_iter()
    .find(|p| p.is_file())
    .expect("libcagecast.a");
    let target = env!("CAGECAST_BUILD_TARGET");
    let compiler = cc::Build::new()
        .target(target)
        .host(target)
        .opt_level(1)
        .cargo_metadata(false)
        .try_get_compiler()
        .expect("a C compiler");
    let output = work.join("cage_example");
    let mut command = compiler.to_command();
    command
        .args(["-std=c99", "-Wall", "-Wextra", "-Werror", "-pedantic", "-I"])
        .arg(Path::new(env!("CARGO_MANIFEST_DIR")).join("include"))
        .arg(&source)
        .arg(&library)
        .args(["-lpthread", "-ldl", "-lm", "-o"])
        .arg(&output);
    let built = command.output().expect("run the C compiler");
    assert!(
        built.status.success(),
        "{}",
        String::from_utf8_lossy(&built.stderr)
    );
    let ran = Command::new(&output).output().expect("run the example");
    let stdout = String::from_utf8_lossy(&ran.stdout);
    assert!(
        ran.status.success(),
        "{stdout}{}",
        String::from_utf8_lossy(&ran.stderr)
    );
    assert!(
        stdout.contains("(0.2, 0.2, 0.2) -> (0.400, 0.400, 0.400)"),
        "a linear map of the cage moves the point linearly: {stdout}"
    );
}
