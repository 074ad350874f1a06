//! Shared by the integration tests that load the packaged FMUs.
#![allow(dead_code)]

use fmi_import::Fmu;
use std::path::PathBuf;

/// `target/fmu/<name>.fmu`, unpacked; the test command builds it first
/// (`cargo run --release -p fmu-build -- --no-cosim`).
pub fn fmu(name: &str) -> Fmu {
    let path = PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("target/fmu")
        .join(format!("{name}.fmu"));
    assert!(
        path.is_file(),
        "{} is missing: build the FMUs with `cargo run --release -p fmu-build -- --no-cosim`",
        path.display()
    );
    Fmu::unpack(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display()))
}
