//! Shared by the integration tests: where the packaged FMUs are.
#![allow(dead_code)]

use std::path::{Path, PathBuf};

/// The workspace root.
pub fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .parent()
        .expect("rehab-cosim lives inside the workspace")
        .to_path_buf()
}

/// `<target dir>/fmu/<name>.fmu`, as fmu-build writes it (the test command builds it first:
/// `cargo run --release -p fmu-build -- --no-cosim`).
pub fn fmu(name: &str) -> PathBuf {
    let target = std::env::var_os("CARGO_TARGET_DIR")
        .map(|d| root().join(d))
        .unwrap_or_else(|| root().join("target"));
    let p = target.join("fmu").join(format!("{name}.fmu"));
    assert!(
        p.is_file(),
        "{} is missing: build the FMUs with `cargo run --release -p fmu-build -- --no-cosim`",
        p.display()
    );
    p
}
