//! Compiles the C shims of the test importer into the static library `nws_test_c`.

fn main() {
    println!("cargo:rerun-if-changed=build.rs");
    println!("cargo:rerun-if-changed=c/layout.c");
    println!("cargo:rerun-if-changed=c/layout3.c");
    cc::Build::new()
        .file("c/layout.c")
        .file("c/layout3.c")
        .std("c11")
        .warnings(true)
        .extra_warnings(true)
        .compile("nws_test_c");
}
