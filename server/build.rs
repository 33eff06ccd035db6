//! The `phidget` build's binary finds libphidget22 where the Debian package puts it, `/usr/lib/cablebot/`
//! (Debian carries no libphidget22; the package ships Phidgets' own, [package.metadata.deb] in Cargo.toml), or
//! else beside itself (`$ORIGIN`), where `make build` copies it: the one release build serves `make run`, the
//! tests and the package.
//!
//! A RUNPATH, so `LD_LIBRARY_PATH` still wins for a library of one's own. Only the binary gets it, only with the
//! real library: the test double is linked statically, and the tests find the real one by `LD_LIBRARY_PATH`.

/// Where the package installs libphidget22 (the asset `usr/lib/cablebot/` in Cargo.toml).
const PACKAGED_LIBRARY_DIR: &str = "/usr/lib/cablebot";

fn main() {
    // Features are part of the build script's own run: nothing else can change what it prints.
    println!("cargo:rerun-if-changed=build.rs");
    let real_phidget = std::env::var_os("CARGO_FEATURE_PHIDGET").is_some()
        && std::env::var_os("CARGO_FEATURE_PHIDGET_DOUBLE").is_none();
    if real_phidget {
        // `$ORIGIN` is the linker's own word for the binary's folder, kept literally in the RUNPATH.
        println!("cargo:rustc-link-arg-bins=-Wl,--enable-new-dtags,-rpath,{PACKAGED_LIBRARY_DIR}:$ORIGIN");
    }
}
