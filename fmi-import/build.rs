fn main() {
    println!("cargo:rerun-if-changed=csrc/logger.c");
    cc::Build::new()
        .file("csrc/logger.c")
        .warnings(true)
        .extra_warnings(true)
        .compile("fmi_import_logger");

    // Integration tests build stand-in FMU libraries from C at run time; they
    // should use the same compiler as the library itself.
    let compiler = cc::Build::new().get_compiler();
    println!(
        "cargo:rustc-env=FMI_IMPORT_TEST_CC={}",
        compiler.path().display()
    );
}
