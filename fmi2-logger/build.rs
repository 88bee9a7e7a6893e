//! Compiles the C logger (`c/logger.c`) into `fmi2_logger_c`.

fn main() {
    println!("cargo:rerun-if-changed=build.rs");
    println!("cargo:rerun-if-changed=c/logger.c");
    cc::Build::new()
        .file("c/logger.c")
        .std("c11")
        .warnings(true)
        .extra_warnings(true)
        .compile("fmi2_logger_c");
}
