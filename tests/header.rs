//! The checked-in C header must equal a fresh cbindgen run, and its version macros must match
//! Cargo.toml. Regenerate with `CAGECAST_BLESS=1 cargo test --test header`.

use std::path::Path;

fn generated_header() -> String {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let config = cbindgen::Config::from_file(root.join("cbindgen.toml")).expect("cbindgen.toml");
    let mut bytes = Vec::new();
    cbindgen::Builder::new()
        .with_crate(root)
        .with_config(config)
        .generate()
        .expect("cbindgen runs on src/ffi")
        .write(&mut bytes);
    String::from_utf8(bytes).expect("UTF-8 header")
}

#[test]
fn checked_in_header_matches_cbindgen() {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("include/cagecast.h");
    let fresh = generated_header();
    if std::env::var_os("CAGECAST_BLESS").is_some() {
        std::fs::write(&path, &fresh).expect("write include/cagecast.h");
    }
    let checked_in = std::fs::read_to_string(&path).unwrap_or_default();
    assert!(
        checked_in == fresh,
        "include/cagecast.h is stale; run CAGECAST_BLESS=1 cargo test --test header"
    );
}

#[test]
fn header_version_macros_match_cargo_toml() {
    let header =
        std::fs::read_to_string(Path::new(env!("CARGO_MANIFEST_DIR")).join("include/cagecast.h"))
            .unwrap();
    let version: Vec<&str> = env!("CARGO_PKG_VERSION").split('.').collect();
    for (name, value) in ["MAJOR", "MINOR", "PATCH"].iter().zip(version) {
        let line = format!("#define CAGECAST_VERSION_{name} {value}");
        assert!(header.contains(&line), "header lacks `{line}`");
    }
}

/// The header's text.
fn header() -> String {
    std::fs::read_to_string(Path::new(env!("CARGO_MANIFEST_DIR")).join("include/cagecast.h"))
        .expect("include/cagecast.h")
}

/// The `CAGECAST_*` constants of `enum cagecast_status`.
fn status_names(header: &str) -> Vec<String> {
    let start = header
        .find("enum cagecast_status")
        .expect("the status enum");
    let body = &header[start..];
    let body = &body[body.find('{').unwrap() + 1..body.find("};").unwrap()];
    body.lines()
        .map(str::trim)
        .filter(|l| l.starts_with("CAGECAST_"))
        .map(|l| l.split([' ', '=']).next().unwrap().to_string())
        .collect()
}

/// One declared function: name, return type and the comment block right above it.
struct Declaration {
    name: String,
    returns: String,
    comment: String,
}

fn declarations(header: &str) -> Vec<Declaration> {
    let lines: Vec<&str> = header.lines().collect();
    let mut found = Vec::new();
    for (i, line) in lines.iter().enumerate() {
        let Some(open) = line.find('(') else { continue };
        if line.starts_with(' ') || line.starts_with('/') || line.starts_with('#') {
            continue;
        }
        if line.starts_with("typedef") {
            continue;
        }
        let head = &line[..open];
        let Some(split) = head.rfind([' ', '*']) else {
            continue;
        };
        let name = head[split + 1..].to_string();
        let returns = head[..split + 1].trim().to_string();
        let comment: Vec<&str> = lines[..i]
            .iter()
            .rev()
            .take_while(|l| l.starts_with("//"))
            .map(|l| l.trim_start_matches('/').trim())
            .collect();
        let comment = comment.into_iter().rev().collect::<Vec<_>>().join(" ");
        found.push(Declaration {
            name,
            returns,
            comment,
        });
    }
    found
}

/// The `CAGECAST_*` words of `text`.
fn constants_in(text: &str) -> Vec<&str> {
    text.split(|c: char| !(c.is_ascii_alphanumeric() || c == '_'))
        .filter(|w| w.starts_with("CAGECAST_"))
        .collect()
}

#[test]
fn every_function_documents_statuses_ownership_aliasing_and_thread_safety() {
    let header = header();
    let statuses = status_names(&header);
    let declarations = declarations(&header);
    assert!(
        declarations.len() >= 30,
        "found {} functions",
        declarations.len()
    );
    let mut problems = Vec::new();
    for d in &declarations {
        let c = &d.comment;
        let sections = ["Statuses:", "Ownership:", "Aliasing:", "Thread safety:"];
        let at: Vec<Option<usize>> = sections.iter().map(|s| c.find(s)).collect();
        for (section, position) in sections.iter().zip(&at) {
            if position.is_none() {
                problems.push(format!("{}: no `{section}`", d.name));
            }
        }
        let (Some(from), Some(to)) = (at[0], at[1]) else {
            continue;
        };
        if to < from {
            problems.push(format!("{}: `Ownership:` before `Statuses:`", d.name));
            continue;
        }
        let listed = constants_in(&c[from..to]);
        for name in &listed {
            if !statuses.iter().any(|s| s == name) {
                problems.push(format!("{}: names `{name}`, which is not a status", d.name));
            }
        }
        if d.returns == "cagecast_status" {
            if !listed.contains(&"CAGECAST_OK") {
                problems.push(format!(
                    "{}: returns a status but does not list CAGECAST_OK",
                    d.name
                ));
            }
        } else if !c[from..to].starts_with("Statuses: none") {
            problems.push(format!(
                "{}: returns no status but its `Statuses:` is not `none`",
                d.name
            ));
        }
    }
    assert!(
        problems.is_empty(),
        "header contracts:\n{}",
        problems.join("\n")
    );
}

