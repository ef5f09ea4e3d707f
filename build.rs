//! Link settings of the shared library, and the target triple for the tests that compile C.
//!
//! On ELF platforms `libcagecast.so` gets the SONAME `libcagecast.so`, so that programs and
//! plugins linked against it record that name (not the build tree's path) and find the
//! library through their rpath (e.g. `$ORIGIN`) or the loader's search path.

fn main() {
    println!("cargo:rerun-if-changed=build.rs");
    let os = std::env::var("CARGO_CFG_TARGET_OS").unwrap_or_default();
    if matches!(
        os.as_str(),
        "linux" | "android" | "freebsd" | "netbsd" | "openbsd" | "dragonfly"
    ) {
        println!("cargo:rustc-cdylib-link-arg=-Wl,-soname,libcagecast.so");
    }
    // Read by tests/c_api.rs, which drives the C compiler through the `cc` crate.
    if let Ok(target) = std::env::var("TARGET") {
        println!("cargo:rustc-env=CAGECAST_BUILD_TARGET={target}");
    }
}
