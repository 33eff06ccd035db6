//! Compiles the C double into `libphidget22.a` in OUT_DIR.
//!
//! Only the search path is printed: `phidget-sys` prints `cargo:rustc-link-lib=phidget22`, and rustc puts upstream
//! native libraries after all Rust crates, so that one `-lphidget22` resolves both the Phidget API used by
//! `phidget-sys` and the `cbdouble_*` hooks used by this crate.

fn main() {
    println!("cargo:rerun-if-changed=csrc/phidget22_double.c");
    println!("cargo:rerun-if-changed=csrc/phidget22_double.h");
    cc::Build::new()
        .file("csrc/phidget22_double.c")
        .include("csrc")
        .std("c11")
        .warnings(true)
        .extra_warnings(true)
        .flag("-Wmissing-prototypes")
        .flag("-Wshadow")
        .flag("-fno-math-errno")
        .warnings_into_errors(true)
        .cargo_metadata(false)
        .compile("phidget22");
    let out_dir = std::env::var("OUT_DIR").expect("cargo sets OUT_DIR for build scripts");
    println!("cargo:rustc-link-search=native={out_dir}");
    println!("cargo:rustc-link-lib=pthread");
}