/// The name a typedef line introduces: `typedef struct NAME {`, `typedef RET (*NAME)(...)`,
/// `typedef ... NAME;`.
fn typedef_name(line: &str) -> &str {
    if let Some(start) = line.find("(*") {
        let rest = &line[start + 2..];
        return &rest[..rest.find(')').unwrap_or(rest.len())];
    }
    let words: Vec<&str> = line.split_whitespace().collect();
    match words.as_slice() {
        [_, "struct" | "enum", name, "{"] => name,
        [.., last] => last.trim_end_matches(';'),
        [] => "",
    }
}

#[test]
fn the_header_has_no_unprefixed_name() {
    let header = header();
    let mut problems = Vec::new();
    for line in header.lines() {
        let words: Vec<&str> = line.split_whitespace().collect();
        match words.as_slice() {
            ["#define", name, ..] if !name.starts_with("CAGECAST_") => {
                problems.push(format!("macro `{name}`"))
            }
            ["typedef", ..] => {
                let name = typedef_name(line);
                if !name.starts_with("cagecast_") {
                    problems.push(format!("type `{name}` in `{line}`"));
                }
            }
            ["struct" | "enum", name, ..] if !name.starts_with("cagecast_") => {
                problems.push(format!("type `{name}`"))
            }
            _ => {}
        }
    }
    for d in declarations(&header) {
        if !d.name.starts_with("cagecast_") {
            problems.push(format!("function `{}`", d.name));
        }
    }
    for name in status_names(&header) {
        if !name.starts_with("CAGECAST_") {
            problems.push(format!("status `{name}`"));
        }
    }
    assert!(
        problems.is_empty(),
        "unprefixed names:\n{}",
        problems.join("\n")
    );
}

/// Statuses no test can produce on purpose, and why.
const NOT_PRODUCIBLE: [(&str, &str); 7] = [
    (
        "CAGECAST_HOLE_NOT_CLOSABLE",
        "a hole whose fan cap would cross the skin, or two holes meeting at one vertex: the \
         vertex split of preparation separates the second kind first, and no test skin of \
         the first kind has been built yet",
    ),
    (
        "CAGECAST_BODIES_DIFFER",
        "only a retarget compares two bodies, and retargeting is not in the C API; the \
         library test tests/cross_rig_retarget.rs produces it and checks its status mapping",
    ),
    (
        "CAGECAST_NOT_GENUS_ZERO",
        "since 1.3 no call needs a genus-0 skin: the repair works in 3D on a skin with \
         handles (tests/ffi.rs a_cage_on_a_skin_with_a_handle_is_repaired_in_3d). The status \
         stays so 1.2 hosts still compile; the unit test \
         the_template_with_a_handle_bored_through_a_hand_is_not_genus_zero checks its mapping",
    ),
    (
        "CAGECAST_INTERNAL_ERROR",
        "only a bug (a panic caught at the boundary) gives it; the unit test \
         boundary_catches_panics_and_records_messages in src/ffi/mod.rs forces one",
    ),
    (
        "CAGECAST_RAY_MISSED_SKIN",
        "cage_build first requires every cage-skeleton joint inside the closed skin, and a ray \
         from inside a closed surface always meets it; only a section point between two joints \
         that leaves a concave skin could miss, and no test skin builds one yet",
    ),
    (
        "CAGECAST_ENVELOPE_FAILED",
        "only a bug gives it: the envelope's surface failed its own validation (not closed, \
         not manifold or not genus 0), which the construction rules out; the envelope tests \
         check every surface they build",
    ),
    (
        "CAGECAST_SPHERE_MAP_FAILED",
        "the spherical parameterization of a valid genus-0 skin has not been seen to fail; \
         its causes (simplification or placement stuck, no convergence) have no known input",
    ),
];

#[test]
fn every_status_is_produced_by_a_test_or_says_why_not() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let tests: String = [
        "tests/ffi.rs",
        "tests/c/cage_build.c",
        "tests/c_api.rs",
        "tests/cpp/raii_test.cpp",
        "tests/openmesh/openmesh_harness.cpp",
    ]
    .iter()
    .map(|p| std::fs::read_to_string(root.join(p)).unwrap())
    .collect();
    let mut missing = Vec::new();
    for name in status_names(&header()) {
        let excused = NOT_PRODUCIBLE.iter().any(|(n, _)| *n == name);
        // A test expects the status: `cagecast_status::NAME` in Rust, `NAME)` closing an
        // `expect_status(...)` in C, or a comparison.
        let expected = tests.contains(&format!("cagecast_status::{name}"))
            || tests.contains(&format!("{name})"))
            || tests.contains(&format!("== {name}"));
        if !expected && !excused {
            missing.push(name.clone());
        }
        if expected && excused {
            missing.push(format!("{name} is produced by a test; drop its excuse"));
        }
    }
    assert!(
        missing.is_empty(),
        "statuses no test produces (add a test or a reason to NOT_PRODUCIBLE):\n{}",
        missing.join("\n")
    );
}
