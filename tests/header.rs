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
