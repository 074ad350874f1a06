//! Shared by the integration tests that load the packaged FMUs: [`fmu`] unpacks one, and
//! [`reliability`] drives the two through their shared library (the `reliability_*` tests).
#![allow(dead_code)]

pub mod reliability;

use fmi_import::Fmu;
use std::path::{Path, PathBuf};
use std::time::SystemTime;

/// What the packaged FMUs are built from: a file here newer than an archive means the
/// archive holds an old library or an old model description.
const SOURCES: &[&str] = &[
    "Cargo.toml",
    "Cargo.lock",
    "src",
    "fmi-export",
    "fmi-sys",
    "fmu-build",
    "scenarios",
];

fn newest(path: &Path) -> Option<(SystemTime, PathBuf)> {
    let meta = std::fs::metadata(path).ok()?;
    if meta.is_file() {
        return Some((meta.modified().ok()?, path.to_path_buf()));
    }
    std::fs::read_dir(path)
        .ok()?
        .filter_map(|e| e.ok())
        .filter(|e| e.file_name() != "target")
        .filter_map(|e| newest(&e.path()))
        .max()
}

/// `target/fmu/<name>.fmu`, unpacked; the test command builds it first
/// (`cargo run --release -p fmu-build -- --no-cosim`). An archive older than any source it is
/// built from is refused, so that a test can never pass on a stale library.
pub fn fmu(name: &str) -> Fmu {
    let root = PathBuf::from(env!("CARGO_MANIFEST_DIR"));
    let path = root.join("target/fmu").join(format!("{name}.fmu"));
    let rebuild = "build the FMUs with `cargo run --release -p fmu-build -- --no-cosim`";
    let built = std::fs::metadata(&path)
        .and_then(|m| m.modified())
        .unwrap_or_else(|_| panic!("{} is missing: {rebuild}", path.display()));
    let source = SOURCES.iter().filter_map(|s| newest(&root.join(s))).max();
    if let Some((changed, file)) = source {
        assert!(
            changed <= built,
            "{} is older than {}: {rebuild}",
            path.display(),
            file.display()
        );
    }
    Fmu::unpack(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display()))
}
