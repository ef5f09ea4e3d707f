//! Link settings of the shared library, and the target triple for the tests that compile C.
//!
//! On ELF platforms `libcagecast.so` gets the versioned SONAME `libcagecast.so.<major>`
//! (`libcagecast.so.1`; while the version was 0.x it would be `libcagecast.so.0.<minor>`),
//! so that programs and plugins record the ABI they were linked against and the loader
//! never hands them an incompatible major version. They find the library through their
//! rpath (e.g. `$ORIGIN`) or the loader's search path; CMake installs the file as
//! `libcagecast.so.<version>` with the links `libcagecast.so.<major>` and `libcagecast.so`.

fn main() {
    println!("cargo:rerun-if-changed=build.rs");
    let os = std::env::var("CARGO_CFG_TARGET_OS").unwrap_or_default();
    if matches!(
        os.as_str(),
        "linux" | "android" | "freebsd" | "netbsd" | "openbsd" | "dragonfly"
    ) {
        println!("cargo:rustc-cdylib-link-arg=-Wl,-soname,{}", soname());
    }
    // Read by tests/c_api.rs, which drives the C compiler through the `cc` crate.
    if let Ok(target) = std::env::var("TARGET") {
        println!("cargo:rustc-env=CAGECAST_BUILD_TARGET={target}");
    }
}

/// `libcagecast.so.MAJOR`, or `libcagecast.so.0.MINOR` while the major version is 0.
fn soname() -> String {
    let major = std::env::var("CARGO_PKG_VERSION_MAJOR").unwrap_or_default();
    let minor = std::env::var("CARGO_PKG_VERSION_MINOR").unwrap_or_default();
    if major == "0" {
        format!("libcagecast.so.0.{minor}")
    } else {
        format!("libcagecast.so.{major}")
    }
}
